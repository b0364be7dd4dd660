//! The allocation log and the records hold each other to the truth (docs/allocation.md): a log
//! restored from an older backup, a line edited or deleted, a mark removed from a record by hand
//! is named, no position is given out twice, and `rewardlab allocation repair` settles what can
//! be settled; a stored result edited by hand is refused when its record is opened. Every case
//! runs the binary on a folder other runs of it made.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use rewardlab::study::{ALLOCATION_LOG, Assignment, Record, Store};

fn rewardlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(args)
        .env("USER", "alice")
        .output()
        .unwrap()
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A headless sitting of `id` that passes the welcome, whatever its exit.
fn try_start(dir: &Path, id: &str) -> Output {
    let keys = dir.join(format!("keys-{id}.txt"));
    std::fs::write(&keys, "Enter\n").unwrap();
    let out = rewardlab(&[
        "run",
        "--participant",
        id,
        "--sessions",
        path(dir),
        "--headless",
        "--allow-partial",
        "--keys",
        path(&keys),
    ]);
    std::fs::remove_file(keys).unwrap();
    out
}

fn start(dir: &Path, id: &str) -> Record {
    let out = try_start(dir, id);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    Store::reader(dir).unwrap().load(id).unwrap().unwrap()
}

fn position(r: &Record) -> usize {
    match r.assignment {
        Assignment::Balanced { position, .. } | Assignment::Replacement { position, .. } => {
            position
        }
        ref other => panic!("{other:?}"),
    }
}

/// A folder where B1–B6 hold positions 0–5.
fn six(dir: &Path) {
    for (k, id) in ["B1", "B2", "B3", "B4", "B5", "B6"].iter().enumerate() {
        assert_eq!(position(&start(dir, id)), k);
    }
}

fn log_text(dir: &Path) -> String {
    std::fs::read_to_string(dir.join(ALLOCATION_LOG)).unwrap()
}

fn write_log(dir: &Path, text: &str) {
    std::fs::write(dir.join(ALLOCATION_LOG), text).unwrap();
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The one line of `text` that holds every one of `words`.
fn line_with<'a>(text: &'a str, words: &[&str]) -> Option<&'a str> {
    text.lines().find(|l| words.iter().all(|w| l.contains(w)))
}

