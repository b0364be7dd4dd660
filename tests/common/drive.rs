//! A model driven by a careful participant, for tests: the ideal reward (rounded to
//! the slider's steps) or the ideal move for every pair, Enter everywhere, the robot's runs
//! completed; on the steps around the phases, the consent read to its end and agreed to, and
//! every question answered with its first option, its lowest number or a word. Answers go to
//! the engine through the model; the robot's turn and the steps go through `update`, as the
//! loop's messages would.

// Every path through `rewardlab::`, so that the library's own unit tests can include this file
// too (`src/tui/mod.rs`; the library names itself `rewardlab`).
use rewardlab::math::Action;
use rewardlab::robot::{Outcome, Report};
use rewardlab::study::{Input, ItemKind, Session, Slide, Stage, StepKind, Turn};
use rewardlab::tui::Command;
use rewardlab::tui::{Message, Model, update};

/// Answers until `until` holds of the stage. Panics if the session ends first (a test's
/// mistake), or after 10,000 inputs.
pub fn walk(m: &mut Model, until: impl Fn(Stage) -> bool) {
    for t in 1..10_000 {
        let s: &Session = m.session().expect("a session is open");
        let stage = s.stage();
        if until(stage) {
            return;
        }
        match stage {
            Stage::Rating { phase, pair } if s.demonstrating(phase) => {
                let u = s.record().phases[phase].pairs[pair]
                    .ideal_action
                    .expect("an action phase records the ideal move");
                update(m, Message::Input(Input::Point(Action::from(u))), t);
            }
            Stage::Rating { phase, pair } => {
                let r = s.record().phases[phase].pairs[pair].ideal_reward.round();
                update(m, Message::Input(Input::Slide(Slide::To(r))), t);
            }
            Stage::Learnt { turn, .. } => {
                // The simulated robot's run, its report, then Enter until the screen is left.
                if let (Turn::Asked, Some(run)) = (turn, m.run()) {
                    let report = Report {
                        reached: run.waypoints.len(),
                        outcome: Outcome::Completed,
                    };
                    update(m, Message::RobotPlanned(report), t);
                }
                update(m, Command::Confirm, t);
                continue;
            }
            Stage::Step { step, item } => {
                let spec = &s.protocol().file.steps[step];
                let commands: Vec<Command> = match spec.items.get(item).map(|i| &i.answer) {
                    _ if spec.kind == StepKind::Consent => {
                        vec![Command::Scroll(i32::MAX), Command::Agree]
                    }
                    Some(ItemKind::Number { min, .. }) => {
                        let mut typed: Vec<Command> =
                            min.to_string().chars().map(Command::Type).collect();
                        typed.push(Command::Confirm);
                        typed
                    }
                    Some(ItemKind::Text { .. }) => vec![Command::Type('x'), Command::Confirm],
                    Some(_) => vec![Command::Pick(0), Command::Confirm],
                    None => vec![Command::Confirm],
                };
                for c in commands {
                    update(m, c, t);
                }
                continue;
            }
            Stage::Done | Stage::Declined => {
                panic!("the session ended before the stage asked for")
            }
            _ => {}
        }
        update(m, Message::Input(Input::Confirm), t);
    }
    panic!("the stage asked for never came");
}
