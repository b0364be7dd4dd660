//! A participant's session driving the emulated uArm: the run recorded with the arm's settings,
//! the stop key, and the experimenter's choice after a fault.

mod common;

use rewardlab::robot::Outcome;
mod emulator;

use std::time::Duration;

use common::play;
use emulator::{Options, start};
use rewardlab::robot::Calibration;
use rewardlab::robot::{Timeouts, Uarm, open_port};
use rewardlab::study::Group;
use rewardlab::tui::Exit;

/// A fresh temporary folder, removed when the test ends.
fn temp(_name: &str) -> common::Temp {
    common::Temp::new()
}

fn context_with_arm(
    dir: &std::path::Path,
    emu: &emulator::Emulator,
    background: bool,
) -> rewardlab::tui::Context {
    // Generous: an answer ends each wait at once, and a busy machine delays the emulator.
    let timeouts = Timeouts {
        command: Duration::from_secs(10),
        motion: Duration::from_secs(10),
        ready: Duration::from_secs(20),
    };
    let arm = Uarm::connect(
        open_port(&emu.path).unwrap(),
        &emu.path,
        Calibration::default(),
        timeouts,
    )
    .unwrap();
    let mut ctx = common::context(dir, Some(Group::Control));
    ctx.arm().replace(Box::new(arm));
    ctx.arm().set_background(background);
    ctx
}

/// Welcome, P1's instructions and its 8 pairs.
const ONE_PHASE: &str = "Enter Enter Enter Enter Enter Enter Enter Enter Enter Enter";

#[test]
fn the_arm_runs_the_learnt_policy_and_the_record_keeps_its_settings() {
    let emu = start(Options::default());
    let dir = temp("run");
    let mut ctx = context_with_arm(&dir, &emu, false);
    let run = play(&mut ctx, Some("U1"), ONE_PHASE, (80, 24)).unwrap();
    let record = run.record.unwrap();
    let robot = record.phases[0]
        .result
        .as_ref()
        .unwrap()
        .robot
        .as_ref()
        .unwrap();
    assert_eq!(robot.outcome, Outcome::Completed);
    assert_eq!(robot.reached, 100);
    assert!(robot.robot.starts_with("uarm:"));
    assert_eq!(emu.moves().len(), 100);
    let settings = record.sittings[0].robot_settings.as_ref().unwrap();
    assert_eq!(settings["firmware"], "V4.10.0");
    assert_eq!(settings["calibration"]["centre"][0], 200.0);
}

#[test]
fn space_stops_the_arm_at_once() {
    let emu = start(Options {
        move_time: Duration::from_millis(20),
        ..Options::default()
    });
    let dir = temp("stop");
    let mut ctx = context_with_arm(&dir, &emu, true);
    let run = common::play_typed_ahead(
        &mut ctx,
        Some("U2"),
        &format!("{ONE_PHASE} Space"),
        (80, 24),
    )
    .unwrap();
    let robot = run.record.unwrap().phases[0]
        .result
        .as_ref()
        .unwrap()
        .robot
        .clone()
        .unwrap();
    assert_eq!(robot.outcome, Outcome::Stopped);
    assert!(robot.reached < 100, "reached {}", robot.reached);
    assert!(emu.commands().iter().any(|c| c == "RESET"));
}

#[test]
fn after_a_fault_the_experimenter_goes_on_with_the_simulation() {
    let emu = start(Options {
        hang_up_after_moves: Some(20),
        ..Options::default()
    });
    let dir = temp("fault-sim");
    let mut ctx = context_with_arm(&dir, &emu, false);
    let run = play(&mut ctx, Some("U3"), ONE_PHASE, (80, 24)).unwrap();
    assert!(run.screen.contains("fault"), "{}", run.screen);
    assert!(run.screen.contains("simulated robot"), "{}", run.screen);
    // s: the simulation from now on; the session goes on to P2.
    let emu = start(Options {
        hang_up_after_moves: Some(20),
        ..Options::default()
    });
    let dir = temp("fault-sim-2");
    let mut ctx = context_with_arm(&dir, &emu, false);
    let run = play(
        &mut ctx,
        Some("U3"),
        &format!("{ONE_PHASE} s Enter Enter Enter"),
        (80, 24),
    );
    let run = run.unwrap();
    let record = run.record.unwrap();
    let p1 = record.phases[0]
        .result
        .as_ref()
        .unwrap()
        .robot
        .clone()
        .unwrap();
    assert!(
        p1.outcome
            .to_string()
            .starts_with("fault: the connection to the arm was lost"),
        "{}",
        p1.outcome
    );
    let changes = &record.sittings.last().unwrap().robot_changes;
    assert!(
        changes
            .iter()
            .any(|c| c.to == "sim" && c.from.starts_with("uarm:")),
        "{changes:?}"
    );
    assert!(
        run.screen.contains("move 1 of 8") || run.screen.contains("move 2 of 8"),
        "{}",
        run.screen
    );
}

