//! `update` alone: from a screen and overlay, an action leads to the next overlay and exactly
//! these effects; the robot's turn, a failed save and an opening, each as the loop's messages.

use super::*;
use crate::robot::{Outcome, Report};
use crate::study::protocol::{Group, Protocol};
use crate::study::record::Assignment;
use crate::study::{Halt, Stage, Turn};

fn in_session() -> Model {
    let s = Session::new(
        Protocol::default_protocol(),
        "U1",
        Group::Control,
        Assignment::Given,
        "sim",
        0,
    );
    Model::new(Screen::Session(Box::new(s)), true)
}

fn with(overlay: Option<Overlay>) -> Model {
    let mut m = in_session();
    m.overlay = overlay;
    m
}

/// An overlay before, an action, the overlay after and the effects.
type Row = (Option<Overlay>, Command, Option<Overlay>, Vec<AppEffect>);

#[test]
fn overlays_open_close_and_answer_as_their_tables_say() {
    let failed = Some(Overlay::SaveFailed("disk full".into()));
    let rows: Vec<Row> = vec![
        (None, Command::Help, Some(Overlay::Help), vec![]),
        (Some(Overlay::Help), Command::No, None, vec![]),
        (Some(Overlay::Help), Command::Help, None, vec![]),
        (
            Some(Overlay::Help),
            Command::Confirm,
            Some(Overlay::Help),
            vec![],
        ),
        (None, Command::Quit, Some(Overlay::QuitQuestion), vec![]),
        (Some(Overlay::QuitQuestion), Command::No, None, vec![]),
        (
            Some(Overlay::QuitQuestion),
            Command::Yes,
            Some(Overlay::QuitQuestion),
            vec![AppEffect::Quit],
        ),
        // After a failed save nothing is answered; only Ctrl+C ends it.
        (failed.clone(), Command::Confirm, failed.clone(), vec![]),
        (failed.clone(), Command::Quit, failed.clone(), vec![]),
        (
            failed.clone(),
            Command::SlideFine(1),
            failed.clone(),
            vec![],
        ),
        (
            failed.clone(),
            Command::Interrupt,
            failed.clone(),
            vec![AppEffect::Quit],
        ),
        // Ctrl+C asks as `q` does; asked, it quits.
        (
            None,
            Command::Interrupt,
            Some(Overlay::QuitQuestion),
            vec![],
        ),
        (
            Some(Overlay::QuitQuestion),
            Command::Interrupt,
            Some(Overlay::QuitQuestion),
            vec![AppEffect::Quit],
        ),
    ];
    for (n, (overlay, action, next, effects)) in rows.into_iter().enumerate() {
        let mut m = with(overlay);
        let got = update(&mut m, action, 0);
        assert_eq!((m.overlay, got), (next, effects), "row {n}: {action:?}");
    }
}

#[test]
fn the_id_screen_types_deletes_and_opens() {
    let mut m = Model::new(
        Screen::IdEntry {
            text: String::new(),
            error: Some("refused".into()),
        },
        true,
    );
    for c in "P0x".chars() {
        assert_eq!(update(&mut m, Command::Type(c), 0), vec![]);
    }
    assert_eq!(update(&mut m, Command::Back, 0), vec![]);
    assert_eq!(
        update(&mut m, Command::Confirm, 0),
        vec![AppEffect::Open("P0".into())]
    );
    let Screen::IdEntry { error, .. } = &m.screen else {
        panic!("still the ID screen until the loop opens the session");
    };
    assert_eq!(*error, None, "the old error is cleared");
    assert_eq!(update(&mut m, Command::Quit, 0), vec![AppEffect::Quit]);
}

#[test]
fn a_confirmed_answer_asks_for_a_save() {
    let mut m = in_session();
    assert_eq!(update(&mut m, Command::Confirm, 0), vec![], "welcome");
    assert_eq!(update(&mut m, Command::Confirm, 1), vec![], "instructions");
    assert_eq!(update(&mut m, Command::SlideFine(-1), 2), vec![]);
    assert_eq!(update(&mut m, Command::Confirm, 3), vec![AppEffect::Save]);
}

