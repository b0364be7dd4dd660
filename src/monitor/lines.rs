//! The roster as lines of text: the header, the audit notices, and the table, its columns as
//! wide as what they hold (every ID whole), the place taking what a terminal's width leaves and
//! the columns that give way first on a narrow one. Used by `status` (every column) and the
//! monitor's screen (what fits).

use super::roster::{Mark, Notice, Roster, Row};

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
    // The first disagreement whole (its files come first, so a narrow terminal still shows
    // them); `status` prints every one.
    if let Some(first) = r.disagreements.first() {
        let more = r.disagreements.len() - 1;
        t += &format!(
            "! {}{}\n",
            crate::text::printable(first),
            if more > 0 {
                format!(" (and {more} more: `rewardlab status`)")
            } else {
                String::new()
            }
        );
    }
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
