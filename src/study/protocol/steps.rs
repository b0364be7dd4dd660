//! The steps of a study around its rating phases, as protocol data: consent, questionnaires,
//! messages (instructions or a break) and the debrief, each placed before or after a phase or
//! at the start or end, and the completion code a panel asks for. A protocol without `steps`
//! runs its phases alone, as protocols always did (docs/steps.md).

use serde::{Deserialize, Serialize};

use crate::study::PhaseId;

/// Most steps a protocol may have besides its phases.
pub const MAX_STEPS: usize = 100;
/// Most items in one questionnaire.
pub const MAX_ITEMS: usize = 200;
/// Longest text of a step (a consent form is a few pages), in characters.
pub const MAX_STEP_TEXT: usize = 50_000;
/// Longest question, option or label, in characters.
pub const MAX_ITEM_TEXT: usize = 2_000;
/// Most options of a `choice` or `multi` item.
pub const MAX_OPTIONS: usize = 20;
/// Most points on a Likert item.
pub const MAX_POINTS: usize = 11;
/// Longest answer to a `text` item, in characters.
pub const MAX_TEXT_ANSWER: usize = 2_000;
/// Longest completion code, in characters.
pub const MAX_CODE_LEN: usize = 40;

/// What a step is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StepKind {
    /// The consent form: read to its end, then agreed to or declined.
    Consent,
    /// Questions, one at a time.
    Questionnaire,
    /// Words to read: instructions, or a break.
    Message,
    /// The debrief at the end.
    Debrief,
}

impl StepKind {
    /// As written in a protocol.
    pub fn name(self) -> &'static str {
        match self {
            StepKind::Consent => "consent",
            StepKind::Questionnaire => "questionnaire",
            StepKind::Message => "message",
            StepKind::Debrief => "debrief",
        }
    }
}

/// Where a step goes: at the very start (before the welcome), at the end (after the last
/// phase), or before or after a phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum At {
    /// Before the welcome screen: the first thing a participant sees after the ID.
    Start,
    /// After the last phase.
    End,
}

/// One step as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// Its id, unique among the protocol's steps and phases (`consent`, `demographics`).
    pub id: String,
    /// What it is.
    pub kind: StepKind,
    /// Its title, shown above it.
    pub title: String,
    /// Its words (a questionnaire's introduction, shown above its first question).
    #[serde(default)]
    pub text: String,
    /// A file beside the protocol its words are read from when the protocol is loaded (the
    /// words are then kept in `text`, so that a record holds exactly what was shown).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub text_file: Option<String>,
    /// Placed at the start or the end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<At>,
    /// Placed just before this phase (after its predecessor's steps).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub before: Option<PhaseId>,
    /// Placed just after this phase.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after: Option<PhaseId>,
    /// A questionnaire's items, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub items: Vec<ItemSpec>,
}

/// One question of a questionnaire. (Its unknown fields are refused by its kind's
/// `deny_unknown_fields`, which sees every field the item's own do not take: serde cannot deny
/// them here beside `flatten`.)
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ItemSpec {
    /// Its id, unique in its questionnaire (a column of the export).
    pub id: String,
    /// The question.
    pub text: String,
    /// Whether it must be answered to go on (default: yes).
    #[serde(default = "yes")]
    pub required: bool,
    /// What kind of answer it takes.
    #[serde(flatten)]
    pub answer: ItemKind,
}

fn yes() -> bool {
    true
}

/// The kinds of answer, with what each needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub enum ItemKind {
    /// One of `points` ordered points (answered 1 … points), with the labels of its ends.
    Likert {
        /// How many points (2 to `MAX_POINTS`).
        points: usize,
        /// The labels of the lowest and the highest point.
        anchors: [String; 2],
    },
    /// One of several options.
    Choice {
        /// The options, in order.
        options: Vec<String>,
    },
    /// Any number of several options.
    Multi {
        /// The options, in order.
        options: Vec<String>,
    },
    /// A number in a range.
    Number {
        /// The lowest answer.
        min: f64,
        /// The highest answer.
        max: f64,
        /// Its unit, shown after the field (`years`).
        #[serde(default)]
        unit: String,
        /// Whether only whole numbers are answers.
        #[serde(default)]
        integer: bool,
    },
    /// Typed words.
    Text {
        /// The longest answer, in characters (1 to [`MAX_TEXT_ANSWER`]).
        max_chars: usize,
    },
}

impl ItemKind {
    /// As written in a protocol.
    pub fn name(&self) -> &'static str {
        match self {
            ItemKind::Likert { .. } => "likert",
            ItemKind::Choice { .. } => "choice",
            ItemKind::Multi { .. } => "multi",
            ItemKind::Number { .. } => "number",
            ItemKind::Text { .. } => "text",
        }
    }

    /// How many options there are to move among (Likert points, choices); none for typed
    /// answers.
    pub fn options(&self) -> usize {
        match self {
            ItemKind::Likert { points, .. } => *points,
            ItemKind::Choice { options } | ItemKind::Multi { options } => options.len(),
            ItemKind::Number { .. } | ItemKind::Text { .. } => 0,
        }
    }
}

/// The completion code shown at the end, as online panels (Prolific, MTurk, SONA) ask for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompletionSpec {
    /// One code for every participant, as the panel gave it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub code: Option<String>,
    /// A code of this many characters drawn for each participant from the system's randomness
    /// (letters and digits that cannot be mistaken for one another).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub random_chars: Option<usize>,
}

/// One place in the order a participant goes through.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// The welcome screen.
    Welcome,
    /// A rating phase, by its index in `phases`.
    Phase(usize),
    /// A step, by its index in `steps`.
    Step(usize),
}

/// The order of a protocol: its `at: start` steps, the welcome, each phase with the steps
/// placed before and after it, then its `at: end` steps. Steps at one place keep the file's
/// order.
pub fn sequence(phases: &[PhaseId], steps: &[StepSpec]) -> Vec<Place> {
    let placed = |f: &dyn Fn(&StepSpec) -> bool| {
        steps
            .iter()
            .enumerate()
            .filter(|(_, s)| f(s))
            .map(|(j, _)| Place::Step(j))
            .collect::<Vec<_>>()
    };
    let mut order = placed(&|s| s.at == Some(At::Start));
    order.push(Place::Welcome);
    for (i, id) in phases.iter().enumerate() {
        order.extend(placed(&|s| s.before.as_ref() == Some(id)));
        order.push(Place::Phase(i));
        order.extend(placed(&|s| s.after.as_ref() == Some(id)));
    }
    order.extend(placed(&|s| s.at == Some(At::End)));
    order
}

/// Characters a drawn completion code is made of: no 0/O, 1/I/L, 5/S or 2/Z to confuse.
pub const CODE_ALPHABET: &[u8] = b"346789ABCDEFGHJKMNPQRTUVWXY";

mod check;

pub use check::{check_completion, check_steps};

#[cfg(test)]
mod tests;
