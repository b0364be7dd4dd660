//! What the keys do, as data: one list of entries (keys, the command each sends, how the help
//! and the footer name them, and the situations where they work). The key bindings, the footer,
//! the help and the key lines of the questions are all read from this list, and a test presses
//! every key it shows, in every situation, and checks that something happens. Keys not listed
//! for the situation at hand do nothing.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use super::command::Command;
use super::update::{Mode, Model, RobotTurn};
use crate::study::{Session, Stage};

/// Where the participant (or the experimenter) is, as far as the keys are concerned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Situation {
    /// Reading: the welcome, instructions, the robot's finished run, advice.
    Reading,
    /// Rating a move with the slider.
    Rewarding,
    /// Showing a move with the arrow (action phases).
    Demonstrating,
    /// The ideal answer beside the given one, after Enter.
    Feedback,
    /// The simulated robot's run being drawn.
    RobotDrawn,
    /// The arm moving.
    ArmMoving,
    /// Every part done.
    Done,
    /// Typing the participant ID.
    IdEntry,
    /// The quit question is open.
    QuitQuestion,
    /// The question whether to take over a session open elsewhere.
    TakeOverQuestion,
    /// The help is open.
    Help,
    /// The robot failed: the experimenter chooses how to go on.
    RobotFault,
    /// A save failed: the session takes no more answers.
    SaveFailed,
    /// The window is too small to show the session.
    TooSmall,
}

use Situation::*;

impl Situation {
    /// The situations of a session's own screen (whose keys the help lists).
    pub const SESSION: [Situation; 7] = [
        Reading,
        Rewarding,
        Demonstrating,
        Feedback,
        RobotDrawn,
        ArmMoving,
        Done,
    ];
    /// Every situation.
    pub const ALL: [Situation; 14] = [
        Reading,
        Rewarding,
        Demonstrating,
        Feedback,
        RobotDrawn,
        ArmMoving,
        Done,
        IdEntry,
        QuitQuestion,
        TakeOverQuestion,
        Help,
        RobotFault,
        SaveFailed,
        TooSmall,
    ];
}

mod list;

pub use list::{ENTRIES, Entry};

/// Where the model is, as far as the keys are concerned.
pub fn situation(m: &Model) -> Situation {
    match (m.mode(), m.session()) {
        (Mode::TooSmall, _) => TooSmall,
        (Mode::SaveFailed, _) => SaveFailed,
        (Mode::RobotFault, _) => RobotFault,
        (Mode::QuitQuestion, _) => QuitQuestion,
        (Mode::TakeOverQuestion, _) => TakeOverQuestion,
        (Mode::Help, _) => Help,
        (Mode::IdEntry, _) | (Mode::Session, None) => IdEntry,
        (Mode::Session, Some(s)) => on_screen(m, s),
    }
}

/// Where the participant is on the session's own screen (under any overlay).
pub fn on_screen(m: &Model, s: &Session) -> Situation {
    match s.stage() {
        Stage::Rating { phase, .. } if s.demonstrating(phase) => Demonstrating,
        Stage::Rating { .. } => Rewarding,
        Stage::Feedback { .. } => Feedback,
        // Asked for and not yet answered, the run is the arm's until the driver says otherwise.
        Stage::Learnt { .. }
            if matches!(m.turn(), RobotTurn::Starting(_) | RobotTurn::Moving { .. }) =>
        {
            ArmMoving
        }
        Stage::Learnt { .. } if matches!(m.turn(), RobotTurn::Drawing { .. }) => RobotDrawn,
        Stage::Done => Done,
        Stage::Welcome
        | Stage::Instructions { .. }
        | Stage::Learnt { .. }
        | Stage::Advice { .. } => Reading,
    }
}

/// The entries that work in a situation, in order.
pub fn entries(situation: Situation) -> impl Iterator<Item = &'static Entry> {
    ENTRIES.iter().filter(move |e| e.when.contains(&situation))
}

/// The command of a key event where the model is; `None` for keys that mean nothing there and
/// for key releases (a held key's repeats act, so that a held arrow moves the slider on).
pub fn command_for(m: &Model, key: KeyEvent) -> Option<Command> {
    command_in(situation(m), key)
}

/// The command of a key event in a situation.
pub fn command_in(situation: Situation, key: KeyEvent) -> Option<Command> {
    if key.kind == KeyEventKind::Release {
        return None;
    }
    let modifiers =
        key.modifiers & (KeyModifiers::SHIFT | KeyModifiers::CONTROL | KeyModifiers::ALT);
    let found = entries(situation)
        .flat_map(|e| e.keys)
        .find(|(k, _)| k.code == key.code && k.modifiers == modifiers)
        .map(|&(_, command)| command);
    if found.is_some() || situation != IdEntry {
        return found;
    }
    match key.code {
        KeyCode::Char(c) if modifiers - KeyModifiers::SHIFT == KeyModifiers::NONE => {
            Some(Command::Type(c))
        }
        _ => None,
    }
}

/// The short forms of a situation, joined by `gap`: the footer, or a question's key line.
pub fn shorts(situation: Situation, gap: &str) -> String {
    let parts: Vec<&str> = entries(situation).filter_map(|e| e.short).collect();
    parts.join(gap)
}

/// The footer for a situation.
pub fn footer(situation: Situation) -> String {
    format!(" {}", shorts(situation, "  "))
}

#[cfg(test)]
mod tests;
