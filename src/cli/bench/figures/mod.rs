//! `rewardlab bench`: the speed and footprint figures quoted in docs/measured-figures.md, measured as medians
//! of repeated runs (the machine is shared and noisy: a median, never one timing or a timed test).

pub mod analysis;
pub mod core;
pub mod monitor;
pub mod running;
pub mod scale;
pub mod screen;
pub mod simulate;
pub mod stability;
pub mod tui;

use std::time::{Duration, Instant};

/// One measured figure.
#[derive(Debug, Clone)]
pub struct Figure {
    /// What was measured.
    pub name: &'static str,
    /// The median (or the measured amount, for sizes).
    pub value: Measure,
    /// How many samples.
    pub samples: usize,
    /// The goal it should meet.
    pub goal: Measure,
    /// What the same work costs at the machine's limit, and what that is: the ratio of the
    /// figure to it is what the program adds.
    pub floor: Option<(Measure, &'static str)>,
}

/// A time or an amount.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub enum Measure {
    /// A duration.
    Time(Duration),
    /// Bytes.
    Bytes(u64),
    /// A share of one core.
    Share(f64),
}

impl std::fmt::Display for Measure {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Measure::Time(d) => write!(f, "{d:.3?}"),
            Measure::Bytes(b) if *b >= 1 << 20 => write!(f, "{:.1} MiB", *b as f64 / 1048576.0),
            Measure::Bytes(b) => write!(f, "{b} B"),
            Measure::Share(s) => write!(f, "{:.2} % core", s * 100.0),
        }
    }
}

impl Figure {
    /// Whether the figure meets its goal.
    pub fn ok(&self) -> bool {
        self.value <= self.goal
    }
}

/// Runs this binary with `args` to its end, as a user runs it; how long it took (`None` if it
/// failed).
pub fn command_time<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> Option<Duration> {
    let start = Instant::now();
    let status = std::process::Command::new(std::env::current_exe().ok()?)
        .args(args)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .ok()?;
    status.success().then(|| start.elapsed())
}

/// The median of `samples` runs of the command.
pub fn command_median<S: AsRef<std::ffi::OsStr>>(samples: usize, args: &[S]) -> Option<Duration> {
    let mut times: Vec<Duration> = (0..samples).filter_map(|_| command_time(args)).collect();
    times.sort();
    times.get(times.len() / 2).copied()
}

/// This binary's start and exit alone (`--version`): the floor of every command's time.
pub fn process_alone() -> Option<Duration> {
    command_median(11, &["--version"])
}

/// Every file of a folder read whole, its bytes: what reading it costs from the page cache.
pub fn read_all(dir: &std::path::Path) -> Option<u64> {
    use std::io::Read as _;
    let mut n = 0;
    let mut buf = Vec::new();
    for e in std::fs::read_dir(dir).ok()?.flatten() {
        buf.clear();
        n += std::fs::File::open(e.path())
            .ok()?
            .read_to_end(&mut buf)
            .ok()? as u64;
    }
    Some(n)
}

/// A floor's words, made once per run of `bench`.
pub fn words(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

/// The median time of `samples` runs of `f`.
pub fn median_of(samples: usize, mut f: impl FnMut()) -> Duration {
    let mut times: Vec<Duration> = (0..samples)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .collect();
    times.sort();
    times[times.len() / 2]
}
