//! `rewardlab eval`: the core on the command line. JSON (one object, or JSON Lines) in, one JSON
//! result per dataset out; a bad dataset is reported by line and field and does not stop the rest.

pub mod input;

use std::io::{self, Write};

use serde::Serialize;

use crate::teach::{self, Evaluation, LspiResult};
pub use input::{Dataset, InputError, parse};

/// The result of one dataset, as `eval` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Output {
    /// The learnt Q-function parameters.
    pub omega: [f64; 8],
    /// Policy evaluations performed.
    pub iterations: usize,
    /// Whether LSPI converged before its cap.
    pub converged: bool,
    /// Rank of the last LSTDQ matrix.
    pub rank: usize,
    /// Whether the learnt Q has a maximum in the action on both axes.
    pub concave: bool,
    /// The learnt gain, rows, when concave.
    pub gain: Option<[[f64; 2]; 2]>,
    /// The ideal (LQR) gain, rows.
    pub ideal_gain: [[f64; 2]; 2],
    /// The ideal reward of each pair.
    pub ideal_rewards: Vec<f64>,
    /// Absolute demonstration error.
    pub ade: f64,
    /// Average RMS error of the learnt trajectories against the ideal ones.
    pub armse: f64,
    /// Average total (ideal) reward of the learnt policy.
    pub atr: f64,
    /// The same for the ideal policy.
    pub atr_ideal: f64,
    /// `atr_ideal − atr`.
    pub regret: f64,
    /// How many start states the trajectories used.
    pub starts: usize,
    /// The seed the start states were drawn from (absent when they were given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

fn rows(m: nalgebra::Matrix2<f64>) -> [[f64; 2]; 2] {
    [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]
}

/// Learns from a dataset and measures the result.
pub fn evaluate(data: &Dataset) -> Output {
    let learnt: LspiResult = teach::learn(&data.skill, &data.pairs);
    let m: Evaluation = teach::evaluate(&data.skill, &data.pairs, &learnt.policy, &data.starts);
    Output {
        omega: learnt.omega.into(),
        iterations: learnt.iterations,
        converged: learnt.converged,
        rank: learnt.rank,
        concave: learnt.policy.concave(),
        gain: learnt.policy.gain().map(rows),
        ideal_gain: rows(teach::ideal_gain(&data.skill)),
        ideal_rewards: m.ideal_rewards,
        ade: m.ade,
        armse: m.armse,
        atr: m.atr,
        atr_ideal: m.atr_ideal,
        regret: m.regret,
        starts: data.starts.len(),
        seed: data.seed,
    }
}

/// A bad dataset: the line of the input where the fault is, and what was wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}{}: {error}", column.map(|c| format!(", column {c}")).unwrap_or_default())]
pub struct LineError {
    /// 1-based line number in the input.
    pub line: usize,
    /// 1-based column, for syntax and type errors.
    pub column: Option<usize>,
    /// What was wrong.
    pub error: InputError,
}

/// The datasets of an input text: the whole text when it is one JSON value (possibly spread
/// over several lines), otherwise one per non-blank line. Each comes with its first line number.
pub fn datasets(text: &str) -> Vec<(usize, &str)> {
    let trimmed = text.trim();
    let single = serde_json::from_str::<serde::de::IgnoredAny>(trimmed).is_ok();
    if single && trimmed.contains('\n') {
        let first = text.lines().position(|l| !l.trim().is_empty()).unwrap_or(0);
        return vec![(first + 1, trimmed)];
    }
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(n, l)| (n + 1, l))
        .collect()
}

/// Evaluates every dataset of `text`, writing one JSON line per good one to `out` and
/// returning the errors of the bad ones, in order. The datasets are shared among the
/// processor's cores; the output keeps the input's order.
pub fn run(text: &str, out: &mut impl Write) -> io::Result<Vec<LineError>> {
    let sets = datasets(text);
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = sets.len().div_ceil(workers).max(1);
    let results: Vec<Vec<Result<Vec<u8>, LineError>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = sets
            .chunks(chunk)
            .map(|part| scope.spawn(move || part.iter().map(|&(l, t)| one(l, t)).collect()))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("an evaluation thread panicked"))
            .collect()
    });
    let mut errors = Vec::new();
    for result in results.into_iter().flatten() {
        match result {
            Ok(json) => out.write_all(&json)?,
            Err(e) => errors.push(e),
        }
    }
    Ok(errors)
}

/// One dataset: its JSON line, or the error located in the input.
fn one(line: usize, chunk: &str) -> Result<Vec<u8>, LineError> {
    match parse(chunk) {
        Ok(data) => {
            let mut json = serde_json::to_vec(&evaluate(&data)).expect("results serialise");
            json.push(b'\n');
            Ok(json)
        }
        Err(error) => {
            let (line, column) = match error.position {
                Some((within, column)) => (line + within - 1, Some(column)),
                None => (line, None),
            };
            Err(LineError {
                line,
                column,
                error,
            })
        }
    }
}
