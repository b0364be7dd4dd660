//! The default protocol against docs/study-design.md's table, and refusals of bad protocol files.

use super::*;
use crate::math::{self, Pair};

fn phase<'a>(p: &'a Protocol, id: &str) -> &'a Phase {
    p.phases.iter().find(|ph| ph.spec.id == id).unwrap()
}

fn ideal_pairs(ph: &Phase) -> Vec<Pair> {
    ph.pairs
        .iter()
        .map(|&(state, action)| Pair {
            state,
            action,
            reward: ph.skill.reward(state, action),
        })
        .collect()
}

#[test]
fn default_protocol_has_the_nine_phases_of_the_paper() {
    let p = Protocol::default_protocol();
    let ids: Vec<&str> = p.phases.iter().map(|ph| ph.spec.id.as_str()).collect();
    assert_eq!(ids, ["P1", "P2", "P3", "P4", "P5", "P6", "P7", "P8", "P9"]);
    assert!(p.phases.iter().all(|ph| ph.pairs.len() == 8));
    assert_eq!(p.starts.len(), 100);
    for ph in &p.phases {
        let guided = ph.spec.kind == PhaseKind::Training;
        assert_eq!(ph.guided(Group::Target), guided, "{}", ph.spec.id);
        assert!(!ph.guided(Group::Control));
    }
}

#[test]
fn p1_p2_are_random_within_35_and_p8_p9_repeat_them() {
    let p = Protocol::default_protocol();
    for id in ["P1", "P2"] {
        for (x, u) in &phase(&p, id).pairs {
            assert!(x.iter().chain(u.iter()).all(|v| v.abs() <= 35.0));
        }
    }
    assert_eq!(phase(&p, "P8").pairs, phase(&p, "P2").pairs);
    assert_eq!(phase(&p, "P9").pairs, phase(&p, "P1").pairs);
    assert_ne!(phase(&p, "P1").pairs, phase(&p, "P2").pairs);
}

#[test]
fn curriculum_phases_follow_their_rules() {
    let p = Protocol::default_protocol();
    let rewards = |id: &str| -> Vec<f64> {
        ideal_pairs(phase(&p, id))
            .iter()
            .map(|q| q.reward)
            .collect()
    };
    // P3: radius 50, moves of 25 toward the target: 0.01·(2500 + 625) = 31.25 each.
    for r in rewards("P3") {
        assert!((r + 31.25).abs() < 1e-9);
    }
    // P4: one state (40, 0), 8 directions of size 25: 0.01·(1600 + 625) = 22.25 each.
    for r in rewards("P4") {
        assert!((r + 22.25).abs() < 1e-9);
    }
    // P6 ends with the move from (50, 50) onto the target: 0.01·(5000 + 5000) = 100.
    let p6 = rewards("P6");
    assert!((p6[7] + 100.0).abs() < 1e-9);
    assert!(
        p6.windows(2).all(|w| w[1] < w[0]),
        "bigger moves, lower reward"
    );
    // The first P6 demo is the last P5 demo.
    assert_eq!(phase(&p, "P6").pairs[0], phase(&p, "P5").pairs[7]);
    let p5 = rewards("P5");
    assert!(
        p5.windows(2).all(|w| w[1] < w[0]),
        "farther states, lower reward"
    );
}

#[test]
fn curriculum_ranks_are_those_study_md_states() {
    let p = Protocol::default_protocol();
    let rank = |ids: &[&str]| {
        let pairs: Vec<Pair> = ids
            .iter()
            .flat_map(|id| ideal_pairs(phase(&p, id)))
            .collect();
        math::learn(&phase(&p, ids[0]).skill, &pairs).rank
    };
    assert_eq!(rank(&["P3"]), 3);
    assert_eq!(rank(&["P4"]), 4);
    assert_eq!(rank(&["P5"]), 3);
    assert_eq!(rank(&["P6"]), 3);
    // the paper's example design reaches 6 here; with P4's state at (40, 0), off P3's ring,
    // the two phases share less and reach 7. Still short of 8, as the point of accumulating is.
    assert_eq!(rank(&["P3", "P4"]), 7);
    assert_eq!(rank(&["P3", "P4", "P5"]), 8);
    // Accumulated to rank 8, ideal rewards teach the robot exactly.
    let pairs: Vec<Pair> = ["P3", "P4", "P5"]
        .iter()
        .flat_map(|id| ideal_pairs(phase(&p, id)))
        .collect();
    let skill = phase(&p, "P5").skill;
    let gain = math::learn(&skill, &pairs).policy.gain().unwrap();
    assert!((gain - math::ideal_gain(&skill)).abs().max() < 1e-9);
}

fn with(edit: impl FnOnce(&mut serde_json::Value)) -> Result<Protocol, ProtocolError> {
    let mut v: serde_json::Value = serde_json::from_str(DEFAULT_PROTOCOL).unwrap();
    edit(&mut v);
    Protocol::parse(&v.to_string())
}

