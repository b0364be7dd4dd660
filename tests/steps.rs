//! The steps around the phases, through the real app loop from key scripts: the example
//! protocol of docs/examples (consent, a demographics questionnaire before P1, a break after P7,
//! questions after P9, a debrief and a per-participant completion code) run end to end; consent
//! read to its end before it can be agreed to; declining keeps nothing; a session stopped in a
//! step resumes there with every confirmed answer kept.

mod common;

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use common::{phase_keys, play};
use rewardlab::robot::SimRobot;
use rewardlab::study::{AnswerValue, Group, Protocol, Stage, Status, Store, text_sha256};
use rewardlab::tui::{Context, Exit, RunOptions};

const EXAMPLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/docs/examples/with-consent.json"
);
const CONSENT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/examples/consent.txt");

/// `rewardlab run` of the example protocol for participant `id` in the target group, headless,
/// playing `keys`.
fn run_example(
    id: &str,
    sessions: &std::path::Path,
    keys: &std::path::Path,
) -> std::process::Command {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"));
    c.args([
        "run",
        "--participant",
        id,
        "--group",
        "target",
        "--protocol",
        EXAMPLE,
    ])
    .args([
        "--sessions",
        sessions.to_str().unwrap(),
        "--headless",
        "--allow-partial",
        "--keys",
    ])
    .arg(keys)
    .stdin(std::process::Stdio::null());
    c
}

/// The screen at 80×24, monochrome.
fn frame(m: &rewardlab::tui::Model) -> ratatui::buffer::Buffer {
    let mut t = ratatui::Terminal::new(ratatui::backend::TestBackend::new(80, 24)).unwrap();
    let theme = rewardlab::tui::Theme {
        color: false,
        ascii: false,
    };
    rewardlab::tui::draw(&mut t, m, theme).unwrap();
    t.backend().buffer().clone()
}

fn example() -> Protocol {
    Protocol::load(EXAMPLE).unwrap()
}

fn context(dir: &std::path::Path) -> Context {
    let options = RunOptions {
        group: Some(Group::Target),
        headless: true,
        ..RunOptions::new(example())
    };
    Context::new(
        Store::open(dir).unwrap(),
        options,
        Box::new(SimRobot),
        Arc::new(AtomicBool::new(false)),
    )
}

/// Consent read to its end and agreed to.
const AGREE: &str = "PageDown PageDown PageDown PageDown a\n";
/// The demographics: age 25, the second gender option, robot experience 2 of 5, no device.
const DEMOGRAPHICS: &str = "2 5 Enter 2 Enter Down Down Enter Enter\n";

/// Every key of a whole session of the example protocol, for the target group.
fn whole_session() -> String {
    let mut keys = format!("{AGREE}Enter\n{DEMOGRAPHICS}");
    for phase in 0..9 {
        keys += &phase_keys((2..=6).contains(&phase), "PageDown Left");
        if phase == 6 {
            keys += "Enter\n"; // the break after P7
        }
    }
    // Confidence 5 of 7, a strategy typed, then the debrief.
    keys += "5 Enter g u e s s Enter\nEnter\n";
    keys
}

