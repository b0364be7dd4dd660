//! The robot's learner: least-squares policy iteration (LSTDQ with an SVD pseudo-inverse) over 8
//! quadratic features, and the greedy per-axis policy it improves to (docs/learner.md, "LSPI").

use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

use super::{ACTION_LIMIT, Action, Skill, State};

/// The learner's parameter vector `ω`.
pub type Omega = SVector<f64, 8>;
type Features = SVector<f64, 8>;

/// Singular values below this fraction of the largest are treated as zero.
pub const RANK_TOLERANCE: f64 = 1e-10;
/// Policy iteration stops when `‖ω_new − ω‖ ≤ CONVERGENCE · max(1, ‖ω_new‖)`.
pub const CONVERGENCE: f64 = 1e-9;
/// Policy iteration gives up after this many evaluations.
pub const MAX_ITERATIONS: usize = 100;

/// One rated state–action pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pair {
    /// The state shown.
    pub state: State,
    /// The action shown.
    pub action: Action,
    /// The reward given for it.
    pub reward: f64,
}

/// How the policy picks one axis of the action.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AxisRule {
    /// `u_i = gain · r`: the learnt Q has a maximum along this axis.
    Linear(Vector2<f64>),
    /// `u_i = 50 · sign(slope · r)`: the learnt Q has no maximum (bigger actions looked better),
    /// so the best action is the edge of the admissible box.
    Saturated(Vector2<f64>),
}

/// A greedy policy in the shifted coordinates `r = x − c` of a skill.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Policy {
    centre: Vector2<f64>,
    axes: [AxisRule; 2],
}

impl Policy {
    /// The first LSPI policy, `π₀(x) = 0`.
    pub fn zero(centre: Vector2<f64>) -> Self {
        let still = AxisRule::Linear(Vector2::zeros());
        Policy {
            centre,
            axes: [still, still],
        }
    }

    /// The linear policy `u = K (x − c)`, e.g. the ideal one.
    pub fn linear(centre: Vector2<f64>, gain: Matrix2<f64>) -> Self {
        let row = |i: usize| AxisRule::Linear(gain.row(i).transpose());
        Policy {
            centre,
            axes: [row(0), row(1)],
        }
    }

    /// The greedy policy of `Q(x, u) = ωᵀψ(x, u)`, solved per axis (`∂Q/∂u_i = 0`).
    pub fn greedy(centre: Vector2<f64>, omega: &Omega) -> Self {
        let axis = |a: f64, c: Vector2<f64>| {
            if a < 0.0 {
                AxisRule::Linear(-c / (2.0 * a))
            } else {
                AxisRule::Saturated(c)
            }
        };
        Policy {
            centre,
            axes: [
                axis(omega[2], Vector2::new(omega[4], omega[6])),
                axis(omega[3], Vector2::new(omega[5], omega[7])),
            ],
        }
    }

    /// The action the policy wants in state `x`, not yet clamped to the admissible box.
    pub fn act(&self, x: State) -> Action {
        let r = x - self.centre;
        let pick = |rule: &AxisRule| match *rule {
            AxisRule::Linear(k) => k.dot(&r),
            AxisRule::Saturated(c) => ACTION_LIMIT * sign(c.dot(&r)),
        };
        Vector2::new(pick(&self.axes[0]), pick(&self.axes[1]))
    }

    /// Whether the learnt Q-function has a maximum in the action on both axes.
    pub fn concave(&self) -> bool {
        self.axes.iter().all(|a| matches!(a, AxisRule::Linear(_)))
    }

    /// The gain `K̃` when the policy is linear on both axes.
    pub fn gain(&self) -> Option<Matrix2<f64>> {
        match self.axes {
            [AxisRule::Linear(a), AxisRule::Linear(b)] => {
                Some(Matrix2::from_rows(&[a.transpose(), b.transpose()]))
            }
            _ => None,
        }
    }

    /// The rule of each axis.
    pub fn axes(&self) -> [AxisRule; 2] {
        self.axes
    }

    /// The point the policy's shifted coordinates are measured from.
    pub fn centre(&self) -> Vector2<f64> {
        self.centre
    }
}

/// `sign` with `sign(0) = 0`, as the greedy saturated policy needs.
pub(crate) fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Why a learner stopped where it did (argmin's `TerminationReason`, for LSPI).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Termination {
    /// The parameters settled: an iterate's change fell within the convergence tolerance.
    Converged,
    /// The iteration cap came first; the answer is the iterate at the cap.
    IterationCap,
    /// `lspi-early` chose an early, most self-consistent iterate, because plain LSPI settled
    /// too late or not at all (docs/learner.md, "When LSPI does not settle").
    EarlyIterate,
}

