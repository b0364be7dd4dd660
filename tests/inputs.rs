//! Every input answered in bounded time and memory: inputs that used to hang, crash or print
//! `null` are refused by field and line; `eval` streams (a result is out before the input ends);
//! closed and full output streams end the program with a message, not a panic; FIFOs, devices
//! and links are refused without blocking.

mod common;

use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use common::{eval_stdin, wait_with_deadline};

fn rewardlab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

const GOOD: &str =
    r#"{"skill": "S1", "pairs": [{"state": [10, -20], "action": [-5, 8]}], "starts": [[30, 30]]}"#;

#[test]
fn values_that_used_to_hang_or_print_null_are_refused_by_field() {
    let cases = [
        (
            r#"{"skill":{"kind":"line","alpha":0,"d":1e100},"pairs":[{"state":[0,0],"action":[0,0]}]}"#,
            "`d` must be within",
        ),
        (
            r#"{"skill":{"kind":"point","beta":1e155},"pairs":[{"state":[1,2],"action":[3,4]}]}"#,
            "`beta` must be greater than 0 and at most",
        ),
        (
            r#"{"skill":"S1","pairs":[{"state":[1,2],"action":[3,4],"reward":-1e308}]}"#,
            "pairs[0].reward",
        ),
    ];
    for (bad, says) in cases {
        let out = eval_stdin(format!("{GOOD}\n{bad}\n{GOOD}\n").as_bytes());
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let stdout = text(&out.stdout);
        assert_eq!(stdout.lines().count(), 2, "the good lines are evaluated");
        for line in stdout.lines() {
            let v: serde_json::Value = serde_json::from_str(line).unwrap();
            for key in ["ade", "armse", "atr", "atr_ideal", "regret"] {
                assert!(v[key].is_number(), "{key} in {line}");
            }
        }
        let err = text(&out.stderr);
        assert!(err.contains("line 2") && err.contains(says), "{err}");
    }
}

#[test]
fn a_line_that_is_not_utf8_is_named_and_the_others_are_evaluated() {
    let mut input = format!("{GOOD}\n").into_bytes();
    input.extend(b"{\"skill\": \"S\xff1\", \"pairs\": []}\n");
    input.extend(format!("{GOOD}\n").as_bytes());
    let out = eval_stdin(&input);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(text(&out.stdout).lines().count(), 2);
    let err = text(&out.stderr);
    assert!(err.contains("line 2") && err.contains("UTF-8"), "{err}");
}

#[test]
fn a_byte_order_mark_and_pretty_printed_objects_one_after_another_are_read() {
    let pretty = "{\n  \"skill\": \"S1\",\n  \"pairs\": [\n    {\"state\": [1, 2], \"action\": [3, 4]}\n  ]\n}\n";
    let mut input = b"\xEF\xBB\xBF".to_vec();
    input.extend(pretty.as_bytes());
    input.extend(pretty.as_bytes());
    let out = eval_stdin(&input);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout).lines().count(), 2);
}

#[test]
fn a_check_that_fails_in_a_pretty_printed_object_names_the_fields_line() {
    let input = "{\n  \"skill\": \"S1\",\n  \"pairs\": [\n    {\"state\": [1, 2], \"action\": [3, 4]},\n    {\n      \"state\": [90, 0],\n      \"action\": [0, 0]\n    }\n  ]\n}\n";
    let out = eval_stdin(input.as_bytes());
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("line 6") && err.contains("pairs[1].state"),
        "{err}"
    );
}

#[test]
fn eval_writes_each_result_before_the_input_ends() {
    let mut child = rewardlab()
        .args(["eval", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    writeln!(stdin, "{GOOD}").unwrap();
    stdin.flush().unwrap();
    // The input stays open: the first result must come anyway.
    let stdout = child.stdout.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = BufReader::new(stdout).read_line(&mut line);
        let _ = tx.send(line);
    });
    let line = rx.recv_timeout(Duration::from_secs(60));
    drop(stdin);
    let _ = child.wait();
    let line = line.expect("a result while the input was still open");
    assert!(line.contains("\"armse\""), "{line}");
}

