//! The participant's session driven through the real app loop by key scripts, drawn into
//! ratatui's TestBackend: full runs for both groups, resume, Backspace, quitting, the help,
//! mouse clicks, refused IDs and a terminal that is too small.

mod common;

use rewardlab::robot::Outcome;

use common::{context, phase_keys, play};
use rewardlab::study::Status;
use rewardlab::study::{Group, Stage};
use rewardlab::tui::Exit;

/// A fresh temporary folder, removed when the test ends.
fn temp(_name: &str) -> common::Temp {
    common::Temp::new()
}

/// The ideal reward by hand: S1 penalises 0.01·|x|², S2 only 0.01·x1² (and 1e-17·x2²);
/// both 0.01·|u|².
fn ideal(skill: &str, x: [f64; 2], u: [f64; 2]) -> f64 {
    let state = match skill {
        "S1" => x[0] * x[0] + x[1] * x[1],
        _ => x[0] * x[0] + 1e-15 * x[1] * x[1],
    };
    -0.01 * (state + u[0] * u[0] + u[1] * u[1])
}

fn full_run_keys(guided_training: bool) -> String {
    let mut keys = String::from("Enter\n");
    for phase in 0..9 {
        let training = (2..=6).contains(&phase);
        keys += &phase_keys(guided_training && training, "PageDown Left");
    }
    keys
}

#[test]
fn a_full_run_for_each_group_records_every_pair_and_every_phase() {
    for group in Group::ALL {
        let dir = temp(&format!("full-{}", group.name()));
        let mut ctx = context(&dir, Some(group));
        let keys = full_run_keys(group == Group::Target);
        let run = play(&mut ctx, Some("P01"), &keys, (80, 24)).unwrap();
        assert_eq!(run.exit, Exit::Finished, "exits when complete");
        // Each save is reported back to the model (the last at or after the record's own
        // last update).
        let saved = run.model.saved_ms().expect("the loop said it saved");
        assert!(saved >= run.record.as_ref().unwrap().updated_ms, "{saved}");
        assert!(run.screen.contains("Thank you"), "{}", run.screen);
        let record = run.record.unwrap();
        assert_eq!(record.status, Status::Complete);
        assert_eq!(record.group, Some(group));
        assert_eq!(record.phases.len(), 9);
        for (i, phase) in record.phases.iter().enumerate() {
            let training = (2..=6).contains(&i);
            assert_eq!(
                phase.guided,
                group == Group::Target && training,
                "{}",
                phase.id
            );
            assert_eq!(phase.pairs.len(), 8);
            for p in &phase.pairs {
                // Slider starts at −50; PageDown and Left make it −61.
                assert_eq!(p.slider_start, -50.0);
                assert_eq!(p.reward, Some(-61.0));
                let values: Vec<f64> = p.slider.iter().map(|m| m.value).collect();
                assert_eq!(values, [-60.0, -61.0], "every slider move is recorded");
                assert!((p.ideal_reward - ideal(&phase.skill, p.state, p.action)).abs() < 1e-9);
                assert!(p.shown_ms.unwrap() <= p.confirmed_ms.unwrap());
            }
            let result = phase.result.as_ref().expect("the learner ran");
            let ade: f64 = phase
                .pairs
                .iter()
                .map(|p| (-61.0 - ideal(&phase.skill, p.state, p.action)).abs())
                .sum();
            assert!((result.scores.ade - ade).abs() < 1e-9, "{}", phase.id);
            let robot = result.robot.as_ref().expect("the robot ran");
            assert_eq!(robot.outcome, Outcome::Completed);
            assert_eq!(robot.planned.len(), 100);
            assert_eq!(robot.planned[0], result.robot_start);
        }
        // Training phases learn from every training pair so far (docs/study-design.md's choice).
        let learnt_from = &record.phases[4].result.as_ref().unwrap().learnt_from;
        assert_eq!(learnt_from, &["P3", "P4", "P5"]);
        assert_eq!(
            record.phases[8].result.as_ref().unwrap().learnt_from,
            ["P9"]
        );
        // The record on disk is the one in memory.
        let saved: rewardlab::study::Record =
            serde_json::from_str(&std::fs::read_to_string(dir.join("P01.json")).unwrap()).unwrap();
        assert_eq!(saved, record);
    }
}

