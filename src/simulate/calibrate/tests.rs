use super::*;
use targets::{ChangeTarget, CrossoverTarget, TestName};

fn targets() -> Targets {
    Targets {
        name: "t".into(),
        description: String::new(),
        per_group: 10,
        alpha: 0.05,
        changes: vec![
            ChangeTarget {
                group: "target".into(),
                comparison: "h1".into(),
                metric: "armse".into(),
                test: TestName::Wilcoxon,
                change_pct: Some(-50.0),
                significant: true,
                p: None,
            },
            ChangeTarget {
                group: "control".into(),
                comparison: "h1".into(),
                metric: "armse".into(),
                test: TestName::Wilcoxon,
                change_pct: None,
                significant: false,
                p: None,
            },
        ],
        crossovers: vec![CrossoverTarget {
            skill: "S1".into(),
            t: 100,
        }],
    }
}

fn figures(change: f64, p: f64, control_p: f64, t: Option<usize>) -> CohortFigures {
    CohortFigures {
        changes: vec![(Some(change), Some(p)), (Some(3.0), Some(control_p))],
        crossovers: vec![t],
        horizons: vec![None],
    }
}

#[test]
fn cohorts_that_match_every_target_score_zero() {
    let f = vec![figures(-50.0, 0.01, 0.4, Some(100)); 3];
    assert_eq!(loss(&targets(), &f), 0.0);
}

#[test]
fn each_miss_adds_its_squared_distance() {
    // No change where −50 % is wanted: (50/30)² = 25/9, in units of twice the 15-point band;
    // never significant where it should be: 1² = 1; the control significant in every cohort:
    // 1; no crossover where t = 100: never counts as 1,600, (log₂(1600/100))² = 4² = 16, and
    // no cohort within a factor of 2: 1² = 1.
    let f = vec![figures(0.0, 0.5, 0.01, None); 2];
    assert!((loss(&targets(), &f) - (25.0 / 9.0 + 19.0)).abs() < 1e-9);
    // Half the cohorts significant: 0.5² = 0.25 each for the two tests.
    let half = vec![
        figures(-50.0, 0.01, 0.01, Some(100)),
        figures(-50.0, 0.5, 0.5, Some(100)),
    ];
    assert!((loss(&targets(), &half) - 0.5).abs() < 1e-12);
}

#[test]
fn the_report_matches_direction_and_significance_and_crossings_within_a_factor_of_two() {
    let t = targets();
    let r = report::Report::new(&t, &vec![figures(-10.0, 0.01, 0.4, Some(190)); 4]);
    // −10 % goes the way of −50 %, and is significant: matched, though far smaller.
    assert!(r.changes[0].matched && r.changes[1].matched, "{r:?}");
    assert_eq!(r.changes[0].change_pct, Some([-10.0; 3]));
    // 40 points from the target's −50 %: outside the 15-point band; the control gives none.
    assert_eq!(
        (r.changes[0].within_band, r.changes[1].within_band),
        (Some(false), None)
    );
    assert!(r.crossovers[0].matched);
    assert_eq!(r.crossovers[0].share_within_factor_2, 1.0);
    let near = report::Report::new(&t, &vec![figures(-36.0, 0.01, 0.4, Some(50)); 4]);
    // 14 points off is inside the band; t = 50 is exactly half of 100, still within ×2.
    assert_eq!(near.changes[0].within_band, Some(true));
    assert!(near.crossovers[0].matched);
    // Most cohorts, not the median alone: two of four within ×2 is not most.
    let split = [Some(100), Some(100), Some(300), None].map(|t| figures(-50.0, 0.01, 0.4, t));
    let r = report::Report::new(&t, &split);
    assert_eq!(r.crossovers[0].share_within_factor_2, 0.5);
    assert!(!r.crossovers[0].matched);
    let r = report::Report::new(&t, &vec![figures(5.0, 0.01, 0.01, Some(201)); 4]);
    assert!(!r.changes[0].matched && !r.changes[1].matched && !r.crossovers[0].matched);
    assert_eq!(r.unmatched().len(), 3);
}

#[test]
fn the_reward_curve_is_lower_from_its_first_horizon_or_from_the_crossing() {
    assert_eq!(rewards_lower_from(&[1.0, 1.0], &[2.0, 0.5]), Some(1));
    assert_eq!(
        rewards_lower_from(&[3.0, 2.0, 1.0], &[1.0, 1.5, 2.0]),
        Some(3)
    );
    assert_eq!(rewards_lower_from(&[3.0, 3.0], &[1.0, 1.0]), None);
}
