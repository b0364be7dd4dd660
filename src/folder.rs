//! A folder opened once and then used only through its handle: every later open, create,
//! rename, removal, listing and sync is relative to the folder that was opened, so moving the
//! folder away and planting a link at its name cannot redirect a write. Names inside are single
//! components, never followed when they are links; files are written whole, into a temporary
//! file that is renamed over the name, so nothing is ever written through a link (symbolic or
//! hard) to another file. See `docs/records.md`.

use std::fs::File;
use std::io;
use std::os::fd::{AsFd, OwnedFd};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rustix::fs::{AtFlags, FileType, Mode, OFlags, RenameFlags};

use crate::safe_file::{self, CREATE_NEW, NEW_FILE_MODE, READ, ReadError, kind_name, regular};

/// An open folder; clones share the one handle.
#[derive(Debug, Clone)]
pub struct Folder {
    path: PathBuf,
    fd: Arc<OwnedFd>,
}

/// A file's modification time, size and inode: a change to any of them is a change of the
/// file (a whole-file write renames a new inode over the name).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stamp {
    /// Seconds and nanoseconds.
    pub modified: (i64, i64),
    /// Bytes.
    pub size: u64,
    /// The inode.
    pub inode: u64,
}

/// Whether [`Folder::write_whole`] may replace a file already at the name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Existing {
    /// A regular file at the name is replaced (atomically: the old or the new, never a mix).
    Replace,
    /// Anything at the name refuses the write (a list handed out must stay as it was).
    Keep,
}

/// A name inside the folder: one component, never `.`/`..`, never empty.
fn single_component(name: &str) -> io::Result<&str> {
    if name.is_empty() || name == "." || name == ".." || name.contains('/') || name.contains('\0') {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} is not a file name", crate::text::quoted(name)),
        ));
    }
    Ok(name)
}

impl Folder {
    /// Opens an existing folder. The last component of `path` is never followed when it is a
    /// symbolic link (the folder itself must be named).
    pub fn open(path: &Path) -> Result<Folder, ReadError> {
        let flags = OFlags::RDONLY | OFlags::DIRECTORY | OFlags::NOFOLLOW | OFlags::CLOEXEC;
        let fd = rustix::fs::openat(rustix::fs::CWD, path, flags, Mode::empty()).map_err(|e| {
            match e {
                // O_DIRECTORY answers a link with ENOTDIR before O_NOFOLLOW can say ELOOP.
                rustix::io::Errno::NOTDIR => {
                    match rustix::fs::statat(rustix::fs::CWD, path, AtFlags::SYMLINK_NOFOLLOW) {
                        Ok(st) if FileType::from_raw_mode(st.st_mode) == FileType::Symlink => {
                            ReadError::Link
                        }
                        Ok(st) => ReadError::NotAFolder(crate::safe_file::kind_name(
                            FileType::from_raw_mode(st.st_mode),
                        )),
                        Err(e) => ReadError::from(e),
                    }
                }
                e => ReadError::from(e),
            }
        })?;
        Ok(Folder {
            path: path.to_path_buf(),
            fd: Arc::new(fd),
        })
    }

    /// Creates the folder (and its parents) if needed, then opens it as [`Folder::open`] does.
    pub fn create(path: &Path) -> Result<Folder, ReadError> {
        if rustix::fs::statat(rustix::fs::CWD, path, AtFlags::SYMLINK_NOFOLLOW).is_err() {
            std::fs::create_dir_all(path)?;
        }
        Folder::open(path)
    }

