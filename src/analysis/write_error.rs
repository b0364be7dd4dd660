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

/// Why a figure could not be drawn as PNG.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    /// The SVG does not parse.
    #[error(transparent)]
    Svg(#[from] resvg::usvg::Error),
    /// It has no size to draw at.
    #[error("the figure has no size")]
    NoSize,
    /// The PNG encoder's error.
    #[error("cannot encode the PNG: {0}")]
    Encode(String),
}

/// An SVG figure as PNG, twice its size (for print), its words in DejaVu Sans (built into the
/// program: a bare machine has no fonts, and a figure without its words is no figure).
pub fn png_of_svg(svg: &str) -> Result<Vec<u8>, PngError> {
    use resvg::{tiny_skia, usvg};
    let fonts = usvg::FontdbResolver::new(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_data(dejavu::sans::regular().to_vec());
        db.set_sans_serif_family("DejaVu Sans");
        db
    });
    let options = usvg::Options {
        font_family: "DejaVu Sans".into(),
        ..Default::default()
    };
    let resolvers = usvg::Resolvers {
        font: &fonts,
        ..Default::default()
    };
    let tree = usvg::Tree::from_str(svg, &options, &resolvers)?;
    let size = tree.size().to_int_size();
    let mut pixmap =
        tiny_skia::Pixmap::new(size.width() * 2, size.height() * 2).ok_or(PngError::NoSize)?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(2.0, 2.0),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| PngError::Encode(e.to_string()))
}

/// Writes `<name>.png` beside each SVG figure `names` of `dir` (read back through the folder),
/// returning the files written.
pub fn png_beside(dir: &Path, names: &[String]) -> Result<Vec<String>, WriteError> {
    let folder = out_folder(dir)?;
    let mut written = Vec::new();
    for name in names {
        let path = folder.join(name);
        let svg = folder
            .read_text(name, 64 << 20)
            .map_err(WriteError::at(&path))?;
        let png = png_of_svg(&svg).map_err(WriteError::at(&path))?;
        let png_name = format!("{}.png", name.trim_end_matches(".svg"));
        write_file(&folder, &png_name, &png)?;
        written.push(png_name);
    }
    Ok(written)
}