#[test]
fn a_scripted_session_and_a_resumed_one_make_records_that_analyze_reads() {
    let dir = temp("analyzed");
    let mut ctx = context(&dir, Some(Group::Target));
    let whole = play(&mut ctx, Some("A1"), &full_run_keys(true), (80, 24)).unwrap();
    assert_eq!(whole.record.unwrap().status, Status::Complete);
    // The second sitting stops after P2 (the program ends) and is resumed at P3.
    let mut ctx = context(&dir, Some(Group::Target));
    let first = format!(
        "Enter\n{}{}",
        phase_keys(false, "Left"),
        phase_keys(false, "Left")
    );
    play(&mut ctx, Some("A2"), &first, (80, 24)).unwrap();
    // The program ends: its lock goes with it.
    drop(ctx);
    let rest: String = (2..9)
        .map(|phase| phase_keys((2..=6).contains(&phase), "PageDown"))
        .collect();
    let mut ctx = context(&dir, None);
    let resumed = play(&mut ctx, Some("A2"), &rest, (80, 24)).unwrap();
    assert_eq!(resumed.record.unwrap().status, Status::Complete);
    let protocol = rewardlab::study::Protocol::default_protocol();
    let cohort = rewardlab::analysis::load_cohort(&dir, &protocol).unwrap();
    assert_eq!(cohort.participants.len(), 2, "{:?}", cohort.excluded);
    assert!(cohort.excluded.is_empty(), "{:?}", cohort.excluded);
}

#[test]
fn a_session_resumes_at_the_next_unanswered_pair() {
    let dir = temp("resume");
    let mut ctx = context(&dir, Some(Group::Control));
    // Welcome, P1 instructions, three pairs rated, then the script (the connection) ends.
    let first = play(
        &mut ctx,
        Some("R1"),
        "Enter Enter Left Enter Left Enter Left Enter Right",
        (80, 24),
    )
    .unwrap();
    assert_eq!(first.exit, Exit::ScriptEnded);
    drop(ctx);
    let mut ctx = context(&dir, None);
    let again = play(&mut ctx, Some("R1"), "", (80, 24)).unwrap();
    assert!(again.screen.contains("move 4 of 8"), "{}", again.screen);
    let record = again.record.unwrap();
    let rewards: Vec<Option<f64>> = record.phases[0].pairs.iter().map(|p| p.reward).collect();
    assert_eq!(
        &rewards[..4],
        &[Some(-51.0), Some(-51.0), Some(-51.0), None]
    );
    assert_eq!(record.sittings.len(), 2, "the resumption is recorded");
    assert_eq!(record.group, Some(Group::Control));
}

#[test]
fn a_phase_whose_pairs_were_all_rated_resumes_with_the_learner() {
    let dir = temp("resume-learner");
    let mut ctx = context(&dir, Some(Group::Target));
    let keys = format!("Enter Enter {}", "Enter ".repeat(8));
    play(&mut ctx, Some("R2"), &keys, (80, 24)).unwrap();
    // Remove the result, as a crash between the last save and the learner would leave it.
    let path = dir.join("R2.json");
    let mut record: rewardlab::study::Record =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    record.phases[0].result = None;
    std::fs::write(&path, serde_json::to_string(&record).unwrap()).unwrap();
    drop(ctx);
    let mut ctx = context(&dir, None);
    let run = play(&mut ctx, Some("R2"), "", (80, 24)).unwrap();
    assert!(run.screen.contains("The robot learnt"), "{}", run.screen);
    assert!(
        run.record.unwrap().phases[0]
            .result
            .as_ref()
            .unwrap()
            .robot
            .is_some()
    );
}

#[test]
fn backspace_re_rates_the_previous_pair_and_keeps_the_old_reward() {
    let dir = temp("back");
    let mut ctx = context(&dir, Some(Group::Control));
    let run = play(
        &mut ctx,
        Some("B1"),
        "Enter Enter Left Enter Left Enter Backspace End Enter",
        (80, 24),
    )
    .unwrap();
    let pairs = &run.record.unwrap().phases[0].pairs;
    assert_eq!(pairs[0].reward, Some(-51.0));
    assert_eq!(pairs[1].reward, Some(0.0), "re-rated with End");
    assert_eq!(pairs[1].revisions.len(), 1);
    assert_eq!(pairs[1].revisions[0].reward, Some(-51.0));
    assert_eq!(pairs[2].reward, None);
    assert!(
        run.screen.contains("move 3 of 8"),
        "back to the first unanswered: {}",
        run.screen
    );
}

