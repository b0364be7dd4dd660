//! Simulated participants: a teacher gives the session the same inputs a person's keys would
//! (slider to a value, Enter), through the same engine, so that every simulated record is a real
//! record that `analyze` reads and a person could resume.

use crate::study::record::Assignment;
use crate::study::{Group, Input, Protocol, Record, Session, Slide, Stage};

/// Who is rewarding: the reward a teacher gives to pair `demo` of phase `phase`, seeing the
/// session as it stands (the ideal reward only matters where the phase shows it).
pub trait Teacher {
    /// The reward for the pair on screen.
    fn reward(&mut self, session: &Session, phase: usize, demo: usize) -> f64;
}

impl<F: FnMut(&Session, usize, usize) -> f64> Teacher for F {
    fn reward(&mut self, session: &Session, phase: usize, demo: usize) -> f64 {
        self(session, phase, demo)
    }
}

/// Runs a whole session with a teacher at the keys and the simulated robot; returns the record.
/// Times advance by 10 ms per input from `start_ms`.
pub fn run_session(
    protocol: &Protocol,
    id: &str,
    group: Group,
    assignment: Assignment,
    teacher: &mut dyn Teacher,
    start_ms: u64,
) -> Record {
    let mut s = Session::new(protocol.clone(), id, group, assignment, "sim", start_ms);
    let mut t = start_ms;
    loop {
        t += 10;
        match s.stage() {
            Stage::Rating { phase, demo } => {
                let r = teacher.reward(&s, phase, demo);
                s.apply(Input::Slide(Slide::To(r)), t);
                s.apply(Input::Confirm, t + 5);
            }
            Stage::Learnt { .. } => {
                let done = Input::RobotDone {
                    reached: crate::teach::metrics::HORIZON,
                    outcome: "completed".into(),
                };
                s.apply(done, t);
                s.apply(Input::Confirm, t);
            }
            Stage::Done => return s.record().clone(),
            _ => {
                s.apply(Input::Confirm, t);
            }
        }
    }
}
