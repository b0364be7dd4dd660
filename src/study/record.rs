//! The session record: everything needed to recompute every figure of a participant later
//! without the program — who, which group and why, the protocol itself, every pair with its
//! ideal and given reward, times and slider movements, and what the robot learnt and did.

use crate::robot::Outcome;
use serde::{Deserialize, Serialize};

use super::protocol::{Group, ProtocolFile, ShowIdeal, TeachMode};
use crate::math::{RewardLearner, Scores, Termination};

fn is_rewards(m: &TeachMode) -> bool {
    *m == TeachMode::Rewards
}

/// Which learner made a phase's result: one of the reward learners (`lspi`, `lspi-early`), or
/// ridge regression on demonstrated actions (`ridge`), as the record writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum Learner {
    /// A reward learner (`docs/learner.md`); records before the field was kept used `lspi`.
    Reward(RewardLearner),
    /// Ridge regression on demonstrated actions.
    Ridge,
}

impl Default for Learner {
    fn default() -> Learner {
        Learner::Reward(RewardLearner::Lspi)
    }
}

impl From<Learner> for String {
    fn from(l: Learner) -> String {
        match l {
            Learner::Reward(r) => r.name().to_string(),
            Learner::Ridge => "ridge".to_string(),
        }
    }
}

impl TryFrom<String> for Learner {
    type Error = crate::math::UnknownName;
    fn try_from(name: String) -> Result<Learner, crate::math::UnknownName> {
        if name == "ridge" {
            return Ok(Learner::Ridge);
        }
        RewardLearner::try_from(name.clone())
            .map(Learner::Reward)
            .map_err(|_| {
                crate::math::UnknownName::new(&name, "a learner: `lspi`, `lspi-early` or `ridge`")
            })
    }
}

/// Version of this format; bumped when a field changes meaning.
pub const FORMAT: u32 = 1;

/// How the participant's group was chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "lowercase")]
pub enum Assignment {
    /// Given on the command line.
    Given,
    /// Block randomisation over the sessions already recorded.
    Balanced {
        /// Sessions of this protocol already in the folder (this participant's position).
        position: usize,
        /// Size of each block.
        block_size: usize,
        /// Seed of the block permutations.
        seed: u64,
    },
    /// A dropout's position and group, taken by the participant who replaces them.
    Replacement {
        /// The dropout's position.
        position: usize,
        /// Size of each block.
        block_size: usize,
        /// Seed of the block permutations.
        seed: u64,
        /// The dropout.
        replaces: String,
    },
    /// Not allocated yet: the protocol allocates once consent is given (`docs/allocation.md`).
    Pending,
    /// A pilot's group, drawn at random outside the study's sequence.
    Random,
}

/// Whether the participant has finished.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Some pair is still unanswered.
    InProgress,
    /// Every phase done.
    Complete,
    /// The participant declined consent: nothing of theirs is kept but that, and when.
    Declined,
}

/// One slider position, as the participant moved it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SliderMove {
    /// When, ms since the Unix epoch.
    pub t_ms: u64,
    /// The value it moved to.
    pub value: f64,
}

/// A position of the arrowhead (action phases), as the participant moved it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ArrowMove {
    /// When, ms since the Unix epoch.
    pub t_ms: u64,
    /// The action the arrow showed.
    pub action: [f64; 2],
}

/// An answer confirmed earlier and then changed with Backspace.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Revision {
    /// The reward it had (reward phases).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reward: Option<f64>,
    /// The demonstrated action it had (action phases).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub demo: Option<[f64; 2]>,
    /// When that reward was confirmed.
    pub confirmed_ms: u64,
    /// When the showing in which it was confirmed began (absent in records of earlier
    /// versions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shown_ms: Option<u64>,
}

