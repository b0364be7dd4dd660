//! Files from outside, opened safely: regular files only (never a FIFO or a device, which would
//! block or never end), the last path component never followed when it is a symbolic link, and
//! every read bounded in size. New files are created exclusively, so that a link planted at the
//! name cannot redirect a write. Files inside a folder opened once are reached through
//! [`crate::folder::Folder`], which uses the same opening rules. See `docs/records.md`.

use std::fs::File;
use std::io::{self, Read};
use std::os::fd::BorrowedFd;
use std::path::Path;

use rustix::fs::{FileType, Mode, OFlags};

/// Largest session record read (and written), bytes. A complete record of the default protocol
/// measured 219–493 KB and cannot pass about 11 MB (histories are bounded); the rest is room
/// for protocols with many more pairs.
pub const MAX_RECORD_BYTES: u64 = 256 << 20;
/// Largest protocol, key script or calibration file read, bytes.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// Why a file could not be read (or, for the names a program writes, used).
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The name is a symbolic link, which is never followed.
    #[error("it is a symbolic link, which rewardlab never follows; give the file itself")]
    Link,
    /// Not a regular file.
    #[error("it is {0}, not a regular file")]
    NotRegular(&'static str),
    /// Not a folder, where a folder is needed.
    #[error("it is {0}, not a folder")]
    NotAFolder(&'static str),
    /// A file with more than one name, where the program needs one that is only its own.
    #[error(
        "it has {0} names (hard links), so it is also another file; remove this name (no rewardlab makes such a file)"
    )]
    HardLinked(u64),
    /// Something has the name, and what the program writes there is never overwritten.
    #[error("a file of that name exists, and it is never overwritten")]
    Exists,
    /// Larger than the limit.
    #[error("it is larger than {limit} bytes, more than any such file needs")]
    TooLarge {
        /// The limit, bytes.
        limit: u64,
    },
    /// Not UTF-8 text.
    #[error("it is not UTF-8 text (byte {0})")]
    NotUtf8(usize),
    /// The system refused.
    #[error(transparent)]
    Io(#[from] io::Error),
}

impl ReadError {
    /// What is wrong, without what to do about it: for a message about a name the program
    /// makes itself (a lock file) or a folder, whose advice is not a file's.
    pub fn fact(&self) -> String {
        match self {
            ReadError::Link => "it is a symbolic link, which rewardlab never follows".into(),
            ReadError::HardLinked(n) => format!("it has {n} names (hard links)"),
            other => other.to_string(),
        }
    }

    /// Whether the file does not exist.
    pub fn is_not_found(&self) -> bool {
        matches!(self, ReadError::Io(e) if e.kind() == io::ErrorKind::NotFound)
    }
}

impl From<rustix::io::Errno> for ReadError {
    fn from(e: rustix::io::Errno) -> ReadError {
        if e == rustix::io::Errno::LOOP {
            ReadError::Link
        } else {
            ReadError::Io(e.into())
        }
    }
}

/// What a file type is called in a message.
pub(crate) fn kind_name(t: FileType) -> &'static str {
    match t {
        FileType::Fifo => "a FIFO (named pipe)",
        FileType::CharacterDevice | FileType::BlockDevice => "a device",
        FileType::Socket => "a socket",
        FileType::Directory => "a folder",
        FileType::Symlink => "a symbolic link",
        FileType::RegularFile => "a file",
        _ => "not a file",
    }
}

/// Opens `path` relative to `dir` with `flags`, never following a link at its last component
/// and never leaking the descriptor into a child.
pub(crate) fn open_at(
    dir: BorrowedFd<'_>,
    path: &Path,
    flags: OFlags,
    mode: u32,
) -> Result<File, ReadError> {
    let flags = flags | OFlags::NOFOLLOW | OFlags::CLOEXEC;
    Ok(File::from(rustix::fs::openat(
        dir,
        path,
        flags,
        Mode::from_raw_mode(mode),
    )?))
}

