//! The paper's metrics m1–m3 (ADE, ARMSE, ATR) and the regret against the ideal policy.

use super::{Pair, Policy, Rollout, Skill, State, ideal_gain};

/// States per trajectory (`k = 0 .. 99`, one second at 100 Hz).
pub const HORIZON: usize = 100;

/// How well a learnt policy does, measured against the skill's ideal one.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// `j*(x_n, u_n)` of each pair.
    pub ideal_rewards: Vec<f64>,
    /// `Σ |j̃_n − j*_n|`.
    pub ade: f64,
    /// Mean over starts of the RMS distance between learnt and ideal trajectories.
    pub armse: f64,
    /// Mean over starts of the ideal reward collected by the learnt policy.
    pub atr: f64,
    /// The same for the ideal policy.
    pub atr_ideal: f64,
    /// `atr_ideal − atr` (≥ 0 up to noise).
    pub regret: f64,
}

/// ADE: the summed absolute difference between given and ideal rewards.
pub fn ade(skill: &Skill, pairs: &[Pair]) -> f64 {
    pairs
        .iter()
        .map(|p| (p.reward - skill.reward(p.state, p.action)).abs())
        .sum()
}

/// Measures `learnt` on the skill: ADE over `pairs`, ARMSE and ATR over trajectories of
/// `HORIZON` states from each of `starts` (which must not be empty).
pub fn evaluate(skill: &Skill, pairs: &[Pair], learnt: &Policy, starts: &[State]) -> Evaluation {
    let ideal = Policy::linear(skill.centre(), ideal_gain(skill));
    let (mut armse, mut atr, mut atr_ideal) = (0.0, 0.0, 0.0);
    for &start in starts {
        let mut squared = 0.0;
        let both = Rollout::new(learnt, start, HORIZON).zip(Rollout::new(&ideal, start, HORIZON));
        for ((x, u), (x_star, u_star)) in both {
            squared += (x - x_star).norm_squared();
            atr += skill.reward(x, u);
            atr_ideal += skill.reward(x_star, u_star);
        }
        armse += (squared / HORIZON as f64).sqrt();
    }
    let m = starts.len() as f64;
    let (armse, atr, atr_ideal) = (armse / m, atr / m, atr_ideal / m);
    Evaluation {
        ideal_rewards: pairs
            .iter()
            .map(|p| skill.reward(p.state, p.action))
            .collect(),
        ade: ade(skill, pairs),
        armse,
        atr,
        atr_ideal,
        regret: atr_ideal - atr,
    }
}
