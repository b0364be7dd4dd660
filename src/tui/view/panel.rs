//! The words beside the workspace: what to do now, in plain language, one function per stage.

use super::robot_words;
use super::{IDEAL_FILL, Piece, Role, Row, YOU_FILL, format_value};
use crate::math::{SkillParams, State};
use crate::study::protocol::TeachMode;
use crate::study::{Session, Stage};

/// What the screen shows beside the panel, which its words describe.
#[derive(Debug, Clone, Copy)]
pub(super) struct Shown {
    /// The robot's path is still being drawn.
    pub drawing: bool,
    /// A real arm is moving it.
    pub live: bool,
    /// The arm was halted because the window became too small to watch it.
    pub halted_for_window: bool,
    /// The move is magnified in an inset.
    pub magnified: bool,
    /// The spacing of the grid's dots, mm.
    pub grid_dot_mm: f64,
}

/// The panel's rows for the session's current stage.
pub(super) fn rows(s: &Session, shown: Shown) -> Vec<Row> {
    let mut p = Rows::default();
    match s.stage() {
        Stage::Welcome => welcome(&mut p, s),
        Stage::Instructions { phase } => instructions(&mut p, s, phase),
        Stage::Rating { phase, .. } if s.demonstrating(phase) => show_move(&mut p, s, phase, shown),
        Stage::Rating { phase, .. } => rate_move(&mut p, s, phase, shown),
        Stage::Feedback { phase, pair } if s.demonstrating(phase) => {
            move_feedback(&mut p, s, phase, pair)
        }
        Stage::Feedback { phase, pair } => reward_feedback(&mut p, s, phase, pair),
        Stage::Learnt { phase } => learnt(&mut p, s, phase, shown),
        Stage::Advice { phase } => advice(&mut p, s, phase),
        Stage::Done => {
            p.line(Role::Strong, "Thank you!");
            p.blank();
            p.para("You have finished every part. Your answers are saved.");
            if let Some(code) = &s.record().completion_code {
                p.line(Role::Plain, "Your completion code:");
                p.line(Role::You, code.clone());
                p.blank();
            }
            p.line(Role::Strong, "Press Enter or q to leave.");
        }
        Stage::Declined => {
            p.line(Role::Strong, "Thank you.");
            p.blank();
            p.para("You chose not to take part. Nothing you answered has been kept.");
            p.line(Role::Strong, "Press Enter or q to leave.");
        }
        // A step is drawn across the whole window (view::document_rows), not in the panel.
        Stage::Step { .. } => {}
    }
    p.0
}

/// The rows as they are written.
#[derive(Default)]
struct Rows(Vec<Row>);

