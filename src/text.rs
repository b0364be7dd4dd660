//! Text from outside (records, protocols, input files, the serial port) made safe to print on a
//! terminal: control characters, which could move the cursor, retitle the window or clear the
//! screen, and the invisible formatting characters that reorder or hide text (bidirectional
//! overrides, zero-width marks), are written as visible escapes instead.

use std::borrow::Cow;

/// Whether `c` is an invisible formatting character that can make text read other than it is:
/// the bidirectional embeddings, overrides, isolates and marks (U+202E turns `txt.exe` round),
/// the zero-width ones, the word joiner and invisible operators, the byte-order mark, the
/// soft hyphen and the interlinear annotation marks.
pub fn is_invisible_format(c: char) -> bool {
    matches!(c,
        '\u{00AD}' | '\u{061C}' | '\u{180E}' | '\u{200B}'..='\u{200F}' | '\u{202A}'..='\u{202E}'
        | '\u{2060}'..='\u{2064}' | '\u{2066}'..='\u{2069}' | '\u{FEFF}' | '\u{FFF9}'..='\u{FFFB}')
}

/// `s` with every control character but newline and tab, and every invisible formatting
/// character ([`is_invisible_format`]), shown as an escape (`\u{1b}`, `\u{202e}`), so that
/// printing it can never drive the terminal nor show other text than it holds.
pub fn printable(s: &str) -> Cow<'_, str> {
    let unsafe_char =
        |c: char| (c.is_control() && c != '\n' && c != '\t') || is_invisible_format(c);
    if !s.chars().any(unsafe_char) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if unsafe_char(c) {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// Most characters of a value from outside that a message quotes: enough to recognise it, never
/// a whole line of a file (a 100-digit number, a megabyte without a newline).
pub const QUOTE_CHARS: usize = 48;

/// A value from outside as a message quotes it: in double quotes, control characters escaped once
/// (`\u{1b}`, never `\\u{1b}`), and cut to [`QUOTE_CHARS`] characters with `…` after.
pub fn quoted(s: &str) -> String {
    let mut chars = s.chars();
    let head: String = chars.by_ref().take(QUOTE_CHARS).collect();
    let more = if chars.next().is_some() { "…" } else { "" };
    format!("{head:?}{more}")
}

/// One minus sign throughout a text: the typographic one (U+2212) before every number on a
/// UTF-8 terminal, or the ASCII hyphen-minus everywhere (`--plain`, files, other terminals).
/// A hyphen counts as a minus sign only where a number starts: after a space, a bracket or the
/// line's start, and before a digit (so IDs such as `sim-rewards-c0001` keep theirs).
pub fn minus_signs(text: &str, typographic: bool) -> String {
    if !typographic {
        return text.replace('−', "-");
    }
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    for (i, &c) in chars.iter().enumerate() {
        let starts = i == 0 || matches!(chars[i - 1], ' ' | '(' | '[' | '\n' | '\t' | '+' | '/');
        let digit = chars.get(i + 1).is_some_and(|d| d.is_ascii_digit());
        out.push(if c == '-' && starts && digit {
            '−'
        } else {
            c
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{QUOTE_CHARS, minus_signs, printable, quoted};

    #[test]
    fn text_that_would_read_otherwise_is_shown_escaped() {
        // A right-to-left override turns "fine" + "exe.txt" round on a terminal; a zero-width
        // space hides in an ID; both come out as escapes, and plain text in other scripts stays.
        assert_eq!(printable("fine\u{202e}txt.exe"), "fine\\u{202e}txt.exe");
        assert_eq!(printable("P\u{200b}1"), "P\\u{200b}1");
        assert_eq!(printable("Größe 名前 \u{5d0}"), "Größe 名前 \u{5d0}");
    }

    #[test]
    fn a_quoted_value_is_escaped_once_and_bounded() {
        assert_eq!(quoted("S2\u{1b}]0;X\u{7}"), "\"S2\\u{1b}]0;X\\u{7}\"");
        let long = "9".repeat(120);
        let q = quoted(&long);
        assert_eq!(q, format!("\"{}\"…", "9".repeat(QUOTE_CHARS)));
        assert_eq!(quoted("P1"), "\"P1\"");
    }

    #[test]
    fn escape_sequences_are_shown_not_obeyed() {
        let evil = "name\x1b]0;pwned\x07\x1b[2J\r\u{9b}31m";
        let shown = printable(evil);
        assert!(!shown.chars().any(|c| c.is_control()), "{shown:?}");
        assert_eq!(shown, "name\\u{1b}]0;pwned\\u{7}\\u{1b}[2J\\u{d}\\u{9b}31m");
    }

    #[test]
    fn plain_text_lines_and_tabs_pass_unchanged() {
        assert_eq!(printable("a\tb\nc — ü"), "a\tb\nc — ü");
    }

    #[test]
    fn a_text_has_one_minus_sign() {
        let mixed = "change −95.2 % median -380.424 (-1.5) sim-rewards-c0001 x-1";
        assert_eq!(
            minus_signs(mixed, false),
            "change -95.2 % median -380.424 (-1.5) sim-rewards-c0001 x-1"
        );
        assert_eq!(
            minus_signs(mixed, true),
            "change −95.2 % median −380.424 (−1.5) sim-rewards-c0001 x-1"
        );
    }
}
