//! The list held to what the keys do: in every situation, each key shown (in the footer, the
//! help or a question) is bound there and changes something when pressed; keys not listed do
//! nothing; every footer and help fits the participant's 80×24 terminal.

use super::*;
use crate::robot::{Outcome, Report};
use crate::study::open::OpenError;
use crate::study::protocol::{Group, Protocol};
use crate::study::record::Assignment;
use crate::study::store::StoreError;
use crate::study::{Session, Stage};
use crate::tui::drive::walk;
use crate::tui::update::SaveFailure;
use crate::tui::update::{Message, Mode, OnScreen, Screen, update};

use super::list::{
    ARM_MOVING, CHOOSING, CHOOSING_SEVERAL, CONSENTING, DEMONSTRATING, DOCUMENT, DONE, FEEDBACK,
    READING, REWARDING, ROBOT_DRAWN, TYPING,
};

/// The example protocol with steps around the phases (docs/examples).
fn consented() -> Protocol {
    Protocol::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/examples/with-consent.json"
    ))
    .expect("the example protocol loads")
}

/// At item `item` of step `step` of the example protocol.
fn at_step(step: &str, item: usize) -> Model {
    let p = consented();
    let j = p.file.steps.iter().position(|s| s.id == step).unwrap();
    let mut m = session(p, Group::Target, true);
    walk(&mut m, |s| s == Stage::Step { step: j, item });
    m
}

/// The words the tests read the keys in.
static EN: std::sync::LazyLock<crate::tui::words::Words> =
    std::sync::LazyLock::new(crate::tui::words::Words::english);

fn key(code: KeyCode, modifiers: KeyModifiers) -> KeyEvent {
    KeyEvent::new(code, modifiers)
}

fn session(protocol: Protocol, group: Group, instant: bool) -> Model {
    let s = Session::new(protocol, "K1", group, Assignment::Given, "sim", 0);
    Model::new(Screen::Session(Box::new(s)), instant)
}

fn rewarding() -> Model {
    let mut m = session(Protocol::default_protocol(), Group::Target, true);
    walk(&mut m, |s| matches!(s, Stage::Rating { .. }));
    m
}

/// At the end of P1, its robot's run asked for and the driver's first answer given.
fn at_the_run(answer: Message) -> Model {
    let mut m = session(Protocol::default_protocol(), Group::Target, false);
    walk(&mut m, |s| matches!(s, Stage::Learnt { .. }));
    update(&mut m, answer, 1);
    m
}

fn planned() -> Message {
    Message::RobotPlanned(Report {
        reached: 80,
        outcome: Outcome::Completed,
    })
}

fn id_screen() -> Model {
    let screen = Screen::IdEntry {
        text: "P".into(),
        error: None,
    };
    Model::new(screen, true)
}

/// A model in each situation, reached through `update` alone.
fn model_in(mode: Mode) -> Model {
    let with = |mut m: Model, message: Message| {
        update(&mut m, message, 2);
        m
    };
    match mode {
        READING => session(Protocol::default_protocol(), Group::Target, true),
        REWARDING => rewarding(),
        DEMONSTRATING => {
            let mut m = session(Protocol::load("actions").unwrap(), Group::Target, true);
            walk(&mut m, |s| matches!(s, Stage::Rating { .. }));
            m
        }
        FEEDBACK => {
            let mut m = session(Protocol::default_protocol(), Group::Target, true);
            walk(&mut m, |s| matches!(s, Stage::Feedback { .. }));
            m
        }
        ROBOT_DRAWN => at_the_run(planned()),
        ARM_MOVING => at_the_run(Message::RobotMoving),
        DONE => {
            let mut m = session(Protocol::default_protocol(), Group::Control, true);
            walk(&mut m, |s| s == Stage::Done);
            m
        }
        CONSENTING => with(
            session(consented(), Group::Target, true),
            Command::Scroll(3).into(),
        ),
        DOCUMENT => at_step("debrief", 0),
        CHOOSING => at_step("demographics", 1),
        CHOOSING_SEVERAL => with(at_step("demographics", 3), Command::Move(1).into()),
        TYPING => with(at_step("demographics", 0), Command::Type('2').into()),
        Mode::IdEntry => id_screen(),
        Mode::QuitQuestion => with(rewarding(), Command::Quit.into()),
        Mode::DeclineQuestion => with(
            with(
                session(consented(), Group::Target, true),
                Command::Scroll(3).into(),
            ),
            Command::Decline.into(),
        ),
        Mode::TakeOverQuestion => {
            let locked = OpenError::Store(StoreError::Locked("held".into()));
            let opened = Message::Opened {
                id: "P".into(),
                take_over: false,
                result: Err(locked),
            };
            with(id_screen(), opened)
        }
        Mode::Help => with(rewarding(), Command::Help.into()),
        Mode::RobotFault => {
            let fault = Report {
                reached: 2,
                outcome: Outcome::Fault("unplugged".into()),
            };
            with(
                at_the_run(Message::RobotMoving),
                Message::RobotFinished(fault),
            )
        }
        Mode::SaveFailed => with(
            rewarding(),
            Message::SaveFailed(SaveFailure::disk("disk full")),
        ),
        Mode::TooSmall => with(rewarding(), Message::Resized(60, 20)),
    }
}

