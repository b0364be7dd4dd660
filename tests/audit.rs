//! The sessions folder's audit log: refused IDs, sessions opened and take-overs, with who asked
//! and from where, appended through the same link-refusing opens as the records.

#![cfg(target_os = "linux")]

mod common;

use std::process::Command;

use rewardlab::study::{
    AuditAction as Action, AuditEntry as Entry, AuditOutcome as Outcome, parse_audit as parse,
};

/// The keys that type `text` on the ID screen, then Enter.
fn typed(text: &str) -> String {
    let keys: Vec<String> = text.chars().map(String::from).collect();
    format!("{} Enter", keys.join(" "))
}

/// The keys that type `text` after a refusal of `before`, which stays on the screen to be
/// corrected: Backspace over it first.
fn retyped(before: &str, text: &str) -> String {
    format!(
        "{} {}",
        "Backspace ".repeat(before.chars().count()),
        typed(text)
    )
}

/// A headless run in `sessions` with `keys`, as the participant account over SSH.
fn run(sessions: &std::path::Path, keys: &str, extra: &[&str]) -> std::process::Output {
    let dir = sessions.parent().unwrap();
    let file = dir.join("keys.txt");
    std::fs::write(&file, keys).unwrap();
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args([
            "run",
            "--group",
            "control",
            "--headless",
            "--allow-partial",
            "--keys",
        ])
        .arg(&file)
        .arg("--sessions")
        .arg(sessions)
        .args(extra)
        .env("USER", "participant")
        .env("SSH_CONNECTION", "198.51.100.7 40022 192.0.2.1 22")
        .output()
        .unwrap()
}

fn log(sessions: &std::path::Path) -> Vec<Entry> {
    let (entries, skipped) = parse(&std::fs::read_to_string(sessions.join("audit.jsonl")).unwrap());
    assert_eq!(skipped, 0, "every line is an entry");
    entries
}

