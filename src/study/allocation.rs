//! The allocation log's rules, without the folder: one line per event (a position allocated, a
//! dropout's replacement asked for, the log rebuilt from older records), checked whole when
//! read, and the next allocation as a function of the log, the protocol's seed and its block
//! size. What it promises is in `docs/allocation.md`.

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::protocol::{Group, Protocol};
use super::record::{Assignment, Record};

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
    /// The log was built from the records of a folder that had none (always its first line).
    Rebuilt(Rebuilt),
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
    /// Read back from a record when the log was rebuilt (not seen being allocated).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub rebuilt: bool,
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
}

impl LogEntry {
    /// The entry as one line of the log, newline included.
    pub fn line(&self) -> String {
        let mut line = serde_json::to_string(self).expect("a log entry serialises");
        line.push('\n');
        line
    }
}

/// A log that failed its check.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {why}")]
pub struct LogError {
    /// The line, from 1.
    pub line: usize,
    /// What is wrong with it.
    pub why: String,
}

/// A checked log.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Log {
    entries: Vec<LogEntry>,
}

impl Log {
    /// Reads a log's text, refusing anything this program would not have written: lines that
    /// do not parse, a group its position does not draw, a participant twice, positions of a
    /// sequence out of order, a replacement nobody asked for.
    pub fn parse(text: &str) -> Result<Log, LogError> {
        let mut log = Log::default();
        for (i, line) in text.lines().enumerate() {
            let at = |why: String| LogError { line: i + 1, why };
            let entry: LogEntry = serde_json::from_str(line).map_err(|e| at(e.to_string()))?;
            log.check(&entry).map_err(at)?;
            log.entries.push(entry);
        }
        if !text.is_empty() && !text.ends_with('\n') {
            return Err(LogError {
                line: text.lines().count(),
                why: "it is cut short (no newline at its end)".into(),
            });
        }
        Ok(log)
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
        }
    }

    /// Adds an entry that passes the log's check.
    pub fn push(&mut self, entry: LogEntry) -> Result<(), String> {
        self.check(&entry)?;
        self.entries.push(entry);
        Ok(())
    }
}

/// The log of a folder that has none, from its records: one allocation per balanced record, in
/// the order of the positions they hold, marked as rebuilt.
pub fn rebuild(records: &[Record], time: &str) -> Log {
    let mut found: Vec<Allocation> = records
        .iter()
        .filter_map(|r| {
            let (position, block_size, seed, replaces) = match &r.assignment {
                Assignment::Balanced {
                    position,
                    block_size,
                    seed,
                } => (*position, *block_size, *seed, None),
                _ => return None,
            };
            Some(Allocation {
                position,
                participant: r.participant.clone(),
                group: r.group,
                protocol: r.protocol.name.clone(),
                block_size,
                seed,
                time: super::audit::utc(r.created_ms),
                by: r.sittings.first().and_then(|s| s.account.clone()),
                replaces,
                rebuilt: true,
            })
        })
        .collect();
    found.sort_by(|a, b| {
        (&a.protocol, a.position, &a.time).cmp(&(&b.protocol, b.position, &b.time))
    });
    let mut log = Log::default();
    log.entries.push(LogEntry::Rebuilt(Rebuilt {
        records: records.len(),
        allocations: found.len(),
        time: time.to_string(),
    }));
    for a in found {
        // A record that fails the log's check (its group edited) stays out of the log; the
        // record itself is refused wherever it is read.
        let _ = log.push(LogEntry::Allocated(a));
    }
    log
}

/// The whole log as its file holds it.
pub fn text(log: &Log) -> String {
    log.entries.iter().map(LogEntry::line).collect()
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

mod check;

pub use check::check_reason;

#[cfg(test)]
mod tests;
