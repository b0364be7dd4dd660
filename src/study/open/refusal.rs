//! An opening refused, as the audit log keeps it: the outcome, a short code for why, and the
//! words the participant saw (`docs/records.md`). Here rather than in `audit`, so that the log's
//! entries need nothing of how a session is opened.

use super::OpenError;
use crate::study::audit::{Action, Entry, MAX_DETAIL_CHARS, Origin, Outcome};
use crate::study::store::StoreError;
use crate::text::printable;

impl Entry {
    /// The entry of an opening that failed with `error`.
    pub fn refused(
        origin: &Origin,
        now_ms: u64,
        id: &str,
        action: Action,
        error: &OpenError,
    ) -> Entry {
        let outcome = match (action, error) {
            (Action::TakeOver, _) => Outcome::Failed,
            (Action::Open, OpenError::Store(StoreError::Locked(_))) => Outcome::InUse,
            (Action::Open | Action::Withdraw | Action::Exclude, _) => Outcome::Refused,
        };
        Entry {
            reason: Some(reason(error).to_string()),
            detail: Some(
                printable(&error.to_string())
                    .chars()
                    .take(MAX_DETAIL_CHARS)
                    .collect(),
            ),
            ..Entry::new(origin, now_ms, id, action, outcome)
        }
    }
}

/// A short code for why opening failed.
fn reason(error: &OpenError) -> &'static str {
    match error {
        OpenError::NotEnrolled(_) => "not-enrolled",
        OpenError::Finished(_) => "finished",
        OpenError::Declined(_) => "declined",
        OpenError::Withdrawn { .. } => "withdrawn",
        OpenError::NotPilot(_) => "not-pilot",
        OpenError::OtherProtocol { .. } => "other-protocol",
        OpenError::OtherGroup { .. } => "other-group",
        OpenError::Resume { .. } => "cannot-resume",
        OpenError::Store(e) => match e {
            StoreError::BadId(_) => "invalid-id",
            StoreError::Locked(_) => "in-use",
            StoreError::Busy(_) => "still-in-use",
            StoreError::BadAllocationLog { .. } | StoreError::LogDisagrees { .. } => {
                "allocation-log"
            }
            StoreError::MarkDisagrees(_) => "audit-log",
            StoreError::Duplicate { .. } | StoreError::OtherSpelling { .. } => "other-spelling",
            StoreError::Unreadable { .. }
            | StoreError::Invalid { .. }
            | StoreError::WrongParticipant { .. } => "bad-record",
            _ => "folder",
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::audit::tests::origin;

    #[test]
    fn a_refusal_says_why_in_a_code_and_in_the_words_the_participant_saw() {
        let error = OpenError::NotEnrolled("P99".into());
        let e = Entry::refused(&origin(), 0, "P99", Action::Open, &error);
        assert_eq!(e.outcome, Outcome::Refused);
        assert_eq!(e.reason.as_deref(), Some("not-enrolled"));
        assert!(e.detail.unwrap().contains("not one of this study's"));
        let locked = OpenError::Store(StoreError::Locked("P1".into()));
        let open = Entry::refused(&origin(), 0, "P1", Action::Open, &locked);
        assert_eq!(open.outcome, Outcome::InUse);
        let take = Entry::refused(&origin(), 0, "P1", Action::TakeOver, &locked);
        assert_eq!(take.outcome, Outcome::Failed);
    }
}
