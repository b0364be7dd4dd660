//! Key bindings as data, one table per mode; the help overlay is drawn from the same tables.
//! Keys not in the table of the current mode are ignored.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use super::command::Command;

/// Which table applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Typing the participant ID.
    IdEntry,
    /// The session (every stage of it).
    Session,
    /// The quit question is open.
    QuitQuestion,
    /// The question whether to take over a session open elsewhere.
    TakeOverQuestion,
    /// The help overlay is open.
    Help,
    /// The robot failed: the experimenter chooses how to go on.
    RobotFault,
    /// A save failed: the session takes no more answers.
    SaveFailed,
    /// The window is too small to show the session: nothing but quitting works.
    TooSmall,
}

/// A key with its modifiers, as bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key {
    /// The key.
    pub code: KeyCode,
    /// Shift, Ctrl, …
    pub modifiers: KeyModifiers,
}

const fn plain(code: KeyCode) -> Key {
    Key {
        code,
        modifiers: KeyModifiers::NONE,
    }
}
const fn shift(code: KeyCode) -> Key {
    Key {
        code,
        modifiers: KeyModifiers::SHIFT,
    }
}
const fn ctrl(c: char) -> Key {
    Key {
        code: KeyCode::Char(c),
        modifiers: KeyModifiers::CONTROL,
    }
}

/// One binding: the key, what it does, and how the help overlay names it.
pub type Binding = (Key, Command, &'static str, &'static str);

/// The session's keys (fixed, so that scripts and instructions can rely on them).
pub const SESSION: &[Binding] = &[
    (
        plain(KeyCode::Left),
        Command::SlideFine(-1),
        "Left",
        "slider −1",
    ),
    (
        plain(KeyCode::Right),
        Command::SlideFine(1),
        "Right",
        "slider +1",
    ),
    (
        shift(KeyCode::Left),
        Command::SlideCoarse(-1),
        "Shift+Left",
        "slider −10",
    ),
    (
        shift(KeyCode::Right),
        Command::SlideCoarse(1),
        "Shift+Right",
        "slider +10",
    ),
    (
        plain(KeyCode::PageDown),
        Command::SlideCoarse(-1),
        "PageDown",
        "slider −10",
    ),
    (
        plain(KeyCode::PageUp),
        Command::SlideCoarse(1),
        "PageUp",
        "slider +10",
    ),
    (
        plain(KeyCode::Up),
        Command::RaiseFine(1),
        "Up",
        "arrowhead up 1 mm (demonstrations)",
    ),
    (
        plain(KeyCode::Down),
        Command::RaiseFine(-1),
        "Down",
        "arrowhead down 1 mm",
    ),
    (
        shift(KeyCode::Up),
        Command::RaiseCoarse(1),
        "Shift+Up",
        "arrowhead up 10 mm",
    ),
    (
        shift(KeyCode::Down),
        Command::RaiseCoarse(-1),
        "Shift+Down",
        "arrowhead down 10 mm",
    ),
    (
        plain(KeyCode::Home),
        Command::SlideMin,
        "Home",
        "slider to the lowest reward",
    ),
    (
        plain(KeyCode::End),
        Command::SlideMax,
        "End",
        "slider to the highest reward",
    ),
    (
        plain(KeyCode::Enter),
        Command::Confirm,
        "Enter",
        "confirm / continue",
    ),
    (
        plain(KeyCode::Backspace),
        Command::Back,
        "Backspace",
        "back to the previous pair",
    ),
    (
        plain(KeyCode::Char(' ')),
        Command::StopRobot,
        "Space",
        "stop the robot at once",
    ),
    (
        plain(KeyCode::Esc),
        Command::StopRobot,
        "Esc",
        "stop the robot at once",
    ),
    (
        plain(KeyCode::Char('p')),
        Command::TogglePolar,
        "p",
        "polar / Cartesian grid",
    ),
    (plain(KeyCode::Char('?')), Command::Help, "?", "this help"),
    (shift(KeyCode::Char('?')), Command::Help, "?", "this help"),
    (
        plain(KeyCode::Char('q')),
        Command::Quit,
        "q",
        "quit (asks first)",
    ),
    (
        ctrl('c'),
        Command::Interrupt,
        "Ctrl+C",
        "quit at once (answers are saved)",
    ),
];

