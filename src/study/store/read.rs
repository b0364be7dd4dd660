//! Reading records: a file opened without following a link, bounded in size, parsed with the
//! path of a bad field, refused when it names another participant, and checked whole.

use std::path::{Path, PathBuf};

use super::StoreError;
use crate::folder::Folder;
use crate::safe_file::{self, MAX_RECORD_BYTES, ReadError};
use crate::study::check;
use crate::study::record::Record;

/// Reads, parses and checks a record file given by name (not necessarily `<ID>.json` of a
/// sessions folder: a copy, a backup).
pub fn read_file(path: &Path) -> Result<Record, StoreError> {
    let text = safe_file::read_text(path, MAX_RECORD_BYTES);
    parse_record(text, path, None)?.ok_or_else(|| StoreError::Unreadable {
        path: path.to_path_buf(),
        message: "there is no such file".into(),
    })
}

/// Reads, parses and checks the record `name` of `folder`, which must be participant `id`'s
/// when `id` is given; `None` when there is no such file.
pub(super) fn read_record(
    folder: &Folder,
    name: &str,
    id: Option<&str>,
) -> Result<Option<Record>, StoreError> {
    let text = folder.read_text(name, MAX_RECORD_BYTES);
    parse_record(text, &folder.join(name), id)
}

/// Parses and checks a record read from `path`.
fn parse_record(
    text: Result<String, ReadError>,
    path: &Path,
    id: Option<&str>,
) -> Result<Option<Record>, StoreError> {
    let unreadable = |message: String| StoreError::Unreadable {
        path: path.to_path_buf(),
        message,
    };
    let text = match text {
        Ok(text) => text,
        Err(e) if e.is_not_found() => return Ok(None),
        Err(e) => return Err(unreadable(e.to_string())),
    };
    // Parsed plainly first: tracking the path of every field costs a tenth of the time of
    // reading a folder, and is needed only to name the field of a record that fails.
    let record: Record = match serde_json::from_str(&text) {
        Ok(record) => record,
        Err(plain) => {
            let mut json = serde_json::Deserializer::from_str(&text);
            let tracked: Result<Record, _> = serde_path_to_error::deserialize(&mut json);
            return Err(unreadable(match tracked {
                Err(e) => format!("field `{}`: {}", e.path(), e.inner()),
                Ok(_) => plain.to_string(),
            }));
        }
    };
    if id.is_some_and(|id| record.participant != id) {
        return Err(StoreError::WrongParticipant {
            path: path.to_path_buf(),
            inside: record.participant,
        });
    }
    check::check(&record).map_err(|cause| StoreError::Invalid {
        path: path.to_path_buf(),
        cause,
    })?;
    Ok(Some(record))
}

/// The participants of a listing, their IDs in lower case: IDs equal but for case are one
/// participant, so this is what to look an ID up in.
pub fn folded_ids(files: &[RecordFile]) -> std::collections::HashSet<String> {
    files.iter().map(|f| f.id.to_ascii_lowercase()).collect()
}

/// One record file of a sessions folder, listed but not read.
#[derive(Debug, Clone)]
pub struct RecordFile {
    /// The file (for messages: it is read through the folder's handle).
    pub path: PathBuf,
    /// The participant its name says it holds.
    pub id: String,
    /// Another file of the same participant, if there is one.
    pub(super) twin: Option<PathBuf>,
    /// The folder it is in.
    pub(super) folder: Folder,
    /// Its name there.
    pub(super) name: String,
}

impl RecordFile {
    /// The protocol the record ran, read alone: the rest of the record is neither kept nor
    /// checked (choosing which protocol an analysis is of; [`RecordFile::read`] checks it all).
    /// `None` where the file cannot be read or holds no protocol.
    pub fn protocol(&self) -> Option<crate::study::protocol::ProtocolFile> {
        #[derive(serde::Deserialize)]
        struct ProtocolOnly {
            protocol: crate::study::protocol::ProtocolFile,
        }
        let text = self.folder.read_text(&self.name, MAX_RECORD_BYTES).ok()?;
        serde_json::from_str::<ProtocolOnly>(&text)
            .ok()
            .map(|r| r.protocol)
    }

    /// Reads and checks the record.
    pub fn read(&self) -> Result<Record, StoreError> {
        if let Some(other) = &self.twin {
            return Err(StoreError::Duplicate {
                id: self.id.clone(),
                path: self.path.clone(),
                other: other.clone(),
            });
        }
        read_record(&self.folder, &self.name, Some(&self.id))?.ok_or_else(|| {
            StoreError::Unreadable {
                path: self.path.clone(),
                message: "it disappeared while the folder was read".into(),
            }
        })
    }
}
