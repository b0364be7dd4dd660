//! The paper's metrics m1–m3 (ADE, ARMSE, ATR) and the regret against the ideal policy.

// The lane loops index several arrays in step; an index is the clearest way to say so.
#![allow(clippy::needless_range_loop)]

#[cfg(test)]
use super::Rollout;
use super::lspi::{AxisRule, sign};
use super::{ACTION_LIMIT, Pair, Policy, Skill, State, WORKSPACE_HALF, ideal_gain};

/// States per trajectory (`k = 0 .. 99`, one second at 100 Hz).
pub const HORIZON: usize = 100;

/// How well a learnt policy does, measured against the skill's ideal one.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// `j*(x_n, u_n)` of each pair.
    pub ideal_rewards: Vec<f64>,
    /// The five scores.
    pub scores: Scores,
}

/// The study's scores of one learnt policy and the answers it was learnt from: the one
/// declaration of them, written flat in records and results (`"ade": …, "armse": …`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Scores {
    /// `Σ |j̃_n − j*_n|` (for demonstrations, `Σ ‖ũ_n − u*_n‖`).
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
    let (learnt_k, ideal_k) = (Kernel::of(learnt), Kernel::of(&ideal));
    let (mut armse, mut learnt_sums, mut ideal_sums) =
        (0.0, Moments::default(), Moments::default());
    let mut trail = vec![
        Lanes {
            x: [0.0; LANES],
            y: [0.0; LANES]
        };
        HORIZON
    ];
    for chunk in starts.chunks(LANES) {
        // Spare lanes of the last chunk repeat its first start; their sums are not used.
        let lane = |i: usize| chunk.get(i).unwrap_or(&chunk[0]);
        let mut a = Lanes {
            x: std::array::from_fn(|i| lane(i).x),
            y: std::array::from_fn(|i| lane(i).y),
        };
        // The ideal trajectories first, kept, then the learnt ones measured against them: two
        // light loops keep their lanes in registers where one loop doing both would spill.
        let mut b = a;
        let (mut ma, mut mb) = (LaneMoments::default(), LaneMoments::default());
        for kept in trail.iter_mut() {
            let ub = ideal_k.actions(&b);
            mb.add(&b, &ub, skill.centre());
            *kept = b;
            b.step(&ub);
        }
        let mut squared = [0.0; LANES];
        for b in &trail {
            let ua = learnt_k.actions(&a);
            for i in 0..LANES {
                squared[i] += (a.x[i] - b.x[i]).powi(2) + (a.y[i] - b.y[i]).powi(2);
            }
            ma.add(&a, &ua, skill.centre());
            a.step(&ua);
        }
        for i in 0..chunk.len() {
            armse += (squared[i] / HORIZON as f64).sqrt();
            learnt_sums.add_lane(&ma, i);
            ideal_sums.add_lane(&mb, i);
        }
    }
    let (atr, atr_ideal) = (learnt_sums.reward(skill), ideal_sums.reward(skill));
    let m = starts.len() as f64;
    let (armse, atr, atr_ideal) = (armse / m, atr / m, atr_ideal / m);
    Evaluation {
        ideal_rewards: pairs
            .iter()
            .map(|p| skill.reward(p.state, p.action))
            .collect(),
        scores: Scores {
            ade: ade(skill, pairs),
            armse,
            atr,
            atr_ideal,
            regret: atr_ideal - atr,
        },
    }
}

/// The sums a total reward is made of: `Σ r rᵀ` (three entries) and `Σ uᵀu` over the visited
/// states and applied actions. Since `j* = −rᵀQr − β uᵀu` is linear in these, the total reward
/// is `−⟨Q, Σ r rᵀ⟩ − β Σ uᵀu`, computed once instead of at every step.
#[derive(Debug, Clone, Copy, Default)]
struct Moments {
    xx: f64,
    xy: f64,
    yy: f64,
    uu: f64,
}

impl Moments {
    fn add_lane(&mut self, m: &LaneMoments, i: usize) {
        self.xx += m.xx[i];
        self.xy += m.xy[i];
        self.yy += m.yy[i];
        self.uu += m.uu[i];
    }

    fn reward(&self, skill: &Skill) -> f64 {
        let q = skill.q();
        -(q[(0, 0)] * self.xx + (q[(0, 1)] + q[(1, 0)]) * self.xy + q[(1, 1)] * self.yy)
            - skill.beta() * self.uu
    }
}

/// [`Moments`] per lane.
#[derive(Debug, Clone, Copy, Default)]
struct LaneMoments {
    xx: [f64; LANES],
    xy: [f64; LANES],
    yy: [f64; LANES],
    uu: [f64; LANES],
}

impl LaneMoments {
    fn add(&mut self, x: &Lanes, u: &Lanes, centre: State) {
        for i in 0..LANES {
            let (rx, ry) = (x.x[i] - centre.x, x.y[i] - centre.y);
            self.xx[i] += rx * rx;
            self.xy[i] += rx * ry;
            self.yy[i] += ry * ry;
            self.uu[i] += u.x[i] * u.x[i] + u.y[i] * u.y[i];
        }
    }
}

/// Trajectories advanced side by side (20 divides the default 100 starts, and measured fastest).
const LANES: usize = 20;

