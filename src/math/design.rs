//! Machine teaching for the pairs: how much a set of state–action pairs amplifies a teacher's
//! reward error into the learnt parameters, and a search for the set that amplifies it least.
//!
//! At the ideal solution (the LQR policy π*), with Ψ the N×8 features of the pairs and
//! `A* = Ψᵀ(Ψ − γΨ'(π*))`, a reward error ε moves ω by `δω = A*⁻¹Ψᵀε` to first order. The noise
//! amplification is `S = ‖A*⁻¹Ψᵀ‖²_F` (the expected `‖δω‖²` per unit reward variance), infinite
//! when `A*` is singular; `S_K = ‖J A*⁻¹Ψᵀ‖²_F` is the same through the Jacobian `J` of the greedy
//! gain in ω, which is what the robot's trajectory feels.

use nalgebra::{SMatrix, SVector};
use rand::Rng;

use super::lspi::{RANK_TOLERANCE, features};
use super::{ACTION_LIMIT, Action, Skill, State, ideal_gain};

mod report;

pub use report::{DesignReport, DesignedPair, NoiseCheck, RandomSets, Request, report};

type M8 = SMatrix<f64, 8, 8>;
type V8 = SVector<f64, 8>;

/// A box of states: `[x_min, x_max, y_min, y_max]`.
pub type StateBox = [f64; 4];

/// What the search minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// `S`, on the parameters.
    #[value(help = "S: amplification into the Q-function's parameters")]
    Omega,
    /// `S_K`, on the gain.
    #[value(help = "S_K: amplification into the learnt gain")]
    Gain,
}

/// `S` and `S_K` of a pair set; both infinite when `A*` is singular.
pub fn amplification(skill: &Skill, pairs: &[(State, Action)]) -> (f64, f64) {
    let c = skill.centre();
    let k = ideal_gain(skill);
    let gamma = skill.gamma();
    let mut a = M8::zeros();
    let psi: Vec<V8> = pairs.iter().map(|&(x, u)| features(x - c, u)).collect();
    for (f, &(x, u)) in psi.iter().zip(pairs) {
        let r_next = x + u - c;
        let f_next = features(r_next, k * r_next);
        a += f * (f - f_next * gamma).transpose();
    }
    let svd = a.svd(true, true);
    let max = svd.singular_values.max();
    if max.is_nan()
        || max <= 0.0
        || svd
            .singular_values
            .iter()
            .any(|&s| s <= RANK_TOLERANCE * max)
    {
        return (f64::INFINITY, f64::INFINITY);
    }
    let Some(inv) = a.try_inverse() else {
        return (f64::INFINITY, f64::INFINITY);
    };
    // ω* from the ideal rewards, for the gain's Jacobian.
    let b: V8 = psi
        .iter()
        .zip(pairs)
        .map(|(f, &(x, u))| f * skill.reward(x, u))
        .fold(V8::zeros(), |s, v| s + v);
    let omega = inv * b;
    let jac = gain_jacobian(&omega);
    let (mut s, mut s_k) = (0.0, 0.0);
    for f in &psi {
        let column = inv * f; // one column of A*⁻¹Ψᵀ
        s += column.norm_squared();
        s_k += (jac * column).norm_squared();
    }
    (s, s_k)
}

/// ∂ vec(K)/∂ω at ω, K's rows `k1 = −(ω5, ω7)/(2ω3)`, `k2 = −(ω6, ω8)/(2ω4)` (1-based ω).
fn gain_jacobian(w: &V8) -> SMatrix<f64, 4, 8> {
    let mut j = SMatrix::<f64, 4, 8>::zeros();
    let (a1, a2) = (w[2], w[3]);
    // Row 0: k1x = −ω5/(2ω3); row 1: k1y = −ω7/(2ω3); row 2: k2x = −ω6/(2ω4); row 3: k2y = −ω8/(2ω4).
    for (row, a, num, ai) in [(0, a1, 4, 2), (1, a1, 6, 2), (2, a2, 5, 3), (3, a2, 7, 3)] {
        j[(row, num)] = -1.0 / (2.0 * a);
        j[(row, ai)] = w[num] / (2.0 * a * a);
    }
    j
}

/// Draws [`random_pair`] makes before it concludes that no pair fits. A box where one draw in
/// a thousand fits still finds one with certainty for any practical purpose (1 − e⁻¹⁰⁰).
pub const MAX_DRAWS: usize = 100_000;

/// Why no set could be designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "no pair fits: in {MAX_DRAWS} random draws no state in the box with an admissible action kept its arrowhead in the workspace and an ideal reward of at least {min_reward} (the slider's bottom); widen --states or choose a skill with smaller costs"
)]
pub struct NothingFits {
    /// The slider's bottom the ideal rewards had to reach.
    pub min_reward: f64,
}