/// Keeps `file` only if it is a regular file, and with `single`, one with one name only.
pub(crate) fn regular(file: File, single: bool) -> Result<File, ReadError> {
    let stat = rustix::fs::fstat(&file)?;
    let kind = FileType::from_raw_mode(stat.st_mode);
    if kind != FileType::RegularFile {
        return Err(ReadError::NotRegular(kind_name(kind)));
    }
    if single && stat.st_nlink > 1 {
        return Err(ReadError::HardLinked(stat.st_nlink as u64));
    }
    Ok(file)
}

/// Reads all of `file`, refusing more than `limit` bytes. A file whose length already says it
/// is too large is refused before a byte is read (a 300 MB record costs one `fstat`, not 256 MB
/// of memory); one that grows while it is read is still cut at the limit.
pub(crate) fn read_limited(file: File, limit: u64) -> Result<Vec<u8>, ReadError> {
    if rustix::fs::fstat(&file)?.st_size as u64 > limit {
        return Err(ReadError::TooLarge { limit });
    }
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { limit });
    }
    Ok(bytes)
}

/// UTF-8 text, or the byte where it stops being UTF-8. A byte-order mark at the start (which
/// Windows editors write) is dropped: it is no part of any protocol, key script or list.
pub(crate) fn utf8(bytes: Vec<u8>) -> Result<String, ReadError> {
    let mut text =
        String::from_utf8(bytes).map_err(|e| ReadError::NotUtf8(e.utf8_error().valid_up_to()))?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// The flags of a read that never blocks on a FIFO (it is then refused by its type).
pub(crate) const READ: OFlags = OFlags::RDONLY.union(OFlags::NONBLOCK);
/// The flags of a new file, created exclusively.
pub(crate) const CREATE_NEW: OFlags = OFlags::WRONLY.union(OFlags::CREATE).union(OFlags::EXCL);
/// Mode of every file created: read and write for all, less the umask (a study's `2770` folder
/// and its `umask 007` decide who reads records).
pub(crate) const NEW_FILE_MODE: u32 = 0o666;

/// Opens an existing regular file for reading, without following a link and without blocking
/// on a FIFO (opened non-blocking, then refused by its type).
pub fn open_regular(path: &Path) -> Result<File, ReadError> {
    regular(open_at(rustix::fs::CWD, path, READ, 0)?, false)
}

/// Reads a whole regular file of at most `limit` bytes.
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    read_limited(open_regular(path)?, limit)
}

/// Reads a whole regular file of at most `limit` bytes as UTF-8 text.
pub fn read_text(path: &Path, limit: u64) -> Result<String, ReadError> {
    utf8(read_bytes(path, limit)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_fifos_and_large_files_are_refused_and_a_file_is_read() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a.json");
        std::fs::write(&file, "{}").unwrap();
        assert_eq!(read_text(&file, 10).unwrap(), "{}");
        std::fs::write(&file, "\u{feff}Enter Enter").unwrap();
        assert_eq!(
            read_text(&file, 20).unwrap(),
            "Enter Enter",
            "a BOM is dropped"
        );
        assert!(matches!(
            read_text(&file, 1),
            Err(ReadError::TooLarge { limit: 1 })
        ));
        #[cfg(unix)]
        {
            let link = dir.path().join("b.json");
            std::os::unix::fs::symlink(&file, &link).unwrap();
            assert!(matches!(read_text(&link, 10), Err(ReadError::Link)));
            assert!(matches!(
                read_text(Path::new("/dev/zero"), 10),
                Err(ReadError::NotRegular("a device"))
            ));
        }
        assert!(matches!(
            read_text(dir.path(), 10),
            Err(ReadError::NotRegular("a folder")) | Err(ReadError::Io(_))
        ));
        assert!(
            read_text(&dir.path().join("none"), 10)
                .unwrap_err()
                .is_not_found()
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_is_refused_without_blocking() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("p.json");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        assert!(matches!(
            read_text(&fifo, 10),
            Err(ReadError::NotRegular("a FIFO (named pipe)"))
        ));
    }
}
