//! The teacher model's fit against rewards made from known weights.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use super::*;
use crate::math::SkillParams;

fn make(
    skill: &Skill,
    states: &[(State, Action)],
    w: [f64; 4],
    noise: f64,
    seed: u64,
) -> Vec<Rated> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let normal = Normal::new(0.0, noise.max(1e-300)).unwrap();
    states
        .iter()
        .map(|&(x, u)| {
            let r = row(skill, x, u);
            let clean: f64 = (0..4).map(|j| w[j] * r[j]).sum();
            let e = if noise > 0.0 {
                normal.sample(&mut rng)
            } else {
                0.0
            };
            Rated {
                state: x,
                action: u,
                reward: clean + e,
            }
        })
        .collect()
}

fn random_pairs(n: usize, seed: u64) -> Vec<(State, Action)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let mut c = || rng.random_range(-35.0..35.0);
            (State::new(c(), c()), Action::new(c(), c()))
        })
        .collect()
}

#[test]
fn known_weights_are_recovered_exactly_without_noise() {
    let skill = SkillParams::S1.validate().unwrap();
    let w = [1.7, 0.3, 0.8, 12.0];
    let f = fit(&skill, &make(&skill, &random_pairs(8, 1), w, 0.0, 0));
    assert_eq!(f.rank, 4);
    for j in 0..4 {
        assert!(
            (f.weights[j].unwrap() - w[j]).abs() < 1e-8,
            "{}: {:?}",
            WEIGHTS[j],
            f.weights
        );
    }
    assert!(f.residual_sd.unwrap() < 1e-8);
    assert!((f.r2.unwrap() - 1.0).abs() < 1e-12);
}

#[test]
fn with_noise_the_weights_fall_within_their_standard_errors() {
    let skill = SkillParams::S2.validate().unwrap();
    let w = [0.9, 0.5, 1.2, -4.0];
    let mut inside = 0;
    let trials = 200;
    for seed in 0..trials {
        let f = fit(
            &skill,
            &make(&skill, &random_pairs(8, 100 + seed), w, 3.0, seed),
        );
        inside += (0..4)
            .filter(|&j| (f.weights[j].unwrap() - w[j]).abs() <= 2.0 * f.se[j].unwrap())
            .count();
    }
    // With 4 residual degrees of freedom a ±2 s.e. interval holds the truth about 88 % of the
    // time (Student's t, 4 d.f.: P(|t| ≤ 2) = 0.884).
    let share = inside as f64 / (4 * trials) as f64;
    assert!((0.83..=0.94).contains(&share), "{share}");
}

#[test]
fn one_state_one_move_size_cannot_tell_distance_size_and_offset_apart() {
    // The default protocol's P4: one state (40, 0), moves of 25 in 8 directions.
    let skill = SkillParams::S1.validate().unwrap();
    let p4: Vec<(State, Action)> = (0..8)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 8.0;
            (State::new(40.0, 0.0), Action::new(a.cos(), a.sin()) * 25.0)
        })
        .collect();
    let pairs = make(&skill, &p4, [1.0, 1.0, 2.0, 0.0], 0.0, 0);
    let f = fit(&skill, &pairs);
    assert_eq!(f.identified, ["w_p"], "only the progress term varies");
    assert_eq!(f.weights[0], None);
    assert_eq!(f.weights[1], None);
    assert_eq!(f.weights[3], None);
    assert!((f.weights[2].unwrap() - 2.0).abs() < 1e-9);
    assert!(
        f.confounded
            .iter()
            .any(|g| g.contains(&"w_s") && g.contains(&"b")),
        "{:?}",
        f.confounded
    );
}

#[test]
fn readings_name_the_largest_departure_in_plain_words() {
    let skill = SkillParams::S1.validate().unwrap();
    let pairs = make(&skill, &random_pairs(8, 3), [1.0, 1.0, 2.5, 0.0], 0.0, 0);
    assert!(summary(&skill, &pairs, &fit(&skill, &pairs)).contains("toward the target"));
    let pairs = make(&skill, &random_pairs(8, 4), [1.0, 0.1, 0.0, 0.0], 0.0, 0);
    assert!(summary(&skill, &pairs, &fit(&skill, &pairs)).contains("big moves too little"));
    let pairs = make(&skill, &random_pairs(8, 5), [1.0, 1.0, 0.0, 20.0], 0.0, 0);
    assert_eq!(
        summary(&skill, &pairs, &fit(&skill, &pairs)),
        "rewards are shifted upward by about 20"
    );
    let pairs = make(&skill, &random_pairs(8, 6), [1.0, 1.0, 0.0, 0.0], 9.0, 6);
    assert!(summary(&skill, &pairs, &fit(&skill, &pairs)).starts_with("inconsistent"));
    let pairs = make(&skill, &random_pairs(8, 7), [1.0, 1.0, 0.0, 0.0], 0.0, 0);
    assert_eq!(
        summary(&skill, &pairs, &fit(&skill, &pairs)),
        "rewards close to the ideal"
    );
}

#[test]
fn a_fit_that_is_not_finite_is_never_read_as_praise() {
    let skill = SkillParams::S1.validate().unwrap();
    let mut pairs = make(&skill, &random_pairs(8, 9), [1.0, 1.0, 0.0, 0.0], 0.0, 0);
    for p in &mut pairs {
        p.reward = 1e308;
    }
    let f = fit(&skill, &pairs);
    let text = summary(&skill, &pairs, &f);
    assert!(!text.contains("close to the ideal"), "{text}");
    assert!(text.contains("could not be fitted"), "{text}");
}
