use super::*;
use crate::analysis::Summary;
use crate::study::{Group, Live, LiveScreen, PhaseId, Status};

fn summary(id: &str, group: Option<Group>, status: Status, answered: usize) -> Summary {
    let pairs = (answered, 72);
    Summary::unmarked(id, "lab", "rewards", group, status, answered, pairs)
}

fn live(id: &str, pid: u32, screen: LiveScreen, last_key_ms: u64) -> Live {
    Live {
        participant: id.into(),
        pid,
        sitting_ms: 1_000,
        last_key_ms,
        screen,
        phase: Some(PhaseId::from("P3")),
        pair: Some(4),
        step: None,
        answers: 20,
        pairs: 72,
        ended_ms: None,
    }
}

const NOW: u64 = 1_000 + 3_725_000; // 1 h 02 min 05 s into the sitting
const IDLE: u64 = 300_000;

#[test]
fn a_row_says_where_the_participant_is_and_flags_what_needs_an_eye() {
    let s = summary("A1", Some(Group::Target), Status::InProgress, 20);
    let l = live("A1", 42, LiveScreen::Answering, NOW - 10_000);
    // Running: its process holds the lock.
    let seen = Seen {
        summary: Some(&s),
        live: Some(&l),
        holder: Some(42),
        allocation: None,
    };
    let r = row("lab", &seen, NOW, IDLE);
    assert!(r.active && r.flags.is_empty(), "{r:?}");
    assert_eq!(r.place, "P3 pair 4 answering");
    assert_eq!(
        (r.in_session_ms, r.since_key_ms),
        (Some(3_725_000), Some(10_000))
    );
    assert_eq!(duration(3_725_000), "1h02");
    // Idle past the threshold.
    let quiet = live("A1", 42, LiveScreen::Answering, NOW - IDLE - 1);
    let seen = Seen {
        summary: Some(&s),
        live: Some(&quiet),
        holder: Some(42),
        allocation: None,
    };
    assert_eq!(row("lab", &seen, NOW, IDLE).flags, [Flag::Idle]);
    // The process went without saying so (a dropped connection, a kill): gone.
    let seen = Seen {
        summary: Some(&s),
        live: Some(&l),
        holder: None,
        allocation: None,
    };
    let r = row("lab", &seen, NOW, IDLE);
    assert_eq!((r.active, r.flags.as_slice()), (false, &[Flag::Gone][..]));
    // Another process holds the record (a second login taking it over).
    let seen = Seen {
        summary: Some(&s),
        live: Some(&l),
        holder: Some(7),
        allocation: None,
    };
    assert_eq!(row("lab", &seen, NOW, IDLE).flags, [Flag::Held]);
    // A fault on the robot.
    let fault = live("A1", 42, LiveScreen::Fault, NOW);
    let seen = Seen {
        summary: Some(&s),
        live: Some(&fault),
        holder: Some(42),
        allocation: None,
    };
    assert_eq!(row("lab", &seen, NOW, IDLE).flags, [Flag::Fault]);
    // Ended: where it was left, no times.
    let mut ended = l.clone();
    ended.ended_ms = Some(NOW - 5);
    let seen = Seen {
        summary: Some(&s),
        live: Some(&ended),
        holder: None,
        allocation: None,
    };
    let r = row("lab", &seen, NOW, IDLE);
    assert_eq!(
        (r.place.as_str(), r.in_session_ms, r.flags.len()),
        ("left: P3 pair 4 answering", None, 0)
    );
    // By the record alone.
    let done = summary("B1", Some(Group::Control), Status::Complete, 72);
    let seen = Seen {
        summary: Some(&done),
        ..Seen::default()
    };
    assert_eq!(row("lab", &seen, NOW, IDLE).place, "finished");
    let fresh = summary("B2", None, Status::InProgress, 0);
    let seen = Seen {
        summary: Some(&fresh),
        ..Seen::default()
    };
    assert_eq!(row("lab", &seen, NOW, IDLE).place, "not started");
    // A position in the allocation log and no record (deleted): the log's ID, case and group.
    let log = crate::study::AllocationLog::default();
    let p = crate::study::Protocol::default_protocol();
    let a = log.next(&p, "Mx7", String::new(), None);
    let seen = Seen {
        allocation: Some(&a),
        ..Seen::default()
    };
    let r = row("lab", &seen, NOW, IDLE);
    assert_eq!(
        (r.id.as_str(), r.group, r.place.as_str(), r.flags.as_slice()),
        ("Mx7", Some(a.group), "no record", &[Flag::NoRecord][..])
    );
}

#[test]
fn the_balance_shows_finished_blocks_and_only_how_far_the_open_one_is() {
    use crate::study::{AllocationEntry, AllocationLog, Protocol};
    let p = Protocol::default_protocol();
    let mut log = AllocationLog::default();
    for i in 0..6 {
        let a = log.next(&p, &format!("P{i}"), String::new(), None);
        log.push(AllocationEntry::Allocated(a)).unwrap();
    }
    let b = balance(&log);
    assert_eq!(b.len(), 1);
    assert_eq!((b[0].blocks.as_slice(), b[0].open), (&[(2, 2)][..], 2));
}

