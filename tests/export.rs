//! `rewardlab export`: a simulated cohort and a real (headless) participant with consent and a
//! questionnaire, at two sites, exported, validated with the Frictionless reference validator,
//! and read back with a CSV reader against the records (docs/export.md).

mod common;

use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

use rewardlab::study::{Record, Store};

fn rewardlab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(args)
        .output()
        .unwrap()
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A table read back: its header and its rows as maps.
fn table(out: &Path, name: &str) -> (Vec<String>, Vec<HashMap<String, String>>) {
    let mut r = csv::Reader::from_path(out.join(format!("{name}.csv"))).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|row| {
            header
                .iter()
                .cloned()
                .zip(row.unwrap().iter().map(String::from))
                .collect()
        })
        .collect();
    (header, rows)
}

fn records(dir: &Path) -> Vec<Record> {
    Store::reader(dir)
        .unwrap()
        .records()
        .into_iter()
        .map(|(_, r)| r.unwrap())
        .collect()
}

#[test]
fn an_export_validates_as_a_data_package_and_reads_back_as_the_records() {
    let (lab, online, out) = (
        common::Temp::new(),
        common::Temp::new(),
        common::Temp::new(),
    );
    let made = rewardlab(&[
        "simulate",
        "--per-group",
        "20",
        "--seed",
        "3",
        "--out",
        path(&lab),
        "--force",
    ]);
    assert!(made.status.success(), "{made:?}");
    // A participant online: consent agreed, the demographics answered, then gone.
    let keys = online.join("keys.txt");
    std::fs::write(
        &keys,
        "PageDown PageDown PageDown PageDown a\nEnter\n2 5 Enter 2 Enter Down Down Enter Enter\n",
    )
    .unwrap();
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/examples/with-consent.json"
    );
    let sessions = online.join("sessions");
    // W2 is allocated the same way as W1; its record is then deleted.
    for id in ["W1", "W2"] {
        let ran = rewardlab(&[
            "run",
            "--participant",
            id,
            "--protocol",
            example,
            "--sessions",
            path(&sessions),
            "--headless",
            "--allow-partial",
            "--keys",
            path(&keys),
        ]);
        assert!(ran.status.success(), "{ran:?}");
    }
    std::fs::remove_file(sessions.join("W2.json")).unwrap();
    let site = format!("online={}", path(&sessions));
    let exported = rewardlab(&["export", path(&lab), "--site", &site, "--out", path(&out)]);
    assert!(exported.status.success(), "{exported:?}");

    // The standard's own validator, where it is installed (CI installs it).
    match Command::new("frictionless")
        .args(["validate", "--json"])
        .arg(out.join("datapackage.json"))
        .output()
    {
        Ok(v) => {
            let report: serde_json::Value =
                serde_json::from_slice(&v.stdout).unwrap_or_else(|_| {
                    panic!("frictionless said: {}", String::from_utf8_lossy(&v.stdout))
                });
            assert_eq!(
                report["valid"],
                true,
                "{}",
                serde_json::to_string_pretty(&report).unwrap()
            );
        }
        Err(_) => eprintln!(
            "frictionless is not installed (pip install frictionless): the package was not validated"
        ),
    }

    // Every header is its codebook's fields, in order.
    let package: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("datapackage.json")).unwrap()).unwrap();
    for resource in package["resources"].as_array().unwrap() {
        let name = resource["name"].as_str().unwrap();
        let fields: Vec<&str> = resource["schema"]["fields"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["name"].as_str().unwrap())
            .collect();
        assert_eq!(table(&out, name).0, fields, "{name}");
    }
    // It says what the tests table analysed.
    let about = package["description"].as_str().unwrap();
    assert!(
        about.contains("the analysis of protocol `rewards` with the lspi learner."),
        "{about}"
    );

    // The allocation log, a row per line: W1 and W2 took positions 0 and 1 of the example
    // protocol's sequence; W2's record is gone, its allocation is not.
    let (_, allocations) = table(&out, "allocations");
    let w1 = Store::reader(&*sessions)
        .unwrap()
        .load("W1")
        .unwrap()
        .unwrap();
    let rows: Vec<(&str, &str, &str, &str, &str)> = allocations
        .iter()
        .map(|r| {
            let cell = |k: &str| r[k].as_str();
            (
                cell("site"),
                cell("event"),
                cell("participant"),
                cell("position"),
                cell("has_record"),
            )
        })
        .collect();
    assert_eq!(
        rows,
        [
            ("online", "allocated", "W1", "0", "true"),
            ("online", "allocated", "W2", "1", "false"),
        ]
    );
    assert_eq!(
        allocations[0]["group"],
        w1.group.expect("W1 is allocated").name()
    );
    let seed = w1.protocol.assignment.seed.to_string();
    assert_eq!(allocations[0]["seed"], seed);

    // The ratings: 72 rows per participant, each the record's pair, with its response time.
    let (_, ratings) = table(&out, "ratings");
    let lab_records = records(&lab);
    assert_eq!(lab_records.len(), 40);
    assert_eq!(ratings.len(), 72 * 41);
    let by_key: HashMap<(String, String, String), &HashMap<String, String>> = ratings
        .iter()
        .map(|r| {
            (
                (
                    r["participant"].clone(),
                    r["phase"].clone(),
                    r["pair"].clone(),
                ),
                r,
            )
        })
        .collect();
    for rec in &lab_records {
        for ph in &rec.phases {
            for (k, p) in ph.pairs.iter().enumerate() {
                let row = by_key[&(
                    rec.participant.clone(),
                    ph.id.to_string(),
                    (k + 1).to_string(),
                )];
                assert_eq!(row["site"], lab.file_name().unwrap().to_str().unwrap());
                assert_eq!(row["reward"].parse::<f64>().unwrap(), p.reward.unwrap());
                assert_eq!(row["ideal_reward"].parse::<f64>().unwrap(), p.ideal_reward);
                let response: u64 = row["response_ms"].parse().unwrap();
                assert_eq!(response, p.confirmed_ms.unwrap() - p.shown_ms.unwrap());
                assert_eq!(row["sitting"], "1", "a simulated teacher sits once");
            }
        }
    }
    // The online participant: unanswered pairs are empty cells, consent and answers are there.
    let w1 = records(&sessions).remove(0);
    let w1_rows: Vec<_> = ratings
        .iter()
        .filter(|r| r["participant"] == "W1")
        .collect();
    assert!(
        w1_rows
            .iter()
            .all(|r| r["reward"].is_empty() && r["site"] == "online")
    );
    let (_, participants) = table(&out, "participants");
    let w1_row = participants
        .iter()
        .find(|r| r["participant"] == "W1")
        .unwrap();
    assert_eq!(
        (
            w1_row["status"].as_str(),
            w1_row["analysed"].as_str(),
            w1_row["scripted"].as_str()
        ),
        ("in_progress", "false", "true")
    );
    assert_eq!(
        participants
            .iter()
            .filter(|r| r["analysed"] == "true")
            .count(),
        40
    );
    let (_, consent) = table(&out, "consent");
    assert_eq!(consent.len(), 1);
    assert_eq!(
        consent[0]["text_sha256"],
        w1.steps[0].consent.as_ref().unwrap().text_sha256
    );
    let (_, answers) = table(&out, "answers");
    let age = answers.iter().find(|r| r["item"] == "age").unwrap();
    assert_eq!(
        (age["type"].as_str(), age["value"].as_str()),
        ("number", "25")
    );
    // The tests table is the analysis's table: 28 lines.
    assert_eq!(table(&out, "tests").1.len(), 28);
}

