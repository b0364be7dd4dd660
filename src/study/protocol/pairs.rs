//! How a phase's pairs are made: drawn at random, built by a curriculum rule (equidistant,
//! directions, receding, growing), written out, or repeated; and the check that each can be
//! shown and rated.

use std::f64::consts::TAU;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{MAX_PAIRS, Phase};
use crate::math::{ACTION_LIMIT, Action, Skill, State, WORKSPACE_HALF};

/// How a phase's pairs are made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum PairSource {
    /// Uniform draws: `r_i ~ U[−state, state]`, `δr_i ~ U[−action, action]`.
    Random {
        /// Seed of the draws (ChaCha8).
        seed: u64,
        /// Half-width of the state box.
        state: f64,
        /// Half-width of the action box.
        action: f64,
        /// How many pairs.
        #[serde(default = "eight")]
        count: usize,
    },
    /// States at one distance from the target at evenly spaced angles, each with a move of the
    /// same size aimed at the target (P3).
    Equidistant {
        /// Distance from the target, mm.
        radius: f64,
        /// Size of the move, mm.
        action: f64,
        /// How many pairs.
        #[serde(default = "eight")]
        count: usize,
    },
    /// One state, moves of one size in evenly spaced directions (P4).
    Directions {
        /// The state.
        state: [f64; 2],
        /// Size of the move, mm.
        action: f64,
        /// How many pairs.
        #[serde(default = "eight")]
        count: usize,
    },
    /// States receding from the target to `extreme`, each with the same move: the one that
    /// covers `1/count` of the way from `extreme` to the target (P5).
    Receding {
        /// The farthest state.
        extreme: [f64; 2],
        /// How many pairs.
        #[serde(default = "eight")]
        count: usize,
    },
    /// One state, moves toward the target growing in `count` equal steps until the last one
    /// reaches it (P6; its first move equals the last P5 move from the same state).
    Growing {
        /// The state.
        state: [f64; 2],
        /// How many pairs.
        #[serde(default = "eight")]
        count: usize,
    },
    /// The pairs written out.
    Fixed {
        /// The pairs.
        pairs: Vec<PairSpec>,
    },
    /// The same pairs as an earlier phase.
    Repeat {
        /// The earlier phase's id.
        phase: String,
    },
}

fn eight() -> usize {
    8
}

impl PairSource {
    /// The `count` of a rule that builds its pairs.
    fn count(&self) -> Option<usize> {
        match self {
            PairSource::Random { count, .. }
            | PairSource::Equidistant { count, .. }
            | PairSource::Directions { count, .. }
            | PairSource::Receding { count, .. }
            | PairSource::Growing { count, .. } => Some(*count),
            PairSource::Fixed { .. } | PairSource::Repeat { .. } => None,
        }
    }
}

/// A pair written in a protocol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairSpec {
    /// The state, mm.
    pub state: [f64; 2],
    /// The action, mm.
    pub action: [f64; 2],
}

/// Why a pair cannot be drawn.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub(super) enum PairError {
    /// A coordinate is not a number.
    #[error("coordinates must be finite")]
    NotFinite,
    /// The state or the arrowhead is off the workspace.
    #[error(
        "state ({:.2}, {:.2}) or its arrowhead ({:.2}, {:.2}) leaves the workspace (±70 mm)",
        .state.x, .state.y, .state.x + .action.x, .state.y + .action.y
    )]
    OffWorkspace {
        /// The state.
        state: State,
        /// The action.
        action: Action,
    },
    /// The action is not admissible.
    #[error("action ({:.2}, {:.2}) is outside the admissible box (±50 mm)", .0.x, .0.y)]
    NotAdmissible(Action),
}

