//! Writing charts: SVG as it is, PNG rendered by resvg (tiny-skia) and PDF converted by svg2pdf,
//! in process, with the text laid out in a font of the machine; chosen by the file's extension
//! and written by the workspace's output rule ([`outfile`]).

use resvg::usvg::{self, fontdb};
use std::io;
use std::path::Path;
use std::sync::{Arc, OnceLock};

/// An output format of [`save`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// The SVG text itself.
    Svg,
    /// A raster image at [`PNG_SCALE`] device pixels per SVG px.
    Png,
    /// A one-page vector PDF, the page the chart's size at 96 SVG px per inch, text embedded
    /// as (subset) fonts.
    Pdf,
}

impl Format {
    /// The format a file name asks for, by its extension (`.svg`, `.png`, `.pdf`, any case).
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "svg" => Some(Format::Svg),
            "png" => Some(Format::Png),
            "pdf" => Some(Format::Pdf),
            _ => None,
        }
    }
}

/// Device pixels per SVG px of [`save`]'s PNGs (192 dpi for the 96 dpi SVG px).
pub const PNG_SCALE: f32 = 2.0;

/// The font families tried, in order, for the charts' generic `sans-serif` family.
const SANS: [&str; 6] =
    ["Helvetica", "Arial", "Liberation Sans", "DejaVu Sans", "Noto Sans", "FreeSans"];

/// The machine's fonts, loaded once per process; `sans-serif` mapped to the first of [`SANS`]
/// installed (else to any installed family).
fn fonts() -> Arc<fontdb::Database> {
    static DB: OnceLock<Arc<fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = fontdb::Database::new();
        db.load_system_fonts();
        let has = |f: &str| db.faces().any(|face| face.families.iter().any(|(n, _)| n == f));
        let pick = SANS.iter().find(|f| has(f)).map(|f| f.to_string()).or_else(|| {
            db.faces().next().and_then(|face| face.families.first()).map(|f| f.0.clone())
        });
        if let Some(f) = pick {
            db.set_sans_serif_family(f);
        }
        Arc::new(db)
    })
    .clone()
}

fn tree(svg: &str) -> io::Result<usvg::Tree> {
    let db = fonts();
    if svg.contains("<text") && db.is_empty() {
        return Err(io::Error::other(
            "no font installed for the chart's text (Debian: fonts-dejavu-core); write .svg instead",
        ));
    }
    let opt = usvg::Options { fontdb: db, ..usvg::Options::default() };
    usvg::Tree::from_str(svg, &opt).map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))
}

/// The SVG document rendered as a PNG image, `scale` device pixels per SVG px.
///
/// # Errors
/// `InvalidData` for a document resvg cannot read; an error for an empty or huge image, or for
/// text without any font on the machine.
pub fn to_png(svg: &str, scale: f32) -> io::Result<Vec<u8>> {
    let t = tree(svg)?;
    let s = t.size();
    let (w, h) = ((s.width() * scale).ceil(), (s.height() * scale).ceil());
    let mut pixmap = (w >= 1.0 && h >= 1.0 && w * h <= 1e9)
        .then(|| resvg::tiny_skia::Pixmap::new(w as u32, h as u32))
        .flatten()
        .ok_or_else(|| io::Error::other(format!("cannot render a {w} x {h} px image")))?;
    resvg::render(&t, resvg::tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(io::Error::other)
}

/// The SVG document converted to a one-page PDF (96 SVG px per inch).
///
/// # Errors
/// As [`to_png`], or the conversion's own.
pub fn to_pdf(svg: &str) -> io::Result<Vec<u8>> {
    let t = tree(svg)?;
    let page = svg2pdf::PageOptions { dpi: 96.0 };
    svg2pdf::to_pdf(&t, svg2pdf::ConversionOptions::default(), page)
        .map_err(|e| io::Error::other(format!("PDF conversion: {e}")))
}

/// Writes a chart's SVG document to `path` as SVG, PNG or PDF by the path's extension
/// ([`Format::from_path`]), by the workspace's output rule ([`outfile`]): `-` is standard output
/// (SVG), a character device or FIFO is written in place, a regular file is replaced atomically
/// (through a symlink, its target), so that it is either left untouched or holds the whole file.
/// The PNG and PDF are made before anything is written.
///
/// # Errors
/// `InvalidInput` for another extension (or a directory), a rendering error ([`to_png`],
/// [`to_pdf`]), or any I/O error (the temporary file is removed then).
pub fn save(path: impl AsRef<Path>, svg: &str) -> io::Result<()> {
    let path = path.as_ref();
    if path.as_os_str() == "-" {
        return save_svg(path, svg);
    }
    let bytes = match Format::from_path(path) {
        Some(Format::Svg) => return save_svg(path, svg),
        Some(Format::Png) => to_png(svg, PNG_SCALE)?,
        Some(Format::Pdf) => to_pdf(svg)?,
        None => {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "a chart is written as .svg, .png or .pdf",
            ))
        }
    };
    outfile::write(path, &bytes)
}

/// Writes `svg` (or any text) to `path` as it is, by the workspace's output rule ([`outfile`]),
/// whatever the extension.
///
/// # Errors
/// Any I/O error (the temporary file is removed then), or `InvalidInput` for a directory.
pub fn save_svg(path: impl AsRef<Path>, svg: &str) -> io::Result<()> {
    outfile::write(path.as_ref(), svg.as_bytes())
}
