//! Every word a participant reads comes from the words table or the protocol: with both
//! pseudo-translated (every ASCII letter turned into a look-alike that is not ASCII), not one
//! English word may remain on any screen of a whole session, from the ID screen to the end,
//! its overlays included.

mod common;

use std::collections::BTreeMap;

use common::drive::walk;
use ratatui::{Terminal, backend::TestBackend};
use rewardlab::robot::{Outcome, Report};
use rewardlab::study::{Assignment, Group, OpenError, Protocol, Session, Stage, StoreError, Turn};
use rewardlab::tui::{Command, Message, Model, Screen, Theme, catalogue, draw, update};

/// A letter's look-alike outside ASCII, one column wide.
fn pseudo_char(c: char) -> char {
    const LOWER: &str = "áƀçđéƒğĥíĵķłɱñóƥʠřšŧúʋŵχýž";
    const UPPER: &str = "ÁƁÇĐÉƑĞĤÍĴĶŁṀÑÓƤǪŘŠŦÚṼŴẊÝŽ";
    match c {
        'a'..='z' => LOWER.chars().nth(c as usize - 'a' as usize).unwrap(),
        'A'..='Z' => UPPER.chars().nth(c as usize - 'A' as usize).unwrap(),
        c => c,
    }
}

/// A text pseudo-translated, its `{marks}` kept as they are.
fn pseudo(text: &str) -> String {
    let mut out = String::new();
    let mut in_mark = false;
    for c in text.chars() {
        match c {
            '{' => in_mark = true,
            '}' => in_mark = false,
            _ => {}
        }
        out.push(if in_mark { c } else { pseudo_char(c) });
    }
    out
}

/// Every string of a JSON value pseudo-translated, except the fields that are names.
fn pseudo_json(v: &mut serde_json::Value, key: &str) {
    const NAMES: [&str; 14] = [
        "id",
        "name",
        "kind",
        "skill",
        "type",
        "at",
        "before",
        "after",
        "learner",
        "teach",
        "show_ideal",
        "guidance",
        "targeted_feedback",
        "text_file",
    ];
    match v {
        serde_json::Value::String(s) if !NAMES.contains(&key) => *s = pseudo(s),
        serde_json::Value::Array(items) => items.iter_mut().for_each(|i| pseudo_json(i, key)),
        serde_json::Value::Object(map) => {
            for (k, v) in map.iter_mut() {
                if k != "skills" && k != "pairs" {
                    pseudo_json(v, k);
                }
            }
        }
        _ => {}
    }
}

/// The example protocol with its own words and the program's table pseudo-translated.
fn pseudo_protocol() -> Protocol {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/examples");
    let mut file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{dir}/with-consent.json")).unwrap())
            .unwrap();
    let consent = std::fs::read_to_string(format!("{dir}/consent.txt")).unwrap();
    file["steps"][0]["text"] = consent.into();
    file["steps"][0]
        .as_object_mut()
        .unwrap()
        .remove("text_file");
    pseudo_of(file)
}

/// The built-in protocol of demonstrated moves, pseudo-translated likewise.
fn pseudo_actions() -> Protocol {
    let text = Protocol::built_in_text("actions").unwrap();
    pseudo_of(serde_json::from_str(text).unwrap())
}

/// A protocol's own words and the program's table pseudo-translated.
fn pseudo_of(mut file: serde_json::Value) -> Protocol {
    pseudo_json(&mut file, "");
    let table: BTreeMap<String, String> = catalogue()
        .into_iter()
        .map(|(k, v)| (k, pseudo(v)))
        .collect();
    file["text"] = serde_json::to_value(table).unwrap();
    Protocol::parse(&file.to_string()).unwrap()
}

/// The screen as text at 80×24.
fn screen(m: &Model) -> String {
    screen_at(m, 80, 24)
}

fn screen_at(m: &Model, width: u16, height: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(width, height)).unwrap();
    let theme = Theme {
        color: true,
        ascii: false,
    };
    draw(&mut t, m, theme).unwrap();
    common::text(t.backend().buffer())
}

/// The English left on a screen: runs of two ASCII letters or more, but for the names that are
/// data (phase ids, the participant's ID).
fn english_left(text: &str) -> Vec<String> {
    let allowed = |w: &str| {
        (w.len() == 2 && w.starts_with('P') && w[1..].chars().all(|c| c.is_ascii_digit()))
            || w == "T1"
    };
    text.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| w.chars().filter(char::is_ascii_alphabetic).count() >= 2)
        .filter(|w| !allowed(w))
        .map(str::to_string)
        .collect()
}

fn check(what: &str, m: &Model, seen: &mut Vec<String>) {
    check_text(what, screen(m), seen);
}

fn check_text(what: &str, text: String, seen: &mut Vec<String>) {
    if std::env::var_os("SHOW").is_some() {
        eprintln!("{what}\n{text}");
    }
    let left = english_left(&text);
    if !left.is_empty() {
        seen.push(format!("{what}: {left:?}\n{text}"));
    }
}

