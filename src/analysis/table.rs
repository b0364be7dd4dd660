//! The results table in the paper's terms: per group, comparison and metric, the values before
//! and after, medians and quartiles, the reduction of the median, and the tests — Wilcoxon per
//! participant, Wilcoxon pooled over demos for ADE, and Mann–Whitney between the groups.

use serde::Serialize;

use super::cohort::{Cohort, Comparison, Participant, PhaseData};
use super::stats::{Method, TestResult, mann_whitney_u, median, quantile, wilcoxon};
use crate::study::Group;

/// A metric the table compares, written `ade`, `armse`, `atr` or `regret`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Metric {
    /// Absolute demonstration error.
    Ade,
    /// Average RMS error of the learnt trajectories.
    Armse,
    /// Average total reward of the learnt policy.
    Atr,
    /// The ideal policy's ATR minus the learnt one's.
    Regret,
}

impl Metric {
    /// Every metric, in the table's order.
    pub const ALL: [Metric; 4] = [Metric::Ade, Metric::Armse, Metric::Atr, Metric::Regret];

    /// As written in files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Metric::Ade => "ade",
            Metric::Armse => "armse",
            Metric::Atr => "atr",
            Metric::Regret => "regret",
        }
    }

    /// Its value in a phase.
    pub fn of(self, p: &PhaseData) -> f64 {
        match self {
            Metric::Ade => p.scores.ade,
            Metric::Armse => p.scores.armse,
            Metric::Atr => p.scores.atr,
            Metric::Regret => p.scores.regret,
        }
    }
}

impl std::fmt::Display for Metric {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The test of a line, written `wilcoxon`, `wilcoxon_pooled_demos` or `mannwhitneyu` (scipy's
/// names).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum Test {
    /// Wilcoxon signed-rank, one value per participant before and after.
    #[serde(rename = "wilcoxon")]
    Wilcoxon,
    /// Wilcoxon signed-rank over every participant's per-pair errors, paired by pair (ADE).
    #[serde(rename = "wilcoxon_pooled_demos")]
    WilcoxonPooledDemos,
    /// Mann–Whitney U between the two groups' changes.
    #[serde(rename = "mannwhitneyu")]
    MannWhitneyU,
}

impl Test {
    /// As written in files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Test::Wilcoxon => "wilcoxon",
            Test::WilcoxonPooledDemos => "wilcoxon_pooled_demos",
            Test::MannWhitneyU => "mannwhitneyu",
        }
    }

    /// Whether it compares two groups (rather than before and after within one).
    pub fn between_groups(self) -> bool {
        self == Test::MannWhitneyU
    }
}

impl std::fmt::Display for Test {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One line of the table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Line {
    /// `target`, `control`, or `target vs control`.
    pub group: String,
    /// `h1: P1 → P9 (S1)`.
    pub comparison: String,
    /// The metric's name (`ade`, `armse`, `atr`, `regret`), or a belief's (`w_s toward ideal`).
    pub metric: String,
    /// The test.
    pub test: Test,
    /// Sample size (pairs of values; for Mann–Whitney both groups together).
    pub n: usize,
    /// Values before (for Mann–Whitney: the target group's changes, after − before).
    pub before: Vec<f64>,
    /// Values after (for Mann–Whitney: the control group's changes).
    pub after: Vec<f64>,
    /// Median before.
    pub median_before: Option<f64>,
    /// Median after.
    pub median_after: Option<f64>,
    /// First and third quartiles before.
    pub quartiles_before: Option<[f64; 2]>,
    /// First and third quartiles after.
    pub quartiles_after: Option<[f64; 2]>,
    /// `(median_before − median_after) / |median_before| · 100`; for ATR (a reward) a negative
    /// reduction is an improvement.
    pub reduction_pct: Option<f64>,
    /// scipy's statistic.
    pub statistic: Option<f64>,
    /// Two-sided p.
    pub p: Option<f64>,
    /// How p was computed.
    pub method: Option<Method>,
    /// ARMSE, ATR and regret lines: how many of the phases behind them the learner did not
    /// settle on (LSPI at its iteration cap), where their values are wherever it stopped.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unconverged: Option<Unconverged>,
}

/// Phases behind a line whose learner did not settle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Unconverged {
    /// Of the phases before.
    pub before: usize,
    /// Of the phases after.
    pub after: usize,
    /// Phases on each side.
    pub of: usize,
}

