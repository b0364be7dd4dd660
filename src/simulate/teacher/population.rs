//! The teacher population as data (`--teachers FILE`): the ranges novices' beliefs and habits
//! are drawn from, and how guidance and practice change them (docs/simulation.md).

use rand::Rng;
use serde::{Deserialize, Serialize};

use super::{Belief, Demonstrators};

/// A range to draw from uniformly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Lowest value.
    pub min: f64,
    /// Highest value.
    pub max: f64,
}

impl Range {
    /// Everyone the same: 1 … 1 (the default of the habits older population files lack).
    pub const ONE: Range = Range { min: 1.0, max: 1.0 };

    fn one() -> Range {
        Range::ONE
    }

    /// A value drawn from the range. A range of one value draws nothing from `rng`, so that
    /// adding a habit every teacher shares leaves a population's other draws as they were.
    pub(super) fn draw(&self, rng: &mut impl Rng) -> f64 {
        if self.max > self.min {
            rng.random_range(self.min..=self.max)
        } else {
            self.min
        }
    }
}

/// How fast guidance corrects each part of the belief, per lesson.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lessons {
    /// Equidistant states, equal moves (P3): the noise shrinks by this fraction.
    pub consistency: f64,
    /// One state, many directions (P4): `w_p` shrinks by this fraction.
    pub direction: f64,
    /// Receding states (P5): `w_s` moves this fraction of the way to 1.
    pub state: f64,
    /// Growing moves (P6): `w_a` moves this fraction of the way to 1.
    pub action: f64,
    /// Mixed pairs (P7): every part moves this fraction of the way to its ideal.
    pub everything: f64,
    /// Any guided reward phase (each shows the ideal bar against the answer): the share of the
    /// slider's range used moves this fraction of the way to 1. Default 0.
    #[serde(default)]
    pub scale: f64,
}

/// The teacher population, as data (`--teachers FILE`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Population {
    /// Novices' `w_s`: inconsistent scale.
    pub w_s: Range,
    /// Novices' `w_a`: big moves under-penalised.
    pub w_a: Range,
    /// Novices' `w_p`: direction matters, moves toward the target rewarded.
    pub w_p: Range,
    /// Novices' `b`: positive rewards for good moves.
    pub b: Range,
    /// Novices' noise.
    pub noise: Range,
    /// Novices' share of the slider's range: every reward of the belief comes out multiplied by
    /// it (1: the whole range; a rater who keeps to the top half of it has 0.5). Default 1 … 1.
    #[serde(default = "Range::one")]
    pub scale: Range,
    /// How completely each teacher learns: every lesson rate (and the demonstrators') is
    /// multiplied by a factor drawn per teacher from this range, at most 1 in all. Default
    /// 1 … 1: every teacher learns at the population's rates.
    #[serde(default = "Range::one")]
    pub learning: Range,
    /// In a guided phase, how far the reward is pulled toward the ideal bar on screen (0 … 1).
    pub anchoring: f64,
    /// What guidance corrects after each guided phase.
    pub lessons: Lessons,
    /// A control teacher's noise shrinks by this fraction per training phase (practice).
    pub practice: f64,
    /// The slider's resolution (a step of the keys); 0 for none.
    pub resolution: f64,
    /// How much of what was learnt on the trained skill a teacher applies to a skill it never
    /// trained on (0: none, 1: all of it).
    pub transfer: f64,
    /// How the same teachers demonstrate actions (action phases).
    #[serde(default)]
    pub demonstrator: Demonstrators,
}

impl Default for Population {
    /// Set so that a simulated cohort shows effects of the size the paper reports (docs/simulation.md).
    fn default() -> Self {
        Population {
            w_s: Range { min: 0.3, max: 3.0 },
            w_a: Range { min: 0.0, max: 0.6 },
            w_p: Range { min: 0.5, max: 3.0 },
            b: Range {
                min: -10.0,
                max: 25.0,
            },
            noise: Range {
                min: 3.0,
                max: 12.0,
            },
            scale: Range::ONE,
            learning: Range::ONE,
            anchoring: 0.6,
            lessons: Lessons {
                consistency: 0.5,
                direction: 0.7,
                state: 0.65,
                action: 0.7,
                everything: 0.65,
                scale: 0.0,
            },
            practice: 0.05,
            resolution: 1.0,
            transfer: 0.93,
            demonstrator: Demonstrators::default(),
        }
    }
}

impl Population {
    /// A novice's belief drawn from the population. Its `scale` is 1 here: `SimTeacher::novice`
    /// draws the habits after the demonstrator's errors, so that a population file written
    /// before the habits existed draws the same teachers as it did.
    pub fn novice(&self, rng: &mut impl Rng) -> Belief {
        Belief {
            w_s: self.w_s.draw(rng),
            w_a: self.w_a.draw(rng),
            w_p: self.w_p.draw(rng),
            b: self.b.draw(rng),
            noise: self.noise.draw(rng),
            scale: 1.0,
        }
    }
}