#[test]
fn an_export_removes_what_a_killed_export_left_and_nothing_else() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    let made = rewardlab(&["simulate", "--per-group", "1", "--out", path(&sessions)]);
    assert!(made.status.success(), "{made:?}");
    let out = dir.path().join("export");
    std::fs::create_dir(&out).unwrap();
    // Left by an export killed mid-write (its process long gone; no pid reaches 2^22 + 5), by
    // one still running (this test's own process), a link at such a name, and a file of
    // another pattern.
    let stale = out.join(".ratings.csv.4194309.tmp");
    let stale_package = out.join(".datapackage.json.4194309.tmp");
    let running = out.join(format!(".ratings.csv.{}.tmp", std::process::id()));
    let kept_target = dir.path().join("elsewhere.txt");
    let link = out.join(".participants.csv.4194310.tmp");
    let other = out.join(".ratings.csv.4194311.bak");
    for f in [&stale, &stale_package, &running, &kept_target, &other] {
        std::fs::write(f, "x").unwrap();
    }
    std::os::unix::fs::symlink(&kept_target, &link).unwrap();
    let exported = rewardlab(&["export", path(&sessions), "--out", path(&out)]);
    assert!(exported.status.success(), "{exported:?}");
    assert!(!stale.exists() && !stale_package.exists());
    assert!(running.exists() && other.exists() && kept_target.exists());
    assert!(link.symlink_metadata().is_ok(), "a link is never removed");
    assert!(out.join("ratings.csv").exists());
}

