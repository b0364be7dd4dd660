//! What a step around the phases shows (consent, a questionnaire's question, a message, the
//! debrief, the end screens' words): full-width rows wrapped to the window by display width, so
//! that wide characters fit, and that the keys' part (how far the consent has been read) and the
//! drawing see the same lines.

use super::rows::{Piece, Role, Row, format_value};
use super::words::Words;
use crate::study::protocol::{ItemKind, StepKind};
use crate::study::{AnswerProblem, Draft, Session, Stage};
use crate::tui::words::Word;

/// Where the document's body goes in a window of `width`×`height`: the rows between the header
/// and the notice line, inside a border.
pub fn body_size(width: u16, height: u16) -> (u16, u16) {
    (width.saturating_sub(4), height.saturating_sub(5))
}

/// The rows of the step on screen, wrapped to `width` columns; empty off a step.
pub fn rows(s: &Session, width: u16, w: &Words) -> Vec<Row> {
    page(s, width, w).0
}

/// The rows, and the row a question's page must keep in view: the refusal, if there is one,
/// else the option under the cursor or the typed answer. (A question longer than the window is
/// scrolled to it; a document is scrolled by the participant.)
pub fn page(s: &Session, width: u16, w: &Words) -> (Vec<Row>, Option<usize>) {
    let Stage::Step { step, item } = s.stage() else {
        return (Vec::new(), None);
    };
    let spec = &s.protocol().file.steps[step];
    let mut out = Vec::new();
    let width = usize::from(width.max(10));
    if spec.kind != StepKind::Questionnaire {
        para(&mut out, Role::Plain, &spec.text, width);
        return (out, None);
    }
    if item == 0 && !spec.text.trim().is_empty() {
        para(&mut out, Role::Dim, &spec.text, width);
        out.push(Vec::new());
    }
    let question = &spec.items[item];
    let key = if question.required {
        Word::QuestionNumber
    } else {
        Word::QuestionNumberOptional
    };
    let (number, count) = ((item + 1).to_string(), spec.items.len().to_string());
    out.push(vec![Piece {
        role: Role::Dim,
        text: w.fill(key, &[("number", &number), ("count", &count)]),
    }]);
    para(&mut out, Role::Strong, &question.text, width);
    out.push(Vec::new());
    let mut focus = match (&question.answer, s.draft()) {
        (ItemKind::Number { .. } | ItemKind::Text { .. }, Draft::Typed(t)) => {
            typed(&mut out, &question.answer, t, width, w)
        }
        (answer, draft) => options(&mut out, answer, draft, width),
    };
    if let Some(p) = s.problem() {
        out.push(Vec::new());
        focus = Some(out.len());
        para(&mut out, Role::You, &problem_words(p, w), width);
    }
    (out, focus)
}

/// A text wrapped to `width` in one role, its blank lines kept.
fn para(out: &mut Vec<Row>, role: Role, text: &str, width: usize) {
    for line in text.split('\n') {
        if line.trim().is_empty() {
            out.push(Vec::new());
            continue;
        }
        for w in textwrap::wrap(line, width) {
            out.push(vec![Piece {
                role,
                text: w.into_owned(),
            }]);
        }
    }
}

