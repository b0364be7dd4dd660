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

/// The keys of a whole session of the default protocol, control group (no feedback screens).
fn whole_session_keys() -> String {
    let mut keys = String::from("Enter\n");
    for _ in 0..9 {
        keys += &common::phase_keys(false, "PageDown Left");
    }
    keys
}

/// The header's clock, `rewardlab monitor · 2026-12-21 19:58:09`.
fn clock(p: &pty::Pty) -> String {
    p.row(0)
        .split('·')
        .nth(1)
        .unwrap_or_default()
        .trim()
        .to_string()
}

/// A folder of `per_group` simulated records a group, made by `simulate`: their groups given,
/// so the folder has no allocation log.
fn simulated(per_group: u32, seed: u32) -> (common::Temp, std::path::PathBuf) {
    let dir = common::Temp::new();
    let sessions = dir.join("sessions");
    let made = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["simulate", "--per-group", &per_group.to_string()])
        .args([
            "--seed",
            &seed.to_string(),
            "--prefix",
            "sim-rewards",
            "--out",
        ])
        .arg(&sessions)
        .output()
        .unwrap();
    assert!(made.status.success(), "{made:?}");
    assert!(!sessions.join("allocation.jsonl").exists());
    (dir, sessions)
}

#[test]
fn the_monitor_shows_what_other_processes_do_to_a_folder_without_an_allocation_log() {
    let (dir, sessions) = simulated(3, 4);
    let program = env!("CARGO_BIN_EXE_rewardlab");
    let mut monitor = pty::Pty::spawn(
        &format!("{program} monitor {}", sessions.display()),
        &[("TERM", "xterm-256color")],
    );
    let shows = |p: &pty::Pty, text: &str| {
        p.screen
            .as_ref()
            .is_some_and(|s| s.screen().contents().contains(text))
    };
    // Every ID whole, each simulated record marked so.
    monitor.wait_screen("the six simulated records", |p| {
        shows(p, "6 participants") && shows(p, "sim-rewards-t0003 ")
    });
    let row_of = |p: &pty::Pty, id: &str| {
        (0..24)
            .map(|r| p.row(r))
            .find(|l| l.starts_with(id))
            .unwrap_or_default()
    };
    assert!(row_of(&monitor, "sim-rewards-c0001").ends_with("sim"));
    // Another process excludes one record: its row says so, with the reason.
    let excluded = std::process::Command::new(program)
        .args(["exclude", "sim-rewards-c0002", "--reason", "did not follow"])
        .arg("--sessions")
        .arg(&sessions)
        .output()
        .unwrap();
    assert!(excluded.status.success(), "{excluded:?}");
    // (At 80 columns the reason is cut to the room there is; `status` prints it whole.)
    monitor.wait_screen("the exclusion", |p| {
        row_of(p, "sim-rewards-c0002").contains("excluded: did not f…")
    });
    // The audit log's latest notices, on a key: the exclusion, by whom.
    monitor.send_burst(b"a");
    monitor.wait_screen("the audit notices", |p| {
        shows(p, "audit log") && shows(p, "sim-rewards-c0002 exclude marked")
    });
    // And a whole headless session, start to end, into the watched folder.
    let keys = dir.join("whole.keys");
    std::fs::write(&keys, whole_session_keys()).unwrap();
    let session = std::process::Command::new(program)
        .args([
            "run",
            "--participant",
            "H1",
            "--group",
            "control",
            "--headless",
            "--allow-partial",
        ])
        .arg("--keys")
        .arg(&keys)
        .arg("--sessions")
        .arg(&sessions)
        .output()
        .unwrap();
    assert!(session.status.success(), "{session:?}");
    monitor.wait_screen("the headless session finished", |p| {
        shows(p, "7 participants") && row_of(p, "H1 ").contains("finished")
    });
    assert!(row_of(&monitor, "H1 ").contains("72/72"));
    // The monitor still keeps time (it is not stuck reading), and `q` ends it at once.
    let before = clock(&monitor);
    monitor.wait_screen("the clock to move", |p| {
        let now = clock(p);
        !now.is_empty() && now != before
    });
    monitor.send_burst(b"q");
    let status = monitor.wait_exit("q");
    assert!(status.success(), "{status:?}");
}