/// A pair must be drawable: state and arrowhead in the workspace, action admissible.
pub(super) fn check_pair(x: State, u: Action) -> Result<(), PairError> {
    let finite = x.iter().chain(u.iter()).all(|v| v.is_finite());
    if !finite {
        return Err(PairError::NotFinite);
    }
    let eps = 1e-9; // curriculum rules land exactly on the limits, up to rounding
    if x.iter()
        .chain((x + u).iter())
        .any(|v| v.abs() > WORKSPACE_HALF + eps)
    {
        return Err(PairError::OffWorkspace {
            state: x,
            action: u,
        });
    }
    if u.iter().any(|v| v.abs() > ACTION_LIMIT + eps) {
        return Err(PairError::NotAdmissible(u));
    }
    Ok(())
}

/// Why a phase's pairs cannot be made from its `pairs`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(super) enum SourceError {
    /// A count out of range.
    #[error("`count` must be 1 to {MAX_PAIRS} (got {0})")]
    Count(usize),
    /// A random source's box out of range.
    #[error(
        "the `state` half-width must be in (0, {WORKSPACE_HALF}] mm and the `action` half-width in (0, {ACTION_LIMIT}] mm"
    )]
    Box,
    /// `repeat` of a phase that does not come before.
    #[error("`repeat` names `{0}`, which is not an earlier phase")]
    NotEarlier(String),
    /// No pair at all.
    #[error("a phase needs at least one pair")]
    Empty,
    /// Too many pairs.
    #[error("at most {MAX_PAIRS} pairs in a phase")]
    TooMany,
}

pub(super) fn build_pairs(
    source: &PairSource,
    skill: &Skill,
    earlier: &[Phase],
) -> Result<Vec<(State, Action)>, SourceError> {
    let toward = |x: State, size: f64| -> Action {
        let d = skill.nearest_target(x) - x;
        if d.norm() == 0.0 {
            d
        } else {
            d / d.norm() * size
        }
    };
    let ring = |count: usize| (0..count).map(move |k| TAU * k as f64 / count as f64);
    if let Some(n) = source.count().filter(|n| !(1..=MAX_PAIRS).contains(n)) {
        return Err(SourceError::Count(n));
    }
    let pairs = match source {
        PairSource::Random {
            seed,
            state,
            action,
            count,
        } => {
            let state_ok = *state > 0.0 && *state <= WORKSPACE_HALF;
            if !(state_ok && *action > 0.0 && *action <= ACTION_LIMIT) {
                return Err(SourceError::Box);
            }
            let mut rng = ChaCha8Rng::seed_from_u64(*seed);
            let mut draw = |h: f64| State::new(rng.random_range(-h..=h), rng.random_range(-h..=h));
            (0..*count).map(|_| (draw(*state), draw(*action))).collect()
        }
        PairSource::Equidistant {
            radius,
            action,
            count,
        } => {
            let c = skill.centre();
            ring(*count)
                .map(|a| {
                    let x = c + State::new(a.cos(), a.sin()) * *radius;
                    (x, toward(x, *action))
                })
                .collect()
        }
        PairSource::Directions {
            state,
            action,
            count,
        } => ring(*count)
            .map(|a| (State::from(*state), Action::new(a.cos(), a.sin()) * *action))
            .collect(),
        PairSource::Receding { extreme, count } => {
            let far = State::from(*extreme);
            let t = skill.nearest_target(far);
            let step = (t - far) / *count as f64;
            (1..=*count)
                .map(|k| (t + (far - t) * (k as f64 / *count as f64), step))
                .collect()
        }
        PairSource::Growing { state, count } => {
            let x = State::from(*state);
            let to_target = skill.nearest_target(x) - x;
            (1..=*count)
                .map(|k| (x, to_target * (k as f64 / *count as f64)))
                .collect()
        }
        PairSource::Fixed { pairs } => pairs
            .iter()
            .map(|p| (State::from(p.state), Action::from(p.action)))
            .collect(),
        PairSource::Repeat { phase } => earlier
            .iter()
            .find(|p| p.spec.id == *phase)
            .map(|p| p.pairs.clone())
            .ok_or_else(|| SourceError::NotEarlier(phase.to_string()))?,
    };
    if pairs.is_empty() {
        return Err(SourceError::Empty);
    }
    if pairs.len() > MAX_PAIRS {
        return Err(SourceError::TooMany);
    }
    Ok(pairs)
}
