//! The robot's turn after a phase is learnt, as named states: asked for, the arm moving, the
//! simulated robot's run drawn, reported to the engine, or faulted. Every change of state is a
//! message through `update`: the driver's start, progress and report, the clock, the stop key,
//! the window's size.

use super::{AppEffect, Mode, Model, STEPS_PER_TICK};
use crate::math::State;
use crate::robot::{Outcome, Report};
use crate::study::Input;

/// A run's path on the screen.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The waypoints (cut where the robot stopped, once it has).
    pub waypoints: Vec<State>,
    /// The ideal policy's trajectory from the same start (drawn beside it when guided).
    pub ideal: Vec<State>,
    /// How many are drawn so far.
    pub shown: usize,
}

impl Run {
    /// A run with its first waypoint drawn.
    pub fn new(waypoints: Vec<State>, ideal: Vec<State>) -> Run {
        Run {
            waypoints,
            ideal,
            shown: 1,
        }
    }

    fn complete(&self) -> bool {
        self.shown >= self.waypoints.len()
    }

    /// The path ends where the robot did: drawn whole, as far as it reached.
    fn end_at(&mut self, reached: usize) {
        self.waypoints.truncate(reached.max(1));
        self.shown = self.waypoints.len();
    }
}

/// Where the robot's turn is.
#[derive(Debug, Clone, PartialEq)]
pub enum RobotTurn {
    /// No run on the screen (any stage but a run's).
    Idle,
    /// The run is asked for; the driver has not answered yet.
    Starting(Run),
    /// The arm moves in its own thread; the path drawn follows its progress.
    Moving {
        /// The path.
        run: Run,
        /// The arm was halted because the window became too small to watch it.
        halted_for_window: bool,
    },
    /// The simulated robot's run, drawn by the clock; its report waits for the drawing's end.
    Drawing {
        /// The path.
        run: Run,
        /// What the robot reported.
        report: Report,
    },
    /// The run is over, drawn whole, and the engine has its report.
    Reported {
        /// The path.
        run: Run,
        /// The arm was halted because the window became too small to watch it.
        halted_for_window: bool,
    },
    /// The robot failed (the engine has the report): the experimenter chooses how to go on.
    Faulted {
        /// The path.
        run: Run,
        /// What failed.
        why: String,
    },
}

impl RobotTurn {
    /// The path on the screen, if a run is.
    pub fn run(&self) -> Option<&Run> {
        match self {
            RobotTurn::Idle => None,
            RobotTurn::Starting(run)
            | RobotTurn::Moving { run, .. }
            | RobotTurn::Drawing { run, .. }
            | RobotTurn::Reported { run, .. }
            | RobotTurn::Faulted { run, .. } => Some(run),
        }
    }

    /// Whether the run is under way: asked for, moving or being drawn.
    pub fn under_way(&self) -> bool {
        matches!(
            self,
            RobotTurn::Starting(_) | RobotTurn::Moving { .. } | RobotTurn::Drawing { .. }
        )
    }

    /// Whether the arm is moving.
    pub fn moving(&self) -> bool {
        matches!(self, RobotTurn::Moving { .. })
    }

    /// Whether the arm's run was halted because the window became too small.
    pub fn halted_for_window(&self) -> bool {
        matches!(
            self,
            RobotTurn::Moving {
                halted_for_window: true,
                ..
            } | RobotTurn::Reported {
                halted_for_window: true,
                ..
            }
        )
    }

    /// What failed, while the experimenter's choice after a fault is open.
    pub fn fault(&self) -> Option<&str> {
        match self {
            RobotTurn::Faulted { why, .. } => Some(why),
            _ => None,
        }
    }

    /// The experimenter chose how to go on after the fault: the run stays on the screen, over.
    pub(super) fn accept_fault(&mut self) {
        *self = match self.take() {
            RobotTurn::Faulted { run, .. } => RobotTurn::Reported {
                run,
                halted_for_window: false,
            },
            other => other,
        };
    }

    fn take(&mut self) -> RobotTurn {
        std::mem::replace(self, RobotTurn::Idle)
    }
}

