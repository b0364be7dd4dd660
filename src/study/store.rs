//! Where records live: one JSON file per participant in the sessions folder, `<ID>.json` for the
//! validated and locked ID and nothing else. Saved atomically (a temporary file created
//! exclusively, synced, renamed over the record, the folder synced), locked against a second
//! process, read without following links and checked whole before use, and counted for balanced
//! group assignment under a folder lock. What it guarantees is in `docs/records.md`.

use std::fs::{self, File, TryLockError};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::protocol::{Group, Protocol};
use super::record::{Assignment, Record};
use crate::safe_file::{self, MAX_RECORD_BYTES, ReadError};

/// Longest participant ID accepted.
pub const MAX_ID_LEN: usize = 32;
/// Room the writability probe proves before anyone starts, bytes: a complete record of the
/// default protocol measured 219 KB (one slider move per pair) to 493 KB (forty), and a save
/// needs the old record and the new one side by side.
pub const PROBE_BYTES: usize = 1 << 20;
/// How long a lock is retried before it counts as held (a balanced assignment looks at other
/// participants' locks for an instant).
const LOCK_RETRY: Duration = Duration::from_millis(300);
/// How long to wait for another process's group assignment (which takes milliseconds).
const FOLDER_LOCK_WAIT: Duration = Duration::from_secs(10);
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
    _file: File,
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

/// The sessions folder.
#[derive(Debug, Clone)]
pub struct Store {
    dir: PathBuf,
}

impl Store {
    /// Opens (creating if needed) the folder and proves it writable, with room for a record, by
    /// writing, syncing and removing a probe of [`PROBE_BYTES`], so that a read-only or full
    /// folder is found before the participant starts.
    pub fn open(dir: impl Into<PathBuf>) -> Result<Store, StoreError> {
        let dir = dir.into();
        let not_writable = |cause| StoreError::NotWritable {
            path: dir.clone(),
            cause,
        };
        fs::create_dir_all(&dir).map_err(not_writable)?;
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let probe = dir.join(format!(".write-check-{}-{nanos}", std::process::id()));
        let mut file = safe_file::create_new(&probe).map_err(not_writable)?;
        let written = file
            .write_all(&vec![0u8; PROBE_BYTES])
            .and_then(|()| file.sync_all());
        drop(file);
        let removed = fs::remove_file(&probe);
        written.and(removed).map_err(not_writable)?;
        Ok(Store { dir })
    }

