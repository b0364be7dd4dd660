//! The drawing area, bounded: a terminal may say it is any size up to 65535×65535 (a window
//! dragged wide, `stty rows 3000 cols 3000` before `ssh -t`), and ratatui keeps two buffers of
//! that many cells. This backend reports at most [`MAX_COLS`]×[`MAX_ROWS`], so a larger terminal
//! shows the study in its top-left corner and memory stays that of a large screen. It never
//! asks the terminal where its cursor is either (ratatui's `clear` does, to put it back): a
//! terminal that answers no queries (a serial console, a test harness, a slow link) would stop
//! the session at its first frame. The cursor is where this program last put it.

use ratatui::backend::{Backend, ClearType, WindowSize};
use ratatui::buffer::Cell;
use ratatui::layout::{Position, Size};

/// Widest drawing area, columns: wider than any screen a participant reads from.
pub const MAX_COLS: u16 = 400;
/// Tallest drawing area, rows.
pub const MAX_ROWS: u16 = 200;

/// A backend whose size is at most [`MAX_COLS`]×[`MAX_ROWS`], and that knows its cursor without
/// asking.
#[derive(Debug)]
pub struct Bounded<B> {
    inner: B,
    cursor: Position,
}

impl<B> Bounded<B> {
    /// Wraps `inner`, its cursor taken to be at the origin (the program hides it and places it).
    pub fn new(inner: B) -> Bounded<B> {
        Bounded {
            inner,
            cursor: Position::ORIGIN,
        }
    }
}

/// `size` cut to the bound.
pub fn bound(size: Size) -> Size {
    Size::new(size.width.min(MAX_COLS), size.height.min(MAX_ROWS))
}

impl<B: Backend> Backend for Bounded<B> {
    type Error = B::Error;

    fn draw<'a, I>(&mut self, content: I) -> Result<(), Self::Error>
    where
        I: Iterator<Item = (u16, u16, &'a Cell)>,
    {
        self.inner.draw(content)
    }

    fn append_lines(&mut self, n: u16) -> Result<(), Self::Error> {
        self.inner.append_lines(n)
    }

    fn hide_cursor(&mut self) -> Result<(), Self::Error> {
        self.inner.hide_cursor()
    }

    fn show_cursor(&mut self) -> Result<(), Self::Error> {
        self.inner.show_cursor()
    }

    fn get_cursor_position(&mut self) -> Result<Position, Self::Error> {
        Ok(self.cursor)
    }

    fn set_cursor_position<P: Into<Position>>(&mut self, position: P) -> Result<(), Self::Error> {
        let position = position.into();
        self.inner.set_cursor_position(position)?;
        self.cursor = position;
        Ok(())
    }

    fn clear(&mut self) -> Result<(), Self::Error> {
        self.inner.clear()
    }

    fn clear_region(&mut self, clear_type: ClearType) -> Result<(), Self::Error> {
        self.inner.clear_region(clear_type)
    }

    fn size(&self) -> Result<Size, Self::Error> {
        self.inner.size().map(bound)
    }

    fn window_size(&mut self) -> Result<WindowSize, Self::Error> {
        let w = self.inner.window_size()?;
        Ok(WindowSize {
            columns_rows: bound(w.columns_rows),
            pixels: w.pixels,
        })
    }

    fn flush(&mut self) -> Result<(), Self::Error> {
        self.inner.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;

    #[test]
    fn a_huge_terminal_is_drawn_in_a_bounded_area_and_a_small_one_whole() {
        let huge = Terminal::new(Bounded::new(TestBackend::new(5000, 3000))).unwrap();
        assert_eq!(huge.size().unwrap(), Size::new(MAX_COLS, MAX_ROWS));
        let small = Terminal::new(Bounded::new(TestBackend::new(80, 24))).unwrap();
        assert_eq!(small.size().unwrap(), Size::new(80, 24));
        assert_eq!(
            bound(Size::new(65535, 65535)),
            Size::new(MAX_COLS, MAX_ROWS)
        );
    }
}
