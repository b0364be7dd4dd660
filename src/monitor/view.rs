//! The monitor drawn, as update/render over what the experimenter chose to see: the header
//! (counts, the balance per block), a row per participant that fits the terminal's width (the
//! ID whole, the place column taking the rest), flagged rows marked, the audit log's latest
//! notices on a key, and the keys at the foot (`keys`). 80×24 and up;
//! ASCII and monochrome terminals read it the same.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout};
use ratatui::style::{Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::Paragraph;

use super::keys::{Act, KEYS};
use super::lines::{self, Columns};
use super::roster::{Mark, Roster, Row};
use crate::study::Group;

/// How the rows are ordered.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Sort {
    /// Running first, then the flagged, then by site and ID (what needs an eye on top).
    #[default]
    Attention,
    /// By ID.
    Id,
    /// By where they are.
    Place,
    /// Fewest answers first.
    Answers,
    /// Longest without a key first (running sessions only have one).
    Idle,
}

impl Sort {
    const ALL: [Sort; 5] = [
        Sort::Attention,
        Sort::Id,
        Sort::Place,
        Sort::Answers,
        Sort::Idle,
    ];

    fn name(self) -> &'static str {
        match self {
            Sort::Attention => "attention",
            Sort::Id => "ID",
            Sort::Place => "where",
            Sort::Answers => "answers",
            Sort::Idle => "idle",
        }
    }
}

/// Which rows are shown, besides the site and group.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Show {
    /// Everyone.
    #[default]
    All,
    /// Rows with a flag (idle, gone, held, fault, save, no record).
    Flagged,
    /// Running sessions.
    Active,
    /// Records with a mark.
    Marked(Mark),
}

impl Show {
    const ALL: [Show; 8] = [
        Show::All,
        Show::Flagged,
        Show::Active,
        Show::Marked(Mark::Withdrawn),
        Show::Marked(Mark::Excluded),
        Show::Marked(Mark::Declined),
        Show::Marked(Mark::Pilot),
        Show::Marked(Mark::Simulated),
    ];

    fn name(self) -> &'static str {
        match self {
            Show::All => "all",
            Show::Flagged => "flagged",
            Show::Active => "active",
            Show::Marked(m) => m.name(),
        }
    }

    fn keeps(self, row: &Row) -> bool {
        match self {
            Show::All => true,
            Show::Flagged => !row.flags.is_empty(),
            Show::Active => row.active,
            Show::Marked(m) => row.marks.contains(&m),
        }
    }
}

/// What the experimenter has chosen to see. Changed only by [`update`].
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct View {
    /// The first row shown, of the rows kept.
    pub scroll: usize,
    /// The order.
    pub sort: Sort,
    /// Only rows of this site (by its name), if set.
    pub site: Option<String>,
    /// Only rows of this group, if set.
    pub group: Option<Group>,
    /// Which rows.
    pub show: Show,
    /// Whether the audit log's latest notices are shown.
    pub audit: bool,
}

/// The rows `view` keeps of `r`, in its order.
pub fn shown<'r>(r: &'r Roster, view: &View) -> Vec<&'r Row> {
    let mut rows: Vec<&Row> = r
        .rows
        .iter()
        .filter(|x| view.site.as_ref().is_none_or(|s| &x.site == s))
        .filter(|x| view.group.is_none_or(|g| x.group == Some(g)))
        .filter(|x| view.show.keeps(x))
        .collect();
    // The roster comes in attention order; the others are stable sorts of it.
    match view.sort {
        Sort::Attention => {}
        Sort::Id => rows.sort_by(|a, b| (&a.id, &a.site).cmp(&(&b.id, &b.site))),
        Sort::Place => rows.sort_by(|a, b| a.place.cmp(&b.place)),
        Sort::Answers => rows.sort_by_key(|x| x.answers.0),
        Sort::Idle => rows.sort_by_key(|x| std::cmp::Reverse(x.since_key_ms)),
    }
    rows
}

/// The next of `all` after `now`, round.
fn next<T: PartialEq + Copy>(all: &[T], now: T) -> T {
    let i = all.iter().position(|x| *x == now).map_or(0, |i| i + 1);
    all[i % all.len()]
}

/// Applies `act` to `view` over `r` drawn at `height` rows; false when the monitor should end.
pub fn update(view: &mut View, act: Act, r: &Roster, height: u16) -> bool {
    let page = body_rows(r, view, height).max(1);
    let step = |by: i32, n: usize| by.unsigned_abs() as usize * n;
    match act {
        Act::Quit => return false,
        Act::Scroll(by) if by < 0 => view.scroll = view.scroll.saturating_sub(step(by, 1)),
        Act::Scroll(by) => view.scroll += step(by, 1),
        Act::Page(by) if by < 0 => view.scroll = view.scroll.saturating_sub(step(by, page)),
        Act::Page(by) => view.scroll += step(by, page),
        Act::Top => view.scroll = 0,
        Act::Bottom => view.scroll = usize::MAX,
        Act::Sort => view.sort = next(&Sort::ALL, view.sort),
        Act::Show => {
            view.show = next(&Show::ALL, view.show);
            view.scroll = 0;
        }
        Act::Group => {
            view.group = next(
                &[None, Some(Group::Target), Some(Group::Control)],
                view.group,
            );
            view.scroll = 0;
        }
        Act::Site => {
            let at = view
                .site
                .as_ref()
                .and_then(|s| r.sites.iter().position(|x| x == s));
            view.site = match at {
                None => r.sites.first().cloned().filter(|_| r.sites.len() > 1),
                Some(i) => r.sites.get(i + 1).cloned(),
            };
            view.scroll = 0;
        }
        Act::Audit => view.audit = !view.audit,
    }
    clamp_scroll(view, r, height);
    true
}

