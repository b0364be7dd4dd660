//! The loop: draw → event → update → effects. Generic over the ratatui backend and the event
//! source, so the same loop runs a participant's terminal, a headless key script and the tests.

use std::io;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use ratatui::Terminal;
use ratatui::backend::Backend;
use ratatui::crossterm::event::{self, Event, MouseButton, MouseEventKind};

use super::command::Command;
use super::keymap;
use super::now_ms;
use super::robot_run::Arm;
use super::ui;
use super::update::{AppEffect, Model, Overlay, Screen, update};
use crate::robot::Robot;
use crate::robot::sim::SimRobot;
use crate::study::store::Lock;
use crate::study::{Group, Protocol, Stage, Store};

/// Where events come from.
pub trait Events {
    /// The next event, waiting at most `timeout`; `None` when none came.
    fn next(&mut self, timeout: Duration) -> io::Result<Option<Event>>;
    /// A script that has run out of events (the loop then ends).
    fn exhausted(&self) -> bool {
        false
    }
    /// Whether each event waits until the screen is ready for it: no drawing of the robot's
    /// run, no run under way. A key script is paced so that it means one thing drawn or
    /// headless (where runs are drawn at once); a keyboard is not (Space stops a run).
    fn paced(&self) -> bool {
        false
    }
}

/// The keyboard and mouse of the real terminal.
#[derive(Debug, Default)]
pub struct TerminalEvents;

impl Events for TerminalEvents {
    fn next(&mut self, timeout: Duration) -> io::Result<Option<Event>> {
        if event::poll(timeout)? {
            event::read().map(Some)
        } else {
            Ok(None)
        }
    }
}

/// Events from a key script, then nothing.
#[derive(Debug)]
pub struct ScriptEvents {
    events: std::vec::IntoIter<Event>,
    done: bool,
    paced: bool,
}

impl ScriptEvents {
    /// Plays `events` in order, each once the screen is ready for it ([`Events::paced`]): what
    /// `--keys` plays.
    pub fn new(events: Vec<Event>) -> Self {
        ScriptEvents {
            events: events.into_iter(),
            done: false,
            paced: true,
        }
    }

    /// Plays `events` as fast as they are asked for, as keys typed ahead arrive, even while the
    /// robot's run is drawn (for tests of keys during a run).
    pub fn typed_ahead(events: Vec<Event>) -> Self {
        ScriptEvents {
            paced: false,
            ..ScriptEvents::new(events)
        }
    }
}

impl Events for ScriptEvents {
    fn next(&mut self, _timeout: Duration) -> io::Result<Option<Event>> {
        let e = self.events.next();
        self.done = e.is_none();
        Ok(e)
    }
    fn exhausted(&self) -> bool {
        self.done
    }
    fn paced(&self) -> bool {
        self.paced
    }
}

/// What the loop needs besides the model.
pub struct Context {
    /// The sessions folder.
    pub store: Store,
    /// The protocol for new sessions.
    pub protocol: Protocol,
    /// Whether `--protocol` was given (a resumed session must then match it).
    pub protocol_given: bool,
    /// The group given on the command line, if any.
    pub group: Option<Group>,
    /// The robot, and its run under way.
    pub arm: Arm,
    /// Exit when the session is complete instead of waiting on its last screen (headless).
    pub exit_when_done: bool,
    /// Set by a signal handler (SIGTERM, SIGHUP, SIGINT): leave cleanly.
    pub stop: Arc<AtomicBool>,
    /// The lock on the open participant's record.
    pub lock: Option<Lock>,
    /// The last save error, kept to report at exit.
    pub save_error: Option<String>,
    /// The IDs the study issued, when it accepts only those.
    pub enrolled: Option<crate::study::enrolment::Enrolment>,
    /// Who runs this program, for the audit log.
    pub origin: crate::study::audit::Origin,
    /// The last failure to write the audit log, kept to report at exit.
    pub audit_error: Option<String>,
}

/// How a run was asked for on the command line.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// The protocol for new sessions.
    pub protocol: Protocol,
    /// Whether `--protocol` was given (a resumed session must then match it).
    pub protocol_given: bool,
    /// The group given, if any.
    pub group: Option<Group>,
    /// Draw nothing, finish animations at once, and exit when the session is done.
    pub headless: bool,
    /// The IDs the study issued, when it accepts only those (`--enrolled`).
    pub enrolled: Option<crate::study::enrolment::Enrolment>,
    /// Who runs this program (account, remote address), for the audit log.
    pub origin: crate::study::audit::Origin,
}

impl RunOptions {
    /// The default protocol, no group, on a terminal.
    pub fn new(protocol: Protocol) -> RunOptions {
        RunOptions {
            protocol,
            protocol_given: false,
            group: None,
            headless: false,
            enrolled: None,
            origin: crate::study::audit::Origin::default(),
        }
    }
}

