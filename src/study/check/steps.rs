//! The steps around the phases, checked against the protocol's: the same steps in the same
//! order, consent naming the exact words shown, every answer one its item takes, and a
//! declined record holding nothing but that.

use super::{RecordError, invalid};
use crate::study::protocol::{ItemKind, ItemSpec, Protocol, StepKind, StepSpec};
use crate::study::record::{AnswerValue, ItemAnswer, Record, Status, StepRecord, text_sha256};

/// Checks the record's steps, its completion code and, declined, that it keeps nothing else.
pub(super) fn steps(record: &Record, protocol: &Protocol) -> Result<(), RecordError> {
    let specs = &protocol.file.steps;
    if record.status == Status::Declined {
        let has_consent = specs.iter().any(|s| s.kind == StepKind::Consent);
        let empty =
            record.phases.is_empty() && record.steps.is_empty() && record.completion_code.is_none();
        return match (has_consent, empty, record.declined_ms) {
            (false, _, _) => Err(invalid(
                "status",
                "declined, but its protocol asks for no consent",
            )),
            (_, false, _) => Err(invalid("status", "declined, but it keeps answers")),
            (_, _, None) => Err(invalid("declined_ms", "declined, but not when")),
            _ => Ok(()),
        };
    }
    if record.declined_ms.is_some() {
        return Err(invalid(
            "declined_ms",
            "a time of declining, but it was not declined",
        ));
    }
    if record.steps.len() != specs.len() {
        return Err(invalid(
            "steps",
            format!(
                "{} steps, but its protocol has {}",
                record.steps.len(),
                specs.len()
            ),
        ));
    }
    for (j, (got, spec)) in record.steps.iter().zip(specs).enumerate() {
        step(j, got, spec, record.simulated())?;
    }
    if record.status == Status::Complete && !record.steps.iter().all(|s| s.done()) {
        return Err(invalid("status", "complete, but a step is not done"));
    }
    code(record, protocol)
}

/// Step `j` of the record against its protocol's: its shape, its consent and its answers.
fn step(j: usize, got: &StepRecord, spec: &StepSpec, simulated: bool) -> Result<(), RecordError> {
    let at = format!("steps[{j}] ({})", spec.id);
    if got.id != spec.id || got.kind != spec.kind || got.answers.len() != spec.items.len() {
        return Err(invalid(
            at,
            "its id, kind or items differ from its protocol's",
        ));
    }
    if got.done() && !got.begun() {
        return Err(invalid(at, "done, but never shown"));
    }
    consent(&at, got, spec)?;
    for (k, (a, item)) in got.answers.iter().zip(&spec.items).enumerate() {
        answer(
            &format!("{at} item {} ({})", k + 1, item.id),
            a,
            item,
            simulated,
        )?;
    }
    if got.done()
        && spec.kind == StepKind::Questionnaire
        && !got.answers.iter().all(|a| a.answered())
    {
        return Err(invalid(at, "done, but a question is unanswered"));
    }
    Ok(())
}

/// A consent step's consent names its protocol's words when done; no other step has one.
fn consent(at: &str, got: &StepRecord, spec: &StepSpec) -> Result<(), RecordError> {
    if spec.kind == StepKind::Consent {
        match (&got.consent, got.done()) {
            (Some(c), true) if c.text_sha256 == text_sha256(&spec.text) => {}
            (Some(_), true) => {
                return Err(invalid(
                    at,
                    "its consent names other words than its protocol's",
                ));
            }
            (None, false) => {}
            _ => {
                return Err(invalid(
                    at,
                    "its consent does not agree with its being done",
                ));
            }
        }
    } else if got.consent.is_some() {
        return Err(invalid(at, "a consent on a step that asks for none"));
    }
    Ok(())
}

/// One answer of a questionnaire: its item's, confirmed, required ones given, every value one
/// its item takes.
fn answer(at: &str, a: &ItemAnswer, item: &ItemSpec, simulated: bool) -> Result<(), RecordError> {
    if a.item != item.id {
        return Err(invalid(at, "another item's answer"));
    }
    if a.value.is_some() && !a.answered() {
        return Err(invalid(at, "an answer that was never confirmed"));
    }
    if a.revisions.len() > crate::study::record::MAX_HISTORY {
        return Err(invalid(at, "more earlier answers than a record keeps"));
    }
    // A simulated teacher answers no question: its answers are missing (`study/drive.rs`).
    if a.answered() && a.value.is_none() && item.required && !simulated {
        return Err(invalid(at, "a required question left unanswered"));
    }
    let values = a
        .value
        .iter()
        .chain(a.revisions.iter().filter_map(|r| r.value.as_ref()));
    for v in values {
        if !takes(item, v) {
            return Err(invalid(
                at,
                format!("an answer a {} item does not take", item.answer.name()),
            ));
        }
    }
    Ok(())
}

/// The completion code is the protocol's, or one drawn as it says.
fn code(record: &Record, protocol: &Protocol) -> Result<(), RecordError> {
    let spec = protocol.file.completion.as_ref();
    let ok = match (spec, &record.completion_code) {
        (None, None) => true,
        (Some(c), Some(code)) if c.code.is_some() => c.code.as_ref() == Some(code),
        (Some(c), Some(code)) => {
            c.random_chars == Some(code.chars().count())
                && code
                    .bytes()
                    .all(|b| crate::study::protocol::CODE_ALPHABET.contains(&b))
        }
        // Drawn when the record was made; a record without one was not made by `run`.
        (Some(c), None) => c.random_chars.is_some() && record.sittings.iter().all(|s| s.simulated),
        (None, Some(_)) => false,
    };
    if ok {
        Ok(())
    } else {
        Err(invalid(
            "completion_code",
            "not the code its protocol gives",
        ))
    }
}

/// Whether an answer is one the item takes.
fn takes(item: &ItemSpec, v: &AnswerValue) -> bool {
    match (v, &item.answer) {
        (AnswerValue::Likert(p), ItemKind::Likert { points, .. }) => (1..=*points).contains(p),
        (AnswerValue::Choice(c), ItemKind::Choice { options }) => *c < options.len(),
        (AnswerValue::Multi(picked), ItemKind::Multi { options }) => {
            !picked.is_empty()
                && picked.windows(2).all(|w| w[0] < w[1])
                && picked.iter().all(|&i| i < options.len())
        }
        (
            AnswerValue::Number(n),
            ItemKind::Number {
                min, max, integer, ..
            },
        ) => n.is_finite() && (*min..=*max).contains(n) && (!integer || n.fract() == 0.0),
        (AnswerValue::Text(t), ItemKind::Text { max_chars }) => {
            t.chars().count() <= *max_chars && !t.chars().any(char::is_control)
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests;