/// A random feasible pair (see [`search`]), or `None` after [`MAX_DRAWS`] draws found none.
pub fn random_pair(
    skill: &Skill,
    rng: &mut impl Rng,
    states: &StateBox,
    min_reward: f64,
) -> Option<(State, Action)> {
    for _ in 0..MAX_DRAWS {
        let x = State::new(
            rng.random_range(states[0]..=states[1]),
            rng.random_range(states[2]..=states[3]),
        );
        let u = Action::new(
            rng.random_range(-ACTION_LIMIT..=ACTION_LIMIT),
            rng.random_range(-ACTION_LIMIT..=ACTION_LIMIT),
        );
        if feasible(skill, x, u, states, min_reward) {
            return Some((x, u));
        }
    }
    None
}

/// Whether a pair can be shown and rated: the state in the box, the action admissible, the
/// arrowhead in the workspace, and the ideal reward within the slider's reach.
fn feasible(skill: &Skill, x: State, u: Action, states: &StateBox, min_reward: f64) -> bool {
    let h = super::WORKSPACE_HALF;
    x.x >= states[0]
        && x.x <= states[1]
        && x.y >= states[2]
        && x.y <= states[3]
        && u.iter().all(|v| v.abs() <= ACTION_LIMIT)
        && (x + u).iter().all(|v| v.abs() <= h)
        && skill.reward(x, u) >= min_reward
}

/// The searched set and its amplifications.
#[derive(Debug, Clone, PartialEq)]
pub struct Designed {
    /// The pairs.
    pub pairs: Vec<(State, Action)>,
    /// `S`.
    pub s: f64,
    /// `S_K`.
    pub s_k: f64,
}

/// How hard [`search`] looks.
#[derive(Debug, Clone, Copy)]
pub struct Effort {
    /// Random feasible sets drawn first.
    pub restarts: usize,
    /// How many of the best are refined.
    pub refine: usize,
    /// Moves of each refinement.
    pub steps: usize,
}

impl Default for Effort {
    fn default() -> Self {
        Effort {
            restarts: 400,
            refine: 10,
            steps: 6000,
        }
    }
}

/// A seeded global search with local refinement: `restarts` random feasible sets, the best
/// `refine` of them improved by a shrinking random walk (one pair moved at a time, kept when the
/// objective falls), `steps` moves each. Pairs stay feasible: states in the box, actions
/// admissible, arrowheads in the workspace, ideal rewards not below `min_reward` (the slider's
/// bottom, or no participant could give them).
pub fn search(
    skill: &Skill,
    n: usize,
    objective: Objective,
    states: &StateBox,
    min_reward: f64,
    rng: &mut impl Rng,
    effort: Effort,
) -> Result<Designed, NothingFits> {
    let Effort {
        restarts,
        refine,
        steps,
    } = effort;
    let score = |p: &[(State, Action)]| {
        let (s, s_k) = amplification(skill, p);
        match objective {
            Objective::Omega => s,
            Objective::Gain => s_k,
        }
    };
    let mut starts: Vec<(f64, Vec<(State, Action)>)> = Vec::with_capacity(restarts);
    for _ in 0..restarts {
        let p = (0..n)
            .map(|_| random_pair(skill, rng, states, min_reward))
            .collect::<Option<Vec<_>>>()
            .ok_or(NothingFits { min_reward })?;
        starts.push((score(&p), p));
    }
    starts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best: Option<(f64, Vec<(State, Action)>)> = None;
    for (mut value, mut set) in starts.into_iter().take(refine.max(1)) {
        let span = (states[1] - states[0]).max(states[3] - states[2]).max(1.0);
        for step in 0..steps {
            let scale = span * 0.25 * (1.0 - step as f64 / steps as f64) + 0.01;
            let i = rng.random_range(0..n);
            let (x, u) = set[i];
            let mut jitter = || rng.random_range(-scale..=scale);
            let candidate = (
                x + State::new(jitter(), jitter()),
                u + Action::new(jitter(), jitter()),
            );
            if !feasible(skill, candidate.0, candidate.1, states, min_reward) {
                continue;
            }
            let old = std::mem::replace(&mut set[i], candidate);
            let v = score(&set);
            if v < value {
                value = v;
            } else {
                set[i] = old;
            }
        }
        if best.as_ref().is_none_or(|b| value < b.0) {
            best = Some((value, set));
        }
    }
    let (_, pairs) = best.expect("at least one restart");
    let (s, s_k) = amplification(skill, &pairs);
    Ok(Designed { pairs, s, s_k })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gain_jacobian_matches_finite_differences() {
        let w = V8::from([-0.02, -0.02, 0.4, 0.5, -0.3, 0.05, 0.02, -0.25]);
        let gain = |w: &V8| {
            [
                -w[4] / (2.0 * w[2]),
                -w[6] / (2.0 * w[2]),
                -w[5] / (2.0 * w[3]),
                -w[7] / (2.0 * w[3]),
            ]
        };
        let j = gain_jacobian(&w);
        for c in 0..8 {
            let mut up = w;
            up[c] += 1e-7;
            let (g0, g1) = (gain(&w), gain(&up));
            for r in 0..4 {
                let fd = (g1[r] - g0[r]) / 1e-7;
                assert!(
                    (fd - j[(r, c)]).abs() < 1e-4 * fd.abs().max(1.0),
                    "({r}, {c}): {fd} vs {}",
                    j[(r, c)]
                );
            }
        }
    }
}
