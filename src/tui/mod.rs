//! The participant's terminal: key bindings, the model around the study engine, drawing, and
//! the loop that ties them to a terminal (or to a key script, headless).

pub mod action;
pub mod app;
pub mod keymap;
pub mod robot_run;
pub mod script;
pub mod ui;
pub mod update;
