//! The screen in plain ASCII, for terminals that cannot show Braille or box drawing (a VT100, the
//! Linux console without a Unicode font; `run --ascii`). Text is written in ASCII words before it
//! is laid out (`←→ ±1` becomes `<- -> +/-1`: arrows as ASCII arrows, never as English words), the workspace's drawing gets one character
//! for each kind of mark (the same one its legend shows), and whatever is left of the frame is
//! put into ASCII cell by cell, so nothing outside ASCII ever reaches the terminal. Letters of
//! other scripts are transliterated by `deunicode`.

use std::borrow::Cow;

use ratatui::buffer::Buffer;

/// Text in ASCII words: the arrows, signs and dashes a line of text uses, spelled out; the
/// screen's glyphs as [`cell`] draws them (so that a legend names its mark); other letters
/// transliterated (`Größe` → `Grosse`).
pub fn words(s: &str) -> Cow<'_, str> {
    if s.is_ascii() {
        return Cow::Borrowed(s);
    }
    // Arrows as ASCII arrows, not words: the words of a screen are the protocol's language's.
    const SPELLED: [(&str, &str); 3] = [("←→↑↓", "<- -> ^ v"), ("←→", "<- ->"), ("↑↓", "^ v")];
    let mut text = s.to_string();
    for (from, to) in SPELLED {
        text = text.replace(from, to);
    }
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            c if c.is_ascii() => out.push(c),
            '±' => out.push_str("+/-"),
            '…' => out.push_str("..."),
            '²' => out.push_str("^2"),
            '°' => out.push_str(" deg"),
            c => match glyph(c) {
                Some(g) => out.push_str(g),
                None => out.push_str(&deunicode::deunicode(c.encode_utf8(&mut [0; 4]))),
            },
        }
    }
    Cow::Owned(out)
}

/// The keys' footer in ASCII, as short as the Unicode one so that it fits 80 columns, its
/// signs kept: `←→ ±1` becomes `<> +-1`, `←→↑↓` `<>^v`.
pub fn keys(s: &str) -> Cow<'_, str> {
    if s.is_ascii() {
        return Cow::Borrowed(s);
    }
    let short = s
        .replace("←→↑↓", "<>^v")
        .replace("←→", "<>")
        .replace('±', "+-");
    Cow::Owned(words(&short).into_owned())
}

/// One cell's symbol in ASCII. Each legend glyph maps to the character its mark is drawn with,
/// and no two kinds of mark share one (`□` and the box both `#`, `━` and the robot's path or
/// the move both `*`, `╍` and the ideal ones both `:`, an arrowhead `▶` and the move's tip both
/// `>`, the reward bar `%`); Braille left over is `*`; anything else unknown is `?`.
pub fn cell(symbol: &str) -> &'static str {
    let Some(c) = symbol.chars().next() else {
        return " ";
    };
    if c.is_ascii() {
        return ascii_char(c);
    }
    glyph(c).unwrap_or_else(|| {
        // Letters of other scripts, transliterated to their first ASCII letter (`é` → `e`).
        deunicode::deunicode_char(c)
            .and_then(|t| t.chars().next())
            .filter(|t| t.is_ascii_graphic())
            .map_or("?", ascii_char)
    })
}

/// The screen's own glyphs in ASCII: one character each.
fn glyph(c: char) -> Option<&'static str> {
    Some(match c {
        '─' | '╌' | '┄' | '┈' => "-",
        '━' => "*",
        '│' | '┃' | '╎' | '┆' | '┊' => "|",
        '┌' | '┐' | '└' | '┘' | '├' | '┤' | '┬' | '┴' | '┼' | '╭' | '╮' | '╰' | '╯' => {
            "+"
        }
        '╍' | '╏' => ":",
        '╱' => "/",
        '╲' => "\\",
        '▶' | '→' => ">",
        '◀' | '←' => "<",
        '▲' | '↑' => "^",
        '▼' | '↓' => "v",
        '●' => "@",
        '○' => "o",
        '◆' => "X",
        '□' => "#",
        // The participant's reward bar: not the box's `#`, whatever screen shows both.
        '█' => "%",
        '▒' => "=",
        '·' | '−' | '—' | '–' => "-",
        '…' => ".",
        '×' => "x",
        '±' => "~",
        '≈' => "~",
        '\u{2800}' => " ",
        '\u{2801}'..='\u{28ff}' => "*",
        _ => return None,
    })
}

/// An ASCII character as a static string (cells hold strings).
fn ascii_char(c: char) -> &'static str {
    const PRINTABLE: &str = " !\"#$%&'()*+,-./0123456789:;<=>?@ABCDEFGHIJKLMNOPQRSTUVWXYZ[\\]^_`abcdefghijklmnopqrstuvwxyz{|}~";
    let i = (c as usize).wrapping_sub(0x20);
    PRINTABLE.get(i..i + 1).unwrap_or(" ")
}

/// Puts every cell of `buf` into ASCII.
pub fn frame(buf: &mut Buffer) {
    let area = buf.area;
    for y in area.top()..area.bottom() {
        for x in area.left()..area.right() {
            let cell = &mut buf[(x, y)];
            if !cell.symbol().is_ascii() {
                let plain = self::cell(cell.symbol());
                cell.set_symbol(plain);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_spelled_out_and_ascii_text_is_left_as_it_is() {
        assert_eq!(words("←→ ±1  PgDn/PgUp ±10"), "<- -> +/-1  PgDn/PgUp +/-10");
        assert_eq!(words("←→↑↓ 1 mm  Shift ×10"), "<- -> ^ v 1 mm  Shift x10");
        assert_eq!(words(" P1 · part 1 of 9"), " P1 - part 1 of 9");
        assert!(matches!(words("plain"), Cow::Borrowed("plain")));
    }

    #[test]
    fn every_footer_fits_80_columns_in_ascii_too() {
        use crate::tui::keys::footer;
        for s in crate::tui::update::OnScreen::ALL {
            let f = keys(&footer(s, &crate::tui::words::Words::english())).into_owned();
            assert!(
                f.is_ascii() && f.chars().count() <= 80,
                "{s:?}: {f:?} ({})",
                f.len()
            );
        }
        assert_eq!(keys("←→ ±1  PgDn/PgUp ±10"), "<> +-1  PgDn/PgUp +-10");
    }

    #[test]
    fn every_cell_becomes_one_ascii_character_and_legend_glyphs_match_their_marks() {
        for s in [
            "─",
            "┌",
            "⠁",
            "⣿",
            "●",
            "◆",
            "▒",
            "█",
            "·",
            "é",
            "你",
            "\u{10ffff}",
        ] {
            let c = cell(s);
            assert!(c.is_ascii() && c.chars().count() == 1, "{s} → {c:?}");
        }
        assert_eq!((cell("□"), cell("━"), cell("╍")), ("#", "*", ":"));
        assert_eq!((cell("a"), cell("~"), cell("⠀")), ("a", "~", " "));
        assert_eq!((cell("é"), cell("\u{10ffff}")), ("e", "?"));
        assert_eq!(words("Größe · Mühe"), "Grosse - Muhe");
        let mut buf = Buffer::with_lines(["┌─●─┐", "│⠁▒·│"]);
        frame(&mut buf);
        assert_eq!(buf, Buffer::with_lines(["+-@-+", "|*=-|"]));
    }
}