    /// The folder's path as it was given (for messages: the handle, not the path, is used).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The path of a name inside, for messages.
    pub fn join(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    fn openat(&self, name: &str, flags: OFlags, mode: u32) -> Result<File, ReadError> {
        let name = single_component(name)?;
        safe_file::open_at(self.fd.as_fd(), Path::new(name), flags, mode)
    }

    /// Opens an existing regular file for reading: never through a link, never blocking on a
    /// FIFO (opened non-blocking, then refused by its type).
    pub fn open_regular(&self, name: &str) -> Result<File, ReadError> {
        regular(self.openat(name, READ, 0)?, false)
    }

    /// Reads a whole regular file of at most `limit` bytes as UTF-8 text.
    pub fn read_text(&self, name: &str, limit: u64) -> Result<String, ReadError> {
        safe_file::utf8(safe_file::read_limited(self.open_regular(name)?, limit)?)
    }

    /// Creates a new file for writing; fails if anything (a file, a link, a FIFO) has the name.
    pub fn create_new(&self, name: &str) -> io::Result<File> {
        self.openat(name, CREATE_NEW, NEW_FILE_MODE)
            .map_err(|e| match e {
                ReadError::Io(e) => e,
                other => io::Error::other(other.to_string()),
            })
    }

    /// Opens or creates a lock file: a regular file with one name only (a hard link at a lock's
    /// name would make it another file), never through a symbolic link, never a FIFO. The lock
    /// file is never written: its content means nothing.
    pub fn open_lock(&self, name: &str) -> Result<File, ReadError> {
        let flags = OFlags::RDWR | OFlags::CREATE | OFlags::NONBLOCK;
        regular(self.openat(name, flags, NEW_FILE_MODE)?, true)
    }

    /// Opens or creates a file for appending (`O_APPEND`: every write goes to its end, so that
    /// lines written by several processes never overwrite each other; reads are positioned): a
    /// regular file with one name only, never through a symbolic link, never a FIFO.
    pub fn open_append(&self, name: &str) -> Result<File, ReadError> {
        let flags = OFlags::RDWR | OFlags::APPEND | OFlags::CREATE | OFlags::NONBLOCK;
        regular(self.openat(name, flags, NEW_FILE_MODE)?, true)
    }

    /// Whether the name is, right now, the very file `file` is (not removed, not replaced).
    pub fn names_file(&self, name: &str, file: &File) -> bool {
        let (Ok(at), Ok(open)) = (
            rustix::fs::statat(&*self.fd, name, AtFlags::SYMLINK_NOFOLLOW),
            rustix::fs::fstat(file),
        ) else {
            return false;
        };
        (at.st_dev, at.st_ino) == (open.st_dev, open.st_ino) && open.st_nlink == 1
    }

    /// What the name's metadata says of its content, without following a link: enough to tell
    /// that a file changed without reading it. `None` when nothing has the name.
    pub fn stamp(&self, name: &str) -> Option<Stamp> {
        let st = rustix::fs::statat(&*self.fd, name, AtFlags::SYMLINK_NOFOLLOW).ok()?;
        Some(Stamp {
            modified: (st.st_mtime as i64, st.st_mtime_nsec as i64),
            size: st.st_size as u64,
            inode: st.st_ino as u64,
        })
    }

    /// Whether anything (a file, a link, a folder) has the name.
    pub fn contains(&self, name: &str) -> bool {
        rustix::fs::statat(&*self.fd, name, AtFlags::SYMLINK_NOFOLLOW).is_ok()
    }

    /// Removes the name (a link itself, never what it points to); a missing name is no error.
    pub fn remove(&self, name: &str) -> io::Result<()> {
        let name = single_component(name)?;
        match rustix::fs::unlinkat(&*self.fd, name, AtFlags::empty()) {
            Ok(()) | Err(rustix::io::Errno::NOENT) => Ok(()),
            Err(e) => Err(e.into()),
        }
    }

    /// Syncs the folder itself, so that a rename in it survives a power cut.
    pub fn sync(&self) -> io::Result<()> {
        Ok(rustix::fs::fsync(&*self.fd)?)
    }

    /// The names in the folder (not `.` and `..`; names that are not UTF-8 are left out: no
    /// file of this program has one).
    pub fn names(&self) -> io::Result<Vec<String>> {
        let dir = rustix::fs::Dir::read_from(&*self.fd)?;
        let mut names = Vec::new();
        for entry in dir {
            let entry = entry?;
            if let Ok(name) = entry.file_name().to_str()
                && name != "."
                && name != ".."
            {
                names.push(name.to_string());
            }
        }
        Ok(names)
    }

    /// Writes a whole file at `name`: into the temporary file `tmp` of this folder (created
    /// exclusively, never through a link), synced, then renamed over `name` and the folder
    /// synced, so that a crash leaves the old file or the new one, and a link at `name` is
    /// replaced, never written through. Anything at `name` that is not a regular file (a link,
    /// a FIFO, a folder) refuses the write; with [`Existing::Keep`] anything at all does. A
    /// failed write removes its temporary file and leaves `name` as it was.
    pub fn write_whole(
        &self,
        name: &str,
        tmp: &str,
        existing: Existing,
        contents: impl FnOnce(&mut File) -> io::Result<()>,
    ) -> Result<(), ReadError> {
        let mut pending = self.begin(name, tmp, existing)?;
        contents(pending.file())?;
        pending.commit()
    }

    /// Starts writing a whole file at `name` as [`Folder::write_whole`] does, for a writer that
    /// streams: [`Pending::commit`] puts it in place, dropping it uncommitted removes it.
    pub fn begin(&self, name: &str, tmp: &str, existing: Existing) -> Result<Pending, ReadError> {
        let name = single_component(name)?;
        match rustix::fs::statat(&*self.fd, name, AtFlags::SYMLINK_NOFOLLOW) {
            Ok(_) if existing == Existing::Keep => return Err(ReadError::Exists),
            Ok(stat) => {
                let kind = FileType::from_raw_mode(stat.st_mode);
                if kind == FileType::Symlink {
                    return Err(ReadError::Link);
                }
                if kind != FileType::RegularFile {
                    return Err(ReadError::NotRegular(kind_name(kind)));
                }
            }
            Err(rustix::io::Errno::NOENT) => {}
            Err(e) => return Err(ReadError::Io(e.into())),
        }
        // A leftover of a killed write: unlinked, never followed.
        self.remove(tmp)?;
        let file = self.create_new(tmp)?;
        Ok(Pending {
            folder: self.clone(),
            name: name.to_string(),
            tmp: tmp.to_string(),
            existing,
            file: Some(file),
        })
    }
}

/// A whole file being written; see [`Folder::begin`].
#[derive(Debug)]
pub struct Pending {
    folder: Folder,
    name: String,
    tmp: String,
    existing: Existing,
    file: Option<File>,
}

impl Pending {
    /// The temporary file being written.
    pub fn file(&mut self) -> &mut File {
        self.file
            .as_mut()
            .expect("a pending file until it is committed")
    }

