//! Drawing only: each screen and region from what `view` decided and the model holds; nothing
//! here decides what to show.

pub mod ascii;
mod document;
pub(crate) mod inset;
pub mod panel;
pub mod slider;
pub mod theme;
pub mod workspace;

use crate::tui::words::Word;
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
            Word::TooSmall,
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
        Some(Mode::DeclineQuestion) => decline_question(frame, theme, w),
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
        Line::styled(w.get(Word::IdTitle).to_string(), t.strong()),
        Line::from(""),
        Line::from(w.get(Word::IdPrompt).to_string()),
        Line::from(""),
        Line::from(w.fill(Word::IdField, &[("id", text)])),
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
    let v = view::session(m, s, frame.area(), &inset::placed);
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
        inset::draw(frame.buffer_mut(), &v.workspace, inset, t);
    }
    let room = a.panel_room(!matches!(v.answer, view::Answer::None));
    panel::draw(frame, a.panel, room, &v.panel, t);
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
            let at = |key: Word, u: crate::math::Action| {
                let (x, y) = (format!("{:+.0}", u.x), format!("{:+.0}", u.y));
                w.fill(key, &[("x", &x), ("y", &y)])
            };
            let mut lines = vec![Line::styled(at(Word::AnswerMove, given), t.you())];
            if let Some(ideal) = ideal {
                lines.push(Line::styled(at(Word::AnswerIdeal, ideal), t.ideal()));
            }
            lines.push(Line::styled(
                t.words(w.get(Word::AnswerKeys)).into_owned(),
                t.dim(),
            ));
            frame.render_widget(Paragraph::new(lines), area);
        }
    }
}

/// The help box's width inside its border.
const HELP_INNER: u16 = 70;

/// The keys that do something where the participant is (the same table as the footer).
fn help(frame: &mut Frame, t: Theme, w: &Words, on: OnScreen) {
    let mut lines = vec![
        Line::styled(w.get(Word::HelpKeys).to_string(), t.strong()),
        Line::from(""),
    ];
    for e in keys::entries(Mode::Session(on)) {
        let (label, what) = (keys::label(e, w), e.what(w));
        // A label too long to share its line with what it does has the line to itself.
        let width = textwrap::core::display_width;
        let line = if width(&label) + 1 + width(what) > HELP_INNER as usize {
            format!("{label}\n{:<18} {what}", "")
        } else {
            format!("{label:<18} {what}")
        };
        for part in t.words(&line).lines() {
            lines.push(Line::from(part.to_string()));
        }
    }
    lines.push(Line::from(""));
    let pointer = match on {
        OnScreen::Rewarding => w.get(Word::HelpClickSlider),
        OnScreen::Demonstrating => w.get(Word::HelpClickWorkspace),
        _ => "",
    };
    if !pointer.is_empty() {
        lines.push(Line::from(pointer.to_string()));
    }
    lines.push(Line::styled(keys::shorts(Mode::Help, " ", w), t.dim()));
    let area = centered(frame.area(), HELP_INNER + 2, lines.len() as u16 + 2);
    frame.render_widget(Clear, area);
    frame.render_widget(
        Paragraph::new(lines).block(Block::bordered().title(w.get(Word::HelpTitle).to_string())),
        area,
    );
}

/// Between the keys of a question's key line.
const GAP: &str = "    ";

fn quit_question(frame: &mut Frame, t: Theme, w: &Words) {
    let title = w.get(Word::QuitTitle).to_string();
    let body = [w.get(Word::QuitSaved).to_string(), String::new()];
    question(frame, t, w, (title, &body), Mode::QuitQuestion, (50, 8));
}

fn decline_question(frame: &mut Frame, t: Theme, w: &Words) {
    let title = w.get(Word::DeclineTitle).to_string();
    let body = [w.get(Word::DeclineWhat).to_string(), String::new()];
    question(frame, t, w, (title, &body), Mode::DeclineQuestion, (56, 9));
}

fn take_over_question(frame: &mut Frame, t: Theme, w: &Words, id: &str) {
    let title = w.fill(Word::TakeOverTitle, &[("id", id)]);
    let body = [
        w.get(Word::TakeOverWhy).to_string(),
        w.get(Word::TakeOverWhat).to_string(),
        String::new(),
    ];
    question(frame, t, w, (title, &body), Mode::TakeOverQuestion, (64, 9));
}

fn robot_fault(frame: &mut Frame, t: Theme, w: &Words, why: &str) {
    let title = w.get(Word::FaultTitle).to_string();
    let body = [
        why.to_string(),
        String::new(),
        w.get(Word::FaultSaved).to_string(),
    ];
    question(frame, t, w, (title, &body), Mode::RobotFault, (64, 12));
}

/// A question over the screen in a box of `size`: its title, a blank line, its body's lines,
/// and the keys that answer it (from the key list, in `mode`).
fn question(
    frame: &mut Frame,
    t: Theme,
    w: &Words,
    (title, body): (String, &[String]),
    mode: Mode,
    (width, height): (u16, u16),
) {
    let mut lines = vec![Line::styled(title, t.strong()), Line::from("")];
    lines.extend(body.iter().map(|l| Line::from(l.clone())));
    lines.push(Line::from(keys::shorts(mode, GAP, w)));
    let area = centered(frame.area(), width, height);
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
        Line::styled(w.get(Word::SaveFailedTitle).to_string(), t.strong()),
        Line::from(""),
        Line::from(w.get(Word::SaveFailedStop).to_string()),
        Line::from(""),
        Line::styled(w.get(Word::SaveFailedExperimenter).to_string(), t.strong()),
        Line::from(format!("{why}.")),
        Line::from(w.get(Word::SaveFailedWhat).to_string()),
    ];
    let area = frame.area();
    frame.render_widget(Clear, area);
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: true })
            .block(Block::bordered().title(w.get(Word::SaveFailedFrame).to_string())),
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

#[cfg(test)]
mod tests;
