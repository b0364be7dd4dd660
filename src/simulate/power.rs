//! Power analysis by simulating the study itself: for each cohort size, many simulated studies
//! (teachers drawn afresh each time, through the engine), the whole analysis on each, and the
//! fraction in which each test of the table comes out significant.

use std::collections::BTreeMap;
use std::io::{self, Write};
use std::path::Path;

use plotters::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use super::teacher::Population;
use crate::analysis::WriteError;
use crate::analysis::table::Test;
use crate::analysis::{cohort, table};
use crate::study::Protocol;

/// How often one test was significant at one cohort size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PowerLine {
    /// Participants per group.
    pub per_group: usize,
    /// As in the analysis table.
    pub group: String,
    /// As in the analysis table.
    pub comparison: String,
    /// As in the analysis table.
    pub metric: String,
    /// As in the analysis table.
    pub test: Test,
    /// Fraction of the simulated studies with p < alpha.
    pub power: f64,
    /// Simulated studies.
    pub cohorts: usize,
    /// The significance level.
    pub alpha: f64,
}

type Key = (String, String, String, Test);

/// One simulated study, serially (the caller spreads studies over the cores).
fn study(
    protocol: &Protocol,
    population: Population,
    per_group: usize,
    seed: u64,
    alpha: f64,
) -> Vec<(Key, bool)> {
    let records = super::cohort_serially(protocol, population, per_group, seed);
    let c = cohort::from_records(records, protocol);
    table::table(&c)
        .into_iter()
        .map(|l| {
            (
                (l.group, l.comparison, l.metric, l.test),
                l.p.is_some_and(|p| p < alpha),
            )
        })
        .collect()
}

/// The power table: for each size, `cohorts` studies, both cores at work.
pub fn power(
    protocol: &Protocol,
    population: Population,
    sizes: &[usize],
    cohorts: usize,
    alpha: f64,
    seed: u64,
) -> Vec<PowerLine> {
    power_with_progress(protocol, population, sizes, cohorts, alpha, seed, &|| {})
}

/// [`power`], calling `done` after each simulated study (for a progress bar).
pub fn power_with_progress(
    protocol: &Protocol,
    population: Population,
    sizes: &[usize],
    cohorts: usize,
    alpha: f64,
    seed: u64,
    done: &(dyn Fn() + Sync),
) -> Vec<PowerLine> {
    let mut out = Vec::new();
    let mut seeds = ChaCha8Rng::seed_from_u64(seed);
    for &n in sizes {
        let study_seeds: Vec<u64> = (0..cohorts).map(|_| seeds.random()).collect();
        let studies = crate::parallel::map(&study_seeds, |_, &s| {
            let result = study(protocol, population, n, s, alpha);
            done();
            result
        });
        let mut counts: BTreeMap<Key, usize> = BTreeMap::new();
        for (key, significant) in studies.into_iter().flatten() {
            *counts.entry(key).or_default() += usize::from(significant);
        }
        // In the analysis table's order.
        let order = study(protocol, population, n.min(2), 0, alpha);
        for ((group, comparison, metric, test), _) in order {
            let hits = counts
                .get(&(group.clone(), comparison.clone(), metric.clone(), test))
                .copied()
                .unwrap_or(0);
            out.push(PowerLine {
                per_group: n,
                group,
                comparison,
                metric,
                test,
                power: hits as f64 / cohorts as f64,
                cohorts,
                alpha,
            });
        }
    }
    out
}

/// The table as text: a row per test, a column per cohort size.
pub fn plain(lines: &[PowerLine]) -> String {
    let mut sizes: Vec<usize> = lines.iter().map(|l| l.per_group).collect();
    sizes.dedup();
    let mut out = format!(
        "{:<18} {:<20} {:<7} {:<22}",
        "group", "comparison", "metric", "test"
    );
    for n in &sizes {
        out += &format!(" {:>7}", format!("n={n}"));
    }
    out.push('\n');
    let first = sizes.first().copied().unwrap_or(0);
    for l in lines.iter().filter(|l| l.per_group == first) {
        out += &format!(
            "{:<18} {:<20} {:<7} {:<22}",
            l.group,
            l.comparison,
            l.metric,
            l.test.name()
        );
        for n in &sizes {
            let p = lines
                .iter()
                .find(|m| {
                    m.per_group == *n
                        && m.group == l.group
                        && m.comparison == l.comparison
                        && m.metric == l.metric
                        && m.test == l.test
                })
                .map_or(f64::NAN, |m| m.power);
            out += &format!(" {p:>7.3}");
        }
        out.push('\n');
    }
    if let Some(l) = lines.first() {
        out += &format!(
            "\nfraction of {} simulated studies per size with p < {}\n",
            l.cohorts, l.alpha
        );
        // Up to 13 pairs the signed-rank test is exact or, with ties or zeros, a permutation of
        // the signs of at most n ranks: either way no p below 2 · 2⁻ⁿ (every change one sign).
        for &n in sizes.iter().filter(|&&n| n <= 13) {
            let floor = 2.0 * 0.5f64.powi(n as i32);
            if floor >= l.alpha {
                out += &format!(
                    "with n={n} a Wilcoxon signed-rank test cannot give p below 2/2^{n} = {floor:.4}, so the\n  power of each `wilcoxon` line at that size is 0, whatever the teachers\n"
                );
            }
        }
    }
    out
}

