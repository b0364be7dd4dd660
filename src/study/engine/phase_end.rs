//! The end of a phase in the session: the learner runs, the robot is asked for, targeted
//! feedback.

use super::{Effect, Session, Stage};
use crate::math::State;
use crate::math::diagnose::{self, Rated};
use crate::study::outcome;
use crate::study::protocol::TeachMode;
use crate::study::record::Advice;

impl Session {
    /// Runs the learner on the phase's data, records the result and asks for the robot.
    pub(super) fn finish_phase(&mut self, phase: usize) -> Vec<Effect> {
        let (result, waypoints) = outcome::learn_phase(&self.protocol, &self.record, phase);
        let (_, ideal) = outcome::trajectories(&self.protocol, phase, &result);
        self.record.phases[phase].result = Some(result);
        self.stage = Stage::Learnt {
            phase,
            turn: super::Turn::Asked,
        };
        let ideal = ideal.into_iter().map(State::from).collect();
        vec![Effect::Save, Effect::RunRobot { waypoints, ideal }]
    }

    /// The next phase's instructions, or the end.
    pub(super) fn after_phase(&mut self, phase: usize, now_ms: u64) -> Vec<Effect> {
        self.after(crate::study::protocol::Place::Phase(phase), now_ms)
    }

    /// Whether this participant gets targeted feedback after the phase.
    pub(super) fn targeted(&self, phase: usize) -> bool {
        let spec = &self.protocol.phases[phase].spec;
        spec.teach == TeachMode::Rewards
            && (self.record.group).is_some_and(|g| spec.targeted_feedback.contains(&g))
    }

    /// Diagnoses the phase's rewards and shows the reading that matters most.
    pub(super) fn advise(&mut self, phase: usize) -> Vec<Effect> {
        let ph = &self.protocol.phases[phase];
        let rated = |i: usize| outcome::rated_pairs(&self.record, i);
        // The belief is fitted on every pair the learner learns from (a curriculum phase alone
        // tells few weights apart); the example is chosen among this phase's pairs.
        let all: Vec<Rated> = outcome::sources(&self.protocol, phase)
            .into_iter()
            .flat_map(rated)
            .collect();
        let own = rated(phase);
        let fit = diagnose::fit(&ph.skill, &all);
        let top = diagnose::summary_reading(&ph.skill, &own, &fit);
        let advice = Advice {
            reading: top.text,
            key: Some(top.key.to_string()),
            values: top
                .values
                .into_iter()
                .map(|(k, v)| (k.to_string(), v))
                .collect(),
            example: top.example,
            weights: fit.weights,
        };
        self.record.phases[phase].advice = Some(advice);
        self.stage = Stage::Advice { phase };
        vec![Effect::Save]
    }

    /// Records what the robot of this sitting said of itself (firmware, calibration).
    pub fn describe_robot(&mut self, settings: Option<serde_json::Value>) {
        if let Some(s) = self.record.sittings.last_mut() {
            s.robot_settings = settings;
        }
    }
}
