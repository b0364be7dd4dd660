//! Every screen a participant can see, rendered at 80×24 with and without colour and held by a
//! committed snapshot (`tests/snapshots/`): any change to what a participant sees is a diff to
//! review. A snapshot is the screen's text, then each styled run (row, columns, style).

mod common;

use common::drive::walk;
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::style::{Color, Modifier};
use rewardlab::math::Action;
use rewardlab::robot::{Outcome, Report};
use rewardlab::study::Assignment;
use rewardlab::study::{Group, Protocol};
use rewardlab::study::{Input, Session, Slide, Stage, Turn};
use rewardlab::tui as app;
use rewardlab::tui::Command;
use rewardlab::tui::Theme;
use rewardlab::tui::{Message, Model, Overlay, Screen, update};

const MONO: Theme = Theme {
    color: false,
    ascii: false,
};

/// The screen as text, then its styled runs.
fn dump(buf: &Buffer) -> String {
    let mut out = common::text(buf);
    out.push_str("--- styles\n");
    for y in 0..buf.area.height {
        let mut x = 0;
        while x < buf.area.width {
            let style = |x: u16| {
                let c = &buf[(x, y)];
                (c.fg, c.bg, c.modifier)
            };
            let s = style(x);
            let start = x;
            while x < buf.area.width && style(x) == s {
                x += 1;
            }
            let (fg, bg, m) = s;
            if (fg, bg, m) != (Color::Reset, Color::Reset, Modifier::empty()) {
                out.push_str(&format!(
                    "row {y:2} cols {start:2}-{:2}: fg {fg:?} bg {bg:?} {m:?}\n",
                    x - 1
                ));
            }
        }
    }
    out
}

/// Snapshots of the model's screen in colour and without.
fn snap(name: &str, m: &mut Model) {
    for (color, suffix) in [(true, "colour"), (false, "mono")] {
        let theme = Theme {
            color,
            ascii: false,
        };
        let mut terminal = Terminal::new(TestBackend::new(80, 24)).unwrap();
        app::draw(&mut terminal, m, theme).unwrap();
        insta::assert_snapshot!(
            format!("{name}_{suffix}"),
            dump(terminal.backend().buffer())
        );
    }
}

fn model(protocol: Protocol, group: Group, instant: bool) -> Model {
    let s = Session::new(protocol, "SNAP1", group, Assignment::Given, "sim", 0);
    Model::new(Screen::Session(Box::new(s)), instant)
}

fn session(m: &Model) -> &Session {
    m.session().unwrap()
}

/// The robot's report, as the loop hands it over: for a run asked for, the driver's report;
/// for a run being drawn, the Enter that shows it whole (the simulated robot's report).
fn robot_done(m: &mut Model, outcome: Outcome, reached: usize) {
    let turn = m.session().and_then(Session::turn);
    match (turn, m.run()) {
        (Some(Turn::Running), Some(run)) if run.drawn() => {
            update(m, Command::Confirm, 1);
        }
        (Some(Turn::Asked | Turn::Running), Some(run)) => {
            let reached = reached.min(run.waypoints.len());
            update(m, Message::RobotFinished(Report { reached, outcome }), 1);
        }
        other => panic!("not at a robot's run: {other:?}"),
    }
}

fn default_model(group: Group) -> Model {
    model(Protocol::default_protocol(), group, true)
}

#[test]
fn the_id_screen_with_each_message() {
    let dir = common::Temp::new();
    let mut ctx = common::context(&dir, Some(Group::Control));
    let cases = [
        ("id_empty", ""),
        ("id_refused", ". . / x Enter"),
        ("id_too_long", &"a ".repeat(40)),
    ];
    for (name, keys) in cases {
        let mut run = common::play(&mut ctx, None, keys, (80, 24)).unwrap();
        assert_eq!(run.model.overlay(), None);
        snap(name, &mut run.model);
    }
    // A participant who has finished, typed again.
    let done = common::complete_session(
        &Protocol::default_protocol(),
        "F1",
        Group::Control,
        &|_, ideal| ideal.round(),
    );
    let store = rewardlab::study::Store::open(&dir).unwrap();
    store.save(&store.lock("F1").unwrap(), &done).unwrap();
    let mut run = common::play(&mut ctx, None, "F 1 Enter", (80, 24)).unwrap();
    snap("id_finished", &mut run.model);
    // A participant whose session is open elsewhere (here: this test holds the lock).
    let held = store.lock("L1").unwrap();
    let mut run = common::play(&mut ctx, None, "L 1 Enter", (80, 24)).unwrap();
    assert_eq!(run.model.overlay(), Some(&Overlay::TakeOver("L1".into())));
    snap("id_take_over", &mut run.model);
    let mut run = common::play(&mut ctx, None, "L 1 Enter n", (80, 24)).unwrap();
    snap("id_take_over_declined", &mut run.model);
    drop(held);
}