#[test]
fn a_log_cut_back_gives_out_no_taken_position_and_repair_restores_it() {
    let dir = common::Temp::new();
    six(&dir);
    // What restoring a slightly old backup of the log alone does.
    let text = log_text(&dir);
    let cut: String = text.lines().take(5).map(|l| format!("{l}\n")).collect();
    write_log(&dir, &cut);
    let out = try_start(&dir, "N1");
    assert_ne!(out.status.code(), Some(0), "{out:?}");
    let err = stderr(&out);
    assert!(
        line_with(&err, &["allocation.jsonl", "B6.json", "position 5"]).is_some()
            && err.contains("rewardlab allocation repair"),
        "{err}"
    );
    assert!(
        Store::reader(&*dir).unwrap().load("N1").unwrap().is_none(),
        "no record is begun from a log that is behind"
    );
    // status and analyze say it, each in one line naming both files.
    for command in ["status", "analyze"] {
        let out = rewardlab(&[command, path(&dir)]);
        let err = stderr(&out);
        assert!(
            line_with(&err, &["allocation.jsonl", "B6.json", "position 5"]).is_some(),
            "{command}: {err}"
        );
    }
    let out = rewardlab(&["status", "--json", path(&dir)]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let said = json["roster"]["disagreements"].as_array().unwrap();
    assert_eq!(said.len(), 1, "{said:?}");
    assert!(
        said[0]
            .as_str()
            .unwrap()
            .contains("B6.json holds position 5")
    );
    // repair appends what the records hold and says so; the log is not rewritten.
    let out = rewardlab(&["allocation", "repair", path(&dir)]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert!(
        line_with(&stdout(&out), &["B6", "position 5", "B6.json"]).is_some(),
        "{out:?}"
    );
    let repaired = log_text(&dir);
    assert!(repaired.starts_with(&cut), "{repaired}");
    assert!(
        repaired.contains("\"restored_from\":\"B6.json\""),
        "{repaired}"
    );
    assert_eq!(position(&start(&dir, "N1")), 6);
    // Repair again: nothing left to do.
    let out = rewardlab(&["allocation", "repair", path(&dir)]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert!(stdout(&out).contains("nothing to repair"), "{out:?}");
}

#[test]
fn an_empty_log_beside_records_is_refused_and_repaired_from_them() {
    let dir = common::Temp::new();
    six(&dir);
    write_log(&dir, "");
    let out = try_start(&dir, "N1");
    assert_ne!(out.status.code(), Some(0), "{out:?}");
    assert!(
        line_with(
            &stderr(&out),
            &["allocation.jsonl", "B1.json", "position 0"]
        )
        .is_some(),
        "{out:?}"
    );
    let out = rewardlab(&["allocation", "repair", path(&dir)]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert_eq!(position(&start(&dir, "N1")), 6);
}

#[test]
fn an_edited_or_deleted_line_is_named_by_its_number() {
    let dir = common::Temp::new();
    six(&dir);
    let text = log_text(&dir);
    let edited = text.replacen("\"participant\":\"B3\"", "\"participant\":\"B9\"", 1);
    assert_ne!(edited, text);
    write_log(&dir, &edited);
    let out = try_start(&dir, "B9");
    assert_ne!(out.status.code(), Some(0), "{out:?}");
    let err = stderr(&out);
    // B3's is the third line; the fourth's link to it no longer holds.
    assert!(
        err.contains("allocation.jsonl") && err.contains("line 4"),
        "{err}"
    );
    assert!(Store::reader(&*dir).unwrap().load("B9").unwrap().is_none());

    // A line taken out of the middle: a gap.
    let gap: String = text
        .lines()
        .enumerate()
        .filter(|&(k, _)| k != 2)
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    write_log(&dir, &gap);
    let out = try_start(&dir, "N1");
    assert_ne!(out.status.code(), Some(0), "{out:?}");
    assert!(stderr(&out).contains("line 3"), "{out:?}");
    let out = rewardlab(&["status", path(&dir)]);
    assert!(
        line_with(&stderr(&out), &["allocation.jsonl", "line 3"]).is_some(),
        "{out:?}"
    );

    // Two lines swapped.
    let mut lines: Vec<&str> = text.lines().collect();
    lines.swap(1, 2);
    write_log(&dir, &(lines.join("\n") + "\n"));
    let out = try_start(&dir, "N1");
    assert_ne!(out.status.code(), Some(0), "{out:?}");
    assert!(stderr(&out).contains("line 2"), "{out:?}");

    // repair keeps the damaged log beside, byte for byte, and rebuilds one that gives B3
    // their own position back (the record, not the edited line, holds it).
    write_log(&dir, &edited);
    let out = rewardlab(&["allocation", "repair", path(&dir)]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let kept: Vec<_> = std::fs::read_dir(&*dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with("allocation.damaged-"))
        .collect();
    assert_eq!(kept.len(), 1, "{kept:?}");
    assert_eq!(std::fs::read_to_string(dir.join(&kept[0])).unwrap(), edited);
    assert_eq!(position(&start(&dir, "B3")), 2);
    assert_eq!(position(&start(&dir, "B9")), 6);
}

#[test]
fn two_records_at_one_position_are_refused_by_repair_naming_both() {
    let dir = common::Temp::new();
    six(&dir);
    // B6's record copied as B7's: both hold position 5.
    let b6 = std::fs::read_to_string(dir.join("B6.json")).unwrap();
    std::fs::write(
        dir.join("B7.json"),
        b6.replace("\"participant\": \"B6\"", "\"participant\": \"B7\"")
            .replace("\"participant\":\"B6\"", "\"participant\":\"B7\""),
    )
    .unwrap();
    let out = rewardlab(&["allocation", "repair", path(&dir)]);
    assert_ne!(out.status.code(), Some(0), "{out:?}");
    let err = stderr(&out);
    assert!(
        line_with(&err, &["B6.json", "B7.json", "position 5"]).is_some(),
        "{err}"
    );
    let out = rewardlab(&["status", path(&dir)]);
    assert!(
        line_with(&stderr(&out), &["B6.json", "B7.json", "position 5"]).is_some(),
        "{out:?}"
    );
}

#[test]
fn a_crlf_log_is_appended_to_byte_for_byte() {
    let dir = common::Temp::new();
    start(&dir, "B1");
    start(&dir, "B2");
    // An old log (no links) saved by a Windows editor.
    let plain: String = log_text(&dir)
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            let mut v = v.as_object().unwrap().clone();
            v.remove("prev");
            serde_json::to_string(&v).unwrap() + "\r\n"
        })
        .collect();
    write_log(&dir, &plain);
    assert_eq!(position(&start(&dir, "B3")), 2);
    let after = log_text(&dir);
    assert!(after.starts_with(&plain), "{after}");
    // Its first linked line says the chain begins there, over the two lines before it.
    let third = after[plain.len()..].lines().next().unwrap();
    assert!(third.contains("\"chain_begun\""), "{third}");
    assert_eq!(position(&start(&dir, "B4")), 3);
}
#[test]
fn a_withdrawal_mark_removed_by_hand_does_not_reopen_the_record() {
    let dir = common::Temp::new();
    start(&dir, "B1");
    start(&dir, "B2");
    let out = rewardlab(&[
        "withdraw",
        "B2",
        "--reason",
        "moved away",
        "--sessions",
        path(&dir),
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let file = dir.join("B2.json");
    let mut record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    record.as_object_mut().unwrap().remove("marks");
    std::fs::write(&file, serde_json::to_string_pretty(&record).unwrap()).unwrap();
    let out = try_start(&dir, "B2");
    assert_ne!(out.status.code(), Some(0), "{out:?}");
    let err = stderr(&out);
    assert!(
        line_with(&err, &["B2.json", "audit.jsonl", "withdrawn"]).is_some(),
        "{err}"
    );
    let out = rewardlab(&["status", path(&dir)]);
    assert!(
        line_with(&stderr(&out), &["B2.json", "audit.jsonl", "withdrawn"]).is_some(),
        "{out:?}"
    );
    // The reverse: B1 marked by hand, the audit log (which saw B1 begin) silent.
    let file = dir.join("B1.json");
    let mut b1: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    b1["marks"] = serde_json::json!([{
        "kind": "withdrawn",
        "at_ms": b1["created_ms"].as_u64().unwrap() + 1,
        "reason": "added by hand",
        "by": null,
        "host": null
    }]);
    std::fs::write(&file, serde_json::to_string_pretty(&b1).unwrap()).unwrap();
    let out = rewardlab(&["analyze", path(&dir)]);
    assert!(
        line_with(
            &stderr(&out),
            &[
                "B1.json is marked withdrawn",
                "audit.jsonl",
                "does not say so"
            ],
        )
        .is_some(),
        "{out:?}"
    );
}

#[test]
fn an_edited_audit_line_is_named_by_status() {
    let dir = common::Temp::new();
    start(&dir, "B1");
    start(&dir, "B2");
    let file = dir.join("audit.jsonl");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.lines().all(|l| l.contains("\"prev\":")), "{text}");
    std::fs::write(&file, text.replacen("\"B1\"", "\"B7\"", 1)).unwrap();
    let out = rewardlab(&["status", path(&dir)]);
    assert!(
        line_with(&stderr(&out), &["audit.jsonl", "line 2"]).is_some(),
        "{out:?}"
    );
}

#[test]
fn a_stored_result_edited_by_hand_is_refused_when_the_record_is_opened() {
    let dir = common::Temp::new();
    let keys = dir.join("keys.txt");
    std::fs::write(
        &keys,
        format!("Enter\n{}", common::phase_keys(false, "PageDown Left")),
    )
    .unwrap();
    let sitting = || {
        rewardlab(&[
            "run",
            "--participant",
            "E1",
            "--group",
            "control",
            "--sessions",
            path(&dir),
            "--headless",
            "--allow-partial",
            "--keys",
            path(&keys),
        ])
    };
    let out = sitting();
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let file = dir.join("E1.json");
    let mut record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let armse = &mut record["phases"][0]["result"]["armse"];
    assert!(armse.as_f64().unwrap() > 1.0, "{armse}");
    *armse = serde_json::json!(0.0);
    std::fs::write(&file, serde_json::to_string_pretty(&record).unwrap()).unwrap();
    // The phase's result is learnt again from its answers before the record is reopened.
    std::fs::write(&keys, "Enter\n").unwrap();
    let out = sitting();
    assert_ne!(out.status.code(), Some(0), "{out:?}");
    assert!(
        line_with(&stderr(&out), &["E1.json", "phases[0].result.armse"]).is_some(),
        "{out:?}"
    );
}
