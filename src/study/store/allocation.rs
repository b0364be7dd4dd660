//! The allocation log in the sessions folder: read and appended under the folder lock with the
//! records' atomic, link-refusing save, built once from the records of a folder that has none.
//! The rules are `study::allocation`'s; what they promise is in `docs/allocation.md`.

use super::{Store, StoreError};
use crate::folder::Existing;
use crate::safe_file::ReadError;
use crate::study::allocation::{
    self, ALLOCATION_LOG, Allocation, Log, LogEntry, MAX_ALLOCATION_BYTES, ReplacementRequest,
};
use crate::study::audit::utc;
use crate::study::protocol::{Group, Protocol};
use crate::study::record::Assignment;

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
    /// is an error naming the line: it is the study's randomisation record, never rewritten.
    pub fn allocation_log(&self) -> Result<Option<Log>, StoreError> {
        let path = self.folder.join(ALLOCATION_LOG);
        match self.folder.read_text(ALLOCATION_LOG, MAX_ALLOCATION_BYTES) {
            Ok(text) => Log::parse(&text)
                .map(Some)
                .map_err(|e| StoreError::BadAllocationLog {
                    path,
                    why: e.to_string(),
                }),
            Err(ReadError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(cause) => Err(StoreError::BadAllocationLog {
                path,
                why: cause.to_string(),
            }),
        }
    }

    /// The log, built from the folder's records (once, under the folder lock) when it has none:
    /// the one time a start reads every record.
    pub fn ensure_allocation_log(&self, now_ms: u64) -> Result<LogRead, StoreError> {
        // Read without the lock where there is nothing to build: a log is only ever replaced
        // whole, and a new folder gets no lock file until its first allocation.
        if let Some(log) = self.allocation_log()? {
            return Ok(LogRead {
                log,
                rebuilt_from: None,
            });
        }
        if self.record_files().is_empty() {
            return Ok(LogRead {
                log: Log::default(),
                rebuilt_from: None,
            });
        }
        let _folder = self.lock_folder()?;
        self.log_held(now_ms)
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
        let log = allocation::rebuild(&records, &utc(now_ms));
        if log.allocations().next().is_none() {
            // Records that hold no position (given groups, consent not yet agreed to): nothing
            // to rebuild. The log is begun empty, so that no later start reads every record
            // again, and its first line will be its first allocation.
            let empty = Log::default();
            self.write_log(&empty)?;
            return Ok(LogRead {
                log: empty,
                rebuilt_from: None,
            });
        }
        self.write_log(&log)?;
        Ok(LogRead {
            log,
            rebuilt_from: Some(records.len()),
        })
    }

    fn write_log(&self, log: &Log) -> Result<(), StoreError> {
        let path = self.folder.join(ALLOCATION_LOG);
        let text = allocation::text(log);
        self.folder
            .write_whole(
                ALLOCATION_LOG,
                ".allocation.jsonl.tmp",
                Existing::Replace,
                |file| std::io::Write::write_all(file, text.as_bytes()),
            )
            .map_err(|e| StoreError::Save {
                path,
                cause: match e {
                    ReadError::Io(cause) => cause,
                    other => std::io::Error::other(other.to_string()),
                },
            })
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
        let a = log.next(protocol, id, utc(now_ms), by);
        let result = (a.group, assignment(&a));
        log.push(LogEntry::Allocated(a))
            .map_err(|why| StoreError::BadAllocationLog {
                path: self.folder.join(ALLOCATION_LOG),
                why,
            })?;
        self.write_log(&log)?;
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
        let refused = |why| StoreError::Replacement {
            id: dropout.to_string(),
            why,
        };
        let protocol = log
            .find(dropout)
            .map(|a| a.protocol.clone())
            .ok_or_else(|| refused("they hold no position in the allocation log (a pilot, a given group, or never allocated)".to_string()))?;
        log.push(LogEntry::ReplacementRequested(ReplacementRequest {
            participant: dropout.to_string(),
            protocol,
            reason: reason.to_string(),
            time: utc(now_ms),
            by,
        }))
        .map_err(refused)?;
        self.write_log(&log)
    }
}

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
