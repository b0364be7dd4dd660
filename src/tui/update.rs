//! The screen's state around the study engine (which screen, overlays, grid style, the robot's
//! turn) and `update`, the one place that changes it: every key, tick and result of the loop's
//! effects (a save that failed, the robot's progress and report, an opened session, the
//! window's new size) arrives here as a [`Message`]. No I/O.

mod message;
mod mode;
mod overlay_keys;
mod session_keys;
mod step_keys;
pub mod turn;

use super::command::Command;
use super::words::Words;
use crate::study::open::OpenError;
use crate::study::store::{MAX_ID_LEN, StoreError};
use crate::study::{Effect, Input, Session, Stage};
use crate::tui::words::Word;
pub use message::{AppEffect, Message, Opening, SaveFailure};
pub use mode::{Mode, OnScreen};
pub use session_keys::{PASTE_GAP_MS, QUICKEST_ANSWER_MS};
pub use turn::Run;

/// States of a trajectory drawn per animation tick.
pub const STEPS_PER_TICK: usize = 4;

/// What fills the screen.
#[derive(Debug)]
pub enum Screen {
    /// Asking for the participant ID.
    IdEntry {
        /// What has been typed.
        text: String,
        /// Why the last ID was refused.
        error: Option<String>,
    },
    /// The participant's session.
    Session(Box<Session>),
}

/// A window over the screen. (The robot's fault is not one of them: it is a state of the
/// engine's robot turn, [`crate::study::Turn::Faulted`], and the screen shows its choice from
/// there.)
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Overlay {
    /// The key help.
    Help,
    /// "Quit now?"
    QuitQuestion,
    /// "Decline to take part?": declining cannot be undone, so it is asked first.
    DeclineQuestion,
    /// Saving failed with this message: the session takes no more answers.
    SaveFailed(String),
    /// This participant's session is open elsewhere: take it over?
    TakeOver(String),
}

/// Everything the screen shows. Only `update` (this module) writes it; the rest reads.
#[derive(Debug)]
pub struct Model {
    screen: Screen,
    overlay: Option<Overlay>,
    /// Polar grid instead of Cartesian.
    polar: bool,
    /// The robot's run as drawn (the engine holds where the run is).
    run: Option<Run>,
    /// Complete animations at once (headless runs).
    instant: bool,
    /// A one-line notice for the participant.
    notice: Option<String>,
    /// The terminal's size at the last draw (for mapping mouse clicks, and the too-small rule).
    size: (u16, u16),
    /// How far a step's document is scrolled, in rows (0 whenever the stage changes).
    scroll: u16,
    /// When the record was last saved (ms), as the loop reported it.
    saved_ms: Option<u64>,
    /// The words the screen is written in: the session's protocol's, or before a session the
    /// run's.
    words: Words,
    /// Whether the keys are a person's at a terminal (not a script's): an Enter that cannot be
    /// deliberate then confirms nothing (`session_keys::deliberate`).
    guarded: bool,
    /// When a printable key that meant nothing was last typed (ms).
    stray_ms: Option<u64>,
}

impl Model {
    /// A model showing `screen`; `instant` completes the robot's drawings at once (headless).
    pub fn new(screen: Screen, instant: bool) -> Model {
        Model {
            screen,
            overlay: None,
            polar: false,
            run: None,
            instant,
            notice: None,
            size: (80, 24),
            scroll: 0,
            saved_ms: None,
            words: Words::english(),
            guarded: false,
            stray_ms: None,
        }
        .with_session_words()
    }

    /// The model with the words of the run's protocol, for the screens before a session opens.
    pub fn with_words(mut self, words: Words) -> Model {
        self.words = words;
        self.with_session_words()
    }

    /// The model for keys typed by a person at a terminal: an Enter too soon after the move
    /// appeared, or right after a key that did nothing (a paste the terminal did not mark),
    /// confirms nothing and the screen says why. A key script's keys are all deliberate.
    pub fn guarding_keys(mut self) -> Model {
        self.guarded = true;
        self
    }

    /// The words the screen is written in.
    pub fn words(&self) -> &Words {
        &self.words
    }

    /// A session's screen is written in its own protocol's words (a resumed record's, which may
    /// not be the run's).
    fn with_session_words(mut self) -> Model {
        if let Screen::Session(s) = &self.screen {
            self.words = Words::lenient(&s.protocol().file.text);
        }
        self
    }

    /// How far the step on screen is scrolled, in rows.
    pub fn scroll(&self) -> u16 {
        self.scroll
    }