#[test]
fn the_monitor_ends_at_once_on_sigterm_while_records_change_under_it() {
    let (_dir, sessions) = simulated(2, 5);
    let program = env!("CARGO_BIN_EXE_rewardlab");
    let mut monitor = pty::Pty::spawn(
        &format!("exec {program} monitor {}", sessions.display()),
        &[("TERM", "xterm-256color")],
    );
    monitor.wait_screen("the records", |p| p.row(1).contains("4 participants"));
    // Saves land in the folder as fast as a process can make them (temporary file renamed
    // over a record): the monitor reads them within its budget and still answers a signal.
    let record = std::fs::read(sessions.join("sim-rewards-c0001.json")).unwrap();
    for k in 0..50 {
        let tmp = sessions.join(format!(".save.{k}.tmp"));
        std::fs::write(&tmp, &record).unwrap();
        std::fs::rename(&tmp, sessions.join("sim-rewards-c0001.json")).unwrap();
    }
    let pid = monitor.child.id();
    assert!(
        std::process::Command::new("kill")
            .args(["-TERM", &pid.to_string()])
            .status()
            .unwrap()
            .success()
    );
    monitor.wait_exit("SIGTERM");
}

#[test]
fn with_poll_the_monitor_looks_at_the_folder_itself_and_sees_the_same() {
    let (_dir, sessions) = simulated(1, 6);
    let program = env!("CARGO_BIN_EXE_rewardlab");
    let mut monitor = pty::Pty::spawn(
        &format!("{program} monitor --poll {}", sessions.display()),
        &[("TERM", "xterm-256color")],
    );
    monitor.wait_screen("the records", |p| p.row(1).contains("2 participants"));
    let withdrawn = std::process::Command::new(program)
        .args(["withdraw", "sim-rewards-t0001", "--reason", "moved away"])
        .arg("--sessions")
        .arg(&sessions)
        .output()
        .unwrap();
    assert!(withdrawn.status.success(), "{withdrawn:?}");
    monitor.wait_screen("the withdrawal", |p| {
        (0..24).any(|r| {
            let row = p.row(r);
            row.starts_with("sim-rewards-t0001") && row.contains("withdrawn: moved aw")
        })
    });
    monitor.send_burst(b"q");
    monitor.wait_exit("q");
}

#[test]
fn the_monitor_names_a_log_behind_the_records_in_its_header() {
    let dir = common::Temp::new();
    let sessions = dir.join("sessions");
    let program = env!("CARGO_BIN_EXE_rewardlab");
    let keys = dir.join("k");
    std::fs::write(&keys, "Enter\n").unwrap();
    for id in ["B1", "B2"] {
        let out = std::process::Command::new(program)
            .args(["run", "--participant", id, "--headless", "--allow-partial"])
            .arg("--keys")
            .arg(&keys)
            .arg("--sessions")
            .arg(&sessions)
            .output()
            .unwrap();
        assert!(out.status.success(), "{out:?}");
    }
    // The log restored from a backup taken before B2 began.
    let log = sessions.join("allocation.jsonl");
    let first = std::fs::read_to_string(&log)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string();
    std::fs::write(&log, first + "\n").unwrap();
    let mut monitor = pty::Pty::spawn(
        &format!("{program} monitor {}", sessions.display()),
        &[("TERM", "xterm-256color")],
    );
    monitor.wait_screen("the disagreement", |p| {
        (0..6).any(|r| {
            p.row(r)
                .starts_with("! allocation.jsonl is behind the records: B2.json holds position 1")
        })
    });
    monitor.send_burst(b"q");
    assert!(monitor.wait_exit("q").success());
}
