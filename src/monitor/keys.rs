//! The monitor's keys, as data: what each does ([`Act`]), and how the foot line names it. The
//! loop looks a key up here; `view::update` does what it says.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

/// What a key does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Act {
    /// Leave the monitor.
    Quit,
    /// Scroll by this many rows (negative: up).
    Scroll(i32),
    /// Scroll by this many pages.
    Page(i32),
    /// To the first row.
    Top,
    /// To the last page.
    Bottom,
    /// The next order.
    Sort,
    /// The next kind of rows shown.
    Show,
    /// The next group shown (all, target, control).
    Group,
    /// The next site shown (all, then each).
    Site,
    /// Show or hide the audit log's notices.
    Audit,
}

/// One binding: the keys, what they do, and how the foot line names them.
#[derive(Debug, Clone, Copy)]
pub struct Binding {
    /// The keys (with Ctrl where `ctrl`).
    pub keys: &'static [KeyCode],
    /// Whether Ctrl is held.
    pub ctrl: bool,
    /// What they do.
    pub act: Act,
    /// The keys as the foot line names them (`None`: not named there).
    pub label: Option<&'static str>,
    /// What they do, as the foot line says it.
    pub what: &'static str,
}

/// The monitor's keys, as data: the loop looks a key up here, the foot line is written from it.
pub const KEYS: &[Binding] = &[
    Binding {
        keys: &[KeyCode::Down],
        ctrl: false,
        act: Act::Scroll(1),
        label: Some("↑↓ PgUp/Dn"),
        what: "scroll",
    },
    Binding {
        keys: &[KeyCode::Up],
        ctrl: false,
        act: Act::Scroll(-1),
        label: None,
        what: "up",
    },
    Binding {
        keys: &[KeyCode::PageDown, KeyCode::Char(' ')],
        ctrl: false,
        act: Act::Page(1),
        label: None,
        what: "page down",
    },
    Binding {
        keys: &[KeyCode::PageUp],
        ctrl: false,
        act: Act::Page(-1),
        label: None,
        what: "page up",
    },
    Binding {
        keys: &[KeyCode::Home],
        ctrl: false,
        act: Act::Top,
        label: None,
        what: "first row",
    },
    Binding {
        keys: &[KeyCode::End],
        ctrl: false,
        act: Act::Bottom,
        label: None,
        what: "last row",
    },
    Binding {
        keys: &[KeyCode::Char('s')],
        ctrl: false,
        act: Act::Sort,
        label: Some("s"),
        what: "sort",
    },
    Binding {
        keys: &[KeyCode::Char('f')],
        ctrl: false,
        act: Act::Show,
        label: Some("f"),
        what: "flag",
    },
    Binding {
        keys: &[KeyCode::Char('g')],
        ctrl: false,
        act: Act::Group,
        label: Some("g"),
        what: "group",
    },
    Binding {
        keys: &[KeyCode::Char('t')],
        ctrl: false,
        act: Act::Site,
        label: Some("t"),
        what: "site",
    },
    Binding {
        keys: &[KeyCode::Char('a')],
        ctrl: false,
        act: Act::Audit,
        label: Some("a"),
        what: "audit",
    },
    Binding {
        keys: &[KeyCode::Char('q'), KeyCode::Esc],
        ctrl: false,
        act: Act::Quit,
        label: Some("q"),
        what: "quit",
    },
    Binding {
        keys: &[KeyCode::Char('c')],
        ctrl: true,
        act: Act::Quit,
        label: None,
        what: "quit",
    },
];

/// What `key` does, if anything (key releases do nothing).
pub fn act_for(key: &KeyEvent) -> Option<Act> {
    if key.kind == KeyEventKind::Release {
        return None;
    }
    let ctrl = key.modifiers.contains(KeyModifiers::CONTROL);
    KEYS.iter()
        .find(|b| b.ctrl == ctrl && b.keys.contains(&key.code))
        .map(|b| b.act)
}
