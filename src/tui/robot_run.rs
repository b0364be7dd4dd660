//! The robot's turn in the loop: a run started in its own thread (so the screen stays live and
//! the stop key works) or at once (headless), followed as it goes, and its report handed to the
//! engine, a fault opening the experimenter's choice.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use super::now_ms;
use super::update::{AppEffect, Model, Overlay};
use crate::math::State;
use crate::robot::{Outcome, Report, Robot};
use crate::study::Input;
use crate::study::record::RobotOutcome;

/// A robot run in its own thread.
struct RobotJob {
    handle: std::thread::JoinHandle<(Box<dyn Robot>, Report)>,
    reached: Arc<AtomicUsize>,
    abort: Arc<AtomicBool>,
    /// The robot's name, kept here: a driver that panics takes the robot down with its thread.
    name: String,
}

/// In place of a robot whose driver panicked: it keeps the robot's name for the record and
/// answers every run with a fault, so that the experimenter's choice after the fault (the
/// simulated robot, or stopping) is the only way on.
struct Lost {
    name: String,
}

impl Robot for Lost {
    fn name(&self) -> String {
        self.name.clone()
    }
    fn follow(&mut self, _: &[State], _: &mut dyn FnMut(usize) -> bool) -> Report {
        Report {
            reached: 0,
            outcome: Outcome::Fault(
                "the robot's driver failed earlier in this session; go on with the simulated robot or stop the session".into(),
            ),
        }
    }
    fn live(&self) -> bool {
        true
    }
}

/// The words of a panic's payload.
fn panic_words(payload: &(dyn std::any::Any + Send)) -> String {
    let words = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "no message".into());
    crate::text::printable(&words).chars().take(200).collect()
}

/// The robot the loop drives: idle here, or away in its thread while a run is under way.
pub struct Arm {
    robot: Option<Box<dyn Robot>>,
    /// The robot's name, known while it is away in its thread too.
    name: String,
    job: Option<RobotJob>,
    /// A simulated robot's report, held back while its run is drawn: the drawing is its run,
    /// so it ends when the drawing does, or where the participant stopped it.
    pending: Option<Report>,
    /// Run in a thread so the screen stays live (interactive); headless runs wait.
    background: bool,
    /// Set by a signal handler: a run under way stops at its next waypoint.
    stop: Arc<AtomicBool>,
}

impl Arm {
    /// An idle arm.
    pub fn new(robot: Box<dyn Robot>, background: bool, stop: Arc<AtomicBool>) -> Arm {
        Arm {
            name: robot.name(),
            robot: Some(robot),
            job: None,
            pending: None,
            background,
            stop,
        }
    }

    /// Puts another robot in place of the idle one (the simulation after a fault; a test's arm).
    pub fn replace(&mut self, robot: Box<dyn Robot>) {
        self.name = robot.name();
        self.robot = Some(robot);
    }

    /// Whether runs go to a thread of their own.
    pub fn set_background(&mut self, background: bool) {
        self.background = background;
    }

    /// Whether a run is under way in the background.
    pub fn busy(&self) -> bool {
        self.job.is_some()
    }

    /// Asks a run under way to stop at its next waypoint (an arm), or where its drawing is now
    /// (the simulated robot): the record then says `stopped`, as it does for the arm.
    pub fn abort(&mut self, model: &mut Model) {
        if let Some(job) = &self.job {
            job.abort.store(true, Ordering::Relaxed);
        }
        if let (Some(report), Some(a)) = (self.pending.as_mut(), model.animation.as_mut()) {
            let reached = a.shown.min(report.reached);
            a.waypoints.truncate(reached.max(1));
            a.shown = a.waypoints.len();
            *report = Report {
                reached,
                outcome: Outcome::Stopped,
            };
        }
    }

    /// The idle robot, if it is here.
    pub fn idle(&self) -> Option<&dyn Robot> {
        self.robot.as_deref()
    }

    /// The robot's name for the record, also while a run is under way.
    pub fn name(&self) -> String {
        self.name.clone()
    }

