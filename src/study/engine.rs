//! The participant's session as a state machine: which pair is shown, the slider, confirm and
//! back, the end of a phase (the learner runs) and the robot's turn. It performs no I/O: each
//! input returns the effects (save, run the robot) its caller must carry out.

use super::outcome;
use super::protocol::TeachMode;
use super::protocol::{Group, Protocol, SliderSpec};
use super::record::Advice;
use super::record::ArrowMove;
use super::record::{
    Assignment, FORMAT, PairRecord, PhaseRecord, Record, Revision, RobotChange, RobotRun, Sitting,
    SliderMove, Status, program,
};
use crate::teach::diagnose::{self, Rated};
use crate::teach::{Action, Policy, State, clamp_action, ideal_gain};

/// Where the participant is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The opening screen.
    Welcome,
    /// Instructions before phase `phase`.
    Instructions {
        /// Index of the phase.
        phase: usize,
    },
    /// Rating a pair.
    Rating {
        /// Index of the phase.
        phase: usize,
        /// Index of the pair within it.
        demo: usize,
    },
    /// A guided phase's feedback after a confirmed reward: the ideal reward and the difference.
    Feedback {
        /// Index of the phase.
        phase: usize,
        /// Index of the pair within it.
        demo: usize,
    },
    /// The learner's result and the robot's run after a phase.
    Learnt {
        /// Index of the phase.
        phase: usize,
    },
    /// Targeted feedback after a phase: the reading that matters most, with an example.
    Advice {
        /// Index of the phase.
        phase: usize,
    },
    /// Every phase done.
    Done,
}

/// How the slider moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Slide {
    /// By `n` fine steps (negative: down).
    Fine(i32),
    /// By `n` coarse steps.
    Coarse(i32),
    /// To the bottom of the scale.
    Min,
    /// To the top of the scale.
    Max,
    /// To a value (a mouse click), clamped to the scale.
    To(f64),
}

/// What the participant (or a simulated teacher, or the robot) does.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// Move the slider (reward phases).
    Slide(Slide),
    /// Move the arrowhead by this much, mm (action phases).
    Nudge(Action),
    /// Put the arrowhead at this action (a mouse click; action phases).
    Point(Action),
    /// Enter: confirm the reward, or go on.
    Confirm,
    /// Backspace: back to the previous pair of the phase.
    Back,
    /// The robot finished (or stopped, or failed) the run it was asked for.
    RobotDone {
        /// Waypoints reached.
        reached: usize,
        /// `completed`, `stopped` or `fault: …`.
        outcome: String,
    },
}

/// What the caller must do after an input.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Save the record now (a reward was confirmed, or a phase result is ready).
    Save,
    /// Have the robot follow this trajectory, then send [`Input::RobotDone`].
    RunRobot {
        /// Waypoints, workspace mm.
        waypoints: Vec<State>,
    },
    /// The session is complete.
    Finished,
}

/// A participant's session.
#[derive(Debug, Clone)]
pub struct Session {
    protocol: Protocol,
    record: Record,
    stage: Stage,
    slider: f64,
    arrow: Action,
    robot: String,
}

