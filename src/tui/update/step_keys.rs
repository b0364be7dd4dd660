//! What a command does on a step around the phases: reading a document through (the consent
//! form must be read to its end before it can be agreed to), agreeing or declining, and
//! writing, confirming and going back through a questionnaire's answers.

use super::{AppEffect, Model, OnScreen};
use crate::study::{Edit, Input, Stage};
use crate::tui::command::Command;
use crate::tui::document;
use crate::tui::words::Word;

/// Applies a command on a step (the help and quitting are the session's own).
pub(super) fn step(m: &mut Model, command: Command, now_ms: u64) -> Vec<AppEffect> {
    let typing = m.on_screen() == Some(OnScreen::Typing);
    let edit = |m: &mut Model, e: Edit| m.input(Input::Edit(e), now_ms);
    match command {
        Command::Scroll(n) => scroll_by(m, i64::from(n)),
        Command::ScrollPage(n) => {
            let page = i64::from(page_rows(m).saturating_sub(1).max(1));
            scroll_by(m, i64::from(n) * page)
        }
        Command::Agree if m.scroll < last_scroll(m) => {
            m.notice = Some(m.words.get(Word::NoticeReadToEnd).into());
            vec![]
        }
        Command::Agree => m.input(Input::Agree, now_ms),
        // Declining ends the session for good: it is asked first, as quitting is.
        Command::Decline => {
            m.overlay = Some(super::Overlay::DeclineQuestion);
            vec![]
        }
        Command::Confirm => m.input(Input::Confirm, now_ms),
        Command::Back if typing => edit(m, Edit::Erase),
        Command::Move(-1) if typing => back(m, now_ms),
        Command::Back => back(m, now_ms),
        Command::Move(n) if n < 0 => edit(m, Edit::Prev),
        Command::Move(_) => edit(m, Edit::Next),
        Command::Pick(i) if i >= options(m) => {
            let count = options(m).to_string();
            m.notice = Some(m.words.fill(Word::NoticeOnlyOptions, &[("count", &count)]));
            vec![]
        }
        Command::Pick(i) => edit(m, Edit::Pick(i)),
        Command::Toggle => edit(m, Edit::Toggle),
        Command::Type(c) => edit(m, Edit::Char(c)),
        _ => vec![],
    }
}

impl Model {
    /// Whether a command does something on the screen as it is, for the footer to name it: a
    /// number beyond the question's options, or reading on through a text that fits, does not.
    pub fn does_something(&self, command: Command) -> bool {
        match command {
            Command::Pick(i) => i < options(self),
            Command::Scroll(_) | Command::ScrollPage(_) => last_scroll(self) > 0,
            _ => true,
        }
    }
}

/// To the question before, or a word that there is none.
fn back(m: &mut Model, now_ms: u64) -> Vec<AppEffect> {
    if let Some(Stage::Step { item: 0, .. }) = m.session().map(|s| s.stage()) {
        m.notice = Some(m.words.get(Word::NoticeFirstQuestion).into());
        return vec![];
    }
    m.input(Input::Back, now_ms)
}

/// The rows of the document's body at the window's size.
fn page_rows(m: &Model) -> u16 {
    document::body_size(m.size.0, m.size.1).1
}

/// The furthest the document scrolls: its last row at the bottom of the body.
pub(super) fn last_scroll(m: &Model) -> u16 {
    let Some(s) = m.session() else {
        return 0;
    };
    let (width, height) = document::body_size(m.size.0, m.size.1);
    let rows = document::rows(s, width, &m.words).len();
    u16::try_from(rows.saturating_sub(usize::from(height))).unwrap_or(u16::MAX)
}

fn scroll_by(m: &mut Model, by: i64) -> Vec<AppEffect> {
    let to = (i64::from(m.scroll) + by).clamp(0, i64::from(last_scroll(m)));
    let to = u16::try_from(to).unwrap_or(0);
    if to == m.scroll {
        // Nothing moved: say why, and what to do from here.
        let key = match (by < 0, m.on_screen()) {
            (true, _) => Word::NoticeBeginning,
            (false, Some(OnScreen::Consenting)) => Word::NoticeEndConsent,
            (false, _) => Word::NoticeEnd,
        };
        m.notice = Some(m.words.get(key).into());
    }
    m.scroll = to;
    vec![]
}

/// How many options the question on screen has.
fn options(m: &Model) -> usize {
    match m.session().map(|s| (s, s.stage())) {
        Some((s, Stage::Step { step, item })) => s.protocol().file.steps[step]
            .items
            .get(item)
            .map_or(0, |i| i.answer.options()),
        _ => 0,
    }
}