    /// The current screen.
    pub fn screen(&self) -> &Screen {
        &self.screen
    }

    /// The overlay open, if any.
    pub fn overlay(&self) -> Option<&Overlay> {
        self.overlay.as_ref()
    }

    /// Whether the grid is polar.
    pub fn polar(&self) -> bool {
        self.polar
    }

    /// The notice for the participant, if any.
    pub fn notice(&self) -> Option<&str> {
        self.notice.as_deref()
    }

    /// The terminal's size at the last frame.
    pub fn size(&self) -> (u16, u16) {
        self.size
    }

    /// Why saving failed, once it has: the session then takes no more answers.
    pub fn save_failure(&self) -> Option<&str> {
        match &self.overlay {
            Some(Overlay::SaveFailed(why)) => Some(why),
            _ => None,
        }
    }

    /// The session, when one is open.
    pub fn session(&self) -> Option<&Session> {
        match &self.screen {
            Screen::Session(s) => Some(s),
            Screen::IdEntry { .. } => None,
        }
    }

    /// Whether the robot's run is under way on the screen (the loop then ticks).
    pub fn animating(&self) -> bool {
        self.run_under_way()
    }

    /// Whether the robot's run is being drawn by the clock (the simulated robot's, on a screen
    /// large enough to show it): a paced key script waits for it to end.
    pub fn drawing_run(&self) -> bool {
        self.drawing() && self.mode() != Mode::TooSmall
    }

    /// When the record was last saved (ms since the Unix epoch), as the loop reported it.
    pub fn saved_ms(&self) -> Option<u64> {
        self.saved_ms
    }

    /// Feeds an engine input and translates its effects: the keys' way into the engine (and,
    /// through [`Message::Input`], a simulated teacher's).
    /// Nothing reaches the engine after a failed save.
    pub(in crate::tui) fn input(&mut self, input: Input, now_ms: u64) -> Vec<AppEffect> {
        if self.save_failure().is_some() {
            return vec![];
        }
        let Screen::Session(session) = &mut self.screen else {
            return vec![];
        };
        let before = session.stage();
        let effects = session.apply(input, now_ms);
        if session.stage() != before {
            self.scroll = 0;
        }
        self.engine_effects(effects)
    }

    /// Translates engine effects; a robot run asked for is drawn from its first waypoint.
    fn engine_effects(&mut self, effects: Vec<Effect>) -> Vec<AppEffect> {
        effects
            .into_iter()
            .map(|e| match e {
                Effect::Save => AppEffect::Save,
                Effect::Allocate => AppEffect::Allocate,
                Effect::StopRobot => AppEffect::StopRobot,
                Effect::RunRobot { waypoints, ideal } => {
                    if let Some(Stage::Learnt { phase, .. }) = self.session().map(Session::stage) {
                        self.run = Some(Run::new(phase, waypoints.clone(), ideal));
                    }
                    AppEffect::RunRobot(waypoints)
                }
            })
            .collect()
    }
}

/// Applies one message at time `now_ms`: a command, or the result of an effect.
pub fn update(m: &mut Model, message: impl Into<Message>, now_ms: u64) -> Vec<AppEffect> {
    match message.into() {
        Message::Command(command) => command_update(m, command, now_ms),
        Message::Input(input) => m.input(input, now_ms),
        Message::Resized(width, height) => m.resized(width, height, now_ms),
        Message::Opened {
            id,
            take_over,
            result,
        } => opened(m, id, take_over, result),
        Message::Allocated(group, assignment) => {
            if let Screen::Session(s) = &mut m.screen {
                s.allocate(group, assignment);
            }
            vec![]
        }
        Message::Saved => {
            m.saved_ms = Some(now_ms);
            vec![]
        }
        Message::SaveFailed(why) => {
            // Nothing after a failed save may happen: no robot run, no next phase.
            m.overlay = Some(Overlay::SaveFailed(why.detail()));
            vec![AppEffect::StopRobot]
        }
        Message::RobotPlanned(report) => m.robot_planned(report, now_ms),
        Message::RobotMoving => m.input(Input::RobotRunning, now_ms),
        Message::RobotProgress(reached) => m.robot_progress(reached),
        Message::RobotFinished(report) => m.report(report, now_ms),
        Message::RobotReplaced { name, why } => {
            let switch = Input::SwitchRobot {
                to: name,
                reason: why,
            };
            m.input(switch, now_ms)
        }
    }
}

