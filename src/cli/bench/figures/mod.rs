//! `rewardlab bench`: the speed and footprint figures quoted in docs/measured-figures.md, measured as medians
//! of repeated runs (the machine is shared and noisy: a median, never one timing or a timed test).

pub mod analysis;
pub mod core;
pub mod monitor;
pub mod running;
pub mod scale;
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
