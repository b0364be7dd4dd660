//! Why a results file (a figure, a CSV table, its folder) could not be written, and which.

use std::path::{Path, PathBuf};

/// A results file that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {cause}", path.display())]
pub struct WriteError {
    /// The file or folder.
    pub path: PathBuf,
    /// What the system, the CSV writer or the plotting library said.
    pub cause: Box<dyn std::error::Error + Send + Sync>,
}

impl WriteError {
    /// The error maker for one file: `.map_err(WriteError::at(&path))`.
    pub fn at<E: Into<Box<dyn std::error::Error + Send + Sync>>>(
        path: &Path,
    ) -> impl Fn(E) -> WriteError + '_ {
        move |e| WriteError {
            path: path.to_path_buf(),
            cause: e.into(),
        }
    }
}
