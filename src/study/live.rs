//! Where a running session is, as it tells the experimenter's monitor: a small file of its own
//! beside the record (`.<id>.live`), replaced whole on every change of screen, never the record
//! itself. Read back checked and bounded like everything from the folder (`docs/monitor.md`).

use serde::{Deserialize, Serialize};

use super::PhaseId;

/// The largest live file read.
pub const MAX_LIVE_BYTES: u64 = 16 << 10;

/// What the participant's screen shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Screen {
    /// The ID screen (no session open yet).
    Id,
    /// The take-over question.
    TakeOver,
    /// The welcome.
    Welcome,
    /// The consent form.
    Consent,
    /// A questionnaire.
    Questionnaire,
    /// A message.
    Message,
    /// The debrief.
    Debrief,
    /// A phase's instructions.
    Instructions,
    /// Answering a pair.
    Answering,
    /// A guided pair's feedback.
    Feedback,
    /// The robot learning and moving.
    RobotMoving,
    /// The robot's run, over.
    RobotDone,
    /// Targeted feedback after a phase.
    Advice,
    /// The robot failed; the experimenter is asked how to go on.
    Fault,
    /// A save failed; the session takes no more answers.
    SaveFailed,
    /// Every part done.
    Finished,
    /// Consent declined.
    Declined,
}

impl Screen {
    /// As the monitor writes it.
    pub fn name(self) -> &'static str {
        match self {
            Screen::Id => "ID screen",
            Screen::TakeOver => "take-over?",
            Screen::Welcome => "welcome",
            Screen::Consent => "consent",
            Screen::Questionnaire => "questionnaire",
            Screen::Message => "message",
            Screen::Debrief => "debrief",
            Screen::Instructions => "instructions",
            Screen::Answering => "answering",
            Screen::Feedback => "feedback",
            Screen::RobotMoving => "robot moving",
            Screen::RobotDone => "robot done",
            Screen::Advice => "advice",
            Screen::Fault => "FAULT",
            Screen::SaveFailed => "SAVE FAILED",
            Screen::Finished => "finished",
            Screen::Declined => "declined",
        }
    }
}

/// A running session's report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Live {
    /// The participant.
    pub participant: String,
    /// The process running the session.
    pub pid: u32,
    /// When this sitting began, ms since the Unix epoch.
    pub sitting_ms: u64,
    /// The participant's last key, ms since the Unix epoch.
    pub last_key_ms: u64,
    /// The screen.
    pub screen: Screen,
    /// The phase on it, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phase: Option<PhaseId>,
    /// The pair (from 1), if one is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pair: Option<usize>,
    /// The step's id, on a step.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<String>,
    /// Pairs answered so far.
    pub answers: usize,
    /// Pairs in all.
    pub pairs: usize,
    /// When the program ended (it says so as it leaves); absent while it runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ended_ms: Option<u64>,
}

/// Why a live file is not one this program wrote.
#[derive(Debug, thiserror::Error)]
pub enum LiveError {
    /// Not a live report's JSON.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// Its participant is not a valid ID.
    #[error("its participant is not a valid participant ID")]
    BadId,
    /// A step id too long or with control characters.
    #[error("a step id that is not one")]
    BadStep,
    /// More answers than pairs.
    #[error("more answers than pairs")]
    Answers,
}

impl Live {
    /// Reads a live file's text, refusing what this program would not write.
    pub fn parse(text: &str) -> Result<Live, LiveError> {
        let live: Live = serde_json::from_str(text)?;
        if !super::id::is_id(&live.participant) {
            return Err(LiveError::BadId);
        }
        if live
            .step
            .as_ref()
            .is_some_and(|s| s.len() > 64 || s.chars().any(char::is_control))
        {
            return Err(LiveError::BadStep);
        }
        if live.answers > live.pairs {
            return Err(LiveError::Answers);
        }
        Ok(live)
    }

    /// Where a live session is: `P3 pair 4 answering`, `consent`, `about-you item 2`.
    pub fn place(&self) -> String {
        let mut words = Vec::new();
        if let Some(p) = &self.phase {
            words.push(p.to_string());
        }
        if let Some(s) = &self.step {
            words.push(crate::text::printable(s).into_owned());
        }
        if let Some(k) = self.pair {
            words.push(if self.step.is_some() {
                format!("item {k}")
            } else {
                format!("pair {k}")
            });
        }
        words.push(self.screen.name().to_string());
        words.join(" ")
    }

    /// The file's text.
    pub fn text(&self) -> String {
        serde_json::to_string(self).expect("a live report serialises") + "\n"
    }
}

/// The live file's name for a participant (IDs equal but for case share it, as their lock).
pub fn live_name(id: &str) -> String {
    format!(".{}.live", id.to_ascii_lowercase())
}

/// The participant whose live file has this name, if it is one.
pub fn live_id(name: &str) -> Option<&str> {
    name.strip_prefix('.')?.strip_suffix(".live")
}
