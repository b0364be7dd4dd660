//! Where each part of the screen goes, as pure functions of the terminal's size, shared by the
//! drawing and by the mapping of mouse clicks onto the slider.

use ratatui::layout::Rect;

use crate::math::State;

use crate::study::protocol::SliderSpec;

/// The smallest terminal the session is drawn in.
pub const MIN_WIDTH: u16 = 80;
/// The smallest terminal the session is drawn in.
pub const MIN_HEIGHT: u16 = 24;
/// Columns left of the slider track (its label).
const LABEL: u16 = 8;
/// Columns right of the slider track (its value).
const VALUE: u16 = 9;

/// The parts of the session screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Areas {
    /// Phase and progress.
    pub header: Rect,
    /// The workspace drawing.
    pub canvas: Rect,
    /// Instructions, legend, feedback.
    pub panel: Rect,
    /// The reward slider (three rows).
    pub slider: Rect,
    /// A notice line.
    pub status: Rect,
    /// The key reminder line.
    pub keys: Rect,
}

impl Areas {
    /// The most the panel may take: down over the answer's rows where nothing is answered (the
    /// robot's screen, instructions), so that its last line is never cut off at 80×24.
    pub fn panel_room(&self, answering: bool) -> Rect {
        if answering {
            self.panel
        } else {
            let bottom = self.slider.y + self.slider.height;
            Rect::new(
                self.panel.x,
                self.panel.y,
                self.panel.width,
                bottom - self.panel.y,
            )
        }
    }
}

/// Whether the terminal is big enough.
pub fn fits(area: Rect) -> bool {
    area.width >= MIN_WIDTH && area.height >= MIN_HEIGHT
}

/// The spacing of the grid's dots, mm: 7 mm, halved while that would leave more than four
/// Braille dots between them on the workspace drawn in `area` (at 120×40 a 7 mm grid is a
/// scatter of lone dots, not lines). The grid's lines stay 35 mm apart.
pub fn grid_dot_mm(area: Rect) -> f64 {
    let canvas = areas(area).canvas;
    // Inside the frame: two dots across and four down per cell, over 140 mm.
    let dots = f64::from(canvas.width.saturating_sub(2) * 2)
        .max(f64::from(canvas.height.saturating_sub(2) * 4));
    let per_mm = dots / (2.0 * crate::math::WORKSPACE_HALF);
    let mut spacing = 7.0;
    while spacing * per_mm > 4.0 && spacing > 0.5 {
        spacing /= 2.0;
    }
    spacing
}

/// The session screen's parts in `area` (at least 80×24).
pub fn areas(area: Rect) -> Areas {
    let row = |y: u16, h: u16| Rect::new(area.x, y, area.width, h);
    let bottom = area.y + area.height;
    let body_h = area.height.saturating_sub(6);
    let body = row(area.y + 1, body_h);
    // Terminal cells are about twice as tall as wide: two columns per row keeps it square.
    let canvas_w = (body_h * 2 + 2).min(body.width * 3 / 5);
    Areas {
        header: row(area.y, 1),
        canvas: Rect::new(body.x, body.y, canvas_w, body_h),
        panel: Rect::new(body.x + canvas_w, body.y, body.width - canvas_w, body_h),
        slider: row(bottom - 5, 3),
        status: row(bottom - 2, 1),
        keys: row(bottom - 1, 1),
    }
}

/// The slider's track (the cells between its label and its value) on row `row` of the slider.
pub fn track(slider: Rect, row: u16) -> Rect {
    Rect::new(
        slider.x + LABEL,
        slider.y + row,
        slider.width.saturating_sub(LABEL + VALUE),
        1,
    )
}

/// The track cell of a value.
pub fn cell_of(track: Rect, scale: &SliderSpec, value: f64) -> u16 {
    let frac = ((value - scale.min) / (scale.max - scale.min)).clamp(0.0, 1.0);
    (frac * f64::from(track.width.saturating_sub(1))).round() as u16
}

/// The value a click at (col, row) sets, when it falls on the participant's slider track:
/// the track's cells span the scale, rounded to the fine step.
pub fn slider_value_at(area: Rect, scale: &SliderSpec, col: u16, row: u16) -> Option<f64> {
    if !fits(area) {
        return None;
    }
    let t = track(areas(area).slider, 0);
    if row != t.y || col < t.x || col >= t.x + t.width || t.width < 2 {
        return None;
    }
    let frac = f64::from(col - t.x) / f64::from(t.width - 1);
    let v = scale.min + frac * (scale.max - scale.min);
    Some(((v - scale.min) / scale.fine).round() * scale.fine + scale.min)
}

/// The workspace point (mm) under a click at (col, row) on the canvas, inside its border.
pub fn canvas_point(area: Rect, col: u16, row: u16) -> Option<crate::math::State> {
    if !fits(area) {
        return None;
    }
    let c = areas(area).canvas;
    let inner = Rect::new(
        c.x + 1,
        c.y + 1,
        c.width.saturating_sub(2),
        c.height.saturating_sub(2),
    );
    if col < inner.x
        || col >= inner.x + inner.width
        || row < inner.y
        || row >= inner.y + inner.height
    {
        return None;
    }
    let h = crate::math::WORKSPACE_HALF;
    let fx = (f64::from(col - inner.x) + 0.5) / f64::from(inner.width);
    let fy = (f64::from(row - inner.y) + 0.5) / f64::from(inner.height);
    Some(crate::math::State::new(-h + 2.0 * h * fx, h - 2.0 * h * fy))
}

/// The part of the plane a canvas shows: its centre and half-extents, mm.
pub struct Bounds {
    /// Its centre, mm.
    pub centre: State,
    /// Half its width and height, mm.
    pub half: State,
}

/// The cell holding the point, by the canvas's own mapping of points to Braille dots (rounded,
/// two dots across and four down per cell), so that a glyph sits on its point's dots.
/// `None` outside the bounds.
pub fn plane_cell(inner: Rect, b: &Bounds, p: State) -> Option<(u16, u16)> {
    let rel = p - b.centre;
    if rel.x.abs() > b.half.x || rel.y.abs() > b.half.y || inner.width == 0 || inner.height == 0 {
        return None;
    }
    let dots = |cells: u16, per: f64| f64::from(cells) * per - 1.0;
    let dx = ((rel.x + b.half.x) * dots(inner.width, 2.0) / (2.0 * b.half.x)).round();
    let dy = ((b.half.y - rel.y) * dots(inner.height, 4.0) / (2.0 * b.half.y)).round();
    Some((inner.x + (dx as u16) / 2, inner.y + (dy as u16) / 4))
}

#[cfg(test)]
mod grid_tests {
    use super::*;

    #[test]
    fn the_grid_keeps_its_dots_a_few_braille_dots_apart_at_any_size() {
        // 80×24: a canvas of 38×18 cells, 36×16 inside: 72 dots across 140 mm, 3.6 per 7 mm.
        assert_eq!(grid_dot_mm(Rect::new(0, 0, 80, 24)), 7.0);
        // 120×40: 70×34 cells, 68×32 inside: 136 dots across, 6.8 per 7 mm, 3.4 per 3.5 mm.
        assert_eq!(grid_dot_mm(Rect::new(0, 0, 120, 40)), 3.5);
        // 400×200 (the bound): 240×194 cells, 238×192 inside: 768 dots down 140 mm, 4.8 per
        // 0.875 mm, 2.4 per 0.4375 mm.
        assert_eq!(grid_dot_mm(Rect::new(0, 0, 400, 200)), 0.4375);
    }
}