/// Positions (or actions) of `LANES` trajectories, one array per coordinate so that the
/// compiler can run the lanes through the vector unit together.
#[derive(Debug, Clone, Copy)]
struct Lanes {
    x: [f64; LANES],
    y: [f64; LANES],
}

impl Lanes {
    /// The simulated step of `math::step`, lane by lane.
    fn step(&mut self, u: &Lanes) {
        for i in 0..LANES {
            self.x[i] = (self.x[i] + u.x[i]).clamp(-WORKSPACE_HALF, WORKSPACE_HALF);
            self.y[i] = (self.y[i] + u.y[i]).clamp(-WORKSPACE_HALF, WORKSPACE_HALF);
        }
    }
}

/// A policy laid out for [`Lanes`]: per axis, the coefficients of `r` and whether the result
/// saturates to `±50 · sign`. Computes exactly what `Policy::act` then `clamp_action` compute;
/// a test holds the two to bitwise equality.
struct Kernel {
    centre: State,
    coef: [[f64; 2]; 2],
    saturated: [bool; 2],
}

impl Kernel {
    fn of(policy: &Policy) -> Self {
        let rule = |a: AxisRule| match a {
            AxisRule::Linear(k) => ([k.x, k.y], false),
            AxisRule::Saturated(c) => ([c.x, c.y], true),
        };
        let [(c0, s0), (c1, s1)] = policy.axes().map(rule);
        Kernel {
            centre: policy.centre(),
            coef: [c0, c1],
            saturated: [s0, s1],
        }
    }

    /// The applied (clamped) actions in every lane.
    fn actions(&self, at: &Lanes) -> Lanes {
        // One branch per step here, none in the lanes' loop.
        match self.saturated {
            [false, false] => self.lanes::<false, false>(at),
            [false, true] => self.lanes::<false, true>(at),
            [true, false] => self.lanes::<true, false>(at),
            [true, true] => self.lanes::<true, true>(at),
        }
    }

    fn lanes<const S0: bool, const S1: bool>(&self, at: &Lanes) -> Lanes {
        let pick = |saturated: bool, v: f64| {
            let v = if saturated { ACTION_LIMIT * sign(v) } else { v };
            v.clamp(-ACTION_LIMIT, ACTION_LIMIT)
        };
        let mut u = Lanes {
            x: [0.0; LANES],
            y: [0.0; LANES],
        };
        let [k0, k1] = self.coef;
        for i in 0..LANES {
            let (rx, ry) = (at.x[i] - self.centre.x, at.y[i] - self.centre.y);
            u.x[i] = pick(S0, k0[0] * rx + k0[1] * ry);
            u.y[i] = pick(S1, k1[0] * rx + k1[1] * ry);
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix2, Vector2};

    use super::*;
    use crate::math::lspi::Omega;

    /// The metrics computed the plain way, one `Rollout` at a time.
    fn reference(skill: &Skill, learnt: &Policy, starts: &[State]) -> (f64, f64, f64) {
        let ideal = Policy::linear(skill.centre(), ideal_gain(skill));
        let (mut armse, mut atr, mut atr_ideal) = (0.0, 0.0, 0.0);
        for &s in starts {
            let both = Rollout::new(learnt, s, HORIZON).zip(Rollout::new(&ideal, s, HORIZON));
            let mut sq = 0.0;
            let (mut r, mut ri) = (0.0, 0.0);
            for ((x, u), (xs, us)) in both {
                sq += (x - xs).x.powi(2) + (x - xs).y.powi(2);
                r += skill.reward(x, u);
                ri += skill.reward(xs, us);
            }
            armse += (sq / HORIZON as f64).sqrt();
            atr += r;
            atr_ideal += ri;
        }
        let m = starts.len() as f64;
        (armse / m, atr / m, atr_ideal / m)
    }

    #[test]
    fn lanes_compute_what_one_rollout_at_a_time_computes() {
        let skill = crate::math::SkillParams::S2.validate().unwrap();
        let starts: Vec<State> = (0..13)
            .map(|i| State::new(i as f64 * 10.0 - 65.0, 70.0 - i as f64 * 11.0))
            .collect();
        let policies = [
            Policy::linear(skill.centre(), Matrix2::new(-0.3, 0.2, 0.1, -1.7)),
            Policy::linear(skill.centre(), Matrix2::new(1.5, 0.0, 0.0, 1.5)),
            Policy::greedy(
                Vector2::zeros(),
                &Omega::from([0.0, 0.0, 0.2, -1.0, 0.5, 0.1, -0.2, 0.3]),
            ),
            Policy::greedy(
                Vector2::zeros(),
                &Omega::from([0.0, 0.0, 0.2, 0.1, 0.5, 0.1, 0.0, 0.3]),
            ),
        ];
        for p in &policies {
            let got = evaluate(&skill, &[], p, &starts);
            let (armse, atr, atr_ideal) = reference(&skill, p, &starts);
            // The trajectories are the same to the bit; the rewards are summed in another
            // order (through the moments), so they agree to rounding.
            assert_eq!(got.scores.armse, armse);
            assert!((got.scores.atr - atr).abs() <= 1e-12 * atr.abs());
            assert!((got.scores.atr_ideal - atr_ideal).abs() <= 1e-12 * atr_ideal.abs());
        }
    }
}
