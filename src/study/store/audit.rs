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
        // Held from reading the last line to writing the next, so that each line's link is to
        // the line that really comes before it, however many processes append at once.
        file.lock().map_err(|e| cannot(e.into()))?;
        let size = file.metadata().map_err(|e| cannot(e.into()))?.len();
        // A line cut short (a write stopped by a full disk or a kill) is left as it is, and
        // this entry begins a line of its own after it, saying so: glued to it, both would be
        // lost to every reader.
        let cut = size > 0 && !ends_with_newline(&file, size);
        let (prev, chain_begun) = link(&file, size).map_err(|e| cannot(e.into()))?;
        let linked = |e: Entry| Entry {
            after_cut_line: cut,
            prev: Some(prev.clone()),
            chain_begun: chain_begun.clone(),
            ..e
        };
        let line = |e: &Entry| {
            if cut {
                format!("\n{}", e.line())
            } else {
                e.line()
            }
        };
        let this = line(&linked(entry.clone()));
        if size + this.len() as u64 <= MAX_AUDIT_BYTES {
            file.write_all(this.as_bytes())
                .and_then(|()| file.sync_data())
                .map_err(|e| cannot(e.into()))?;
            return Ok(());
        }
        if !ends_full(&file, size) {
            let full = Entry {
                time: entry.time.clone(),
                ..Entry::new(&entry.origin, 0, "", Action::Open, Outcome::LogFull)
            };
            file.write_all(line(&linked(full)).as_bytes())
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

/// Bytes at the log's end read for the link of the next line: many lines' worth.
const LINK_TAIL: u64 = 64 << 10;

/// The link and `chain_begun` of the next line of the log `file` of `size` bytes: from its end
/// when that tells, otherwise (a log begun before the chain) from all of it, once.
fn link(
    file: &std::fs::File,
    size: u64,
) -> std::io::Result<(String, Option<crate::study::ChainBegun>)> {
    let from = size.saturating_sub(LINK_TAIL);
    let mut tail = vec![0; (size - from) as usize];
    file.read_exact_at(&mut tail, from)?;
    if let Some(link) = audit::next_link(&tail, from == 0) {
        return Ok(link);
    }
    let mut whole = vec![0; size as usize];
    file.read_exact_at(&mut whole, 0)?;
    Ok(audit::next_link(&whole, true).expect("the whole log tells"))
}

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

impl Store {
    /// The whole audit log's text (`None`: there is none), for its chain and its marks.
    pub fn audit_text(&self) -> Result<Option<String>, ReadError> {
        match self.folder.read_text(AUDIT_LOG, MAX_AUDIT_BYTES) {
            Err(e) if e.is_not_found() => Ok(None),
            other => other.map(Some),
        }
    }

    /// The audit log read whole: where its hash chain fails (or why it cannot be read), said
    /// in a line, and the withdrawals and exclusions it holds.
    pub fn audit_marks(&self) -> (Option<String>, audit::AuditMarks) {
        let path =
            crate::text::printable(&self.folder.join(AUDIT_LOG).display().to_string()).into_owned();
        match self.audit_text() {
            Ok(Some(text)) => {
                let chain = audit::check_chain(&text).err().map(|e| {
                    let (line, why) = (e.line, e.problem);
                    format!(
                        "{AUDIT_LOG} fails its check at line {line}: {why}; it is kept as it is and appended to: restore {path} from a backup if the edit was not yours (docs/records.md)"
                    )
                });
                (chain, audit::AuditMarks::of(&text))
            }
            Ok(None) => (None, audit::AuditMarks::default()),
            Err(e) => (
                Some(format!("the audit log {path} cannot be read: {e}")),
                audit::AuditMarks::default(),
            ),
        }
    }

    /// The audit log held against itself and against `records`' marks.
    pub fn audit_check<'a>(
        &self,
        records: impl IntoIterator<Item = &'a crate::study::MarkedRecord>,
    ) -> AuditCheck {
        let (chain, marks) = self.audit_marks();
        AuditCheck {
            chain,
            marks: records
                .into_iter()
                .flat_map(|r| marks.disagreements(r, self.dir()))
                .collect(),
        }
    }
}

/// What the audit log's check found, each a line naming the files.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AuditCheck {
    /// Where its hash chain fails, or why it cannot be read.
    pub chain: Option<String>,
    /// Records whose marks it contradicts.
    pub marks: Vec<String>,
}

impl AuditCheck {
    /// Every line found.
    pub fn lines(self) -> impl Iterator<Item = String> {
        self.chain.into_iter().chain(self.marks)
    }
}
