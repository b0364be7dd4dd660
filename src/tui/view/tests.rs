//! The session screen decided without a terminal: each stage's header, workspace, words and
//! answer line, read off the protocol and the record independently of the view's code.

use super::*;
use crate::study::protocol::{Group, Protocol};
use crate::study::record::Assignment;
use crate::study::{Input, Slide};
use crate::tui::drive::walk;
use crate::tui::update::{Message, Screen, update};

/// The participant's terminal.
const SCREEN: ratatui::layout::Rect = ratatui::layout::Rect::new(0, 0, 80, 24);

fn model(protocol: Protocol, group: Group) -> Model {
    let s = Session::new(protocol, "V1", group, Assignment::Given, "sim", 0);
    Model::new(Screen::Session(Box::new(s)), false)
}

/// A drawing with no room for an inset anywhere (insets are `ui`'s tests').
fn nowhere(_: ratatui::layout::Rect, _: &Workspace, _: Wanted) -> Option<Inset> {
    None
}

fn session(m: &Model) -> &Session {
    m.session().expect("a session")
}

fn text(rows: &[Row]) -> Vec<String> {
    rows.iter()
        .map(|r| r.iter().map(|p| p.text.as_str()).collect())
        .collect()
}

fn has_role(rows: &[Row], role: Role) -> bool {
    rows.iter().flatten().any(|p| p.role == role)
}

#[test]
fn the_first_pair_shows_the_protocols_pair_and_an_active_slider_without_the_ideal() {
    let p = Protocol::default_protocol();
    let (n, first) = (p.phases.len(), p.phases[0].clone());
    let mut m = model(p, Group::Target);
    walk(&mut m, |s| matches!(s, Stage::Rating { .. }));
    let v = super::session(&m, session(&m), SCREEN, &nowhere);
    assert_eq!(
        v.header,
        format!(
            " {} · part 1 of {n} · move 1 of {} · {} parts after this",
            first.spec.id,
            first.pairs.len(),
            n - 1
        )
    );
    assert_eq!(v.workspace.pair, Some(first.pairs[0]));
    assert_eq!(v.workspace.title, " workspace ");
    assert!(v.workspace.paths.is_empty());
    let Answer::Slider { ideal, active, .. } = v.answer else {
        panic!("{:?}", v.answer)
    };
    assert_eq!((ideal, active), (None, true), "P1 is a test: no ideal bar");
    assert!(!has_role(&v.panel, Role::Ideal), "{:?}", text(&v.panel));
}

/// The default protocol with every phase's `show_ideal` set.
fn showing(when: &str) -> Protocol {
    let mut v = serde_json::to_value(&Protocol::default_protocol().file).unwrap();
    for ph in v["phases"].as_array_mut().unwrap() {
        ph["show_ideal"] = when.into();
    }
    Protocol::build(serde_json::from_value(v).unwrap()).unwrap()
}

/// Walks to the first pair of the first guided phase.
fn first_guided_pair(m: &mut Model) -> (usize, usize) {
    walk(m, |s| {
        matches!(s, Stage::Rating { .. }) && session_guided(&s)
    });
    let Stage::Rating { phase, pair } = session(m).stage() else {
        unreachable!()
    };
    (phase, pair)
}

#[test]
fn a_guided_pair_hides_the_ideal_until_the_answer_then_shows_it_as_feedback() {
    // The default: the ideal is feedback, revealed on Enter, so it cannot be copied.
    assert_eq!(showing("after"), Protocol::default_protocol());
    let mut m = model(Protocol::default_protocol(), Group::Target);
    let (phase, pair) = first_guided_pair(&mut m);
    let v = super::session(&m, session(&m), SCREEN, &nowhere);
    let Answer::Slider { ideal, .. } = v.answer else {
        panic!("{:?}", v.answer)
    };
    assert_eq!(ideal, None, "no ideal bar while answering");
    assert!(!has_role(&v.panel, Role::Ideal), "{:?}", text(&v.panel));
    assert!(
        text(&v.panel)
            .iter()
            .any(|l| l.contains("After Enter you see the ideal reward")),
        "{:?}",
        text(&v.panel)
    );
    m.input(Input::Confirm, 1);
    assert_eq!(session(&m).stage(), Stage::Feedback { phase, pair });
    let v = super::session(&m, session(&m), SCREEN, &nowhere);
    let want = session(&m).record().phases[phase].pairs[pair].ideal_reward;
    let Answer::Slider { ideal, .. } = v.answer else {
        panic!("{:?}", v.answer)
    };
    // On the slider's scale of 1, as every number beside it is.
    assert_eq!(ideal, Some(want.round()), "the ideal bar as feedback");
}