/// Why a record cannot be resumed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ResumeError {
    /// The record's own protocol copy does not validate (hand-edited?).
    #[error("the record's protocol is not valid: {0}")]
    Protocol(String),
    /// The record's phases do not match its protocol.
    #[error("the record does not match its own protocol: {0}")]
    Mismatch(String),
    /// The session is already complete.
    #[error("this participant has already finished; a finished session is never overwritten")]
    Complete,
}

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
        let phases = protocol
            .phases
            .iter()
            .map(|ph| {
                let actions = ph.spec.teach == TeachMode::Actions;
                let ideal = Policy::linear(ph.skill.centre(), ideal_gain(&ph.skill));
                PhaseRecord {
                    id: ph.spec.id.clone(),
                    skill: ph.spec.skill.clone(),
                    guided: ph.guided(group),
                    teach: ph.spec.teach,
                    pairs: ph
                        .pairs
                        .iter()
                        .map(|&(x, u)| {
                            // An action phase shows the state only; its answer is a move.
                            let ideal_action = clamp_action(ideal.act(x));
                            let shown = if actions { Action::zeros() } else { u };
                            PairRecord {
                                state: x.into(),
                                action: shown.into(),
                                ideal_reward: ph
                                    .skill
                                    .reward(x, if actions { ideal_action } else { u }),
                                slider_start: middle,
                                reward: None,
                                shown_ms: None,
                                confirmed_ms: None,
                                slider: Vec::new(),
                                revisions: Vec::new(),
                                ideal_action: actions.then(|| ideal_action.into()),
                                demo: None,
                                arrow: Vec::new(),
                            }
                        })
                        .collect(),
                    result: None,
                    advice: None,
                }
            })
            .collect();
        let record = Record {
            format: FORMAT,
            participant: participant.to_string(),
            group,
            assignment,
            status: Status::InProgress,
            created_ms: now_ms,
            updated_ms: now_ms,
            sittings: vec![sitting(robot, now_ms)],
            protocol: protocol.file.clone(),
            evaluation_starts: protocol.starts.iter().map(|&s| s.into()).collect(),
            phases,
        };
        Session {
            protocol,
            record,
            stage: Stage::Welcome,
            slider: middle,
            arrow: Action::zeros(),
            robot: robot.to_string(),
        }
    }

    /// Resumes a recorded session at its next unanswered pair. Returns the effects of getting
    /// there (a phase whose pairs were all confirmed but whose learner had not run yet runs now).
    pub fn resume(
        mut record: Record,
        robot: &str,
        now_ms: u64,
    ) -> Result<(Session, Vec<Effect>), ResumeError> {
        if record.status == Status::Complete {
            return Err(ResumeError::Complete);
        }
        let protocol = Protocol::build(record.protocol.clone())
            .map_err(|e| ResumeError::Protocol(e.to_string()))?;
        check_matches(&protocol, &record)?;
        record.sittings.push(sitting(robot, now_ms));
        let middle = slider_middle(&protocol.file.slider);
        let mut session = Session {
            protocol,
            record,
            stage: Stage::Welcome,
            slider: middle,
            arrow: Action::zeros(),
            robot: robot.to_string(),
        };
        let effects = session.resume_point(now_ms);
        Ok((session, effects))
    }

    fn resume_point(&mut self, now_ms: u64) -> Vec<Effect> {
        for (i, ph) in self.record.phases.iter().enumerate() {
            let answered = ph.pairs.iter().filter(|p| p.answered()).count();
            if answered == 0 && i > 0 {
                self.stage = Stage::Instructions { phase: i };
                return vec![];
            }
            if answered < ph.pairs.len() {
                let demo = ph.pairs.iter().position(|p| !p.answered()).unwrap_or(0);
                if answered == 0 {
                    self.stage = Stage::Welcome;
                } else {
                    self.show(i, demo, now_ms);
                }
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
        vec![Effect::Save, Effect::Finished]
    }

    /// The record as it stands.
    pub fn record(&self) -> &Record {
        &self.record
    }
    /// The protocol being run.
    pub fn protocol(&self) -> &Protocol {
        &self.protocol
    }
    /// Where the participant is.
    pub fn stage(&self) -> Stage {
        self.stage
    }
    /// The slider's value.
    pub fn slider(&self) -> f64 {
        self.slider
    }
    /// The slider's scale.
    pub fn scale(&self) -> SliderSpec {
        self.protocol.file.slider
    }

    /// Applies one input at time `now_ms` (ms since the Unix epoch).
    pub fn apply(&mut self, input: Input, now_ms: u64) -> Vec<Effect> {
        self.record.updated_ms = self.record.updated_ms.max(now_ms);
        match (self.stage, input) {
            (Stage::Rating { phase, demo }, Input::Nudge(d)) if self.demonstrating(phase) => {
                self.move_arrow(phase, demo, self.arrow + d, now_ms);
                vec![]
            }
            (Stage::Rating { phase, demo }, Input::Point(u)) if self.demonstrating(phase) => {
                self.move_arrow(phase, demo, u, now_ms);
                vec![]
            }
            (Stage::Rating { phase, demo }, Input::Slide(s)) if !self.demonstrating(phase) => {
                let value = self.slid(s);
                if value != self.slider {
                    self.slider = value;
                    let pair = &mut self.record.phases[phase].pairs[demo];
                    pair.slider.push(SliderMove {
                        t_ms: now_ms,
                        value,
                    });
                }
                vec![]
            }
            (Stage::Rating { phase, demo }, Input::Confirm) => self.confirm(phase, demo, now_ms),
            (Stage::Rating { phase, demo }, Input::Back) if demo > 0 => {
                self.show(phase, demo - 1, now_ms);
                vec![]
            }
            (Stage::Feedback { phase, demo }, Input::Back) => {
                self.show(phase, demo, now_ms);
                vec![]
            }
            (Stage::Feedback { phase, .. }, Input::Confirm) => self.next_in_phase(phase, now_ms),
            (Stage::Welcome, Input::Confirm) => {
                self.stage = Stage::Instructions { phase: 0 };
                vec![]
            }
            (Stage::Instructions { phase }, Input::Confirm) => self.next_in_phase(phase, now_ms),
            (Stage::Learnt { phase }, Input::RobotDone { reached, outcome }) => {
                self.robot_done(phase, reached, outcome)
            }
            (Stage::Learnt { phase }, Input::Confirm) if self.robot_ran(phase) => {
                if self.targeted(phase) {
                    self.advise(phase)
                } else {
                    self.after_phase(phase)
                }
            }
            (Stage::Advice { phase }, Input::Confirm) => self.after_phase(phase),
            _ => vec![],
        }
    }

    /// Whether phase `phase` is taught by demonstrating actions.
    pub fn demonstrating(&self, phase: usize) -> bool {
        self.record.phases[phase].teach == TeachMode::Actions
    }

    /// The arrowhead's action (action phases).
    pub fn arrow(&self) -> Action {
        self.arrow
    }

    /// Moves the arrowhead, kept inside the admissible square, and records the move.
    fn move_arrow(&mut self, phase: usize, demo: usize, to: Action, now_ms: u64) {
        let to = clamp_action(to.map(|v| if v.is_finite() { v } else { 0.0 }));
        if to != self.arrow {
            self.arrow = to;
            let pair = &mut self.record.phases[phase].pairs[demo];
            pair.arrow.push(ArrowMove {
                t_ms: now_ms,
                action: to.into(),
            });
        }
    }

    fn slid(&self, s: Slide) -> f64 {
        let sc = self.scale();
        let v = match s {
            Slide::Fine(n) => self.slider + f64::from(n) * sc.fine,
            Slide::Coarse(n) => self.slider + f64::from(n) * sc.coarse,
            Slide::Min => sc.min,
            Slide::Max => sc.max,
            Slide::To(v) if v.is_finite() => v,
            Slide::To(_) => self.slider,
        };
        v.clamp(sc.min, sc.max)
    }

    /// Shows pair `demo` of `phase`: the slider at its confirmed reward, or at its start.
    fn show(&mut self, phase: usize, demo: usize, now_ms: u64) {
        let pair = &mut self.record.phases[phase].pairs[demo];
        pair.shown_ms.get_or_insert(now_ms);
        self.slider = pair.reward.unwrap_or(pair.slider_start);
        self.arrow = pair.demo.map_or(Action::zeros(), Action::from);
        self.stage = Stage::Rating { phase, demo };
    }

    fn confirm(&mut self, phase: usize, demo: usize, now_ms: u64) -> Vec<Effect> {
        let guided = self.record.phases[phase].guided;
        let actions = self.record.phases[phase].teach == TeachMode::Actions;
        let pair = &mut self.record.phases[phase].pairs[demo];
        if let (true, Some(confirmed_ms)) = (pair.answered(), pair.confirmed_ms) {
            pair.revisions.push(Revision {
                reward: pair.reward,
                demo: pair.demo,
                confirmed_ms,
            });
        }
        if actions {
            pair.demo = Some(self.arrow.into());
        } else {
            pair.reward = Some(self.slider);
        }
        pair.confirmed_ms = Some(now_ms);
        let mut effects = vec![Effect::Save];
        if guided {
            self.stage = Stage::Feedback { phase, demo };
        } else {
            effects.extend(self.next_in_phase(phase, now_ms));
        }
        effects
    }

    /// The first unanswered pair of the phase, or the phase's end.
    fn next_in_phase(&mut self, phase: usize, now_ms: u64) -> Vec<Effect> {
        let next = self.record.phases[phase]
            .pairs
            .iter()
            .position(|p| !p.answered());
        match next {
            Some(demo) => {
                self.show(phase, demo, now_ms);
                vec![]
            }
            None => self.finish_phase(phase),
        }
    }

    /// Runs the learner on the phase's data, records the result and asks for the robot.
    fn finish_phase(&mut self, phase: usize) -> Vec<Effect> {
        let (result, waypoints) = outcome::learn_phase(&self.protocol, &self.record, phase);
        self.record.phases[phase].result = Some(result);
        self.stage = Stage::Learnt { phase };
        vec![Effect::Save, Effect::RunRobot { waypoints }]
    }

    /// The next phase's instructions, or the end.
    fn after_phase(&mut self, phase: usize) -> Vec<Effect> {
        if phase + 1 < self.protocol.phases.len() {
            self.stage = Stage::Instructions { phase: phase + 1 };
            vec![]
        } else {
            self.stage = Stage::Done;
            self.record.status = Status::Complete;
            vec![Effect::Save, Effect::Finished]
        }
    }

    /// Whether this participant gets targeted feedback after the phase.
    fn targeted(&self, phase: usize) -> bool {
        let spec = &self.protocol.phases[phase].spec;
        spec.teach == TeachMode::Rewards && spec.targeted_feedback.contains(&self.record.group)
    }

    /// Diagnoses the phase's rewards and shows the reading that matters most.
    fn advise(&mut self, phase: usize) -> Vec<Effect> {
        let ph = &self.protocol.phases[phase];
        let rated: Vec<Rated> = self.record.phases[phase]
            .pairs
            .iter()
            .filter_map(|p| {
                Some(Rated {
                    state: State::from(p.state),
                    action: State::from(p.action),
                    reward: p.reward?,
                })
            })
            .collect();
        let fit = diagnose::fit(&ph.skill, &rated);
        let top = diagnose::readings(&ph.skill, &rated, &fit)
            .into_iter()
            .next();
        let advice = Advice {
            reading: top.as_ref().map_or_else(
                || diagnose::summary(&ph.skill, &rated, &fit),
                |r| r.text.clone(),
            ),
            example: top.map_or(0, |r| r.example),
            weights: fit.weights,
        };
        self.record.phases[phase].advice = Some(advice);
        self.stage = Stage::Advice { phase };
        vec![Effect::Save]
    }

    fn robot_ran(&self, phase: usize) -> bool {
        let result = self.record.phases[phase].result.as_ref();
        result.is_some_and(|r| r.robot.is_some())
    }

    fn robot_done(&mut self, phase: usize, reached: usize, outcome: String) -> Vec<Effect> {
        let robot = self.robot.clone();
        let Some(result) = self.record.phases[phase].result.as_mut() else {
            return vec![];
        };
        if result.robot.is_some() {
            return vec![];
        }
        let (planned, ideal) = outcome::trajectories(&self.protocol, phase, result);
        result.robot = Some(RobotRun {
            robot,
            planned,
            ideal,
            reached,
            outcome,
        });
        vec![Effect::Save]
    }

    /// Records what the robot of this sitting said of itself (firmware, calibration).
    pub fn describe_robot(&mut self, settings: Option<serde_json::Value>) {
        if let Some(s) = self.record.sittings.last_mut() {
            s.robot_settings = settings;
        }
    }

    /// Switches to another robot for the runs to come (after a fault, to the simulation), and
    /// records the switch and why. Returns the effect of saving it.
    pub fn switch_robot(&mut self, to: &str, reason: &str, now_ms: u64) -> Vec<Effect> {
        let from = std::mem::replace(&mut self.robot, to.to_string());
        if let Some(s) = self.record.sittings.last_mut() {
            s.robot_changes.push(RobotChange {
                at_ms: now_ms,
                from,
                to: to.to_string(),
                reason: reason.to_string(),
            });
        }
        vec![Effect::Save]
    }
}

fn sitting(robot: &str, now_ms: u64) -> Sitting {
    Sitting {
        started_ms: now_ms,
        program: program(),
        robot: robot.to_string(),
        robot_settings: None,
        robot_changes: Vec::new(),
    }
}

fn slider_middle(s: &SliderSpec) -> f64 {
    (s.min + s.max) / 2.0
}

/// The record's phases and pairs must be the ones its protocol builds.
fn check_matches(protocol: &Protocol, record: &Record) -> Result<(), ResumeError> {
    if protocol.phases.len() != record.phases.len() {
        return Err(ResumeError::Mismatch("a different number of phases".into()));
    }
    for (ph, rec) in protocol.phases.iter().zip(&record.phases) {
        // An action phase shows no action: only its states must match.
        let shows_action = ph.spec.teach == TeachMode::Rewards;
        let same = ph.spec.id == rec.id
            && ph.pairs.len() == rec.pairs.len()
            && ph.pairs.iter().zip(&rec.pairs).all(|(&(x, u), r)| {
                <[f64; 2]>::from(x) == r.state && (!shows_action || <[f64; 2]>::from(u) == r.action)
            });
        if !same {
            return Err(ResumeError::Mismatch(format!("phase {} differs", rec.id)));
        }
    }
    Ok(())
}
