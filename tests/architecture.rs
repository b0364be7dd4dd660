//! The shape of the house: no import cycles between the crate's top-level modules, and none
//! between the modules inside `tui/` (the layering docs/architecture.md describes).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every `.rs` file under `dir`.
fn sources(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(sources(&path));
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
    out
}

/// The module path of a file under `src/`: `tui/ui/mod.rs` → `[tui, ui]`.
fn module_path(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts
}

/// The module paths a file names: `crate::a::b` as `[a, b]`, and `super::x` resolved against
/// the file's own path. Comments are left out.
fn references(text: &str, own: &[String]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for line in text.lines() {
        let code = line.split("//").next().unwrap_or("");
        for (prefix, base) in [
            ("crate::", Vec::new()),
            ("super::", own[..own.len().saturating_sub(1)].to_vec()),
        ] {
            let mut rest = code;
            while let Some(at) = rest.find(prefix) {
                let before = rest[..at].chars().next_back();
                rest = &rest[at + prefix.len()..];
                if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                    continue;
                }
                let mut path = base.clone();
                let mut tail = rest;
                // `super::super::x`
                while let Some(t) = tail.strip_prefix("super::") {
                    path.pop();
                    tail = t;
                }
                rest = tail;
                let names: Vec<String> = tail
                    .split("::")
                    .map(|s| {
                        s.chars()
                            .take_while(|c| c.is_alphanumeric() || *c == '_')
                            .collect::<String>()
                    })
                    .take_while(|s| !s.is_empty())
                    .collect();
                path.extend(names);
                out.push(path);
            }
        }
    }
    out
}

/// A cycle in the graph, if there is one.
fn cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        stack: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(at) = stack.iter().position(|s| s == n) {
            let mut c = stack[at..].to_vec();
            c.push(n.to_string());
            return Some(c);
        }
        if done.contains(n) {
            return None;
        }
        stack.push(n.to_string());
        for m in graph.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, graph, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        done.insert(n.to_string());
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|n| visit(n, graph, &mut Vec::new(), &mut done))
}

/// The graph between the children of `within` (the crate's top level when empty): an edge from
/// the child a file belongs to, to each other child it names. Unit tests are left out: a test
/// may build what it checks with any part of the program.
fn graph(within: &[&str]) -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let depth = within.len();
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in sources(&src) {
        let own = module_path(&src, &file);
        if own.iter().any(|m| m == "tests") {
            continue;
        }
        if own.len() <= depth
            || own[..depth] != *within
            || ["lib", "main"].contains(&own[0].as_str())
        {
            continue;
        }
        let from = own[depth].clone();
        let text = std::fs::read_to_string(&file).unwrap();
        for r in references(&text, &own) {
            if r.len() > depth && r[..depth] == *within && r[depth] != from {
                g.entry(from.clone()).or_default().insert(r[depth].clone());
            }
        }
        g.entry(from).or_default();
    }
    g
}

#[test]
fn the_reference_parser_resolves_crate_and_super_paths() {
    let own: Vec<String> = ["tui", "ui", "slider"].map(String::from).to_vec();
    let refs = references(
        "use super::theme::Theme;\nuse crate::tui::view::{A, B};\nlet x = super::super::layout::f(); // crate::nope",
        &own,
    );
    assert_eq!(
        refs,
        [
            vec!["tui", "ui", "theme", "Theme"],
            vec!["tui", "view"],
            vec!["tui", "layout", "f"],
        ]
    );
    let mut g = BTreeMap::new();
    g.insert("a".to_string(), BTreeSet::from(["b".to_string()]));
    g.insert("b".to_string(), BTreeSet::from(["a".to_string()]));
    assert_eq!(cycle(&g), Some(vec!["a".into(), "b".into(), "a".into()]));
}

#[test]
fn the_top_level_modules_form_no_cycle() {
    let g = graph(&[]);
    assert!(g.contains_key("math") && g.contains_key("study"), "{g:?}");
    assert!(
        g["math"].is_empty(),
        "the core needs nothing else: {:?}",
        g["math"]
    );
    assert_eq!(cycle(&g), None, "{g:?}");
}

#[test]
fn the_modules_inside_tui_form_no_cycle() {
    let g = graph(&["tui"]);
    assert!(g.contains_key("app") && g.contains_key("view"), "{g:?}");
    assert_eq!(cycle(&g), None, "{g:?}");
}

/// The source of the `update` module (`src/tui/update.rs` and the files under `update/`)?
fn in_update(src: &Path, file: &Path) -> bool {
    let own = module_path(src, file);
    own.len() >= 2 && own[0] == "tui" && own[1] == "update"
}

