//! The workspace on a Braille canvas: the grid (Cartesian or polar), the target (point or line),
//! the admissible square around the state, the state and its action arrow, and trajectories.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::style::{Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::widgets::canvas::{Canvas, Context, Line, Points, Rectangle};
use ratatui::widgets::{Block, Widget};

use super::theme::Theme;
use crate::math::{ACTION_LIMIT, SkillParams, State, WORKSPACE_HALF};
pub(crate) use crate::tui::layout::{Bounds, plane_cell as cell_of};
use crate::tui::view::{Trace, Workspace};

const H: f64 = WORKSPACE_HALF;

/// The workspace drawn in a theme.
#[derive(Debug, Clone, Copy)]
pub struct Drawn<'a> {
    /// What to draw.
    pub view: &'a Workspace,
    /// Colours.
    pub theme: Theme,
}

impl Widget for Drawn<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let block = Block::bordered().title(self.view.title.as_str());
        let inner = block.inner(area);
        Canvas::default()
            .block(block)
            .marker(Marker::Braille)
            .x_bounds([-H, H])
            .y_bounds([-H, H])
            .paint(|ctx| paint(self.view, self.theme, ctx))
            .render(area, buf);
        if !self.theme.color {
            emphasise(buf, inner, self.view, self.theme);
        }
        if self.theme.ascii {
            ascii_marks(buf, inner, self.view, self.theme);
        }
        let bounds = Bounds {
            centre: State::zeros(),
            half: State::new(H, H),
        };
        let mut placed: Vec<Placed> = glyphs(self.view, self.theme)
            .into_iter()
            .filter_map(|(at, glyph, style)| Some((cell_of(inner, &bounds, at)?, glyph, style)))
            .collect();
        make_room(&mut placed, inner);
        for ((x, y), glyph, style) in placed {
            let cell = &mut buf[(x, y)];
            // A glyph is a mark, never the grid under it: bold without colour (see `emphasise`).
            cell.modifier.remove(Modifier::DIM);
            cell.set_symbol(glyph).set_style(style);
            if !self.theme.color {
                cell.modifier.insert(Modifier::BOLD);
            }
        }
    }
}

/// Without colour, intensity tells the drawing's parts apart: the grid's cells dim, the cells of
/// the target line, the paths, the box and the arrows bold, so the move and the state stand out.
fn emphasise(buf: &mut Buffer, inner: Rect, v: &Workspace, t: Theme) {
    let marks = cells(inner, &|ctx| paint_marks(v, t, ctx));
    for c in cells(inner, &|ctx| paint_grid(v, t, ctx)).difference(&marks) {
        buf[*c].modifier.insert(Modifier::DIM);
    }
    for c in marks {
        buf[c].modifier.insert(Modifier::BOLD);
    }
}

/// The cells of `inner` that `paint` draws on, the whole workspace shown.
pub(crate) fn cells(
    inner: Rect,
    paint: &dyn Fn(&mut Context),
) -> std::collections::HashSet<(u16, u16)> {
    let whole = Bounds {
        centre: State::zeros(),
        half: State::new(H, H),
    };
    cells_within(inner, &whole, paint)
}

/// The cells of `inner` that `paint` draws on, showing the part of the plane `b`.
pub(super) fn cells_within(
    inner: Rect,
    b: &Bounds,
    paint: &dyn Fn(&mut Context),
) -> std::collections::HashSet<(u16, u16)> {
    let mut scratch = Buffer::empty(inner);
    Canvas::default()
        .marker(Marker::Braille)
        .x_bounds([b.centre.x - b.half.x, b.centre.x + b.half.x])
        .y_bounds([b.centre.y - b.half.y, b.centre.y + b.half.y])
        .paint(|ctx| paint(ctx))
        .render(inner, &mut scratch);
    let mut filled = std::collections::HashSet::new();
    for y in inner.top()..inner.bottom() {
        for x in inner.left()..inner.right() {
            let s = scratch[(x, y)].symbol();
            if s != " " && s != "\u{2800}" {
                filled.insert((x, y));
            }
        }
    }
    filled
}

