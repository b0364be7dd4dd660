//! The workspace drawn: where marks land on the canvas, and what each theme shows.

use super::*;

/// The cells a canvas painting `paint` fills, rendered by ratatui itself.
fn filled(area: Rect, b: &Bounds, paint: impl Fn(&mut Context)) -> Vec<(u16, u16)> {
    let mut buf = Buffer::empty(area);
    Canvas::default()
        .marker(Marker::Braille)
        .x_bounds([b.centre.x - b.half.x, b.centre.x + b.half.x])
        .y_bounds([b.centre.y - b.half.y, b.centre.y + b.half.y])
        .paint(|ctx| paint(ctx))
        .render(area, &mut buf);
    let mut out = Vec::new();
    for y in area.top()..area.bottom() {
        for x in area.left()..area.right() {
            let s = buf[(x, y)].symbol();
            if s != " " && s != "\u{2800}" {
                out.push((x, y));
            }
        }
    }
    out
}

#[test]
fn a_glyph_sits_on_the_cell_of_its_points_dot() {
    let area = Rect::new(1, 1, 34, 16);
    let b = Bounds {
        centre: State::zeros(),
        half: State::new(H, H),
    };
    // The grid's intersections, the corners, and points either side of a cell's middle.
    for p in [
        [0.0, 0.0],
        [35.0, -35.0],
        [-70.0, 70.0],
        [70.0, -70.0],
        [12.3, 4.56],
        [-3.0, -61.0],
    ] {
        let p = State::from(p);
        let dots = filled(area, &b, |ctx| {
            ctx.draw(&Points::new(&[(p.x, p.y)], Color::Red))
        });
        assert_eq!(dots, vec![cell_of(area, &b, p).unwrap()], "{p:?}");
    }
    assert_eq!(cell_of(area, &b, State::new(71.0, 0.0)), None);
}

/// `view` drawn without colour in `area`.
fn drawn_mono(view: &Workspace, area: Rect) -> Buffer {
    let mut buf = Buffer::empty(area);
    let theme = Theme {
        color: false,
        ascii: false,
    };
    Drawn { view, theme }.render(area, &mut buf);
    buf
}

#[test]
fn the_ideal_end_never_hides_the_robots_end_nor_is_hidden_by_it() {
    // Both paths end at the target: the robot's ● and the ideal ◆ on one cell.
    let path = |ideal| Trace {
        points: vec![
            State::new(40.0, 30.0),
            State::new(10.0, 5.0),
            State::zeros(),
        ],
        shown: 3,
        ideal,
    };
    let view = Workspace {
        skill: SkillParams::S1,
        polar: false,
        pair: None,
        ideal_arrow: None,
        paths: vec![path(false), path(true)],
        title: String::new(),
        inset: None,
        no_room_to_magnify: false,
        grid_dot_mm: 7.0,
    };
    let area = Rect::new(0, 0, 38, 18);
    let buf = drawn_mono(&view, area);
    let find = |glyph: &str| {
        (0..area.height)
            .flat_map(|y| (0..area.width).map(move |x| (x, y)))
            .filter(|&c| buf[c].symbol() == glyph)
            .collect::<Vec<_>>()
    };
    let (robot, ideal) = (find("●"), find("◆"));
    assert_eq!(robot.len(), 1, "the robot's end shows: {robot:?}");
    assert_eq!(ideal.len(), 1, "the ideal end shows: {ideal:?}");
    let (r, i) = (robot[0], ideal[0]);
    assert_eq!(
        (r.1, r.0.abs_diff(i.0)),
        (i.1, 1),
        "side by side: {r:?} {i:?}"
    );
}

