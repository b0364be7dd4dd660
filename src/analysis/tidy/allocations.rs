//! The rows of a site's allocation log in the export's `allocations` table: the study's
//! randomisation record as it stands, a row per line, whatever became of the records.

use super::Tables;
use super::rows::{boolean, int, text};
use crate::analysis::WriteError;
use crate::study::{AllocationEntry, AllocationLog};

/// Every line of `log` (site `site`), `has_record` telling whether the site holds a record of
/// a participant.
pub(super) fn allocation_rows(
    t: &mut Tables,
    log: &AllocationLog,
    site: &str,
    has_record: impl Fn(&str) -> bool,
) -> Result<(), WriteError> {
    for (k, entry) in log.entries().iter().enumerate() {
        // (event, participant, protocol, the allocation, time, account, reason)
        let (event, who, protocol, allocation, time, by, reason) = match entry {
            AllocationEntry::Allocated(a) => {
                let by = a.by.as_deref();
                (
                    "allocated",
                    &*a.participant,
                    &*a.protocol,
                    Some(a),
                    &a.time,
                    by,
                    "",
                )
            }
            AllocationEntry::ReplacementRequested(r) => {
                let (who, by) = (&*r.participant, r.by.as_deref());
                (
                    "replacement-requested",
                    who,
                    &*r.protocol,
                    None,
                    &r.time,
                    by,
                    &*r.reason,
                )
            }
            AllocationEntry::Rebuilt(b) => ("rebuilt", "", "", None, &b.time, None, ""),
            AllocationEntry::Repaired(r) => {
                ("repaired", "", "", None, &r.time, r.by.as_deref(), "")
            }
        };
        t.row(
            "allocations",
            vec![
                text(site),
                int(k + 1),
                text(event),
                text(who),
                text(protocol),
                allocation.map_or(String::new(), |a| int(a.position)),
                allocation.map_or(String::new(), |a| text(a.group.name())),
                allocation.map_or(String::new(), |a| int(a.block_size)),
                allocation.map_or(String::new(), |a| int(a.seed)),
                text(allocation.and_then(|a| a.replaces.as_deref()).unwrap_or("")),
                text(reason),
                allocation.map_or(String::new(), |a| boolean(a.rebuilt)),
                text(
                    allocation
                        .and_then(|a| a.restored_from.as_deref())
                        .unwrap_or(""),
                ),
                text(time),
                text(by.unwrap_or("")),
                if who.is_empty() {
                    String::new()
                } else {
                    boolean(has_record(who))
                },
            ],
        )?;
    }
    Ok(())
}