#[test]
fn backspace_on_the_first_move_says_so_in_the_screens_words_and_changes_nothing() {
    let dir = temp("back-first");
    let mut ctx = context(&dir, Some(Group::Control));
    let run = play(&mut ctx, Some("B2"), "Enter Enter Backspace", (80, 24)).unwrap();
    assert!(
        run.screen.contains("first move of this part"),
        "{}",
        run.screen
    );
    assert!(run.screen.contains("move 1 of 8"));
}

#[test]
fn guided_phases_show_the_ideal_bar_and_the_difference_once_the_reward_is_given() {
    let dir = temp("guided");
    let mut ctx = context(&dir, Some(Group::Target));
    let skip_tests = format!("Enter {}{}", phase_keys(false, ""), phase_keys(false, ""));
    let keys = format!("{skip_tests} Enter");
    // While answering, the ideal is not in view (it could be copied); the screen says when it comes.
    let rating = play(&mut ctx, Some("G1"), &keys, (80, 24)).unwrap();
    let ideal_row = |screen: &str| {
        screen
            .lines()
            .any(|l| l.starts_with("ideal") && l.trim_end().ends_with("-31"))
    };
    assert!(!ideal_row(&rating.screen), "{}", rating.screen);
    assert!(
        rating.screen.contains("After Enter you see the ideal"),
        "{}",
        rating.screen
    );
    // Resumed with nothing answered in P3, the session shows P3's instructions again first.
    let feedback = play(&mut ctx, Some("G1"), "Enter Enter", (80, 24)).unwrap();
    assert!(feedback.screen.contains("too low"), "{}", feedback.screen);
    // P3's pairs all have the ideal reward −31.25 (radius 50, moves of 25): on the slider's
    // scale of 1, −31 (the nearest step, whatever the float noise).
    assert!(ideal_row(&feedback.screen), "{}", feedback.screen);
    assert!(matches!(
        feedback.model.session().unwrap().stage(),
        Stage::Feedback { phase: 2, pair: 0 }
    ));
}

#[test]
fn the_control_group_never_sees_the_ideal_reward() {
    let dir = temp("control");
    let mut ctx = context(&dir, Some(Group::Control));
    let keys = format!(
        "Enter {}{} Enter",
        phase_keys(false, ""),
        phase_keys(false, "")
    );
    let run = play(&mut ctx, Some("C1"), &keys, (80, 24)).unwrap();
    assert!(run.screen.contains("P3"), "{}", run.screen);
    assert!(!run.screen.contains("ideal"), "{}", run.screen);
}

#[test]
fn quitting_asks_first_and_keeps_the_answers() {
    let dir = temp("quit");
    let mut ctx = context(&dir, Some(Group::Control));
    let stay = play(&mut ctx, Some("Q1"), "Enter Enter Enter q", (80, 24)).unwrap();
    assert!(stay.screen.contains("Quit now?"), "{}", stay.screen);
    let run = play(&mut ctx, Some("Q1"), "q n q y", (80, 24)).unwrap();
    assert_eq!(run.exit, Exit::Quit);
    let saved = std::fs::read_to_string(dir.join("Q1.json")).unwrap();
    assert!(
        saved.contains("\"reward\": -50.0"),
        "the confirmed reward is on disk"
    );
}

#[test]
fn help_lists_the_keys_from_the_bindings_table() {
    let dir = temp("help");
    let mut ctx = context(&dir, Some(Group::Control));
    let run = play(&mut ctx, Some("H1"), "Enter Enter ?", (80, 24)).unwrap();
    for key in ["PageDown", "Shift+Left", "Backspace", "Home", "Enter"] {
        assert!(run.screen.contains(key), "{key}: {}", run.screen);
    }
    let closed = play(&mut ctx, Some("H1"), "Esc", (80, 24)).unwrap();
    assert!(!closed.screen.contains("Shift+Left"));
}