#[test]
fn the_example_protocol_runs_end_to_end_and_records_every_step() {
    let dir = common::Temp::new();
    let mut ctx = context(&dir);
    let run = play(&mut ctx, Some("C1"), &whole_session(), (80, 24)).unwrap();
    assert_eq!(run.exit, Exit::Finished, "{}", run.screen);
    let r = run.record.unwrap();
    assert_eq!(r.status, Status::Complete);
    // Consent: the time, and the hash of the exact words of the file beside the protocol.
    let words = std::fs::read_to_string(CONSENT).unwrap();
    let consent = r.steps[0].consent.as_ref().expect("agreed");
    assert_eq!(consent.text_sha256, text_sha256(&words));
    assert!(consent.agreed_ms >= r.created_ms);
    let values = |j: usize| -> Vec<Option<AnswerValue>> {
        r.steps[j].answers.iter().map(|a| a.value.clone()).collect()
    };
    assert_eq!(
        values(1),
        [
            Some(AnswerValue::Number(25.0)),
            Some(AnswerValue::Choice(1)),
            Some(AnswerValue::Likert(2)),
            None, // optional, left out
        ]
    );
    assert_eq!(
        values(3),
        [
            Some(AnswerValue::Likert(5)),
            Some(AnswerValue::Text("guess".into()))
        ]
    );
    assert!(r.steps.iter().all(|s| s.done()), "every step done");
    // Every answer's time is within the session, after it was shown.
    for a in r.steps.iter().flat_map(|s| &s.answers) {
        assert!(a.shown_ms.unwrap() <= a.confirmed_ms.unwrap());
    }
    // The code: 8 characters of the unambiguous alphabet, on the last screen.
    let code = r.completion_code.clone().unwrap();
    assert_eq!(code.len(), 8);
    assert!(
        code.chars()
            .all(|c| c.is_ascii_alphanumeric() && !"015OILSZ2".contains(c))
    );
    assert!(run.screen.contains(&code), "{}", run.screen);
    // All nine phases were run as without the steps.
    assert_eq!(r.phases.len(), 9);
    assert!(r.phases.iter().all(|p| p.result.is_some()));
    // The record reads back and passes its check; the analysis counts it.
    let cohort = rewardlab::analysis::load_cohort(&dir, &example()).unwrap();
    assert_eq!(cohort.participants.len(), 1, "{:?}", cohort.excluded);
}

#[test]
fn consent_must_be_read_to_its_end_before_it_can_be_agreed_to() {
    let dir = common::Temp::new();
    let mut ctx = context(&dir);
    let run = play(&mut ctx, Some("C2"), "a", (80, 24)).unwrap();
    assert!(
        run.screen.contains("read the form to its end"),
        "{}",
        run.screen
    );
    assert!(run.screen.contains("more below"), "{}", run.screen);
    let r = run.record.unwrap();
    assert!(r.steps[0].consent.is_none());
    assert_eq!(
        run.model.session().unwrap().stage(),
        Stage::Step { step: 0, item: 0 }
    );
    // Any other key does not agree either: only `a`, named on the screen.
    assert!(run.screen.contains("a I agree"), "{}", run.screen);
    let run = play(&mut context(&dir), Some("C3"), "Enter y Space", (80, 24)).unwrap();
    assert!(run.record.unwrap().steps[0].consent.is_none());
}

#[test]
fn a_d_typed_on_the_consent_form_asks_before_it_declines() {
    let dir = common::Temp::new();
    // "done" typed (or pasted where the terminal has no bracketed paste): `d` opens the
    // question, `n` answers it, and nothing is declined.
    let run = play(&mut context(&dir), Some("D2"), "Down d o n e", (80, 24)).unwrap();
    assert!(
        !run.screen.contains("chose not to take part"),
        "{}",
        run.screen
    );
    assert!(run.screen.contains("I agree"), "{}", run.screen);
    assert_ne!(run.record.as_ref().unwrap().status, Status::Declined);
    // Esc answers it too; only `y` declines.
    let run = play(&mut context(&dir), Some("D2"), "Down d", (80, 24)).unwrap();
    assert!(
        run.screen.contains("Decline to take part?"),
        "{}",
        run.screen
    );
    assert!(run.screen.contains("y = decline"), "{}", run.screen);
    let run = play(&mut context(&dir), Some("D2"), "Down d Esc", (80, 24)).unwrap();
    assert!(
        !run.screen.contains("Decline to take part?"),
        "{}",
        run.screen
    );
    assert_ne!(run.record.unwrap().status, Status::Declined);
}

