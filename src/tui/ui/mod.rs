//! Drawing only: each screen and region from what `view` decided and the model holds; nothing
//! here decides what to show.

pub mod ascii;
mod document;
mod inset;
pub mod panel;
pub mod slider;
pub mod theme;
pub mod workspace;

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Block, Clear, Paragraph, Wrap};

use super::keys;
use super::layout::{MIN_HEIGHT, MIN_WIDTH, areas, fits};
use super::update::{Mode, OnScreen};
use super::update::{Model, Overlay, Screen};
use super::view::{self, Answer};
use crate::study::Session;
use slider::Slider;
use theme::Theme;

/// Draws the model in the terminal's theme.
pub fn render(m: &Model, theme: Theme, frame: &mut Frame) {
    let area = frame.area();
    if !fits(area) {
        let msg = format!(
            "This window is too small ({}×{}). Please make it at least {MIN_WIDTH}×{MIN_HEIGHT}: the session waits here as it was, and no key does anything until then (Ctrl+C quits at once; your answers are saved).",
            area.width, area.height
        );
        frame.render_widget(
            Paragraph::new(theme.words(&msg).into_owned()).wrap(Wrap { trim: true }),
            area,
        );
        if theme.ascii {
            ascii::frame(frame.buffer_mut());
        }
        return;
    }
    match m.screen() {
        Screen::IdEntry { text, error } => id_entry(frame, theme, text, error.as_deref()),
        Screen::Session(s) => session(frame, m, theme, s),
    }
    // The layer that takes the keys is the one drawn over the screen.
    match m.layer() {
        Some(Mode::SaveFailed) => save_failed(frame, theme, m.save_failure().unwrap_or_default()),
        Some(Mode::RobotFault) => robot_fault(frame, theme, m.turn().fault().unwrap_or_default()),
        Some(Mode::Help) => {
            if let Some(on) = m.on_screen() {
                help(frame, theme, on);
            }
        }
        Some(Mode::QuitQuestion) => quit_question(frame, theme),
        Some(Mode::TakeOverQuestion) => {
            if let Some(Overlay::TakeOver(id)) = m.overlay() {
                take_over_question(frame, theme, id);
            }
        }
        _ => {}
    }
    if theme.ascii {
        ascii::frame(frame.buffer_mut());
    }
}

fn id_entry(frame: &mut Frame, t: Theme, text: &str, error: Option<&str>) {
    // Tall enough for the longest message to wrap in full (the ID rule is three lines).
    let area = centered(frame.area(), 64, 14);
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

/// Draws the session screen, region by region, from what [`view::session`] decided.
fn session(frame: &mut Frame, m: &Model, t: Theme, s: &Session) {
    let a = areas(frame.area());
    let v = view::session(m, s, frame.area());
    if matches!(s.stage(), crate::study::Stage::Step { .. }) {
        let keys = if t.ascii {
            ascii::keys(&v.keys)
        } else {
            v.keys.as_str().into()
        };
        document::draw(frame, m, t, s, &v.header, &keys);
        return;
    }
    frame.render_widget(
        Line::styled(t.words(&v.header).into_owned(), t.strong()),
        a.header,
    );
    frame.render_widget(
        workspace::Drawn {
            view: &v.workspace,
            theme: t,
        },
        a.canvas,
    );
    panel::draw(frame, a.panel, &v.panel, t);
    answer(frame, a.slider, v.answer, t);
    if let Some(n) = v.notice {
        frame.render_widget(Line::styled(t.words(&n).into_owned(), t.you()), a.status);
    }
    let keys = if t.ascii {
        ascii::keys(&v.keys)
    } else {
        v.keys.as_str().into()
    };
    frame.render_widget(Line::styled(keys.into_owned(), t.dim()), a.keys);
}

/// The answer's line: the slider, or the demonstrated move written out.
fn answer(frame: &mut Frame, area: Rect, answer: Answer, t: Theme) {
    match answer {
        Answer::None => {}
        Answer::Slider {
            scale,
            value,
            ideal,
            active,
        } => frame.render_widget(
            Slider {
                scale,
                value,
                ideal,
                active,
                theme: t,
            },
            area,
        ),
        Answer::Move { given, ideal } => {
            let mut lines = vec![Line::styled(
                format!(
                    "move    ({:+.0}, {:+.0}) mm   (the arrow ━▶)",
                    given.x, given.y
                ),
                t.you(),
            )];
            let words = |s: &'static str| t.words(s).into_owned();
            if let Some(ideal) = ideal {
                lines.push(Line::styled(
                    format!(
                        "ideal   ({:+.0}, {:+.0}) mm   (the dashed arrow ╍▶)",
                        ideal.x, ideal.y
                    ),
                    t.ideal(),
                ));
            }
            lines.push(Line::styled(
                words("arrows ±1 mm, Shift+arrows ±10 mm, a click on the workspace sets it"),
                t.dim(),
            ));
            frame.render_widget(Paragraph::new(lines), area);
        }
    }
}

/// The keys that do something where the participant is (the same table as the footer).
fn help(frame: &mut Frame, t: Theme, on: OnScreen) {
    let mut lines = vec![Line::styled("Keys", t.strong()), Line::from("")];
    for e in keys::entries(Mode::Session(on)) {
        let line = format!("{:<18} {}", t.words(e.label), e.what);
        lines.push(Line::from(t.words(&line).into_owned()));
    }
    lines.push(Line::from(""));
    let pointer = match on {
        OnScreen::Rewarding => "A mouse click on the slider also sets it.",
        OnScreen::Demonstrating => "A mouse click on the workspace sets the arrowhead.",
        _ => "",
    };
    if !pointer.is_empty() {
        lines.push(Line::from(pointer));
    }
    lines.push(Line::styled(keys::shorts(Mode::Help, " "), t.dim()));
    let area = centered(frame.area(), 72, lines.len() as u16 + 2);
    frame.render_widget(Clear, area);
    frame.render_widget(
        Paragraph::new(lines).block(Block::bordered().title(" help ")),
        area,
    );
}

/// Between the keys of a question's key line.
const GAP: &str = "    ";

fn quit_question(frame: &mut Frame, t: Theme) {
    let lines = vec![
        Line::styled("Quit now?", t.strong()),
        Line::from(""),
        Line::from("Every reward you confirmed is saved; you can go on later with the same ID."),
        Line::from(""),
        Line::from(keys::shorts(Mode::QuitQuestion, GAP)),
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

fn take_over_question(frame: &mut Frame, t: Theme, id: &str) {
    let lines = vec![
        Line::styled(format!("The session of {id} is open elsewhere"), t.strong()),
        Line::from(""),
        Line::from("Perhaps a connection that dropped, or another window."),
        Line::from("Take it over? It saves every answer and closes there, and you go on here."),
        Line::from(""),
        Line::from(keys::shorts(Mode::TakeOverQuestion, GAP)),
    ];
    let area = centered(frame.area(), 64, 9);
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
        Line::from(keys::shorts(Mode::RobotFault, GAP)),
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
