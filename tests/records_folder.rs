//! The sessions folder as a whole: room for a record before anyone starts, balanced assignment
//! under concurrent starts, no record without a terminal, `simulate` kept out of participants'
//! folders, one record per participant in `analyze`, records checked wherever they are read, and
//! text from files escaped before it reaches a terminal.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use common::complete_session;
use rewardlab::study::Assignment;
use rewardlab::study::{Group, Protocol, Record, Store};

fn rewardlab(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rewardlab"));
    c.args(args).stdin(Stdio::null());
    c
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn complete(dir: &Path, id: &str, group: Group, reward: &dyn Fn(usize, f64) -> f64) -> PathBuf {
    let store = Store::open(dir).unwrap();
    let lock = store.lock(id).unwrap();
    let p = Protocol::default_protocol();
    store
        .save(&lock, &complete_session(&p, id, group, reward))
        .unwrap();
    store.path(id)
}

fn read(path: &Path) -> Record {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[cfg(unix)]
#[test]
fn a_folder_without_room_for_a_whole_record_is_found_before_the_session() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let keys = dir.path().join("k");
    std::fs::write(&keys, "Enter Enter Left Enter").unwrap();
    // No file may grow past 64 blocks (32–64 KiB): a record fits, a complete one may not.
    let script = format!(
        "trap '' XFSZ; ulimit -f 64; exec {} run --participant R1 --sessions {} --keys {} --headless --allow-partial",
        env!("CARGO_BIN_EXE_rewardlab"),
        s(&sessions),
        s(&keys)
    );
    let out = Command::new("sh")
        .args(["-c", &script])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains("cannot be written") && err.contains("room"),
        "{err}"
    );
    assert!(!sessions.join("R1.json").exists());
    let left: Vec<_> = std::fs::read_dir(&sessions).unwrap().collect();
    assert!(left.is_empty(), "the probe is removed: {left:?}");
    // Without the shell ignoring SIGXFSZ, the program is not killed by it (exit 153, no word):
    // the write fails, and that is said.
    let unsignalled = script.replacen("trap '' XFSZ; ", "", 1);
    let out = Command::new("sh")
        .args(["-c", &unsignalled])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("cannot be written"),
        "{}",
        stderr(&out)
    );
    let left: Vec<_> = std::fs::read_dir(&sessions).unwrap().collect();
    assert!(left.is_empty(), "the probe is removed: {left:?}");
}

#[test]
fn concurrent_starts_get_distinct_block_positions() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let keys = dir.path().join("k");
    // Welcome, instructions, one answer: then the script ends and the process leaves.
    std::fs::write(&keys, "Enter Enter Left Enter").unwrap();
    let children: Vec<_> = (0..20)
        .map(|i| {
            let id = format!("C{i:02}");
            rewardlab(&["run", "--participant", &id, "--sessions", s(&sessions)])
                .args(["--keys", s(&keys), "--headless", "--allow-partial"])
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for c in children {
        let out = c.wait_with_output().unwrap();
        assert!(out.status.success(), "{}", stderr(&out));
    }
    let mut positions = Vec::new();
    let mut targets = 0;
    for i in 0..20 {
        let r = read(&sessions.join(format!("C{i:02}.json")));
        let Assignment::Balanced { position, .. } = r.assignment else {
            panic!("balanced")
        };
        positions.push(position);
        targets += usize::from(r.group == Some(Group::Target));
    }
    positions.sort_unstable();
    assert_eq!(positions, (0..20).collect::<Vec<_>>());
    assert_eq!(targets, 10, "10 and 10");
    // Both logs' hash chains hold, each line linked to the one that really came before it
    // however the 20 processes' appends interleaved.
    let audit = std::fs::read_to_string(sessions.join("audit.jsonl")).unwrap();
    assert!(audit.lines().count() >= 20, "{audit}");
    assert_eq!(rewardlab::study::check_audit_chain(&audit), Ok(()));
    let log = std::fs::read_to_string(sessions.join("allocation.jsonl")).unwrap();
    let log = rewardlab::study::AllocationLog::parse(&log).unwrap();
    assert_eq!(log.allocations().count(), 20);
}

#[test]
fn run_without_a_terminal_creates_no_record() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let out = rewardlab(&["run", "--participant", "NT", "--sessions", s(&sessions)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("terminal"), "{}", stderr(&out));
    assert!(
        !sessions.join("NT.json").exists(),
        "no record, no position used"
    );
}

#[test]
fn simulate_validates_its_ids_and_keeps_out_of_participants_folders() {
    let dir = tempfile::tempdir().unwrap();
    let protocol = dir.path().join("p.json");
    let text = rewardlab::study::DEFAULT_PROTOCOL.replacen(
        "\"name\": \"rewards\"",
        "\"name\": \"../../ESCAPED\"",
        1,
    );
    assert!(text.contains("ESCAPED"));
    std::fs::write(&protocol, text).unwrap();
    let out_dir = dir.path().join("a/b/out");
    let out = rewardlab(&["simulate", "--per-group", "1", "--protocol", s(&protocol)])
        .args(["--out", s(&out_dir)])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    // Refused as the protocol is read: a protocol's name is an identifier.
    assert!(
        stderr(&out).contains("field `name`") && stderr(&out).contains("is not a name"),
        "{}",
        stderr(&out)
    );
    assert!(!dir.path().join("ESCAPED").exists() && !out_dir.exists());
    // A folder with a participant's record in it.
    let sessions = dir.path().join("s");
    let p01 = complete(&sessions, "P01", Group::Target, &|_, i| i.round());
    // As a person's session leaves it (the engine's teacher marks its sittings simulated).
    let mut r = read(&p01);
    r.sittings.iter_mut().for_each(|s| s.simulated = false);
    std::fs::write(&p01, serde_json::to_vec(&r).unwrap()).unwrap();
    let sim = |force: bool| {
        let mut c = rewardlab(&["simulate", "--per-group", "1", "--out", s(&sessions)]);
        if force {
            c.arg("--force");
        }
        c.output().unwrap()
    };
    let out = sim(false);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("P01.json") && stderr(&out).contains("--force"),
        "{}",
        stderr(&out)
    );
    assert!(!sessions.join("sim-rewards-t0001.json").exists());
    let out = sim(true);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(read(&sessions.join("sim-rewards-t0001.json")).simulated());
    // A folder of simulated records only takes more of them.
    let only_sim = dir.path().join("sim");
    for seed in ["1", "2"] {
        let out = rewardlab(&["simulate", "--per-group", "1", "--seed", seed])
            .args(["--out", s(&only_sim)])
            .output()
            .unwrap();
        let err = stderr(&out);
        assert!(
            out.status.success() || err.contains("already holds a record"),
            "{err}"
        );
    }
}

