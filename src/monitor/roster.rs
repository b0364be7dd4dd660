//! The experimenter's view of a running study, as data: one row per participant (where they
//! are, answers so far, times, sittings, flags) and the allocation's balance per block, from
//! the records' summaries, the sessions' live reports and the kernel's lock table. Pure: the
//! folder is read by `watch`, drawn by `view`.

use serde::Serialize;

use crate::analysis::Summary;
use crate::study::record::Status;
use crate::study::{Allocation, AllocationLog, AuditEntry, AuditOutcome, Group, Live, LiveScreen};

/// What is worth the experimenter's eye.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Flag {
    /// No key for longer than the threshold.
    Idle,
    /// The session's process is gone without saying it ended (a dropped connection, a kill).
    Gone,
    /// The record is locked by a process that is not the session that reported.
    Held,
    /// The robot failed.
    Fault,
    /// A save failed.
    SaveFailed,
    /// Allocated in the log, and no record in the folder (deleted or moved, or the sitting
    /// ended before its first save).
    NoRecord,
}

impl Flag {
    /// As the table writes it.
    pub fn name(self) -> &'static str {
        match self {
            Flag::Idle => "idle",
            Flag::Gone => "gone",
            Flag::Held => "held",
            Flag::Fault => "FAULT",
            Flag::SaveFailed => "SAVE",
            Flag::NoRecord => "no-record",
        }
    }
}

/// What a participant's record says they are, beyond where they are: never an alarm (the
/// row is not flagged for it), always shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mark {
    /// Withdrew (`rewardlab withdraw`).
    Withdrawn,
    /// Excluded from the analysis (`rewardlab exclude`).
    Excluded,
    /// Declined the consent.
    Declined,
    /// A pilot's record.
    Pilot,
    /// Every sitting a simulated teacher's (`rewardlab simulate`).
    Simulated,
}

impl Mark {
    /// As the table writes it.
    pub fn name(self) -> &'static str {
        match self {
            Mark::Withdrawn => "withdrawn",
            Mark::Excluded => "excluded",
            Mark::Declined => "declined",
            Mark::Pilot => "pilot",
            Mark::Simulated => "sim",
        }
    }
}

/// One participant's row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// The participant.
    pub id: String,
    /// The site (folder).
    pub site: String,
    /// The group, once allocated.
    pub group: Option<Group>,
    /// Where they are: the live screen, or what the record says.
    pub place: String,
    /// Whether a session has them open right now.
    pub active: bool,
    /// Pairs answered, of the pairs there are.
    pub answers: (usize, usize),
    /// Time in this sitting, ms (active only).
    pub in_session_ms: Option<u64>,
    /// Time since the last key, ms (active only).
    pub since_key_ms: Option<u64>,
    /// Sittings so far.
    pub sittings: usize,
    /// What needs looking at.
    pub flags: Vec<Flag>,
    /// What the record says they are.
    pub marks: Vec<Mark>,
}

/// A protocol's allocation: finished blocks' balance, and how far the open block is taken
/// (never which group comes next).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Balance {
    /// The protocol.
    pub protocol: String,
    /// Block size.
    pub block_size: usize,
    /// Per finished block: targets, controls.
    pub blocks: Vec<(usize, usize)>,
    /// Positions taken in the open block.
    pub open: usize,
    /// Replacements asked for and not yet made.
    pub waiting_replacements: usize,
}

/// The whole view at one instant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Roster {
    /// When, ms since the Unix epoch.
    pub now_ms: u64,
    /// The folders.
    pub sites: Vec<String>,
    /// One per participant: the active first, then by ID.
    pub rows: Vec<Row>,
    /// Per protocol.
    pub balance: Vec<Balance>,
    /// Files that could not be read, records or the allocation log (named by `status`).
    pub unreadable: Vec<String>,
    /// How the records and the allocation logs disagree, a line each naming both files.
    pub disagreements: Vec<String>,
    /// The audit logs' latest notices, oldest first.
    pub audit: Vec<Notice>,
}

/// A line of a site's audit log worth the experimenter's eye: an ID refused, a session in use,
/// a take-over, a record marked, the log full (sessions started and resumed are not).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Notice {
    /// The site whose log it is.
    pub site: String,
    /// The entry, as the log has it (its words escaped there).
    #[serde(flatten)]
    pub entry: AuditEntry,
}

impl Notice {
    /// Whether an entry is worth showing.
    pub fn notable(e: &AuditEntry) -> bool {
        !matches!(e.outcome, AuditOutcome::Started | AuditOutcome::Resumed)
    }
}

/// What is known of one participant.
#[derive(Debug, Clone, Default)]
pub struct Seen<'a> {
    /// The record's summary, once it can be read.
    pub summary: Option<&'a Summary>,
    /// The session's last live report.
    pub live: Option<&'a Live>,
    /// The process holding the record's lock, if any.
    pub holder: Option<u32>,
    /// The participant's position in the allocation log, if they have one.
    pub allocation: Option<&'a Allocation>,
}

impl Seen<'_> {
    /// The participant's ID as they gave it: the record's, the session's or the log's (the
    /// folder's file names are in lower case).
    fn id(&self) -> &str {
        self.summary
            .map(|s| s.id.as_str())
            .or(self.live.map(|l| l.participant.as_str()))
            .or(self.allocation.map(|a| a.participant.as_str()))
            .unwrap_or_default()
    }
}

