//! The screen as it is drawn: every panel fits with its last line, an inset goes only where it
//! hides no mark, and the panel's words say what the drawing did.

use super::theme::Theme;
use super::{inset, panel, workspace};
use crate::math::State;
use crate::study::protocol::{Group, Protocol};
use crate::study::record::Assignment;
use crate::study::{Session, Stage};
use crate::tui::drive::walk;
use crate::tui::rows::Row;
use crate::tui::update::{Model, Screen};
use crate::tui::view::{self, Answer, SHORT_MOVE_MM};
use crate::tui::words::Word;

/// The participant's terminal.
const SCREEN: ratatui::layout::Rect = ratatui::layout::Rect::new(0, 0, 80, 24);

fn model(protocol: Protocol, group: Group) -> Model {
    let s = Session::new(protocol, "V1", group, Assignment::Given, "sim", 0);
    Model::new(Screen::Session(Box::new(s)), false)
}

fn session(m: &Model) -> &Session {
    m.session().expect("a session")
}

fn text(rows: &[Row]) -> Vec<String> {
    rows.iter()
        .map(|r| r.iter().map(|p| p.text.as_str()).collect())
        .collect()
}

#[test]
fn a_short_move_gets_an_inset_only_where_it_hides_no_mark_and_the_panel_says_which() {
    use crate::tui::view::MIN_ZOOM;
    let t = Theme {
        color: false,
        ascii: false,
    };
    let mut placed = 0;
    let mut no_room = 0;
    for size in [(80, 24), (100, 30), (120, 40)] {
        let screen = ratatui::layout::Rect::new(0, 0, size.0, size.1);
        let canvas =
            ratatui::widgets::Block::bordered().inner(crate::tui::layout::areas(screen).canvas);
        let mut m = model(Protocol::default_protocol(), Group::Target);
        // Every pair of P5 (moves of about 9 mm), and the guided feedback after each.
        walk(&mut m, |s| matches!(s, Stage::Rating { phase: 4, .. }));
        while let Stage::Rating { phase: 4, .. } | Stage::Feedback { phase: 4, .. } =
            session(&m).stage()
        {
            let v = view::session(&m, session(&m), screen, &inset::placed);
            let (x, u) = v.workspace.pair.unwrap();
            assert!(u.norm() < SHORT_MOVE_MM, "{}", u.norm());
            // The rating's panel says how the move is drawn (the feedback's speaks of rewards).
            let rating = matches!(session(&m).stage(), Stage::Rating { .. });
            let words = text(&v.panel).join(" ");
            match v.workspace.inset {
                Some(inset) => {
                    placed += 1;
                    // Magnified enough to be worth it, and hiding no cell of the box of
                    // biggest moves, of either arrow, of the target, nor the hand's.
                    assert!(inset.zoom >= MIN_ZOOM, "{inset:?}");
                    let w = &v.workspace;
                    let mut marks =
                        workspace::cells(canvas, &|ctx| workspace::paint_box(w, t, ctx));
                    for ideal in [false, true] {
                        marks.extend(workspace::cells(canvas, &|ctx| {
                            workspace::paint_arrow(w, t, ctx, ideal)
                        }));
                    }
                    let hand = workspace::cell_of(
                        canvas,
                        &workspace::Bounds {
                            centre: State::zeros(),
                            half: State::new(70.0, 70.0),
                        },
                        x,
                    )
                    .unwrap();
                    marks.insert(hand);
                    let hidden: Vec<_> = marks
                        .iter()
                        .filter(|&&c| inset.area.contains(c.into()))
                        .collect();
                    assert!(hidden.is_empty(), "{size:?}: {inset:?} hides {hidden:?}");
                    assert!(
                        !rating || words.contains(&format!("drawn {:.0} times larger", inset.zoom)),
                        "{words}"
                    );
                }
                None if v.workspace.no_room_to_magnify => {
                    no_room += 1;
                    assert!(
                        !rating || words.contains("no room here to draw it larger"),
                        "{words}"
                    );
                }
                None => {
                    // Not worth it: the workspace is large enough to show the move.
                    assert!(!words.contains("larger"), "{words}");
                }
            }
            let stage = session(&m).stage();
            walk(&mut m, |s| s != stage);
        }
    }
    assert!(placed > 0, "some inset was placed");
    let _ = no_room;
}

