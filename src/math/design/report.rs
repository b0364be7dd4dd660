//! The design report: the searched set, how it compares with random sets drawn as the paper
//! draws P1, and a Monte-Carlo check of what the amplification means for the learnt policy.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

use super::{Effort, NothingFits, Objective, StateBox, amplification, search};
use crate::math::quantile::{median, quantile};
use crate::math::rollout::random_starts;
use crate::math::{self, Action, Pair, Skill, State};

/// Random sets the designed one is compared with.
const RANDOM_SETS: usize = 1000;
/// The reward noise of the Monte-Carlo check, and its trials per level.
const NOISE_SIGMAS: [f64; 3] = [2.0, 5.0, 10.0];
const NOISE_TRIALS: usize = 200;
/// Evaluation starts of the Monte-Carlo check.
const CHECK_STARTS: usize = 100;

/// What to design.
#[derive(Debug, Clone, Copy)]
pub struct Request<'a> {
    /// The skill.
    pub skill: &'a Skill,
    /// Pairs per set.
    pub pairs: usize,
    /// What to minimise.
    pub objective: Objective,
    /// Where states may lie.
    pub states: &'a StateBox,
    /// The slider's bottom: no pair may need a reward below it.
    pub min_reward: f64,
    /// Seed of the search, the random sets and the check.
    pub seed: u64,
}

/// The designed set and what it is worth. Non-finite amplifications (a singular set) are
/// written as JSON `null`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    /// What was minimised.
    pub objective: Objective,
    /// The pairs.
    pub pairs: Vec<DesignedPair>,
    /// Their amplification into the parameters.
    #[serde(rename = "S")]
    pub s: f64,
    /// Their amplification into the gain.
    #[serde(rename = "S_K")]
    pub s_k: f64,
    /// The same of random P1-style sets.
    pub random: RandomSets,
    /// The learnt policy's ARMSE from noisy ideal rewards, designed vs random sets.
    pub noise: Vec<NoiseCheck>,
}

/// One designed pair, mm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DesignedPair {
    /// The state.
    pub state: [f64; 2],
    /// The action.
    pub action: [f64; 2],
}

/// Amplifications of random sets.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[allow(non_snake_case)] // the JSON's names are the paper's symbols
pub struct RandomSets {
    /// Median `S`.
    pub S_median: f64,
    /// 5th percentile of `S`: the designed set should beat nearly every random one.
    pub S_p05: f64,
    /// Median `S_K`.
    pub S_K_median: f64,
}

/// Mean ARMSE at one noise level.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NoiseCheck {
    /// The reward noise's standard deviation.
    pub sigma: f64,
    /// With the designed pairs, mm.
    pub armse_designed: f64,
    /// With random P1-style pairs, mm.
    pub armse_random: f64,
}

impl DesignReport {
    /// The designed pairs as the learner takes them.
    pub fn pair_set(&self) -> Vec<(State, Action)> {
        self.pairs
            .iter()
            .map(|p| (State::from(p.state), Action::from(p.action)))
            .collect()
    }
}

/// Searches the set, then compares it with random sets and checks it by Monte Carlo.
pub fn report(req: Request) -> Result<DesignReport, NothingFits> {
    let skill = req.skill;
    let mut rng = ChaCha8Rng::seed_from_u64(req.seed);
    let best = search(
        skill,
        req.pairs,
        req.objective,
        req.states,
        req.min_reward,
        &mut rng,
        Effort::default(),
    )?;
    let n = req.pairs;
    let (s_random, s_k_random): (Vec<f64>, Vec<f64>) = (0..RANDOM_SETS)
        .map(|_| amplification(skill, &p1_like(n, &mut rng)))
        .unzip();
    let starts = random_starts(
        &mut ChaCha8Rng::seed_from_u64(req.seed ^ 0xa11),
        CHECK_STARTS,
    );
    let noise = NOISE_SIGMAS
        .iter()
        .map(|&sigma| {
            let designed = best.pairs.clone();
            let mut check = |sets: &mut dyn FnMut(&mut ChaCha8Rng) -> Vec<(State, Action)>| {
                noisy_armse(skill, sets, sigma, &mut rng, &starts)
            };
            NoiseCheck {
                sigma,
                armse_designed: check(&mut |_| designed.clone()),
                armse_random: check(&mut |rng| p1_like(n, rng)),
            }
        })
        .collect();
    Ok(DesignReport {
        objective: req.objective,
        pairs: best
            .pairs
            .iter()
            .map(|(x, u)| DesignedPair {
                state: [x.x, x.y],
                action: [u.x, u.y],
            })
            .collect(),
        s: best.s,
        s_k: best.s_k,
        random: RandomSets {
            S_median: median(&s_random),
            S_p05: quantile(&s_random, 0.05),
            S_K_median: median(&s_k_random),
        },
        noise,
    })
}

/// A random set drawn as the paper draws P1: states and actions uniform in ±35 mm.
fn p1_like(n: usize, rng: &mut ChaCha8Rng) -> Vec<(State, Action)> {
    (0..n)
        .map(|_| {
            let mut c = || rng.random_range(-35.0..=35.0);
            (State::new(c(), c()), Action::new(c(), c()))
        })
        .collect()
}

/// Mean ARMSE of the policy learnt from ideal rewards plus Gaussian noise σ.
fn noisy_armse(
    skill: &Skill,
    sets: &mut dyn FnMut(&mut ChaCha8Rng) -> Vec<(State, Action)>,
    sigma: f64,
    rng: &mut ChaCha8Rng,
    starts: &[State],
) -> f64 {
    let noise = Normal::new(0.0, sigma).expect("σ > 0");
    let mut total = 0.0;
    for _ in 0..NOISE_TRIALS {
        let pairs: Vec<Pair> = sets(rng)
            .into_iter()
            .map(|(state, action)| Pair {
                state,
                action,
                reward: skill.reward(state, action) + noise.sample(rng),
            })
            .collect();
        let learnt = math::learn(skill, &pairs);
        total += math::evaluate(skill, &[], &learnt.policy, starts)
            .scores
            .armse;
    }
    total / NOISE_TRIALS as f64
}
