//! Skills as data: the reward function a teacher must convey (a point or a line to reach, with its
//! cost weights and discount), validated once, and the paper's S1 and S2 as presets.

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use super::{Action, State};

/// Default weight of the state and action costs, `β` (docs/learner.md).
pub const DEFAULT_BETA: f64 = 0.01;
/// Default weight of the direction along a target line, `ε` (docs/learner.md).
pub const DEFAULT_EPSILON: f64 = 1e-15;
/// Default discount factor, `γ` (docs/learner.md).
pub const DEFAULT_GAMMA: f64 = 0.9;
/// Largest `β` accepted: 10⁵ times the paper's, and far below where the features of a 140 mm
/// workspace would overflow.
pub const MAX_BETA: f64 = 1e3;
/// Largest `|d|` of a line, mm: a line this far from the centre misses the workspace by metres.
pub const MAX_LINE_OFFSET: f64 = 1e3;
/// Largest `|α|` of a line, radians (any direction is within ±π; this only keeps `cos`/`sin`
/// meaningful).
pub const MAX_ALPHA: f64 = 100.0;

/// What the robot must reach, as written in a protocol or an `eval` input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum SkillParams {
    /// Reach the point `target`.
    Point {
        /// The target point, mm, workspace coordinates.
        #[serde(default)]
        target: [f64; 2],
        /// Weight of both cost terms.
        #[serde(default = "default_beta")]
        beta: f64,
        /// Discount factor.
        #[serde(default = "default_gamma")]
        gamma: f64,
    },
    /// Reach the line `cos α · r1 + sin α · r2 + d = 0`.
    Line {
        /// Direction of the line's normal, radians.
        alpha: f64,
        /// Offset of the line, mm.
        #[serde(default)]
        d: f64,
        /// Weight of both cost terms.
        #[serde(default = "default_beta")]
        beta: f64,
        /// Weight of the distance along the line, relative to across it.
        #[serde(default = "default_epsilon")]
        epsilon: f64,
        /// Discount factor.
        #[serde(default = "default_gamma")]
        gamma: f64,
    },
}

fn default_beta() -> f64 {
    DEFAULT_BETA
}
fn default_epsilon() -> f64 {
    DEFAULT_EPSILON
}
fn default_gamma() -> f64 {
    DEFAULT_GAMMA
}

/// Why skill parameters were refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SkillError {
    /// A parameter is NaN or infinite.
    #[error("`{0}` must be a finite number")]
    NotFinite(&'static str),
    /// β must be positive, or every action would be free; and not so large that costs overflow.
    #[error("`beta` must be greater than 0 and at most {MAX_BETA} (got {0})")]
    Beta(f64),
    /// A parameter outside the range any study could need.
    #[error("`{name}` must be within ±{limit} (got {value})")]
    Range {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The largest magnitude accepted.
        limit: f64,
    },
    /// ε must lie in [0, 1].
    #[error("`epsilon` must be between 0 and 1 (got {0})")]
    Epsilon(f64),
    /// γ must lie in (0, 1) for the first policy to be evaluable.
    #[error("`gamma` must be greater than 0 and less than 1 (got {0})")]
    Gamma(f64),
    /// The target point must be inside the workspace.
    #[error("`target` ({0}, {1}) must lie inside the workspace (each coordinate within ±70 mm)")]
    Target(f64, f64),
    /// No preset has that name.
    #[error("unknown skill `{0}`: use \"S1\" (reach a point), \"S2\" (reach a line) or an object")]
    UnknownPreset(String),
}

/// One eigen-direction of `Q`: `Q = Σ weight · axis axisᵀ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrincipalAxis {
    /// The eigenvalue of `Q` along `axis`.
    pub weight: f64,
    /// A unit vector.
    pub axis: Vector2<f64>,
}

