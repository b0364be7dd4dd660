//! `rewardlab eval`: the learner and metrics on JSON Lines, streamed.

use super::Status;
use std::io::{self, BufReader};
use std::path::Path;

use anyhow::{Context as _, bail};
use rewardlab::eval::{LineError, RunError};
use rewardlab::math::RewardLearner;
use rewardlab::text::printable;

pub(crate) fn eval(input: &Path, learner: RewardLearner) -> anyhow::Result<Status> {
    check_stdout()?;
    let stdout = io::stdout();
    let mut out = io::BufWriter::new(stdout.lock());
    let source = input.display().to_string();
    let mut refused =
        |e: &LineError| note!("rewardlab eval: {}", printable(&format!("{source}: {e}")));
    let run = if input.as_os_str() == "-" {
        rewardlab::eval::run_with(BufReader::new(io::stdin()), &mut out, &mut refused, learner)
    } else {
        let file = rewardlab::safe_file::open_regular(input)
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

/// Standard output must be open before an hour of computation goes to it (`eval >&-` would
/// otherwise lose every result).
fn check_stdout() -> anyhow::Result<()> {
    if stdout_was_closed() {
        bail!("standard output is closed: give it a file or a pipe (`> results.jsonl`)");
    }
    Ok(())
}

/// Whether the program was started with standard output closed. Rust's runtime puts
/// `/dev/null` in place of a closed standard stream, opened read-write; a shell's `> /dev/null`
/// opens it write-only. So `/dev/null` read-write on descriptor 1 means it was closed.
#[cfg(target_os = "linux")]
fn stdout_was_closed() -> bool {
    use std::os::fd::AsFd;
    use std::os::unix::fs::MetadataExt;
    let Ok(fd) = io::stdout().as_fd().try_clone_to_owned() else {
        return true;
    };
    let (Ok(out), Ok(null)) = (
        std::fs::File::from(fd).metadata(),
        std::fs::metadata("/dev/null"),
    ) else {
        return false;
    };
    if out.rdev() != null.rdev() || out.dev() != null.dev() || out.ino() != null.ino() {
        return false;
    }
    // fdinfo's flags are octal; the access mode is the low two bits (2 = read-write).
    std::fs::read_to_string("/proc/self/fdinfo/1")
        .ok()
        .and_then(|info| {
            let flags = info.lines().find_map(|l| l.strip_prefix("flags:"))?;
            u32::from_str_radix(flags.trim(), 8).ok()
        })
        .is_some_and(|flags| flags & 3 == 2)
}

#[cfg(not(target_os = "linux"))]
fn stdout_was_closed() -> bool {
    false
}
