use super::*;
use crate::study::engine::Session;
use std::fs;

use crate::study::protocol::{Group, Protocol};
use crate::study::record::Assignment;

fn fresh(id: &str) -> Record {
    let s = Session::new(
        Protocol::default_protocol(),
        id,
        Group::Target,
        Assignment::Given,
        "sim",
        1,
    );
    s.record().clone()
}

/// A record with its first pair answered.
fn answered_record(id: &str) -> Record {
    let mut r = fresh(id);
    r.phases[0].pairs[0].reward = Some(-50.0); // confirmed where the slider starts
    r
}

fn folder() -> (tempfile::TempDir, Store) {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(dir.path()).unwrap();
    (dir, store)
}

#[test]
fn a_save_goes_to_the_locked_ids_file_and_nowhere_else() {
    let (dir, store) = folder();
    let lock = store.lock("A1").unwrap();
    store.save(&lock, &fresh("A1")).unwrap();
    assert!(dir.path().join("A1.json").is_file());
    // A record of someone else is not written under this lock, wherever its field points.
    let mut forged = fresh("A1");
    forged.participant = "/PWNED_rewardlab".into();
    assert!(store.save(&lock, &forged).is_err());
    assert!(!Path::new("/PWNED_rewardlab.json").exists());
    let names: Vec<_> = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| !n.starts_with('.'))
        .collect();
    assert_eq!(names, ["A1.json"]);
}

#[test]
fn a_copy_under_another_name_is_refused_and_left_as_it_is() {
    let (dir, store) = folder();
    let lock = store.lock("B").unwrap();
    store.save(&lock, &answered_record("B")).unwrap();
    let copy = dir.path().join("B-backup.json");
    fs::copy(dir.path().join("B.json"), &copy).unwrap();
    let before = fs::read(&copy).unwrap();
    let e = store.load("B-backup").unwrap_err();
    assert!(
        matches!(e, StoreError::WrongParticipant { ref inside, .. } if inside == "B"),
        "{e}"
    );
    assert!(e.to_string().contains("B-backup.json"), "{e}");
    assert_eq!(fs::read(&copy).unwrap(), before);
}

#[cfg(unix)]
#[test]
fn links_planted_in_the_folder_are_never_written_through() {
    use std::os::unix::fs::symlink;
    let (dir, store) = folder();
    let d = dir.path();
    // P2 is complete; a temporary-file name of P3 points at it.
    let l2 = store.lock("P2").unwrap();
    store.save(&l2, &answered_record("P2")).unwrap();
    let p2 = fs::read(d.join("P2.json")).unwrap();
    symlink("P2.json", d.join(".P3.json.tmp")).unwrap();
    let l3 = store.lock("P3").unwrap();
    store.save(&l3, &fresh("P3")).unwrap();
    assert_eq!(fs::read(d.join("P2.json")).unwrap(), p2, "P2 untouched");
    assert_eq!(store.load("P3").unwrap().unwrap().participant, "P3");
    // A temporary-file name pointing out of the folder.
    let outside = tempfile::tempdir().unwrap();
    let victim = outside.path().join("victim.conf");
    fs::write(&victim, "keep me").unwrap();
    symlink(&victim, d.join(".P1.json.tmp")).unwrap();
    let l1 = store.lock("P1").unwrap();
    store.save(&l1, &fresh("P1")).unwrap();
    assert_eq!(fs::read_to_string(&victim).unwrap(), "keep me");
    // A lock file pointing out of the folder is refused and creates nothing.
    let x = outside.path().join("x");
    symlink(&x, d.join(".p4.lock")).unwrap();
    let e = store.lock("P4").unwrap_err();
    assert!(matches!(e, StoreError::BadLockFile { .. }), "{e}");
    assert!(!x.exists());
}

#[cfg(unix)]
#[test]
fn a_record_that_is_a_link_or_a_fifo_is_refused_without_blocking() {
    use std::os::unix::fs::symlink;
    let (dir, store) = folder();
    let d = dir.path();
    let l = store.lock("R").unwrap();
    store.save(&l, &answered_record("R")).unwrap();
    symlink("R.json", d.join("S.json")).unwrap();
    let e = store.load("S").unwrap_err().to_string();
    assert!(e.contains("symbolic link"), "{e}");
    let made = std::process::Command::new("mkfifo")
        .arg(d.join("F.json"))
        .status()
        .unwrap();
    assert!(made.success());
    let e = store.load("F").unwrap_err().to_string();
    assert!(e.contains("FIFO"), "{e}");
    let all = store.records();
    let ok: Vec<_> = all.iter().filter(|(_, r)| r.is_ok()).collect();
    assert_eq!(ok.len(), 1, "only R.json counts");
    assert_eq!(all.len(), 3);
}