impl Metric {
    /// Whether the metric measures the learnt policy (ARMSE, ATR, regret), rather than the
    /// answers (ADE): only those depend on whether the learner settled.
    pub fn of_the_policy(self) -> bool {
        self != Metric::Ade
    }
}

/// How many of the people's phases `before` and `after` the learner did not settle on.
fn unconverged(people: &[&Participant], c: &Comparison) -> Unconverged {
    let count = |phase: &str| people.iter().filter(|p| !p.phases[phase].converged).count();
    Unconverged {
        before: count(&c.before),
        after: count(&c.after),
        of: people.len(),
    }
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

fn line(
    group: &str,
    c: &Comparison,
    metric: Metric,
    test: Test,
    before: Vec<f64>,
    after: Vec<f64>,
    result: Option<TestResult>,
) -> Line {
    let summary = |v: &[f64]| (!v.is_empty()).then(|| [quantile(v, 0.25), quantile(v, 0.75)]);
    let (mb, ma) = (finite(median(&before)), finite(median(&after)));
    let reduction = match (mb, ma) {
        (Some(b), Some(a)) if b != 0.0 && !test.between_groups() => Some((b - a) / b.abs() * 100.0),
        _ => None,
    };
    Line {
        group: group.into(),
        comparison: c.label(),
        metric: metric.name().into(),
        test,
        n: if test.between_groups() {
            before.len() + after.len()
        } else {
            before.len()
        },
        quartiles_before: summary(&before),
        quartiles_after: summary(&after),
        median_before: mb,
        median_after: ma,
        reduction_pct: reduction,
        statistic: result.and_then(|r| finite(r.statistic)),
        p: result.and_then(|r| finite(r.p)),
        method: result.map(|r| r.method),
        before,
        after,
        unconverged: None,
    }
}

/// The whole table for a cohort.
pub fn table(cohort: &Cohort) -> Vec<Line> {
    let mut lines = Vec::new();
    let in_group = |g: Group| -> Vec<&Participant> {
        cohort
            .participants
            .iter()
            .filter(|p| p.group == g)
            .collect()
    };
    for c in &cohort.comparisons {
        for m in Metric::ALL {
            let mut changes: Vec<Vec<f64>> = Vec::new();
            for g in Group::ALL {
                let people = in_group(g);
                let before: Vec<f64> = people.iter().map(|p| m.of(&p.phases[&c.before])).collect();
                let after: Vec<f64> = people.iter().map(|p| m.of(&p.phases[&c.after])).collect();
                changes.push(after.iter().zip(&before).map(|(a, b)| a - b).collect());
                let result = wilcoxon(&before, &after);
                let mut l = line(g.name(), c, m, Test::Wilcoxon, before, after, result);
                l.unconverged = m.of_the_policy().then(|| unconverged(&people, c));
                lines.push(l);
                if m == Metric::Ade {
                    // Each participant's 8 per-pair errors before and after, paired by pair.
                    let pooled = |phase: &str| -> Vec<f64> {
                        people
                            .iter()
                            .flat_map(|p| p.phases[phase].errors.clone())
                            .collect()
                    };
                    let (b, a) = (pooled(&c.before), pooled(&c.after));
                    let result = if b.len() == a.len() {
                        wilcoxon(&b, &a)
                    } else {
                        None
                    };
                    lines.push(line(
                        g.name(),
                        c,
                        m,
                        Test::WilcoxonPooledDemos,
                        b,
                        a,
                        result,
                    ));
                }
            }
            let result = mann_whitney_u(&changes[0], &changes[1]);
            let control = changes.pop().unwrap_or_default();
            let target = changes.pop().unwrap_or_default();
            let mut l = line(
                "target vs control",
                c,
                m,
                Test::MannWhitneyU,
                target,
                control,
                result,
            );
            let everyone: Vec<&Participant> = cohort.participants.iter().collect();
            l.unconverged = m.of_the_policy().then(|| unconverged(&everyone, c));
            lines.push(l);
        }
    }
    lines
}

/// Every participant's value of a group's metric at a phase (for the plots).
pub fn values(cohort: &Cohort, group: Group, phase: &str, m: Metric) -> Vec<f64> {
    cohort
        .participants
        .iter()
        .filter(|p| p.group == group)
        .filter_map(|p| p.phases.get(phase).map(|d| m.of(d)))
        .collect()
}
