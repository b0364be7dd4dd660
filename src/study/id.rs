//! Participant IDs: the rule every ID follows and the file a participant's record is kept in,
//! shared by the store and the logs that name participants.

/// The longest participant ID.
pub const MAX_ID_LEN: usize = 32;

/// Whether `id` is a participant ID: letters, digits, `-`, `_`, at most [`MAX_ID_LEN`], not
/// starting with `-` (it would read as an option).
pub fn is_id(id: &str) -> bool {
    !id.is_empty()
        && id.len() <= MAX_ID_LEN
        && !id.starts_with('-')
        && id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

/// The file name of a participant's record.
pub fn record_name(id: &str) -> String {
    format!("{id}.json")
}