/// The public fields of struct `name` in a file's `text`.
fn public_fields<'a>(text: &'a str, name: &str) -> Vec<&'a str> {
    let start = text
        .find(&format!("pub struct {name} {{"))
        .unwrap_or_else(|| panic!("{name} is not where it was"));
    let body = &text[start..start + text[start..].find("\n}").unwrap()];
    body.lines()
        .skip(1)
        .map(str::trim)
        .filter(|l| l.starts_with("pub"))
        .collect()
}

#[test]
fn only_update_writes_the_model() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    // Its fields are private to `update`: everything else reads them through methods.
    let text = std::fs::read_to_string(src.join("tui/update.rs")).unwrap();
    let public = public_fields(&text, "Model");
    assert!(public.is_empty(), "public fields of Model: {public:?}");
    // The engine is fed through `update` alone (`Message::Input` for a simulated teacher).
    assert!(
        !text.contains("pub fn input("),
        "Model::input is a second door into the model"
    );
    // The loop's context is the effect layer's: set up through methods, written by it alone.
    let app = std::fs::read_to_string(src.join("tui/app.rs")).unwrap();
    let public = public_fields(&app, "Context");
    assert!(public.is_empty(), "public fields of Context: {public:?}");
    // And no method that could write them is added anywhere else.
    for file in sources(&src) {
        let text = std::fs::read_to_string(&file).unwrap();
        assert!(
            in_update(&src, &file) || !text.contains("impl Model"),
            "{} adds methods to Model",
            file.display()
        );
    }
}

/// The `pub mod` lines of a module file.
fn public_modules(file: &str) -> Vec<String> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    std::fs::read_to_string(src.join(file))
        .unwrap()
        .lines()
        .filter_map(|l| l.strip_prefix("pub mod "))
        .map(|l| l.trim_end_matches(';').to_string())
        .collect()
}

#[test]
fn the_library_exports_a_curated_list() {
    // The library's areas, and no utility, bench or test helper among them (the utilities the
    // command line needs are re-exported by name; bench and the test helpers are the binary's
    // and the tests' own).
    assert_eq!(
        public_modules("lib.rs"),
        [
            "analysis", "eval", "math", "monitor", "robot", "simulate", "study", "tui"
        ]
    );
    // Each area's modules are its own: what is used outside is re-exported by name, so that the
    // `pub use` list in its `mod.rs` is the whole of what it offers. The arm's wire format is the
    // one namespace kept whole (the driver's tests speak it to the vendor firmware).
    for (area, open) in [
        ("analysis/mod.rs", &[][..]),
        ("eval/mod.rs", &[]),
        ("math/mod.rs", &[]),
        ("monitor/mod.rs", &[]),
        ("robot/mod.rs", &["gcode"]),
        ("simulate/mod.rs", &[]),
        ("simulate/calibrate.rs", &[]),
        ("study/mod.rs", &[]),
        ("tui/mod.rs", &[]),
    ] {
        assert_eq!(public_modules(area), open, "{area}");
    }
}

