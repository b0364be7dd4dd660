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
