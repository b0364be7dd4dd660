//! The allocation log's check: whether an entry may follow the entries before it (a position
//! its place draws, never a participant twice, positions in order, a replacement only where one
//! was asked for), and whether a reason given on the command line is one.

use super::{Allocation, Group, Log, LogEntry, MAX_REASON_CHARS, block_group};

/// Why an entry may not follow the log's entries before it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EntryError {
    /// A `rebuilt` line after the first.
    #[error("a rebuild is only ever the log's first line")]
    RebuildNotFirst,
    /// A replacement of, or for, someone who holds no position.
    #[error("replaces {0:?}, who holds no position")]
    HoldsNone(String),
    /// A replacement asked for in another protocol than the dropout's.
    #[error("{participant:?} holds a position of protocol {holds:?}, not {asked:?}")]
    OtherProtocol {
        /// The dropout.
        participant: String,
        /// Their protocol.
        holds: String,
        /// The one the line names.
        asked: String,
    },
    /// A second request to replace one dropout.
    #[error("{0:?} is already being replaced")]
    AlreadyAsked(String),
    /// A replacement's reason is not one.
    #[error(transparent)]
    Reason(#[from] ReasonError),
    /// A participant ID the program would not take.
    #[error("participant {0:?} is not a valid participant ID")]
    BadId(String),
    /// A block size that cannot hold half of each group.
    #[error("block size {0} is not a positive even number")]
    BlockSize(usize),
    /// A group its position does not draw.
    #[error("{participant} is in the {group} group, but position {position} draws {drawn}")]
    WrongGroup {
        /// Who.
        participant: String,
        /// The group the line says.
        group: &'static str,
        /// The position.
        position: usize,
        /// The group it draws.
        drawn: &'static str,
    },
    /// A participant allocated twice.
    #[error("{0} already holds a position")]
    AlreadyHolds(String),
    /// A replacement nobody asked for.
    #[error("replaces {0:?}, whose replacement was not asked for")]
    NotAsked(String),
    /// A replacement elsewhere than the dropout's position.
    #[error("replaces {0:?} but not in their position")]
    NotTheirPosition(String),
    /// A new position before the last one taken.
    #[error("position {position} of protocol {protocol:?} comes after position {last} was taken")]
    Behind {
        /// The line's position.
        position: usize,
        /// Its protocol.
        protocol: String,
        /// The last one taken.
        last: usize,
    },
    /// A new position after a gap.
    #[error(
        "position {position} of protocol {protocol:?} comes where position {next} should (a line before it was removed)"
    )]
    Skipped {
        /// The line's position.
        position: usize,
        /// Its protocol.
        protocol: String,
        /// The one due.
        next: usize,
    },
    /// A position restored that the log already gives.
    #[error("position {position} of protocol {protocol:?} is already {holder}'s")]
    AlreadyGiven {
        /// The position.
        position: usize,
        /// Its protocol.
        protocol: String,
        /// Whose it is.
        holder: String,
    },
}

/// Why a reason given on the command line is not one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ReasonError {
    /// Nothing said.
    #[error("the reason is empty: say why in a few words")]
    Empty,
    /// Too long to keep.
    #[error("the reason is longer than {MAX_REASON_CHARS} characters")]
    TooLong,
    /// A newline, a tab, an escape, or an invisible formatting character.
    #[error(
        "the reason holds a control character (a newline, a tab) or an invisible formatting character (a right-to-left override, a zero-width space): write it on one line in plain text"
    )]
    Control,
}

impl Log {
    /// Whether `entry` may follow the entries so far.
    pub(super) fn check(&self, entry: &LogEntry) -> Result<(), EntryError> {
        match entry {
            LogEntry::Rebuilt(_) if !self.entries.is_empty() => Err(EntryError::RebuildNotFirst),
            LogEntry::Rebuilt(_) => Ok(()),
            LogEntry::Repaired(_) => Ok(()),
            LogEntry::Allocated(a) => self.check_allocation(a),
            LogEntry::ReplacementRequested(r) => {
                let Some(a) = self.find(&r.participant) else {
                    return Err(EntryError::HoldsNone(r.participant.clone()));
                };
                if a.protocol != r.protocol {
                    return Err(EntryError::OtherProtocol {
                        participant: r.participant.clone(),
                        holds: a.protocol.clone(),
                        asked: r.protocol.clone(),
                    });
                }
                let asked = self.entries.iter().any(|e| {
                    matches!(e, LogEntry::ReplacementRequested(x) if x.participant.eq_ignore_ascii_case(&r.participant))
                });
                if asked {
                    return Err(EntryError::AlreadyAsked(r.participant.clone()));
                }
                Ok(check_reason(&r.reason)?)
            }
        }
    }

    fn check_allocation(&self, a: &Allocation) -> Result<(), EntryError> {
        if !crate::study::id::is_id(&a.participant) {
            return Err(EntryError::BadId(a.participant.clone()));
        }
        if a.block_size == 0 || !a.block_size.is_multiple_of(Group::ALL.len()) {
            return Err(EntryError::BlockSize(a.block_size));
        }
        let drawn = block_group(a.position, a.block_size, a.seed);
        if drawn != a.group {
            return Err(EntryError::WrongGroup {
                participant: a.participant.clone(),
                group: a.group.name(),
                position: a.position,
                drawn: drawn.name(),
            });
        }
        if self.find(&a.participant).is_some() {
            return Err(EntryError::AlreadyHolds(a.participant.clone()));
        }
        if a.rebuilt || a.restored_from.is_some() {
            return self.check_read_back(a);
        }
        if let Some(dropout) = &a.replaces {
            let waiting = self.waiting_replacements();
            let Some(d) = self.find(dropout) else {
                return Err(EntryError::HoldsNone(dropout.clone()));
            };
            if !waiting
                .iter()
                .any(|r| r.participant.eq_ignore_ascii_case(dropout))
            {
                return Err(EntryError::NotAsked(dropout.clone()));
            }
            if (d.position, &d.protocol) != (a.position, &a.protocol) {
                return Err(EntryError::NotTheirPosition(dropout.clone()));
            }
            return Ok(());
        }
        // Each new position is the one after the last: a gap is a line removed.
        let next = self.next_position(&a.protocol);
        if a.position < next {
            return Err(EntryError::Behind {
                position: a.position,
                protocol: a.protocol.clone(),
                last: next - 1,
            });
        }
        if a.position > next {
            return Err(EntryError::Skipped {
                position: a.position,
                protocol: a.protocol.clone(),
                next,
            });
        }
        Ok(())
    }

    /// A position read back from a record (a rebuild, a repair): kept as the record says it.
    /// A rebuilt log keeps two records at one position (the rule before the log could reissue
    /// one), which the records' check names; a repair never restores a position the log gives.
    fn check_read_back(&self, a: &Allocation) -> Result<(), EntryError> {
        if a.restored_from.is_some()
            && let Some(h) = self.holder(&a.protocol, a.position, a.replaces.as_deref())
        {
            return Err(EntryError::AlreadyGiven {
                position: a.position,
                protocol: a.protocol.clone(),
                holder: h.participant.clone(),
            });
        }
        Ok(())
    }
}

/// A reason given on the command line: said, short, and printable.
pub fn check_reason(reason: &str) -> Result<(), ReasonError> {
    if reason.trim().is_empty() {
        return Err(ReasonError::Empty);
    }
    if reason.chars().count() > MAX_REASON_CHARS {
        return Err(ReasonError::TooLong);
    }
    if reason
        .chars()
        .any(|c| c.is_control() || crate::text::is_invisible_format(c))
    {
        return Err(ReasonError::Control);
    }
    Ok(())
}
