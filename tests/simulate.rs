//! Simulated teachers: reproducible cohorts through the engine, the ideal teacher, the default
//! population's effects as `analyze` sees them, and the power command.

mod common;

use std::process::Command;

use rewardlab::analysis::{cohort_from_records, load_cohort, table};
use rewardlab::math;
use rewardlab::simulate::{Belief, Population, SimTeacher};
use rewardlab::simulate::{run_session, simulate_cohort};
use rewardlab::study::Assignment;
use rewardlab::study::{Group, Protocol};

/// A fresh temporary folder, removed when the test ends.
fn temp(_name: &str) -> common::Temp {
    common::Temp::new()
}

fn rewardlab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn a_seeded_simulation_is_reproducible_bit_for_bit() {
    let (a, b, c) = (temp("rep-a"), temp("rep-b"), temp("rep-c"));
    for (dir, seed) in [(&a, "7"), (&b, "7"), (&c, "8")] {
        let out = rewardlab(&[
            "simulate",
            "--per-group",
            "3",
            "--seed",
            seed,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let files = |d: &std::path::Path| {
        let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "json"))
            .map(|p| {
                (
                    p.file_name().unwrap().to_string_lossy().to_string(),
                    std::fs::read(&p).unwrap(),
                )
            })
            .collect();
        v.sort();
        v
    };
    assert_eq!(files(&a).len(), 6);
    assert_eq!(files(&a), files(&b), "same seed, same bytes");
    assert_ne!(files(&a), files(&c), "another seed, other teachers");
    // A second run into the same folder refuses rather than overwrite.
    let again = rewardlab(&[
        "simulate",
        "--per-group",
        "3",
        "--seed",
        "7",
        "--out",
        a.to_str().unwrap(),
    ]);
    assert!(!again.status.success());
}

/// Where the phase's pairs determine the Q-function, its learnt gain is the ideal one, to `tol`.
fn assert_ideal_gain_where_determined(
    ph: &rewardlab::study::Phase,
    rec: &rewardlab::study::PhaseRecord,
    tol: f64,
) {
    let result = rec.result.as_ref().unwrap();
    if result.determined {
        let gain = result.gain.expect("concave");
        let ideal = math::ideal_gain(&ph.skill);
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    (gain[i][j] - ideal[(i, j)]).abs() < tol,
                    "{}: {gain:?}",
                    rec.id
                );
            }
        }
    }
}

#[test]
fn the_ideal_teacher_scores_no_error_and_teaches_the_ideal_policy() {
    let protocol = Protocol::default_protocol();
    let population = Population {
        resolution: 0.0,
        ..Population::default()
    };
    let mut teacher = SimTeacher::with_belief(population, Belief::IDEAL, 1);
    let record = run_session(
        &protocol,
        "ideal",
        Group::Target,
        Assignment::Given,
        &mut teacher,
        0,
    );
    for (ph, rec) in protocol.phases.iter().zip(&record.phases) {
        let result = rec.result.as_ref().unwrap();
        assert_eq!(result.scores.ade, 0.0, "{}", rec.id);
        assert_ideal_gain_where_determined(ph, rec, 1e-9);
    }
    // With the keys' resolution of 1, each reward is off by at most half a step.
    let mut teacher = SimTeacher::with_belief(Population::default(), Belief::IDEAL, 1);
    let record = run_session(
        &protocol,
        "ideal-keys",
        Group::Target,
        Assignment::Given,
        &mut teacher,
        0,
    );
    assert!(
        record
            .phases
            .iter()
            .all(|p| p.result.as_ref().unwrap().scores.ade <= 8.0 * 0.5 + 1e-9)
    );
}

