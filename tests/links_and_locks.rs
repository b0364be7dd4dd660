//! Records that hold against what can be done to the sessions folder while the program runs: a
//! hard link planted at a lock's name, a lock file deleted under a running session, the folder
//! moved away and a link put in its place, and a lock file whose text names another process.

#![cfg(target_os = "linux")]

mod common;
mod pty;

use std::path::Path;
use std::process::{Command, Output, Stdio};

use common::complete_session;
use rewardlab::study::StoreError;
use rewardlab::study::{Group, Protocol, Store};

fn rewardlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A complete record of `id` in `dir`; returns its bytes.
fn finished(dir: &Path, id: &str) -> Vec<u8> {
    let store = Store::open(dir).unwrap();
    let lock = store.lock(id).unwrap();
    let p = Protocol::default_protocol();
    store
        .save(&lock, &complete_session(&p, id, Group::Target, &|_, r| r))
        .unwrap();
    std::fs::read(dir.join(format!("{id}.json"))).unwrap()
}

#[test]
fn a_hard_link_at_a_lock_name_is_refused_and_the_file_behind_it_is_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let before = finished(&sessions, "T1");
    let outside = dir.path().join("outside.conf");
    std::fs::write(&outside, "keep me\n").unwrap();
    std::fs::hard_link(sessions.join("T1.json"), sessions.join(".p4.lock")).unwrap();
    std::fs::hard_link(&outside, sessions.join(".p5.lock")).unwrap();
    let keys = dir.path().join("k");
    std::fs::write(&keys, "Enter Enter Left Enter").unwrap();
    for id in ["P4", "P5"] {
        let args = [
            "run",
            "--participant",
            id,
            "--group",
            "target",
            "--sessions",
            s(&sessions),
            "--keys",
            s(&keys),
            "--headless",
            "--allow-partial",
        ];
        let out = rewardlab(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("hard links") && err.contains(".p"), "{err}");
        assert!(!sessions.join(format!("{id}.json")).exists());
    }
    assert_eq!(std::fs::read(sessions.join("T1.json")).unwrap(), before);
    assert_eq!(std::fs::read_to_string(&outside).unwrap(), "keep me\n");
}

#[test]
fn a_session_whose_lock_was_deleted_saves_no_more_and_the_next_holder_keeps_its_record() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(dir.path()).unwrap();
    let p = Protocol::default_protocol();
    let first = store.lock("L1").unwrap();
    let record = complete_session(&p, "L1", Group::Target, &|_, r| r);
    store.save(&first, &record).unwrap();
    std::fs::remove_file(dir.path().join(".l1.lock")).unwrap();
    // A second login now gets a lock of its own, and saves.
    let second = store.lock("L1").unwrap();
    let mut newer = record.clone();
    newer.sittings[0].started_ms += 1;
    store.save(&second, &newer).unwrap();
    let kept = std::fs::read(store.path("L1")).unwrap();
    // The first session's next save is refused, and the second's record stays.
    let refused = store.save(&first, &record);
    assert!(
        matches!(refused, Err(StoreError::LockLost { .. })),
        "{refused:?}"
    );
    let msg = refused.unwrap_err().to_string();
    assert!(msg.contains("removed or replaced"), "{msg}");
    assert_eq!(std::fs::read(store.path("L1")).unwrap(), kept);
    // A lock deleted and not replaced refuses the save too.
    std::fs::remove_file(dir.path().join(".l1.lock")).unwrap();
    assert!(matches!(
        store.save(&second, &newer),
        Err(StoreError::LockLost { .. })
    ));
}

#[test]
fn a_sessions_folder_moved_and_replaced_by_a_link_keeps_the_saves_in_the_folder_opened() {
    let dir = tempfile::tempdir().unwrap();
    let s2 = dir.path().join("s2");
    let elsewhere = dir.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    let store = Store::open(&s2).unwrap();
    let lock = store.lock("D2").unwrap();
    let p = Protocol::default_protocol();
    let record = complete_session(&p, "D2", Group::Control, &|_, r| r);
    store.save(&lock, &record).unwrap();
    std::fs::rename(&s2, dir.path().join("s2.moved")).unwrap();
    std::os::unix::fs::symlink(&elsewhere, &s2).unwrap();
    store.save(&lock, &record).unwrap();
    assert_eq!(
        std::fs::read_dir(&elsewhere).unwrap().count(),
        0,
        "nothing is written through the link"
    );
    assert!(dir.path().join("s2.moved/D2.json").exists());
    // A sessions folder that is itself a link is refused when opened.
    let err = Store::open(&s2).unwrap_err().to_string();
    assert!(err.contains("symbolic link"), "{err}");
}