/// One pair shown to the participant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairRecord {
    /// The state, mm.
    pub state: [f64; 2],
    /// The action, mm.
    pub action: [f64; 2],
    /// The skill's reward for it.
    pub ideal_reward: f64,
    /// Where the slider started.
    pub slider_start: f64,
    /// The confirmed reward (absent until confirmed).
    pub reward: Option<f64>,
    /// When the showing began in which the current answer was confirmed (unanswered: the
    /// latest showing, in this sitting or the last), so that `confirmed_ms − shown_ms` is that
    /// answer's response time and never counts time the program was not running.
    pub shown_ms: Option<u64>,
    /// When it was first shown, in any sitting (absent in records of earlier versions, where
    /// `shown_ms` was the first showing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_shown_ms: Option<u64>,
    /// When the current reward was confirmed.
    pub confirmed_ms: Option<u64>,
    /// Every slider position, in order (at most [`MAX_HISTORY`]: see `push_bounded`).
    pub slider: Vec<SliderMove>,
    /// Slider positions dropped from the middle of `slider` to keep it bounded.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub slider_dropped: u64,
    /// Earlier confirmed answers, replaced after Backspace (bounded like `slider`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub revisions: Vec<Revision>,
    /// Earlier answers dropped from the middle of `revisions`.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub revisions_dropped: u64,
    /// Action phases: the ideal (LQR) action for the state.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ideal_action: Option<[f64; 2]>,
    /// Action phases: the demonstrated action (absent until confirmed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub demo: Option<[f64; 2]>,
    /// Action phases: every position of the arrowhead, in order (bounded like `slider`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub arrow: Vec<ArrowMove>,
    /// Arrowhead positions dropped from the middle of `arrow`.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub arrow_dropped: u64,
}

fn is_zero(n: &u64) -> bool {
    *n == 0
}

/// Most entries kept in one pair's slider moves, arrowhead moves or revisions. A participant
/// makes a few dozen; a stuck key or a runaway script makes millions, and every save would
/// rewrite them all.
pub const MAX_HISTORY: usize = 1000;

/// Appends to a bounded history. Once it holds [`MAX_HISTORY`] entries, the oldest entry of its
/// second half is dropped for each new one: the first half (how the participant began) and the
/// latest moves stay, and `dropped` counts what went in between.
pub fn push_bounded<T>(history: &mut Vec<T>, dropped: &mut u64, item: T) {
    if history.len() >= MAX_HISTORY {
        history.remove(MAX_HISTORY / 2);
        *dropped += 1;
    }
    history.push(item);
}

impl PairRecord {
    /// Whether the participant has answered this pair.
    pub fn answered(&self) -> bool {
        self.reward.is_some() || self.demo.is_some()
    }
}

/// What the robot did with what it learnt.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotRun {
    /// Which robot (`sim`, or the arm's port).
    pub robot: String,
    /// The trajectory of the learnt policy it was asked to follow (workspace mm).
    pub planned: Vec<[f64; 2]>,
    /// The ideal policy's trajectory from the same start.
    pub ideal: Vec<[f64; 2]>,
    /// How many waypoints it reached.
    pub reached: usize,
    /// How the run ended.
    pub outcome: Outcome,
}

/// What the learner learnt at the end of a phase, and how well.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PhaseResult {
    /// `lspi` (rewards) or `ridge` (action demonstrations).
    #[serde(default)]
    pub learner: Learner,
    /// The phases whose pairs it learnt from.
    pub learnt_from: Vec<super::PhaseId>,
    /// The Q-function parameters.
    pub omega: [f64; 8],
    /// Policy evaluations.
    pub iterations: usize,
    /// Whether LSPI converged.
    pub converged: bool,
    /// Why LSPI stopped (`converged`, `iteration-cap`, `early-iterate`); absent for ridge and in
    /// records made before the field existed, which said only `converged`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub termination: Option<Termination>,
    /// Rank of the last LSTDQ matrix.
    pub rank: usize,
    /// Whether the pairs determine the learner (rank 8).
    pub determined: bool,
    /// Whether the learnt Q has a maximum in the action on both axes.
    pub concave: bool,
    /// The learnt gain (rows), when concave.
    pub gain: Option<[[f64; 2]; 2]>,
    /// ADE, ARMSE, ATR (learnt and ideal) and regret, written flat.
    #[serde(flatten)]
    pub scores: Scores,
    /// Where the robot started.
    pub robot_start: [f64; 2],
    /// The robot's run (absent until it has run).
    pub robot: Option<RobotRun>,
}

/// One phase of the session.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PhaseRecord {
    /// The phase's id.
    pub id: super::PhaseId,
    /// Its skill's name.
    pub skill: String,
    /// Whether this participant saw the ideal reward (or action).
    pub guided: bool,
    /// When a guided phase showed it. Absent in records made before the setting existed,
    /// which showed it while answering (`before`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub show_ideal: Option<ShowIdeal>,
    /// Rewards or action demonstrations.
    #[serde(default, skip_serializing_if = "is_rewards")]
    pub teach: TeachMode,
    /// Its pairs, in the order shown.
    pub pairs: Vec<PairRecord>,
    /// The learner's result, once every pair is confirmed.
    pub result: Option<PhaseResult>,
    /// Targeted feedback shown after the phase.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub advice: Option<Advice>,
}

