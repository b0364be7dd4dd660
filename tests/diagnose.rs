//! Teacher diagnosis end to end: simulated teachers' beliefs recovered from their records, the
//! `diagnose` command, and a full `rewards-targeted` session from a key script.

mod common;

use rewardlab::analysis::diagnose_record;
use rewardlab::simulate::{Population, Range};
use rewardlab::simulate::{run_session, teachers};
use rewardlab::study::Assignment;
use rewardlab::study::{Group, Protocol};

#[test]
fn simulated_teachers_beliefs_are_recovered_from_their_records() {
    let protocol = Protocol::default_protocol();
    // Offsets kept negative so that no reward is clipped at the slider's top (0).
    let population = Population {
        b: Range {
            min: -12.0,
            max: -2.0,
        },
        noise: Range { min: 0.5, max: 1.5 },
        ..Population::default()
    };
    let mut checked = 0;
    for (id, group, mut teacher) in teachers(population, 6, 9, "rewards") {
        let belief = teacher.initial;
        let record = run_session(&protocol, &id, group, Assignment::Given, &mut teacher, 0);
        if record.phases[0]
            .pairs
            .iter()
            .any(|p| p.reward == Some(-100.0))
        {
            continue; // clipped at the bottom: the fit would be biased, and rightly so
        }
        // P1 is a test: unguided, so the rewards come from the initial belief.
        let d = &diagnose_record(&record).unwrap()[0];
        assert_eq!(d.phase, "P1");
        let truth = [belief.w_s, belief.w_a, belief.w_p, belief.b];
        let got = [d.w_s, d.w_a, d.w_p, d.b];
        for (k, name) in ["w_s", "w_a", "w_p", "b"].iter().enumerate() {
            let (g, se) = (got[k].unwrap(), d.se[name].unwrap());
            // Noise plus the slider's rounding: within four standard errors.
            assert!(
                (g - truth[k]).abs() <= 4.0 * se + 1e-9,
                "{id} {name}: {g} ± {se} vs {}",
                truth[k]
            );
        }
        checked += 1;
    }
    assert!(checked >= 6, "{checked} teachers checked");
}

#[test]
fn the_diagnose_command_writes_a_line_per_participant_and_phase() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().to_path_buf();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["simulate", "--per-group", "1", "--seed", "4", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(out.status.success());
    let json = dir.join("d.jsonl");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .arg("diagnose")
        .arg(&dir)
        .arg("--json")
        .arg(&json)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&json)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2 * 9);
    for key in [
        "participant",
        "group",
        "phase",
        "skill",
        "w_s",
        "w_a",
        "w_p",
        "b",
        "se",
        "residual_sd",
        "r2",
        "rank",
        "identified",
        "reading",
    ] {
        assert!(lines.iter().all(|l| l.get(key).is_some()), "{key}");
    }
    let p4 = lines.iter().find(|l| l["phase"] == "P4").unwrap();
    assert_eq!(
        p4["identified"],
        serde_json::json!(["w_p"]),
        "P4 tells only w_p"
    );
    assert!(p4["w_s"].is_null() && p4["b"].is_null());
    // P4's design: the progress column, and three columns that are one constant.
    assert_eq!(p4["rank"], 2);
    // The folder named twice, and one of its records besides: each record is read once.
    let json2 = dir.join("d2.jsonl");
    let first = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|x| x == "json"))
        .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .arg("diagnose")
        .arg(&dir)
        .arg(dir.join("."))
        .arg(&first)
        .arg("--json")
        .arg(&json2)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(
        std::fs::read_to_string(&json2).unwrap().lines().count(),
        2 * 9
    );
    let missing = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["diagnose", "/no/such.json"])
        .output()
        .unwrap();
    assert!(!missing.status.success());
}

#[test]
fn a_full_rewards_targeted_session_runs_from_a_key_script() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().to_path_buf();
    let mut ctx = common::context(&dir, Some(Group::Target));
    ctx.set_protocol(Protocol::load("rewards-targeted").unwrap());
    let mut keys = String::from("Enter\n");
    for phase in 0..9 {
        let training = (2..=6).contains(&phase);
        let per = if training {
            "PageUp Right Enter Enter "
        } else {
            "PageUp Right Enter "
        };
        let advice = if training { " Enter" } else { "" };
        keys += &format!("Enter {} Enter{advice}\n", per.repeat(8));
    }
    // Stop on P3's advice to look at it.
    let upto = keys.lines().take(4).collect::<Vec<_>>().join("\n");
    let advice = common::play(
        &mut ctx,
        Some("T1"),
        &upto[..upto.len() - " Enter".len()],
        (80, 24),
    )
    .unwrap();
    assert!(
        advice.screen.contains("Something to work on"),
        "{}",
        advice.screen
    );
    assert!(matches!(
        advice.model.session().unwrap().stage(),
        rewardlab::study::Stage::Advice { phase: 2 }
    ));
    // Resumed after the advice was shown (and recorded), the session goes on at P4's instructions.
    let rest: String = keys.lines().skip(4).collect::<Vec<_>>().join("\n");
    let run = common::play(&mut ctx, Some("T1"), &rest, (80, 24)).unwrap();
    assert!(run.screen.contains("Thank you"), "{}", run.screen);
    let record = run.record.unwrap();
    for (i, p) in record.phases.iter().enumerate() {
        assert_eq!(p.advice.is_some(), (2..=6).contains(&i), "{}", p.id);
    }
    // The control group of the same protocol sees no advice.
    let mut ctx = common::context(&dir, Some(Group::Control));
    ctx.set_protocol(Protocol::load("rewards-targeted").unwrap());
    let mut keys = String::from("Enter\n");
    for _ in 0..9 {
        keys += &format!("Enter {} Enter\n", "Right Enter ".repeat(8));
    }
    let run = common::play(&mut ctx, Some("C1"), &keys, (80, 24)).unwrap();
    let record = run.record.unwrap();
    assert!(record.phases.iter().all(|p| p.advice.is_none()));
    assert_eq!(record.status, rewardlab::study::Status::Complete);
}
