//! `rewardlab enroll`: participant IDs that cannot be guessed, for `run --enrolled`
//! (docs/ssh.md).

use std::path::PathBuf;

use clap::Args;
use std::io::Write as _;

use rewardlab::ReadError;
use rewardlab::{Existing, output_place, temporary_name};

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
    let ids = rewardlab::study::issue_ids(&args.prefix, args.count as usize, &mut rand::rng())
        .map_err(|e| anyhow::anyhow!("--prefix {}: {e}", rewardlab::quoted(&args.prefix)))?;
    let text = rewardlab::study::enrolment_list(&ids);
    // Written whole, owner-only (the IDs are the participants' credentials on a shared account),
    // and renamed into place only if nothing has the name: a full disk leaves no partial list,
    // and a list handed out is never overwritten.
    let cannot = |e: ReadError| {
        let why = match e {
            ReadError::Exists => "an existing list is never overwritten: give a new file".into(),
            ReadError::Io(e) if e.kind() == std::io::ErrorKind::NotFound => {
                "its folder does not exist: create it first, or give another path".into()
            }
            e => e.to_string(),
        };
        anyhow::anyhow!("cannot create {}: {why}", super::printable_path(&args.out))
    };
    let (folder, name) = output_place(&args.out).map_err(cannot)?;
    let mut list = folder
        .begin(&name, &temporary_name(&name), Existing::Keep)
        .map_err(cannot)?;
    list.owner_only()
        .and_then(|()| list.file().write_all(text.as_bytes()))
        .map_err(|e| cannot(ReadError::Io(e)))?;
    list.commit().map_err(cannot)?;
    note!(
        "rewardlab enroll: {} IDs in {} (from {} to {})",
        ids.len(),
        args.out.display(),
        ids[0],
        ids[ids.len() - 1]
    );
    Ok(Status::Done)
}
