//! Whether a short move wants a magnified inset, and what it shows: the state and every
//! arrowhead drawn from it. Where it goes (a place that hides none of the marks) is the
//! drawing's to find (`ui::inset::placed`), since it depends on the cells; how much each size
//! magnifies is said here, where the panel's words about it are decided.

use super::{SHORT_MOVE_MM, Workspace};
use crate::math::{State, WORKSPACE_HALF};
use ratatui::layout::Rect;

/// What an inset of a short move shows: the part of the plane round the state and its
/// arrowheads, centred between them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wanted {
    /// Its centre, mm.
    pub centre: State,
    /// Half its height, mm.
    pub half_height: f64,
}

/// The inset a short move needs (none for a move long enough to read at full scale).
pub(super) fn inset(v: &Workspace) -> Option<Wanted> {
    let (x, u) = v.pair?;
    let longest = u.norm().max(v.ideal_arrow.map_or(0.0, |a| a.norm()));
    if longest == 0.0 || longest >= SHORT_MOVE_MM {
        return None;
    }
    // Centred on the box round the state and the arrowheads, which fills most of it (the
    // inset is 1.6 times as wide as tall).
    let mut ends = vec![x, x + u];
    ends.extend(v.ideal_arrow.map(|a| x + a));
    let lo = ends.iter().fold(x, |m, e| m.inf(e));
    let hi = ends.iter().fold(x, |m, e| m.sup(e));
    let half = (hi - lo) / 2.0;
    Some(Wanted {
        centre: (lo + hi) / 2.0,
        half_height: half.y.max(half.x / WIDEST_ASPECT) * 1.25 + 1.0,
    })
}

/// The widest inset's width over its height, in mm (16 cells across, 5 down: 32 × 20 dots).
pub const WIDEST_ASPECT: f64 = 1.6;

/// The inset's inner sizes tried, cells, largest first: Braille dots are about square, so
/// 16 × 5 cells (32 × 20 dots) are 1.6 times as wide as tall. A smaller one is tried where the
/// larger finds no place that hides none of the marks.
pub const INSET_SIZES: [(u16, u16); 3] = [(16, 5), (13, 4), (10, 3)];

/// An inset magnifying less than this is not worth the marks it covers (at 120×40 the
/// workspace itself draws a 15 mm move large enough).
pub const MIN_ZOOM: f64 = 2.0;

/// How many times larger than the workspace (inner area `canvas`) an inset `rows` cells tall
/// draws a part of the plane `half_height` mm high.
pub fn zoom(canvas: Rect, rows: u16, half_height: f64) -> f64 {
    (WORKSPACE_HALF / f64::from(canvas.height * 4)) / (half_height / f64::from(rows * 4))
}

/// Whether the largest inset would magnify at least [`MIN_ZOOM`] times on this workspace.
pub(super) fn magnifies(canvas: Rect, wanted: Wanted) -> bool {
    zoom(canvas, INSET_SIZES[0].1, wanted.half_height) >= MIN_ZOOM
}
