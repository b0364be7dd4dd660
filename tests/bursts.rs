//! Input that comes faster than frames: everything already typed is applied before the next
//! frame, and a confirm in the middle of it records only what a frame has shown.

mod common;

use ratatui::Terminal;
use rewardlab::study::Group;
use rewardlab::tui::{self as app, ScriptEvents};

#[test]
fn a_confirm_typed_ahead_records_a_value_a_frame_has_shown() {
    let dir = common::Temp::new();
    let mut ctx = common::context(&dir, Some(Group::Control));
    let mut model = common::opened(&mut ctx, "B1", true);
    // A key script is one burst: every key is already there when the loop asks for the next.
    // The slider starts at -50; three Lefts then Enter confirm -53.
    let keys = "Enter Enter Left Left Left Enter";
    let mut events = ScriptEvents::new(rewardlab::tui::parse_keys(keys).unwrap());
    let (backend, watch) = common::backend::Watched::new(80, 24);
    let mut terminal = Terminal::new(backend).unwrap();
    app::run(&mut terminal, &mut events, &mut ctx, &mut model).unwrap();
    let record = model.session().unwrap().record().clone();
    assert_eq!(record.phases[0].pairs[0].reward, Some(-53.0));
    let frames: Vec<Option<i32>> = watch
        .borrow()
        .frames
        .iter()
        .map(|f| common::reward_in(f.lines()))
        .collect();
    assert!(
        frames.contains(&Some(-53)),
        "no frame showed the -53 that was recorded: {frames:?}"
    );
    // The keys before it were applied together: no frame for -51 or -52 alone.
    assert!(
        !frames.contains(&Some(-51)) && !frames.contains(&Some(-52)),
        "a frame was drawn for every key: {frames:?}"
    );
}