#[test]
fn a_click_on_the_slider_track_sets_the_reward() {
    let dir = temp("mouse");
    let mut ctx = context(&dir, Some(Group::Control));
    // At 80×24 the track is row 19, columns 8..=70 (63 cells spanning −100 … 0).
    let run = play(
        &mut ctx,
        Some("M1"),
        "Enter Enter Click@8,19 Enter Click@70,19 Enter Click@39,19 Enter Click@8,3",
        (80, 24),
    )
    .unwrap();
    let rewards: Vec<Option<f64>> = run.record.unwrap().phases[0]
        .pairs
        .iter()
        .map(|p| p.reward)
        .collect();
    assert_eq!(&rewards[..3], &[Some(-100.0), Some(0.0), Some(-50.0)]);
    // A click off the track changes nothing.
    assert_eq!(run.model.session().unwrap().slider(), -50.0);
}

#[test]
fn keys_that_mean_nothing_are_ignored() {
    let dir = temp("ignored");
    let mut ctx = context(&dir, Some(Group::Control));
    let run = play(
        &mut ctx,
        Some("I1"),
        "Enter Enter x Tab Up Down 7 C-x Esc",
        (80, 24),
    )
    .unwrap();
    let pair = &run.record.unwrap().phases[0].pairs[0];
    assert!(pair.slider.is_empty() && pair.reward.is_none());
}

#[test]
fn the_id_screen_refuses_bad_ids_and_opens_good_ones() {
    use rewardlab::tui::Screen;
    let dir = temp("ids");
    let mut ctx = context(&dir, Some(Group::Control));
    for bad in ["../etc", "a/b", "with space", "x.json"] {
        let keys: Vec<String> = bad
            .chars()
            .map(|c| {
                if c == ' ' {
                    "Space".to_string()
                } else {
                    c.to_string()
                }
            })
            .collect();
        let run = play(
            &mut ctx,
            None,
            &format!("{} Enter", keys.join(" ")),
            (80, 24),
        )
        .unwrap();
        assert!(run.screen.contains("not allowed"), "{bad}: {}", run.screen);
        assert!(run.model.session().is_none());
        // What was typed stays, to be corrected rather than typed again.
        let Screen::IdEntry { text, .. } = run.model.screen() else {
            panic!("the ID screen")
        };
        assert_eq!(text, bad);
    }
    assert!(std::fs::read_dir(&dir).unwrap().all(|e| {
        let name = e.unwrap().file_name();
        !name.to_string_lossy().ends_with(".json")
    }));
    let run = play(&mut ctx, None, "P - 7 _ a Enter", (80, 24)).unwrap();
    assert_eq!(run.record.unwrap().participant, "P-7_a");
}

#[test]
fn the_id_screen_shows_every_message_whole_and_takes_no_more_than_32_characters() {
    let dir = temp("id-long");
    let mut ctx = context(&dir, Some(Group::Control));
    // The message about `../x` ends with the characters it refuses: all of it is on screen.
    let run = play(&mut ctx, None, ". . / x Enter", (80, 24)).unwrap();
    let flat: String = run
        .screen
        .replace('│', " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        flat.contains("(no spaces, dots or slashes)"),
        "{}",
        run.screen
    );
    // 40 characters typed: the field keeps 33, one too many, and says so; Enter opens nothing
    // (an ID cut to 32 would be another participant's), until the extra one is deleted.
    let keys = format!("{} Enter", vec!["a"; 40].join(" "));
    let run = play(&mut ctx, None, &keys, (80, 24)).unwrap();
    let Some(field) = run.screen.lines().find(|l| l.contains("ID: ")) else {
        panic!("{}", run.screen)
    };
    assert!(
        field.contains(&format!("ID: {}_", "a".repeat(33))),
        "{field}"
    );
    assert!(!field.contains(&"a".repeat(34)), "{field}");
    assert!(run.screen.contains("at most 32"), "{}", run.screen);
    assert!(run.record.is_none(), "nothing was opened");
    let keys = format!("{} Backspace Enter", vec!["a"; 40].join(" "));
    let run = play(&mut ctx, None, &keys, (80, 24)).unwrap();
    assert_eq!(run.record.unwrap().participant, "a".repeat(32));
}

#[test]
fn a_finished_session_is_never_reopened() {
    let dir = temp("finished");
    let mut ctx = context(&dir, Some(Group::Control));
    play(&mut ctx, Some("F1"), &full_run_keys(false), (80, 24)).unwrap();
    let before = std::fs::read(dir.join("F1.json")).unwrap();
    drop(ctx);
    let mut ctx = context(&dir, None);
    let err = play(&mut ctx, Some("F1"), "Enter", (80, 24)).err().unwrap();
    assert!(err.contains("already finished"), "{err}");
    assert_eq!(std::fs::read(dir.join("F1.json")).unwrap(), before);
}

