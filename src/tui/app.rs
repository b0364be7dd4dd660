//! The loop: draw → event → update → effects. Generic over the ratatui backend and the event
//! source, so the same loop runs a participant's terminal, a headless key script and the tests.

use std::io;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use ratatui::Terminal;
use ratatui::backend::Backend;

use super::command::Command;
use super::now_ms;
use super::robot_run::Arm;
use super::ui;
use super::ui::theme::Theme;
use super::update::{Message, Model};
use crate::robot::Robot;
use crate::study::store::Lock;
use crate::study::{Group, Protocol, Store};

/// What the loop needs besides the model: the effect layer's own (its fields are written by
/// the loop and the effects alone; a caller sets it up through its methods before the run).
pub struct Context {
    /// The sessions folder.
    store: Store,
    /// The protocol for new sessions.
    protocol: Protocol,
    /// Whether `--protocol` was given (a resumed session must then match it).
    protocol_given: bool,
    /// The group given on the command line, if any.
    group: Option<Group>,
    /// The robot, and its run under way.
    arm: Arm,
    /// Exit when the session is complete instead of waiting on its last screen (headless).
    exit_when_done: bool,
    /// Set by a signal handler (SIGTERM, SIGHUP, SIGINT): leave cleanly.
    stop: Arc<AtomicBool>,
    /// The lock on the open participant's record.
    lock: Option<Lock>,
    /// How the terminal shows things (colour, ASCII only).
    theme: Theme,
    /// The next frame repaints the whole terminal (asked for by [`AppEffect::Repaint`]).
    repaint: bool,
    /// The IDs the study issued, when it accepts only those.
    enrolled: Option<crate::study::enrolment::Enrolment>,
    /// Who runs this program, for the audit log.
    origin: crate::study::audit::Origin,
    /// The last failure to write the audit log, kept to report at exit.
    audit_error: Option<String>,
    /// Who runs the sittings, for their records.
    by: crate::study::RunBy,
    /// Sittings are pilots.
    pilot: bool,
    /// What the experimenter's monitor was last told.
    live: super::live::LiveReport,
    /// Opening the session given on the command line asked to quit at once.
    quit_asked: bool,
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
    /// Who runs the sittings, for their records.
    pub by: crate::study::RunBy,
    /// Sittings are pilots (`--pilot`, or the protocol's or folder's setting).
    pub pilot: bool,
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
            by: crate::study::RunBy::default(),
            pilot: false,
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
            by,
            pilot,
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
            repaint: false,
            theme: Theme {
                color: false,
                ascii: false,
            },
            enrolled,
            origin,
            audit_error: None,
            by,
            pilot,
            live: Default::default(),
            quit_asked: false,
        }
    }

    /// The sessions folder.
    pub fn store(&self) -> &Store {
        &self.store
    }

    /// The flag a signal handler sets to stop the loop.
    pub fn stop(&self) -> &Arc<AtomicBool> {
        &self.stop
    }

    /// The last failure to write the audit log, to report at exit.
    pub fn audit_error(&self) -> Option<&str> {
        self.audit_error.as_deref()
    }

    /// The robot, to set up before the run (another driver, a run in the background).
    pub fn arm(&mut self) -> &mut Arm {
        &mut self.arm
    }

    /// Shows things in `theme` (colour, ASCII only).
    pub fn set_theme(&mut self, theme: Theme) {
        self.theme = theme;
    }

    /// Runs new sessions with `protocol`.
    pub fn set_protocol(&mut self, protocol: Protocol) {
        self.protocol = protocol;
    }

    /// Waits on the session's last screen rather than exiting there (as on a terminal).
    pub fn wait_on_last_screen(&mut self) {
        self.exit_when_done = false;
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
    let exit = run_loop(terminal, events, ctx, model);
    // The monitor learns that this sitting has ended, and where it was.
    ctx.live.update(&ctx.store, model, now_ms(), true);
    exit
}

