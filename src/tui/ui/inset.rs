//! The magnified inset of a short move: the state, its arrow (and the ideal one), and the
//! target where it falls inside, drawn larger with the zoom in its title, where it hides none of
//! the marks the legend promises (or, where no such place exists, in the corner that hides the
//! least of them).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::widgets::canvas::Canvas;
use ratatui::widgets::{Block, Clear, Widget};

use super::theme::Theme;
use super::workspace::{
    Bounds, Painter, arrow, ascii_heads, cell_of, cells, cells_within, dashed_arrow, draw_target,
    paint_arrow, paint_box, put,
};
use crate::math::{State, WORKSPACE_HALF};
use crate::tui::view::{INSET_SIZES, Inset, MIN_ZOOM, Wanted, Workspace, zoom};

/// Where the inset goes on the workspace whose inner area is `canvas`: of the sizes that
/// magnify at least [`MIN_ZOOM`] times, largest first, the first place that hides none of the
/// marks the legend promises (the box of biggest moves, the arrows, the target) and keeps a
/// cell clear of the hand, trying the corners first, then every place row by row. None where
/// there is none: the inset is then left out (and the panel says so), never drawn over a mark.
pub fn placed(canvas: Rect, v: &Workspace, wanted: Wanted) -> Option<Inset> {
    let t = Theme {
        color: false,
        ascii: false,
    };
    let mut protected = cells(canvas, &|ctx| paint_box(v, t, ctx));
    protected.extend(cells(canvas, &|ctx| paint_arrow(v, t, ctx, false)));
    protected.extend(cells(canvas, &|ctx| paint_arrow(v, t, ctx, true)));
    protected.extend(cells(canvas, &|ctx| draw_target(v, t, ctx)));
    let bounds = Bounds {
        centre: State::zeros(),
        half: State::new(WORKSPACE_HALF, WORKSPACE_HALF),
    };
    let mut marks: Vec<(u16, u16, u16)> = Vec::new();
    if let Some((x, _)) = v.pair
        && let Some((cx, cy)) = cell_of(canvas, &bounds, x)
    {
        marks.push((cx, cy, 1));
    }
    if let crate::math::SkillParams::Point { target, .. } = v.skill
        && let Some((cx, cy)) = cell_of(canvas, &bounds, State::from(target))
    {
        marks.push((cx, cy, 0));
    }
    let clear = |r: Rect| {
        let hides = |x: u16, y: u16, margin: u16| {
            x + margin >= r.left()
                && x < r.right() + margin
                && y + margin >= r.top()
                && y < r.bottom() + margin
        };
        !protected.iter().any(|&(x, y)| hides(x, y, 0))
            && !marks.iter().any(|&(x, y, m)| hides(x, y, m))
    };
    INSET_SIZES.into_iter().find_map(|(cols, rows)| {
        let zoom = zoom(canvas, rows, wanted.half_height);
        let (w, h) = (cols + 2, rows + 2);
        if zoom < MIN_ZOOM || canvas.width < w + 2 || canvas.height < h + 2 {
            return None;
        }
        let at = |left: u16, top: u16| Rect::new(left, top, w, h);
        let (x0, x1, y0, y1) = (canvas.x, canvas.right() - w, canvas.y, canvas.bottom() - h);
        let corners = [at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1)];
        let anywhere = (y0..=y1).flat_map(move |y| (x0..=x1).map(move |x| at(x, y)));
        let area = corners.into_iter().chain(anywhere).find(|&r| clear(r))?;
        Some(Inset {
            centre: wanted.centre,
            half_height: wanted.half_height,
            area,
            zoom,
        })
    })
}

/// The inset's frame in ASCII: `[`, `]` and `=`, which no mark inside the workspace uses (the
/// box-drawing frame's `+` corners would read as the target, its `|` and `-` as a line).
const ASCII_FRAME: ratatui::symbols::border::Set = ratatui::symbols::border::Set {
    top_left: "[",
    top_right: "]",
    bottom_left: "[",
    bottom_right: "]",
    vertical_left: "[",
    vertical_right: "]",
    horizontal_top: "=",
    horizontal_bottom: "=",
};

/// In ASCII, the inset's marks as the workspace's are: the target line as it runs, the ideal
/// arrow `:`, the move `*`, each tip its head.
fn ascii_marks(buf: &mut Buffer, inside: Rect, bounds: &Bounds, v: &Workspace, t: Theme) {
    let Some((x, u)) = v.pair else { return };
    let line = match v.skill {
        crate::math::SkillParams::Line { alpha, .. } => crate::tui::view::line_glyph(alpha),
        crate::math::SkillParams::Point { .. } => " ",
    };
    let ideal = |ctx: &mut ratatui::widgets::canvas::Context| {
        if let Some(a) = v.ideal_arrow {
            dashed_arrow(ctx, x, x + a, t.canvas(Color::Blue));
        }
    };
    let kinds: [(&Painter, &str); 3] = [
        (&|ctx| draw_target(v, t, ctx), super::ascii::cell(line)),
        (&ideal, super::ascii::cell("╍")),
        (
            &|ctx| arrow(ctx, x, x + u, t.canvas(Color::Red)),
            super::ascii::cell("━"),
        ),
    ];
    for (paint, glyph) in kinds {
        for c in cells_within(inside, bounds, paint) {
            buf[c].set_symbol(glyph);
        }
    }
    ascii_heads(buf, inside, bounds, v);
}

/// Draws the inset where [`placed`] put it, over the workspace.
pub fn draw(buf: &mut Buffer, v: &Workspace, inset: &Inset, t: Theme) {
    let Some((x, u)) = v.pair else {
        return;
    };
    let area = inset.area;
    let (cols, rows) = (area.width.saturating_sub(2), area.height.saturating_sub(2));
    // Braille dots are about square (two across, four down a cell twice as tall as wide).
    let aspect = f64::from(cols * 2) / f64::from(rows * 4);
    let half = State::new(inset.half_height * aspect, inset.half_height);
    let mut block = Block::bordered()
        .title(format!(" ×{:.0} ", inset.zoom))
        .border_style(t.dim());
    if t.ascii {
        block = block.border_set(ASCII_FRAME);
    }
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
    if t.ascii {
        ascii_marks(buf, inside, &bounds, v, t);
    }
    put(buf, inside, &bounds, x, "●", t.you());
    if let crate::math::SkillParams::Point { target, .. } = v.skill {
        put(buf, inside, &bounds, State::from(target), "+", t.target());
    }
}
