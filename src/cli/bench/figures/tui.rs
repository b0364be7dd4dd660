//! Benchmarks of the participant's screen: redraw after a slider step and the bytes it sends,
//! the first frame, peak memory over a whole session, and what an idle screen costs.

use std::io::{self, Write};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use ratatui::backend::{CrosstermBackend, TestBackend};
use ratatui::crossterm::event::Event;
use ratatui::layout::Rect;
use ratatui::{Terminal, TerminalOptions, Viewport};

use super::{Figure, Measure, median_of};
use rewardlab::robot::SimRobot;
use rewardlab::study::Assignment;
use rewardlab::study::{Group, Protocol, Session, Store};
use rewardlab::tui::Command;
use rewardlab::tui::Theme;
use rewardlab::tui::{self as app, Context, Events, RunOptions, ScriptEvents};
use rewardlab::tui::{Model, Screen, update};

/// Counts the bytes a backend sends to the terminal.
#[derive(Debug, Clone, Default)]
struct Counting(Arc<AtomicU64>);

impl Write for Counting {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0.fetch_add(buf.len() as u64, Ordering::Relaxed);
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

fn terminal(counter: &Counting) -> Terminal<CrosstermBackend<Counting>> {
    let options = TerminalOptions {
        viewport: Viewport::Fixed(Rect::new(0, 0, 80, 24)),
    };
    Terminal::with_options(CrosstermBackend::new(counter.clone()), options).expect("no tty needed")
}

/// The benches draw in colour, the costlier theme.
const COLOUR: Theme = Theme {
    color: true,
    ascii: false,
};

/// A model showing the first pair of P1.
fn rating_model() -> Model {
    let session = Session::new(
        Protocol::default_protocol(),
        "BENCH",
        Group::Target,
        Assignment::Given,
        "sim",
        0,
    );
    let mut m = Model::new(Screen::Session(Box::new(session)), true);
    update(&mut m, Command::Confirm, 0);
    update(&mut m, Command::Confirm, 0);
    m
}

fn temp_sessions(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("rewardlab-bench-{name}-{}", std::process::id()))
}

/// Peak resident memory of this process so far, from /proc (Linux).
fn peak_rss() -> Option<u64> {
    peak_rss_of("self")
}

/// Peak resident memory of a process so far (`self` or a pid), from /proc (Linux).
pub(super) fn peak_rss_of(pid: &str) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// CPU time of this process so far, from /proc (Linux; 10 ms resolution).
fn cpu_time() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let after = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = after.split_whitespace().collect();
    let ticks: u64 = fields.get(11)?.parse::<u64>().ok()? + fields.get(12)?.parse::<u64>().ok()?;
    Some(Duration::from_millis(ticks * 10))
}

fn context(dir: &std::path::Path) -> Context {
    let options = RunOptions {
        group: Some(Group::Target),
        headless: true,
        ..RunOptions::new(Protocol::default_protocol())
    };
    Context::new(
        Store::open(dir).expect("a temporary folder"),
        options,
        Box::new(SimRobot),
        Arc::new(AtomicBool::new(false)),
    )
}

/// Peak memory after a whole headless session. Run it first: the peak is the process's.
pub fn memory_figure() -> Option<Figure> {
    let dir = temp_sessions("rss");
    let mut ctx = context(&dir);
    let mut keys = String::from("Enter ");
    for phase in 0..9 {
        let per = if (2..=6).contains(&phase) {
            "Left Enter Enter "
        } else {
            "Left Enter "
        };
        keys += &format!("Enter {} Enter ", per.repeat(8));
    }
    let events = rewardlab::tui::parse_keys(&keys).expect("valid keys");
    let mut model = Model::new(
        Screen::IdEntry {
            text: String::new(),
            error: None,
        },
        true,
    );
    app::open_given(&mut ctx, "RSS", &mut model).ok()?;
    let mut terminal = Terminal::new(TestBackend::new(80, 24)).ok()?;
    app::run(
        &mut terminal,
        &mut ScriptEvents::new(events),
        &mut ctx,
        &mut model,
    )
    .ok()?;
    let _ = std::fs::remove_dir_all(&dir);
    Some(Figure {
        name: "peak resident memory, whole headless session P1–P9 (in process: `app::run`)",
        value: Measure::Bytes(peak_rss()?),
        samples: 1,
        goal: Measure::Bytes(15 << 20),
        floor: None,
    })
}

