//! Loading: options, format detection, and the common path from a parser's raw spheres to a
//! validated [`Packing`].

mod csv;
mod lammps;
mod yade;

use std::path::Path;

use crate::error::{lines, PackingError, Src};
use crate::model::{build, Domain, Packing, Sphere};

/// The input formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Yade's sphere text export: `x y z r [clumpId]` lines, `#` comments, an optional first line
    /// `##PERIODIC:: sx sy sz` (periodic cell from the origin).
    Yade,
    /// A LIGGGHTS / LAMMPS `dump custom` file (orthogonal box); the last snapshot is used.
    LammpsDump,
    /// A table with a header row naming the columns `x`, `y`, `z` and `r`, `radius` or `diameter`
    /// (any case, any order, other columns ignored), separated by commas, semicolons (then a
    /// decimal comma is accepted) or whitespace. ParaView's `Points:0..2` name x, y, z too.
    Csv,
    /// An explicit contact list, lines `i j R1 R2 gap` (see [`ContactList`](crate::ContactList)).
    ContactList,
}

impl Format {
    /// Guesses the format: first from unmistakable content (a first line `##PERIODIC::` is Yade,
    /// `ITEM:` a dump), then from the extension (`spheres`, `dump` / `lammpstrj` / `liggghts`,
    /// `csv`, `contacts`), then from the first data line (a header naming x, y, z is CSV; four
    /// numbers are Yade; five are a contact list when the first two are integers and the fifth is
    /// not, else Yade). `None` when it cannot tell.
    pub fn detect(path: &Path, text: &str) -> Option<Format> {
        let first = lines(text).next()?.1;
        if first.starts_with("##PERIODIC::") {
            return Some(Format::Yade);
        }
        if first.starts_with("ITEM:") {
            return Some(Format::LammpsDump);
        }
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("spheres") => return Some(Format::Yade),
            Some("dump" | "lammpstrj" | "liggghts") => return Some(Format::LammpsDump),
            Some("csv") => return Some(Format::Csv),
            Some("contacts") => return Some(Format::ContactList),
            _ => {}
        }
        let data = lines(text).map(|(_, l)| l).find(|l| !l.starts_with('#'))?;
        let toks: Vec<&str> = data
            .split(|c: char| c == ',' || c == ';' || c.is_ascii_whitespace())
            .filter(|t| !t.is_empty())
            .collect();
        if toks.iter().any(|t| t.parse::<f64>().is_err()) {
            let names: Vec<String> =
                toks.iter().map(|t| t.trim_matches('"').to_ascii_lowercase()).collect();
            let has = |n: &str| names.iter().any(|c| c == n);
            return (has("x") && has("y") && has("z")).then_some(Format::Csv);
        }
        let int = |t: &str| t.parse::<i64>().is_ok();
        match toks.len() {
            4 => Some(Format::Yade),
            5 if int(toks[0]) && int(toks[1]) && !int(toks[4]) => Some(Format::ContactList),
            5 => Some(Format::Yade),
            _ => None,
        }
    }
}

/// The length unit of a file; positions, radii, cells and volumes are converted to metres.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum LengthUnit {
    /// Metres (no scaling).
    #[default]
    Metre,
    /// Millimetres.
    Millimetre,
    /// Micrometres.
    Micrometre,
    /// Metres per file unit, finite and > 0.
    Scale(f64),
}

impl LengthUnit {
    /// Metres per file unit.
    pub fn factor(self) -> f64 {
        match self {
            LengthUnit::Metre => 1.0,
            LengthUnit::Millimetre => 1e-3,
            LengthUnit::Micrometre => 1e-6,
            LengthUnit::Scale(s) => s,
        }
    }

    pub(crate) fn checked(self, src: Src<'_>) -> Result<f64, PackingError> {
        let s = self.factor();
        if s.is_finite() && s > 0.0 {
            Ok(s)
        } else {
            Err(src.err(None, Some("unit"), format!("length scale must be positive: {s}")))
        }
    }
}

/// How to read a file. Everything given here is in the file's length unit ([`LoadOptions::unit`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadOptions {
    /// The format; `None` detects it ([`Format::detect`]).
    pub format: Option<Format>,
    /// The file's length unit.
    pub unit: LengthUnit,
    /// The periodic cell or box, for files that give none (Yade without `##PERIODIC::`, CSV).
    /// When the file gives one too, both must agree (to 1e-12 relative).
    pub domain: Option<Domain>,
    /// Contact lists: the total volume, when the header has no `# cell_volume:` line.
    pub cell_volume: Option<f64>,
    /// Contact lists: the grains' volume, when the header has no `# grains_volume:` line.
    pub grains_volume: Option<f64>,
    /// Contact lists: the number of grains, when the header has no `# grains:` line.
    pub grains: Option<usize>,
}