#[test]
fn the_models_of_the_test_are_in_their_situations() {
    for s in Mode::ALL {
        assert_eq!(model_in(s).mode(), s);
    }
}

#[test]
fn every_key_shown_works_where_it_is_shown() {
    for s in Mode::ALL {
        for e in entries(s) {
            for &(k, command) in e.keys {
                let event = key(k.code, k.modifiers);
                let mut m = model_in(s);
                assert_eq!(command_for(&m, event), Some(command), "{s:?}: {}", e.id);
                let before = format!("{m:?}");
                let effects = update(&mut m, command, 3);
                assert!(
                    !effects.is_empty() || format!("{m:?}") != before,
                    "{s:?}: {} ({command:?}) changed nothing",
                    e.id
                );
            }
        }
    }
}

#[test]
fn keys_not_listed_do_nothing() {
    for s in Mode::ALL {
        for code in [KeyCode::Char('x'), KeyCode::F(5), KeyCode::Tab] {
            let got = command_in(s, key(code, KeyModifiers::NONE));
            let typing = matches!(s, Mode::IdEntry | TYPING);
            let typed = typing && matches!(code, KeyCode::Char(_));
            assert_eq!(got.is_some(), typed, "{s:?}: {code:?}");
        }
    }
    let mut release = key(KeyCode::Enter, KeyModifiers::NONE);
    release.kind = KeyEventKind::Release;
    assert_eq!(command_in(REWARDING, release), None);
    // No slider keys while reading, and no arrowhead keys in a reward phase.
    assert_eq!(
        command_in(READING, key(KeyCode::Left, KeyModifiers::NONE)),
        None
    );
    assert_eq!(
        command_in(REWARDING, key(KeyCode::Up, KeyModifiers::NONE)),
        None
    );
}

#[test]
fn the_documented_keys_do_what_the_readme_says() {
    let r = |c, m| command_in(REWARDING, key(c, m));
    assert_eq!(
        r(KeyCode::Left, KeyModifiers::NONE),
        Some(Command::SlideFine(-1))
    );
    assert_eq!(
        r(KeyCode::Right, KeyModifiers::SHIFT),
        Some(Command::SlideCoarse(1))
    );
    assert_eq!(
        r(KeyCode::PageDown, KeyModifiers::NONE),
        Some(Command::SlideCoarse(-1))
    );
    assert_eq!(
        r(KeyCode::Home, KeyModifiers::NONE),
        Some(Command::SlideMin)
    );
    assert_eq!(
        r(KeyCode::Enter, KeyModifiers::NONE),
        Some(Command::Confirm)
    );
    assert_eq!(
        r(KeyCode::Char('q'), KeyModifiers::NONE),
        Some(Command::Quit)
    );
    for s in Mode::ALL {
        let c = command_in(s, key(KeyCode::Char('c'), KeyModifiers::CONTROL));
        assert_eq!(c, Some(Command::Interrupt), "Ctrl+C in {s:?}");
        let l = command_in(s, key(KeyCode::Char('l'), KeyModifiers::CONTROL));
        assert_eq!(l, Some(Command::Redraw), "Ctrl+L in {s:?}");
    }
    // Typing an ID takes characters, a plain l among them.
    let typed = |c, m| command_in(Mode::IdEntry, key(KeyCode::Char(c), m));
    assert_eq!(typed('A', KeyModifiers::SHIFT), Some(Command::Type('A')));
    assert_eq!(typed('l', KeyModifiers::NONE), Some(Command::Type('l')));
}

#[test]
fn every_footer_fits_80_columns_and_names_only_what_works_there() {
    for on in OnScreen::ALL {
        let f = footer(on, &EN);
        assert!(f.chars().count() <= 80, "{on:?}: {f}");
    }
    assert!(
        !shorts(READING, "  ", &EN).contains("±1"),
        "no slider keys while reading"
    );
    assert!(!shorts(DONE, "  ", &EN).contains("±1"));
    assert!(shorts(ROBOT_DRAWN, "  ", &EN).contains("Space/Esc stop"));
    assert!(shorts(ARM_MOVING, "  ", &EN).contains("Space/Esc stop"));
    assert!(
        !shorts(ARM_MOVING, "  ", &EN).contains("whole path"),
        "Enter does nothing while the arm moves"
    );
    assert!(!shorts(REWARDING, "  ", &EN).contains("1 mm"));
    assert!(!shorts(DEMONSTRATING, "  ", &EN).contains("Home/End"));
    assert_eq!(
        shorts(Mode::QuitQuestion, "    ", &EN),
        "y = quit    n = stay"
    );
}

