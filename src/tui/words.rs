//! Every word the program itself shows a participant, in one table: English here, replaced
//! whole or in part by a protocol's `text` table (docs/steps.md, "Translating"). A word the
//! protocol does not give falls back to English; `{name}` marks where a number or a name goes,
//! and a translation must keep the same marks.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::sync::{Arc, LazyLock};

mod english;

pub use english::Word;

/// The words of one protocol: its own where it gives them, English elsewhere.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Words {
    own: Arc<BTreeMap<String, String>>,
}

/// What is wrong with a protocol's `text` table.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("field `text.{key}`: {what}")]
pub struct WordsError {
    /// The key.
    pub key: String,
    /// What is wrong, and what to do.
    pub what: String,
}

impl Word {
    /// The word of this name in a protocol's table, if the program has one (a record of
    /// another version may name one this version does not have).
    pub fn named(name: &str) -> Option<Word> {
        static BY_NAME: LazyLock<HashMap<&str, Word>> =
            LazyLock::new(|| Word::ALL.iter().map(|&w| (w.name(), w)).collect());
        BY_NAME.get(name).copied()
    }
}

impl Words {
    /// English throughout.
    pub fn english() -> Words {
        Words::default()
    }

    /// A protocol's table as its session reads it (a record's own protocol, checked when it
    /// was first run, read by a later version whose words may differ): an entry with a control
    /// character is left out, and one whose `{marks}` are not its English's is not used, so the
    /// English shows there. `tui::catalogue::checked` refuses both, for a protocol about to run.
    pub fn lenient(table: &BTreeMap<String, String>) -> Words {
        // The table's own words are checked here, once, not at every lookup; the key list's
        // (whose English this module does not hold) are checked as they are looked up.
        let keeps_marks =
            |k: &str, v: &str| Word::named(k).is_none_or(|w| marks(v) == marks(w.english()));
        let good = table
            .iter()
            .filter(|(k, v)| !v.chars().any(char::is_control) && keeps_marks(k, v))
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        Words {
            own: Arc::new(good),
        }
    }

    /// The words of `word`.
    pub fn get(&self, word: Word) -> &str {
        self.own
            .get(word.name())
            .map_or(word.english(), String::as_str)
    }

    /// The words of `word` with each `{name}` replaced by its value.
    pub fn fill(&self, word: Word, values: &[(&str, &str)]) -> String {
        fill(self.get(word), values)
    }

    /// The table's words under `name`, whose English is `english` (the key list's words, kept
    /// beside their bindings); the English where the table has none that keeps its marks.
    pub fn named<'a>(&'a self, name: &str, english: &'a str) -> &'a str {
        match self.own.get(name) {
            Some(own) if marks(own) == marks(english) => own,
            _ => english,
        }
    }
}

/// `text` with each `{name}` replaced by its value.
pub fn fill(text: &str, values: &[(&str, &str)]) -> String {
    let mut out = text.to_string();
    for (name, value) in values {
        out = out.replace(&format!("{{{name}}}"), value);
    }
    out
}

/// One entry of a protocol's table, whose English is `english`: keeping its `{marks}`, without
/// control characters.
pub fn check_entry(key: &str, text: &str, english: &str) -> Result<(), WordsError> {
    if marks(text) != marks(english) {
        let want: Vec<&str> = marks(english).into_iter().collect();
        let want = if want.is_empty() {
            "(none)".to_string()
        } else {
            want.join(" ")
        };
        return Err(WordsError {
            key: key.to_string(),
            what: format!(
                "must keep exactly the marks {want} of the English, where the numbers and names go"
            ),
        });
    }
    if text.chars().any(char::is_control) {
        return Err(WordsError {
            key: key.to_string(),
            what: "holds a control character".into(),
        });
    }
    Ok(())
}

/// The `{name}` marks of a text.
fn marks(text: &str) -> BTreeSet<&str> {
    let mut out = BTreeSet::new();
    let mut rest = text;
    while let Some(open) = rest.find('{') {
        let Some(close) = rest[open..].find('}') else {
            break;
        };
        out.insert(&rest[open..open + close + 1]);
        rest = &rest[open + close + 1..];
    }
    out
}