    /// Makes the file readable and writable by its owner only (a list of credentials).
    pub fn owner_only(&mut self) -> io::Result<()> {
        use std::os::unix::fs::PermissionsExt as _;
        self.file()
            .set_permissions(std::fs::Permissions::from_mode(0o600))
    }

    /// Syncs the file, renames it over the name and syncs the folder.
    pub fn commit(mut self) -> Result<(), ReadError> {
        let file = self.file.take().expect("committed once");
        let flags = match self.existing {
            Existing::Replace => RenameFlags::empty(),
            Existing::Keep => RenameFlags::NOREPLACE,
        };
        let done = file.sync_all().and_then(|()| {
            drop(file);
            let fd = &*self.folder.fd;
            Ok(rustix::fs::renameat_with(
                fd, &self.tmp, fd, &self.name, flags,
            )?)
        });
        if let Err(e) = done {
            let _ = self.folder.remove(&self.tmp);
            if e.kind() == io::ErrorKind::AlreadyExists && self.existing == Existing::Keep {
                return Err(ReadError::Exists);
            }
            return Err(ReadError::Io(e));
        }
        Ok(self.folder.sync()?)
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = self.folder.remove(&self.tmp);
        }
    }
}

/// The folder of a results file named on the command line (`--json out/a.json`), opened as
/// [`Folder::open`] opens one, and the file's name in it.
pub fn output_place(path: &Path) -> Result<(Folder, String), ReadError> {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .filter(|_| !path.as_os_str().to_string_lossy().ends_with('/'))
        .ok_or_else(|| {
            ReadError::Io(io::Error::new(
                io::ErrorKind::InvalidInput,
                "it does not end in a file name",
            ))
        })?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    Ok((Folder::open(parent)?, name.to_string()))
}

/// Writes a whole results file named on the command line, as [`Folder::write_whole`] does, in
/// the folder [`output_place`] finds.
pub fn write_output(path: &Path, existing: Existing, bytes: &[u8]) -> Result<(), ReadError> {
    let (folder, name) = output_place(path)?;
    folder.write_whole(&name, &temporary_name(&name), existing, |f| {
        io::Write::write_all(f, bytes)
    })
}

/// The temporary name a results file `name` is written under before it is renamed into place:
/// hidden, and this process's own, so that two runs writing one folder never share one.
pub fn temporary_name(name: &str) -> String {
    format!(".{name}.{}.tmp", std::process::id())
}

/// The process whose temporary file of `name` `file` is, if it is one ([`temporary_name`]).
fn temporary_of(file: &str, name: &str) -> Option<u32> {
    let pid = file
        .strip_prefix('.')?
        .strip_prefix(name)?
        .strip_prefix('.')?
        .strip_suffix(".tmp")?;
    pid.bytes()
        .all(|b| b.is_ascii_digit())
        .then(|| pid.parse().ok())?
}

impl Folder {
    /// Removes the temporary files of `names` ([`temporary_name`]) that runs killed before
    /// they finished left behind: only regular files of that pattern, and only of processes
    /// that are gone (a run still writing keeps its own). Returns how many were removed.
    pub fn remove_stale_temporaries(&self, names: &[String]) -> usize {
        let gone =
            |pid: u32| pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists();
        let regular = |n: &str| {
            rustix::fs::statat(&*self.fd, n, AtFlags::SYMLINK_NOFOLLOW)
                .is_ok_and(|st| FileType::from_raw_mode(st.st_mode) == FileType::RegularFile)
        };
        self.names()
            .unwrap_or_default()
            .into_iter()
            .filter(|f| names.iter().any(|n| temporary_of(f, n).is_some_and(gone)))
            .filter(|f| regular(f) && self.remove(f).is_ok())
            .count()
    }
}

impl AsFd for Folder {
    fn as_fd(&self) -> std::os::fd::BorrowedFd<'_> {
        self.fd.as_fd()
    }
}