#[test]
fn ids_that_differ_only_in_case_are_one_participant() {
    let (dir, store) = folder();
    let l = store.lock("LLM1").unwrap();
    store.save(&l, &answered_record("LLM1")).unwrap();
    assert!(matches!(store.lock("llm1"), Err(StoreError::Locked(_))));
    drop(l);
    let e = store.load("llm1").unwrap_err();
    assert!(e.to_string().contains("\"LLM1\""), "{e}");
    // Two such records in a folder (copied in by hand): both refused, each naming the other.
    let mut twin = answered_record("llm1");
    twin.phases[0].pairs[0].reward = Some(-50.0);
    fs::write(
        dir.path().join("llm1.json"),
        serde_json::to_vec(&twin).unwrap(),
    )
    .unwrap();
    let all = store.records();
    assert_eq!(all.len(), 2);
    for (path, r) in &all {
        let e = r.as_ref().unwrap_err().to_string();
        let other = if path.ends_with("LLM1.json") {
            "llm1.json"
        } else {
            "LLM1.json"
        };
        assert!(e.contains(other), "{e}");
    }
}

#[test]
fn a_failed_save_removes_its_temporary_file_and_keeps_the_record() {
    let (dir, store) = folder();
    let l = store.lock("T").unwrap();
    store.save(&l, &answered_record("T")).unwrap();
    // The rename over the record fails: the record's name is now a folder that is not empty.
    let record = dir.path().join("T.json");
    let kept = fs::read(&record).unwrap();
    fs::rename(&record, dir.path().join("kept.bak")).unwrap();
    fs::create_dir_all(record.join("in-the-way")).unwrap();
    let e = store.save(&l, &answered_record("T")).unwrap_err();
    assert!(matches!(e, StoreError::Save { .. }), "{e}");
    assert!(
        !dir.path().join(".T.json.tmp").exists(),
        "no temporary file left"
    );
    assert_eq!(fs::read(dir.path().join("kept.bak")).unwrap(), kept);
}

#[test]
fn a_folder_without_a_log_gets_one_built_once_from_its_records() {
    let (dir, store) = folder();
    let protocol = Protocol::default_protocol();
    for (id, position) in [("Q1", 0), ("Q3", 2)] {
        let mut r = answered_record(id);
        r.assignment = balanced(position);
        let spec = protocol.file.assignment;
        r.group = Some(crate::study::block_group(
            position,
            spec.block_size,
            spec.seed,
        ));
        let l = store.lock(id).unwrap();
        store.save(&l, &r).unwrap();
    }
    let first = store.ensure_allocation_log(0).unwrap();
    assert_eq!(first.rebuilt_from, Some(2));
    assert_eq!(first.log.allocations().count(), 2);
    // Once: the second look reads the log.
    assert_eq!(store.ensure_allocation_log(0).unwrap().rebuilt_from, None);
    let (_, a) = store.allocate(&protocol, "Q4", None, 1).unwrap();
    assert_eq!(a, balanced(3), "after the last position the records held");
    // The log is refused, naming its line, once edited against its rules; nothing is allocated.
    let log = dir.path().join(crate::study::ALLOCATION_LOG);
    let text = fs::read_to_string(&log).unwrap();
    fs::write(&log, text.replace("\"position\":3", "\"position\":1")).unwrap();
    let e = store.allocate(&protocol, "Q5", None, 2).unwrap_err();
    assert!(e.to_string().contains("line 4"), "{e}");
}

#[test]
fn records_that_hold_no_position_leave_nothing_to_rebuild() {
    // A consent-first start (pending) and a given group: no position was ever taken, so the
    // log begins with the first allocation, not with a line saying it was rebuilt.
    let (_dir, store) = folder();
    for (id, assignment) in [("W1", Assignment::Pending), ("G1", Assignment::Given)] {
        let mut r = fresh(id);
        r.assignment = assignment;
        let l = store.lock(id).unwrap();
        store.save(&l, &r).unwrap();
    }
    let read = store.ensure_allocation_log(0).unwrap();
    assert_eq!((read.rebuilt_from, read.log.entries().len()), (None, 0));
    // Begun empty, so that the next start reads the log, not the records.
    let begun = store.allocation_log().unwrap().map(|l| l.entries().len());
    assert_eq!(begun, Some(0));
    store
        .allocate(&Protocol::default_protocol(), "W1", None, 1)
        .unwrap();
    let log = store.allocation_log().unwrap().unwrap();
    assert!(
        matches!(log.entries(), [crate::study::AllocationEntry::Allocated(a)] if a.participant == "W1"),
        "{log:?}"
    );
}

fn balanced(position: usize) -> Assignment {
    let spec = Protocol::default_protocol().file.assignment;
    Assignment::Balanced {
        position,
        block_size: spec.block_size,
        seed: spec.seed,
    }
}

#[test]
fn ids_are_validated() {
    for bad in ["", "-x", "../x", "a/b", "a.b", "a b", &"x".repeat(33)] {
        assert!(validate_id(bad).is_err(), "{bad:?}");
    }
    for good in ["P01", "x-1", "A_b", &"x".repeat(32)] {
        assert!(validate_id(good).is_ok(), "{good:?}");
    }
    // A refused ID is quoted briefly, never echoed whole (a pasted megabyte, 150 digits).
    let long = "1".repeat(150);
    let msg = validate_id(&long).unwrap_err().to_string();
    assert!(msg.len() < 250 && msg.contains("…"), "{msg}");
}
