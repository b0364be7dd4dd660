//! Drawing: every screen as a read-only function of the model.

pub mod panel;
pub mod slider;
pub mod theme;
pub mod workspace;

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::Color;
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};

use super::keymap::{self, Mode};
use super::layout::{MIN_HEIGHT, MIN_WIDTH, areas, fits};
use super::update::{Model, Overlay, Screen};
use crate::study::{Session, Stage};
use crate::teach::State;
use slider::Slider;
use theme::Theme;
use workspace::{Path, View};

/// Draws the model.
pub fn render(m: &Model, frame: &mut Frame) {
    let area = frame.area();
    let theme = Theme { color: m.color };
    if !fits(area) {
        let msg = format!(
            "This window is too small ({}×{}). Please make it at least {MIN_WIDTH}×{MIN_HEIGHT}.",
            area.width, area.height
        );
        frame.render_widget(Paragraph::new(msg).wrap(Wrap { trim: true }), area);
        return;
    }
    match &m.screen {
        Screen::IdEntry { text, error } => id_entry(frame, theme, text, error.as_deref()),
        Screen::Session(s) => session(frame, m, theme, s),
    }
    match &m.overlay {
        Some(Overlay::Help) => help(frame, theme, m.mode()),
        Some(Overlay::QuitQuestion) => quit_question(frame, theme),
        Some(Overlay::RobotFault(why)) => robot_fault(frame, theme, why),
        Some(Overlay::SaveFailed(why)) => save_failed(frame, theme, why),
        None => {}
    }
}

fn id_entry(frame: &mut Frame, t: Theme, text: &str, error: Option<&str>) {
    let area = centered(frame.area(), 60, 9);
    let mut lines = vec![
        Line::styled("rewardlab — teaching a robot by rewards", t.strong()),
        Line::from(""),
        Line::from("Please type your participant ID and press Enter."),
        Line::from(""),
        Line::from(format!("ID: {text}_")),
        Line::from(""),
    ];
    if let Some(e) = error {
        lines.push(Line::styled(e.to_string(), t.you()));
    }
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: true })
            .block(Block::bordered()),
        area,
    );
}

fn session(frame: &mut Frame, m: &Model, t: Theme, s: &Session) {
    let a = areas(frame.area());
    let stage = s.stage();
    let phase_index = match stage {
        Stage::Instructions { phase }
        | Stage::Rating { phase, .. }
        | Stage::Feedback { phase, .. }
        | Stage::Learnt { phase }
        | Stage::Advice { phase } => Some(phase),
        Stage::Welcome | Stage::Done => None,
    };
    let phases = &s.protocol().phases;
    frame.render_widget(Line::styled(header(s), t.strong()), a.header);

    let skill = phases[phase_index.unwrap_or(0)].skill.params();
    let mut view = View {
        skill,
        polar: m.polar,
        pair: None,
        paths: Vec::new(),
        theme: t,
        title: " workspace ",
        ideal_arrow: None,
    };
    let (planned, ideal): (Vec<State>, Vec<State>);
    match stage {
        Stage::Rating { phase, demo } | Stage::Feedback { phase, demo } => {
            let (x, u) = phases[phase].pairs[demo];
            if s.demonstrating(phase) {
                let rec = &s.record().phases[phase];
                view.pair = Some((x, s.arrow()));
                view.ideal_arrow = rec.pairs[demo]
                    .ideal_action
                    .filter(|_| rec.guided)
                    .map(State::from);
            } else {
                view.pair = Some((x, u));
            }
        }
        Stage::Advice { phase } => {
            // The example pair the reading points to.
            let rec = &s.record().phases[phase];
            if let Some(advice) = &rec.advice {
                view.pair = phases[phase].pairs.get(advice.example).copied();
            }
            view.title = " an example from this part ";
        }
        Stage::Learnt { phase } => {
            let result = s.record().phases[phase].result.as_ref();
            let from_anim = m.animation.as_ref().map(|a| a.waypoints.clone());
            let run = result.and_then(|r| r.robot.as_ref());
            planned = from_anim
                .or_else(|| run.map(|r| r.planned.iter().map(|&p| State::from(p)).collect()))
                .unwrap_or_default();
            let shown = m.animation.as_ref().map_or(planned.len(), |a| a.shown);
            view.paths.push(Path {
                points: &planned,
                shown,
                dotted: false,
                color: Color::Red,
            });
            if s.record().phases[phase].guided {
                // Carried with the run (no rollout while drawing), or read from the record.
                ideal = match (&m.animation, run) {
                    (Some(a), _) => a.ideal.clone(),
                    (None, Some(r)) => r.ideal.iter().map(|&p| State::from(p)).collect(),
                    (None, None) => Vec::new(),
                };
                view.paths.push(Path {
                    points: &ideal,
                    shown,
                    dotted: true,
                    color: Color::Blue,
                });
            }
            view.title = " the robot's run ";
        }
        _ => {}
    }
    frame.render_widget(&view, a.canvas);

    let panel = panel::text(s, t, m.animating(), m.live_robot);
    frame.render_widget(
        Paragraph::new(panel)
            .wrap(Wrap { trim: true })
            .block(Block::bordered()),
        a.panel,
    );

    let (value, ideal_bar, active) = match stage {
        Stage::Rating { phase, demo } | Stage::Feedback { phase, demo } => {
            let rec = &s.record().phases[phase];
            let ideal = rec.guided.then_some(rec.pairs[demo].ideal_reward);
            (s.slider(), ideal, matches!(stage, Stage::Rating { .. }))
        }
        _ => (s.slider(), None, false),
    };
    let demonstrating = match stage {
        Stage::Rating { phase, .. } | Stage::Feedback { phase, .. } => s.demonstrating(phase),
        _ => false,
    };
    if demonstrating {
        frame.render_widget(move_line(s, t), a.slider);
    } else if matches!(stage, Stage::Rating { .. } | Stage::Feedback { .. }) {
        frame.render_widget(
            Slider {
                scale: s.scale(),
                value,
                ideal: ideal_bar,
                active,
                theme: t,
            },
            a.slider,
        );
    }
    if let Some(n) = &m.notice {
        frame.render_widget(Line::styled(n.clone(), t.you()), a.status);
    }
    frame.render_widget(Line::styled(KEYS_LINE, t.dim()), a.keys);
}

