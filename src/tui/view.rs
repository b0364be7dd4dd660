//! What the session screen shows, decided from the model alone: a plain value that the drawing
//! code (`ui`) turns into cells and that tests read without a terminal.

mod inset;
pub(crate) mod panel;
pub(crate) mod robot_words;

pub use super::document::{body_size, page as document_page};
pub use super::rows::{Piece, Role, Row, format_value, on_the_scale};

use crate::tui::words::Word;
use inset::inset;
pub use inset::{INSET_SIZES, MIN_ZOOM, Wanted, zoom};

use super::keys;
use super::update::{Mode, Model};
use super::words::Words;
use crate::math::{Action, SkillParams, State};
use crate::study::protocol::SliderSpec;
use crate::study::{Session, Stage};

/// The participant's slider fill.
pub const YOU_FILL: &str = "█";
/// The ideal reward's fill.
pub const IDEAL_FILL: &str = "▒";
/// An empty slider cell.
pub const EMPTY: &str = "·";

/// The session screen, region by region.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionView {
    /// The top line: where in the study the participant is.
    pub header: String,
    /// The canvas.
    pub workspace: Workspace,
    /// The words beside it.
    pub panel: Vec<Row>,
    /// The answer's line under it.
    pub answer: Answer,
    /// A passing notice (the robot's state), if any.
    pub notice: Option<String>,
    /// The footer: the keys that do something here.
    pub keys: String,
}

/// What the workspace shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Workspace {
    /// The skill whose target is drawn.
    pub skill: SkillParams,
    /// Polar grid.
    pub polar: bool,
    /// The state on screen and its action arrow.
    pub pair: Option<(State, Action)>,
    /// The ideal action, drawn as a second, dashed arrow from the state (guided demonstrations).
    pub ideal_arrow: Option<Action>,
    /// Trajectories.
    pub paths: Vec<Trace>,
    /// The frame's title.
    pub title: String,
    /// A magnified view round the state, when the move is too short to read at full scale and
    /// there is a place for it that hides none of the marks.
    pub inset: Option<Inset>,
    /// The move is too short to read at full scale, but no inset that still magnifies it
    /// finds a place hiding none of the marks: there is none, and the panel says so.
    pub no_room_to_magnify: bool,
    /// The spacing of the grid's dots, mm ([`layout::grid_dot_mm`]).
    pub grid_dot_mm: f64,
}

/// Moves shorter than this (mm) are a few Braille dots at full scale: they get an inset.
pub const SHORT_MOVE_MM: f64 = 15.0;

/// A magnified view of the state's neighbourhood, where on the workspace it hides none of the
/// marks the legend promises (the box of biggest moves, the arrows, the target, the hand).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inset {
    /// The point it is centred on (between the state and the arrowheads), mm.
    pub centre: State,
    /// Half its height, mm (its width follows from its cells).
    pub half_height: f64,
    /// The cells it takes, its frame included.
    pub area: ratatui::layout::Rect,
    /// How many times larger than the workspace it draws.
    pub zoom: f64,
}

/// A trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// The states, in order.
    pub points: Vec<State>,
    /// How many of them to draw (an animation draws a growing prefix).
    pub shown: usize,
    /// The ideal policy's path (dotted), rather than the robot's (solid).
    pub ideal: bool,
}

/// The line where the participant answers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Answer {
    /// Nothing to answer on this stage.
    None,
    /// The reward slider.
    Slider {
        /// The scale.
        scale: SliderSpec,
        /// The participant's value.
        value: f64,
        /// The ideal reward, in guided phases.
        ideal: Option<f64>,
        /// Whether the participant can move it now.
        active: bool,
    },
    /// The demonstrated move, written out (action phases).
    Move {
        /// The move the arrow shows.
        given: Action,
        /// The ideal move, in guided phases.
        ideal: Option<Action>,
    },
}

/// Where the drawing can put an inset that hides none of the marks on a workspace whose inner
/// area is the `Rect` (`ui::inset::placed`), if anywhere: which cells a mark takes is the
/// drawing's to say.
pub type Placer = dyn Fn(ratatui::layout::Rect, &Workspace, Wanted) -> Option<Inset>;

/// The workspace's drawing area inside its frame, in a screen of `area`.
fn canvas_inner(area: ratatui::layout::Rect) -> ratatui::layout::Rect {
    ratatui::widgets::Block::bordered().inner(crate::tui::layout::areas(area).canvas)
}

