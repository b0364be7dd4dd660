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
    Bounds, arrow, cell_of, cells, dashed_arrow, draw_target, paint_arrow, paint_box, put,
};
use crate::math::{State, WORKSPACE_HALF};
use crate::tui::view::{Corner, INSET_ASPECT, Inset, Workspace};

/// The inset's inner size, cells: Braille dots are about square, so 16 × 5 cells (32 × 20 dots)
/// are `INSET_ASPECT` times as wide as tall.
const WIDTH: u16 = 16;
const HEIGHT: u16 = 5;

/// Where the inset goes: the first place of its size that hides none of the marks the legend
/// promises (the box of biggest moves, the arrows, the target) and keeps a cell clear of the
/// hand, trying the corners first, then every place row by row. Where there is none (a large
/// box on a small screen), its corner ([`Inset::corner`]: the one hiding least of the box).
fn place(inner: Rect, v: &Workspace, inset: &Inset, t: Theme, (w, h): (u16, u16)) -> Rect {
    let mut protected = cells(inner, &|ctx| paint_box(v, t, ctx));
    protected.extend(cells(inner, &|ctx| paint_arrow(v, t, ctx, false)));
    protected.extend(cells(inner, &|ctx| paint_arrow(v, t, ctx, true)));
    protected.extend(cells(inner, &|ctx| draw_target(v, t, ctx)));
    let bounds = Bounds {
        centre: State::zeros(),
        half: State::new(WORKSPACE_HALF, WORKSPACE_HALF),
    };
    let mut marks: Vec<(u16, u16, u16)> = Vec::new();
    if let Some((x, _)) = v.pair
        && let Some((cx, cy)) = cell_of(inner, &bounds, x)
    {
        marks.push((cx, cy, 1));
    }
    if let crate::math::SkillParams::Point { target, .. } = v.skill
        && let Some((cx, cy)) = cell_of(inner, &bounds, State::from(target))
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
    let at = |left: u16, top: u16| Rect::new(left, top, w, h);
    let (x0, x1, y0, y1) = (inner.x, inner.right() - w, inner.y, inner.bottom() - h);
    let corner = |c: Corner| match c {
        Corner::TopLeft => at(x0, y0),
        Corner::TopRight => at(x1, y0),
        Corner::BottomLeft => at(x0, y1),
        Corner::BottomRight => at(x1, y1),
    };
    let corners = [
        Corner::TopLeft,
        Corner::TopRight,
        Corner::BottomLeft,
        Corner::BottomRight,
    ];
    let anywhere = (y0..=y1).flat_map(|y| (x0..=x1).map(move |x| at(x, y)));
    corners
        .into_iter()
        .map(corner)
        .chain(anywhere)
        .find(|&r| clear(r))
        .unwrap_or_else(|| corner(inset.corner))
}

/// Draws the inset over the workspace whose inner area is `inner`.
pub fn draw(buf: &mut Buffer, inner: Rect, v: &Workspace, inset: &Inset, t: Theme) {
    let (Some((x, u)), w, h) = (v.pair, WIDTH + 2, HEIGHT + 2) else {
        return;
    };
    if inner.width < w + 2 || inner.height < h + 2 {
        return;
    }
    let area = place(inner, v, inset, t, (w, h));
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::SkillParams;
    use crate::tui::view::Workspace;

    #[test]
    fn the_inset_hides_no_part_of_the_box_where_a_place_for_it_is_clear() {
        // The hand at (-40, 50): its box, cut at the walls, is [-70, 10] × [0, 70], the top left
        // of the workspace, where the inset was asked for; the bottom left is clear of it.
        let x = State::new(-40.0, 50.0);
        let v = Workspace {
            skill: SkillParams::S1,
            polar: false,
            pair: Some((x, State::new(-5.0, -5.0))),
            ideal_arrow: None,
            paths: Vec::new(),
            title: String::new(),
            inset: Some(Inset {
                centre: x,
                half_height: 8.0,
                corner: Corner::TopLeft,
            }),
            grid_dot_mm: 7.0,
        };
        let t = Theme {
            color: false,
            ascii: false,
        };
        let area = Rect::new(0, 0, 38, 18);
        let inner = Rect::new(1, 1, 36, 16);
        let mut buf = Buffer::empty(area);
        super::super::workspace::Drawn { view: &v, theme: t }.render(area, &mut buf);
        let placed = place(
            inner,
            &v,
            v.inset.as_ref().unwrap(),
            t,
            (WIDTH + 2, HEIGHT + 2),
        );
        let boxed = cells(inner, &|ctx| paint_box(&v, t, ctx));
        assert!(
            !boxed
                .iter()
                .any(|&(cx, cy)| placed.contains((cx, cy).into())),
            "the inset at {placed:?} hides part of the box"
        );
        assert_eq!(
            placed.as_position(),
            (inner.x, inner.bottom() - HEIGHT - 2).into()
        );
    }
}
