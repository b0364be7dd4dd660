//! The list of key entries itself: every key the participant or the experimenter can press,
//! what it sends, how the screen names it and where it works.

use ratatui::crossterm::event::{KeyCode, KeyModifiers};

use crate::tui::command::Command;
use crate::tui::update::Mode::{self, *};
use crate::tui::update::OnScreen;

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
const fn char(c: char) -> Key {
    plain(KeyCode::Char(c))
}

/// One entry of the list: keys that do one thing, and how the screen names them.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// The keys, each with the command it sends (terminals differ in whether Shift comes with
    /// `?`, so both are listed).
    pub keys: &'static [(Key, Command)],
    /// The keys, as the help writes them.
    pub label: &'static str,
    /// What they do, in the help.
    pub what: &'static str,
    /// The short form, in the footer or a question's key line; `None` to leave it to the help.
    pub short: Option<&'static str>,
    /// Where they work.
    pub when: &'static [Mode],
}

// The session's own screen, by what the participant is doing there.
pub(super) const READING: Mode = Mode::Session(OnScreen::Reading);
pub(super) const REWARDING: Mode = Mode::Session(OnScreen::Rewarding);
pub(super) const DEMONSTRATING: Mode = Mode::Session(OnScreen::Demonstrating);
pub(super) const FEEDBACK: Mode = Mode::Session(OnScreen::Feedback);
pub(super) const ROBOT_DRAWN: Mode = Mode::Session(OnScreen::RobotDrawn);
pub(super) const ARM_MOVING: Mode = Mode::Session(OnScreen::ArmMoving);
pub(super) const DONE: Mode = Mode::Session(OnScreen::Done);
pub(super) const CONSENTING: Mode = Mode::Session(OnScreen::Consenting);
pub(super) const DOCUMENT: Mode = Mode::Session(OnScreen::Document);
pub(super) const CHOOSING: Mode = Mode::Session(OnScreen::Choosing);
pub(super) const CHOOSING_SEVERAL: Mode = Mode::Session(OnScreen::ChoosingSeveral);
pub(super) const TYPING: Mode = Mode::Session(OnScreen::Typing);

const READ_THROUGH: &[Mode] = &[CONSENTING, DOCUMENT];
const CHOICES: &[Mode] = &[CHOOSING, CHOOSING_SEVERAL];
const DIGITS: &[(Key, Command)] = &[
    (char('1'), Command::Pick(0)),
    (char('2'), Command::Pick(1)),
    (char('3'), Command::Pick(2)),
    (char('4'), Command::Pick(3)),
    (char('5'), Command::Pick(4)),
    (char('6'), Command::Pick(5)),
    (char('7'), Command::Pick(6)),
    (char('8'), Command::Pick(7)),
    (char('9'), Command::Pick(8)),
];

const ANSWERING: &[Mode] = &[REWARDING, DEMONSTRATING];
const ALL_BUT_DONE: &[Mode] = &[
    READING,
    REWARDING,
    DEMONSTRATING,
    FEEDBACK,
    ROBOT_DRAWN,
    ARM_MOVING,
];
// Where `?` and `q` work: everywhere on the session's screen but its end and a typed answer
// (where they are typed).
const WITH_HELP_AND_QUIT: &[Mode] = &[
    READING,
    REWARDING,
    DEMONSTRATING,
    FEEDBACK,
    ROBOT_DRAWN,
    ARM_MOVING,
    CONSENTING,
    DOCUMENT,
    CHOOSING,
    CHOOSING_SEVERAL,
];
const QUESTIONS: &[Mode] = &[QuitQuestion, TakeOverQuestion, Help, RobotFault];

/// Builds an entry (the list below reads as a table).
const fn entry(
    keys: &'static [(Key, Command)],
    label: &'static str,
    what: &'static str,
    short: Option<&'static str>,
    when: &'static [Mode],
) -> Entry {
    Entry {
        keys,
        label,
        what,
        short,
        when,
    }
}

