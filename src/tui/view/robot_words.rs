//! What the robot did, in plain words, decided from its whole path: whether it reached the
//! target, got closer but stopped short, moved away, kept swinging without settling, went round
//! in circles, or was still moving when its steps ran out; whether it slid along the target
//! line; and which walls it ran into.

use crate::math::{Skill, SkillParams, State, WORKSPACE_HALF};
use crate::robot::Outcome;
use crate::study::Halt;
use crate::tui::words::Word;
use crate::tui::words::Words;

/// Nearer than this to the target (mm) counts as reaching it: a few dots on the screen.
const REACHED_MM: f64 = 5.0;
/// The last steps of a run that tell whether it settled.
const TAIL_STEPS: usize = 10;
/// A run whose last steps stay this close to where it ended (mm) has settled.
const SETTLED_MM: f64 = 1.0;
/// Steps shorter than this (mm) are no movement when counting turns back.
const STEP_MM: f64 = 0.5;
/// Turns back among the last steps that make a run a swing rather than a path.
const SWING_TURNS: usize = 3;
/// Points nearer than this (mm) to the centre of a circling are skipped when counting turns
/// round it: their angle is noise.
const CENTRE_MM: f64 = 1.0;

/// The sentence for a run that went `path` (the waypoints the robot reached, in order, from
/// where it started).
pub fn describe(
    skill: &Skill,
    path: &[State],
    planned: usize,
    outcome: &Outcome,
    halt: Option<Halt>,
    w: &Words,
) -> String {
    let halted_for_window = halt == Some(Halt::WindowTooSmall);
    let Some(&end) = path.last() else {
        return w
            .get(match outcome {
                Outcome::Stopped if halted_for_window => Word::RobotHaltedUnmoved,
                Outcome::Stopped => Word::RobotStoppedUnmoved,
                Outcome::Fault(_) => Word::RobotFaultUnmoved,
                Outcome::Completed => Word::RobotUnmoved,
            })
            .to_string();
    };
    let line = matches!(skill.params(), SkillParams::Line { .. });
    let target = w.get(if line {
        Word::RobotTheLine
    } else {
        Word::RobotTheTarget
    });
    let away = |x: State| (x - skill.nearest_target(x)).norm();
    let (from, to) = (away(path[0]), away(end));
    let closest = path.iter().map(|&x| away(x)).fold(f64::INFINITY, f64::min);
    let tail = &path[path.len().saturating_sub(TAIL_STEPS)..];
    let settled = tail.iter().all(|x| (x - end).norm() <= SETTLED_MM);
    // Not settled: swinging back and forth, or still on its way.
    let swinging = !settled && turns(tail) >= SWING_TURNS;
    let still_moving = !settled && !swinging;
    let mm = |v: f64| format!("{v:.0}");
    let (steps, planned) = (path.len().to_string(), planned.to_string());
    let (from_mm, to_mm, closest_mm) = (mm(from), mm(to), mm(closest));
    let ran = [
        ("steps", steps.as_str()),
        ("planned", planned.as_str()),
        ("to", to_mm.as_str()),
        ("target", target),
    ];
    let moved = [
        ("from", from_mm.as_str()),
        ("to", to_mm.as_str()),
        ("target", target),
    ];
    let closest_words = w.fill(Word::RobotClosest, &[("closest", &closest_mm)]);
    let mut words = match outcome {
        Outcome::Fault(_) => w.fill(Word::RobotFault, &ran),
        Outcome::Stopped if halted_for_window => w.fill(Word::RobotHalted, &ran),
        Outcome::Stopped => w.fill(Word::RobotStopped, &ran),
        Outcome::Completed if swinging => {
            let (near, far) = tail
                .iter()
                .map(|&x| away(x))
                .fold((f64::INFINITY, 0.0_f64), |(n, f), d| (n.min(d), f.max(d)));
            let (near_mm, far_mm) = (mm(near), mm(far));
            let swing = [
                ("near", near_mm.as_str()),
                ("far", far_mm.as_str()),
                ("target", target),
            ];
            if far - near < 1.0 {
                w.fill(Word::RobotSwingingAt, &swing)
            } else {
                w.fill(Word::RobotSwingingBetween, &swing)
            }
        }
        Outcome::Completed if to < REACHED_MM && line && slid(skill, path) => {
            w.get(Word::RobotSlid).to_string()
        }
        Outcome::Completed if to < REACHED_MM => w.fill(Word::RobotReached, &[("target", target)]),
        Outcome::Completed if full_turns(skill, path) >= 1 => {
            let far = path.iter().map(|&x| away(x)).fold(0.0_f64, f64::max);
            let times = match full_turns(skill, path) {
                1 => w.get(Word::RobotOnce).to_string(),
                2 => w.get(Word::RobotTwice).to_string(),
                n => w.fill(Word::RobotTimes, &[("n", &n.to_string())]),
            };
            let far_mm = mm(far);
            let circled = [
                ("times", times.as_str()),
                ("near", closest_mm.as_str()),
                ("far", far_mm.as_str()),
                ("target", target),
            ];
            let word = if line {
                Word::RobotCircledLine
            } else if far - closest < 1.0 {
                Word::RobotCircledAt
            } else {
                Word::RobotCircled
            };
            w.fill(word, &circled)
        }
        Outcome::Completed if to > from + REACHED_MM => {
            let mut words = w.fill(Word::RobotAway, &moved);
            if closest < from - REACHED_MM {
                words += &closest_words;
            }
            words
        }
        Outcome::Completed if to < from - REACHED_MM => w.fill(Word::RobotCloser, &moved),
        Outcome::Completed => {
            let mut words = w.fill(Word::RobotAsFar, &moved);
            if closest < to - REACHED_MM {
                words += &closest_words;
            }
            words
        }
    };
    if *outcome == Outcome::Completed && still_moving && to >= REACHED_MM {
        words += w.get(Word::RobotStillMoving);
    }
    if let Some(wall) = wall(path, w) {
        words += &w.fill(Word::RobotWall, &[("wall", &wall)]);
    }
    words
}

