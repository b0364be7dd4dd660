//! A TestBackend the test can watch and resize while the app loop owns the terminal: every
//! frame sent is kept as text, and the size it reports is the one the test last set.

use std::cell::RefCell;
use std::convert::Infallible;
use std::rc::Rc;

use ratatui::backend::{Backend, ClearType, TestBackend, WindowSize};
use ratatui::buffer::Cell;
use ratatui::layout::{Position, Size};

/// What the test holds: the size to report and the frames sent.
#[derive(Debug, Default)]
pub struct Watch {
    /// The terminal's size from now on (columns, rows).
    pub size: (u16, u16),
    /// Every frame flushed, as text.
    pub frames: Vec<String>,
}

/// The backend the loop draws to.
pub struct Watched {
    inner: TestBackend,
    watch: Rc<RefCell<Watch>>,
}

impl Watched {
    /// A backend of `cols`×`rows`, and the handle to watch and resize it.
    pub fn new(cols: u16, rows: u16) -> (Watched, Rc<RefCell<Watch>>) {
        let watch = Rc::new(RefCell::new(Watch {
            size: (cols, rows),
            frames: Vec::new(),
        }));
        let backend = Watched {
            inner: TestBackend::new(cols, rows),
            watch: Rc::clone(&watch),
        };
        (backend, watch)
    }

    /// The screen as it is now.
    pub fn text(&self) -> String {
        super::text(self.inner.buffer())
    }

    /// Takes a size the test set before anything is drawn.
    fn follow_size(&mut self) {
        let (w, h) = self.watch.borrow().size;
        let now = self.inner.size().unwrap_or_else(|e| match e {});
        if (now.width, now.height) != (w, h) {
            self.inner.resize(w, h);
        }
    }
}

impl Backend for Watched {
    type Error = Infallible;
    fn draw<'a, I>(&mut self, content: I) -> Result<(), Infallible>
    where
        I: Iterator<Item = (u16, u16, &'a Cell)>,
    {
        self.follow_size();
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
        self.follow_size();
        self.inner.clear()
    }
    fn clear_region(&mut self, clear_type: ClearType) -> Result<(), Infallible> {
        self.follow_size();
        self.inner.clear_region(clear_type)
    }
    fn size(&self) -> Result<Size, Infallible> {
        let (w, h) = self.watch.borrow().size;
        Ok(Size::new(w, h))
    }
    fn window_size(&mut self) -> Result<WindowSize, Infallible> {
        self.follow_size();
        self.inner.window_size()
    }
    /// A frame is complete when it is flushed.
    fn flush(&mut self) -> Result<(), Infallible> {
        let text = self.text();
        self.watch.borrow_mut().frames.push(text);
        self.inner.flush()
    }
}
