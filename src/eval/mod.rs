//! `rewardlab eval`: the core on the command line. JSON (JSON Lines, or pretty-printed objects)
//! streamed in, one JSON result per dataset out as soon as it is ready; a bad dataset is reported
//! by line and field and does not stop the rest.

mod input;
mod locate;
mod split;

use std::collections::BTreeMap;
use std::io::{self, BufRead, Write};
use std::sync::{Arc, Mutex, mpsc};

use serde::Serialize;

use crate::math::{self, Evaluation, LspiResult, RewardLearner, Termination};
pub use input::{Dataset, InputError, parse};
pub use split::{Chunk, ChunkError, Datasets};

/// The result of one dataset, as `eval` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Output {
    /// Which learner learnt it (`lspi`, or `lspi-early`).
    pub learner: RewardLearner,
    /// The learnt Q-function parameters.
    pub omega: [f64; 8],
    /// Policy evaluations performed.
    pub iterations: usize,
    /// Whether LSPI converged before its cap.
    pub converged: bool,
    /// Why it stopped: `converged`, `iteration-cap`, or `early-iterate` (`lspi-early` only).
    pub termination: Termination,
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
    /// ADE, ARMSE, ATR (learnt and ideal) and regret, written flat.
    #[serde(flatten)]
    pub scores: crate::math::Scores,
    /// How many start states the trajectories used.
    pub starts: usize,
    /// The seed the start states were drawn from (absent when they were given).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

fn rows(m: nalgebra::Matrix2<f64>) -> [[f64; 2]; 2] {
    [[m[(0, 0)], m[(0, 1)]], [m[(1, 0)], m[(1, 1)]]]
}

/// Learns from a dataset with plain LSPI and measures the result.
pub fn evaluate(data: &Dataset) -> Output {
    evaluate_with(data, RewardLearner::Lspi)
}

/// Learns from a dataset with `learner` and measures the result.
pub fn evaluate_with(data: &Dataset, learner: RewardLearner) -> Output {
    let learnt: LspiResult = learner.learn(&data.skill, &data.pairs);
    let m: Evaluation = math::evaluate(&data.skill, &data.pairs, &learnt.policy, &data.starts);
    Output {
        learner,
        omega: learnt.omega.into(),
        iterations: learnt.iterations,
        converged: learnt.converged(),
        termination: learnt.termination,
        rank: learnt.rank,
        concave: learnt.policy.concave(),
        gain: learnt.policy.gain().map(rows),
        ideal_gain: rows(math::ideal_gain(&data.skill)),
        ideal_rewards: m.ideal_rewards,
        scores: m.scores,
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

/// Why a run stopped before the end of its input.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The input could not be read.
    #[error("cannot read the input: {0}")]
    Input(io::Error),
    /// The results could not be written.
    #[error("cannot write the results: {0}")]
    Output(io::Error),
}

/// What a run did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Summary {
    /// Datasets evaluated.
    pub evaluated: usize,
    /// Datasets refused.
    pub refused: usize,
}

/// Datasets in flight per worker: enough to keep every core busy, few enough that memory stays
/// flat however long the input is.
const IN_FLIGHT_PER_WORKER: usize = 8;

/// Evaluates every dataset of `input` as it is read, the processor's cores sharing the work,
/// and writes one JSON line per good dataset to `out` in the input's order as soon as it and
/// those before it are ready; each bad dataset goes to `refused`, in the same order. Memory is
/// bounded by the datasets in flight, not by the input's length.
pub fn run<R: BufRead + Send>(
    input: R,
    out: &mut impl Write,
    refused: &mut dyn FnMut(&LineError),
) -> Result<Summary, RunError> {
    run_with(input, out, refused, RewardLearner::Lspi)
}

