//! What the robot did, in plain words: whether it reached the target, how far away it ended,
//! whether it slid along the target line, and which wall it ran into.

use crate::math::{Skill, SkillParams, State, WORKSPACE_HALF};
use crate::study::record::RobotOutcome;

/// Nearer than this to the target (mm) counts as reaching it: a few dots on the screen.
const REACHED_MM: f64 = 5.0;

/// The sentence for a run that went `path` (the waypoints the robot reached, in order).
pub fn describe(skill: &Skill, path: &[State], planned: usize, outcome: &RobotOutcome) -> String {
    let Some(&end) = path.last() else {
        return "The robot did not move.".into();
    };
    let line = matches!(skill.params(), SkillParams::Line { .. });
    let target = if line { "the line" } else { "the target" };
    let away = (end - skill.nearest_target(end)).norm();
    let mut words = match outcome {
        RobotOutcome::Fault(_) => format!(
            "The robot stopped with a fault after {} of {planned} steps, {away:.0} mm from {target}.",
            path.len()
        ),
        RobotOutcome::Stopped => format!(
            "You stopped the robot after {} of {planned} steps, {away:.0} mm from {target}.",
            path.len()
        ),
        RobotOutcome::Completed if away < REACHED_MM && line && slid(skill, path) => {
            "The robot reached the line and slid along it.".into()
        }
        RobotOutcome::Completed if away < REACHED_MM => format!("The robot reached {target}."),
        RobotOutcome::Completed => format!("The robot stopped short, {away:.0} mm from {target}."),
    };
    if let Some(wall) = wall(path) {
        words += &format!(" On the way it ran into {wall}.");
    }
    words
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

/// The wall (or corner) the path touched, named as the participant sees the workspace.
fn wall(path: &[State]) -> Option<String> {
    let h = WORKSPACE_HALF - 1e-9;
    let touched = |f: &dyn Fn(&State) -> bool| path.iter().any(f);
    let vertical = match (touched(&|x| x.y >= h), touched(&|x| x.y <= -h)) {
        (true, false) => Some("top"),
        (false, true) => Some("bottom"),
        _ => None,
    };
    let horizontal = match (touched(&|x| x.x >= h), touched(&|x| x.x <= -h)) {
        (true, false) => Some("right"),
        (false, true) => Some("left"),
        _ => None,
    };
    match (vertical, horizontal) {
        (Some(v), Some(h)) => Some(format!("the wall at the {v} {h}")),
        (Some(side), None) | (None, Some(side)) => Some(format!("the wall at the {side}")),
        (None, None) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s1() -> Skill {
        SkillParams::S1.validate().unwrap()
    }

    fn s2() -> Skill {
        SkillParams::S2.validate().unwrap()
    }

    fn path(points: &[[f64; 2]]) -> Vec<State> {
        points.iter().map(|&p| State::from(p)).collect()
    }

    #[test]
    fn a_run_that_ends_at_the_target_reached_it() {
        let p = path(&[[40.0, 30.0], [10.0, 5.0], [1.0, 2.0]]);
        assert_eq!(
            describe(&s1(), &p, 3, &RobotOutcome::Completed),
            "The robot reached the target."
        );
    }

    #[test]
    fn a_run_that_ends_away_says_how_far_and_where_it_hit_the_wall() {
        // Ends at (70, 70): √(70² + 70²) ≈ 99 mm from S1's target at the centre.
        let p = path(&[[40.0, 30.0], [70.0, 60.0], [70.0, 70.0]]);
        assert_eq!(
            describe(&s1(), &p, 3, &RobotOutcome::Completed),
            "The robot stopped short, 99 mm from the target. On the way it ran into the wall at the top right."
        );
    }

    #[test]
    fn a_stopped_run_says_after_how_many_steps() {
        let p = path(&[[30.0, 40.0], [30.0, 40.0]]);
        assert_eq!(
            describe(&s1(), &p, 100, &RobotOutcome::Stopped),
            "You stopped the robot after 2 of 100 steps, 50 mm from the target."
        );
    }

    #[test]
    fn on_the_line_skill_sliding_along_the_line_is_said() {
        // S2's line is r1 = 0: reached at (0, 40), then 30 mm along it.
        let p = path(&[[50.0, 40.0], [0.0, 40.0], [0.0, 10.0]]);
        assert_eq!(
            describe(&s2(), &p, 3, &RobotOutcome::Completed),
            "The robot reached the line and slid along it."
        );
        let still = path(&[[50.0, 40.0], [0.0, 40.0], [1.0, 40.0]]);
        assert_eq!(
            describe(&s2(), &still, 3, &RobotOutcome::Completed),
            "The robot reached the line."
        );
        let short = path(&[[50.0, 40.0], [-70.0, 40.0]]);
        assert_eq!(
            describe(&s2(), &short, 2, &RobotOutcome::Completed),
            "The robot stopped short, 70 mm from the line. On the way it ran into the wall at the left."
        );
    }
}
