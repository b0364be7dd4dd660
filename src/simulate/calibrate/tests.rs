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
    }
}

#[test]
fn cohorts_that_match_every_target_score_zero() {
    let f = vec![figures(-50.0, 0.01, 0.4, Some(100)); 3];
    assert_eq!(loss(&targets(), &f), 0.0);
}

#[test]
fn each_miss_adds_its_squared_distance() {
    // No change where −50 % is wanted: (50/50)² = 1; never significant where it should be:
    // 1² = 1; the control significant in every cohort: 1; no crossover where t = 100:
    // (log₂(401/100))² = (1.388791/0.693147)² = 4.014421.
    let f = vec![figures(0.0, 0.5, 0.01, None); 2];
    assert!((loss(&targets(), &f) - 7.014421).abs() < 1e-6);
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
    assert!(r.crossovers[0].matched);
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
