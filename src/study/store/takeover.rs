//! Taking over a participant's record from another process of this program that holds it, such
//! as a session whose connection died without a word while sshd still believes it lives: the
//! holder is found and asked to end by `crate::lock_holder` (the kernel's lock table and
//! signals, at the edge), and the lock is taken once it lets go. Never two live writers: the lock
//! is the file lock itself (docs/ssh.md).

use std::time::Duration;

use super::{Scope, Store, StoreError};
use crate::lock_holder::{ask_to_end, holder, runs_this_program};
use crate::study::store::Lock;

/// How long the holder has to save and let go: its grace after a signal is 1.5 s.
pub const TAKE_OVER_WAIT: Duration = Duration::from_secs(5);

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
        ask_to_end(pid);
        let scope = Scope::Participant(id.to_string());
        self.acquire(&name, scope, TAKE_OVER_WAIT, || {
            StoreError::Locked(id.to_string())
        })
    }
}
