use super::*;
use crate::math::RewardLearner;
use crate::study::engine::Session;
use crate::study::protocol::Group;
use crate::study::record::Assignment;

/// A complete record of the default protocol, answered with each pair's ideal reward rounded
/// to the slider's step, as a participant at the keyboard would leave it.
fn complete() -> Record {
    let protocol = Protocol::default_protocol();
    let mut teacher = |s: &Session, phase: usize, pair: usize| {
        s.record().phases[phase].pairs[pair].ideal_reward.round()
    };
    crate::study::run_session(
        &protocol,
        "C1",
        Group::Target,
        Assignment::Given,
        &mut teacher,
        1_000,
    )
}

fn refused(edit: impl FnOnce(&mut Record), says: &str) {
    let mut r = complete();
    edit(&mut r);
    let e = check(&r).expect_err(says).to_string();
    assert!(e.contains(says), "{e:?} should say {says:?}");
}

#[test]
fn a_record_the_engine_wrote_passes() {
    let r = complete();
    assert_eq!(r.status, Status::Complete);
    let protocol = check(&r).unwrap();
    assert_eq!(protocol.file, r.protocol);
}

#[test]
fn another_format_is_refused() {
    refused(|r| r.format = 99, "format 99");
}

#[test]
fn an_edited_ideal_reward_is_refused() {
    refused(
        |r| r.phases[0].pairs[3].ideal_reward += 5.0,
        "phases[0] (P1) pair 4: ideal reward",
    );
}

#[test]
fn a_reward_off_the_scale_is_refused() {
    refused(
        |r| r.phases[8].pairs[0].reward = Some(-150.0),
        "off the slider's scale",
    );
    refused(
        |r| r.phases[1].pairs[2].reward = Some(0.5),
        "reward 0.5 is off",
    );
}

#[test]
fn a_moved_state_or_action_is_refused() {
    refused(
        |r| r.phases[2].pairs[0].state[0] += 1.0,
        "phases[2] (P3) pair 1",
    );
    refused(
        |r| r.phases[2].pairs[7].action[1] = 49.0,
        "not the one its protocol makes",
    );
}

#[test]
fn missing_phases_and_pairs_are_refused() {
    refused(|r| drop(r.phases.pop()), "8 phases, but its protocol has 9");
    refused(
        |r| drop(r.phases[4].pairs.pop()),
        "7 pairs, but its protocol has 8",
    );
}

#[test]
fn guidance_that_does_not_match_the_group_is_refused() {
    refused(|r| r.group = Some(Group::Control), "guidance differs");
}

#[test]
fn evaluation_starts_outside_the_workspace_or_missing_are_refused() {
    refused(
        |r| r.evaluation_starts[7] = [71.0, 0.0],
        "evaluation_starts[7]",
    );
    refused(|r| r.evaluation_starts.clear(), "0 start states");
}

#[test]
fn an_invalid_protocol_copy_or_id_is_refused() {
    refused(
        |r| r.protocol.evaluation.starts = 0,
        "its protocol is not valid",
    );
    refused(
        |r| r.participant = "../x".into(),
        "not a valid participant ID",
    );
}

#[test]
fn a_complete_record_with_a_phase_without_result_is_refused() {
    refused(
        |r| r.phases[3].result = None,
        "complete, but a phase has no result",
    );
}

#[test]
fn a_result_of_the_wrong_learner_is_refused() {
    refused(
        |r| r.phases[0].result.as_mut().unwrap().learner = crate::study::record::Learner::Ridge,
        "a learner its protocol does not run",
    );
    // The built-in protocol runs lspi-early: a result of plain LSPI is another protocol's.
    assert_eq!(complete().protocol.learner, RewardLearner::LspiEarly);
    refused(
        |r| {
            r.phases[0].result.as_mut().unwrap().learner =
                crate::study::record::Learner::Reward(crate::math::RewardLearner::Lspi)
        },
        "this one runs lspi-early on rewards",
    );
    let mut json = serde_json::to_value(complete()).unwrap();
    json["phases"][0]["result"]["learner"] = "Ridge".into();
    let e = serde_json::from_value::<Record>(json)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("\"Ridge\" is not a learner"),
        "a misspelt learner is refused: {e}"
    );
}

