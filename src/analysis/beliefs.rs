//! What the groups believe about the reward, phase by phase: the medians of the fitted teacher
//! weights (learning curves, terminal and SVG), and between the groups how far each weight moved
//! toward its ideal value from the trained skill's first test to its last (Mann–Whitney).

use super::cohort::Cohort;
use super::stats::{mann_whitney_u, median};
use super::table::{Line, Test};
use crate::analysis::WriteError;
use crate::math::diagnose::{IDEAL, WEIGHTS};
use crate::study::Group;

fn weight(d: &super::diagnosis::Diagnosis, j: usize) -> Option<f64> {
    [d.w_s, d.w_a, d.w_p, d.b][j]
}

/// The phases the records were diagnosed on, in order.
pub fn phases(cohort: &Cohort) -> Vec<String> {
    cohort
        .participants
        .first()
        .map(|p| p.beliefs.iter().map(|d| d.phase.to_string()).collect())
        .unwrap_or_default()
}

/// Median of weight `j` over a group's participants at a phase (where the phase identifies it).
pub fn curve(cohort: &Cohort, group: Group, j: usize) -> Vec<Option<f64>> {
    phases(cohort)
        .iter()
        .map(|ph| {
            let v: Vec<f64> = cohort
                .participants
                .iter()
                .filter(|p| p.group == group)
                .filter_map(|p| {
                    p.beliefs
                        .iter()
                        .find(|d| &d.phase == ph)
                        .and_then(|d| weight(d, j))
                })
                .collect();
            (!v.is_empty()).then(|| median(&v))
        })
        .collect()
}

/// The learning curves as a text table: a row per group and weight, a column per phase.
pub fn plain(cohort: &Cohort) -> String {
    let phases = phases(cohort);
    if phases.is_empty() {
        return String::new();
    }
    // Nine phases in 80 columns: 16 for the row's name, 7 a phase.
    let mut out = String::from(
        "median fitted weight (—: phase cannot tell); ideal w_s = w_a = 1, w_p = b = 0\n",
    );
    out += &format!("{:<9}{:<7}", "group", "weight");
    for ph in &phases {
        out += &format!(" {ph:>6}");
    }
    out.push('\n');
    for g in Group::ALL {
        for (j, name) in WEIGHTS.iter().enumerate() {
            out += &format!("{:<9}{:<7}", g.name(), name);
            for v in curve(cohort, g, j) {
                out += &v.map_or(format!(" {:>6}", "—"), |v| format!(" {v:>6.2}"));
            }
            out.push('\n');
        }
    }
    out
}

/// Per weight: how much closer to its ideal each participant's weight came from the trained
/// skill's first test to its last (`|w_before − ideal| − |w_after − ideal|`), target against
/// control.
pub fn between_groups(cohort: &Cohort) -> Vec<Line> {
    let Some(c) = cohort.comparisons.first() else {
        return Vec::new();
    };
    let moved = |g: Group, j: usize| -> Vec<f64> {
        cohort
            .participants
            .iter()
            .filter(|p| p.group == g)
            .filter_map(|p| {
                let at = |ph: &str| {
                    p.beliefs
                        .iter()
                        .find(|d| d.phase == ph)
                        .and_then(|d| weight(d, j))
                };
                Some((at(&c.before)? - IDEAL[j]).abs() - (at(&c.after)? - IDEAL[j]).abs())
            })
            .collect()
    };
    WEIGHTS
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let (t, k) = (moved(Group::Target, j), moved(Group::Control, j));
            let r = mann_whitney_u(&t, &k);
            Line {
                group: "target vs control".into(),
                comparison: c.label(),
                metric: format!("{name} toward ideal"),
                test: Test::MannWhitneyU,
                n: t.len() + k.len(),
                median_before: (!t.is_empty()).then(|| median(&t)),
                median_after: (!k.is_empty()).then(|| median(&k)),
                quartiles_before: None,
                quartiles_after: None,
                reduction_pct: None,
                statistic: r.map(|r| r.statistic).filter(|v| v.is_finite()),
                p: r.map(|r| r.p).filter(|v| v.is_finite()),
                method: r.map(|r| r.method),
                unconverged: None,
                before: t,
                after: k,
            }
        })
        .collect()
}

/// One SVG per weight: the groups' median against the phase.
pub fn svg(cohort: &Cohort, dir: &std::path::Path) -> Result<Vec<String>, WriteError> {
    use plotters::prelude::*;
    let phases = phases(cohort);
    let mut files = Vec::new();
    if phases.is_empty() {
        return Ok(files);
    }
    let folder = super::write_error::out_folder(dir)?;
    for (j, name) in WEIGHTS.iter().enumerate() {
        let file = format!("beliefs_{name}.svg");
        super::write_error::svg_file(&folder, &file, (640, 400), |root| {
            root.fill(&WHITE)?;
            let curves: Vec<(Group, Vec<Option<f64>>)> = Group::ALL
                .iter()
                .map(|&g| (g, curve(cohort, g, j)))
                .collect();
            let values = curves
                .iter()
                .flat_map(|(_, c)| c.iter().flatten().copied())
                .chain([IDEAL[j]]);
            let (lo, hi) = values.fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
            let pad = ((hi - lo) * 0.1).max(0.1);
            let mut chart = ChartBuilder::on(root)
                .caption(
                    format!("{name}: median belief by phase (ideal {})", IDEAL[j]),
                    ("sans-serif", 17),
                )
                .margin(12)
                .x_label_area_size(30)
                .y_label_area_size(44)
                .build_cartesian_2d(
                    0.0..(phases.len() - 1).max(1) as f64,
                    (lo - pad)..(hi + pad),
                )?;
            let labels = phases.clone();
            chart
                .configure_mesh()
                .x_labels(phases.len())
                .x_label_formatter(&|x| labels.get(x.round() as usize).cloned().unwrap_or_default())
                .draw()?;
            for (g, c) in curves {
                let colour = if g == Group::Target {
                    RGBColor(40, 90, 200)
                } else {
                    RGBColor(120, 120, 120)
                };
                let pts: Vec<(f64, f64)> = c
                    .iter()
                    .enumerate()
                    .filter_map(|(k, v)| v.map(|v| (k as f64, v)))
                    .collect();
                chart
                    .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))?
                    .label(g.name())
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2))
                    });
                chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 3, colour.filled())))?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
            Ok(())
        })?;
        files.push(file);
    }
    Ok(files)
}
