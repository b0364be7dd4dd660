//! The participant's terminal: key bindings, the model around the study engine, drawing, and
//! the loop that ties them to a terminal (or to a key script, headless). Its modules are its
//! own; what the program and the tests use is the list below.

mod app;
mod bounded;
mod catalogue;
mod command;
mod document;
/// The careful participant of the integration tests, for the unit tests too.
#[cfg(test)]
#[path = "../../tests/common/drive.rs"]
pub(crate) mod drive;
mod keys;
mod layout;
mod live;
mod robot_run;
mod rows;
mod script;
mod terminal_caps;
mod ui;
mod update;
mod view;
mod words;

pub use app::{
    Context, Events, Exit, RunOptions, ScriptEvents, TerminalEvents, draw, open, open_given, run,
};
pub use bounded::{Bounded, MAX_COLS, MAX_ROWS};
pub use catalogue::{catalogue, checked as checked_words, strings_json, untranslated};
pub use command::Command;
pub use keys::command_for;
pub use live::{LiveReport, of as live_of};
pub use robot_run::Arm;
pub use script::{ScriptError, parse as parse_keys};
pub use terminal_caps::{ascii_only, colour, refusal};
pub use ui::render;
pub use ui::theme::Theme;
pub use update::{
    AppEffect, Message, Mode, Model, OnScreen, Opening, Overlay, PASTE_GAP_MS, QUICKEST_ANSWER_MS,
    Run, STEPS_PER_TICK, SaveFailure, Screen, update,
};
pub use view::Role;
pub use words::{Word, Words, WordsError};

/// The wall clock, ms since the Unix epoch: the times the record keeps.
pub fn now_ms() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as u64)
}
