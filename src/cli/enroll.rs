//! `rewardlab enroll`: participant IDs that cannot be guessed, for `run --enrolled` (README,
//! "Running the study over SSH").

use std::io::Write as _;
use std::path::PathBuf;

use anyhow::Context as _;
use clap::Args;

use super::Status;

#[derive(Debug, Args)]
pub(crate) struct EnrollArgs {
    /// How many IDs to issue.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub(crate) count: u32,
    /// What every ID starts with, before its number.
    #[arg(long, default_value = "P")]
    pub(crate) prefix: String,
    /// The file to write the IDs to (never overwritten: a list handed out must stay as it was).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: PathBuf,
}

pub(crate) fn enroll(args: &EnrollArgs) -> anyhow::Result<Status> {
    let ids =
        rewardlab::study::enrolment::issue(&args.prefix, args.count as usize, &mut rand::rng())
            .map_err(|e| {
                anyhow::anyhow!(
                    "--prefix {:?}: {e}",
                    rewardlab::text::printable(&args.prefix)
                )
            })?;
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&args.out)
        .with_context(|| {
            format!(
                "cannot create {} (an existing list is never overwritten: give a new file)",
                args.out.display()
            )
        })?;
    let mut text = format!(
        "# rewardlab participant IDs: {} issued; give each participant one, and run the study with\n# rewardlab run --enrolled {}\n",
        ids.len(),
        args.out.display()
    );
    for id in &ids {
        text += id;
        text.push('\n');
    }
    file.write_all(text.as_bytes())
        .and_then(|()| file.sync_all())
        .with_context(|| format!("cannot write {}", args.out.display()))?;
    note!(
        "rewardlab enroll: {} IDs in {} (from {} to {})",
        ids.len(),
        args.out.display(),
        ids[0],
        ids[ids.len() - 1]
    );
    Ok(Status::Done)
}
