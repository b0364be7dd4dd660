//! The sites of an analysis: the folders read, how their records are read, and the checks that
//! refuse pooling them (one participant in two sites, two versions of one protocol).

use std::path::{Path, PathBuf};

use super::{Cohort, Exclusion};
use crate::math::RewardLearner;
use crate::study::protocol::{Protocol, ProtocolFile};

/// A sessions folder of the analysis, and the name its records carry.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Site {
    /// The name (the folder's own name unless given).
    pub name: String,
    /// The folder.
    pub dir: PathBuf,
}

impl Site {
    /// The site of a folder, named by the folder's last component.
    pub fn of_dir(dir: &Path) -> Site {
        let name = dir.file_name().map_or_else(
            || dir.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        Site {
            name,
            dir: dir.to_path_buf(),
        }
    }
}

/// How records are read into a cohort.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoadOptions {
    /// The reward learner the phases are recomputed with.
    pub learner: RewardLearner,
    /// Count pilots' records as participants.
    pub include_pilots: bool,
    /// Keep what only the figures, the beliefs and `analyze --csv` need (each participant's
    /// paths, the teacher model fitted per phase, the pairs as shown and answered): without
    /// them a participant's measures are a few numbers, so a caller that needs only the table
    /// (`export`) holds little per participant.
    pub figures: bool,
}

/// The folder given to read records from is not a folder (or is a link to one).
#[derive(Debug, thiserror::Error)]
#[error("{} cannot be read as a folder of session records: {}; give the sessions folder itself (by default ./sessions)", .path.display(), .cause.fact())]
pub struct NotAFolder {
    /// The path given.
    pub path: PathBuf,
    /// Why it cannot be read.
    pub cause: crate::safe_file::ReadError,
}

/// Why the records of several sites cannot be analysed together.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// A folder cannot be read.
    #[error(transparent)]
    NotAFolder(#[from] NotAFolder),
    /// An export's file cannot be written.
    #[error(transparent)]
    Write(#[from] crate::analysis::WriteError),
    /// One participant ID in two sites.
    #[error(
        "participant {id} has a record in two sites, {} and {}; one participant is one record: move one out, or rename it if they are two people",
        .first.display(), .second.display()
    )]
    SameParticipant {
        /// The ID (escaped).
        id: String,
        /// One file.
        first: PathBuf,
        /// The other.
        second: PathBuf,
    },
    /// Two sites ran different versions of one protocol.
    #[error(
        "the sites ran different versions of protocol `{protocol}`: `{field}` differs between the protocol given and {}; analyse each version apart (--protocol with the file it ran)",
        .file.display()
    )]
    SiteProtocols {
        /// The protocol's name (escaped).
        protocol: String,
        /// The first field that differs.
        field: String,
        /// A record of the other version.
        file: PathBuf,
    },
}

/// One ID (in any case) in two sites' folders.
pub(super) fn same_participant(
    files: &[(String, crate::study::RecordFile)],
) -> Result<(), LoadError> {
    let mut seen: std::collections::HashMap<String, (&str, &Path)> = Default::default();
    for (site, f) in files {
        let id = f.id.to_ascii_lowercase();
        match seen.get(&id) {
            Some((other, path)) if *other != site.as_str() => {
                return Err(LoadError::SameParticipant {
                    id: crate::text::printable(&f.id).into_owned(),
                    first: path.to_path_buf(),
                    second: f.path.clone(),
                });
            }
            Some(_) => {}
            None => {
                seen.insert(id, (site, &f.path));
            }
        }
    }
    Ok(())
}

/// A record left out for running another version of the analysed protocol (same name).
pub(super) fn other_version(cohort: &Cohort, protocol: &Protocol) -> Result<(), LoadError> {
    for (path, why) in &cohort.excluded {
        if let Exclusion::OtherProtocol {
            theirs,
            field: Some(field),
            ..
        } = why
            && *theirs == protocol.file.name
        {
            return Err(LoadError::SiteProtocols {
                protocol: crate::text::printable(theirs).into_owned(),
                field: field.clone(),
                file: path.clone(),
            });
        }
    }
    Ok(())
}

/// The first field, as a path (`slider.max`, `phases[2].pairs`), where two protocols differ.
pub fn first_difference(a: &ProtocolFile, b: &ProtocolFile) -> Option<String> {
    fn walk(a: &serde_json::Value, b: &serde_json::Value, path: String) -> Option<String> {
        use serde_json::Value;
        match (a, b) {
            (Value::Object(x), Value::Object(y)) => {
                let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
                keys.into_iter().find_map(|k| {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    match (x.get(k), y.get(k)) {
                        (Some(u), Some(v)) => walk(u, v, p),
                        _ => Some(p),
                    }
                })
            }
            (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
                .iter()
                .zip(y)
                .enumerate()
                .find_map(|(i, (u, v))| walk(u, v, format!("{path}[{i}]"))),
            _ if a == b => None,
            _ => Some(if path.is_empty() {
                "(the whole file)".into()
            } else {
                path
            }),
        }
    }
    let value = |f: &ProtocolFile| serde_json::to_value(f).unwrap_or_default();
    walk(&value(a), &value(b), String::new())
}
