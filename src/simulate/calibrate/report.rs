//! What a calibrated population gives against each target, over fresh cohorts: the paper's
//! value beside the simulated median and 90 % interval, and whether it is matched
//! (docs/simulation.md, "Calibrating the teachers").

use serde::Serialize;

use super::CohortFigures;
use super::targets::Targets;
use crate::analysis::{Crossover, Curve, compare_horizons, pool_horizons};
use crate::math::quantile::quantile;

/// One change target against the cohorts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChangeRow {
    /// `target · h1 · armse (wilcoxon)`.
    pub label: String,
    /// The target's change, where it gives one.
    pub paper_change_pct: Option<f64>,
    /// Whether the target's test was significant.
    pub paper_significant: bool,
    /// The target's p, where it gives one.
    pub paper_p: Option<f64>,
    /// The cohorts' median change, and its 5 % and 95 % quantiles.
    pub change_pct: Option<[f64; 3]>,
    /// Share of the cohorts whose test was significant.
    pub share_significant: f64,
    /// The change goes the target's way (where it gives one) and the test is significant in
    /// most cohorts exactly where the target's was.
    pub matched: bool,
    /// Where the target gives a change: whether the cohorts' median is within
    /// [`MAGNITUDE_BAND`](super::MAGNITUDE_BAND) percentage points of it.
    pub within_band: Option<bool>,
}

/// One crossover target against the cohorts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrossoverRow {
    /// The skill.
    pub skill: String,
    /// The target's horizon.
    pub paper_t: usize,
    /// The cohorts' median horizon and its 5 % and 95 % quantiles (a crossover that never
    /// happens counts as 1,600); `None` when no cohort crosses.
    pub t: Option<[f64; 3]>,
    /// Share of the cohorts whose curves cross at all.
    pub share_crossing: f64,
    /// Share of the cohorts whose crossover is within a factor of 2 of the target's.
    pub share_within_factor_2: f64,
    /// Most cohorts' crossovers are within a factor of 2 of the target's.
    pub matched: bool,
}

/// The whole comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The targets' name.
    pub targets: String,
    /// Cohorts behind every figure.
    pub cohorts: usize,
    /// The change targets.
    pub changes: Vec<ChangeRow>,
    /// The crossover targets.
    pub crossovers: Vec<CrossoverRow>,
    /// Fig. 7 of the population: per crossover skill, the reward-taught then the action-taught
    /// curve, every cohort's guided participants pooled (mean and s.d. over them).
    pub horizons: Vec<Curve>,
}

/// The horizons the report's text gives Fig. 7's curves at.
pub const SHOWN_HORIZONS: [usize; 9] = [2, 5, 10, 20, 50, 100, 200, 280, 400];

