//! The words beside the workspace: what to do now, in plain language, one function per stage.

use super::robot_words;
use super::{IDEAL_FILL, Piece, Role, Row, YOU_FILL, format_value, head_glyph, on_the_scale};
use crate::math::{Action, SkillParams, State};
use crate::study::protocol::TeachMode;
use crate::study::{Session, Stage, Turn};
use crate::tui::words::Word;
use crate::tui::words::Words;

/// What the screen shows beside the panel, which its words describe.
#[derive(Debug, Clone, Copy)]
pub(super) struct Shown {
    /// The robot's path is still being drawn.
    pub drawing: bool,
    /// A real arm is moving it.
    pub live: bool,
    /// Whether the move is magnified in an inset.
    pub magnified: Magnified,
    /// The spacing of the grid's dots, mm.
    pub grid_dot_mm: f64,
    /// The ideal path's end falls on the robot's end's cell, so it is drawn beside it.
    pub ends_meet: bool,
}

/// Whether the move is drawn larger beside the workspace's drawing of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Magnified {
    /// Long enough to read as it is (or magnified too little to be worth it).
    No,
    /// In an inset this many times larger.
    By(f64),
    /// Too short to read, but no inset finds a place that hides none of the marks.
    NoRoom,
}

/// The panel's rows for the session's current stage.
pub(super) fn rows(s: &Session, shown: Shown, w: &Words) -> Vec<Row> {
    let mut p = Rows {
        rows: Vec::new(),
        w,
    };
    match s.stage() {
        Stage::Welcome => welcome(&mut p, s),
        Stage::Instructions { phase } => instructions(&mut p, s, phase),
        Stage::Rating { phase, .. } if s.demonstrating(phase) => show_move(&mut p, s, phase, shown),
        Stage::Rating { phase, .. } => rate_move(&mut p, s, phase, shown),
        Stage::Feedback { phase, pair } if s.demonstrating(phase) => {
            move_feedback(&mut p, s, phase, pair)
        }
        Stage::Feedback { phase, pair } => reward_feedback(&mut p, s, phase, pair),
        Stage::Learnt { phase, .. } => learnt(&mut p, s, phase, shown),
        Stage::Advice { phase } => advice(&mut p, s, phase),
        Stage::Done => {
            p.line(Role::Strong, w.get(Word::DoneThanks));
            p.blank();
            p.para(w.get(Word::DoneSaved));
            if let Some(code) = &s.record().completion_code {
                p.line(Role::Plain, w.get(Word::DoneCode));
                p.line(Role::You, code.clone());
                p.blank();
            }
            p.line(Role::Strong, w.get(Word::DoneLeave));
        }
        Stage::Declined => {
            p.line(Role::Strong, w.get(Word::DeclinedThanks));
            p.blank();
            p.para(w.get(Word::DeclinedNothingKept));
            p.line(Role::Strong, w.get(Word::DoneLeave));
        }
        // A step is drawn across the whole window (view::document_rows), not in the panel.
        Stage::Step { .. } => {}
    }
    // A paragraph's blank line after the last one would take a row the words may need.
    while p.rows.last().is_some_and(Vec::is_empty) {
        p.rows.pop();
    }
    p.rows
}

/// The rows as they are written, and the words they are written in.
struct Rows<'w> {
    rows: Vec<Row>,
    w: &'w Words,
}

impl Rows<'_> {
    fn line(&mut self, role: Role, text: impl Into<String>) {
        self.rows.push(vec![Piece {
            role,
            text: text.into(),
        }]);
    }
    fn blank(&mut self) {
        self.rows.push(Vec::new());
    }
    /// A paragraph and the blank line after it.
    fn para(&mut self, text: impl Into<String>) {
        self.line(Role::Plain, text);
        self.blank();
    }
    /// A mark in its role, then plain words: a legend's entry.
    fn marked(&mut self, role: Role, mark: impl Into<String>, words: impl Into<String>) {
        self.rows.push(vec![
            Piece {
                role,
                text: mark.into(),
            },
            Piece {
                role: Role::Plain,
                text: words.into(),
            },
        ]);
    }
    fn heading(&mut self, text: impl Into<String>) {
        self.line(Role::Strong, text);
        self.blank();
    }
}

fn welcome(p: &mut Rows, s: &Session) {
    let w = p.w;
    let phases = &s.protocol().phases;
    p.line(Role::Strong, w.get(Word::WelcomeTitle));
    p.para(
        if phases.iter().all(|ph| ph.spec.teach == TeachMode::Actions) {
            w.get(Word::WelcomeActions)
        } else {
            w.get(Word::WelcomeRewards)
        },
    );
    p.para(w.fill(Word::WelcomeParts, &[("count", &phases.len().to_string())]));
    p.line(Role::Strong, w.get(Word::WelcomeBegin));
}

