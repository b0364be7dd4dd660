use super::*;
use crate::math::{Action, State};
use crate::study::protocol::{PairSource, Phase};

#[test]
fn populations_out_of_range_are_refused_with_the_field() {
    let refused = |edit: fn(&mut Population), says: &str| {
        let mut p = Population::default();
        edit(&mut p);
        let e = p.validate().expect_err(says);
        assert_eq!(format!("`{}`", e.field), says, "{e}");
        assert!(e.to_string().starts_with(says), "{e} should name {says:?}");
    };
    refused(
        |p| {
            p.w_s = Range {
                min: -1e308,
                max: 1e308,
            }
        },
        "`w_s`",
    );
    refused(|p| p.b.max = f64::MAX, "`b`");
    refused(
        |p| p.demonstrator.gain = Range { min: 2.0, max: 1.0 },
        "`demonstrator.gain`",
    );
    refused(|p| p.demonstrator.lesson = 5.0, "`demonstrator.lesson`");
    refused(|p| p.demonstrator.noise.min = -1.0, "`demonstrator.noise`");
    refused(|p| p.resolution = 1e300, "`resolution`");
    refused(|p| p.scale.min = 0.0, "`scale`");
    refused(|p| p.scale.max = 11.0, "`scale`");
    refused(|p| p.learning.min = -0.5, "`learning`");
    refused(|p| p.lessons.scale = 1.5, "`lessons.scale`");
    refused(
        |p| p.demonstrator.persistent = -0.1,
        "`demonstrator.persistent`",
    );
    assert!(Population::default().validate().is_ok());
}

/// The built-in protocol's phase whose pairs are made as `is`, and the action protocol's P3.
fn phase(protocol: &str, is: fn(&PairSource) -> bool) -> Phase {
    let p = crate::study::Protocol::load(protocol).unwrap();
    p.phases.into_iter().find(|ph| is(&ph.spec.pairs)).unwrap()
}

#[test]
fn a_population_file_without_the_habits_still_reads_and_means_none() {
    // A file as `calibrate` wrote them before the habits existed: the built-in first fit.
    let text = include_str!("paper-v1.json");
    assert!(!text.contains("scale") && !text.contains("learning"));
    let p: Population = serde_json::from_str(text).unwrap();
    assert_eq!((p.scale, p.learning), (Range::ONE, Range::ONE));
    assert_eq!((p.lessons.scale, p.demonstrator.persistent), (0.0, 0.0));
    assert_eq!(p, Population::paper_v1());
    let t = SimTeacher::novice(p, 7);
    assert_eq!((t.belief.scale, t.learning), (1.0, 1.0));
}

#[test]
fn the_habits_are_drawn_after_everything_else_so_old_teachers_stay_the_same() {
    let old = Population::default();
    let new = Population {
        scale: Range { min: 0.3, max: 0.9 },
        learning: Range { min: 0.0, max: 1.0 },
        ..old
    };
    for seed in 0..20 {
        let (a, b) = (SimTeacher::novice(old, seed), SimTeacher::novice(new, seed));
        let without_scale = Belief {
            scale: 1.0,
            ..b.belief
        };
        assert_eq!(a.belief, without_scale);
        assert_eq!(a.demo_belief, b.demo_belief);
        assert!((0.3..=0.9).contains(&b.belief.scale) && (0.0..=1.0).contains(&b.learning));
    }
}

#[test]
fn a_scale_multiplies_the_reward_and_its_lesson_moves_it_toward_one() {
    let skill = crate::math::SkillParams::S1.validate().unwrap();
    let (x, u) = (State::new(30.0, -20.0), Action::new(-10.0, 5.0));
    // j* = −β‖x‖² − β‖u‖² = −0.01·1300 − 0.01·125 = −14.25.
    let half = Belief {
        scale: 0.5,
        ..Belief::IDEAL
    };
    assert!((Belief::IDEAL.reward(&skill, x, u) + 14.25).abs() < 1e-12);
    assert!((half.reward(&skill, x, u) + 7.125).abs() < 1e-12);
    let population = Population {
        lessons: Lessons {
            scale: 0.4,
            ..Population::default().lessons
        },
        ..Population::default()
    };
    let mut t = SimTeacher::with_belief(population, half, 1);
    let p3 = phase("rewards", |s| matches!(s, PairSource::Equidistant { .. }));
    t.after_phase(&p3, false);
    assert_eq!(t.belief.scale, 0.5, "practice does not teach the range");
    t.after_phase(&p3, true);
    // 0.5 + 0.4 · (1 − 0.5) = 0.7.
    assert!((t.belief.scale - 0.7).abs() < 1e-12);
}

#[test]
fn a_slow_learner_moves_its_share_of_each_lesson() {
    let population = Population::default(); // lessons.state 0.65
    let belief = Belief {
        w_s: 3.0,
        ..Belief::IDEAL
    };
    let mut t = SimTeacher::with_belief(population, belief, 1);
    t.learning = 0.5;
    let p5 = phase("rewards", |s| matches!(s, PairSource::Receding { .. }));
    t.after_phase(&p5, true);
    // w_s moves 0.5 · 0.65 = 0.325 of the way from 3 to 1: 3 − 0.65 = 2.35.
    assert!((t.belief.w_s - 2.35).abs() < 1e-12, "{}", t.belief.w_s);
    // A factor above 1 is held to a whole lesson: 2 · 0.65 → 1, w_s reaches 1 at once.
    t.learning = 2.0;
    t.after_phase(&p5, true);
    assert!((t.belief.w_s - 1.0).abs() < 1e-12, "{}", t.belief.w_s);
}

#[test]
fn a_demonstrators_persistent_share_of_its_errors_outlasts_every_lesson() {
    let population = Population {
        demonstrator: Demonstrators {
            gain: Range { min: 2.0, max: 2.0 },
            angle: Range { min: 0.8, max: 0.8 },
            noise: Range { min: 0.0, max: 0.0 },
            lesson: 1.0,
            persistent: 0.25,
        },
        ..Population::default()
    };
    let mut t = SimTeacher::novice(population, 3);
    let guided = phase("actions", |_| true);
    assert_eq!(
        guided.spec.teach,
        crate::study::protocol::TeachMode::Actions
    );
    for _ in 0..3 {
        t.after_phase(&guided, true);
        // A whole lesson leaves 1 + 0.25 · (2 − 1) = 1.25 and 0.25 · 0.8 = 0.2 rad.
        assert!((t.demo_belief.gain - 1.25).abs() < 1e-12);
        assert!((t.demo_belief.angle - 0.2).abs() < 1e-12);
    }
}