#[test]
fn refused_ids_and_opened_sessions_are_logged_with_who_and_where_from() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    let list = dir.path().join("ids.txt");
    std::fs::write(&list, "P01-ABCD-EFGH\n").unwrap();
    // A guess, an ID with a character no ID has, then the issued ID typed in lower case.
    let keys = format!(
        "{} {} {}",
        typed("P02-ABCD-EFGH"),
        retyped("P02-ABCD-EFGH", "a.b"),
        retyped("a.b", "p01-abcd-efgh")
    );
    let out = run(&sessions, &keys, &["--enrolled", list.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let entries = log(&sessions);
    let seen: Vec<_> = entries
        .iter()
        .map(|e| (e.id.as_str(), e.outcome, e.reason.as_deref()))
        .collect();
    assert_eq!(
        seen,
        [
            ("P02-ABCD-EFGH", Outcome::Refused, Some("not-enrolled")),
            ("a.b", Outcome::Refused, Some("invalid-id")),
            ("p01-abcd-efgh", Outcome::Started, None),
        ]
    );
    for e in &entries {
        assert_eq!(e.action, Action::Open);
        assert_eq!(e.origin.account.as_deref(), Some("participant"));
        assert_eq!(e.origin.from.as_deref(), Some("198.51.100.7:40022"));
        assert_eq!(e.origin.uid, rustix_uid());
        assert!(e.time.ends_with('Z') && e.time.len() == 24, "{}", e.time);
    }
    // The lower-case spelling opened the record of the ID as it was issued.
    assert!(sessions.join("P01-ABCD-EFGH.json").exists());
    assert!(!sessions.join("p01-abcd-efgh.json").exists());
}

/// This process's user ID, as the kernel says (the run is this user too).
fn rustix_uid() -> u32 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("Uid:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[test]
fn a_link_at_the_logs_name_is_refused_the_session_goes_on_and_the_experimenter_is_told() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    std::fs::create_dir(&sessions).unwrap();
    let elsewhere = dir.path().join("elsewhere.txt");
    std::fs::write(&elsewhere, "untouched\n").unwrap();
    std::os::unix::fs::symlink(&elsewhere, sessions.join("audit.jsonl")).unwrap();
    let out = run(&sessions, &typed("L1"), &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(std::fs::read_to_string(&elsewhere).unwrap(), "untouched\n");
    assert!(sessions.join("L1.json").exists(), "the session went on");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("audit log") && stderr.contains("link"),
        "{stderr}"
    );
}

#[test]
fn a_full_log_says_so_once_and_takes_no_more() {
    use rewardlab::study::AuditError;
    use rewardlab::study::{MAX_AUDIT_BYTES, Origin};
    let dir = tempfile::tempdir().unwrap();
    let store = rewardlab::study::Store::open(dir.path()).unwrap();
    let origin = Origin::new(Some("participant"), None, 1000, 1);
    let entry = |id: &str| Entry::new(&origin, 0, id, Action::Open, Outcome::Refused);
    store.log(&entry("A1")).unwrap();
    // Grown to a few bytes short of the limit (sparse: nothing is really written).
    let file = std::fs::OpenOptions::new()
        .write(true)
        .open(dir.path().join("audit.jsonl"))
        .unwrap();
    let first = file.metadata().unwrap().len();
    file.set_len(MAX_AUDIT_BYTES - 10).unwrap();
    drop(file);
    for id in ["B1", "B2", "B3"] {
        assert!(matches!(
            store.log(&entry(id)),
            Err(AuditError::Full { .. })
        ));
    }
    let (tail, _) = store.audit_tail(5).unwrap();
    let outcomes: Vec<_> = tail.iter().map(|e| e.outcome).collect();
    assert_eq!(outcomes, [Outcome::LogFull], "one line says it is full");
    let size = std::fs::metadata(dir.path().join("audit.jsonl"))
        .unwrap()
        .len();
    assert!(size > MAX_AUDIT_BYTES - 10 && size < MAX_AUDIT_BYTES + 1024 && first < 1024);
}

#[test]
fn the_tail_is_the_last_entries_read_from_the_end() {
    use rewardlab::study::Origin;
    let dir = tempfile::tempdir().unwrap();
    let store = rewardlab::study::Store::open(dir.path()).unwrap();
    assert_eq!(store.audit_tail(3).unwrap(), (Vec::new(), 0), "no log yet");
    let origin = Origin::new(None, None, 1000, 1);
    for n in 0..300 {
        let e = Entry::new(&origin, n, &format!("N{n}"), Action::Open, Outcome::Refused);
        store.log(&e).unwrap();
    }
    let (tail, skipped) = store.audit_tail(3).unwrap();
    let ids: Vec<_> = tail.iter().map(|e| e.id.as_str()).collect();
    assert_eq!((ids, skipped), (vec!["N297", "N298", "N299"], 0));
}

#[test]
fn an_entry_after_a_line_cut_short_begins_a_line_of_its_own_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    std::fs::create_dir(&sessions).unwrap();
    // The last write before a full disk (or a kill) stopped mid-line: no newline at the end.
    let whole = r#"{"time":"2026-12-01T00:00:00.000Z","uid":0,"pid":1,"id":"A1","action":"open","outcome":"started"}"#;
    let cut = format!("{whole}\n{{\"time\":\"2026-12-01T00:0");
    std::fs::write(sessions.join("audit.jsonl"), &cut).unwrap();
    let out = run(&sessions, &typed("B2"), &[]);
    assert!(out.status.success(), "{out:?}");
    let text = std::fs::read_to_string(sessions.join("audit.jsonl")).unwrap();
    // What was there is kept byte for byte; the new entry is a line of its own.
    assert!(text.starts_with(&cut), "{text}");
    let (entries, skipped) = parse(&text);
    assert_eq!(
        skipped, 1,
        "only the line cut short is not an entry: {text}"
    );
    let last = entries.last().unwrap();
    assert_eq!((last.id.as_str(), last.outcome), ("B2", Outcome::Started));
    assert!(
        last.after_cut_line,
        "the entry says the line before it was cut short"
    );
    assert!(!entries[0].after_cut_line);
    // The log was begun before the hash chain: its first linked line says how many lines came
    // before it and their SHA-256 (the cut one's bytes included, and the newline put after it).
    let begun = last.chain_begun.clone().expect("the chain begins here");
    assert_eq!(begun.earlier_lines, 2);
    assert_eq!(
        begun.earlier_sha256,
        rewardlab::study::sha256_hex(format!("{cut}\n").as_bytes())
    );
    let check = rewardlab::study::check_audit_chain;
    assert_eq!(check(&text), Ok(()));
    let out = run(&sessions, &typed("B3"), &[]);
    assert!(out.status.success(), "{out:?}");
    let text = std::fs::read_to_string(sessions.join("audit.jsonl")).unwrap();
    assert_eq!(check(&text), Ok(()), "{text}");
    // An edit of the lines before the chain is found where the chain begins; of a linked
    // line, at the line after it.
    let e = check(&text.replacen("\"A1\"", "\"A9\"", 1)).unwrap_err();
    use rewardlab::study::{AuditProblem, ChainError};
    assert_eq!(
        (e.line, e.problem),
        (3, AuditProblem::Chain(ChainError::BegunUnsaid(2)))
    );
    let b2 = text.lines().position(|l| l.contains("\"B2\"")).unwrap();
    let e = check(&text.replacen("\"B2\"", "\"B7\"", 1)).unwrap_err();
    assert_eq!(
        (e.line, e.problem),
        (b2 + 2, AuditProblem::Chain(ChainError::Broken))
    );
}

#[test]
fn without_user_set_the_account_is_the_user_ids_own_name() {
    let dir = tempfile::tempdir().unwrap();
    let sessions = dir.path().join("sessions");
    let file = dir.path().join("keys.txt");
    std::fs::write(&file, "Enter").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["run", "--participant", "U1", "--group", "control"])
        .args(["--headless", "--allow-partial", "--keys"])
        .arg(&file)
        .arg("--sessions")
        .arg(&sessions)
        .env_remove("USER")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // What the system says this user ID is called, asked of `id` rather than of the program.
    let id = Command::new("id").arg("-un").output().unwrap();
    let name = String::from_utf8(id.stdout).unwrap().trim().to_string();
    assert!(!name.is_empty());
    let entries = log(&sessions);
    assert!(!entries.is_empty());
    for e in &entries {
        assert_eq!(e.origin.account.as_deref(), Some(name.as_str()), "{e:?}");
    }
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sessions.join("U1.json")).unwrap()).unwrap();
    assert_eq!(record["sittings"][0]["account"], name.as_str());
}