#[test]
fn a_terminal_that_is_too_small_says_so() {
    let dir = temp("small");
    let mut ctx = context(&dir, Some(Group::Control));
    let run = play(&mut ctx, Some("S1"), "Enter", (60, 20)).unwrap();
    assert!(run.screen.contains("too small"), "{}", run.screen);
    assert!(run.screen.contains("80×24"));
}

#[test]
fn keys_do_nothing_while_the_window_is_too_small_but_ctrl_c() {
    let dir = temp("small-keys");
    let mut ctx = context(&dir, Some(Group::Control));
    // As measured: Enter Enter Home Enter at 60×20 recorded −100 for P1's first pair.
    let run = play(&mut ctx, Some("S2"), "Enter Enter Home Enter q", (60, 20)).unwrap();
    assert!(run.screen.contains("Ctrl+C"), "{}", run.screen);
    let record = run.record.unwrap();
    assert!(
        record
            .phases
            .iter()
            .flat_map(|p| &p.pairs)
            .all(|p| p.reward.is_none()),
        "nothing unseen is recorded"
    );
    assert_eq!(run.model.overlay(), None, "q opened no question unseen");
    assert_eq!(run.model.session().unwrap().stage(), Stage::Welcome);
    // The same keys once the window is big enough: the session goes on from where it was.
    let run = play(&mut ctx, Some("S2"), "Enter Enter Home Enter", (80, 24)).unwrap();
    let first = &run.record.unwrap().phases[0].pairs[0];
    assert_eq!(first.reward, Some(-100.0));
    // Ctrl+C still leaves at once while the window is too small.
    let run = play(&mut ctx, Some("S2"), "C-c Enter", (60, 20)).unwrap();
    assert_eq!(run.exit, Exit::Quit);
}

#[test]
fn the_first_frame_paints_over_whatever_the_terminal_held() {
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    use rewardlab::tui::{self as app, ScriptEvents};
    let dir = temp("stale");
    let mut ctx = context(&dir, Some(Group::Control));
    // As after `kill -9` or `yes STALE | head -30`: the old text is still in every cell.
    let stale = vec!["STALE ".repeat(14)[..80].to_string(); 24];
    let mut terminal = Terminal::new(TestBackend::with_lines(stale)).unwrap();
    let mut model = common::opened(&mut ctx, "ST1", true);
    let mut events = ScriptEvents::new(rewardlab::tui::parse_keys("Enter").unwrap());
    app::run(&mut terminal, &mut events, &mut ctx, &mut model).unwrap();
    let screen = common::text(terminal.backend().buffer());
    assert!(!screen.contains("STALE"), "{screen}");
    assert!(screen.contains("part 1 of 9"), "{screen}");
}

#[test]
fn space_stops_the_simulated_robot_and_the_record_says_so() {
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    use rewardlab::tui::{self as app, ScriptEvents};
    let dir = temp("sim-stop");
    let mut ctx = context(&dir, Some(Group::Control));
    // Animated as on a terminal (not headless): the robot's path is drawn step by step, and
    // Space comes before the first step is drawn.
    let mut model = common::opened(&mut ctx, "SP1", false);
    let keys = format!(
        "Enter {} Space",
        phase_keys(false, "Left")
            .trim_end()
            .trim_end_matches("Enter")
    );
    let mut terminal = Terminal::new(TestBackend::new(80, 24)).unwrap();
    let mut events = ScriptEvents::typed_ahead(rewardlab::tui::parse_keys(&keys).unwrap());
    app::run(&mut terminal, &mut events, &mut ctx, &mut model).unwrap();
    let record = model.session().unwrap().record().clone();
    let run = record.phases[0]
        .result
        .as_ref()
        .unwrap()
        .robot
        .as_ref()
        .unwrap();
    assert_eq!(run.outcome, Outcome::Stopped, "{run:?}");
    assert!(run.reached < run.planned.len(), "{run:?}");
    assert!(!model.animating(), "the drawing stops where the robot did");
}

#[test]
fn a_bigger_terminal_uses_the_room() {
    let dir = temp("big");
    let mut ctx = context(&dir, Some(Group::Control));
    let run = play(&mut ctx, Some("W1"), "Enter Enter", (120, 40)).unwrap();
    assert!(run.screen.contains("move 1 of 8"));
    let lines: Vec<&str> = run.screen.lines().collect();
    assert_eq!(lines.len(), 40);
    assert!(
        lines[35].contains("reward"),
        "slider near the bottom: {}",
        run.screen
    );
}

