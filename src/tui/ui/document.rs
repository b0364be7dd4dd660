//! Drawing a step around the phases across the whole window: its title, the document or the
//! question scrolled as the model says, a mark when more is below, the notice and the keys.

use crate::tui::words::Word;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Text};
use ratatui::widgets::{Block, Padding, Paragraph};

use super::theme::Theme;
use crate::study::Session;
use crate::tui::update::Model;
use crate::tui::view;

/// Draws the step on screen.
pub fn draw(frame: &mut Frame, m: &Model, t: Theme, s: &Session, header: &str, keys: &str) {
    let area = frame.area();
    let row = |y: u16, h: u16| Rect::new(area.x, y, area.width, h);
    let bottom = area.y + area.height;
    frame.render_widget(
        Line::styled(t.words(header).into_owned(), t.strong()),
        row(area.y, 1),
    );
    let (width, height) = view::body_size(area.width, area.height);
    let w = m.words();
    let (rows, focus) = view::document_page(s, width, w);
    // A question is kept scrolled to its focus; a document where the participant scrolled it.
    let scroll = match focus {
        Some(f) => u16::try_from(f.saturating_sub(usize::from(height).saturating_sub(1)))
            .unwrap_or(u16::MAX),
        None => m.scroll(),
    };
    let more = rows.len() > usize::from(scroll) + usize::from(height);
    let lines = super::panel::styled(&rows, t);
    let mut block = Block::bordered().padding(Padding::horizontal(1));
    if more {
        let more = t.words(w.get(Word::StepMoreBelow)).into_owned();
        block = block.title_bottom(Line::styled(more, t.strong()));
    }
    frame.render_widget(
        Paragraph::new(Text::from(lines))
            .scroll((scroll, 0))
            .block(block),
        row(area.y + 1, area.height.saturating_sub(3)),
    );
    if let Some(n) = m.notice() {
        frame.render_widget(
            Line::styled(t.words(n).into_owned(), t.you()),
            row(bottom - 2, 1),
        );
    }
    frame.render_widget(Line::styled(keys.to_string(), t.dim()), row(bottom - 1, 1));
}
