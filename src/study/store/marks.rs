//! Withdrawals and exclusions written into a record: under the participant's lock, with the
//! records' save, the answers never touched (`docs/allocation.md`).

use super::{Store, StoreError};
use crate::study::record::{Mark, MarkKind, Record, Status};

impl MarkKind {
    /// As the record and the messages write it.
    pub fn name(self) -> &'static str {
        match self {
            MarkKind::Withdrawn => "withdrawn",
            MarkKind::Excluded => "excluded",
        }
    }
}

impl Store {
    /// Adds `mark` to participant `id`'s record and saves it. Refused while a session has the
    /// record open (it would save over the mark), for a record that is not there or declined
    /// consent, and for a mark of that kind already made.
    pub fn mark(&self, id: &str, mark: Mark) -> Result<Record, StoreError> {
        let lock = self.lock(id)?;
        let mut record = self
            .load(id)?
            .ok_or_else(|| StoreError::NoRecord(id.to_string()))?;
        let refused = |why: String| StoreError::CannotMark {
            id: id.to_string(),
            kind: mark.kind.name(),
            why,
        };
        if record.status == Status::Declined {
            return Err(refused(
                "they declined consent, so the record holds nothing to leave out".into(),
            ));
        }
        if let Some(m) = record.marks.iter().find(|m| m.kind == mark.kind) {
            return Err(refused(format!(
                "the record is already {} ({}, {})",
                m.kind.name(),
                crate::study::time::utc(m.at_ms),
                crate::text::printable(&m.reason)
            )));
        }
        crate::study::allocation::check_reason(&mark.reason).map_err(|e| refused(e.to_string()))?;
        record.marks.push(mark);
        self.save(&lock, &record)?;
        Ok(record)
    }
}
