//! The learner and metrics against independent derivations: the LQR gain (closed form), the
//! cases computed by an independent numpy implementation, and hand-built degenerate sets.

use nalgebra::Vector2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rewardlab::eval;
use rewardlab::math::{self, Pair, SkillParams, State};
use serde_json::Value;

/// P1-style pairs: `r_i, δr_i ~ U[−35, 35]`, rewarded ideally.
fn random_pairs(skill: &math::Skill, rng: &mut ChaCha8Rng, n: usize) -> Vec<Pair> {
    (0..n)
        .map(|_| {
            let mut draw =
                || Vector2::new(rng.random_range(-35.0..35.0), rng.random_range(-35.0..35.0));
            let (state, action) = (draw(), draw());
            Pair {
                state,
                action,
                reward: skill.reward(state, action),
            }
        })
        .collect()
}

/// The closed-form gain of S1 at discount γ: `p = ((2γ−1) + √((1−2γ)² + 4γ)) / 2γ` (in units
/// of β), `k = −γp / (1 + γp)` — derived by hand from the scalar Riccati equation.
fn s1_gain(gamma: f64) -> f64 {
    let p =
        ((2.0 * gamma - 1.0) + ((1.0 - 2.0 * gamma).powi(2) + 4.0 * gamma).sqrt()) / (2.0 * gamma);
    -gamma * p / (1.0 + gamma * p)
}

#[test]
fn ideal_gain_matches_the_hand_derived_closed_form() {
    for gamma in [0.5, 0.8, 0.9, 0.95] {
        let skill = SkillParams::Point {
            target: [0.0, 0.0],
            beta: 0.01,
            gamma,
        }
        .validate()
        .unwrap();
        let k = math::ideal_gain(&skill);
        assert!((k[(0, 0)] - s1_gain(gamma)).abs() < 1e-12, "γ = {gamma}");
        assert!((k[(1, 1)] - s1_gain(gamma)).abs() < 1e-12);
    }
    assert!((s1_gain(0.9) + 0.588403).abs() < 1e-6, "the spec's figure");
}

#[test]
fn lspi_from_ideal_rewards_recovers_the_lqr_gain_on_random_pairs() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    for gamma in [0.5, 0.8, 0.9] {
        for base in [SkillParams::S1, SkillParams::S2] {
            let params = match base {
                SkillParams::Point { target, beta, .. } => SkillParams::Point {
                    target,
                    beta,
                    gamma,
                },
                SkillParams::Line {
                    alpha,
                    d,
                    beta,
                    epsilon,
                    ..
                } => SkillParams::Line {
                    alpha,
                    d,
                    beta,
                    epsilon,
                    gamma,
                },
            };
            let skill = params.validate().unwrap();
            for _ in 0..20 {
                let pairs = random_pairs(&skill, &mut rng, 8);
                let learnt = math::learn(&skill, &pairs);
                assert_eq!(learnt.rank, 8);
                assert!(learnt.converged());
                let gain = learnt
                    .policy
                    .gain()
                    .expect("ideal rewards give a concave Q");
                let ideal = math::ideal_gain(&skill);
                assert!(
                    (gain - ideal).abs().max() < 1e-9,
                    "{params:?}: {gain} vs {ideal}"
                );
            }
        }
    }
}

#[test]
fn one_state_eight_directions_is_rank_deficient_but_finite() {
    let skill = SkillParams::S1.validate().unwrap();
    let state = State::new(50.0, 0.0);
    let pairs: Vec<Pair> = (0..8)
        .map(|k| {
            let a = k as f64 * std::f64::consts::FRAC_PI_4;
            let action = Vector2::new(a.cos(), a.sin()) * 25.0;
            Pair {
                state,
                action,
                reward: skill.reward(state, action),
            }
        })
        .collect();
    // Hand count: with r fixed, ψ spans u1², u2², u1, u2 (r2 = 0 kills two features, r1² is a
    // constant absorbed with the others) → rank 4 of 8.
    let learnt = math::learn(&skill, &pairs);
    assert_eq!(learnt.rank, 4);
    assert!(learnt.omega.iter().all(|w| w.is_finite()));
    // All ideal rewards are equal: 0.01·(2500 + 625) = 31.25 (direction does not matter).
    for p in &pairs {
        assert!((p.reward + 31.25).abs() < 1e-9);
    }
}