const QUIT_QUESTION: &[Binding] = &[
    (plain(KeyCode::Char('y')), Command::Yes, "y", "quit"),
    (plain(KeyCode::Char('n')), Command::No, "n", "stay"),
    (plain(KeyCode::Esc), Command::No, "Esc", "stay"),
    (ctrl('c'), Command::Interrupt, "Ctrl+C", "quit at once"),
];

const TAKE_OVER_QUESTION: &[Binding] = &[
    (plain(KeyCode::Char('y')), Command::Yes, "y", "take it over"),
    (plain(KeyCode::Char('n')), Command::No, "n", "leave it"),
    (plain(KeyCode::Esc), Command::No, "Esc", "leave it"),
    (ctrl('c'), Command::Interrupt, "Ctrl+C", "quit at once"),
];

const HELP: &[Binding] = &[
    (plain(KeyCode::Esc), Command::No, "Esc", "close"),
    (plain(KeyCode::Char('?')), Command::Help, "?", "close"),
    (shift(KeyCode::Char('?')), Command::Help, "?", "close"),
    (plain(KeyCode::Enter), Command::No, "Enter", "close"),
    (ctrl('c'), Command::Interrupt, "Ctrl+C", "quit at once"),
];

const ROBOT_FAULT: &[Binding] = &[
    (
        plain(KeyCode::Char('s')),
        Command::UseSimulation,
        "s",
        "go on with the simulated robot",
    ),
    (
        plain(KeyCode::Char('q')),
        Command::StopSession,
        "q",
        "stop the session (everything is saved)",
    ),
    (ctrl('c'), Command::Interrupt, "Ctrl+C", "quit at once"),
];

const SAVE_FAILED: &[Binding] = &[(
    ctrl('c'),
    Command::Interrupt,
    "Ctrl+C",
    "end the program (the experimenter)",
)];

const ID_ENTRY: &[Binding] = &[
    (plain(KeyCode::Enter), Command::Confirm, "Enter", "start"),
    (
        plain(KeyCode::Backspace),
        Command::Back,
        "Backspace",
        "delete",
    ),
    (plain(KeyCode::Esc), Command::Quit, "Esc", "leave"),
    (ctrl('c'), Command::Interrupt, "Ctrl+C", "leave at once"),
];

const TOO_SMALL: &[Binding] = &[(
    ctrl('c'),
    Command::Interrupt,
    "Ctrl+C",
    "quit at once (answers are saved)",
)];

/// Keys that mean the same in every mode: Ctrl+L repaints the whole screen, the terminal
/// convention, for text that something else wrote over it (ssh's own `~#` or "Broken pipe"),
/// which the diffed redraws would otherwise leave there.
pub const EVERY_MODE: &[Binding] = &[(ctrl('l'), Command::Redraw, "Ctrl+L", "redraw the screen")];

/// The table of a mode.
pub fn bindings(mode: Mode) -> &'static [Binding] {
    match mode {
        Mode::IdEntry => ID_ENTRY,
        Mode::Session => SESSION,
        Mode::QuitQuestion => QUIT_QUESTION,
        Mode::TakeOverQuestion => TAKE_OVER_QUESTION,
        Mode::Help => HELP,
        Mode::RobotFault => ROBOT_FAULT,
        Mode::SaveFailed => SAVE_FAILED,
        Mode::TooSmall => TOO_SMALL,
    }
}

