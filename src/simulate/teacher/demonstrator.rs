//! Simulated demonstrators (action phases): a teacher shows `R(angle) · gain · u*` plus noise,
//! pulled toward the ideal arrow when it is shown, its errors shrinking with guidance.

use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use super::{Range, SimTeacher};
use crate::math::{Action, State};
use crate::study::protocol::Phase;

/// Demonstrators: a teacher shows `R(angle) · gain · u* + noise`, rounded to the keys' 1 mm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Demonstrators {
    /// Novices' gain error: how much of the ideal move they show (ideal 1).
    pub gain: Range,
    /// Novices' direction error, radians (ideal 0).
    pub angle: Range,
    /// Novices' noise, mm (ideal 0).
    pub noise: Range,
    /// After each guided action phase, every error shrinks by this fraction.
    pub lesson: f64,
    /// The share of a novice's gain and angle error that no guidance removes (an aiming or
    /// motor habit): the lesson moves the gain toward `1 + persistent · (gain₀ − 1)` and the
    /// angle toward `persistent · angle₀`. Default 0: guidance can remove every error.
    #[serde(default)]
    pub persistent: f64,
}

impl Default for Demonstrators {
    fn default() -> Self {
        Demonstrators {
            gain: Range { min: 0.4, max: 1.6 },
            angle: Range {
                min: -0.5,
                max: 0.5,
            },
            noise: Range { min: 2.0, max: 8.0 },
            lesson: 0.45,
            persistent: 0.0,
        }
    }
}

/// What a demonstrator believes the right move is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DemoBelief {
    /// Fraction of the ideal move shown.
    pub gain: f64,
    /// Rotation of the ideal move, radians.
    pub angle: f64,
    /// Noise, mm.
    pub noise: f64,
}

impl SimTeacher {
    /// The move this teacher shows for state `x` of an action phase, seeing the ideal move on
    /// screen when guided.
    pub fn demo_for(&mut self, phase: &Phase, x: State, guided_ideal: Option<Action>) -> Action {
        let ideal = guided_ideal.unwrap_or_else(|| {
            let k = crate::math::ideal_gain(&phase.skill);
            crate::math::clamp_action(k * (x - phase.skill.centre()))
        });
        let d = self.demo_belief_for(&phase.spec.skill);
        let (s, c) = d.angle.sin_cos();
        let shown = Action::new(c * ideal.x - s * ideal.y, s * ideal.x + c * ideal.y) * d.gain;
        let normal = Normal::new(0.0, d.noise.max(0.0)).ok();
        let mut noise = || normal.map_or(0.0, |n| n.sample(&mut self.rng));
        let mut u = shown + Action::new(noise(), noise());
        if guided_ideal.is_some() {
            u += (ideal - u) * self.population.anchoring;
        }
        let step = self.population.resolution;
        if step > 0.0 {
            u = u.map(|v| (v / step).round() * step);
        }
        crate::math::clamp_action(u)
    }

    pub(super) fn demo_belief_for(&self, skill: &str) -> DemoBelief {
        if self.trained.is_empty() || self.trained.iter().any(|s| s == skill) {
            return self.demo_belief;
        }
        let t = self.population.transfer;
        let mix = |now: f64, then: f64| then + t * (now - then);
        let (b, i) = (self.demo_belief, self.demo_initial);
        DemoBelief {
            gain: mix(b.gain, i.gain),
            angle: mix(b.angle, i.angle),
            noise: mix(b.noise, i.noise),
        }
    }
}