#[test]
fn a_rater_who_uses_half_the_slider_is_off_by_half_of_every_reward_and_teaches_the_ideal_policy() {
    // The greedy policy of 0.5·j* is that of j*, so the robot learns what the ideal teacher
    // teaches, while every answer is off by |j*|/2.
    let protocol = Protocol::default_protocol();
    let population = Population {
        resolution: 0.0,
        ..Population::default()
    };
    let half = Belief {
        scale: 0.5,
        ..Belief::IDEAL
    };
    let mut teacher = SimTeacher::with_belief(population, half, 1);
    let record = run_session(
        &protocol,
        "half",
        Group::Control,
        Assignment::Given,
        &mut teacher,
        0,
    );
    for (ph, rec) in protocol.phases.iter().zip(&record.phases) {
        let result = rec.result.as_ref().unwrap();
        let half_of_ideal: f64 = rec.pairs.iter().map(|p| p.ideal_reward.abs() / 2.0).sum();
        assert!(
            (result.scores.ade - half_of_ideal).abs() < 1e-9 * half_of_ideal.max(1.0),
            "{}: {} against {half_of_ideal}",
            rec.id,
            result.scores.ade
        );
        assert_ideal_gain_where_determined(ph, rec, 1e-6);
    }
}

#[test]
fn the_default_population_improves_with_guidance_and_not_without() {
    let protocol = Protocol::default_protocol();
    let records = simulate_cohort(&protocol, Population::default(), 10, 42);
    let c = cohort_from_records(&records, &protocol);
    let lines = table(&c);
    let line = |g: &str, h: &str, m: &str| {
        lines
            .iter()
            .find(|l| {
                l.group == g
                    && l.comparison.starts_with(h)
                    && l.metric == m
                    && l.test.name() == "wilcoxon"
            })
            .unwrap()
    };
    let target = line("target", "h1", "ade");
    assert!(target.p.unwrap() < 0.05, "target improves: {:?}", target.p);
    assert!(
        target.reduction_pct.unwrap() > 60.0,
        "{:?}",
        target.reduction_pct
    );
    let control = line("control", "h1", "ade");
    assert!(
        control.p.unwrap() >= 0.05,
        "control does not: {:?}",
        control.p
    );
    assert!(
        line("target", "h2", "ade").p.unwrap() < 0.05,
        "transfer to S2"
    );
    // The same records, read back from disk the way analyze does, give the same table.
    let dir = temp("analyze");
    let store = rewardlab::study::Store::open(&dir).unwrap();
    rewardlab::simulate::save_all(&store, &store.lock_folder().unwrap(), &records).unwrap();
    let from_disk = table(&load_cohort(&dir, &protocol).unwrap());
    assert_eq!(from_disk, lines, "a simulated record is a real record");
}

#[test]
fn simulated_records_can_be_resumed_like_a_persons() {
    let protocol = Protocol::default_protocol();
    let mut record = simulate_cohort(&protocol, Population::default(), 1, 3).remove(0);
    // Take the last phase's answers away: the session must resume there.
    record.status = rewardlab::study::Status::InProgress;
    for p in &mut record.phases[8].pairs {
        p.reward = None;
    }
    record.phases[8].result = None;
    let (session, _) = rewardlab::study::Session::resume(record, "sim", 0).unwrap();
    assert_eq!(
        session.stage(),
        rewardlab::study::Stage::Instructions { phase: 8 }
    );
}

#[test]
fn the_power_command_prints_writes_and_checks_its_arguments() {
    let dir = temp("power");
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("power.jsonl");
    let svg = dir.join("power.svg");
    let out = rewardlab(&[
        "power",
        "--per-group",
        "3,5",
        "--cohorts",
        "4",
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
    assert!(
        stdout.contains("n=3")
            && stdout.contains("n=5")
            && stdout.contains("wilcoxon_pooled_demos"),
        "{stdout}"
    );
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&json)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2 * 28);
    assert!(
        lines
            .iter()
            .all(|l| (0.0..=1.0).contains(&l["power"].as_f64().unwrap()))
    );
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    assert!(!rewardlab(&["power", "--alpha", "2"]).status.success());
    assert!(!rewardlab(&["power", "--per-group", "0"]).status.success());
}

