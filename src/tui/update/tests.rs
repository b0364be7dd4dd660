//! `update` as a table: from a screen and overlay, an action leads to the next overlay and
//! exactly these effects.

use super::*;
use crate::study::protocol::{Group, Protocol};
use crate::study::record::Assignment;

fn in_session() -> Model {
    let s = Session::new(
        Protocol::default_protocol(),
        "U1",
        Group::Control,
        Assignment::Given,
        "sim",
        0,
    );
    Model::new(Screen::Session(Box::new(s)), false, true)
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
    let fault = Some(Overlay::RobotFault("unplugged".into()));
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
        (
            fault.clone(),
            Command::UseSimulation,
            None,
            vec![AppEffect::UseSimulation("unplugged".into())],
        ),
        (
            fault.clone(),
            Command::StopSession,
            fault.clone(),
            vec![AppEffect::Quit],
        ),
        (fault.clone(), Command::Confirm, fault.clone(), vec![]),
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
        (None, Command::Interrupt, None, vec![AppEffect::Quit]),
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
        false,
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
