//! The table of words: every key has English, a translation replaces it and keeps its marks,
//! and a bad table is refused with its key.

use std::collections::BTreeMap;

use super::*;

#[test]
fn every_key_is_unique_and_every_english_is_written() {
    let mut seen = BTreeSet::new();
    for (key, english) in ENGLISH {
        assert!(seen.insert(*key), "{key} twice");
        assert!(!english.is_empty(), "{key}");
    }
}

#[test]
fn a_translation_replaces_the_english_and_the_rest_stays() {
    let table = BTreeMap::from([(
        "verdict.high".to_string(),
        "Sie lagen {amount} zu hoch.".to_string(),
    )]);
    let w = Words::new(&table).unwrap();
    assert_eq!(
        w.fill("verdict.high", &[("amount", "0.5")]),
        "Sie lagen 0.5 zu hoch."
    );
    assert_eq!(
        w.fill("verdict.low", &[("amount", "0.5")]),
        "You were 0.5 too low."
    );
    assert!(untranslated(&table).contains(&"verdict.low"));
    assert!(!untranslated(&table).contains(&"verdict.high"));
}

#[test]
fn a_bad_table_is_refused_with_its_key() {
    let bad = |k: &str, v: &str| {
        let table = BTreeMap::from([(k.to_string(), v.to_string())]);
        Words::new(&table).unwrap_err().to_string()
    };
    assert!(bad("verdict.hihg", "x").contains("text.verdict.hihg"));
    let e = bad("verdict.high", "zu hoch");
    assert!(e.contains("{amount}"), "{e}");
    assert!(bad("verdict.high", "{amount} {extra}").contains("marks"));
    assert!(bad("done.thanks", "a\u{7}").contains("control"));
    // Leniently read, a bad entry falls back to English and the good ones stay.
    let table = BTreeMap::from([
        ("verdict.high".to_string(), "zu hoch".to_string()),
        ("done.thanks".to_string(), "Danke!".to_string()),
    ]);
    let w = Words::lenient(&table);
    assert_eq!(w.get("done.thanks"), "Danke!");
    assert_eq!(w.get("verdict.high"), "You were {amount} too high.");
}

#[test]
fn the_strings_are_a_table_a_protocol_takes_whole() {
    let table: BTreeMap<String, String> = serde_json::from_str(&strings_json()).unwrap();
    assert_eq!(table.len(), ENGLISH.len());
    assert!(Words::new(&table).is_ok());
    assert!(untranslated(&table).is_empty());
}