#[test]
fn a_bad_teachers_file_is_refused_naming_the_field() {
    let dir = temp("teachers");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("t.json");
    let mut v = serde_json::to_value(Population::default()).unwrap();
    v["lessons"]["state"] = serde_json::json!(1.5);
    std::fs::write(&file, v.to_string()).unwrap();
    let out = rewardlab(&[
        "simulate",
        "--per-group",
        "1",
        "--teachers",
        file.to_str().unwrap(),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("lessons.state"));
    std::fs::write(&file, r#"{"w_s": 3}"#).unwrap();
    let out = rewardlab(&[
        "simulate",
        "--per-group",
        "1",
        "--teachers",
        file.to_str().unwrap(),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("w_s"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_power_tables_header_lines_up_with_its_columns() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["power", "--per-group", "5,10", "--cohorts", "4"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    // The display column where each of a line's last two words ends.
    let ends = |line: &str| -> Vec<usize> {
        let chars: Vec<char> = line.chars().collect();
        let mut ends: Vec<usize> = (0..chars.len())
            .filter(|&i| chars[i] != ' ' && chars.get(i + 1).is_none_or(|c| *c == ' '))
            .map(|i| i + 1)
            .collect();
        ends.split_off(ends.len() - 2)
    };
    let mut lines = text.lines();
    let header = ends(lines.next().unwrap());
    for row in lines.take_while(|l| !l.is_empty()) {
        assert_eq!(ends(row), header, "{text}");
    }
    // Five pairs cannot reach p < 0.05 (2/32 = 0.0625), and the table says 0; ten can (2/1024).
    assert!(
        text.contains("with n=5 a Wilcoxon signed-rank test cannot give p below 2/2^5 = 0.0625"),
        "{text}"
    );
    for row in text.lines().filter(|l| l.contains(" wilcoxon ")) {
        assert!(row.contains(" 0.000 "), "{row}");
    }
    assert!(!text.contains("with n=10 "), "{text}");
}

#[test]
fn the_power_figure_draws_every_test_with_markers_over_the_sizes_asked() {
    let dir = common::Temp::new();
    let path = dir.join("power.svg");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args([
            "power",
            "--per-group",
            "10,20",
            "--cohorts",
            "4",
            "--png",
            "--svg",
        ])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let svg = std::fs::read_to_string(&path).unwrap();
    // The PNG asked for beside it: a PNG image twice the SVG's size, its words drawn (a blank
    // or word-less rendering would be far smaller than one with 28 legend entries).
    let png = std::fs::read(dir.join("power.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let width = u32::from_be_bytes(png[16..20].try_into().unwrap());
    let svg_width = common::svg_number(&svg, "width") as u32;
    assert_eq!(width, 2 * svg_width);
    let texts = common::svg_texts(&svg);
    // Every one of the table's 28 tests has a line, named in its panel's legend, with a marker
    // at each of the two sizes; each of the 6 panels draws the target power.
    let tests = texts
        .iter()
        .filter(|t| {
            t.ends_with("wilcoxon") || t.ends_with("pooled_demos") || t.ends_with("mannwhitneyu")
        })
        .count();
    assert_eq!(tests, 28, "{texts:?}");
    assert_eq!(svg.matches("<circle").count(), 28 * 2);
    assert_eq!(texts.iter().filter(|t| *t == "power 0.8").count(), 6);
    // The x axis covers the sizes asked for, not 0 to them.
    let ticks: Vec<f64> = texts
        .iter()
        .filter_map(|t| t.parse::<f64>().ok())
        .filter(|&x| x > 1.05)
        .collect();
    let (lo, hi) = ticks
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(
        (9.0..=10.0).contains(&lo) && (20.0..=21.0).contains(&hi),
        "{ticks:?}"
    );
}
