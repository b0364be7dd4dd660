//! The participant's terminal: key bindings, the model around the study engine, drawing, and
//! the loop that ties them to a terminal (or to a key script, headless).

pub mod app;
pub mod bounded;
pub mod command;
pub mod drive;
pub mod keys;
pub mod layout;
pub mod robot_run;
pub mod script;
pub mod terminal_caps;
pub mod ui;
pub mod update;
pub mod view;

/// The wall clock, ms since the Unix epoch: the times the record keeps.
pub fn now_ms() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_millis() as u64)
}
