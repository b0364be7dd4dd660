//! The robot's turn after a phase is learnt, held by the engine as a value of the stage
//! (`Stage::Learnt { turn, .. }`): asked for, running, halting and why, reported and how it was
//! halted, or faulted and waiting for the experimenter's choice. The screen, the monitor's view
//! and the simulated sessions all read it from here; none keeps a copy to hold in step.

use super::{Effect, Session, Stage};
use crate::robot::Outcome;
use crate::study::outcome;
use crate::study::record::{RobotChange, RobotRun};

/// Why a run was asked to stop before its end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Halt {
    /// The participant pressed Space or Esc.
    Participant,
    /// The window became too small to watch the arm move.
    WindowTooSmall,
}

/// Where the robot's turn is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Turn {
    /// The run is asked for ([`Effect::RunRobot`]); the robot has not answered yet.
    Asked,
    /// The robot runs: the arm moving, or the simulated robot's run being drawn.
    Running,
    /// A stop was asked, for this cause ([`Effect::StopRobot`]); the robot's report follows.
    Halting(Halt),
    /// The robot's report is in the record: the run is over. `halted` says why a stop had been
    /// asked, if one was.
    Reported {
        /// Why the run was asked to stop, if it was.
        halted: Option<Halt>,
    },
    /// The robot failed (its report is in the record): the experimenter chooses how to go on,
    /// and only their choice ([`Input::SwitchRobot`](super::Input::SwitchRobot)) ends it.
    Faulted,
}

impl Turn {
    /// Whether the run is under way: asked for, running or halting.
    pub fn under_way(self) -> bool {
        matches!(self, Turn::Asked | Turn::Running | Turn::Halting(_))
    }

    /// Why the run was (or is being) halted, if it was.
    pub fn halt(self) -> Option<Halt> {
        match self {
            Turn::Halting(cause) => Some(cause),
            Turn::Reported { halted } => halted,
            _ => None,
        }
    }
}

impl Session {
    /// The robot's turn, after a phase is learnt.
    pub fn turn(&self) -> Option<Turn> {
        match self.stage {
            Stage::Learnt { turn, .. } => Some(turn),
            _ => None,
        }
    }

    /// What failed, while the experimenter's choice after a fault is open.
    pub fn fault(&self) -> Option<&str> {
        let Stage::Learnt {
            phase,
            turn: Turn::Faulted,
        } = self.stage
        else {
            return None;
        };
        let run = self.record.phases[phase].result.as_ref()?.robot.as_ref()?;
        match &run.outcome {
            Outcome::Fault(why) => Some(why),
            _ => None,
        }
    }

    pub(super) fn set_turn(&mut self, phase: usize, turn: Turn) {
        self.stage = Stage::Learnt { phase, turn };
    }

    /// The robot answered that it runs.
    pub(super) fn robot_running(&mut self, phase: usize, turn: Turn) -> Vec<Effect> {
        if turn == Turn::Asked {
            self.set_turn(phase, Turn::Running);
        }
        vec![]
    }

    /// A stop is asked while the run is under way; the first cause stands.
    pub(super) fn halt(&mut self, phase: usize, turn: Turn, cause: Halt) -> Vec<Effect> {
        match turn {
            Turn::Asked | Turn::Running => {
                self.set_turn(phase, Turn::Halting(cause));
                vec![Effect::StopRobot]
            }
            _ => vec![],
        }
    }

    /// The robot's report: recorded once, for the run under way.
    pub(super) fn robot_done(
        &mut self,
        phase: usize,
        turn: Turn,
        reached: usize,
        outcome: Outcome,
    ) -> Vec<Effect> {
        if !turn.under_way() {
            return vec![];
        }
        let robot = self.robot.clone();
        let Some(result) = self.record.phases[phase].result.as_mut() else {
            return vec![];
        };
        let next = match outcome {
            Outcome::Fault(_) => Turn::Faulted,
            _ => Turn::Reported {
                halted: turn.halt(),
            },
        };
        let (planned, ideal) = outcome::trajectories(&self.protocol, phase, result);
        result.robot = Some(RobotRun {
            robot,
            planned,
            ideal,
            reached,
            outcome,
        });
        self.set_turn(phase, next);
        vec![Effect::Save]
    }

    /// Switches to another robot for the runs to come (after a fault, to the simulation), and
    /// records the switch and why; the fault's choice is then made and the run stands over.
    pub(super) fn switch_robot(&mut self, to: &str, reason: &str, now_ms: u64) -> Vec<Effect> {
        let from = std::mem::replace(&mut self.robot, to.to_string());
        if let Some(s) = self.record.sittings.last_mut() {
            s.robot_changes.push(RobotChange {
                at_ms: now_ms,
                from,
                to: to.to_string(),
                reason: reason.to_string(),
            });
        }
        if let Stage::Learnt {
            phase,
            turn: Turn::Faulted,
        } = self.stage
        {
            self.set_turn(phase, Turn::Reported { halted: None });
        }
        vec![Effect::Save]
    }
}
