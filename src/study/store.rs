//! Where records live: one JSON file per participant in the sessions folder, `<ID>.json` for the
//! validated and locked ID and nothing else. Saved atomically (a temporary file created
//! exclusively, synced, renamed over the record, the folder synced), locked against a second
//! process, read without following links and checked whole before use, and counted for balanced
//! group assignment under a folder lock. What it guarantees is in `docs/records.md`.

use std::fs::{File, TryLockError};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::record::Record;
use crate::folder::{Existing, Folder};
use crate::safe_file::{MAX_RECORD_BYTES, ReadError};

pub use super::id::MAX_ID_LEN;
/// Room the writability probe proves before anyone starts, bytes: a complete record of the
/// default protocol measured 219 KB (one slider move per pair) to 493 KB (forty), and a save
/// needs the old record and the new one side by side.
pub const PROBE_BYTES: usize = 1 << 20;
/// How long a lock is retried before it counts as held (a balanced assignment looks at other
/// participants' locks for an instant).
const LOCK_RETRY: Duration = Duration::from_millis(300);
/// How long to wait for another process's group assignment (which takes milliseconds).
const FOLDER_LOCK_WAIT: Duration = Duration::from_secs(10);
/// A file of this name in the sessions folder makes every sitting there a pilot's.
pub const PILOT_MARK: &str = "PILOT";
/// The folder lock's file name (a dot inside: no participant's lock can have it).
const FOLDER_LOCK: &str = ".rewardlab.folder.lock";

/// What a lock holds.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Scope {
    /// One participant's record.
    Participant(String),
    /// The whole folder (group assignment; a simulation writing its own folder).
    Folder,
}

/// A held lock; released when dropped (or when the process dies).
#[derive(Debug)]
pub struct Lock {
    file: File,
    /// The lock file's name in the folder, checked before every save to be this very file.
    name: String,
    scope: Scope,
}

impl Lock {
    /// The participant whose record this lock holds, if it is a participant's lock.
    pub fn participant(&self) -> Option<&str> {
        match &self.scope {
            Scope::Participant(id) => Some(id),
            Scope::Folder => None,
        }
    }
}

/// The lock file of a participant's record: IDs that differ only in case share it.
fn participant_lock_name(id: &str) -> String {
    format!(".{}.lock", id.to_ascii_lowercase())
}

/// The sessions folder, opened once: every later open, save and listing goes through its
/// handle, so the folder moved away (and a link put at its name) changes nothing.
#[derive(Debug, Clone)]
pub struct Store {
    folder: Folder,
}

impl Store {
    /// Opens (creating if needed) the folder and proves it writable, with room for a record, by
    /// writing, syncing and removing a probe of [`PROBE_BYTES`], so that a read-only or full
    /// folder is found before the participant starts. A folder that is a symbolic link is
    /// refused: the folder itself must be named.
    pub fn open(dir: impl Into<PathBuf>) -> Result<Store, StoreError> {
        let dir = dir.into();
        let not_writable = |cause| StoreError::NotWritable {
            path: dir.clone(),
            cause,
        };
        let folder = Folder::create(&dir).map_err(|cause| match cause {
            ReadError::Io(cause) => not_writable(cause),
            cause => StoreError::BadFolder {
                path: dir.clone(),
                cause,
            },
        })?;
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let probe = format!(".write-check-{}-{nanos}", std::process::id());
        let mut file = folder.create_new(&probe).map_err(not_writable)?;
        let written = file
            .write_all(&vec![0u8; PROBE_BYTES])
            .and_then(|()| file.sync_all());
        drop(file);
        let removed = folder.remove(&probe);
        written.and(removed).map_err(not_writable)?;
        Ok(Store { folder })
    }

    /// A folder to read records from, without the writability check (analysis only reads).
    pub fn reader(dir: impl Into<PathBuf>) -> Result<Store, StoreError> {
        let dir = dir.into();
        let folder = Folder::open(&dir).map_err(|cause| StoreError::BadFolder {
            path: dir.clone(),
            cause,
        })?;
        Ok(Store { folder })
    }

    /// The records of a folder already opened, without the writability check.
    pub fn from_folder(folder: Folder) -> Store {
        Store { folder }
    }

