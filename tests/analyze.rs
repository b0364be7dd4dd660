//! `rewardlab analyze` on records the tests make through the engine: the table's lines, tests
//! and reductions, records left out with their reasons, and the JSON, CSV and SVG outputs.

mod common;

use std::path::Path;
use std::process::Command;

use common::complete_session;
use rewardlab::analysis::{Line, load_cohort, table};
use rewardlab::study::{Group, Protocol, Store};

/// A fresh temporary folder, removed when the test ends.
fn temp(_name: &str) -> common::Temp {
    common::Temp::new()
}

/// Five target participants who reward poorly before (P1, P2) and perfectly after (P8, P9);
/// five controls who reward the same poor way throughout.
fn cohort_dir(name: &str) -> common::Temp {
    let dir = temp(name);
    let store = Store::open(&dir).unwrap();
    let lock = store.lock_folder().unwrap();
    let p = Protocol::default_protocol();
    for i in 0..5 {
        let offset = 10.0 + 3.0 * i as f64; // distinct per participant: no ties between them
        let poor = move |_: usize, ideal: f64| (0.5 * ideal - offset).clamp(-100.0, 0.0);
        let target = move |phase: usize, ideal: f64| {
            if phase >= 7 {
                ideal
            } else {
                poor(phase, ideal)
            }
        };
        store
            .save(
                &lock,
                &complete_session(&p, &format!("T{i}"), Group::Target, &target),
            )
            .unwrap();
        store
            .save(
                &lock,
                &complete_session(&p, &format!("C{i}"), Group::Control, &poor),
            )
            .unwrap();
    }
    dir
}

fn find<'a>(
    lines: &'a [Line],
    group: &str,
    comparison: &str,
    metric: &str,
    test: &str,
) -> &'a Line {
    lines
        .iter()
        .find(|l| {
            l.group == group
                && l.comparison.starts_with(comparison)
                && l.metric == metric
                && l.test.name() == test
        })
        .unwrap_or_else(|| panic!("no line {group} {comparison} {metric} {test}"))
}

#[test]
fn the_table_shows_the_improvement_of_the_target_group_only() {
    let dir = cohort_dir("table");
    let protocol = Protocol::default_protocol();
    let c = load_cohort(&dir, &protocol).unwrap();
    assert_eq!(c.participants.len(), 10);
    assert!(c.excluded.is_empty());
    let names: Vec<String> = c.comparisons.iter().map(|c| c.label()).collect();
    assert_eq!(names, ["h1: P1 → P9 (S1)", "h2: P2 → P8 (S2)"]);
    let lines = table(&c);
    // 2 comparisons × (4 metrics × (2 groups + between) + ADE pooled for 2 groups).
    assert_eq!(lines.len(), 2 * (4 * 3 + 2));

    let t = find(&lines, "target", "h1", "ade", "wilcoxon");
    assert_eq!(t.n, 5);
    assert_eq!(t.median_after, Some(0.0), "perfect rewards after training");
    assert_eq!(t.reduction_pct, Some(100.0));
    // Five distinct positive differences: exact p = 2 · (1/2⁵) = 0.0625.
    assert!((t.p.unwrap() - 0.0625).abs() < 1e-12, "{:?}", t.p);
    assert_eq!(t.statistic, Some(0.0));

    let pooled = find(&lines, "target", "h1", "ade", "wilcoxon_pooled_demos");
    assert_eq!(pooled.n, 40, "5 participants × 8 demos");
    assert!(pooled.p.unwrap() < 1e-6);
    assert!(pooled.after.iter().all(|&e| e == 0.0));

    let control = find(&lines, "control", "h1", "ade", "wilcoxon");
    assert_eq!(control.before, control.after, "no change without guidance");
    assert_eq!(control.p, Some(1.0), "all differences zero");
    assert_eq!(control.reduction_pct, Some(0.0));

    let between = find(&lines, "target vs control", "h1", "ade", "mannwhitneyu");
    assert_eq!(between.n, 10);
    assert!(between.before.iter().all(|&d| d < 0.0), "target ADE fell");
    assert!(between.after.iter().all(|&d| d == 0.0));
    assert_eq!(
        between.statistic,
        Some(0.0),
        "no target change above a control change"
    );
    assert!(between.p.unwrap() < 0.05);

    // Transfer: S2 learnt from perfect P8 rewards has zero ADE and (near) ideal trajectories.
    let h2 = find(&lines, "target", "h2", "armse", "wilcoxon");
    assert!(h2.median_after.unwrap() < h2.median_before.unwrap());
}

