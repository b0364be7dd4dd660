//! `rewardlab diagnose`: what each participant believes about the reward.

use super::Status;
use std::path::PathBuf;

use clap::Args;
use rewardlab::analysis::{diagnose_record, diagnosis_text};
use rewardlab::study::Store;

use super::{OutputFile, json_line};
use rewardlab::printable;
use rewardlab::study::read_file;

#[derive(Debug, Args)]
pub(crate) struct DiagnoseArgs {
    /// Records (files), or folders of records.
    #[arg(required = true)]
    pub(crate) records: Vec<PathBuf>,
    /// Write one JSON line per participant and phase.
    #[arg(long, value_name = "FILE")]
    pub(crate) json: Option<PathBuf>,
}

pub(crate) fn diagnose(args: &DiagnoseArgs) -> anyhow::Result<Status> {
    let json_out = args.json.as_deref().map(OutputFile::create).transpose()?;
    let mut rows = Vec::new();
    let mut bad = 0;
    // A record named twice (`d d`, `d d/P1.json`) is read once: files are known by device and
    // inode, whatever path reached them.
    let mut seen = std::collections::HashSet::new();
    for path in &args.records {
        let records = if path.is_dir() {
            Store::reader(path)?.records()
        } else {
            vec![(path.clone(), read_file(path))]
        };
        for (p, r) in records {
            use std::os::unix::fs::MetadataExt as _;
            let file = std::fs::symlink_metadata(&p).map(|m| (m.dev(), m.ino()));
            if file.is_ok_and(|f| !seen.insert(f)) {
                continue;
            }
            match r
                .map_err(|e| e.to_string())
                .and_then(|r| diagnose_record(&r).map_err(|e| format!("its protocol: {e}")))
            {
                Ok(d) => rows.extend(d),
                Err(e) => {
                    bad += 1;
                    let why = format!("left out {}: {e}", p.display());
                    note!("rewardlab diagnose: {}", printable(&why));
                }
            }
        }
    }
    out!("{}", printable(&diagnosis_text(&rows)));
    if let Some(json) = json_out {
        json.write(|file| rows.iter().try_for_each(|r| json_line(file, r)))?;
    }
    Ok(if bad > 0 && rows.is_empty() {
        Status::SomeRefused
    } else {
        Status::Done
    })
}
