//! The end of a phase: which rated pairs the learner learns from, what it learns, how well the
//! result does (ADE, ARMSE, ATR), and the trajectory the robot is to follow.

use super::protocol::{LearnFrom, PhaseKind, Protocol};
use super::record::{PhaseResult, Record};
use crate::teach::{self, Pair, Policy, Rollout, State, lspi::Omega, metrics::HORIZON};

/// The learner's features: a set of pairs determines it when the LSTDQ matrix has this rank.
pub const FEATURES: usize = 8;

/// The confirmed pairs of phase `i` of the record.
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

/// The indices of the phases the learner learns from at the end of phase `phase`.
pub fn sources(protocol: &Protocol, phase: usize) -> Vec<usize> {
    match protocol.phases[phase].learn_from {
        LearnFrom::Phase => vec![phase],
        LearnFrom::Training => (0..=phase)
            .filter(|&i| protocol.phases[i].spec.kind == PhaseKind::Training)
            .collect(),
    }
}

/// Learns from the phase's sources, measures the result, and plans the robot's trajectory.
pub fn learn_phase(
    protocol: &Protocol,
    record: &Record,
    phase: usize,
) -> (PhaseResult, Vec<State>) {
    let ph = &protocol.phases[phase];
    let from = sources(protocol, phase);
    let pairs: Vec<Pair> = from.iter().flat_map(|&i| rated_pairs(record, i)).collect();
    let learnt = teach::learn(&ph.skill, &pairs);
    let own = rated_pairs(record, phase);
    let m = teach::evaluate(&ph.skill, &own, &learnt.policy, &protocol.starts);
    let start = State::from(ph.spec.robot_start);
    let waypoints: Vec<State> = Rollout::new(&learnt.policy, start, HORIZON)
        .map(|(x, _)| x)
        .collect();
    let gain = learnt
        .policy
        .gain()
        .map(|k| [[k[(0, 0)], k[(0, 1)]], [k[(1, 0)], k[(1, 1)]]]);
    let result = PhaseResult {
        learnt_from: from
            .iter()
            .map(|&i| protocol.phases[i].spec.id.clone())
            .collect(),
        omega: learnt.omega.into(),
        iterations: learnt.iterations,
        converged: learnt.converged,
        rank: learnt.rank,
        determined: learnt.rank == FEATURES,
        concave: learnt.policy.concave(),
        gain,
        ade: m.ade,
        armse: m.armse,
        atr: m.atr,
        atr_ideal: m.atr_ideal,
        regret: m.regret,
        robot_start: ph.spec.robot_start,
        robot: None,
    };
    (result, waypoints)
}

/// The learnt policy's trajectory from the robot's start, and the ideal one beside it.
pub fn trajectories(
    protocol: &Protocol,
    phase: usize,
    result: &PhaseResult,
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let skill = &protocol.phases[phase].skill;
    let learnt = Policy::greedy(skill.centre(), &Omega::from(result.omega));
    let ideal = Policy::linear(skill.centre(), teach::ideal_gain(skill));
    let start = State::from(result.robot_start);
    let path = |p: &Policy| {
        Rollout::new(p, start, HORIZON)
            .map(|(x, _)| x.into())
            .collect()
    };
    (path(&learnt), path(&ideal))
}
