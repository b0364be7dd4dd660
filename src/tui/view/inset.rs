//! Whether a short move gets a magnified inset, and in which corner: one that hides nothing
//! the participant needs to see (the marks, the admissible box's edges, the target).

use super::{Corner, INSET_ASPECT, Inset, SHORT_MOVE_MM, Workspace};
use crate::math::{SkillParams, State};

/// The inset a short move needs: centred on the state, tall enough for every arrow drawn from
/// it, in the first corner (top left, top right, bottom left, bottom right) that covers none
/// of the state, the arrowheads and the target.
pub(super) fn inset(v: &Workspace) -> Option<Inset> {
    let (x, u) = v.pair?;
    let longest = u.norm().max(v.ideal_arrow.map_or(0.0, |a| a.norm()));
    if longest == 0.0 || longest >= SHORT_MOVE_MM {
        return None;
    }
    let mut marks = vec![x, x + u];
    marks.extend(v.ideal_arrow.map(|a| x + a));
    if let SkillParams::Point { target, .. } = v.skill {
        marks.push(State::from(target));
    }
    // A corner that hides none of the marks; of those, one that keeps a cell clear of them where
    // one does (near the centre none can at 80×24), then the one that hides the least of the box
    // of biggest moves (100 mm across, it reaches into every corner of the 140 mm workspace).
    let box_edges = admissible_box_edges(x);
    let near = |c: Corner| {
        marks
            .iter()
            .filter(|p| inset_region(c, MARK_MARGIN).contains(p))
            .count()
    };
    let corner = [
        Corner::TopLeft,
        Corner::TopRight,
        Corner::BottomLeft,
        Corner::BottomRight,
    ]
    .into_iter()
    .filter(|&c| {
        !marks
            .iter()
            .any(|p| inset_region(c, [0.0, 0.0]).contains(p))
    })
    .min_by(|&a, &b| {
        let hidden = |c| inset_region(c, [0.0, 0.0]).length_within(&box_edges);
        (near(a).cmp(&near(b))).then(hidden(a).total_cmp(&hidden(b)))
    })?;
    // Centred on the box round the state and the arrowheads, which fills most of it (the
    // inset is 1.6 times as wide as tall).
    let mut ends = vec![x, x + u];
    ends.extend(v.ideal_arrow.map(|a| x + a));
    let lo = ends.iter().fold(x, |m, e| m.inf(e));
    let hi = ends.iter().fold(x, |m, e| m.sup(e));
    let half = (hi - lo) / 2.0;
    Some(Inset {
        centre: (lo + hi) / 2.0,
        half_height: half.y.max(half.x / INSET_ASPECT) * 1.25 + 1.0,
        corner,
    })
}

/// How far a mark must be from an inset (mm, across and down): a cell of the smallest
/// workspace (36 × 16 cells for 140 mm), so that the inset never sits right against it.
const MARK_MARGIN: [f64; 2] = [140.0 / 36.0, 140.0 / 16.0];

/// An axis-aligned region of the workspace, mm.
#[derive(Debug, Clone, Copy)]
struct Region {
    lo: State,
    hi: State,
}

impl Region {
    fn contains(&self, p: &State) -> bool {
        (self.lo.x..=self.hi.x).contains(&p.x) && (self.lo.y..=self.hi.y).contains(&p.y)
    }

    /// The length of the segments (each level or upright) that lies within the region.
    fn length_within(&self, segments: &[(State, State)]) -> f64 {
        segments
            .iter()
            .map(|(a, b)| {
                let (lo, hi) = (a.inf(b).sup(&self.lo), a.sup(b).inf(&self.hi));
                if lo.x > hi.x || lo.y > hi.y {
                    0.0
                } else {
                    (hi - lo).norm()
                }
            })
            .sum()
    }
}

/// Where an inset in corner `c` lies at the smallest workspace (18 × 7 of 36 × 16 cells: half
/// the width, 7/16 of the height), grown by `margin` (mm across and down).
fn inset_region(c: Corner, margin: [f64; 2]) -> Region {
    let h = crate::math::WORKSPACE_HALF;
    let (w, t) = (
        2.0 * h * 18.0 / 36.0 + margin[0],
        2.0 * h * 7.0 / 16.0 + margin[1],
    );
    let right = matches!(c, Corner::TopRight | Corner::BottomRight);
    let top = matches!(c, Corner::TopLeft | Corner::TopRight);
    let (x0, x1) = if right { (h - w, h) } else { (-h, -h + w) };
    let (y0, y1) = if top { (h - t, h) } else { (-h, -h + t) };
    Region {
        lo: State::new(x0, y0),
        hi: State::new(x1, y1),
    }
}

/// The four edges of the box of biggest moves round `x`, cut at the walls.
fn admissible_box_edges(x: State) -> Vec<(State, State)> {
    let h = crate::math::WORKSPACE_HALF;
    let l = crate::math::ACTION_LIMIT;
    let (lo, hi) = (
        x.add_scalar(-l).map(|c| c.max(-h)),
        x.add_scalar(l).map(|c| c.min(h)),
    );
    let corners = [lo, State::new(hi.x, lo.y), hi, State::new(lo.x, hi.y)];
    (0..4).map(|k| (corners[k], corners[(k + 1) % 4])).collect()
}
