//! The engine as a table: from a stage, an input leads to a next stage and exactly these
//! effects. The loop and the simulated teachers rely on nothing else.

use super::*;
use crate::robot::Outcome;
use crate::study::protocol::Group;
use crate::study::record::Assignment;

/// What an effect is, without its payload.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Allocate,
    Save,
    RunRobot,
    StopRobot,
}

fn kinds(effects: &[Effect]) -> Vec<Kind> {
    effects
        .iter()
        .map(|e| match e {
            Effect::Allocate => Kind::Allocate,
            Effect::Save => Kind::Save,
            Effect::RunRobot { .. } => Kind::RunRobot,
            Effect::StopRobot => Kind::StopRobot,
        })
        .collect()
}

fn session(group: Group) -> Session {
    Session::new(
        Protocol::default_protocol(),
        "E1",
        group,
        Assignment::Given,
        "sim",
        0,
    )
}

fn learnt(turn: Turn) -> Stage {
    Stage::Learnt { phase: 0, turn }
}

/// A session at P1's robot run, asked for.
fn at_the_run() -> Session {
    let mut s = session(Group::Control);
    s.apply(Input::Confirm, 1);
    s.apply(Input::Confirm, 2);
    for _ in 0..8 {
        s.apply(Input::Confirm, 3);
    }
    assert_eq!(s.stage(), learnt(Turn::Asked));
    s
}

fn done(reached: usize) -> Input {
    Input::RobotDone {
        reached,
        outcome: Outcome::Completed,
    }
}

/// Drives `s` with `steps`, checking each (input → stage, effects).
fn table(s: &mut Session, steps: &[(Input, Stage, Vec<Kind>)]) {
    for (n, (input, stage, effects)) in steps.iter().enumerate() {
        let got = s.apply(input.clone(), 10 + n as u64);
        assert_eq!(
            (s.stage(), kinds(&got)),
            (*stage, effects.clone()),
            "step {n}: {input:?}"
        );
    }
}

#[test]
fn an_unguided_phase_from_welcome_to_the_robot_and_on() {
    let mut s = session(Group::Control);
    let r = |pair| Stage::Rating { phase: 0, pair };
    let mut steps = vec![
        (Input::Confirm, Stage::Instructions { phase: 0 }, vec![]),
        (Input::Confirm, r(0), vec![]),
        // Back on the first pair: nothing happens.
        (Input::Back, r(0), vec![]),
        (Input::Slide(Slide::Fine(-1)), r(0), vec![]),
    ];
    for pair in 0..7 {
        steps.push((Input::Confirm, r(pair + 1), vec![Kind::Save]));
    }
    // The last pair: saved, the learner runs, the robot is asked for.
    steps.push((
        Input::Confirm,
        learnt(Turn::Asked),
        vec![Kind::Save, Kind::RunRobot],
    ));
    // Enter before the robot reports does nothing.
    steps.push((Input::Confirm, learnt(Turn::Asked), vec![]));
    steps.push((Input::RobotRunning, learnt(Turn::Running), vec![]));
    steps.push((Input::Confirm, learnt(Turn::Running), vec![]));
    let over = learnt(Turn::Reported { halted: None });
    steps.push((done(100), over, vec![Kind::Save]));
    // A second report of the same run is not recorded again.
    steps.push((done(100), over, vec![]));
    steps.push((Input::Confirm, Stage::Instructions { phase: 1 }, vec![]));
    table(&mut s, &steps);
    let result = s.record().phases[0].result.as_ref().unwrap();
    assert_eq!(result.robot.as_ref().unwrap().reached, 100);
}

#[test]
fn a_guided_pair_shows_its_feedback_and_back_changes_it() {
    let mut s = session(Group::Target);
    s.apply(Input::Confirm, 0); // welcome
    // To P3, the first guided phase, through P1 and P2 unguided.
    for phase in 0..2 {
        s.apply(Input::Confirm, 1);
        for _ in 0..8 {
            s.apply(Input::Confirm, 2);
        }
        s.apply(done(100), 3);
        s.apply(Input::Confirm, 4);
        assert_eq!(s.stage(), Stage::Instructions { phase: phase + 1 });
    }
    let (rating, feedback) = (
        Stage::Rating { phase: 2, pair: 0 },
        Stage::Feedback { phase: 2, pair: 0 },
    );
    table(
        &mut s,
        &[
            (Input::Confirm, rating, vec![]),
            (Input::Confirm, feedback, vec![Kind::Save]),
            // Backspace from the feedback: back to the same pair, to change it.
            (Input::Back, rating, vec![]),
            (Input::Slide(Slide::Min), rating, vec![]),
            (Input::Confirm, feedback, vec![Kind::Save]),
            (Input::Confirm, Stage::Rating { phase: 2, pair: 1 }, vec![]),
        ],
    );
    let pair = &s.record().phases[2].pairs[0];
    assert_eq!(pair.reward, Some(-100.0));
    assert_eq!(
        pair.revisions.len(),
        1,
        "the first answer is kept as a revision"
    );
}

#[test]
fn every_resume_point_is_where_the_record_stopped() {
    let base = session(Group::Control);
    let resume = |edit: &dyn Fn(&mut Record)| {
        let mut r = base.record().clone();
        edit(&mut r);
        let (s, effects) = Session::resume(r, "sim", 99).unwrap();
        (s.stage(), kinds(&effects))
    };
    // Nothing answered: the welcome screen.
    assert_eq!(resume(&|_| {}), (Stage::Welcome, vec![]));
    // Part of P1 answered: its next pair.
    assert_eq!(
        resume(&|r| r.phases[0].pairs[0].reward = Some(-50.0)),
        (Stage::Rating { phase: 0, pair: 1 }, vec![])
    );
    // All of P1 answered, no learner yet: it runs now.
    let all_p1 = |r: &mut Record| {
        for p in &mut r.phases[0].pairs {
            p.reward = Some(-50.0);
        }
    };
    assert_eq!(
        resume(&all_p1),
        (learnt(Turn::Asked), vec![Kind::Save, Kind::RunRobot])
    );
}

