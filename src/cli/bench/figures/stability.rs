//! The nudge experiment as a bench figure: how often the learner's answer (its ARMSE) moves by
//! more than 0.1 mm when every reward of a random 8-pair set moves by 1e−9.

use rewardlab::math::Pair;
use rewardlab::math::{MOVED_MM, NudgeFigures, SettlingBucket, nudge, nudged, settling};
use rewardlab::math::{RewardLearner, SkillParams};

/// Sets per condition.
pub const SETS: usize = 1000;

/// One condition: the skill, the reward noise and what was found.
#[derive(Debug, Clone, Copy)]
pub struct StabilityRow {
    /// `S1` or `S2`.
    pub skill: &'static str,
    /// Reward noise σ.
    pub sigma: f64,
    /// The learner.
    pub learner: RewardLearner,
    /// The figures.
    pub figures: NudgeFigures,
}

/// The issue's four conditions: the skill and the reward noise σ.
pub const CONDITIONS: [(&str, f64); 4] = [("S1", 2.0), ("S1", 5.0), ("S2", 0.5), ("S2", 2.0)];

/// The four [`CONDITIONS`], each learner, fixed seeds.
pub fn stability_rows() -> Vec<StabilityRow> {
    let conditions = CONDITIONS;
    [RewardLearner::Lspi, RewardLearner::LspiEarly]
        .into_iter()
        .flat_map(|learner| {
            conditions
                .into_iter()
                .enumerate()
                .map(move |(k, (name, sigma))| {
                    let params = SkillParams::preset(name).expect("a preset");
                    let skill = params.validate().expect("the presets are valid");
                    let learn = |s: &rewardlab::math::Skill, p: &[rewardlab::math::Pair]| {
                        learner.learn(s, p)
                    };
                    StabilityRow {
                        skill: name,
                        sigma,
                        learner,
                        figures: nudge(&skill, sigma, SETS, 100 + k as u64, &learn),
                    }
                })
        })
        .collect()
}

/// When plain LSPI's settling is a function of the rewards: per condition, the settled sets by
/// the iteration they settled at, and how many settle on the same answer nudged.
pub fn settling_rows() -> Vec<(&'static str, f64, Vec<SettlingBucket>)> {
    CONDITIONS
        .iter()
        .enumerate()
        .map(|(k, &(name, sigma))| {
            let skill = SkillParams::preset(name)
                .expect("a preset")
                .validate()
                .expect("the presets are valid");
            (name, sigma, settling(&skill, sigma, SETS, 100 + k as u64))
        })
        .collect()
}

/// Simulated cohorts' seeds and size for [`cohort_rows`] (the issue's yardstick: 20 per group).
pub const COHORT_SEEDS: [u64; 5] = [8, 9, 10, 11, 12];
/// Participants per group of each cohort.
pub const COHORT_PER_GROUP: usize = 20;

/// One simulated cohort's test phases under the nudge.
#[derive(Debug, Clone, PartialEq)]
pub struct CohortRow {
    /// The cohort's seed.
    pub seed: u64,
    /// Test phases (P1, P2, P8, P9 of every participant).
    pub phases: usize,
    /// Of those, phases whose rewards are all 0 (the slider's top). The nudge makes them all
    /// positive, and the policy learnt from equal rewards depends on their sign alone (it does
    /// not change when every reward is scaled): from "no pair better than another" (ω = 0, the
    /// robot stays) to "every pair equally good". Plain LSPI settles on both at once, so any
    /// learner that keeps its early answers moves there.
    pub all_zero: usize,
    /// Per learner: the phases whose ARMSE the nudge moved by more than 0.1 mm, and of those
    /// the phases whose rewards are not all 0.
    pub moved: Vec<(RewardLearner, usize, usize)>,
}

/// The test phases of simulated cohorts (the default teachers, the built-in protocol), every
/// reward nudged: how many move their ARMSE, with each learner, for each of [`COHORT_SEEDS`].
pub fn cohort_rows() -> Vec<CohortRow> {
    COHORT_SEEDS.iter().map(|&seed| cohort_row(seed)).collect()
}

/// [`cohort_rows`] for one seed.
pub fn cohort_row(seed: u64) -> CohortRow {
    use rewardlab::study::{PhaseKind, Protocol, rated_pairs, sources};
    let protocol = Protocol::default_protocol();
    let records =
        rewardlab::simulate::simulate_cohort(&protocol, Default::default(), COHORT_PER_GROUP, seed);
    let mut row = CohortRow {
        seed,
        phases: 0,
        all_zero: 0,
        moved: [RewardLearner::Lspi, RewardLearner::LspiEarly]
            .iter()
            .map(|&l| (l, 0, 0))
            .collect(),
    };
    for record in &records {
        for (i, phase) in protocol.phases.iter().enumerate() {
            if phase.spec.kind != PhaseKind::Test {
                continue;
            }
            let pairs: Vec<Pair> = sources(&protocol, i)
                .iter()
                .flat_map(|&j| rated_pairs(record, j))
                .collect();
            let all_zero = pairs.iter().all(|p| p.reward == 0.0);
            row.phases += 1;
            row.all_zero += usize::from(all_zero);
            let skill = &phase.skill;
            let armse = |pairs: &[Pair], l: RewardLearner| {
                let policy = l.learn(skill, pairs).policy;
                rewardlab::math::evaluate(skill, &[], &policy, &protocol.starts)
                    .scores
                    .armse
            };
            for (l, moved, moved_not_all_zero) in row.moved.iter_mut() {
                let shift = armse(&pairs, *l) - armse(&nudged(&pairs), *l);
                if shift.abs() > MOVED_MM {
                    *moved += 1;
                    *moved_not_all_zero += usize::from(!all_zero);
                }
            }
        }
    }
    row
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_issues_cohort_moves_at_most_one_test_phase_in_a_hundred_with_lspi_early() {
        // The issue's yardstick: `simulate --per-group 20 --seed 8`, P1, P2, P8 and P9 of all
        // 40 participants, every reward nudged by 1e-9.
        let row = cohort_row(8);
        assert_eq!(row.phases, 160);
        let moved = |l: RewardLearner| *row.moved.iter().find(|m| m.0 == l).unwrap();
        assert!(moved(RewardLearner::Lspi).1 >= 5, "{row:?}");
        // Of the phases whose rewards are not all 0 (see `CohortRow::all_zero`), at most one in
        // a hundred.
        let (_, _, not_all_zero) = moved(RewardLearner::LspiEarly);
        assert!(not_all_zero <= 1, "{row:?}");
    }
}