#[test]
fn every_robot_panel_fits_at_80x24_with_its_last_line() {
    use crate::math::{SkillParams, State};
    use crate::robot::Outcome;
    use crate::study::Halt;
    let w = crate::tui::words::Words::english();
    let s1 = SkillParams::S1.validate().unwrap();
    // The longest run there is to describe: from 50 mm out to 5 mm, then away past the top,
    // bottom and left walls, still moving when its steps ran out.
    let mut away: Vec<State> = [[30.0, 40.0], [3.0, 4.0], [0.0, 70.0], [0.0, -70.0]]
        .map(State::from)
        .to_vec();
    away.extend((0..=15).map(|k| State::from([-70.0, 30.0 + 2.0 * f64::from(k)])));
    let runs = [
        (Outcome::Completed, None),
        (Outcome::Stopped, Some(Halt::WindowTooSmall)),
        (Outcome::Stopped, Some(Halt::Participant)),
        (Outcome::Fault("the arm stopped answering".into()), None),
    ];
    let mut described: Vec<Option<String>> = runs
        .iter()
        .map(|(outcome, halt)| {
            Some(view::robot_words::describe(
                &s1, &away, 100, outcome, *halt, &w,
            ))
        })
        .collect();
    described.push(None);
    assert!(
        described[0]
            .as_ref()
            .unwrap()
            .contains("the top, bottom and left walls"),
        "{described:?}"
    );
    let learners = [
        None,
        Some(view::panel::unsettled(Some(0.9), None, 10.0, &w)),
        Some(view::panel::unsettled(Some(30.0), Some(30.0), 10.0, &w)),
        Some(w.get(Word::LearntUndetermined).to_string()),
    ];
    let room = crate::tui::layout::areas(SCREEN).panel_room(false);
    let theme = Theme {
        color: true,
        ascii: false,
    };
    for d in &described {
        for l in &learners {
            for guided in [true, false] {
                // The run is described once it is over; while it is drawn or the arm moves,
                // the last line says so instead.
                let lasts = match d {
                    Some(_) => vec![Word::Continue],
                    None => vec![Word::LearntDrawing, Word::LearntArmMoving],
                };
                for last in lasts {
                    let rows =
                        view::panel::learnt_rows(&w, guided, guided, d.clone(), l.clone(), last);
                    assert!(
                        panel::fits(&rows, room, theme),
                        "does not fit in {room:?}: {:?}",
                        text(&rows)
                    );
                }
            }
        }
    }
}

#[test]
fn every_panel_of_a_whole_session_fits_at_80x24() {
    let theme = Theme {
        color: true,
        ascii: false,
    };
    let example = Protocol::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/examples/with-consent.json"
    ))
    .unwrap();
    for protocol in [Protocol::default_protocol(), example] {
        for group in [Group::Target, Group::Control] {
            let mut m = model(protocol.clone(), group);
            let mut seen = 0;
            loop {
                let stage = session(&m).stage();
                let v = view::session(&m, session(&m), SCREEN, &inset::placed);
                let answering = !matches!(v.answer, Answer::None);
                let room = crate::tui::layout::areas(SCREEN).panel_room(answering);
                assert!(
                    panel::fits(&v.panel, room, theme),
                    "{group:?} at {stage:?}: {:?}",
                    text(&v.panel)
                );
                seen += 1;
                if stage.ended() {
                    break;
                }
                walk(&mut m, |s| s != stage);
            }
            assert!(seen > 72, "{seen} screens");
        }
    }
}
