//! What the record keeps of the steps around the phases: when each was shown and finished,
//! consent with the time and a hash of the exact words shown, and every questionnaire answer
//! as it was confirmed, with its earlier answers.

use serde::{Deserialize, Serialize};

use crate::study::protocol::StepKind;

/// One step of the protocol, as the participant went through it (in the protocol's order of
/// `steps`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// The step's id.
    pub id: String,
    /// What it is.
    pub kind: StepKind,
    /// When it was first shown, ms since the Unix epoch.
    pub shown_ms: Option<u64>,
    /// When it was finished (read, agreed to, every question answered).
    pub done_ms: Option<u64>,
    /// A consent step's agreement.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub consent: Option<Consent>,
    /// A questionnaire's answers, one per item in the protocol's order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub answers: Vec<ItemAnswer>,
}

/// The participant agreed to the consent form.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Consent {
    /// When, ms since the Unix epoch.
    pub agreed_ms: u64,
    /// SHA-256 of the exact words shown (UTF-8, as the protocol holds them), in hex.
    pub text_sha256: String,
}

/// An answer to one questionnaire item.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ItemAnswer {
    /// The item's id.
    pub item: String,
    /// The answer, once confirmed; `null` when an optional item was left unanswered.
    pub value: Option<AnswerValue>,
    /// When the item was shown in the showing in which it was answered (or last shown).
    pub shown_ms: Option<u64>,
    /// When the answer was confirmed (absent until then).
    pub confirmed_ms: Option<u64>,
    /// Earlier confirmed answers, replaced after going back (bounded like a pair's slider
    /// history: see `push_bounded`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub revisions: Vec<AnswerRevision>,
    /// Earlier answers dropped from the middle of `revisions` to keep it bounded.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub revisions_dropped: u64,
}

fn is_zero(n: &u64) -> bool {
    *n == 0
}

impl ItemAnswer {
    /// Whether the item has been answered (or, optional, passed over).
    pub fn answered(&self) -> bool {
        self.confirmed_ms.is_some()
    }
}

/// An answer replaced by a later one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnswerRevision {
    /// What it was.
    pub value: Option<AnswerValue>,
    /// When it was confirmed.
    pub confirmed_ms: u64,
}

/// A questionnaire answer, by the item's type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AnswerValue {
    /// The point chosen, 1 … points.
    Likert(usize),
    /// The option chosen, by its position (0 = the first).
    Choice(usize),
    /// The options chosen, by their positions, in order.
    Multi(Vec<usize>),
    /// The number given.
    Number(f64),
    /// The words typed.
    Text(String),
}

impl StepRecord {
    /// Whether the step is finished.
    pub fn done(&self) -> bool {
        self.done_ms.is_some()
    }

    /// Whether anything of it has happened (shown at least).
    pub fn begun(&self) -> bool {
        self.shown_ms.is_some()
    }
}

/// SHA-256 of `text`, in lower-case hex: what a consent record names the words by.
pub fn text_sha256(text: &str) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}