#[test]
fn a_worked_example_shows_the_ideal_while_answering_and_the_record_says_so() {
    let mut m = model(showing("before"), Group::Target);
    let (phase, pair) = first_guided_pair(&mut m);
    let s = session(&m);
    assert_eq!(
        s.record().phases[phase].show_ideal,
        Some(crate::study::protocol::ShowIdeal::Before)
    );
    let v = super::session(&m, s, SCREEN, &nowhere);
    let Answer::Slider { ideal, .. } = v.answer else {
        panic!("{:?}", v.answer)
    };
    assert_eq!(
        ideal,
        Some(s.record().phases[phase].pairs[pair].ideal_reward.round())
    );
    assert!(
        text(&v.panel)
            .iter()
            .any(|l| l == "▒▒▒ the ideal reward for this move"),
        "{:?}",
        text(&v.panel)
    );
}

/// Whether the stage's phase is a guided one for the target group of the default protocol
/// (P3–P7 are, by the study's design).
fn session_guided(stage: &Stage) -> bool {
    let p = Protocol::default_protocol();
    stage
        .phase()
        .is_some_and(|i| p.phases[i].guided(Group::Target))
}

#[test]
fn feedback_says_how_far_and_which_way_the_reward_was_off() {
    let mut m = model(Protocol::default_protocol(), Group::Target);
    walk(&mut m, |s| {
        matches!(s, Stage::Rating { .. }) && session_guided(&s)
    });
    let (phase, pair) = match session(&m).stage() {
        Stage::Rating { phase, pair } => (phase, pair),
        s => panic!("{s:?}"),
    };
    let ideal = session(&m).record().phases[phase].pairs[pair].ideal_reward;
    // Ten above the ideal, on the slider's integer steps: off by 10 minus the rounding.
    let given = (ideal + 10.0).round().min(0.0);
    m.input(Input::Slide(Slide::To(given)), 1);
    m.input(Input::Confirm, 2);
    assert_eq!(session(&m).stage(), Stage::Feedback { phase, pair });
    let v = super::session(&m, session(&m), SCREEN, &nowhere);
    let words = text(&v.panel);
    // The ideal as the slider's scale of 1 shows it (no P3 ideal is a tie).
    let off = given - ideal.round();
    assert!(off >= 1.0, "the test needs a reward above the ideal: {off}");
    let want = format!("You were {off} too high.");
    assert!(words.contains(&want), "{want:?} in {words:?}");
    let Answer::Slider { value, active, .. } = v.answer else {
        panic!("{:?}", v.answer)
    };
    assert_eq!(
        (value, active),
        (given, false),
        "feedback: the slider is shown, not live"
    );
}

#[test]
fn the_robots_run_is_drawn_as_far_as_the_animation_and_the_ideal_only_when_guided() {
    for (group, guided_paths) in [(Group::Target, 2), (Group::Control, 1)] {
        let mut m = model(Protocol::default_protocol(), group);
        // The end of the first training phase (P3).
        walk(&mut m, |s| matches!(s, Stage::Learnt { phase: 2, .. }));
        let n = m.run().expect("the run is asked for").waypoints.len();
        let report = crate::robot::Report {
            reached: n,
            outcome: crate::robot::Outcome::Completed,
        };
        update(&mut m, Message::RobotPlanned(report), 9);
        let a = m.run().expect("the run is on the screen");
        assert_eq!(a.shown, 1, "an animation starts at the first waypoint");
        let want = a.waypoints.clone();
        let v = super::session(&m, session(&m), SCREEN, &nowhere);
        assert_eq!(v.workspace.title, " the robot's run ");
        assert_eq!(v.workspace.paths.len(), guided_paths, "{group:?}");
        assert_eq!(v.workspace.paths[0].points, want);
        assert_eq!(v.workspace.paths[0].shown, 1);
        assert!(!v.workspace.paths[0].ideal);
        assert!(v.workspace.paths.iter().skip(1).all(|p| p.ideal));
        assert!(
            text(&v.panel)
                .iter()
                .any(|l| l.contains("The robot is moving")),
            "{:?}",
            text(&v.panel)
        );
    }
}

