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