impl PhaseRecord {
    /// Whether the ideal answer is in view while the participant answers (guided `before`, and
    /// guided phases of records older than the setting), rather than only once they have.
    pub fn ideal_while_answering(&self) -> bool {
        self.guided && self.show_ideal.unwrap_or(ShowIdeal::Before) == ShowIdeal::Before
    }
}

/// The one reading of a participant's rewards shown to them after a phase, with an example.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Advice {
    /// The reading, in plain words (English).
    pub reading: String,
    /// The reading's name, by which the screen shows it in the protocol's words (absent in
    /// records of earlier versions).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key: Option<String>,
    /// The numbers its words hold, by name.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub values: std::collections::BTreeMap<String, String>,
    /// The example pair's index in the phase.
    pub example: usize,
    /// The fitted weights `w_s, w_a, w_p, b` (null where the phase cannot tell them).
    pub weights: [Option<f64>; 4],
}

/// A participant's whole session.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// [`FORMAT`].
    pub format: u32,
    /// The participant's ID.
    pub participant: String,
    /// Their group: none until it is allocated, and none once they declined consent, since a
    /// protocol that allocates on consent never gave them one (`docs/records.md`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub group: Option<Group>,
    /// How the group was chosen.
    pub assignment: Assignment,
    /// In progress or complete.
    pub status: Status,
    /// When the record was created and last saved, ms since the Unix epoch.
    pub created_ms: u64,
    /// Last save.
    pub updated_ms: u64,
    /// Every sitting of the session.
    pub sittings: Vec<Sitting>,
    /// The protocol, whole.
    pub protocol: ProtocolFile,
    /// The start states all metrics were measured from (drawn from the protocol's seed).
    pub evaluation_starts: Vec<[f64; 2]>,
    /// The phases.
    pub phases: Vec<PhaseRecord>,
    /// The steps around the phases, in the protocol's order of `steps` (absent in records of
    /// protocols without steps).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub steps: Vec<StepRecord>,
    /// When the participant declined consent (the record then holds no answer).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub declined_ms: Option<u64>,
    /// The completion code shown at the end, when the protocol gives one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub completion_code: Option<String>,
    /// A pilot sitting (`run --pilot`): outside the allocation and the analysis.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub pilot: bool,
    /// Withdrawals and exclusions, in order (`rewardlab withdraw`, `rewardlab exclude`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub marks: Vec<Mark>,
}

impl Record {
    /// Whether every sitting was a simulated teacher's.
    pub fn simulated(&self) -> bool {
        !self.sittings.is_empty() && self.sittings.iter().all(|s| s.simulated)
    }

    /// The participant's withdrawal, if they withdrew.
    pub fn withdrawn(&self) -> Option<&Mark> {
        self.marks.iter().find(|m| m.kind == MarkKind::Withdrawn)
    }

    /// The record's exclusion, if it is excluded.
    pub fn excluded(&self) -> Option<&Mark> {
        self.marks.iter().find(|m| m.kind == MarkKind::Excluded)
    }

    /// Whether any sitting was played by a key script.
    pub fn scripted(&self) -> bool {
        self.sittings.iter().any(|s| s.scripted)
    }

    /// Confirmed answers, and the pairs there are.
    pub fn answers(&self) -> (usize, usize) {
        let pairs = self.phases.iter().flat_map(|p| &p.pairs);
        let answered = pairs.clone().filter(|p| p.answered()).count();
        (answered, pairs.count())
    }
}

/// The program's name and version, as recorded.
pub fn program() -> String {
    format!("rewardlab {}", env!("CARGO_PKG_VERSION"))
}

mod fresh;
mod sittings;
mod steps;

pub(crate) use fresh::{sitting, slider_middle};

pub use sittings::{Mark, MarkKind, RobotChange, Sitting};
pub use steps::{AnswerRevision, AnswerValue, Consent, ItemAnswer, StepRecord, text_sha256};

#[cfg(test)]
mod tests;