/// Redraw time and bytes sent for one slider step, the first frame, and an idle screen.
pub fn tui_figures() -> Vec<Figure> {
    let mut figures = slider_step();
    figures.extend(other_themes());
    figures.push(first_frame());
    figures.extend(process_start());
    figures.extend(idle());
    figures
}

/// One slider step in colour: its redraw, beside ratatui's cheapest diff, and the bytes sent.
fn slider_step() -> Vec<Figure> {
    let mut figures = Vec::new();
    let counter = Counting::default();
    let mut term = terminal(&counter);
    let mut m = rating_model();
    app::draw(&mut term, &m, COLOUR).expect("draw");
    let mut bytes = Vec::new();
    let mut step = 0;
    let redraw = median_of(2001, || {
        // Sweep the whole scale and back, so that bar cells change as well as the value.
        let dir = if (step / 100) % 2 == 0 { -1 } else { 1 };
        step += 1;
        let before = counter.0.load(Ordering::Relaxed);
        update(&mut m, Command::SlideFine(dir), 0);
        app::draw(&mut term, &m, COLOUR).expect("draw");
        bytes.push(counter.0.load(Ordering::Relaxed) - before);
    });
    bytes.sort();
    // The cheapest redraw there is: ratatui's diff of two 80×24 buffers one cell apart.
    let area = ratatui::layout::Rect::new(0, 0, 80, 24);
    let (a, mut b) = (
        ratatui::buffer::Buffer::empty(area),
        ratatui::buffer::Buffer::empty(area),
    );
    b[(40, 12)].set_symbol("x");
    let diff = median_of(2001, || {
        std::hint::black_box(a.diff(std::hint::black_box(&b)));
    });
    figures.push(Figure {
        name: "redraw after one slider step, 80×24 (in process: update + diff + write)",
        value: Measure::Time(redraw),
        samples: 2001,
        goal: Measure::Time(Duration::from_millis(1)),
        floor: Some((
            Measure::Time(diff),
            "ratatui's diff of two 80×24 buffers one cell apart",
        )),
    });
    figures.push(Figure {
        name: "bytes sent to the terminal for one slider step, worst of 2001",
        value: Measure::Bytes(*bytes.last().unwrap_or(&0)),
        samples: 2001,
        goal: Measure::Bytes(300),
        floor: None,
    });
    figures.push(Figure {
        name: "bytes sent to the terminal for one slider step, median",
        value: Measure::Bytes(bytes[bytes.len() / 2]),
        samples: 2001,
        goal: Measure::Bytes(300),
        floor: None,
    });
    figures
}

/// Without colour, and in ASCII, the workspace's layers are drawn again to find their cells
/// (the grid dimmed, the marks bold; each kind of mark its own character).
fn other_themes() -> Vec<Figure> {
    let counter = Counting::default();
    let mut figures = Vec::new();
    for (theme, name) in [
        (
            Theme {
                color: false,
                ascii: false,
            },
            "redraw after one slider step, 80×24, monochrome",
        ),
        (
            Theme {
                color: false,
                ascii: true,
            },
            "redraw after one slider step, 80×24, ASCII",
        ),
    ] {
        let mut term = terminal(&counter);
        let mut m = rating_model();
        app::draw(&mut term, &m, theme).expect("draw");
        let mut step = 0;
        let redraw = median_of(501, || {
            let dir = if (step / 100) % 2 == 0 { -1 } else { 1 };
            step += 1;
            update(&mut m, Command::SlideFine(dir), 0);
            app::draw(&mut term, &m, theme).expect("draw");
        });
        figures.push(Figure {
            name,
            value: Measure::Time(redraw),
            samples: 501,
            goal: Measure::Time(Duration::from_millis(1)),
            floor: None,
        });
    }
    figures
}