/// How often the path turns back (a step against the one before it).
fn turns(path: &[State]) -> usize {
    let steps: Vec<State> = path
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| d.norm() >= STEP_MM)
        .collect();
    steps.windows(2).filter(|w| w[0].dot(&w[1]) < 0.0).count()
}

/// How many whole times the path went round the target (for a line, round the point of the
/// line nearest the path's middle, crossing the line twice each time): the angle it swept,
/// summed step by step, in whole turns.
fn full_turns(skill: &Skill, path: &[State]) -> u32 {
    let middle = path.iter().fold(State::zeros(), |sum, &x| sum + x) / path.len().max(1) as f64;
    let centre = skill.nearest_target(middle);
    let angles: Vec<f64> = path
        .iter()
        .map(|&x| x - centre)
        .filter(|r| r.norm() >= CENTRE_MM)
        .map(|r| r.y.atan2(r.x))
        .collect();
    let swept: f64 = angles
        .windows(2)
        .map(|a| {
            let d = a[1] - a[0];
            // The step's own angle, the short way round.
            (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
        })
        .sum();
    // A turn that closes exactly counts whole, whatever the rounding of its steps' angles.
    (swept.abs() / std::f64::consts::TAU + 1e-9).floor() as u32
}

/// Whether, once at the line, the robot went on along it (more than the reach tolerance).
fn slid(skill: &Skill, path: &[State]) -> bool {
    let on_line = |x: &State| (x - skill.nearest_target(*x)).norm() < REACHED_MM;
    let Some(first) = path.iter().position(on_line) else {
        return false;
    };
    path[first..]
        .iter()
        .any(|x| (x - path[first]).norm() > REACHED_MM)
}

/// The walls the path touched, named as the participant sees the workspace.
fn wall(path: &[State], w: &Words) -> Option<String> {
    let h = WORKSPACE_HALF - 1e-9;
    let touched = |f: &dyn Fn(&State) -> bool| path.iter().any(f);
    let (top, bottom) = (touched(&|x| x.y >= h), touched(&|x| x.y <= -h));
    let (left, right) = (touched(&|x| x.x <= -h), touched(&|x| x.x >= h));
    let sides: Vec<&str> = [
        (top, Word::RobotTop),
        (bottom, Word::RobotBottom),
        (left, Word::RobotLeft),
        (right, Word::RobotRight),
    ]
    .into_iter()
    .filter(|&(hit, _)| hit)
    .map(|(_, word)| w.get(word))
    .collect();
    match sides.as_slice() {
        [] => None,
        [side] => Some(w.fill(Word::RobotWallSide, &[("side", side)])),
        [a, b] => Some(w.fill(Word::RobotWallsTwo, &[("a", a), ("b", b)])),
        [a, b, c] => Some(w.fill(Word::RobotWallsThree, &[("a", a), ("b", b), ("c", c)])),
        _ => Some(w.get(Word::RobotWallsAll).to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What the screen says of a run, in English.
    fn said(
        skill: &Skill,
        path: &[State],
        planned: usize,
        outcome: &Outcome,
        for_window: bool,
    ) -> String {
        let halt = for_window.then_some(Halt::WindowTooSmall);
        describe(skill, path, planned, outcome, halt, &Words::english())
    }

    fn s1() -> Skill {
        SkillParams::S1.validate().unwrap()
    }

    fn s2() -> Skill {
        SkillParams::S2.validate().unwrap()
    }

    fn path(points: &[[f64; 2]]) -> Vec<State> {
        points.iter().map(|&p| State::from(p)).collect()
    }

    /// `points`, then ten steps resting where they end (a run that settled).
    fn settled(points: &[[f64; 2]]) -> Vec<State> {
        let mut p = path(points);
        p.extend(std::iter::repeat_n(*p.last().unwrap(), 10));
        p
    }

    #[test]
    fn a_run_that_ends_at_the_target_reached_it() {
        let p = path(&[[40.0, 30.0], [10.0, 5.0], [1.0, 2.0]]);
        assert_eq!(
            said(&s1(), &p, 3, &Outcome::Completed, false),
            "The robot reached the target."
        );
    }

    #[test]
    fn a_run_that_moves_away_says_from_where_to_where_and_the_wall() {
        // From (40, 30), 50 mm from S1's target at the centre, to (70, 70): √(70² + 70²) ≈ 99.
        let p = settled(&[[40.0, 30.0], [70.0, 60.0], [70.0, 70.0]]);
        assert_eq!(
            said(&s1(), &p, 13, &Outcome::Completed, false),
            "The robot moved away from the target: it started 50 mm from it and ended 99 mm away. It hit the top and right walls."
        );
        // Closer first (to (3, 4), 5 mm away), then away to (60, 60): 60·√2 ≈ 84.9 mm.
        let p = settled(&[[30.0, 40.0], [3.0, 4.0], [60.0, 60.0]]);
        assert_eq!(
            said(&s1(), &p, 13, &Outcome::Completed, false),
            "The robot moved away from the target: it started 50 mm from it and ended 85 mm away. At its closest it was 5 mm away."
        );
    }

    #[test]
    fn a_run_that_swings_without_settling_says_between_which_distances() {
        // As the P9: alternating between (2.1, -40) and (5.8, 10) to the last step:
        // √(2.1² + 40²) ≈ 40.06 and √(5.8² + 10²) ≈ 11.56 mm from the centre.
        let mut points = vec![[40.0, 30.0]];
        for k in 0..100 {
            points.push(if k % 2 == 0 {
                [2.1, -40.0]
            } else {
                [5.8, 10.0]
            });
        }
        assert_eq!(
            said(&s1(), &path(&points), 101, &Outcome::Completed, false),
            "The robot kept swinging back and forth, between 12 and 40 mm from the target, and never settled."
        );
        // Swinging through the target, the same distance either side: (±10, 0).
        let mut points = vec![[40.0, 30.0]];
        for k in 0..20 {
            points.push([if k % 2 == 0 { 10.0 } else { -10.0 }, 0.0]);
        }
        assert_eq!(
            said(&s1(), &path(&points), 21, &Outcome::Completed, false),
            "The robot kept swinging back and forth, about 10 mm from the target, and never settled."
        );
    }

    /// `turns` times round `centre` at `radius` mm, 36 steps a turn, from angle 0.
    fn circle(centre: [f64; 2], radius: f64, turns: f64) -> Vec<State> {
        let steps = (36.0 * turns).round() as usize;
        (0..=steps)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 36.0;
                State::from([centre[0] + radius * a.cos(), centre[1] + radius * a.sin()])
            })
            .collect()
    }

    #[test]
    fn a_run_that_goes_round_in_circles_says_how_often_and_how_far() {
        // 2.5 turns round S1's target at the centre, 30 mm out: two whole turns, and the path
        // is never nearer or farther than 30 mm. (Ending where it is, still on its way.)
        assert_eq!(
            said(
                &s1(),
                &circle([0.0, 0.0], 30.0, 2.5),
                91,
                &Outcome::Completed,
                false
            ),
            "The robot went round the target in circles, twice, about 30 mm from it. It was still moving at the end."
        );
        // Round a point 10 mm right of the target: between 10 and 30 mm from it, once.
        assert_eq!(
            said(
                &s1(),
                &circle([10.0, 0.0], 20.0, 1.2),
                44,
                &Outcome::Completed,
                false
            ),
            "The robot went round the target in circles, once, between 10 and 30 mm from it. It was still moving at the end."
        );
        // As the run: round the whole workspace, crossing S2's line (r1 = 0) and
        // touching all four walls: a circle of 80 mm clamped to the 70 mm walls, three turns.
        let clamped: Vec<State> = circle([0.0, 0.0], 80.0, 3.0)
            .into_iter()
            .map(|x| State::from([x.x.clamp(-70.0, 70.0), x.y.clamp(-70.0, 70.0)]))
            .collect();
        assert_eq!(
            said(&s2(), &clamped, 109, &Outcome::Completed, false),
            "The robot went round in circles across the line, 3 times, going up to 70 mm from it. It was still moving at the end. It hit all four walls."
        );
    }

    #[test]
    fn every_wall_touched_is_named() {
        // From S1's centre up to the top wall, across to the bottom one: two walls, not a
        // corner; then to the left one as well: three.
        let p = settled(&[[0.0, 0.0], [0.0, 70.0], [0.0, -70.0], [0.0, 0.0]]);
        assert!(
            said(&s1(), &p, 14, &Outcome::Completed, false)
                .ends_with("It hit the top and bottom walls."),
        );
        let p = settled(&[
            [0.0, 0.0],
            [0.0, 70.0],
            [0.0, -70.0],
            [-70.0, 0.0],
            [0.0, 0.0],
        ]);
        assert!(
            said(&s1(), &p, 15, &Outcome::Completed, false)
                .ends_with("It hit the top, bottom and left walls."),
        );
    }

    #[test]
    fn a_run_that_gets_closer_but_not_there_says_so() {
        // From (30, 40), 50 mm, settling at (12, 16), 20 mm.
        let mut points = vec![[30.0, 40.0], [20.0, 25.0]];
        points.extend([[12.0, 16.0]; 10]);
        assert_eq!(
            said(&s1(), &path(&points), 12, &Outcome::Completed, false),
            "The robot got closer to the target but stopped short: from 50 mm to 20 mm."
        );
    }

    #[test]
    fn a_run_still_going_when_its_steps_end_says_so() {
        // Straight in from (60, 0) at 2 mm a step, 40 mm away when it ends.
        let points: Vec<[f64; 2]> = (0..11).map(|k| [60.0 - 2.0 * f64::from(k), 0.0]).collect();
        assert_eq!(
            said(&s1(), &path(&points), 11, &Outcome::Completed, false),
            "The robot got closer to the target but stopped short: from 60 mm to 40 mm. It was still moving at the end."
        );
        // Round the target at 30 mm (a quarter circle): neither closer nor farther.
        let points: Vec<[f64; 2]> = (0..11)
            .map(|k| {
                let a = f64::from(k) * std::f64::consts::FRAC_PI_2 / 10.0;
                [30.0 * a.cos(), 30.0 * a.sin()]
            })
            .collect();
        assert_eq!(
            said(&s1(), &path(&points), 11, &Outcome::Completed, false),
            "The robot ended about as far from the target as it started, 30 mm. It was still moving at the end."
        );
    }

    #[test]
    fn a_run_halted_for_the_window_says_so_even_before_its_first_step() {
        let p = path(&[[30.0, 40.0], [30.0, 40.0]]);
        assert_eq!(
            said(&s1(), &p, 100, &Outcome::Stopped, true),
            "The robot was stopped after 2 of 100 steps, 50 mm from the target: the window became too small to watch it."
        );
        assert_eq!(
            said(&s1(), &[], 100, &Outcome::Stopped, true),
            "The robot was stopped before it moved: the window became too small to watch it."
        );
        assert_eq!(
            said(&s1(), &[], 100, &Outcome::Stopped, false),
            "You stopped the robot before it moved."
        );
    }

    #[test]
    fn a_stopped_run_says_after_how_many_steps() {
        let p = path(&[[30.0, 40.0], [30.0, 40.0]]);
        assert_eq!(
            said(&s1(), &p, 100, &Outcome::Stopped, false),
            "You stopped the robot after 2 of 100 steps, 50 mm from the target."
        );
    }

    #[test]
    fn on_the_line_skill_sliding_along_the_line_is_said() {
        // S2's line is r1 = 0: reached at (0, 40), then 30 mm along it.
        let p = path(&[[50.0, 40.0], [0.0, 40.0], [0.0, 10.0]]);
        assert_eq!(
            said(&s2(), &p, 3, &Outcome::Completed, false),
            "The robot reached the line and slid along it."
        );
        let still = path(&[[50.0, 40.0], [0.0, 40.0], [1.0, 40.0]]);
        assert_eq!(
            said(&s2(), &still, 3, &Outcome::Completed, false),
            "The robot reached the line."
        );
        // From 50 mm right of the line to 70 mm left of it, against the left wall.
        let across = settled(&[[50.0, 40.0], [-70.0, 40.0]]);
        assert_eq!(
            said(&s2(), &across, 12, &Outcome::Completed, false),
            "The robot moved away from the line: it started 50 mm from it and ended 70 mm away. It hit the left wall."
        );
    }
}
