//! The workspace on a Braille canvas: the grid (Cartesian or polar), the target (point or line),
//! the admissible square around the state, the state and its action arrow, and trajectories.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::symbols::Marker;
use ratatui::text::Span;
use ratatui::widgets::canvas::{Canvas, Context, Line, Points, Rectangle};
use ratatui::widgets::{Block, Widget};

use super::theme::Theme;
use crate::math::{ACTION_LIMIT, SkillParams, State, WORKSPACE_HALF};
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
        Canvas::default()
            .block(Block::bordered().title(self.view.title))
            .marker(Marker::Braille)
            .x_bounds([-H, H])
            .y_bounds([-H, H])
            .paint(|ctx| paint(self.view, self.theme, ctx))
            .render(area, buf);
    }
}

fn paint(v: &Workspace, t: Theme, ctx: &mut Context) {
    // A dotted grid: light enough not to compete with the pair drawn over it.
    let grid = t.canvas(Color::DarkGray);
    let mut dots: Vec<(f64, f64)> = Vec::new();
    let ticks = (0..=20).map(|k| -H + 7.0 * f64::from(k));
    if v.polar {
        for r in [35.0, 70.0] {
            let n = (r * 0.6) as u32;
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
    ctx.layer();
    draw_target(v, t, ctx);
    for p in &v.paths {
        let shown = p.shown.min(p.points.len());
        for (k, w) in p.points[..shown].windows(2).enumerate() {
            // The ideal path dotted (every other segment): paths differ without colour too.
            if !p.ideal || k % 2 == 0 {
                segment(ctx, w[0], w[1], t.canvas(path_colour(p)));
            }
        }
        // The two ends tell the paths apart by shape, not only by colour.
        if let (Some(first), Some(last)) = (p.points.first(), p.points[..shown].last()) {
            ctx.print(first.x, first.y, "○");
            ctx.print(last.x, last.y, if p.ideal { "◆" } else { "●" });
        }
    }
    if let Some((x, u)) = v.pair {
        // The admissible actions: the square of side 2·50 around the state, cut at the walls.
        let (lo, hi) = (x.add_scalar(-ACTION_LIMIT), x.add_scalar(ACTION_LIMIT));
        let (lo, hi) = (lo.map(|c| c.max(-H)), hi.map(|c| c.min(H)));
        ctx.draw(&Rectangle::new(
            lo.x,
            lo.y,
            hi.x - lo.x,
            hi.y - lo.y,
            t.canvas(Color::Red),
        ));
        ctx.layer();
        if let Some(ideal) = v.ideal_arrow {
            // Every other stretch only, so that the two arrows differ without colour too.
            dashed_arrow(ctx, x, x + ideal, t.canvas(Color::Blue));
        }
        arrow(ctx, x, x + u, t.canvas(Color::Red));
        ctx.print(x.x, x.y, "●");
    }
}

/// Red for the robot's path, blue for the ideal one (as in the paper).
fn path_colour(p: &Trace) -> Color {
    if p.ideal { Color::Blue } else { Color::Red }
}

fn draw_target(v: &Workspace, t: Theme, ctx: &mut Context) {
    match v.skill {
        SkillParams::Point { target, .. } => {
            let [tx, ty] = target;
            ctx.print(tx, ty, Span::styled("+", t.target()));
        }
        SkillParams::Line { alpha, d, .. } => {
            let n = State::new(alpha.cos(), alpha.sin());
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
fn dashed_arrow(ctx: &mut Context, a: State, b: State, color: Color) {
    for k in (0..8).step_by(2) {
        let (s, e) = (
            a + (b - a) * (k as f64 / 8.0),
            a + (b - a) * ((k + 1) as f64 / 8.0),
        );
        segment(ctx, s, e, color);
    }
    let d = b - a;
    if d.norm() > 1e-9 {
        arrow(ctx, b - d * 0.01, b, color);
    }
}

/// An arrow from `a` to `b` with a two-stroke head.
fn arrow(ctx: &mut Context, a: State, b: State, color: Color) {
    segment(ctx, a, b, color);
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
fn segment(ctx: &mut Context, a: State, b: State, color: Color) {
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
