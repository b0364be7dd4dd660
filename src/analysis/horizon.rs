//! The paper's Fig. 7: ARMSE of the learnt policies against the horizon T = 1 … 400, mean ± s.d.
//! per cohort (the guided participants' post-training phases), for policies taught by rewards
//! and by demonstrated actions, and the horizons where the curves cross.

use crate::analysis::WriteError;
use serde::Serialize;

use super::cohort::Cohort;
use crate::math::{Policy, Rollout, State, ideal_gain};
use crate::study::{Group, Protocol};

/// The longest horizon compared.
pub const MAX_HORIZON: usize = 400;

/// One cohort's curve for one skill.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curve {
    /// Always `horizon`.
    pub test: &'static str,
    /// The skill.
    pub skill: String,
    /// The cohort's protocol (`rewards`, `actions`).
    pub cohort: String,
    /// Participants.
    pub n: usize,
    /// Mean ARMSE at T = 1 … 400.
    pub armse_mean: Vec<f64>,
    /// Its standard deviation (n − 1 in the denominator).
    pub armse_sd: Vec<f64>,
}

/// Where the curves of a skill cross.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Crossover {
    /// Always `horizon_crossover`.
    pub test: &'static str,
    /// The skill.
    pub skill: String,
    /// The first horizon at which the curves' order changes; `None` when it never does.
    pub t: Option<usize>,
}

/// ARMSE of `policy` against the ideal policy at every horizon 1 … `MAX_HORIZON`:
/// `(1/M) Σ_m sqrt((1/T) Σ_{k<T} ‖x̃_k − x*_k‖²)` from each of `starts`.
pub fn armse_by_horizon(skill: &crate::math::Skill, policy: &Policy, starts: &[State]) -> Vec<f64> {
    let ideal = Policy::linear(skill.centre(), ideal_gain(skill));
    let mut sum = vec![0.0; MAX_HORIZON];
    for &s in starts {
        let mut squared = 0.0;
        let both = Rollout::new(policy, s, MAX_HORIZON).zip(Rollout::new(&ideal, s, MAX_HORIZON));
        for (k, ((x, _), (x_star, _))) in both.enumerate() {
            squared += (x - x_star).norm_squared();
            sum[k] += (squared / (k + 1) as f64).sqrt();
        }
    }
    sum.iter().map(|v| v / starts.len() as f64).collect()
}

/// The curves of a cohort: for each compared skill, its guided participants' policy after
/// training.
pub fn curves(cohort: &Cohort, protocol: &Protocol) -> Vec<Curve> {
    let starts = &protocol.starts;
    cohort
        .comparisons
        .iter()
        .map(|c| {
            let skill = protocol
                .phases
                .iter()
                .find(|p| p.spec.id == c.after)
                .map(|p| p.skill)
                .expect("the comparison's phase is in the protocol");
            let per: Vec<Vec<f64>> = cohort
                .participants
                .iter()
                .filter(|p| p.group == Group::Target)
                .filter_map(|p| p.phases.get(&c.after))
                .map(|d| armse_by_horizon(&skill, &d.policy, starts))
                .collect();
            let n = per.len();
            let mean: Vec<f64> = (0..MAX_HORIZON)
                .map(|k| per.iter().map(|v| v[k]).sum::<f64>() / n.max(1) as f64)
                .collect();
            let sd = (0..MAX_HORIZON)
                .map(|k| {
                    if n < 2 {
                        return 0.0;
                    }
                    let var =
                        per.iter().map(|v| (v[k] - mean[k]).powi(2)).sum::<f64>() / (n - 1) as f64;
                    var.sqrt()
                })
                .collect();
            Curve {
                test: "horizon",
                skill: c.skill.clone(),
                cohort: protocol.file.name.clone(),
                n,
                armse_mean: mean,
                armse_sd: sd,
            }
        })
        .collect()
}

/// The first horizon (1-based) at which the order of two mean curves changes from the order
/// they first take.
pub fn crossover(a: &[f64], b: &[f64]) -> Option<usize> {
    let sign = |k: usize| {
        (a[k] - b[k])
            .partial_cmp(&0.0)
            .map(|o| o as i8)
            .unwrap_or(0)
    };
    let first = (0..a.len().min(b.len())).find(|&k| sign(k) != 0)?;
    let s0 = sign(first);
    (first + 1..a.len().min(b.len()))
        .find(|&k| sign(k) == -s0)
        .map(|k| k + 1)
}

