//! Helpers for driving the real app loop from key scripts into ratatui's TestBackend.

#![allow(dead_code)]

pub mod backend;
pub mod drive;

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use rewardlab::robot::SimRobot;
use rewardlab::study::{Group, Protocol, Record, Store};
use rewardlab::tui::{self as app, Context, Exit, RunOptions, ScriptEvents};
use rewardlab::tui::{Model, Screen};

/// What a scripted run left behind.
pub struct Run {
    pub screen: String,
    pub exit: Exit,
    pub record: Option<Record>,
    pub model: Model,
}

pub fn context(dir: &Path, group: Option<Group>) -> Context {
    let options = RunOptions {
        group,
        headless: true,
        ..RunOptions::new(Protocol::default_protocol())
    };
    Context::new(
        Store::open(dir).unwrap(),
        options,
        Box::new(SimRobot),
        Arc::new(AtomicBool::new(false)),
    )
}

/// The model of a run that starts on the empty ID screen, monochrome; `headless` finishes
/// animations at once.
pub fn id_screen(headless: bool) -> Model {
    let screen = Screen::IdEntry {
        text: String::new(),
        error: None,
    };
    Model::new(screen, headless)
}

/// The model of a run with participant `id` opened as `--participant` does.
pub fn opened(ctx: &mut Context, id: &str, headless: bool) -> Model {
    let mut model = id_screen(headless);
    app::open_given(ctx, id, &mut model).unwrap();
    model
}

/// Plays `keys` through the app loop at `size`, as `--headless` does.
pub fn play(
    ctx: &mut Context,
    participant: Option<&str>,
    keys: &str,
    size: (u16, u16),
) -> Result<Run, String> {
    let events = ScriptEvents::new(rewardlab::tui::parse_keys(keys).map_err(|e| e.to_string())?);
    play_events(ctx, participant, events, size)
}

/// Plays `keys` as keys typed ahead arrive: each as soon as the loop asks, even while the
/// robot runs (Space to stop it).
pub fn play_typed_ahead(
    ctx: &mut Context,
    participant: Option<&str>,
    keys: &str,
    size: (u16, u16),
) -> Result<Run, String> {
    let events =
        ScriptEvents::typed_ahead(rewardlab::tui::parse_keys(keys).map_err(|e| e.to_string())?);
    play_events(ctx, participant, events, size)
}

fn play_events(
    ctx: &mut Context,
    participant: Option<&str>,
    mut events: ScriptEvents,
    size: (u16, u16),
) -> Result<Run, String> {
    let mut model = id_screen(true);
    if let Some(id) = participant {
        app::open_given(ctx, id, &mut model).map_err(|e| e.to_string())?;
    }
    let mut terminal = Terminal::new(TestBackend::new(size.0, size.1)).unwrap();
    let exit = app::run(&mut terminal, &mut events, ctx, &mut model).map_err(|e| e.to_string())?;
    let screen = text(terminal.backend().buffer());
    let record = model.session().map(|s| s.record().clone());
    Ok(Run {
        screen,
        exit,
        record,
        model,
    })
}

/// The reward a screen's slider row shows (`reward  ███··· -50`), if its rows show one.
pub fn reward_in<'a>(rows: impl IntoIterator<Item = &'a str>) -> Option<i32> {
    let row = rows.into_iter().find(|l| l.starts_with("reward "))?;
    row.split_whitespace().last()?.parse().ok()
}

pub fn text(buf: &ratatui::buffer::Buffer) -> String {
    let mut out = String::new();
    for y in 0..buf.area.height {
        for x in 0..buf.area.width {
            out.push_str(buf[(x, y)].symbol());
        }
        out.push('\n');
    }
    out
}

/// Keys that answer one phase: instructions, then for each of the 8 pairs a slider move and
/// Enter (twice in guided phases: confirm, then past the feedback), then the robot's screen.
pub fn phase_keys(guided: bool, moves: &str) -> String {
    let per_pair = if guided {
        format!("{moves} Enter Enter ")
    } else {
        format!("{moves} Enter ")
    };
    format!("Enter {} Enter\n", per_pair.repeat(8))
}

/// Completes a session through the engine, as a participant would, rewarding each pair with
/// `reward(phase index, ideal reward)`; the robot's runs complete at once.
pub fn complete_session(
    protocol: &Protocol,
    id: &str,
    group: Group,
    reward: &dyn Fn(usize, f64) -> f64,
) -> Record {
    let mut teacher = |s: &rewardlab::study::Session, phase: usize, pair: usize| {
        reward(phase, s.record().phases[phase].pairs[pair].ideal_reward)
    };
    rewardlab::simulate::run_session(
        protocol,
        id,
        group,
        rewardlab::study::Assignment::Given,
        &mut teacher,
        1_000,
    )
}

