//! The bounds of a population of simulated teachers, and its check against them: far beyond any
//! teacher a study could model, so that draws and rewards stay finite numbers.

use super::Population;
use crate::simulate::FieldError;

/// Largest magnitude of a belief weight (the ideal teacher's are 1 and 0).
pub const MAX_WEIGHT: f64 = 1e3;
/// Largest magnitude of a reward offset, a noise or a rounding step (the slider spans 100).
pub const MAX_OFFSET: f64 = 1e4;
/// Largest share of the slider's range, or factor on the lesson rates, a teacher can have.
pub const MAX_FACTOR: f64 = 10.0;

impl Population {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), FieldError> {
        let d = self.demonstrator;
        // Bounds far beyond any teacher a study could model, so that draws and rewards stay
        // finite numbers (a range of ±1e308 would overflow the draw itself).
        let ranges = [
            ("w_s", self.w_s, MAX_WEIGHT),
            ("w_a", self.w_a, MAX_WEIGHT),
            ("w_p", self.w_p, MAX_WEIGHT),
            ("b", self.b, MAX_OFFSET),
            ("noise", self.noise, MAX_OFFSET),
            ("demonstrator.gain", d.gain, MAX_WEIGHT),
            ("demonstrator.angle", d.angle, std::f64::consts::PI),
            ("demonstrator.noise", d.noise, MAX_OFFSET),
            ("scale", self.scale, MAX_FACTOR),
            ("learning", self.learning, MAX_FACTOR),
        ];
        for (name, r, limit) in ranges {
            let inside = |v: f64| v.is_finite() && v.abs() <= limit;
            if !(inside(r.min) && inside(r.max) && r.min <= r.max) {
                return Err(FieldError::new(
                    name,
                    format!(
                        "`min` and `max` must be numbers within ±{limit}, with min ≤ max (got {} … {})",
                        r.min, r.max
                    ),
                ));
            }
        }
        // A scale of 0 or below would turn every reward into 0 or its opposite.
        if self.scale.min <= 0.0 {
            return Err(FieldError::new(
                "scale",
                format!("must be above 0 (got a `min` of {})", self.scale.min),
            ));
        }
        for (name, r) in [
            ("noise", self.noise),
            ("demonstrator.noise", d.noise),
            ("learning", self.learning),
        ] {
            if r.min < 0.0 {
                return Err(FieldError::new(name, "must not be negative"));
            }
        }
        let l = self.lessons;
        let fractions = [
            ("anchoring", self.anchoring),
            ("practice", self.practice),
            ("transfer", self.transfer),
            ("lessons.consistency", l.consistency),
            ("lessons.direction", l.direction),
            ("lessons.state", l.state),
            ("lessons.action", l.action),
            ("lessons.everything", l.everything),
            ("lessons.scale", l.scale),
            ("demonstrator.lesson", d.lesson),
            ("demonstrator.persistent", d.persistent),
        ];
        for (name, v) in fractions {
            if !(0.0..=1.0).contains(&v) {
                return Err(FieldError::new(
                    name,
                    format!("must be between 0 and 1 (got {v})"),
                ));
            }
        }
        if !(0.0..=MAX_OFFSET).contains(&self.resolution) {
            return Err(FieldError::new(
                "resolution",
                format!("must be 0 (none) or a positive step of at most {MAX_OFFSET}"),
            ));
        }
        Ok(())
    }
}