/// Several cohorts' curves of one skill and teaching mode pooled as if their participants were
/// one cohort: the mean weighted by each cohort's n, the s.d. from the sums of squares within
/// and between the cohorts. `None` when there is nobody to pool.
pub fn pool(parts: &[&Curve]) -> Option<Curve> {
    let first = parts.iter().find(|c| c.n > 0)?;
    let n: usize = parts.iter().map(|c| c.n).sum();
    let at = |k: usize| {
        let mean = parts
            .iter()
            .map(|c| c.n as f64 * c.armse_mean[k])
            .sum::<f64>()
            / n as f64;
        let squares: f64 = parts
            .iter()
            .filter(|c| c.n > 0)
            .map(|c| {
                (c.n - 1) as f64 * c.armse_sd[k].powi(2)
                    + c.n as f64 * (c.armse_mean[k] - mean).powi(2)
            })
            .sum();
        let sd = if n > 1 {
            (squares / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        (mean, sd)
    };
    let (armse_mean, armse_sd) = (0..MAX_HORIZON).map(at).unzip();
    Some(Curve {
        test: first.test,
        skill: first.skill.clone(),
        cohort: first.cohort.clone(),
        n,
        armse_mean,
        armse_sd,
    })
}

/// Both cohorts' curves and their crossovers, skill by skill.
pub fn compare(a: &[Curve], b: &[Curve]) -> Vec<Crossover> {
    a.iter()
        .filter_map(|ca| {
            let cb = b.iter().find(|cb| cb.skill == ca.skill)?;
            Some(Crossover {
                test: "horizon_crossover",
                skill: ca.skill.clone(),
                t: crossover(&ca.armse_mean, &cb.armse_mean),
            })
        })
        .collect()
}

/// The curves in the terminal: a Braille chart per skill, rendered with ratatui, as text.
pub fn render(curves: &[Curve], crossovers: &[Crossover], width: u16) -> String {
    use ratatui::buffer::Buffer;
    use ratatui::layout::Rect;
    use ratatui::symbols::Marker;
    use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType, Widget};
    let mut out = String::new();
    for x in crossovers {
        let t = x.t.map_or("the curves do not cross".to_string(), |t| {
            format!("crossover at T = {t}")
        });
        out += &format!("{}: {t}\n", x.skill);
    }
    let skills: Vec<&str> = crossovers.iter().map(|x| x.skill.as_str()).collect();
    for skill in skills {
        let mine: Vec<&Curve> = curves.iter().filter(|c| c.skill == skill).collect();
        let points: Vec<Vec<(f64, f64)>> = mine
            .iter()
            .map(|c| {
                c.armse_mean
                    .iter()
                    .enumerate()
                    .map(|(k, &v)| ((k + 1) as f64, v))
                    .collect()
            })
            .collect();
        let top = mine
            .iter()
            .flat_map(|c| c.armse_mean.iter().copied())
            .fold(0.0f64, f64::max)
            .max(1e-9);
        let markers = ["•", "×"];
        let datasets: Vec<Dataset> = mine
            .iter()
            .zip(&points)
            .enumerate()
            .map(|(i, (c, p))| {
                Dataset::default()
                    .name(format!("{} {} (n={})", markers[i % 2], c.cohort, c.n))
                    .marker(if i % 2 == 0 {
                        Marker::Braille
                    } else {
                        Marker::Dot
                    })
                    .graph_type(GraphType::Line)
                    .data(p)
            })
            .collect();
        let area = Rect::new(0, 0, width.clamp(60, 120), 16);
        let mut buf = Buffer::empty(area);
        Chart::new(datasets)
            .block(Block::bordered().title(format!(" ARMSE against horizon — {skill} ")))
            .x_axis(
                Axis::default()
                    .title("T")
                    .bounds([1.0, MAX_HORIZON as f64])
                    .labels(["1", "200", "400"]),
            )
            .y_axis(
                Axis::default()
                    .title("ARMSE")
                    .bounds([0.0, top])
                    .labels(["0".to_string(), format!("{top:.1}")]),
            )
            .render(area, &mut buf);
        for y in 0..area.height {
            let row: String = (0..area.width).map(|x| buf[(x, y)].symbol()).collect();
            out += row.trim_end();
            out.push('\n');
        }
    }
    out
}

/// The curves as SVG, one file per skill: mean ± s.d. bands per cohort.
pub fn svg(
    curves: &[Curve],
    crossovers: &[Crossover],
    dir: &std::path::Path,
) -> Result<Vec<String>, WriteError> {
    use plotters::prelude::*;
    let folder = super::write_error::out_folder(dir)?;
    let mut files = Vec::new();
    for x in crossovers {
        let name = format!("horizon_{}.svg", x.skill);
        super::write_error::svg_file(&folder, &name, (720, 440), |root| {
            root.fill(&WHITE)?;
            let mine: Vec<&Curve> = curves.iter().filter(|c| c.skill == x.skill).collect();
            let top = mine
                .iter()
                .flat_map(|c| c.armse_mean.iter().zip(&c.armse_sd).map(|(m, s)| m + s))
                .fold(0.0f64, f64::max)
                .max(1e-9);
            let caption = match x.t {
                Some(t) => format!("ARMSE against horizon — {} (crossover at T = {t})", x.skill),
                None => format!("ARMSE against horizon — {} (no crossover)", x.skill),
            };
            let mut chart = ChartBuilder::on(root)
                .caption(caption, ("sans-serif", 17))
                .margin(12)
                .x_label_area_size(32)
                .y_label_area_size(48)
                .build_cartesian_2d(1.0..MAX_HORIZON as f64, 0.0..top * 1.05)?;
            chart
                .configure_mesh()
                .x_desc("horizon T")
                .y_desc("ARMSE (mm)")
                .draw()?;
            for (i, c) in mine.iter().enumerate() {
                let colour = if i == 0 {
                    RGBColor(200, 40, 40)
                } else {
                    RGBColor(40, 90, 200)
                };
                let band: Vec<(f64, f64)> = (0..MAX_HORIZON)
                    .map(|k| ((k + 1) as f64, c.armse_mean[k] + c.armse_sd[k]))
                    .chain(
                        (0..MAX_HORIZON)
                            .rev()
                            .map(|k| ((k + 1) as f64, (c.armse_mean[k] - c.armse_sd[k]).max(0.0))),
                    )
                    .collect();
                chart.draw_series(std::iter::once(Polygon::new(band, colour.mix(0.15))))?;
                let line: Vec<(f64, f64)> = c
                    .armse_mean
                    .iter()
                    .enumerate()
                    .map(|(k, &v)| ((k + 1) as f64, v))
                    .collect();
                chart
                    .draw_series(LineSeries::new(line, colour.stroke_width(2)))?
                    .label(format!("{} (n = {}), mean ± s.d.", c.cohort, c.n))
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
            Ok(())
        })?;
        files.push(name);
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossover_is_where_the_order_changes() {
        let a = [0.0, 1.0, 2.0, 3.0, 4.0];
        let b = [0.0, 2.0, 2.5, 2.9, 2.0];
        assert_eq!(crossover(&a, &b), Some(4), "a below b until T = 4");
        assert_eq!(crossover(&a, &a), None);
        assert_eq!(crossover(&[0.0, 1.0], &[0.0, 2.0]), None);
    }

    #[test]
    fn pooled_cohorts_have_the_mean_and_sd_of_all_their_participants() {
        // Participants 1 and 3 in one cohort (mean 2, s.d. √2), 5 alone in another: together
        // 1, 3, 5, mean 3, s.d. √((4 + 0 + 4)/2) = 2.
        let curve = |n: usize, mean: f64, sd: f64| Curve {
            test: "horizon",
            skill: "S1".into(),
            cohort: "rewards".into(),
            n,
            armse_mean: vec![mean; MAX_HORIZON],
            armse_sd: vec![sd; MAX_HORIZON],
        };
        let (a, b) = (curve(2, 2.0, 2f64.sqrt()), curve(1, 5.0, 0.0));
        let p = pool(&[&a, &b]).unwrap();
        assert_eq!(p.n, 3);
        assert!((p.armse_mean[7] - 3.0).abs() < 1e-12);
        assert!((p.armse_sd[399] - 2.0).abs() < 1e-12);
        assert_eq!(pool(&[&curve(0, 0.0, 0.0)]), None);
    }

    #[test]
    fn the_ideal_policy_has_zero_armse_at_every_horizon() {
        let skill = crate::math::SkillParams::S1.validate().unwrap();
        let ideal = Policy::linear(skill.centre(), ideal_gain(&skill));
        let curve = armse_by_horizon(&skill, &ideal, &[State::new(50.0, -20.0)]);
        assert_eq!(curve.len(), MAX_HORIZON);
        assert!(curve.iter().all(|&v| v == 0.0));
    }

    #[test]
    fn a_still_policy_has_the_closed_form_armse() {
        // u = 0 from x0 = (10, 0): x̃_k = x0, x*_k = (1+k*)^k x0, so the curve at T = 1 is 0 and
        // at T = 2 it is sqrt(((k*·10)²)/2) with k* the S1 gain.
        let skill = crate::math::SkillParams::S1.validate().unwrap();
        let still = Policy::zero(skill.centre());
        let curve = armse_by_horizon(&skill, &still, &[State::new(10.0, 0.0)]);
        let k = ideal_gain(&skill)[(0, 0)];
        assert_eq!(curve[0], 0.0);
        assert!((curve[1] - ((k * 10.0).powi(2) / 2.0).sqrt()).abs() < 1e-12);
    }
}