impl Context {
    /// A context with the robot given, idle.
    pub fn new(
        store: Store,
        options: RunOptions,
        robot: Box<dyn Robot>,
        stop: Arc<AtomicBool>,
    ) -> Context {
        let RunOptions {
            protocol,
            protocol_given,
            group,
            headless,
            enrolled,
            origin,
        } = options;
        Context {
            store,
            protocol,
            protocol_given,
            group,
            arm: Arm::new(robot, !headless, Arc::clone(&stop)),
            exit_when_done: headless,
            stop,
            lock: None,
            save_error: None,
            enrolled,
            origin,
            audit_error: None,
        }
    }
}

/// How the loop ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Exit {
    /// The participant (or the experimenter, after a fault) quit before the end.
    Quit,
    /// The session is complete, and the participant left its last screen (or, headless, it
    /// ended there).
    Finished,
    /// A signal asked the program to stop.
    Signal,
    /// The key script ran out.
    ScriptEnded,
    /// The terminal went away (a dropped connection) while the loop drew or read.
    TerminalGone,
    /// A save failed (headless runs stop at once; on a terminal the screen says so until the
    /// experimenter ends the program).
    SaveFailed,
}

/// Runs until the participant quits, the script ends, or a signal arrives.
pub fn run<B: Backend>(
    terminal: &mut Terminal<B>,
    events: &mut dyn Events,
    ctx: &mut Context,
    model: &mut Model,
) -> io::Result<Exit>
where
    B::Error: Send + Sync + 'static,
{
    let mut dirty = true;
    // Whatever the terminal held before (a shell's text, a killed session's screen) must not
    // show through the blank cells: the first frame, and the first after a resize, repaint all.
    let mut repaint = true;
    loop {
        if ctx.stop.load(Ordering::Relaxed) {
            return Ok(Exit::Signal);
        }
        if repaint {
            terminal.clear().map_err(io::Error::other)?;
            repaint = false;
            dirty = true;
        }
        if dirty {
            draw(terminal, model)?;
            dirty = false;
        }
        halt_unseen_run(ctx, model);
        let done = model.session().is_some_and(|s| s.stage() == Stage::Done);
        if done && ctx.exit_when_done {
            return Ok(left(model));
        }
        if ctx.save_error.is_some() && ctx.exit_when_done {
            return Ok(Exit::SaveFailed);
        }
        let polled = if ctx.save_error.is_some() {
            None
        } else {
            ctx.arm.poll(model)
        };
        if let Some(effects) = polled {
            dirty = true;
            if perform(ctx, model, effects) {
                draw(terminal, model)?;
                return Ok(left(model));
            }
        }
        // Idle: wake rarely (only to notice a signal) and draw nothing.
        let timeout = if model.animating() || ctx.arm.busy() {
            Duration::from_millis(40)
        } else {
            Duration::from_millis(500)
        };
        // A paced script's next key waits for the screen (the drawing ticks on meanwhile).
        let waiting = events.paced() && (model.drawing_run() || ctx.arm.busy());
        let next = if waiting {
            std::thread::sleep(timeout.min(Duration::from_millis(40)));
            None
        } else {
            events.next(timeout)?
        };
        let Some(first) = next else {
            let command = if events.exhausted() && ctx.arm.busy() {
                // A script that has ended still waits for the robot's run under way.
                std::thread::sleep(Duration::from_millis(5));
                None
            } else if events.exhausted() {
                return Ok(Exit::ScriptEnded);
            } else if model.animating() {
                Some(Command::Tick)
            } else {
                None
            };
            if let Some(command) = command {
                dirty = true;
                let effects = update(model, command, now_ms());
                if perform(ctx, model, effects) {
                    draw(terminal, model)?;
                    return Ok(left(model));
                }
            }
            continue;
        };
        // Everything already typed is applied before the next frame (a burst of input is never
        // left unread behind the screen), but a confirm is applied only once the screen shows
        // what it confirms.
        let burst = Instant::now();
        let mut next = Some(first);
        while let Some(event) = next {
            for command in commands(model, event) {
                if command == Command::Confirm && dirty {
                    draw(terminal, model)?;
                }
                dirty = true;
                repaint |= command == Command::Redraw;
                let effects = update(model, command, now_ms());
                if perform(ctx, model, effects) {
                    draw(terminal, model)?;
                    return Ok(left(model));
                }
            }
            let done = model.session().is_some_and(|s| s.stage() == Stage::Done);
            let stopping = ctx.stop.load(Ordering::Relaxed) || ctx.save_error.is_some();
            let busy = events.paced() && (model.drawing_run() || ctx.arm.busy());
            if stopping || busy || (done && ctx.exit_when_done) || burst.elapsed() >= BURST_BUDGET {
                break;
            }
            next = events.next(Duration::from_millis(1))?;
        }
    }
}

