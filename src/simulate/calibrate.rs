//! Fitting the simulated teachers to published results (`rewardlab calibrate`): a simulated
//! method of moments. A population is measured by simulating cohorts of the study's size (the
//! same cohort seeds for every population: common random numbers) through the engine and the
//! analysis, and scored by how far the cohorts' median changes, their share of significant tests
//! and Fig. 7's crossovers are from the targets; argmin's Nelder–Mead moves the population's
//! [`knobs`] to lower the score (docs/simulation.md, "Calibrating the teachers").

pub(crate) mod knobs;
pub(crate) mod report;
pub(crate) mod targets;

use std::sync::Mutex;

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::teacher::Population;
use crate::analysis::{cohort, horizon, table};
use crate::math::RewardLearner;
use crate::math::quantile::quantile;
use crate::study::Protocol;
use targets::Targets;

/// What one simulated cohort gave for every target, in the targets' order.
#[derive(Debug, Clone, PartialEq)]
pub struct CohortFigures {
    /// Per change target: the median change in percent (`None` where the median before is 0)
    /// and p (`None` where the test could not run).
    pub changes: Vec<(Option<f64>, Option<f64>)>,
    /// Per crossover target: the first horizon from which the reward-taught policies' mean ARMSE
    /// is below the action-taught ones' (`rewards_lower_from`).
    pub crossovers: Vec<Option<usize>>,
    /// Per crossover target: the cohort's Fig. 7 curves, taught by rewards and by actions.
    pub horizons: Vec<Option<(horizon::Curve, horizon::Curve)>>,
}

/// The two protocols a calibration simulates: the reward study, and the action study for
/// Fig. 7, both running the chosen reward learner.
pub struct Study {
    /// The reward-teaching protocol.
    pub rewards: Protocol,
    /// The action-teaching protocol.
    pub actions: Protocol,
}

impl Study {
    /// The built-in protocols, the reward phases learnt with `learner`.
    pub fn built_in(learner: RewardLearner) -> Study {
        let load = |name: &str| Protocol::load(name).expect("a built-in protocol");
        let mut rewards = load("rewards");
        rewards.file.learner = learner;
        Study {
            rewards,
            actions: load("actions"),
        }
    }
}

/// The targets' figures in one simulated cohort of `seed`.
pub fn cohort_figures(
    study: &Study,
    targets: &Targets,
    population: Population,
    seed: u64,
) -> CohortFigures {
    let rewards = cohort::from_records(
        super::cohort_serially(&study.rewards, population, targets.per_group, seed),
        &study.rewards,
    );
    let lines = table::table(&rewards);
    let changes = targets
        .changes
        .iter()
        .map(|t| {
            let line = lines.iter().find(|l| {
                l.group == t.group
                    && l.comparison.split(':').next() == Some(t.comparison.as_str())
                    && l.metric == t.metric
                    && l.test == t.test.test()
            });
            line.map_or((None, None), |l| (l.reduction_pct.map(|r| -r), l.p))
        })
        .collect();
    let (crossovers, horizons) = if targets.crossovers.is_empty() {
        (Vec::new(), Vec::new())
    } else {
        let actions = cohort::from_records(
            super::cohort_serially(&study.actions, population, targets.per_group, seed),
            &study.actions,
        );
        let theirs = horizon::curves(&actions, &study.actions);
        let ours = horizon::curves(&rewards, &study.rewards);
        let pairs: Vec<_> = targets
            .crossovers
            .iter()
            .map(|t| {
                let curve = |c: &[horizon::Curve]| c.iter().find(|c| c.skill == t.skill).cloned();
                Some((curve(&ours)?, curve(&theirs)?))
            })
            .collect();
        let at = pairs
            .iter()
            .map(|p| {
                let (ours, theirs) = p.as_ref()?;
                rewards_lower_from(&ours.armse_mean, &theirs.armse_mean)
            })
            .collect();
        (at, pairs)
    };
    CohortFigures {
        changes,
        crossovers,
        horizons,
    }
}

/// The first horizon (1-based) from which the reward-taught curve is the lower one: 1 when it
/// starts lower, else where the order first changes, `None` when it never does.
pub fn rewards_lower_from(rewards: &[f64], actions: &[f64]) -> Option<usize> {
    match rewards.first()?.partial_cmp(actions.first()?)? {
        std::cmp::Ordering::Less => Some(1),
        _ => horizon::crossover(rewards, actions),
    }
}