#[test]
fn closed_or_full_output_streams_end_with_a_message_not_a_panic() {
    // `eval >&-`: refused before any work, not exit 0 with every result lost.
    let out = rewardlab()
        .args(["eval", "-"])
        .stdin(Stdio::null())
        .stdout(Stdio::from(std::fs::File::open("/dev/null").unwrap()))
        .output()
        .unwrap();
    assert!(out.status.success(), "an open stdout is fine");
    let sh = |script: &str| {
        let out = Command::new("sh")
            .args(["-c", script])
            .env("RL", env!("CARGO_BIN_EXE_rewardlab"))
            .output()
            .unwrap();
        (out.status.code(), text(&out.stderr))
    };
    let (code, err) = sh(&format!("echo '{GOOD}' | \"$RL\" eval - >&-"));
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("standard output is closed"), "{err}");
    // Every command whose results go to standard output, likewise.
    for command in [
        "analyze /nonexistent",
        "diagnose /nonexistent",
        "power --per-group 4 --cohorts 1",
        "design --skill S1",
        "robot list",
        "calibrate --out /tmp/never-written.json",
    ] {
        let (code, err) = sh(&format!("\"$RL\" {command} >&-"));
        assert_eq!(code, Some(2), "{command}: {err}");
        assert!(
            err.contains("standard output is closed"),
            "{command}: {err}"
        );
    }
    let (code, err) = sh(&format!("echo '{GOOD}' | \"$RL\" eval - > /dev/full"));
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("cannot write the results"), "{err}");
    // Errors to a full stderr: still exit 2, no panic (101).
    let (code, _) = sh("echo '{\"skill\": 1}' | \"$RL\" eval - 2> /dev/full");
    assert_eq!(code, Some(2));
    let (code, _) = sh("\"$RL\" analyze /nonexistent 2> /dev/full");
    assert_eq!(code, Some(2));
}

