//! The robot behind a trait: the study asks it to follow a trajectory of the learnt policy and
//! hears back how far it got. The simulation is the default; the uArm driver plugs in here.

pub mod calibration;
pub mod check;
pub mod gcode;
pub mod sim;
pub mod uarm;

use crate::math::State;

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Every waypoint reached.
    Completed,
    /// Stopped on request (Space or Esc, or the experimenter).
    Stopped,
    /// The robot failed; what happened and what to do.
    Fault(String),
}

/// What a robot reports after a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Waypoints reached.
    pub reached: usize,
    /// How it ended.
    pub outcome: Outcome,
}

/// A robot that can follow a trajectory in the workspace.
pub trait Robot: Send {
    /// How the record names it (`sim`, `uarm:/dev/ttyACM0`).
    fn name(&self) -> String;
    /// Follows the waypoints (workspace mm) in order. `progress` hears the number reached so
    /// far and answers whether to go on (false: stop at once). A live robot also asks it while
    /// a move is under way (with the same number, at least every 50 ms), so that a stop is
    /// prompt rather than at the next waypoint.
    fn follow(&mut self, waypoints: &[State], progress: &mut dyn FnMut(usize) -> bool) -> Report;
    /// Whether it moves in real time (the screen then follows its progress, not a timer).
    fn live(&self) -> bool {
        false
    }
    /// What the record should keep of it: firmware, calibration.
    fn settings(&self) -> Option<serde_json::Value> {
        None
    }
}
