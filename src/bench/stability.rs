//! The nudge experiment as a bench figure: how often the learner's answer (its ARMSE) moves by
//! more than 0.1 mm when every reward of a random 8-pair set moves by 1e−9.

use crate::math::stability::{NudgeFigures, nudge};
use crate::math::{SkillParams, learn};

/// Sets per condition.
pub const SETS: usize = 1000;

/// One condition: the skill, the reward noise and what was found.
#[derive(Debug, Clone, Copy)]
pub struct StabilityRow {
    /// `S1` or `S2`.
    pub skill: &'static str,
    /// Reward noise σ.
    pub sigma: f64,
    /// The figures.
    pub figures: NudgeFigures,
}

/// The four conditions (S1 σ = 2 and 5, S2 σ = 0.5 and 2), plain LSPI, fixed seeds.
pub fn stability_rows() -> Vec<StabilityRow> {
    [("S1", 2.0), ("S1", 5.0), ("S2", 0.5), ("S2", 2.0)]
        .into_iter()
        .enumerate()
        .map(|(k, (name, sigma))| {
            let params = SkillParams::preset(name).expect("a preset");
            let skill = params.validate().expect("the presets are valid");
            StabilityRow {
                skill: name,
                sigma,
                figures: nudge(&skill, sigma, SETS, 100 + k as u64, &learn),
            }
        })
        .collect()
}