#[test]
fn records_that_do_not_count_are_listed_with_their_reason() {
    let dir = cohort_dir("excluded");
    let store = Store::open(&dir).unwrap();
    let lock = store.lock_folder().unwrap();
    let p = Protocol::default_protocol();
    let mut unfinished = complete_session(&p, "U1", Group::Target, &|_, i| i);
    unfinished.status = rewardlab::study::Status::InProgress;
    store.save(&lock, &unfinished).unwrap();
    let mut other = complete_session(&p, "O1", Group::Target, &|_, i| i);
    other.protocol.name = "pilot".into();
    store.save(&lock, &other).unwrap();
    let mut edited = complete_session(&p, "V1", Group::Target, &|_, i| i);
    edited.protocol.description = "the same name, edited".into();
    store.save(&lock, &edited).unwrap();
    std::fs::write(dir.join("broken.json"), "{ not json").unwrap();
    let c = load_cohort(&dir, &p).unwrap();
    assert_eq!(c.participants.len(), 10);
    let reasons: Vec<String> = c
        .excluded
        .iter()
        .map(|(path, why)| format!("{}: {why}", path.display()))
        .collect();
    assert_eq!(reasons.len(), 4, "{reasons:?}");
    assert!(
        reasons
            .iter()
            .any(|r| r.contains("U1.json") && r.contains("unfinished"))
    );
    assert!(
        reasons
            .iter()
            .any(|r| r.contains("O1.json") && r.contains("protocol `pilot`, not `rewards`"))
    );
    assert!(
        reasons.iter().any(|r| r.contains("V1.json")
            && r.contains("another version of protocol `rewards`")
            && !r.contains("not `rewards`")),
        "{reasons:?}"
    );
    assert!(
        reasons
            .iter()
            .any(|r| r.contains("broken.json") && r.contains("cannot read"))
    );
}