#[test]
fn groups_are_balanced_in_blocks_when_not_given() {
    let dir = temp("balance");
    let mut groups = Vec::new();
    for i in 0..8 {
        let mut ctx = context(&dir, None);
        // Welcome, instructions, one answer: a record with an answer holds its position.
        let keys = "Enter Enter Enter";
        let run = play(&mut ctx, Some(&format!("A{i}")), keys, (80, 24)).unwrap();
        groups.push(run.record.unwrap().group);
    }
    for block in groups.chunks(4) {
        let targets = block.iter().filter(|&&g| g == Some(Group::Target)).count();
        assert_eq!(targets, 2, "each block of 4 holds 2 and 2: {groups:?}");
    }
}

#[test]
fn no_color_draws_no_colour_and_colour_only_helps() {
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    use ratatui::style::Color;
    use rewardlab::tui::{Model, Screen};
    let protocol = rewardlab::study::Protocol::default_protocol();
    let draw = |color: bool| {
        let session = rewardlab::study::Session::new(
            protocol.clone(),
            "NC",
            Group::Target,
            rewardlab::study::Assignment::Given,
            "sim",
            0,
        );
        let mut m = Model::new(Screen::Session(Box::new(session)), true);
        for _ in 0..2 {
            rewardlab::tui::update(&mut m, rewardlab::tui::Command::Confirm, 0);
        }
        let mut t = Terminal::new(TestBackend::new(80, 24)).unwrap();
        let theme = rewardlab::tui::Theme {
            color,
            ascii: false,
        };
        t.draw(|f| rewardlab::tui::render(&m, theme, f)).unwrap();
        t.backend().buffer().clone()
    };
    let (plain, coloured) = (draw(false), draw(true));
    let colours =
        |b: &ratatui::buffer::Buffer| b.content().iter().filter(|c| c.fg != Color::Reset).count();
    assert_eq!(
        colours(&plain),
        0,
        "NO_COLOR: no foreground colour anywhere"
    );
    assert!(colours(&coloured) > 0);
    // The same glyphs and words either way: shapes and labels carry the meaning.
    let text = |b: &ratatui::buffer::Buffer| {
        b.content()
            .iter()
            .map(|c| c.symbol().to_string())
            .collect::<String>()
    };
    assert_eq!(text(&plain), text(&coloured));
}

/// No key for `left` turns of the loop (the clock alone), then the end.
struct Idle {
    left: usize,
}

impl rewardlab::tui::Events for Idle {
    fn next(
        &mut self,
        _timeout: std::time::Duration,
    ) -> std::io::Result<Option<ratatui::crossterm::event::Event>> {
        self.left = self.left.saturating_sub(1);
        Ok(None)
    }
    fn exhausted(&self) -> bool {
        self.left == 0
    }
}

/// Participant `id` opened on an 80×24 terminal (drawn, not headless), P1 answered, and its
/// robot's run being drawn when the keys end.
fn drawing_the_first_run(
    ctx: &mut rewardlab::tui::Context,
    id: &str,
) -> (
    rewardlab::tui::Model,
    ratatui::Terminal<ratatui::backend::TestBackend>,
) {
    use rewardlab::tui::{self as app, ScriptEvents};
    ctx.arm().set_background(true);
    let mut model = common::opened(ctx, id, false);
    let mut terminal = ratatui::Terminal::new(ratatui::backend::TestBackend::new(80, 24)).unwrap();
    let keys = format!(
        "Enter {}",
        phase_keys(false, "Left")
            .trim_end()
            .trim_end_matches("Enter")
    );
    let mut events = ScriptEvents::typed_ahead(rewardlab::tui::parse_keys(&keys).unwrap());
    app::run(&mut terminal, &mut events, ctx, &mut model).unwrap();
    assert!(model.animating(), "the run is being drawn");
    (model, terminal)
}

