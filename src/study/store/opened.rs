//! A record about to be opened for a sitting, held against what the folder says of it beyond
//! the record check every read makes: the allocation log's position, the audit log's marks, and
//! the results its own answers give (`docs/records.md`).

use super::allocation::disagreement_error;
use super::{Store, StoreError};
use crate::study::allocation::{self, Claim};
use crate::study::check::RecordError;

impl Store {
    /// Whether `record` may be opened: the position it holds is the allocation log's, its marks
    /// are the audit log's (a withdrawal mark removed by hand does not reopen it), and every
    /// stored phase result is what its answers give (an ARMSE edited to 0 is refused). Learning
    /// every phase again costs about 10 ms, so it is done here, for the one record a sitting
    /// opens, and by `export`, not on every read.
    pub fn check_opened(&self, record: &crate::study::Record) -> Result<(), StoreError> {
        let marked = crate::study::MarkedRecord::of(record);
        // (The audit log's chain is `status`'s to name: an edited audit line stops nobody.)
        if let Some(first) = self.audit_check([&marked]).marks.into_iter().next() {
            return Err(StoreError::MarkDisagrees(first));
        }
        if let (Some(claim), Some(log)) = (Claim::of(record), self.allocation_log()?) {
            disagreement_error(self.dir(), &allocation::disagreements(&log, [&claim]))?;
        }
        crate::study::verify_results(record).map_err(|why| StoreError::Invalid {
            path: self.folder.join(&super::record_name(&record.participant)),
            cause: RecordError::Result(why),
        })
    }
}
