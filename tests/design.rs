//! Machine teaching for the pairs: the amplification S against a direct computation, singular
//! sets, designed sets against random ones, and the designed protocol in a simulated study.

use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rewardlab::math::{Action, SkillParams, State, ideal_gain};
use rewardlab::math::{Effort, Objective, amplification, design_search};
use rewardlab::simulate::simulate_cohort;
use rewardlab::simulate::{Population, Range};
use rewardlab::study::Protocol;

fn psi(r: State, u: Action) -> [f64; 8] {
    [
        r.x * r.x,
        r.y * r.y,
        u.x * u.x,
        u.y * u.y,
        r.x * u.x,
        r.x * u.y,
        r.y * u.x,
        r.y * u.y,
    ]
}

/// S computed directly: dense matrices, A* = Ψᵀ(Ψ − γΨ'), S = ‖A*⁻¹Ψᵀ‖²_F.
fn direct_s(params: SkillParams, pairs: &[(State, Action)]) -> f64 {
    let skill = params.validate().unwrap();
    let (k, c, g) = (ideal_gain(&skill), skill.centre(), skill.gamma());
    let n = pairs.len();
    let big_psi = DMatrix::from_fn(n, 8, |i, j| psi(pairs[i].0 - c, pairs[i].1)[j]);
    let next = DMatrix::from_fn(n, 8, |i, j| {
        let r = pairs[i].0 + pairs[i].1 - c;
        psi(r, k * r)[j]
    });
    let a = big_psi.transpose() * (&big_psi - next * g);
    let m = a.try_inverse().unwrap() * big_psi.transpose();
    m.norm_squared()
}

fn random_set(rng: &mut ChaCha8Rng) -> Vec<(State, Action)> {
    (0..8)
        .map(|_| {
            let mut c = || rng.random_range(-35.0..35.0);
            (State::new(c(), c()), Action::new(c(), c()))
        })
        .collect()
}

#[test]
fn s_equals_a_direct_computation_on_fixed_sets() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for params in [SkillParams::S1, SkillParams::S2] {
        for _ in 0..5 {
            let set = random_set(&mut rng);
            let (s, _) = amplification(&params.validate().unwrap(), &set);
            let d = direct_s(params, &set);
            assert!((s - d).abs() <= 1e-8 * d, "{s} vs {d}");
        }
    }
}

#[test]
fn one_state_in_eight_directions_has_infinite_amplification() {
    let skill = SkillParams::S1.validate().unwrap();
    let p4: Vec<(State, Action)> = (0..8)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 8.0;
            (State::new(40.0, 0.0), Action::new(a.cos(), a.sin()) * 25.0)
        })
        .collect();
    assert_eq!(amplification(&skill, &p4), (f64::INFINITY, f64::INFINITY));
}

#[test]
fn a_designed_set_beats_the_5th_percentile_of_random_sets_on_both_skills() {
    for params in [SkillParams::S1, SkillParams::S2] {
        let skill = params.validate().unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let h = 70.0;
        let effort = Effort {
            restarts: 100,
            refine: 3,
            steps: 2000,
        };
        let designed = design_search(
            &skill,
            8,
            Objective::Omega,
            &[-h, h, -h, h],
            -100.0,
            &mut rng,
            effort,
        )
        .unwrap();
        let mut random: Vec<f64> = (0..1000)
            .map(|_| amplification(&skill, &random_set(&mut rng)).0)
            .collect();
        random.sort_by(f64::total_cmp);
        assert!(
            designed.s < random[50],
            "{params:?}: {} vs 5th percentile {}",
            designed.s,
            random[50]
        );
        for (x, u) in &designed.pairs {
            assert!(x.iter().chain((x + u).iter()).all(|v| v.abs() <= 70.0));
            assert!(u.iter().all(|v| v.abs() <= 50.0));
            assert!(
                skill.reward(*x, *u) >= -100.0,
                "a reward the slider can give"
            );
        }
    }
}

#[test]
fn the_designed_protocol_lowers_armse_at_equal_teacher_noise() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().to_path_buf();
    let protocol_file = dir.join("designed.json");
    let json_file = dir.join("design.json");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args([
            "design",
            "--skill",
            "S1",
            "--seed",
            "3",
            "--json",
            json_file.to_str().unwrap(),
            "--protocol-out",
            protocol_file.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_file).unwrap()).unwrap();
    for key in ["skill", "objective", "pairs", "S", "S_K", "random", "noise"] {
        assert!(report.get(key).is_some(), "{key}");
    }
    assert_eq!(report["pairs"].as_array().unwrap().len(), 8);
    assert!(report["S"].as_f64().unwrap() < report["random"]["S_p05"].as_f64().unwrap());
    // The protocol is accepted as it is, and repeats the designed pairs in P9.
    let designed = Protocol::load(protocol_file.to_str().unwrap()).unwrap();
    assert_eq!(designed.phases[8].pairs, designed.phases[0].pairs);
    // Teachers who know the reward but add noise (σ 2–5, keys' resolution 1).
    let noisy = Population {
        w_s: Range { min: 1.0, max: 1.0 },
        w_a: Range { min: 1.0, max: 1.0 },
        w_p: Range { min: 0.0, max: 0.0 },
        b: Range { min: 0.0, max: 0.0 },
        noise: Range { min: 2.0, max: 5.0 },
        ..Population::default()
    };
    let mean_p1_armse = |p: &Protocol| {
        let records = simulate_cohort(p, noisy, 10, 21);
        records
            .iter()
            .map(|r| r.phases[0].result.as_ref().unwrap().scores.armse)
            .sum::<f64>()
            / records.len() as f64
    };
    let (with_design, with_random) = (
        mean_p1_armse(&designed),
        mean_p1_armse(&Protocol::default_protocol()),
    );
    assert!(
        with_design < with_random / 2.0,
        "{with_design} vs {with_random}"
    );
    // simulate and analyze take the file too.
    let sessions = dir.join("sessions");
    for args in [
        vec![
            "simulate",
            "--per-group",
            "2",
            "--protocol",
            protocol_file.to_str().unwrap(),
            "--out",
            sessions.to_str().unwrap(),
        ],
        vec![
            "analyze",
            sessions.to_str().unwrap(),
            "--protocol",
            protocol_file.to_str().unwrap(),
            "--plain",
        ],
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
            .args(&args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn bad_arguments_are_refused() {
    for args in [
        ["design", "--states", "10,5,0,1"],
        ["design", "--skill", "S7"],
        ["design", "--pairs", "3"],
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
            .args(args)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?}");
    }
}

#[test]
fn a_box_where_no_pair_fits_is_refused_in_bounded_time() {
    // beta = 1: every state of (60..70)² costs far more than the slider's −100.
    let skill = rewardlab::math::SkillParams::Point {
        target: [0.0, 0.0],
        beta: 1.0,
        gamma: 0.9,
    }
    .validate()
    .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let e = design_search(
        &skill,
        8,
        Objective::Omega,
        &[60.0, 70.0, 60.0, 70.0],
        -100.0,
        &mut rng,
        Effort::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("no pair fits"), "{e}");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args([
            "design",
            "--skill",
            r#"{"kind":"point","beta":1}"#,
            "--states",
            "60,70,60,70",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("widen --states"));
}
