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
use crate::tui::words::Words;
use slider::Slider;
use theme::Theme;

/// Draws the model in the terminal's theme.
pub fn render(m: &Model, theme: Theme, frame: &mut Frame) {
    let area = frame.area();
    let w = m.words();
    if !fits(area) {
        let msg = w.fill(
            "too_small",
            &[
                ("width", &area.width.to_string()),
                ("height", &area.height.to_string()),
                ("min_width", &MIN_WIDTH.to_string()),
                ("min_height", &MIN_HEIGHT.to_string()),
            ],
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
        Screen::IdEntry { text, error } => id_entry(frame, theme, w, text, error.as_deref()),
        Screen::Session(s) => session(frame, m, theme, s),
    }
    // The layer that takes the keys is the one drawn over the screen.
    match m.layer() {
        Some(Mode::SaveFailed) => {
            save_failed(frame, theme, w, m.save_failure().unwrap_or_default())
        }
        Some(Mode::RobotFault) => robot_fault(
            frame,
            theme,
            w,
            m.session().and_then(|s| s.fault()).unwrap_or_default(),
        ),
        Some(Mode::Help) => {
            if let Some(on) = m.on_screen() {
                help(frame, theme, w, on);
            }
        }
        Some(Mode::QuitQuestion) => quit_question(frame, theme, w),
        Some(Mode::TakeOverQuestion) => {
            if let Some(Overlay::TakeOver(id)) = m.overlay() {
                take_over_question(frame, theme, w, id);
            }
        }
        _ => {}
    }
    if theme.ascii {
        ascii::frame(frame.buffer_mut());
    }
}

fn id_entry(frame: &mut Frame, t: Theme, w: &Words, text: &str, error: Option<&str>) {
    // Tall enough for the longest message to wrap in full (the ID rule is three lines).
    let area = centered(frame.area(), 64, 14);
    let mut lines = vec![
        Line::styled(w.get("id.title").to_string(), t.strong()),
        Line::from(""),
        Line::from(w.get("id.prompt").to_string()),
        Line::from(""),
        Line::from(w.fill("id.field", &[("id", text)])),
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
    // The close-up over the canvas, inside its border (it draws on the workspace's cells, so the
    // workspace knows nothing of it).
    if let Some(inset) = &v.workspace.inset {
        let inner = Block::bordered().inner(a.canvas);
        inset::draw(frame.buffer_mut(), inner, &v.workspace, inset, t);
    }
    panel::draw(frame, a.panel, &v.panel, t);
    answer(frame, a.slider, v.answer, t, m.words());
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
fn answer(frame: &mut Frame, area: Rect, answer: Answer, t: Theme, w: &Words) {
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
                words: w,
            },
            area,
        ),
        Answer::Move { given, ideal } => {
            let at = |key: &str, u: crate::math::Action| {
                let (x, y) = (format!("{:+.0}", u.x), format!("{:+.0}", u.y));
                w.fill(key, &[("x", &x), ("y", &y)])
            };
            let mut lines = vec![Line::styled(at("answer.move", given), t.you())];
            if let Some(ideal) = ideal {
                lines.push(Line::styled(at("answer.ideal", ideal), t.ideal()));
            }
            lines.push(Line::styled(
                t.words(w.get("answer.keys")).into_owned(),
                t.dim(),
            ));
            frame.render_widget(Paragraph::new(lines), area);
        }
    }
}

/// The keys that do something where the participant is (the same table as the footer).
fn help(frame: &mut Frame, t: Theme, w: &Words, on: OnScreen) {
    let mut lines = vec![
        Line::styled(w.get("help.keys").to_string(), t.strong()),
        Line::from(""),
    ];
    for e in keys::entries(Mode::Session(on)) {
        let line = format!("{:<18} {}", t.words(e.label(w)), e.what(w));
        lines.push(Line::from(t.words(&line).into_owned()));
    }
    lines.push(Line::from(""));
    let pointer = match on {
        OnScreen::Rewarding => w.get("help.click_slider"),
        OnScreen::Demonstrating => w.get("help.click_workspace"),
        _ => "",
    };
    if !pointer.is_empty() {
        lines.push(Line::from(pointer.to_string()));
    }
    lines.push(Line::styled(keys::shorts(Mode::Help, " ", w), t.dim()));
    let area = centered(frame.area(), 72, lines.len() as u16 + 2);
    frame.render_widget(Clear, area);
    frame.render_widget(
        Paragraph::new(lines).block(Block::bordered().title(w.get("help.title").to_string())),
        area,
    );
}

/// Between the keys of a question's key line.
const GAP: &str = "    ";

fn quit_question(frame: &mut Frame, t: Theme, w: &Words) {
    let lines = vec![
        Line::styled(w.get("quit.title").to_string(), t.strong()),
        Line::from(""),
        Line::from(w.get("quit.saved").to_string()),
        Line::from(""),
        Line::from(keys::shorts(Mode::QuitQuestion, GAP, w)),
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

fn take_over_question(frame: &mut Frame, t: Theme, w: &Words, id: &str) {
    let lines = vec![
        Line::styled(w.fill("take_over.title", &[("id", id)]), t.strong()),
        Line::from(""),
        Line::from(w.get("take_over.why").to_string()),
        Line::from(w.get("take_over.what").to_string()),
        Line::from(""),
        Line::from(keys::shorts(Mode::TakeOverQuestion, GAP, w)),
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

fn robot_fault(frame: &mut Frame, t: Theme, w: &Words, why: &str) {
    let lines = vec![
        Line::styled(w.get("fault.title").to_string(), t.strong()),
        Line::from(""),
        Line::from(why.to_string()),
        Line::from(""),
        Line::from(w.get("fault.saved").to_string()),
        Line::from(keys::shorts(Mode::RobotFault, GAP, w)),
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
fn save_failed(frame: &mut Frame, t: Theme, w: &Words, why: &str) {
    let lines = vec![
        Line::styled(w.get("save_failed.title").to_string(), t.strong()),
        Line::from(""),
        Line::from(w.get("save_failed.stop").to_string()),
        Line::from(""),
        Line::styled(w.get("save_failed.experimenter").to_string(), t.strong()),
        Line::from(format!("{why}.")),
        Line::from(w.get("save_failed.what").to_string()),
    ];
    let area = frame.area();
    frame.render_widget(Clear, area);
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: true })
            .block(Block::bordered().title(w.get("save_failed.frame").to_string())),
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
