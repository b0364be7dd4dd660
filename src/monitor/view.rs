//! The monitor drawn: the header (counts, the balance per block), a row per participant that
//! fits the terminal's width (the place column grows with it), flagged rows marked, and the
//! keys at the foot. 80×24 and up; ASCII and monochrome terminals read it the same.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout};
use ratatui::style::{Modifier, Style};
use ratatui::text::Line;
use ratatui::widgets::Paragraph;

use super::roster::{self, Roster};

/// The monitor's keys, as data: what each does, for the foot line and the help.
pub const KEYS: &[(&str, &str)] = &[("↑/↓ PgUp/PgDn", "scroll"), ("q", "quit")];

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

/// Draws `r`, its rows from `scroll`; `ascii_only` for terminals without Unicode.
pub fn render(frame: &mut Frame, r: &Roster, scroll: usize, ascii_only: bool) {
    let a = |s: String| if ascii_only { ascii(&s) } else { s };
    let area = frame.area();
    let header = roster::header(r);
    let header_lines = header.lines().count() as u16;
    let [top, columns, body, foot] = Layout::vertical([
        Constraint::Length(header_lines + 1),
        Constraint::Length(1),
        Constraint::Min(1),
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
    // 12 + 8 + 7 + 6 + 6 + 3 and the spaces between: 50 columns besides the place and the
    // flags (8 at least: `idle held`).
    let place = (area.width as usize).saturating_sub(50 + 8).clamp(16, 48);
    frame.render_widget(
        Paragraph::new(format!(
            "{:<12} {:<8} {:<place$} {:>7} {:>6} {:>6} {:>3}  {}",
            "participant", "group", "where", "answers", "in", "idle", "sit", "flags"
        ))
        .style(Style::new().add_modifier(Modifier::UNDERLINED)),
        columns,
    );
    let rows: Vec<Line> = r
        .rows
        .iter()
        .skip(scroll)
        .take(body.height as usize)
        .map(|row| {
            let style = if !row.flags.is_empty() {
                Style::new().add_modifier(Modifier::BOLD | Modifier::REVERSED)
            } else if row.active {
                Style::new().add_modifier(Modifier::BOLD)
            } else {
                Style::new()
            };
            Line::styled(a(roster::row_text(row, 12, place)), style)
        })
        .collect();
    frame.render_widget(Paragraph::new(rows), body);
    let shown = r
        .rows
        .len()
        .saturating_sub(scroll)
        .min(body.height as usize);
    let keys: Vec<String> = KEYS.iter().map(|(k, what)| format!("{k} {what}")).collect();
    frame.render_widget(
        Paragraph::new(a(format!(
            " rows {}–{} of {} · {}",
            (scroll + 1).min(r.rows.len()),
            scroll + shown,
            r.rows.len(),
            keys.join(" · ")
        )))
        .style(Style::new().add_modifier(Modifier::DIM)),
        foot,
    );
}

/// How many rows the body shows at `height` rows of terminal for `r`.
pub fn body_rows(r: &Roster, height: u16) -> usize {
    let header = roster::header(r).lines().count() as u16 + 1;
    height.saturating_sub(header + 2) as usize
}