impl Model {
    /// The clock: the simulated robot's drawing goes on, and its report goes to the engine
    /// when it ends.
    pub(super) fn tick(&mut self, now_ms: u64) -> Vec<AppEffect> {
        let RobotTurn::Drawing { run, .. } = &mut self.turn else {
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
        match self.turn.take() {
            RobotTurn::Drawing { run, report } => self.report(run, report, false, now_ms),
            other => {
                self.turn = other;
                vec![]
            }
        }
    }

    /// Space or Esc: the arm is asked to stop (its report follows); the simulated robot's
    /// drawing stops where it is, and the record says `stopped`, as it does for the arm.
    pub(super) fn stop_robot(&mut self, now_ms: u64) -> Vec<AppEffect> {
        match self.turn.take() {
            RobotTurn::Drawing { run, report } => {
                let stopped = Report {
                    reached: run.shown.min(report.reached),
                    outcome: Outcome::Stopped,
                };
                self.report(run, stopped, false, now_ms)
            }
            turn @ (RobotTurn::Starting(_) | RobotTurn::Moving { .. }) => {
                self.turn = turn;
                vec![AppEffect::StopRobot]
            }
            other => {
                self.turn = other;
                vec![]
            }
        }
    }

    /// The window's new size: an arm's run nobody can watch does not go on, so when the window
    /// becomes too small the arm is halted as by Space (the record says `stopped`, the screen
    /// says why). The simulated robot's drawing waits with the rest of the screen instead.
    pub(super) fn resized(&mut self, width: u16, height: u16) -> Vec<AppEffect> {
        self.size = (width, height);
        if self.mode() != Mode::TooSmall {
            return vec![];
        }
        match &mut self.turn {
            RobotTurn::Moving {
                halted_for_window: halted @ false,
                ..
            } => {
                *halted = true;
                vec![AppEffect::StopRobot]
            }
            _ => vec![],
        }
    }

    pub(super) fn robot_planned(&mut self, report: Report, now_ms: u64) -> Vec<AppEffect> {
        let RobotTurn::Starting(mut run) = self.turn.take() else {
            return vec![];
        };
        if self.instant {
            run.shown = run.waypoints.len();
        }
        if run.complete() {
            return self.report(run, report, false, now_ms);
        }
        self.turn = RobotTurn::Drawing { run, report };
        vec![]
    }

    pub(super) fn robot_moving(&mut self) -> Vec<AppEffect> {
        if let RobotTurn::Starting(run) = self.turn.take() {
            self.turn = RobotTurn::Moving {
                run,
                halted_for_window: false,
            };
        }
        vec![]
    }

    pub(super) fn robot_progress(&mut self, reached: usize) -> Vec<AppEffect> {
        if let RobotTurn::Moving { run, .. } = &mut self.turn {
            run.shown = reached.max(1).min(run.waypoints.len());
        }
        vec![]
    }

    pub(super) fn robot_finished(&mut self, report: Report, now_ms: u64) -> Vec<AppEffect> {
        match self.turn.take() {
            RobotTurn::Starting(run) => self.report(run, report, false, now_ms),
            RobotTurn::Moving {
                run,
                halted_for_window,
            } => self.report(run, report, halted_for_window, now_ms),
            // A report with no run under way (after a failed save) changes nothing.
            other => {
                self.turn = other;
                vec![]
            }
        }
    }

    /// Hands the report to the engine; the path drawn ends where the robot did, and a fault
    /// opens the experimenter's choice (over any question that was open).
    fn report(
        &mut self,
        mut run: Run,
        report: Report,
        halted_for_window: bool,
        now_ms: u64,
    ) -> Vec<AppEffect> {
        run.end_at(report.reached);
        self.turn = match &report.outcome {
            Outcome::Fault(why) => {
                if self.save_failure().is_none() {
                    self.overlay = None;
                }
                RobotTurn::Faulted {
                    run,
                    why: why.clone(),
                }
            }
            _ => RobotTurn::Reported {
                run,
                halted_for_window,
            },
        };
        let done = Input::RobotDone {
            reached: report.reached,
            outcome: report.outcome,
        };
        self.input(done, now_ms)
    }
}
