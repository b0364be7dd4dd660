//! The robot's run as the screen draws it: the path and how much of it is drawn. Where the run
//! is (asked for, running, halting, reported, faulted) is the engine's
//! ([`crate::study::Turn`]); this module only turns the driver's messages (its start, progress
//! and report), the clock, the stop key and the window's size into the engine's inputs, and
//! paces the simulated robot's drawing.

use super::{AppEffect, Mode, Model, STEPS_PER_TICK};
use crate::math::State;
use crate::robot::{Outcome, Report};
use crate::study::{Halt, Input, Stage};

/// A run's path on the screen.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The phase whose run it is: the path is shown while the engine is at that phase's run.
    phase: usize,
    /// The waypoints (cut where the robot stopped, once it has).
    pub waypoints: Vec<State>,
    /// The ideal policy's trajectory from the same start (drawn beside it when guided).
    pub ideal: Vec<State>,
    /// How many are drawn so far.
    pub shown: usize,
    /// The simulated robot's report, held until its drawing ends (the arm's comes when it
    /// does).
    drawing: Option<Report>,
}

impl Run {
    /// Phase `phase`'s run, with its first waypoint drawn.
    pub fn new(phase: usize, waypoints: Vec<State>, ideal: Vec<State>) -> Run {
        Run {
            phase,
            waypoints,
            ideal,
            shown: 1,
            drawing: None,
        }
    }

    fn complete(&self) -> bool {
        self.shown >= self.waypoints.len()
    }

    /// Whether this is the simulated robot's run, being drawn by the clock.
    pub fn drawn(&self) -> bool {
        self.drawing.is_some()
    }

    /// The path ends where the robot did: drawn whole, as far as it reached.
    fn end_at(&mut self, reached: usize) {
        self.waypoints.truncate(reached.max(1));
        self.shown = self.waypoints.len();
        self.drawing = None;
    }
}

impl Model {
    /// The run on the screen: the path of the engine's robot turn, while it is at one.
    pub fn run(&self) -> Option<&Run> {
        let Stage::Learnt { phase, .. } = self.session()?.stage() else {
            return None;
        };
        self.run.as_ref().filter(|r| r.phase == phase)
    }

    fn run_mut(&mut self) -> Option<&mut Run> {
        let Some(Stage::Learnt { phase, .. }) = self.session().map(|s| s.stage()) else {
            return None;
        };
        self.run.as_mut().filter(|r| r.phase == phase)
    }

    /// Whether the robot's run is under way, as the engine has it (and nothing has stopped the
    /// session).
    pub fn run_under_way(&self) -> bool {
        self.save_failure().is_none()
            && self
                .session()
                .and_then(|s| s.turn())
                .is_some_and(|t| t.under_way())
    }

    /// Whether the simulated robot's run is being drawn.
    pub(super) fn drawing(&self) -> bool {
        self.run_under_way() && self.run().is_some_and(Run::drawn)
    }

    /// Whether the arm is running (or asked to, before its driver has answered).
    pub fn arm_moving(&self) -> bool {
        self.run_under_way() && !self.run().is_some_and(Run::drawn)
    }

    /// The clock: the simulated robot's drawing goes on, and its report goes to the engine
    /// when it ends.
    pub(super) fn tick(&mut self, now_ms: u64) -> Vec<AppEffect> {
        if !self.drawing() {
            return vec![];
        }
        let Some(run) = self.run_mut() else {
            return vec![];
        };
        run.shown = (run.shown + STEPS_PER_TICK).min(run.waypoints.len());
        if run.complete() {
            return self.finish_drawing(now_ms);
        }
        vec![]
    }

    /// The drawing shown whole, and the simulated robot's report handed to the engine.
    pub(super) fn finish_drawing(&mut self, now_ms: u64) -> Vec<AppEffect> {
        match self.run_mut().and_then(|r| r.drawing.take()) {
            Some(report) if self.run_under_way() => self.report(report, now_ms),
            _ => vec![],
        }
    }

    /// Space or Esc: the engine asks the arm to stop (its report follows); the simulated
    /// robot's drawing stops where it is, and the record says `stopped`, as it does for the arm.
    pub(super) fn stop_robot(&mut self, now_ms: u64) -> Vec<AppEffect> {
        if !self.run_under_way() {
            return vec![];
        }
        let mut effects = self.input(Input::Halt(Halt::Participant), now_ms);
        let drawn = self.run_mut().and_then(|run| {
            let report = run.drawing.take()?;
            Some(Report {
                reached: run.shown.min(report.reached),
                outcome: Outcome::Stopped,
            })
        });
        if let Some(stopped) = drawn {
            // The simulated robot ran at once, when it was asked: what stops is its drawing.
            effects.retain(|e| *e != AppEffect::StopRobot);
            effects.extend(self.report(stopped, now_ms));
        }
        effects
    }

    /// The window's new size: an arm's run nobody can watch does not go on, so when the window
    /// becomes too small the arm is halted as by Space (the record says `stopped`, the screen
    /// says why). The simulated robot's drawing waits with the rest of the screen instead.
    pub(super) fn resized(&mut self, width: u16, height: u16, now_ms: u64) -> Vec<AppEffect> {
        self.size = (width, height);
        if self.mode() != Mode::TooSmall || !self.arm_moving() {
            return vec![];
        }
        self.input(Input::Halt(Halt::WindowTooSmall), now_ms)
    }

    /// The simulated robot's run, planned whole at once: drawn by the clock (at once when
    /// headless), its report handed on when the drawing ends.
    pub(super) fn robot_planned(&mut self, report: Report, now_ms: u64) -> Vec<AppEffect> {
        let instant = self.instant;
        let Some(run) = self.run_mut().filter(|r| r.drawing.is_none()) else {
            return vec![];
        };
        if instant {
            run.shown = run.waypoints.len();
        }
        if run.complete() {
            return self.report(report, now_ms);
        }
        run.drawing = Some(report);
        self.input(Input::RobotRunning, now_ms)
    }

    pub(super) fn robot_progress(&mut self, reached: usize) -> Vec<AppEffect> {
        if let Some(run) = self.run_mut() {
            run.shown = reached.max(1).min(run.waypoints.len());
        }
        vec![]
    }

    /// Hands the report to the engine; the path drawn ends where the robot did, and a fault
    /// closes any question that was open (the fault's choice covers it, and what it answered
    /// no longer stands).
    pub(super) fn report(&mut self, report: Report, now_ms: u64) -> Vec<AppEffect> {
        if !self.run_under_way() {
            // A report with no run under way (after a failed save) changes nothing.
            return vec![];
        }
        if let Some(run) = self.run_mut() {
            run.end_at(report.reached);
        }
        if matches!(report.outcome, Outcome::Fault(_)) {
            self.overlay = None;
        }
        let done = Input::RobotDone {
            reached: report.reached,
            outcome: report.outcome,
        };
        self.input(done, now_ms)
    }
}
