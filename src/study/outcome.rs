//! The end of a phase: which answered pairs the learner learns from, what it learns (LSPI from
//! rewards, ridge regression from demonstrated actions), how well the result does (ADE, ARMSE,
//! ATR), and the trajectory the robot is to follow.

use super::protocol::{LearnFrom, PhaseKind, Protocol, TeachMode};
use super::record::{Learner, PhaseResult, Record};
use crate::math::ridge::{self, Demo};
use crate::math::{
    self, Pair, Policy, RewardLearner, Rollout, Scores, State, Termination, lspi::Omega,
    metrics::HORIZON,
};

/// The learner's features: a set of pairs determines it when the LSTDQ matrix has this rank.
pub const FEATURES: usize = 8;
/// The ridge learner's state dimensions: demonstrations determine it at this rank.
pub const STATE_DIMENSIONS: usize = 2;

/// The confirmed rewarded pairs of phase `i` of the record.
pub fn rated_pairs(record: &Record, i: usize) -> Vec<Pair> {
    record.phases[i]
        .pairs
        .iter()
        .filter_map(|p| {
            p.reward.map(|reward| Pair {
                state: State::from(p.state),
                action: State::from(p.action),
                reward,
            })
        })
        .collect()
}

/// What one learner made of a phase's answers.
struct Learnt {
    policy: Policy,
    learner: Learner,
    omega: [f64; 8],
    iterations: usize,
    converged: bool,
    termination: Option<Termination>,
    rank: usize,
    determined: bool,
}

/// The confirmed demonstrations of phase `i` of the record.
pub fn demos(record: &Record, i: usize) -> Vec<Demo> {
    record.phases[i]
        .pairs
        .iter()
        .filter_map(|p| {
            p.demo.map(|a| Demo {
                state: State::from(p.state),
                action: State::from(a),
            })
        })
        .collect()
}

/// Per pair of phase `i`, the error of the answer: `|j̃ − j*|`, or `‖ũ − u*‖` for a
/// demonstration. Unanswered pairs are left out.
pub fn errors(record: &Record, i: usize) -> Vec<f64> {
    record.phases[i]
        .pairs
        .iter()
        .filter_map(|p| match (p.reward, p.demo, p.ideal_action) {
            (Some(r), _, _) => Some((r - p.ideal_reward).abs()),
            (None, Some(d), Some(u)) => Some((State::from(d) - State::from(u)).norm()),
            _ => None,
        })
        .collect()
}

/// The indices of the phases the learner learns from at the end of phase `phase`: the phase
/// itself, or every training phase so far taught the same way.
pub fn sources(protocol: &Protocol, phase: usize) -> Vec<usize> {
    let mode = protocol.phases[phase].spec.teach;
    match protocol.phases[phase].learn_from {
        LearnFrom::Phase => vec![phase],
        LearnFrom::Training => (0..=phase)
            .filter(|&i| {
                let p = &protocol.phases[i].spec;
                p.kind == PhaseKind::Training && p.teach == mode
            })
            .collect(),
    }
}

/// Learns from the phase's sources, measures the result, and plans the robot's trajectory.
pub fn learn_phase(
    protocol: &Protocol,
    record: &Record,
    phase: usize,
) -> (PhaseResult, Vec<State>) {
    learn_phase_with(protocol, record, phase, protocol.file.learner)
}

/// [`learn_phase`] with the reward phases' learner chosen (the analysis can recompute a study
/// with either).
pub fn learn_phase_with(
    protocol: &Protocol,
    record: &Record,
    phase: usize,
    reward_learner: RewardLearner,
) -> (PhaseResult, Vec<State>) {
    let ph = &protocol.phases[phase];
    let from = sources(protocol, phase);
    let learnt = match ph.spec.teach {
        TeachMode::Rewards => {
            let pairs: Vec<Pair> = from.iter().flat_map(|&i| rated_pairs(record, i)).collect();
            let l = reward_learner.learn(&ph.skill, &pairs);
            Learnt {
                policy: l.policy,
                learner: Learner::Reward(reward_learner),
                omega: l.omega.into(),
                iterations: l.iterations,
                converged: l.converged(),
                termination: Some(l.termination),
                rank: l.rank,
                determined: l.rank == FEATURES,
            }
        }
        TeachMode::Actions => {
            let demos: Vec<Demo> = from.iter().flat_map(|&i| demos(record, i)).collect();
            let fit = ridge::fit(&ph.skill, &demos, protocol.file.ridge_lambda);
            Learnt {
                policy: Policy::linear(ph.skill.centre(), fit.gain),
                learner: Learner::Ridge,
                // Ridge has no Q-function: ω is not used (the gain is).
                omega: [0.0; 8],
                iterations: 1,
                converged: true,
                termination: None,
                rank: fit.rank,
                determined: fit.rank == STATE_DIMENSIONS,
            }
        }
    };
    let Learnt {
        policy,
        learner,
        omega,
        iterations,
        converged,
        termination,
        rank,
        determined,
    } = learnt;
    let m = math::evaluate(&ph.skill, &[], &policy, &protocol.starts);
    let start = State::from(ph.spec.robot_start);
    let waypoints: Vec<State> = Rollout::new(&policy, start, HORIZON)
        .map(|(x, _)| x)
        .collect();
    let gain = policy
        .gain()
        .map(|k| [[k[(0, 0)], k[(0, 1)]], [k[(1, 0)], k[(1, 1)]]]);
    let result = PhaseResult {
        learner,
        learnt_from: from
            .iter()
            .map(|&i| protocol.phases[i].spec.id.clone())
            .collect(),
        omega,
        iterations,
        converged,
        termination,
        rank,
        determined,
        concave: policy.concave(),
        gain,
        // ADE of this phase's own answers (rewards or demonstrations), whatever was learnt from.
        scores: Scores {
            ade: errors(record, phase).iter().sum(),
            ..m.scores
        },
        robot_start: ph.spec.robot_start,
        robot: None,
    };
    (result, waypoints)
}

