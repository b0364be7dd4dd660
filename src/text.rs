//! Text from outside (records, protocols, input files, the serial port) made safe to print on a
//! terminal: control characters, which could move the cursor, retitle the window or clear the
//! screen, are written as visible escapes instead.

use std::borrow::Cow;

/// `s` with every control character but newline and tab shown as an escape (`\u{1b}`), so that
/// printing it can never drive the terminal.
pub fn printable(s: &str) -> Cow<'_, str> {
    let unsafe_char = |c: char| c.is_control() && c != '\n' && c != '\t';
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

#[cfg(test)]
mod tests {
    use super::printable;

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
}