    /// The folder's path as given (for messages).
    pub fn dir(&self) -> &Path {
        self.folder.path()
    }

    /// The record file of a participant (for messages: files are reached through the folder's
    /// handle).
    pub fn path(&self, id: &str) -> PathBuf {
        self.folder.join(&record_name(id))
    }

    /// Whether the folder says its sittings are pilots: a file named [`PILOT_MARK`] in it.
    pub fn pilot_folder(&self) -> bool {
        self.folder.contains(PILOT_MARK)
    }

    /// Whether the folder holds a record file of this participant.
    pub fn has_record(&self, id: &str) -> bool {
        self.folder.contains(&record_name(id))
    }

    fn lock_file(&self, name: &str) -> Result<File, StoreError> {
        match self.folder.open_lock(name) {
            Ok(file) => Ok(file),
            Err(ReadError::Io(cause))
                if cause.raw_os_error() != Some(rustix::io::Errno::ISDIR.raw_os_error()) =>
            {
                Err(StoreError::NotWritable {
                    path: self.dir().to_path_buf(),
                    cause,
                })
            }
            Err(ReadError::Io(_)) => Err(StoreError::BadLockFile {
                path: self.folder.join(name),
                cause: ReadError::NotRegular("a folder"),
            }),
            Err(cause) => Err(StoreError::BadLockFile {
                path: self.folder.join(name),
                cause,
            }),
        }
    }

    /// Locks a participant's record for this process. IDs that differ only in case share one
    /// lock, so two spellings can never be open at once.
    pub fn lock(&self, id: &str) -> Result<Lock, StoreError> {
        validate_id(id)?;
        let scope = Scope::Participant(id.to_string());
        self.acquire(&participant_lock_name(id), scope, LOCK_RETRY, || {
            StoreError::Locked(id.to_string())
        })
    }

    /// Locks the whole folder: held from counting the participants to a new participant's
    /// first save, so that concurrent starts get distinct block positions.
    pub fn lock_folder(&self) -> Result<Lock, StoreError> {
        let busy = || StoreError::Busy(self.dir().to_path_buf());
        self.acquire(FOLDER_LOCK, Scope::Folder, FOLDER_LOCK_WAIT, busy)
    }

