//! Running a study as the experimenter does: withdrawals and exclusions, pilots, a dropout
//! replaced, and several sites analysed together (docs/allocation.md, docs/analysis.md).

mod common;

use std::path::Path;
use std::process::{Command, Output};

use rewardlab::study::{Assignment, Group, Protocol, Record, Store};

fn rewardlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(args)
        .env("USER", "alice")
        .output()
        .unwrap()
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Complete records in `dir`: distinct poor rewards per participant, and the target group's
/// last two phases right, so that the groups differ.
fn complete(dir: &Path, ids: &[(&str, Group)], protocol: &Protocol) {
    let store = Store::open(dir).unwrap();
    for (i, &(id, group)) in ids.iter().enumerate() {
        let offset = 10.0 + 3.0 * i as f64;
        let reward = move |phase: usize, ideal: f64| {
            if group == Group::Target && phase >= 7 {
                ideal
            } else {
                (0.5 * ideal - offset).clamp(-100.0, 0.0)
            }
        };
        let r = common::complete_session(protocol, id, group, &reward);
        let lock = store.lock(id).unwrap();
        store.save(&lock, &r).unwrap();
    }
}

fn record(dir: &Path, id: &str) -> Record {
    Store::reader(dir).unwrap().load(id).unwrap().unwrap()
}

const SIX: [(&str, Group); 6] = [
    ("T1", Group::Target),
    ("T2", Group::Target),
    ("T3", Group::Target),
    ("C1", Group::Control),
    ("C2", Group::Control),
    ("C3", Group::Control),
];

