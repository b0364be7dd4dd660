//! Drawing the panel beside the workspace: its rows, each piece in its role's style, wrapped.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span, Text};
use ratatui::widgets::{Block, Paragraph, Wrap};

use super::theme::Theme;
use crate::tui::view::Row;

/// Draws the rows in a bordered box over `area`, taken down into `room` as far as the rows
/// need when they are more than `area` holds.
pub fn draw(frame: &mut Frame, area: Rect, room: Rect, rows: &[Row], t: Theme) {
    let panel = paragraph(rows, t);
    let height = needed(&panel, area.width).clamp(area.height, room.height.max(area.height));
    frame.render_widget(panel, Rect { height, ..area });
}

/// The rows, wrapped, in their box.
fn paragraph(rows: &[Row], t: Theme) -> Paragraph<'static> {
    Paragraph::new(Text::from(styled(rows, t)))
        .wrap(Wrap { trim: true })
        .block(Block::bordered())
}

/// The rows the box needs at `width` (its border included), wrapped as it is drawn.
fn needed(panel: &Paragraph, width: u16) -> u16 {
    let lines = panel.line_count(width.saturating_sub(2));
    u16::try_from(lines).unwrap_or(u16::MAX)
}

/// Whether `rows` fit whole in `room`, as [`draw`] wraps them.
#[cfg(test)]
pub(crate) fn fits(rows: &[Row], room: Rect, t: Theme) -> bool {
    needed(&paragraph(rows, t), room.width) <= room.height
}

/// The rows as lines, each piece in its role's style.
pub fn styled(rows: &[Row], t: Theme) -> Vec<Line<'static>> {
    rows.iter()
        .map(|row| {
            Line::from(
                row.iter()
                    .map(|p| Span::styled(t.words(&p.text).into_owned(), t.style(p.role)))
                    .collect::<Vec<_>>(),
            )
        })
        .collect()
}
