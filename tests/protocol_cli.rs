//! `rewardlab protocol show|check`: the built-in protocols printed exactly as compiled in, and
//! a protocol file's order listed as a participant meets it, or its error named with the field.

use std::process::{Command, Output, Stdio};

fn rewardlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .unwrap()
}

#[test]
fn show_prints_each_built_in_protocol_as_its_file() {
    for name in ["rewards", "actions", "rewards-targeted"] {
        let out = rewardlab(&["protocol", "show", name]);
        assert!(out.status.success());
        let file = format!(
            "{}/src/study/protocols/{name}.json",
            env!("CARGO_MANIFEST_DIR")
        );
        assert_eq!(
            String::from_utf8(out.stdout).unwrap(),
            std::fs::read_to_string(file).unwrap()
        );
    }
    let out = rewardlab(&["protocol", "show", "rewardz"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("built in: rewards, actions, rewards-targeted"),
        "{err}"
    );
}

#[test]
fn check_lists_the_order_and_names_the_field_of_an_error() {
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/examples/with-consent.json"
    );
    let out = rewardlab(&["protocol", "check", example]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].contains("valid; 9 phases, 5 steps"), "{text}");
    assert!(lines[1].starts_with("  1. consent consent"), "{text}");
    assert_eq!(lines[2], "  2. welcome screen");
    assert!(
        lines[3].contains("questionnaire demographics")
            && lines[3].contains("devices (any of 4, optional)")
    );
    assert!(lines[4].starts_with("  4. P1 test"), "{text}");
    assert!(lines[6].contains("the ideal shown to target"), "{text}");
    assert!(lines[11].starts_with(" 11. message break"), "{text}");
    assert!(
        lines[12].starts_with(" 12. P8"),
        "the break after P7, then P8: {text}"
    );
    assert!(lines[15].starts_with(" 15. debrief"), "{text}");
    assert!(text.ends_with("completion code of 8 characters, drawn per participant\n"));
    // An error names the field, with exit 2.
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.json");
    let consent = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/examples/consent.txt");
    std::fs::copy(consent, dir.path().join("consent.txt")).unwrap();
    let mut p: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(example).unwrap()).unwrap();
    p["steps"][1]["items"][2]["points"] = 1.into();
    std::fs::write(&bad, p.to_string()).unwrap();
    let out = rewardlab(&["protocol", "check", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("steps[1].items[2].points"), "{err}");
    // Its consent file beside it is missing: said with the step and the file.
    std::fs::remove_file(dir.path().join("consent.txt")).unwrap();
    std::fs::write(&bad, std::fs::read_to_string(example).unwrap()).unwrap();
    let out = rewardlab(&["protocol", "check", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("steps[0].text_file") && err.contains("consent.txt"),
        "{err}"
    );
}

#[test]
fn strings_is_the_table_to_translate_and_check_names_what_is_left_in_english() {
    let out = rewardlab(&["protocol", "strings"]);
    assert!(out.status.success());
    let table: serde_json::Map<String, serde_json::Value> =
        serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(table["verdict.high"], "You were {amount} too high.");
    assert_eq!(table["keys.quit_yes.short"], "= quit");
    assert_eq!(table["key.enter"], "Enter");
    // A protocol translating two words, from a file beside it: the others are named.
    let dir = tempfile::tempdir().unwrap();
    let mut p: serde_json::Value = serde_json::from_str(
        &String::from_utf8(rewardlab(&["protocol", "show", "rewards"]).stdout).unwrap(),
    )
    .unwrap();
    p["text_file"] = "de.json".into();
    std::fs::write(dir.path().join("p.json"), p.to_string()).unwrap();
    let de = r#"{"verdict.high": "Sie lagen {amount} zu hoch.", "done.thanks": "Danke!"}"#;
    std::fs::write(dir.path().join("de.json"), de).unwrap();
    let out = rewardlab(&[
        "protocol",
        "check",
        dir.path().join("p.json").to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let last = text.lines().last().unwrap();
    let n = table.len() - 2;
    assert!(
        last.starts_with(&format!(
            "{n} of the program's {} words left in English: ",
            table.len()
        )),
        "{last}"
    );
    assert!(
        last.contains("verdict.low") && !last.contains("verdict.high,"),
        "{last}"
    );
    // A word the program does not have, or one that drops its mark, is refused by name.
    std::fs::write(dir.path().join("de.json"), r#"{"verdict.high": "zu hoch"}"#).unwrap();
    let out = rewardlab(&[
        "protocol",
        "check",
        dir.path().join("p.json").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("text.verdict.high") && err.contains("{amount}"),
        "{err}"
    );
    // And `run` refuses it before any screen.
    std::fs::write(dir.path().join("keys.txt"), "Enter").unwrap();
    let out = rewardlab(&[
        "run",
        "--protocol",
        dir.path().join("p.json").to_str().unwrap(),
        "--participant",
        "X1",
        "--headless",
        "--allow-partial",
        "--keys",
        dir.path().join("keys.txt").to_str().unwrap(),
        "--sessions",
        dir.path().join("s").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("text.verdict.high"));
}