#[test]
fn a_withdrawal_or_an_exclusion_marks_the_record_and_the_analysis_leaves_it_out() {
    let dir = common::Temp::new();
    complete(&dir, &SIX, &Protocol::default_protocol());
    let before = record(&dir, "T1");
    let out = rewardlab(&[
        "withdraw",
        "T1",
        "--reason",
        "moved away",
        "--sessions",
        path(&dir),
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let out = rewardlab(&[
        "exclude",
        "C1",
        "--reason",
        "did not follow the instructions",
        "--sessions",
        path(&dir),
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    // Marked, with when and by whom; every answer as it was.
    let after = record(&dir, "T1");
    assert_eq!(after.phases, before.phases);
    let mark = after.withdrawn().unwrap();
    assert_eq!(
        (mark.reason.as_str(), mark.by.as_deref()),
        ("moved away", Some("alice"))
    );
    assert!(record(&dir, "C1").excluded().is_some());
    // Said in the audit log too.
    let audit = std::fs::read_to_string(dir.join("audit.jsonl")).unwrap();
    assert!(
        audit.contains("\"action\":\"withdraw\"") && audit.contains("moved away"),
        "{audit}"
    );

    // A pilot's complete record changes no count.
    let mut pilot = common::complete_session(
        &Protocol::default_protocol(),
        "PILOT1",
        Group::Target,
        &|_, ideal| ideal,
    );
    pilot.pilot = true;
    let store = Store::open(&*dir).unwrap();
    store.save(&store.lock("PILOT1").unwrap(), &pilot).unwrap();
    let out = rewardlab(&["analyze", path(&dir), "--plain"]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(stderr.contains("T1.json: withdrew: moved away"), "{stderr}");
    assert!(
        stderr.contains("C1.json: excluded: did not follow the instructions"),
        "{stderr}"
    );
    let row = |name: &str| {
        let line = stdout
            .lines()
            .find(|l| l.starts_with(&format!("#   {name}")))
            .unwrap();
        line.split_whitespace().rev().take(2).collect::<Vec<_>>()
    };
    // Columns are target, control (read here from the right).
    assert_eq!(row("allocated"), ["3", "3"]);
    assert_eq!(row("withdrew"), ["0", "1"]);
    assert_eq!(row("excluded"), ["1", "0"]);
    assert_eq!(row("analysed"), ["2", "2"]);
    assert!(stdout.contains("T1 (target): moved away"), "{stdout}");
    assert!(stderr.contains("PILOT1.json: a pilot's record"), "{stderr}");
    assert!(stdout.contains("1 pilots left out"), "{stdout}");
    // Counted with --include-pilots.
    let out = rewardlab(&["analyze", path(&dir), "--plain", "--include-pilots"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let analysed = stdout
        .lines()
        .find(|l| l.starts_with("#   analysed"))
        .unwrap();
    assert_eq!(
        analysed.split_whitespace().collect::<Vec<_>>(),
        ["#", "analysed", "3", "2"]
    );

    // Refused, with the reason, exit 2: twice, no record, an empty or multi-line reason.
    for args in [
        vec!["withdraw", "T1", "--reason", "again"],
        vec!["withdraw", "X9", "--reason", "who"],
        vec!["exclude", "T2", "--reason", " "],
        vec!["exclude", "T2", "--reason", "a\nb"],
    ] {
        let mut args = args;
        args.extend(["--sessions", path(&dir)]);
        let out = rewardlab(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("already withdrawn")
                || err.contains("no record")
                || err.contains("--reason"),
            "{err}"
        );
    }
    // A withdrawn participant is never reopened.
    let keys = dir.join("keys.txt");
    std::fs::write(&keys, "Enter\n").unwrap();
    let out = rewardlab(&[
        "run",
        "--participant",
        "T1",
        "--sessions",
        path(&dir),
        "--headless",
        "--allow-partial",
        "--keys",
        path(&keys),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("withdrew"));
}

/// A headless sitting of `id` that only passes the welcome.
fn start(dir: &Path, id: &str, extra: &[&str]) -> Record {
    let keys = dir.join(format!("keys-{id}.txt"));
    std::fs::write(&keys, "Enter\n").unwrap();
    let mut args = vec![
        "run",
        "--participant",
        id,
        "--sessions",
        path(dir),
        "--headless",
        "--allow-partial",
        "--keys",
        path(&keys),
    ];
    args.extend(extra);
    let out = rewardlab(&args);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    std::fs::remove_file(keys).unwrap();
    record(dir, id)
}

fn position(r: &Record) -> usize {
    match r.assignment {
        Assignment::Balanced { position, .. } | Assignment::Replacement { position, .. } => {
            position
        }
        ref other => panic!("{other:?}"),
    }
}

#[test]
fn a_pilot_takes_no_position_and_a_replacement_takes_the_dropouts() {
    let dir = common::Temp::new();
    let b1 = start(&dir, "B1", &[]);
    let sitting = &b1.sittings[0];
    assert_eq!(
        (sitting.account.as_deref(), sitting.scripted),
        (Some("alice"), true)
    );
    assert!(sitting.host.is_some());
    let pilot = start(&dir, "PILOT1", &["--pilot"]);
    assert!(pilot.pilot);
    assert_eq!(pilot.assignment, Assignment::Random);
    let b2 = start(&dir, "B2", &[]);
    let b3 = start(&dir, "B3", &[]);
    assert_eq!([position(&b1), position(&b2), position(&b3)], [0, 1, 2]);
    // B2 drops out and is replaced: R1 takes B2's position and group; the sequence goes on.
    let out = rewardlab(&[
        "withdraw",
        "B2",
        "--reason",
        "ill",
        "--replace",
        "--sessions",
        path(&dir),
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let r1 = start(&dir, "R1", &[]);
    assert_eq!(
        r1.assignment,
        Assignment::Replacement {
            position: 1,
            block_size: 4,
            seed: Protocol::default_protocol().file.assignment.seed,
            replaces: "B2".into()
        }
    );
    assert_eq!(r1.group, b2.group);
    assert_eq!(position(&start(&dir, "B4", &[])), 3);
    // B3's record deleted: the next still takes a new position.
    std::fs::remove_file(dir.join("B3.json")).unwrap();
    assert_eq!(position(&start(&dir, "B5", &[])), 4);
    // The log says all of it, and a replacement is made once.
    let log = Store::reader(&*dir)
        .unwrap()
        .allocation_log()
        .unwrap()
        .unwrap();
    let ids: Vec<&str> = log.allocations().map(|a| a.participant.as_str()).collect();
    assert_eq!(ids, ["B1", "B2", "B3", "R1", "B4", "B5"]);
    assert!(log.waiting_replacements().is_empty());
    // B3 stays allocated in the flow, named as having no record, in analyze and in status.
    let b3_group = b3.group.expect("B3 is allocated").name();
    let out = rewardlab(&["status", path(&dir)]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(&format!("      B3 ({b3_group})\n")),
        "status:\n{text}"
    );
    let row = text.lines().find(|l| l.starts_with("B3 ")).unwrap_or("");
    assert!(row.contains("no-record"), "{text}");
    // No one has finished: analyze analyses nothing, says so in its last line, writes nothing.
    let json = dir.join("table.jsonl");
    let out = rewardlab(&["analyze", path(&dir), "--json", path(&json)]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(
        said.trim_end()
            .lines()
            .last()
            .unwrap()
            .contains("nothing analysed"),
        "{said}"
    );
    assert!(!json.exists());
    // And in the flow scripts read: `status --json`.
    let out = rewardlab(&["status", path(&dir), "--json"]);
    let status: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        status["flows"][0][b3_group]["unrecorded"],
        serde_json::json!(["B3"])
    );
    // A folder marked as a pilot folder makes its sittings pilots too.
    std::fs::write(dir.join("PILOT"), "piloting the new protocol\n").unwrap();
    assert!(start(&dir, "B6", &[]).pilot);
}

#[test]
fn two_sites_give_the_table_of_one_folder_holding_both() {
    let (lab, remote, both) = (
        common::Temp::new(),
        common::Temp::new(),
        common::Temp::new(),
    );
    let p = Protocol::default_protocol();
    complete(
        &lab,
        &SIX[..3]
            .iter()
            .chain(&SIX[3..4])
            .copied()
            .collect::<Vec<_>>(),
        &p,
    );
    complete(&remote, &SIX[4..], &p);
    complete(&both, &SIX[..4], &p);
    complete(&both, &SIX[4..], &p);
    let table = |args: &[&str]| {
        let mut all = vec!["analyze", "--plain"];
        all.extend(args);
        let out = rewardlab(&all);
        assert_eq!(out.status.code(), Some(0), "{out:?}");
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter(|l| !l.starts_with('#'))
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let site = format!("lab={}", path(&lab));
    assert_eq!(
        table(&["--site", &site, path(&remote)]),
        table(&[path(&both)])
    );
    // Every exported row carries its site.
    let csv = common::Temp::new();
    let out = rewardlab(&[
        "analyze",
        "--site",
        &site,
        "--sessions",
        path(&remote),
        "--csv",
        path(&csv),
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let rows = std::fs::read_to_string(csv.join("participants.csv")).unwrap();
    // Whether the learner settled is a column of each metric's row, not a metric of its own.
    let header = rows.lines().next().unwrap();
    assert!(header.ends_with(",metric,value,converged"), "{header}");
    assert!(
        rows.lines()
            .all(|l| l.split(',').nth(5) != Some("converged")),
        "{rows}"
    );
    let remote_name = remote.file_name().unwrap().to_str().unwrap();
    assert!(rows.lines().skip(1).all(|l| {
        l.split(',')
            .nth(1)
            .is_some_and(|s| s == "lab" || s == remote_name)
    }));
    assert!(rows.lines().any(|l| l.starts_with("T1,lab,")));

    // One participant in two sites: refused, both files named.
    complete(&remote, &[("T1", Group::Target)], &p);
    let out = rewardlab(&["analyze", path(&lab), path(&remote)]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("{}/T1.json", path(&lab)))
            && err.contains(&format!("{}/T1.json", path(&remote))),
        "{err}"
    );
    std::fs::remove_file(remote.join("T1.json")).unwrap();

    // Another version of the protocol at one site: refused, the field named.
    let mut other = p.file.clone();
    other.slider.max = 10.0;
    let other = Protocol::build(other).unwrap();
    complete(&remote, &[("X1", Group::Control)], &other);
    let out = rewardlab(&["analyze", path(&lab), path(&remote)]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("`slider.max` differs"), "{err}");
}

#[test]
fn the_readmes_participant_flow_is_what_the_program_prints() {
    use rewardlab::analysis::{Summary, flow, flow_text};
    use rewardlab::study::Status;
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let start = readme.find("**The participant flow.**").unwrap();
    let block = &readme[start..];
    let block = &block[block.find("```\n").unwrap() + 4..];
    let block = &block[..block.find("```").unwrap()];
    let person = |id: &str, group: Option<Group>, status: Status, answers: usize| {
        Summary::unmarked(
            id,
            "sessions",
            "rewards",
            group,
            status,
            answers,
            (answers, 72),
        )
    };
    use Group::{Control, Target};
    let mut all = vec![person("D1", None, Status::Declined, 0)];
    for i in 1..=6 {
        let (t, c) = (format!("T{i}"), format!("C{i}"));
        let t_status = if i == 3 {
            Status::InProgress
        } else {
            Status::Complete
        };
        all.push(person(&t, Some(Target), t_status, 30));
        let c_answers = if i == 6 { 0 } else { 72 };
        let c_status = if i == 6 {
            Status::InProgress
        } else {
            Status::Complete
        };
        all.push(person(&c, Some(Control), c_status, c_answers));
    }
    all[5].withdrawn = Some("moved away".into());
    all[4].excluded = Some("did not follow the instructions".into());
    for p in ["P1", "P2"] {
        let mut pilot = person(p, Some(Target), Status::Complete, 72);
        pilot.pilot = true;
        all.push(pilot);
    }
    let analysed = [Target; 5].into_iter().chain([Control; 4]);
    assert_eq!(flow_text(&flow("rewards", &all, analysed, false, 0)), block);
}

#[test]
fn a_broken_allocation_log_is_named_by_analyze_and_status_and_counts_as_no_record() {
    let dir = common::Temp::new();
    start(&dir, "B1", &[]);
    let log = dir.join(rewardlab::study::ALLOCATION_LOG);
    let mut text = std::fs::read_to_string(&log).unwrap();
    text.push_str("{\"event\":\"bogus\"}\n");
    std::fs::write(&log, text).unwrap();
    let out = rewardlab(&["analyze", path(&dir)]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(
        stderr.contains("allocation.jsonl is refused: line 2")
            && stderr.contains("the participant flow counts the records only"),
        "{stderr}"
    );
    // One record left out (B1, unfinished): nothing analysed, said last.
    assert_eq!(out.status.code(), Some(2), "{stdout}{stderr}");
    assert!(
        stderr.contains("left out") && stderr.contains("nothing analysed"),
        "{stderr}"
    );
    let out = rewardlab(&["status", path(&dir)]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(stdout.contains("; 1 files unreadable"), "{stdout}");
    assert!(
        stderr.contains("allocation.jsonl is refused: line 2"),
        "{stderr}"
    );
}
