//! Where records live: one JSON file per participant in the sessions folder, saved atomically
//! (temporary file, sync, rename, sync the folder), locked against a second process, checked for
//! writability before anyone starts, and counted for balanced group assignment.

use std::fs::{self, File, TryLockError};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::protocol::{Group, Protocol};
use super::record::{Assignment, Record};

/// Longest participant ID accepted.
pub const MAX_ID_LEN: usize = 32;

/// What went wrong with the sessions folder or a record.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The participant ID is not acceptable.
    #[error(
        "participant ID {0:?} is not allowed: use 1 to 32 letters, digits, '-' or '_' (no spaces, dots or slashes)"
    )]
    BadId(String),
    /// The folder cannot be created or written.
    #[error(
        "the sessions folder {path} cannot be written ({source}); check that it exists and that this user may write to it, or choose another with --sessions"
    )]
    NotWritable {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// Another process has this participant open.
    #[error(
        "participant {0} is open in another rewardlab right now; close that one first (two at once would corrupt the record)"
    )]
    Locked(String),
    /// A record could not be read or parsed.
    #[error("cannot read the record {path}: {message}; it is left untouched")]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// Saving failed.
    #[error("could not save {path}: {source}")]
    Save {
        /// The file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
}

/// Checks a participant ID: letters, digits, `-`, `_`, at most [`MAX_ID_LEN`].
pub fn validate_id(id: &str) -> Result<(), StoreError> {
    let ok = !id.is_empty()
        && id.len() <= MAX_ID_LEN
        && id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if ok {
        Ok(())
    } else {
        Err(StoreError::BadId(id.to_string()))
    }
}

/// A held lock on one participant's record; released when dropped (or the process dies).
#[derive(Debug)]
pub struct Lock {
    _file: File,
}

/// The sessions folder.
#[derive(Debug, Clone)]
pub struct Store {
    dir: PathBuf,
}

impl Store {
    /// Opens (creating if needed) the folder and proves it writable by writing, syncing and
    /// removing a probe file, so that a read-only folder is found before the participant starts.
    pub fn open(dir: impl Into<PathBuf>) -> Result<Store, StoreError> {
        let dir = dir.into();
        let not_writable = |source| StoreError::NotWritable {
            path: dir.clone(),
            source,
        };
        fs::create_dir_all(&dir).map_err(not_writable)?;
        let probe = dir.join(format!(".write-check-{}", std::process::id()));
        let written = File::create(&probe).and_then(|mut f| {
            f.write_all(b"rewardlab")?;
            f.sync_all()
        });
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

    /// Locks a participant's record for this process.
    pub fn lock(&self, id: &str) -> Result<Lock, StoreError> {
        validate_id(id)?;
        let path = self.dir.join(format!(".{id}.lock"));
        let file = File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .map_err(|source| StoreError::NotWritable {
                path: self.dir.clone(),
                source,
            })?;
        match file.try_lock() {
            Ok(()) => Ok(Lock { _file: file }),
            Err(TryLockError::WouldBlock) => Err(StoreError::Locked(id.to_string())),
            Err(TryLockError::Error(source)) => Err(StoreError::NotWritable {
                path: path.clone(),
                source,
            }),
        }
    }

    /// The participant's record, if there is one.
    pub fn load(&self, id: &str) -> Result<Option<Record>, StoreError> {
        validate_id(id)?;
        let path = self.path(id);
        match fs::read_to_string(&path) {
            Ok(text) => parse_record(&path, &text).map(Some),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(StoreError::Unreadable {
                path,
                message: e.to_string(),
            }),
        }
    }

    /// Saves a record so that a crash at any instant leaves the old or the new file whole:
    /// write a temporary file in the same folder, sync it, rename it over the record, sync the
    /// folder (so that the rename itself survives a power cut).
    pub fn save(&self, record: &Record) -> Result<(), StoreError> {
        let path = self.path(&record.participant);
        let tmp = self.dir.join(format!(".{}.json.tmp", record.participant));
        let err = |source| StoreError::Save {
            path: path.clone(),
            source,
        };
        let json = serde_json::to_vec_pretty(record).map_err(|e| err(e.into()))?;
        let mut file = File::create(&tmp).map_err(err)?;
        file.write_all(&json).map_err(err)?;
        file.write_all(b"\n").map_err(err)?;
        file.sync_all().map_err(err)?;
        drop(file);
        fs::rename(&tmp, &path).map_err(err)?;
        File::open(&self.dir)
            .and_then(|d| d.sync_all())
            .map_err(err)?;
        Ok(())
    }

    /// Every record file of the folder, read, in name order.
    pub fn records(&self) -> Vec<(PathBuf, Result<Record, StoreError>)> {
        let Ok(entries) = fs::read_dir(&self.dir) else {
            return Vec::new();
        };
        let mut paths: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
                name.ends_with(".json") && !name.starts_with('.')
            })
            .collect();
        paths.sort();
        paths
            .into_iter()
            .map(|p| {
                let r = fs::read_to_string(&p)
                    .map_err(|e| StoreError::Unreadable {
                        path: p.clone(),
                        message: e.to_string(),
                    })
                    .and_then(|t| parse_record(&p, &t));
                (p, r)
            })
            .collect()
    }

    /// Picks the group of the next participant by block randomisation: the `n`th participant of
    /// this protocol (counting the readable records already here) gets entry `n mod B` of block
    /// `n / B`, a seeded permutation of B/2 targets and B/2 controls.
    pub fn balanced_group(&self, protocol: &Protocol) -> (Group, Assignment) {
        let position = self
            .records()
            .into_iter()
            .filter(|(_, r)| {
                r.as_ref()
                    .is_ok_and(|r| r.protocol.name == protocol.file.name)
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

fn parse_record(path: &Path, text: &str) -> Result<Record, StoreError> {
    let mut json = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut json).map_err(|e| StoreError::Unreadable {
        path: path.to_path_buf(),
        message: format!("field `{}`: {}", e.path(), e.inner()),
    })
}
