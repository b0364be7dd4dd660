//! The mathematics of the study (docs/learner.md): skills, the ideal policy, the LSPI learner,
//! rollouts and the metrics. Pure functions over numbers: no I/O, no screen, no files.

pub(crate) mod design;
pub(crate) mod diagnose;
pub(crate) mod lqr;
pub(crate) mod lspi;
pub(crate) mod metrics;
pub(crate) mod quantile;
pub(crate) mod ridge;
pub(crate) mod rollout;
pub(crate) mod skill;
pub(crate) mod stability;

use nalgebra::Vector2;

// What the numerical core offers outside it; its modules stay private, so that this list is the
// whole of it.
pub use design::{
    DesignReport, Designed, DesignedPair, Effort, NoiseCheck, NothingFits, Objective, RandomSets,
    Request, StateBox, amplification, report as design_report, search as design_search,
};
pub use lqr::ideal_gain;
pub use lspi::{
    AxisRule, LspiResult, Pair, Policy, RewardLearner, SETTLED_BY, Termination, UnknownName, learn,
};
pub use metrics::{Evaluation, Scores, evaluate};
pub use rollout::Rollout;
pub use skill::{PrincipalAxis, Skill, SkillError, SkillParams};
pub use stability::{MOVED_MM, NUDGE, NudgeFigures, SettlingBucket, nudge, nudged, settling};

/// An end-effector position relative to the workspace centre, mm.
pub type State = Vector2<f64>;
/// A desired change of position in one time-step, mm.
pub type Action = Vector2<f64>;

/// Half the side of the square workspace: `-70 <= r_i <= 70` mm.
pub const WORKSPACE_HALF: f64 = 70.0;
/// The admissible actions are the box `|u_i| <= 50` mm.
pub const ACTION_LIMIT: f64 = 50.0;

/// Whether a state lies in the workspace.
pub fn in_workspace(x: State) -> bool {
    x.iter().all(|v| v.abs() <= WORKSPACE_HALF)
}

/// The action clamped to the admissible box, per axis.
pub fn clamp_action(u: Action) -> Action {
    u.map(|v| v.clamp(-ACTION_LIMIT, ACTION_LIMIT))
}

/// One simulated step: `x + u`, the position clamped to the workspace (the arm cannot leave it).
pub fn step(x: State, u: Action) -> State {
    (x + u).map(|v| v.clamp(-WORKSPACE_HALF, WORKSPACE_HALF))
}