#[test]
fn no_english_word_remains_on_any_screen_of_a_translated_protocol() {
    let p = pseudo_protocol();
    let words = rewardlab::tui::checked_words(&p.file.text).unwrap();
    let mut left = Vec::new();
    // The ID screen, before a session, in the run's protocol's words.
    let id_screen = Model::new(
        Screen::IdEntry {
            text: String::new(),
            error: None,
        },
        true,
    )
    .with_words(words.clone());
    check("the ID screen", &id_screen, &mut left);
    check_text(
        "a window too small",
        screen_at(&id_screen, 60, 20),
        &mut left,
    );
    // The ID screen's refusals that are the participant's own.
    for (id, opened) in [
        (
            "../x",
            Err(OpenError::Store(StoreError::BadId("../x".into()))),
        ),
        ("F1", Err(OpenError::Finished("F1".into()))),
        ("D1", Err(OpenError::Declined("D1".into()))),
        ("N1", Err(OpenError::NotEnrolled("N1".into()))),
        ("L1", Err(OpenError::Store(StoreError::Locked("L1".into())))),
    ] {
        let mut m = Model::new(
            Screen::IdEntry {
                text: String::new(),
                error: None,
            },
            true,
        )
        .with_words(words.clone());
        let message = Message::Opened {
            id: id.into(),
            take_over: false,
            result: opened,
        };
        update(&mut m, message, 1);
        check(&format!("refused {id}"), &m, &mut left);
    }
    // A whole session, every stage it passes through, and the overlays over it; and a session
    // of demonstrated moves.
    session_screens(p, &mut left);
    session_screens(pseudo_actions(), &mut left);
    // And with targeted feedback, whose readings of the rewards are the diagnosis's.
    let targeted = Protocol::built_in_text("rewards-targeted").unwrap();
    session_screens(
        pseudo_of(serde_json::from_str(targeted).unwrap()),
        &mut left,
    );
    // The overlays that stop a session, with their causes from outside pseudo-translated too
    // (a driver's or the system's words are shown as they come).
    let p = pseudo_protocol();
    let fresh = || {
        let s = Session::new(p.clone(), "T1", Group::Target, Assignment::Given, "sim", 0);
        Model::new(Screen::Session(Box::new(s)), true)
    };
    let mut m = fresh();
    update(
        &mut m,
        Message::SaveFailed(rewardlab::tui::SaveFailure::Save(
            rewardlab::study::StoreError::Save {
                path: pseudo("sessions/T1.json").into(),
                cause: std::io::Error::other(pseudo("disk full")),
            },
        )),
        1,
    );
    check("a failed save", &m, &mut left);
    let mut m = fresh();
    walk(&mut m, |s| matches!(s, Stage::Learnt { .. }));
    update(&mut m, Message::RobotMoving, 1);
    let fault = Report {
        reached: 2,
        outcome: Outcome::Fault(pseudo("unplugged")),
    };
    update(&mut m, Message::RobotFinished(fault), 1);
    check("a robot fault", &m, &mut left);
    let mut m = fresh();
    update(&mut m, Command::Decline, 1);
    check("the decline question", &m, &mut left);
    update(&mut m, Command::Yes, 1);
    check("declined", &m, &mut left);
    assert!(
        left.is_empty(),
        "English left on {} screens:\n{}",
        left.len(),
        left.join("\n\n")
    );
}

/// Checks every stage of a whole session of `p` (the target group's, so that the guided
/// phases' feedback is among them), with the help and the quit question at each part's start.
fn session_screens(p: Protocol, left: &mut Vec<String>) {
    let s = Session::new(p, "T1", Group::Target, Assignment::Given, "sim", 0);
    let mut m = Model::new(Screen::Session(Box::new(s)), true);
    let mut last = None;
    for t in 0..20_000u64 {
        let stage = m.session().unwrap().stage();
        if last != Some(stage) {
            check(&format!("{stage:?}"), &m, left);
            if matches!(
                stage,
                Stage::Rating { pair: 0, .. } | Stage::Step { item: 0, .. }
            ) {
                update(&mut m, Command::Help, t);
                check(&format!("help in {stage:?}"), &m, left);
                update(&mut m, Command::Help, t);
                update(&mut m, Command::Quit, t);
                check(&format!("quitting in {stage:?}"), &m, left);
                update(&mut m, Command::No, t);
            }
            last = Some(stage);
        }
        if let Stage::Learnt {
            turn: Turn::Asked, ..
        } = stage
        {
            // The robot's run, reported and drawn, and the words for what it did.
            if let Some(run) = m.run() {
                let report = Report {
                    reached: run.waypoints.len(),
                    outcome: Outcome::Completed,
                };
                update(&mut m, Message::RobotPlanned(report), t);
                check(&format!("the robot's run in {stage:?}"), &m, left);
            }
        }
        if stage == Stage::Done {
            break;
        }
        // One step further: to the next stage the careful participant reaches.
        walk(&mut m, |s| s != stage);
    }
    assert_eq!(m.session().unwrap().stage(), Stage::Done);
}

#[test]
fn a_reading_in_english_is_the_one_the_record_keeps() {
    // The screen words a reading from its name and numbers; in English that is the diagnosis's
    // own sentence, which the record keeps.
    let p = Protocol::load("rewards-targeted").unwrap();
    let s = Session::new(p, "T2", Group::Target, Assignment::Given, "sim", 0);
    let mut m = Model::new(Screen::Session(Box::new(s)), true);
    let mut seen = 0;
    for phase in 2..7 {
        walk(&mut m, |s| s == Stage::Advice { phase });
        let advice = m.session().unwrap().record().phases[phase]
            .advice
            .clone()
            .unwrap();
        assert!(advice.key.is_some());
        // The panel's column, its rows joined as one text.
        let text = screen(&m)
            .lines()
            .map(|l| l.chars().skip(39).take(40).collect::<String>())
            .collect::<Vec<_>>()
            .join(" ")
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        let want = format!("Your rewards in this part: {}.", advice.reading);
        assert!(text.contains(&want), "{want}\n{text}");
        seen += 1;
    }
    assert_eq!(seen, 5);
}
