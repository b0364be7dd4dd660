//! Taking over a participant's record from another process of this program that holds it, such
//! as a session whose connection died without a word while sshd still believes it lives: the
//! kernel is asked which process holds the lock (`/proc/locks`, never the lock file's text, which
//! anyone who can write the folder could change), that process is asked to save and end
//! (SIGTERM, then SIGCONT in case it was stopped), and the lock is taken once it lets go. Never
//! two live writers: the lock is the file lock itself (docs/ssh.md).

use std::fs::File;
use std::path::Path;
use std::process::Command;
use std::time::Duration;

use super::{Scope, Store, StoreError};
use crate::study::store::Lock;

/// How long the holder has to save and let go: its grace after a signal is 1.5 s.
pub const TAKE_OVER_WAIT: Duration = Duration::from_secs(5);
/// Largest `/proc/locks` read: a line per lock on the machine, about 60 bytes each.
const MAX_LOCKS_TABLE: u64 = 16 << 20;

/// The process that holds a `flock` lock on `file`, as the kernel's lock table says.
fn holder(file: &File) -> Option<u32> {
    let stat = rustix::fs::fstat(file).ok()?;
    let table = crate::safe_file::read_text(Path::new("/proc/locks"), MAX_LOCKS_TABLE).ok()?;
    let (major, minor) = (
        rustix::fs::major(stat.st_dev),
        rustix::fs::minor(stat.st_dev),
    );
    table
        .lines()
        .find_map(|line| flock_holder(line, (major, minor, stat.st_ino)))
        .filter(|&pid| pid != std::process::id())
}

/// The holder named by one line of `/proc/locks` (`1: FLOCK ADVISORY WRITE 1933 fe:00:5308751 0
/// EOF`) if it is a granted `flock` lock on the file `(major, minor, inode)`; waiting requests
/// (`1: -> FLOCK …`) hold nothing.
fn flock_holder(line: &str, (major, minor, ino): (u32, u32, u64)) -> Option<u32> {
    let fields: Vec<&str> = line.split_whitespace().collect();
    let [_, "FLOCK", _, _, pid, file, ..] = fields.as_slice() else {
        return None;
    };
    let mut parts = file.split(':');
    let (maj, min, i) = (parts.next()?, parts.next()?, parts.next()?);
    let same = u32::from_str_radix(maj, 16).ok()? == major
        && u32::from_str_radix(min, 16).ok()? == minor
        && i.parse::<u64>().ok()? == ino;
    same.then(|| pid.parse().ok()).flatten()
}

/// Whether `pid` runs this very program (a recycled process ID is never signalled).
fn runs_this_program(pid: u32) -> bool {
    let exe = |p: &str| std::fs::read_link(format!("/proc/{p}/exe")).ok();
    exe(&pid.to_string()).is_some_and(|theirs| Some(theirs) == exe("self"))
}

impl Store {
    /// The participant's lock, taken over from the process of this program that holds it: that
    /// process is asked to save and end, and the lock is taken as soon as it lets go, waiting at
    /// most [`TAKE_OVER_WAIT`]. Refused if the holder is not this program or does not let go.
    pub fn take_over(&self, id: &str) -> Result<Lock, StoreError> {
        super::validate_id(id)?;
        if let Ok(lock) = self.lock(id) {
            return Ok(lock);
        }
        let name = super::participant_lock_name(id);
        let file = self.lock_file(&name)?;
        let pid = holder(&file)
            .filter(|&pid| runs_this_program(pid))
            .ok_or_else(|| StoreError::Locked(id.to_string()))?;
        drop(file);
        for signal in ["-TERM", "-CONT"] {
            let _ = Command::new("kill")
                .args([signal, &pid.to_string()])
                .status();
        }
        let scope = Scope::Participant(id.to_string());
        self.acquire(&name, scope, TAKE_OVER_WAIT, || {
            StoreError::Locked(id.to_string())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lock_table_names_the_holder_of_a_granted_flock_on_the_file_only() {
        let file = (0xfe, 0, 5308751);
        let line = "1: FLOCK  ADVISORY  WRITE 1933 fe:00:5308751 0 EOF";
        assert_eq!(flock_holder(line, file), Some(1933));
        // Another file, another device, a waiting request, a POSIX lock: not the holder.
        assert_eq!(flock_holder(line, (0xfe, 0, 5308752)), None);
        assert_eq!(flock_holder(line, (0xfd, 0, 5308751)), None);
        let waiting = "1: -> FLOCK  ADVISORY  WRITE 1934 fe:00:5308751 0 EOF";
        assert_eq!(flock_holder(waiting, file), None);
        let posix = "2: POSIX  ADVISORY  WRITE 1935 fe:00:5308751 0 EOF";
        assert_eq!(flock_holder(posix, file), None);
    }

    #[test]
    fn the_kernel_reports_this_process_as_the_holder_of_a_lock_it_took() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("l");
        let file = File::create(&path).unwrap();
        file.lock().unwrap();
        // Ask through another descriptor, as a second login would; this process is filtered
        // out by `holder` itself, so ask the table directly.
        let other = File::open(&path).unwrap();
        let stat = rustix::fs::fstat(&other).unwrap();
        let table = std::fs::read_to_string("/proc/locks").unwrap();
        let key = (
            rustix::fs::major(stat.st_dev),
            rustix::fs::minor(stat.st_dev),
            stat.st_ino,
        );
        let named: Vec<u32> = table.lines().filter_map(|l| flock_holder(l, key)).collect();
        assert_eq!(named, [std::process::id()]);
        assert_eq!(holder(&other), None, "this process is never its own holder");
    }
}