/// The list, in the order the help and the footer show it.
pub const ENTRIES: &[Entry] = &[
    entry(
        &[
            (plain(KeyCode::Down), Command::Scroll(1)),
            (plain(KeyCode::Up), Command::Scroll(-1)),
            (plain(KeyCode::PageDown), Command::ScrollPage(1)),
            (plain(KeyCode::PageUp), Command::ScrollPage(-1)),
            (char(' '), Command::ScrollPage(1)),
        ],
        "Down / Up, PageDown / PageUp, Space",
        "read on / back",
        Some("↓↑ PgDn/PgUp read"),
        READ_THROUGH,
    ),
    entry(
        &[(char('a'), Command::Agree)],
        "a",
        "I agree to take part (once read to the end)",
        Some("a I agree"),
        &[CONSENTING],
    ),
    entry(
        &[(char('d'), Command::Decline)],
        "d",
        "I do not want to take part",
        Some("d I decline"),
        &[CONSENTING],
    ),
    entry(
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "Enter",
        "continue",
        Some("Enter continue"),
        &[DOCUMENT],
    ),
    entry(
        &[
            (plain(KeyCode::Up), Command::Move(-1)),
            (plain(KeyCode::Down), Command::Move(1)),
            (plain(KeyCode::Left), Command::Move(-1)),
            (plain(KeyCode::Right), Command::Move(1)),
        ],
        "Up / Down (or Left / Right)",
        "the option before / after",
        Some("↑↓ choose"),
        CHOICES,
    ),
    entry(
        DIGITS,
        "1 … 9",
        "the option of that number",
        Some("1-9"),
        CHOICES,
    ),
    entry(
        &[(char(' '), Command::Toggle)],
        "Space",
        "tick or untick the option",
        Some("Space tick"),
        &[CHOOSING_SEVERAL],
    ),
    entry(
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "Enter",
        "confirm this answer",
        Some("Enter confirm"),
        &[CHOOSING, CHOOSING_SEVERAL, TYPING],
    ),
    entry(
        &[(plain(KeyCode::Backspace), Command::Back)],
        "Backspace",
        "back to the question before",
        Some("Backspace back"),
        CHOICES,
    ),
    // Typing an answer (characters are typed; see `command_for`).
    entry(
        &[(plain(KeyCode::Backspace), Command::Back)],
        "Backspace",
        "delete a character",
        Some("Backspace delete"),
        &[TYPING],
    ),
    entry(
        &[(plain(KeyCode::Up), Command::Move(-1))],
        "Up",
        "back to the question before",
        Some("↑ back"),
        &[TYPING],
    ),
    entry(
        &[(plain(KeyCode::Esc), Command::Quit)],
        "Esc",
        "quit (asks first; your answers are saved)",
        Some("Esc quit"),
        &[TYPING],
    ),
    entry(
        &[
            (plain(KeyCode::Left), Command::SlideFine(-1)),
            (plain(KeyCode::Right), Command::SlideFine(1)),
        ],
        "Left / Right",
        "slider −1 / +1",
        Some("←→ ±1"),
        &[REWARDING],
    ),
    entry(
        &[
            (plain(KeyCode::PageDown), Command::SlideCoarse(-1)),
            (plain(KeyCode::PageUp), Command::SlideCoarse(1)),
            (shift(KeyCode::Left), Command::SlideCoarse(-1)),
            (shift(KeyCode::Right), Command::SlideCoarse(1)),
        ],
        "PageDown / PageUp",
        "slider −10 / +10 (also Shift+Left / Shift+Right)",
        Some("PgDn/PgUp ±10"),
        &[REWARDING],
    ),
    entry(
        &[
            (plain(KeyCode::Home), Command::SlideMin),
            (plain(KeyCode::End), Command::SlideMax),
        ],
        "Home / End",
        "slider to the lowest / highest reward",
        Some("Home/End"),
        &[REWARDING],
    ),
    entry(
        &[
            (plain(KeyCode::Left), Command::SlideFine(-1)),
            (plain(KeyCode::Right), Command::SlideFine(1)),
            (plain(KeyCode::Up), Command::RaiseFine(1)),
            (plain(KeyCode::Down), Command::RaiseFine(-1)),
        ],
        "Arrow keys",
        "move the arrowhead 1 mm",
        Some("←→↑↓ 1 mm"),
        &[DEMONSTRATING],
    ),
    entry(
        &[
            (shift(KeyCode::Left), Command::SlideCoarse(-1)),
            (shift(KeyCode::Right), Command::SlideCoarse(1)),
            (shift(KeyCode::Up), Command::RaiseCoarse(1)),
            (shift(KeyCode::Down), Command::RaiseCoarse(-1)),
        ],
        "Shift+arrows",
        "move the arrowhead 10 mm",
        Some("Shift ×10"),
        &[DEMONSTRATING],
    ),
    entry(
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "Enter",
        "confirm this answer",
        Some("Enter confirm"),
        ANSWERING,
    ),
    entry(
        &[(plain(KeyCode::Backspace), Command::Back)],
        "Backspace",
        "back to the previous move of this part",
        Some("Backspace back"),
        ANSWERING,
    ),
    entry(
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "Enter",
        "the next move",
        Some("Enter next"),
        &[FEEDBACK],
    ),
    entry(
        &[(plain(KeyCode::Backspace), Command::Back)],
        "Backspace",
        "change this answer",
        Some("Backspace change it"),
        &[FEEDBACK],
    ),
    entry(
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "Enter",
        "continue",
        Some("Enter continue"),
        &[READING],
    ),
    entry(
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "Enter",
        "show the robot's whole path",
        Some("Enter whole path"),
        &[ROBOT_DRAWN],
    ),
    entry(
        &[
            (char(' '), Command::StopRobot),
            (plain(KeyCode::Esc), Command::StopRobot),
        ],
        "Space / Esc",
        "stop the robot at once",
        Some("Space/Esc stop the robot"),
        &[ROBOT_DRAWN, ARM_MOVING],
    ),
    entry(
        &[(char('p'), Command::TogglePolar)],
        "p",
        "polar / Cartesian grid",
        None,
        ALL_BUT_DONE,
    ),
    entry(
        &[
            (char('?'), Command::Help),
            (shift(KeyCode::Char('?')), Command::Help),
        ],
        "?",
        "this help",
        Some("? help"),
        WITH_HELP_AND_QUIT,
    ),
    entry(
        &[(char('q'), Command::Quit)],
        "q",
        "quit (asks first; your answers are saved)",
        Some("q quit"),
        WITH_HELP_AND_QUIT,
    ),
    entry(
        &[
            (plain(KeyCode::Enter), Command::Confirm),
            (char('q'), Command::Quit),
        ],
        "Enter or q",
        "leave",
        Some("Enter or q leave"),
        &[DONE],
    ),
    entry(
        &[(ctrl('c'), Command::Interrupt)],
        "Ctrl+C",
        "quit at once (your answers are saved)",
        None,
        &[
            READING,
            REWARDING,
            DEMONSTRATING,
            FEEDBACK,
            ROBOT_DRAWN,
            ARM_MOVING,
            DONE,
            CONSENTING,
            DOCUMENT,
            CHOOSING,
            CHOOSING_SEVERAL,
            TYPING,
            TooSmall,
        ],
    ),
    // Typing an ID (characters are typed; see `command_for`).
    entry(
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "Enter",
        "start",
        Some("Enter start"),
        &[IdEntry],
    ),
    entry(
        &[(plain(KeyCode::Backspace), Command::Back)],
        "Backspace",
        "delete",
        Some("Backspace delete"),
        &[IdEntry],
    ),
    entry(
        &[(plain(KeyCode::Esc), Command::Quit)],
        "Esc",
        "leave",
        Some("Esc leave"),
        &[IdEntry],
    ),
    entry(
        &[(ctrl('c'), Command::Interrupt)],
        "Ctrl+C",
        "leave at once",
        None,
        &[IdEntry],
    ),
    // The questions, each answered by its own keys.
    entry(
        &[(char('y'), Command::Yes)],
        "y",
        "quit",
        Some("y = quit"),
        &[QuitQuestion],
    ),
    entry(
        &[(char('n'), Command::No), (plain(KeyCode::Esc), Command::No)],
        "n / Esc",
        "stay",
        Some("n = stay"),
        &[QuitQuestion],
    ),
    entry(
        &[(char('y'), Command::Yes)],
        "y",
        "take it over",
        Some("y = take it over"),
        &[TakeOverQuestion],
    ),
    entry(
        &[(char('n'), Command::No), (plain(KeyCode::Esc), Command::No)],
        "n / Esc",
        "leave it",
        Some("n = leave it"),
        &[TakeOverQuestion],
    ),
    entry(
        &[
            (plain(KeyCode::Esc), Command::No),
            (char('?'), Command::Help),
            (shift(KeyCode::Char('?')), Command::Help),
            (plain(KeyCode::Enter), Command::No),
        ],
        "Esc or ?",
        "close",
        Some("Esc or ? closes this help."),
        &[Help],
    ),
    entry(
        &[(char('s'), Command::UseSimulation)],
        "s",
        "go on with the simulated robot",
        Some("s = go on with the simulated robot"),
        &[RobotFault],
    ),
    entry(
        &[(char('q'), Command::StopSession)],
        "q",
        "stop the session (everything is saved)",
        Some("q = stop the session"),
        &[RobotFault],
    ),
    entry(
        &[(ctrl('c'), Command::Interrupt)],
        "Ctrl+C",
        "quit at once",
        None,
        QUESTIONS,
    ),
    entry(
        &[(ctrl('c'), Command::Interrupt)],
        "Ctrl+C",
        "end the program (the experimenter)",
        None,
        &[SaveFailed],
    ),
    // Ctrl+L repaints the whole screen, the terminal convention, for text that something else
    // wrote over it (ssh's own `~#` or "Broken pipe"), which the diffed redraws would leave.
    entry(
        &[(ctrl('l'), Command::Redraw)],
        "Ctrl+L",
        "redraw the whole screen",
        None,
        &Mode::ALL,
    ),
];
