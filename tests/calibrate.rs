//! `rewardlab calibrate` on a small budget: it fits, reports every target, keeps the best
//! population it evaluated, writes a population `simulate` takes, and does it again the same
//! from the same seed.

mod common;

use std::process::Command;

fn rewardlab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(args)
        .output()
        .unwrap()
}

fn calibrate(dir: &std::path::Path, name: &str, extra: &[&str]) -> (std::process::Output, String) {
    let out = dir.join(format!("{name}.json"));
    let report = dir.join(format!("{name}-report.json"));
    let mut args = vec![
        "calibrate",
        "--cohorts",
        "1",
        "--evaluations",
        "3",
        "--check-cohorts",
        "1",
        "--seed",
        "5",
        "--out",
        out.to_str().unwrap(),
        "--json",
        report.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = rewardlab(&args);
    let report = std::fs::read_to_string(&report).unwrap_or_default();
    (o, report)
}

#[test]
fn a_small_calibration_reports_every_target_and_writes_a_population_simulate_takes() {
    let dir = common::Temp::new();
    let (out, report) = calibrate(&dir, "fit", &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_str(&report).unwrap();
    assert_eq!(r["targets"], "paper");
    assert_eq!(r["evaluations"], 3);
    assert_eq!(r["changes"].as_array().unwrap().len(), 12);
    assert_eq!(r["crossovers"].as_array().unwrap().len(), 2);
    // The answer is the best population evaluated, and the start was one of them.
    assert!(r["loss"].as_f64().unwrap() <= r["start_loss"].as_f64().unwrap());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("target · h1 · armse (wilcoxon)"), "{text}");
    // How each search ended, in argmin's words: the swarm is given a number of iterations
    // (the budget's share over its 20 particles) and runs them all.
    assert_eq!(
        r["global_search_end"], "Maximum number of iterations reached",
        "{report}"
    );
    assert!(r["polish_end"].as_str().is_some_and(|s| !s.is_empty()));
    assert!(
        text.contains("the particle swarm ended: Maximum number of iterations reached\n"),
        "{text}"
    );
    assert!(text.contains("\nNelder–Mead ended: "), "{text}");
    for line in text.lines() {
        assert!(line.chars().count() <= 80, "{line}");
    }
    // The fitted file is a population: a simulated cohort runs on it.
    let fitted = dir.join("fit.json");
    let sessions = dir.join("sessions");
    let sim = rewardlab(&[
        "simulate",
        "--per-group",
        "1",
        "--teachers",
        fitted.to_str().unwrap(),
        "--out",
        sessions.to_str().unwrap(),
    ]);
    assert!(
        sim.status.success(),
        "{}",
        String::from_utf8_lossy(&sim.stderr)
    );
    // The same seed gives the same population, bit for bit.
    let (again, _) = calibrate(&dir, "again", &[]);
    assert!(again.status.success());
    assert_eq!(
        std::fs::read(dir.join("fit.json")).unwrap(),
        std::fs::read(dir.join("again.json")).unwrap()
    );
}

#[test]
fn a_bad_targets_file_is_refused_naming_the_field() {
    let dir = common::Temp::new();
    let bad = dir.join("targets.json");
    let mut v: serde_json::Value =
        serde_json::from_str(rewardlab::simulate::PAPER_TARGETS).unwrap();
    v["changes"][1]["group"] = "everyone".into();
    std::fs::write(&bad, v.to_string()).unwrap();
    let (out, _) = calibrate(&dir, "x", &["--targets", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("targets.json") && err.contains("changes[1].group"),
        "{err}"
    );
}

#[test]
fn the_built_in_populations_are_named_and_a_missing_file_is_an_error() {
    let dir = common::Temp::new();
    for teachers in ["paper", "paper-v1", "hand"] {
        let sessions = dir.join(teachers);
        let sim = rewardlab(&[
            "simulate",
            "--per-group",
            "1",
            "--teachers",
            teachers,
            "--out",
            sessions.to_str().unwrap(),
        ]);
        assert!(
            sim.status.success(),
            "{}",
            String::from_utf8_lossy(&sim.stderr)
        );
    }
    let sim = rewardlab(&[
        "simulate",
        "--per-group",
        "1",
        "--teachers",
        "/no/such/teachers.json",
        "--out",
        dir.join("x").to_str().unwrap(),
    ]);
    assert_eq!(sim.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&sim.stderr).contains("/no/such/teachers.json"));
}

#[test]
fn the_report_and_the_figures_show_fig_7_of_the_fresh_cohorts() {
    let dir = common::Temp::new();
    let figures = dir.join("figures");
    let (out, report) = calibrate(&dir, "fig", &["--svg", figures.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // One fresh cohort of 10 per group: 10 guided participants per teaching mode and skill.
    let r: serde_json::Value = serde_json::from_str(&report).unwrap();
    let curves = r["horizons"].as_array().unwrap();
    let named: Vec<(String, String, u64, usize)> = curves
        .iter()
        .map(|c| {
            (
                c["skill"].as_str().unwrap().to_string(),
                c["cohort"].as_str().unwrap().to_string(),
                c["n"].as_u64().unwrap(),
                c["armse_mean"].as_array().unwrap().len(),
            )
        })
        .collect();
    let want = |s: &str, m: &str| (s.to_string(), m.to_string(), 10, 400);
    assert_eq!(
        named,
        [
            want("S1", "rewards"),
            want("S1", "actions"),
            want("S2", "rewards"),
            want("S2", "actions")
        ]
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("Fig. 7: mean ARMSE (mm) after training"),
        "{text}"
    );
    assert!(text.lines().any(|l| l.starts_with("S2 actions")), "{text}");
    for skill in ["S1", "S2"] {
        let svg = std::fs::read_to_string(figures.join(format!("horizon_{skill}.svg"))).unwrap();
        let words = common::svg_texts(&svg);
        for mode in ["rewards", "actions"] {
            let legend = format!("{mode} (n = 10), mean ± s.d.");
            assert!(words.contains(&legend), "{skill}: {words:?}");
        }
    }
}

#[test]
fn the_papers_table_alone_is_a_built_in_target() {
    let dir = common::Temp::new();
    let (out, report) = calibrate(&dir, "table", &["--targets", "paper-table"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_str(&report).unwrap();
    assert_eq!(r["targets"], "paper-table");
    assert_eq!(r["changes"].as_array().unwrap().len(), 12);
    assert!(r["crossovers"].as_array().unwrap().is_empty());
    assert!(r["horizons"].as_array().unwrap().is_empty());
}

#[test]
fn a_fit_that_finds_nothing_better_answers_the_start_unchanged() {
    // One evaluation: the start alone. Its habits sit at the edges of the knobs' ranges
    // (`learning.min`, `lessons.scale`), which the optimiser's vector cannot hold exactly.
    let dir = common::Temp::new();
    let out = dir.join("same.json");
    let o = rewardlab(&[
        "calibrate",
        "--start",
        "paper-v1",
        "--evaluations",
        "1",
        "--cohorts",
        "1",
        "--check-cohorts",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let written: rewardlab::simulate::Population =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(written, rewardlab::simulate::Population::paper_v1());
}

#[test]
fn a_targets_path_that_is_not_utf8_is_read_as_a_file_not_taken_for_the_default() {
    use std::os::unix::ffi::OsStrExt as _;
    let dir = common::Temp::new();
    let odd = dir.join(std::ffi::OsStr::from_bytes(b"targets-\xff.json"));
    let o = Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["calibrate", "--evaluations", "1", "--cohorts", "1", "--out"])
        .arg(dir.join("out.json"))
        .arg("--targets")
        .arg(&odd)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cannot read the targets file"), "{err}");
}