#[test]
fn declining_ends_the_session_politely_and_keeps_nothing_but_that() {
    let dir = common::Temp::new();
    let mut ctx = context(&dir);
    let run = play(&mut ctx, Some("D1"), "Down d y", (80, 24)).unwrap();
    assert_eq!(run.exit, Exit::Finished);
    assert!(
        run.screen.contains("chose not to take part"),
        "{}",
        run.screen
    );
    drop(ctx);
    let r = Store::open(&dir).unwrap().load("D1").unwrap().unwrap();
    assert_eq!(r.status, Status::Declined);
    assert!(r.declined_ms.is_some());
    assert!(r.phases.is_empty() && r.steps.is_empty() && r.completion_code.is_none());
    // They never took part, so the file names no group, though this sitting was given one.
    let text = std::fs::read_to_string(dir.join("D1.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json.get("group"), None, "{text}");
    // Never reopened; the analysis names it declined, not unfinished.
    let Err(again) = play(&mut context(&dir), Some("D1"), "", (80, 24)) else {
        panic!("a declined record was reopened");
    };
    assert!(again.contains("declined to take part"), "{again}");
    let cohort = rewardlab::analysis::load_cohort(&dir, &example()).unwrap();
    let why: Vec<String> = cohort.excluded.iter().map(|(_, e)| e.to_string()).collect();
    assert_eq!(why, ["declined consent"]);
    let lines = rewardlab::analysis::table(&cohort);
    let text = rewardlab::analysis::table_screen(&cohort, &lines, 80);
    assert!(
        text.starts_with(
            "0 participants (0 target, 0 control); 1 declined consent; 0 records left out"
        ),
        "{text}"
    );
}

#[test]
fn a_session_stopped_in_a_step_resumes_there_with_every_confirmed_answer() {
    let dir = common::Temp::new();
    // Stopped on the consent form: nothing agreed, the form again.
    let first = play(&mut context(&dir), Some("S1"), "PageDown", (80, 24)).unwrap();
    assert_eq!(first.exit, Exit::ScriptEnded);
    let again = play(&mut context(&dir), Some("S1"), "", (80, 24)).unwrap();
    assert_eq!(
        again.model.session().unwrap().stage(),
        Stage::Step { step: 0, item: 0 }
    );
    // Stopped after two of the four questions: the third is shown, the two kept.
    let keys = format!("{AGREE}Enter 3 0 Enter 1 Enter Down");
    let first = play(&mut context(&dir), Some("S2"), &keys, (80, 24)).unwrap();
    assert_eq!(first.exit, Exit::ScriptEnded);
    let again = play(&mut context(&dir), Some("S2"), "", (80, 24)).unwrap();
    assert!(again.screen.contains("Question 3 of 4"), "{}", again.screen);
    let r = again.record.unwrap();
    assert!(r.steps[0].consent.is_some());
    let values: Vec<_> = r.steps[1].answers.iter().map(|a| a.value.clone()).collect();
    assert_eq!(
        values[..2],
        [
            Some(AnswerValue::Number(30.0)),
            Some(AnswerValue::Choice(0))
        ]
    );
    assert_eq!(values[2], None, "the unconfirmed choice is not an answer");
    // Going back revises an answer, and the earlier one is kept: back to the age (a typed
    // field, whose Backspace then deletes), 30 → 34; the choice confirmed again unchanged.
    let keys = "Backspace Backspace Backspace 4 Enter Enter 1 Enter";
    let last = play(&mut context(&dir), Some("S2"), keys, (80, 24)).unwrap();
    let r = last.record.unwrap();
    let age = &r.steps[1].answers[0];
    assert_eq!(age.value, Some(AnswerValue::Number(34.0)));
    let earlier: Vec<_> = age.revisions.iter().map(|v| v.value.clone()).collect();
    assert_eq!(earlier, [Some(AnswerValue::Number(30.0))]);
    assert!(
        r.steps[1].answers[1].revisions.is_empty(),
        "unchanged: no revision"
    );
    assert_eq!(r.steps[1].answers[2].value, Some(AnswerValue::Likert(1)));
}

#[test]
fn questions_refuse_what_they_do_not_take_in_the_screens_words() {
    let dir = common::Temp::new();
    let keys = format!("{AGREE}Enter Enter");
    let run = play(&mut context(&dir), Some("Q1"), &keys, (80, 24)).unwrap();
    assert!(
        run.screen.contains("Please answer this question"),
        "{}",
        run.screen
    );
    let keys = format!("{AGREE}Enter 1 2 Enter");
    let run = play(&mut context(&dir), Some("Q2"), &keys, (80, 24)).unwrap();
    assert!(run.screen.contains("from 18 to 120"), "{}", run.screen);
    let keys = format!("{AGREE}Enter 2 5 . 5 Enter");
    let run = play(&mut context(&dir), Some("Q3"), &keys, (80, 24)).unwrap();
    assert!(run.screen.contains("whole number"), "{}", run.screen);
    let keys = format!("{AGREE}Enter 2 5 Enter 9");
    let run = play(&mut context(&dir), Some("Q4"), &keys, (80, 24)).unwrap();
    assert!(run.screen.contains("only 4 options"), "{}", run.screen);
    // Letters are typed into a number field only as far as they can be part of a number.
    let keys = format!("{AGREE}Enter x 4 q 0 Enter");
    let run = play(&mut context(&dir), Some("Q5"), &keys, (80, 24)).unwrap();
    let r = run.record.unwrap();
    assert_eq!(r.steps[1].answers[0].value, Some(AnswerValue::Number(40.0)));
    // ...and a letter refused says why, at once, not only once Enter finds nothing typed.
    let keys = format!("{AGREE}Enter 4 x");
    let run = play(&mut context(&dir), Some("Q6"), &keys, (80, 24)).unwrap();
    assert!(run.screen.contains("Only digits"), "{}", run.screen);
    // A number of 17 digits would be kept as another (99999999999999999 as 1e17): refused, and
    // the screen says why; nothing is recorded.
    let keys = format!("{AGREE}Enter {}Enter", "9 ".repeat(17));
    let run = play(&mut context(&dir), Some("Q8"), &keys, (80, 24)).unwrap();
    assert!(run.screen.contains("more than 15 digits"), "{}", run.screen);
    assert_eq!(run.record.unwrap().steps[1].answers[0].value, None);
    // The hint says "whole" before any refusal, where only whole numbers are taken.
    let keys = format!("{AGREE}Enter");
    let run = play(&mut context(&dir), Some("Q7"), &keys, (80, 24)).unwrap();
    assert!(
        run.screen.contains("a whole number from 18 to 120"),
        "{}",
        run.screen
    );
}

#[test]
fn a_text_answer_written_is_kept_across_going_back_and_coming_again() {
    let dir = common::Temp::new();
    // To the last question of the questionnaire after P9 (a text of at most 300 characters).
    let mut keys = whole_session();
    let end = keys.rfind("g u e s s").unwrap();
    keys.truncate(end);
    // 300 characters written, Up to the question before, Enter to come back.
    let long = "w ".repeat(300);
    keys += &format!("{long}Up Enter");
    let run = play(&mut context(&dir), Some("T1"), &keys, (80, 24)).unwrap();
    let Some(rewardlab::study::Stage::Step { item, .. }) = run.model.session().map(|s| s.stage())
    else {
        panic!("not at a step");
    };
    assert_eq!(item, 1, "back at the text question");
    let typed = match run.model.session().unwrap().draft() {
        rewardlab::study::Draft::Typed(t) => t.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(
        typed,
        "w".repeat(300),
        "every character written is still there"
    );
}

#[test]
fn the_readmes_steps_are_a_valid_part_of_a_protocol() {
    // The README's example, put into the default protocol, loads from a folder that holds its
    // consent file; so the README cannot drift from what the program takes.
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let start = readme
        .find("```json\n\"steps\"")
        .expect("the README shows steps")
        + 8;
    let end = start + readme[start..].find("```").unwrap();
    let snippet = &readme[start..end];
    let mut file: serde_json::Value =
        serde_json::from_str(rewardlab::study::DEFAULT_PROTOCOL).unwrap();
    let extra: serde_json::Value = serde_json::from_str(&format!("{{{snippet}}}")).unwrap();
    for (k, v) in extra.as_object().unwrap() {
        file[k] = v.clone();
    }
    let dir = common::Temp::new();
    std::fs::copy(CONSENT, dir.join("consent.txt")).unwrap();
    let path = dir.join("p.json");
    std::fs::write(&path, file.to_string()).unwrap();
    let p = Protocol::load(path.to_str().unwrap()).unwrap();
    assert_eq!(p.file.steps.len(), 3);
    assert_eq!(p.file.completion.unwrap().random_chars, Some(8));
}

/// Consent, the welcome, then the age answered 25 and 30 in turn for ever: every Enter is a
/// save, so a kill lands in the middle of one as often as not.
fn saving_forever() -> String {
    let mut keys = format!("{AGREE}Enter 2 5 Enter\n");
    let change =
        "Backspace Backspace Backspace 3 0 Enter Backspace Backspace Backspace 2 5 Enter\n";
    keys += &change.repeat(7_000);
    keys
}

#[test]
fn a_kill_in_a_questionnaire_leaves_every_confirmed_answer_and_resumes_there() {
    use std::process::Stdio;
    let dir = common::Temp::new();
    let keys = dir.join("keys.txt");
    std::fs::write(&keys, saving_forever()).unwrap();
    let sessions = dir.join("sessions");
    let run = |keys: &std::path::Path| {
        let mut c = run_example("K1", &sessions, keys);
        c.stdout(Stdio::null()).stderr(Stdio::null());
        c
    };
    let read = || -> Option<rewardlab::study::Record> {
        let bytes = std::fs::read(sessions.join("K1.json")).ok()?;
        serde_json::from_slice(&bytes).ok()
    };
    for (round, after_ms) in [0u64, 9, 60].into_iter().enumerate() {
        let mut child = common::Reaped(Some(run(&keys).spawn().unwrap()));
        // This sitting has begun (its record saved with it) and the age is on disk.
        common::wait_for("the age answered in this sitting", || {
            read().is_some_and(|r| {
                r.sittings.len() > round && r.steps.get(1).is_some_and(|s| s.answers[0].answered())
            })
        });
        std::thread::sleep(std::time::Duration::from_millis(after_ms));
        child.child().kill().unwrap(); // SIGKILL
        child.child().wait().unwrap();
        let r = read().unwrap_or_else(|| panic!("round {round}: a torn record"));
        assert!(
            r.steps[0].consent.is_some(),
            "round {round}: the consent is kept"
        );
        let age = r.steps[1].answers[0].value.clone();
        assert!(
            matches!(age, Some(AnswerValue::Number(n)) if n == 25.0 || n == 30.0),
            "round {round}: {age:?}"
        );
    }
    // Resumed: at the questionnaire, every confirmed answer kept, and it goes on from there.
    let more = dir.join("more.txt");
    std::fs::write(&more, "Backspace Backspace Backspace 4 1 Enter 3 Enter").unwrap();
    let out = run(&more).stderr(Stdio::piped()).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r = read().unwrap();
    assert!(r.steps[0].consent.is_some());
    assert!(r.sittings.len() >= 4, "every sitting recorded");
    let demographics = &r.steps[1].answers;
    assert!(demographics[0].answered() && !demographics[0].revisions.is_empty());
    assert!(
        demographics.iter().skip(1).any(|a| a.answered()),
        "it went on after the resume"
    );
}

#[test]
fn a_question_longer_than_the_window_keeps_its_cursor_and_its_refusal_in_view() {
    use rewardlab::study::{Assignment, Session};
    use rewardlab::tui::{Command, Model, Screen, update};
    // Twenty options of two lines each: forty rows, at 80×24 a body of nineteen.
    let options: Vec<String> = (1..=20)
        .map(|k| {
            format!(
                "option {k}: {}",
                "a long description of this option ".repeat(2)
            )
        })
        .collect();
    let mut file: serde_json::Value =
        serde_json::from_str(rewardlab::study::DEFAULT_PROTOCOL).unwrap();
    file["steps"] = serde_json::json!([{
        "id": "q", "kind": "questionnaire", "title": "Many", "at": "start",
        "items": [{"id": "pick", "type": "choice", "text": "Which one?", "options": options}]
    }]);
    let p = Protocol::parse(&file.to_string()).unwrap();
    let s = Session::new(p, "L1", Group::Control, Assignment::Given, "sim", 0);
    let mut m = Model::new(Screen::Session(Box::new(s)), true);
    let screen = |m: &Model| common::text(&frame(m));
    let first = screen(&m);
    assert!(
        first.contains("Which one?") && first.contains("more below"),
        "{first}"
    );
    // Up from none chosen comes round to the last option: it is shown.
    update(&mut m, Command::Move(-1), 1);
    let last = screen(&m);
    assert!(last.contains("> (•) 20  option 20"), "{last}");
    // A refusal is never out of sight, below the last of the options.
    let p = Protocol::parse(&file.to_string()).unwrap();
    let s = Session::new(p, "L2", Group::Control, Assignment::Given, "sim", 0);
    let mut m = Model::new(Screen::Session(Box::new(s)), true);
    update(&mut m, Command::Confirm, 1);
    let refused = screen(&m);
    assert!(refused.contains("Please answer this question"), "{refused}");
}

#[test]
fn words_in_wide_characters_are_wrapped_by_their_width_and_read_to_their_end() {
    use rewardlab::study::{Assignment, Session};
    use rewardlab::tui::{Command, Model, Screen, update};
    use unicode_width::UnicodeWidthStr;
    // Japanese, two columns a character, with no spaces to break at: 600 characters, 1,200
    // columns, about sixteen rows of 76.
    let words = "研究への参加は任意です。".repeat(50);
    let mut file: serde_json::Value =
        serde_json::from_str(rewardlab::study::DEFAULT_PROTOCOL).unwrap();
    file["steps"] = serde_json::json!([
        {"id": "c", "kind": "consent", "title": "同意書", "text": words.repeat(2), "at": "start"}
    ]);
    let p = Protocol::parse(&file.to_string()).unwrap();
    let s = Session::new(p, "W1", Group::Control, Assignment::Given, "sim", 0);
    let mut m = Model::new(Screen::Session(Box::new(s)), true);
    let screen = |m: &Model| common::text(&frame(m));
    let first = screen(&m);
    // Every body row fills its 76 columns and no more, so the border stands where it should and
    // no character is cut in half by it; each row holds 38 whole characters.
    let buf = frame(&m);
    for y in 2..21 {
        assert_eq!(buf[(79, y)].symbol(), "│", "row {y}: {first}");
        // (A wide character's second cell holds a blank.)
        let row: String = (2..78).map(|x| buf[(x, y)].symbol().to_string()).collect();
        let row = row.replace(' ', "");
        assert_eq!(
            (row.chars().count(), row.width()),
            (38, 76),
            "row {y}: {row}"
        );
    }
    let body: String = first
        .lines()
        .skip(2)
        .take(19)
        .collect::<String>()
        .replace(' ', "");
    let phrase = "研究への参加は任意です。";
    assert!(body.contains(&phrase.repeat(3)), "{first}");
    assert!(first.contains("more below"), "{first}");
    // Not yet read to the end: not agreed. Read to the end: agreed.
    update(&mut m, Command::Agree, 1);
    assert!(m.session().unwrap().record().steps[0].consent.is_none());
    for _ in 0..10 {
        update(&mut m, Command::ScrollPage(1), 1);
    }
    assert!(!screen(&m).contains("more below"));
    update(&mut m, Command::Agree, 1);
    assert!(m.session().unwrap().record().steps[0].consent.is_some());
}

#[test]
fn the_completion_code_is_printed_when_the_program_ends() {
    let dir = common::Temp::new();
    let keys = dir.join("keys.txt");
    std::fs::write(&keys, whole_session()).unwrap();
    let sessions = dir.join("sessions");
    let out = run_example("E1", &sessions, &keys).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: rewardlab::study::Record =
        serde_json::from_str(&std::fs::read_to_string(sessions.join("E1.json")).unwrap()).unwrap();
    let code = r.completion_code.unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("completion code {code}")), "{err}");
}

#[test]
fn a_session_stopped_at_a_message_or_the_debrief_resumes_there_with_every_answer() {
    let dir = common::Temp::new();
    // Up to the break after P7, then the connection drops: the break again, nothing lost.
    let mut keys = format!("{AGREE}Enter\n{DEMOGRAPHICS}");
    for phase in 0..7 {
        keys += &phase_keys((2..=6).contains(&phase), "PageDown Left");
    }
    let first = play(&mut context(&dir), Some("M1"), &keys, (80, 24)).unwrap();
    assert_eq!(first.exit, Exit::ScriptEnded);
    let again = play(&mut context(&dir), Some("M1"), "", (80, 24)).unwrap();
    assert!(again.screen.contains("A short break"), "{}", again.screen);
    let r = again.record.unwrap();
    assert!(r.steps[1].done() && r.phases[..7].iter().all(|p| p.result.is_some()));
    assert!(!r.steps[2].done(), "the break is not read yet");
    // The whole session but the debrief's Enter: the debrief again, the questions kept.
    let all = whole_session();
    let keys = all.trim_end().strip_suffix("Enter").unwrap();
    let first = play(&mut context(&dir), Some("M2"), keys, (80, 24)).unwrap();
    assert_eq!(first.exit, Exit::ScriptEnded);
    let again = play(&mut context(&dir), Some("M2"), "", (80, 24)).unwrap();
    assert!(
        again.screen.contains("Thank you for taking part"),
        "{}",
        again.screen
    );
    let r = again.record.unwrap();
    assert_eq!(r.status, Status::InProgress);
    assert_eq!(
        r.steps[3].answers[1].value,
        Some(AnswerValue::Text("guess".into()))
    );
    // Its Enter finishes the session.
    let last = play(&mut context(&dir), Some("M2"), "Enter", (80, 24)).unwrap();
    assert_eq!(last.record.unwrap().status, Status::Complete);
}

#[test]
fn protocol_check_refuses_integer_bounds_no_double_keeps_exactly() {
    let dir = common::Temp::new();
    let mut file = common::example_protocol_inline();
    for (max, ok) in [(9_007_199_254_740_992.0, true), (1e20, false)] {
        file["steps"][1]["items"][0]["max"] = max.into();
        let path = dir.join("p.json");
        std::fs::write(&path, file.to_string()).unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
            .args(["protocol", "check"])
            .arg(&path)
            .output()
            .unwrap();
        let said = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.success(), ok, "max {max}: {said}");
        if !ok {
            assert!(said.contains("2^53") && said.contains("max"), "{said}");
        }
    }
}

#[test]
fn a_steps_words_from_a_file_are_refused_when_empty_or_given_twice() {
    let dir = common::Temp::new();
    let examples = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/examples");
    let file: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{examples}/with-consent.json")).unwrap(),
    )
    .unwrap();
    let check = |file: &serde_json::Value, consent: &str| {
        std::fs::write(dir.join("consent.txt"), consent).unwrap();
        let path = dir.join("p.json");
        std::fs::write(&path, file.to_string()).unwrap();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_rewardlab"))
            .args(["protocol", "check"])
            .arg(&path)
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, said) = check(&file, "   \n");
    assert_eq!(code, Some(2), "{said}");
    assert!(
        said.contains("\"consent.txt\" is empty: write the step's words in it"),
        "{said}"
    );
    assert!(!said.contains("was not read"), "{said}");
    let mut both = file.clone();
    both["steps"][0]["text"] = "The words here.".into();
    let (code, said) = check(&both, "The words there.");
    assert_eq!(code, Some(2), "{said}");
    assert!(said.contains("not both"), "{said}");
    let (code, said) = check(&file, "The words of the consent form.");
    assert_eq!(code, Some(0), "{said}");
}
