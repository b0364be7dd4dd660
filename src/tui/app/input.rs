//! From terminal events to commands, in the model's current mode: keys through the key table,
//! clicks, resizes, and pastes (an ID pasted is typed; a paste anywhere else is no answer).

use ratatui::crossterm::event::{Event, MouseButton, MouseEventKind};

use crate::tui::command::Command;
use crate::tui::keys;
use crate::tui::update::{Mode, Model};

/// The commands of a terminal event in the model's current mode. An ID pasted from a message is
/// typed, as its keys would be; a paste anywhere else is no answer (bracketed paste: its lines
/// never reach the keys).
pub(super) fn commands(model: &Model, event: Event) -> Vec<Command> {
    match event {
        Event::Paste(text) if model.mode() == Mode::IdEntry => {
            pasted_id(&text).map(Command::Type).collect()
        }
        event => translate(model, event).into_iter().collect(),
    }
}

/// The characters of a pasted ID: the first line, without spaces or control characters, cut at
/// twice the longest ID (so that the ID screen refuses it as it would the typed text).
fn pasted_id(text: &str) -> impl Iterator<Item = char> + '_ {
    text.trim()
        .lines()
        .next()
        .unwrap_or("")
        .chars()
        .filter(|c| !c.is_control() && !c.is_whitespace())
        .take(2 * crate::study::store::MAX_ID_LEN)
}

/// A printable character bound to nothing where it was typed (where characters are typed they
/// are bound to `Type`).
fn stray(k: ratatui::crossterm::event::KeyEvent) -> Option<Command> {
    use ratatui::crossterm::event::{KeyCode, KeyEventKind, KeyModifiers};
    let plain = k.modifiers - KeyModifiers::SHIFT == KeyModifiers::NONE;
    let printable = matches!(k.code, KeyCode::Char(c) if !c.is_control());
    (plain && printable && k.kind != KeyEventKind::Release).then_some(Command::Stray)
}

/// The command of a terminal event in the model's current mode.
fn translate(model: &Model, ev: Event) -> Option<Command> {
    match ev {
        Event::Key(k) if k.code == crate::tui::script::NEXT => Some(Command::Next),
        Event::Key(k) => keys::command_for(model, k).or_else(|| stray(k)),
        Event::Mouse(m) => match m.kind {
            MouseEventKind::Down(MouseButton::Left) | MouseEventKind::Drag(MouseButton::Left) => {
                Some(Command::Pointer(m.column, m.row))
            }
            _ => None,
        },
        Event::Resize(..) => Some(Command::Redraw),
        Event::Paste(_) => Some(Command::Pasted),
        _ => None,
    }
}