fn instructions(p: &mut Rows, s: &Session, phase: usize) {
    let spec = &s.protocol().phases[phase].spec;
    p.heading(spec.title.clone());
    p.para(spec.instructions.clone());
    let rec = &s.record().phases[phase];
    let w = p.w;
    let (ideal, mark) = ideal_mark(rec.teach, w);
    let values = [("ideal", ideal), ("mark", mark.as_str())];
    if rec.ideal_while_answering() {
        p.para(w.fill(Word::InstructionsIdealBefore, &values));
    } else if rec.guided {
        p.para(w.fill(Word::InstructionsIdealAfter, &values));
    }
    p.line(Role::Strong, w.get(Word::InstructionsStart));
}

/// What the ideal answer is called and how it is shown: in the instructions and on the screen
/// where it will appear, in the same words.
fn ideal_mark(teach: TeachMode, w: &Words) -> (&str, String) {
    match teach {
        TeachMode::Rewards => (
            w.get(Word::IdealReward),
            w.fill(Word::IdealRewardMark, &[("fill", IDEAL_FILL)]),
        ),
        TeachMode::Actions => (
            w.get(Word::IdealMove),
            w.get(Word::IdealMoveMark).to_string(),
        ),
    }
}

/// The grid's spacing, as drawn by the workspace (lines every 35 mm, dots `dot_mm` apart).
fn grid_words(dot_mm: f64, w: &Words) -> String {
    w.fill(Word::Grid, &[("dot", &dot_mm.to_string())])
}

/// The move's length in words, and whether it is drawn larger too.
fn move_length(u: crate::math::Action, magnified: Magnified, w: &Words) -> String {
    let length = format!("{:.1}", u.norm());
    match magnified {
        Magnified::No => w.fill(Word::MoveLength, &[("length", &length)]),
        Magnified::By(zoom) => {
            let zoom = format!("{zoom:.0}");
            w.fill(
                Word::MoveLengthMagnified,
                &[("length", &length), ("zoom", &zoom)],
            )
        }
        Magnified::NoRoom => w.fill(Word::MoveLengthNoRoom, &[("length", &length)]),
    }
}

/// What the workspace's marks mean; `arrow` and `move_words` name the action arrow.
fn legend(p: &mut Rows, s: &Session, phase: usize, arrow: &str, move_words: &str) {
    let w = p.w;
    p.marked(Role::You, "● ", w.get(Word::LegendHand));
    p.marked(Role::You, arrow, move_words);
    p.marked(Role::You, "□ ", w.get(Word::LegendBox));
    match s.protocol().phases[phase].skill.params() {
        SkillParams::Point { .. } => p.marked(Role::Target, "+ ", w.get(Word::LegendPoint)),
        SkillParams::Line { alpha, .. } => p.marked(
            Role::Target,
            super::line_glyph(alpha),
            w.get(Word::LegendLine),
        ),
    }
    p.blank();
}

fn show_move(p: &mut Rows, s: &Session, phase: usize, shown: Shown) {
    let w = p.w;
    p.heading(w.get(Word::ShowHeading));
    let arrow = format!("━{} ", head_glyph(s.arrow()));
    legend(p, s, phase, &arrow, w.get(Word::ShowArrow));
    p.para(format!(
        "{} {}",
        move_length(s.arrow(), shown.magnified, w),
        grid_words(shown.grid_dot_mm, w)
    ));
    p.para(w.get(Word::ShowWhat));
    let rec = &s.record().phases[phase];
    if rec.ideal_while_answering() {
        let ideal = match s.stage() {
            Stage::Rating { pair, .. } => rec.pairs[pair].ideal_action.map(Action::from),
            _ => None,
        };
        let head = ideal.map_or("▶", head_glyph);
        p.marked(Role::Ideal, format!("╍{head} "), w.get(Word::ShowIdeal));
    } else if rec.guided {
        let (ideal, mark) = ideal_mark(TeachMode::Actions, w);
        p.para(w.fill(Word::AfterEnter, &[("ideal", ideal), ("mark", &mark)]));
    }
}

