//! Results files (figures, CSV tables, their folder), written whole and never through a link,
//! and why one could not be written.

use std::error::Error;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, IntoDrawingArea, SVGBackend};

use crate::folder::{Existing, Folder, temporary_name};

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

/// The folder for results files, created if needed and opened once (never through a link).
pub fn out_folder(dir: &Path) -> Result<Folder, WriteError> {
    Folder::create(dir).map_err(WriteError::at(dir))
}

/// Writes the results file `name` of `folder` whole: into a temporary file, then renamed into
/// place, so a link at the name is replaced, never written through, and a FIFO or a folder there
/// is refused.
pub fn write_file(folder: &Folder, name: &str, bytes: &[u8]) -> Result<(), WriteError> {
    let tmp = temporary_name(name);
    folder
        .write_whole(name, &tmp, Existing::Replace, |f| f.write_all(bytes))
        .map_err(WriteError::at(&folder.join(name)))
}

/// Draws an SVG figure of `size` with `draw` and writes it as `name` of `folder`.
pub fn svg_file(
    folder: &Folder,
    name: &str,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), Box<dyn Error + Send + Sync>>,
) -> Result<(), WriteError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let path = folder.join(name);
        draw(&root).map_err(WriteError::at(&path))?;
        root.present().map_err(WriteError::at(&path))?;
    }
    write_file(folder, name, svg.as_bytes())
}