/// The first frame, in process, beside a blank frame.
fn first_frame() -> Figure {
    let first = median_of(51, || {
        let counter = Counting::default();
        let mut term = terminal(&counter);
        let m = rating_model();
        app::draw(&mut term, &m, COLOUR).expect("draw");
    });
    let blank = median_of(51, || {
        let counter = Counting::default();
        let mut term = terminal(&counter);
        term.draw(|_| {}).expect("draw");
    });
    Figure {
        name: "first frame: protocol built, session made, full 80×24 frame drawn (in process)",
        value: Measure::Time(first),
        samples: 51,
        goal: Measure::Time(Duration::from_millis(50)),
        floor: Some((Measure::Time(blank), "a blank 80×24 frame drawn")),
    }
}

/// The program started as a process: to its first frame and out again (headless, empty script).
fn process_start() -> Option<Figure> {
    let exe = std::env::current_exe().ok()?;
    let dir = temp_sessions("start");
    std::fs::create_dir_all(&dir).ok()?;
    let keys = dir.join("empty.keys");
    std::fs::write(&keys, "").ok()?;
    let mut n = 0;
    let time = median_of(21, || {
        n += 1;
        let status = std::process::Command::new(&exe)
            .args(["run", "--headless", "--allow-partial", "--group", "target"])
            .arg("--participant")
            .arg(format!("S{n}"))
            .arg("--keys")
            .arg(&keys)
            .arg("--sessions")
            .arg(&dir)
            .stderr(std::process::Stdio::null())
            .status();
        assert!(status.is_ok_and(|s| s.success()), "the headless run works");
    });
    let _ = std::fs::remove_dir_all(&dir);
    let alone = super::process_alone()?;
    Some(Figure {
        name: "`run --headless` start → first frame → exit (includes the record's first fsync)",
        value: Measure::Time(time),
        samples: 21,
        goal: Measure::Time(Duration::from_millis(50)),
        floor: Some((Measure::Time(alone), "the process alone (`--version`)")),
    })
}

/// Events that never come: the loop waits as it would for an idle participant.
struct Idle {
    until: Instant,
    counter: Counting,
    /// Bytes sent when the loop first asked for an event (after its entry frame).
    at_first_wait: Option<u64>,
}

impl Events for Idle {
    fn next(&mut self, timeout: Duration) -> io::Result<Option<Event>> {
        self.at_first_wait
            .get_or_insert(self.counter.0.load(Ordering::Relaxed));
        std::thread::sleep(timeout.min(self.until.saturating_duration_since(Instant::now())));
        Ok(None)
    }
    fn exhausted(&self) -> bool {
        Instant::now() >= self.until
    }
}

/// Two seconds of a participant looking at the screen: bytes sent and CPU used after the first
/// frame.
fn idle() -> Vec<Figure> {
    let dir = temp_sessions("idle");
    let mut ctx = context(&dir);
    let counter = Counting::default();
    let mut term = terminal(&counter);
    let mut m = rating_model();
    let cpu0 = cpu_time();
    let mut events = Idle {
        until: Instant::now() + Duration::from_secs(2),
        counter: counter.clone(),
        at_first_wait: None,
    };
    let _ = app::run(&mut term, &mut events, &mut ctx, &mut m);
    let _ = std::fs::remove_dir_all(&dir);
    // The loop draws once on entry; what counts is what it sends while waiting after that.
    let waiting = counter.0.load(Ordering::Relaxed) - events.at_first_wait.unwrap_or(0);
    let mut out = vec![Figure {
        name: "bytes sent while idle for 2 s (in process: `app::run`, events that never come)",
        value: Measure::Bytes(waiting),
        samples: 1,
        goal: Measure::Bytes(0),
        floor: Some((Measure::Bytes(0), "nothing changes")),
    }];
    if let (Some(a), Some(b)) = (cpu0, cpu_time()) {
        out.push(Figure {
            name: "CPU time used while idle for 2 s (in process; 10 ms resolution)",
            value: Measure::Time(b - a),
            samples: 1,
            goal: Measure::Time(Duration::from_millis(20)),
            floor: Some((Measure::Time(Duration::ZERO), "nothing changes")),
        });
    }
    out
}
