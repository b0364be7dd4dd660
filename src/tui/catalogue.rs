//! Every word a participant can be shown, by the name a protocol's `text` table translates it
//! under: the words table's ([`Word`]) and the key list's (beside their bindings, in
//! `keys::list`). A protocol's table is checked against it before a session runs, and
//! `rewardlab protocol strings` writes it out to translate.

use std::collections::BTreeMap;

use super::keys::ENTRIES;
use super::words::{Word, Words, WordsError, check_entry};

/// Every word's name and English, in the order of the screens (the key list's last).
pub fn catalogue() -> Vec<(String, &'static str)> {
    let words = Word::ALL
        .iter()
        .map(|w| (w.name().to_string(), w.english()));
    let keys = ENTRIES.iter().flat_map(|e| {
        let short = e.short.map(|(_, english)| (e.short_name(), english));
        std::iter::once((e.what_name(), e.what)).chain(short)
    });
    words.chain(keys).collect()
}

/// A protocol's table, checked: every name one of the program's, every translation keeping
/// its English's `{marks}`, no control characters.
pub fn checked(table: &BTreeMap<String, String>) -> Result<Words, WordsError> {
    let english: BTreeMap<String, &str> = catalogue().into_iter().collect();
    for (key, text) in table {
        let Some(en) = english.get(key) else {
            let what = if key.starts_with("keys.") && key.ends_with(".label") {
                "the keys' labels are written from the bindings now: translate the keys' names \
                 (`key.enter`, `key.space`, …) instead (`rewardlab protocol strings` lists them)"
            } else {
                "not one of the program's words (`rewardlab protocol strings` lists them)"
            };
            return Err(WordsError {
                key: crate::text::printable(key).into_owned(),
                what: what.into(),
            });
        };
        check_entry(key, text, en)?;
    }
    Ok(Words::lenient(table))
}

/// The names a table does not translate, in the order of the screens.
pub fn untranslated(table: &BTreeMap<String, String>) -> Vec<String> {
    catalogue()
        .into_iter()
        .map(|(name, _)| name)
        .filter(|name| !table.contains_key(name))
        .collect()
}

/// The whole catalogue as a JSON object of name and English, to translate: a protocol's `text`.
pub fn strings_json() -> String {
    let table: BTreeMap<String, &str> = catalogue().into_iter().collect();
    serde_json::to_string_pretty(&table).expect("a map of strings") + "\n"
}

#[cfg(test)]
mod tests;