/// The command of a key event in a mode; `None` for keys that mean nothing there and for key
/// releases (a held key's repeats act, so that a held arrow moves the slider on).
pub fn command_for(mode: Mode, key: KeyEvent) -> Option<Command> {
    if key.kind == KeyEventKind::Release {
        return None;
    }
    // Terminals differ in whether Shift comes with '?'; bindings list both.
    let modifiers =
        key.modifiers & (KeyModifiers::SHIFT | KeyModifiers::CONTROL | KeyModifiers::ALT);
    let found = bindings(mode)
        .iter()
        .chain(EVERY_MODE)
        .find(|(k, ..)| k.code == key.code && k.modifiers == modifiers)
        .map(|&(_, a, ..)| a);
    if found.is_some() || mode != Mode::IdEntry {
        return found;
    }
    match key.code {
        KeyCode::Char(c) if modifiers - KeyModifiers::SHIFT == KeyModifiers::NONE => {
            Some(Command::Type(c))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(code: KeyCode, modifiers: KeyModifiers) -> KeyEvent {
        KeyEvent::new(code, modifiers)
    }

    #[test]
    fn ctrl_l_redraws_in_every_mode() {
        let modes = [
            Mode::IdEntry,
            Mode::Session,
            Mode::QuitQuestion,
            Mode::TakeOverQuestion,
            Mode::Help,
            Mode::RobotFault,
            Mode::SaveFailed,
            Mode::TooSmall,
        ];
        for mode in modes {
            let k = key(KeyCode::Char('l'), KeyModifiers::CONTROL);
            assert_eq!(command_for(mode, k), Some(Command::Redraw), "{mode:?}");
        }
        // A plain l is still typed into the ID.
        let l = key(KeyCode::Char('l'), KeyModifiers::NONE);
        assert_eq!(command_for(Mode::IdEntry, l), Some(Command::Type('l')));
    }

    #[test]
    fn the_documented_keys_do_what_the_issue_says() {
        let s = |c, m| command_for(Mode::Session, key(c, m));
        assert_eq!(
            s(KeyCode::Left, KeyModifiers::NONE),
            Some(Command::SlideFine(-1))
        );
        assert_eq!(
            s(KeyCode::Right, KeyModifiers::SHIFT),
            Some(Command::SlideCoarse(1))
        );
        assert_eq!(
            s(KeyCode::PageDown, KeyModifiers::NONE),
            Some(Command::SlideCoarse(-1))
        );
        assert_eq!(
            s(KeyCode::Home, KeyModifiers::NONE),
            Some(Command::SlideMin)
        );
        assert_eq!(
            s(KeyCode::Enter, KeyModifiers::NONE),
            Some(Command::Confirm)
        );
        assert_eq!(
            s(KeyCode::Backspace, KeyModifiers::NONE),
            Some(Command::Back)
        );
        assert_eq!(
            s(KeyCode::Char('q'), KeyModifiers::NONE),
            Some(Command::Quit)
        );
        assert_eq!(
            s(KeyCode::Char('c'), KeyModifiers::CONTROL),
            Some(Command::Interrupt)
        );
    }

    #[test]
    fn other_keys_and_releases_are_ignored() {
        assert_eq!(
            command_for(Mode::Session, key(KeyCode::Char('x'), KeyModifiers::NONE)),
            None
        );
        assert_eq!(
            command_for(Mode::Session, key(KeyCode::F(5), KeyModifiers::NONE)),
            None
        );
        let mut release = key(KeyCode::Enter, KeyModifiers::NONE);
        release.kind = KeyEventKind::Release;
        assert_eq!(command_for(Mode::Session, release), None);
    }

    #[test]
    fn typing_an_id_takes_characters() {
        let a = command_for(Mode::IdEntry, key(KeyCode::Char('A'), KeyModifiers::SHIFT));
        assert_eq!(a, Some(Command::Type('A')));
        let a = command_for(
            Mode::IdEntry,
            key(KeyCode::Char('c'), KeyModifiers::CONTROL),
        );
        assert_eq!(a, Some(Command::Interrupt));
    }
}