impl Rows {
    fn line(&mut self, role: Role, text: impl Into<String>) {
        self.0.push(vec![Piece {
            role,
            text: text.into(),
        }]);
    }
    fn blank(&mut self) {
        self.0.push(Vec::new());
    }
    /// A paragraph and the blank line after it.
    fn para(&mut self, text: impl Into<String>) {
        self.line(Role::Plain, text);
        self.blank();
    }
    /// A mark in its role, then plain words: a legend's entry.
    fn marked(&mut self, role: Role, mark: impl Into<String>, words: impl Into<String>) {
        self.0.push(vec![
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
    let phases = &s.protocol().phases;
    p.line(Role::Strong, "Welcome");
    p.para(if phases.iter().all(|ph| ph.spec.teach == TeachMode::Actions) {
        "You will teach a robot arm a skill by showing it moves. In each situation you see where the robot's hand is (●). Set the arrow to the move the hand should make, with the arrow keys, then press Enter."
    } else {
        "You will teach a robot arm a skill by rewarding its moves. In each situation you see where the robot's hand is (●) and the move it makes (the arrow). Use the slider at the bottom to say how good that move is, then press Enter."
    });
    p.para(format!(
        "There are {} short parts. Your answers are saved as you go.",
        phases.len()
    ));
    p.line(Role::Strong, "Press Enter to begin.");
}

fn instructions(p: &mut Rows, s: &Session, phase: usize) {
    let spec = &s.protocol().phases[phase].spec;
    p.heading(spec.title.clone());
    p.para(spec.instructions.clone());
    let rec = &s.record().phases[phase];
    let (ideal, mark) = ideal_mark(rec.teach);
    if rec.ideal_while_answering() {
        p.para(format!(
            "In this part the ideal {ideal} is shown as {mark} while you answer: a worked example."
        ));
    } else if rec.guided {
        p.para(format!(
            "In this part, once you press Enter, the ideal {ideal} is shown as {mark}, with the difference in words."
        ));
    }
    p.line(Role::Strong, "Press Enter to start.");
}

/// What the ideal answer is called and how it is shown: in the instructions and on the screen
/// where it will appear, in the same words.
fn ideal_mark(teach: TeachMode) -> (&'static str, String) {
    match teach {
        TeachMode::Rewards => ("reward", format!("a second bar ({IDEAL_FILL}) under yours")),
        TeachMode::Actions => ("move", "a dashed arrow (╍▶) beside yours".to_string()),
    }
}

/// The grid's spacing, as drawn by the workspace (lines every 35 mm, dots `dot_mm` apart).
fn grid_words(dot_mm: f64) -> String {
    format!("Grid lines are 35 mm apart, their dots {dot_mm} mm.")
}

/// The move's length in words; a short one is also shown magnified in a corner.
fn move_length(u: crate::math::Action, magnified: bool) -> String {
    let len = u.norm();
    if magnified {
        format!("This move is {len:.1} mm long (magnified in the corner).")
    } else {
        format!("This move is {len:.1} mm long.")
    }
}

/// What the workspace's marks mean; `arrow` and `move_words` name the action arrow.
fn legend(p: &mut Rows, s: &Session, phase: usize, arrow: &str, move_words: &str) {
    p.marked(Role::You, "● ", "where the hand is");
    p.marked(Role::You, arrow, move_words);
    p.marked(Role::You, "□ ", "the biggest moves allowed");
    match s.protocol().phases[phase].skill.params() {
        SkillParams::Point { .. } => p.marked(Role::Target, "+ ", "the target point"),
        SkillParams::Line { alpha, .. } => {
            p.marked(Role::Target, super::line_glyph(alpha), "the target line")
        }
    }
    p.blank();
}

fn show_move(p: &mut Rows, s: &Session, phase: usize, shown: Shown) {
    p.heading("Where should the hand move?");
    legend(p, s, phase, "━▶ ", "the move you show");
    p.para(format!(
        "{} {}",
        move_length(s.arrow(), shown.magnified),
        grid_words(shown.grid_dot_mm)
    ));
    p.para("Set the arrow to the move the robot should make from here, then press Enter.");
    let rec = &s.record().phases[phase];
    if rec.ideal_while_answering() {
        p.marked(Role::Ideal, "╍▶ ", "the ideal move from here");
    } else if rec.guided {
        let (ideal, mark) = ideal_mark(TeachMode::Actions);
        p.para(format!("After Enter you see the ideal {ideal} as {mark}."));
    }
}

fn rate_move(p: &mut Rows, s: &Session, phase: usize, shown: Shown) {
    p.heading("How good is this move?");
    legend(p, s, phase, "→ ", "the move it makes");
    if let Stage::Rating { pair, .. } = s.stage() {
        let (_, u) = s.protocol().phases[phase].pairs[pair];
        p.para(format!(
            "{} {}",
            move_length(u, shown.magnified),
            grid_words(shown.grid_dot_mm)
        ));
    }
    p.para("Set the reward with the slider (0 is the best, -100 the worst) and press Enter.");
    let rec = &s.record().phases[phase];
    if rec.ideal_while_answering() {
        p.marked(
            Role::Ideal,
            IDEAL_FILL.repeat(3),
            " the ideal reward for this move",
        );
    } else if rec.guided {
        let (ideal, mark) = ideal_mark(TeachMode::Rewards);
        p.para(format!("After Enter you see the ideal {ideal} as {mark}."));
    }
}

fn move_feedback(p: &mut Rows, s: &Session, phase: usize, pair: usize) {
    let answer = &s.record().phases[phase].pairs[pair];
    let given = answer.demo.unwrap_or_default();
    let ideal = answer.ideal_action.unwrap_or_default();
    let off = (given[0] - ideal[0]).hypot(given[1] - ideal[1]);
    p.heading("Your move and the ideal one");
    p.line(
        Role::You,
        format!("━▶ you showed  ({:+.0}, {:+.0}) mm", given[0], given[1]),
    );
    p.line(
        Role::Ideal,
        format!("╍▶ ideal       ({:+.1}, {:+.1}) mm", ideal[0], ideal[1]),
    );
    p.blank();
    p.para(if off < 1.0 {
        "Spot on.".to_string()
    } else {
        format!("Your arrow ends {off:.1} mm from the ideal one.")
    });
    p.para("Press Enter for the next one, or Backspace to change this move.");
}

fn reward_feedback(p: &mut Rows, s: &Session, phase: usize, pair: usize) {
    let answer = &s.record().phases[phase].pairs[pair];
    let given = answer.reward.unwrap_or(f64::NAN);
    p.heading("Your reward and the ideal one");
    p.marked(
        Role::You,
        format!("{YOU_FILL} you gave   "),
        format_value(given),
    );
    p.marked(
        Role::Ideal,
        format!("{IDEAL_FILL} ideal      "),
        ideal_shown(answer.ideal_reward),
    );
    p.blank();
    p.para(verdict(given, answer.ideal_reward));
    p.para("Press Enter for the next one, or Backspace to change this reward.");
}

/// The ideal reward as the feedback writes it.
fn ideal_shown(ideal: f64) -> String {
    format!("{ideal:.1}")
}

fn learnt(p: &mut Rows, s: &Session, phase: usize, run_view: Shown) {
    let (running, live) = (run_view.drawing, run_view.live);
    let rec = &s.record().phases[phase];
    let result = rec.result.as_ref();
    p.heading("The robot learnt from your rewards");
    p.marked(Role::You, "━━ ", "the robot's path (○ start, ● now)");
    if rec.guided {
        p.marked(Role::Ideal, "╍╍ ", "the ideal path (◆ its end)");
    }
    p.blank();
    if let Some(run) = result.and_then(|r| r.robot.as_ref()).filter(|_| !running) {
        let path: Vec<State> = run.planned[..run.reached.min(run.planned.len())]
            .iter()
            .map(|&x| State::from(x))
            .collect();
        let skill = &s.protocol().phases[phase].skill;
        p.para(robot_words::describe(
            skill,
            &path,
            run.planned.len(),
            &run.outcome,
            run_view.halted_for_window,
        ));
    }
    if result.is_some_and(|r| r.determined && !r.converged) {
        p.para("The robot's learning did not settle on one answer from these rewards: it kept changing its mind, so the path it took is partly chance. Rewards that agree with each other help it settle.");
    }
    if result.is_some_and(|r| !r.determined) {
        p.para("The robot needs more varied examples before it can learn this well. That is not your doing: the next parts give it more.");
    }
    p.line(
        Role::Strong,
        match (running, live) {
            (true, true) => "The robot arm is moving… (Space or Esc stops it)",
            (true, false) => "The robot is moving… (Enter shows the whole path)",
            _ => "Press Enter to continue.",
        },
    );
}

fn advice(p: &mut Rows, s: &Session, phase: usize) {
    let rec = &s.record().phases[phase];
    p.heading("Something to work on");
    if let Some(advice) = &rec.advice {
        p.para(format!("Your rewards in this part: {}.", advice.reading));
        if let Some(answer) = rec.pairs.get(advice.example) {
            let given = answer.reward.map_or("—".into(), format_value);
            p.para(format!(
                "For example, the move drawn here: you gave {given}; the ideal reward is {:.1}.",
                answer.ideal_reward
            ));
        }
    }
    p.line(Role::Strong, "Press Enter to continue.");
}

/// The verdict on a reward, decided from the very numbers the screen shows (the same
/// formatting, read back), so that the words and the numbers beside them always agree.
pub(super) fn verdict(given: f64, ideal: f64) -> String {
    let read = |shown: String| shown.parse::<f64>().unwrap_or(f64::NAN);
    let (given, ideal) = (read(format_value(given)), read(ideal_shown(ideal)));
    let tenths = ((given - ideal) * 10.0).round();
    if tenths == 0.0 {
        "Spot on.".to_string()
    } else if tenths > 0.0 {
        format!("You were {:.1} too high.", tenths / 10.0)
    } else {
        format!("You were {:.1} too low.", -tenths / 10.0)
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
