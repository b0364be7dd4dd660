//! The screen's state around the study engine (which screen, overlays, grid style, animation)
//! and `update`, which turns an command into engine inputs and effects for the loop. No I/O.

use super::command::Command;
use super::keymap::Mode;
use super::layout;
use crate::math::State;
use crate::study::store::MAX_ID_LEN;
use crate::study::{Effect, Input, Session, Slide, Stage};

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

/// A window over the screen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Overlay {
    /// The key help.
    Help,
    /// "Quit now?"
    QuitQuestion,
    /// The robot failed with this message: simulate, or stop?
    RobotFault(String),
    /// Saving failed with this message: the session takes no more answers.
    SaveFailed(String),
    /// This participant's session is open elsewhere: take it over?
    TakeOver(String),
}

/// The robot's trajectory being drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// The waypoints.
    pub waypoints: Vec<State>,
    /// The ideal policy's trajectory from the same start (drawn beside it when guided).
    pub ideal: Vec<State>,
    /// How many are drawn so far.
    pub shown: usize,
}

/// Everything the screen shows.
#[derive(Debug)]
pub struct Model {
    /// The current screen.
    pub screen: Screen,
    /// An overlay, if open.
    pub overlay: Option<Overlay>,
    /// Polar grid instead of Cartesian.
    pub polar: bool,
    /// The robot's run, while it is drawn.
    pub animation: Option<Animation>,
    /// The robot moves in real time: the animation follows its progress, not the clock.
    pub live_robot: bool,
    /// The arm's run under way was halted because the window became too small to watch it.
    pub halted_for_window: bool,
    /// Complete animations at once (headless runs).
    pub instant: bool,
    /// Colour allowed (not under `NO_COLOR`).
    pub color: bool,
    /// The terminal shows ASCII only (`--ascii`, or a VT100 or the Linux console).
    pub ascii: bool,
    /// A one-line notice for the participant.
    pub notice: Option<String>,
    /// The terminal's size at the last draw (for mapping mouse clicks).
    pub size: (u16, u16),
}

/// What the loop must do after an update.
#[derive(Debug, Clone, PartialEq)]
pub enum AppEffect {
    /// Save the session's record.
    Save,
    /// Have the robot follow the waypoints, then report with `Input::RobotDone`.
    RunRobot(Vec<State>),
    /// Stop the robot's run at once.
    StopRobot,
    /// Replace the faulty robot with the simulation, for this reason.
    UseSimulation(String),
    /// Open (create or resume) this participant's session.
    Open(String),
    /// Open it, taking its record over from the process of this program that holds it.
    TakeOver(String),
    /// Leave the program.
    Quit,
}

impl Model {
    /// A model showing `screen`.
    pub fn new(screen: Screen, color: bool, instant: bool) -> Model {
        Model {
            screen,
            overlay: None,
            polar: false,
            animation: None,
            live_robot: false,
            halted_for_window: false,
            instant,
            color,
            ascii: false,
            notice: None,
            size: (80, 24),
        }
    }

    /// The session, when one is open.
    pub fn session(&self) -> Option<&Session> {
        match &self.screen {
            Screen::Session(s) => Some(s),
            Screen::IdEntry { .. } => None,
        }
    }

    /// Which key table applies now.
    pub fn mode(&self) -> Mode {
        let (width, height) = self.size;
        if !layout::fits(ratatui::layout::Rect::new(0, 0, width, height)) {
            return Mode::TooSmall;
        }
        match (&self.overlay, &self.screen) {
            (Some(Overlay::Help), _) => Mode::Help,
            (Some(Overlay::QuitQuestion), _) => Mode::QuitQuestion,
            (Some(Overlay::RobotFault(_)), _) => Mode::RobotFault,
            (Some(Overlay::SaveFailed(_)), _) => Mode::SaveFailed,
            (Some(Overlay::TakeOver(_)), _) => Mode::TakeOverQuestion,
            (None, Screen::IdEntry { .. }) => Mode::IdEntry,
            (None, Screen::Session(_)) => Mode::Session,
        }
    }

