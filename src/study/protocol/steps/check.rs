//! The steps, their items and the completion code checked, each error naming its field.

use super::{
    CompletionSpec, ItemKind, ItemSpec, MAX_CODE_LEN, MAX_ITEM_TEXT, MAX_ITEMS, MAX_OPTIONS,
    MAX_POINTS, MAX_STEP_TEXT, MAX_STEPS, MAX_TEXT_ANSWER, StepKind, StepSpec,
};
use crate::study::PhaseId;
use crate::study::protocol::{ProtocolError, bad, check_identifier};

/// The largest magnitude up to which every whole number is a double of its own: 2^53.
const EXACT_INTEGERS: f64 = 9_007_199_254_740_992.0;

/// Checks the steps against the phases they are placed by.
pub fn check_steps(steps: &[StepSpec], phases: &[PhaseId]) -> Result<(), ProtocolError> {
    if steps.len() > MAX_STEPS {
        return Err(bad("steps", format!("at most {MAX_STEPS} steps")));
    }
    for (j, s) in steps.iter().enumerate() {
        let at = |f: &str| format!("steps[{j}].{f}");
        check_identifier(&at("id"), &s.id)?;
        if steps[..j].iter().any(|o| o.id == s.id) || phases.iter().any(|p| **p == s.id) {
            return Err(bad(
                at("id"),
                format!("`{}` is the id of another step or a phase", s.id),
            ));
        }
        let places = [s.at.is_some(), s.before.is_some(), s.after.is_some()];
        if places.iter().filter(|&&p| p).count() != 1 {
            return Err(bad(
                at("at"),
                "give exactly one of `at` (\"start\" or \"end\"), `before` or `after` (a phase id)",
            ));
        }
        for (field, phase) in [("before", &s.before), ("after", &s.after)] {
            if let Some(p) = phase.as_ref().filter(|p| !phases.contains(p)) {
                return Err(bad(
                    at(field),
                    format!("no phase has the id {}", crate::text::quoted(p)),
                ));
            }
        }
        bounded_text(&at("title"), &s.title, MAX_ITEM_TEXT, true)?;
        bounded_text(&at("text"), &s.text, MAX_STEP_TEXT, false)?;
        if let Some(f) = &s.text_file
            && s.text.is_empty()
        {
            return Err(bad(
                at("text_file"),
                format!(
                    "{} was not read: a protocol with `text_file` is loaded from its file (`--protocol PATH`), whose folder holds the text",
                    crate::text::quoted(f)
                ),
            ));
        }
        let needs_text = matches!(
            s.kind,
            StepKind::Consent | StepKind::Debrief | StepKind::Message
        );
        if needs_text && s.text.trim().is_empty() {
            return Err(bad(
                at("text"),
                format!(
                    "a {} step needs its words (`text` or `text_file`)",
                    s.kind.name()
                ),
            ));
        }
        match (s.kind, s.items.is_empty()) {
            (StepKind::Questionnaire, true) => {
                return Err(bad(at("items"), "a questionnaire needs at least one item"));
            }
            (StepKind::Questionnaire, false) => check_items(&at("items"), &s.items)?,
            (kind, false) => {
                return Err(bad(
                    at("items"),
                    format!("only a questionnaire has items, not a {} step", kind.name()),
                ));
            }
            (_, true) => {}
        }
    }
    Ok(())
}

