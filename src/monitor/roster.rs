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

/// A notice in one line: `19:45:06 lab P99 open refused (not-enrolled) participant
/// 203.0.113.5:51234`.
pub fn notice_text(n: &Notice) -> String {
    let word = |v: serde_json::Result<serde_json::Value>| {
        v.ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default()
    };
    let e = &n.entry;
    let mut t = format!(
        "{} {} {} {} {}",
        e.time.get(11..19).unwrap_or(&e.time),
        n.site,
        if e.id.is_empty() { "—" } else { &e.id },
        word(serde_json::to_value(e.action)),
        word(serde_json::to_value(e.outcome)),
    );
    if let Some(r) = &e.reason {
        t += &format!(" ({r})");
    }
    for who in [&e.origin.account, &e.origin.from].into_iter().flatten() {
        t += &format!(" {who}");
    }
    crate::text::printable(&t).into_owned()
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

/// A duration as the table writes it: `45s`, `12m`, `1h05`.
pub fn duration(ms: u64) -> String {
    let s = ms / 1000;
    match s {
        0..60 => format!("{s}s"),
        60..3600 => format!("{}m", s / 60),
        _ => format!("{}h{:02}", s / 3600, (s % 3600) / 60),
    }
}

/// The roster as text, once (`rewardlab status`): the balance, a row per participant, every
/// column there and every ID whole (for scripts).
pub fn text(r: &Roster) -> String {
    let rows: Vec<&Row> = r.rows.iter().collect();
    let columns = Columns::whole(&rows);
    let mut t = header(r) + "\n";
    t += &columns.header();
    t.push('\n');
    for row in &r.rows {
        t += &columns.row(row);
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

/// The table's columns: the ID as wide as the longest ID shown, the place as wide as there is
/// room for; on a narrow terminal the sittings, then the time in the sitting, give way before
/// the place is cut below [`Columns::MIN_PLACE`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Columns {
    /// The ID's width.
    pub id: usize,
    /// The place's width.
    pub place: usize,
    /// Whether the time in the sitting is shown.
    pub in_session: bool,
    /// Whether the sittings are shown.
    pub sittings: bool,
    /// The flags' width.
    pub flags: usize,
}

impl Columns {
    /// The place is cut no shorter than this while a column can still give way.
    pub const MIN_PLACE: usize = 16;
    /// The widest place column: longer places are cut.
    const MAX_PLACE: usize = 48;

    /// The ID column's width for `rows`: the longest ID (at most [`crate::study::MAX_ID_LEN`],
    /// the longest an ID can be), and never narrower than its heading.
    fn id_width(rows: &[&Row]) -> usize {
        rows.iter()
            .map(|x| x.id.chars().count())
            .max()
            .unwrap_or(0)
            .clamp("participant".len(), crate::study::MAX_ID_LEN)
    }

    /// The flags column's width for `rows`: the longest flags shown, and never narrower than
    /// its heading.
    fn flags_width(rows: &[&Row]) -> usize {
        rows.iter()
            .map(|x| flags_width(x))
            .max()
            .unwrap_or(0)
            .max("flags".len())
    }

    /// Every column, the place 26 wide (`rewardlab status`).
    pub fn whole(rows: &[&Row]) -> Columns {
        Columns {
            id: Columns::id_width(rows),
            place: 26,
            in_session: true,
            sittings: true,
            flags: Columns::flags_width(rows),
        }
    }

    /// The columns that fit `width` terminal columns for `rows`.
    pub fn fit(rows: &[&Row], width: usize) -> Columns {
        let mut c = Columns {
            id: Columns::id_width(rows),
            place: 0,
            in_session: true,
            sittings: true,
            flags: Columns::flags_width(rows),
        };
        loop {
            let room = width.saturating_sub(c.fixed() + c.flags);
            c.place = room.min(Columns::MAX_PLACE);
            if room >= Columns::MIN_PLACE || !(c.sittings || c.in_session) {
                return c;
            }
            if c.sittings {
                c.sittings = false;
            } else {
                c.in_session = false;
            }
        }
    }

    /// Columns besides the place and the flags, with the spaces between.
    fn fixed(&self) -> usize {
        // ID, group 8, answers 7, idle 6, each after a space; two spaces before the flags.
        let mut n = self.id + 1 + 8 + 1 + 1 + 7 + 1 + 6 + 2;
        if self.in_session {
            n += 1 + 6;
        }
        if self.sittings {
            n += 1 + 3;
        }
        n
    }

    /// The heading line.
    pub fn header(&self) -> String {
        self.line(
            "participant",
            "group",
            "where",
            ["answers", "in", "idle", "sit"].map(String::from),
            "flags",
        )
    }

    /// One row.
    pub fn row(&self, row: &Row) -> String {
        let opt = |v: Option<u64>| v.map_or("—".to_string(), duration);
        self.line(
            &row.id,
            row.group.map_or("—", |g| g.name()),
            &row.place,
            [
                format!("{}/{}", row.answers.0, row.answers.1),
                opt(row.in_session_ms),
                opt(row.since_key_ms),
                row.sittings.to_string(),
            ],
            &flags_shown(row),
        )
    }

    fn line(
        &self,
        id: &str,
        group: &str,
        place: &str,
        [answers, in_session, idle, sittings]: [String; 4],
        flags: &str,
    ) -> String {
        let (idw, placew) = (self.id, self.place);
        let mut t = format!(
            "{:<idw$} {:<8} {:<placew$} {:>7}",
            cut(id, idw),
            group,
            cut(place, placew),
            answers
        );
        if self.in_session {
            t += &format!(" {in_session:>6}");
        }
        t += &format!(" {idle:>6}");
        if self.sittings {
            t += &format!(" {sittings:>3}");
        }
        t + "  " + flags
    }
}

/// The flags column of a row: its flags, then whether it is a pilot's or a simulation's (the
/// place says withdrawn, excluded and declined, with the reason).
fn flags_shown(row: &Row) -> String {
    let flags = row.flags.iter().map(|f| f.name());
    let marks = row
        .marks
        .iter()
        .filter(|m| matches!(m, Mark::Pilot | Mark::Simulated))
        .map(|m| m.name());
    flags.chain(marks).collect::<Vec<_>>().join(" ")
}

/// The width of [`flags_shown`], worked out without writing it (for every row, every frame).
fn flags_width(row: &Row) -> usize {
    let words = row.flags.iter().map(|f| f.name().len()).chain(
        row.marks
            .iter()
            .filter(|m| matches!(m, Mark::Pilot | Mark::Simulated))
            .map(|m| m.name().len()),
    );
    let (n, chars) = words.fold((0usize, 0), |(n, c), w| (n + 1, c + w));
    chars + n.saturating_sub(1)
}

/// `s` cut to `n` characters, an ellipsis marking the cut.
fn cut(s: &str, n: usize) -> String {
    if s.chars().count() > n {
        s.chars().take(n.saturating_sub(1)).chain(['…']).collect()
    } else {
        s.to_string()
    }
}