fn roster() -> Roster {
    let s = [
        summary("A1", Some(Group::Target), Status::InProgress, 20),
        summary("A2", Some(Group::Control), Status::InProgress, 41),
        summary("B1", Some(Group::Control), Status::Complete, 72),
        summary("B2", None, Status::Declined, 0),
    ];
    let l1 = live("A1", 42, LiveScreen::Answering, NOW - 10_000);
    let mut l2 = live("A2", 43, LiveScreen::RobotMoving, NOW - 400_000);
    l2.phase = Some(PhaseId::from("P5"));
    l2.pair = None;
    let mut rows = vec![
        row(
            "lab",
            &Seen {
                summary: Some(&s[0]),
                live: Some(&l1),
                holder: Some(42),
                allocation: None,
            },
            NOW,
            IDLE,
        ),
        row(
            "lab",
            &Seen {
                summary: Some(&s[1]),
                live: Some(&l2),
                holder: Some(43),
                allocation: None,
            },
            NOW,
            IDLE,
        ),
        row(
            "lab",
            &Seen {
                summary: Some(&s[2]),
                ..Seen::default()
            },
            NOW,
            IDLE,
        ),
        row(
            "lab",
            &Seen {
                summary: Some(&s[3]),
                ..Seen::default()
            },
            NOW,
            IDLE,
        ),
    ];
    sort(&mut rows);
    Roster {
        now_ms: 1_797_552_000_000,
        sites: vec!["lab".into()],
        rows,
        balance: vec![Balance {
            protocol: "rewards".into(),
            block_size: 4,
            blocks: vec![(2, 2)],
            open: 2,
            waiting_replacements: 0,
        }],
        unreadable: vec![],
        disagreements: vec![],
        audit: vec![],
    }
}

fn drawn(cols: u16, rows: u16, ascii_only: bool) -> String {
    let mut t = ratatui::Terminal::new(ratatui::backend::TestBackend::new(cols, rows)).unwrap();
    let r = roster();
    t.draw(|f| render(f, &r, &View::default(), ascii_only))
        .unwrap();
    let buf = t.backend().buffer();
    (0..rows)
        .map(|y| {
            let line: String = (0..cols)
                .map(|x| buf[(x, y)].symbol().to_string())
                .collect();
            line.trim_end().to_string() + "\n"
        })
        .collect()
}

#[test]
fn the_monitor_at_80_by_24() {
    let screen = drawn(80, 24, false);
    // Idle A2 first (flagged and running), the rows fit 80 columns.
    assert!(screen.lines().all(|l| l.chars().count() <= 80));
    insta::assert_snapshot!(screen);
}

#[test]
fn the_monitor_at_120_by_30() {
    insta::assert_snapshot!(drawn(120, 30, false));
}

#[test]
fn the_monitor_in_ascii_is_the_same_view_in_ascii_only() {
    let unicode = drawn(80, 24, false);
    let plain = drawn(80, 24, true);
    assert!(plain.is_ascii(), "{plain}");
    assert_eq!(plain, ascii(&unicode));
}

#[test]
fn status_prints_every_id_whole() {
    let mut r = roster();
    r.rows[0].id = "sim-rewards-c0001-long".into();
    let t = text(&r);
    assert!(t.contains("sim-rewards-c0001-long "), "{t}");
    let header = t.lines().nth(2).unwrap();
    let row = t.lines().nth(3).unwrap();
    assert_eq!(
        header.find("group"),
        row.find("control").or(row.find("target")),
        "{t}"
    );
}

#[test]
fn a_settled_record_speaks_over_a_report_left_by_a_killed_session() {
    // Killed in P1 (its report never says it ended), then withdrawn by the experimenter.
    let mut s = summary("W1", Some(Group::Target), Status::InProgress, 3);
    s.withdrawn = Some("moved away".into());
    let l = live("W1", 42, LiveScreen::Instructions, NOW - 10_000);
    let seen = Seen {
        summary: Some(&s),
        live: Some(&l),
        holder: None,
        allocation: None,
    };
    let r = row("lab", &seen, NOW, IDLE);
    assert_eq!(r.place, "withdrawn: moved away");
    assert!(r.flags.is_empty(), "{r:?}");
    assert_eq!(r.marks, [Mark::Withdrawn]);
    // Finished and excluded: the reason in the place, the mark among the marks.
    let mut done = summary("X1", Some(Group::Control), Status::Complete, 72);
    done.excluded = Some("did not follow the instructions".into());
    done.simulated = true;
    let seen = Seen {
        summary: Some(&done),
        ..Seen::default()
    };
    let r = row("lab", &seen, NOW, IDLE);
    assert_eq!(r.place, "excluded: did not follow the instructions");
    assert_eq!(r.marks, [Mark::Excluded, Mark::Simulated]);
    // An open record with the same report: the session is gone, and says where it was.
    let open = summary("W2", Some(Group::Target), Status::InProgress, 3);
    let seen = Seen {
        summary: Some(&open),
        live: Some(&l),
        holder: None,
        allocation: None,
    };
    assert_eq!(row("lab", &seen, NOW, IDLE).flags, [Flag::Gone]);
}

