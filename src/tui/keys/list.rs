//! The list of key entries itself: every key the participant or the experimenter can press,
//! what it sends, what the screen says it does (in English, beside it) and where it works.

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

/// One entry of the list: keys that do one thing, how the screen names them (written from the
/// keys themselves: `tui::keys::label`) and what it says they do. The English is here, beside
/// the binding; a protocol's `text` translates it under `keys.ID.what` and `keys.ID.short`.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// Its name in a protocol's `text` table.
    pub id: &'static str,
    /// The keys, each with the command it sends (terminals differ in whether Shift comes with
    /// `?`, so both are listed).
    pub keys: &'static [(Key, Command)],
    /// What they do, as the help says it (English).
    pub what: &'static str,
    /// The short form, in the footer or a question's key line: how many of the keys it names
    /// (the rest are their aliases) and the words after them (English). `None`: only the help
    /// names them.
    pub short: Option<(usize, &'static str)>,
    /// Where they work.
    pub when: &'static [Mode],
}

impl Entry {
    /// What they do, in the help.
    pub fn what<'w>(&self, w: &'w Words) -> &'w str {
        w.named(&self.what_name(), self.what)
    }

    /// The words of the short form after the keys, if it has one.
    pub fn short_words<'w>(&self, w: &'w Words) -> Option<(usize, &'w str)> {
        let (named, english) = self.short?;
        Some((named, w.named(&self.short_name(), english)))
    }

    /// The name of [`Entry::what`] in a protocol's `text`.
    pub fn what_name(&self) -> String {
        format!("keys.{}.what", self.id)
    }

    /// The name of the short form's words in a protocol's `text`.
    pub fn short_name(&self) -> String {
        format!("keys.{}.short", self.id)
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
const QUESTIONS: &[Mode] = &[
    QuitQuestion,
    DeclineQuestion,
    TakeOverQuestion,
    Help,
    RobotFault,
];

/// Builds an entry (the list below reads as a table).
const fn entry(
    id: &'static str,
    keys: &'static [(Key, Command)],
    what: &'static str,
    short: Option<(usize, &'static str)>,
    when: &'static [Mode],
) -> Entry {
    Entry {
        id,
        keys,
        what,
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
        "read on / back",
        Some((4, "read")),
        READ_THROUGH,
    ),
    entry(
        "agree",
        &[(char('a'), Command::Agree)],
        "I agree to take part (once read to the end)",
        Some((1, "I agree")),
        &[CONSENTING],
    ),
    entry(
        "decline",
        &[(char('d'), Command::Decline)],
        "I do not want to take part",
        Some((1, "I decline")),
        &[CONSENTING],
    ),
    entry(
        "doc_continue",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "continue",
        Some((1, "continue")),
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
        "the option before / after",
        Some((2, "choose")),
        CHOICES,
    ),
    entry(
        "digits",
        DIGITS,
        "the option of that number",
        Some((9, "")),
        CHOICES,
    ),
    entry(
        "tick",
        &[(char(' '), Command::Toggle)],
        "tick or untick the option",
        Some((1, "tick")),
        &[CHOOSING_SEVERAL],
    ),
    entry(
        "question_confirm",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "confirm this answer",
        Some((1, "confirm")),
        &[CHOOSING, CHOOSING_SEVERAL, TYPING],
    ),
    entry(
        "question_back",
        &[(plain(KeyCode::Backspace), Command::Back)],
        "back to the question before",
        Some((1, "back")),
        CHOICES,
    ),
    // Typing an answer (characters are typed; see `command_for`).
    entry(
        "typed_delete",
        &[(plain(KeyCode::Backspace), Command::Back)],
        "delete a character",
        Some((1, "delete")),
        &[TYPING],
    ),
    entry(
        "typed_back",
        &[(plain(KeyCode::Up), Command::Move(-1))],
        "back to the question before",
        Some((1, "back")),
        &[TYPING],
    ),
    entry(
        "typed_quit",
        &[(plain(KeyCode::Esc), Command::Quit)],
        "quit (asks first; your answers are saved)",
        Some((1, "quit")),
        &[TYPING],
    ),
    entry(
        "slider_fine",
        &[
            (plain(KeyCode::Left), Command::SlideFine(-1)),
            (plain(KeyCode::Right), Command::SlideFine(1)),
        ],
        "slider −1 / +1",
        Some((2, "±1")),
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
        "slider −10 / +10",
        Some((2, "±10")),
        &[REWARDING],
    ),
    entry(
        "slider_ends",
        &[
            (plain(KeyCode::Home), Command::SlideMin),
            (plain(KeyCode::End), Command::SlideMax),
        ],
        "slider to the lowest / highest reward",
        Some((2, "")),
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
        "move the arrowhead 1 mm",
        Some((4, "1 mm")),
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
        "move the arrowhead 10 mm",
        Some((4, "×10")),
        &[DEMONSTRATING],
    ),
    entry(
        "answer_confirm",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "confirm this answer",
        Some((1, "confirm")),
        ANSWERING,
    ),
    entry(
        "answer_back",
        &[(plain(KeyCode::Backspace), Command::Back)],
        "back to the previous move of this part",
        Some((1, "back")),
        ANSWERING,
    ),
    entry(
        "feedback_next",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "the next move",
        Some((1, "next")),
        &[FEEDBACK],
    ),
    entry(
        "feedback_change",
        &[(plain(KeyCode::Backspace), Command::Back)],
        "change this answer",
        Some((1, "change it")),
        &[FEEDBACK],
    ),
    entry(
        "reading_continue",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "continue",
        Some((1, "continue")),
        &[READING],
    ),
    entry(
        "whole_path",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "show the robot's whole path",
        Some((1, "whole path")),
        &[ROBOT_DRAWN],
    ),
    entry(
        "stop_robot",
        &[
            (char(' '), Command::StopRobot),
            (plain(KeyCode::Esc), Command::StopRobot),
        ],
        "stop the robot at once",
        Some((2, "stop the robot")),
        &[ROBOT_DRAWN, ARM_MOVING],
    ),
    entry(
        "polar",
        &[(char('p'), Command::TogglePolar)],
        "polar / Cartesian grid",
        None,
        ALL_BUT_DONE,
    ),
    entry(
        "help",
        &[
            (char('?'), Command::Help),
            (shift(KeyCode::Char('?')), Command::Help),
        ],
        "this help",
        Some((1, "help")),
        WITH_HELP_AND_QUIT,
    ),
    entry(
        "quit",
        &[(char('q'), Command::Quit)],
        "quit (asks first; your answers are saved)",
        Some((1, "quit")),
        WITH_HELP_AND_QUIT,
    ),
    entry(
        "done_leave",
        &[
            (plain(KeyCode::Enter), Command::Confirm),
            (char('q'), Command::Quit),
        ],
        "leave",
        Some((2, "leave")),
        &[DONE],
    ),
    entry(
        "interrupt",
        &[(ctrl('c'), Command::Interrupt)],
        "quit, asking first as q does (answers are saved)",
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
        "id_start",
        &[(plain(KeyCode::Enter), Command::Confirm)],
        "start",
        Some((1, "start")),
        &[IdEntry],
    ),
    entry(
        "id_delete",
        &[(plain(KeyCode::Backspace), Command::Back)],
        "delete",
        Some((1, "delete")),
        &[IdEntry],
    ),
    entry(
        "id_leave",
        &[(plain(KeyCode::Esc), Command::Quit)],
        "leave",
        Some((1, "leave")),
        &[IdEntry],
    ),
    entry(
        "id_interrupt",
        &[(ctrl('c'), Command::Interrupt)],
        "leave at once",
        None,
        &[IdEntry],
    ),
    // The questions, each answered by its own keys.
    entry(
        "quit_yes",
        &[(char('y'), Command::Yes)],
        "quit",
        Some((1, "= quit")),
        &[QuitQuestion],
    ),
    entry(
        "quit_no",
        &[(char('n'), Command::No), (plain(KeyCode::Esc), Command::No)],
        "stay",
        Some((1, "= stay")),
        &[QuitQuestion],
    ),
    entry(
        "decline_yes",
        &[(char('y'), Command::Yes)],
        "decline: the session ends and keeps nothing",
        Some((1, "= decline")),
        &[DeclineQuestion],
    ),
    entry(
        "decline_no",
        &[(char('n'), Command::No), (plain(KeyCode::Esc), Command::No)],
        "back to the consent form",
        Some((1, "= back to the form")),
        &[DeclineQuestion],
    ),
    entry(
        "take_over_yes",
        &[(char('y'), Command::Yes)],
        "take it over",
        Some((1, "= take it over")),
        &[TakeOverQuestion],
    ),
    entry(
        "take_over_no",
        &[(char('n'), Command::No), (plain(KeyCode::Esc), Command::No)],
        "leave it",
        Some((1, "= leave it")),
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
        "close",
        Some((2, "closes this help.")),
        &[Help],
    ),
    entry(
        "fault_simulation",
        &[(char('s'), Command::UseSimulation)],
        "go on with the simulated robot",
        Some((1, "= go on with the simulated robot")),
        &[RobotFault],
    ),
    entry(
        "fault_stop",
        &[(char('q'), Command::StopSession)],
        "stop the session (everything is saved)",
        Some((1, "= stop the session")),
        &[RobotFault],
    ),
    entry(
        "question_interrupt",
        &[(ctrl('c'), Command::Interrupt)],
        "quit at once",
        None,
        QUESTIONS,
    ),
    entry(
        "save_failed_interrupt",
        &[(ctrl('c'), Command::Interrupt)],
        "end the program (the experimenter)",
        None,
        &[SaveFailed],
    ),
    // Ctrl+L repaints the whole screen, the terminal convention, for text that something else
    // wrote over it (ssh's own `~#` or "Broken pipe"), which the diffed redraws would leave.
    entry(
        "redraw",
        &[(ctrl('l'), Command::Redraw)],
        "redraw the whole screen",
        None,
        &Mode::ALL,
    ),
];