/// A question's options, the cursor's and the chosen ones marked; the row of the cursor.
fn options(out: &mut Vec<Row>, answer: &ItemKind, draft: &Draft, width: usize) -> Option<usize> {
    let mut focus = None;
    let mut option =
        |out: &mut Vec<Row>, cursor: bool, chosen: bool, several: bool, words: String| {
            if cursor {
                focus = Some(out.len());
            }
            let mark = match (chosen, several) {
                (true, false) => "(•)",
                (false, false) => "( )",
                (true, true) => "[x]",
                (false, true) => "[ ]",
            };
            let role = if chosen { Role::You } else { Role::Plain };
            let text = format!("{} {mark} {words}", if cursor { ">" } else { " " });
            for (k, w) in textwrap::wrap(&text, width).into_iter().enumerate() {
                let text = if k == 0 {
                    w.into_owned()
                } else {
                    format!("      {w}")
                };
                out.push(vec![Piece { role, text }]);
            }
        };
    match (answer, draft) {
        (ItemKind::Likert { points, anchors }, Draft::One(sel)) => {
            for p in 0..*points {
                let label = match p {
                    0 => format!("{}  {}", p + 1, anchors[0]),
                    p if p + 1 == *points => format!("{}  {}", p + 1, anchors[1]),
                    p => format!("{}", p + 1),
                };
                option(out, *sel == Some(p), *sel == Some(p), false, label);
            }
        }
        (ItemKind::Choice { options }, Draft::One(sel)) => {
            for (k, o) in options.iter().enumerate() {
                let label = format!("{}  {o}", k + 1);
                option(out, *sel == Some(k), *sel == Some(k), false, label);
            }
        }
        (ItemKind::Multi { options }, Draft::Several { cursor, chosen }) => {
            for (k, o) in options.iter().enumerate() {
                let label = format!("{}  {o}", k + 1);
                option(out, *cursor == k, chosen[k], true, label);
            }
        }
        _ => {}
    }
    focus
}

/// A typed answer (a number with its range, or words with their length); the row where the
/// next character goes.
fn typed(out: &mut Vec<Row>, answer: &ItemKind, t: &str, width: usize, w: &Words) -> Option<usize> {
    match answer {
        ItemKind::Number {
            min,
            max,
            unit,
            integer,
        } => {
            let unit = if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            };
            let (min, max) = (format_value(*min), format_value(*max));
            // The format is said before any refusal: a whole number where only one is taken.
            let range = if *integer {
                Word::QuestionRangeWhole
            } else {
                Word::QuestionRange
            };
            let focus = Some(out.len());
            out.push(vec![Piece {
                role: Role::You,
                text: w.fill(Word::QuestionAnswer, &[("typed", t), ("unit", &unit)]),
            }]);
            out.push(vec![Piece {
                role: Role::Dim,
                text: w.fill(range, &[("min", &min), ("max", &max)]),
            }]);
            focus
        }
        ItemKind::Text { max_chars } => {
            let typed = w.fill(Word::QuestionAnswer, &[("typed", t), ("unit", "")]);
            let wrapped = textwrap::wrap(&typed, width);
            // The end of the typed words, where the next character goes.
            let focus = Some(out.len() + wrapped.len() - 1);
            for w in wrapped {
                out.push(vec![Piece {
                    role: Role::You,
                    text: w.into_owned(),
                }]);
            }
            let (count, max) = (t.chars().count().to_string(), max_chars.to_string());
            out.push(vec![Piece {
                role: Role::Dim,
                text: w.fill(Word::QuestionLength, &[("count", &count), ("max", &max)]),
            }]);
            focus
        }
        _ => None,
    }
}

/// What the screen says of a refused answer.
fn problem_words(p: AnswerProblem, w: &Words) -> String {
    match p {
        AnswerProblem::Unanswered => w.get(Word::ProblemUnanswered).into(),
        AnswerProblem::NotANumber => w.get(Word::ProblemNotANumber).into(),
        AnswerProblem::OutOfRange { min, max } => {
            let (min, max) = (format_value(min), format_value(max));
            w.fill(Word::ProblemOutOfRange, &[("min", &min), ("max", &max)])
        }
        AnswerProblem::NotWhole => w.get(Word::ProblemNotWhole).into(),
        AnswerProblem::TooManyDigits => w.fill(
            Word::ProblemTooManyDigits,
            &[("max", &crate::study::MAX_DIGITS.to_string())],
        ),
        AnswerProblem::NotTypable => w.get(Word::ProblemNotTypable).into(),
        AnswerProblem::TooLong { max } => {
            w.fill(Word::ProblemTooLong, &[("max", &max.to_string())])
        }
    }
}