#[test]
fn ids_are_shown_whole_and_the_columns_give_way_at_80() {
    let mut r = roster();
    let long = "P".repeat(crate::study::MAX_ID_LEN);
    r.rows[2].id = long.clone();
    let mut t = ratatui::Terminal::new(ratatui::backend::TestBackend::new(80, 24)).unwrap();
    t.draw(|f| render(f, &r, &View::default(), false)).unwrap();
    let buf = t.backend().buffer();
    let lines: Vec<String> = (0..24)
        .map(|y| (0..80).map(|x| buf[(x, y)].symbol().to_string()).collect())
        .collect();
    let row = lines.iter().find(|l| l.starts_with(&long)).expect("whole");
    // The 32 characters, a space, the group: the sittings column gave way for the place.
    assert_eq!(&row[long.len()..long.len() + 9], " control ");
    let kept: Vec<&Row> = r.rows.iter().collect();
    let c = Columns::fit(&kept, 80);
    assert!(!c.sittings && c.place >= Columns::MIN_PLACE, "{c:?}");
    assert!(c.header().chars().count() <= 80);
    // With short IDs every column is there.
    r.rows[2].id = "B1".into();
    let kept: Vec<&Row> = r.rows.iter().collect();
    let c = Columns::fit(&kept, 80);
    assert!(
        c.sittings && c.in_session && c.id == "participant".len(),
        "{c:?}"
    );
}

#[test]
fn keys_sort_and_filter_the_rows_and_scroll_within_them() {
    let r = roster();
    let mut v = View::default();
    let ids = |v: &View| {
        shown(&r, v)
            .iter()
            .map(|x| x.id.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(ids(&v), ["A2", "A1", "B1", "B2"]);
    let press = |v: &mut View, code| {
        let key = ratatui::crossterm::event::KeyEvent::from(code);
        update(v, act_for(&key).expect("bound"), &r, 24)
    };
    use ratatui::crossterm::event::KeyCode;
    // s: by ID.
    assert!(press(&mut v, KeyCode::Char('s')));
    assert_eq!(ids(&v), ["A1", "A2", "B1", "B2"]);
    // g: the target group only, then control, then all again.
    press(&mut v, KeyCode::Char('g'));
    assert_eq!(ids(&v), ["A1"]);
    press(&mut v, KeyCode::Char('g'));
    assert_eq!(ids(&v), ["A2", "B1"]);
    press(&mut v, KeyCode::Char('g'));
    // f: flagged (A2 is idle), then active, then each mark.
    press(&mut v, KeyCode::Char('f'));
    assert_eq!(ids(&v), ["A2"]);
    press(&mut v, KeyCode::Char('f'));
    assert_eq!(ids(&v), ["A1", "A2"]);
    // t: one site only; with one site there is nothing to choose.
    press(&mut v, KeyCode::Char('t'));
    assert_eq!(v.site, None);
    // Scrolling stays within the rows shown: two rows fit the screen.
    press(&mut v, KeyCode::End);
    assert_eq!(v.scroll, 0);
    // q, Esc and Ctrl+C end it.
    assert!(!press(&mut v, KeyCode::Char('q')));
    assert!(!press(&mut v, KeyCode::Esc));
    let ctrl_c = ratatui::crossterm::event::KeyEvent::new(
        KeyCode::Char('c'),
        ratatui::crossterm::event::KeyModifiers::CONTROL,
    );
    assert_eq!(act_for(&ctrl_c), Some(Act::Quit));
    // Every binding the foot line names is one a key reaches.
    assert!(KEYS.iter().all(|b| !b.keys.is_empty()));
}

#[test]
fn the_scroll_reaches_the_last_page_and_no_further() {
    let mut r = roster();
    let first = r.rows[2].clone();
    r.rows = (0..100)
        .map(|i| Row {
            id: format!("R{i:03}"),
            ..first.clone()
        })
        .collect();
    let mut v = View::default();
    update(&mut v, Act::Bottom, &r, 24);
    let body = body_rows(&r, &v, 24);
    assert_eq!(v.scroll, 100 - body);
    update(&mut v, Act::Page(1), &r, 24);
    assert_eq!(v.scroll, 100 - body);
    update(&mut v, Act::Page(-1), &r, 24);
    assert_eq!(v.scroll, 100 - 2 * body);
    update(&mut v, Act::Top, &r, 24);
    assert_eq!(v.scroll, 0);
}
