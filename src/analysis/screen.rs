//! The analysis in the terminal, drawn with ratatui: the results table and box plots of ADE and
//! ARMSE before and after per group (as Figs. 5–6), rendered into a buffer and printed as text.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Modifier, Style};
use ratatui::text::Line as TextLine;
use ratatui::widgets::{Block, Paragraph, Widget};

use super::cohort::Cohort;
use super::stats::quantile;
use super::table::{Line, Metric, values};
use super::table_text::fitted;
use crate::study::Group;

/// A horizontal box plot of one sample on a shared scale `[0, top]`.
struct BoxRow<'a> {
    label: &'a str,
    values: &'a [f64],
    top: f64,
}

impl Widget for BoxRow<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        buf.set_string(area.x, area.y, format!("{:<16}", self.label), Style::new());
        let x0 = area.x + 17;
        let width = area.width.saturating_sub(17 + 10);
        if self.values.is_empty() || width < 4 {
            return;
        }
        let cell =
            |v: f64| x0 + ((v / self.top).clamp(0.0, 1.0) * f64::from(width - 1)).round() as u16;
        let [lo, q1, med, q3, hi] = [0.0, 0.25, 0.5, 0.75, 1.0].map(|q| quantile(self.values, q));
        for x in cell(lo)..=cell(hi) {
            buf.set_string(x, area.y, "─", Style::new());
        }
        for x in cell(q1)..=cell(q3) {
            buf.set_string(x, area.y, "▒", Style::new());
        }
        buf.set_string(cell(lo), area.y, "├", Style::new());
        buf.set_string(cell(hi), area.y, "┤", Style::new());
        buf.set_string(
            cell(med),
            area.y,
            "┃",
            Style::new().add_modifier(Modifier::BOLD),
        );
        buf.set_string(x0 + width + 1, area.y, format!("{med:>8.2}"), Style::new());
    }
}

/// How many count and how many are left out: `10 participants (5 target, 5 control); 1
/// declined consent; 2 records left out`.
pub fn counts(cohort: &Cohort) -> String {
    let count = |g: Group| cohort.participants.iter().filter(|p| p.group == g).count();
    // Those who declined consent never took part: counted apart from the records left out.
    let declined_n = cohort
        .excluded
        .iter()
        .filter(|(_, e)| *e == super::cohort::Exclusion::Declined)
        .count();
    let declined = if declined_n > 0 {
        format!("{declined_n} declined consent; ")
    } else {
        String::new()
    };
    format!(
        "{} participants ({} target, {} control); {declined}{} records left out",
        cohort.participants.len(),
        count(Group::Target),
        count(Group::Control),
        cohort.excluded.len() - declined_n
    )
}

/// The table and the box plots as text `width` columns wide.
pub fn render(cohort: &Cohort, lines: &[Line], width: u16) -> String {
    let table = fitted(lines, width);
    let mut text = counts(cohort) + "\n\n";
    text += &table;
    let plots = cohort.comparisons.len() * 2;
    let height = (plots * 7) as u16;
    let area = Rect::new(0, 0, width.max(60), height.max(1));
    let mut buf = Buffer::empty(area);
    let mut y = 0;
    for c in &cohort.comparisons {
        for metric in [Metric::Ade, Metric::Armse] {
            let rows: Vec<(String, Vec<f64>)> = Group::ALL
                .iter()
                .flat_map(|&g| {
                    [(&c.before, "pre"), (&c.after, "post")].map(|(ph, when)| {
                        (
                            format!("{} {when}", g.name()),
                            values(cohort, g, ph, metric),
                        )
                    })
                })
                .collect();
            let top = rows
                .iter()
                .flat_map(|(_, v)| v.iter().copied())
                .fold(0.0f64, f64::max)
                .max(1e-9);
            let block = Block::bordered().title(format!(
                " {} — {} (0 … {top:.1}; ┃ median) ",
                metric.name().to_uppercase(),
                c.label()
            ));
            let outer = Rect::new(0, y, area.width, 6);
            let inner = block.inner(outer);
            block.render(outer, &mut buf);
            for (k, (label, v)) in rows.iter().enumerate() {
                let row = Rect::new(inner.x, inner.y + k as u16, inner.width, 1);
                BoxRow {
                    label,
                    values: v,
                    top,
                }
                .render(row, &mut buf);
            }
            y += 7;
        }
    }
    if !cohort.excluded.is_empty() {
        let lines: Vec<TextLine> = cohort
            .excluded
            .iter()
            .map(|(p, why)| TextLine::from(format!("left out {}: {why}", p.display())))
            .collect();
        let mut extra = Buffer::empty(Rect::new(0, 0, area.width, lines.len() as u16));
        Paragraph::new(lines).render(extra.area, &mut extra);
        text += "\n";
        text += &to_text(&extra);
    }
    text += "\n";
    text += &to_text(&buf);
    text
}

fn to_text(buf: &Buffer) -> String {
    let mut out = String::new();
    for y in 0..buf.area.height {
        let row: String = (0..buf.area.width).map(|x| buf[(x, y)].symbol()).collect();
        out += row.trim_end();
        out.push('\n');
    }
    out
}
