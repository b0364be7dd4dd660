//! What the program guarantees about records, tested against a real process where it matters:
//! saves go to `<sessions>/<ID>.json` of the locked ID only, links planted in the folder are
//! never followed, a failed save stops the session and says what is on disk, balanced
//! assignment holds under concurrent starts, and a record is checked wherever it is read.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use common::{complete_session, context, wait_for, wait_with_deadline};
use rewardlab::study::Status;
use rewardlab::study::{Group, Protocol, Record, Store};

fn rewardlab(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_rewardlab"));
    c.args(args).stdin(Stdio::null());
    c
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `run --headless` of `keys` for `id` in `sessions`.
fn headless(sessions: &Path, id: &str, keys: &str, extra: &[&str]) -> Command {
    let file = sessions.with_extension(format!("{id}.keys"));
    std::fs::write(&file, keys).unwrap();
    let mut c = rewardlab(&["run", "--participant", id, "--sessions", s(sessions)]);
    c.args(["--keys", s(&file), "--headless", "--allow-partial"])
        .args(extra);
    c
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A complete record of participant `id` in `dir`, saved the way the program saves.
fn complete(dir: &Path, id: &str, group: Group) -> PathBuf {
    let store = Store::open(dir).unwrap();
    let lock = store.lock(id).unwrap();
    let p = Protocol::default_protocol();
    store
        .save(&lock, &complete_session(&p, id, group, &|_, i| i.round()))
        .unwrap();
    store.path(id)
}

fn answered_on_disk(path: &Path) -> usize {
    let r: Record = serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
    r.answers().0
}

#[test]
fn a_copy_resumed_under_its_own_name_is_refused_and_nothing_is_rewritten() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let b = complete(&sessions, "B", Group::Target);
    let mut unfinished: Record = serde_json::from_slice(&std::fs::read(&b).unwrap()).unwrap();
    unfinished.status = Status::InProgress;
    unfinished.phases[8].result = None;
    unfinished.phases[8].pairs[7].reward = None;
    std::fs::write(&b, serde_json::to_vec(&unfinished).unwrap()).unwrap();
    let copy = sessions.join("B-backup.json");
    std::fs::copy(&b, &copy).unwrap();
    let (b_before, copy_before) = (std::fs::read(&b).unwrap(), std::fs::read(&copy).unwrap());
    let out = headless(&sessions, "B-backup", "Left Enter", &[])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("belongs to participant \"B\""),
        "{}",
        stderr(&out)
    );
    assert_eq!(std::fs::read(&b).unwrap(), b_before, "B.json untouched");
    assert_eq!(
        std::fs::read(&copy).unwrap(),
        copy_before,
        "the copy untouched"
    );
}

#[test]
fn a_participant_field_pointing_elsewhere_writes_nothing_there() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let y = complete(&sessions, "Y", Group::Control);
    let outside = dir.path().join("PWNED_rewardlab");
    let text = std::fs::read_to_string(&y).unwrap().replace(
        "\"participant\": \"Y\"",
        &format!("\"participant\": {:?}", s(&outside)),
    );
    std::fs::write(&y, text).unwrap();
    let out = headless(&sessions, "Y", "Enter", &[]).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(!outside.with_extension("json").exists());
}

#[cfg(unix)]
#[test]
fn links_planted_in_the_sessions_folder_are_not_followed_by_a_session() {
    use std::os::unix::fs::symlink;
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let p2 = complete(&sessions, "P2", Group::Target);
    let before = std::fs::read(&p2).unwrap();
    symlink("P2.json", sessions.join(".P3.json.tmp")).unwrap();
    let out = headless(
        &sessions,
        "P3",
        "Enter Enter Left Enter",
        &["--group", "control"],
    )
    .output()
    .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(std::fs::read(&p2).unwrap(), before, "P2's record untouched");
    assert_eq!(answered_on_disk(&sessions.join("P3.json")), 1);
    // A lock file that is a link: refused, and its target is never created.
    let x = dir.path().join("x");
    symlink(&x, sessions.join(".p4.lock")).unwrap();
    let out = headless(&sessions, "P4", "Enter", &[]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("symbolic link"), "{}", stderr(&out));
    assert!(!x.exists());
    // A record that is a link is refused, not resumed through.
    symlink("P3.json", sessions.join("P5.json")).unwrap();
    let out = headless(&sessions, "P5", "Enter", &[]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("symbolic link"), "{}", stderr(&out));
}

