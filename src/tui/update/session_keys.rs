//! What a command does in the participant's session (no overlay open): the slider, the
//! demonstrated arrow, confirming and going back, and the keys of the robot's turn.

use super::{AppEffect, Model, Overlay};
use crate::study::{Input, Session, Slide, Stage};
use crate::tui::command::Command;
use crate::tui::layout;
use crate::tui::words::Word;

pub(super) fn session_command(m: &mut Model, command: Command, now_ms: u64) -> Vec<AppEffect> {
    let Some(stage) = m.session().map(Session::stage) else {
        return vec![];
    };
    m.notice = None;
    let slide = |m: &mut Model, s: Slide| m.input(Input::Slide(s), now_ms);
    match command {
        Command::Help => {
            m.overlay = Some(Overlay::Help);
            vec![]
        }
        Command::Pasted => {
            m.notice = Some(m.words.get(Word::NoticePasted).into());
            vec![]
        }
        Command::TogglePolar => {
            m.polar = !m.polar;
            vec![]
        }
        Command::StopRobot => m.stop_robot(now_ms),
        Command::Quit if stage.ended() => vec![AppEffect::Quit],
        Command::Quit => {
            m.overlay = Some(Overlay::QuitQuestion);
            vec![]
        }
        Command::Confirm if stage.ended() => {
            vec![AppEffect::Quit]
        }
        command if matches!(stage, Stage::Step { .. }) => {
            super::step_keys::step(m, command, now_ms)
        }
        // The first Enter during the simulated robot's drawing shows all of it (its report
        // then goes to the engine); the next one goes on. The arm's run ends when the arm
        // does: the engine takes no Enter before its report.
        Command::Confirm if m.drawing() => m.finish_drawing(now_ms),
        Command::Confirm if !deliberate(m, now_ms) => vec![],
        Command::Confirm => m.input(Input::Confirm, now_ms),
        Command::Back => {
            if matches!(stage, Stage::Rating { pair: 0, .. }) {
                m.notice = Some(m.words.get(Word::NoticeFirstMove).into());
            }
            m.input(Input::Back, now_ms)
        }
        command if demonstrating(m) => demonstration(m, command, now_ms),
        Command::SlideFine(n) => slide(m, Slide::Fine(n)),
        Command::SlideCoarse(n) => slide(m, Slide::Coarse(n)),
        Command::SlideMin => slide(m, Slide::Min),
        Command::SlideMax => slide(m, Slide::Max),
        Command::Pointer(col, row) => {
            let Some(session) = m.session() else {
                return vec![];
            };
            let area = ratatui::layout::Rect::new(0, 0, m.size.0, m.size.1);
            match layout::slider_value_at(area, &session.scale(), col, row) {
                Some(v) => slide(m, Slide::To(v)),
                None => vec![],
            }
        }
        _ => vec![],
    }
}

/// An Enter this soon after a printable key that did nothing is taken for the end of a line of
/// text pasted where the terminal does not mark pastes: a paste's characters arrive together
/// (5 and 15 ms apart over SSH, as measured), and no one means an Enter this soon after a key
/// that did nothing.
pub const PASTE_GAP_MS: u64 = 100;

/// The quickest answer taken: an Enter this soon after the move appeared confirms nothing. A
/// simple reaction to a light takes about 200 ms; judging a move and setting the slider takes
/// longer still, so an Enter sooner than this was pressed before the move was seen (a key held
/// down, a double press, typed ahead).
pub const QUICKEST_ANSWER_MS: u64 = 200;

/// Whether an Enter on a rating can be meant, where the keys are a person's: else the screen
/// says why it was not taken.
fn deliberate(m: &mut Model, now_ms: u64) -> bool {
    let Some(s) = m.session().filter(|_| m.guarded) else {
        return true;
    };
    if !matches!(s.stage(), Stage::Rating { .. }) {
        return true;
    }
    let shown_ms = s.showing_since();
    let word = if m
        .stray_ms
        .is_some_and(|t| now_ms.saturating_sub(t) < PASTE_GAP_MS)
    {
        Word::NoticePasted
    } else if now_ms.saturating_sub(shown_ms) < QUICKEST_ANSWER_MS {
        Word::NoticeTooQuick
    } else {
        return true;
    };
    m.notice = Some(m.words.get(word).into());
    false
}

/// Whether the pair on screen asks for a demonstrated command.
fn demonstrating(m: &Model) -> bool {
    match m.session().map(|s| (s, s.stage())) {
        Some((s, Stage::Rating { phase, .. })) => s.demonstrating(phase),
        _ => false,
    }
}

/// The arrow keys and a click on the canvas move the arrowhead: ±1 mm, ±10 mm with Shift.
fn demonstration(m: &mut Model, command: Command, now_ms: u64) -> Vec<AppEffect> {
    let nudge =
        |dx: i32, dy: i32| Input::Nudge(crate::math::Action::new(f64::from(dx), f64::from(dy)));
    let input = match command {
        Command::SlideFine(n) => nudge(n, 0),
        Command::SlideCoarse(n) => nudge(10 * n, 0),
        Command::RaiseFine(n) => nudge(0, n),
        Command::RaiseCoarse(n) => nudge(0, 10 * n),
        Command::Pointer(col, row) => {
            let area = ratatui::layout::Rect::new(0, 0, m.size.0, m.size.1);
            let (Some(at), Some(s)) = (layout::canvas_point(area, col, row), m.session()) else {
                return vec![];
            };
            let Stage::Rating { phase, pair } = s.stage() else {
                return vec![];
            };
            let x = s.protocol().phases[phase].pairs[pair].0;
            Input::Point((at - x).map(f64::round))
        }
        _ => return vec![],
    };
    m.input(input, now_ms)
}
