//! Colours and glyphs. Shapes and labels carry the meaning; colour only helps, and is left out
//! entirely under `NO_COLOR`, so the screen reads the same on dark, light and monochrome
//! terminals.

use ratatui::style::{Color, Modifier, Style};

use crate::tui::view::Role;

/// Styles for one terminal.
#[derive(Debug, Clone, Copy)]
pub struct Theme {
    /// Whether colour is allowed.
    pub color: bool,
    /// Whether the terminal shows ASCII only (no Braille, no box drawing): see `ui::ascii`.
    pub ascii: bool,
}

impl Theme {
    /// Text as this terminal can show it.
    pub fn words(self, s: &str) -> std::borrow::Cow<'_, str> {
        if self.ascii {
            super::ascii::words(s)
        } else {
            std::borrow::Cow::Borrowed(s)
        }
    }
    fn fg(self, c: Color) -> Style {
        if self.color {
            Style::new().fg(c)
        } else {
            Style::new()
        }
    }
    /// The participant's reward and the action arrow (red, as in the paper).
    pub fn you(self) -> Style {
        self.fg(Color::Red)
    }
    /// The ideal reward and path (blue, as in the paper).
    pub fn ideal(self) -> Style {
        self.fg(Color::Blue)
    }
    /// Grid and secondary text.
    pub fn dim(self) -> Style {
        if self.color {
            Style::new().fg(Color::DarkGray)
        } else {
            Style::new().add_modifier(Modifier::DIM)
        }
    }
    /// Headings.
    pub fn strong(self) -> Style {
        Style::new().add_modifier(Modifier::BOLD)
    }
    /// The target.
    pub fn target(self) -> Style {
        self.fg(Color::Green)
    }
    /// The style of a piece of text in its role.
    pub fn style(self, role: Role) -> Style {
        match role {
            Role::Plain => Style::new(),
            Role::Strong => self.strong(),
            Role::You => self.you(),
            Role::Ideal => self.ideal(),
            Role::Target => self.target(),
            Role::Dim => self.dim(),
        }
    }
    /// Colour for canvas shapes (the canvas takes colours, not styles).
    pub fn canvas(self, c: Color) -> Color {
        if self.color { c } else { Color::Reset }
    }
}
