//! What the participant's terminal can show, from its `TERM` (and `COLORTERM`, `NO_COLOR`): a
//! terminal that cannot place the cursor is refused with words a participant can act on, and
//! colour is used only where the terminal reads the 256-colour escapes crossterm writes (a
//! VT100 takes `38;5;1` for blink and bold). The screen reads in monochrome by design.

/// Why a terminal cannot run the screen, if it cannot.
pub fn refusal(term: Option<&str>) -> Option<String> {
    let t = term.unwrap_or("").trim();
    let cannot = matches!(t, "dumb" | "unknown" | "cons25" | "emacs") || t.starts_with("dumb-");
    cannot.then(|| {
        format!(
            "this terminal (TERM={}) cannot place the cursor, so the study's screen cannot be drawn: connect from a terminal emulator (xterm, GNOME Terminal, Konsole, iTerm2, Windows Terminal, PuTTY) that sets TERM to xterm-256color or similar, UTF-8, at least 80×24",
            crate::text::printable(t)
        )
    })
}

/// Whether to use colour: not under `NO_COLOR` (any non-empty value), and only on a terminal
/// known to read 256-colour escapes: `TERM` ending in `256color` or `direct`, a known modern
/// emulator, or `COLORTERM` saying truecolor or 24bit. Anything else (vt100, vt220, plain
/// `xterm`, an unset `TERM`) gets the monochrome screen, which loses nothing.
pub fn colour(term: Option<&str>, colorterm: Option<&str>, no_color: Option<&str>) -> bool {
    if no_color.is_some_and(|v| !v.is_empty()) {
        return false;
    }
    let t = term.unwrap_or("");
    let known = [
        "256color",
        "-direct",
        "kitty",
        "alacritty",
        "foot",
        "wezterm",
        "ghostty",
    ];
    known.iter().any(|k| t.contains(k))
        || colorterm.is_some_and(|c| matches!(c, "truecolor" | "24bit"))
}

/// Whether the terminal shows ASCII only, by its `TERM`: the DEC terminals and their
/// emulations (`vt100`, `vt220`, …), `ansi`, and the Linux console (`linux`), whose fonts carry
/// no Braille and often no box drawing. Everything else is taken to show Unicode (UTF-8).
pub fn ascii_only(term: Option<&str>) -> bool {
    let t = term.unwrap_or("").trim();
    let family = t.split('-').next().unwrap_or("");
    let dec = family.len() > 2
        && family.starts_with("vt")
        && family[2..].chars().all(|c| c.is_ascii_digit());
    dec || matches!(family, "ansi" | "linux" | "pcansi")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_vt100_or_the_linux_console_gets_ascii_and_an_emulator_unicode() {
        for t in [
            "vt100",
            "vt220",
            "vt102-am",
            "linux",
            "linux-16color",
            "ansi",
        ] {
            assert!(ascii_only(Some(t)), "{t}");
        }
        for t in [
            "xterm-256color",
            "xterm",
            "screen-256color",
            "tmux-256color",
            "vte",
        ] {
            assert!(!ascii_only(Some(t)), "{t}");
        }
        assert!(
            !ascii_only(None),
            "an unset TERM is not a reason to give up Unicode"
        );
    }

    #[test]
    fn a_terminal_that_cannot_place_the_cursor_is_refused_with_what_to_do() {
        let why = refusal(Some("dumb")).expect("refused");
        assert!(
            why.contains("TERM=dumb") && why.contains("xterm-256color"),
            "{why}"
        );
        assert!(why.contains("80×24"), "{why}");
        for ok in [
            None,
            Some("xterm-256color"),
            Some("vt100"),
            Some("screen"),
            Some("linux"),
        ] {
            assert_eq!(refusal(ok), None, "{ok:?}");
        }
    }

    #[test]
    fn colour_only_where_256_colour_escapes_are_read_and_never_under_no_color() {
        for (term, colorterm, want) in [
            (Some("xterm-256color"), None, true),
            (Some("tmux-256color"), None, true),
            (Some("xterm-kitty"), None, true),
            (Some("xterm"), Some("truecolor"), true),
            (Some("vt100"), None, false),
            (Some("vt220"), None, false),
            (Some("xterm"), None, false),
            (Some("dumb"), None, false),
            (None, None, false),
        ] {
            assert_eq!(
                colour(term, colorterm, None),
                want,
                "{term:?} {colorterm:?}"
            );
        }
        assert!(!colour(Some("xterm-256color"), None, Some("1")));
        // An empty NO_COLOR does not count (no-color.org).
        assert!(colour(Some("xterm-256color"), None, Some("")));
    }
}