impl Report {
    /// The report of `figures`, one per cohort.
    pub fn new(targets: &Targets, figures: &[CohortFigures]) -> Report {
        let spread = |v: &[f64]| {
            (!v.is_empty()).then(|| [quantile(v, 0.5), quantile(v, 0.05), quantile(v, 0.95)])
        };
        let n = figures.len().max(1) as f64;
        let changes = targets
            .changes
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let values: Vec<f64> = figures.iter().filter_map(|f| f.changes[i].0).collect();
                let change_pct = spread(&values);
                let share_significant = figures
                    .iter()
                    .filter(|f| f.changes[i].1.is_some_and(|p| p < targets.alpha))
                    .count() as f64
                    / n;
                let direction = match (t.change_pct, change_pct) {
                    (Some(want), Some([got, ..])) => want.signum() == got.signum(),
                    (Some(_), None) => false,
                    (None, _) => true,
                };
                ChangeRow {
                    label: t.label(),
                    paper_change_pct: t.change_pct,
                    paper_significant: t.significant,
                    paper_p: t.p,
                    change_pct,
                    share_significant,
                    matched: direction && (share_significant > 0.5) == t.significant,
                    within_band: t.change_pct.map(|want| {
                        change_pct
                            .is_some_and(|[got, ..]| (got - want).abs() <= super::MAGNITUDE_BAND)
                    }),
                }
            })
            .collect();
        let crossovers = targets
            .crossovers
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let at: Vec<Option<usize>> = figures.iter().map(|f| f.crossovers[i]).collect();
                let crossing = at.iter().flatten().count();
                let all: Vec<f64> = at
                    .iter()
                    .map(|x| x.map_or(super::NEVER, |t| t as f64))
                    .collect();
                let t_spread = (crossing > 0).then(|| spread(&all)).flatten();
                let within = at
                    .iter()
                    .filter(|&&x| super::within_factor_2(x, t.t))
                    .count() as f64
                    / n;
                CrossoverRow {
                    skill: t.skill.clone(),
                    paper_t: t.t,
                    matched: within > 0.5,
                    t: t_spread,
                    share_crossing: crossing as f64 / n,
                    share_within_factor_2: within,
                }
            })
            .collect();
        let horizons = (0..targets.crossovers.len())
            .flat_map(|i| {
                let pairs: Vec<&(Curve, Curve)> = figures
                    .iter()
                    .filter_map(|f| f.horizons[i].as_ref())
                    .collect();
                let ours: Vec<&Curve> = pairs.iter().map(|p| &p.0).collect();
                let theirs: Vec<&Curve> = pairs.iter().map(|p| &p.1).collect();
                // Both modes or neither, so that the curves always come in (rewards, actions)
                // pairs.
                match (pool_horizons(&ours), pool_horizons(&theirs)) {
                    (Some(a), Some(b)) => vec![a, b],
                    _ => Vec::new(),
                }
            })
            .collect();
        Report {
            targets: targets.name.clone(),
            cohorts: figures.len(),
            changes,
            crossovers,
            horizons,
        }
    }

    /// Where the pooled curves of each skill cross (for the figure's caption).
    pub fn horizon_crossovers(&self) -> Vec<Crossover> {
        let (ours, theirs): (Vec<Curve>, Vec<Curve>) = self
            .horizons
            .chunks_exact(2)
            .map(|c| (c[0].clone(), c[1].clone()))
            .unzip();
        compare_horizons(&ours, &theirs)
    }

    /// The targets the population does not match.
    pub fn unmatched(&self) -> Vec<String> {
        self.changes
            .iter()
            .filter(|r| !r.matched)
            .map(|r| r.label.clone())
            .chain(
                self.crossovers
                    .iter()
                    .filter(|r| !r.matched)
                    .map(|r| format!("Fig. 7 crossover ({})", r.skill)),
            )
            .collect()
    }

    /// The report as text within 80 columns.
    pub fn text(&self) -> String {
        let pct = |v: f64| format!("{v:+.0} %").replace('-', "−");
        let num = |v: f64| format!("{v:+.0}").replace('-', "−");
        let verdict = |m: bool| if m { "matched" } else { "NOT matched" };
        let band = |b: Option<bool>| match b {
            Some(true) => ", in band",
            Some(false) => ", off band",
            None => "",
        };
        let mut out = format!(
            "{} targets against {} simulated cohorts (band: a median within {} points)\n    {:<18}{:<24}{:<10}\n",
            self.targets,
            self.cohorts,
            super::MAGNITUDE_BAND,
            "paper",
            "median [5 %, 95 %]",
            "p < α in"
        );
        for r in &self.changes {
            let paper = format!(
                "{}, {}",
                r.paper_change_pct.map_or("—".into(), pct),
                if r.paper_significant { "sig." } else { "n.s." }
            );
            let sim = r.change_pct.map_or("—".into(), |[m, lo, hi]| {
                format!("{} [{}, {}]", pct(m), num(lo), num(hi))
            });
            out += &format!(
                "{}\n    {paper:<18}{sim:<24}{:<10}{}{}\n",
                r.label,
                format!("{:.0} %", 100.0 * r.share_significant),
                verdict(r.matched),
                band(r.within_band)
            );
        }
        for r in &self.crossovers {
            let t = |v: f64| {
                if v >= super::NEVER {
                    "never".to_string()
                } else {
                    format!("{v:.0}")
                }
            };
            let sim = r.t.map_or("never".into(), |[m, lo, hi]| {
                format!("t {} [{}, {}]", t(m), t(lo), t(hi))
            });
            out += &format!(
                "Fig. 7 crossover ({}), rewards lower from; {:.0} % of cohorts cross, {:.0} % within ×2\n    {:<18}{sim:<34}{}\n",
                r.skill,
                100.0 * r.share_crossing,
                100.0 * r.share_within_factor_2,
                format!("t {}", r.paper_t),
                verdict(r.matched)
            );
        }
        if !self.horizons.is_empty() {
            out += "\nFig. 7: mean ARMSE (mm) after training, the cohorts' guided participants pooled\n";
            out += &format!("{:<16}", "T");
            for t in SHOWN_HORIZONS {
                out += &format!("{t:>7}");
            }
            out += "\n";
            for c in &self.horizons {
                out += &format!("{:<16}", format!("{} {}", c.skill, c.cohort));
                for t in SHOWN_HORIZONS {
                    out += &format!("{:>7.1}", c.armse_mean[t - 1]);
                }
                out += "\n";
            }
        }
        // The padded columns leave no trailing blanks.
        out.lines()
            .map(|l| l.trim_end().to_string() + "\n")
            .collect()
    }
}
