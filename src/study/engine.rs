//! The participant's session as a state machine: which pair is shown, the slider, confirm and
//! back, the end of a phase (the learner runs) and the robot's turn. It performs no I/O: each
//! input returns the effects (save, run the robot) its caller must carry out.

use super::PhaseId;
use super::live::Screen as LiveScreen;
use super::protocol::{Place, StepKind, TeachMode};
use super::protocol::{Protocol, SliderSpec};
use super::record::ArrowMove;
use super::record::{Record, Revision, SliderMove, push_bounded};
use crate::math::{Action, State, clamp_action};
use crate::robot::Outcome;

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
    /// Rating a answer.
    Rating {
        /// Index of the phase.
        phase: usize,
        /// Index of the pair within it.
        pair: usize,
    },
    /// A guided phase's feedback after a confirmed reward: the ideal reward and the difference.
    Feedback {
        /// Index of the phase.
        phase: usize,
        /// Index of the pair within it.
        pair: usize,
    },
    /// The learner's result and the robot's run after a phase.
    Learnt {
        /// Index of the phase.
        phase: usize,
        /// Where the robot's run is.
        turn: Turn,
    },
    /// Targeted feedback after a phase: the reading that matters most, with an example.
    Advice {
        /// Index of the phase.
        phase: usize,
    },
    /// A step around the phases (consent, questionnaire, message, debrief), at item `item`
    /// of a questionnaire (0 otherwise).
    Step {
        /// Index of the step in the protocol's `steps`.
        step: usize,
        /// Index of the questionnaire's item on screen.
        item: usize,
    },
    /// Every phase and step done.
    Done,
    /// The participant declined consent; the session is over and keeps nothing.
    Declined,
}

impl Stage {
    /// Whether the session is over: every part done, or consent declined.
    pub fn ended(self) -> bool {
        matches!(self, Stage::Done | Stage::Declined)
    }

    /// The phase it belongs to, if any.
    pub fn phase(self) -> Option<usize> {
        match self {
            Stage::Instructions { phase }
            | Stage::Rating { phase, .. }
            | Stage::Feedback { phase, .. }
            | Stage::Learnt { phase, .. }
            | Stage::Advice { phase } => Some(phase),
            Stage::Welcome | Stage::Done | Stage::Declined | Stage::Step { .. } => None,
        }
    }
}

/// Where the participant is, as the monitor's live report says it: the screen, the phase on
/// it, the pair (from 1) or the questionnaire's item (from 1), and the step's id.
pub type LivePlace = (LiveScreen, Option<PhaseId>, Option<usize>, Option<String>);

impl Session {
    /// Where the participant is, for the monitor (said here, beside the stages, so that a new
    /// stage names its screen where it is made).
    pub fn live_place(&self) -> LivePlace {
        let phase_id = |i: usize| Some(self.record.phases[i].id.clone());
        match self.stage {
            Stage::Welcome => (LiveScreen::Welcome, None, None, None),
            Stage::Instructions { phase } => {
                (LiveScreen::Instructions, phase_id(phase), None, None)
            }
            Stage::Rating { phase, pair } => {
                (LiveScreen::Answering, phase_id(phase), Some(pair + 1), None)
            }
            Stage::Feedback { phase, pair } => {
                (LiveScreen::Feedback, phase_id(phase), Some(pair + 1), None)
            }
            Stage::Learnt { phase, turn } => {
                let screen = match turn {
                    Turn::Faulted => LiveScreen::Fault,
                    turn if turn.under_way() => LiveScreen::RobotMoving,
                    _ => LiveScreen::RobotDone,
                };
                (screen, phase_id(phase), None, None)
            }
            Stage::Advice { phase } => (LiveScreen::Advice, phase_id(phase), None, None),
            Stage::Step { step, item } => {
                let spec = &self.protocol.file.steps[step];
                let screen = match spec.kind {
                    StepKind::Consent => LiveScreen::Consent,
                    StepKind::Questionnaire => LiveScreen::Questionnaire,
                    StepKind::Message => LiveScreen::Message,
                    StepKind::Debrief => LiveScreen::Debrief,
                };
                let item = (spec.kind == StepKind::Questionnaire).then_some(item + 1);
                (screen, None, item, Some(spec.id.clone()))
            }
            Stage::Done => (LiveScreen::Finished, None, None, None),
            Stage::Declined => (LiveScreen::Declined, None, None, None),
        }
    }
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
    /// Agree to the consent form (read to its end).
    Agree,
    /// Decline the consent form.
    Decline,
    /// Edit the questionnaire answer being written.
    Edit(Edit),
    /// The robot answered that it runs (the arm moves, or the simulated robot's run is drawn).
    RobotRunning,
    /// Stop the robot's run under way, for this cause.
    Halt(Halt),
    /// The robot finished (or stopped, or failed) the run it was asked for.
    RobotDone {
        /// Waypoints reached.
        reached: usize,
        /// `completed`, `stopped` or `fault: …`.
        outcome: Outcome,
    },
    /// The experimenter's choice after a fault: this robot (the simulation) runs from now on,
    /// for this reason. Also a switch between runs.
    SwitchRobot {
        /// The robot's name for the record.
        to: String,
        /// Why, as the record keeps it.
        reason: String,
    },
}

