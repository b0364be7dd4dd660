//! Starting a session: a new record built from the protocol, or a recorded one resumed at its
//! next unanswered pair after checking it whole against its own protocol (`study::check`).

use super::{Draft, Effect, ResumeError, Session, Stage};
use crate::math::Action;
use crate::study::protocol::{CODE_ALPHABET, Group, Place, Protocol};
use crate::study::record::{Assignment, Record, Status, sitting, slider_middle};

impl Session {
    /// A new session for a participant.
    pub fn new(
        protocol: Protocol,
        participant: &str,
        group: Group,
        assignment: Assignment,
        robot: &str,
        now_ms: u64,
    ) -> Session {
        let middle = slider_middle(&protocol.file.slider);
        let record = Record::fresh(&protocol, participant, group, assignment, robot, now_ms);
        let mut session = Session {
            protocol,
            record,
            stage: Stage::Welcome,
            slider: middle,
            arrow: Action::zeros(),
            showing_since: now_ms,
            robot: robot.to_string(),
            draft: Draft::None,
            problem: None,
            unconfirmed: Default::default(),
        };
        session.begin(now_ms);
        session
    }

    /// Draws this participant's completion code, when the protocol draws one per participant
    /// (the caller gives the randomness: the system's for a person, a seeded one for a
    /// simulation). A code already drawn stays.
    pub fn draw_completion_code(&mut self, rng: &mut impl rand::Rng) {
        let Some(n) = self
            .protocol
            .file
            .completion
            .as_ref()
            .and_then(|c| c.random_chars)
        else {
            return;
        };
        if self.record.completion_code.is_none() {
            let code = (0..n)
                .map(|_| char::from(CODE_ALPHABET[rng.random_range(0..CODE_ALPHABET.len())]))
                .collect();
            self.record.completion_code = Some(code);
        }
    }

    /// Resumes a recorded session at its next unanswered pair. Returns the effects of getting
    /// there (a phase whose pairs were all confirmed but whose learner had not run yet runs now).
    pub fn resume(
        mut record: Record,
        robot: &str,
        now_ms: u64,
    ) -> Result<(Session, Vec<Effect>), ResumeError> {
        match record.status {
            Status::Complete => return Err(ResumeError::Complete),
            Status::Declined => return Err(ResumeError::Declined),
            Status::InProgress => {}
        }
        let protocol = crate::study::check::check(&record).map_err(ResumeError::Invalid)?;
        record.sittings.push(sitting(robot, now_ms));
        let middle = slider_middle(&protocol.file.slider);
        let mut session = Session {
            protocol,
            record,
            stage: Stage::Welcome,
            slider: middle,
            arrow: Action::zeros(),
            showing_since: now_ms,
            robot: robot.to_string(),
            draft: Draft::None,
            problem: None,
            unconfirmed: Default::default(),
        };
        let effects = session.resume_point(now_ms);
        Ok((session, effects))
    }

    /// Marks the sitting under way as a simulated teacher's.
    pub fn mark_simulated(&mut self) {
        if let Some(s) = self.record.sittings.last_mut() {
            s.simulated = true;
        }
    }

    /// Says who runs the sitting under way: the account, the machine, and whether a key script
    /// plays it.
    pub fn mark_sitting(&mut self, by: &RunBy) {
        if let Some(s) = self.record.sittings.last_mut() {
            s.account = by.account.clone();
            s.host = by.host.clone();
            s.scripted = by.scripted;
        }
    }

    /// Marks a new record as a pilot's (before its first save).
    pub fn mark_pilot(&mut self) {
        self.record.pilot = true;
    }

    /// Allocates a session whose protocol allocates on consent ([`Assignment::Pending`] until
    /// then): its group, and the guidance of its phases, which nobody has seen yet.
    pub fn allocate(&mut self, group: Group, assignment: Assignment) {
        self.record.group = Some(group);
        self.record.assignment = assignment;
        for (ph, rec) in self.protocol.phases.iter().zip(&mut self.record.phases) {
            rec.guided = ph.guided(group);
            rec.show_ideal = ph.guided(group).then_some(ph.spec.show_ideal);
        }
    }

    /// Whether anything after place `k` of the order has begun.
    fn begun_after(&self, k: usize) -> bool {
        self.protocol.sequence[k + 1..].iter().any(|&p| match p {
            Place::Welcome => false,
            Place::Phase(i) => self.record.phases[i].pairs.iter().any(|p| p.answered()),
            Place::Step(j) => self.record.steps[j].begun(),
        })
    }

    fn resume_point(&mut self, now_ms: u64) -> Vec<Effect> {
        for k in 0..self.protocol.sequence.len() {
            let i = match self.protocol.sequence[k] {
                Place::Welcome if self.begun_after(k) => continue,
                Place::Welcome => {
                    self.stage = Stage::Welcome;
                    return vec![];
                }
                Place::Step(j) if self.record.steps[j].done() => continue,
                place @ Place::Step(_) => {
                    self.enter(place, now_ms);
                    return vec![];
                }
                Place::Phase(i) => i,
            };
            let ph = &self.record.phases[i];
            let answered = ph.pairs.iter().filter(|p| p.answered()).count();
            if answered == 0 {
                self.stage = Stage::Instructions { phase: i };
                return vec![];
            }
            if answered < ph.pairs.len() {
                let pair = ph.pairs.iter().position(|p| !p.answered()).unwrap_or(0);
                self.show(i, pair, now_ms);
                return vec![];
            }
            let robot_ran = ph.result.as_ref().is_some_and(|r| r.robot.is_some());
            if !robot_ran {
                return self.finish_phase(i);
            }
            if self.targeted(i) && self.record.phases[i].advice.is_none() {
                return self.advise(i);
            }
        }
        self.stage = Stage::Done;
        self.record.status = Status::Complete;
        vec![Effect::Save]
    }
}

/// Who runs a sitting, as its record keeps it.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RunBy {
    /// The account (`USER`), where known.
    pub account: Option<String>,
    /// The machine's name.
    pub host: Option<String>,
    /// Whether a key script plays it.
    pub scripted: bool,
}
