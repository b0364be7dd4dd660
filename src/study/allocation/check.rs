//! The allocation log's check: whether an entry may follow the entries before it (a position
//! its place draws, never a participant twice, positions in order, a replacement only where one
//! was asked for), and whether a reason given on the command line is one.

use super::{Allocation, Group, Log, LogEntry, MAX_REASON_CHARS, block_group};

impl Log {
    /// Whether `entry` may follow the entries so far.
    pub(super) fn check(&self, entry: &LogEntry) -> Result<(), String> {
        match entry {
            LogEntry::Rebuilt(_) if !self.entries.is_empty() => {
                Err("a rebuild is only ever the log's first line".into())
            }
            LogEntry::Rebuilt(_) => Ok(()),
            LogEntry::Repaired(_) => Ok(()),
            LogEntry::Allocated(a) => self.check_allocation(a),
            LogEntry::ReplacementRequested(r) => {
                let Some(a) = self.find(&r.participant) else {
                    return Err(format!(
                        "replaces {:?}, who holds no position",
                        r.participant
                    ));
                };
                if a.protocol != r.protocol {
                    return Err(format!(
                        "{:?} holds a position of protocol {:?}, not {:?}",
                        r.participant, a.protocol, r.protocol
                    ));
                }
                let asked = self.entries.iter().any(|e| {
                    matches!(e, LogEntry::ReplacementRequested(x) if x.participant.eq_ignore_ascii_case(&r.participant))
                });
                if asked {
                    return Err(format!("{:?} is already being replaced", r.participant));
                }
                check_reason(&r.reason)
            }
        }
    }

    fn check_allocation(&self, a: &Allocation) -> Result<(), String> {
        crate::study::store::validate_id(&a.participant).map_err(|e| e.to_string())?;
        if a.block_size == 0 || !a.block_size.is_multiple_of(Group::ALL.len()) {
            return Err(format!(
                "block size {} is not a positive even number",
                a.block_size
            ));
        }
        let drawn = block_group(a.position, a.block_size, a.seed);
        if drawn != a.group {
            return Err(format!(
                "{} is in the {} group, but position {} draws {}",
                a.participant,
                a.group.name(),
                a.position,
                drawn.name()
            ));
        }
        if self.find(&a.participant).is_some() {
            return Err(format!("{} already holds a position", a.participant));
        }
        if a.rebuilt || a.restored_from.is_some() {
            return self.check_read_back(a);
        }
        if let Some(dropout) = &a.replaces {
            let waiting = self.waiting_replacements();
            let Some(d) = self.find(dropout) else {
                return Err(format!("replaces {dropout:?}, who holds no position"));
            };
            if !waiting
                .iter()
                .any(|r| r.participant.eq_ignore_ascii_case(dropout))
            {
                return Err(format!(
                    "replaces {dropout:?}, whose replacement was not asked for"
                ));
            }
            if (d.position, &d.protocol) != (a.position, &a.protocol) {
                return Err(format!("replaces {dropout:?} but not in their position"));
            }
            return Ok(());
        }
        // Each new position is the one after the last: a gap is a line removed.
        let next = self.next_position(&a.protocol);
        if a.position < next {
            return Err(format!(
                "position {} of protocol {:?} comes after position {} was taken",
                a.position,
                a.protocol,
                next - 1
            ));
        }
        if a.position > next {
            return Err(format!(
                "position {} of protocol {:?} comes where position {next} should (a line before it was removed)",
                a.position, a.protocol
            ));
        }
        Ok(())
    }

    /// A position read back from a record (a rebuild, a repair): kept as the record says it.
    /// A rebuilt log keeps two records at one position (the rule before the log could reissue
    /// one), which the records' check names; a repair never restores a position the log gives.
    fn check_read_back(&self, a: &Allocation) -> Result<(), String> {
        if a.restored_from.is_some()
            && let Some(h) = self.holder(&a.protocol, a.position, a.replaces.as_deref())
        {
            return Err(format!(
                "position {} of protocol {:?} is already {}'s",
                a.position, a.protocol, h.participant
            ));
        }
        Ok(())
    }
}

/// A reason given on the command line: said, short, and printable.
pub fn check_reason(reason: &str) -> Result<(), String> {
    if reason.trim().is_empty() {
        return Err("the reason is empty: say why in a few words".into());
    }
    if reason.chars().count() > MAX_REASON_CHARS {
        return Err(format!(
            "the reason is longer than {MAX_REASON_CHARS} characters"
        ));
    }
    if reason.chars().any(char::is_control) {
        return Err(
            "the reason holds a control character (a newline, a tab): write it on one line".into(),
        );
    }
    Ok(())
}
