//! `rewardlab withdraw` and `rewardlab exclude`: a record marked with a reason, the time and who
//! marked it, never deleted and its answers never rewritten; optionally a replacement asked for.

use super::Status;
use std::path::PathBuf;

use clap::Args;
use rewardlab::printable;
use rewardlab::study::{AuditAction, AuditEntry, AuditOutcome, Mark, MarkKind, Store};

#[derive(Debug, Args)]
pub(crate) struct MarkArgs {
    /// The participant's ID.
    pub(crate) id: String,
    /// Why, in a few words on one line (kept in the record).
    #[arg(long)]
    pub(crate) reason: String,
    /// The sessions folder.
    #[arg(long, default_value = "sessions")]
    pub(crate) sessions: PathBuf,
    /// Have the next new participant of their protocol take their position and group
    /// (recorded in the allocation log).
    #[arg(long)]
    pub(crate) replace: bool,
}

/// Marks the record `kind`.
pub(crate) fn mark(args: &MarkArgs, kind: MarkKind) -> anyhow::Result<Status> {
    rewardlab::study::validate_id(&args.id)?;
    rewardlab::study::check_reason(&args.reason)
        .map_err(|why| anyhow::anyhow!("--reason: {why}"))?;
    let store = Store::reader(&args.sessions)?;
    let origin = super::run::origin();
    let now = rewardlab::tui::now_ms();
    let record = store.mark(
        &args.id,
        Mark {
            kind,
            at_ms: now,
            reason: args.reason.clone(),
            by: origin.account.clone(),
            host: rewardlab::study::host_name(),
        },
    )?;
    let action = match kind {
        MarkKind::Withdrawn => AuditAction::Withdraw,
        MarkKind::Excluded => AuditAction::Exclude,
    };
    let entry = AuditEntry {
        detail: Some(printable(&args.reason).into_owned()),
        ..AuditEntry::new(&origin, now, &args.id, action, AuditOutcome::Marked)
    };
    if let Err(e) = store.log(&entry) {
        note!("rewardlab: {}", printable(&e.to_string()));
    }
    let id = printable(&record.participant).into_owned();
    note!(
        "rewardlab: participant {id} is {} ({}); the record {} keeps every answer, and `analyze` leaves it out",
        kind.name(),
        printable(&args.reason),
        store.path(&record.participant).display()
    );
    if args.replace {
        store.request_replacement(&record.participant, &args.reason, origin.account, now)?;
        note!(
            "rewardlab: the next new participant of protocol `{}` takes {id}'s position and group (in {})",
            printable(&record.protocol.name),
            store.dir().join(rewardlab::study::ALLOCATION_LOG).display()
        );
    } else {
        note!(
            "rewardlab: {id} keeps their allocation position; nobody replaces them (--replace would)"
        );
    }
    Ok(Status::Done)
}
