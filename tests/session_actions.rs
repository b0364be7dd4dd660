//! The action-demonstration mode from key scripts: the arrow keys and a click set the move, the
//! record keeps every demonstration, and the robot learns by ridge regression.

mod common;

use common::play;
use rewardlab::study::{Group, Protocol, Stage};

/// A fresh temporary folder, removed when the test ends.
fn temp(_name: &str) -> common::Temp {
    common::Temp::new()
}

fn context(dir: &std::path::Path, group: Group) -> rewardlab::tui::Context {
    let mut ctx = common::context(dir, Some(group));
    ctx.set_protocol(Protocol::load("actions").unwrap());
    ctx
}

/// The S1 gain at γ = 0.9 by hand (README's closed form): −γp/(1+γp), p the Riccati root.
fn s1_gain() -> f64 {
    let g: f64 = 0.9;
    let p = ((2.0 * g - 1.0) + ((1.0 - 2.0 * g).powi(2) + 4.0 * g).sqrt()) / (2.0 * g);
    -g * p / (1.0 + g * p)
}

#[test]
fn a_full_supervised_session_runs_from_a_key_script() {
    for group in Group::ALL {
        let dir = temp(&format!("full-{}", group.name()));
        let mut ctx = context(&dir, group);
        let mut keys = String::from("Enter\n");
        for phase in 0..9 {
            let guided = group == Group::Target && (2..=6).contains(&phase);
            let per = if guided {
                "Left Left Up S-Down Enter Enter "
            } else {
                "Left Left Up S-Down Enter "
            };
            keys += &format!("Enter {} Enter\n", per.repeat(8));
        }
        let run = play(&mut ctx, Some("A1"), &keys, (80, 24)).unwrap();
        assert!(run.screen.contains("Thank you"), "{}", run.screen);
        let record = run.record.unwrap();
        assert_eq!(record.protocol.name, "actions");
        for phase in &record.phases {
            for p in &phase.pairs {
                assert_eq!(p.demo, Some([-2.0, -9.0]), "Left Left Up Shift+Down");
                assert_eq!(p.arrow.len(), 4, "every arrow move is recorded");
                assert!(p.reward.is_none());
                let ideal = p.ideal_action.unwrap();
                if phase.skill == "S1" {
                    // u* = K* x for S1 (unclamped here: |K* x| < 50 inside the workspace).
                    assert!((ideal[0] - s1_gain() * p.state[0]).abs() < 1e-6);
                    assert!((ideal[1] - s1_gain() * p.state[1]).abs() < 1e-6);
                }
            }
            let result = phase.result.as_ref().unwrap();
            assert_eq!(result.learner, rewardlab::study::Learner::Ridge);
            let ade: f64 = phase
                .pairs
                .iter()
                .map(|p| {
                    let u = p.ideal_action.unwrap();
                    ((-2.0 - u[0]).powi(2) + (-9.0 - u[1]).powi(2)).sqrt()
                })
                .sum();
            assert!((result.scores.ade - ade).abs() < 1e-9, "ADE is Σ‖ũ − u*‖");
            assert_eq!(
                phase.guided,
                group == Group::Target && (3..=7).contains(&phase.id[1..].parse::<u32>().unwrap())
            );
        }
        // P1's random states span the plane: the demonstrations determine the gain.
        assert_eq!(record.phases[0].result.as_ref().unwrap().rank, 2);
    }
}

#[test]
fn the_screen_asks_for_a_move_and_guided_phases_show_the_ideal_one() {
    let dir = temp("screen");
    let mut ctx = context(&dir, Group::Target);
    let run = play(&mut ctx, Some("S1"), "Enter Enter Right", (80, 24)).unwrap();
    assert!(
        run.screen.contains("Where should the hand move?"),
        "{}",
        run.screen
    );
    assert!(run.screen.contains("move    (+1, +0) mm"), "{}", run.screen);
    assert!(
        !run.screen.contains("ideal   ("),
        "tests show no ideal move"
    );
    // Welcome, then P1 and P2 (instructions, 8 moves, the robot's run), then P3's instructions:
    // P3 is guided for the target group.
    let skip = format!(
        "Enter {}",
        format!("Enter {} Enter ", "Enter ".repeat(8)).repeat(2)
    );
    // The ideal move is feedback: not in view while answering, shown once the move is confirmed.
    let run = play(&mut ctx, Some("S2"), &format!("{skip} Enter"), (80, 24)).unwrap();
    assert!(!run.screen.contains("ideal   ("), "{}", run.screen);
    assert!(
        run.screen.contains("After Enter you see the ideal move"),
        "{}",
        run.screen
    );
    let confirmed = play(
        &mut ctx,
        Some("S3"),
        &format!("{skip} Enter Enter"),
        (80, 24),
    )
    .unwrap();
    assert!(
        confirmed.screen.contains("Your arrow ends 29.4 mm"),
        "{}",
        confirmed.screen
    );
    assert!(
        confirmed.screen.contains("ideal   ("),
        "{}",
        confirmed.screen
    );
}

#[test]
fn a_click_on_the_workspace_sets_the_arrowhead_and_the_square_limits_it() {
    let dir = temp("click");
    let mut ctx = context(&dir, Group::Control);
    // The first P1 state is about (−13, −18); a click at the canvas centre asks for (13, 18).
    let run = play(
        &mut ctx,
        Some("K1"),
        "Enter Enter Click@18,9 Enter",
        (80, 24),
    )
    .unwrap();
    let record = run.record.unwrap();
    let p = &record.phases[0].pairs[0];
    let demo = p.demo.unwrap();
    let want = [-p.state[0], -p.state[1]];
    assert!(
        (demo[0] - want[0]).abs() <= 3.0 && (demo[1] - want[1]).abs() <= 5.0,
        "{demo:?} vs {want:?}"
    );
    // Forty coarse steps right cannot leave the admissible square.
    let run = play(
        &mut ctx,
        Some("K1"),
        &format!("{} Enter", "S-Right ".repeat(40)),
        (80, 24),
    )
    .unwrap();
    assert_eq!(
        run.record.unwrap().phases[0].pairs[1].demo.unwrap()[0],
        50.0
    );
    assert!(matches!(
        run.model.session().unwrap().stage(),
        Stage::Rating { phase: 0, pair: 2 }
    ));
}