/// What the caller must do after an input.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// Allocate the participant now ([`Session::allocate`]), before the save that follows:
    /// consent was just given in a protocol that allocates on consent.
    Allocate,
    /// Save the record now (a reward was confirmed, or a phase result is ready).
    Save,
    /// Have the robot follow this trajectory, then send [`Input::RobotDone`].
    RunRobot {
        /// Waypoints, workspace mm.
        waypoints: Vec<State>,
        /// The ideal policy's trajectory from the same start, to draw beside it.
        ideal: Vec<State>,
    },
    /// Ask the robot's run under way to stop; its report ([`Input::RobotDone`]) follows.
    StopRobot,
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
    /// When the pair on screen was shown this time (its answer's response time starts here).
    showing_since: u64,
    /// The questionnaire answer being written.
    draft: Draft,
    /// Why the last confirm of a question was refused.
    problem: Option<AnswerProblem>,
    /// What was written on a question left unconfirmed, by step and item, for coming back.
    unconfirmed: std::collections::BTreeMap<(usize, usize), Draft>,
}

/// Why a record cannot be resumed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ResumeError {
    /// The record fails its check (hand-edited, or another program's).
    #[error("the record is refused: {0}")]
    Invalid(super::check::RecordError),
    /// The session is already complete.
    #[error("this participant has already finished; a finished session is never overwritten")]
    Complete,
    /// The participant declined consent.
    #[error(
        "this participant declined to take part; their record keeps nothing else and is never reopened"
    )]
    Declined,
}

