//! The closed sets a protocol is written with: how a phase is taught, the groups, the kinds of
//! phase, what the learner learns from, and when a guided phase shows the ideal.

use serde::{Deserialize, Serialize};

/// How a phase is taught.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TeachMode {
    /// The participant rewards the action shown (the paper's mode; LSPI learns).
    #[default]
    Rewards,
    /// The participant demonstrates the action for the state shown (ridge regression learns).
    Actions,
}

/// The two groups of the between-subjects design (also `run --group`'s values).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Serialize,
    Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum Group {
    /// Guided: sees the ideal reward in training phases.
    Target,
    /// Not guided: same pairs, no ideal reward.
    Control,
}

impl Group {
    /// Both groups, in the order block randomisation lists them.
    pub const ALL: [Group; 2] = [Group::Target, Group::Control];

    /// The group's name as written in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Group::Target => "target",
            Group::Control => "control",
        }
    }
}

/// Whether a phase measures the participant or trains them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhaseKind {
    /// A test phase (no guidance in the default protocol).
    Test,
    /// A training phase.
    Training,
}

/// Which rated pairs the learner learns from at the end of a phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LearnFrom {
    /// The phase's own pairs.
    Phase,
    /// Every training pair rated so far, this phase's included.
    Training,
}

/// When a guided phase shows the ideal reward (or move).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShowIdeal {
    /// Once the answer is confirmed, beside it, with the difference in words: feedback, as the
    /// paper's blue bar is. The participant cannot copy it.
    #[default]
    After,
    /// Beside the slider while answering: a worked example.
    Before,
}

impl ShowIdeal {
    pub(super) fn is_after(&self) -> bool {
        *self == ShowIdeal::After
    }
}
