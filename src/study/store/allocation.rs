//! The allocation log in the sessions folder: read without a lock, appended to under the folder
//! lock and never rewritten, built once from the records of a folder
//! that has none, and checked against the records it does not name before a position is given.
//! The rules are `study::allocation`'s; what they promise is in `docs/allocation.md`.

use super::{Store, StoreError};
use crate::folder::Existing;
use crate::safe_file::ReadError;
use crate::study::allocation::{
    self, ALLOCATION_LOG, Allocation, Claim, Disagreement, Log, LogEntry, MAX_ALLOCATION_BYTES,
    ReplacementRequest, repair::Write,
};
use crate::study::protocol::{Group, Protocol};
use crate::study::record::Assignment;
use crate::study::time::utc;

/// What reading the log found.
#[derive(Debug)]
pub struct LogRead {
    /// The log.
    pub log: Log,
    /// Records it was built from just now, when the folder had no log.
    pub rebuilt_from: Option<usize>,
}

impl Store {
    /// The folder's allocation log, or `None` when it has none yet. A log that fails its check
    /// (a line that does not parse, a link of its hash chain that does not hold, a position
    /// out of order) is an error naming the line: it is the study's randomisation record.
    /// Read without a lock (a reader never holds up a start): a last line without its newline
    /// may be an append caught halfway, so it is read again for a moment before it is taken
    /// for a line cut short.
    pub fn allocation_log(&self) -> Result<Option<Log>, StoreError> {
        let path = self.folder.join(ALLOCATION_LOG);
        let deadline = std::time::Instant::now() + APPEND_WAIT;
        let text = loop {
            match self.folder.read_text(ALLOCATION_LOG, MAX_ALLOCATION_BYTES) {
                Ok(text)
                    if !text.is_empty()
                        && !text.ends_with('\n')
                        && std::time::Instant::now() < deadline =>
                {
                    std::thread::sleep(std::time::Duration::from_millis(1));
                }
                Ok(text) => break text,
                Err(ReadError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => {
                    return Ok(None);
                }
                Err(cause) => {
                    return Err(StoreError::BadAllocationLog {
                        path,
                        why: cause.to_string(),
                    });
                }
            }
        };
        Log::parse(&text)
            .map(Some)
            .map_err(|e| StoreError::BadAllocationLog {
                path,
                why: e.to_string(),
            })
    }

    /// The log, built from the folder's records (once, under the folder lock) when it has none,
    /// and checked against the records it does not name: a position a record holds that the
    /// log lacks or gives to another (a log restored from an older backup, a line edited) is
    /// refused, naming both, before anyone is given a position from it.
    pub fn ensure_allocation_log(&self, now_ms: u64) -> Result<LogRead, StoreError> {
        // Read without the lock where there is nothing to build.
        let read = match self.allocation_log()? {
            Some(log) => LogRead {
                log,
                rebuilt_from: None,
            },
            None if self.record_files().is_empty() => LogRead {
                log: Log::default(),
                rebuilt_from: None,
            },
            None => {
                let _folder = self.lock_folder()?;
                self.log_held(now_ms)?
            }
        };
        self.check_log(&read.log)?;
        Ok(read)
    }

    /// [`Store::ensure_allocation_log`] with the folder lock held.
    fn log_held(&self, now_ms: u64) -> Result<LogRead, StoreError> {
        if let Some(log) = self.allocation_log()? {
            return Ok(LogRead {
                log,
                rebuilt_from: None,
            });
        }
        let records: Vec<_> = self
            .record_files()
            .into_iter()
            .filter_map(|f| f.read().ok())
            .collect();
        let (log, text) = allocation::rebuild(&records, &utc(now_ms));
        if log.allocations().next().is_none() {
            // Records that hold no position (given groups, consent not yet agreed to): nothing
            // to rebuild. The log is begun empty, so that no later start reads every record
            // again, and its first line will be its first allocation.
            self.write_new_log("")?;
            return Ok(LogRead {
                log: Log::default(),
                rebuilt_from: None,
            });
        }
        self.write_new_log(&text)?;
        Ok(LogRead {
            log,
            rebuilt_from: Some(records.len()),
        })
    }

    /// How the records of the participants the log does not name disagree with it: the check
    /// every start makes (a record the log names is checked against it when it is opened, and
    /// `status` and `analyze` check every record).
    pub fn unlogged_disagreements(&self, log: &Log) -> Vec<Disagreement> {
        let logged: std::collections::HashSet<String> = log
            .allocations()
            .map(|a| a.participant.to_ascii_lowercase())
            .collect();
        let claims: Vec<Claim> = self
            .record_files()
            .into_iter()
            .filter(|f| !logged.contains(&f.id.to_ascii_lowercase()))
            .filter_map(|f| f.read().ok())
            .filter_map(|r| Claim::of(&r))
            .collect();
        let found = allocation::disagreements(log, &claims);
        if found.is_empty() {
            return found;
        }
        // A start elsewhere may have appended its line after `log` was read and saved its
        // record before these were: every record's line is appended before the record is
        // saved, so the log read now holds the line of every record read above.
        match self.allocation_log() {
            Ok(Some(now)) => allocation::disagreements(&now, &claims),
            _ => found,
        }
    }

    /// [`Store::unlogged_disagreements`] as an error naming the first.
    fn check_log(&self, log: &Log) -> Result<(), StoreError> {
        disagreement_error(self.dir(), &self.unlogged_disagreements(log))
    }

    fn write_new_log(&self, text: &str) -> Result<(), StoreError> {
        self.folder
            .write_whole(
                ALLOCATION_LOG,
                ".allocation.jsonl.tmp",
                Existing::Replace,
                |file| std::io::Write::write_all(file, text.as_bytes()),
            )
            .map_err(|e| self.save_error(e))
    }

    fn save_error(&self, e: ReadError) -> StoreError {
        StoreError::Save {
            path: self.folder.join(ALLOCATION_LOG),
            cause: match e {
                ReadError::Io(cause) => cause,
                other => std::io::Error::other(other.to_string()),
            },
        }
    }

    /// Appends lines the log's check passed, under the folder lock: one write, synced, after
    /// the log's last newline (the check refuses a log cut short before anything is appended,
    /// so every line before stays byte for byte as it was).
    pub(super) fn append_log(&self, lines: &str) -> Result<(), StoreError> {
        use std::io::Write as _;
        let mut file = self
            .folder
            .open_append(ALLOCATION_LOG)
            .map_err(|e| self.save_error(e))?;
        file.write_all(lines.as_bytes())
            .and_then(|()| file.sync_data())
            .map_err(|e| self.save_error(e.into()))?;
        // A log just made: its name is kept by the folder's own sync.
        self.folder.sync().map_err(|e| self.save_error(e.into()))
    }

    /// Allocates participant `id` of `protocol` under the folder lock: the position the log
    /// already gives them (a record deleted and begun again keeps it), or a waiting
    /// replacement's, or the sequence's next, appended to the log before anyone sees it.
    pub fn allocate(
        &self,
        protocol: &Protocol,
        id: &str,
        by: Option<String>,
        now_ms: u64,
    ) -> Result<(Group, Assignment), StoreError> {
        let _folder = self.lock_folder()?;
        let LogRead { mut log, .. } = self.log_held(now_ms)?;
        if let Some(a) = log.find(id).filter(|a| a.protocol == protocol.file.name) {
            return Ok((a.group, assignment(a)));
        }
        self.check_log(&log)?;
        let a = log.next(protocol, id, utc(now_ms), by);
        let result = (a.group, assignment(&a));
        let line =
            log.push(LogEntry::Allocated(a))
                .map_err(|why| StoreError::BadAllocationLog {
                    path: self.folder.join(ALLOCATION_LOG),
                    why: why.to_string(),
                })?;
        self.append_log(&line)?;
        Ok(result)
    }

    /// Asks that the next new participant of the dropout's protocol take their position and
    /// group, recorded in the log with the reason and who asked.
    pub fn request_replacement(
        &self,
        dropout: &str,
        reason: &str,
        by: Option<String>,
        now_ms: u64,
    ) -> Result<(), StoreError> {
        let _folder = self.lock_folder()?;
        let LogRead { mut log, .. } = self.log_held(now_ms)?;
        let refused = |why: String| StoreError::Replacement {
            id: dropout.to_string(),
            why,
        };
        let protocol = log
            .find(dropout)
            .map(|a| a.protocol.clone())
            .ok_or_else(|| refused("they hold no position in the allocation log (a pilot, a given group, or never allocated)".to_string()))?;
        let line = log
            .push(LogEntry::ReplacementRequested(ReplacementRequest {
                participant: dropout.to_string(),
                protocol,
                reason: reason.to_string(),
                time: utc(now_ms),
                by,
            }))
            .map_err(|e| refused(e.to_string()))?;
        self.append_log(&line)
    }
}

/// The first of `found` as an error (none: no error).
pub(super) fn disagreement_error(
    dir: &std::path::Path,
    found: &[Disagreement],
) -> Result<(), StoreError> {
    match found {
        [] => Ok(()),
        [first, rest @ ..] => Err(StoreError::LogDisagrees {
            first: first.message(dir),
            more: rest.len(),
        }),
    }
}

/// How long a reader waits for an append it caught halfway to finish: an append is one write
/// of a few hundred bytes.
const APPEND_WAIT: std::time::Duration = std::time::Duration::from_millis(50);

/// The record's assignment for a logged allocation.
fn assignment(a: &Allocation) -> Assignment {
    match &a.replaces {
        Some(dropout) => Assignment::Replacement {
            position: a.position,
            block_size: a.block_size,
            seed: a.seed,
            replaces: dropout.clone(),
        },
        None => Assignment::Balanced {
            position: a.position,
            block_size: a.block_size,
            seed: a.seed,
        },
    }
}

/// What a repair did.
#[derive(Debug, Clone, PartialEq)]
pub struct RepairReport {
    /// A line for each thing done.
    pub said: Vec<String>,
    /// Whether the log was written.
    pub changed: bool,
}

impl Store {
    /// `rewardlab allocation repair`: under the folder lock, every record read and the log held
    /// against them ([`allocation::repair`]). A damaged log is first kept, byte for byte, under
    /// a name of its own, then replaced whole; an intact one is appended to. Refused, with
    /// nothing written, when a record cannot be read (the position it holds cannot be known) or
    /// the two disagree in a way no rule settles.
    pub fn repair_allocation(
        &self,
        by: Option<String>,
        now_ms: u64,
    ) -> Result<RepairReport, StoreError> {
        let _folder = self.lock_folder()?;
        let mut claims = Vec::new();
        let files = self.record_files();
        for file in &files {
            let record = file.read()?;
            claims.extend(Claim::of(&record));
        }
        let text = match self.folder.read_text(ALLOCATION_LOG, MAX_ALLOCATION_BYTES) {
            Ok(text) => Some(text),
            Err(ReadError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(cause) => {
                return Err(StoreError::BadAllocationLog {
                    path: self.folder.join(ALLOCATION_LOG),
                    why: cause.to_string(),
                });
            }
        };
        let time = utc(now_ms);
        let damaged_name = format!(
            "allocation.damaged-{}.jsonl",
            time.replace([':', '.'], "").replace('-', "")
        );
        let cx = allocation::repair::Context {
            time: &time,
            by,
            records: files.len(),
            damaged_name: &damaged_name,
        };
        let plan = allocation::repair::plan(text.as_deref(), &claims, &cx)
            .map_err(|found| disagreement_error(self.dir(), &found).unwrap_err())?;
        let changed = match &plan.write {
            Write::Nothing => false,
            Write::Append(lines) => {
                self.append_log(lines)?;
                true
            }
            Write::Replace(new) => {
                if let Some(old) = text.as_deref().filter(|t| !t.is_empty()) {
                    self.folder
                        .write_whole(
                            &damaged_name,
                            &format!(".{damaged_name}.tmp"),
                            Existing::Keep,
                            |file| std::io::Write::write_all(file, old.as_bytes()),
                        )
                        .map_err(|e| self.save_error(e))?;
                }
                self.write_new_log(new)?;
                true
            }
        };
        Ok(RepairReport {
            said: plan.said,
            changed,
        })
    }
}
