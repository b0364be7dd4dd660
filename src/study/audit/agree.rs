//! The audit log read whole: its hash chain checked (a line edited, removed or moved is named by
//! the first line whose link no longer holds), and its withdrawals and exclusions held against
//! the records' marks, so that a mark removed from a record by hand (or added without the
//! command) is named with both files (`docs/records.md`).

use super::{AUDIT_LOG, Action, Entry, Outcome};
use crate::study::chain::{Chain, ChainBegun, lines};
use crate::study::record::{MarkKind, Record};
use crate::text::printable;

/// What is wrong with a line of the audit log.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AuditProblem {
    /// Its link in the hash chain.
    #[error(transparent)]
    Chain(#[from] crate::study::chain::ChainError),
    /// Not an entry, where no write was cut short.
    #[error("it is not an entry, and no entry after it says a write was cut short there")]
    NotAnEntry,
}

/// An audit log whose chain fails.
pub type AuditLogError = crate::study::chain::LogError<AuditProblem>;

/// Where the chain of a log's `text` first fails. Lines that are not entries are allowed only
/// where a write was cut short: the last line of a log without its final newline, or a line the
/// next entry says it follows (`after_cut_line`).
pub fn check_chain(text: &str) -> Result<(), AuditLogError> {
    let all: Vec<&str> = lines(text).collect();
    let mut chain = Chain::default();
    for (i, line) in all.iter().enumerate() {
        match serde_json::from_str::<Entry>(line) {
            Ok(e) => chain
                .take(line.as_bytes(), e.prev.as_deref(), e.chain_begun.as_ref())
                .map_err(|e| AuditLogError {
                    line: i + 1,
                    problem: e.into(),
                })?,
            Err(_) => {
                let last_cut = i + 1 == all.len() && !text.ends_with('\n');
                let next_says_cut = all
                    .get(i + 1)
                    .and_then(|l| serde_json::from_str::<Entry>(l).ok())
                    .is_some_and(|e| e.after_cut_line);
                if !(last_cut || next_says_cut) {
                    return Err(AuditLogError {
                        line: i + 1,
                        problem: AuditProblem::NotAnEntry,
                    });
                }
                chain.take_cut(line.as_bytes());
            }
        }
    }
    Ok(())
}

/// The link and the `chain_begun` the next line appended to a log must carry, from the log's
/// last `tail` bytes (`whole`: the tail is the whole log). `None` when the tail cannot tell
/// (its last line began before it, or no entry in it is linked and so the whole log is needed
/// to begin the chain).
pub(crate) fn next_link(tail: &[u8], whole: bool) -> Option<(String, Option<ChainBegun>)> {
    let body = tail.strip_suffix(b"\n").unwrap_or(tail);
    let last_start = match body.iter().rposition(|&b| b == b'\n') {
        Some(p) => p + 1,
        None if whole => 0,
        None => return None,
    };
    let last = &body[last_start..];
    // Lines wholly inside the tail, from the end: is the newest entry among them linked?
    let complete = if whole {
        body
    } else {
        let first = body.iter().position(|&b| b == b'\n')?;
        &body[first + 1..]
    };
    let linked = complete
        .rsplit(|&b| b == b'\n')
        .find_map(|l| serde_json::from_slice::<Entry>(l).ok())
        .map(|e| e.prev.is_some());
    match linked {
        Some(true) => Some((crate::study::sha256_hex(last), None)),
        _ if !whole => None,
        // A log begun before the chain (or all of it lines cut short): every line taken in.
        _ => {
            let mut chain = Chain::default();
            if !tail.is_empty() {
                for line in body.split(|&b| b == b'\n') {
                    chain.take_cut(line);
                }
            }
            Some((chain.link().to_string(), chain.begins_here()))
        }
    }
}

/// What the audit log says of withdrawals and exclusions.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AuditMarks {
    /// The participants (lower case) whose sessions the log saw begin: it holds every mark
    /// their records were given since.
    pub started: std::collections::HashSet<String>,
    /// The log filled up: marks after that are not in it.
    pub full: bool,
    /// Each mark: its line, the participant's ID, and the kind.
    pub marked: Vec<(usize, String, MarkKind)>,
}

impl AuditMarks {
    /// The marks of a log's text. Only lines that say a record was marked are parsed whole.
    pub fn of(text: &str) -> AuditMarks {
        let mut marks = AuditMarks::default();
        for (i, line) in lines(text).enumerate() {
            if line.contains("\"log-full\"") {
                marks.full = true;
            }
            if !line.contains("\"marked\"") && !line.contains("\"started\"") {
                continue;
            }
            let Ok(e) = serde_json::from_str::<Entry>(line) else {
                continue;
            };
            if e.outcome == Outcome::Started {
                marks.started.insert(e.id.to_ascii_lowercase());
            }
            let kind = match (e.action, e.outcome) {
                (Action::Withdraw, Outcome::Marked) => MarkKind::Withdrawn,
                (Action::Exclude, Outcome::Marked) => MarkKind::Excluded,
                _ => continue,
            };
            marks.marked.push((i + 1, e.id, kind));
        }
        marks
    }

    /// How a record's marks and the log disagree, a line each naming both files (`dir` being
    /// the folder): a mark the log holds and the record lacks, or (where the log saw the
    /// record's session begin and never filled up) a mark the record holds and the log lacks.
    pub fn disagreements(&self, record: &MarkedRecord, dir: &std::path::Path) -> Vec<String> {
        // The files by name first (a narrow monitor still shows them), the folder at the end.
        let audit = AUDIT_LOG;
        let file = printable(&record.file).into_owned();
        let folder = printable(&dir.display().to_string()).into_owned();
        let mut found = Vec::new();
        for kind in [MarkKind::Withdrawn, MarkKind::Excluded] {
            let logged = self
                .marked
                .iter()
                .find(|(_, id, k)| *k == kind && id.eq_ignore_ascii_case(&record.participant));
            let has = record.marks.contains(&kind);
            match logged {
                Some((line, _, _)) if !has => found.push(format!(
                    "{file} is not marked {kind}, but {audit} line {line} says {} was {kind}: a mark removed by hand does not undo it; put the record back from a backup (in {folder}; docs/records.md)",
                    printable(&record.participant),
                    kind = kind.name()
                )),
                None if has && self.covers(&record.participant) => found.push(format!(
                    "{file} is marked {kind}, but {audit}, which saw the session begin, does not say so: a mark is only made by `rewardlab {}`, which logs it (in {folder}; docs/records.md)",
                    match kind {
                        MarkKind::Withdrawn => "withdraw",
                        MarkKind::Excluded => "exclude",
                    },
                    kind = kind.name()
                )),
                _ => {}
            }
        }
        found
    }

    /// Whether every mark of participant `id`'s record must be in the log.
    fn covers(&self, id: &str) -> bool {
        !self.full && self.started.contains(&id.to_ascii_lowercase())
    }
}

/// What the marks' check needs of a record.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkedRecord {
    /// Its file name.
    pub file: String,
    /// The participant.
    pub participant: String,
    /// Its marks' kinds.
    pub marks: Vec<MarkKind>,
}

impl MarkedRecord {
    /// A record's.
    pub fn of(record: &Record) -> MarkedRecord {
        MarkedRecord {
            file: crate::study::id::record_name(&record.participant),
            participant: record.participant.clone(),
            marks: record.marks.iter().map(|m| m.kind).collect(),
        }
    }
}