/// One participant's row at `now_ms`, idle after `idle_ms` without a key.
pub fn row(site: &str, seen: &Seen, now_ms: u64, idle_ms: u64) -> Row {
    let s = seen.summary;
    let running = seen
        .live
        .is_some_and(|l| l.ended_ms.is_none() && seen.holder == Some(l.pid));
    // A session's report speaks for the participant while it runs, or while the record is
    // still open (a session gone without ending it); once the record is settled (finished,
    // declined, withdrawn, excluded) a report left behind by a killed session says nothing.
    let settled = s.is_some_and(|s| {
        s.status != Status::InProgress || s.withdrawn.is_some() || s.excluded.is_some()
    });
    let live = seen
        .live
        .filter(|l| l.ended_ms.is_none())
        .filter(|_| running || !settled);
    let mut flags = Vec::new();
    if let Some(l) = live {
        if !running && seen.holder.is_none() {
            flags.push(Flag::Gone);
        }
        if running && now_ms.saturating_sub(l.last_key_ms) > idle_ms {
            flags.push(Flag::Idle);
        }
        match l.screen {
            LiveScreen::Fault => flags.push(Flag::Fault),
            LiveScreen::SaveFailed => flags.push(Flag::SaveFailed),
            _ => {}
        }
    }
    if seen.holder.is_some() && !running {
        flags.push(Flag::Held);
    }
    if seen.summary.is_none() && seen.allocation.is_some() && live.is_none() {
        flags.push(Flag::NoRecord);
    }
    let answers = match (live, s) {
        (Some(l), _) => (l.answers, l.pairs),
        (None, Some(s)) => s.pairs,
        (None, None) => (0, 0),
    };
    Row {
        id: seen.id().to_string(),
        site: site.to_string(),
        group: s.and_then(|s| s.group).or(seen.allocation.map(|a| a.group)),
        place: match live {
            Some(l) => l.place(),
            None => record_place(s, seen.live),
        },
        active: running,
        answers,
        in_session_ms: live
            .filter(|_| running)
            .map(|l| now_ms.saturating_sub(l.sitting_ms)),
        since_key_ms: live
            .filter(|_| running)
            .map(|l| now_ms.saturating_sub(l.last_key_ms)),
        sittings: s.map_or(0, |s| s.sittings),
        flags,
        marks: s.map(marks).unwrap_or_default(),
    }
}

/// The marks of a record.
fn marks(s: &Summary) -> Vec<Mark> {
    [
        (s.withdrawn.is_some(), Mark::Withdrawn),
        (s.excluded.is_some(), Mark::Excluded),
        (s.status == Status::Declined, Mark::Declined),
        (s.pilot, Mark::Pilot),
        (s.simulated, Mark::Simulated),
    ]
    .into_iter()
    .filter_map(|(has, m)| has.then_some(m))
    .collect()
}

/// Where a participant not running now is, by their record (and the last screen they saw).
fn record_place(s: Option<&Summary>, ended: Option<&Live>) -> String {
    let Some(s) = s else {
        return "no record".into();
    };
    let reason = |r: &str| crate::text::printable(r).into_owned();
    if let Some(why) = &s.withdrawn {
        return format!("withdrawn: {}", reason(why));
    }
    if let Some(why) = &s.excluded {
        return format!("excluded: {}", reason(why));
    }
    match s.status {
        Status::Complete => "finished".into(),
        Status::Declined => "declined".into(),
        Status::InProgress if s.answers == 0 && ended.is_none() => "not started".into(),
        Status::InProgress => match ended {
            Some(l) => format!("left: {}", l.place()),
            None => "left".into(),
        },
    }
}

/// The balance of each protocol in the allocation log.
pub fn balance(log: &AllocationLog) -> Vec<Balance> {
    let mut by: std::collections::BTreeMap<&str, Vec<&crate::study::Allocation>> =
        Default::default();
    for a in log.allocations().filter(|a| a.replaces.is_none()) {
        by.entry(a.protocol.as_str()).or_default().push(a);
    }
    by.into_iter()
        .map(|(protocol, all)| {
            let block_size = all.last().map_or(1, |a| a.block_size.max(1));
            let next = log.next_position(protocol);
            let finished = next / block_size;
            let mut blocks = vec![(0, 0); finished];
            for a in &all {
                if let Some(b) = blocks.get_mut(a.position / block_size) {
                    match a.group {
                        Group::Target => b.0 += 1,
                        Group::Control => b.1 += 1,
                    }
                }
            }
            Balance {
                protocol: protocol.to_string(),
                block_size,
                blocks,
                open: next % block_size,
                waiting_replacements: log
                    .waiting_replacements()
                    .iter()
                    .filter(|r| r.protocol == protocol)
                    .count(),
            }
        })
        .collect()
}

/// The roster's rows in order: who is running first, then those flagged, then by ID.
pub fn sort(rows: &mut [Row]) {
    rows.sort_by(order);
}

/// The roster's order: who is running first, then those flagged, then by site and ID.
pub fn order(a: &Row, b: &Row) -> std::cmp::Ordering {
    (!a.active, a.flags.is_empty(), &a.site, &a.id).cmp(&(
        !b.active,
        b.flags.is_empty(),
        &b.site,
        &b.id,
    ))
}