/// The reminder of the keys at the bottom of the session screen.
const KEYS_LINE: &str =
    " ←→ ±1  PgUp/Dn ±10  Home/End  Enter confirm  Backspace back  ? help  q quit";

/// Action phases: the move the arrow shows, and the ideal one where the phase shows it.
fn move_line(s: &Session, t: Theme) -> Paragraph<'static> {
    let (Stage::Rating { phase, demo } | Stage::Feedback { phase, demo }) = s.stage() else {
        return Paragraph::new("");
    };
    let rec = &s.record().phases[phase];
    let u = s.arrow();
    let mut lines = vec![Line::styled(
        format!("move    ({:+.0}, {:+.0}) mm   (the arrow ━▶)", u.x, u.y),
        t.you(),
    )];
    if let (true, Some(ideal)) = (rec.guided, rec.pairs[demo].ideal_action) {
        lines.push(Line::styled(
            format!(
                "ideal   ({:+.0}, {:+.0}) mm   (the dashed arrow ╍▶)",
                ideal[0], ideal[1]
            ),
            t.ideal(),
        ));
    }
    lines.push(Line::styled(
        "arrows ±1 mm, Shift+arrows ±10 mm, a click on the workspace sets it",
        t.dim(),
    ));
    Paragraph::new(lines)
}

fn header(s: &Session) -> String {
    let phases = &s.protocol().phases;
    let n = phases.len();
    match s.stage() {
        Stage::Welcome => " rewardlab".into(),
        Stage::Done => " rewardlab · finished".into(),
        Stage::Instructions { phase } | Stage::Learnt { phase } | Stage::Advice { phase } => {
            format!(
                " {} · {} · part {} of {n}",
                phases[phase].spec.id,
                phases[phase].spec.title,
                phase + 1
            )
        }
        Stage::Rating { phase, demo } | Stage::Feedback { phase, demo } => {
            let ph = &phases[phase];
            format!(
                " {} · part {} of {n} · move {} of {} · {} parts after this",
                ph.spec.id,
                phase + 1,
                demo + 1,
                ph.pairs.len(),
                n - phase - 1
            )
        }
    }
}

fn help(frame: &mut Frame, t: Theme, mode: Mode) {
    let under = if mode == Mode::Help {
        Mode::Session
    } else {
        mode
    };
    let mut lines = vec![Line::styled("Keys", t.strong()), Line::from("")];
    let mut seen = Vec::new();
    for (_, _, name, what) in keymap::bindings(under) {
        if !seen.contains(name) {
            seen.push(name);
            lines.push(Line::from(format!("{name:<12} {what}")));
        }
    }
    lines.push(Line::from(""));
    lines.push(Line::from("A mouse click on the slider also sets it."));
    lines.push(Line::styled("Esc or ? closes this help.", t.dim()));
    let area = centered(frame.area(), 56, lines.len() as u16 + 2);
    frame.render_widget(Clear, area);
    frame.render_widget(
        Paragraph::new(lines).block(Block::bordered().title(" help ")),
        area,
    );
}

fn quit_question(frame: &mut Frame, t: Theme) {
    let lines = vec![
        Line::styled("Quit now?", t.strong()),
        Line::from(""),
        Line::from("Every reward you confirmed is saved; you can go on later with the same ID."),
        Line::from(""),
        Line::from("y = quit    n = stay"),
    ];
    let area = centered(frame.area(), 50, 8);
    frame.render_widget(Clear, area);
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: true })
            .block(Block::bordered()),
        area,
    );
}

fn robot_fault(frame: &mut Frame, t: Theme, why: &str) {
    let lines = vec![
        Line::styled("The robot stopped with a fault", t.strong()),
        Line::from(""),
        Line::from(why.to_string()),
        Line::from(""),
        Line::from("For the experimenter: every answer is saved."),
        Line::from("s = go on with the simulated robot    q = stop the session"),
    ];
    let area = centered(frame.area(), 64, 12);
    frame.render_widget(Clear, area);
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: true })
            .block(Block::bordered()),
        area,
    );
}

/// Fills the screen: nothing can go on, and the participant must not think it can.
fn save_failed(frame: &mut Frame, t: Theme, why: &str) {
    let lines = vec![
        Line::styled("Your answers could not be saved", t.strong()),
        Line::from(""),
        Line::from(
            "Please stop here and call the experimenter. Nothing you answer now would be kept.",
        ),
        Line::from(""),
        Line::styled("For the experimenter:", t.strong()),
        Line::from(format!("{why}.")),
        Line::from(
            "Nothing after this failure was kept; the record on disk holds every answer confirmed before it. Fix the cause, then press Ctrl+C and start this participant again with the same ID to resume.",
        ),
    ];
    let area = frame.area();
    frame.render_widget(Clear, area);
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: true })
            .block(Block::bordered().title(" saving failed ")),
        area,
    );
}

fn centered(area: Rect, width: u16, height: u16) -> Rect {
    let w = width.min(area.width);
    let h = height.min(area.height);
    Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    )
}