/// Confirms the first pair, then changes it again and again: a save at every Enter.
fn saving_forever() -> String {
    let mut keys = String::from("Enter Enter Enter\n");
    // 99,003 keys: just under the bound a key script may hold.
    keys += &"Backspace Left Enter\n".repeat(33_000);
    keys
}

#[test]
fn a_failed_save_stops_the_session_and_the_last_line_says_what_is_on_disk() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("s");
    let child = headless(&sessions, "F2", &saving_forever(), &["--group", "control"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Killed if the test fails before it ends: it would save forever.
    let child = common::Reaped(Some(child));
    let record = sessions.join("F2.json");
    wait_for("the first answer on disk", || {
        std::fs::read(&record)
            .ok()
            .and_then(|b| serde_json::from_slice::<Record>(&b).ok())
            .is_some_and(|r| r.answers().0 == 1)
    });
    // From now on every save fails: its temporary file's name is taken by a folder (made as
    // soon as no save is using the name).
    wait_for("the temporary file's name to be free", || {
        std::fs::create_dir(sessions.join(".F2.json.tmp")).is_ok()
    });
    let out = wait_with_deadline(child.into_inner());
    assert_eq!(out.status.code(), Some(1), "exit 1 for a failed save");
    let err = stderr(&out);
    assert!(err.contains("saving failed"), "{err}");
    let last = err.lines().last().unwrap();
    let on_disk: Record = serde_json::from_slice(&std::fs::read(&record).unwrap()).unwrap();
    let (answered, pairs) = on_disk.answers();
    assert!(
        last.contains(&format!("{answered} of {pairs} answers saved in")),
        "the last line says what is on disk: {last}"
    );
    assert!(last.contains("0 of 9 parts done"), "{last}");
}

#[test]
fn after_a_failed_save_the_screen_says_so_and_takes_no_answer() {
    use rewardlab::tui::{self as app, ScriptEvents};
    let dir = tempfile::tempdir().unwrap();
    // As on a terminal: the session stays on screen after the failure instead of exiting.
    let mut ctx = context(dir.path(), Some(Group::Control));
    ctx.wait_on_last_screen();
    let mut model = common::opened(&mut ctx, "G3", true);
    // The record's name becomes a folder in the way: the rename of the next save fails.
    let record = dir.path().join("G3.json");
    std::fs::remove_file(&record).unwrap();
    std::fs::create_dir_all(record.join("x")).unwrap();
    let mut terminal = ratatui::Terminal::new(ratatui::backend::TestBackend::new(80, 24)).unwrap();
    let keys = "Enter Enter Left Enter Left Enter Left Enter q y";
    let mut events = ScriptEvents::new(rewardlab::tui::parse_keys(keys).unwrap());
    let exit = app::run(&mut terminal, &mut events, &mut ctx, &mut model).unwrap();
    assert_eq!(
        exit,
        app::Exit::ScriptEnded,
        "q y did not quit: no key acts"
    );
    let screen = common::text(terminal.backend().buffer());
    assert!(screen.contains("could not be saved"), "{screen}");
    assert!(screen.contains("Ctrl+C"), "{screen}");
    let r = model.session().unwrap().record();
    assert_eq!(r.answers().0, 1, "no answer taken after the failure");
    assert!(model.save_failure().is_some());
    assert!(
        !dir.path().join(".G3.json.tmp").exists(),
        "no temporary file left"
    );
}
