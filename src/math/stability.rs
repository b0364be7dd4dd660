//! How far the learner's answer is a function of the rewards: the nudge experiment (every reward
//! of a set moved by 1e−9, the answer's ARMSE compared) and what the unsettled iterations do
//! (docs/learner.md, "When LSPI does not settle").

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::lspi::{self, Omega};
use super::rollout::random_starts;
use super::{Action, Pair, Skill, State, evaluate, learn};

/// The nudge added to every reward.
pub const NUDGE: f64 = 1e-9;
/// An ARMSE that moves by more than this (mm) under the nudge is an accident of rounding.
pub const MOVED_MM: f64 = 0.1;

/// What the experiment found over a number of random sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NudgeFigures {
    /// Sets tried.
    pub sets: usize,
    /// Sets whose ARMSE moved by more than [`MOVED_MM`].
    pub moved: usize,
    /// Sets on which plain LSPI reached its iteration cap (unnudged).
    pub unconverged: usize,
    /// Of the unconverged: an action axis's curvature (`ω₃` or `ω₄`) changed sign in the last
    /// half of the iterations, so the greedy policy jumped between a gain and the box's edge.
    pub curvature_flips: usize,
    /// Of the unconverged: the last policy saturates an axis (bang-bang ±50).
    pub saturated: usize,
}

impl NudgeFigures {
    /// The share of sets whose ARMSE moved, in percent.
    pub fn moved_pct(&self) -> f64 {
        100.0 * self.moved as f64 / self.sets.max(1) as f64
    }
    /// The share of sets plain LSPI did not settle on, in percent.
    pub fn unconverged_pct(&self) -> f64 {
        100.0 * self.unconverged as f64 / self.sets.max(1) as f64
    }
}

/// Eight pairs drawn as the paper draws P1 (states and actions uniform in ±35 mm), rewarded
/// with the ideal reward plus Gaussian noise σ.
pub fn noisy_set(skill: &Skill, sigma: f64, rng: &mut ChaCha8Rng) -> Vec<Pair> {
    let noise = Normal::new(0.0, sigma).expect("σ ≥ 0");
    (0..8)
        .map(|_| {
            let mut c = || rng.random_range(-35.0..=35.0);
            let (state, action) = (State::new(c(), c()), Action::new(c(), c()));
            Pair {
                state,
                action,
                reward: skill.reward(state, action) + noise.sample(rng),
            }
        })
        .collect()
}

/// The experiment on `sets` random sets of noise σ from `seed`, with `learner` (plain LSPI is
/// [`learn`]): each set learnt as given and with every reward nudged, ARMSE compared.
pub fn nudge(
    skill: &Skill,
    sigma: f64,
    sets: usize,
    seed: u64,
    learner: &dyn Fn(&Skill, &[Pair]) -> lspi::LspiResult,
) -> NudgeFigures {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let starts = random_starts(&mut ChaCha8Rng::seed_from_u64(seed ^ 0x57a), 100);
    let mut f = NudgeFigures {
        sets,
        ..NudgeFigures::default()
    };
    for _ in 0..sets {
        let pairs = noisy_set(skill, sigma, &mut rng);
        let (a, b) = (learner(skill, &pairs), learner(skill, &nudged(&pairs)));
        let armse = |r: &lspi::LspiResult| evaluate(skill, &[], &r.policy, &starts).scores.armse;
        if (armse(&a) - armse(&b)).abs() > MOVED_MM {
            f.moved += 1;
        }
        let plain = learn(skill, &pairs);
        if !plain.converged() {
            f.unconverged += 1;
            let trace = lspi::iterates(skill, &pairs);
            if curvature_flips(&trace[trace.len() / 2..]) {
                f.curvature_flips += 1;
            }
            if !plain.policy.concave() {
                f.saturated += 1;
            }
        }
    }
    f
}

/// The pairs with every reward moved by [`NUDGE`].
pub fn nudged(pairs: &[Pair]) -> Vec<Pair> {
    pairs
        .iter()
        .map(|p| Pair {
            reward: p.reward + NUDGE,
            ..*p
        })
        .collect()
}

/// Sets plain LSPI settled on within a range of iterations, and how many of them it settles on
/// the same answer (ARMSE within [`MOVED_MM`]) with every reward nudged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SettlingBucket {
    /// The first iteration of the range.
    pub first: usize,
    /// The last.
    pub last: usize,
    /// Sets that settled within it (unnudged).
    pub settled: usize,
    /// Of those, the sets that settle on the same answer nudged.
    pub same: usize,
}

/// The ranges [`settling`] counts in.
pub const SETTLING_RANGES: [(usize, usize); 5] = [(1, 10), (11, 20), (21, 30), (31, 50), (51, 100)];

/// When plain LSPI's settling is still a function of the rewards: on `sets` random sets of
/// noise σ from `seed`, by the iteration it settled at, how often the nudged set settles on the
/// same answer.
pub fn settling(skill: &Skill, sigma: f64, sets: usize, seed: u64) -> Vec<SettlingBucket> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let starts = random_starts(&mut ChaCha8Rng::seed_from_u64(seed ^ 0x57a), 100);
    let mut buckets: Vec<SettlingBucket> = SETTLING_RANGES
        .iter()
        .map(|&(first, last)| SettlingBucket {
            first,
            last,
            settled: 0,
            same: 0,
        })
        .collect();
    for _ in 0..sets {
        let pairs = noisy_set(skill, sigma, &mut rng);
        let a = learn(skill, &pairs);
        let Some(bucket) = buckets
            .iter_mut()
            .find(|b| a.converged() && (b.first..=b.last).contains(&a.iterations))
        else {
            continue;
        };
        let b = learn(skill, &nudged(&pairs));
        let armse = |r: &lspi::LspiResult| evaluate(skill, &[], &r.policy, &starts).scores.armse;
        bucket.settled += 1;
        if b.converged() && (armse(&a) - armse(&b)).abs() <= MOVED_MM {
            bucket.same += 1;
        }
    }
    buckets
}