/// What LSPI learnt from a set of pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct LspiResult {
    /// The Q-function parameters.
    pub omega: Omega,
    /// The number of policy evaluations performed (for an early iterate, its index).
    pub iterations: usize,
    /// Why it stopped there.
    pub termination: Termination,
    /// The numerical rank of the last LSTDQ matrix (8 when the pairs determine the learner).
    pub rank: usize,
    /// The greedy policy of `omega`.
    pub policy: Policy,
}

impl LspiResult {
    /// Whether the parameters settled before the iteration cap.
    pub fn converged(&self) -> bool {
        self.termination == Termination::Converged
    }
}

/// `ψ(r, u) = (r1², r2², u1², u2², r1u1, r1u2, r2u1, r2u2)`.
pub(crate) fn features(r: Vector2<f64>, u: Action) -> Features {
    Features::from([
        r.x * r.x,
        r.y * r.y,
        u.x * u.x,
        u.y * u.y,
        r.x * u.x,
        r.x * u.y,
        r.y * u.x,
        r.y * u.y,
    ])
}

/// Runs LSPI on the pairs of a skill (docs/learner.md, "LSPI", steps 1–4).
pub fn learn(skill: &Skill, pairs: &[Pair]) -> LspiResult {
    learn_with(skill, pairs, true, None)
}

/// Every iterate `ω₁, ω₂, …` of plain LSPI on the pairs, up to convergence or the cap (for the
/// study of iterations that do not settle, `math::stability`).
pub fn iterates(skill: &Skill, pairs: &[Pair]) -> Vec<Omega> {
    let mut trace = Vec::with_capacity(MAX_ITERATIONS);
    learn_with(skill, pairs, false, Some(&mut trace));
    trace
}

/// One evaluated iterate: what it learnt and the rank it learnt it with.
#[derive(Clone, Copy)]
struct Iterate {
    omega: Omega,
    rank: usize,
}

/// LSPI, optionally skipping ahead once the iteration is provably periodic.
///
/// Policy evaluation depends on the policy only through its actions at the pairs' next states.
/// When those actions repeat an earlier iteration's bit for bit (saturated axes only take the
/// values ±50 and 0, so rewards that oscillate between saturated policies do this), every later
/// iterate repeats too, with the same period, and the one at the iteration cap is known without
/// computing it. The result is identical to iterating all the way (a test checks it).
fn learn_with(
    skill: &Skill,
    pairs: &[Pair],
    skip_cycles: bool,
    mut trace: Option<&mut Vec<Omega>>,
) -> LspiResult {
    let centre = skill.centre();
    let system = Lstdq::new(skill, pairs);
    let mut policy = Policy::zero(centre);
    let mut last = Iterate {
        omega: Omega::zeros(),
        rank: 0,
    };
    // Next-state actions of every iteration so far, `pairs.len()` per iteration, and its iterate.
    let mut seen_actions: Vec<Action> = Vec::new();
    let mut seen: Vec<Iterate> = Vec::new();
    for iterations in 1..=MAX_ITERATIONS {
        let actions: Vec<Action> = system.next.iter().map(|&x| policy.act(x)).collect();
        let repeat = skip_cycles
            .then(|| {
                seen_actions
                    .chunks(pairs.len())
                    .position(|c| c == actions.as_slice())
            })
            .flatten();
        let now = match repeat {
            Some(i) => seen[i],
            None => system.evaluate(&actions),
        };
        if let Some(t) = trace.as_deref_mut() {
            t.push(now.omega);
        }
        let change = (now.omega - last.omega).norm();
        let converged = change <= CONVERGENCE * now.omega.norm().max(1.0);
        if let (Some(i), false) = (repeat, converged) {
            // Iterate `iterations` equals iterate `i + 1` (1-based), so the period is
            // `iterations − i − 1` and the cap lands on a known member of the cycle.
            let period = iterations - (i + 1);
            let at_cap = seen[i + (MAX_ITERATIONS - iterations) % period];
            return finish(centre, at_cap, MAX_ITERATIONS, Termination::IterationCap);
        }
        if converged {
            return finish(centre, now, iterations, Termination::Converged);
        }
        if iterations == MAX_ITERATIONS {
            return finish(centre, now, iterations, Termination::IterationCap);
        }
        seen_actions.extend_from_slice(&actions);
        seen.push(now);
        last = now;
        policy = Policy::greedy(centre, &now.omega);
    }
    unreachable!("the loop returns by its last iteration")
}