/// Keeps the scroll within the rows shown (after rows went away, or a resize).
pub fn clamp_scroll(view: &mut View, r: &Roster, height: u16) {
    let rows = if view.show == Show::All && view.site.is_none() && view.group.is_none() {
        r.rows.len()
    } else {
        shown(r, view).len()
    };
    view.scroll = view
        .scroll
        .min(rows.saturating_sub(body_rows(r, view, height)));
}

/// The monitor's words in ASCII only, for terminals without Unicode (a VT100, the Linux
/// console): its few symbols replaced, anything else from outside transliterated.
pub fn ascii(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '·' => "|".to_string(),
            '—' => "-".to_string(),
            '…' => "~".to_string(),
            '–' => "-".to_string(),
            '↑' => "Up".to_string(),
            '↓' => "Down".to_string(),
            c if c.is_ascii() => c.to_string(),
            c => deunicode::deunicode_char(c).unwrap_or("?").to_string(),
        })
        .collect()
}

/// Audit notices shown when the pane is open.
const AUDIT_LINES: usize = 5;

/// The lines above the column headings.
fn top_lines(r: &Roster) -> u16 {
    lines::header(r).lines().count() as u16 + 1
}

/// The audit pane's height: its heading and its notices (at least one line saying none).
fn audit_lines(r: &Roster, view: &View) -> u16 {
    if view.audit {
        1 + r.audit.len().clamp(1, AUDIT_LINES) as u16
    } else {
        0
    }
}

/// Draws `r` as `view` says; `ascii_only` for terminals without Unicode.
pub fn render(frame: &mut Frame, r: &Roster, view: &View, ascii_only: bool) {
    let a = |s: String| if ascii_only { ascii(&s) } else { s };
    let area = frame.area();
    let header = lines::header(r);
    let [top, columns, body, audit, state, foot] = Layout::vertical([
        Constraint::Length(top_lines(r)),
        Constraint::Length(1),
        Constraint::Min(1),
        Constraint::Length(audit_lines(r, view)),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    let time = crate::study::utc(r.now_ms);
    let mut lines = vec![Line::styled(
        a(format!(
            "rewardlab monitor · {}",
            &time[..19.min(time.len())].replace('T', " ")
        )),
        Style::new().add_modifier(Modifier::BOLD),
    )];
    lines.extend(header.lines().map(|l| Line::from(a(l.to_string()))));
    frame.render_widget(Paragraph::new(lines), top);
    let kept = shown(r, view);
    let layout = Columns::fit(&kept, area.width as usize);
    frame.render_widget(
        Paragraph::new(a(layout.header())).style(Style::new().add_modifier(Modifier::UNDERLINED)),
        columns,
    );
    let rows: Vec<Line> = kept
        .iter()
        .skip(view.scroll)
        .take(body.height as usize)
        .map(|row| {
            let style = if !row.flags.is_empty() {
                Style::new().add_modifier(Modifier::BOLD | Modifier::REVERSED)
            } else if row.active {
                Style::new().add_modifier(Modifier::BOLD)
            } else {
                Style::new()
            };
            Line::styled(a(layout.row(row)), style)
        })
        .collect();
    frame.render_widget(Paragraph::new(rows), body);
    if view.audit {
        let mut lines = vec![Line::styled(
            "audit log, latest refusals, take-overs and marks:",
            Style::new().add_modifier(Modifier::UNDERLINED),
        )];
        let notices = &r.audit[r.audit.len().saturating_sub(AUDIT_LINES)..];
        if notices.is_empty() {
            lines.push(Line::from("  none"));
        }
        lines.extend(notices.iter().map(|n| Line::from(a(lines::notice_text(n)))));
        frame.render_widget(Paragraph::new(lines), audit);
    }
    frame.render_widget(
        Paragraph::new(a(state_line(r, view, kept.len(), body.height))),
        state,
    );
    let keys: Vec<String> = KEYS
        .iter()
        .filter_map(|b| b.label.map(|k| format!("{k} {}", b.what)))
        .collect();
    frame.render_widget(
        Paragraph::new(a(format!(" {}", keys.join(" · "))))
            .style(Style::new().add_modifier(Modifier::DIM)),
        foot,
    );
}

/// Which rows are on the screen, of how many, and what chose them.
fn state_line(r: &Roster, view: &View, kept: usize, height: u16) -> String {
    let shown = kept.saturating_sub(view.scroll).min(height as usize);
    let mut t = format!(
        " rows {}–{} of {kept}",
        (view.scroll + 1).min(kept),
        view.scroll + shown
    );
    let mut only: Vec<String> = Vec::new();
    if view.show != Show::All {
        only.push(view.show.name().into());
    }
    if let Some(g) = view.group {
        only.push(g.name().into());
    }
    if let Some(s) = &view.site {
        only.push(format!("site {}", crate::text::printable(s)));
    }
    if !only.is_empty() {
        t += &format!(" (of {}; only {})", r.rows.len(), only.join(", "));
    }
    t + &format!(" · sorted by {}", view.sort.name())
}

/// How many rows the body shows at `height` rows of terminal for `r` and `view`.
pub fn body_rows(r: &Roster, view: &View, height: u16) -> usize {
    // The column headings, the state line and the keys.
    height.saturating_sub(top_lines(r) + 3 + audit_lines(r, view)) as usize
}