#[test]
fn a_demonstration_writes_the_move_out_and_draws_the_arrow_where_it_is() {
    let p = Protocol::load("actions").unwrap();
    let first = p.phases[0].clone();
    let mut m = model(p, Group::Target);
    walk(&mut m, |s| matches!(s, Stage::Rating { .. }));
    m.input(Input::Nudge(Action::new(3.0, -4.0)), 1);
    let v = super::session(&m, session(&m), SCREEN, &nowhere);
    assert_eq!(
        v.answer,
        Answer::Move {
            given: Action::new(3.0, -4.0),
            ideal: None
        },
        "a test phase shows no ideal move"
    );
    assert_eq!(
        v.workspace.pair,
        Some((first.pairs[0].0, Action::new(3.0, -4.0)))
    );
    assert_eq!(v.workspace.ideal_arrow, None);
}

#[test]
fn the_values_are_written_short_and_exact() {
    assert_eq!(format_value(-42.0), "-42");
    assert_eq!(format_value(-42.5), "-42.5");
    assert_eq!(format_value(0.0), "0");
}

#[test]
fn the_verdict_agrees_with_the_numbers_shown_and_equal_ideals_read_equal() {
    use super::on_the_scale;
    use super::panel::verdict;
    let en = crate::tui::words::Words::english();
    // The slider moves in steps of 1: the ideal is shown, and judged, on that scale.
    assert_eq!(verdict(-70.0, -69.54, 1.0, &en), "Spot on.");
    assert_eq!(verdict(-63.0, -62.46, 1.0, &en), "You were 1 too low.");
    assert_eq!(verdict(-60.0, -62.46, 1.0, &en), "You were 2 too high.");
    // As measured on P3: every ideal −31.25, give or take float noise of 4e−15, was shown as
    // −31.2 on some pairs and −31.3 on others. Rounded once, ties away from zero, all read −31.
    for ideal in [-31.25, -31.25 + 4e-15, -31.25 - 4e-15] {
        assert_eq!(super::format_value(on_the_scale(ideal, 1.0)), "-31");
        assert_eq!(verdict(-31.0, ideal, 1.0, &en), "Spot on.");
        assert_eq!(verdict(-30.0, ideal, 1.0, &en), "You were 1 too high.");
        // On a scale of half steps −31.25 is a tie, which goes away from zero: −31.5.
        assert_eq!(on_the_scale(ideal, 0.5), -31.5);
        assert_eq!(verdict(-31.0, ideal, 0.5, &en), "You were 0.5 too high.");
    }
}

#[test]
fn the_footer_and_header_say_what_holds_where_the_participant_is() {
    let mut m = model(Protocol::default_protocol(), Group::Control);
    walk(&mut m, |s| matches!(s, Stage::Rating { .. }));
    let v = super::session(&m, session(&m), SCREEN, &nowhere);
    assert!(v.keys.contains("←→ ±1"), "{}", v.keys);
    // P2's legend names its target as a line, P1's as a point.
    assert!(
        text(&v.panel).iter().any(|l| l == "+ the target point"),
        "{:?}",
        text(&v.panel)
    );
    walk(&mut m, |s| matches!(s, Stage::Rating { phase: 1, .. }));
    let v = super::session(&m, session(&m), SCREEN, &nowhere);
    assert!(
        text(&v.panel).iter().any(|l| l == "│ the target line"),
        "{:?}",
        text(&v.panel)
    );
    // The robot's run being drawn: stop and whole-path keys, no slider keys.
    walk(&mut m, |s| matches!(s, Stage::Learnt { .. }));
    let report = crate::robot::Report {
        reached: 80,
        outcome: crate::robot::Outcome::Completed,
    };
    update(&mut m, Message::RobotPlanned(report), 9);
    assert!(m.animating());
    let v = super::session(&m, session(&m), SCREEN, &nowhere);
    assert!(v.keys.contains("Space/Esc stop the robot"), "{}", v.keys);
    assert!(v.keys.contains("Enter whole path"), "{}", v.keys);
    assert!(!v.keys.contains("±1"), "{}", v.keys);
    // The last two parts: "1 part after this", then "the last part".
    let n = Protocol::default_protocol().phases.len();
    walk(
        &mut m,
        |s| matches!(s, Stage::Rating { phase, .. } if phase == n - 2),
    );
    assert!(
        super::session(&m, session(&m), SCREEN, &nowhere)
            .header
            .ends_with("· 1 part after this")
    );
    walk(
        &mut m,
        |s| matches!(s, Stage::Rating { phase, .. } if phase == n - 1),
    );
    assert!(
        super::session(&m, session(&m), SCREEN, &nowhere)
            .header
            .ends_with("· the last part")
    );
    walk(&mut m, |s| s == Stage::Done);
    assert_eq!(
        super::session(&m, session(&m), SCREEN, &nowhere).keys,
        " Enter/q leave"
    );
}

