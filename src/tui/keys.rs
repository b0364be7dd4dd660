//! What the keys do, as data: one list of entries (keys, the command each sends, how the help
//! and the footer name them, and the situations where they work). The key bindings, the footer,
//! the help and the key lines of the questions are all read from this list, and a test presses
//! every key it shows, in every situation, and checks that something happens. Keys not listed
//! for the situation at hand do nothing.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use super::command::Command;
use super::update::{Mode, Model, OnScreen};
use super::words::Words;

mod list;

pub use list::{ENTRIES, Entry};

/// The entries that work in a mode, in order.
pub fn entries(mode: Mode) -> impl Iterator<Item = &'static Entry> {
    ENTRIES.iter().filter(move |e| e.when.contains(&mode))
}

/// The command of a key event where the model is; `None` for keys that mean nothing there and
/// for key releases (a held key's repeats act, so that a held arrow moves the slider on).
pub fn command_for(m: &Model, key: KeyEvent) -> Option<Command> {
    command_in(m.mode(), key)
}

/// The command of a key event in a mode.
pub fn command_in(mode: Mode, key: KeyEvent) -> Option<Command> {
    if key.kind == KeyEventKind::Release {
        return None;
    }
    let modifiers =
        key.modifiers & (KeyModifiers::SHIFT | KeyModifiers::CONTROL | KeyModifiers::ALT);
    let found = entries(mode)
        .flat_map(|e| e.keys)
        .find(|(k, _)| k.code == key.code && k.modifiers == modifiers)
        .map(|&(_, command)| command);
    let typing = matches!(mode, Mode::IdEntry | Mode::Session(OnScreen::Typing));
    if found.is_some() || !typing {
        return found;
    }
    match key.code {
        KeyCode::Char(c) if modifiers - KeyModifiers::SHIFT == KeyModifiers::NONE => {
            Some(Command::Type(c))
        }
        _ => None,
    }
}

/// The short forms of a mode, joined by `gap`: the footer, or a question's key line.
pub fn shorts(mode: Mode, gap: &str, w: &Words) -> String {
    let parts: Vec<&str> = entries(mode).filter_map(|e| e.short(w)).collect();
    parts.join(gap)
}

/// The footer of the session's screen.
pub fn footer(on: OnScreen, w: &Words) -> String {
    format!(" {}", shorts(Mode::Session(on), "  ", w))
}

#[cfg(test)]
mod tests;
