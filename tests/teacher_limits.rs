//! What limits the simulated teachers (docs/simulation.md, README "What the simulated teachers
//! cannot match"): with 8 pairs LSPI fits the rewards exactly, so the slider's 1-unit steps
//! alone decide whether an otherwise exact rater's policy works; and a linear policy on S1 keeps
//! an error that does not die out only when it is unstable, and then a large one; test pairs
//! from `rewardlab design` remove the first limit. Run with `--nocapture` to see the counts the
//! README quotes.

mod common;

use rewardlab::analysis::{armse_by_horizon, cohort_from_records};
use rewardlab::math::{Policy, RewardLearner, ideal_gain};
use rewardlab::simulate::{Belief, Lessons, Population, SimTeacher, Study, run_session};
use rewardlab::study::{Assignment, Group, Protocol};

/// ARMSE at T = 400 of the policies an otherwise exact rater with `belief` teaches in the
/// phases `ids` of `protocol`.
fn taught(protocol: &Protocol, belief: Belief, ids: &[&str]) -> Vec<f64> {
    let nothing = Lessons {
        consistency: 0.0,
        direction: 0.0,
        state: 0.0,
        action: 0.0,
        everything: 0.0,
        scale: 0.0,
    };
    // The keys' resolution of 1 stays; nothing is learnt, so the belief holds in every phase.
    let population = Population {
        lessons: nothing,
        ..Population::default()
    };
    let mut teacher = SimTeacher::with_belief(population, belief, 1);
    let record = run_session(
        protocol,
        "exact",
        Group::Control,
        Assignment::Given,
        &mut teacher,
        0,
    );
    let cohort = cohort_from_records(std::iter::once(record), protocol);
    let phases = &cohort.participants[0].phases;
    ids.iter()
        .map(|id| {
            let (pid, data) = phases.iter().find(|(k, _)| k.as_str() == *id).unwrap();
            let phase = protocol.phases.iter().find(|p| p.spec.id == *pid).unwrap();
            armse_by_horizon(&phase.skill, &data.policy, &protocol.starts)[399]
        })
        .collect()
}

#[test]
fn an_exact_rater_at_the_slider_steps_succeeds_or_fails_by_the_rounding_alone() {
    let study = Study::built_in(RewardLearner::Lspi);
    // The exact rater's own S1 policy: the rounding leaves it stable and near the ideal.
    let exact = taught(&study.rewards, Belief::IDEAL, &["P9", "P8"]);
    assert!(exact[0] < 1.0, "{exact:?}");
    let (mut failed, mut fine) = (0, 0);
    let (mut s2, mut failing): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    for i in 0..=50 {
        let scale = 0.5 + 0.01 * f64::from(i);
        let at = taught(
            &study.rewards,
            Belief {
                scale,
                ..Belief::IDEAL
            },
            &["P9", "P8"],
        );
        // Failing: an error that stays (non-concave or unstable); fine: below 5 mm at T = 400.
        failed += usize::from(at[0] > 20.0);
        if at[0] > 20.0 {
            failing.push(at[0]);
        }
        fine += usize::from(at[0] < 5.0);
        s2.push(at[1]);
    }
    s2.sort_by(f64::total_cmp);
    println!(
        "S1 (P9): of 51 scales 0.50–1.00, {failed} fail ({:.0}–{:.0} mm at T = 400) and {fine} \
         teach a policy within 5 mm; S2 (P8): ARMSE at T = 400 from {:.0} to {:.0} mm (exact \
         rater: {:.0})",
        failing.iter().copied().fold(f64::INFINITY, f64::min),
        failing.iter().copied().fold(0.0, f64::max),
        s2[0],
        s2[50],
        exact[1]
    );
    // Rounding alone decides: some scales teach well, others fail; a scale is not a mistake
    // the greedy policy sees, so without the rounding every one would teach the ideal policy
    // (`a_rater_who_uses_half_the_slider…` in tests/simulate.rs).
    assert!(failed >= 5 && fine >= 5, "failed {failed}, fine {fine}");
    // On the line the free direction is learnt from the rounding: even the exact rater's policy
    // moves along the line, an error that stays.
    assert!(exact[1] > 10.0 && s2[0] > 10.0, "{exact:?} {s2:?}");
}

#[test]
fn an_unstable_linear_policy_on_s1_keeps_an_error_of_tens_of_millimetres() {
    // u = g·R(θ)·K*·x: stable exactly when the eigenvalues 1 + g·k*·e^{±iθ} of I + K lie inside
    // the unit circle, i.e. |1 + g·k*·e^{iθ}| < 1. A stable one reaches the target, so its
    // ARMSE dies out; an unstable one is held by the box clamps in an oscillation.
    let study = Study::built_in(RewardLearner::Lspi);
    let p9 = study
        .rewards
        .phases
        .iter()
        .find(|p| p.spec.id.as_str() == "P9")
        .unwrap();
    let skill = p9.skill;
    let k = ideal_gain(&skill)[(0, 0)];
    let (mut unstable, mut smallest) = (0, f64::INFINITY);
    for gi in 0..=30 {
        for ti in 0..=30 {
            let (g, theta) = (0.5 + 0.1 * f64::from(gi), 0.05 * f64::from(ti));
            let (s, c) = theta.sin_cos();
            let radius = ((1.0 + g * k * c).powi(2) + (g * k * s).powi(2)).sqrt();
            let gain = nalgebra::Matrix2::new(c, -s, s, c) * (g * k);
            let armse = armse_by_horizon(
                &skill,
                &Policy::linear(skill.centre(), gain),
                &study.rewards.starts,
            )[399];
            if radius > 1.0 + 1e-9 {
                unstable += 1;
                smallest = smallest.min(armse);
            } else if radius < 0.9 {
                assert!(armse < 10.0, "stable g {g} θ {theta}: {armse}");
            }
        }
    }
    println!(
        "{unstable} unstable of 961; the smallest ARMSE at T = 400 among them: {smallest:.1} mm"
    );
    assert!(unstable > 100 && smallest > 15.0, "{unstable} {smallest}");
}

#[test]
fn with_test_pairs_from_design_no_slider_scale_fails() {
    // `rewardlab design` picks the S1 test pairs that amplify reward errors least; the same
    // sweep as above then never fails (docs/learner.md, machine teaching for the pairs).
    let dir = common::Temp::new();
    let file = dir.join("designed.json");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["design", "--skill", "S1", "--protocol-out"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut protocol = Protocol::load(file.to_str().unwrap()).unwrap();
    protocol.file.learner = RewardLearner::Lspi;
    let worst = (0..=50)
        .map(|i| {
            let scale = 0.5 + 0.01 * f64::from(i);
            taught(
                &protocol,
                Belief {
                    scale,
                    ..Belief::IDEAL
                },
                &["P9"],
            )[0]
        })
        .fold(0.0, f64::max);
    println!("designed S1 test pairs: the worst of 51 scales keeps {worst:.2} mm at T = 400");
    assert!(worst < 5.0, "{worst}");
}
