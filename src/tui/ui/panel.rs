//! The words beside the workspace: what to do now, in plain language, for each stage.

use ratatui::text::{Line, Span, Text};

use super::slider::format_value;
use super::theme::{IDEAL_FILL, Theme, YOU_FILL};
use crate::study::protocol::TeachMode;
use crate::study::record::PhaseResult;
use crate::study::{Session, Stage};

/// The panel's text for the session's current stage.
pub fn text(s: &Session, theme: Theme, robot_running: bool, live: bool) -> Text<'static> {
    let t = theme;
    let phases = &s.protocol().phases;
    let mut lines: Vec<Line> = Vec::new();
    let para = |lines: &mut Vec<Line>, words: &str| {
        lines.push(Line::from(words.to_string()));
        lines.push(Line::from(""));
    };
    match s.stage() {
        Stage::Welcome => {
            lines.push(Line::styled("Welcome", t.strong()));
            let words = if phases.iter().all(|p| p.spec.teach == TeachMode::Actions) {
                "You will teach a robot arm a skill by showing it moves. In each situation you see where the robot's hand is (●). Set the arrow to the move the hand should make, with the arrow keys, then press Enter."
            } else {
                "You will teach a robot arm a skill by rewarding its moves. In each situation you see where the robot's hand is (●) and the move it makes (the arrow). Use the slider at the bottom to say how good that move is, then press Enter."
            };
            para(&mut lines, words);
            para(
                &mut lines,
                &format!(
                    "There are {} short parts. Your answers are saved as you go.",
                    phases.len()
                ),
            );
            lines.push(Line::styled("Press Enter to begin.", t.strong()));
        }
        Stage::Instructions { phase } => {
            let ph = &phases[phase];
            lines.push(Line::styled(ph.spec.title.clone(), t.strong()));
            lines.push(Line::from(""));
            para(&mut lines, &ph.spec.instructions);
            if s.record().phases[phase].guided {
                para(
                    &mut lines,
                    &format!(
                        "In this part the ideal reward is shown as a second bar ({IDEAL_FILL}) under yours."
                    ),
                );
            }
            lines.push(Line::styled("Press Enter to start.", t.strong()));
        }
        Stage::Rating { phase, .. } if s.demonstrating(phase) => {
            lines.push(Line::styled("Where should the hand move?", t.strong()));
            lines.push(Line::from(""));
            legend(&mut lines, t, "━▶ ", "the move you show");
            para(
                &mut lines,
                "Set the arrow to the move the robot should make from here, then press Enter.",
            );
            if s.record().phases[phase].guided {
                lines.push(Line::from(vec![
                    Span::styled("╍▶ ", t.ideal()),
                    Span::raw("the ideal move from here"),
                ]));
            }
        }
        Stage::Feedback { phase, demo } if s.demonstrating(phase) => {
            let pair = &s.record().phases[phase].pairs[demo];
            let (given, ideal) = (
                pair.demo.unwrap_or_default(),
                pair.ideal_action.unwrap_or_default(),
            );
            let off = ((given[0] - ideal[0]).powi(2) + (given[1] - ideal[1]).powi(2)).sqrt();
            lines.push(Line::styled("Your move and the ideal one", t.strong()));
            lines.push(Line::from(""));
            lines.push(Line::styled(
                format!("━▶ you showed  ({:+.0}, {:+.0}) mm", given[0], given[1]),
                t.you(),
            ));
            lines.push(Line::styled(
                format!("╍▶ ideal       ({:+.1}, {:+.1}) mm", ideal[0], ideal[1]),
                t.ideal(),
            ));
            lines.push(Line::from(""));
            let verdict = if off < 1.0 {
                "Spot on.".to_string()
            } else {
                format!("Your arrow ends {off:.1} mm from the ideal one.")
            };
            para(&mut lines, &verdict);
            para(
                &mut lines,
                "Press Enter for the next one, or Backspace to change this move.",
            );
        }
        Stage::Rating { phase, .. } => {
            lines.push(Line::styled("How good is this move?", t.strong()));
            lines.push(Line::from(""));
            legend(&mut lines, t, "→ ", "the move it makes");
            para(
                &mut lines,
                "Set the reward with the slider (0 is the best, -100 the worst) and press Enter.",
            );
            if s.record().phases[phase].guided {
                lines.push(Line::from(vec![
                    Span::styled(IDEAL_FILL.repeat(3), t.ideal()),
                    Span::raw(" the ideal reward for this move"),
                ]));
            }
        }
        Stage::Feedback { phase, demo } => {
            let pair = &s.record().phases[phase].pairs[demo];
            let given = pair.reward.unwrap_or(f64::NAN);
            let diff = given - pair.ideal_reward;
            lines.push(Line::styled("Your reward and the ideal one", t.strong()));
            lines.push(Line::from(""));
            lines.push(Line::from(vec![
                Span::styled(format!("{YOU_FILL} you gave   "), t.you()),
                Span::raw(format_value(given)),
            ]));
            lines.push(Line::from(vec![
                Span::styled(format!("{IDEAL_FILL} ideal      "), t.ideal()),
                Span::raw(format!("{:.1}", pair.ideal_reward)),
            ]));
            let verdict = if diff.abs() < 0.5 {
                "Spot on.".to_string()
            } else if diff > 0.0 {
                format!("You were {:.1} too high.", diff)
            } else {
                format!("You were {:.1} too low.", -diff)
            };
            lines.push(Line::from(""));
            para(&mut lines, &verdict);
            para(
                &mut lines,
                "Press Enter for the next one, or Backspace to change this reward.",
            );
        }
        Stage::Learnt { phase } => {
            let result = s.record().phases[phase].result.as_ref();
            learnt(
                &mut lines,
                t,
                result,
                s.record().phases[phase].guided,
                robot_running,
                live,
            );
        }
        Stage::Advice { phase } => {
            let rec = &s.record().phases[phase];
            lines.push(Line::styled("Something to work on", t.strong()));
            lines.push(Line::from(""));
            if let Some(advice) = &rec.advice {
                para(
                    &mut lines,
                    &format!("Your rewards in this part: {}.", advice.reading),
                );
                if let Some(pair) = rec.pairs.get(advice.example) {
                    let given = pair.reward.map_or("—".into(), format_value);
                    para(
                        &mut lines,
                        &format!(
                            "For example, the move drawn here: you gave {given}; the ideal reward is {:.1}.",
                            pair.ideal_reward
                        ),
                    );
                }
            }
            lines.push(Line::styled("Press Enter to continue.", t.strong()));
        }
        Stage::Done => {
            lines.push(Line::styled("Thank you!", t.strong()));
            lines.push(Line::from(""));
            para(
                &mut lines,
                "You have finished every part. Your answers are saved.",
            );
            lines.push(Line::styled("Press Enter or q to leave.", t.strong()));
        }
    }
    Text::from(lines)
}

