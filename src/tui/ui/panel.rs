//! Drawing the panel beside the workspace: its rows, each piece in its role's style, wrapped.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span, Text};
use ratatui::widgets::{Block, Paragraph, Wrap};

use super::theme::Theme;
use crate::tui::view::Row;

/// Draws the rows in a bordered box.
pub fn draw(frame: &mut Frame, area: Rect, rows: &[Row], t: Theme) {
    let lines = styled(rows, t);
    frame.render_widget(
        Paragraph::new(Text::from(lines))
            .wrap(Wrap { trim: true })
            .block(Block::bordered()),
        area,
    );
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