#[test]
fn evaluation_starts_that_the_seed_does_not_draw_are_refused() {
    // Inside the workspace, the right count, but not the protocol's draw (the edit).
    refused(
        |r| r.evaluation_starts.iter_mut().for_each(|s| *s = [0.0, 0.0]),
        "evaluation_starts[0]: not the start state its protocol's seed draws",
    );
    refused(
        |r| r.evaluation_starts[42][1] += 1.0,
        "evaluation_starts[42]",
    );
}

/// `complete()` as a balanced allocation at `position` would have made it.
fn balanced(position: usize) -> Record {
    let protocol = Protocol::default_protocol();
    let spec = protocol.file.assignment;
    let group = crate::study::block_group(position, spec.block_size, spec.seed);
    let mut teacher = |s: &Session, phase: usize, pair: usize| {
        s.record().phases[phase].pairs[pair].ideal_reward.round()
    };
    let assignment = Assignment::Balanced {
        position,
        block_size: spec.block_size,
        seed: spec.seed,
    };
    crate::study::run_session(&protocol, "B1", group, assignment, &mut teacher, 1_000)
}

#[test]
fn a_group_or_allocation_edited_against_each_other_is_refused() {
    for position in 0..8 {
        let r = balanced(position);
        assert!(check(&r).is_ok(), "position {position}");
        // The other group at the same position (guidance edited to match, as an editor would).
        let mut other = r.clone();
        let flipped = match r.group {
            Some(Group::Target) => Group::Control,
            _ => Group::Target,
        };
        other.group = Some(flipped);
        let guided = Session::new(
            Protocol::default_protocol(),
            "B1",
            flipped,
            Assignment::Given,
            "",
            0,
        );
        for (p, q) in other.phases.iter_mut().zip(&guided.record().phases) {
            p.guided = q.guided;
            p.show_ideal = q.show_ideal;
        }
        let e = check(&other).unwrap_err().to_string();
        assert!(e.contains("allocation position"), "{e}");
    }
    let mut r = balanced(1);
    if let Assignment::Balanced { block_size, .. } = &mut r.assignment {
        *block_size = 3;
    }
    let e = check(&r).unwrap_err().to_string();
    assert!(e.contains("block size 3"), "{e}");
}

#[test]
fn a_record_without_sittings_or_with_times_out_of_order_is_refused() {
    refused(|r| r.sittings.clear(), "sittings: none");
    refused(
        |r| {
            let second = r.sittings[0].clone();
            r.sittings[0].started_ms += 3_600_000;
            r.sittings.push(second);
        },
        "sittings[1]: started before",
    );
    refused(
        |r| {
            let p = &mut r.phases[2].pairs[3];
            p.shown_ms = Some(p.confirmed_ms.unwrap() + 3_600_000);
        },
        "confirmed before it was shown",
    );
    refused(
        |r| {
            let history = &mut r.phases[2].pairs[3].slider;
            let mut late = *history.last().unwrap();
            late.t_ms += 3_600_000;
            history.insert(0, late);
        },
        "slider history is out of time order",
    );
    // A clock stepped back a few seconds is a clock, not an edit.
    let mut r = complete();
    let p = &mut r.phases[2].pairs[3];
    p.shown_ms = Some(p.confirmed_ms.unwrap() + 5_000);
    assert!(check(&r).is_ok());
}

#[test]
fn a_reward_that_is_not_where_the_slider_stood_or_between_steps_is_refused() {
    refused(
        |r| {
            let p = &mut r.phases[1].pairs[2];
            p.reward = Some(p.reward.unwrap() - 1.0);
        },
        "is not where the slider last stood",
    );
    refused(
        |r| r.phases[0].pairs[0].slider_start = -40.0,
        "slider start -40 is not where its protocol starts the slider (-50)",
    );
    // A person's answer between the steps, moved there with the slider's history to match.
    let between = |r: &mut Record| {
        let p = &mut r.phases[4].pairs[1];
        let last = p.slider.last_mut().unwrap();
        last.value -= 0.25;
        p.reward = Some(last.value);
    };
    let mut r = complete();
    r.sittings.iter_mut().for_each(|s| s.simulated = false);
    between(&mut r);
    let e = check(&r).unwrap_err().to_string();
    assert!(e.contains("between the slider's steps"), "{e}");
    // A simulated teacher may answer between them.
    let mut r = complete();
    r.sittings.iter_mut().for_each(|s| s.simulated = true);
    between(&mut r);
    assert!(check(&r).is_ok());
}
