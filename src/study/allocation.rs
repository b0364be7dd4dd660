//! The allocation log's rules, without the folder: one line per event (a position allocated, a
//! dropout's replacement asked for, the log rebuilt from older records), checked whole when
//! read, and the next allocation as a function of the log, the protocol's seed and its block
//! size. What it promises is in `docs/allocation.md`.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::chain::{Chain, ChainBegun, ChainError, lines};
use super::protocol::{Group, Protocol};
use super::record::Record;

/// The log's file name in the sessions folder.
pub const ALLOCATION_LOG: &str = "allocation.jsonl";
/// The largest log read: about 100,000 allocations.
pub const MAX_ALLOCATION_BYTES: u64 = 16 << 20;
/// The longest reason kept for a replacement (or a withdrawal, an exclusion).
pub const MAX_REASON_CHARS: usize = 500;

/// One line of the log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "kebab-case")]
pub enum LogEntry {
    /// A participant took a position of a protocol's sequence (or a dropout's, replacing them).
    Allocated(Allocation),
    /// The experimenter asked that the next new participant replace a dropout.
    ReplacementRequested(ReplacementRequest),
    /// The log was built from the records of a folder that had none, or from a damaged log and
    /// the records together (always its first line).
    Rebuilt(Rebuilt),
    /// `rewardlab allocation repair` restored positions the records hold and the log lacked.
    Repaired(Repaired),
}

/// A position taken.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Allocation {
    /// Place in the protocol's sequence: entry `position mod block_size` of block
    /// `position / block_size`.
    pub position: usize,
    /// Who took it.
    pub participant: String,
    /// The group the position draws.
    pub group: Group,
    /// The protocol's name (each protocol has a sequence of its own).
    pub protocol: String,
    /// The protocol's block size then.
    pub block_size: usize,
    /// The protocol's seed then.
    pub seed: u64,
    /// When, UTC.
    pub time: String,
    /// The account that started the sitting, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub by: Option<String>,
    /// The dropout this participant replaces: the position and group are theirs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub replaces: Option<String>,
    /// Read back from a record or a damaged log when the log was rebuilt (not seen being
    /// allocated).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub rebuilt: bool,
    /// The record this position was restored from by a repair, the log having lost it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restored_from: Option<String>,
}

/// A replacement asked for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplacementRequest {
    /// The dropout to replace.
    pub participant: String,
    /// Their protocol.
    pub protocol: String,
    /// Why.
    pub reason: String,
    /// When, UTC.
    pub time: String,
    /// Who asked, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub by: Option<String>,
}

/// The log built from records.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rebuilt {
    /// Records read.
    pub records: usize,
    /// Allocations found in them.
    pub allocations: usize,
    /// When, UTC.
    pub time: String,
    /// Where the damaged log this one was rebuilt from was kept, byte for byte.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damaged_log: Option<String>,
}

/// A repair's summary line, after the lines it appended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Repaired {
    /// Positions restored from records.
    pub restored: usize,
    /// Records read.
    pub records: usize,
    /// When, UTC.
    pub time: String,
    /// The account that ran the repair, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub by: Option<String>,
}

/// One line as the file holds it: the entry, and its link in the log's hash chain.
#[derive(Serialize, Deserialize)]
struct Line<E> {
    #[serde(flatten)]
    entry: E,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    chain_begun: Option<ChainBegun>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    prev: Option<String>,
}