    /// Takes the lock file `name`, retrying for `wait` while another holds it. A lock is only
    /// held once the name is seen, after locking, to be the very file locked: a lock file
    /// removed (or replaced) between the open and the lock is opened again.
    fn acquire(
        &self,
        name: &str,
        scope: Scope,
        wait: Duration,
        held: impl Fn() -> StoreError,
    ) -> Result<Lock, StoreError> {
        let deadline = Instant::now() + wait;
        let mut file = self.lock_file(name)?;
        loop {
            match file.try_lock() {
                Ok(()) if self.folder.names_file(name, &file) => {
                    return Ok(Lock {
                        file,
                        name: name.to_string(),
                        scope,
                    });
                }
                // Removed or replaced in between: the name is someone else's file now.
                Ok(()) => file = self.lock_file(name)?,
                Err(TryLockError::WouldBlock) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(5));
                }
                Err(TryLockError::WouldBlock) => return Err(held()),
                Err(TryLockError::Error(cause)) => {
                    return Err(StoreError::NotWritable {
                        path: self.folder.join(name),
                        cause,
                    });
                }
            }
        }
    }

    /// Whether `lock` still locks the file at its name: a lock file removed or replaced means
    /// another process may now hold the record.
    fn check_held(&self, lock: &Lock) -> Result<(), StoreError> {
        if self.folder.names_file(&lock.name, &lock.file) {
            Ok(())
        } else {
            Err(StoreError::LockLost {
                path: self.folder.join(&lock.name),
            })
        }
    }

    /// The names in the folder (none when it cannot be listed).
    fn names(&self) -> Vec<String> {
        self.folder.names().unwrap_or_default()
    }

    /// The participant's record, if there is one: read without following a link, refused when
    /// it names another participant, is another spelling of this ID, or fails its check.
    pub fn load(&self, id: &str) -> Result<Option<Record>, StoreError> {
        validate_id(id)?;
        if let Some(existing) = self.other_spelling(id) {
            return Err(StoreError::OtherSpelling {
                id: id.to_string(),
                existing,
            });
        }
        read_record(&self.folder, &record_name(id), Some(id))
    }

    /// An ID in the folder that differs from `id` only in case.
    fn other_spelling(&self, id: &str) -> Option<String> {
        self.names().into_iter().find_map(|name| {
            let stem = name.strip_suffix(".json")?;
            (stem != id && stem.eq_ignore_ascii_case(id)).then(|| stem.to_string())
        })
    }

    /// Saves a record so that a crash at any instant leaves the old or the new file whole:
    /// write a temporary file in the same folder (created exclusively, never through a link),
    /// sync it, rename it over the record, sync the folder (so that the rename itself survives a
    /// power cut). The file is `<ID>.json` of the locked ID, and only while the lock file at its
    /// name is still the one locked; a failed save removes its temporary file and leaves the
    /// previous record as it was.
    pub fn save(&self, lock: &Lock, record: &Record) -> Result<(), StoreError> {
        let id = match &lock.scope {
            Scope::Participant(id) => id.as_str(),
            Scope::Folder => {
                validate_id(&record.participant)?;
                record.participant.as_str()
            }
        };
        self.check_held(lock)?;
        let path = self.path(id);
        let err = |cause| StoreError::Save {
            path: path.clone(),
            cause,
        };
        if record.participant != id {
            return Err(err(io::Error::other(format!(
                "the record is participant {:?}'s, not {id:?}'s",
                record.participant
            ))));
        }
        let json = serde_json::to_vec_pretty(record).map_err(|e| err(e.into()))?;
        if json.len() as u64 >= MAX_RECORD_BYTES {
            // It could never be read back: keep the last record that can.
            return Err(err(io::Error::other(format!(
                "the record would be {} bytes, over the {MAX_RECORD_BYTES} this program reads",
                json.len()
            ))));
        }
        // The temporary file: only this lock's holder writes it.
        let tmp = format!(".{id}.json.tmp");
        self.folder
            .write_whole(&record_name(id), &tmp, Existing::Replace, |file| {
                file.write_all(&json)?;
                file.write_all(b"\n")
            })
            .map_err(|e| match e {
                ReadError::Io(cause) => err(cause),
                other => err(io::Error::other(other.to_string())),
            })
    }

    /// Every record file of the folder, read and checked, in name order. Links, FIFOs and
    /// devices are refused, and so are two records of one participant (both named).
    pub fn records(&self) -> Vec<(PathBuf, Result<Record, StoreError>)> {
        self.record_files()
            .into_iter()
            .map(|f| {
                let r = f.read();
                (f.path, r)
            })
            .collect()
    }

    /// The record files of the folder, in name order, not yet read: a caller that reads them
    /// one at a time holds one record at a time. Two files of one participant (names equal but
    /// for case) are marked so that reading either gives [`StoreError::Duplicate`].
    pub fn record_files(&self) -> Vec<RecordFile> {
        let mut files: Vec<RecordFile> = self
            .names()
            .into_iter()
            .filter_map(|name| {
                let stem = name.strip_suffix(".json")?;
                (!name.starts_with('.')).then(|| RecordFile {
                    path: self.folder.join(&name),
                    id: stem.to_string(),
                    twin: None,
                    folder: self.folder.clone(),
                    name: name.clone(),
                })
            })
            .collect();
        files.sort_by(|a, b| a.path.cmp(&b.path));
        let mut by_id: std::collections::HashMap<String, Vec<usize>> = Default::default();
        for (i, f) in files.iter().enumerate() {
            by_id.entry(f.id.to_ascii_lowercase()).or_default().push(i);
        }
        for same in by_id.into_values().filter(|v| v.len() > 1) {
            for (n, &i) in same.iter().enumerate() {
                files[i].twin = Some(files[same[(n + 1) % same.len()]].path.clone());
            }
        }
        files
    }
}

pub(crate) use super::id::record_name;

mod allocation;
mod audit;
mod error;
mod live;
mod marks;
mod opened;
mod read;
mod takeover;

pub use allocation::{LogRead, RepairReport};
pub use audit::{AuditCheck, AuditError};
pub use takeover::TAKE_OVER_WAIT;

pub use error::{StoreError, validate_id};
use read::read_record;
pub use read::{RecordFile, folded_ids, read_file};

#[cfg(test)]
mod tests;
