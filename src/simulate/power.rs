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

/// Power against cohort size for the per-participant and pooled tests of each group.
pub fn svg(lines: &[PowerLine], path: &Path) -> Result<(), WriteError> {
    let (folder, name) = crate::folder::output_place(path).map_err(WriteError::at(path))?;
    crate::analysis::write_error::svg_file(&folder, &name, (760, 480), |root| {
        root.fill(&WHITE)?;
        let max_n = lines.iter().map(|l| l.per_group).max().unwrap_or(1) as f64;
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Power of each test against participants per group",
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(34)
            .y_label_area_size(44)
            .build_cartesian_2d(0.0..max_n * 1.05, 0.0..1.0)?;
        chart
            .configure_mesh()
            .x_desc("participants per group")
            .y_desc("power")
            .draw()?;
        let mut series: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
        for l in lines.iter().filter(|l| {
            l.group != "target vs control" && (l.metric == "ade" || l.metric == "armse")
        }) {
            let name = format!(
                "{} {} {} {}",
                l.group,
                &l.comparison[..2],
                l.metric,
                if l.test == Test::Wilcoxon {
                    ""
                } else {
                    "pooled"
                }
            );
            series
                .entry(name)
                .or_default()
                .push((l.per_group as f64, l.power));
        }
        for (k, (name, pts)) in series.into_iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(pts, colour.stroke_width(2)))?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 16, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}
