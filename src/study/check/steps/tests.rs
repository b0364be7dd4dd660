//! A record's steps held to its protocol: what a session wrote passes, and each way of
//! changing it by hand is refused with where.

use crate::study::protocol::{Group, Protocol};
use crate::study::record::{AnswerValue, Assignment, Record, Status, text_sha256};
use crate::study::{Edit, Input, Session, Stage, check};

fn example() -> Protocol {
    Protocol::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/examples/with-consent.json"
    ))
    .unwrap()
}

/// A session of the example protocol agreed to, and its first question answered (age 40).
fn agreed() -> Session {
    let mut s = Session::new(example(), "K1", Group::Target, Assignment::Given, "sim", 10);
    s.draw_completion_code(&mut rand::rng());
    s.apply(Input::Agree, 20);
    s.apply(Input::Confirm, 30); // the welcome
    for c in ['4', '0'] {
        s.apply(Input::Edit(Edit::Char(c)), 40);
    }
    s.apply(Input::Confirm, 50);
    assert_eq!(s.stage(), Stage::Step { step: 1, item: 1 });
    s
}

fn refused(r: &Record, what: &str) {
    let e = check(r).unwrap_err().to_string();
    assert!(e.contains(what), "{what}: {e}");
}

#[test]
fn the_hash_is_sha_256_as_published() {
    // FIPS 180-2, appendix B.1: the digest of "abc".
    assert_eq!(
        text_sha256("abc"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
}

#[test]
fn what_a_session_wrote_passes_and_a_changed_record_does_not() {
    let s = agreed();
    let r = s.record().clone();
    check(&r).unwrap();
    assert_eq!(r.steps[0].consent.as_ref().unwrap().agreed_ms, 20);
    assert_eq!(r.steps[1].answers[0].value, Some(AnswerValue::Number(40.0)));
    // Consent to other words than the protocol's.
    let mut bad = r.clone();
    bad.steps[0].consent.as_mut().unwrap().text_sha256 = text_sha256("other words");
    refused(&bad, "other words than its protocol's");
    // An answer the item does not take.
    let mut bad = r.clone();
    bad.steps[1].answers[0].value = Some(AnswerValue::Number(7.0));
    refused(&bad, "a number item does not take");
    let mut bad = r.clone();
    bad.steps[1].answers[0].value = Some(AnswerValue::Text("40".into()));
    refused(&bad, "item 1 (age)");
    // An answer never confirmed, a required one left out, a step dropped.
    let mut bad = r.clone();
    bad.steps[1].answers[1].value = Some(AnswerValue::Choice(0));
    refused(&bad, "never confirmed");
    let mut bad = r.clone();
    bad.steps[1].answers[0].value = None;
    refused(&bad, "required question left unanswered");
    let mut bad = r.clone();
    bad.steps.pop();
    refused(&bad, "4 steps, but its protocol has 5");
    // A code the protocol does not draw.
    let mut bad = r.clone();
    bad.completion_code = Some("0000OOOO".into());
    refused(&bad, "completion_code");
    // Complete with a step not done.
    let mut bad = r;
    bad.status = Status::Complete;
    refused(&bad, "complete");
}

#[test]
fn a_declined_record_keeps_nothing_and_is_checked_as_such() {
    let mut s = Session::new(
        example(),
        "K2",
        Group::Control,
        Assignment::Given,
        "sim",
        10,
    );
    s.apply(Input::Decline, 20);
    assert_eq!(s.stage(), Stage::Declined);
    let r = s.record().clone();
    check(&r).unwrap();
    assert_eq!((r.status, r.declined_ms), (Status::Declined, Some(20)));
    let mut bad = agreed().record().clone();
    bad.status = Status::Declined;
    bad.declined_ms = Some(60);
    refused(&bad, "declined, but it keeps answers");
    // A protocol that asks for no consent cannot have been declined.
    let mut plain = Session::new(
        Protocol::default_protocol(),
        "K3",
        Group::Control,
        Assignment::Given,
        "sim",
        1,
    )
    .record()
    .clone();
    plain.phases.clear();
    plain.status = Status::Declined;
    plain.declined_ms = Some(2);
    refused(&plain, "asks for no consent");
}
