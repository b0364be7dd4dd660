//! A value in a file refused: which field, and what it must be (as `serde_path_to_error`
//! names a field a file fails to parse at).

/// A refused field of a teachers or targets file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}{what}", field_prefix(.field))]
pub struct FieldError {
    /// The field's path (`changes[3].metric`); empty for the file as a whole.
    pub field: String,
    /// What it must be.
    pub what: String,
}

impl FieldError {
    /// The field at `field` refused, saying `what` it must be.
    pub fn new(field: impl Into<String>, what: impl Into<String>) -> FieldError {
        FieldError {
            field: field.into(),
            what: what.into(),
        }
    }
}

fn field_prefix(field: &str) -> String {
    if field.is_empty() {
        String::new()
    } else {
        format!("`{field}`: ")
    }
}