#[cfg(unix)]
#[test]
fn devices_fifos_and_links_are_refused_without_blocking() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("fifo");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let link = dir.path().join("link.jsonl");
    let real = dir.path().join("real.jsonl");
    std::fs::write(&real, GOOD).unwrap();
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let sessions = dir.path().join("s");
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let runs: Vec<(Vec<String>, &str)> = vec![
        (vec!["eval".into(), "/dev/zero".into()], "device"),
        (vec!["eval".into(), s(&fifo)], "FIFO"),
        (vec!["eval".into(), s(&link)], "symbolic link"),
        (
            vec![
                "run",
                "--participant",
                "Z",
                "--sessions",
                &s(&sessions),
                "--keys",
                "/dev/zero",
                "--headless",
                "--allow-partial",
            ]
            .into_iter()
            .map(String::from)
            .collect(),
            "device",
        ),
        (
            vec![
                "robot",
                "check",
                "--port",
                "/dev/null",
                "--uarm-calibration",
                "/dev/zero",
            ]
            .into_iter()
            .map(String::from)
            .collect(),
            "device",
        ),
        (
            vec![
                "run".into(),
                "--protocol".into(),
                s(&fifo),
                "--sessions".into(),
                s(&sessions),
            ],
            "FIFO",
        ),
    ];
    for (args, says) in runs {
        let child = rewardlab()
            .args(&args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let out = wait_with_deadline(child);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = text(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn a_results_file_that_cannot_be_written_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let records = dir.path().to_str().unwrap();
    // Found before the work: a folder that does not exist.
    let out = rewardlab()
        .args(["analyze", records, "--json", "/nonexistent/dir/table.jsonl"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("cannot write /nonexistent/dir/table.jsonl"),
        "{err}"
    );
    assert!(
        out.stdout.is_empty(),
        "refused before the analysis was printed"
    );
    // A full disk: the write fails and says which file.
    let out = rewardlab()
        .args([
            "power",
            "--per-group",
            "2",
            "--cohorts",
            "2",
            "--json",
            "/dev/full",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("cannot write /dev/full"), "{err}");
}

#[test]
fn diagnose_reads_the_file_it_is_given_whatever_its_name() {
    let dir = tempfile::tempdir().unwrap();
    let sim = dir.path().join("sim");
    let out = rewardlab()
        .args([
            "simulate",
            "--per-group",
            "1",
            "--out",
            sim.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    // A backup under a name that is no participant ID, and no `<stem>.json` beside it.
    let backup = dir.path().join("my record.bak");
    std::fs::copy(sim.join("sim-rewards-t0001.json"), &backup).unwrap();
    let out = rewardlab()
        .args(["diagnose", backup.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("sim-rewards-t0001"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn a_sessions_folder_error_says_its_cause_once() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "").unwrap();
    let out = rewardlab()
        .args(["run", "--participant", "X", "--sessions"])
        .arg(file.join("s"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert_eq!(err.matches("Not a directory").count(), 1, "{err}");
}

#[test]
fn an_endless_line_on_standard_input_ends_the_run_with_a_message() {
    // `eval - < /dev/zero`: no newline ever comes; the input is refused once a line has run on
    // past its bound, not at its end.
    let child = rewardlab()
        .args(["eval", "-"])
        .stdin(Stdio::from(std::fs::File::open("/dev/zero").unwrap()))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let out = wait_with_deadline(child);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("line 1 runs on"), "{err}");
}

#[test]
fn a_power_analysis_larger_than_a_lab_machine_holds_is_refused_before_it_starts() {
    let out = rewardlab()
        .args(["power", "--per-group", "10,100000", "--cohorts", "1"])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("1..=10000"),
        "{}",
        text(&out.stderr)
    );
    let help = rewardlab().args(["power", "--help"]).output().unwrap();
    assert!(text(&help.stdout).contains("126 MB at 10,000"));
}

#[test]
fn messages_about_files_and_folders_say_what_is_true_once() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("plain");
    std::fs::write(&file, "x").unwrap();
    let sessions = dir.path().join("sessions");
    let made = rewardlab()
        .args(["simulate", "--per-group", "1", "--out"])
        .arg(&sessions)
        .output()
        .unwrap();
    assert!(made.status.success());
    let link = dir.path().join("link");
    std::os::unix::fs::symlink(&sessions, &link).unwrap();
    // A symbolic link where a lock file goes: the program's own name, so no "give the file".
    std::os::unix::fs::symlink(&file, sessions.join(".l1.lock")).unwrap();
    let said = |args: &[&str]| {
        let out = rewardlab()
            .args(args)
            .stdin(Stdio::null())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        text(&out.stderr)
    };
    let s = |p: &std::path::Path| p.to_str().unwrap().to_string();
    for args in [
        vec!["export".into(), s(&sessions), "--out".into(), s(&file)],
        vec!["analyze".into(), "--sessions".into(), s(&file)],
    ] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let err = said(&args);
        assert!(err.contains("it is a file, not a folder"), "{err}");
        assert!(!err.contains("not a regular file"), "{err}");
    }
    let err = said(&["analyze", &s(&link)]);
    assert!(err.contains("it is a symbolic link"), "{err}");
    assert!(!err.contains("give the file itself"), "{err}");
    let keys = dir.path().join("keys.txt");
    std::fs::write(&keys, "Enter").unwrap();
    let err = said(&[
        "run",
        "--participant",
        "L1",
        "--group",
        "control",
        "--sessions",
        &s(&sessions),
        "--headless",
        "--keys",
        &s(&keys),
    ]);
    assert!(
        err.contains("lock file") && err.contains("symbolic link"),
        "{err}"
    );
    assert!(!err.contains("give the file itself"), "{err}");
    assert_eq!(err.matches("remove").count(), 1, "{err}");
}