#[test]
fn a_response_time_counts_only_the_showing_it_was_given_in() {
    let mut s = session(Group::Control);
    s.apply(Input::Confirm, 1_000); // welcome
    s.apply(Input::Confirm, 2_000); // P1's instructions: pair 0 shown at 2 s
    s.apply(Input::Slide(Slide::Fine(-3)), 3_000);
    s.apply(Input::Confirm, 4_000); // pair 0: -53, pair 1 shown at 4 s
    // The program is killed on pair 1 and started again a minute later.
    let mut s = Session::resume(s.record().clone(), "sim", 64_000)
        .unwrap()
        .0;
    assert_eq!(s.stage(), Stage::Rating { phase: 0, pair: 1 });
    s.apply(Input::Confirm, 66_500);
    let p1 = &s.record().phases[0].pairs[1];
    assert_eq!(
        (p1.first_shown_ms, p1.shown_ms),
        (Some(4_000), Some(64_000))
    );
    assert_eq!(
        p1.confirmed_ms.unwrap() - p1.shown_ms.unwrap(),
        2_500,
        "not the minute away"
    );
    // Back to pair 1 and confirmed again unchanged: it stands as it was, no revision.
    s.apply(Input::Back, 70_000);
    s.apply(Input::Confirm, 71_000);
    let p1 = &s.record().phases[0].pairs[1];
    assert!(p1.revisions.is_empty(), "{:?}", p1.revisions);
    assert_eq!((p1.shown_ms, p1.confirmed_ms), (Some(64_000), Some(66_500)));
    // Back again and changed: the earlier answer is a revision with its own times, and the new
    // one's time runs from this showing.
    s.apply(Input::Back, 80_000);
    s.apply(Input::Slide(Slide::Fine(1)), 81_000);
    s.apply(Input::Confirm, 82_000);
    let p1 = &s.record().phases[0].pairs[1];
    let earlier = p1.revisions[0];
    assert_eq!(
        (earlier.reward, earlier.shown_ms),
        (Some(-50.0), Some(64_000))
    );
    assert_eq!(earlier.confirmed_ms, 66_500);
    assert_eq!(p1.reward, Some(-49.0));
    assert_eq!((p1.shown_ms, p1.confirmed_ms), (Some(80_000), Some(82_000)));
    assert_eq!(p1.first_shown_ms, Some(4_000));
    assert!(crate::study::check::check(s.record()).is_ok());
}

#[test]
fn a_halt_keeps_its_first_cause_to_the_report_and_enter_waits_for_the_report() {
    let mut s = at_the_run();
    let halting = learnt(Turn::Halting(Halt::Participant));
    let stopped = Input::RobotDone {
        reached: 7,
        outcome: Outcome::Stopped,
    };
    table(
        &mut s,
        &[
            (Input::RobotRunning, learnt(Turn::Running), vec![]),
            (
                Input::Halt(Halt::Participant),
                halting,
                vec![Kind::StopRobot],
            ),
            // The window shrinking after Space asks nothing more: the participant's stop stands.
            (Input::Halt(Halt::WindowTooSmall), halting, vec![]),
            (Input::Confirm, halting, vec![]),
            (
                stopped,
                learnt(Turn::Reported {
                    halted: Some(Halt::Participant),
                }),
                vec![Kind::Save],
            ),
            // Over, nothing halts.
            (
                Input::Halt(Halt::Participant),
                learnt(Turn::Reported {
                    halted: Some(Halt::Participant),
                }),
                vec![],
            ),
            (Input::Confirm, Stage::Instructions { phase: 1 }, vec![]),
        ],
    );
    let run = s.record().phases[0].result.as_ref().unwrap().robot.clone();
    assert_eq!(
        run.map(|r| (r.reached, r.outcome)),
        Some((7, Outcome::Stopped))
    );
}

#[test]
fn a_fault_waits_for_the_experimenters_choice_which_is_recorded() {
    let mut s = at_the_run();
    let fault = Input::RobotDone {
        reached: 2,
        outcome: Outcome::Fault("unplugged".into()),
    };
    let switch = Input::SwitchRobot {
        to: "sim".into(),
        reason: "unplugged".into(),
    };
    table(
        &mut s,
        &[
            (fault, learnt(Turn::Faulted), vec![Kind::Save]),
            (Input::Confirm, learnt(Turn::Faulted), vec![]),
            (
                Input::Halt(Halt::Participant),
                learnt(Turn::Faulted),
                vec![],
            ),
        ],
    );
    assert_eq!(s.fault(), Some("unplugged"));
    table(
        &mut s,
        &[
            (
                switch,
                learnt(Turn::Reported { halted: None }),
                vec![Kind::Save],
            ),
            (Input::Confirm, Stage::Instructions { phase: 1 }, vec![]),
        ],
    );
    assert_eq!(s.fault(), None);
    let changes = &s.record().sittings.last().unwrap().robot_changes;
    assert_eq!(
        changes
            .iter()
            .map(|c| (&*c.from, &*c.to, &*c.reason))
            .collect::<Vec<_>>(),
        [("sim", "sim", "unplugged")]
    );
}
