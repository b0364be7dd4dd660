//! What can go wrong with the sessions folder or a record, and the participant ID rule.

use std::io;
use std::path::PathBuf;

use crate::safe_file::ReadError;
use crate::study::check::RecordError;

/// What went wrong with the sessions folder or a record.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The participant ID is not acceptable.
    #[error(
        "participant ID {} is not allowed: use 1 to 32 letters, digits, '-' or '_', not starting with '-' (no spaces, dots or slashes)",
        crate::text::quoted(.0)
    )]
    BadId(String),
    /// The folder cannot be created or written.
    #[error(
        "the sessions folder {path} cannot be written ({cause}); check that it exists, that this user may write to it and that the disk has room, or choose another with --sessions"
    )]
    NotWritable {
        /// The folder.
        path: PathBuf,
        /// Why.
        cause: io::Error,
    },
    /// The sessions folder is a link, or not a folder.
    #[error(
        "the sessions folder {path} cannot be used: {}; give the folder itself with --sessions",
        .cause.fact()
    )]
    BadFolder {
        /// The folder.
        path: PathBuf,
        /// Why.
        cause: ReadError,
    },
    /// This session's lock file was removed or replaced while it was held.
    #[error(
        "the lock file {path} was removed or replaced while this session held it, so another rewardlab may be writing the same record; this session saves nothing more (what it saved before is in the record)"
    )]
    LockLost {
        /// The lock file.
        path: PathBuf,
    },
    /// Another process has this participant open.
    #[error(
        "participant {0} is open in another rewardlab right now; close that one first (two at once would corrupt the record)"
    )]
    Locked(String),
    /// A lock file is a link (symbolic or hard), a folder, a FIFO or a device.
    #[error(
        "the lock file {path} cannot be used: {}; rewardlab makes its lock files as plain files of their own, so this one was made otherwise: remove it and run again",
        .cause.fact()
    )]
    BadLockFile {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: ReadError,
    },
    /// Another process kept the folder lock too long.
    #[error(
        "another rewardlab has held the sessions folder {0} for over 10 s while allocating a group; try again, or look for a stopped rewardlab"
    )]
    Busy(PathBuf),
    /// The allocation log cannot be read or fails its check.
    #[error(
        "the allocation log {path} is refused: {why}; it is the study's randomisation record and no position is given out from it: restore it and the records from one backup, or run `rewardlab allocation repair {}` (docs/allocation.md)",
        crate::text::printable(&.path.parent().unwrap_or(std::path::Path::new(".")).display().to_string())
    )]
    BadAllocationLog {
        /// The log.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// The records and the allocation log disagree (the first way, and how many more).
    #[error("{first}{}", if *.more > 0 { format!(" (and {} more: `rewardlab status` lists them)", .more) } else { String::new() })]
    LogDisagrees {
        /// The first disagreement, in one line.
        first: String,
        /// How many more there are.
        more: usize,
    },
    /// A record's marks and the audit log disagree (one line naming both).
    #[error("{0}")]
    MarkDisagrees(String),
    /// A replacement cannot be asked for.
    #[error("participant {id} cannot be replaced: {why}")]
    Replacement {
        /// The dropout.
        id: String,
        /// Why not.
        why: String,
    },
    /// A participant with no record to mark.
    #[error(
        "participant {0} has no record in this folder; check the ID and the folder (--sessions)"
    )]
    NoRecord(String),
    /// A mark that cannot be made.
    #[error("participant {id} cannot be marked {kind}: {why}")]
    CannotMark {
        /// The participant.
        id: String,
        /// `withdrawn` or `excluded`.
        kind: &'static str,
        /// Why not.
        why: String,
    },
    /// A record could not be read or parsed.
    #[error("cannot read the record {path}: {message}; it is left untouched")]
    Unreadable {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// A record that fails its check.
    #[error("the record {path} is refused: {cause}; it is left untouched")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: RecordError,
    },
    /// A record whose participant is not its file's name (a copy, or an edit).
    #[error(
        "the record {path} belongs to participant {}, not to its file's name; it is left untouched (restore the original file name, or move it out of the folder)",
        crate::text::quoted(.inside)
    )]
    WrongParticipant {
        /// The file.
        path: PathBuf,
        /// The participant inside.
        inside: String,
    },
    /// Two records of one participant (IDs that differ only in case count as one).
    #[error(
        "participant {id:?} has two records, {path} and {other}; keep the right one and move the other out of the folder"
    )]
    Duplicate {
        /// The participant.
        id: String,
        /// This file.
        path: PathBuf,
        /// The other file.
        other: PathBuf,
    },
    /// Another spelling of an ID already in the folder.
    #[error(
        "participant ID {id:?} is taken as {existing:?} (IDs that differ only in upper and lower case are the same participant); type {existing:?} to resume that session"
    )]
    OtherSpelling {
        /// The ID typed.
        id: String,
        /// The one in the folder.
        existing: String,
    },
    /// Saving failed.
    #[error("could not save {path}: {cause}")]
    Save {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: io::Error,
    },
}

/// Checks a participant ID: letters, digits, `-`, `_`, at most [`crate::study::id::MAX_ID_LEN`], not starting with
/// `-` (it would read as an option).
pub fn validate_id(id: &str) -> Result<(), StoreError> {
    if crate::study::id::is_id(id) {
        Ok(())
    } else {
        Err(StoreError::BadId(id.to_string()))
    }
}