/// The LSTDQ system of a set of pairs: what does not change between policy evaluations.
struct Lstdq {
    centre: Vector2<f64>,
    gamma: f64,
    psi: Vec<Features>,
    b: Features,
    /// `Σ ψ ψᵀ`.
    a_fixed: SMatrix<f64, 8, 8>,
    /// The pairs' next states `x + u`.
    next: Vec<State>,
}

impl Lstdq {
    fn new(skill: &Skill, pairs: &[Pair]) -> Lstdq {
        let centre = skill.centre();
        let psi: Vec<Features> = pairs
            .iter()
            .map(|p| features(p.state - centre, p.action))
            .collect();
        let b = psi
            .iter()
            .zip(pairs)
            .map(|(f, p)| f * p.reward)
            .fold(Features::zeros(), |acc, v| acc + v);
        Lstdq {
            centre,
            gamma: skill.gamma(),
            a_fixed: psi.iter().map(|f| f * f.transpose()).sum(),
            b,
            psi,
            next: pairs.iter().map(|p| p.state + p.action).collect(),
        }
    }

    /// Evaluates the policy that takes `actions` at the next states:
    /// `A = Σ ψ ψᵀ − γ Σ ψ ψ'ᵀ`, `ω = A⁺ b`.
    fn evaluate(&self, actions: &[Action]) -> Iterate {
        let mut a = self.a_fixed;
        for ((f, x), u) in self.psi.iter().zip(&self.next).zip(actions) {
            let f_next = features(x - self.centre, *u);
            a -= f * (f_next * self.gamma).transpose();
        }
        let (omega, rank) = pseudo_solve(a, &self.b);
        Iterate { omega, rank }
    }
}

fn finish(
    centre: Vector2<f64>,
    it: Iterate,
    iterations: usize,
    termination: Termination,
) -> LspiResult {
    LspiResult {
        omega: it.omega,
        iterations,
        termination,
        rank: it.rank,
        policy: Policy::greedy(centre, &it.omega),
    }
}

/// `A⁺ b` by SVD, singular values below `RANK_TOLERANCE · σ_max` treated as zero, and the rank.
///
/// A well-conditioned `A` takes a shortcut that gives the same answer: `σ_max ≤ ‖A‖_F` and
/// `1/σ_min ≤ ‖A⁻¹‖_F`, so when `‖A‖_F ‖A⁻¹‖_F` is far below `1/RANK_TOLERANCE` no singular
/// value can fall under the tolerance, the rank is 8 and `A⁺ = A⁻¹` (an LU inverse, several
/// times cheaper than the SVD). The margin of 100 covers the rounding of the inverse itself.
fn pseudo_solve(a: SMatrix<f64, 8, 8>, b: &Features) -> (Omega, usize) {
    if let Some(inv) = a.try_inverse() {
        let bound = a.norm() * inv.norm();
        if bound.is_finite() && bound * RANK_TOLERANCE < 1e-2 {
            return (inv * b, 8);
        }
    }
    svd_solve(a, b)
}

/// The SVD route of [`pseudo_solve`], for every `A` (rank-deficient ones included).
///
/// The SVD iterates until it converges, which it never does on a matrix holding NaN or ±∞ (it
/// would spin forever), so such an `A` learns nothing, at once. A finite `A` with entries near
/// either end of the float range is scaled by a power of two first (`(sA)⁺ (sb) = A⁺ b`, and a
/// power of two scales every rounding exactly, so the answer is the same), so that nothing
/// overflows inside the decomposition.
fn svd_solve(a: SMatrix<f64, 8, 8>, b: &Features) -> (Omega, usize) {
    let largest = a.amax();
    if !largest.is_finite() || !b.iter().all(|v| v.is_finite()) || largest == 0.0 {
        return (Omega::zeros(), 0);
    }
    let scale = if (1e-100..=1e100).contains(&largest) {
        1.0
    } else {
        2f64.powi(-(largest.log2().round() as i32))
    };
    let svd = (a * scale).svd(true, true);
    let sigma_max = svd.singular_values.max();
    if sigma_max.is_nan() || sigma_max <= 0.0 {
        return (Omega::zeros(), 0);
    }
    let eps = RANK_TOLERANCE * sigma_max;
    let rank = svd.singular_values.iter().filter(|&&s| s > eps).count();
    let omega = svd
        .solve(&(b * scale), eps)
        .expect("both singular vector sets were computed");
    if !omega.iter().all(|v| v.is_finite()) {
        return (Omega::zeros(), 0);
    }
    (omega, rank)
}

mod early;

pub use early::{RewardLearner, SETTLED_BY, UnknownName};

#[cfg(test)]
mod tests;