#[test]
fn a_stored_result_edited_by_hand_is_refused_with_the_field_named() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    let made = rewardlab(&["simulate", "--per-group", "1", "--out", path(&sessions)]);
    assert!(made.status.success(), "{made:?}");
    // The record check does not learn: an ARMSE set to 0 passes it.
    let file = sessions.join("sim-rewards-t0001.json");
    let mut r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    r["phases"][0]["result"]["armse"] = serde_json::json!(0.0);
    std::fs::write(&file, serde_json::to_string(&r).unwrap()).unwrap();
    let out = dir.path().join("export");
    let exported = rewardlab(&["export", path(&sessions), "--out", path(&out)]);
    let stderr = String::from_utf8_lossy(&exported.stderr);
    assert_eq!(exported.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("sim-rewards-t0001.json")
            && stderr.contains("`phases[0].result.armse` (P1) is 0.0 in the record"),
        "{stderr}"
    );
    // Its rows are not handed on; the other participant's are.
    let (_, results) = table(&out, "phase_results");
    assert!(
        results
            .iter()
            .all(|row| row["participant"] != "sim-rewards-t0001")
    );
    assert!(
        results
            .iter()
            .any(|row| row["participant"] == "sim-rewards-c0001")
    );
}

#[test]
fn text_from_people_reaches_no_spreadsheet_as_a_formula() {
    let (online, out) = (common::Temp::new(), common::Temp::new());
    // The example protocol with a text question among the first ones.
    let mut file = common::example_protocol_inline();
    file["steps"][1]["items"]
        .as_array_mut()
        .unwrap()
        .push(serde_json::json!({"id": "note", "type": "text", "text": "Anything to add?", "max_chars": 40}));
    let protocol = online.join("p.json");
    std::fs::write(&protocol, file.to_string()).unwrap();
    let keys = online.join("keys.txt");
    std::fs::write(
        &keys,
        "PageDown PageDown PageDown PageDown a\nEnter\n2 5 Enter 2 Enter Down Down Enter Enter\n= 1 + 2 Enter\n",
    )
    .unwrap();
    let sessions = online.join("sessions");
    let ran = rewardlab(&[
        "run",
        "--participant",
        "X1",
        "--group",
        "control",
        "--protocol",
        path(&protocol),
        "--sessions",
        path(&sessions),
        "--headless",
        "--allow-partial",
        "--keys",
        path(&keys),
    ]);
    assert!(ran.status.success(), "{ran:?}");
    // A reason that is a formula is taken (it is what was said) and exported defused; one with a
    // right-to-left override is refused, saying why.
    let formula = "=HYPERLINK(\"http://x\",\"y\")";
    let withdrew = rewardlab(&[
        "withdraw",
        "X1",
        "--reason",
        formula,
        "--sessions",
        path(&sessions),
    ]);
    assert!(withdrew.status.success(), "{withdrew:?}");
    let bidi = rewardlab(&[
        "exclude",
        "X1",
        "--reason",
        "fine\u{202e}txt.exe",
        "--sessions",
        path(&sessions),
    ]);
    assert_eq!(bidi.status.code(), Some(2));
    let said = String::from_utf8_lossy(&bidi.stderr);
    assert!(said.contains("invisible formatting character"), "{said}");
    assert!(
        !said.contains('\u{202e}'),
        "the override is never printed raw: {said}"
    );
    let exported = rewardlab(&["export", path(&sessions), "--out", path(&out)]);
    assert!(exported.status.success(), "{exported:?}");
    // The CSVs' text cells begin with ' where they would begin with a formula character...
    let (_, answers) = table(&out, "answers");
    let note = answers
        .iter()
        .find(|r| r["item"] == "note")
        .expect("the note's row");
    assert_eq!(note["value"], "'=1+2");
    let (_, people) = table(&out, "participants");
    assert_eq!(people[0]["withdrawn_reason"], format!("'{formula}"));
    // ... and the record keeps what was typed.
    let record = &records(&sessions)[0];
    let typed = record.steps[1]
        .answers
        .iter()
        .find(|a| a.item == "note")
        .unwrap();
    assert_eq!(
        typed.value,
        Some(rewardlab::study::AnswerValue::Text("=1+2".into()))
    );
}