/// Something that paints on the workspace's canvas.
pub(super) type Painter<'a> = dyn Fn(&mut Context) + 'a;

/// In ASCII, each kind of mark is drawn with the character its legend shows (through
/// [`super::ascii::cell`]): the grid `.`, the box of biggest moves `#` (□), the paths and the
/// move `*` (━) or, the ideal ones, `:` (╍), the target line as it runs (`|`, `-`, `/`, `\`),
/// and each arrow's tip its head (`>`, `<`, `^`, `v`, as the legend's `━▶`). Later kinds win a
/// shared cell.
fn ascii_marks(buf: &mut Buffer, inner: Rect, v: &Workspace, t: Theme) {
    let line = match v.skill {
        SkillParams::Line { alpha, .. } => crate::tui::view::line_glyph(alpha),
        SkillParams::Point { .. } => " ",
    };
    let you = super::ascii::cell("━");
    let ideal = super::ascii::cell("╍");
    let kinds: [(&Painter, &str); 7] = [
        (&|ctx| paint_grid(v, t, ctx), "."),
        (&|ctx| paint_box(v, t, ctx), super::ascii::cell("□")),
        (&|ctx| draw_target(v, t, ctx), super::ascii::cell(line)),
        (&|ctx| paint_paths(v, t, ctx, true), ideal),
        (&|ctx| paint_paths(v, t, ctx, false), you),
        (&|ctx| paint_arrow(v, t, ctx, true), ideal),
        (&|ctx| paint_arrow(v, t, ctx, false), you),
    ];
    for (paint, glyph) in kinds {
        for c in cells(inner, paint) {
            buf[c].set_symbol(glyph);
        }
    }
    let bounds = Bounds {
        centre: State::zeros(),
        half: State::new(H, H),
    };
    ascii_heads(buf, inner, &bounds, v);
}

/// The tips of the arrows in ASCII: each its head glyph (the ideal one first, so that the
/// participant's wins a shared cell).
pub(super) fn ascii_heads(buf: &mut Buffer, inner: Rect, bounds: &Bounds, v: &Workspace) {
    let Some((x, u)) = v.pair else { return };
    for a in v.ideal_arrow.into_iter().chain([u]) {
        let head = super::ascii::cell(crate::tui::view::head_glyph(a));
        if let Some(c) = cell_of(inner, bounds, x + a) {
            buf[c].set_symbol(head);
        }
    }
}