impl Packing {
    /// Reads and parses a packing file ([`Packing::parse`]).
    ///
    /// # Errors
    ///
    /// As [`Packing::parse`], and when the file cannot be read (as UTF-8 text).
    pub fn load(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Packing, PackingError> {
        let path = path.as_ref();
        Packing::parse(path, &read(path)?, options)
    }

    /// Parses the text of a packing file; `path` is only used to detect the format and in errors.
    ///
    /// # Errors
    ///
    /// A [`PackingError`] naming file, line and field when the file is empty, the format is
    /// unknown or a contact list, a number is malformed or not finite, a radius is not positive,
    /// a required column is missing, two centres coincide, the dump's atom count disagrees with
    /// `NUMBER OF ATOMS`, or the file's cell disagrees with [`LoadOptions::domain`].
    pub fn parse(path: &Path, text: &str, options: &LoadOptions) -> Result<Packing, PackingError> {
        let src = Src { path };
        let scale = options.unit.checked(src)?;
        let mut raw = match format(src, text, options)? {
            Format::Yade => yade::parse(src, text)?,
            Format::LammpsDump => lammps::parse(src, text)?,
            Format::Csv => csv::parse(src, text)?,
            Format::ContactList => {
                return Err(src.file("this is a contact list, not a packing: use ContactList"));
            }
        };
        let domain = match (raw.domain, options.domain) {
            (Some(file), Some(given)) if !same_domain(file, given) => {
                let msg = format!("the file gives {file:?}, the caller {given:?}");
                return Err(src.err(None, Some("domain"), msg));
            }
            (file, given) => file.or(given).unwrap_or(Domain::Unbounded).scaled(scale),
        };
        if scale != 1.0 {
            for s in &mut raw.spheres {
                s.pos = s.pos.map(|x| x * scale);
                s.radius *= scale;
            }
        }
        build(src, raw.spheres, &raw.lines, domain, raw.notes)
    }
}

fn same_domain(a: Domain, b: Domain) -> bool {
    let close = |x: [f64; 3], y: [f64; 3]| (0..3).all(|k| (x[k] - y[k]).abs() <= 1e-12 * x[k]);
    match (a, b) {
        (Domain::Periodic(x), Domain::Periodic(y)) | (Domain::Bounded(x), Domain::Bounded(y)) => {
            close(x, y)
        }
        (Domain::Unbounded, Domain::Unbounded) => true,
        _ => false,
    }
}

/// The format to use: given, or detected; empty files are refused first.
pub(crate) fn format(
    src: Src<'_>,
    text: &str,
    options: &LoadOptions,
) -> Result<Format, PackingError> {
    not_empty(src, text)?;
    options.format.or_else(|| Format::detect(src.path, text)).ok_or_else(|| {
        src.file("cannot tell the format from the name or the content: give LoadOptions::format")
    })
}

/// Refuses a file with nothing but blank and comment lines.
pub(crate) fn not_empty(src: Src<'_>, text: &str) -> Result<(), PackingError> {
    if lines(text).all(|(_, l)| l.starts_with('#') && !l.starts_with("##PERIODIC::")) {
        return Err(src.file("empty file: no data lines"));
    }
    Ok(())
}

pub(crate) fn read(path: &Path) -> Result<String, PackingError> {
    read_input_file(path).map_err(|m| Src { path }.file(m))
}

/// Largest input file read, in bytes (some 10 million spheres as text).
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// Reads an input file as UTF-8 text: only a regular file (a FIFO or device would block or never
/// end), at most [`MAX_INPUT_BYTES`], read with that bound.
///
/// # Errors
/// What is wrong, without the path (callers name the file).
pub fn read_input_file(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let m = std::fs::metadata(path).map_err(|e| format!("cannot read the file: {e}"))?;
    if !m.is_file() {
        return Err(if m.is_dir() {
            "a directory, not a file".into()
        } else {
            "not a regular file (a FIFO, socket or device): give a file".into()
        });
    }
    if m.len() > MAX_INPUT_BYTES {
        return Err(format!("{} bytes: larger than the {MAX_INPUT_BYTES}-byte limit", m.len()));
    }
    let f = std::fs::File::open(path).map_err(|e| format!("cannot read the file: {e}"))?;
    let mut text = String::new();
    f.take(MAX_INPUT_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(|e| format!("cannot read the file: {e}"))?;
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(format!("larger than the {MAX_INPUT_BYTES}-byte limit"));
    }
    Ok(text)
}

/// A parser's output, in the file's unit, before validation.
#[derive(Default)]
struct Raw {
    spheres: Vec<Sphere>,
    /// The file line of each sphere.
    lines: Vec<usize>,
    /// The cell or box the file gives, if any.
    domain: Option<Domain>,
    notes: Vec<String>,
}

impl Raw {
    fn push(&mut self, line: usize, pos: [f64; 3], radius: f64) {
        self.spheres.push(Sphere { pos, radius });
        self.lines.push(line);
    }
}
