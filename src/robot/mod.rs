//! The robot behind a trait: the study asks it to follow a trajectory of the learnt policy and
//! hears back how far it got. The simulation is the default; the uArm driver plugs in here.

mod calibration;
mod check;
mod choice;
// The arm's wire format is a namespace of its own (its commands, replies and error codes), which
// the driver's tests speak to the vendor firmware directly; the rest is behind the list below.
pub mod gcode;
mod sim;
mod uarm;

pub use calibration::{Calibration, CalibrationError};
pub use check::{check as check_arm, list as list_ports};
pub use choice::RobotChoice;
pub use sim::{NAME as SIM_NAME, SimRobot};
pub use uarm::{BAUD, Timeouts, USB_PID, USB_VID, Uarm, UarmError, open_port};

use crate::math::State;

/// How a run ended, as the driver reports it and the record keeps it (`completed`, `stopped`
/// or `fault: …`).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum Outcome {
    /// Every waypoint reached.
    Completed,
    /// Stopped on request (Space or Esc, or the experimenter).
    Stopped,
    /// The robot failed; what happened and what to do.
    Fault(String),
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Outcome::Completed => f.write_str("completed"),
            Outcome::Stopped => f.write_str("stopped"),
            Outcome::Fault(why) => write!(f, "fault: {why}"),
        }
    }
}

impl From<Outcome> for String {
    fn from(o: Outcome) -> String {
        o.to_string()
    }
}

impl TryFrom<String> for Outcome {
    type Error = crate::math::UnknownName;
    fn try_from(s: String) -> Result<Self, crate::math::UnknownName> {
        match s.as_str() {
            "completed" => Ok(Outcome::Completed),
            "stopped" => Ok(Outcome::Stopped),
            _ => s
                .strip_prefix("fault: ")
                .map(|why| Outcome::Fault(why.to_string()))
                .ok_or_else(|| {
                    crate::math::UnknownName::new(
                        &s,
                        "a robot's outcome: `completed`, `stopped` or `fault: …`",
                    )
                }),
        }
    }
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