/// A model at the end of P1's answers, its robot's run asked for (drawn by the clock).
fn at_the_run() -> Model {
    let s = Session::new(
        Protocol::default_protocol(),
        "U2",
        Group::Control,
        Assignment::Given,
        "sim",
        0,
    );
    let mut m = Model::new(Screen::Session(Box::new(s)), false);
    // The welcome, P1's instructions, then a reward for each of its 8 pairs.
    update(&mut m, Command::Confirm, 0);
    update(&mut m, Command::Confirm, 0);
    for _ in 0..8 {
        update(&mut m, Command::SlideFine(-1), 0);
        update(&mut m, Command::Confirm, 0);
    }
    let asked = Stage::Learnt {
        phase: 0,
        turn: Turn::Asked,
    };
    assert_eq!(m.session().unwrap().stage(), asked);
    assert!(m.run().is_some() && m.arm_moving());
    m
}

fn turn(m: &Model) -> Option<Turn> {
    m.session()?.turn()
}

fn planned(m: &Model) -> usize {
    m.run().map_or(0, |r| r.waypoints.len())
}

fn report(reached: usize, outcome: Outcome) -> Report {
    Report { reached, outcome }
}

/// What the record kept of P1's run.
fn recorded(m: &Model) -> Option<(usize, Outcome)> {
    let run = m.session()?.record().phases[0]
        .result
        .as_ref()?
        .robot
        .as_ref()?;
    Some((run.reached, run.outcome.clone()))
}

#[test]
fn the_simulated_robots_run_is_drawn_by_the_clock_and_reported_when_the_drawing_ends() {
    let mut m = at_the_run();
    let n = planned(&m);
    assert!(n > 2 * STEPS_PER_TICK, "a run long enough to draw: {n}");
    update(
        &mut m,
        Message::RobotPlanned(report(n, Outcome::Completed)),
        1,
    );
    assert!(m.drawing_run() && m.animating());
    update(&mut m, Command::Tick, 2);
    assert_eq!(m.run().unwrap().shown, 1 + STEPS_PER_TICK);
    assert_eq!(recorded(&m), None, "not reported while drawn");
    // The first Enter shows it whole, and the report goes to the engine with a save.
    assert_eq!(update(&mut m, Command::Confirm, 3), vec![AppEffect::Save]);
    assert_eq!(turn(&m), Some(Turn::Reported { halted: None }));
    assert_eq!(recorded(&m), Some((n, Outcome::Completed)));
    // The next Enter leaves the robot's screen, and no run is shown there.
    update(&mut m, Command::Confirm, 4);
    assert_eq!((turn(&m), m.run()), (None, None));
}

#[test]
fn space_stops_the_simulated_robots_drawing_where_it_is() {
    let mut m = at_the_run();
    let n = planned(&m);
    update(
        &mut m,
        Message::RobotPlanned(report(n, Outcome::Completed)),
        1,
    );
    update(&mut m, Command::Tick, 2);
    assert_eq!(update(&mut m, Command::StopRobot, 3), vec![AppEffect::Save]);
    let shown = 1 + STEPS_PER_TICK;
    assert_eq!(recorded(&m), Some((shown, Outcome::Stopped)));
    assert_eq!(m.run().unwrap().waypoints.len(), shown, "cut there");
}

#[test]
fn the_arms_run_follows_its_progress_and_a_window_too_small_halts_it() {
    let mut m = at_the_run();
    update(&mut m, Message::RobotMoving, 1);
    assert_eq!(turn(&m), Some(Turn::Running));
    assert!(m.arm_moving() && !m.drawing_run());
    update(&mut m, Message::RobotProgress(5), 2);
    assert_eq!(m.run().unwrap().shown, 5);
    assert_eq!(update(&mut m, Command::Confirm, 3), vec![], "Enter waits");
    // The window shrinks: the arm is halted, once.
    assert_eq!(
        update(&mut m, Message::Resized(60, 20), 4),
        vec![AppEffect::StopRobot]
    );
    assert_eq!(update(&mut m, Message::Resized(59, 20), 4), vec![]);
    update(&mut m, Message::Resized(80, 24), 5);
    let effects = update(
        &mut m,
        Message::RobotFinished(report(7, Outcome::Stopped)),
        6,
    );
    assert_eq!(effects, vec![AppEffect::Save]);
    assert_eq!(
        turn(&m),
        Some(Turn::Reported {
            halted: Some(Halt::WindowTooSmall)
        })
    );
    assert_eq!(recorded(&m), Some((7, Outcome::Stopped)));
    assert_eq!(
        m.run().unwrap().waypoints.len(),
        7,
        "drawn as far as it got"
    );
}