#[test]
fn the_ideal_end_moves_beside_the_robots_on_its_row_even_where_both_sides_hold_a_glyph() {
    // Both paths end at S1's target, and each starts one cell beside it (○ left and right): the
    // ◆ still goes beside the ●, on its row, never a row (9 mm) off.
    let inner = Rect::new(1, 1, 36, 16);
    let b = Bounds {
        centre: State::zeros(),
        half: State::new(H, H),
    };
    let centre = cell_of(inner, &b, State::zeros()).unwrap();
    let (left, right) = (State::new(-2.0, 0.0), State::new(5.0, 0.0));
    assert_eq!(cell_of(inner, &b, left), Some((centre.0 - 1, centre.1)));
    assert_eq!(cell_of(inner, &b, right), Some((centre.0 + 1, centre.1)));
    let path = |start, ideal| Trace {
        points: vec![start, State::zeros()],
        shown: 2,
        ideal,
    };
    let view = Workspace {
        skill: SkillParams::S1,
        polar: false,
        pair: None,
        ideal_arrow: None,
        paths: vec![path(right, false), path(left, true)],
        title: String::new(),
        inset: None,
        no_room_to_magnify: false,
        grid_dot_mm: 7.0,
    };
    let buf = drawn_mono(&view, Rect::new(0, 0, 38, 18));
    assert_eq!(buf[centre].symbol(), "●");
    let row: Vec<&str> = (centre.0 - 1..=centre.0 + 1)
        .map(|x| buf[(x, centre.1)].symbol())
        .collect();
    assert!(row.contains(&"◆"), "the ◆ beside the ● on its row: {row:?}");
    assert!(crate::tui::view::ends_meet(inner, &view));
}

#[test]
fn without_colour_the_grid_is_dim_and_the_move_and_the_hand_bold() {
    let view = Workspace {
        skill: SkillParams::S1,
        polar: false,
        pair: Some((State::new(35.0, 35.0), State::new(-20.0, -20.0))),
        ideal_arrow: None,
        paths: Vec::new(),
        title: String::new(),
        inset: None,
        no_room_to_magnify: false,
        grid_dot_mm: 7.0,
    };
    let area = Rect::new(0, 0, 38, 18);
    let buf = drawn_mono(&view, area);
    let inner = Rect::new(1, 1, 36, 16);
    let b = Bounds {
        centre: State::zeros(),
        half: State::new(H, H),
    };
    let at = |p: [f64; 2]| buf[cell_of(inner, &b, State::from(p)).unwrap()].clone();
    // A grid dot far from everything else: (-63, -35), on the line r2 = -35.
    let grid = at([-63.0, -35.0]);
    assert!(grid.modifier.contains(Modifier::DIM), "{grid:?}");
    assert!(!grid.modifier.contains(Modifier::BOLD), "{grid:?}");
    // The arrow's middle, (25, 25), and the hand's ● at (35, 35).
    let arrow = at([25.0, 25.0]);
    assert!(arrow.modifier.contains(Modifier::BOLD), "{arrow:?}");
    let hand = at([35.0, 35.0]);
    assert_eq!(hand.symbol(), "●");
    assert!(hand.modifier.contains(Modifier::BOLD) && !hand.modifier.contains(Modifier::DIM));
}

#[test]
fn the_line_target_is_drawn_without_a_jog() {
    // S2's line r1 = 0 from α = π, whose cosine and sine are not exactly −1 and 0.
    let view = Workspace {
        skill: SkillParams::S2,
        polar: false,
        pair: None,
        ideal_arrow: None,
        paths: Vec::new(),
        title: String::new(),
        inset: None,
        no_room_to_magnify: false,
        grid_dot_mm: 7.0,
    };
    let area = Rect::new(0, 0, 34, 16);
    let b = Bounds {
        centre: State::zeros(),
        half: State::new(H, H),
    };
    let theme = Theme {
        color: true,
        ascii: false,
    };
    let cells = filled(area, &b, |ctx| draw_target(&view, theme, ctx));
    let columns: std::collections::BTreeSet<u16> = cells.iter().map(|c| c.0).collect();
    assert_eq!(columns.len(), 1, "one column, top to bottom: {cells:?}");
    assert_eq!(cells.len(), 16);
}