/// The policy a phase result describes.
pub fn policy(protocol: &Protocol, phase: usize, result: &PhaseResult) -> Policy {
    let skill = &protocol.phases[phase].skill;
    match (result.learner, result.gain) {
        (Learner::Ridge, Some(k)) => Policy::linear(
            skill.centre(),
            nalgebra::Matrix2::new(k[0][0], k[0][1], k[1][0], k[1][1]),
        ),
        _ => Policy::greedy(skill.centre(), &Omega::from(result.omega)),
    }
}

/// The learnt policy's trajectory from the robot's start, and the ideal one beside it.
pub fn trajectories(
    protocol: &Protocol,
    phase: usize,
    result: &PhaseResult,
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let skill = &protocol.phases[phase].skill;
    let learnt = policy(protocol, phase, result);
    let ideal = Policy::linear(skill.centre(), math::ideal_gain(skill));
    let start = State::from(result.robot_start);
    let path = |p: &Policy| {
        Rollout::new(p, start, HORIZON)
            .map(|(x, _)| x.into())
            .collect()
    };
    (path(&learnt), path(&ideal))
}

/// Why a record's stored results are not what its answers give.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ResultMismatch {
    /// Its own protocol copy does not build, so nothing can be learnt again.
    #[error("its protocol does not build")]
    NoProtocol,
    /// A stored value differs from the one learnt again.
    #[error("`{field}` ({phase}) is {had} in the record, and {got} learnt again from its answers")]
    Differs {
        /// The field, as a path into the record (`phases[0].result.armse`).
        field: String,
        /// The phase's id.
        phase: String,
        /// The stored value, as JSON.
        had: String,
        /// The value learnt again, as JSON.
        got: String,
    },
}

/// Whether every stored phase result is what the record's own answers give: each phase with a
/// result learnt again (with the learner it names, from the pairs it names) and compared whole,
/// all but the robot's run, which is what happened rather than what was computed. The first
/// field that differs is named, with both values. A record edited by hand (an ARMSE set to 0)
/// fails here while it passes the record check, which does not learn.
pub fn verify_results(record: &Record) -> Result<(), ResultMismatch> {
    let Ok(mut protocol) = Protocol::build(record.protocol.clone()) else {
        return Err(ResultMismatch::NoProtocol);
    };
    protocol.starts = record
        .evaluation_starts
        .iter()
        .map(|&s| State::from(s))
        .collect();
    let comparable = |r: &PhaseResult| {
        serde_json::to_value(PhaseResult {
            robot: None,
            ..r.clone()
        })
        .unwrap_or_default()
    };
    for (i, ph) in record.phases.iter().enumerate() {
        let Some(stored) = &ph.result else { continue };
        let learner = match stored.learner {
            Learner::Reward(l) => l,
            Learner::Ridge => protocol.file.learner,
        };
        let (again, _) = learn_phase_with(&protocol, record, i, learner);
        let (stored, again) = (comparable(stored), comparable(&again));
        if let Some((path, had, got)) = first_difference(&stored, &again, String::new()) {
            return Err(ResultMismatch::Differs {
                field: format!("phases[{i}].result{path}"),
                phase: ph.id.to_string(),
                had,
                got,
            });
        }
    }
    Ok(())
}

/// The first place two JSON values differ: its path (`.scores.armse`, `.gain[0][1]`) and both
/// values.
fn first_difference(
    a: &serde_json::Value,
    b: &serde_json::Value,
    at: String,
) -> Option<(String, String, String)> {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => x.iter().find_map(|(k, v)| {
            let w = y.get(k).unwrap_or(&Value::Null);
            first_difference(v, w, format!("{at}.{k}"))
        }),
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(k, (v, w))| first_difference(v, w, format!("{at}[{k}]"))),
        _ if a == b => None,
        _ => Some((at, a.to_string(), b.to_string())),
    }
}
