//! Who holds a file lock, and asking that process to end: the kernel's lock table
//! (`/proc/locks`, never a lock file's text, which anyone who can write the folder could change)
//! and signals, kept at the edge so that the store's take-over is only the order of the steps.

use std::fs::File;
use std::path::Path;

use rustix::process::{Pid, Signal, kill_process};

/// Largest `/proc/locks` read: a line per lock on the machine, about 60 bytes each.
const MAX_LOCKS_TABLE: u64 = 16 << 20;

/// The process that holds a `flock` lock on `file`, as the kernel's lock table says.
pub fn holder(file: &File) -> Option<u32> {
    let pid = *table().get(&key(file)?)?;
    (pid != std::process::id()).then_some(pid)
}

/// Every granted `flock` lock of the machine: file `(major, minor, inode)` to its holder, read
/// once for looking at many lock files.
pub fn table() -> std::collections::HashMap<(u32, u32, u64), u32> {
    let Ok(text) = crate::safe_file::read_text(Path::new("/proc/locks"), MAX_LOCKS_TABLE) else {
        return Default::default();
    };
    text.lines().filter_map(granted_flock).collect()
}

/// The key of `file` in [`table`].
pub fn key(file: &File) -> Option<(u32, u32, u64)> {
    let stat = rustix::fs::fstat(file).ok()?;
    Some((
        rustix::fs::major(stat.st_dev),
        rustix::fs::minor(stat.st_dev),
        stat.st_ino,
    ))
}

/// The file and holder of one line of `/proc/locks` (`1: FLOCK ADVISORY WRITE 1933
/// fe:00:5308751 0 EOF`) if it is a granted `flock` lock; waiting requests (`1: -> FLOCK …`)
/// hold nothing.
fn granted_flock(line: &str) -> Option<((u32, u32, u64), u32)> {
    let fields: Vec<&str> = line.split_whitespace().collect();
    let [_, "FLOCK", _, _, pid, file, ..] = fields.as_slice() else {
        return None;
    };
    let mut parts = file.split(':');
    let key = (
        u32::from_str_radix(parts.next()?, 16).ok()?,
        u32::from_str_radix(parts.next()?, 16).ok()?,
        parts.next()?.parse().ok()?,
    );
    Some((key, pid.parse().ok()?))
}

/// The holder named by one line if it is a granted `flock` lock on the file `(major, minor,
/// inode)`.
#[cfg(test)]
fn flock_holder(line: &str, file: (u32, u32, u64)) -> Option<u32> {
    granted_flock(line)
        .filter(|(k, _)| *k == file)
        .map(|(_, pid)| pid)
}

/// Whether `pid` runs this very program (a recycled process ID is never signalled).
pub fn runs_this_program(pid: u32) -> bool {
    let exe = |p: &str| std::fs::read_link(format!("/proc/{p}/exe")).ok();
    exe(&pid.to_string()).is_some_and(|theirs| Some(theirs) == exe("self"))
}

/// Asks `pid` to save and end: SIGTERM, then SIGCONT in case it was stopped (a stopped process
/// would hold the signal, and the lock, for good). A process already gone is not an error: the
/// lock is then free.
pub fn ask_to_end(pid: u32) {
    let Some(pid) = i32::try_from(pid).ok().and_then(Pid::from_raw) else {
        return;
    };
    for signal in [Signal::TERM, Signal::CONT] {
        let _ = kill_process(pid, signal);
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
