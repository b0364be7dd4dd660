//! Files from outside, opened safely: regular files only (never a FIFO or a device, which would
//! block or never end), the last path component never followed when it is a symbolic link, and
//! every read bounded in size. New files are created exclusively, so that a link planted at the
//! name cannot redirect a write. See `docs/records.md`.

use std::fs::{File, OpenOptions};
use std::io::{self, Read};
use std::path::Path;

/// Largest session record read (and written), bytes. A complete record of the default protocol
/// measured 219–493 KB and cannot pass about 11 MB (histories are bounded); the rest is room
/// for protocols with many more pairs.
pub const MAX_RECORD_BYTES: u64 = 256 << 20;
/// Largest protocol, key script or calibration file read, bytes.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// Why a file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The name is a symbolic link, which is never followed.
    #[error("it is a symbolic link, which rewardlab never follows; give the file itself")]
    Link,
    /// Not a regular file.
    #[error("it is {0}, not a regular file")]
    NotRegular(&'static str),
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
    /// Whether the file does not exist.
    pub fn is_not_found(&self) -> bool {
        matches!(self, ReadError::Io(e) if e.kind() == io::ErrorKind::NotFound)
    }
}

#[cfg(unix)]
fn no_follow(o: &mut OpenOptions, nonblock: bool) {
    use std::os::unix::fs::OpenOptionsExt;
    let flags = libc::O_NOFOLLOW | libc::O_CLOEXEC | if nonblock { libc::O_NONBLOCK } else { 0 };
    o.custom_flags(flags);
}

#[cfg(not(unix))]
fn no_follow(_: &mut OpenOptions, _: bool) {}

/// ELOOP: what `O_NOFOLLOW` answers for a link.
fn is_link_error(e: &io::Error) -> bool {
    #[cfg(unix)]
    {
        e.raw_os_error() == Some(libc::ELOOP)
    }
    #[cfg(not(unix))]
    {
        let _ = e;
        false
    }
}

fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if meta.is_dir() {
        "a folder"
    } else {
        "not a file"
    }
}

/// Opens with `options`, never through a link and never blocking on a FIFO, and keeps the file
/// only if it is a regular one.
fn open_checked(options: &mut OpenOptions, path: &Path) -> Result<File, ReadError> {
    no_follow(options, true);
    let file = options.open(path).map_err(|e| {
        if is_link_error(&e) {
            ReadError::Link
        } else {
            ReadError::Io(e)
        }
    })?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular(kind_of(&meta)));
    }
    Ok(file)
}

/// Opens an existing regular file for reading, without following a link and without blocking
/// on a FIFO (opened non-blocking, then refused by its type).
pub fn open_regular(path: &Path) -> Result<File, ReadError> {
    open_checked(OpenOptions::new().read(true), path)
}

/// Reads a whole regular file of at most `limit` bytes.
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let file = open_regular(path)?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { limit });
    }
    Ok(bytes)
}

/// Reads a whole regular file of at most `limit` bytes as UTF-8 text.
pub fn read_text(path: &Path, limit: u64) -> Result<String, ReadError> {
    String::from_utf8(read_bytes(path, limit)?)
        .map_err(|e| ReadError::NotUtf8(e.utf8_error().valid_up_to()))
}

/// Creates a new file for writing; fails if anything (a file, a link, a FIFO) has the name.
pub fn create_new(path: &Path) -> io::Result<File> {
    let mut o = OpenOptions::new();
    o.write(true).create_new(true);
    no_follow(&mut o, false);
    o.open(path)
}

/// Opens or creates a lock file: never through a link, never a FIFO or a device.
pub fn open_lock_file(path: &Path) -> Result<File, ReadError> {
    open_checked(
        OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false),
        path,
    )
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
        assert!(matches!(
            read_text(&file, 1),
            Err(ReadError::TooLarge { limit: 1 })
        ));
        #[cfg(unix)]
        {
            let link = dir.path().join("b.json");
            std::os::unix::fs::symlink(&file, &link).unwrap();
            assert!(matches!(read_text(&link, 10), Err(ReadError::Link)));
            assert!(create_new(&link).is_err(), "never written through a link");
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
        assert!(matches!(
            open_lock_file(&fifo),
            Err(ReadError::NotRegular("a FIFO (named pipe)"))
        ));
    }
}