#[test]
fn a_fault_opens_the_experimenters_choice_over_any_question() {
    let mut m = at_the_run();
    update(&mut m, Message::RobotMoving, 1);
    update(&mut m, Command::Quit, 2);
    assert_eq!(m.mode(), Mode::QuitQuestion);
    let fault = Outcome::Fault("unplugged".into());
    update(&mut m, Message::RobotFinished(report(2, fault.clone())), 3);
    assert_eq!((m.mode(), m.overlay.clone()), (Mode::RobotFault, None));
    assert_eq!(recorded(&m), Some((2, fault)));
    assert_eq!(
        update(&mut m, Command::Confirm, 4),
        vec![],
        "no key but the choice"
    );
    assert_eq!(
        update(&mut m, Command::StopSession, 4),
        vec![AppEffect::Quit]
    );
    assert_eq!(
        update(&mut m, Command::UseSimulation, 5),
        vec![AppEffect::UseSimulation("unplugged".into())]
    );
    // The choice is made when the switch it asks for is recorded.
    assert_eq!(m.mode(), Mode::RobotFault);
    // The simulated robot takes over: the switch is recorded and saved.
    let replaced = Message::RobotReplaced {
        name: "sim".into(),
        why: "unplugged".into(),
    };
    assert_eq!(update(&mut m, replaced, 6), vec![AppEffect::Save]);
    let sitting = m.session().unwrap().record().sittings.last().unwrap();
    assert_eq!(sitting.robot_changes.len(), 1);
    assert_eq!(m.mode(), Mode::Session(OnScreen::Reading));
}

#[test]
fn after_a_failed_save_the_run_is_gone_the_arm_stops_and_no_answer_is_taken() {
    let mut m = at_the_run();
    update(&mut m, Message::RobotMoving, 1);
    let effects = update(
        &mut m,
        Message::SaveFailed(SaveFailure::disk("disk full")),
        2,
    );
    assert_eq!(effects, vec![AppEffect::StopRobot]);
    assert_eq!(
        (m.mode(), m.save_failure()),
        (Mode::SaveFailed, Some("record.json: disk full"))
    );
    assert!(!m.animating() && !m.arm_moving());
    // The arm's late report changes nothing.
    update(
        &mut m,
        Message::RobotFinished(report(3, Outcome::Completed)),
        3,
    );
    assert_eq!(recorded(&m), None);
    assert_eq!(update(&mut m, Command::Confirm, 4), vec![]);
}

#[test]
fn an_opening_shows_the_session_offers_a_take_over_or_says_why_not() {
    let id_screen = || {
        Model::new(
            Screen::IdEntry {
                text: String::new(),
                error: None,
            },
            true,
        )
    };
    let session = Session::new(
        Protocol::default_protocol(),
        "O1",
        Group::Control,
        Assignment::Given,
        "sim",
        0,
    );
    let mut m = id_screen();
    let opening = Opening {
        session,
        effects: vec![],
        robot_settings: Some(serde_json::json!({"firmware": "test"})),
    };
    let opened = |result| Message::Opened {
        id: "O1".into(),
        take_over: false,
        result,
    };
    update(&mut m, opened(Ok(Box::new(opening))), 1);
    let sitting = m.session().expect("the session shows").record().sittings[0].clone();
    assert_eq!(
        sitting.robot_settings,
        Some(serde_json::json!({"firmware": "test"}))
    );
    let mut m = id_screen();
    let locked = StoreError::Locked("held by pid 1".into());
    update(&mut m, opened(Err(OpenError::Store(locked))), 1);
    assert_eq!(m.overlay, Some(Overlay::TakeOver("O1".into())));
    let mut m = id_screen();
    update(&mut m, opened(Err(OpenError::Finished("O1".into()))), 1);
    let Screen::IdEntry { text, error } = &m.screen else {
        panic!("the ID screen");
    };
    assert_eq!(text, "O1", "what was typed stays");
    assert!(error.is_some());
}
