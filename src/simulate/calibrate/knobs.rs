//! The teacher population's fitted parameters as data: each knob's name, range and place in a
//! [`Population`], and the map between a population and the unbounded vector the optimiser
//! moves (each knob through a logistic into its range, so no step leaves it).

use crate::simulate::teacher::Population;

/// One fitted parameter.
pub struct Knob {
    /// As written in the population file (read by the test that holds each knob to its field).
    #[cfg_attr(not(test), allow(dead_code))]
    pub name: &'static str,
    /// Lowest value.
    pub lo: f64,
    /// Highest value.
    pub hi: f64,
    get: fn(&Population) -> f64,
    set: fn(&mut Population, f64),
}

macro_rules! knob {
    ($name:literal, $lo:expr, $hi:expr, $($field:ident).+) => {
        Knob {
            name: $name,
            lo: $lo,
            hi: $hi,
            get: |p| p.$($field).+,
            set: |p, v| p.$($field).+ = v,
        }
    };
}

/// Every fitted parameter. The slider's resolution is the protocol's, not a belief, and stays;
/// so does `anchoring`, which only acts where the ideal is in view while answering (the built-in
/// protocols show it after: the paper's lessons come as feedback).
pub const KNOBS: [Knob; 29] = [
    knob!("w_s.min", 0.05, 1.5, w_s.min),
    knob!("w_s.max", 0.5, 5.0, w_s.max),
    knob!("w_a.min", 0.0, 1.0, w_a.min),
    knob!("w_a.max", 0.0, 2.0, w_a.max),
    knob!("w_p.min", 0.0, 3.0, w_p.min),
    knob!("w_p.max", 0.0, 5.0, w_p.max),
    knob!("b.min", -40.0, 10.0, b.min),
    knob!("b.max", -10.0, 40.0, b.max),
    knob!("noise.min", 0.0, 10.0, noise.min),
    knob!("noise.max", 0.0, 20.0, noise.max),
    knob!("lessons.consistency", 0.0, 1.0, lessons.consistency),
    knob!("lessons.direction", 0.0, 1.0, lessons.direction),
    knob!("lessons.state", 0.0, 1.0, lessons.state),
    knob!("lessons.action", 0.0, 1.0, lessons.action),
    knob!("lessons.everything", 0.0, 1.0, lessons.everything),
    knob!("practice", 0.0, 0.3, practice),
    knob!("transfer", 0.0, 1.0, transfer),
    knob!("demonstrator.gain.min", 0.0, 1.5, demonstrator.gain.min),
    knob!("demonstrator.gain.max", 0.5, 3.0, demonstrator.gain.max),
    knob!("demonstrator.noise.max", 0.0, 20.0, demonstrator.noise.max),
    knob!("demonstrator.lesson", 0.0, 1.0, demonstrator.lesson),
    // The habits (docs/simulation.md, "Habits"): the share of the slider's range a rater uses,
    // how unevenly teachers learn, and the aim a demonstrator keeps.
    knob!("scale.min", 0.2, 1.0, scale.min),
    knob!("scale.max", 0.4, 1.0, scale.max),
    knob!("lessons.scale", 0.0, 1.0, lessons.scale),
    knob!("learning.min", 0.0, 1.0, learning.min),
    knob!("learning.max", 0.3, 2.0, learning.max),
    knob!("demonstrator.angle.min", -1.5, 0.0, demonstrator.angle.min),
    knob!("demonstrator.angle.max", 0.0, 1.5, demonstrator.angle.max),
    knob!("demonstrator.persistent", 0.0, 1.0, demonstrator.persistent),
];

/// How far inside its range a start value is put, so that the logistic has a slope there.
const EDGE: f64 = 0.02;

/// The optimiser's vector of a population (its values outside a knob's range taken to the
/// range's edge).
pub fn to_vector(p: &Population) -> Vec<f64> {
    KNOBS
        .iter()
        .map(|k| {
            let f = (((k.get)(p) - k.lo) / (k.hi - k.lo)).clamp(EDGE, 1.0 - EDGE);
            (f / (1.0 - f)).ln()
        })
        .collect()
}

/// The population of an optimiser's vector: `base` with every knob set. A range whose `min`
/// came out above its `max` is put in order.
pub fn to_population(v: &[f64], base: &Population) -> Population {
    let mut p = *base;
    for (k, &u) in KNOBS.iter().zip(v) {
        let f = 1.0 / (1.0 + (-u).exp());
        (k.set)(&mut p, k.lo + (k.hi - k.lo) * f);
    }
    for r in [
        &mut p.w_s,
        &mut p.w_a,
        &mut p.w_p,
        &mut p.b,
        &mut p.noise,
        &mut p.scale,
        &mut p.learning,
        &mut p.demonstrator.gain,
        &mut p.demonstrator.noise,
    ] {
        if r.min > r.max {
            std::mem::swap(&mut r.min, &mut r.max);
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_population_inside_the_ranges_comes_back_from_its_vector() {
        let p = Population::default();
        let back = to_population(&to_vector(&p), &p);
        for k in &KNOBS {
            let (a, b) = ((k.get)(&p), (k.get)(&back));
            let edge = EDGE * (k.hi - k.lo);
            // Inside the range exactly (to rounding); a value at an edge comes back EDGE inside.
            assert!(
                (a - b).abs() < 1e-9 || (a - b).abs() <= edge + 1e-9,
                "{}: {a} → {b}",
                k.name
            );
        }
        assert!(back.validate().is_ok());
    }

    #[test]
    fn any_vector_is_a_valid_population_within_the_ranges() {
        let p = Population::default();
        for u in [-1e3, -3.0, 0.0, 2.0, 1e3] {
            let q = to_population(&vec![u; KNOBS.len()], &p);
            assert!(q.validate().is_ok(), "{u}: {q:?}");
            for k in &KNOBS {
                let v = (k.get)(&q);
                assert!(v >= k.lo - 1e-12 && v <= k.hi + 1e-12, "{}: {v}", k.name);
            }
        }
    }
}