#[test]
fn a_phase_whose_learning_did_not_settle_says_so_in_plain_words() {
    // Rewards ±k off the ideal, alternating by pair, until one set leaves LSPI unsettled.
    for k in 1..40 {
        let mut m = model(Protocol::default_protocol(), Group::Control);
        walk(&mut m, |s| matches!(s, Stage::Rating { phase: 0, .. }));
        for t in 0..8u64 {
            let Stage::Rating { phase, pair } = session(&m).stage() else {
                unreachable!()
            };
            let ideal = session(&m).record().phases[phase].pairs[pair].ideal_reward;
            let off = if pair % 2 == 0 { k as f64 } else { -(k as f64) };
            m.input(
                Input::Slide(Slide::To((ideal + off).round().clamp(-100.0, 0.0))),
                t,
            );
            m.input(Input::Confirm, t);
        }
        let result = session(&m).record().phases[0].result.clone().unwrap();
        if result.converged || !result.determined {
            continue;
        }
        let report = crate::robot::Report {
            reached: m.run().map_or(0, |r| r.waypoints.len()),
            outcome: crate::robot::Outcome::Completed,
        };
        update(&mut m, Message::RobotFinished(report), 9);
        let words = text(&super::session(&m, session(&m), SCREEN, &nowhere).panel).join(" ");
        // Within half a coarse step of the ideal on average, the learner is named, not the
        // rater; further off, the hint that agreeing rewards help it settle.
        let pairs = &session(&m).record().phases[0].pairs;
        let off = pairs
            .iter()
            .map(|p| (p.reward.unwrap() - p.ideal_reward).abs())
            .sum::<f64>()
            / pairs.len() as f64;
        let want = if off <= 5.0 {
            "the learner's limit"
        } else {
            "did not settle"
        };
        assert!(words.contains(want), "mean off {off}: {words}");
        return;
    }
    panic!("no reward pattern left the learner unsettled");
}

#[test]
fn an_unsettled_learner_is_not_put_on_a_rater_whose_rewards_were_close() {
    use super::panel::unsettled;
    let en = crate::tui::words::Words::english();
    // As measured on P9: each of 8 rewards within 0.9 of the ideal, however they spread.
    let close = unsettled(Some(0.6), Some(9.0), 10.0, &en);
    assert!(close.contains("within 0.6 on average"), "{close}");
    assert!(close.contains("not your mistake"), "{close}");
    assert!(!close.contains("agree with each other"), "{close}");
    // Far from the ideal and from any one reward of the skill's form (residuals spread more
    // than half a coarse step): the hint on agreeing.
    let far = unsettled(Some(12.0), Some(6.0), 10.0, &en);
    assert!(far.contains("agree with each other"), "{far}");
    // Far from the ideal but consistent (a reward of another form, fitted within 5): no hint,
    // since nothing in the record says the rewards disagree.
    for spread in [Some(4.0), None] {
        let consistent = unsettled(Some(12.0), spread, 10.0, &en);
        assert!(!consistent.contains("agree"), "{consistent}");
        assert!(consistent.contains("did not settle"), "{consistent}");
    }
}