/// What the workspace's marks mean; `arrow` and `move_words` name the action arrow.
fn legend(lines: &mut Vec<Line>, t: Theme, arrow: &'static str, move_words: &'static str) {
    lines.push(Line::from(vec![
        Span::styled("● ", t.you()),
        Span::raw("where the hand is"),
    ]));
    lines.push(Line::from(vec![
        Span::styled(arrow, t.you()),
        Span::raw(move_words),
    ]));
    lines.push(Line::from(vec![
        Span::styled("□ ", t.you()),
        Span::raw("the biggest moves allowed"),
    ]));
    lines.push(Line::from(vec![
        Span::styled("+ | ", t.target()),
        Span::raw("the target"),
    ]));
    lines.push(Line::from(""));
}

fn learnt(
    lines: &mut Vec<Line>,
    t: Theme,
    result: Option<&PhaseResult>,
    guided: bool,
    running: bool,
    live: bool,
) {
    lines.push(Line::styled(
        "The robot learnt from your rewards",
        t.strong(),
    ));
    lines.push(Line::from(""));
    lines.push(Line::from(vec![
        Span::styled("━━ ", t.you()),
        Span::raw("the robot's path (○ start, ● now)"),
    ]));
    if guided {
        lines.push(Line::from(vec![
            Span::styled("╍╍ ", t.ideal()),
            Span::raw("the ideal path"),
        ]));
    }
    lines.push(Line::from(""));
    if result.is_some_and(|r| !r.determined) {
        lines.push(Line::from(
            "The robot needs more varied examples before it can learn this well. That is not your doing: the next parts give it more.",
        ));
        lines.push(Line::from(""));
    }
    let next = match (running, live) {
        (true, true) => "The robot arm is moving… (Space or Esc stops it)",
        (true, false) => "The robot is moving… (Enter shows the whole path)",
        _ => "Press Enter to continue.",
    };
    lines.push(Line::styled(next, t.strong()));
}
