//! The experimenter's monitor over a real session: a participant's screen change shows in the
//! monitor (a terminal of its own, as over SSH) without the monitor writing anything in the
//! folder or holding any lock; `status` prints the same once.

#![cfg(target_os = "linux")]

mod common;
mod pty;

use std::collections::BTreeMap;
use std::path::Path;

/// Every name in the folder with its size and modification time.
fn listing(dir: &Path) -> BTreeMap<String, (u64, std::time::SystemTime)> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| {
            let m = e.metadata().unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                (m.len(), m.modified().unwrap()),
            )
        })
        .collect()
}

/// Whether `pid` holds any lock on the machine.
fn holds_a_lock(pid: u32) -> bool {
    std::fs::read_to_string("/proc/locks")
        .unwrap()
        .lines()
        .any(|l| l.split_whitespace().nth(4) == Some(&pid.to_string()))
}

#[test]
fn the_monitor_follows_a_running_session_and_touches_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    let program = env!("CARGO_BIN_EXE_rewardlab");
    let mut session = pty::Pty::spawn(
        &format!(
            "{program} run --participant M1 --sessions {} 2>/dev/null",
            sessions.display()
        ),
        &[("TERM", "xterm-256color")],
    );
    session.wait_text("Welcome");
    let mut monitor = pty::Pty::spawn(
        &format!("{program} monitor {}", sessions.display()),
        &[("TERM", "xterm-256color")],
    );
    let shows = |p: &pty::Pty, text: &str| {
        p.screen
            .as_ref()
            .is_some_and(|s| s.screen().contents().contains(text))
    };
    monitor.wait_screen("M1 on the welcome", |p| {
        shows(p, "M1") && shows(p, "welcome")
    });
    let pid = pty::sessions_running("monitor")[0];
    // The participant moves on: the monitor shows the new screen (it follows the folder's
    // changes as they happen; the latency is measured in `rewardlab bench`).
    let before = listing(&sessions);
    session.send_burst(b"\r");
    monitor.wait_screen("M1 on the instructions", |p| shows(p, "P1 instructions"));
    assert!(
        shows(&monitor, "1 active"),
        "{}",
        monitor.screen.as_ref().unwrap().screen().contents()
    );
    assert!(!holds_a_lock(pid), "the monitor holds no lock");
    // Everything that changed in the folder is the session's own (its live report).
    let after = listing(&sessions);
    let changed: Vec<&String> = after
        .keys()
        .filter(|k| before.get(*k) != after.get(*k))
        .collect();
    assert_eq!(changed, [".m1.live"], "{before:?} {after:?}");
    monitor.send_burst(b"q");
    let _ = monitor.child.wait();
    session.send_burst(b"qy");
    let _ = session.child.wait();
    // Once the session has ended, the monitor's files alone: `status` changes nothing either.
    let quiet = listing(&sessions);
    let out = std::process::Command::new(program)
        .args(["status", "--json"])
        .arg(&sessions)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(listing(&sessions), quiet);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let row = &json["roster"]["rows"][0];
    assert_eq!(row["id"], "M1");
    assert_eq!(row["active"], false);
    assert_eq!(row["place"], "left: P1 instructions", "{row}");
    assert_eq!(json["flows"][0]["protocol"], "rewards");
}