#[test]
fn take_over_asks_the_kernel_who_holds_the_lock_not_the_lock_files_text() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    // B's session runs on a terminal.
    let first = format!(
        "exec {} run --participant B --group control --sessions {} 2>/dev/null",
        env!("CARGO_BIN_EXE_rewardlab"),
        sessions.display(),
    );
    let mut pty = pty::Pty::spawn(&first, &[("TERM", "xterm-256color")]);
    pty.wait_text("Welcome");
    let b = pty::sessions_running(&sessions.display().to_string())[0];
    // A's record is held by this test (not a rewardlab), and A's lock file names B.
    let store = Store::open(&sessions).unwrap();
    let held = store.lock("A").unwrap();
    std::fs::write(sessions.join(".a.lock"), format!("{b}\n")).unwrap();
    let keys = dir.path().join("keys.txt");
    std::fs::write(&keys, "A Enter y Enter").unwrap();
    let out = rewardlab(&[
        "run",
        "--sessions",
        s(&sessions),
        "--keys",
        s(&keys),
        "--headless",
        "--allow-partial",
    ]);
    assert!(
        !sessions.join("A.json").exists(),
        "A is not taken over: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        matches!(store.lock("B"), Err(StoreError::Locked(_))),
        "B still holds its record"
    );
    assert_eq!(
        pty::sessions_running(&sessions.display().to_string()),
        vec![b],
        "B's session is never signalled"
    );
    assert!(pty.child.try_wait().unwrap().is_none());
    drop(held);
    let _ = pty.child.kill();
    let _ = Command::new("kill").arg(b.to_string()).status();
    let _ = pty.child.wait();
}

#[test]
fn a_lock_that_is_a_folder_is_named_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(dir.path()).unwrap();
    std::fs::create_dir(dir.path().join(".f1.lock")).unwrap();
    let e = store.lock("F1").unwrap_err();
    assert!(matches!(e, StoreError::BadLockFile { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains(".f1.lock") && msg.contains("a folder") && !msg.contains("cannot be written"),
        "{msg}"
    );
}

#[test]
fn a_running_session_whose_lock_is_deleted_stops_taking_answers_and_says_so() {
    use rewardlab::tui::{self as app, ScriptEvents};
    let dir = tempfile::tempdir().unwrap();
    let mut ctx = common::context(dir.path(), Some(Group::Target));
    ctx.wait_on_last_screen();
    let mut model = common::opened(&mut ctx, "L2", true);
    let kept = std::fs::read(dir.path().join("L2.json")).unwrap();
    // Deleted by hand, then a second login's lock in its place.
    std::fs::remove_file(dir.path().join(".l2.lock")).unwrap();
    let second = Store::open(dir.path()).unwrap().lock("L2").unwrap();
    let mut terminal = ratatui::Terminal::new(ratatui::backend::TestBackend::new(80, 24)).unwrap();
    let keys = "Enter Enter Left Enter Left Enter q y";
    let mut events = ScriptEvents::new(rewardlab::tui::parse_keys(keys).unwrap());
    let exit = app::run(&mut terminal, &mut events, &mut ctx, &mut model).unwrap();
    assert_eq!(
        exit,
        app::Exit::ScriptEnded,
        "no key acts after the refusal"
    );
    let screen = common::text(terminal.backend().buffer());
    assert!(screen.contains("could not be saved"), "{screen}");
    let why = model.save_failure().unwrap().to_string();
    assert!(why.contains("removed or replaced"), "{why}");
    assert_eq!(
        std::fs::read(dir.path().join("L2.json")).unwrap(),
        kept,
        "the record the other login holds is untouched"
    );
    drop(second);
}