impl Session {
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
    /// When the pair on screen was shown this time, ms (its answer's response time starts
    /// here).
    pub fn showing_since(&self) -> u64 {
        self.showing_since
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
            (Stage::Rating { phase, pair }, Input::Nudge(d)) if self.demonstrating(phase) => {
                self.move_arrow(phase, pair, self.arrow + d, now_ms);
                vec![]
            }
            (Stage::Rating { phase, pair }, Input::Point(u)) if self.demonstrating(phase) => {
                self.move_arrow(phase, pair, u, now_ms);
                vec![]
            }
            (Stage::Rating { phase, pair }, Input::Slide(s)) if !self.demonstrating(phase) => {
                let value = self.slid(s);
                if value != self.slider {
                    self.slider = value;
                    let answer = &mut self.record.phases[phase].pairs[pair];
                    let step = SliderMove {
                        t_ms: now_ms,
                        value,
                    };
                    push_bounded(&mut answer.slider, &mut answer.slider_dropped, step);
                }
                vec![]
            }
            (Stage::Rating { phase, pair }, Input::Confirm) => self.confirm(phase, pair, now_ms),
            (Stage::Rating { phase, pair }, Input::Back) if pair > 0 => {
                self.show(phase, pair - 1, now_ms);
                vec![]
            }
            (Stage::Feedback { phase, pair }, Input::Back) => {
                self.show(phase, pair, now_ms);
                vec![]
            }
            (Stage::Feedback { phase, .. }, Input::Confirm) => self.next_in_phase(phase, now_ms),
            (Stage::Welcome, Input::Confirm) => self.after(Place::Welcome, now_ms),
            (Stage::Step { step, item }, input) => self.on_step(step, item, input, now_ms),
            (Stage::Instructions { phase }, Input::Confirm) => self.next_in_phase(phase, now_ms),
            (Stage::Learnt { phase, turn }, Input::RobotRunning) => self.robot_running(phase, turn),
            (Stage::Learnt { phase, turn }, Input::Halt(cause)) => self.halt(phase, turn, cause),
            (Stage::Learnt { phase, turn }, Input::RobotDone { reached, outcome }) => {
                self.robot_done(phase, turn, reached, outcome)
            }
            (_, Input::SwitchRobot { to, reason }) => self.switch_robot(&to, &reason, now_ms),
            (
                Stage::Learnt {
                    phase,
                    turn: Turn::Reported { .. },
                },
                Input::Confirm,
            ) => {
                if self.targeted(phase) {
                    self.advise(phase)
                } else {
                    self.after_phase(phase, now_ms)
                }
            }
            (Stage::Advice { phase }, Input::Confirm) => self.after_phase(phase, now_ms),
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
    fn move_arrow(&mut self, phase: usize, pair: usize, to: Action, now_ms: u64) {
        let to = clamp_action(to.map(|v| if v.is_finite() { v } else { 0.0 }));
        if to != self.arrow {
            self.arrow = to;
            let answer = &mut self.record.phases[phase].pairs[pair];
            let step = ArrowMove {
                t_ms: now_ms,
                action: to.into(),
            };
            push_bounded(&mut answer.arrow, &mut answer.arrow_dropped, step);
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

    /// Shows pair `pair` of `phase`: the slider at its confirmed reward, or at its start.
    fn show(&mut self, phase: usize, pair: usize, now_ms: u64) {
        let answer = &mut self.record.phases[phase].pairs[pair];
        answer.first_shown_ms.get_or_insert(now_ms);
        if !answer.answered() {
            answer.shown_ms = Some(now_ms);
        }
        self.showing_since = now_ms;
        self.slider = answer.reward.unwrap_or(answer.slider_start);
        self.arrow = answer.demo.map_or(Action::zeros(), Action::from);
        self.stage = Stage::Rating { phase, pair };
    }

    fn confirm(&mut self, phase: usize, pair: usize, now_ms: u64) -> Vec<Effect> {
        let guided = self.record.phases[phase].guided;
        let actions = self.record.phases[phase].teach == TeachMode::Actions;
        let answer = &mut self.record.phases[phase].pairs[pair];
        let (demo, reward) = if actions {
            (Some(self.arrow.into()), answer.reward)
        } else {
            (answer.demo, Some(self.slider))
        };
        // An answer confirmed again unchanged stands as it was: no revision, the same times.
        let changed = !answer.answered() || (demo, reward) != (answer.demo, answer.reward);
        if changed {
            if let (true, Some(confirmed_ms)) = (answer.answered(), answer.confirmed_ms) {
                let earlier = Revision {
                    reward: answer.reward,
                    demo: answer.demo,
                    confirmed_ms,
                    shown_ms: answer.shown_ms,
                };
                push_bounded(
                    &mut answer.revisions,
                    &mut answer.revisions_dropped,
                    earlier,
                );
            }
            (answer.demo, answer.reward) = (demo, reward);
            answer.confirmed_ms = Some(now_ms);
            answer.shown_ms = Some(self.showing_since);
        }
        if guided {
            self.stage = Stage::Feedback { phase, pair };
            return vec![Effect::Save];
        }
        let mut effects = self.next_in_phase(phase, now_ms);
        // The answer is saved, once: the phase's end saves it with the learner's result.
        if effects.first() != Some(&Effect::Save) {
            effects.insert(0, Effect::Save);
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
            Some(pair) => {
                self.show(phase, pair, now_ms);
                vec![]
            }
            None => self.finish_phase(phase),
        }
    }
}

mod phase_end;
mod start;
pub use start::RunBy;
mod steps;
mod turn;

pub use steps::{AnswerProblem, Draft, Edit, MAX_DIGITS};
pub use turn::{Halt, Turn};

#[cfg(test)]
mod tests;