    /// A folder to read records from, without the writability check (analysis only reads).
    pub fn reader(dir: impl Into<PathBuf>) -> Store {
        Store { dir: dir.into() }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The record file of a participant.
    pub fn path(&self, id: &str) -> PathBuf {
        self.dir.join(format!("{id}.json"))
    }

    fn lock_file(&self, name: &str) -> Result<(File, PathBuf), StoreError> {
        let path = self.dir.join(name);
        match safe_file::open_lock_file(&path) {
            Ok(file) => Ok((file, path)),
            Err(ReadError::Io(cause)) => Err(StoreError::NotWritable {
                path: self.dir.clone(),
                cause,
            }),
            Err(cause) => Err(StoreError::BadLockFile { path, cause }),
        }
    }

    /// Locks a participant's record for this process. IDs that differ only in case share one
    /// lock, so two spellings can never be open at once.
    pub fn lock(&self, id: &str) -> Result<Lock, StoreError> {
        validate_id(id)?;
        let scope = Scope::Participant(id.to_string());
        let mut lock = self.acquire(&participant_lock_name(id), scope, LOCK_RETRY, || {
            StoreError::Locked(id.to_string())
        })?;
        lock.name_holder();
        Ok(lock)
    }

    /// Locks the whole folder: held from counting the participants to a new participant's
    /// first save, so that concurrent starts get distinct block positions.
    pub fn lock_folder(&self) -> Result<Lock, StoreError> {
        let busy = || StoreError::Busy(self.dir.clone());
        self.acquire(FOLDER_LOCK, Scope::Folder, FOLDER_LOCK_WAIT, busy)
    }

    /// Takes the lock file `name`, retrying for `wait` while another holds it.
    fn acquire(
        &self,
        name: &str,
        scope: Scope,
        wait: Duration,
        held: impl Fn() -> StoreError,
    ) -> Result<Lock, StoreError> {
        let (file, path) = self.lock_file(name)?;
        let deadline = Instant::now() + wait;
        loop {
            match file.try_lock() {
                Ok(()) => return Ok(Lock { _file: file, scope }),
                Err(TryLockError::WouldBlock) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(5));
                }
                Err(TryLockError::WouldBlock) => return Err(held()),
                Err(TryLockError::Error(cause)) => {
                    return Err(StoreError::NotWritable { path, cause });
                }
            }
        }
    }

    /// The (lower-case) IDs whose lock another process holds right now.
    fn open_participants(&self) -> std::collections::HashSet<String> {
        let Ok(entries) = fs::read_dir(&self.dir) else {
            return Default::default();
        };
        entries
            .filter_map(|e| {
                let name = e.ok()?.file_name().into_string().ok()?;
                let id = name.strip_prefix('.')?.strip_suffix(".lock")?.to_string();
                validate_id(&id).ok()?;
                let file = safe_file::open_regular(&self.dir.join(&name)).ok()?;
                let held = matches!(file.try_lock_shared(), Err(TryLockError::WouldBlock));
                held.then_some(id)
            })
            .collect()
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
        read_record(&self.path(id), Some(id))
    }

    /// An ID in the folder that differs from `id` only in case.
    fn other_spelling(&self, id: &str) -> Option<String> {
        let entries = fs::read_dir(&self.dir).ok()?;
        entries.filter_map(Result::ok).find_map(|e| {
            let name = e.file_name().into_string().ok()?;
            let stem = name.strip_suffix(".json")?;
            (stem != id && stem.eq_ignore_ascii_case(id)).then(|| stem.to_string())
        })
    }

    /// Saves a record so that a crash at any instant leaves the old or the new file whole:
    /// write a temporary file in the same folder (created exclusively, never through a link),
    /// sync it, rename it over the record, sync the folder (so that the rename itself survives a
    /// power cut). The file is `<ID>.json` of the locked ID; a failed save removes its temporary
    /// file and leaves the previous record as it was.
    pub fn save(&self, lock: &Lock, record: &Record) -> Result<(), StoreError> {
        let id = match &lock.scope {
            Scope::Participant(id) => id.as_str(),
            Scope::Folder => {
                validate_id(&record.participant)?;
                record.participant.as_str()
            }
        };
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
        let tmp = self.dir.join(format!(".{id}.json.tmp"));
        // A leftover of a killed save (only this lock's holder writes it): unlink, never follow.
        match fs::remove_file(&tmp) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(err(e)),
            _ => {}
        }
        let json = serde_json::to_vec_pretty(record).map_err(|e| err(e.into()))?;
        if json.len() as u64 >= MAX_RECORD_BYTES {
            // It could never be read back: keep the last record that can.
            return Err(err(io::Error::other(format!(
                "the record would be {} bytes, over the {MAX_RECORD_BYTES} this program reads",
                json.len()
            ))));
        }
        let mut file = safe_file::create_new(&tmp).map_err(err)?;
        let written = file
            .write_all(&json)
            .and_then(|()| file.write_all(b"\n"))
            .and_then(|()| file.sync_all());
        drop(file);
        if let Err(e) = written.and_then(|()| fs::rename(&tmp, &path)) {
            let _ = fs::remove_file(&tmp);
            return Err(err(e));
        }
        File::open(&self.dir)
            .and_then(|d| d.sync_all())
            .map_err(err)?;
        Ok(())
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
        let Ok(entries) = fs::read_dir(&self.dir) else {
            return Vec::new();
        };
        let mut files: Vec<RecordFile> = entries
            .filter_map(|e| {
                let name = e.ok()?.file_name().into_string().ok()?;
                let stem = name.strip_suffix(".json")?;
                (!name.starts_with('.')).then(|| RecordFile {
                    path: self.dir.join(&name),
                    id: stem.to_string(),
                    twin: None,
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

    /// Picks the group of a new participant by block randomisation: the `n`th participant of
    /// this protocol gets entry `n mod B` of block `n / B`, a seeded permutation of B/2 targets
    /// and B/2 controls. Counted: the other records of this protocol that hold an answer or are
    /// open right now (a record left with no answer does not use up a position). Call it
    /// holding [`Store::lock_folder`] until the new record's first save.
    pub fn balanced_group(&self, protocol: &Protocol, except: &str) -> (Group, Assignment) {
        // Locks first, records second: a record read after its lock was seen free is final
        // (its process has gone), so no answer saved in between is missed.
        let open = self.open_participants();
        let position = self
            .records()
            .into_iter()
            .filter_map(|(_, r)| r.ok())
            .filter(|r| {
                let id = r.participant.to_ascii_lowercase();
                r.protocol.name == protocol.file.name
                    && id != except.to_ascii_lowercase()
                    && (answered(r) || open.contains(&id))
            })
            .count();
        let spec = protocol.file.assignment;
        (
            block_group(position, spec.block_size, spec.seed),
            Assignment::Balanced {
                position,
                block_size: spec.block_size,
                seed: spec.seed,
            },
        )
    }
}

/// Whether a record holds at least one answer.
pub fn answered(r: &Record) -> bool {
    r.answers().0 > 0
}

/// Entry `position mod block_size` of block `position / block_size`.
pub fn block_group(position: usize, block_size: usize, seed: u64) -> Group {
    let block = (position / block_size) as u64;
    let mut order: Vec<Group> = Group::ALL
        .iter()
        .flat_map(|&g| std::iter::repeat_n(g, block_size / Group::ALL.len()))
        .collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed.wrapping_add(block)));
    order[position % block_size]
}

mod error;
mod read;
mod takeover;

pub use takeover::TAKE_OVER_WAIT;

pub use error::{StoreError, validate_id};
use read::read_record;
pub use read::{RecordFile, read_file};

#[cfg(test)]
mod tests;
