//! A participant's terminal that goes away (a dropped SSH connection: the pseudo-terminal's
//! master closed) ends the session at once and cleanly, whether or not a hang-up signal reaches
//! the program: no spinning on end-of-file, no abort from a message written to the dead
//! terminal, and the record whole.

#![cfg(target_os = "linux")]

mod common;
mod pty;

use std::process::{Command, Stdio};

use common::wait_for;

#[test]
fn a_terminal_that_goes_away_ends_the_session_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let status = dir.path().join("status");
    // The shell ignores SIGHUP (and so, as inherited, would a program that did not handle it):
    // only the terminal's end can stop the session.
    let inner = format!(
        "trap '' HUP; {} run --participant H1 --group control --sessions {} 2>{}; echo $? > {}",
        env!("CARGO_BIN_EXE_rewardlab"),
        sessions.display(),
        dir.path().join("stderr").display(),
        status.display()
    );
    // util-linux `script` runs the session on a pseudo-terminal of its own.
    let mut script = Command::new("script")
        .args(["-qfc", &inner, "/dev/null"])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("util-linux script");
    let record = sessions.join("H1.json");
    wait_for("the session to start", || record.exists());
    script.kill().unwrap(); // the terminal's master goes away
    script.wait().unwrap();
    wait_for("the session to end after its terminal went away", || {
        std::fs::read_to_string(&status).is_ok_and(|s| !s.trim().is_empty())
    });
    let code = std::fs::read_to_string(&status).unwrap();
    let said = std::fs::read_to_string(dir.path().join("stderr")).unwrap_or_default();
    assert_eq!(code.trim(), "0", "a clean exit, not an abort (134): {said}");
    let r: rewardlab::study::Record =
        serde_json::from_slice(&std::fs::read(&record).unwrap()).unwrap();
    assert_eq!(r.participant, "H1");
}

/// Seconds of CPU in a line of bash's `times` (`0m0.010s 0m0.004s`: user, then system).
fn cpu_seconds(line: &str) -> f64 {
    line.split_whitespace()
        .map(|t| {
            let (m, s) = t.trim_end_matches('s').split_once('m').unwrap();
            m.parse::<f64>().unwrap() * 60.0 + s.parse::<f64>().unwrap()
        })
        .sum()
}

#[test]
fn a_hang_up_then_a_dropped_terminal_costs_no_spinning() {
    // A dropped connection: the terminal closes and SIGHUP arrives with it. crossterm's reader
    // spins on the closed terminal; the program must end at once, not after its grace for
    // signals (1.5 s of a full core before). The test is the terminal: a pseudo-terminal whose
    // master it holds.
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("spin-sessions");
    let (status, times) = (dir.path().join("status"), dir.path().join("times"));
    let command = format!(
        "trap '' HUP; {} run --participant H2 --group control --sessions {} 2>/dev/null; echo $? > {}; times > {}",
        env!("CARGO_BIN_EXE_rewardlab"),
        sessions.display(),
        status.display(),
        times.display()
    );
    let mut pty = pty::Pty::spawn(&command, &[]);
    // The connection drops as soon as the first frame is there.
    wait_for("the first frame", || {
        pty.pump(false);
        pty.has(b"Welcome")
    });
    // sshd, losing the connection, sends SIGHUP and closes the terminal.
    let pid = pty::sessions_running(&sessions.display().to_string())[0];
    let hup = Command::new("kill")
        .args(["-HUP", &pid.to_string()])
        .status();
    assert!(hup.unwrap().success());
    let pty::Pty {
        master, mut child, ..
    } = pty;
    drop(master);
    wait_for("the session to end", || {
        std::fs::read_to_string(&times).is_ok_and(|s| s.lines().count() >= 2)
    });
    child.wait().unwrap();
    assert_eq!(std::fs::read_to_string(&status).unwrap().trim(), "0");
    // `times`' second line is the children's: the session's whole life, start-up included.
    let used = cpu_seconds(
        std::fs::read_to_string(&times)
            .unwrap()
            .lines()
            .nth(1)
            .unwrap(),
    );
    assert!(used < 0.5, "the session used {used} s of CPU");
}
