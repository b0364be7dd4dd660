//! The nudge experiment as a bench figure: how often the learner's answer (its ARMSE) moves by
//! more than 0.1 mm when every reward of a random 8-pair set moves by 1e−9.

use crate::math::stability::{NudgeFigures, nudge};
use crate::math::{RewardLearner, SkillParams};

/// Sets per condition.
pub const SETS: usize = 1000;

/// One condition: the skill, the reward noise and what was found.
#[derive(Debug, Clone, Copy)]
pub struct StabilityRow {
    /// `S1` or `S2`.
    pub skill: &'static str,
    /// Reward noise σ.
    pub sigma: f64,
    /// The learner.
    pub learner: RewardLearner,
    /// The figures.
    pub figures: NudgeFigures,
}

/// Four conditions (S1 σ = 2 and 5, S2 σ = 0.5 and 2), each learner, fixed seeds.
pub fn stability_rows() -> Vec<StabilityRow> {
    let conditions = [("S1", 2.0), ("S1", 5.0), ("S2", 0.5), ("S2", 2.0)];
    [RewardLearner::Lspi, RewardLearner::LspiEarly]
        .into_iter()
        .flat_map(|learner| {
            conditions
                .into_iter()
                .enumerate()
                .map(move |(k, (name, sigma))| {
                    let params = SkillParams::preset(name).expect("a preset");
                    let skill = params.validate().expect("the presets are valid");
                    let learn =
                        |s: &crate::math::Skill, p: &[crate::math::Pair]| learner.learn(s, p);
                    StabilityRow {
                        skill: name,
                        sigma,
                        learner,
                        figures: nudge(&skill, sigma, SETS, 100 + k as u64, &learn),
                    }
                })
        })
        .collect()
}
