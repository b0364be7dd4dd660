//! Opening a participant: the rules alone, then with a folder (the lock, the record on disk,
//! the balance).

use super::*;

fn request<'a>(id: &'a str, protocol: &'a Protocol, group: Option<Group>) -> OpenRequest<'a> {
    OpenRequest {
        id,
        protocol,
        protocol_given: false,
        group,
        robot: "sim",
        now_ms: 5,
        enrolled: None,
        take_over: false,
        by: &NOBODY,
        pilot: false,
    }
}

static NOBODY: RunBy = RunBy {
    account: None,
    host: None,
    scripted: false,
};

/// A record of `p` in `group`, with its first pair answered (or none).
fn record(p: &Protocol, group: Group, assignment: Assignment, answered: bool) -> Record {
    let s = Session::new(p.clone(), "R1", group, assignment, "sim", 0);
    let mut r = s.record().clone();
    if answered {
        r.phases[0].pairs[0].reward = Some(-50.0); // where the slider starts
    }
    r
}

fn drawn(p: &Protocol) -> Assignment {
    Assignment::Balanced {
        position: 3,
        block_size: p.file.assignment.block_size,
        seed: p.file.assignment.seed,
    }
}

#[test]
fn the_rules_decide_without_a_folder() {
    let p = Protocol::default_protocol();
    let req = request("R1", &p, None);
    // No record: a new session, its group left to the balance.
    let plan = decide(&req, "R1", None).unwrap();
    assert!(matches!(plan, Plan::Start { group: None, .. }), "{plan:?}");
    // Answered: resumed, in its own group.
    let r = record(&p, Group::Target, Assignment::Given, true);
    let Plan::Resume(s, _) = decide(&req, "R1", Some(r)).unwrap() else {
        panic!("an answered record resumes")
    };
    assert_eq!(s.record().group, Some(Group::Target));
    assert_eq!(s.record().sittings.len(), 2, "a new sitting");
    // Unanswered with a given group: resumed (a drawn one too: the next test).
    let given = record(&p, Group::Control, Assignment::Given, false);
    assert!(matches!(
        decide(&req, "R1", Some(given)).unwrap(),
        Plan::Resume(..)
    ));
    // The other group asked for, or another protocol: refused.
    let answered = record(&p, Group::Control, Assignment::Given, true);
    let other = request("R1", &p, Some(Group::Target));
    let e = decide(&other, "R1", Some(answered.clone())).unwrap_err();
    assert!(
        matches!(e, OpenError::OtherGroup { was: "control", .. }),
        "{e}"
    );
    let mut renamed = p.file.clone();
    renamed.name = "pilot".into();
    let renamed = Protocol::build(renamed).unwrap();
    let given = OpenRequest {
        protocol_given: true,
        ..request("R1", &renamed, None)
    };
    let e = decide(&given, "R1", Some(answered.clone())).unwrap_err();
    assert!(matches!(e, OpenError::OtherProtocol { .. }), "{e}");
    // Finished is said first, even when the group asked for is wrong too.
    let mut done = answered;
    done.status = Status::Complete;
    let e = decide(&other, "R1", Some(done)).unwrap_err();
    assert!(matches!(e, OpenError::Finished(_)), "{e}");
}

#[test]
fn an_enrolled_study_takes_its_ids_in_any_case_and_no_other() {
    let p = Protocol::default_protocol();
    let list = Enrolment::parse("P01-ABCD-EFGH\n").unwrap();
    let with_list = |id| OpenRequest {
        enrolled: Some(&list),
        ..request(id, &p, None)
    };
    assert_eq!(
        participant(&with_list("p01-abcd-efgh")).unwrap(),
        "P01-ABCD-EFGH"
    );
    let e = participant(&with_list("P01")).unwrap_err();
    assert!(matches!(e, OpenError::NotEnrolled(_)), "{e}");
    let e = participant(&request("../x", &p, None)).unwrap_err();
    assert!(matches!(e, OpenError::Store(_)), "{e}");
}

#[test]
fn with_a_list_only_its_ids_open_and_nothing_is_made_for_another() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(dir.path()).unwrap();
    let p = Protocol::default_protocol();
    let list = Enrolment::parse("P01-ABCD-EFGH\n").unwrap();
    let with_list = |id| OpenRequest {
        enrolled: Some(&list),
        ..request(id, &p, Some(Group::Control))
    };
    let e = open(&store, with_list("P01")).unwrap_err();
    assert!(matches!(e, OpenError::NotEnrolled(_)), "{e}");
    assert!(
        store.load("P01").unwrap().is_none(),
        "no record for a refused ID"
    );
    // Typed in lower case, the record has the ID as it was issued.
    let opened = open(&store, with_list("p01-abcd-efgh")).unwrap();
    assert_eq!(opened.session.record().participant, "P01-ABCD-EFGH");
    assert!(store.path("P01-ABCD-EFGH").exists());
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".json"))
        .collect();
    assert_eq!(names, ["P01-ABCD-EFGH.json"]);
}

#[test]
fn a_new_participant_is_on_disk_and_locked_when_opened() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(dir.path()).unwrap();
    let p = Protocol::default_protocol();
    let opened = open(&store, request("N1", &p, Some(Group::Target))).unwrap();
    assert_eq!(opened.lock.participant(), Some("N1"));
    assert_eq!(store.load("N1").unwrap().unwrap(), *opened.session.record());
    assert!(matches!(store.lock("N1"), Err(StoreError::Locked(_))));
}