#[test]
fn simulated_participants_leave_questions_unanswered_rather_than_make_answers_up() {
    let (sim, out) = (common::Temp::new(), common::Temp::new());
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/examples/with-consent.json"
    );
    let made = rewardlab(&[
        "simulate",
        "--per-group",
        "2",
        "--protocol",
        example,
        "--out",
        path(&sim),
    ]);
    assert!(made.status.success(), "{made:?}");
    let exported = rewardlab(&["export", path(&sim), "--out", path(&out)]);
    assert!(exported.status.success(), "{exported:?}");
    let (_, answers) = table(&out, "answers");
    // Every question of both questionnaires was shown and passed, and none has an answer.
    assert_eq!(answers.len(), 4 * 6, "{answers:?}");
    assert!(
        answers.iter().all(|row| row["value"].is_empty()),
        "{answers:?}"
    );
    // The records are whole all the same: analysed, every phase done.
    let (_, people) = table(&out, "participants");
    assert!(
        people.iter().all(|p| p["status"] == "complete"),
        "{people:?}"
    );
}

#[test]
fn the_results_table_is_recomputed_from_the_export_alone() {
    // The replication: a lab's own protocol at two sites, filled with simulated participants.
    let dir = common::Temp::new();
    let mut file = common::example_protocol_inline();
    file["name"] = "rtr-replication".into();
    let protocol = dir.join("rtr.json");
    std::fs::write(&protocol, file.to_string()).unwrap();
    let (a, b, out) = (dir.join("lyon"), dir.join("leeds"), dir.join("export"));
    for (site, seed) in [(&a, "1"), (&b, "2")] {
        let made = rewardlab(&[
            "simulate",
            "--per-group",
            "6",
            "--seed",
            seed,
            "--protocol",
            path(&protocol),
            "--out",
            path(site),
        ]);
        assert!(made.status.success(), "{made:?}");
    }
    let exported = rewardlab(&["export", path(&a), path(&b), "--out", path(&out)]);
    assert!(exported.status.success(), "{exported:?}");
    let (_, measures) = table(&out, "measures");
    // 24 participants, 4 compared phases, 4 metrics; the analysis's learner named.
    assert_eq!(measures.len(), 24 * 4 * 4);
    assert!(measures.iter().all(|m| m["learner"] == "lspi"));
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/recompute_table.py");
    let scipy = Command::new("python3")
        .args(["-c", "import scipy"])
        .status()
        .is_ok_and(|s| s.success());
    if !scipy {
        eprintln!("scipy is not installed: the table is not recomputed (CI installs it)");
        return;
    }
    let checked = Command::new("python3")
        .arg(script)
        .arg(&out)
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&checked.stdout);
    assert!(
        checked.status.success(),
        "{said}{}",
        String::from_utf8_lossy(&checked.stderr)
    );
    let (_, tests) = table(&out, "tests");
    assert!(
        said.contains(&format!("checked {} lines", tests.len())),
        "{said}"
    );
}
