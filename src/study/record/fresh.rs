//! A new record, as a participant's first sitting begins it: every phase's pairs with their
//! ideal rewards and where the slider starts, every step's place for its answers, nothing
//! answered. The engine starts a session on it; the record check compares a record with it.

use super::{
    Assignment, FORMAT, ItemAnswer, PairRecord, PhaseRecord, Record, Sitting, Status, StepRecord,
    program,
};
use crate::math::{Action, Policy, clamp_action, ideal_gain};
use crate::study::protocol::{Group, Protocol, SliderSpec, StepSpec, TeachMode};

impl Record {
    /// The record `protocol` makes for a participant's first sitting, at `now_ms`.
    pub fn fresh(
        protocol: &Protocol,
        participant: &str,
        group: Group,
        assignment: Assignment,
        robot: &str,
        now_ms: u64,
    ) -> Record {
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
                    show_ideal: ph.guided(group).then_some(ph.spec.show_ideal),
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
                                first_shown_ms: None,
                                confirmed_ms: None,
                                slider: Vec::new(),
                                slider_dropped: 0,
                                revisions: Vec::new(),
                                revisions_dropped: 0,
                                ideal_action: actions.then(|| ideal_action.into()),
                                demo: None,
                                arrow: Vec::new(),
                                arrow_dropped: 0,
                            }
                        })
                        .collect(),
                    result: None,
                    advice: None,
                }
            })
            .collect();
        Record {
            format: FORMAT,
            participant: participant.to_string(),
            // A protocol that allocates on consent has no group yet; `group` then only says
            // what the guidance is computed for until it does (the engine's `allocate`).
            group: (assignment != Assignment::Pending).then_some(group),
            assignment,
            status: Status::InProgress,
            created_ms: now_ms,
            updated_ms: now_ms,
            sittings: vec![sitting(robot, now_ms)],
            protocol: protocol.file.clone(),
            evaluation_starts: protocol.starts.iter().map(|&s| s.into()).collect(),
            phases,
            steps: protocol.file.steps.iter().map(new_step).collect(),
            declined_ms: None,
            completion_code: protocol
                .file
                .completion
                .as_ref()
                .and_then(|c| c.code.clone()),
            pilot: false,
            marks: Vec::new(),
        }
    }
}

pub(crate) fn sitting(robot: &str, now_ms: u64) -> Sitting {
    Sitting {
        started_ms: now_ms,
        program: program(),
        robot: robot.to_string(),
        robot_settings: None,
        simulated: false,
        account: None,
        host: None,
        scripted: false,
        robot_changes: Vec::new(),
    }
}

/// A step not begun yet, with a place for each of its items' answers.
fn new_step(spec: &StepSpec) -> StepRecord {
    StepRecord {
        id: spec.id.clone(),
        kind: spec.kind,
        shown_ms: None,
        done_ms: None,
        consent: None,
        answers: spec
            .items
            .iter()
            .map(|item| ItemAnswer {
                item: item.id.clone(),
                value: None,
                shown_ms: None,
                confirmed_ms: None,
                revisions: Vec::new(),
                revisions_dropped: 0,
            })
            .collect(),
    }
}

/// Where a slider starts: its middle.
pub(crate) fn slider_middle(s: &SliderSpec) -> f64 {
    (s.min + s.max) / 2.0
}
