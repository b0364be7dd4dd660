//! The list of key entries itself: every key the participant or the experimenter can press,
//! what it sends, how the screen names it and where it works.

use ratatui::crossterm::event::{KeyCode, KeyModifiers};

use crate::tui::command::Command;
use crate::tui::update::Mode::{self, *};
use crate::tui::update::OnScreen;
use crate::tui::words::Words;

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

/// One entry of the list: keys that do one thing, and how the screen names them (in the words
/// table, under `keys.ID.label`, `.what` and `.short`: `crate::tui::words`).
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// Its name in the words table.
    pub id: &'static str,
    /// The keys, each with the command it sends (terminals differ in whether Shift comes with
    /// `?`, so both are listed).
    pub keys: &'static [(Key, Command)],
    /// Whether it has a short form, in the footer or a question's key line (else only the help
    /// names it).
    pub short: bool,
    /// Where they work.
    pub when: &'static [Mode],
}

impl Entry {
    /// The keys, as the help writes them.
    pub fn label<'w>(&self, w: &'w Words) -> &'w str {
        w.get(&format!("keys.{}.label", self.id))
    }
    /// What they do, in the help.
    pub fn what<'w>(&self, w: &'w Words) -> &'w str {
        w.get(&format!("keys.{}.what", self.id))
    }
    /// The short form, if it has one.
    pub fn short<'w>(&self, w: &'w Words) -> Option<&'w str> {
        self.short
            .then(|| w.get(&format!("keys.{}.short", self.id)))
    }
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
    id: &'static str,
    keys: &'static [(Key, Command)],
    short: bool,
    when: &'static [Mode],
) -> Entry {
    Entry {
        id,
        keys,
        short,
        when,
    }
}

