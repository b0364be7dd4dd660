//! `rewardlab eval` as a user runs it: JSON Lines in, JSON Lines out, bad lines refused by line
//! and field with exit status 2 while the good lines around them are still evaluated.

mod common;

use std::process::Command;

use common::eval_stdin;

const GOOD: &str =
    r#"{"skill": "S1", "pairs": [{"state": [10, -20], "action": [-5, 8]}], "starts": [[30, 30]]}"#;

fn refused(bad: &str, wants: &[&str]) {
    let input = format!("{GOOD}\n{bad}\n{GOOD}\n");
    let out = eval_stdin(&input);
    assert_eq!(out.status.code(), Some(2), "{bad}");
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(
        stdout.lines().count(),
        2,
        "the good lines are evaluated: {bad}"
    );
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "one line of error: {stderr}");
    assert!(stderr.contains("line 2"), "names the line: {stderr}");
    for w in wants {
        assert!(stderr.contains(w), "{stderr} should mention {w}");
    }
}

#[test]
fn good_input_gives_every_documented_key() {
    let out = eval_stdin(GOOD);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in [
        "omega",
        "iterations",
        "converged",
        "rank",
        "concave",
        "gain",
        "ideal_gain",
        "ideal_rewards",
        "ade",
        "armse",
        "atr",
        "atr_ideal",
        "regret",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // The omitted reward is the ideal one: 0.01 · (100 + 400 + 25 + 64) = 5.89, so ADE = 0.
    assert!((v["ideal_rewards"][0].as_f64().unwrap() + 5.89).abs() < 1e-12);
    assert_eq!(v["ade"].as_f64().unwrap(), 0.0);
}

#[test]
fn a_pretty_printed_single_object_is_one_dataset() {
    let input = "{\n  \"skill\": {\"kind\": \"line\", \"alpha\": 3.141592653589793},\n  \"pairs\": [{\"state\": [1, 2], \"action\": [3, 4], \"reward\": -1}]\n}\n";
    let out = eval_stdin(input);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(String::from_utf8(out.stdout).unwrap().lines().count(), 1);
}

#[test]
fn malformed_json_is_refused() {
    refused(r#"{"skill": "S1", "pairs": [{"state": [1, 2]"#, &["EOF"]);
}

#[test]
fn a_missing_field_is_refused() {
    refused(r#"{"skill": "S1"}"#, &["missing field `pairs`"]);
    refused(
        r#"{"skill": "S1", "pairs": [{"state": [1, 2]}]}"#,
        &["pairs[0]", "action"],
    );
}

#[test]
fn an_unknown_field_is_refused() {
    refused(
        r#"{"skill": "S1", "pairs": [{"state": [1, 2], "action": [3, 4], "rewrd": 1}]}"#,
        &["pairs[0].rewrd", "unknown field"],
    );
    refused(
        r#"{"skill": "S1", "pairs": [{"state": [1, 2], "action": [3, 4]}], "x": 1}"#,
        &["`x`"],
    );
}

#[test]
fn a_number_that_is_not_finite_is_refused() {
    refused(
        r#"{"skill": "S1", "pairs": [{"state": [1, 2], "action": [3, 4], "reward": 1e999}]}"#,
        &["pairs[0].reward"],
    );
    refused(
        r#"{"skill": "S1", "pairs": [{"state": [NaN, 2], "action": [3, 4]}]}"#,
        &["pairs[0].state"],
    );
}

#[test]
fn a_state_outside_the_workspace_is_refused() {
    refused(
        r#"{"skill": "S1", "pairs": [{"state": [1, 2], "action": [3, 4]}, {"state": [70.5, 0], "action": [0, 0]}]}"#,
        &["pairs[1].state", "workspace", "70"],
    );
    refused(
        r#"{"skill": "S1", "pairs": [{"state": [1, 2], "action": [3, 4]}], "starts": [[0, -71]]}"#,
        &["starts[0]", "workspace"],
    );
}

#[test]
fn an_action_outside_the_admissible_box_is_refused() {
    refused(
        r#"{"skill": "S1", "pairs": [{"state": [1, 2], "action": [-50.01, 4]}]}"#,
        &["pairs[0].action", "admissible", "50"],
    );
}

#[test]
fn no_pairs_is_refused() {
    refused(
        r#"{"skill": "S1", "pairs": []}"#,
        &["`pairs`", "at least one pair"],
    );
}

#[test]
fn an_unknown_skill_is_refused() {
    refused(
        r#"{"skill": "S7", "pairs": [{"state": [1, 2], "action": [3, 4]}]}"#,
        &["`skill`", "S7"],
    );
    refused(
        r#"{"skill": {"kind": "circle"}, "pairs": [{"state": [1, 2], "action": [3, 4]}]}"#,
        &["skill.kind", "circle"],
    );
    refused(
        r#"{"skill": {"kind": "point", "gamma": 1}, "pairs": [{"state": [1, 2], "action": [3, 4]}]}"#,
        &["`skill`", "gamma"],
    );
}

#[test]
fn a_json_value_that_is_not_an_object_is_refused() {
    refused("[1, 2]", &["JSON object"]);
}

#[test]
fn a_missing_file_is_a_clear_error() {
    let out = Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["eval", "/nonexistent/input.jsonl"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(out.stdout.is_empty());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(stderr.contains("/nonexistent/input.jsonl"), "{stderr}");
}
