use super::*;

fn summary(id: &str, group: Option<Group>, status: Status, answers: usize) -> Summary {
    let pairs = (answers.min(72), 72);
    Summary::unmarked(id, "lab", "rewards", group, status, answers, pairs)
}

#[test]
fn each_record_is_counted_once_at_every_stage_it_reached() {
    use Group::{Control, Target};
    let mut all = vec![
        summary("T1", Some(Target), Status::Complete, 72),
        summary("T2", Some(Target), Status::InProgress, 0),
        summary("T3", Some(Target), Status::InProgress, 5),
        summary("C1", Some(Control), Status::Complete, 72),
        summary("C2", Some(Control), Status::Complete, 72),
        summary("D1", None, Status::Declined, 0),
        summary("W1", None, Status::InProgress, 0),
    ];
    all[2].withdrawn = Some("moved away".into());
    all[4].excluded = Some("did not follow the instructions".into());
    let mut pilot = summary("P1", Some(Target), Status::Complete, 72);
    pilot.pilot = true;
    all.push(pilot);
    let mut other = summary("O1", Some(Target), Status::Complete, 72);
    other.protocol = "actions".into();
    all.push(other);
    let f = flow("rewards", &all, [Target, Control], false, 1);
    assert_eq!(
        (f.enrolled, f.declined, f.awaiting_consent, f.pilots),
        (7, 1, 1, 1)
    );
    assert_eq!(
        (
            f.target.allocated,
            f.target.started,
            f.target.finished,
            f.target.analysed
        ),
        (3, 2, 1, 1)
    );
    assert_eq!(
        f.target.withdrawn,
        [("T3".to_string(), "moved away".to_string())]
    );
    assert_eq!(
        (
            f.control.allocated,
            f.control.finished,
            f.control.excluded.len()
        ),
        (2, 2, 1)
    );
    let t = text(&f);
    for needle in [
        "declined consent",
        "T3 (target): moved away",
        "C2 (control): did not follow the instructions",
        "1 pilots left out",
        "1 files unreadable",
    ] {
        assert!(t.contains(needle), "{needle:?} in\n{t}");
    }
    // With pilots included, the pilot is one more target.
    let f = flow("rewards", &all, [Target, Target, Control], true, 0);
    assert_eq!(
        (f.enrolled, f.target.allocated, f.target.analysed),
        (8, 4, 2)
    );
}

#[test]
fn an_allocation_whose_record_is_gone_is_still_allocated_and_named() {
    use Group::{Control, Target};
    // B1 and B3 have records; B2 took a control position and its record was deleted.
    let all = [
        summary("B1", Some(Target), Status::InProgress, 1),
        summary("B3", Some(Target), Status::InProgress, 1),
    ];
    let mut f = flow("rewards", &all, [], false, 0);
    let allocation = |id: &str, position, group, protocol: &str| crate::study::Allocation {
        position,
        participant: id.into(),
        group,
        protocol: protocol.into(),
        block_size: 4,
        seed: 7,
        time: "2026-12-18T00:00:00Z".into(),
        by: None,
        replaces: None,
        restored_from: None,
        rebuilt: false,
    };
    let log = [
        allocation("B1", 0, Target, "rewards"),
        allocation("B2", 1, Control, "rewards"),
        allocation("B3", 2, Target, "rewards"),
        allocation("X9", 0, Control, "actions"),
    ];
    // The flow is told which positions have no record; one of another protocol is not its own.
    f.add_unrecorded([&log[1], &log[3]]);
    assert_eq!((f.target.allocated, f.control.allocated), (2, 1));
    assert_eq!(f.control.unrecorded, ["B2".to_string()]);
    assert_eq!(f.control.started, 0);
    let t = text(&f);
    let block = "\n    of them with no record                 0        1\n      B2 (control)\n";
    assert!(t.contains(block), "{t}");
}
