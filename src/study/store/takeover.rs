//! Taking over a participant's record from another process of this program that holds it, such
//! as a session whose connection died without a word while sshd still believes it lives: the
//! lock file names its holder, the holder is asked to save and end (SIGTERM, then SIGCONT in case
//! it was stopped), and the lock is taken once it lets go. Never two live writers: the lock is
//! the file lock itself, whoever the file names (README, "Running the study over SSH").

use std::io::{Read, Seek, Write};
use std::path::Path;
use std::process::Command;
use std::time::Duration;

use super::{Lock, Scope, Store, StoreError};

/// How long the holder has to save and let go: its grace after a signal is 1.5 s.
pub const TAKE_OVER_WAIT: Duration = Duration::from_secs(5);

impl Lock {
    /// Writes this process's ID into the lock file, for a later [`Store::take_over`].
    pub(super) fn name_holder(&mut self) {
        // The name is a courtesy for take-overs: a lock whose name cannot be written still
        // locks.
        let _ = self._file.set_len(0);
        let _ = self._file.rewind();
        let _ = writeln!(self._file, "{}", std::process::id());
        let _ = self._file.flush();
    }
}

/// The process the lock file at `path` names, if it names one.
fn holder(path: &Path) -> Option<u32> {
    let mut text = String::new();
    let file = crate::safe_file::open_lock_file(path).ok()?;
    file.take(32).read_to_string(&mut text).ok()?;
    text.trim()
        .parse()
        .ok()
        .filter(|&pid| pid != std::process::id())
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
        let pid = holder(&self.dir.join(&name))
            .filter(|&pid| runs_this_program(pid))
            .ok_or_else(|| StoreError::Locked(id.to_string()))?;
        for signal in ["-TERM", "-CONT"] {
            let _ = Command::new("kill")
                .args([signal, &pid.to_string()])
                .status();
        }
        let scope = Scope::Participant(id.to_string());
        let mut lock = self.acquire(&name, scope, TAKE_OVER_WAIT, || {
            StoreError::Locked(id.to_string())
        })?;
        lock.name_holder();
        Ok(lock)
    }
}