/// Whether the ideal path's end falls on the cell of the robot's end in the workspace whose
/// inner area is `inner`: the drawing then puts the ◆ beside the ●, and the legend says so.
pub fn ends_meet(inner: ratatui::layout::Rect, v: &Workspace) -> bool {
    let b = crate::tui::layout::Bounds {
        centre: State::zeros(),
        half: State::new(crate::math::WORKSPACE_HALF, crate::math::WORKSPACE_HALF),
    };
    let end = |ideal: bool| {
        v.paths
            .iter()
            .find(|p| p.ideal == ideal)
            .and_then(|p| p.points[..p.shown.min(p.points.len())].last())
            .and_then(|&x| crate::tui::layout::plane_cell(inner, &b, x))
    };
    matches!((end(false), end(true)), (Some(a), Some(b)) if a == b)
}

/// The session screen for the model's current state, in a frame of `area`, an inset (if the
/// move needs one) where `place` finds room for it.
pub fn session(m: &Model, s: &Session, area: ratatui::layout::Rect, place: &Placer) -> SessionView {
    let workspace = workspace(m, s, area, place);
    let magnified = match (workspace.inset, workspace.no_room_to_magnify) {
        (Some(inset), _) => panel::Magnified::By(inset.zoom),
        (None, true) => panel::Magnified::NoRoom,
        (None, false) => panel::Magnified::No,
    };
    SessionView {
        header: header(s, m.words()),
        panel: panel::rows(
            s,
            panel::Shown {
                drawing: m.animating(),
                live: m.arm_moving(),
                magnified,
                grid_dot_mm: workspace.grid_dot_mm,
                ends_meet: ends_meet(canvas_inner(area), &workspace),
            },
            m.words(),
        ),
        workspace,
        answer: answer(s),
        notice: m.notice().map(str::to_string),
        // Under a question or the help the footer is empty: the box names the keys that work.
        keys: match m.mode() {
            Mode::Session(on) => keys::footer_of(m, on),
            _ => String::new(),
        },
    }
}

fn phases_title(s: &Session, step: usize) -> String {
    s.protocol().file.steps[step].title.clone()
}

fn header(s: &Session, w: &Words) -> String {
    let phases = &s.protocol().phases;
    let n = phases.len().to_string();
    let stage = s.stage();
    match (stage, stage.phase()) {
        (Stage::Step { step, .. }, _) => format!(" {}", phases_title(s, step)),
        (Stage::Rating { phase, pair } | Stage::Feedback { phase, pair }, _) => {
            move_header(s, phase, pair, w)
        }
        (_, Some(phase)) => {
            let spec = &phases[phase].spec;
            let part = (phase + 1).to_string();
            let values = [
                ("id", spec.id.as_str()),
                ("title", &spec.title),
                ("part", &part),
                ("parts", &n),
            ];
            w.fill(Word::HeaderPhase, &values)
        }
        (Stage::Done, None) => w.get(Word::HeaderFinished).to_string(),
        (_, None) => w.get(Word::HeaderStart).to_string(),
    }
}

/// The header while a move is answered: where it is among the parts and the moves.
fn move_header(s: &Session, phase: usize, pair: usize, w: &Words) -> String {
    let phases = &s.protocol().phases;
    let n = phases.len().to_string();
    let ph = &phases[phase];
    let after = match phases.len() - phase - 1 {
        0 => w.get(Word::HeaderLastPart).to_string(),
        1 => w.get(Word::HeaderOnePartAfter).to_string(),
        k => w.fill(Word::HeaderPartsAfter, &[("count", &k.to_string())]),
    };
    let (part, moved, moves) = (
        (phase + 1).to_string(),
        (pair + 1).to_string(),
        ph.pairs.len().to_string(),
    );
    let values = [
        ("id", ph.spec.id.as_str()),
        ("part", &part),
        ("parts", &n),
        ("move", &moved),
        ("moves", &moves),
        ("after", &after),
    ];
    w.fill(Word::HeaderMove, &values)
}

fn workspace(m: &Model, s: &Session, area: ratatui::layout::Rect, place: &Placer) -> Workspace {
    let stage = s.stage();
    let phases = &s.protocol().phases;
    let mut view = Workspace {
        skill: phases[stage.phase().unwrap_or(0)].skill.params(),
        polar: m.polar(),
        pair: None,
        ideal_arrow: None,
        paths: Vec::new(),
        title: m.words().get(Word::WorkspaceTitle).to_string(),
        inset: None,
        no_room_to_magnify: false,
        grid_dot_mm: crate::tui::layout::grid_dot_mm(area),
    };
    match stage {
        Stage::Rating { phase, pair } | Stage::Feedback { phase, pair } => {
            let (x, u) = phases[phase].pairs[pair];
            let rec = &s.record().phases[phase];
            if s.demonstrating(phase) {
                view.pair = Some((x, s.arrow()));
                view.ideal_arrow = rec.pairs[pair]
                    .ideal_action
                    .filter(|_| ideal_in_view(s, stage))
                    .map(State::from);
            } else {
                view.pair = Some((x, u));
            }
        }
        Stage::Advice { phase } => {
            // The example pair the reading points to.
            let advice = s.record().phases[phase].advice.as_ref();
            view.pair = advice.and_then(|a| phases[phase].pairs.get(a.example).copied());
            view.title = m.words().get(Word::WorkspaceExample).to_string();
        }
        Stage::Learnt { phase, .. } => {
            view.paths = robot_paths(m, s, phase);
            view.title = m.words().get(Word::WorkspaceRun).to_string();
        }
        // Elsewhere the workspace shows the phase's skill alone.
        _ => {}
    }
    if let Some(wanted) = inset(&view) {
        let canvas = canvas_inner(area);
        view.inset = place(canvas, &view, wanted);
        view.no_room_to_magnify = view.inset.is_none() && inset::magnifies(canvas, wanted);
    }
    view
}