#[test]
fn bad_protocols_are_refused_naming_the_field() {
    let e = with(|v| v["phases"][2]["skill"] = "S9".into()).unwrap_err();
    assert_eq!(e.field, "phases[2].skill");
    assert!(
        e.message.contains("S9") && e.message.contains("S1, S2"),
        "{e}"
    );

    let e = with(|v| v["phases"][1]["pairs"] = serde_json::json!({"repeat": {"phase": "P9"}}))
        .unwrap_err();
    assert_eq!(e.field, "phases[1].pairs");

    let e = with(|v| {
        v["phases"][0]["pairs"] =
            serde_json::json!({"fixed": {"pairs": [{"state": [60, 0], "action": [20, 0]}]}})
    })
    .unwrap_err();
    assert!(e.message.contains("leaves the workspace"), "{e}");

    let e = with(|v| v["phases"][0]["colour"] = "red".into()).unwrap_err();
    assert!(
        e.field.starts_with("phases[0]") && e.message.contains("colour"),
        "{e}"
    );

    let e = with(|v| v["slider"]["min"] = 5.into()).unwrap_err();
    assert_eq!(e.field, "slider");

    let e = with(|v| v["phases"][3]["id"] = "P1".into()).unwrap_err();
    assert_eq!(e.field, "phases[3].id");

    for wrong in [serde_json::Value::Null, 5.into()] {
        let e = with(|v| v["learner"] = wrong).unwrap_err();
        assert_eq!(e.field, "learner");
        assert!(e.message.contains("expected a string"), "{e}");
    }
    let e = with(|v| v["learner"] = "nope".into()).unwrap_err();
    assert!(e.message.contains("`lspi` or `lspi-early`"), "{e}");

    let e = Protocol::load("/no/such/protocol.json").unwrap_err();
    assert!(matches!(e, LoadError::Unreadable { .. }), "{e}");
    assert!(
        e.to_string().contains("rewards"),
        "the built-in names are offered: {e}"
    );
}

/// The default protocol's file with one JSON edit applied.
fn edited(edit: impl FnOnce(&mut serde_json::Value)) -> Result<Protocol, ProtocolError> {
    let mut v: serde_json::Value = serde_json::from_str(DEFAULT_PROTOCOL).unwrap();
    edit(&mut v);
    Protocol::parse(&v.to_string())
}

#[test]
fn counts_and_sizes_beyond_any_study_are_field_errors_not_crashes() {
    use serde_json::json;
    let random = "/phases/0/pairs/random";
    let cases = [
        (
            "/evaluation/starts",
            json!(1_000_000_000_000u64),
            "evaluation.starts",
        ),
        ("/evaluation/starts", json!(u64::MAX), "evaluation.starts"),
        (
            "/assignment/block_size",
            json!(1u64 << 63),
            "assignment.block_size",
        ),
        (
            &format!("{random}/count"),
            json!(u64::MAX),
            "phases[0].pairs",
        ),
        (
            &format!("{random}/state"),
            json!(1.79e308),
            "phases[0].pairs",
        ),
        (&format!("{random}/action"), json!(-1.0), "phases[0].pairs"),
        ("/slider/min", json!(-1e200), "slider"),
        ("/ridge_lambda", json!(1e300), "ridge_lambda"),
        ("/skills/S2/d", json!(1e100), "skills.S2"),
        ("/skills/S1/beta", json!(1e155), "skills.S1"),
    ];
    for (pointer, value, field) in cases {
        let e = edited(|v| {
            if let Some(slot) = v.pointer_mut(pointer) {
                *slot = value;
            } else {
                let (parent, key) = pointer.rsplit_once('/').unwrap();
                v.pointer_mut(parent).unwrap()[key] = value;
            }
        })
        .expect_err(pointer);
        assert_eq!(e.field, field, "{pointer}: {e}");
    }
    let ok = edited(|v| v["evaluation"]["starts"] = json!(MAX_STARTS));
    assert!(ok.is_ok(), "the bound itself is allowed");
}

#[test]
fn names_that_become_file_names_are_identifiers() {
    let rename_skill = |v: &mut serde_json::Value, new: &str| {
        let s1 = v["skills"]["S1"].take();
        v["skills"].as_object_mut().unwrap().remove("S1");
        v["skills"][new] = s1;
        for ph in v["phases"].as_array_mut().unwrap() {
            if ph["skill"] == "S1" {
                ph["skill"] = new.into();
            }
        }
    };
    let e = with(|v| rename_skill(v, "a/../../ESCAPED")).unwrap_err();
    assert_eq!(e.field, "skills");
    assert!(e.message.contains("not a name"), "{e}");
    let e = with(|v| rename_skill(v, "S2\u{1b}]0;PWNED\u{7}")).unwrap_err();
    assert!(!e.message.contains('\u{1b}'), "escaped: {e}");
    let e = with(|v| v["phases"][4]["id"] = "P 5".into()).unwrap_err();
    assert_eq!(e.field, "phases[4].id");
    let e = with(|v| v["name"] = "x".repeat(41).into()).unwrap_err();
    assert_eq!(e.field, "name");
    assert!(e.message.chars().count() < 200, "not echoed whole: {e}");
    let e = with(|v| v["name"] = "".into()).unwrap_err();
    assert_eq!(e.field, "name");
    // Names of letters, digits, '-' and '_' up to 40 stay valid.
    assert!(with(|v| rename_skill(v, "reach-2_b")).is_ok());
    assert!(with(|v| v["name"] = "y".repeat(40).into()).is_ok());
}