    /// Whether an animation is still running (the loop then ticks).
    pub fn animating(&self) -> bool {
        self.animation
            .as_ref()
            .is_some_and(|a| a.shown < a.waypoints.len())
    }

    /// Whether the robot's run is being drawn by the clock (the simulated robot's, on a screen
    /// large enough to show it): a paced key script waits for it to end.
    pub fn drawing_run(&self) -> bool {
        !self.live_robot && self.animating() && self.mode() != Mode::TooSmall
    }

    /// Feeds an engine input and translates its effects.
    pub fn input(&mut self, input: Input, now_ms: u64) -> Vec<AppEffect> {
        let Screen::Session(session) = &mut self.screen else {
            return vec![];
        };
        let effects = session.apply(input, now_ms);
        self.engine_effects(effects)
    }

    /// Translates engine effects, starting the animation of a robot run.
    pub fn engine_effects(&mut self, effects: Vec<Effect>) -> Vec<AppEffect> {
        effects
            .into_iter()
            .map(|e| match e {
                Effect::Save => AppEffect::Save,
                Effect::RunRobot { waypoints, ideal } => {
                    let shown = if self.instant && !self.live_robot {
                        waypoints.len()
                    } else {
                        1
                    };
                    self.halted_for_window = false;
                    self.animation = Some(Animation {
                        waypoints: waypoints.clone(),
                        ideal,
                        shown,
                    });
                    AppEffect::RunRobot(waypoints)
                }
            })
            .collect()
    }
}