/// The legend's mark for a target line whose normal points at `alpha` (radians): drawn as the
/// line runs on the screen, up and down (│), across (──), or slanting (╱ ╲).
/// The head of an arrow along `u`, pointing the way it mostly goes (`▶` for a move to the
/// right, `▼` for one mostly down): the legend draws the move as it is drawn, and in ASCII the
/// arrow's tip is this glyph (`>`, `v`).
pub fn head_glyph(u: Action) -> &'static str {
    if u.x.abs() >= u.y.abs() {
        if u.x >= 0.0 { "▶" } else { "◀" }
    } else if u.y > 0.0 {
        "▲"
    } else {
        "▼"
    }
}

pub fn line_glyph(alpha: f64) -> &'static str {
    // The line runs along (−sin α, cos α); the screen's y points up, as the workspace's.
    let (dx, dy) = (-alpha.sin(), alpha.cos());
    // Within 22.5° of upright or of level it is drawn as such.
    let slant = std::f64::consts::FRAC_PI_8.tan();
    if dx.abs() <= slant * dy.abs() {
        "│ "
    } else if dy.abs() <= slant * dx.abs() {
        "── "
    } else if dx * dy > 0.0 {
        "╱ "
    } else {
        "╲ "
    }
}

/// The robot's path after a phase, and the ideal one where the phase shows it: from the run
/// under way (carried with it, so nothing is rolled out while drawing), or from the record.
fn robot_paths(m: &Model, s: &Session, phase: usize) -> Vec<Trace> {
    let rec = &s.record().phases[phase];
    let run = rec.result.as_ref().and_then(|r| r.robot.as_ref());
    let states = |v: &[[f64; 2]]| v.iter().map(|&p| State::from(p)).collect::<Vec<_>>();
    let (planned, ideal) = match (m.run(), run) {
        (Some(a), _) => (a.waypoints.clone(), a.ideal.clone()),
        // The path as far as the robot went, as the run under way is cut where it stopped.
        (None, Some(r)) => (
            states(
                &r.planned[..r
                    .reached
                    .clamp(1, r.planned.len().max(1))
                    .min(r.planned.len())],
            ),
            states(&r.ideal),
        ),
        (None, None) => (Vec::new(), Vec::new()),
    };
    let shown = m.run().map_or(planned.len(), |a| a.shown);
    let mut paths = vec![Trace {
        points: planned,
        shown,
        ideal: false,
    }];
    if rec.guided {
        paths.push(Trace {
            points: ideal,
            shown,
            ideal: true,
        });
    }
    paths
}

/// Whether the ideal answer is shown on this stage: in a guided phase's feedback, and while
/// answering only where the phase shows it `before`.
pub(super) fn ideal_in_view(s: &Session, stage: Stage) -> bool {
    match stage {
        Stage::Rating { phase, .. } => s.record().phases[phase].ideal_while_answering(),
        Stage::Feedback { phase, .. } => s.record().phases[phase].guided,
        _ => false,
    }
}

fn answer(s: &Session) -> Answer {
    let stage = s.stage();
    let (Stage::Rating { phase, pair } | Stage::Feedback { phase, pair }) = stage else {
        return Answer::None;
    };
    let rec = &s.record().phases[phase];
    let shown = ideal_in_view(s, stage);
    if s.demonstrating(phase) {
        Answer::Move {
            given: s.arrow(),
            ideal: rec.pairs[pair]
                .ideal_action
                .filter(|_| shown)
                .map(Action::from),
        }
    } else {
        Answer::Slider {
            scale: s.scale(),
            value: s.slider(),
            ideal: shown.then_some(on_the_scale(rec.pairs[pair].ideal_reward, s.scale().fine)),
            active: matches!(stage, Stage::Rating { .. }),
        }
    }
}

#[cfg(test)]
mod tests;
