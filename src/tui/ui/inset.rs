//! The magnified inset of a short move: the state, its arrow (and the ideal one), and the
//! target where it falls inside, drawn larger in a corner of the workspace with the zoom in
//! its title.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::widgets::canvas::Canvas;
use ratatui::widgets::{Block, Clear, Widget};

use super::theme::Theme;
use super::workspace::{Bounds, arrow, dashed_arrow, draw_target, put};
use crate::math::{State, WORKSPACE_HALF};
use crate::tui::view::{Corner, INSET_ASPECT, Inset, Workspace};

/// The inset's inner size, cells: Braille dots are about square, so 16 × 5 cells (32 × 20 dots)
/// are `INSET_ASPECT` times as wide as tall.
const WIDTH: u16 = 16;
const HEIGHT: u16 = 5;

/// Draws the inset over the workspace whose inner area is `inner`.
pub fn draw(buf: &mut Buffer, inner: Rect, v: &Workspace, inset: &Inset, t: Theme) {
    let (Some((x, u)), w, h) = (v.pair, WIDTH + 2, HEIGHT + 2) else {
        return;
    };
    if inner.width < w + 2 || inner.height < h + 2 {
        return;
    }
    let left = match inset.corner {
        Corner::TopLeft | Corner::BottomLeft => inner.x,
        Corner::TopRight | Corner::BottomRight => inner.right() - w,
    };
    let top = match inset.corner {
        Corner::TopLeft | Corner::TopRight => inner.y,
        Corner::BottomLeft | Corner::BottomRight => inner.bottom() - h,
    };
    let area = Rect::new(left, top, w, h);
    // Braille dots are about square (two across, four down a cell twice as tall as wide).
    let half = State::new(inset.half_height * INSET_ASPECT, inset.half_height);
    let zoom = (WORKSPACE_HALF / f64::from(inner.height * 4))
        / (inset.half_height / f64::from(HEIGHT * 4));
    let block = Block::bordered()
        .title(format!(" ×{zoom:.0} "))
        .border_style(t.dim());
    let inside = block.inner(area);
    Clear.render(area, buf);
    let c = inset.centre;
    Canvas::default()
        .block(block)
        .marker(Marker::Braille)
        .x_bounds([c.x - half.x, c.x + half.x])
        .y_bounds([c.y - half.y, c.y + half.y])
        .paint(|ctx| {
            draw_target(v, t, ctx);
            ctx.layer();
            if let Some(ideal) = v.ideal_arrow {
                dashed_arrow(ctx, x, x + ideal, t.canvas(Color::Blue));
            }
            arrow(ctx, x, x + u, t.canvas(Color::Red));
        })
        .render(area, buf);
    let bounds = Bounds { centre: c, half };
    put(buf, inside, &bounds, x, "●", t.you());
    if let crate::math::SkillParams::Point { target, .. } = v.skill {
        put(buf, inside, &bounds, State::from(target), "+", t.target());
    }
}