#[test]
fn every_situations_help_fits_an_80_by_24_terminal_with_how_to_close_it() {
    // The help box: a title line, a blank, a line per entry, a blank, the pointer line, the
    // closing line, and its two borders (ui::help).
    // A label too long to share its line has one of its own (ui::help): each part fits the
    // box's 70 columns.
    let width = textwrap::core::display_width;
    for s in OnScreen::ALL.map(Mode::Session) {
        let lines: usize = entries(s)
            .map(|e| {
                let (label, what) = (label(e, &EN), e.what(&EN));
                assert!(width(&label) <= 70 && 19 + width(what) <= 70, "{}", e.id);
                if width(&label) + 1 + width(what) > 70 {
                    2
                } else {
                    1
                }
            })
            .sum();
        let rows = 2 + lines + 1 + 1 + 1 + 2;
        assert!(rows <= 24, "{s:?}: {rows} rows");
    }
    assert_eq!(shorts(Mode::Help, " ", &EN), "Esc/? closes this help.");
}

#[test]
fn every_entry_says_what_it_does_and_names_no_more_keys_than_it_has() {
    for e in super::ENTRIES {
        assert!(!e.what(&EN).is_empty(), "{}", e.id);
        if let Some((named, _)) = e.short {
            assert!((1..=e.keys.len()).contains(&named), "{}", e.id);
        }
    }
}

fn entry(id: &str) -> &'static super::Entry {
    super::ENTRIES.iter().find(|e| e.id == id).unwrap()
}

#[test]
fn the_labels_are_written_from_the_bindings() {
    let both = |id: &str| (label(entry(id), &EN), short(entry(id), &EN));
    let some = |a: &str, b: &str| (a.to_string(), Some(b.to_string()));
    // Arrows as glyphs side by side, apart from the names; the aliases left out of the short.
    assert_eq!(
        both("read"),
        some("Down / Up / PageDown / PageUp / Space", "↓↑ PgDn/PgUp read")
    );
    assert_eq!(both("digits"), some("1 … 9", "1-9"));
    // `?` and Shift+`?` are one key (terminals differ in sending Shift with it).
    assert_eq!(both("help"), some("?", "? help"));
    // A modifier the keys share is written once.
    assert_eq!(
        both("arrow_coarse"),
        some(
            "Shift+Left / Shift+Right / Shift+Up / Shift+Down",
            "Shift+←→↑↓ ×10"
        )
    );
    assert_eq!(both("slider_ends"), some("Home / End", "Home/End"));
    assert_eq!(both("quit_no"), some("n / Esc", "n = stay"));
    assert_eq!(
        both("stop_robot"),
        some("Space / Esc", "Space/Esc stop the robot")
    );
    assert_eq!(
        (
            label(entry("interrupt"), &EN),
            short(entry("interrupt"), &EN)
        ),
        ("Ctrl+C".to_string(), None)
    );
    // A protocol's names of the keys reach every label.
    let de = Words::lenient(&std::collections::BTreeMap::from([
        ("key.enter".to_string(), "Eingabe".to_string()),
        ("key.shift".to_string(), "Umschalt+{key}".to_string()),
        ("keys.doc_continue.short".to_string(), "weiter".to_string()),
    ]));
    assert_eq!(short(entry("doc_continue"), &de).unwrap(), "Eingabe weiter");
    assert_eq!(label(entry("doc_continue"), &de), "Eingabe");
    assert_eq!(
        short(entry("arrow_coarse"), &de).unwrap(),
        "Umschalt+←→↑↓ ×10"
    );
}

#[test]
fn the_footer_names_only_the_keys_that_do_something_on_the_screen_as_it_is() {
    // Four options: 1-4, not 1-9 (issue 42: "1-9" was shown for 4, 5 or 7 options).
    let m = model_in(CHOOSING);
    let f = footer_of(&m, OnScreen::Choosing);
    assert!(f.contains("1-4") && !f.contains("1-9"), "{f}");
    // A Likert question of five points.
    let mut m = at_step("demographics", 2);
    update(&mut m, Command::Pick(0), 1);
    let f = footer_of(&m, OnScreen::Choosing);
    assert!(f.contains("1-5"), "{f}");
    // A message that fits the window: nothing to read on through, so no reading keys.
    let m = at_step("break", 0);
    let f = footer_of(&m, OnScreen::Document);
    assert!(!f.contains("read"), "{f}");
    assert!(f.contains("Enter continue"), "{f}");
    // A consent form longer than the window keeps them.
    let m = model_in(CONSENTING);
    assert!(footer_of(&m, OnScreen::Consenting).contains("↓↑ PgDn/PgUp read"));
}
