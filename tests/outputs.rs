//! Results files the program writes (`--json`, `--csv`, `--svg`, `enroll --out`): never written
//! through a link, never blocked on a FIFO, and whole or not there at all.

#![cfg(target_os = "linux")]

mod common;

use std::path::Path;
use std::process::{Command, Stdio};

use common::{complete_session, wait_with_deadline};
use rewardlab::study::{Group, Protocol, Store};

/// One complete participant per group.
fn cohort(dir: &Path) {
    let store = Store::open(dir).unwrap();
    let lock = store.lock_folder().unwrap();
    let p = Protocol::default_protocol();
    for (id, g) in [("T1", Group::Target), ("C1", Group::Control)] {
        let r = complete_session(&p, id, g, &|_, ideal| (0.5 * ideal).clamp(-100.0, 0.0));
        store.save(&lock, &r).unwrap();
    }
}

fn rewardlab(args: &[&str]) -> std::process::Output {
    let child = Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_with_deadline(child)
}

fn mkfifo(path: &Path) {
    let made = Command::new("mkfifo").arg(path).status().unwrap();
    assert!(made.success());
}

#[test]
fn links_in_the_figure_and_table_folders_are_refused_and_their_targets_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    cohort(&sessions);
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, "keep me\n").unwrap();
    for (folder, name, flag) in [
        ("svg", "box_h1_S1_ade.svg", "--svg"),
        ("csv", "participants.csv", "--csv"),
    ] {
        let out_dir = dir.path().join(folder);
        std::fs::create_dir(&out_dir).unwrap();
        std::os::unix::fs::symlink("../victim.txt", out_dir.join(name)).unwrap();
        let out = rewardlab(&[
            "analyze",
            sessions.to_str().unwrap(),
            flag,
            out_dir.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains(name) && err.contains("symbolic link"), "{err}");
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me\n");
        let left: Vec<String> = std::fs::read_dir(&out_dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .filter(|n| n.ends_with(".tmp"))
            .collect();
        assert!(left.is_empty(), "no temporary file is left: {left:?}");
    }
}

#[test]
fn a_fifo_as_a_results_file_is_refused_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    cohort(&sessions);
    let fifo = dir.path().join("table.jsonl");
    mkfifo(&fifo);
    let out = rewardlab(&[
        "analyze",
        sessions.to_str().unwrap(),
        "--json",
        fifo.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("FIFO"), "{err}");
    // In a figure folder too.
    let svg = dir.path().join("svg");
    std::fs::create_dir(&svg).unwrap();
    mkfifo(&svg.join("box_h1_S1_ade.svg"));
    let out = rewardlab(&[
        "analyze",
        sessions.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("FIFO"), "{err}");
}

#[test]
fn an_enrolment_list_is_written_whole_or_not_at_all() {
    let dir = tempfile::tempdir().unwrap();
    let list = dir.path().join("ids.txt");
    // No file may grow past 1 KiB: the list of 1,000 IDs cannot be written. (SIGXFSZ is not
    // ignored here: the program must not die of it.)
    let script = format!(
        "ulimit -f 1; exec {} enroll --count 1000 --out {}",
        env!("CARGO_BIN_EXE_rewardlab"),
        list.display()
    );
    let out = Command::new("sh")
        .args(["-c", &script])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert!(left.is_empty(), "no partial list is left: {left:?}");
    // A folder that does not exist is named as the reason.
    let nowhere = dir.path().join("no-such-folder/ids.txt");
    let out = rewardlab(&["enroll", "--count", "3", "--out", nowhere.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("folder does not exist"), "{err}");
    assert!(!err.contains("never overwritten"), "{err}");
}
