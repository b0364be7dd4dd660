use super::*;
use crate::study::protocol::Protocol;
use crate::study::record::Assignment;

fn protocol() -> Protocol {
    Protocol::default_protocol()
}

fn allocate(log: &mut Log, p: &Protocol, id: &str) -> Allocation {
    let a = log.next(
        p,
        id,
        "2026-12-17T00:00:00.000Z".into(),
        Some("alice".into()),
    );
    log.push(LogEntry::Allocated(a.clone())).unwrap();
    a
}

#[test]
fn positions_follow_the_log_and_are_never_taken_twice() {
    let p = protocol();
    let mut log = Log::default();
    let positions: Vec<usize> = (0..6)
        .map(|i| allocate(&mut log, &p, &format!("B{i}")).position)
        .collect();
    assert_eq!(positions, [0, 1, 2, 3, 4, 5]);
    // Nothing about records enters: the next is after the last, and an ID once allocated
    // cannot be allocated again under any spelling.
    assert_eq!(log.next_position(&p.file.name), 6);
    let again = log.next(&p, "b2", String::new(), None);
    assert!(matches!(
        log.push(LogEntry::Allocated(again)),
        Err(EntryError::AlreadyHolds(_))
    ));
}

#[test]
fn each_block_holds_half_of_each_group_and_the_sequence_is_the_seeds() {
    let p = protocol();
    let b = p.file.assignment.block_size;
    let mut log = Log::default();
    let groups: Vec<Group> = (0..4 * b)
        .map(|i| allocate(&mut log, &p, &format!("P{i}")).group)
        .collect();
    for block in groups.chunks(b) {
        let targets = block.iter().filter(|&&g| g == Group::Target).count();
        assert_eq!(targets, b / 2);
    }
    // An auditor regenerates the sequence from the seed and block size alone.
    let regenerated: Vec<Group> = (0..4 * b)
        .map(|i| block_group(i, b, p.file.assignment.seed))
        .collect();
    assert_eq!(groups, regenerated);
}

#[test]
fn a_replacement_takes_the_dropouts_position_and_group_once() {
    let p = protocol();
    let mut log = Log::default();
    for i in 0..3 {
        allocate(&mut log, &p, &format!("B{i}"));
    }
    let dropout = log.find("B1").unwrap().clone();
    log.push(LogEntry::ReplacementRequested(ReplacementRequest {
        participant: "B1".into(),
        protocol: p.file.name.clone(),
        reason: "withdrew after P2".into(),
        time: String::new(),
        by: None,
    }))
    .unwrap();
    let r = allocate(&mut log, &p, "R1");
    assert_eq!((r.position, r.group), (dropout.position, dropout.group));
    assert_eq!(r.replaces.as_deref(), Some("B1"));
    // The replacement used the request up; the sequence goes on where it was.
    assert!(log.waiting_replacements().is_empty());
    assert_eq!(allocate(&mut log, &p, "B3").position, 3);
}

#[test]
fn a_log_edited_against_its_rules_is_refused_with_the_line() {
    let p = protocol();
    let mut log = Log::default();
    let mut good = String::new();
    for i in 0..3 {
        let a = log.next(&p, &format!("B{i}"), "t".into(), None);
        good += &log.push(LogEntry::Allocated(a)).unwrap();
    }
    assert_eq!(Log::parse(&good).unwrap(), log);
    let lines: Vec<&str> = good.lines().collect();
    // A group changed by hand.
    let flipped = if lines[1].contains("\"target\"") {
        lines[1].replace("\"target\"", "\"control\"")
    } else {
        lines[1].replace("\"control\"", "\"target\"")
    };
    let edited = format!("{}\n{flipped}\n{}\n", lines[0], lines[2]);
    let e = Log::parse(&edited).unwrap_err();
    assert_eq!(e.line, 2);
    assert!(
        matches!(e.problem, LineProblem::Rule(EntryError::WrongGroup { .. })),
        "{e}"
    );
    // Positions out of order (a line removed and put back later): the second line's link
    // is to a line that is no longer before it.
    let reordered = format!("{}\n{}\n{}\n", lines[0], lines[2], lines[1]);
    let e = Log::parse(&reordered).unwrap_err();
    assert_eq!(e.line, 2);
    assert_eq!(e.problem, LineProblem::Chain(ChainError::Broken), "{e}");
    // A line removed: a gap, named at the line after it.
    let gap = format!("{}\n{}\n", lines[0], lines[2]);
    assert_eq!(Log::parse(&gap).unwrap_err().line, 2);
    // The links taken off by hand: the positions themselves say a line is missing.
    let unlinked: Vec<String> = [lines[0], lines[2]]
        .iter()
        .map(|l| {
            let mut v: serde_json::Map<String, serde_json::Value> =
                serde_json::from_str(l).unwrap();
            v.remove("prev");
            serde_json::to_string(&v).unwrap()
        })
        .collect();
    let e = Log::parse(&(unlinked.join("\n") + "\n")).unwrap_err();
    assert_eq!(e.line, 2);
    assert!(
        matches!(
            e.problem,
            LineProblem::Rule(EntryError::Skipped { next: 1, .. })
        ),
        "{e}"
    );
    // A line cut short, and a field nobody writes.
    assert!(Log::parse(&good[..good.len() - 1]).is_err());
    let extra = good.replacen("\"seed\"", "\"secret\":1,\"seed\"", 1);
    assert_eq!(Log::parse(&extra).unwrap_err().line, 1);
}

#[test]
fn a_rebuilt_log_keeps_the_records_positions_and_goes_on_after_the_last() {
    use crate::study::engine::Session;
    let p = protocol();
    let spec = p.file.assignment;
    let record = |id: &str, position| {
        let group = block_group(position, spec.block_size, spec.seed);
        let a = Assignment::Balanced {
            position,
            block_size: spec.block_size,
            seed: spec.seed,
        };
        Session::new(p.clone(), id, group, a, "sim", 0)
            .record()
            .clone()
    };
    // The older rule gave B5 and B6 one position when B2's record was deleted.
    let records = [
        record("B1", 0),
        record("B3", 2),
        record("B5", 3),
        record("B6", 3),
    ];
    let given = Session::new(p.clone(), "G1", Group::Target, Assignment::Given, "sim", 0);
    let mut all = records.to_vec();
    all.push(given.record().clone());
    let (log, text) = rebuild(&all, "t");
    assert_eq!(
        log.entries()[0],
        LogEntry::Rebuilt(Rebuilt {
            records: 5,
            allocations: 4,
            time: "t".into(),
            damaged_log: None,
        })
    );
    assert_eq!(log.allocations().count(), 4);
    assert_eq!(log.next_position(&p.file.name), 4);
    assert_eq!(Log::parse(&text).unwrap(), log);
}

#[test]
fn reasons_are_said_short_and_on_one_line() {
    assert!(check_reason("moved away").is_ok());
    assert!(check_reason("  ").is_err());
    assert!(check_reason("a\nb").is_err());
    assert!(check_reason(&"x".repeat(MAX_REASON_CHARS + 1)).is_err());
}
