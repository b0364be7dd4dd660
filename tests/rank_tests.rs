//! The rank tests against scipy's answers (tests/data: the shared cases and edge cases).

use rewardlab::analysis::{mann_whitney_u, wilcoxon};
use serde_json::Value;

/// Every case of `file`: the statistic, and p within 1e-12 of scipy's (relative), exactly 0
/// where scipy's is.
fn check(file: &str) {
    let data: Value = serde_json::from_str(file).unwrap();
    let mut n = 0;
    for case in data["cases"].as_array().unwrap() {
        let x: Vec<f64> = serde_json::from_value(case["x"].clone()).unwrap();
        let y: Vec<f64> = serde_json::from_value(case["y"].clone()).unwrap();
        let note = case["note"].as_str().unwrap();
        let got = match case["test"].as_str().unwrap() {
            "wilcoxon" => wilcoxon(&x, &y),
            _ => mann_whitney_u(&x, &y),
        }
        .unwrap();
        match case["statistic"].as_f64() {
            Some(s) => assert!(
                (got.statistic - s).abs() < 1e-9,
                "{note}: statistic {} vs {s}",
                got.statistic
            ),
            None => assert!(got.statistic.is_nan(), "{note}"),
        }
        match case["p"].as_f64() {
            Some(0.0) => assert_eq!(got.p, 0.0, "{note}: p {} where scipy's is 0", got.p),
            Some(p) => assert!(
                (got.p - p).abs() <= 1e-12 * p,
                "{note}: p {} vs {p} ({:?})",
                got.p,
                got.method
            ),
            None => assert!(got.p.is_nan(), "{note}: p {}", got.p),
        }
        n += 1;
    }
    assert!(n > 5);
}

#[test]
fn the_shared_cases_match_scipy() {
    check(include_str!("data/rank_tests.json"));
}

#[test]
fn edge_cases_match_scipy() {
    check(include_str!("data/rank_edge_cases.json"));
}

#[test]
fn tail_p_values_keep_their_digits_down_to_1e_300() {
    // As far in the tail as p goes (n = 160 pairs all one way: 5e-28; two samples wholly apart:
    // down to 4e-230, and 0 where the true p is below the smallest double), to 1e-12 relative.
    check(include_str!("data/rank_tails.json"));
}

#[test]
fn unequal_or_empty_samples_are_refused() {
    assert!(wilcoxon(&[1.0, 2.0], &[1.0]).is_none());
    assert!(wilcoxon(&[], &[]).is_none());
    assert!(mann_whitney_u(&[], &[1.0]).is_none());
}