#[cfg(unix)]
#[test]
fn analyze_counts_one_record_per_participant() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    for i in 0..5 {
        let poor = move |_: usize, ideal: f64| (0.5 * ideal - 10.0 - i as f64).clamp(-100.0, 0.0);
        complete(&sessions, &format!("T{i}"), Group::Target, &poor);
        complete(&sessions, &format!("C{i}"), Group::Control, &poor);
    }
    // A copy under another name, a link, and the same ID in other letters.
    std::fs::copy(sessions.join("C0.json"), sessions.join("C0-copy.json")).unwrap();
    std::os::unix::fs::symlink("C1.json", sessions.join("C9.json")).unwrap();
    let c2 = std::fs::read_to_string(sessions.join("C2.json"))
        .unwrap()
        .replace("\"participant\": \"C2\"", "\"participant\": \"c2\"");
    std::fs::write(sessions.join("c2.json"), c2).unwrap();
    let out = rewardlab(&["analyze", s(&sessions), "--plain"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains("C0-copy.json") && err.contains("belongs to participant \"C0\""),
        "{err}"
    );
    assert!(
        err.contains("C9.json") && err.contains("symbolic link"),
        "{err}"
    );
    assert!(
        err.contains("two records") && err.contains("c2.json"),
        "{err}"
    );
    let cohort =
        rewardlab::analysis::load_cohort(&sessions, &Protocol::default_protocol()).unwrap();
    let controls = cohort
        .participants
        .iter()
        .filter(|p| p.group == Group::Control)
        .count();
    assert_eq!(
        controls, 4,
        "C0, C1, C3, C4: C2 has two records, both left out"
    );
}

#[test]
fn a_record_that_fails_its_check_is_named_and_never_rewritten() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let store = Store::open(&sessions).unwrap();
    // An unfinished record of another format version: refused at resume, left as it is.
    let lock = store.lock("V1").unwrap();
    let session = rewardlab::study::Session::new(
        Protocol::default_protocol(),
        "V1",
        Group::Target,
        Assignment::Given,
        "sim",
        1,
    );
    store.save(&lock, session.record()).unwrap();
    drop(lock);
    let path = sessions.join("V1.json");
    let text =
        std::fs::read_to_string(&path)
            .unwrap()
            .replacen("\"format\": 1", "\"format\": 99", 1);
    std::fs::write(&path, &text).unwrap();
    let keys = dir.path().join("k");
    std::fs::write(&keys, "Enter Enter Left Enter").unwrap();
    let out = rewardlab(&["run", "--participant", "V1", "--sessions", s(&sessions)])
        .args(["--keys", s(&keys), "--headless", "--allow-partial"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("format 99"), "{}", stderr(&out));
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        text,
        "never rewritten"
    );
    // A complete record whose ideal reward was edited: analyze and diagnose leave it out.
    let e1 = complete(&sessions, "E1", Group::Target, &|_, i| i.round());
    let mut r = read(&e1);
    r.phases[0].pairs[0].ideal_reward -= 20.0;
    std::fs::write(&e1, serde_json::to_vec_pretty(&r).unwrap()).unwrap();
    for args in [
        vec!["analyze", s(&sessions), "--plain"],
        vec!["diagnose", s(&e1)],
    ] {
        let out = rewardlab(&args).output().unwrap();
        let err = stderr(&out);
        assert!(
            err.contains("E1.json") && err.contains("pair 1: ideal reward"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn text_from_files_never_reaches_the_terminal_as_control_codes() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("evil.jsonl");
    // JSON escapes: the file is plain text, the skill's name it decodes to is not.
    std::fs::write(
        &input,
        r#"{"skill": "\u001b]0;pwned\u0007\u001b[2J", "pairs": []}"#,
    )
    .unwrap();
    let out = rewardlab(&["eval", s(&input)]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains("pwned"), "the error quotes the input: {err}");
    assert!(!err.contains('\u{1b}') && !err.contains('\u{7}'), "{err:?}");
    // A protocol whose name carries escape codes, through analyze's output.
    let protocol = dir.path().join("p.json");
    let text = rewardlab::study::DEFAULT_PROTOCOL.replacen(
        "\"name\": \"rewards\"",
        "\"name\": \"x\\u001b[2Jy\"",
        1,
    );
    std::fs::write(&protocol, text).unwrap();
    let out = rewardlab(&["analyze", s(dir.path()), "--protocol", s(&protocol)])
        .output()
        .unwrap();
    let all = format!("{}{}", String::from_utf8_lossy(&out.stdout), stderr(&out));
    assert!(all.contains("x\\u{1b}[2Jy"), "{all}");
    assert!(!all.contains('\u{1b}'), "{all:?}");
}
