//! A participant's terminal that goes away (a dropped SSH connection: the pseudo-terminal's
//! master closed) ends the session at once and cleanly, whether or not a hang-up signal reaches
//! the program: no spinning on end-of-file, no abort from a message written to the dead
//! terminal, and the record whole.

#![cfg(target_os = "linux")]

mod common;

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
