use super::*;
use crate::study::engine::{Input, Session, Slide};
use crate::study::protocol::{Group, Protocol};

#[test]
fn a_history_keeps_its_beginning_and_its_end_and_counts_what_it_dropped() {
    let (mut h, mut dropped) = (Vec::new(), 0);
    for k in 0..3 * MAX_HISTORY {
        push_bounded(&mut h, &mut dropped, k);
    }
    assert_eq!(h.len(), MAX_HISTORY);
    assert_eq!(dropped, 2 * MAX_HISTORY as u64);
    let half = MAX_HISTORY / 2;
    assert_eq!(h[..half], (0..half).collect::<Vec<_>>()[..]);
    let last: Vec<usize> = (3 * MAX_HISTORY - half..3 * MAX_HISTORY).collect();
    assert_eq!(h[half..], last[..]);
}

#[test]
fn a_runaway_slider_leaves_a_bounded_record() {
    let mut s = Session::new(
        Protocol::default_protocol(),
        "H1",
        Group::Control,
        Assignment::Given,
        "sim",
        0,
    );
    s.apply(Input::Confirm, 1); // welcome
    s.apply(Input::Confirm, 2); // P1's instructions
    for k in 0..20_000u64 {
        let step = if k % 2 == 0 { 1 } else { -1 };
        s.apply(Input::Slide(Slide::Fine(step)), 10 + k);
    }
    // Each answer confirmed differs from the one before (an unchanged one is no revision).
    for k in 0..3_000u64 {
        let step = if k % 2 == 0 { 1 } else { -1 };
        s.apply(Input::Slide(Slide::Fine(step)), 30_000 + 3 * k);
        s.apply(Input::Confirm, 30_001 + 3 * k);
        s.apply(Input::Back, 30_002 + 3 * k);
    }
    let pair = &s.record().phases[0].pairs[0];
    assert_eq!(pair.slider.len(), MAX_HISTORY);
    assert_eq!(pair.slider_dropped, 23_000 - MAX_HISTORY as u64);
    assert_eq!(
        pair.slider.last().unwrap().t_ms,
        30_000 + 3 * 2_999,
        "the latest move kept"
    );
    assert_eq!(pair.slider[0].t_ms, 10, "the first move kept");
    assert_eq!(pair.revisions.len(), MAX_HISTORY);
    assert!(crate::study::check::check(s.record()).is_ok());
}

#[test]
fn a_guided_phase_of_an_older_record_showed_the_ideal_while_answering() {
    let mut phase: PhaseRecord = serde_json::from_value(serde_json::json!({
        "id": "P3", "skill": "S1", "guided": true, "pairs": []
    }))
    .unwrap();
    assert_eq!(phase.show_ideal, None);
    assert!(
        phase.ideal_while_answering(),
        "what the program did before the setting"
    );
    phase.show_ideal = Some(ShowIdeal::After);
    assert!(!phase.ideal_while_answering());
    phase.guided = false;
    phase.show_ideal = Some(ShowIdeal::Before);
    assert!(
        !phase.ideal_while_answering(),
        "an unguided phase never shows it"
    );
}
