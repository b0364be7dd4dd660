//! `rewardlab allocation repair`: the allocation log brought back into agreement with the
//! records after a restore or an edit (docs/allocation.md).

use std::path::PathBuf;

use clap::Subcommand;
use rewardlab::printable;
use rewardlab::study::Store;

use super::Status;

#[derive(Debug, Subcommand)]
pub(crate) enum AllocationCommand {
    /// Bring the allocation log back into agreement with the records: positions the records
    /// hold and the log lost are appended; a damaged log (a line cut short, edited or removed)
    /// is kept beside, byte for byte, and rebuilt from its readable lines and the records. No
    /// position any record holds is given to anyone else; two records at one position are
    /// refused, named.
    Repair {
        /// The sessions folder.
        dir: PathBuf,
    },
}

pub(crate) fn allocation(command: &AllocationCommand) -> anyhow::Result<Status> {
    match command {
        AllocationCommand::Repair { dir } => {
            let store = Store::reader(dir)?;
            let by = super::run::origin().account;
            let report = store.repair_allocation(by, rewardlab::tui::now_ms())?;
            for line in &report.said {
                outln!("{}", printable(line));
            }
            if report.changed {
                outln!(
                    "the allocation log {} now agrees with the records",
                    super::printable_path(&dir.join(rewardlab::study::ALLOCATION_LOG))
                );
            }
            Ok(Status::Done)
        }
    }
}
