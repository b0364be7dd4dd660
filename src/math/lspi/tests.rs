use super::*;

#[test]
fn greedy_policy_of_a_concave_q_is_the_stationary_point() {
    // Q = −u1² − u2² + 2 r1 u1 + 4 r2 u2 → u1 = r1, u2 = 2 r2.
    let omega = Omega::from([0.0, 0.0, -1.0, -1.0, 2.0, 0.0, 0.0, 4.0]);
    let p = Policy::greedy(Vector2::zeros(), &omega);
    assert_eq!(p.act(Vector2::new(3.0, -1.0)), Vector2::new(3.0, -2.0));
    assert!(p.concave());
}

#[test]
fn non_concave_axis_saturates_at_the_box_edge_with_sign_zero_at_zero() {
    let omega = Omega::from([0.0, 0.0, 0.5, -1.0, 2.0, 0.0, 0.0, 0.0]);
    let p = Policy::greedy(Vector2::zeros(), &omega);
    assert!(!p.concave());
    assert_eq!(p.gain(), None);
    assert_eq!(p.act(Vector2::new(3.0, 7.0)).x, 50.0);
    assert_eq!(p.act(Vector2::new(-3.0, 7.0)).x, -50.0);
    assert_eq!(p.act(Vector2::new(0.0, 7.0)).x, 0.0);
}

#[test]
fn the_well_conditioned_shortcut_agrees_with_the_svd() {
    let a = SMatrix::<f64, 8, 8>::from_fn(|i, j| {
        ((i * 7 + j * 3) % 11) as f64 + if i == j { 5.0 } else { 0.0 }
    });
    let b = Features::from_fn(|i, _| i as f64 - 3.5);
    let (fast, rank) = pseudo_solve(a, &b);
    let (slow, svd_rank) = svd_solve(a, &b);
    assert_eq!((rank, svd_rank), (8, 8));
    assert!((fast - slow).norm() <= 1e-12 * slow.norm());
}

#[test]
fn skipping_a_cycle_gives_exactly_what_iterating_to_the_cap_gives() {
    use rand::{Rng, SeedableRng};
    let skill = crate::math::SkillParams::S1.validate().unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut skipped = 0;
    for _ in 0..300 {
        let pairs: Vec<Pair> = (0..8)
            .map(|_| {
                let mut c = || rng.random_range(-35.0..35.0);
                let (state, action) = (Vector2::new(c(), c()), Vector2::new(c(), c()));
                let reward = skill.reward(state, action) + rng.random_range(-8.0..8.0);
                Pair {
                    state,
                    action,
                    reward,
                }
            })
            .collect();
        let fast = learn_with(&skill, &pairs, true, None);
        let full = learn_with(&skill, &pairs, false, None);
        assert_eq!(fast, full);
        skipped += usize::from(!fast.converged());
    }
    assert!(
        skipped > 10,
        "the noisy sets must exercise the cycle path ({skipped})"
    );
}

#[test]
fn overflowing_features_learn_nothing_at_once_instead_of_hanging() {
    // ψ of a state of 1e200 overflows to ∞: the SVD would iterate forever on it.
    let skill = crate::math::SkillParams::S1.validate().unwrap();
    let huge = Pair {
        state: Vector2::new(1e200, 0.0),
        action: Vector2::new(1.0, 0.0),
        reward: -1.0,
    };
    let r = learn(&skill, &[huge]);
    assert_eq!(r.rank, 0);
    assert_eq!(r.omega, Omega::zeros());
    // Finite but enormous entries are scaled before the decomposition.
    let mut a = SMatrix::<f64, 8, 8>::identity() * 1e300;
    a[(0, 1)] = 3e299;
    let b = Features::from_element(1e300);
    let (omega, rank) = svd_solve(a, &b);
    assert_eq!(rank, 8);
    assert!(omega.iter().all(|v| v.is_finite()), "{omega:?}");
}

#[test]
fn pseudo_solve_reports_rank_of_a_deficient_matrix() {
    let mut a = SMatrix::<f64, 8, 8>::zeros();
    a[(0, 0)] = 2.0;
    a[(1, 1)] = 1e-12; // below 1e−10 · σ_max: treated as zero
    let b = Features::from([4.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let (omega, rank) = pseudo_solve(a, &b);
    assert_eq!(rank, 1);
    assert!((omega[0] - 2.0).abs() < 1e-12 && omega[1] == 0.0);
}