#[test]
fn the_simulated_robots_run_waits_while_the_window_is_too_small() {
    use rewardlab::tui as app;
    let dir = temp("small-run");
    let mut ctx = context(&dir, Some(Group::Control));
    let (mut model, mut terminal) = drawing_the_first_run(&mut ctx, "W4");
    let shown = model.run().unwrap().shown;
    // The window shrinks to 60×20 at once, and time passes: nothing moves.
    terminal.backend_mut().resize(60, 20);
    app::run(&mut terminal, &mut Idle { left: 200 }, &mut ctx, &mut model).unwrap();
    assert!(common::text(terminal.backend().buffer()).contains("too small"));
    assert_eq!(model.run().unwrap().shown, shown, "the run went on unseen");
    let result = model.session().unwrap().record().phases[0].result.clone();
    assert!(
        result.unwrap().robot.is_none(),
        "the run was recorded as done unseen"
    );
    // Back to 80×24: the run goes on from where it was, and ends.
    terminal.backend_mut().resize(80, 24);
    app::run(&mut terminal, &mut Idle { left: 200 }, &mut ctx, &mut model).unwrap();
    let record = model.session().unwrap().record().clone();
    let run = record.phases[0]
        .result
        .as_ref()
        .unwrap()
        .robot
        .clone()
        .unwrap();
    assert_eq!(run.outcome, Outcome::Completed);
}

#[test]
fn a_session_resumed_during_the_robots_run_draws_the_run_before_offering_to_go_on() {
    use ratatui::Terminal;
    use rewardlab::tui::{self as app, ScriptEvents};
    let dir = temp("resume-run");
    // The first sitting ends (killed) while the robot's run of P1 is drawn: the learner's
    // result is saved, the run is not.
    {
        let mut ctx = context(&dir, Some(Group::Control));
        drawing_the_first_run(&mut ctx, "RR1");
    }
    // Resumed on a terminal: the first frames show the run being drawn, and only its end offers
    // to go on.
    let mut ctx = context(&dir, Some(Group::Control));
    ctx.arm().set_background(true);
    let mut model = common::opened(&mut ctx, "RR1", false);
    let (backend, watch) = common::backend::Watched::new(80, 24);
    let mut terminal = Terminal::new(backend).unwrap();
    let mut events = ScriptEvents::new(Vec::new());
    app::run(&mut terminal, &mut events, &mut ctx, &mut model).unwrap();
    let frames = watch.borrow().frames.clone();
    let first = &frames[0];
    assert!(first.contains("The robot is moving"), "{first}");
    assert!(
        !first.contains("Press Enter to continue") && !first.contains("Enter continue"),
        "{first}"
    );
    assert!(
        frames.last().unwrap().contains("Press Enter to continue"),
        "the run ends"
    );
}

/// A live robot whose driver panics on its first move.
struct PanickingDriver;

impl rewardlab::robot::Robot for PanickingDriver {
    fn name(&self) -> String {
        "uarm:/dev/test".into()
    }
    fn follow(
        &mut self,
        _waypoints: &[rewardlab::math::State],
        progress: &mut dyn FnMut(usize) -> bool,
    ) -> rewardlab::robot::Report {
        progress(3);
        panic!("a bug in the driver");
    }
    fn live(&self) -> bool {
        true
    }
}

#[test]
fn a_driver_that_panics_is_a_fault_the_participant_sees_and_the_record_keeps() {
    let dir = temp("panic");
    let mut ctx = context(&dir, Some(Group::Control));
    ctx.arm().replace(Box::new(PanickingDriver));
    ctx.arm().set_background(true);
    ctx.wait_on_last_screen();
    let keys = format!("Enter {}", phase_keys(false, "Left"));
    let run = play(&mut ctx, Some("PD1"), &keys, (80, 24)).unwrap();
    assert!(run.screen.contains("fault"), "{}", run.screen);
    let record = run.record.unwrap();
    let robot = record.phases[0]
        .result
        .as_ref()
        .unwrap()
        .robot
        .clone()
        .unwrap();
    let Outcome::Fault(why) = &robot.outcome else {
        panic!("{:?}", robot.outcome)
    };
    assert!(
        why.contains("internal error") && why.contains("a bug in the driver"),
        "{why}"
    );
    assert_eq!(robot.reached, 3, "as far as it got");
    assert_eq!(robot.robot, "uarm:/dev/test", "the arm's name, not sim");
    // The loop drew on: the panic ended nothing, and the experimenter's choice is open.
    assert_eq!(
        run.model.session().and_then(|s| s.fault()),
        Some(why.as_str())
    );
    assert_eq!(run.model.mode(), rewardlab::tui::Mode::RobotFault);
}