    /// Starts the robot on the waypoints: in a thread (the effects come later, from
    /// [`Arm::poll`]), or at once, returning the effects of its report.
    pub(super) fn start(
        &mut self,
        model: &mut Model,
        waypoints: Vec<State>,
    ) -> Option<Vec<AppEffect>> {
        let mut robot = self.robot.take()?;
        let abort = Arc::new(AtomicBool::new(false));
        let reached = Arc::new(AtomicUsize::new(0));
        if !robot.live() {
            // At once; its report waits for the drawing (unless that is already complete).
            let report = robot.follow(&waypoints, &mut |_| true);
            self.robot = Some(robot);
            if model.animating() {
                self.pending = Some(report);
                return None;
            }
            return Some(robot_done(model, report));
        }
        if !self.background {
            let stop = Arc::clone(&self.stop);
            let report = robot.follow(&waypoints, &mut |_| !stop.load(Ordering::Relaxed));
            self.robot = Some(robot);
            return Some(robot_done(model, report));
        }
        let (a, r, stop) = (
            Arc::clone(&abort),
            Arc::clone(&reached),
            Arc::clone(&self.stop),
        );
        let name = robot.name();
        // A thread that cannot start (the account's process limit reached) takes the robot down
        // with it: a fault, as a driver's panic is.
        let spawned = std::thread::Builder::new()
            .name("robot".into())
            .spawn(move || {
                let report = robot.follow(&waypoints, &mut |k| {
                    r.store(k, Ordering::Relaxed);
                    !a.load(Ordering::Relaxed) && !stop.load(Ordering::Relaxed)
                });
                (robot, report)
            });
        let handle = match spawned {
            Ok(handle) => handle,
            Err(e) => {
                self.robot = Some(Box::new(Lost { name }));
                let report = Report {
                    reached: 0,
                    outcome: Outcome::Fault(format!("cannot start the robot's thread ({e})")),
                };
                return Some(robot_done(model, report));
            }
        };
        self.job = Some(RobotJob {
            handle,
            reached,
            abort,
            name,
        });
        None
    }

    /// Follows a background run: the drawn path keeps up with a live robot, and a finished
    /// run's report goes to the engine. `None` when nothing changed.
    pub(super) fn poll(&mut self, model: &mut Model) -> Option<Vec<AppEffect>> {
        if self.pending.is_some() && !model.animating() {
            let report = self.pending.take()?;
            return Some(robot_done(model, report));
        }
        let job = self.job.as_ref()?;
        let reached = job.reached.load(Ordering::Relaxed);
        let mut changed = false;
        if let Some(a) = model.animation.as_mut().filter(|_| model.live_robot) {
            let shown = reached.max(1).min(a.waypoints.len());
            changed = shown != a.shown;
            a.shown = shown;
        }
        if !job.handle.is_finished() {
            return changed.then(Vec::new);
        }
        let job = self.job.take()?;
        let reached = job.reached.load(Ordering::Relaxed);
        // A driver that panicked is a fault like any other: the participant sees it, the record
        // keeps it, and the experimenter chooses how to go on.
        let (robot, report) = job.handle.join().unwrap_or_else(|payload| {
            let lost: Box<dyn Robot> = Box::new(Lost { name: job.name });
            let why = format!(
                "the robot's driver stopped with an internal error ({}) after {reached} steps",
                panic_words(payload.as_ref())
            );
            let report = Report {
                reached,
                outcome: Outcome::Fault(why),
            };
            (lost, report)
        });
        self.robot = Some(robot);
        Some(robot_done(model, report))
    }
}

/// Hands a robot's report to the engine; a fault opens the experimenter's choice.
fn robot_done(model: &mut Model, report: Report) -> Vec<AppEffect> {
    // The arm's path drawn ends where the arm did: a run that ended early is over, not drawing.
    if let Some(a) = model.animation.as_mut().filter(|_| model.live_robot) {
        a.waypoints.truncate(report.reached.max(1));
        a.shown = a.waypoints.len();
    }
    if let Outcome::Fault(why) = &report.outcome {
        model.overlay = Some(Overlay::RobotFault(why.clone()));
    }
    let done = Input::RobotDone {
        reached: report.reached,
        outcome: match &report.outcome {
            Outcome::Completed => RobotOutcome::Completed,
            Outcome::Stopped => RobotOutcome::Stopped,
            Outcome::Fault(why) => RobotOutcome::Fault(why.clone()),
        },
    };
    model.input(done, now_ms())
}