/// The cohort seeds of a calibration: `count` drawn from `seed`.
pub fn cohort_seeds(seed: u64, count: usize) -> Vec<u64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count).map(|_| rng.random()).collect()
}

/// Every cohort's figures, both cores at work.
pub fn measure(
    study: &Study,
    targets: &Targets,
    population: Population,
    seeds: &[u64],
) -> Vec<CohortFigures> {
    crate::parallel::map(seeds, |_, &s| cohort_figures(study, targets, population, s))
}

/// The horizon a crossover that never happens within those compared is counted at: four times
/// the longest, outside a factor of 2 of every target, so that never crossing cannot pass for
/// a late crossing.
pub(crate) const NEVER: f64 = (4 * horizon::MAX_HORIZON) as f64;

/// How far a median change may be from the target's and count as its magnitude, in
/// percentage points.
pub const MAGNITUDE_BAND: f64 = 15.0;

/// Whether a cohort's crossover `t` is within a factor of 2 of the target's `want`.
pub fn within_factor_2(t: Option<usize>, want: usize) -> bool {
    t.is_some_and(|t| 2 * t >= want && t <= 2 * want)
}

/// How far the cohorts are from the targets (0 when every cohort matches every target):
/// per change target, the median change's distance in units of twice the magnitude band (so a
/// change at the band's edge costs a quarter), squared, plus the share of cohorts whose
/// significance differs from the target's, squared; per crossover, the median horizon's ratio
/// to the target's in factors of 2 (`log₂`), squared, plus the share of cohorts not within a
/// factor of 2 of it, squared.
pub fn loss(targets: &Targets, figures: &[CohortFigures]) -> f64 {
    let mut total = 0.0;
    for (i, t) in targets.changes.iter().enumerate() {
        let changes: Vec<f64> = figures.iter().filter_map(|f| f.changes[i].0).collect();
        if let Some(want) = t.change_pct {
            // A cohort without a change (median before 0) counts as no change.
            let got = if changes.is_empty() {
                0.0
            } else {
                quantile(&changes, 0.5)
            };
            total += ((got - want) / (2.0 * MAGNITUDE_BAND)).powi(2);
        }
        let significant = figures
            .iter()
            .filter(|f| f.changes[i].1.is_some_and(|p| p < targets.alpha))
            .count() as f64
            / figures.len().max(1) as f64;
        total += (significant - f64::from(u8::from(t.significant))).powi(2);
    }
    for (i, t) in targets.crossovers.iter().enumerate() {
        let at: Vec<f64> = figures
            .iter()
            .map(|f| f.crossovers[i].map_or(NEVER, |t| t as f64))
            .collect();
        total += ((quantile(&at, 0.5) / t.t as f64).ln() / std::f64::consts::LN_2).powi(2);
        let outside = figures
            .iter()
            .filter(|f| !within_factor_2(f.crossovers[i], t.t))
            .count() as f64
            / figures.len().max(1) as f64;
        total += outside.powi(2);
    }
    total
}

/// What a calibration found.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The best population evaluated.
    pub population: Population,
    /// Its loss.
    pub loss: f64,
    /// The starting population's loss.
    pub start_loss: f64,
    /// Populations evaluated.
    pub evaluations: usize,
    /// How the particle swarm ended, as argmin says (the budget's share reached, usually).
    pub global_end: SearchEnd,
    /// How Nelder–Mead ended (converged, or the budget reached).
    pub polish_end: SearchEnd,
}

/// How one of a fit's searches ended.
#[derive(Debug, Clone, PartialEq)]
pub enum SearchEnd {
    /// It ran and stopped for this reason.
    Ended(argmin::core::TerminationStatus),
    /// argmin refused to run it (its error's words).
    Failed(String),
}

impl std::fmt::Display for SearchEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        use argmin::core::TerminationStatus;
        match self {
            SearchEnd::Ended(TerminationStatus::Terminated(reason)) => {
                write!(f, "{}", reason.text())
            }
            SearchEnd::Ended(TerminationStatus::NotTerminated) => write!(f, "not terminated"),
            SearchEnd::Failed(why) => write!(f, "failed: {why}"),
        }
    }
}

/// How an argmin run ended.
fn search_end<O, S: argmin::core::State>(
    run: Result<argmin::core::OptimizationResult<O, impl argmin::core::Solver<O, S>, S>, Error>,
) -> SearchEnd {
    match run {
        Ok(result) => SearchEnd::Ended(result.state().get_termination_status().clone()),
        Err(e) => SearchEnd::Failed(e.to_string()),
    }
}