/// The list, in the order the help and the footer show it.
pub const ENTRIES: &[Entry] = &[
    entry(
        "read",
        &[
            (plain(KeyCode::Down), Command::Scroll(1)),
            (plain(KeyCode::Up), Command::Scroll(-1)),
            (plain(KeyCode::PageDown), Command::ScrollPage(1)),
            (plain(KeyCode::PageUp), Command::ScrollPage(-1)),
            (char(' '), Command::ScrollPage(1)),
        ],
        true,
        READ_THROUGH,
    ),
    entry("agree", &[(char('a'), Command::Agree)], true, &[CONSENTING]),
    entry(
        "decline",
        &[(char('d'), Command::Decline)],
        true,
        &[CONSENTING],
    ),
    entry(
        "doc_continue",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        true,
        &[DOCUMENT],
    ),
    entry(
        "choose",
        &[
            (plain(KeyCode::Up), Command::Move(-1)),
            (plain(KeyCode::Down), Command::Move(1)),
            (plain(KeyCode::Left), Command::Move(-1)),
            (plain(KeyCode::Right), Command::Move(1)),
        ],
        true,
        CHOICES,
    ),
    entry("digits", DIGITS, true, CHOICES),
    entry(
        "tick",
        &[(char(' '), Command::Toggle)],
        true,
        &[CHOOSING_SEVERAL],
    ),
    entry(
        "question_confirm",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        true,
        &[CHOOSING, CHOOSING_SEVERAL, TYPING],
    ),
    entry(
        "question_back",
        &[(plain(KeyCode::Backspace), Command::Back)],
        true,
        CHOICES,
    ),
    // Typing an answer (characters are typed; see `command_for`).
    entry(
        "typed_delete",
        &[(plain(KeyCode::Backspace), Command::Back)],
        true,
        &[TYPING],
    ),
    entry(
        "typed_back",
        &[(plain(KeyCode::Up), Command::Move(-1))],
        true,
        &[TYPING],
    ),
    entry(
        "typed_quit",
        &[(plain(KeyCode::Esc), Command::Quit)],
        true,
        &[TYPING],
    ),
    entry(
        "slider_fine",
        &[
            (plain(KeyCode::Left), Command::SlideFine(-1)),
            (plain(KeyCode::Right), Command::SlideFine(1)),
        ],
        true,
        &[REWARDING],
    ),
    entry(
        "slider_coarse",
        &[
            (plain(KeyCode::PageDown), Command::SlideCoarse(-1)),
            (plain(KeyCode::PageUp), Command::SlideCoarse(1)),
            (shift(KeyCode::Left), Command::SlideCoarse(-1)),
            (shift(KeyCode::Right), Command::SlideCoarse(1)),
        ],
        true,
        &[REWARDING],
    ),
    entry(
        "slider_ends",
        &[
            (plain(KeyCode::Home), Command::SlideMin),
            (plain(KeyCode::End), Command::SlideMax),
        ],
        true,
        &[REWARDING],
    ),
    entry(
        "arrow_fine",
        &[
            (plain(KeyCode::Left), Command::SlideFine(-1)),
            (plain(KeyCode::Right), Command::SlideFine(1)),
            (plain(KeyCode::Up), Command::RaiseFine(1)),
            (plain(KeyCode::Down), Command::RaiseFine(-1)),
        ],
        true,
        &[DEMONSTRATING],
    ),
    entry(
        "arrow_coarse",
        &[
            (shift(KeyCode::Left), Command::SlideCoarse(-1)),
            (shift(KeyCode::Right), Command::SlideCoarse(1)),
            (shift(KeyCode::Up), Command::RaiseCoarse(1)),
            (shift(KeyCode::Down), Command::RaiseCoarse(-1)),
        ],
        true,
        &[DEMONSTRATING],
    ),
    entry(
        "answer_confirm",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        true,
        ANSWERING,
    ),
    entry(
        "answer_back",
        &[(plain(KeyCode::Backspace), Command::Back)],
        true,
        ANSWERING,
    ),
    entry(
        "feedback_next",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        true,
        &[FEEDBACK],
    ),
    entry(
        "feedback_change",
        &[(plain(KeyCode::Backspace), Command::Back)],
        true,
        &[FEEDBACK],
    ),
    entry(
        "reading_continue",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        true,
        &[READING],
    ),
    entry(
        "whole_path",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        true,
        &[ROBOT_DRAWN],
    ),
    entry(
        "stop_robot",
        &[
            (char(' '), Command::StopRobot),
            (plain(KeyCode::Esc), Command::StopRobot),
        ],
        true,
        &[ROBOT_DRAWN, ARM_MOVING],
    ),
    entry(
        "polar",
        &[(char('p'), Command::TogglePolar)],
        false,
        ALL_BUT_DONE,
    ),
    entry(
        "help",
        &[
            (char('?'), Command::Help),
            (shift(KeyCode::Char('?')), Command::Help),
        ],
        true,
        WITH_HELP_AND_QUIT,
    ),
    entry(
        "quit",
        &[(char('q'), Command::Quit)],
        true,
        WITH_HELP_AND_QUIT,
    ),
    entry(
        "done_leave",
        &[
            (plain(KeyCode::Enter), Command::Confirm),
            (char('q'), Command::Quit),
        ],
        true,
        &[DONE],
    ),
    entry(
        "interrupt",
        &[(ctrl('c'), Command::Interrupt)],
        false,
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
        "id_start",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        true,
        &[IdEntry],
    ),
    entry(
        "id_delete",
        &[(plain(KeyCode::Backspace), Command::Back)],
        true,
        &[IdEntry],
    ),
    entry(
        "id_leave",
        &[(plain(KeyCode::Esc), Command::Quit)],
        true,
        &[IdEntry],
    ),
    entry(
        "id_interrupt",
        &[(ctrl('c'), Command::Interrupt)],
        false,
        &[IdEntry],
    ),
    // The questions, each answered by its own keys.
    entry(
        "quit_yes",
        &[(char('y'), Command::Yes)],
        true,
        &[QuitQuestion],
    ),
    entry(
        "quit_no",
        &[(char('n'), Command::No), (plain(KeyCode::Esc), Command::No)],
        true,
        &[QuitQuestion],
    ),
    entry(
        "take_over_yes",
        &[(char('y'), Command::Yes)],
        true,
        &[TakeOverQuestion],
    ),
    entry(
        "take_over_no",
        &[(char('n'), Command::No), (plain(KeyCode::Esc), Command::No)],
        true,
        &[TakeOverQuestion],
    ),
    entry(
        "help_close",
        &[
            (plain(KeyCode::Esc), Command::No),
            (char('?'), Command::Help),
            (shift(KeyCode::Char('?')), Command::Help),
            (plain(KeyCode::Enter), Command::No),
        ],
        true,
        &[Help],
    ),
    entry(
        "fault_simulation",
        &[(char('s'), Command::UseSimulation)],
        true,
        &[RobotFault],
    ),
    entry(
        "fault_stop",
        &[(char('q'), Command::StopSession)],
        true,
        &[RobotFault],
    ),
    entry(
        "question_interrupt",
        &[(ctrl('c'), Command::Interrupt)],
        false,
        QUESTIONS,
    ),
    entry(
        "save_failed_interrupt",
        &[(ctrl('c'), Command::Interrupt)],
        false,
        &[SaveFailed],
    ),
    // Ctrl+L repaints the whole screen, the terminal convention, for text that something else
    // wrote over it (ssh's own `~#` or "Broken pipe"), which the diffed redraws would leave.
    entry("redraw", &[(ctrl('l'), Command::Redraw)], false, &Mode::ALL),
];