#[test]
fn welcome_and_every_instructions_screen() {
    let mut m = default_model(Group::Target);
    snap("welcome", &mut m);
    for i in 0..Protocol::default_protocol().phases.len() {
        walk(&mut m, |s| s == Stage::Instructions { phase: i });
        snap(&format!("instructions_p{}", i + 1), &mut m);
    }
}

#[test]
fn rating_feedback_and_worked_example() {
    let mut m = default_model(Group::Target);
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 0, .. }));
    snap("rating_p1", &mut m);
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 2, .. }));
    snap("rating_guided_after", &mut m);
    let mut short = default_model(Group::Control);
    walk(&mut short, |s| {
        matches!(s, Stage::Rating { phase: 4, pair: 3 })
    });
    snap("rating_short_move_inset", &mut short);
    update(&mut m, Message::Input(Input::Slide(Slide::To(-20.0))), 1);
    update(&mut m, Message::Input(Input::Confirm), 2);
    snap("feedback_after", &mut m);
    // A worked example: the ideal in view while answering.
    let mut v = serde_json::to_value(&Protocol::default_protocol().file).unwrap();
    v["phases"][2]["show_ideal"] = "before".into();
    let before = Protocol::build(serde_json::from_value(v).unwrap()).unwrap();
    let mut m = model(before, Group::Target, true);
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 2, .. }));
    snap("rating_guided_before", &mut m);
}

#[test]
fn demonstrating_a_move_and_its_feedback() {
    let mut m = model(Protocol::load("actions").unwrap(), Group::Target, true);
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 0, .. }));
    update(
        &mut m,
        Message::Input(Input::Nudge(Action::new(12.0, -7.0))),
        1,
    );
    snap("demonstrating_p1", &mut m);
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 2, .. }));
    update(
        &mut m,
        Message::Input(Input::Nudge(Action::new(-10.0, 4.0))),
        1,
    );
    update(&mut m, Message::Input(Input::Confirm), 2);
    snap("demonstration_feedback", &mut m);
}

#[test]
fn the_robots_run_while_it_moves_and_for_each_outcome() {
    // Moving: the path drawn as far as the animation has come.
    let mut m = model(Protocol::default_protocol(), Group::Target, false);
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 2, pair: 7 }));
    update(&mut m, Message::Input(Input::Slide(Slide::To(-31.0))), 1);
    update(&mut m, Message::Input(Input::Confirm), 2);
    update(&mut m, Message::Input(Input::Confirm), 3);
    // The simulated robot's run, one tick of its drawing in.
    let n = m.run().unwrap().waypoints.len();
    let planned = Report {
        reached: n,
        outcome: Outcome::Completed,
    };
    update(&mut m, Message::RobotPlanned(planned), 3);
    update(&mut m, Command::Tick, 4);
    snap("robot_moving", &mut m);
    // P3 learns from P3 alone: too few kinds of example, which the screen says.
    robot_done(&mut m, Outcome::Completed, usize::MAX);
    snap("robot_completed_rank_deficient", &mut m);
    for (name, outcome, reached) in [
        ("robot_completed", Outcome::Completed, usize::MAX),
        ("robot_stopped", Outcome::Stopped, 4),
        (
            "robot_fault",
            Outcome::Fault("the arm stopped answering".into()),
            6,
        ),
    ] {
        let mut m = default_model(Group::Control);
        walk(&mut m, |s| matches!(s, Stage::Learnt { phase: 0, .. }));
        robot_done(&mut m, outcome, reached);
        snap(name, &mut m);
    }
}