/// The best point evaluated so far: its loss, vector and population.
type Best = Option<(f64, Vec<f64>, Population)>;

/// The cost the optimisers see, keeping the best population evaluated, within a budget.
struct Objective<'a> {
    study: &'a Study,
    targets: &'a Targets,
    base: Population,
    seeds: &'a [u64],
    /// Evaluations this objective may still make.
    budget: usize,
    /// Populations evaluated (across every objective of a fit), and the best.
    best: &'a Mutex<(usize, Best)>,
    done: &'a (dyn Fn() + Sync),
}

impl CostFunction for Objective<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, v: &Vec<f64>) -> Result<f64, Error> {
        // Past the budget every point is the worst (argmin's solvers cannot be stopped by an
        // error), so a solver only shrinks or circles, at no cost, until its iterations end.
        if self.best.lock().expect("no panic").0 >= self.budget {
            return Ok(f64::INFINITY);
        }
        let population = knobs::to_population(v, &self.base);
        let l = loss(
            self.targets,
            &measure(self.study, self.targets, population, self.seeds),
        );
        let mut best = self.best.lock().expect("no panic");
        best.0 += 1;
        if best.1.as_ref().is_none_or(|(b, ..)| l < *b) {
            best.1 = Some((l, v.clone(), population));
        }
        (self.done)();
        Ok(l)
    }
}

/// Particles of the global search.
const PARTICLES: usize = 20;
/// Share of the budget the global search spends before Nelder–Mead polishes its best.
const GLOBAL_SHARE: f64 = 0.6;
/// The global search's box, in the knobs' logit units: 2 % to 98 % of each range.
const LOGIT_BOX: f64 = 4.0;

/// Fits `start`'s knobs to the targets on `cohorts` cohorts from `seed`, evaluating at most
/// `evaluations` populations (`start` first), calling `done` after each: a particle swarm over
/// the knobs' ranges (argmin's, seeded from `seed`), then Nelder–Mead from the best point found.
/// The answer is the best population evaluated, whichever found it.
pub fn fit(
    study: &Study,
    targets: &Targets,
    start: Population,
    cohorts: usize,
    evaluations: usize,
    seed: u64,
    done: &(dyn Fn() + Sync),
) -> Fit {
    let seeds = cohort_seeds(seed, cohorts);
    let best = Mutex::new((0, None));
    let budget = evaluations.max(1);
    let objective = |budget: usize| Objective {
        study,
        targets,
        base: start,
        seeds: &seeds,
        budget,
        best: &best,
        done,
    };
    let x0 = knobs::to_vector(&start);
    // The start itself, not its vector: a knob at its range's edge comes back from the vector
    // a little inside it, and a fit that finds nothing better must answer the start unchanged.
    let start_loss = loss(targets, &measure(study, targets, start, &seeds));
    *best.lock().expect("no panic") = (1, Some((start_loss, x0.clone(), start)));
    done();
    let global = ((budget as f64 * GLOBAL_SHARE) as usize).max(1);
    let d = x0.len();
    let swarm = ParticleSwarm::new((vec![-LOGIT_BOX; d], vec![LOGIT_BOX; d]), PARTICLES)
        .with_rng_generator(ChaCha8Rng::seed_from_u64(seed));
    // The cost never fails; the run's answer is kept in `best`, and how it ended is reported.
    let global_end = search_end(
        Executor::new(objective(global), swarm)
            .configure(|state| state.max_iters((global / PARTICLES + 1) as u64))
            .run(),
    );
    let from = best
        .lock()
        .expect("no panic")
        .1
        .clone()
        .map_or(x0, |(_, v, _)| v);
    // The first simplex: the best point, and a step of 1 (logit units: a fifth or so of a knob's
    // range near its middle) along each knob.
    let simplex: Vec<Vec<f64>> = std::iter::once(from.clone())
        .chain((0..d).map(|i| {
            let mut x = from.clone();
            x[i] += 1.0;
            x
        }))
        .collect();
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-9)
        .expect("a positive tolerance");
    let polish_end = search_end(
        Executor::new(objective(budget), solver)
            .configure(|state| state.max_iters(budget as u64))
            .run(),
    );
    let (evaluated, best) = best.into_inner().expect("no panic");
    let (loss, _, population) = best.expect("the start was evaluated");
    Fit {
        population,
        loss,
        start_loss,
        evaluations: evaluated,
        global_end,
        polish_end,
    }
}

#[cfg(test)]
mod tests;
