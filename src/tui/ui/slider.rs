//! The reward slider: the participant's bar, and in guided phases the ideal reward's bar beside
//! it, on one linear scale with its ends labelled and the values always written out.

use crate::tui::words::Word;
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Style;
use ratatui::widgets::Widget;

use super::theme::Theme;
use crate::study::protocol::SliderSpec;
use crate::tui::layout::{cell_of, track};
use crate::tui::view::{EMPTY, IDEAL_FILL, YOU_FILL, format_value};
use crate::tui::words::Words;

/// What the slider shows.
#[derive(Debug, Clone, Copy)]
pub struct Slider<'w> {
    /// The scale.
    pub scale: SliderSpec,
    /// The participant's value.
    pub value: f64,
    /// The ideal reward, in guided phases.
    pub ideal: Option<f64>,
    /// Whether the participant can move it now.
    pub active: bool,
    /// Colours.
    pub theme: Theme,
    /// The words of its labels.
    pub words: &'w Words,
}

impl Widget for Slider<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let t = self.theme;
        let you = track(area, 0);
        bar(buf, you, &self.scale, self.value, YOU_FILL, t.you());
        let label_style = if self.active { t.strong() } else { t.dim() };
        buf.set_string(
            area.x,
            area.y,
            self.words.get(Word::SliderReward),
            label_style,
        );
        buf.set_string(
            you.right() + 1,
            you.y,
            format!("{:>7}", format_value(self.value)),
            t.strong(),
        );
        if let Some(ideal) = self.ideal {
            let row = track(area, 1);
            bar(buf, row, &self.scale, ideal, IDEAL_FILL, t.ideal());
            buf.set_string(area.x, row.y, self.words.get(Word::SliderIdeal), t.ideal());
            buf.set_string(
                row.right() + 1,
                row.y,
                format!("{:>7}", format_value(ideal)),
                t.ideal(),
            );
        }
        let scale = track(area, 2);
        let (lo, hi) = (format_value(self.scale.min), format_value(self.scale.max));
        buf.set_string(scale.x, scale.y, &lo, t.dim());
        let mid = format_value((self.scale.min + self.scale.max) / 2.0);
        let mid_x = scale.x + cell_of(scale, &self.scale, (self.scale.min + self.scale.max) / 2.0);
        buf.set_string(
            mid_x.saturating_sub(mid.len() as u16 / 2),
            scale.y,
            &mid,
            t.dim(),
        );
        buf.set_string(
            scale.right().saturating_sub(hi.len() as u16),
            scale.y,
            &hi,
            t.dim(),
        );
        let (worst, best) = (
            self.words.get(Word::SliderWorst),
            self.words.get(Word::SliderBest),
        );
        buf.set_string(area.x, scale.y, worst, t.dim());
        buf.set_string(scale.right() + 1, scale.y, format!("{best:>7}"), t.dim());
    }
}

/// The track's share of the value filled from the scale's bottom, the rest dotted: none at the
/// bottom of the scale, all of it at the top.
fn bar(buf: &mut Buffer, track: Rect, scale: &SliderSpec, value: f64, fill: &str, style: Style) {
    let frac = ((value - scale.min) / (scale.max - scale.min)).clamp(0.0, 1.0);
    let filled = (frac * f64::from(track.width)).round() as u16;
    for i in 0..track.width {
        let (glyph, st) = if i < filled {
            (fill, style)
        } else {
            (EMPTY, Style::new())
        };
        buf.set_string(track.x + i, track.y, glyph, st);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn filled_cells(value: f64) -> usize {
        let scale = SliderSpec {
            min: -100.0,
            max: 0.0,
            fine: 1.0,
            coarse: 10.0,
        };
        let track = Rect::new(0, 0, 63, 1);
        let mut buf = Buffer::empty(track);
        bar(&mut buf, track, &scale, value, YOU_FILL, Style::new());
        (0..63)
            .filter(|&x| buf[(x, 0)].symbol() == YOU_FILL)
            .count()
    }

    #[test]
    fn the_bar_is_empty_at_the_worst_full_at_the_best_and_half_at_the_middle() {
        assert_eq!(filled_cells(-100.0), 0);
        assert_eq!(filled_cells(0.0), 63);
        // 63 × 0.5 = 31.5, rounded to 32; one step up from the bottom shows: 0.63 → 1.
        assert_eq!(filled_cells(-50.0), 32);
        assert_eq!(filled_cells(-99.0), 1);
    }
}
