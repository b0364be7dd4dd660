//! A whole session driven by a teacher at the keys: the same inputs a person's keys give
//! (slider to a value, Enter), through the same engine, with the simulated robot. Simulated
//! participants and the tests use it.

use super::protocol::StepKind;
use super::record::Assignment;
use super::{Effect, Group, Input, Protocol, Record, Session, Slide, Stage, Turn};
use crate::math::{Action, State};
use crate::robot::{Robot, SimRobot};

/// Who is rewarding: the reward a teacher gives to pair `pair` of phase `phase`, seeing the
/// session as it stands (the ideal reward only matters where the phase shows it).
pub trait Teacher {
    /// The reward for the pair on screen.
    fn reward(&mut self, session: &Session, phase: usize, pair: usize) -> f64;
    /// The move demonstrated for the state on screen (action phases); by default the ideal one.
    fn demonstrate(&mut self, session: &Session, phase: usize, pair: usize) -> Action {
        let p = &session.record().phases[phase].pairs[pair];
        p.ideal_action.map_or(Action::zeros(), Action::from)
    }
}

impl<F: FnMut(&Session, usize, usize) -> f64> Teacher for F {
    fn reward(&mut self, session: &Session, phase: usize, pair: usize) -> f64 {
        self(session, phase, pair)
    }
}

/// Runs a whole session with a teacher at the keys and the simulated robot; returns the record.
/// Times advance by 10 ms per input from `start_ms`. The robot's turn goes through the engine
/// as the screen's does: the run asked for, the robot running it, its report, and after a fault
/// the simulation chosen, as an experimenter would.
pub fn run_session(
    protocol: &Protocol,
    id: &str,
    group: Group,
    assignment: Assignment,
    teacher: &mut dyn Teacher,
    start_ms: u64,
) -> Record {
    let mut s = Session::new(
        protocol.clone(),
        id,
        group,
        assignment,
        crate::robot::SIM_NAME,
        start_ms,
    );
    s.mark_simulated();
    let mut robot = SimRobot;
    // The waypoints of the run the engine asked for last.
    let mut asked: Vec<State> = Vec::new();
    let mut t = start_ms;
    loop {
        t += 10;
        match s.stage() {
            Stage::Rating { phase, pair } if s.demonstrating(phase) => {
                let u = teacher.demonstrate(&s, phase, pair);
                apply(&mut s, Input::Point(u), t, &mut asked);
                apply(&mut s, Input::Confirm, t + 5, &mut asked);
            }
            Stage::Rating { phase, pair } => {
                let r = teacher.reward(&s, phase, pair);
                apply(&mut s, Input::Slide(Slide::To(r)), t, &mut asked);
                apply(&mut s, Input::Confirm, t + 5, &mut asked);
            }
            // The whole turn at one time: the run asked for, run, reported, and Enter.
            Stage::Learnt { .. } => {
                while let Some(turn) = s.turn() {
                    let input = match turn {
                        Turn::Asked => Input::RobotRunning,
                        Turn::Running | Turn::Halting(_) => {
                            let report = robot.follow(&asked, &mut |_| true);
                            Input::RobotDone {
                                reached: report.reached,
                                outcome: report.outcome,
                            }
                        }
                        Turn::Faulted => Input::SwitchRobot {
                            to: robot.name(),
                            reason: s.fault().unwrap_or_default().to_string(),
                        },
                        Turn::Reported { .. } => Input::Confirm,
                    };
                    apply(&mut s, input, t, &mut asked);
                }
            }
            Stage::Done | Stage::Declined => return s.record().clone(),
            // A simulated participant agrees, and leaves every question unanswered: nothing
            // says how a simulated teacher would answer one, and a made-up answer would read
            // as a person's in the export (the engine takes a simulated sitting's blanks).
            Stage::Step { step, .. } => {
                if s.protocol().file.steps[step].kind == StepKind::Consent {
                    apply(&mut s, Input::Agree, t, &mut asked);
                }
                apply(&mut s, Input::Confirm, t + 5, &mut asked);
            }
            _ => {
                apply(&mut s, Input::Confirm, t, &mut asked);
            }
        }
    }
}

/// Applies an input to the session, keeping the waypoints of a run it asks for.
fn apply(s: &mut Session, input: Input, t: u64, asked: &mut Vec<State>) {
    for effect in s.apply(input, t) {
        if let Effect::RunRobot { waypoints, .. } = effect {
            *asked = waypoints;
        }
    }
}