/// An arm's run nobody can watch does not go on: when the window becomes too small, the arm is
/// halted as by Space (the record says `stopped`, the screen says why). The simulated robot's
/// run is its drawing, which waits with the rest of the screen until the window is large again.
fn halt_unseen_run(ctx: &mut Context, model: &mut Model) {
    if ctx.arm.busy() && model.mode() == keymap::Mode::TooSmall && !model.halted_for_window {
        ctx.arm.abort(model);
        model.halted_for_window = true;
    }
}

/// How a session that is leaving the loop ended: finished, or quit before the end.
fn left(model: &Model) -> Exit {
    match model.session().map(|s| s.stage()) {
        Some(Stage::Done) => Exit::Finished,
        _ => Exit::Quit,
    }
}

/// The longest the loop goes on applying input already typed before it draws a frame.
const BURST_BUDGET: Duration = Duration::from_millis(50);

/// The commands of a terminal event in the model's current mode. An ID pasted from a message is
/// typed, as its keys would be; a paste anywhere else is no answer (bracketed paste: its lines
/// never reach the keys).
fn commands(model: &Model, event: Event) -> Vec<Command> {
    match event {
        Event::Paste(text) if model.mode() == keymap::Mode::IdEntry => {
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

/// Draws one frame; ratatui sends only the cells that changed since the last one.
pub fn draw<B: Backend>(terminal: &mut Terminal<B>, model: &mut Model) -> io::Result<()>
where
    B::Error: Send + Sync + 'static,
{
    terminal
        .draw(|f| {
            // The frame's area is the size ratatui has just read (and resized to), kept for
            // mapping mouse clicks and for the too-small rule; drawing itself only reads the
            // model. (Asking the backend again would cost a second query of the terminal, and
            // without a terminal crossterm answers it by running `tput`.)
            model.size = (f.area().width, f.area().height);
            ui::render(model, f)
        })
        .map(|_| ())
        .map_err(io::Error::other)
}

/// The command of a terminal event in the model's current mode.
fn translate(model: &Model, ev: Event) -> Option<Command> {
    match ev {
        Event::Key(k) => keymap::command_for(model.mode(), k),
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

/// Carries out effects (and those they lead to). Returns whether to quit.
fn perform(ctx: &mut Context, model: &mut Model, effects: Vec<AppEffect>) -> bool {
    let mut queue = std::collections::VecDeque::from(effects);
    while let Some(effect) = queue.pop_front() {
        match effect {
            AppEffect::Quit => return true,
            AppEffect::Save => {
                if !save(ctx, model) {
                    // Nothing after a failed save may happen: no robot run, no next phase.
                    return false;
                }
            }
            AppEffect::RunRobot(waypoints) => {
                if let Some(effects) = ctx.arm.start(model, waypoints) {
                    queue.extend(effects);
                }
            }
            AppEffect::StopRobot => {
                ctx.arm.abort(model);
            }
            AppEffect::UseSimulation(why) => {
                ctx.arm.replace(Box::new(SimRobot));
                model.live_robot = false;
                if let Screen::Session(s) = &mut model.screen {
                    let effects = s.switch_robot(crate::robot::sim::NAME, &why, now_ms());
                    queue.extend(model.engine_effects(effects));
                }
            }
            AppEffect::Open(id) => open_or_offer(ctx, model, &mut queue, id, false),
            AppEffect::TakeOver(id) => open_or_offer(ctx, model, &mut queue, id, true),
        }
    }
    false
}

/// Saves the open session. After a failed save nothing more is saved or answered: the session
/// stops taking input and the screen says what failed (the record on disk is the one before).
fn save(ctx: &mut Context, model: &mut Model) -> bool {
    if ctx.save_error.is_some() {
        return false;
    }
    let (Some(session), Some(lock)) = (model.session(), ctx.lock.as_ref()) else {
        return false;
    };
    match ctx.store.save(lock, session.record()) {
        Ok(()) => true,
        Err(e) => {
            let message = e.to_string();
            model.overlay = Some(Overlay::SaveFailed(message.clone()));
            model.animation = None;
            ctx.arm.abort(model);
            ctx.save_error = Some(message);
            false
        }
    }
}

/// Tells the session and the screen what the robot is.
fn describe_robot(ctx: &Context, model: &mut Model) {
    let Some(robot) = ctx.arm.idle() else {
        return;
    };
    model.live_robot = robot.live();
    if let Screen::Session(s) = &mut model.screen {
        s.describe_robot(robot.settings());
    }
}

mod opening;

use opening::open_or_offer;
pub use opening::{open, open_given};
