//! `rewardlab run` as a process: headless key scripts, refused IDs, a locked record, a folder
//! that cannot be written, a bad key script, and kills at random instants that must leave a
//! whole record that resumes.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A fresh temporary folder, removed when the test ends.
fn temp(_name: &str) -> common::Temp {
    common::Temp::new()
}

fn rewardlab(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rewardlab"));
    c.args(args).stdin(Stdio::null());
    c
}

fn keys_file(dir: &Path, keys: &str) -> PathBuf {
    let path = dir.join("keys.txt");
    std::fs::write(&path, keys).unwrap();
    path
}

fn run_headless(dir: &Path, id: &str, group: &str, keys: &str) -> Output {
    let keys = keys_file(dir, keys);
    let sessions = dir.join("sessions");
    rewardlab(&[
        "run",
        "--participant",
        id,
        "--group",
        group,
        "--sessions",
        sessions.to_str().unwrap(),
        "--keys",
        keys.to_str().unwrap(),
        "--headless",
        "--allow-partial",
    ])
    .output()
    .unwrap()
}

fn full_keys(guided: bool) -> String {
    let mut keys = String::from("# welcome\nEnter\n");
    for phase in 0..9 {
        let per = if guided && (2..=6).contains(&phase) {
            "Left Enter Enter "
        } else {
            "Left Enter "
        };
        keys += &format!("Enter {} Enter\n", per.repeat(8));
    }
    keys
}

fn record(dir: &Path, id: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("sessions").join(format!("{id}.json"))).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn a_headless_script_runs_the_whole_study_for_each_group() {
    for (group, guided) in [("target", true), ("control", false)] {
        let dir = temp(&format!("full-{group}"));
        let out = run_headless(&dir, "P01", group, &full_keys(guided));
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let r = record(&dir, "P01");
        assert_eq!(r["status"], "complete");
        assert_eq!(r["group"], group);
        let phases = r["phases"].as_array().unwrap();
        assert_eq!(phases.len(), 9);
        for p in phases {
            assert!(
                p["pairs"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .all(|q| q["reward"] == -51.0)
            );
            assert_eq!(p["result"]["robot"]["outcome"], "completed");
        }
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("9 of 9 parts done"), "{stderr}");
    }
}

#[test]
fn ids_that_could_escape_the_folder_are_refused() {
    let dir = temp("bad-id");
    for bad in ["../escape", "a/b", "", "x".repeat(33).as_str(), "dot.json"] {
        let out = run_headless(&dir, bad, "target", "Enter");
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("not allowed"), "{bad:?}: {stderr}");
    }
    assert!(!dir.join("escape.json").exists());
    assert!(
        !dir.join("sessions").exists(),
        "a refused ID leaves no sessions folder"
    );
}

#[test]
fn a_second_process_on_the_same_participant_is_refused() {
    let dir = temp("lock");
    let store = rewardlab::study::Store::open(dir.join("sessions")).unwrap();
    let _held = store.lock("L1").unwrap();
    let out = run_headless(&dir, "L1", "target", "Enter Enter Enter");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("open in another rewardlab"));
    assert!(!dir.join("sessions/L1.json").exists(), "nothing written");
}

#[test]
fn a_sessions_folder_that_cannot_be_written_is_found_before_starting() {
    let dir = temp("unwritable");
    let file = dir.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let keys = keys_file(&dir, "Enter");
    let sessions = file.join("sessions");
    let out = rewardlab(&[
        "run",
        "--participant",
        "U1",
        "--sessions",
        sessions.to_str().unwrap(),
        "--keys",
        keys.to_str().unwrap(),
        "--headless",
        "--allow-partial",
    ])
    .output()
    .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("cannot be written") && stderr.contains("--sessions"),
        "{stderr}"
    );
}

#[test]
fn a_bad_key_script_is_refused_with_its_line() {
    let dir = temp("bad-keys");
    let out = run_headless(&dir, "K1", "target", "Enter\nEnter Entr\n");
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("line 2") && stderr.contains("Entr"),
        "{stderr}"
    );
}

#[test]
fn an_unknown_protocol_or_robot_is_refused() {
    let dir = temp("bad-args");
    let out = rewardlab(&[
        "run",
        "--protocol",
        "nosuch",
        "--sessions",
        dir.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("built-in protocols: rewards"));
    let out = rewardlab(&[
        "run",
        "--robot",
        "teapot",
        "--sessions",
        dir.to_str().unwrap(),
    ])
    .output()
    .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("teapot"));
}

/// Confirm the first pair, then re-rate it again and again: every Enter is a save, so a kill
/// lands in the middle of saving as often as not.
fn saving_forever() -> String {
    let mut keys = String::from("Enter Enter Enter\n");
    // 99,003 keys: just under the bound a key script may hold.
    keys += &"Backspace Left Enter\n".repeat(33_000);
    keys
}