/// A glyph on its cell.
type Placed = ((u16, u16), &'static str, Style);

/// The legend promises both "● now" and "◆ its end": where the ideal path's end falls on the
/// cell of a ● (the robot's end, the hand), the ◆ moves beside it on the same row (right, else
/// left; a free cell first), rather than hide it or be hidden, and the legend says so
/// (`view::ends_meet`). Never to another row: a row is 9 mm of the workspace at 80×24, a column 4.
fn make_room(placed: &mut [Placed], inner: Rect) {
    for i in 0..placed.len() {
        let (cell, glyph, _) = placed[i];
        let covered = |p: &[Placed], c: (u16, u16)| p.iter().any(|q| q.0 == c && q.1 == "●");
        if glyph != "◆" || !covered(placed, cell) {
            continue;
        }
        let y = cell.1;
        let beside: Vec<(u16, u16)> = [cell.0.checked_add(1), cell.0.checked_sub(1)]
            .into_iter()
            .flatten()
            .filter(|cx| (inner.left()..inner.right()).contains(cx))
            .map(|cx| (cx, y))
            .collect();
        let free = beside
            .iter()
            .find(|&&c| !placed.iter().any(|q| q.0 == c))
            .or(beside.first());
        if let Some(&c) = free {
            placed[i].0 = c;
        }
    }
}

/// Writes a glyph on the cell of its point.
pub(super) fn put(buf: &mut Buffer, inner: Rect, b: &Bounds, at: State, glyph: &str, style: Style) {
    if let Some((x, y)) = cell_of(inner, b, at) {
        buf[(x, y)].set_symbol(glyph).set_style(style);
    }
}

/// The glyphs over the drawing: the target point, each path's ends, the state.
pub(super) fn glyphs(v: &Workspace, t: Theme) -> Vec<(State, &'static str, Style)> {
    let mut out = Vec::new();
    if let SkillParams::Point { target, .. } = v.skill {
        out.push((State::from(target), "+", t.target()));
    }
    for p in &v.paths {
        let shown = p.shown.min(p.points.len());
        // The two ends tell the paths apart by shape, not only by colour.
        if let (Some(&first), Some(&last)) = (p.points.first(), p.points[..shown].last()) {
            let style = if p.ideal { t.ideal() } else { t.you() };
            out.push((first, "○", style));
            out.push((last, if p.ideal { "◆" } else { "●" }, style));
        }
    }
    if let Some((x, _)) = v.pair {
        out.push((x, "●", t.you()));
    }
    out
}

fn paint(v: &Workspace, t: Theme, ctx: &mut Context) {
    paint_grid(v, t, ctx);
    ctx.layer();
    paint_marks(v, t, ctx);
}

/// The grid: dotted lines 35 mm apart (or the polar rings and rays).
fn paint_grid(v: &Workspace, t: Theme, ctx: &mut Context) {
    // A dotted grid: light enough not to compete with the pair drawn over it.
    let grid = t.canvas(Color::DarkGray);
    let mut dots: Vec<(f64, f64)> = Vec::new();
    let step = v.grid_dot_mm;
    let count = (2.0 * H / step).round() as u32;
    let ticks = (0..=count).map(|k| -H + step * f64::from(k));
    if v.polar {
        for r in [35.0, 70.0] {
            // Denser round the circle as the lines' dots are (0.6 a mm at 7 mm).
            let n = (r * 0.6 * 7.0 / step) as u32;
            dots.extend((0..n).map(|k| {
                let a = std::f64::consts::TAU * f64::from(k) / f64::from(n);
                (r * a.cos(), r * a.sin())
            }));
        }
        for k in 0..4 {
            let a = std::f64::consts::FRAC_PI_4 * f64::from(k);
            dots.extend(ticks.clone().map(|s| (s * a.cos(), s * a.sin())));
        }
    } else {
        for g in [-35.0, 0.0, 35.0] {
            dots.extend(ticks.clone().map(|s| (g, s)));
            dots.extend(ticks.clone().map(|s| (s, g)));
        }
    }
    ctx.draw(&Points::new(&dots, grid));
}

/// Everything drawn over the grid: the target line, the paths, the box and the arrows.
fn paint_marks(v: &Workspace, t: Theme, ctx: &mut Context) {
    draw_target(v, t, ctx);
    paint_paths(v, t, ctx, true);
    paint_paths(v, t, ctx, false);
    paint_box(v, t, ctx);
    ctx.layer();
    paint_arrow(v, t, ctx, true);
    paint_arrow(v, t, ctx, false);
}

/// The robot's paths (`ideal`: the ideal policy's, dotted).
fn paint_paths(v: &Workspace, t: Theme, ctx: &mut Context, ideal: bool) {
    for p in v.paths.iter().filter(|p| p.ideal == ideal) {
        let shown = p.shown.min(p.points.len());
        for (k, w) in p.points[..shown].windows(2).enumerate() {
            // The ideal path dotted (every other segment): paths differ without colour too.
            if !p.ideal || k % 2 == 0 {
                segment(ctx, w[0], w[1], t.canvas(path_colour(p)));
            }
        }
    }
}

/// The admissible actions: the square of side 2·50 around the state, cut at the walls.
pub(crate) fn paint_box(v: &Workspace, t: Theme, ctx: &mut Context) {
    if let Some((x, _)) = v.pair {
        let (lo, hi) = (x.add_scalar(-ACTION_LIMIT), x.add_scalar(ACTION_LIMIT));
        let (lo, hi) = (lo.map(|c| c.max(-H)), hi.map(|c| c.min(H)));
        ctx.draw(&Rectangle::new(
            lo.x,
            lo.y,
            hi.x - lo.x,
            hi.y - lo.y,
            t.canvas(Color::Red),
        ));
    }
}

/// The move's arrow from the state (`ideal`: the ideal move's, dashed).
pub(crate) fn paint_arrow(v: &Workspace, t: Theme, ctx: &mut Context, ideal: bool) {
    let Some((x, u)) = v.pair else { return };
    match (ideal, v.ideal_arrow) {
        // Every other stretch only, so that the two arrows differ without colour too.
        (true, Some(a)) => dashed_arrow(ctx, x, x + a, t.canvas(Color::Blue)),
        (true, None) => {}
        (false, _) => arrow(ctx, x, x + u, t.canvas(Color::Red)),
    }
}

/// Red for the robot's path, blue for the ideal one (as in the paper).
fn path_colour(p: &Trace) -> Color {
    if p.ideal { Color::Blue } else { Color::Red }
}

pub(super) fn draw_target(v: &Workspace, t: Theme, ctx: &mut Context) {
    match v.skill {
        // The point's `+` is a glyph on its cell (see `glyphs`).
        SkillParams::Point { .. } => {}
        SkillParams::Line { alpha, d, .. } => {
            // cos π is not exactly −1 nor sin π 0: the tiny remainders would tilt a vertical
            // line by a dot where it crosses a cell's middle.
            let snap = |c: f64| if c.abs() < 1e-12 { 0.0 } else { c };
            let n = State::new(snap(alpha.cos()), snap(alpha.sin()));
            let along = State::new(-n.y, n.x);
            let on = -n * d;
            segment(
                ctx,
                on - along * 3.0 * H,
                on + along * 3.0 * H,
                t.canvas(Color::Green),
            );
        }
    }
}

/// A dashed arrow: eight stretches, every other one drawn, and the head.
pub(super) fn dashed_arrow(ctx: &mut Context, a: State, b: State, color: Color) {
    for k in (0..8).step_by(2) {
        let (s, e) = (
            a + (b - a) * (k as f64 / 8.0),
            a + (b - a) * ((k + 1) as f64 / 8.0),
        );
        segment(ctx, s, e, color);
    }
    head(ctx, a, b, color);
}

/// An arrow from `a` to `b` with a two-stroke head.
pub(super) fn arrow(ctx: &mut Context, a: State, b: State, color: Color) {
    segment(ctx, a, b, color);
    head(ctx, a, b, color);
}

/// The two strokes of an arrow's head at `b`, a third of its length (at most 7 mm).
fn head(ctx: &mut Context, a: State, b: State, color: Color) {
    let d = b - a;
    let len = d.norm();
    if len < 1e-9 {
        return;
    }
    let head = (len / 3.0).min(7.0);
    let back = -d / len * head;
    for angle in [0.45f64, -0.45] {
        let (s, c) = angle.sin_cos();
        let wing = State::new(back.x * c - back.y * s, back.x * s + back.y * c);
        segment(ctx, b, b + wing, color);
    }
}

/// A segment cut to the workspace (Liang–Barsky), so nothing is drawn outside the grid.
pub(super) fn segment(ctx: &mut Context, a: State, b: State, color: Color) {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x + H),
        (d.x, H - a.x),
        (-d.y, a.y + H),
        (d.y, H - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 <= t1 {
        let (s, e) = (a + d * t0, a + d * t1);
        ctx.draw(&Line::new(s.x, s.y, e.x, e.y, color));
    }
}

#[cfg(test)]
mod tests;