fn run_loop<B: Backend>(
    terminal: &mut Terminal<B>,
    events: &mut dyn Events,
    ctx: &mut Context,
    model: &mut Model,
) -> io::Result<Exit>
where
    B::Error: Send + Sync + 'static,
{
    if ctx.quit_asked {
        return Ok(left(model));
    }
    let mut dirty = true;
    // Whatever the terminal held before (a shell's text, a killed session's screen) must not
    // show through the blank cells: the first frame, and the first after a resize, repaint all.
    ctx.repaint = true;
    loop {
        if ctx.stop.load(Ordering::Relaxed) {
            return Ok(Exit::Signal);
        }
        if std::mem::take(&mut ctx.repaint) {
            terminal.clear().map_err(io::Error::other)?;
            dirty = true;
        }
        ctx.live.update(&ctx.store, model, now_ms(), false);
        events.want_pastes(model.mode() == super::update::Mode::IdEntry);
        if dirty {
            dirty = false;
            if let Some(quit) = draw_and_follow(terminal, ctx, model, &mut dirty)? {
                return Ok(quit);
            }
        }
        let done = model.session().is_some_and(|s| s.stage().ended());
        if done && ctx.exit_when_done {
            return Ok(left(model));
        }
        if model.save_failure().is_some() && ctx.exit_when_done {
            return Ok(Exit::SaveFailed);
        }
        if let Some(message) = ctx.arm.poll() {
            dirty = true;
            if let Some(exit) = apply_or_leave(terminal, ctx, model, message, now_ms())? {
                return Ok(exit);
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
        let exit = match next {
            None => without_a_key(terminal, events, ctx, model, &mut dirty)?,
            Some(first) => a_burst(terminal, events, ctx, model, first, &mut dirty)?,
        };
        if let Some(exit) = exit {
            return Ok(exit);
        }
    }
}

/// Applies a message at `at_ms`; when it ends the program, the last frame drawn and how it
/// was left.
fn apply_or_leave<B: Backend>(
    terminal: &mut Terminal<B>,
    ctx: &mut Context,
    model: &mut Model,
    message: Message,
    at_ms: u64,
) -> io::Result<Option<Exit>>
where
    B::Error: Send + Sync + 'static,
{
    if !apply_at(ctx, model, message, at_ms) {
        return Ok(None);
    }
    draw(terminal, model, ctx.theme)?;
    Ok(Some(left(model)))
}

/// No key came in the wait: a script's end (once the robot's run under way is over), or the
/// clock's tick while the robot's run is drawn. `Some` when the loop ends.
fn without_a_key<B: Backend>(
    terminal: &mut Terminal<B>,
    events: &mut dyn Events,
    ctx: &mut Context,
    model: &mut Model,
    dirty: &mut bool,
) -> io::Result<Option<Exit>>
where
    B::Error: Send + Sync + 'static,
{
    let command = if events.exhausted() && ctx.arm.busy() {
        // A script that has ended still waits for the robot's run under way.
        std::thread::sleep(Duration::from_millis(5));
        None
    } else if events.exhausted() {
        return Ok(Some(Exit::ScriptEnded));
    } else if model.animating() {
        Some(Command::Tick)
    } else {
        None
    };
    if let Some(command) = command {
        *dirty = true;
        return apply_or_leave(terminal, ctx, model, command.into(), now_ms());
    }
    Ok(None)
}

/// Everything already typed is applied before the next frame (a burst of input is never left
/// unread behind the screen), but a confirm is applied only once the screen shows what it
/// confirms. `Some` when the loop ends.
fn a_burst<B: Backend>(
    terminal: &mut Terminal<B>,
    events: &mut dyn Events,
    ctx: &mut Context,
    model: &mut Model,
    first: ratatui::crossterm::event::Event,
    dirty: &mut bool,
) -> io::Result<Option<Exit>>
where
    B::Error: Send + Sync + 'static,
{
    let burst = Instant::now();
    // Keys read together were typed together: they all happen when the burst began (a double
    // Enter in one read is one instant, however long the first one's save and frame take).
    let typed_ms = now_ms();
    let mut next = Some(first);
    while let Some(event) = next {
        ctx.live.last_key_ms = typed_ms;
        for command in input::commands(model, event) {
            if command == Command::Confirm && *dirty {
                *dirty = false;
                if let Some(quit) = draw_and_follow(terminal, ctx, model, dirty)? {
                    return Ok(Some(quit));
                }
            }
            *dirty = true;
            if let Some(exit) = apply_or_leave(terminal, ctx, model, command.into(), typed_ms)? {
                return Ok(Some(exit));
            }
        }
        let done = model.session().is_some_and(|s| s.stage().ended());
        let stopping = ctx.stop.load(Ordering::Relaxed) || model.save_failure().is_some();
        let busy = events.paced() && (model.drawing_run() || ctx.arm.busy());
        if stopping || busy || (done && ctx.exit_when_done) || burst.elapsed() >= BURST_BUDGET {
            break;
        }
        next = events.next(Duration::from_millis(1))?;
    }
    Ok(None)
}

/// Draws a frame and tells `update` the size it found, if that changed (the too-small rule
/// and mouse clicks follow the window; an arm nobody can watch is halted), which makes the
/// model `dirty` again. Returns how the loop ends, if an effect of the new size ends it.
fn draw_and_follow<B: Backend>(
    terminal: &mut Terminal<B>,
    ctx: &mut Context,
    model: &mut Model,
    dirty: &mut bool,
) -> io::Result<Option<Exit>>
where
    B::Error: Send + Sync + 'static,
{
    let size = draw(terminal, model, ctx.theme)?;
    if size == model.size() {
        return Ok(None);
    }
    *dirty = true;
    let quit = apply(ctx, model, Message::Resized(size.0, size.1));
    Ok(quit.then(|| left(model)))
}

/// How a session that is leaving the loop ended: finished, or quit before the end.
fn left(model: &Model) -> Exit {
    match model.session().map(|s| s.stage()) {
        Some(stage) if stage.ended() => Exit::Finished,
        _ => Exit::Quit,
    }
}

/// The longest the loop goes on applying input already typed before it draws a frame.
const BURST_BUDGET: Duration = Duration::from_millis(50);

/// Draws one frame (ratatui sends only the cells that changed since the last one) and returns
/// the size it was drawn at: the size ratatui has just read and resized to. (Asking the
/// backend again would cost a second query of the terminal, and without a terminal crossterm
/// answers it by running `tput`.) Drawing only reads the model.
pub fn draw<B: Backend>(
    terminal: &mut Terminal<B>,
    model: &Model,
    theme: Theme,
) -> io::Result<(u16, u16)>
where
    B::Error: Send + Sync + 'static,
{
    let frame = terminal
        .draw(|f| ui::render(model, theme, f))
        .map_err(io::Error::other)?;
    Ok((frame.area.width, frame.area.height))
}

mod effects;
mod events;
mod input;
mod opening;

pub use events::{Events, ScriptEvents, TerminalEvents};

use effects::{apply, apply_at, perform};
pub use opening::{open, open_given};