#[test]
fn a_finished_or_mismatched_session_is_refused_and_left_as_it_is() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(dir.path()).unwrap();
    let p = Protocol::default_protocol();
    let mut teacher = |s: &Session, phase: usize, pair: usize| {
        s.record().phases[phase].pairs[pair].ideal_reward.round()
    };
    let done =
        crate::study::run_session(&p, "F1", Group::Control, Assignment::Given, &mut teacher, 0);
    store.save(&store.lock("F1").unwrap(), &done).unwrap();
    let before = std::fs::read(store.path("F1")).unwrap();
    // Finished is said first, even when the group asked for is wrong too.
    let e = open(&store, request("F1", &p, Some(Group::Target))).unwrap_err();
    assert!(matches!(e, OpenError::Finished(_)), "{e}");
    assert_eq!(std::fs::read(store.path("F1")).unwrap(), before);
    // An unfinished session in the other group.
    let fresh = Session::new(p.clone(), "G1", Group::Control, Assignment::Given, "sim", 0);
    let mut r = fresh.record().clone();
    r.phases[0].pairs[0].reward = Some(-50.0); // where the slider starts
    store.save(&store.lock("G1").unwrap(), &r).unwrap();
    let e = open(&store, request("G1", &p, Some(Group::Target))).unwrap_err();
    assert!(
        matches!(e, OpenError::OtherGroup { was: "control", .. }),
        "{e}"
    );
    // Another protocol given, and another version of the same one: each said as it is.
    let mut edited = p.file.clone();
    edited.description = "edited".into();
    let edited = Protocol::build(edited).unwrap();
    let mut renamed = p.file.clone();
    renamed.name = "pilot".into();
    let renamed = Protocol::build(renamed).unwrap();
    let given = |protocol| OpenRequest {
        protocol_given: true,
        ..request("G1", protocol, None)
    };
    let e = open(&store, given(&edited)).unwrap_err().to_string();
    assert!(
        e.contains("another version of protocol `rewards` than the one given"),
        "{e}"
    );
    let e = open(&store, given(&renamed)).unwrap_err().to_string();
    assert!(e.contains("protocol `rewards`, not `pilot`"), "{e}");
}

#[test]
fn an_unstarted_record_keeps_its_group() {
    let p = Protocol::default_protocol();
    // U1 opened and left without an answer: it resumes in its group (its position is the
    // allocation log's, and is never drawn again).
    let mut r = record(&p, Group::Control, drawn(&p), false);
    r.participant = "U1".into();
    let req = request("U1", &p, None);
    let plan = decide(&req, "U1", Some(r)).unwrap();
    let Plan::Resume(s, _) = plan else {
        panic!("{plan:?}")
    };
    assert_eq!(
        (s.record().group, &s.record().assignment),
        (Some(Group::Control), &drawn(&p))
    );
}

#[test]
fn no_two_participants_share_a_position_whatever_happens_to_the_records() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(dir.path()).unwrap();
    let p = Protocol::default_protocol();
    let position = |o: &Opened| match o.session.record().assignment {
        Assignment::Balanced { position, .. } => position,
        ref other => panic!("{other:?}"),
    };
    let mut seen = Vec::new();
    for id in ["B1", "B2", "B3", "B4", "B5"] {
        let o = open(&store, request(id, &p, None)).unwrap();
        seen.push(position(&o));
    }
    assert_eq!(seen, [0, 1, 2, 3, 4]);
    // B2 withdrew and their record was deleted: the next participant takes a new position,
    // not B2's (which the older count from the records present gave again).
    std::fs::remove_file(dir.path().join("B2.json")).unwrap();
    let b6 = open(&store, request("B6", &p, None)).unwrap();
    assert_eq!(position(&b6), 5);
    // B2 back again has their own position and group, from the log.
    let b2 = open(&store, request("B2", &p, None)).unwrap();
    assert_eq!(position(&b2), 1);
    // A pilot takes none.
    let pilot = OpenRequest {
        pilot: true,
        ..request("PILOT1", &p, None)
    };
    let o = open(&store, pilot).unwrap();
    assert!(o.session.record().pilot);
    assert_eq!(o.session.record().assignment, Assignment::Random);
    let b7 = open(&store, request("B7", &p, None)).unwrap();
    assert_eq!(position(&b7), 6);
}

#[test]
fn a_protocol_with_consent_first_allocates_on_consent() {
    let dir = tempfile::tempdir().unwrap();
    let store = Store::open(dir.path()).unwrap();
    let p = Protocol::load("docs/examples/with-consent.json").unwrap();
    assert!(p.allocates_on_consent());
    let o = open(&store, request("C1", &p, None)).unwrap();
    assert_eq!(o.session.record().assignment, Assignment::Pending);
    // Nothing in the log until consent: who declines takes no position.
    let log = store.allocation_log().unwrap();
    assert_eq!(log.map_or(0, |l| l.allocations().count()), 0);
    let (g, a) = store.allocate(&p, "C1", None, 9).unwrap();
    assert_eq!(a, drawn_at(&p, 0));
    assert_eq!(
        g,
        crate::study::block_group(0, p.file.assignment.block_size, p.file.assignment.seed)
    );
}

fn drawn_at(p: &Protocol, position: usize) -> Assignment {
    Assignment::Balanced {
        position,
        block_size: p.file.assignment.block_size,
        seed: p.file.assignment.seed,
    }
}
