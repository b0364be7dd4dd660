//! The catalogue of words: every name unique and written, a translation replaces the English
//! and keeps its marks, a bad table is refused with its name, and a session's lenient table
//! shows English where an entry is bad.

use std::collections::{BTreeMap, BTreeSet};

use super::*;

fn table(entries: &[(&str, &str)]) -> BTreeMap<String, String> {
    entries
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

#[test]
fn every_name_is_unique_and_every_english_is_written() {
    let mut seen = BTreeSet::new();
    for (name, english) in catalogue() {
        assert!(seen.insert(name.clone()), "{name} twice");
        // The key list's short forms may be the keys alone (`Home/End`).
        assert!(
            !english.is_empty() || name.ends_with(".short"),
            "{name} has no English"
        );
    }
    assert_eq!(Word::named("verdict.high"), Some(Word::VerdictHigh));
    assert_eq!(Word::named("verdict.hihg"), None);
}

#[test]
fn a_translation_replaces_the_english_and_the_rest_stays() {
    let de = table(&[("verdict.high", "Sie lagen {amount} zu hoch.")]);
    let w = checked(&de).unwrap();
    assert_eq!(
        w.fill(Word::VerdictHigh, &[("amount", "0.5")]),
        "Sie lagen 0.5 zu hoch."
    );
    assert_eq!(
        w.fill(Word::VerdictLow, &[("amount", "0.5")]),
        "You were 0.5 too low."
    );
    assert!(untranslated(&de).contains(&"verdict.low".to_string()));
    assert!(!untranslated(&de).contains(&"verdict.high".to_string()));
    // The key list's words are in the table by their names too.
    assert!(untranslated(&de).contains(&"keys.quit.what".to_string()));
}

#[test]
fn a_bad_table_is_refused_with_its_name() {
    let bad = |k: &str, v: &str| checked(&table(&[(k, v)])).unwrap_err().to_string();
    assert!(bad("verdict.hihg", "x").contains("text.verdict.hihg"));
    let e = bad("verdict.high", "zu hoch");
    assert!(e.contains("{amount}"), "{e}");
    assert!(bad("verdict.high", "{amount} {extra}").contains("marks"));
    assert!(bad("done.thanks", "a\u{7}").contains("control"));
    assert!(bad("keys.quit.short", "{x} beenden").contains("marks"));
    // A label of the earlier table is named as such: labels are written from the bindings.
    assert!(bad("keys.quit.label", "q").contains("key.enter"));
}

#[test]
fn leniently_read_a_bad_entry_falls_back_to_english_and_the_good_ones_stay() {
    let w = Words::lenient(&table(&[
        ("verdict.high", "zu hoch"),
        ("done.thanks", "Danke!"),
        ("done.code", "a\u{7}"),
    ]));
    assert_eq!(w.get(Word::DoneThanks), "Danke!");
    assert_eq!(w.get(Word::VerdictHigh), "You were {amount} too high.");
    assert_eq!(w.get(Word::DoneCode), Word::DoneCode.english());
}

#[test]
fn the_strings_are_a_table_a_protocol_takes_whole() {
    let all: BTreeMap<String, String> = serde_json::from_str(&strings_json()).unwrap();
    assert_eq!(all.len(), catalogue().len());
    assert!(checked(&all).is_ok());
    assert!(untranslated(&all).is_empty());
}
