//! The robot's side of the loop: a run started in its own thread (so the screen stays live and
//! the stop key works) or at once (headless), followed as it goes. Everything it learns goes
//! back to `update` as a message (started, progress, report); it never touches the model.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use super::update::Message;
use crate::math::State;
use crate::robot::{Outcome, Report, Robot};

/// A robot run in its own thread.
struct RobotJob {
    handle: std::thread::JoinHandle<(Box<dyn Robot>, Report)>,
    reached: Arc<AtomicUsize>,
    /// The progress last reported.
    told: usize,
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

    /// Asks a run under way to stop at its next waypoint: its report then says `stopped`.
    pub fn abort(&mut self) {
        if let Some(job) = &self.job {
            job.abort.store(true, Ordering::Relaxed);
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

    /// Starts the robot on the waypoints: the simulated robot's run at once (its drawing is the
    /// run), an arm in a thread (progress and report come from [`Arm::poll`]) or, headless, at
    /// once.
    pub(super) fn start(&mut self, waypoints: Vec<State>) -> Message {
        let Some(mut robot) = self.robot.take() else {
            return Message::RobotFinished(Report {
                reached: 0,
                outcome: Outcome::Fault("the robot is still busy with its last run".into()),
            });
        };
        if !robot.live() {
            let report = robot.follow(&waypoints, &mut |_| true);
            self.robot = Some(robot);
            return Message::RobotPlanned(report);
        }
        if !self.background {
            let stop = Arc::clone(&self.stop);
            let report = robot.follow(&waypoints, &mut |_| !stop.load(Ordering::Relaxed));
            self.robot = Some(robot);
            return Message::RobotFinished(report);
        }
        let abort = Arc::new(AtomicBool::new(false));
        let reached = Arc::new(AtomicUsize::new(0));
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
        match spawned {
            Ok(handle) => {
                self.job = Some(RobotJob {
                    handle,
                    reached,
                    told: 0,
                    abort,
                    name,
                });
                Message::RobotMoving
            }
            Err(e) => {
                self.robot = Some(Box::new(Lost { name }));
                Message::RobotFinished(Report {
                    reached: 0,
                    outcome: Outcome::Fault(format!("cannot start the robot's thread ({e})")),
                })
            }
        }
    }

    /// What a background run has done since the last poll: its progress, or its report once
    /// it has ended (a driver that panicked reports a fault). `None` when nothing changed.
    pub(super) fn poll(&mut self) -> Option<Message> {
        let job = self.job.as_mut()?;
        if !job.handle.is_finished() {
            let reached = job.reached.load(Ordering::Relaxed);
            if reached == job.told {
                return None;
            }
            job.told = reached;
            return Some(Message::RobotProgress(reached));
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
        Some(Message::RobotFinished(report))
    }
}
