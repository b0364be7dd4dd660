//! `rewardlab eval`: the learner and metrics on JSON Lines, streamed.

use super::Status;
use std::io::{self, BufReader};
use std::path::Path;

use anyhow::{Context as _, bail};
use rewardlab::eval::{LineError, RunError};
use rewardlab::math::RewardLearner;
use rewardlab::printable;

pub(crate) fn eval(input: &Path, learner: RewardLearner) -> anyhow::Result<Status> {
    let stdout = io::stdout();
    let mut out = io::BufWriter::new(stdout.lock());
    let source = input.display().to_string();
    let mut refused =
        |e: &LineError| note!("rewardlab eval: {}", printable(&format!("{source}: {e}")));
    let run = if input.as_os_str() == "-" {
        rewardlab::eval::run_with(BufReader::new(io::stdin()), &mut out, &mut refused, learner)
    } else {
        let file = rewardlab::open_regular(input)
            .with_context(|| format!("could not read {}", input.display()))?;
        rewardlab::eval::run_with(BufReader::new(file), &mut out, &mut refused, learner)
    };
    let summary = match run {
        Ok(s) => s,
        Err(RunError::Output(e)) => bail!("cannot write the results to standard output: {e}"),
        Err(RunError::Input(e)) => bail!("cannot read {source}: {e}"),
    };
    Ok(if summary.refused > 0 {
        Status::SomeRefused
    } else {
        Status::Done
    })
}
