//! Times as the study's files write them (records' marks, both logs): one format, so that they
//! compare as text.

/// A time (ms since the Unix epoch) as the logs write it: RFC 3339, UTC, to the millisecond.
pub fn utc(ms: u64) -> String {
    let time = std::time::UNIX_EPOCH + std::time::Duration::from_millis(ms);
    humantime::format_rfc3339_millis(time).to_string()
}