#[test]
fn rewarding_bigger_actions_gives_a_non_concave_q_and_a_saturated_policy() {
    let skill = SkillParams::S1.validate().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut pairs = random_pairs(&skill, &mut rng, 8);
    for p in &mut pairs {
        // The misconception "big moves are good": reward grows with the action's size.
        p.reward = 0.05 * p.action.norm_squared() - 0.01 * p.state.norm_squared();
    }
    let learnt = math::learn(&skill, &pairs);
    assert!(!learnt.policy.concave());
    assert_eq!(learnt.policy.gain(), None);
    let u = learnt.policy.act(State::new(30.0, -20.0));
    let saturated: Vec<usize> = (0..2)
        .filter(|&i| matches!(learnt.policy.axes()[i], math::AxisRule::Saturated(_)))
        .collect();
    assert!(!saturated.is_empty());
    for i in saturated {
        assert!(u[i].abs() == 50.0 || u[i] == 0.0, "axis {i} saturated: {u}");
    }
}

#[test]
fn ideal_policy_scores_zero_armse_and_zero_regret() {
    let skill = SkillParams::S2.validate().unwrap();
    let ideal = math::Policy::linear(skill.centre(), math::ideal_gain(&skill));
    let starts = [State::new(60.0, 10.0), State::new(-70.0, 70.0)];
    let m = math::evaluate(&skill, &[], &ideal, &starts);
    assert_eq!(m.scores.armse, 0.0);
    assert_eq!(m.scores.regret, 0.0);
}

fn close(got: f64, want: f64, what: &str, note: &str) {
    let tol = 1e-9 * want.abs().max(1.0);
    assert!(
        (got - want).abs() <= tol,
        "{note}: {what} = {got}, expected {want}"
    );
}

#[test]
fn eval_agrees_with_the_independent_implementation() {
    let text = include_str!("data/eval_examples.jsonl");
    for line in text.lines() {
        let case: Value = serde_json::from_str(line).unwrap();
        let note = case["note"].as_str().unwrap();
        let want = &case["expected"];
        let data = eval::parse(&case["input"].to_string()).unwrap();
        let got = eval::evaluate(&data);
        let iters = want["iterations"].as_u64().unwrap() as i64;
        assert!(
            (got.iterations as i64 - iters).abs() <= 1,
            "{note}: iterations"
        );
        assert_eq!(
            got.converged,
            want["converged"].as_bool().unwrap(),
            "{note}"
        );
        assert_eq!(got.rank as u64, want["rank"].as_u64().unwrap(), "{note}");
        for key in ["ade", "armse", "atr", "atr_ideal"] {
            let g = serde_json::to_value(&got).unwrap()[key].as_f64().unwrap();
            close(g, want[key].as_f64().unwrap(), key, note);
        }
        let omega: Vec<f64> = serde_json::from_value(want["omega"].clone()).unwrap();
        let norm = omega.iter().map(|w| w * w).sum::<f64>().sqrt();
        let diff = omega
            .iter()
            .zip(got.omega)
            .map(|(w, g)| (w - g).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(diff <= 1e-9 * norm, "{note}: omega off by {diff}");
        if let Some(ideal) = want.get("ideal_rewards") {
            let ideal: Vec<f64> = serde_json::from_value(ideal.clone()).unwrap();
            for (g, w) in got.ideal_rewards.iter().zip(&ideal) {
                close(*g, *w, "ideal reward", note);
            }
        }
        if let Some(k) = want.get("ideal_gain") {
            let k: [[f64; 2]; 2] = serde_json::from_value(k.clone()).unwrap();
            let got = got.ideal_gain.iter().flatten();
            for (g, w) in got.zip(k.iter().flatten()) {
                assert!((g - w).abs() < 1e-12, "{note}: ideal gain");
            }
        }
    }
}