/// A validated skill: the reward `j(x, u) = −(x−c)ᵀQ(x−c) − β uᵀu` and its discount.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Skill {
    params: SkillParams,
    q: Matrix2<f64>,
    axes: [PrincipalAxis; 2],
    centre: Vector2<f64>,
    beta: f64,
    gamma: f64,
}

impl SkillParams {
    /// The paper's S1: reach the workspace centre.
    pub const S1: SkillParams = SkillParams::Point {
        target: [0.0, 0.0],
        beta: DEFAULT_BETA,
        gamma: DEFAULT_GAMMA,
    };
    /// The paper's S2: reach the line `r1 = 0` (α = π, d = 0).
    pub const S2: SkillParams = SkillParams::Line {
        alpha: std::f64::consts::PI,
        d: 0.0,
        beta: DEFAULT_BETA,
        epsilon: DEFAULT_EPSILON,
        gamma: DEFAULT_GAMMA,
    };

    /// The preset of that name (`S1`, `S2`).
    pub fn preset(name: &str) -> Result<SkillParams, SkillError> {
        match name {
            "S1" => Ok(Self::S1),
            "S2" => Ok(Self::S2),
            other => Err(SkillError::UnknownPreset(other.to_string())),
        }
    }

    /// Checks the parameters once and precomputes the cost matrix.
    pub fn validate(self) -> Result<Skill, SkillError> {
        let (beta, gamma) = match self {
            SkillParams::Point { beta, gamma, .. } | SkillParams::Line { beta, gamma, .. } => {
                (beta, gamma)
            }
        };
        finite("beta", beta)?;
        finite("gamma", gamma)?;
        if !(beta > 0.0 && beta <= MAX_BETA) {
            return Err(SkillError::Beta(beta));
        }
        if !(gamma > 0.0 && gamma < 1.0) {
            return Err(SkillError::Gamma(gamma));
        }
        let (axes, centre) = match self {
            SkillParams::Point { target, .. } => {
                finite("target", target[0])?;
                finite("target", target[1])?;
                if target.iter().any(|t| t.abs() > super::WORKSPACE_HALF) {
                    return Err(SkillError::Target(target[0], target[1]));
                }
                let axes = [
                    PrincipalAxis {
                        weight: beta,
                        axis: Vector2::x(),
                    },
                    PrincipalAxis {
                        weight: beta,
                        axis: Vector2::y(),
                    },
                ];
                (axes, Vector2::from(target))
            }
            SkillParams::Line {
                alpha, d, epsilon, ..
            } => {
                finite("alpha", alpha)?;
                finite("d", d)?;
                finite("epsilon", epsilon)?;
                within("alpha", alpha, MAX_ALPHA)?;
                within("d", d, MAX_LINE_OFFSET)?;
                if !(0.0..=1.0).contains(&epsilon) {
                    return Err(SkillError::Epsilon(epsilon));
                }
                // The structure is known exactly, so keep it: an eigen-solver would smear the
                // tiny weight ε·β along the line with rounding from the large one across it.
                let n = Vector2::new(alpha.cos(), alpha.sin());
                let along = Vector2::new(-n.y, n.x);
                let axes = [
                    PrincipalAxis {
                        weight: beta,
                        axis: n,
                    },
                    PrincipalAxis {
                        weight: beta * epsilon,
                        axis: along,
                    },
                ];
                (axes, -d * n)
            }
        };
        let q = axes
            .iter()
            .map(|a| a.axis * a.axis.transpose() * a.weight)
            .sum();
        Ok(Skill {
            params: self,
            q,
            axes,
            centre,
            beta,
            gamma,
        })
    }
}

fn within(name: &'static str, value: f64, limit: f64) -> Result<(), SkillError> {
    if value.abs() <= limit {
        Ok(())
    } else {
        Err(SkillError::Range { name, value, limit })
    }
}

fn finite(name: &'static str, v: f64) -> Result<(), SkillError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SkillError::NotFinite(name))
    }
}