/// What is wrong with a line of the allocation log.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LineProblem {
    /// The last line has no newline: a write cut short.
    #[error("it is cut short (no newline at its end)")]
    Cut,
    /// It is not an entry (the JSON reader's words).
    #[error("{0}")]
    NotAnEntry(String),
    /// Its link in the hash chain.
    #[error(transparent)]
    Chain(#[from] ChainError),
    /// It may not follow the lines before it.
    #[error(transparent)]
    Rule(#[from] EntryError),
}

/// An allocation log that failed its check.
pub type LogError = super::chain::LogError<LineProblem>;

/// A checked log.
#[derive(Debug, Clone, Default)]
pub struct Log {
    entries: Vec<LogEntry>,
    chain: Chain,
}

impl PartialEq for Log {
    fn eq(&self, other: &Log) -> bool {
        self.entries == other.entries && self.chain.link() == other.chain.link()
    }
}

impl Log {
    /// Reads a log's text, refusing anything this program would not have written: lines that
    /// do not parse, a link of the hash chain that does not hold (a line edited, removed or
    /// moved), a group its position does not draw, a participant twice, positions of a
    /// sequence out of order or with one missing, a replacement nobody asked for.
    pub fn parse(text: &str) -> Result<Log, LogError> {
        let mut log = Log::default();
        let count = lines(text).count();
        for (i, line) in lines(text).enumerate() {
            let at = |problem: LineProblem| LogError {
                line: i + 1,
                problem,
            };
            if i + 1 == count && !text.ends_with('\n') {
                return Err(at(LineProblem::Cut));
            }
            let Line {
                entry,
                prev,
                chain_begun,
            } = serde_json::from_str::<Line<LogEntry>>(line)
                .map_err(|e| at(LineProblem::NotAnEntry(e.to_string())))?;
            log.chain
                .take(line.as_bytes(), prev.as_deref(), chain_begun.as_ref())
                .map_err(|e| at(e.into()))?;
            log.check(&entry).map_err(|e| at(e.into()))?;
            log.entries.push(entry);
        }
        Ok(log)
    }

    /// Every line of `text` that parses as an entry, with its number, whatever its link and
    /// whether it may follow the others: what a repair can read of a damaged log.
    pub fn readable_lines(text: &str) -> Vec<(usize, LogEntry)> {
        lines(text)
            .enumerate()
            .filter_map(|(i, line)| {
                serde_json::from_str::<Line<LogEntry>>(line)
                    .ok()
                    .map(|l| (i + 1, l.entry))
            })
            .collect()
    }

    /// The entries, in order.
    pub fn entries(&self) -> &[LogEntry] {
        &self.entries
    }

    /// The allocations, in order.
    pub fn allocations(&self) -> impl Iterator<Item = &Allocation> {
        self.entries.iter().filter_map(|e| match e {
            LogEntry::Allocated(a) => Some(a),
            _ => None,
        })
    }

    /// The allocation of a participant (IDs equal but for case are one participant).
    pub fn find(&self, id: &str) -> Option<&Allocation> {
        self.allocations()
            .find(|a| a.participant.eq_ignore_ascii_case(id))
    }

    /// The positions whose participant has no record, in the log's order: deleted or moved
    /// records, or sittings that ended before their first save. `has_record` is asked of each
    /// participant's ID in lower case (IDs equal but for case are one participant).
    pub fn unrecorded(
        &self,
        has_record: impl Fn(&str) -> bool,
    ) -> impl Iterator<Item = &Allocation> {
        self.allocations()
            .filter(move |a| !has_record(&a.participant.to_ascii_lowercase()))
    }

    /// The replacements asked for and not yet made, oldest first.
    pub fn waiting_replacements(&self) -> Vec<&ReplacementRequest> {
        self.entries
            .iter()
            .filter_map(|e| match e {
                LogEntry::ReplacementRequested(r) if !self.replaced(&r.participant) => Some(r),
                _ => None,
            })
            .collect()
    }

    fn replaced(&self, id: &str) -> bool {
        self.allocations().any(|a| {
            a.replaces
                .as_deref()
                .is_some_and(|r| r.eq_ignore_ascii_case(id))
        })
    }

    /// The next position of a protocol's sequence: after the last one taken, so that no
    /// position is ever taken twice, whatever happened to the records.
    pub fn next_position(&self, protocol: &str) -> usize {
        self.allocations()
            .filter(|a| a.protocol == protocol && a.replaces.is_none())
            .map(|a| a.position + 1)
            .max()
            .unwrap_or(0)
    }

    /// The allocation a new participant `id` of `protocol` gets: the dropout's position and
    /// group when a replacement of that protocol is waiting, otherwise the next position.
    pub fn next(
        &self,
        protocol: &Protocol,
        id: &str,
        time: String,
        by: Option<String>,
    ) -> Allocation {
        let name = &protocol.file.name;
        let spec = protocol.file.assignment;
        let waiting = self
            .waiting_replacements()
            .into_iter()
            .find(|r| &r.protocol == name)
            .and_then(|r| self.find(&r.participant));
        let (position, replaces, block_size, seed) = match waiting {
            Some(d) => (
                d.position,
                Some(d.participant.clone()),
                d.block_size,
                d.seed,
            ),
            None => (self.next_position(name), None, spec.block_size, spec.seed),
        };
        Allocation {
            position,
            participant: id.to_string(),
            group: block_group(position, block_size, seed),
            protocol: name.clone(),
            block_size,
            seed,
            time,
            by,
            replaces,
            rebuilt: false,
            restored_from: None,
        }
    }

    /// Adds an entry that passes the log's check, and gives the line to append to the file:
    /// linked to the line before (and, on a log begun before the chain, saying so).
    pub fn push(&mut self, entry: LogEntry) -> Result<String, EntryError> {
        self.check(&entry)?;
        let begun = self.chain.begins_here();
        let prev = self.chain.link().to_string();
        let line = serde_json::to_string(&Line {
            entry: &entry,
            chain_begun: begun.clone(),
            prev: Some(prev.clone()),
        })
        .expect("a log entry serialises");
        self.chain
            .take(line.as_bytes(), Some(&prev), begun.as_ref())
            .expect("a line linked by the chain itself holds");
        self.entries.push(entry);
        Ok(line + "\n")
    }
}

/// The log of a folder that has none, from its records: one allocation per record that holds a
/// position, in the order of the positions they hold, marked as rebuilt; and its text.
pub fn rebuild(records: &[Record], time: &str) -> (Log, String) {
    let mut found: Vec<Allocation> = records
        .iter()
        .filter_map(Claim::of)
        .map(|c| Allocation {
            rebuilt: true,
            ..c.allocation()
        })
        .collect();
    // New positions before their replacements, so that each dropout is in the log first.
    found.sort_by(|a, b| {
        (&a.protocol, a.position, a.replaces.is_some(), &a.time).cmp(&(
            &b.protocol,
            b.position,
            b.replaces.is_some(),
            &b.time,
        ))
    });
    let mut log = Log::default();
    let mut text = log
        .push(LogEntry::Rebuilt(Rebuilt {
            records: records.len(),
            allocations: found.len(),
            time: time.to_string(),
            damaged_log: None,
        }))
        .expect("a rebuild is the first line");
    for a in found {
        // A record that fails the log's check (its group edited) stays out of the log; the
        // record itself is refused wherever it is read.
        if let Ok(line) = log.push(LogEntry::Allocated(a)) {
            text += &line;
        }
    }
    (log, text)
}

/// Entry `position mod block_size` of block `position / block_size`: a seeded permutation of
/// B/2 targets and B/2 controls per block, so that anyone with the seed can regenerate the
/// sequence.
pub fn block_group(position: usize, block_size: usize, seed: u64) -> Group {
    let block = (position / block_size) as u64;
    let mut order: Vec<Group> = Group::ALL
        .iter()
        .flat_map(|&g| std::iter::repeat_n(g, block_size / Group::ALL.len()))
        .collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed.wrapping_add(block)));
    order[position % block_size]
}

mod agree;
mod check;
pub mod repair;

pub use agree::{Claim, Disagreement, disagreements};
pub use check::{EntryError, ReasonError, check_reason};

#[cfg(test)]
mod tests;