/// [`run`] with a chosen learner.
pub fn run_with<R: BufRead + Send>(
    input: R,
    out: &mut impl Write,
    refused: &mut dyn FnMut(&LineError),
    learner: RewardLearner,
) -> Result<Summary, RunError> {
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get());
    let (job_tx, job_rx) = mpsc::sync_channel::<(usize, Chunk)>(workers * IN_FLIGHT_PER_WORKER);
    // Owned by the workers: when they stop, the reader's next send fails and it stops too.
    let job_rx = Arc::new(Mutex::new(job_rx));
    let (result_tx, result_rx) = mpsc::channel::<(usize, Result<Vec<u8>, LineError>)>();
    std::thread::scope(|scope| {
        let reader = scope.spawn(move || -> io::Result<()> {
            for (seq, chunk) in Datasets::new(input).enumerate() {
                if job_tx.send((seq, chunk?)).is_err() {
                    break;
                }
            }
            Ok(())
        });
        for _ in 0..workers {
            let (jobs, results) = (Arc::clone(&job_rx), result_tx.clone());
            scope.spawn(move || {
                loop {
                    let job = jobs
                        .lock()
                        .map_err(|_| ())
                        .and_then(|r| r.recv().map_err(|_| ()));
                    let Ok((seq, chunk)) = job else { break };
                    if results.send((seq, one(chunk, learner))).is_err() {
                        break;
                    }
                }
            });
        }
        drop((job_rx, result_tx));
        let written = write_in_order(&result_rx, out, refused);
        // On a failed write, stop the workers (their sends fail) and so the reader.
        drop(result_rx);
        let read = reader.join().expect("the input reader panicked");
        let summary = written.map_err(RunError::Output)?;
        read.map_err(RunError::Input)?;
        Ok(summary)
    })
}

/// Writes results as they come, in sequence order, flushing whenever no result is waiting.
fn write_in_order(
    results: &mpsc::Receiver<(usize, Result<Vec<u8>, LineError>)>,
    out: &mut impl Write,
    refused: &mut dyn FnMut(&LineError),
) -> io::Result<Summary> {
    let mut summary = Summary::default();
    let mut waiting = BTreeMap::new();
    let mut next = 0;
    while let Ok((seq, result)) = results.recv() {
        waiting.insert(seq, result);
        while let Some(result) = waiting.remove(&next) {
            next += 1;
            match result {
                Ok(json) => {
                    out.write_all(&json)?;
                    summary.evaluated += 1;
                }
                Err(e) => {
                    refused(&e);
                    summary.refused += 1;
                }
            }
        }
        if waiting.is_empty() {
            out.flush()?;
        }
    }
    out.flush()?;
    Ok(summary)
}

/// One dataset: its JSON line, or the error located in the input.
fn one(chunk: Chunk, learner: RewardLearner) -> Result<Vec<u8>, LineError> {
    let text = chunk.text.map_err(|e| LineError {
        line: chunk.line,
        column: None,
        error: InputError {
            field: None,
            message: e.to_string(),
            position: None,
        },
    })?;
    let located = |error: InputError| {
        let (within, column) = match (&error.position, &error.field) {
            (Some((within, column)), _) => (*within, Some(*column)),
            (None, Some(field)) => (locate::line_of(&text, field).unwrap_or(1), None),
            (None, None) => (1, None),
        };
        LineError {
            line: chunk.line + within - 1,
            column,
            error,
        }
    };
    let data = parse(&text).map_err(located)?;
    let result = evaluate_with(&data, learner);
    if let Some(name) = result.first_non_finite() {
        return Err(located(InputError {
            field: None,
            message: format!(
                "the result cannot be computed: `{name}` is not a finite number (are the rewards or the skill's parameters extreme?)"
            ),
            position: None,
        }));
    }
    let mut json = serde_json::to_vec(&result).expect("results serialise");
    json.push(b'\n');
    Ok(json)
}

impl Output {
    /// The first number of the result that is NaN or infinite (JSON would print it as `null`).
    fn first_non_finite(&self) -> Option<&'static str> {
        let scalars = [
            ("ade", self.scores.ade),
            ("armse", self.scores.armse),
            ("atr", self.scores.atr),
            ("atr_ideal", self.scores.atr_ideal),
            ("regret", self.scores.regret),
        ];
        let arrays: [(&'static str, Vec<f64>); 4] = [
            ("omega", self.omega.to_vec()),
            (
                "gain",
                self.gain.iter().flatten().flatten().copied().collect(),
            ),
            (
                "ideal_gain",
                self.ideal_gain.iter().flatten().copied().collect(),
            ),
            ("ideal_rewards", self.ideal_rewards.clone()),
        ];
        scalars
            .iter()
            .find(|(_, v)| !v.is_finite())
            .map(|(n, _)| *n)
            .or_else(|| {
                arrays
                    .iter()
                    .find(|(_, v)| v.iter().any(|x| !x.is_finite()))
                    .map(|(n, _)| *n)
            })
    }
}