/// Applies one command at time `now_ms`.
pub fn update(m: &mut Model, command: Command, now_ms: u64) -> Vec<AppEffect> {
    if command == Command::Interrupt {
        return vec![AppEffect::Quit];
    }
    // Nothing the participant cannot see may happen: while the window is too small only
    // Ctrl+C (above) works, and the session waits as it was.
    if m.mode() == Mode::TooSmall {
        return vec![];
    }
    if command == Command::Tick {
        if let Some(a) = m.animation.as_mut().filter(|_| !m.live_robot) {
            a.shown = (a.shown + STEPS_PER_TICK).min(a.waypoints.len());
        }
        return vec![];
    }
    match &m.overlay {
        // Nothing is answered after a failed save: only ending the program (above) works.
        Some(Overlay::SaveFailed(_)) => return vec![],
        Some(Overlay::RobotFault(why)) => {
            return match command {
                Command::UseSimulation => {
                    let why = why.clone();
                    m.overlay = None;
                    vec![AppEffect::UseSimulation(why)]
                }
                Command::StopSession => vec![AppEffect::Quit],
                _ => vec![],
            };
        }
        Some(Overlay::Help) => {
            if matches!(command, Command::No | Command::Help) {
                m.overlay = None;
            }
            return vec![];
        }
        Some(Overlay::TakeOver(id)) => {
            let id = id.clone();
            return match command {
                Command::Yes => {
                    m.overlay = None;
                    vec![AppEffect::TakeOver(id)]
                }
                Command::No => {
                    m.overlay = None;
                    m.screen = Screen::IdEntry {
                        text: String::new(),
                        error: Some(format!(
                            "The session of {id} stays where it is open. Type another ID, or ask the experimenter."
                        )),
                    };
                    vec![]
                }
                _ => vec![],
            };
        }
        Some(Overlay::QuitQuestion) => {
            return match command {
                Command::Yes => vec![AppEffect::Quit],
                Command::No => {
                    m.overlay = None;
                    vec![]
                }
                _ => vec![],
            };
        }
        None => {}
    }
    if let Screen::IdEntry { text, error } = &mut m.screen {
        return match command {
            // Refused as it is typed: an ID longer than the rule allows could never be opened.
            Command::Type(_) if text.chars().count() >= MAX_ID_LEN => {
                *error = Some(format!(
                    "An ID has at most {MAX_ID_LEN} characters; the rest was not taken."
                ));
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
    session_command(m, command, now_ms)
}

fn session_command(m: &mut Model, command: Command, now_ms: u64) -> Vec<AppEffect> {
    let Some(stage) = m.session().map(Session::stage) else {
        return vec![];
    };
    m.notice = None;
    let slide = |m: &mut Model, s: Slide| m.input(Input::Slide(s), now_ms);
    match command {
        Command::Help => {
            m.overlay = Some(Overlay::Help);
            vec![]
        }
        Command::Pasted => {
            m.notice = Some("Pasted text is ignored: answer with the keys.".into());
            vec![]
        }
        Command::TogglePolar => {
            m.polar = !m.polar;
            vec![]
        }
        Command::StopRobot if m.animating() => vec![AppEffect::StopRobot],
        Command::Quit if stage == Stage::Done => vec![AppEffect::Quit],
        Command::Quit => {
            m.overlay = Some(Overlay::QuitQuestion);
            vec![]
        }
        Command::Confirm if stage == Stage::Done => vec![AppEffect::Quit],
        Command::Confirm if m.animating() && m.live_robot => vec![],
        Command::Confirm if m.animating() => {
            // The first Enter during the robot's run shows all of it; the next one goes on.
            if let Some(a) = m.animation.as_mut() {
                a.shown = a.waypoints.len();
            }
            vec![]
        }
        Command::Confirm => {
            let effects = m.input(Input::Confirm, now_ms);
            if !matches!(m.session().map(Session::stage), Some(Stage::Learnt { .. })) {
                m.animation = None;
            }
            effects
        }
        Command::Back => {
            if matches!(stage, Stage::Rating { pair: 0, .. }) {
                m.notice =
                    Some("This is the first move of this part; there is none before it.".into());
            }
            m.input(Input::Back, now_ms)
        }
        command if demonstrating(m) => demonstration(m, command, now_ms),
        Command::SlideFine(n) => slide(m, Slide::Fine(n)),
        Command::SlideCoarse(n) => slide(m, Slide::Coarse(n)),
        Command::SlideMin => slide(m, Slide::Min),
        Command::SlideMax => slide(m, Slide::Max),
        Command::Pointer(col, row) => {
            let Some(session) = m.session() else {
                return vec![];
            };
            let area = ratatui::layout::Rect::new(0, 0, m.size.0, m.size.1);
            match layout::slider_value_at(area, &session.scale(), col, row) {
                Some(v) => slide(m, Slide::To(v)),
                None => vec![],
            }
        }
        _ => vec![],
    }
}

/// Whether the pair on screen asks for a demonstrated command.
fn demonstrating(m: &Model) -> bool {
    match m.session().map(|s| (s, s.stage())) {
        Some((s, Stage::Rating { phase, .. })) => s.demonstrating(phase),
        _ => false,
    }
}

/// The arrow keys and a click on the canvas move the arrowhead: ±1 mm, ±10 mm with Shift.
fn demonstration(m: &mut Model, command: Command, now_ms: u64) -> Vec<AppEffect> {
    let nudge =
        |dx: i32, dy: i32| Input::Nudge(crate::math::Action::new(f64::from(dx), f64::from(dy)));
    let input = match command {
        Command::SlideFine(n) => nudge(n, 0),
        Command::SlideCoarse(n) => nudge(10 * n, 0),
        Command::RaiseFine(n) => nudge(0, n),
        Command::RaiseCoarse(n) => nudge(0, 10 * n),
        Command::Pointer(col, row) => {
            let area = ratatui::layout::Rect::new(0, 0, m.size.0, m.size.1);
            let (Some(at), Some(s)) = (layout::canvas_point(area, col, row), m.session()) else {
                return vec![];
            };
            let Stage::Rating { phase, pair } = s.stage() else {
                return vec![];
            };
            let x = s.protocol().phases[phase].pairs[pair].0;
            Input::Point((at - x).map(f64::round))
        }
        _ => return vec![],
    };
    m.input(input, now_ms)
}

#[cfg(test)]
mod tests;
