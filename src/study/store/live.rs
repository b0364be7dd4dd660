//! The running session's live file in the sessions folder: written whole (a temporary file
//! renamed over it, never through a link), read bounded and checked (`study::live`).

use super::Store;
use crate::folder::Existing;
use crate::study::live::{Live, MAX_LIVE_BYTES, live_name};

impl Store {
    /// Replaces the participant's live file. A failure is the caller's to ignore: the monitor's
    /// view never stops a session.
    pub fn write_live(&self, live: &Live) -> Result<(), crate::safe_file::ReadError> {
        let name = live_name(&live.participant);
        let text = live.text();
        self.folder
            .write_whole(&name, &format!("{name}.tmp"), Existing::Replace, |file| {
                std::io::Write::write_all(file, text.as_bytes())
            })
    }

    /// The live file of the participant whose lower-case ID is `id`, if there is one that
    /// passes its check.
    pub fn read_live(&self, id: &str) -> Option<Live> {
        let text = self.folder.read_text(&live_name(id), MAX_LIVE_BYTES).ok()?;
        Live::parse(&text).ok()
    }

    /// The file of a participant's lock (`id` lower-case), as the kernel's lock table names
    /// it: looked at without taking the lock, so that whoever looks never holds anything a
    /// session needs.
    pub fn lock_key(&self, id: &str) -> Option<(u32, u32, u64)> {
        let file = self
            .folder
            .open_regular(&super::participant_lock_name(id))
            .ok()?;
        crate::lock_holder::key(&file)
    }
}
