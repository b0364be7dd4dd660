//! The reward learners to choose from: the paper's plain LSPI, and `lspi-early`, which keeps
//! plain LSPI's answer wherever it converges and elsewhere takes its early, most
//! self-consistent iterate (docs/learner.md, "When LSPI does not settle").

use super::{Iterate, LspiResult, MAX_ITERATIONS, Pair, finish, learn, learn_with};
use crate::math::Skill;

/// How many of the first iterates [`learn_early`] chooses among.
pub const EARLY_WINDOW: usize = 10;

/// The reward learners.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RewardLearner {
    /// The paper's: plain LSPI to its iteration cap ([`learn`]).
    #[default]
    Lspi,
    /// Plain LSPI where it converges; where it does not, the early, most self-consistent
    /// iterate ([`learn_early`]).
    LspiEarly,
}

impl RewardLearner {
    /// As written in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            RewardLearner::Lspi => "lspi",
            RewardLearner::LspiEarly => "lspi-early",
        }
    }

    /// Learns from the pairs.
    pub fn learn(self, skill: &Skill, pairs: &[Pair]) -> LspiResult {
        match self {
            RewardLearner::Lspi => learn(skill, pairs),
            RewardLearner::LspiEarly => learn_early(skill, pairs),
        }
    }
}

/// Plain LSPI where it converges (exactly its answer, so the ideal gain for ideal rewards);
/// where it does not, of the first [`EARLY_WINDOW`] iterates the one whose greedy policy's
/// evaluation is nearest to itself (the smallest `‖ω_{k+1} − ω_k‖ / max(1, ‖ω_{k+1}‖)`, ties to
/// the earlier). Rounding differences grow about tenfold every ten iterations on these orbits,
/// so the first ten are still the same function of the rewards in any correct implementation
/// (docs/learner.md, "When LSPI does not settle"). Reported as not converged.
pub fn learn_early(skill: &Skill, pairs: &[Pair]) -> LspiResult {
    // One pass: plain LSPI's answer (the same as `learn`'s) and its iterates as it goes.
    let mut trace = Vec::with_capacity(MAX_ITERATIONS);
    let plain = learn_with(skill, pairs, true, Some(&mut trace));
    if plain.converged {
        return plain;
    }
    let last = EARLY_WINDOW.min(trace.len().saturating_sub(1));
    let residual = |k: usize| (trace[k + 1] - trace[k]).norm() / trace[k + 1].norm().max(1.0);
    let Some(k) = (0..last).min_by(|&i, &j| residual(i).total_cmp(&residual(j))) else {
        return plain;
    };
    finish(
        skill.centre(),
        Iterate {
            omega: trace[k],
            rank: plain.rank,
        },
        k + 1,
        false,
    )
}
