//! What the keys do, as data: one list of entries (keys, the command each sends, how the help
//! and the footer name them, and the situations where they work). The key bindings, the footer,
//! the help and the key lines of the questions are all read from this list, and a test presses
//! every key it shows, in every situation, and checks that something happens. Keys not listed
//! for the situation at hand do nothing.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

use super::command::Command;
use super::update::{Mode, Model, OnScreen};
use super::words::{Word, Words};

mod list;

pub use list::{ENTRIES, Entry, Key};

/// The entries that work in a mode, in order.
pub fn entries(mode: Mode) -> impl Iterator<Item = &'static Entry> {
    ENTRIES.iter().filter(move |e| e.when.contains(&mode))
}

/// The command of a key event where the model is; `None` for keys that mean nothing there and
/// for key releases (a held key's repeats act, so that a held arrow moves the slider on).
pub fn command_for(m: &Model, key: KeyEvent) -> Option<Command> {
    command_in(m.mode(), key)
}

/// The command of a key event in a mode.
pub fn command_in(mode: Mode, key: KeyEvent) -> Option<Command> {
    if key.kind == KeyEventKind::Release {
        return None;
    }
    let modifiers =
        key.modifiers & (KeyModifiers::SHIFT | KeyModifiers::CONTROL | KeyModifiers::ALT);
    let found = entries(mode)
        .flat_map(|e| e.keys)
        .find(|(k, _)| k.code == key.code && k.modifiers == modifiers)
        .map(|&(_, command)| command);
    let typing = matches!(mode, Mode::IdEntry | Mode::Session(OnScreen::Typing));
    if found.is_some() || !typing {
        return found;
    }
    match key.code {
        KeyCode::Char(c) if modifiers - KeyModifiers::SHIFT == KeyModifiers::NONE => {
            Some(Command::Type(c))
        }
        _ => None,
    }
}

/// The short forms of a mode, joined by `gap`: the footer, or a question's key line.
pub fn shorts(mode: Mode, gap: &str, w: &Words) -> String {
    shorts_where(mode, gap, w, |_| true)
}

/// The short forms of a mode naming only the keys whose command `works` where the participant
/// is (a question's numbers beyond its options, reading keys on a text that fits, are left out).
fn shorts_where(mode: Mode, gap: &str, w: &Words, works: impl Fn(Command) -> bool) -> String {
    let parts: Vec<String> = entries(mode)
        .filter_map(|e| short_where(e, w, &works))
        .collect();
    parts.join(gap)
}

/// How the help names an entry's keys, written from its bindings: each key once, joined by
/// ` / ` (a run of digits as `1 … 9`).
pub fn label(e: &Entry, w: &Words) -> String {
    let names = distinct(e.keys.iter().map(|&(k, _)| k));
    if let Some((first, last)) = digit_run(&names) {
        return format!("{first} … {last}");
    }
    let names: Vec<String> = names.iter().map(|&k| name(k, w, false)).collect();
    names.join(" / ")
}

/// The short form of an entry, if it has one: the keys it names, written short (the arrows as
/// glyphs side by side, a modifier they share written once), then its words.
#[cfg(test)]
pub fn short(e: &Entry, w: &Words) -> Option<String> {
    short_where(e, w, &|_| true)
}

/// [`short`], naming only the keys whose command `works`; `None` when none does.
fn short_where(e: &Entry, w: &Words, works: &dyn Fn(Command) -> bool) -> Option<String> {
    let (named, words) = e.short_words(w)?;
    let working = e.keys.iter().take(named).filter(|&&(_, c)| works(c));
    let keys = distinct(working.map(|&(k, _)| k));
    if keys.is_empty() {
        return None;
    }
    let keys = match digit_run(&keys) {
        Some((first, last)) => format!("{first}-{last}"),
        None => short_keys(&keys, w),
    };
    Some(if words.is_empty() {
        keys
    } else {
        format!("{keys} {words}")
    })
}

/// Keys as the footer writes them: `↓↑ PgDn/PgUp`, `Shift+←→↑↓`, `Space/Esc`.
fn short_keys(keys: &[Key], w: &Words) -> String {
    let shared = keys.first().map(|k| k.modifiers).filter(|&m| {
        m != KeyModifiers::NONE && keys.iter().all(|k| k.modifiers == m && !typed(*k))
    });
    let mut out = String::new();
    let mut last_arrow = None;
    for &k in keys {
        let k = match shared {
            Some(_) => Key {
                modifiers: KeyModifiers::NONE,
                ..k
            },
            None => k,
        };
        let arrow = arrow_glyph(k.code).is_some();
        match last_arrow {
            None => {}
            Some(true) if arrow => {}
            Some(a) if a != arrow => out.push(' '),
            Some(_) => out.push('/'),
        }
        out.push_str(&name(k, w, true));
        last_arrow = Some(arrow);
    }
    match shared {
        Some(m) => with_modifiers(m, &out, w),
        None => out,
    }
}