impl Skill {
    /// The parameters this skill was built from.
    pub fn params(&self) -> SkillParams {
        self.params
    }
    /// The state cost matrix `Q`.
    pub fn q(&self) -> Matrix2<f64> {
        self.q
    }
    /// The eigen-directions of `Q`, largest weight first.
    pub fn principal_axes(&self) -> [PrincipalAxis; 2] {
        self.axes
    }
    /// The action cost weight `β` (`R = β I`).
    pub fn beta(&self) -> f64 {
        self.beta
    }
    /// The discount factor `γ`.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
    /// A point `c` of the target set; the learner works in `r = x − c`.
    pub fn centre(&self) -> Vector2<f64> {
        self.centre
    }
    /// The point of the target set nearest to `x`: the target itself, or the foot of the
    /// perpendicular on the target line. Curricula aim their actions at it.
    pub fn nearest_target(&self, x: State) -> State {
        match self.params {
            SkillParams::Point { target, .. } => State::from(target),
            SkillParams::Line { .. } => {
                let n = self.axes[0].axis;
                x - n * n.dot(&(x - self.centre))
            }
        }
    }

    /// The state cost `(x−c)ᵀQ(x−c)`.
    pub fn state_cost(&self, x: State) -> f64 {
        // Σ weight (axis · r)²: the same as rᵀQr, written so it compiles to a handful of
        // multiplications (nalgebra's generic product is several times slower on a hot path).
        let r = x - self.centre;
        self.axes
            .iter()
            .map(|a| a.weight * (a.axis.x * r.x + a.axis.y * r.y).powi(2))
            .sum()
    }
    /// The action cost `β uᵀu`.
    pub fn action_cost(&self, u: Action) -> f64 {
        self.beta * (u.x * u.x + u.y * u.y)
    }
    /// The ideal (machine-teaching) reward `j*(x, u)`.
    pub fn reward(&self, x: State, u: Action) -> f64 {
        -self.state_cost(x) - self.action_cost(u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn s1_reward_is_beta_times_squared_norms() {
        let s1 = SkillParams::S1.validate().unwrap();
        // (50,50) with action (-50,-50): 0.01 * (2500*2 + 2500*2) = 100, the P6 extreme.
        let r = s1.reward(Vector2::new(50.0, 50.0), Vector2::new(-50.0, -50.0));
        assert!((r + 100.0).abs() < 1e-12);
    }

    #[test]
    fn s2_penalises_only_distance_across_the_line_r1_eq_0() {
        let s2 = SkillParams::S2.validate().unwrap();
        let zero = Vector2::zeros();
        assert!((s2.reward(Vector2::new(10.0, 0.0), zero) + 1.0).abs() < 1e-12);
        assert!(s2.reward(Vector2::new(0.0, 60.0), zero).abs() < 1e-12);
    }

    #[test]
    fn nearest_target_is_the_point_or_the_foot_on_the_line() {
        let s1 = SkillParams::S1.validate().unwrap();
        assert_eq!(
            s1.nearest_target(Vector2::new(30.0, -4.0)),
            Vector2::zeros()
        );
        let s2 = SkillParams::S2.validate().unwrap();
        let foot = s2.nearest_target(Vector2::new(30.0, -4.0));
        assert!((foot - Vector2::new(0.0, -4.0)).norm() < 1e-12);
    }

    #[test]
    fn bad_parameters_are_refused() {
        let p = SkillParams::Point {
            target: [0.0, 0.0],
            beta: 0.01,
            gamma: 1.0,
        };
        assert_eq!(p.validate(), Err(SkillError::Gamma(1.0)));
        let p = SkillParams::Point {
            target: [80.0, 0.0],
            beta: 0.01,
            gamma: 0.9,
        };
        assert!(matches!(p.validate(), Err(SkillError::Target(..))));
        assert!(SkillParams::preset("S3").is_err());
    }
}
