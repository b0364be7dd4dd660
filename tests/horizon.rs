//! The rewards-vs-actions comparison of Fig. 7 from simulated cohorts of both kinds in one
//! folder: the curves, their JSON, the SVG, and a crossover.

mod common;

use std::process::Command;

fn rewardlab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn cohorts_of_both_kinds_give_horizon_curves_with_a_crossover() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().to_path_buf();
    // Reward teachers who know the reward exactly but penalise moves half as much (an eager,
    // exactly learnt policy), against demonstrators who show nearly the ideal move with 1–2 mm
    // of noise. Along S2's line the noise teaches the robot a drift the ideal policy does not
    // have: demonstrations win at short horizons, rewards at long ones.
    let teachers = dir.join("teachers.json");
    std::fs::write(
        &teachers,
        r#"{"w_s": {"min": 1, "max": 1}, "w_a": {"min": 0.5, "max": 0.5}, "w_p": {"min": 0, "max": 0},
            "b": {"min": 0, "max": 0}, "noise": {"min": 0, "max": 0}, "anchoring": 0,
            "lessons": {"consistency": 0, "direction": 0, "state": 0, "action": 0, "everything": 0},
            "practice": 0, "resolution": 0, "transfer": 1,
            "demonstrator": {"gain": {"min": 0.97, "max": 1.03}, "angle": {"min": -0.03, "max": 0.03},
                             "noise": {"min": 1, "max": 2}, "lesson": 0.3}}"#,
    )
    .unwrap();
    let sessions = dir.join("sessions");
    for (protocol, seed) in [("rewards", "1"), ("actions", "2")] {
        let out = rewardlab(&[
            "simulate",
            "--per-group",
            "6",
            "--seed",
            seed,
            "--protocol",
            protocol,
            "--teachers",
            teachers.to_str().unwrap(),
            "--out",
            sessions.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let json = dir.join("out.jsonl");
    let svg = dir.join("svg");
    let out = rewardlab(&[
        "analyze",
        sessions.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("ARMSE against horizon — S2"), "{stdout}");
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&json)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let curves: Vec<&serde_json::Value> = lines.iter().filter(|l| l["test"] == "horizon").collect();
    assert_eq!(curves.len(), 4, "two skills × two cohorts");
    for c in &curves {
        assert_eq!(c["armse_mean"].as_array().unwrap().len(), 400);
        assert_eq!(c["armse_sd"].as_array().unwrap().len(), 400);
        assert_eq!(c["n"], 6, "the guided participants");
        assert_eq!(
            c["armse_mean"][0], 0.0,
            "every trajectory starts at its start state"
        );
    }
    let curve = |skill: &str, cohort: &str| -> Vec<f64> {
        let c = curves
            .iter()
            .find(|c| c["skill"] == skill && c["cohort"] == cohort)
            .unwrap();
        serde_json::from_value(c["armse_mean"].clone()).unwrap()
    };
    let (r, a) = (curve("S2", "rewards"), curve("S2", "actions"));
    let crossing = lines
        .iter()
        .find(|l| l["test"] == "horizon_crossover" && l["skill"] == "S2")
        .unwrap();
    let t = crossing["t"].as_u64().expect("the S2 curves cross") as usize;
    // Demonstrations are better before the crossover, rewards from it on.
    assert!(
        a[1] < r[1] && a[t - 2] < r[t - 2],
        "actions lower before T = {t}"
    );
    assert!(
        a[t - 1] > r[t - 1] && a[399] > r[399],
        "rewards lower from T = {t}"
    );
    assert!(
        lines
            .iter()
            .any(|l| l["test"] == "horizon_crossover" && l["skill"] == "S1")
    );
    // The figure (the paper's Fig. 7): a band of ± one s.d. and a mean line per teaching mode,
    // a legend naming both with their n, and the crossover in the caption.
    let figure = std::fs::read_to_string(svg.join("horizon_S2.svg")).unwrap();
    assert!(figure.starts_with("<svg"));
    assert_eq!(figure.matches("<polygon").count(), 2, "a band per mode");
    let texts = common::svg_texts(&figure);
    for mode in ["rewards", "actions"] {
        let legend = format!("{mode} (n = 6), mean ± s.d.");
        assert!(texts.contains(&legend), "{legend}: {texts:?}");
    }
    let caption = format!("crossover at T = {t}");
    assert!(texts.iter().any(|x| x.contains(&caption)), "{texts:?}");
}
