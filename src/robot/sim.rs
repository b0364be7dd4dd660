//! The simulated robot: it moves exactly as the metrics' simulated step says, at once.

use super::{Outcome, Report, Robot};
use crate::math::{State, in_workspace};

/// The simulated robot's name, in records and on the command line (`--robot sim`).
pub const NAME: &str = "sim";

/// A robot that is where it is told, inside the workspace.
#[derive(Debug, Clone, Default)]
pub struct SimRobot;

impl Robot for SimRobot {
    fn name(&self) -> String {
        NAME.into()
    }

    fn follow(&mut self, waypoints: &[State], progress: &mut dyn FnMut(usize) -> bool) -> Report {
        for (k, &w) in waypoints.iter().enumerate() {
            if !in_workspace(w) {
                return Report {
                    reached: k,
                    outcome: Outcome::Fault(format!(
                        "waypoint {k} ({:.1}, {:.1}) is outside the workspace",
                        w.x, w.y
                    )),
                };
            }
            if !progress(k + 1) {
                return Report {
                    reached: k + 1,
                    outcome: Outcome::Stopped,
                };
            }
        }
        Report {
            reached: waypoints.len(),
            outcome: Outcome::Completed,
        }
    }
}
