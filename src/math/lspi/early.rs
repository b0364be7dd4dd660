//! The reward learners to choose from: the paper's plain LSPI, and `lspi-early`, which keeps
//! plain LSPI's answer wherever it settles early and elsewhere takes its early, most
//! self-consistent iterate (docs/learner.md, "When LSPI does not settle").

use super::{Iterate, LspiResult, MAX_ITERATIONS, Pair, Termination, finish, learn, learn_with};
use crate::math::Skill;

/// How many of the first iterates [`learn_early`] chooses among.
pub const EARLY_WINDOW: usize = 10;
/// Plain LSPI's answer is kept when it settles within this many iterations. Measured: every one
/// of 3,609 noisy sets that settled within 30 settled on the same answer with a 10⁻⁹ nudge of
/// the rewards, but only 85 % of those settling at 31–50 and 57 % at 51–99
/// (docs/learner.md, "When LSPI does not settle").
pub const SETTLED_BY: usize = 30;

/// The reward learners. Read from a string only, so that `null` or a number is refused with
/// what is expected (serde's enum reader would say only "expected value").
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "kebab-case", try_from = "String")]
pub enum RewardLearner {
    /// The paper's: plain LSPI to its iteration cap ([`learn`]).
    #[default]
    #[value(help = "The paper's: plain LSPI to its iteration cap")]
    Lspi,
    /// Plain LSPI where it settles within [`SETTLED_BY`] iterations; elsewhere the early, most
    /// self-consistent iterate (`learn_early`).
    #[value(
        help = "Plain LSPI where it settles within 30 iterations; elsewhere its early, most self-consistent iterate, a far steadier function of the rewards (docs/learner.md)"
    )]
    LspiEarly,
}

/// A name a field does not take (a learner misspelt in a file).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{shown:?} is not {expected}")]
pub struct UnknownName {
    /// The name as given, cut to 48 characters (Debug quoting escapes control characters; the
    /// core uses no other module, so not `crate::text::quoted`).
    shown: String,
    /// What it should have been.
    expected: &'static str,
}

impl UnknownName {
    /// `name`, which is not `expected` (`"a learner: `lspi` or `lspi-early`"`).
    pub fn new(name: &str, expected: &'static str) -> UnknownName {
        UnknownName {
            shown: name.chars().take(48).collect(),
            expected,
        }
    }
}

impl TryFrom<String> for RewardLearner {
    type Error = UnknownName;

    fn try_from(name: String) -> Result<RewardLearner, UnknownName> {
        [RewardLearner::Lspi, RewardLearner::LspiEarly]
            .into_iter()
            .find(|l| l.name() == name)
            .ok_or_else(|| UnknownName::new(&name, "a learner: `lspi` or `lspi-early`"))
    }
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

/// Plain LSPI's answer where it settles within [`SETTLED_BY`] iterations (so the ideal gain for
/// ideal rewards, which settle within 15); elsewhere, of the first [`EARLY_WINDOW`] iterates the
/// one whose greedy policy's evaluation is nearest to itself (the smallest `‖ω_{k+1} − ω_k‖ /
/// max(1, ‖ω_{k+1}‖)`, ties to the earlier), reported as [`Termination::EarlyIterate`].
///
/// Why not plain LSPI's answer wherever it settles: a 10⁻⁹ change of the rewards grows to 10⁻³
/// of ω within 15–60 iterations on these orbits, so whether, and where, an orbit settles after
/// that is decided by rounding, and any correct implementation decides it differently. The first
/// ten iterates, and a convergence within thirty, are still the same function of the rewards in
/// every one (docs/learner.md, "When LSPI does not settle").
pub fn learn_early(skill: &Skill, pairs: &[Pair]) -> LspiResult {
    // One pass: plain LSPI's answer (the same as `learn`'s) and its iterates as it goes.
    let mut trace = Vec::with_capacity(MAX_ITERATIONS);
    let plain = learn_with(skill, pairs, true, Some(&mut trace));
    if plain.converged() && plain.iterations <= SETTLED_BY {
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
        Termination::EarlyIterate,
    )
}
