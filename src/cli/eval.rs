//! `rewardlab eval`: the learner and metrics on JSON Lines.

use std::io::{self, Read, Write};
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context as _;

pub(crate) fn eval(input: &Path) -> anyhow::Result<ExitCode> {
    let text = if input.as_os_str() == "-" {
        let mut s = String::new();
        io::stdin()
            .read_to_string(&mut s)
            .context("could not read standard input (is it UTF-8 JSON?)")?;
        s
    } else {
        rewardlab::safe_file::read_text(input, rewardlab::safe_file::MAX_EVAL_BYTES)
            .with_context(|| format!("could not read {}", input.display()))?
    };
    let stdout = io::stdout();
    let mut out = io::BufWriter::new(stdout.lock());
    let errors = rewardlab::eval::run(&text, &mut out)?;
    out.flush()?;
    for e in &errors {
        let line = format!("{}: {e}", input.display());
        eprintln!("rewardlab eval: {}", rewardlab::text::printable(&line));
    }
    Ok(if errors.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}
