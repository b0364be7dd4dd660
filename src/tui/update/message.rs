//! What goes into `update` (a [`Message`]: a command, or the result of an effect) and what
//! comes out of it (an [`AppEffect`] for the loop to carry out).

use crate::robot::Report;
use crate::study::open::OpenError;
use crate::study::{Effect, Session};
use crate::tui::command::Command;

/// Why a session can take no more answers.
#[derive(Debug, thiserror::Error)]
pub enum SaveFailure {
    /// The record could not be saved.
    #[error(transparent)]
    Save(crate::study::StoreError),
    /// No group could be allocated at consent.
    #[error("the participant could not be allocated a group: {0}")]
    Allocation(crate::study::StoreError),
}

impl SaveFailure {
    /// What the failed-save screen tells the experimenter: for a save, the file and the
    /// system's words (the screen's own translated words already say that saving failed, so
    /// none of the program's English is shown under a translated protocol); otherwise the
    /// store's whole message.
    pub fn detail(&self) -> String {
        match self {
            SaveFailure::Save(crate::study::StoreError::Save { path, cause }) => {
                format!("{}: {cause}", path.display())
            }
            other => other.to_string(),
        }
    }

    /// A save that failed for `why` (a full disk, in tests).
    #[cfg(test)]
    pub fn disk(why: &str) -> SaveFailure {
        SaveFailure::Save(crate::study::StoreError::Save {
            path: "record.json".into(),
            cause: std::io::Error::other(why.to_string()),
        })
    }
}

/// A session the loop opened, with what it needs next.
#[derive(Debug)]
pub struct Opening {
    /// The session.
    pub session: Session,
    /// What must happen next (a phase whose learner had not run yet runs now).
    pub effects: Vec<Effect>,
    /// The robot's settings, for the record's sitting.
    pub robot_settings: Option<serde_json::Value>,
}

/// Everything that changes the model: a command (from a key, a click or the clock), or the
/// result of an effect the loop carried out.
#[derive(Debug)]
pub enum Message {
    /// A key, a click or the clock.
    Command(Command),
    /// An answer given straight to the engine, as a simulated teacher (or a test) gives it:
    /// the slider set to a value, the arrow pointed at a move.
    Input(crate::study::Input),
    /// The terminal is this size (columns, rows), as the last frame found it.
    Resized(u16, u16),
    /// The participant's session was opened (or refused), as [`AppEffect::Open`] or
    /// [`AppEffect::TakeOver`] asked.
    Opened {
        /// The ID asked for.
        id: String,
        /// Whether it was a take-over.
        take_over: bool,
        /// The session, or why not.
        result: Result<Box<Opening>, OpenError>,
    },
    /// The record was saved, as [`AppEffect::Save`] asked.
    Saved,
    /// Saving the record (or allocating the participant's group) failed: the session takes no
    /// more answers.
    SaveFailed(SaveFailure),
    /// The participant was allocated this group, as [`AppEffect::Allocate`] asked.
    Allocated(crate::study::Group, crate::study::Assignment),
    /// The simulated robot's run, known at once: its drawing is the run, and its report is
    /// held until the drawing ends.
    RobotPlanned(Report),
    /// The arm has started in its own thread; progress and a report follow.
    RobotMoving,
    /// The arm has reached this many waypoints.
    RobotProgress(usize),
    /// The robot's run ended with this report (a driver that panicked reports a fault).
    RobotFinished(Report),
    /// The robot was replaced by this one (the simulation, after a fault), for this reason.
    RobotReplaced {
        /// The new robot's name.
        name: String,
        /// Why.
        why: String,
    },
}

impl From<Command> for Message {
    fn from(c: Command) -> Message {
        Message::Command(c)
    }
}

/// What the loop must do after an update.
#[derive(Debug, Clone, PartialEq)]
pub enum AppEffect {
    /// Allocate the participant from the folder's allocation log (consent was just given).
    Allocate,
    /// Save the session's record.
    Save,
    /// Have the robot follow the waypoints, reporting back with the robot's messages.
    RunRobot(Vec<crate::math::State>),
    /// Stop the robot's run at once.
    StopRobot,
    /// Clear the terminal and draw the whole screen again (Ctrl+L, a resize).
    Repaint,
    /// Replace the faulty robot with the simulation, for this reason.
    UseSimulation(String),
    /// Open (create or resume) this participant's session.
    Open(String),
    /// Open it, taking its record over from the process of this program that holds it.
    TakeOver(String),
    /// Leave the program.
    Quit,
}
