//! Appending to the sessions folder's audit log and reading its tail ([`crate::study::audit`]).

use std::io::Write as _;
use std::os::unix::fs::FileExt as _;

use super::Store;
use crate::safe_file::ReadError;
use crate::study::audit::{self, AUDIT_LOG, Action, Entry, MAX_AUDIT_BYTES, Outcome};

/// Why an entry was not logged.
#[derive(Debug, thiserror::Error)]
pub enum AuditError {
    /// The log could not be opened or written.
    #[error("the audit log {path} cannot be written: {cause}")]
    Write {
        /// The log.
        path: String,
        /// Why.
        cause: ReadError,
    },
    /// The log has reached its size limit.
    #[error(
        "the audit log {path} has reached {} MB and logs no more; move it away (the next run starts a new one)",
        MAX_AUDIT_BYTES >> 20
    )]
    Full {
        /// The log.
        path: String,
    },
}

/// Bytes at the log's end read to see whether it already says it is full.
const TAIL_PEEK: u64 = 512;

impl Store {
    /// Appends `entry` to the audit log as one write of one line (so that lines of several
    /// processes never interleave), and syncs it. Beyond [`MAX_AUDIT_BYTES`] a last line says
    /// the log is full and nothing more is written.
    pub fn log(&self, entry: &Entry) -> Result<(), AuditError> {
        let path =
            crate::text::printable(&self.folder.join(AUDIT_LOG).display().to_string()).into_owned();
        let cannot = |cause| AuditError::Write {
            path: path.clone(),
            cause,
        };
        let mut file = self.folder.open_append(AUDIT_LOG).map_err(cannot)?;
        let size = file.metadata().map_err(|e| cannot(e.into()))?.len();
        // A line cut short (a write stopped by a full disk or a kill) is left as it is, and
        // this entry begins a line of its own after it, saying so: glued to it, both would be
        // lost to every reader.
        let cut = size > 0 && !ends_with_newline(&file, size);
        let line = if cut {
            let marked = Entry {
                after_cut_line: true,
                ..entry.clone()
            };
            format!("\n{}", marked.line())
        } else {
            entry.line()
        };
        if size + line.len() as u64 <= MAX_AUDIT_BYTES {
            file.write_all(line.as_bytes())
                .and_then(|()| file.sync_data())
                .map_err(|e| cannot(e.into()))?;
            return Ok(());
        }
        if !ends_full(&file, size) {
            let full = Entry::new(&entry.origin, 0, "", Action::Open, Outcome::LogFull);
            let full = Entry {
                time: entry.time.clone(),
                after_cut_line: cut,
                ..full
            };
            let line = if cut {
                format!("\n{}", full.line())
            } else {
                full.line()
            };
            file.write_all(line.as_bytes())
                .and_then(|()| file.sync_data())
                .map_err(|e| cannot(e.into()))?;
        }
        Err(AuditError::Full { path })
    }

    /// The last `n` entries of the audit log (none if there is no log), and how many lines of
    /// the part read were not entries. Only the log's end is read (lines are at most a few
    /// hundred bytes), not the whole of a log that may have grown for months.
    pub fn audit_tail(&self, n: usize) -> Result<(Vec<Entry>, usize), ReadError> {
        let file = match self.folder.open_regular(AUDIT_LOG) {
            Err(e) if e.is_not_found() => return Ok((Vec::new(), 0)),
            other => other?,
        };
        let size = file.metadata()?.len();
        let from = size.saturating_sub(n as u64 * MAX_LINE_BYTES);
        let mut bytes = vec![0; (size - from) as usize];
        file.read_exact_at(&mut bytes, from)?;
        let text = String::from_utf8_lossy(&bytes);
        // Read from the middle of the log, the first line is a part of one.
        let text = match (from, text.find('\n')) {
            (0, _) => &text[..],
            (_, Some(end)) => &text[end + 1..],
            (_, None) => "",
        };
        let (mut entries, skipped) = audit::parse(text);
        let keep = entries.len().saturating_sub(n);
        entries.drain(..keep);
        Ok((entries, skipped))
    }
}

/// The most bytes one entry's line can have (an ID and an account of 80 characters, each
/// escape at most 10 bytes, a refusal's message): the tail reads this much per line wanted.
const MAX_LINE_BYTES: u64 = 4096;

/// Whether the file's last byte is a newline.
fn ends_with_newline(file: &std::fs::File, size: u64) -> bool {
    let mut last = [0u8; 1];
    file.read_exact_at(&mut last, size - 1).is_ok() && last[0] == b'\n'
}

/// Whether the log's last line is the one saying it is full.
fn ends_full(file: &std::fs::File, size: u64) -> bool {
    let from = size.saturating_sub(TAIL_PEEK);
    let mut tail = vec![0; (size - from) as usize];
    if file.read_exact_at(&mut tail, from).is_err() {
        return false;
    }
    let tail = String::from_utf8_lossy(&tail);
    let last = tail.trim_end().rsplit('\n').next().unwrap_or("");
    audit::parse(last).0.first().map(|e| e.outcome) == Some(Outcome::LogFull)
}
