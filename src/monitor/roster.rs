//! The experimenter's view of a running study, as data: one row per participant (where they
//! are, answers so far, times, sittings, flags) and the allocation's balance per block, from
//! the records' summaries, the sessions' live reports and the kernel's lock table. Pure: the
//! folder is read by `watch`, drawn by `view`.

use serde::Serialize;

use crate::analysis::Summary;
use crate::study::record::Status;
use crate::study::{Allocation, AllocationLog, Group, Live, LiveScreen};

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
    /// A pilot's record.
    pub pilot: bool,
    /// What needs looking at.
    pub flags: Vec<Flag>,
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
    let live = seen.live.filter(|l| l.ended_ms.is_none());
    let running = live.is_some_and(|l| seen.holder == Some(l.pid));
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
    let s = seen.summary;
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
            Some(l) => live_place(l),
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
        pilot: s.is_some_and(|s| s.pilot),
        flags,
    }
}

/// Where a live session is: `P3 pair 4 answering`, `consent`, `about-you item 2`.
fn live_place(l: &Live) -> String {
    let mut words = Vec::new();
    if let Some(p) = &l.phase {
        words.push(p.to_string());
    }
    if let Some(s) = &l.step {
        words.push(crate::text::printable(s).into_owned());
    }
    if let Some(k) = l.pair {
        words.push(if l.step.is_some() {
            format!("item {k}")
        } else {
            format!("pair {k}")
        });
    }
    words.push(l.screen.name().to_string());
    words.join(" ")
}

/// Where a participant not running now is, by their record (and the last screen they saw).
fn record_place(s: Option<&Summary>, ended: Option<&Live>) -> String {
    let Some(s) = s else {
        return "no record".into();
    };
    if s.withdrawn.is_some() {
        return "withdrawn".into();
    }
    match s.status {
        Status::Complete => "finished".into(),
        Status::Declined => "declined".into(),
        Status::InProgress if s.answers == 0 && ended.is_none() => "not started".into(),
        Status::InProgress => match ended {
            Some(l) => format!("left: {}", live_place(l)),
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
    rows.sort_by(|a, b| {
        (!a.active, a.flags.is_empty(), &a.site, &a.id).cmp(&(
            !b.active,
            b.flags.is_empty(),
            &b.site,
            &b.id,
        ))
    });
}

/// A duration as the table writes it: `45s`, `12m`, `1h05`.
pub fn duration(ms: u64) -> String {
    let s = ms / 1000;
    match s {
        0..60 => format!("{s}s"),
        60..3600 => format!("{}m", s / 60),
        _ => format!("{}h{:02}", s / 3600, (s % 3600) / 60),
    }
}

/// The roster as text, once (`rewardlab status`): the balance, a row per participant.
pub fn text(r: &Roster) -> String {
    // For scripts every ID whole: the column as wide as the longest.
    let id = r
        .rows
        .iter()
        .map(|x| x.id.chars().count())
        .chain([12])
        .max()
        .unwrap_or(12);
    let mut t = header(r) + "\n";
    t += &format!(
        "{:<id$} {:<8} {:<26} {:>7} {:>6} {:>6} {:>3}  {}\n",
        "participant", "group", "where", "answers", "in", "idle", "sit", "flags"
    );
    for row in &r.rows {
        t += &row_text(row, id, 26);
        t.push('\n');
    }
    t
}

/// The header's lines: counts and the balance per block.
pub fn header(r: &Roster) -> String {
    let active = r.rows.iter().filter(|x| x.active).count();
    let flagged = r.rows.iter().filter(|x| !x.flags.is_empty()).count();
    let mut t = format!(
        "{} participants in {}; {active} active, {flagged} flagged",
        r.rows.len(),
        r.sites.join(", ")
    );
    if !r.unreadable.is_empty() {
        t += &format!("; {} files unreadable", r.unreadable.len());
    }
    t.push('\n');
    for b in &r.balance {
        let blocks: Vec<String> = b
            .blocks
            .iter()
            .enumerate()
            .map(|(i, (t, c))| format!("{}: {t}T {c}C", i + 1))
            .collect();
        t += &format!(
            "allocation `{}` (blocks of {}): {}{}open block {} of {} taken{}\n",
            crate::text::printable(&b.protocol),
            b.block_size,
            blocks.join(" · "),
            if blocks.is_empty() { "" } else { " · " },
            b.open,
            b.block_size,
            if b.waiting_replacements > 0 {
                format!("; {} replacements waiting", b.waiting_replacements)
            } else {
                String::new()
            }
        );
    }
    t.trim_end().to_string()
}

/// One row as text, its place column `place` characters wide.
pub fn row_text(row: &Row, id: usize, place: usize) -> String {
    let cut = |s: &str, n: usize| -> String {
        if s.chars().count() > n {
            s.chars().take(n.saturating_sub(1)).chain(['…']).collect()
        } else {
            s.to_string()
        }
    };
    let opt = |v: Option<u64>| v.map_or("—".to_string(), duration);
    let mut flags: Vec<&str> = row.flags.iter().map(|f| f.name()).collect();
    if row.pilot {
        flags.push("pilot");
    }
    format!(
        "{:<id$} {:<8} {:<place$} {:>7} {:>6} {:>6} {:>3}  {}",
        cut(&row.id, id),
        row.group.map_or("—", |g| g.name()),
        cut(&row.place, place),
        format!("{}/{}", row.answers.0, row.answers.1),
        opt(row.in_session_ms),
        opt(row.since_key_ms),
        row.sittings,
        flags.join(" ")
    )
}
