//! Loading `--protocol`: a built-in protocol by name, or a protocol file, read safely and
//! validated, with what went wrong said in terms of the name given.

use super::{BUILT_IN, Protocol, ProtocolError};

/// Why `--protocol` could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// A built-in protocol failed its own check (a defect of the program).
    #[error("built-in protocol {name}: {cause}")]
    BuiltIn {
        /// Its name.
        name: &'static str,
        /// What is wrong.
        cause: ProtocolError,
    },
    /// Neither a built-in name nor a readable file.
    #[error("cannot read protocol file {path}: {cause} (built-in protocols: {built_in})")]
    Unreadable {
        /// The name given.
        path: String,
        /// Why it cannot be read.
        cause: crate::safe_file::ReadError,
        /// The built-in names, for the person who meant one of them.
        built_in: String,
    },
    /// The file is not a valid protocol.
    #[error("protocol file {path}: {cause}")]
    Invalid {
        /// The name given.
        path: String,
        /// What is wrong, and where.
        cause: ProtocolError,
    },
}

/// Why a file named beside the protocol cannot be read.
#[derive(Debug, thiserror::Error)]
enum BesideError {
    /// Not a plain file name.
    #[error(
        "{} is not a file name beside the protocol: use letters, digits, '-', '_' and '.' only (no folders)",
        crate::text::quoted(.0)
    )]
    NotPlain(String),
    /// It cannot be read.
    #[error("cannot read {}: {cause}", crate::text::quoted(.name))]
    Unreadable {
        /// The name.
        name: String,
        /// Why.
        cause: crate::safe_file::ReadError,
    },
    /// The words file is not a JSON object of words.
    #[error("{} is not a JSON object of words: {cause}", crate::text::quoted(.name))]
    NotWords {
        /// The name.
        name: String,
        /// The JSON reader's words.
        cause: serde_json::Error,
    },
}

/// The words of a step's `text_file`: a plain file name in the protocol's own folder (no path,
/// no link), read whole as UTF-8, at most four bytes per character of the longest text.
fn read_beside(folder: &std::path::Path, name: &str) -> Result<String, BesideError> {
    let plain = !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
    if !plain {
        return Err(BesideError::NotPlain(name.to_string()));
    }
    let limit = 4 * super::steps::MAX_STEP_TEXT as u64;
    crate::safe_file::read_text(&folder.join(name), limit).map_err(|cause| {
        BesideError::Unreadable {
            name: name.to_string(),
            cause,
        }
    })
}

impl Protocol {
    /// The built-in protocols' names.
    pub const BUILT_IN_NAMES: [&str; 3] = [BUILT_IN[0].0, BUILT_IN[1].0, BUILT_IN[2].0];

    /// A built-in protocol's file, as it is compiled in.
    pub fn built_in_text(name: &str) -> Option<&'static str> {
        BUILT_IN
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, text)| *text)
    }

    /// Loads a built-in protocol by name, or else a protocol file.
    pub fn load(name_or_path: &str) -> Result<Protocol, LoadError> {
        if let Some((name, text)) = BUILT_IN.iter().find(|(n, _)| *n == name_or_path) {
            return Protocol::parse(text).map_err(|cause| LoadError::BuiltIn { name, cause });
        }
        let path = std::path::Path::new(name_or_path);
        let text = crate::safe_file::read_text(path, crate::safe_file::MAX_INPUT_BYTES).map_err(
            |cause| LoadError::Unreadable {
                path: name_or_path.to_string(),
                cause,
                built_in: BUILT_IN
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            },
        )?;
        let invalid = |cause| LoadError::Invalid {
            path: name_or_path.to_string(),
            cause,
        };
        let mut file = super::parse_file(&text).map_err(invalid)?;
        let folder = path.parent().unwrap_or(std::path::Path::new("."));
        for (j, step) in file.steps.iter_mut().enumerate() {
            let Some(name) = step.text_file.as_ref() else {
                continue;
            };
            let at = format!("steps[{j}].text_file");
            // A file as written gives a step's words one way: both would leave one unread.
            if !step.text.is_empty() {
                return Err(invalid(super::bad(
                    at,
                    format!(
                        "given beside `text`: give the step's words in `text` or in the file {}, not both",
                        crate::text::quoted(name)
                    ),
                )));
            }
            let words =
                read_beside(folder, name).map_err(|e| invalid(super::bad(&at, e.to_string())))?;
            if words.trim().is_empty() {
                return Err(invalid(super::bad(
                    at,
                    format!(
                        "{} is empty: write the step's words in it",
                        crate::text::quoted(name)
                    ),
                )));
            }
            step.text = words;
        }
        if let Some(name) = file.text_file.clone().filter(|_| file.text.is_empty()) {
            let words = read_beside(folder, &name)
                .and_then(|text| {
                    serde_json::from_str(&text).map_err(|cause| BesideError::NotWords {
                        name: name.clone(),
                        cause,
                    })
                })
                .map_err(|e| invalid(super::bad("text_file", e.to_string())))?;
            file.text = words;
        }
        Protocol::build(file).map_err(invalid)
    }
}
