//! The steps as protocol data: where they go, and every way of writing one wrong refused with
//! the field that is wrong.

use crate::study::protocol::{Place, Protocol, ProtocolFile};

/// The default protocol's file with `steps` (and `completion`) set from JSON.
fn with(steps: &str, completion: Option<&str>) -> Result<Protocol, String> {
    let mut file: serde_json::Value =
        serde_json::from_str(crate::study::protocol::DEFAULT_PROTOCOL).unwrap();
    file["steps"] = serde_json::from_str(steps).unwrap();
    if let Some(c) = completion {
        file["completion"] = serde_json::from_str(c).unwrap();
    }
    Protocol::parse(&file.to_string()).map_err(|e| e.to_string())
}

fn refused(steps: &str, field: &str) {
    let e = with(steps, None).unwrap_err();
    assert!(e.contains(field), "{field}: {e}");
}

const CONSENT: &str =
    r#"{"id": "c", "kind": "consent", "title": "Consent", "text": "Words.", "at": "start"}"#;

#[test]
fn a_protocol_without_steps_runs_its_phases_after_the_welcome_as_before() {
    let p = Protocol::default_protocol();
    let mut want = vec![Place::Welcome];
    want.extend((0..9).map(Place::Phase));
    assert_eq!(p.sequence, want);
    // Written back, it has no `steps` or `completion` field: the file is as it was.
    let text = serde_json::to_string(&p.file).unwrap();
    assert!(
        !text.contains("steps") && !text.contains("completion"),
        "{text}"
    );
    let again: ProtocolFile = serde_json::from_str(&text).unwrap();
    assert_eq!(again, p.file);
}

#[test]
fn steps_go_where_they_are_placed_in_the_files_order() {
    let steps = format!(
        r#"[{CONSENT},
        {{"id": "end", "kind": "debrief", "title": "Thanks", "text": "Bye.", "at": "end"}},
        {{"id": "b2", "kind": "message", "title": "Break", "text": "Rest.", "before": "P2"}},
        {{"id": "a1", "kind": "message", "title": "After", "text": "Done.", "after": "P1"}},
        {{"id": "b2b", "kind": "message", "title": "Break", "text": "More.", "before": "P2"}}]"#
    );
    let p = with(&steps, None).unwrap();
    let (s, ph) = (Place::Step, Place::Phase);
    assert_eq!(
        p.sequence[..7],
        [s(0), Place::Welcome, ph(0), s(3), s(2), s(4), ph(1)]
    );
    assert_eq!(*p.sequence.last().unwrap(), s(1));
    assert_eq!(p.sequence.len(), 1 + 9 + 5);
}

#[test]
fn every_wrong_step_is_refused_with_its_field() {
    let step = |extra: &str| format!(r#"[{{"id": "s", "title": "T", {extra}}}]"#);
    refused(&step(r#""kind": "message", "text": "x""#), "steps[0].at");
    refused(
        &step(r#""kind": "message", "text": "x", "at": "start", "after": "P1""#),
        "exactly one",
    );
    refused(
        &step(r#""kind": "message", "text": "x", "before": "P10""#),
        "steps[0].before",
    );
    refused(
        &step(r#""kind": "consent", "at": "start""#),
        "steps[0].text",
    );
    refused(
        &step(r#""kind": "questionnaire", "at": "end""#),
        "steps[0].items",
    );
    refused(
        &step(
            r#""kind": "message", "text": "x", "at": "end", "items": [{"id": "i", "text": "Q", "type": "text", "max_chars": 5}]"#,
        ),
        "only a questionnaire",
    );
    refused(
        &step(r#""kind": "talk", "text": "x", "at": "end""#),
        "unknown variant",
    );
    refused(
        &step(r#""kind": "message", "text": "x", "at": "end", "colour": 1"#),
        "unknown field",
    );
    refused(
        &step(r#""kind": "message", "text": "a\u0007b", "at": "end""#),
        "control character",
    );
    // Ids are names, unique among the steps and the phases.
    refused(
        r#"[{"id": "P1", "kind": "message", "title": "T", "text": "x", "at": "end"}]"#,
        "steps[0].id",
    );
    refused(&format!("[{CONSENT}, {CONSENT}]"), "steps[1].id");
    refused(
        r#"[{"id": "a/b", "kind": "message", "title": "T", "text": "x", "at": "end"}]"#,
        "not a name",
    );
    // A text file is read when the protocol is loaded from its file, never from a record.
    refused(
        &step(r#""kind": "consent", "text_file": "c.txt", "at": "start""#),
        "was not read",
    );
}

#[test]
fn every_wrong_item_is_refused_with_its_field() {
    let item = |body: &str| {
        format!(
            r#"[{{"id": "q", "kind": "questionnaire", "title": "T", "at": "end", "items": [{body}]}}]"#
        )
    };
    refused(
        &item(
            r#"{"id": "a", "text": "Q", "type": "likert", "points": 1, "anchors": ["lo", "hi"]}"#,
        ),
        "items[0].points",
    );
    refused(
        &item(
            r#"{"id": "a", "text": "Q", "type": "likert", "points": 12, "anchors": ["lo", "hi"]}"#,
        ),
        "2 to 11",
    );
    refused(
        &item(r#"{"id": "a", "text": "Q", "type": "likert", "points": 5, "anchors": ["lo"]}"#),
        "items[0]",
    );
    refused(
        &item(r#"{"id": "a", "text": "Q", "type": "choice", "options": ["only"]}"#),
        "items[0].options",
    );
    refused(
        &item(r#"{"id": "a", "text": "Q", "type": "multi", "options": ["x", "x"]}"#),
        "given twice",
    );
    refused(
        &item(r#"{"id": "a", "text": "Q", "type": "number", "min": 5, "max": 5}"#),
        "items[0].min",
    );
    refused(
        &item(
            r#"{"id": "a", "text": "Q", "type": "number", "min": 0.5, "max": 5, "integer": true}"#,
        ),
        "whole numbers",
    );
    refused(
        &item(r#"{"id": "a", "text": "Q", "type": "text", "max_chars": 0}"#),
        "items[0].max_chars",
    );
    refused(
        &item(r#"{"id": "a", "text": "", "type": "text", "max_chars": 5}"#),
        "items[0].text",
    );
    refused(
        &item(r#"{"id": "a", "text": "Q", "type": "slider"}"#),
        "unknown variant",
    );
    // An item's unknown field is refused although the item flattens its kind.
    refused(
        &item(r#"{"id": "a", "text": "Q", "type": "text", "max_chars": 5, "maxchars": 5}"#),
        "unknown field",
    );
    let two = r#"{"id": "a", "text": "Q", "type": "text", "max_chars": 5}"#;
    refused(&item(&format!("{two}, {two}")), "items[1].id");
    // Written well, an item is taken, required unless it says otherwise.
    let p = with(&item(two), None).unwrap();
    assert!(p.file.steps[0].items[0].required);
}

#[test]
fn a_completion_code_is_fixed_or_drawn_and_nothing_else() {
    assert!(with("[]", Some(r#"{"code": "C0DE-42"}"#)).is_ok());
    assert!(with("[]", Some(r#"{"random_chars": 8}"#)).is_ok());
    for (c, why) in [
        (r#"{}"#, "exactly one"),
        (r#"{"code": "A", "random_chars": 8}"#, "exactly one"),
        (r#"{"code": "two words"}"#, "completion.code"),
        (r#"{"random_chars": 3}"#, "completion.random_chars"),
    ] {
        let e = with("[]", Some(c)).unwrap_err();
        assert!(e.contains(why), "{c}: {e}");
    }
}