#[test]
fn errors_are_typed_but_at_the_command_line() {
    // A function's error is a type saying what went wrong, not a sentence: only the command
    // line's argument parsers (clap takes a message) return `Result<_, String>`.
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut stringly = Vec::new();
    for file in sources(&src) {
        let name = file.to_string_lossy();
        if name.ends_with("tests.rs") || name.contains("/tests/") {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        for (k, line) in text.lines().enumerate() {
            // `Result<…, String>`: the Result's last argument, whatever its first holds.
            for (at, _) in line.match_indices("Result<") {
                let mut depth = 0;
                let args = line[at + 7..]
                    .char_indices()
                    .find_map(|(i, c)| {
                        match c {
                            '<' | '(' => depth += 1,
                            '>' | ')' if depth == 0 => return Some(&line[at + 7..at + 7 + i]),
                            '>' | ')' => depth -= 1,
                            _ => {}
                        }
                        None
                    })
                    .unwrap_or("");
                if args.ends_with(", String") {
                    stringly.push(format!("{}:{}", file.display(), k + 1));
                }
            }
        }
    }
    let outside_cli: Vec<&String> = stringly
        .iter()
        .filter(|f| !f.contains("/src/cli/") && !f.contains("/src/robot/choice.rs"))
        .collect();
    assert!(outside_cli.is_empty(), "{outside_cli:?}");
    assert!(stringly.len() <= 5, "{stringly:?}");
}

#[test]
fn the_modules_inside_study_form_no_cycle() {
    let g = graph(&["study"]);
    assert!(g.contains_key("engine") && g.contains_key("store"), "{g:?}");
    assert_eq!(cycle(&g), None, "{g:?}");
}

#[test]
fn the_modules_inside_the_screens_drawing_form_no_cycle() {
    let g = graph(&["tui", "ui"]);
    assert!(g.contains_key("workspace"), "{g:?}");
    assert_eq!(cycle(&g), None, "{g:?}");
}

/// The variant names of every `enum` in a file's text.
fn enum_variants(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("pub enum ").or_else(|| rest.find("\nenum ")) {
        let after = &rest[at..];
        let name: String = after
            .split_whitespace()
            .nth(if after.starts_with("pub") { 2 } else { 1 })
            .unwrap_or_default()
            .chars()
            .take_while(|c| c.is_alphanumeric())
            .collect();
        let body = &after[after.find('{').unwrap_or(0)..after.find("\n}").unwrap_or(after.len())];
        for line in body.lines().map(str::trim) {
            let variant: String = line.chars().take_while(|c| c.is_alphanumeric()).collect();
            if variant.starts_with(|c: char| c.is_ascii_uppercase()) {
                out.push((name.clone(), variant));
            }
        }
        rest = &after[after.find("\n}").map_or(after.len(), |e| e + 2)..];
    }
    out
}

#[test]
fn where_the_robots_run_is_has_one_home_in_the_engine() {
    // The engine's `Turn` says whether a run is asked for, running, halting, reported or
    // faulted; the screens read it from there. No enum of the TUI, the monitor or the live
    // report may say it again (they once kept a copy, reset by hand to match).
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let engine = std::fs::read_to_string(src.join("study/engine/turn.rs")).unwrap();
    let states: Vec<String> = enum_variants(&engine)
        .into_iter()
        .filter(|(e, _)| e == "Turn")
        .map(|(_, v)| v)
        .collect();
    assert_eq!(
        states,
        ["Asked", "Running", "Halting", "Reported", "Faulted"],
        "the engine's turn is where it was"
    );
    for file in sources(&src) {
        let own = module_path(&src, &file);
        if own[0] == "study" && own.get(1).is_some_and(|m| m == "engine") {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        for (name, variant) in enum_variants(&text) {
            assert!(
                !["Asked", "Starting", "Halting", "Reported", "Faulted"]
                    .contains(&variant.as_str()),
                "{} has enum {name} with a run's state {variant}: read the engine's Turn instead",
                file.display()
            );
        }
    }
}

/// The files (outside tests) that name every variant of `enum_name` as `prefix::Variant`: those
/// a new variant must touch, each matching them all.
fn files_naming_every(enum_file: &str, enum_name: &str, prefix: &str) -> Vec<String> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let text = std::fs::read_to_string(src.join(enum_file)).unwrap();
    let variants: Vec<String> = enum_variants(&text)
        .into_iter()
        .filter(|(e, _)| e == enum_name)
        .map(|(_, v)| v)
        .collect();
    assert!(variants.len() > 3, "{enum_name} is not where it was");
    let mut out: Vec<String> = sources(&src)
        .into_iter()
        .filter(|f| !module_path(&src, f).iter().any(|m| m == "tests"))
        .filter(|f| {
            let text = std::fs::read_to_string(f).unwrap();
            variants
                .iter()
                .all(|v| text.contains(&format!("{prefix}::{v}")))
        })
        .map(|f| f.strip_prefix(&src).unwrap().display().to_string())
        .collect();
    out.sort();
    out
}

#[test]
fn a_new_stage_touches_four_files_and_a_new_key_three() {
    // docs/architecture.md, "What a change costs": a stage is matched whole where it is made
    // (the engine, which also names its place for the monitor), where the keys learn what the
    // participant does there (update/mode.rs) and where its words are laid out (view/panel.rs);
    // its words are the fourth file. Every other reader takes what it needs by a catch-all.
    assert_eq!(
        files_naming_every("study/engine.rs", "Stage", "Stage"),
        ["study/engine.rs", "tui/update/mode.rs", "tui/view/panel.rs"]
    );
    // A key's label is written from its binding and its English is beside it, so a key
    // touches its command, the key list and its handler; the words table has none of it.
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let words = std::fs::read_to_string(src.join("tui/words/english.rs")).unwrap();
    assert!(
        !words.contains("\"keys."),
        "key words are back in the words table"
    );
}