/// JSON Lines, one object per test and size.
pub fn json_lines(lines: &[PowerLine], out: &mut impl Write) -> io::Result<()> {
    for l in lines {
        serde_json::to_writer(&mut *out, l)?;
        out.write_all(b"\n")?;
    }
    Ok(())
}

/// The power a study is usually planned for, drawn on every panel.
pub const TARGET_POWER: f64 = 0.8;

/// Power against cohort size for every test of the table: a panel per group and comparison
/// (target, control, target vs control; each comparison), a line per metric and test with a
/// marker at each size simulated, the axis over the sizes asked for, the target power drawn.
/// Lines that lie on each other (at power 1.0, say) still show: their markers are of different
/// shapes and sizes.
pub fn svg(lines: &[PowerLine], path: &Path) -> Result<(), WriteError> {
    let (folder, name) = crate::folder::output_place(path).map_err(WriteError::at(path))?;
    let mut panels: Vec<(String, String)> = Vec::new();
    for l in lines {
        let key = (l.group.clone(), l.comparison.clone());
        if !panels.contains(&key) {
            panels.push(key);
        }
    }
    let comparisons: Vec<&String> = {
        let mut c: Vec<&String> = panels.iter().map(|(_, c)| c).collect();
        c.dedup();
        c.sort();
        c.dedup();
        c
    };
    let cols = comparisons.len().max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    let (lo, hi) = lines.iter().fold((usize::MAX, 0), |(lo, hi), l| {
        (lo.min(l.per_group), hi.max(l.per_group))
    });
    let (lo, hi) = if lo > hi {
        (0.0, 1.0)
    } else {
        (lo as f64, hi as f64)
    };
    let pad = ((hi - lo) * 0.05).max(0.5);
    let size = (560 * cols as u32, 380 * rows as u32 + 40);
    crate::analysis::write_error::svg_file(&folder, &name, size, |root| {
        root.fill(&WHITE)?;
        let root = root.titled(
            &format!(
                "Power of each test against participants per group (target power {TARGET_POWER})"
            ),
            ("sans-serif", 20),
        )?;
        let areas = root.split_evenly((rows, cols));
        for ((group, comparison), area) in panels.iter().zip(areas.iter()) {
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{group} · {comparison}"), ("sans-serif", 15))
                .margin(10)
                .x_label_area_size(30)
                .y_label_area_size(40)
                .build_cartesian_2d((lo - pad)..(hi + pad), 0.0..1.05)?;
            chart
                .configure_mesh()
                .x_desc("participants per group")
                .y_desc("power")
                .draw()?;
            chart
                .draw_series(LineSeries::new(
                    [(lo - pad, TARGET_POWER), (hi + pad, TARGET_POWER)],
                    BLACK.mix(0.6).stroke_width(1),
                ))?
                .label(format!("power {TARGET_POWER}"))
                .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLACK.mix(0.6)));
            let mut series: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
            for l in lines
                .iter()
                .filter(|l| &l.group == group && &l.comparison == comparison)
            {
                let name = format!("{} {}", l.metric, l.test.name());
                match series.iter_mut().find(|(n, _)| *n == name) {
                    Some((_, pts)) => pts.push((l.per_group as f64, l.power)),
                    None => series.push((name, vec![(l.per_group as f64, l.power)])),
                }
            }
            let count = series.len();
            for (k, (name, pts)) in series.into_iter().enumerate() {
                let colour = Palette99::pick(k).to_rgba();
                // Drawn largest first, so that markers on top of each other stay visible.
                let r = 3 + 2 * (count - 1 - k) as i32;
                chart
                    .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))?
                    .label(name)
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2))
                    });
                chart.draw_series(pts.into_iter().map(move |p| {
                    let style = if k % 2 == 0 {
                        colour.filled()
                    } else {
                        colour.stroke_width(2)
                    };
                    Circle::new(p, r, style)
                }))?;
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()?;
        }
        Ok(())
    })
}