#[test]
fn overlays_too_small_and_finished() {
    let mut m = default_model(Group::Control);
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 0, .. }));
    update(&mut m, Command::Quit, 1);
    snap("quit_question", &mut m);
    update(&mut m, Command::No, 1);
    update(&mut m, Command::Help, 1);
    snap("help_rating", &mut m);
    update(&mut m, Command::Help, 1);
    for color in [true, false] {
        let theme = Theme {
            color,
            ascii: false,
        };
        let mut terminal = Terminal::new(TestBackend::new(60, 20)).unwrap();
        app::draw(&mut terminal, &m, theme).unwrap();
        let suffix = if color { "colour" } else { "mono" };
        insta::assert_snapshot!(
            format!("too_small_{suffix}"),
            dump(terminal.backend().buffer())
        );
    }
    walk(&mut m, |s| s == Stage::Done);
    snap("finished", &mut m);
    let mut m = default_model(Group::Control);
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 0, .. }));
    // What a full disk makes of the save: "could not save sessions/SNAP1.json: No space left
    // on device (os error 28)".
    let failed = rewardlab::study::StoreError::Save {
        path: "sessions/SNAP1.json".into(),
        cause: std::io::Error::from_raw_os_error(28),
    };
    update(
        &mut m,
        Message::SaveFailed(rewardlab::tui::SaveFailure::Save(failed)),
        1,
    );
    snap("save_failed", &mut m);
}

#[test]
fn the_docs_show_the_rating_and_feedback_screens_as_they_are() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("docs/running-a-study.md")).unwrap();
    for name in ["rating_guided_after", "feedback_after"] {
        let snap = std::fs::read_to_string(
            root.join(format!("tests/snapshots/screens__{name}_mono.snap")),
        )
        .unwrap();
        let body = snap.splitn(3, "---\n").nth(2).unwrap();
        let text = body.split("--- styles").next().unwrap();
        let trimmed: Vec<&str> = text
            .trim_end_matches('\n')
            .lines()
            .map(str::trim_end)
            .collect();
        assert!(
            readme.contains(&trimmed.join("\n")),
            "docs/running-a-study.md's screen section no longer shows {name} as the snapshot holds it"
        );
    }
}

#[test]
fn at_120_by_40_the_grid_is_drawn_as_lines_and_its_words_follow() {
    let mut m = model(Protocol::default_protocol(), Group::Control, true);
    update(&mut m, Message::Input(rewardlab::study::Input::Confirm), 1);
    update(&mut m, Message::Input(rewardlab::study::Input::Confirm), 2);
    let mut terminal = Terminal::new(TestBackend::new(120, 40)).unwrap();
    app::draw(&mut terminal, &m, MONO).unwrap();
    let screen = dump(terminal.backend().buffer());
    // The dots are 3.5 mm apart at this size, and the panel says so.
    assert!(screen.contains("their dots 3.5 mm"), "{screen}");
    insta::assert_snapshot!("rating_p1_120x40_mono", screen);
}

/// The cells inside the workspace's frame of an 80×24 ASCII frame (rows 2 to 17, columns 1 to
/// 36), row by row.
fn workspace_inside(frame: &str) -> String {
    frame
        .lines()
        .skip(2)
        .take(16)
        .map(|row| row.chars().skip(1).take(36).collect::<String>())
        .collect::<Vec<_>>()
        .join("\n")
}

/// The frame of `m` at 80×24 in ASCII, after asserting that every cell is ASCII.
fn ascii_frame(m: &mut Model) -> String {
    let ascii = Theme {
        color: false,
        ascii: true,
    };
    let mut terminal = Terminal::new(TestBackend::new(80, 24)).unwrap();
    app::draw(&mut terminal, m, ascii).unwrap();
    let buf = terminal.backend().buffer();
    for (i, cell) in buf.content.iter().enumerate() {
        assert!(cell.symbol().is_ascii(), "cell {i}: {:?}", cell.symbol());
    }
    dump(buf)
}

