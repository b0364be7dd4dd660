//! Input that comes faster than frames: everything already typed is applied before the next
//! frame, and a confirm in the middle of it records only what a frame has shown.

mod common;

use std::convert::Infallible;

use ratatui::Terminal;
use ratatui::backend::{Backend, ClearType, TestBackend, WindowSize};
use ratatui::buffer::Cell;
use ratatui::layout::{Position, Size};
use rewardlab::study::Group;
use rewardlab::tui::app::{self, ScriptEvents};
use rewardlab::tui::script;

/// A TestBackend that keeps, for every frame sent, the reward its slider row showed.
struct Frames {
    inner: TestBackend,
    rewards: Vec<Option<i32>>,
}

impl Frames {
    fn reward_shown(&self) -> Option<i32> {
        let text = common::text(self.inner.buffer());
        let row = text.lines().find(|l| l.starts_with("reward "))?;
        row.split_whitespace().last()?.parse().ok()
    }
}

impl Backend for Frames {
    type Error = Infallible;
    fn draw<'a, I>(&mut self, content: I) -> Result<(), Infallible>
    where
        I: Iterator<Item = (u16, u16, &'a Cell)>,
    {
        self.inner.draw(content)
    }
    fn hide_cursor(&mut self) -> Result<(), Infallible> {
        self.inner.hide_cursor()
    }
    fn show_cursor(&mut self) -> Result<(), Infallible> {
        self.inner.show_cursor()
    }
    fn get_cursor_position(&mut self) -> Result<Position, Infallible> {
        self.inner.get_cursor_position()
    }
    fn set_cursor_position<P: Into<Position>>(&mut self, position: P) -> Result<(), Infallible> {
        self.inner.set_cursor_position(position)
    }
    fn clear(&mut self) -> Result<(), Infallible> {
        self.inner.clear()
    }
    fn clear_region(&mut self, clear_type: ClearType) -> Result<(), Infallible> {
        self.inner.clear_region(clear_type)
    }
    fn size(&self) -> Result<Size, Infallible> {
        self.inner.size()
    }
    fn window_size(&mut self) -> Result<WindowSize, Infallible> {
        self.inner.window_size()
    }
    /// A frame is complete when it is flushed.
    fn flush(&mut self) -> Result<(), Infallible> {
        let shown = self.reward_shown();
        self.rewards.push(shown);
        self.inner.flush()
    }
}

#[test]
fn a_confirm_typed_ahead_records_a_value_a_frame_has_shown() {
    let dir = common::Temp::new();
    let mut ctx = common::context(&dir, Some(Group::Control));
    let mut model = common::opened(&mut ctx, "B1", true);
    // A key script is one burst: every key is already there when the loop asks for the next.
    // The slider starts at -50; three Lefts then Enter confirm -53.
    let keys = "Enter Enter Left Left Left Enter";
    let mut events = ScriptEvents::new(script::parse(keys).unwrap());
    let backend = Frames {
        inner: TestBackend::new(80, 24),
        rewards: Vec::new(),
    };
    let mut terminal = Terminal::new(backend).unwrap();
    app::run(&mut terminal, &mut events, &mut ctx, &mut model).unwrap();
    let record = model.session().unwrap().record().clone();
    assert_eq!(record.phases[0].pairs[0].reward, Some(-53.0));
    let frames = &terminal.backend().rewards;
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
