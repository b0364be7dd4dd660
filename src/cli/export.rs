//! `rewardlab export`: the records of one or more sites as tidy CSV tables with their codebook,
//! a Frictionless Data Package (docs/export.md).

use super::Status;
use std::path::PathBuf;

use clap::Args;
use rewardlab::analysis::{LoadOptions, Site, export as write_export, load_cohorts};
use rewardlab::math::RewardLearner;
use rewardlab::printable;

#[derive(Debug, Args)]
pub(crate) struct ExportArgs {
    /// The folders of session records, a site each (default: sessions).
    pub(crate) dirs: Vec<PathBuf>,
    /// A folder of session records, as `run --sessions` names it (may be repeated).
    #[arg(long = "sessions", value_name = "DIR")]
    pub(crate) sessions: Vec<PathBuf>,
    /// A site with a name of its own: NAME=DIR (may be repeated).
    #[arg(long = "site", value_name = "NAME=DIR", value_parser = super::analyze::parse_site)]
    pub(crate) sites: Vec<Site>,
    /// The folder to write the tables and datapackage.json into (created if needed).
    #[arg(long, value_name = "FOLDER")]
    pub(crate) out: PathBuf,
    /// The protocol whose analysis fills the tests table: by default the one the records ran
    /// (their own copy); where they ran several, the name of one, or a built-in name or a file.
    #[arg(long, value_name = "NAME|FILE")]
    pub(crate) protocol: Option<String>,
    /// Count pilots' records in the tests table (every record is in the other tables, flagged).
    #[arg(long)]
    pub(crate) include_pilots: bool,
}

pub(crate) fn export(args: &ExportArgs) -> anyhow::Result<Status> {
    let sites = super::analyze::sites(&args.dirs, &args.sessions, &args.sites)?;
    let protocol = super::analyze::analysed_protocol(
        args.protocol.as_deref(),
        &sites,
        "export",
        super::analyze::Several::Largest,
    )?;
    let options = LoadOptions {
        learner: RewardLearner::Lspi,
        include_pilots: args.include_pilots,
        // The tests table needs the participants' measures only, not their paths.
        figures: false,
    };
    let cohort = load_cohorts(&sites, &[&protocol], options)?.remove(0);
    let done = write_export(
        &sites,
        &cohort,
        &protocol,
        &args.out,
        rewardlab::tui::now_ms(),
    )?;
    for (path, why) in &done.refused {
        note!(
            "rewardlab export: left out {}: {}",
            printable(&path.display().to_string()),
            printable(why)
        );
    }
    let rows: Vec<String> = done.rows.iter().map(|(t, n)| format!("{t} {n}")).collect();
    note!(
        "rewardlab export: {} tables in {} (rows: {}); datapackage.json describes them",
        done.rows.len(),
        args.out.display(),
        rows.join(", ")
    );
    Ok(if done.refused.is_empty() {
        Status::Done
    } else {
        Status::SomeRefused
    })
}
