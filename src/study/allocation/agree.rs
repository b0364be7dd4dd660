//! The records and the allocation log held against each other: the position each record says its
//! participant holds (a [`Claim`]) must be the log's, with the same participant and group, and no
//! two records may hold one position. Each way they can disagree is a [`Disagreement`], said in
//! one line naming both files (`docs/allocation.md`).

use std::collections::BTreeMap;

use super::{ALLOCATION_LOG, Allocation, Log};
use crate::study::protocol::Group;
use crate::study::record::{Assignment, Record};
use crate::text::printable;

/// The position a record says its participant holds.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// The record's file name in the folder.
    pub file: String,
    /// The participant, as the record spells them.
    pub participant: String,
    /// The protocol's name.
    pub protocol: String,
    /// The group.
    pub group: Group,
    /// The position of the protocol's sequence.
    pub position: usize,
    /// The block size of the sequence then.
    pub block_size: usize,
    /// Its seed.
    pub seed: u64,
    /// The dropout whose position this is, for a replacement.
    pub replaces: Option<String>,
    /// When the record was created, UTC.
    pub time: String,
    /// The account of its first sitting, where known.
    pub by: Option<String>,
}

impl Claim {
    /// The position `record` holds, if it holds one (a pilot, a given group or a record that has
    /// not reached its allocation holds none).
    pub fn of(record: &Record) -> Option<Claim> {
        let (position, block_size, seed, replaces) = match &record.assignment {
            Assignment::Balanced {
                position,
                block_size,
                seed,
            } => (*position, *block_size, *seed, None),
            Assignment::Replacement {
                position,
                block_size,
                seed,
                replaces,
            } => (*position, *block_size, *seed, Some(replaces.clone())),
            _ => return None,
        };
        Some(Claim {
            file: crate::study::id::record_name(&record.participant),
            participant: record.participant.clone(),
            protocol: record.protocol.name.clone(),
            // A declined record keeps its position but not its group: the position draws it.
            group: record
                .group
                .unwrap_or_else(|| super::block_group(position, block_size, seed)),
            position,
            block_size,
            seed,
            replaces,
            time: crate::study::time::utc(record.created_ms),
            by: record.sittings.first().and_then(|s| s.account.clone()),
        })
    }

    /// The log's line for this position, read back from the record.
    pub fn allocation(&self) -> Allocation {
        Allocation {
            position: self.position,
            participant: self.participant.clone(),
            group: self.group,
            protocol: self.protocol.clone(),
            block_size: self.block_size,
            seed: self.seed,
            time: self.time.clone(),
            by: self.by.clone(),
            replaces: self.replaces.clone(),
            rebuilt: false,
            restored_from: None,
        }
    }

    /// Its position, protocol and group, for messages.
    pub(super) fn place(&self) -> String {
        format!(
            "position {} of protocol \"{}\" ({})",
            self.position,
            printable(&self.protocol),
            self.group.name()
        )
    }
}

/// One way the records and the log disagree.
#[derive(Debug, Clone, PartialEq)]
pub enum Disagreement {
    /// A record holds a position the log does not have: the log is behind the records.
    Missing(Claim),
    /// The log gives the record's position to another participant.
    Taken {
        /// The record's.
        claim: Claim,
        /// Whom the log gives it to.
        holder: String,
    },
    /// The log gives the record's participant another position (or group, or protocol).
    Differs {
        /// The record's.
        claim: Claim,
        /// The log's.
        logged: Allocation,
    },
    /// Two records hold one position, neither replacing the other.
    Twice(Claim, Claim),
}

impl Disagreement {
    /// The disagreement in one line, naming both files and what to do, `dir` being their folder.
    pub fn message(&self, dir: &std::path::Path) -> String {
        // The files by name first (a narrow monitor still shows them), the folder in the hint.
        let log = ALLOCATION_LOG;
        let repair = format!(
            "restore the log and the records from one backup, or run `rewardlab allocation repair {}` (docs/allocation.md)",
            printable(&dir.display().to_string())
        );
        match self {
            Disagreement::Missing(c) => format!(
                "{log} is behind the records: {} holds {}, which the log does not have; no position is given out until they agree: {repair}",
                printable(&c.file),
                c.place()
            ),
            Disagreement::Taken { claim, holder } => format!(
                "{log} and {} disagree: the record holds {}, which the log gives to {}; no position is given out until they agree: {repair}",
                printable(&claim.file),
                claim.place(),
                printable(holder)
            ),
            Disagreement::Differs { claim, logged } => format!(
                "{log} and {} disagree: the record holds {}, the log gives {} position {} of protocol \"{}\" ({}); no position is given out until they agree: {repair}",
                printable(&claim.file),
                claim.place(),
                printable(&claim.participant),
                logged.position,
                printable(&logged.protocol),
                logged.group.name()
            ),
            Disagreement::Twice(a, b) => format!(
                "{} and {} both hold {} in {}: one of them was copied or edited; move the one that is not the participant's own out of the folder (docs/allocation.md)",
                printable(&a.file),
                printable(&b.file),
                a.place(),
                printable(&dir.display().to_string())
            ),
        }
    }
}

/// How `claims` disagree with `log` and with each other, in the claims' order.
pub fn disagreements<'a>(
    log: &Log,
    claims: impl IntoIterator<Item = &'a Claim>,
) -> Vec<Disagreement> {
    let claims: Vec<&Claim> = claims.into_iter().collect();
    let mut found = Vec::new();
    for &c in &claims {
        match log.find(&c.participant) {
            Some(a) => {
                let same = (a.protocol.as_str(), a.position, a.group, &a.replaces)
                    == (c.protocol.as_str(), c.position, c.group, &c.replaces);
                if !same {
                    found.push(Disagreement::Differs {
                        claim: c.clone(),
                        logged: a.clone(),
                    });
                }
            }
            None => match log.holder(&c.protocol, c.position, c.replaces.as_deref()) {
                Some(h) => found.push(Disagreement::Taken {
                    claim: c.clone(),
                    holder: h.participant.clone(),
                }),
                None => found.push(Disagreement::Missing(c.clone())),
            },
        }
    }
    found.extend(twice(&claims));
    found
}

/// Pairs of claims of one position where neither replaces: at most one record holds a position
/// new, and each of its replacements replaces someone else.
pub fn twice(claims: &[&Claim]) -> Vec<Disagreement> {
    let mut seen: BTreeMap<(&str, usize, Option<String>), &Claim> = BTreeMap::new();
    let mut found = Vec::new();
    for &c in claims {
        let replaces = c.replaces.as_ref().map(|r| r.to_ascii_lowercase());
        let key = (c.protocol.as_str(), c.position, replaces);
        match seen.get(&key) {
            Some(&first) => found.push(Disagreement::Twice(first.clone(), c.clone())),
            None => {
                seen.insert(key, c);
            }
        }
    }
    found
}

impl Log {
    /// Who the log says holds `position` of `protocol` new (or, with `replaces`, as that
    /// dropout's replacement).
    pub fn holder(
        &self,
        protocol: &str,
        position: usize,
        replaces: Option<&str>,
    ) -> Option<&Allocation> {
        self.allocations().find(|a| {
            a.protocol == protocol
                && a.position == position
                && match (replaces, &a.replaces) {
                    (None, None) => true,
                    (Some(r), Some(x)) => r.eq_ignore_ascii_case(x),
                    _ => false,
                }
        })
    }
}