fn analyze(dir: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .arg("analyze")
        .arg(dir)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn the_command_prints_the_table_and_writes_json_csv_and_svg() {
    let dir = cohort_dir("cli");
    let out_dir = temp("cli-out");
    let json = out_dir.join("table.jsonl");
    let (csv, svg) = (out_dir.join("csv"), out_dir.join("svg"));
    let out = analyze(
        &dir,
        &[
            "--json",
            json.to_str().unwrap(),
            "--csv",
            csv.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("10 participants (5 target, 5 control)"),
        "{stdout}"
    );
    assert!(
        stdout.contains("ADE — h1: P1 → P9 (S1)"),
        "box plots: {stdout}"
    );
    assert!(stdout.contains("wilcoxon_pooled_demos"));

    let text = std::fs::read_to_string(&json).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // The participant flow, the 28 lines of the results table and 4 of the beliefs' movement
    // between the groups.
    assert_eq!(lines.len(), 1 + 28 + 4);
    let flow = &lines[0]["flow"];
    assert_eq!(flow["target"]["analysed"], 5, "{flow}");
    assert_eq!(flow["control"]["finished"], 5, "{flow}");
    let lines = &lines[1..];
    assert!(
        lines
            .iter()
            .any(|l| l["metric"] == "w_p toward ideal" && l["test"] == "mannwhitneyu")
    );
    for key in [
        "group",
        "comparison",
        "metric",
        "test",
        "n",
        "before",
        "after",
        "median_before",
        "median_after",
        "reduction_pct",
        "statistic",
        "p",
    ] {
        assert!(lines.iter().all(|l| l.get(key).is_some()), "{key}");
    }

    // Lines about the learnt policies say on how many phases the learner did not settle, as
    // the records themselves say (each phase's result, made when the session ran).
    let unsettled = |group: &str, phase: usize| {
        Store::reader(&dir)
            .unwrap()
            .records()
            .into_iter()
            .map(|(_, r)| r.unwrap())
            .filter(|r| r.group.is_some_and(|g| g.name() == group))
            .filter(|r| !r.phases[phase].result.as_ref().unwrap().converged)
            .count()
    };
    for group in ["target", "control"] {
        let l = lines
            .iter()
            .find(|l| {
                l["group"] == group
                    && l["metric"] == "armse"
                    && l["test"] == "wilcoxon"
                    && l["comparison"].as_str().unwrap().starts_with("h1")
            })
            .unwrap();
        assert_eq!(l["unconverged"]["before"], unsettled(group, 0), "{l}");
        assert_eq!(l["unconverged"]["after"], unsettled(group, 8), "{l}");
        assert_eq!(l["unconverged"]["of"], 5);
    }
    assert!(
        lines
            .iter()
            .filter(|l| l["metric"] == "ade")
            .all(|l| l.get("unconverged").is_none())
    );

    let participants = std::fs::read_to_string(csv.join("participants.csv")).unwrap();
    assert!(
        participants.starts_with("participant,site,group,phase,skill,metric,value,converged\n")
    );
    assert_eq!(
        participants.lines().count(),
        1 + 10 * 4 * 4,
        "participants × phases × metrics, each row saying whether the learner settled"
    );
    let demos = std::fs::read_to_string(csv.join("demos.csv")).unwrap();
    assert_eq!(demos.lines().count(), 1 + 10 * 4 * 8);

    let figures: Vec<_> = std::fs::read_dir(&svg)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(
        figures.len(),
        4 + 10 * 2 + 4,
        "4 box plots, 2 trajectory figures per participant, 4 belief curves"
    );
    for f in &figures {
        let s = std::fs::read_to_string(f).unwrap();
        assert!(
            s.starts_with("<svg") && s.contains("</svg>"),
            "{}",
            f.display()
        );
    }

    // A box plot holds every participant's value before and after as a point, each pair
    // joined, a legend of what is drawn, and each group's n and p (read from the SVG itself).
    let box_plot = std::fs::read_to_string(svg.join("box_h1_S1_ade.svg")).unwrap();
    let texts = common::svg_texts(&box_plot);
    assert_eq!(
        box_plot.matches("<circle").count(),
        10 * 2 + 2,
        "points and the legend's two"
    );
    for label in [
        "before (P1)",
        "after (P9)",
        "one participant, before → after",
    ] {
        assert!(texts.iter().any(|t| t == label), "{label}: {texts:?}");
    }
    for group in ["target", "control"] {
        assert!(
            texts
                .iter()
                .any(|t| t.starts_with(&format!("{group}: n = 5, p = "))),
            "{texts:?}"
        );
    }
    // Tukey whiskers: each box's caps (its short level lines) lie on a participant's point
    // of that box's colour, not at 1.5 IQR past the quartiles where there may be no data.
    for colour in ["#969696", "#19378C"] {
        let lines = box_plot
            .split("<polyline")
            .skip(1)
            .filter(|l| l.contains(&format!("stroke=\"{colour}\" stroke-width=\"2\"")));
        let points: Vec<Vec<(f64, f64)>> = lines
            .map(|l| {
                let list = l
                    .split("points=\"")
                    .nth(1)
                    .unwrap()
                    .split('"')
                    .next()
                    .unwrap();
                list.split_whitespace()
                    .map(|xy| {
                        let (x, y) = xy.split_once(',').unwrap();
                        (x.parse().unwrap(), y.parse().unwrap())
                    })
                    .collect()
            })
            .collect();
        let caps: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.len() == 2 && p[0].1 == p[1].1)
            .filter(|p| (1.0..25.0).contains(&(p[1].0 - p[0].0).abs()))
            .map(|p| ((p[0].0 + p[1].0) / 2.0, p[0].1))
            .collect();
        assert_eq!(
            caps.len(),
            2 * 2,
            "two caps on each of {colour}'s two boxes"
        );
        let dots: Vec<(f64, f64)> = box_plot
            .split("<circle")
            .skip(1)
            .filter(|c| c.contains(&format!("\"{colour}\"")))
            .map(|c| (common::svg_number(c, "cx"), common::svg_number(c, "cy")))
            .collect();
        for (x, y) in caps {
            assert!(
                dots.iter()
                    .any(|&(cx, cy)| (cx - x).abs() <= 1.0 && (cy - y).abs() <= 1.0),
                "a {colour} cap at ({x}, {y}) on no point: {dots:?}"
            );
        }
    }
    // A trajectory figure's legend lies right of the workspace, where it covers no path.
    let path_figure = figures
        .iter()
        .find(|f| {
            let name = f.to_string_lossy();
            name.contains("trajectory_") && name.ends_with("_S1.svg")
        })
        .unwrap();
    let path_svg = std::fs::read_to_string(path_figure).unwrap();
    for label in ["ideal", "learnt before (P1)", "learnt after (P9)", "target"] {
        let at = path_svg
            .split("<text")
            .skip(1)
            .find(|t| t[t.find('>').unwrap() + 1..t.find("</text>").unwrap()].trim() == label)
            .unwrap_or_else(|| panic!("{label} in {path_svg}"));
        let x = common::svg_number(at, "x");
        assert!(x >= 480.0, "{label} at x = {x}");
    }
    let plain = analyze(&dir, &["--plain"]);
    let text = String::from_utf8_lossy(&plain.stdout);
    // The key of the medians, the header, 28 table rows and 4 belief rows; the participant
    // flow in comment lines.
    // The counts first, as a comment line; one minus sign (ASCII) throughout.
    assert!(text.starts_with("# 10 participants (5 target, 5 control); 0 records left out\n# median 1 → 2: before → after"), "{text}");
    assert!(text.lines().nth(2).unwrap().starts_with("group"), "{text}");
    assert!(!text.contains('−') && text.contains("-100.0"), "{text}");
    assert_eq!(
        text.lines().filter(|l| !l.starts_with('#')).count(),
        1 + 28 + 4
    );
    assert!(
        text.contains("# participant flow, protocol `rewards` (10 records):"),
        "{text}"
    );
    let analysed = text
        .lines()
        .find(|l| l.starts_with("#   analysed"))
        .unwrap();
    assert_eq!(
        analysed.split_whitespace().collect::<Vec<_>>(),
        ["#", "analysed", "5", "5"]
    );
}

#[test]
fn a_folder_that_does_not_exist_is_a_clear_error() {
    let out = analyze(Path::new("/no/such/sessions"), &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/sessions"));
}

#[test]
fn the_early_learner_recomputes_the_table_and_says_so() {
    let dir = cohort_dir("early");
    let plain = analyze(&dir, &["--plain"]);
    let early = analyze(&dir, &["--plain", "--learner", "lspi-early"]);
    assert!(
        early.status.success(),
        "{}",
        String::from_utf8_lossy(&early.stderr)
    );
    assert!(String::from_utf8_lossy(&early.stderr).contains("recomputed with lspi-early"));
    // ADE is the answers' error: the same whichever learner runs.
    let ade = |out: &std::process::Output| -> Vec<String> {
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter(|l| l.contains(" ade "))
            .map(String::from)
            .collect()
    };
    assert_eq!(ade(&plain), ade(&early));
    let bad = analyze(&dir, &["--learner", "nope"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn both_learners_side_by_side_are_each_learners_own_table() {
    let dir = cohort_dir("both");
    let json_of = |learner: &str| {
        let file = dir.join(format!("{learner}.jsonl"));
        let out = analyze(
            &dir,
            &["--learner", learner, "--json", file.to_str().unwrap()],
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let lines: Vec<serde_json::Value> = std::fs::read_to_string(&file)
            .unwrap()
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect();
        (out, lines)
    };
    let (_, plain) = json_of("lspi");
    let (_, early) = json_of("lspi-early");
    let (both_out, both) = json_of("both");
    // The table of `both` is lspi's; after it come lspi-early's policy lines, each naming it.
    assert_eq!(both[..plain.len()], plain[..]);
    let early_policy: Vec<&serde_json::Value> = early
        .iter()
        .filter(|l| l["learner"] == "lspi-early")
        .collect();
    let both_early: Vec<&serde_json::Value> = both[plain.len()..].iter().collect();
    assert_eq!(
        early_policy.len(),
        18,
        "3 metrics × 3 groups × 2 comparisons"
    );
    assert_eq!(both_early, early_policy);
    // ADE lines name no learner: they do not depend on one.
    assert!(
        plain
            .iter()
            .filter(|l| l["metric"] == "ade")
            .all(|l| l.get("learner").is_none())
    );
    // On screen: each policy line's label, then a row per learner, within 80 columns.
    let text = String::from_utf8_lossy(&both_out.stdout);
    let section = text
        .split("under each reward learner")
        .nth(1)
        .expect("the side-by-side section");
    assert_eq!(
        section
            .lines()
            .filter(|l| l.starts_with("    lspi "))
            .count(),
        18
    );
    assert_eq!(
        section
            .lines()
            .filter(|l| l.starts_with("    lspi-early "))
            .count(),
        18
    );
    for line in section.lines() {
        assert!(line.chars().count() <= 80, "{line}");
    }
}

#[test]
fn with_no_record_nothing_is_analysed_and_one_line_says_why() {
    let dir = temp("empty");
    std::fs::create_dir_all(&*dir).unwrap();
    let out = analyze(&dir, &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty(), "no table of nobody");
    let said = String::from_utf8_lossy(&out.stderr);
    assert_eq!(said.trim_end().lines().count(), 1, "{said}");
    assert!(
        said.contains("holds no record: nothing to analyze"),
        "{said}"
    );
}

/// `rewardlab ARGS`, run to its end.
fn rewardlab_out(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn two_sites_simulated_with_their_own_seeds_or_prefixes_analyse_together() {
    let dir = temp("two-sim-sites");
    let site = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let (a, b, c) = (site("a"), site("b"), site("c"));
    for (out, extra) in [
        (&a, vec!["--seed", "1"]),
        (&b, vec!["--seed", "2"]),
        (&c, vec!["--prefix", "lyon"]),
    ] {
        let mut args = vec!["simulate", "--per-group", "2", "--out", out.as_str()];
        args.extend(extra);
        let made = rewardlab_out(&args);
        assert!(
            made.status.success(),
            "{}",
            String::from_utf8_lossy(&made.stderr)
        );
    }
    // IDs say which simulation they came from.
    assert!(Path::new(&a).join("sim-rewards-s1-t0001.json").exists());
    assert!(Path::new(&b).join("sim-rewards-s2-c0002.json").exists());
    assert!(Path::new(&c).join("lyon-t0002.json").exists());
    let out = rewardlab_out(&["analyze", &a, &b, &c]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}{stdout}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("12 participants (6 target, 6 control)"),
        "{stdout}"
    );
    // The same seed at two sites draws the same teachers: the same IDs, refused as one
    // participant in two sites.
    let d = site("d");
    let made = rewardlab_out(&["simulate", "--per-group", "2", "--seed", "1", "--out", &d]);
    assert!(made.status.success());
    let same = rewardlab_out(&["analyze", &a, &d]);
    assert_eq!(same.status.code(), Some(2));
    // A prefix no ID can begin with is refused, naming it.
    let bad = rewardlab_out(&[
        "simulate",
        "--per-group",
        "2",
        "--prefix",
        "no/slash",
        "--out",
        &site("e"),
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("\"no/slash\""));
}

#[test]
fn the_protocol_analysed_is_the_records_own() {
    let dir = temp("own-protocol");
    let site = |name: &str| dir.join(name).to_str().unwrap().to_string();
    // A protocol of the lab's own: the example, renamed, with its consent text inline.
    let mut file = common::example_protocol_inline();
    file["name"] = "rtr-replication".into();
    let protocol = dir.join("rtr.json");
    std::fs::write(&protocol, file.to_string()).unwrap();
    let (own, mixed, empty) = (site("own"), site("mixed"), site("empty"));
    let sim = |out: &str, protocol: &str, extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--per-group",
            "3",
            "--protocol",
            protocol,
            "--out",
            out,
        ];
        args.extend(extra);
        let made = rewardlab_out(&args);
        assert!(
            made.status.success(),
            "{}",
            String::from_utf8_lossy(&made.stderr)
        );
    };
    sim(&own, protocol.to_str().unwrap(), &[]);
    // Without --protocol the records' own copy is analysed: all six are participants.
    let out = rewardlab_out(&["analyze", &own]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("6 participants (3 target, 3 control)"),
        "{stdout}"
    );
    let exported = rewardlab_out(&["export", &own, "--out", &site("export")]);
    assert!(
        exported.status.success(),
        "{}",
        String::from_utf8_lossy(&exported.stderr)
    );
    // Two protocols in one folder: refused naming both, unless one is asked for by name.
    sim(&mixed, protocol.to_str().unwrap(), &[]);
    sim(&mixed, "rewards", &["--force"]);
    let out = rewardlab_out(&["analyze", &mixed]);
    let said = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{said}");
    assert!(
        said.contains("2 protocols")
            && said.contains("`rtr-replication` (6 records)")
            && said.contains("`rewards` (6 records)"),
        "{said}"
    );
    let one = rewardlab_out(&["analyze", &mixed, "--protocol", "rtr-replication"]);
    assert!(
        one.status.success(),
        "{}",
        String::from_utf8_lossy(&one.stderr)
    );
    assert!(String::from_utf8_lossy(&one.stdout).contains("6 participants"));
    // Nothing to analyse: exit 2 with one line, and no figures written.
    std::fs::create_dir_all(&empty).unwrap();
    let figures = site("figures");
    let out = rewardlab_out(&["analyze", &empty, "--svg", &figures]);
    let said = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{said}");
    assert_eq!(said.trim().lines().count(), 1, "{said}");
    assert!(said.contains("holds no record"), "{said}");
    assert!(!Path::new(&figures).exists() || std::fs::read_dir(&figures).unwrap().next().is_none());
}
