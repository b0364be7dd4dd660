//! Every word the program itself shows a participant, in one table: English here, replaced
//! whole or in part by a protocol's `text` table (docs/steps.md, "Translating"). A word the
//! protocol does not give falls back to English; `{name}` marks where a number or a name goes,
//! and a translation must keep the same marks.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

mod english;

pub use english::ENGLISH;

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

impl Words {
    /// English throughout.
    pub fn english() -> Words {
        Words::default()
    }

    /// A protocol's table, checked: every key one of the program's, every translation keeping
    /// its English's `{marks}`.
    pub fn new(table: &BTreeMap<String, String>) -> Result<Words, WordsError> {
        for (key, text) in table {
            check_entry(key, text)?;
        }
        Ok(Words {
            own: Arc::new(table.clone()),
        })
    }

    /// The table's words where a bad entry is left out (a record's own protocol, checked when it
    /// was first run, read by a later version whose words may differ): English for those.
    pub fn lenient(table: &BTreeMap<String, String>) -> Words {
        let good = table
            .iter()
            .filter(|(k, v)| check_entry(k, v).is_ok())
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        Words {
            own: Arc::new(good),
        }
    }

    /// Whether `key` is one of the program's words (a record of another version may name one
    /// this version does not have).
    pub fn has(key: &str) -> bool {
        english(key).is_some()
    }

    /// The words of `key`.
    pub fn get(&self, key: &str) -> &str {
        match self.own.get(key) {
            Some(own) => own,
            None => english(key).unwrap_or_else(|| {
                debug_assert!(false, "no English for the key {key}");
                ""
            }),
        }
    }

    /// The words of `key` with each `{name}` replaced by its value.
    pub fn fill(&self, key: &str, values: &[(&str, &str)]) -> String {
        let mut out = self.get(key).to_string();
        for (name, value) in values {
            out = out.replace(&format!("{{{name}}}"), value);
        }
        out
    }
}

/// One entry of a protocol's table: a key of the program's, keeping its English's `{marks}`,
/// without control characters.
fn check_entry(key: &str, text: &str) -> Result<(), WordsError> {
    let Some(english) = english(key) else {
        return Err(WordsError {
            key: crate::text::printable(key).into_owned(),
            what: "not one of the program's words (`rewardlab protocol strings` lists them)".into(),
        });
    };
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

/// The English of a key, looked up by key (every screen looks up dozens of words a frame).
fn english(key: &str) -> Option<&'static str> {
    static BY_KEY: std::sync::LazyLock<std::collections::HashMap<&str, &str>> =
        std::sync::LazyLock::new(|| ENGLISH.iter().copied().collect());
    BY_KEY.get(key).copied()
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

/// The keys a table does not translate.
pub fn untranslated(table: &BTreeMap<String, String>) -> Vec<&'static str> {
    ENGLISH
        .iter()
        .map(|(k, _)| *k)
        .filter(|k| !table.contains_key(*k))
        .collect()
}

/// The whole table as a JSON object of key and English, to translate: a protocol's `text`.
pub fn strings_json() -> String {
    let table: BTreeMap<&str, &str> = ENGLISH.iter().copied().collect();
    serde_json::to_string_pretty(&table).expect("a map of strings") + "\n"
}

#[cfg(test)]
mod tests;