/// A temporary folder, removed when dropped (also when the test fails), that reads as a path.
pub struct Temp(tempfile::TempDir);

impl Temp {
    pub fn new() -> Temp {
        Temp(
            tempfile::Builder::new()
                .prefix("rewardlab-test-")
                .tempdir()
                .unwrap(),
        )
    }
}

impl std::ops::Deref for Temp {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<Path> for Temp {
    fn as_ref(&self) -> &Path {
        self.0.path()
    }
}

impl AsRef<std::ffi::OsStr> for Temp {
    fn as_ref(&self) -> &std::ffi::OsStr {
        self.0.path().as_os_str()
    }
}

/// A child process that is killed when dropped, so that a test that fails while its child runs
/// (a session saving forever, say) leaves nothing behind eating a core.
pub struct Reaped(pub Option<std::process::Child>);

impl Reaped {
    /// The child, for `id()` and `kill()`.
    pub fn child(&mut self) -> &mut std::process::Child {
        self.0.as_mut().expect("not yet waited for")
    }

    /// Gives up the guard: the caller waits for the child itself.
    pub fn into_inner(mut self) -> std::process::Child {
        self.0.take().expect("not yet waited for")
    }
}

impl Drop for Reaped {
    fn drop(&mut self) {
        if let Some(c) = self.0.as_mut() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// Waits for `cond`, polling, for at most a minute (a busy machine is slow, not stuck).
pub fn wait_for(what: &str, mut cond: impl FnMut() -> bool) {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    while !cond() {
        assert!(
            std::time::Instant::now() < deadline,
            "timed out waiting for {what}"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// Waits for a process's end and output, killing it after a minute so that a hang fails the
/// test instead of blocking it.
pub fn wait_with_deadline(child: std::process::Child) -> std::process::Output {
    wait_at_most(child, 60)
}

/// [`wait_with_deadline`] for a process that is slow by nature (a session on the simulated
/// board, simulated instruction by instruction): a hang is `secs` without an end.
pub fn wait_at_most(mut child: std::process::Child, secs: u64) -> std::process::Output {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(secs);
    while child.try_wait().unwrap().is_none() {
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            panic!("the process did not end within {secs} s: a hang");
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    child.wait_with_output().unwrap()
}

/// Runs `rewardlab eval -` on `input` (written from another thread, so that a large input cannot
/// deadlock against a full output pipe), killed after a minute so that a hang fails the test.
pub fn eval_stdin(input: impl AsRef<[u8]>) -> std::process::Output {
    use std::io::Write as _;
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_rewardlab"))
        .args(["eval", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let input = input.as_ref().to_vec();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = wait_with_deadline(child);
    writer.join().unwrap();
    out
}

/// The number in the first `name="…"` attribute of an SVG fragment.
pub fn svg_number(fragment: &str, name: &str) -> f64 {
    let value = fragment
        .split(&format!("{name}=\""))
        .nth(1)
        .and_then(|rest| rest.split('"').next())
        .unwrap_or_else(|| panic!("no {name}=\"…\" in {fragment:.80}"));
    value
        .parse()
        .unwrap_or_else(|e| panic!("{name}=\"{value}\": {e}"))
}

/// The words of an SVG's text elements, trimmed.
pub fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let inner = &t[t.find('>')? + 1..t.find("</text>")?];
            Some(inner.trim().to_string())
        })
        .collect()
}

/// What a person does before answering a move just shown: look at it. The program takes no
/// Enter sooner than `QUICKEST_ANSWER_MS` after a move appears on a person's terminal, so a
/// test typing as a person waits that long (a pace for the keys, not a wait before a check).
#[allow(dead_code)]
pub fn look_at_the_move() {
    std::thread::sleep(std::time::Duration::from_millis(
        rewardlab::tui::QUICKEST_ANSWER_MS + 50,
    ));
}

/// The example protocol (docs/examples/with-consent.json) as JSON with its consent form's words
/// inline, so that a test may change it and write it anywhere.
#[allow(dead_code)]
pub fn example_protocol_inline() -> serde_json::Value {
    let examples = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/examples");
    let read = |name: &str| std::fs::read_to_string(format!("{examples}/{name}")).unwrap();
    let mut file: serde_json::Value = serde_json::from_str(&read("with-consent.json")).unwrap();
    file["steps"][0]["text"] = read("consent.txt").into();
    file["steps"][0]
        .as_object_mut()
        .unwrap()
        .remove("text_file");
    file
}