fn rate_move(p: &mut Rows, s: &Session, phase: usize, shown: Shown) {
    let w = p.w;
    p.heading(w.get(Word::RateHeading));
    let moved = match s.stage() {
        Stage::Rating { pair, .. } => Some(s.protocol().phases[phase].pairs[pair].1),
        _ => None,
    };
    let arrow = format!("━{} ", moved.map_or("▶", head_glyph));
    legend(p, s, phase, &arrow, w.get(Word::RateArrow));
    if let Some(u) = moved {
        p.para(format!(
            "{} {}",
            move_length(u, shown.magnified, w),
            grid_words(shown.grid_dot_mm, w)
        ));
    }
    // The scale's own ends, as the slider writes them.
    let scale = s.scale();
    let (best, worst) = (format_value(scale.max), format_value(scale.min));
    p.para(w.fill(Word::RateWhat, &[("best", &best), ("worst", &worst)]));
    let rec = &s.record().phases[phase];
    if rec.ideal_while_answering() {
        p.marked(Role::Ideal, IDEAL_FILL.repeat(3), w.get(Word::RateIdeal));
    } else if rec.guided {
        let (ideal, mark) = ideal_mark(TeachMode::Rewards, w);
        p.para(w.fill(Word::AfterEnter, &[("ideal", ideal), ("mark", &mark)]));
    }
}

fn move_feedback(p: &mut Rows, s: &Session, phase: usize, pair: usize) {
    let answer = &s.record().phases[phase].pairs[pair];
    let given = answer.demo.unwrap_or_default();
    let ideal = answer.ideal_action.unwrap_or_default();
    let off = (given[0] - ideal[0]).hypot(given[1] - ideal[1]);
    let w = p.w;
    p.heading(w.get(Word::FeedbackMoveHeading));
    let (x, y) = (format!("{:+.0}", given[0]), format!("{:+.0}", given[1]));
    p.line(
        Role::You,
        w.fill(Word::FeedbackYouShowed, &[("x", &x), ("y", &y)]),
    );
    let (x, y) = (format!("{:+.1}", ideal[0]), format!("{:+.1}", ideal[1]));
    p.line(
        Role::Ideal,
        w.fill(Word::FeedbackIdealMove, &[("x", &x), ("y", &y)]),
    );
    p.blank();
    p.para(if off < 1.0 {
        w.get(Word::VerdictSpotOn).to_string()
    } else {
        w.fill(Word::FeedbackMoveOff, &[("distance", &format!("{off:.1}"))])
    });
    p.para(w.get(Word::FeedbackMoveNext));
}

fn reward_feedback(p: &mut Rows, s: &Session, phase: usize, pair: usize) {
    let answer = &s.record().phases[phase].pairs[pair];
    let given = answer.reward.unwrap_or(f64::NAN);
    let w = p.w;
    p.heading(w.get(Word::FeedbackRewardHeading));
    p.marked(
        Role::You,
        w.fill(Word::FeedbackYouGave, &[("fill", YOU_FILL)]),
        format_value(given),
    );
    let step = s.scale().fine;
    p.marked(
        Role::Ideal,
        w.fill(Word::FeedbackIdealReward, &[("fill", IDEAL_FILL)]),
        format_value(on_the_scale(answer.ideal_reward, step)),
    );
    p.blank();
    p.para(verdict(given, answer.ideal_reward, step, w));
    p.para(w.get(Word::FeedbackRewardNext));
}

fn learnt(p: &mut Rows, s: &Session, phase: usize, run_view: Shown) {
    let (running, live) = (run_view.drawing, run_view.live);
    let rec = &s.record().phases[phase];
    let result = rec.result.as_ref();
    let w = p.w;
    let described = result
        .and_then(|r| r.robot.as_ref())
        .filter(|_| !running)
        .map(|run| {
            let path: Vec<State> = run.planned[..run.reached.min(run.planned.len())]
                .iter()
                .map(|&x| State::from(x))
                .collect();
            let skill = &s.protocol().phases[phase].skill;
            robot_words::describe(
                skill,
                &path,
                run.planned.len(),
                &run.outcome,
                s.turn().and_then(Turn::halt),
                w,
            )
        });
    // The rater is never blamed for the learner's limit: rewards this close to the ideal ones
    // leave the learner, not the person, unsettled.
    let learner = match result {
        Some(r) if !r.determined => Some(w.get(Word::LearntUndetermined).to_string()),
        Some(r) if !r.converged => {
            let errors = crate::study::outcome::errors(s.record(), phase);
            let off =
                (!errors.is_empty()).then(|| errors.iter().sum::<f64>() / errors.len() as f64);
            // How far the rewards are from any one reward of the skill's form: the spread of
            // their quadratic fit (what `diagnose` calls consistency).
            let pairs = crate::study::outcome::rated_pairs(s.record(), phase);
            let skill = &s.protocol().phases[phase].skill;
            let spread = crate::math::diagnose::fit(skill, &pairs).residual_sd;
            Some(unsettled(off, spread, s.scale().coarse, w))
        }
        _ => None,
    };
    let last = match (running, live) {
        (true, true) => Word::LearntArmMoving,
        (true, false) => Word::LearntDrawing,
        _ => Word::Continue,
    };
    p.rows.extend(learnt_rows(
        w,
        rec.guided,
        run_view.ends_meet,
        described,
        learner,
        last,
    ));
}

