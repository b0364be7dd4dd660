//! A whole session driven by a teacher at the keys: the same inputs a person's keys give
//! (slider to a value, Enter), through the same engine, with the simulated robot. Simulated
//! participants and the tests use it.

use super::protocol::{ItemKind, StepKind};
use super::record::Assignment;
use super::{Edit, Group, Input, Protocol, Record, Session, Slide, Stage};
use crate::math::Action;
use crate::math::metrics::HORIZON;
use crate::robot::Outcome;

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
/// Times advance by 10 ms per input from `start_ms`.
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
    let mut t = start_ms;
    loop {
        t += 10;
        match s.stage() {
            Stage::Rating { phase, pair } if s.demonstrating(phase) => {
                let u = teacher.demonstrate(&s, phase, pair);
                s.apply(Input::Point(u), t);
                s.apply(Input::Confirm, t + 5);
            }
            Stage::Rating { phase, pair } => {
                let r = teacher.reward(&s, phase, pair);
                s.apply(Input::Slide(Slide::To(r)), t);
                s.apply(Input::Confirm, t + 5);
            }
            Stage::Learnt { .. } => {
                let done = Input::RobotDone {
                    reached: HORIZON,
                    outcome: Outcome::Completed,
                };
                s.apply(done, t);
                s.apply(Input::Confirm, t);
            }
            Stage::Done | Stage::Declined => return s.record().clone(),
            // A simulated participant agrees, and answers every question with its first
            // option, its lowest number or a word: the steps carry no figure of the study.
            Stage::Step { step, item } => {
                let spec = &s.protocol().file.steps[step];
                let edits: Vec<Input> = match spec.items.get(item).map(|i| &i.answer) {
                    _ if spec.kind == StepKind::Consent => vec![Input::Agree],
                    Some(ItemKind::Number { min, .. }) => min
                        .to_string()
                        .chars()
                        .map(|c| Input::Edit(Edit::Char(c)))
                        .collect(),
                    Some(ItemKind::Text { .. }) => vec![Input::Edit(Edit::Char('x'))],
                    Some(_) => vec![Input::Edit(Edit::Pick(0))],
                    None => vec![],
                };
                for input in edits {
                    s.apply(input, t);
                }
                s.apply(Input::Confirm, t + 5);
            }
            _ => {
                s.apply(Input::Confirm, t);
            }
        }
    }
}