fn check_items(field: &str, items: &[ItemSpec]) -> Result<(), ProtocolError> {
    if items.len() > MAX_ITEMS {
        return Err(bad(field, format!("at most {MAX_ITEMS} items")));
    }
    for (k, item) in items.iter().enumerate() {
        let at = |f: &str| format!("{field}[{k}].{f}");
        check_identifier(&at("id"), &item.id)?;
        if items[..k].iter().any(|o| o.id == item.id) {
            return Err(bad(
                at("id"),
                format!("`{}` is used by an earlier item", item.id),
            ));
        }
        bounded_text(&at("text"), &item.text, MAX_ITEM_TEXT, true)?;
        match &item.answer {
            ItemKind::Likert { points, anchors } => {
                if !(2..=MAX_POINTS).contains(points) {
                    return Err(bad(at("points"), format!("must be 2 to {MAX_POINTS}")));
                }
                for a in anchors {
                    bounded_text(&at("anchors"), a, MAX_ITEM_TEXT, true)?;
                }
            }
            ItemKind::Choice { options } | ItemKind::Multi { options } => {
                if !(2..=MAX_OPTIONS).contains(&options.len()) {
                    return Err(bad(
                        at("options"),
                        format!("give 2 to {MAX_OPTIONS} options"),
                    ));
                }
                for (o, text) in options.iter().enumerate() {
                    bounded_text(
                        &format!("{}[{o}]", at("options")),
                        text,
                        MAX_ITEM_TEXT,
                        true,
                    )?;
                    if options[..o].contains(text) {
                        return Err(bad(
                            at("options"),
                            format!("option {} is given twice", o + 1),
                        ));
                    }
                }
            }
            ItemKind::Number {
                min,
                max,
                unit,
                integer,
            } => {
                let whole = |v: f64| !integer || v.fract() == 0.0;
                if !(min.is_finite() && max.is_finite() && min < max && whole(*min) && whole(*max))
                {
                    return Err(bad(
                        at("min"),
                        "`min` and `max` must be numbers with `min` below `max` (whole numbers for an integer item)",
                    ));
                }
                // Beyond 2^53 not every whole number has a double of its own: 2^53 + 1 would be
                // kept as 2^53, so an answer could be recorded as another.
                if *integer && (min.abs() > EXACT_INTEGERS || max.abs() > EXACT_INTEGERS) {
                    return Err(bad(
                        at("max"),
                        "an integer item's `min` and `max` must lie within ±9007199254740992 (2^53): beyond it whole numbers are not kept exactly",
                    ));
                }
                bounded_text(&at("unit"), unit, MAX_ITEM_TEXT, false)?;
            }
            ItemKind::Text { max_chars } => {
                if !(1..=MAX_TEXT_ANSWER).contains(max_chars) {
                    return Err(bad(
                        at("max_chars"),
                        format!("must be 1 to {MAX_TEXT_ANSWER}"),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Checks a completion code's setting.
pub fn check_completion(c: &CompletionSpec) -> Result<(), ProtocolError> {
    match (&c.code, c.random_chars) {
        (Some(code), None) => {
            let ok = (1..=MAX_CODE_LEN).contains(&code.chars().count())
                && code
                    .chars()
                    .all(|ch| ch.is_ascii_alphanumeric() || ch == '-' || ch == '_');
            if !ok {
                return Err(bad(
                    "completion.code",
                    format!("must be 1 to {MAX_CODE_LEN} letters, digits, '-' or '_'"),
                ));
            }
        }
        (None, Some(n)) if (4..=MAX_CODE_LEN).contains(&n) => {}
        (None, Some(_)) => {
            return Err(bad(
                "completion.random_chars",
                format!("must be 4 to {MAX_CODE_LEN}"),
            ));
        }
        _ => {
            return Err(bad(
                "completion",
                "give exactly one of `code` (the same for everyone) or `random_chars` (drawn for each participant)",
            ));
        }
    }
    Ok(())
}

/// Text that is bounded, printable and (when `needed`) not blank.
fn bounded_text(field: &str, text: &str, limit: usize, needed: bool) -> Result<(), ProtocolError> {
    if needed && text.trim().is_empty() {
        return Err(bad(field, "must not be empty"));
    }
    if text.chars().count() > limit {
        return Err(bad(field, format!("at most {limit} characters")));
    }
    if let Some(c) = text.chars().find(|&c| c.is_control() && c != '\n') {
        return Err(bad(
            field,
            format!(
                "holds the control character U+{:04X}; write plain text (new lines are allowed)",
                c as u32
            ),
        ));
    }
    Ok(())
}