/// A session opened shows; a record open elsewhere (a connection that dropped, perhaps) is
/// offered for taking over; any other refusal is said on the ID screen.
fn opened(
    m: &mut Model,
    id: String,
    take_over: bool,
    result: Result<Box<Opening>, OpenError>,
) -> Vec<AppEffect> {
    match result {
        Ok(opening) => {
            let Opening {
                mut session,
                effects,
                robot_settings,
            } = *opening;
            session.describe_robot(robot_settings);
            m.words = Words::lenient(&session.protocol().file.text);
            m.screen = Screen::Session(Box::new(session));
            m.overlay = None;
            m.run = None;
            m.engine_effects(effects)
        }
        Err(OpenError::Store(StoreError::Locked(_))) if !take_over => {
            m.overlay = Some(Overlay::TakeOver(id));
            vec![]
        }
        Err(why) => {
            let error = Some(refusal_words(&why, &m.words));
            m.screen = Screen::IdEntry { text: id, error };
            vec![]
        }
    }
}

/// A refusal as the ID screen says it: the participant's own refusals in the screen's words;
/// the others (a record or folder the experimenter must look at) with the cause after it, as
/// the program says it.
fn refusal_words(why: &OpenError, w: &Words) -> String {
    let id = |id: &str| crate::text::printable(id).into_owned();
    match why {
        OpenError::Store(StoreError::BadId(given)) => {
            w.fill(Word::RefusedBadId, &[("id", &crate::text::quoted(given))])
        }
        OpenError::NotEnrolled(given) => w.fill(Word::RefusedNotEnrolled, &[("id", &id(given))]),
        OpenError::Finished(given) => w.fill(Word::RefusedFinished, &[("id", &id(given))]),
        OpenError::Declined(given) => w.fill(Word::RefusedDeclined, &[("id", &id(given))]),
        OpenError::Store(StoreError::Locked(given)) => {
            w.fill(Word::RefusedInUse, &[("id", &id(given))])
        }
        other => w.fill(Word::RefusedOther, &[("cause", &other.to_string())]),
    }
}

fn command_update(m: &mut Model, command: Command, now_ms: u64) -> Vec<AppEffect> {
    let command = match command {
        Command::Next if m.mode().goes_on_without_a_choice() => Command::Confirm,
        Command::Next => {
            m.notice = Some(m.words.get(Word::NoticeNextNeedsAChoice).into());
            return vec![];
        }
        other => other,
    };
    if command == Command::Interrupt {
        // On the session's own screen Ctrl+C asks, as `q` does (a copy meant for the clipboard
        // does not end a session); on the ID screen, at the end, under a question, a failed
        // save or a window too small it ends the program at once.
        return match m.mode() {
            Mode::Session(on) if on != OnScreen::Done => {
                m.overlay = Some(Overlay::QuitQuestion);
                vec![]
            }
            _ => vec![AppEffect::Quit],
        };
    }
    if command == Command::Stray {
        m.stray_ms = Some(now_ms);
        return vec![];
    }
    if command == Command::Redraw {
        return vec![AppEffect::Repaint];
    }
    // Nothing the participant cannot see may happen: while the window is too small only
    // Ctrl+C (above) works, and the session waits as it was.
    if m.mode() == Mode::TooSmall {
        return vec![];
    }
    if command == Command::Tick {
        return m.tick(now_ms);
    }
    if let Some(effects) = overlay_keys::overlay_command(m, command, now_ms) {
        return effects;
    }
    if let Screen::IdEntry { text, error } = &mut m.screen {
        let too_long = || {
            let max = MAX_ID_LEN.to_string();
            Some(m.words.fill(Word::RefusedTooLong, &[("max", &max)]))
        };
        return match command {
            // Refused as it is typed: an ID longer than the rule allows could never be opened.
            // The first character too many is kept, so that Enter cannot open the ID cut short
            // (the participant deletes it, and sees what they typed).
            Command::Type(_) | Command::Confirm if text.chars().count() > MAX_ID_LEN => {
                *error = too_long();
                vec![]
            }
            Command::Type(c) if text.chars().count() == MAX_ID_LEN => {
                text.push(c);
                *error = too_long();
                vec![]
            }
            Command::Type(c) => {
                text.push(c);
                *error = None;
                vec![]
            }
            Command::Back => {
                text.pop();
                vec![]
            }
            Command::Confirm => {
                *error = None;
                vec![AppEffect::Open(text.clone())]
            }
            Command::Quit => vec![AppEffect::Quit],
            _ => vec![],
        };
    }
    session_keys::session_command(m, command, now_ms)
}

#[cfg(test)]
mod tests;