#[test]
fn an_ascii_terminal_gets_every_screen_in_ascii_with_its_legend_matching_its_marks() {
    for guided in [false, true] {
        let group = if guided {
            Group::Target
        } else {
            Group::Control
        };
        let mut m = default_model(group);
        // Every stage of the whole study, drawn: nothing outside ASCII, ever.
        for t in 1..2_000 {
            ascii_frame(&mut m);
            let stage = session(&m).stage();
            if stage == Stage::Done {
                break;
            }
            walk(&mut m, |s| s != stage);
            let _ = t;
        }
    }
    let mut m = default_model(Group::Target);
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 0, .. }));
    let p1 = ascii_frame(&mut m);
    insta::assert_snapshot!("ascii_rating_p1", p1);
    // The legend's glyphs are the marks' characters: the box `#`, the target `+`, the hand `@`,
    // the move `*` with its head where it points (P1's first move goes down: `v`).
    for legend in [
        "@ where the hand is",
        "*v the move it makes",
        "# the biggest moves allowed",
        "+ the target point",
    ] {
        assert!(p1.contains(legend), "{legend}: {p1}");
    }
    // Each mark once where it is one of a kind: the hand, the target, the move's tip.
    let inside = workspace_inside(&p1);
    for mark in ['@', '+', 'v'] {
        assert_eq!(inside.matches(mark).count(), 1, "{mark}: {inside}");
    }
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 1, .. }));
    let p2 = ascii_frame(&mut m);
    assert!(p2.contains("| the target line"), "{p2}");
    insta::assert_snapshot!("ascii_rating_p2_line", p2);
    walk(&mut m, |s| matches!(s, Stage::Feedback { phase: 2, .. }));
    let feedback = ascii_frame(&mut m);
    // The reward bars (`%` yours, `=` the ideal) are no mark of the workspace's.
    assert!(
        feedback.contains("% you gave") && feedback.contains("= ideal"),
        "{feedback}"
    );
    assert!(!workspace_inside(&feedback).contains('%'), "{feedback}");
    insta::assert_snapshot!("ascii_feedback_guided", feedback);
    walk(&mut m, |s| matches!(s, Stage::Learnt { phase: 2, .. }));
    robot_done(&mut m, Outcome::Completed, 100);
    let run = ascii_frame(&mut m);
    assert!(
        run.contains("** the robot's path") && run.contains(":: the ideal path"),
        "{run}"
    );
    insta::assert_snapshot!("ascii_robot_run", run);
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 3, .. }));
    update(&mut m, Command::Help, 1);
    let help = ascii_frame(&mut m);
    assert!(
        help.contains("Left / Right") || help.contains("Left/Right"),
        "{help}"
    );
    insta::assert_snapshot!("ascii_help", help);
    update(&mut m, Command::Help, 1);
    // A magnified move (P5's): its frame `[=]` is nothing the workspace's marks use, so the
    // target's `+` is still the only one.
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 4, .. }));
    let inset = ascii_frame(&mut m);
    let inside = workspace_inside(&inset);
    if inset.contains("times larger") {
        assert!(inside.contains("[=") && inside.contains("=]"), "{inset}");
    }
    assert_eq!(inside.matches('+').count(), 1, "{inset}");
}

/// The example protocol with steps around the phases (docs/examples).
fn consented() -> Model {
    let p = Protocol::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/examples/with-consent.json"
    ))
    .unwrap();
    let mut s = Session::new(p, "SNAP1", Group::Target, Assignment::Given, "sim", 0);
    // A seeded draw, so that the last screen's snapshot holds still.
    s.draw_completion_code(&mut <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1));
    Model::new(Screen::Session(Box::new(s)), true)
}

#[test]
fn the_steps_around_the_phases() {
    let mut m = consented();
    snap("step_consent_top", &mut m);
    update(&mut m, Command::Scroll(i32::MAX), 1);
    snap("step_consent_end", &mut m);
    let at = |m: &mut Model, step: usize, item: usize| {
        walk(m, |s| s == Stage::Step { step, item });
    };
    at(&mut m, 1, 0);
    update(&mut m, Command::Type('2'), 1);
    snap("step_question_number", &mut m);
    update(&mut m, Command::Back, 1); // erased: the careful participant types its own
    at(&mut m, 1, 1);
    update(&mut m, Command::Confirm, 1);
    snap("step_question_refused", &mut m);
    at(&mut m, 1, 2);
    update(&mut m, Command::Pick(2), 1);
    snap("step_question_likert", &mut m);
    at(&mut m, 1, 3);
    for c in [
        Command::Toggle,
        Command::Move(1),
        Command::Move(1),
        Command::Toggle,
    ] {
        update(&mut m, c, 1);
    }
    snap("step_question_multi", &mut m);
    at(&mut m, 2, 0);
    snap("step_message", &mut m);
    at(&mut m, 3, 1);
    for c in "by feel".chars() {
        update(&mut m, Command::Type(c), 1);
    }
    snap("step_question_text", &mut m);
    at(&mut m, 4, 0);
    snap("step_debrief", &mut m);
    walk(&mut m, |s| s == Stage::Done);
    snap("step_done_with_code", &mut m);
    let mut declined = consented();
    // `d` asks first: declining cannot be undone.
    update(&mut declined, Command::Decline, 1);
    snap("step_decline_question", &mut declined);
    update(&mut declined, Command::Yes, 1);
    snap("step_declined", &mut declined);
}