#[test]
fn after_a_fault_the_experimenter_may_stop_the_session() {
    let emu = start(Options {
        fail: Some(("G0".into(), 27)),
        ..Options::default()
    });
    let dir = temp("fault-stop");
    let mut ctx = context_with_arm(&dir, &emu, false);
    let run = play(&mut ctx, Some("U4"), &format!("{ONE_PHASE} q"), (80, 24)).unwrap();
    assert_eq!(run.exit, Exit::Quit);
    let record = run.record.unwrap();
    let robot = record.phases[0]
        .result
        .as_ref()
        .unwrap()
        .robot
        .clone()
        .unwrap();
    assert!(
        robot.outcome.to_string().contains("detached"),
        "{}",
        robot.outcome
    );
}

/// A key script, then the window shrinking to `small` (as the participant drags it), then
/// nothing.
struct ThenShrink {
    keys: std::vec::IntoIter<ratatui::crossterm::event::Event>,
    watch: std::rc::Rc<std::cell::RefCell<common::backend::Watch>>,
    small: (u16, u16),
    shrunk: bool,
}

impl rewardlab::tui::Events for ThenShrink {
    fn next(
        &mut self,
        _timeout: Duration,
    ) -> std::io::Result<Option<ratatui::crossterm::event::Event>> {
        if let Some(key) = self.keys.next() {
            return Ok(Some(key));
        }
        if self.shrunk {
            return Ok(None);
        }
        self.shrunk = true;
        self.watch.borrow_mut().size = self.small;
        let (w, h) = self.small;
        Ok(Some(ratatui::crossterm::event::Event::Resize(w, h)))
    }
    fn exhausted(&self) -> bool {
        self.shrunk
    }
}

#[test]
fn the_arm_halts_when_the_window_becomes_too_small_to_watch_it() {
    let emu = start(Options {
        move_time: Duration::from_millis(20),
        ..Options::default()
    });
    let dir = temp("small");
    let mut ctx = context_with_arm(&dir, &emu, true);
    let mut model = common::opened(&mut ctx, "U5", true);
    let (backend, watch) = common::backend::Watched::new(80, 24);
    let mut terminal = ratatui::Terminal::new(backend).unwrap();
    let keys = rewardlab::tui::parse_keys(ONE_PHASE).unwrap();
    let mut events = ThenShrink {
        keys: keys.into_iter(),
        watch: std::rc::Rc::clone(&watch),
        small: (60, 20),
        shrunk: false,
    };
    rewardlab::tui::run(&mut terminal, &mut events, &mut ctx, &mut model).unwrap();
    let record = model.session().unwrap().record().clone();
    let robot = record.phases[0]
        .result
        .as_ref()
        .unwrap()
        .robot
        .clone()
        .unwrap();
    assert_eq!(robot.outcome, Outcome::Stopped, "{robot:?}");
    assert!(robot.reached < 100, "reached {}", robot.reached);
    assert!(
        emu.commands().iter().any(|c| c == "RESET"),
        "halted as by Space"
    );
    // Large again, the screen says why it stopped.
    watch.borrow_mut().size = (80, 24);
    let mut nothing = rewardlab::tui::ScriptEvents::new(Vec::new());
    rewardlab::tui::run(&mut terminal, &mut nothing, &mut ctx, &mut model).unwrap();
    let screen = terminal.backend().text().replace('│', " ");
    let words: String = screen.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(words.contains("too small to watch it"), "{screen}");
}