/// Waits until the record of `id` in `sessions` holds an answer, polling for at most a minute
/// (the debug binary on a busy machine takes seconds where it usually takes milliseconds).
fn wait_for_an_answer(sessions: &Path, id: &str) {
    let path = sessions.join(format!("{id}.json"));
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        let answered = std::fs::read(&path)
            .ok()
            .and_then(|b| serde_json::from_slice::<rewardlab::study::Record>(&b).ok())
            .is_some_and(|r| r.answers().0 > 0);
        if answered {
            return;
        }
        assert!(Instant::now() < deadline, "no answer saved within a minute");
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn a_kill_at_any_instant_leaves_a_whole_record_that_resumes() {
    let dir = temp("kill");
    let keys = keys_file(&dir, &saving_forever());
    let sessions = dir.join("sessions");
    // Each kill lands a different time after the first answer is on disk: in the middle of a
    // save as often as not, since every Enter saves.
    for (round, after_ms) in [0u64, 7, 50, 230].into_iter().enumerate() {
        let child = rewardlab(&[
            "run",
            "--participant",
            "K9",
            "--group",
            "control",
            "--sessions",
            sessions.to_str().unwrap(),
            "--keys",
            keys.to_str().unwrap(),
            "--headless",
            "--allow-partial",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
        // Killed on drop too: if the wait fails, it must not go on saving forever.
        let mut child = common::Reaped(Some(child));
        wait_for_an_answer(&sessions, "K9");
        std::thread::sleep(Duration::from_millis(after_ms));
        child.child().kill().unwrap(); // SIGKILL
        child.child().wait().unwrap();
        let text = std::fs::read_to_string(sessions.join("K9.json")).unwrap();
        let r: rewardlab::study::Record = serde_json::from_str(&text)
            .unwrap_or_else(|e| panic!("round {round}: a torn record ({e})"));
        assert_eq!(r.participant, "K9");
        assert!(r.answers().0 > 0, "round {round}: the answer is kept");
    }
    // Resume: the first pair keeps its latest confirmed reward, and the session goes on.
    let keys2 = dir.join("more.txt");
    std::fs::write(&keys2, "Enter").unwrap();
    let out = rewardlab(&[
        "run",
        "--participant",
        "K9",
        "--sessions",
        sessions.to_str().unwrap(),
        "--keys",
        keys2.to_str().unwrap(),
        "--headless",
        "--allow-partial",
    ])
    .output()
    .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r = record(&dir, "K9");
    let pairs = r["phases"][0]["pairs"].as_array().unwrap();
    assert!(pairs[0]["reward"].is_number());
    assert!(
        pairs[1]["reward"].is_number(),
        "the resumed session rated the next pair"
    );
    assert!(r["sittings"].as_array().unwrap().len() >= 2);
}

#[test]
fn sigterm_and_sighup_stop_cleanly_and_keep_the_answers() {
    for signal in ["TERM", "HUP"] {
        let dir = temp(&format!("sig-{signal}"));
        let keys = keys_file(&dir, &saving_forever());
        let sessions = dir.join("sessions");
        let child = rewardlab(&[
            "run",
            "--participant",
            "T1",
            "--group",
            "control",
            "--sessions",
            sessions.to_str().unwrap(),
            "--keys",
            keys.to_str().unwrap(),
            "--headless",
            "--allow-partial",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
        let mut child = common::Reaped(Some(child));
        wait_for_an_answer(&sessions, "T1");
        let status = Command::new("kill")
            .args([&format!("-{signal}"), &child.child().id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let out = child.into_inner().wait_with_output().unwrap();
        assert!(out.status.success(), "a clean exit on SIG{signal}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains("stopped by a signal"), "{stderr}");
        let r = record(&dir, "T1");
        assert!(r["phases"][0]["pairs"][0]["reward"].is_number());
    }
}

#[test]
fn enrolled_ids_are_the_only_ones_a_study_accepts() {
    let dir = temp("enroll");
    let list = dir.join("ids.txt");
    let out = rewardlab(&["enroll", "--count", "3", "--out", list.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&list).unwrap();
    // The IDs are credentials: the list is its owner's only, and its header names no path.
    use std::os::unix::fs::PermissionsExt as _;
    let mode = std::fs::metadata(&list).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600);
    assert!(!text.contains(list.to_str().unwrap()), "{text}");
    let ids: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(ids.len(), 3);
    assert!(
        ids.iter()
            .all(|id| id.len() == "P01-ABCD-EFGH".len() && id.starts_with('P'))
    );
    // A list handed out is never overwritten.
    let again = rewardlab(&["enroll", "--count", "3", "--out", list.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(again.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&list).unwrap(), text);
    let keys = keys_file(&dir, "Enter\n");
    let sessions = dir.join("sessions");
    let run = |id: &str| {
        rewardlab(&[
            "run",
            "--participant",
            id,
            "--group",
            "control",
            "--enrolled",
            list.to_str().unwrap(),
            "--sessions",
            sessions.to_str().unwrap(),
            "--keys",
            keys.to_str().unwrap(),
            "--headless",
            "--allow-partial",
        ])
        .output()
        .unwrap()
    };
    // The number alone, as a guess would be, is refused before anything is made.
    let guess = run(&ids[0][..3]);
    assert_eq!(guess.status.code(), Some(2));
    let said = String::from_utf8_lossy(&guess.stderr);
    assert!(
        said.contains("not one of this study's participant IDs"),
        "{said}"
    );
    assert!(std::fs::read_dir(&sessions).map_or(true, |d| {
        d.flatten()
            .all(|e| !e.file_name().to_string_lossy().ends_with(".json"))
    }));
    // The ID as issued, typed in any case, opens.
    let ok = run(&ids[1].to_lowercase());
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
}

#[test]
fn a_script_that_ends_before_the_session_is_an_error_naming_where_it_stood() {
    let dir = temp("partial");
    let sessions = dir.join("sessions");
    let run = |id: &str, group: &str, keys: &str, extra: &[&str]| {
        let file = keys_file(&dir, keys);
        let mut args = vec![
            "run",
            "--participant",
            id,
            "--group",
            group,
            "--sessions",
            sessions.to_str().unwrap(),
            "--keys",
            file.to_str().unwrap(),
            "--headless",
        ];
        args.extend(extra);
        rewardlab(&args).output().unwrap()
    };
    // A control group's whole script played on a target participant falls out of step on the
    // first guided phase's feedback screens, and ends with the session part-way.
    let out = run("Q1", "target", &full_keys(false), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("the key script ended before the session did: participant Q1 was at"),
        "{stderr}"
    );
    assert!(stderr.contains("--allow-partial"), "{stderr}");
    assert_ne!(record(&dir, "Q1")["status"], "complete");
    // The same script for its own group is whole: exit 0 without the flag.
    let whole = temp("whole");
    let file = keys_file(&whole, &full_keys(false));
    let ws = whole.join("sessions");
    let out = rewardlab(&[
        "run",
        "--participant",
        "Q2",
        "--group",
        "control",
        "--sessions",
        ws.to_str().unwrap(),
        "--keys",
        file.to_str().unwrap(),
        "--headless",
    ])
    .output()
    .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A part-way script on purpose: --allow-partial, exit 0, where it stood said all the same.
    let out = run(
        "Q3",
        "control",
        "Enter Enter Left Enter",
        &["--allow-partial"],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("0 of 9 parts done, 1 of 72 answers saved"),
        "{stderr}"
    );
}

#[test]
fn one_script_with_next_plays_the_whole_study_for_either_group() {
    // `Next` where a screen without a choice may come: a guided phase's feedback screen for
    // the target group only, the robot's screens for both. An extra `Next` that reaches a
    // rating does nothing, so the script stays in step whatever the group.
    let mut keys = String::from("Next\n");
    for _ in 0..9 {
        keys += &format!("Next {} Next Next\n", "Left Enter Next ".repeat(8));
    }
    for (id, group) in [("N1", "target"), ("N2", "control")] {
        let dir = temp(&format!("next-{group}"));
        let file = keys_file(&dir, &keys);
        let sessions = dir.join("sessions");
        let out = rewardlab(&[
            "run",
            "--participant",
            id,
            "--group",
            group,
            "--sessions",
            sessions.to_str().unwrap(),
            "--keys",
            file.to_str().unwrap(),
            "--headless",
        ])
        .output()
        .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{group}: {stderr}");
        let r = record(&dir, id);
        assert_eq!(r["status"], "complete", "{group}");
        // Every pair got the one Left its script gave it: one step below where the slider
        // starts (-50 on the default protocol's scale of 1).
        let rewards: Vec<f64> = r["phases"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|p| p["pairs"].as_array().unwrap())
            .map(|p| p["reward"].as_f64().unwrap())
            .collect();
        assert_eq!(rewards, vec![-51.0; 72], "{group}");
    }
}

#[test]
fn next_on_a_rating_answers_nothing() {
    let dir = temp("next-rating");
    // Welcome, instructions, then Next on the first rating (refused), then Enter answers it.
    let out = run_headless(&dir, "N3", "control", "Next Next Next Next Enter");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r = record(&dir, "N3");
    let pairs = r["phases"][0]["pairs"].as_array().unwrap();
    let answered = pairs.iter().filter(|p| !p["reward"].is_null()).count();
    assert_eq!(
        answered, 1,
        "two Nexts on the rating answered nothing, Enter one"
    );
}