/// The robot's screen from its words: what it did, what limited its learner, and the line
/// that says what happens next.
pub(crate) fn learnt_rows(
    w: &Words,
    guided: bool,
    ends_meet: bool,
    described: Option<String>,
    learner: Option<String>,
    last: Word,
) -> Vec<Row> {
    let mut p = Rows {
        rows: Vec::new(),
        w,
    };
    p.heading(w.get(Word::LearntHeading));
    p.marked(Role::You, "━━ ", w.get(Word::LearntPath));
    if guided {
        let ideal = if ends_meet {
            Word::LearntIdealPathBeside
        } else {
            Word::LearntIdealPath
        };
        p.marked(Role::Ideal, "╍╍ ", w.get(ideal));
    }
    p.blank();
    for words in described.into_iter().chain(learner) {
        p.para(words);
    }
    p.line(Role::Strong, w.get(last));
    p.rows
}

/// Why the robot's learning did not settle, blaming no one the record does not show at fault:
/// for rewards within half a coarse step of the ideal ones on average, the learner's
/// sensitivity to small differences (a careful rater's 8 rounded rewards can leave it so); for
/// rewards that no one reward of the skill's form fits (their fit's residuals spread more than
/// half a coarse step), that rewards agreeing with each other help it settle; else only that
/// it did not settle.
pub(crate) fn unsettled(
    mean_off: Option<f64>,
    spread: Option<f64>,
    coarse: f64,
    w: &Words,
) -> String {
    match (mean_off, spread) {
        (Some(off), _) if off <= coarse / 2.0 => {
            let off = format!("{off:.1}");
            w.fill(Word::LearntUnsettledClose, &[("off", &off)])
        }
        (_, Some(sd)) if sd > coarse / 2.0 => w.get(Word::LearntUnsettled).to_string(),
        _ => w.get(Word::LearntUnsettledOnly).to_string(),
    }
}

fn advice(p: &mut Rows, s: &Session, phase: usize) {
    let rec = &s.record().phases[phase];
    let w = p.w;
    p.heading(w.get(Word::AdviceHeading));
    if let Some(advice) = &rec.advice {
        // The reading in the protocol's words where it has a name this version knows; else as
        // the record wrote it.
        let reading = match advice
            .key
            .as_ref()
            .and_then(|k| Word::named(&format!("reading.{k}")))
        {
            Some(key) => {
                let values: Vec<(&str, &str)> = advice
                    .values
                    .iter()
                    .map(|(k, v)| (k.as_str(), v.as_str()))
                    .collect();
                w.fill(key, &values)
            }
            _ => advice.reading.clone(),
        };
        p.para(w.fill(Word::AdviceReading, &[("reading", &reading)]));
        if let Some(answer) = rec.pairs.get(advice.example) {
            let given = answer.reward.map_or("—".into(), format_value);
            let ideal = format_value(on_the_scale(answer.ideal_reward, s.scale().fine));
            p.para(w.fill(Word::AdviceExample, &[("given", &given), ("ideal", &ideal)]));
        }
    }
    p.line(Role::Strong, w.get(Word::Continue));
}

/// The verdict on a reward, decided from the very values the screen shows (each on the
/// slider's scale of `step`, rounded once), so that the words and the numbers beside them
/// always agree and equal ideals always read equal.
pub(super) fn verdict(given: f64, ideal: f64, step: f64, w: &Words) -> String {
    let off = on_the_scale(given, step) - on_the_scale(ideal, step);
    let amount = format_value(on_the_scale(off.abs(), step));
    if off.abs() < step / 2.0 {
        w.get(Word::VerdictSpotOn).to_string()
    } else if off > 0.0 {
        w.fill(Word::VerdictHigh, &[("amount", &amount)])
    } else {
        w.fill(Word::VerdictLow, &[("amount", &amount)])
    }
}

#[cfg(test)]
mod tests {
    use super::super::line_glyph;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    #[test]
    fn the_target_lines_mark_runs_as_the_line_does() {
        // S2's line r1 = 0 (normal along −r1): upright, as the instructions' "marked |".
        assert_eq!(line_glyph(PI), "│ ");
        assert_eq!(line_glyph(0.0), "│ ");
        // Normal straight up: the line r2 = const runs across.
        assert_eq!(line_glyph(FRAC_PI_2), "── ");
        // Normal at 45°: the line runs along (−1, 1), from the bottom right to the top left.
        assert_eq!(line_glyph(FRAC_PI_4), "╲ ");
        assert_eq!(line_glyph(-FRAC_PI_4), "╱ ");
    }
}
