//! A participant's session held by a process that no longer answers (its connection died
//! without a word; here it is even stopped with SIGSTOP) is taken over by a second login: the
//! first saves and ends, the second resumes the record, and never are both writing.

#![cfg(target_os = "linux")]

mod common;
mod pty;

use std::process::Command;

use common::wait_for;

/// A first login's session on a terminal (`run --participant ARGS`, then `after` in its shell),
/// stopped with SIGSTOP once it shows the welcome: a connection dead without a word.
fn stopped_login(sessions: &std::path::Path, args: &str, after: &str) -> (pty::Pty, u32) {
    let first = format!(
        "{} run --participant {args} --sessions {} 2>/dev/null{after}",
        env!("CARGO_BIN_EXE_rewardlab"),
        sessions.display(),
    );
    let mut pty = pty::Pty::spawn(&first, &[("TERM", "xterm-256color")]);
    pty.wait_text("Welcome");
    let pid = pty::sessions_running(&sessions.display().to_string())[0];
    assert!(
        Command::new("kill")
            .args(["-STOP", &pid.to_string()])
            .status()
            .unwrap()
            .success()
    );
    (pty, pid)
}

#[test]
fn a_second_login_takes_over_a_stopped_session() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    let status = dir.path().join("first-status");
    // The first login: a session on a terminal, which then stops answering.
    let (mut pty, pid) = stopped_login(
        &sessions,
        "K1 --group control",
        &format!("; echo $? > {}", status.display()),
    );
    // The second login types the same ID, is asked, and takes it over.
    let keys = dir.path().join("keys.txt");
    std::fs::write(&keys, "K 1 Enter y Enter").unwrap();
    let second = Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["run", "--sessions", sessions.to_str().unwrap(), "--keys"])
        .arg(&keys)
        .arg("--headless")
        .arg("--allow-partial")
        .output()
        .unwrap();
    assert!(
        second.status.success(),
        "{}",
        String::from_utf8_lossy(&second.stderr)
    );
    // The first one saved and ended cleanly (it was woken to do so); it held the lock until it
    // was gone, so the second wrote only after it.
    wait_for("the first session to end", || {
        std::fs::read_to_string(&status).is_ok_and(|s| !s.trim().is_empty())
    });
    assert_eq!(std::fs::read_to_string(&status).unwrap().trim(), "0");
    let record: rewardlab::study::Record =
        serde_json::from_slice(&std::fs::read(sessions.join("K1.json")).unwrap()).unwrap();
    assert_eq!(
        record.sittings.len(),
        2,
        "the second login resumed the same record"
    );
    // The audit log tells the story: started by the first, found in use by the second, taken over.
    use rewardlab::study::{AuditAction as Action, AuditOutcome as Outcome};
    let log = std::fs::read_to_string(sessions.join("audit.jsonl")).unwrap();
    let (entries, _) = rewardlab::study::parse_audit(&log);
    let story: Vec<_> = entries
        .iter()
        .map(|e| (e.id.as_str(), e.action, e.outcome, e.origin.pid == pid))
        .collect();
    assert_eq!(
        story,
        [
            ("K1", Action::Open, Outcome::Started, true),
            ("K1", Action::Open, Outcome::InUse, false),
            ("K1", Action::TakeOver, Outcome::TakenOver, false),
        ]
    );
    let _ = pty.child.wait();
}

#[test]
fn a_second_login_with_the_id_on_the_command_line_is_offered_the_take_over() {
    // One account per participant runs `run --participant ID`: the same offer as the ID screen.
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    let (mut pty, _) = stopped_login(&sessions, "K2 --group target", "");
    let keys = dir.path().join("keys.txt");
    let second = |answer: &str| {
        std::fs::write(&keys, answer).unwrap();
        Command::new(env!("CARGO_BIN_EXE_rewardlab"))
            .args(["run", "--participant", "K2", "--sessions"])
            .arg(&sessions)
            .arg("--keys")
            .arg(&keys)
            .arg("--headless")
            .arg("--allow-partial")
            .output()
            .unwrap()
    };
    // Declined: nothing happens to the first, and the command says so (exit 2).
    let no = second("n");
    assert_eq!(no.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&no.stderr).contains("not taken over"));
    let yes = second("y Enter");
    assert!(
        yes.status.success(),
        "{}",
        String::from_utf8_lossy(&yes.stderr)
    );
    let record: rewardlab::study::Record =
        serde_json::from_slice(&std::fs::read(sessions.join("K2.json")).unwrap()).unwrap();
    assert_eq!(record.sittings.len(), 2, "taken over and resumed");
    let _ = pty.child.wait();
}
