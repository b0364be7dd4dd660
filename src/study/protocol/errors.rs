//! What is wrong with a protocol, and where: the error naming its field, and the checks of a
//! name and of the slider's scale that several parts of a protocol share.

use super::{MAX_SLIDER, SliderSpec};

/// What is wrong with a protocol, and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{message}", if field.is_empty() { String::new() } else { format!("field `{field}`: ") })]
pub struct ProtocolError {
    /// The path of the bad field.
    pub field: String,
    /// What is wrong and what to do.
    pub message: String,
}

/// Longest name of a protocol, a skill or a phase.
pub const MAX_IDENTIFIER_LEN: usize = 40;

/// A protocol's, a skill's or a phase's name: 1 to [`MAX_IDENTIFIER_LEN`] ASCII letters, digits,
/// `-` or `_`. Names become parts of file names (`box_h1_S1_ade.svg`), CSV cells and terminal
/// lines, so nothing else may be in one: no `/`, no `..`, no control character.
pub(super) fn check_identifier(field: &str, name: &str) -> Result<(), ProtocolError> {
    let ok = (1..=MAX_IDENTIFIER_LEN).contains(&name.len())
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_');
    if ok {
        return Ok(());
    }
    Err(bad(
        field,
        format!(
            "{} is not a name: use 1 to {MAX_IDENTIFIER_LEN} letters, digits, '-' or '_' (names become parts of file names)",
            crate::text::quoted(name)
        ),
    ))
}

pub(super) fn bad(field: impl Into<String>, message: impl Into<String>) -> ProtocolError {
    ProtocolError {
        field: field.into(),
        message: message.into(),
    }
}

pub(super) fn check_slider(s: &SliderSpec) -> Result<(), ProtocolError> {
    let all = [s.min, s.max, s.fine, s.coarse];
    if all.iter().any(|v| !v.is_finite() || v.abs() > MAX_SLIDER) {
        return Err(bad(
            "slider",
            format!("every value must be a number within ±{MAX_SLIDER}"),
        ));
    }
    if s.min >= s.max {
        return Err(bad("slider", "`min` must be below `max`"));
    }
    if s.fine <= 0.0 || s.coarse <= 0.0 {
        return Err(bad("slider", "`fine` and `coarse` must be positive"));
    }
    Ok(())
}