/// The keys in their order, each once (a typed character bound with and without Shift, as
/// terminals differ in sending it, is one key).
fn distinct(keys: impl Iterator<Item = Key>) -> Vec<Key> {
    let mut out: Vec<Key> = Vec::new();
    for k in keys {
        let k = if typed(k) {
            Key {
                modifiers: k.modifiers - KeyModifiers::SHIFT,
                ..k
            }
        } else {
            k
        };
        if !out.contains(&k) {
            out.push(k);
        }
    }
    out
}

/// A typed character: Shift only chooses which one.
fn typed(k: Key) -> bool {
    matches!(k.code, KeyCode::Char(c) if c != ' ')
}

/// The first and last of three or more keys that are the digits in a row.
fn digit_run(keys: &[Key]) -> Option<(char, char)> {
    let digits: Vec<u32> = keys
        .iter()
        .map(|k| match k.code {
            KeyCode::Char(c) if k.modifiers == KeyModifiers::NONE => c.to_digit(10),
            _ => None,
        })
        .collect::<Option<_>>()?;
    let in_a_row = digits.windows(2).all(|p| p[1] == p[0] + 1);
    let (&first, &last) = (digits.first()?, digits.last()?);
    (digits.len() >= 3 && in_a_row).then(|| {
        let c = |d| char::from_digit(d, 10).unwrap_or('?');
        (c(first), c(last))
    })
}

fn arrow_glyph(code: KeyCode) -> Option<&'static str> {
    Some(match code {
        KeyCode::Up => "↑",
        KeyCode::Down => "↓",
        KeyCode::Left => "←",
        KeyCode::Right => "→",
        _ => return None,
    })
}

/// A key's name with its modifiers: `Enter`, `Shift+Left`, `Ctrl+C`, `q`; `short`, as the
/// footer writes it (`←`, `PgDn`).
fn name(k: Key, w: &Words, short: bool) -> String {
    let word = |word: Word| w.get(word).to_string();
    let base = match k.code {
        code if short && arrow_glyph(code).is_some() => {
            arrow_glyph(code).unwrap_or_default().to_string()
        }
        KeyCode::Up => word(Word::KeyUp),
        KeyCode::Down => word(Word::KeyDown),
        KeyCode::Left => word(Word::KeyLeft),
        KeyCode::Right => word(Word::KeyRight),
        KeyCode::PageUp if short => word(Word::KeyPageUpShort),
        KeyCode::PageUp => word(Word::KeyPageUp),
        KeyCode::PageDown if short => word(Word::KeyPageDownShort),
        KeyCode::PageDown => word(Word::KeyPageDown),
        KeyCode::Home => word(Word::KeyHome),
        KeyCode::End => word(Word::KeyEnd),
        KeyCode::Enter => word(Word::KeyEnter),
        KeyCode::Backspace => word(Word::KeyBackspace),
        KeyCode::Esc => word(Word::KeyEsc),
        KeyCode::Char(' ') => word(Word::KeySpace),
        KeyCode::Char(c) if k.modifiers.contains(KeyModifiers::CONTROL) => {
            c.to_ascii_uppercase().to_string()
        }
        KeyCode::Char(c) => c.to_string(),
        other => other.to_string(),
    };
    let modifiers = if typed(k) {
        k.modifiers - KeyModifiers::SHIFT
    } else {
        k.modifiers
    };
    with_modifiers(modifiers, &base, w)
}

/// `key` with Shift and Ctrl written before it.
fn with_modifiers(modifiers: KeyModifiers, key: &str, w: &Words) -> String {
    let mut out = key.to_string();
    if modifiers.contains(KeyModifiers::SHIFT) {
        out = w.fill(Word::KeyShift, &[("key", &out)]);
    }
    if modifiers.contains(KeyModifiers::CONTROL) {
        out = w.fill(Word::KeyCtrl, &[("key", &out)]);
    }
    out
}

/// The footer of the session's screen, for any screen in that situation (the tests' measure
/// of the longest footer).
#[cfg(test)]
pub fn footer(on: OnScreen, w: &Words) -> String {
    format!(" {}", shorts(Mode::Session(on), "  ", w))
}

/// The footer of the model's screen as it is: only the keys that do something there
/// ([`Model::does_something`]).
pub fn footer_of(m: &Model, on: OnScreen) -> String {
    let works = |c| m.does_something(c);
    format!(
        " {}",
        shorts_where(Mode::Session(on), "  ", m.words(), works)
    )
}

#[cfg(test)]
mod tests;
