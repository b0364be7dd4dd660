//! Key scripts: a file of keys, one token per key, for headless runs and tests.
//!
//! Tokens are separated by white space; `#` starts a comment to the end of the line. A token is
//! a printable character (`q`, `?`, `7`), or one of the named keys below, optionally prefixed by
//! `S-` (Shift) and/or `C-` (Ctrl): `S-Left`, `C-c`. `Click@COL,ROW` is a mouse click at that
//! terminal cell (0-based), for the slider. `Next` goes on from a screen without a choice as
//! Enter does, and does nothing on one that asks for a choice (a rating, a question): a script
//! with a `Next` after each answer plays the same whether or not a feedback screen follows, so
//! one script fits either group.

use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};

/// The named keys a script may use.
pub const NAMED: [(&str, KeyCode); 14] = [
    ("Enter", KeyCode::Enter),
    ("Esc", KeyCode::Esc),
    ("Left", KeyCode::Left),
    ("Right", KeyCode::Right),
    ("Up", KeyCode::Up),
    ("Down", KeyCode::Down),
    ("Home", KeyCode::Home),
    ("End", KeyCode::End),
    ("PageUp", KeyCode::PageUp),
    ("PageDown", KeyCode::PageDown),
    ("Backspace", KeyCode::Backspace),
    ("Tab", KeyCode::Tab),
    ("Space", KeyCode::Char(' ')),
    ("Delete", KeyCode::Delete),
];

/// The key a script's `Next` is read as: one no terminal sends (crossterm reads function keys
/// F1 to F35 only), so that a keyboard can never type it.
pub const NEXT: KeyCode = KeyCode::F(64);

/// Most keys a script may hold. A whole session of the default protocol takes a few thousand at
/// most (72 pairs; forty slider keys on each would be 2,952); each key drawn costs about 150 µs,
/// so this bound keeps any script to seconds.
pub const MAX_SCRIPT_KEYS: usize = 100_000;

/// A script that cannot be played.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ScriptError {
    /// A token that is not a key.
    #[error("line {line}: unknown key {} (use a printable character, Click@COL,ROW, Next, or one of {}, with optional S- and C- prefixes)", crate::text::quoted(.token), NAMED.map(|(n, _)| n).join(" "))]
    UnknownKey {
        /// 1-based line.
        line: usize,
        /// The token.
        token: String,
    },
    /// More keys than any session needs.
    #[error(
        "line {line}: more than {MAX_SCRIPT_KEYS} keys, where a whole session takes a few thousand at most; split the script or leave out repeats"
    )]
    TooManyKeys {
        /// 1-based line of the first key over the bound.
        line: usize,
    },
}

/// Parses a key script into terminal events.
pub fn parse(text: &str) -> Result<Vec<Event>, ScriptError> {
    let mut events = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        for token in line.split_whitespace() {
            if events.len() == MAX_SCRIPT_KEYS {
                return Err(ScriptError::TooManyKeys { line: n + 1 });
            }
            let err = || ScriptError::UnknownKey {
                line: n + 1,
                token: token.to_string(),
            };
            events.push(event(token).ok_or_else(err)?);
        }
    }
    Ok(events)
}

fn event(token: &str) -> Option<Event> {
    if token == "Next" {
        return Some(Event::Key(KeyEvent::new(NEXT, KeyModifiers::NONE)));
    }
    if let Some(at) = token.strip_prefix("Click@") {
        let (c, r) = at.split_once(',')?;
        return Some(Event::Mouse(MouseEvent {
            kind: MouseEventKind::Down(MouseButton::Left),
            column: c.parse().ok()?,
            row: r.parse().ok()?,
            modifiers: KeyModifiers::NONE,
        }));
    }
    let mut modifiers = KeyModifiers::NONE;
    let mut rest = token;
    loop {
        if let Some(r) = rest.strip_prefix("S-").filter(|r| !r.is_empty()) {
            modifiers |= KeyModifiers::SHIFT;
            rest = r;
        } else if let Some(r) = rest.strip_prefix("C-").filter(|r| !r.is_empty()) {
            modifiers |= KeyModifiers::CONTROL;
            rest = r;
        } else {
            break;
        }
    }
    let code = match NAMED.iter().find(|(n, _)| *n == rest) {
        Some(&(_, code)) => code,
        None => {
            let mut chars = rest.chars();
            match (chars.next(), chars.next()) {
                (Some(c), None) if !c.is_control() => KeyCode::Char(c),
                _ => return None,
            }
        }
    };
    Some(Event::Key(KeyEvent::new(code, modifiers)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_become_keys() {
        let events = parse("Enter S-Left C-c q # a comment\n  PageDown Click@3,20 ? Next").unwrap();
        let key = |code, m| Event::Key(KeyEvent::new(code, m));
        assert_eq!(events[0], key(KeyCode::Enter, KeyModifiers::NONE));
        assert_eq!(events[1], key(KeyCode::Left, KeyModifiers::SHIFT));
        assert_eq!(events[2], key(KeyCode::Char('c'), KeyModifiers::CONTROL));
        assert_eq!(events[3], key(KeyCode::Char('q'), KeyModifiers::NONE));
        assert_eq!(events[4], key(KeyCode::PageDown, KeyModifiers::NONE));
        assert!(matches!(
            events[5],
            Event::Mouse(MouseEvent {
                column: 3,
                row: 20,
                ..
            })
        ));
        assert_eq!(events[7], key(NEXT, KeyModifiers::NONE));
        assert_eq!(events.len(), 8);
    }

    #[test]
    fn unknown_tokens_are_refused_with_their_line() {
        let e = parse("Enter\nEnter Entr").unwrap_err();
        assert_eq!(
            e,
            ScriptError::UnknownKey {
                line: 2,
                token: "Entr".into()
            }
        );
        assert!(e.to_string().contains("PageDown"));
        assert!(parse("Click@x,1").is_err());
        // An invisible character in a token is shown, not printed as it is.
        let e = parse("\u{200b}Enter").unwrap_err().to_string();
        assert!(e.contains("\"\\u{200b}Enter\""), "{e}");
    }

    #[test]
    fn a_script_is_bounded_by_its_number_of_keys() {
        let at_bound = "p\n".repeat(MAX_SCRIPT_KEYS);
        assert_eq!(parse(&at_bound).unwrap().len(), MAX_SCRIPT_KEYS);
        let over = at_bound + "p";
        assert_eq!(
            parse(&over).unwrap_err(),
            ScriptError::TooManyKeys {
                line: MAX_SCRIPT_KEYS + 1
            }
        );
    }
}