/// Whether an action axis's curvature changes sign along the iterates.
fn curvature_flips(iterates: &[Omega]) -> bool {
    [2, 3].iter().any(|&i| {
        iterates
            .windows(2)
            .any(|w| (w[0][i] < 0.0) != (w[1][i] < 0.0))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::SkillParams;

    #[test]
    fn ideal_rewards_neither_move_nor_fail_to_settle() {
        let skill = SkillParams::S1.validate().unwrap();
        let f = nudge(&skill, 0.0, 20, 3, &learn);
        assert_eq!(f.unconverged, 0, "{f:?}");
        assert_eq!(f.moved, 0, "{f:?}");
    }

    #[test]
    fn ideal_sets_settle_early_and_the_same_nudged() {
        let skill = SkillParams::S1.validate().unwrap();
        let b = settling(&skill, 0.0, 30, 3);
        let settled: usize = b.iter().map(|b| b.settled).sum();
        assert_eq!(settled, 30, "{b:?}");
        assert_eq!(b[0].same, b[0].settled, "{b:?}");
        assert!(b[2..].iter().all(|b| b.settled == 0), "{b:?}");
    }

    #[test]
    fn a_sign_change_of_either_curvature_is_a_flip() {
        let mut a = Omega::zeros();
        a[2] = -1.0;
        a[3] = -1.0;
        let mut b = a;
        assert!(!curvature_flips(&[a, b]));
        b[3] = 0.5;
        assert!(curvature_flips(&[a, b]));
    }
}

#[cfg(test)]
mod learners {
    use super::*;
    use crate::math::{RewardLearner, SETTLED_BY, SkillParams, Termination, ideal_gain};

    fn skill(name: &str) -> Skill {
        SkillParams::preset(name).unwrap().validate().unwrap()
    }

    #[test]
    fn the_early_learner_is_plain_lspi_wherever_that_settles_early() {
        let s = skill("S1");
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (mut early, mut late) = (0, 0);
        for sigma in [0.0, 2.0, 5.0] {
            for _ in 0..300 {
                let pairs = noisy_set(&s, sigma, &mut rng);
                let plain = learn(&s, &pairs);
                let ours = RewardLearner::LspiEarly.learn(&s, &pairs);
                if plain.converged() && plain.iterations <= SETTLED_BY {
                    early += 1;
                    assert_eq!(ours, plain);
                } else {
                    // The early iterate: one of the first ten, never called settled, and said
                    // to be an early iterate, not a cap reached.
                    late += 1;
                    assert!(!ours.converged() && ours.iterations <= 10, "{ours:?}");
                    assert_eq!(ours.termination, Termination::EarlyIterate);
                    // Plain LSPI stopped either late or at its cap, and says which.
                    let plain_says = if plain.converged() {
                        Termination::Converged
                    } else {
                        Termination::IterationCap
                    };
                    assert_eq!(plain.termination, plain_says);
                    assert_eq!(
                        plain.iterations == lspi::MAX_ITERATIONS,
                        plain.termination == Termination::IterationCap,
                        "{plain:?}"
                    );
                    let trace = lspi::iterates(&s, &pairs);
                    assert_eq!(ours.omega, trace[ours.iterations - 1]);
                }
            }
        }
        assert!(
            early > 300 && late > 100,
            "the test needs both: {early}, {late}"
        );
    }

    #[test]
    fn ideal_rewards_settle_early_on_the_ideal_gain() {
        // The gain LSPI learns from ideal rewards is the discounted LQR gain (docs/learner.md);
        // the early learner must keep it, so ideal sets must settle within SETTLED_BY.
        for name in ["S1", "S2"] {
            let s = skill(name);
            let want = ideal_gain(&s);
            let mut rng = ChaCha8Rng::seed_from_u64(5);
            for _ in 0..300 {
                let pairs = noisy_set(&s, 0.0, &mut rng);
                let r = RewardLearner::LspiEarly.learn(&s, &pairs);
                assert!(r.converged() && r.iterations <= SETTLED_BY, "{name}: {r:?}");
                let k = r.policy.gain().expect("a linear policy");
                assert!((k - want).amax() < 1e-5, "{name}: {k} vs {want}");
            }
        }
    }

    #[test]
    fn a_nudge_moves_the_early_learners_answer_in_at_most_one_set_in_a_hundred() {
        // The bar, on fixed seeds so that a regression shows as a failure. (The bench
        // measures 1,000 sets per condition; a debug build allows fewer here.)
        let (mut plain, mut early) = (0, 0);
        for (name, sigma) in [("S1", 2.0), ("S1", 5.0), ("S2", 0.5), ("S2", 2.0)] {
            let s = skill(name);
            plain += nudge(&s, sigma, 100, 21, &learn).moved;
            early += nudge(&s, sigma, 100, 21, &|s, p| {
                RewardLearner::LspiEarly.learn(s, p)
            })
            .moved;
        }
        assert!(
            plain >= 20,
            "the sets must trouble plain LSPI: {plain} of 400 moved"
        );
        assert!(early <= 4, "early {early} of 400 moved (plain {plain})");
    }
}
