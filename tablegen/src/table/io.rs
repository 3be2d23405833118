//! The HDF5 form of a table (schema in `tables/README.md`): written to a temporary file and
//! renamed, read back with every shape and attribute checked, so a truncated, foreign or
//! wrong-schema file is refused with a message naming the file and what is wrong.
//!
//! Integrity: every dataset is written chunked with HDF5's fletcher32 checksum filter (and
//! nothing else), in the HDF5 1.10 file format whose superblock and object headers (attributes
//! included) carry checksums of their own. On load the path must be a regular file
//! (a FIFO would block), every dataset must be chunked with exactly that filter (so no external
//! raw storage, no virtual dataset, no compression bomb), its shape must match the axes and its
//! allocated storage must hold its elements and fit in the file, all checked with checked
//! arithmetic before anything is allocated; valid node values must lie within physical bounds.

use super::{ErrorStat, GridAxis, Provenance, Table, TableSpec, Transform, QUANTITIES};
use hdf5::types::{FixedUnicode, TypeDescriptor, VarLenUnicode};
use std::path::{Path, PathBuf};

/// Schema name stored in the `schema` attribute.
pub const SCHEMA: &str = "capbridge-bridge-table";
/// Schema version this code writes and reads.
pub const SCHEMA_VERSION: u32 = 1;

/// The conventions text stored with every table.
pub const CONVENTIONS: &str = "Dimensionless, lengths over R2 (the larger radius). r = R1/R2 in \
(0, 1]; theta contact angle in degrees; H = s R2 / sigma with s = p_air - p_water; gap D* = D/R2; \
s = sqrt(1 - D*/D*_rupt) (0 at rupture, 1 at contact); V* = V/R2^3 (Eq. 1: profile volume minus \
both wetted caps); F* = F/(2 pi sigma R2), attractive positive; delta1/delta2 filling angles on \
the smaller/larger sphere in degrees; D*_rupt the constant-suction rupture gap (fold). Stable \
bridges only. mask: 0 valid, 1 the exact solver failed (values there are 0).";

/// A table file could not be written or read.
#[derive(Clone, Debug, PartialEq)]
pub struct TableFileError {
    /// The file.
    pub path: PathBuf,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for TableFileError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for TableFileError {}

fn err(path: &Path, m: impl std::fmt::Display) -> TableFileError {
    TableFileError { path: path.to_path_buf(), message: m.to_string() }
}

pub(crate) fn str_attr(loc: &hdf5::Location, name: &str, v: &str) -> hdf5::Result<()> {
    let s: VarLenUnicode = v.parse().map_err(|e| hdf5::Error::from(format!("{e:?}")))?;
    loc.new_attr::<VarLenUnicode>().shape(()).create(name)?.write_scalar(&s)
}

pub(crate) fn f64_attr(loc: &hdf5::Location, name: &str, v: f64) -> hdf5::Result<()> {
    loc.new_attr::<f64>().shape(()).create(name)?.write_scalar(&v)
}

pub(crate) fn u64_attr(loc: &hdf5::Location, name: &str, v: u64) -> hdf5::Result<()> {
    loc.new_attr::<u64>().shape(()).create(name)?.write_scalar(&v)
}

/// HDF5's file locks add nothing here (tables are written to a temporary name, renamed, then
/// only read) and they made concurrent writers and readers in one process fail at random with
/// EAGAIN: open and create without them.
fn no_locking() -> hdf5::FileBuilder {
    let mut b = hdf5::File::with_options();
    b.with_fapl(|p| p.file_locking(false));
    b
}

/// Longest string attribute, in bytes (longer text is cut at a character boundary).
const MAX_STR: usize = 16384;

/// A bridge table's string attributes are fixed-length UTF-8 (null-padded, 64 to 16384 bytes),
/// never variable-length ([`str_attr`]): those live in HDF5's global heap, which has no checksum,
/// and a flipped bit there made the HDF5 library loop forever on open.
pub(crate) fn fixed_str_attr(loc: &hdf5::Location, name: &str, v: &str) -> hdf5::Result<()> {
    fn put<const N: usize>(loc: &hdf5::Location, name: &str, v: &str) -> hdf5::Result<()> {
        let s: FixedUnicode<N> = v.parse().map_err(|e| hdf5::Error::from(format!("{e:?}")))?;
        loc.new_attr::<FixedUnicode<N>>().shape(()).create(name)?.write_scalar(&s)
    }
    let cut = (0..=v.len().min(MAX_STR)).rev().find(|&c| v.is_char_boundary(c)).unwrap_or(0);
    let v = &v[..cut];
    match v.len() {
        0..=64 => put::<64>(loc, name, v),
        65..=256 => put::<256>(loc, name, v),
        257..=1024 => put::<1024>(loc, name, v),
        1025..=4096 => put::<4096>(loc, name, v),
        _ => put::<MAX_STR>(loc, name, v),
    }
}

/// Reads a string attribute written by [`fixed_str_attr`]; any other type (a variable-length string
/// among them: its global heap is not checksummed) is refused before its data is touched.
pub(crate) fn read_str_attr(a: &hdf5::Attribute) -> Result<String, String> {
    fn get<const N: usize>(a: &hdf5::Attribute) -> Result<String, String> {
        let v: FixedUnicode<N> = a.read_scalar().map_err(|e| e.to_string())?;
        std::str::from_utf8(v.as_bytes()).map(str::to_owned).map_err(|e| e.to_string())
    }
    if !a.is_scalar() {
        return Err("not a scalar".into());
    }
    let t = a.dtype().and_then(|t| t.to_descriptor()).map_err(|e| e.to_string())?;
    match t {
        TypeDescriptor::FixedUnicode(64) => get::<64>(a),
        TypeDescriptor::FixedUnicode(256) => get::<256>(a),
        TypeDescriptor::FixedUnicode(1024) => get::<1024>(a),
        TypeDescriptor::FixedUnicode(4096) => get::<4096>(a),
        TypeDescriptor::FixedUnicode(MAX_STR) => get::<MAX_STR>(a),
        TypeDescriptor::VarLenUnicode | TypeDescriptor::VarLenAscii => {
            Err("a variable-length string, which tables no longer hold (its storage has no \
             checksum): rebuild the table with this tablegen"
                .into())
        }
        t => Err(format!("type {t}, not a string attribute of this schema")),
    }
}

// Variable-length string attributes ([`str_attr`]) stay available to other table kinds; bridge
// tables no longer use them.
const _: fn(&hdf5::Location, &str, &str) -> hdf5::Result<()> = str_attr;

/// Physical bounds of the stored quantities at valid nodes (ln V*, ln F*, delta1, delta2 in
/// degrees, ln D*_rupt), far wider than any table the solver can build (the default table spans
/// ln V* in [-27.5, -0.8], ln F* in [-6.2, 0], delta1 in [0.02, 98], ln D*_rupt in [-11.6, -1]),
/// and narrow enough that a crafted value cannot overflow an answer.
pub const BOUNDS: [(&str, f64, f64); 5] = [
    ("ln_volume", -200.0, 10.0),
    ("ln_force", -200.0, 5.0),
    ("delta1_deg", 0.0, 180.0),
    ("delta2_deg", 0.0, 180.0),
    ("ln_rupture_gap", -200.0, 5.0),
];

/// Chunks of at most ~16 MiB along the first axis (one chunk for any table up to that size).
fn chunks(shape: &[usize], elem: usize) -> Vec<usize> {
    let row: usize = shape[1..].iter().product::<usize>().max(1) * elem;
    let first = ((16usize << 20) / row).clamp(1, shape[0].max(1));
    let mut c = shape.to_vec();
    c[0] = first;
    for x in &mut c {
        *x = (*x).max(1);
    }
    c
}

/// Writes `data` as a chunked, fletcher32-checksummed dataset.
pub(crate) fn checked_dataset<T: hdf5::H5Type, D: ndarray::Dimension>(
    g: &hdf5::Group,
    name: &str,
    data: &ndarray::Array<T, D>,
) -> hdf5::Result<hdf5::Dataset> {
    g.new_dataset_builder()
        .obj_track_times(false)
        .chunk(chunks(data.shape(), std::mem::size_of::<T>()))
        .fletcher32()
        .with_data(data)
        .create(name)
}

/// How every table file is created: no locks; the 1.10 format (checksummed superblock and
/// object headers, attributes included, and a chunk index inside the checksummed layout
/// message); and no timestamps on the root group (they made two builds of the same table
/// differ in a few bytes when they straddled a second).
fn table_file_builder() -> hdf5::FileBuilder {
    let mut b = no_locking();
    b.with_fapl(|p| p.libver_v110());
    b.with_fcpl(|p| p.obj_track_times(false));
    b
}

fn write_file(table: &Table, path: &Path) -> hdf5::Result<()> {
    let f = table_file_builder().create(path)?;
    write_contents(table, &f)?;
    // Close explicitly (every group and dataset handle is gone by now), so the file is complete
    // and unlocked before it is renamed into place.
    f.close()
}

fn write_contents(table: &Table, f: &hdf5::File) -> hdf5::Result<()> {
    let s = &table.spec;
    fixed_str_attr(&f, "schema", SCHEMA)?;
    u64_attr(&f, "schema_version", SCHEMA_VERSION as u64)?;
    fixed_str_attr(&f, "conventions", CONVENTIONS)?;
    fixed_str_attr(&f, "generator", &table.provenance.generator)?;
    fixed_str_attr(&f, "command", &table.provenance.command)?;
    fixed_str_attr(&f, "solver", &table.provenance.solver)?;
    u64_attr(&f, "interpolation_order", s.order as u64)?;
    u64_attr(&f, "rupture_refine", s.rupture_refine as u64)?;
    fixed_str_attr(
        &f,
        "interpolator",
        "tensor-product Lagrange on uniform grids in (ln r, theta, ln H, s); quantities ln V*, ln F*, delta1, delta2, ln D*_rupt",
    )?;
    if let Some((k, n)) = table.shard {
        fixed_str_attr(&f, "shard", &format!("{k}/{n}"))?;
    }
    for st in &table.check {
        let k = format!("check_{}", st.quantity);
        u64_attr(&f, &format!("{k}_points"), st.points as u64)?;
        if st.quantity != "failures" {
            f64_attr(&f, &format!("{k}_max_rel_error"), st.max)?;
            f64_attr(&f, &format!("{k}_median_rel_error"), st.median)?;
            f64_attr(&f, &format!("{k}_p99_rel_error"), st.p99)?;
        }
    }
    let axes = f.create_group_builder().obj_track_times(false).create("axes")?;
    for a in [&s.r, &s.theta, &s.h, &s.s] {
        let v = ndarray::Array1::from_iter((0..a.n).map(|i| a.node(i)));
        let ds = checked_dataset(&axes, a.name, &v)?;
        fixed_str_attr(
            &ds,
            "transform",
            if a.transform == Transform::Ln { "ln" } else { "linear" },
        )?;
        f64_attr(&ds, "lo", a.lo)?;
        f64_attr(&ds, "hi", a.hi)?;
    }
    let data = f.create_group_builder().obj_track_times(false).create("data")?;
    let shape4 = [s.r.n, s.theta.n, s.h.n, s.s.n];
    let [ra, ta, ha] = s.rupture_axes();
    let shape3 = [ra.n, ta.n, ha.n];
    for (k, name) in QUANTITIES.iter().enumerate() {
        let v: Vec<f64> = table.data.iter().skip(k).step_by(4).copied().collect();
        let arr = ndarray::Array::from_shape_vec(shape4, v).map_err(|e| e.to_string())?;
        checked_dataset(&data, name, &arr)?;
    }
    let m =
        ndarray::Array::from_shape_vec(shape4, table.mask.clone()).map_err(|e| e.to_string())?;
    checked_dataset(&data, "mask", &m)?;
    let rp =
        ndarray::Array::from_shape_vec(shape3, table.rupture.clone()).map_err(|e| e.to_string())?;
    checked_dataset(&data, "ln_rupture_gap", &rp)?;
    let rm = ndarray::Array::from_shape_vec(shape3, table.rupture_mask.clone())
        .map_err(|e| e.to_string())?;
    checked_dataset(&data, "rupture_mask", &rm)?;
    Ok(())
}

/// The file's length; anything but a regular file (after following symlinks) is refused before
/// it is opened: a FIFO would block the loader, a device never end.
pub(crate) fn regular_file_len(path: &Path) -> Result<u64, TableFileError> {
    let m = std::fs::metadata(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => err(path, "no such file"),
        _ => err(path, e),
    })?;
    if !m.is_file() {
        let what = if m.is_dir() {
            "a directory"
        } else {
            "not a regular file (a FIFO, socket or device)"
        };
        return Err(err(path, format!("{what}: a table is a regular HDF5 file")));
    }
    Ok(m.len())
}

/// Checks a dataset before any of it is read: chunked with exactly the fletcher32 filter (no
/// external raw storage, no virtual dataset, no compression), `elem`-byte elements, the shape
/// `shape` (one dimension when `None`), and allocated storage that holds every element and fits
/// in the file. Returns the number of elements.
pub(crate) fn checked_storage(
    path: &Path,
    ds: &hdf5::Dataset,
    name: &str,
    shape: Option<&[usize]>,
    elem: usize,
    file_len: u64,
) -> Result<usize, TableFileError> {
    let dcpl = ds.dcpl().map_err(|e| err(path, format!("{name}: {e}")))?;
    if !dcpl.external().is_empty() {
        return Err(err(path, format!("{name}: external raw storage is refused")));
    }
    let layout = dcpl.layout();
    if layout != hdf5::dataset::Layout::Chunked {
        return Err(err(
            path,
            format!(
                "{name}: {} storage is refused (a table stores every dataset chunked with a \
                 fletcher32 checksum; rebuild older tables with this tablegen)",
                format!("{layout:?}").to_lowercase()
            ),
        ));
    }
    if dcpl.filters() != [hdf5::filters::Filter::Fletcher32] {
        return Err(err(
            path,
            format!(
                "{name}: its filters are not exactly the fletcher32 checksum (a table stores \
                 every dataset with it; rebuild older tables with this tablegen)"
            ),
        ));
    }
    let dims = ds.shape();
    match shape {
        Some(s) if dims != s => {
            return Err(err(path, format!("{name} has shape {dims:?}, the axes say {s:?}")))
        }
        None if dims.len() != 1 => {
            return Err(err(path, format!("{name} has shape {dims:?}, not one dimension")))
        }
        _ => {}
    }
    let size = ds.dtype().map(|t| t.size()).map_err(|e| err(path, format!("{name}: {e}")))?;
    if size != elem {
        return Err(err(path, format!("{name}: {size}-byte elements, the schema has {elem}")));
    }
    let n = dims.iter().try_fold(1usize, |a, b| a.checked_mul(*b));
    let bytes = n.and_then(|n| n.checked_mul(elem)).map(|b| b as u64);
    let storage = ds.storage_size();
    match (n, bytes) {
        (Some(n), Some(b)) if b <= storage && storage <= file_len => Ok(n),
        _ => Err(err(
            path,
            format!(
                "{name}: shape {dims:?} needs {} bytes, its allocated storage is {storage} bytes \
                 in a file of {file_len} bytes",
                bytes.map_or("more than 2^64".to_string(), |b| b.to_string())
            ),
        )),
    }
}

/// Valid node values within [`BOUNDS`], named with the node's coordinates when not.
fn check_bounds(
    path: &Path,
    spec: &TableSpec,
    data: &[f64],
    mask: &[u8],
    rupture: &[f64],
    rupture_mask: &[u8],
) -> Result<(), TableFileError> {
    let outside = |q: usize, x: f64| !(x >= BOUNDS[q].1 && x <= BOUNDS[q].2);
    let report = |q: usize, x: f64, at: String| {
        let (name, lo, hi) = BOUNDS[q];
        err(path, format!("data/{name}: {x:e} at {at} is outside the physical bounds [{lo}, {hi}]"))
    };
    for (i, _) in mask.iter().enumerate().filter(|(_, m)| **m == 0) {
        for k in 0..QUANTITIES.len() {
            let x = data[i * 4 + k];
            if outside(k, x) {
                let (ir, it, ih) = spec.line_coords(i / spec.s.n);
                let at = format!(
                    "node {i} (r = {}, theta = {}, H = {}, s = {})",
                    spec.r.node(ir),
                    spec.theta.node(it),
                    spec.h.node(ih),
                    spec.s.node(i % spec.s.n)
                );
                return Err(report(k, x, at));
            }
        }
    }
    let rupture_bad = rupture.iter().zip(rupture_mask).position(|(x, m)| *m == 0 && outside(4, *x));
    if let Some(i) = rupture_bad {
        return Err(report(4, rupture[i], format!("rupture node {i}")));
    }
    Ok(())
}

impl Table {
    /// Writes the table to `path` by the workspace's output rule ([`outfile`]): a
    /// regular file through a temporary file in its directory, renamed at the end (an
    /// interrupted write leaves no table behind; a symlink's target is replaced, the link kept);
    /// `-`, a character device or a FIFO gets the bytes of the finished file.
    ///
    /// # Errors
    /// When the file cannot be written.
    pub fn save(&self, path: &Path) -> Result<(), TableFileError> {
        outfile::write_with(path, |tmp| {
            write_file(self, tmp).map_err(|e| std::io::Error::other(e.to_string()))
        })
        .map_err(|e| err(path, e))
    }

    /// Reads and checks a table.
    ///
    /// # Errors
    /// Not a regular file, not an HDF5 file, another schema or version, missing, misshapen or
    /// unchecksummed datasets, external or virtual storage, storage that does not hold what the
    /// axes promise, NaN in valid nodes, values outside physical bounds: each named.
    pub fn load(path: &Path) -> Result<Table, TableFileError> {
        let file_len = regular_file_len(path)?;
        let f = no_locking()
            .open(path)
            .map_err(|e| err(path, format!("not a readable HDF5 file ({e})")))?;
        let sattr = |name: &str| -> Result<String, TableFileError> {
            let a = f.attr(name).map_err(|_| err(path, format!("missing attribute {name:?}")))?;
            read_str_attr(&a).map_err(|e| err(path, format!("attribute {name:?}: {e}")))
        };
        let uattr = |loc: &hdf5::Location, name: &str| -> Result<u64, TableFileError> {
            loc.attr(name)
                .and_then(|a| a.read_scalar::<u64>())
                .map_err(|_| err(path, format!("missing or bad attribute {name:?}")))
        };
        let schema = sattr("schema")?;
        if schema != SCHEMA {
            // Quoted with escapes by {:?}, and cut: the attribute may be megabytes.
            let shown: String = schema.chars().take(60).collect();
            let more = if shown.len() < schema.len() { "..." } else { "" };
            return Err(err(path, format!("schema {shown:?}{more} is not {SCHEMA:?}")));
        }
        let version = uattr(&f, "schema_version")?;
        if version != SCHEMA_VERSION as u64 {
            return Err(err(
                path,
                format!("schema version {version}, this program reads {SCHEMA_VERSION}"),
            ));
        }
        let order = usize::try_from(uattr(&f, "interpolation_order")?).unwrap_or(usize::MAX);
        let rupture_refine = usize::try_from(uattr(&f, "rupture_refine")?).unwrap_or(usize::MAX);
        let axis = |name: &'static str, transform: Transform| -> Result<GridAxis, TableFileError> {
            let full = format!("axes/{name}");
            let ds = f.dataset(&full).map_err(|_| err(path, format!("missing dataset {full}")))?;
            let n = checked_storage(path, &ds, &full, None, 8, file_len)?;
            let v: Vec<f64> = ds.read_raw().map_err(|e| err(path, format!("{full}: {e}")))?;
            let fa = |k: &str| {
                ds.attr(k)
                    .and_then(|a| a.read_scalar::<f64>())
                    .map_err(|_| err(path, format!("{full}: missing attribute {k:?}")))
            };
            let a = GridAxis { name, transform, lo: fa("lo")?, hi: fa("hi")?, n };
            a.validate().map_err(|m| err(path, m))?;
            for (i, x) in v.iter().enumerate() {
                if !((x - a.node(i)).abs() <= 1e-12 * x.abs().max(1.0)) {
                    return Err(err(
                        path,
                        format!("{full}: node {i} = {x} is not on the uniform grid"),
                    ));
                }
            }
            Ok(a)
        };
        let spec = TableSpec {
            r: axis("r", Transform::Ln)?,
            theta: axis("theta_deg", Transform::Linear)?,
            h: axis("H", Transform::Ln)?,
            s: axis("s", Transform::Linear)?,
            order,
            rupture_refine,
        };
        spec.validate().map_err(|m| err(path, m))?;
        // Checked sizes: the axes of a crafted file may promise more nodes than a usize holds.
        let shape4 = vec![spec.r.n, spec.theta.n, spec.h.n, spec.s.n];
        let shape3 = [spec.r.n, spec.theta.n, spec.h.n]
            .iter()
            .map(|n| (n - 1).checked_mul(spec.rupture_refine).and_then(|m| m.checked_add(1)))
            .collect::<Option<Vec<usize>>>();
        let nodes = shape4.iter().try_fold(1usize, |a, b| a.checked_mul(*b));
        let rnodes =
            shape3.as_ref().and_then(|s| s.iter().try_fold(1usize, |a, b| a.checked_mul(*b)));
        let need = nodes
            .and_then(|n| n.checked_mul(QUANTITIES.len() * 8 + 1))
            .zip(rnodes.and_then(|n| n.checked_mul(9)))
            .and_then(|(a, b)| a.checked_add(b));
        let (Some(shape3), Some(need)) = (shape3, need) else {
            return Err(err(
                path,
                format!("the axes promise a grid of {shape4:?} nodes: too large"),
            ));
        };
        if need as u64 > file_len {
            return Err(err(
                path,
                format!(
                    "the axes promise a grid of {shape4:?} nodes ({need} bytes of data) but the \
                     file has {file_len} bytes"
                ),
            ));
        }
        // Every dataset's storage is checked before any of them is read.
        let mut sets = Vec::new();
        for (name, shape, elem) in QUANTITIES
            .iter()
            .map(|q| (*q, &shape4[..], 8))
            .chain([("mask", &shape4[..], 1), ("ln_rupture_gap", &shape3[..], 8)])
            .chain([("rupture_mask", &shape3[..], 1)])
        {
            let full = format!("data/{name}");
            let ds = f.dataset(&full).map_err(|_| err(path, format!("missing dataset {full}")))?;
            checked_storage(path, &ds, &full, Some(shape), elem, file_len)?;
            sets.push((full, ds));
        }
        let raw_f64 = |k: usize| -> Result<Vec<f64>, TableFileError> {
            let (full, ds) = &sets[k];
            ds.read_raw().map_err(|e| err(path, format!("{full}: {e}")))
        };
        let raw_u8 = |k: usize| -> Result<Vec<u8>, TableFileError> {
            let (full, ds) = &sets[k];
            ds.read_raw().map_err(|e| err(path, format!("{full}: {e}")))
        };
        let mut data = vec![0.0; spec.nodes() * 4];
        for k in 0..QUANTITIES.len() {
            for (i, x) in raw_f64(k)?.into_iter().enumerate() {
                data[i * 4 + k] = x;
            }
        }
        let mask = raw_u8(4)?;
        let rupture = raw_f64(5)?;
        let rupture_mask = raw_u8(6)?;
        let shard = match f.attr("shard") {
            Ok(_) => Some(
                super::build::Shard::parse(&sattr("shard")?)
                    .map(|s| (s.k + 1, s.n))
                    .map_err(|m| err(path, m))?,
            ),
            Err(_) => None,
        };
        let max_mask = if shard.is_some() { super::build::NOT_COMPUTED } else { 1 };
        for (i, m) in mask.iter().enumerate() {
            if *m > max_mask || (*m == 0 && data[i * 4..i * 4 + 4].iter().any(|x| !x.is_finite())) {
                return Err(err(
                    path,
                    format!("data/mask: node {i} has mask {m} (or non-finite values)"),
                ));
            }
        }
        if rupture_mask
            .iter()
            .zip(&rupture)
            .any(|(m, x)| *m > max_mask || (*m == 0 && !x.is_finite()))
        {
            return Err(err(path, "data/rupture_mask: bad mask value or non-finite valid value"));
        }
        check_bounds(path, &spec, &data, &mask, &rupture, &rupture_mask)?;
        let provenance = Provenance {
            generator: sattr("generator")?,
            command: sattr("command")?,
            solver: sattr("solver")?,
        };
        let mut check = Vec::new();
        for q in ["volume", "force", "delta1", "delta2", "rupture_gap", "failures"] {
            let k = format!("check_{q}");
            if let Ok(points) = uattr(&f, &format!("{k}_points")) {
                let g = |s: &str| {
                    f.attr(&format!("{k}_{s}_rel_error"))
                        .and_then(|a| a.read_scalar::<f64>())
                        .unwrap_or(0.0)
                };
                check.push(ErrorStat {
                    quantity: q.into(),
                    points: points as usize,
                    max: g("max"),
                    median: g("median"),
                    p99: g("p99"),
                });
            }
        }
        Ok(Table {
            spec,
            data,
            mask,
            rupture,
            rupture_mask,
            provenance,
            check,
            shard,
            maps: Default::default(),
        })
    }

    /// Reads a complete table (not a shard) for evaluation.
    ///
    /// # Errors
    /// As [`Table::load`], and a shard file.
    pub fn load_complete(path: &Path) -> Result<Table, TableFileError> {
        let t = Table::load(path)?;
        if let Some((k, n)) = t.shard {
            return Err(err(
                path,
                format!("this is shard {k}/{n} of a build: join the shards with `tablegen merge`"),
            ));
        }
        Ok(t)
    }
}

// Shared with the volume tables (crate::table::volume): one writer, one opener, one error type.

pub(crate) fn file_err(path: &Path, m: impl std::fmt::Display) -> TableFileError {
    err(path, m)
}

/// Opens a table file for reading: it must be an existing regular file (a FIFO or a device
/// would block or mislead the HDF5 library).
pub(crate) fn open_table_file(path: &Path) -> Result<hdf5::File, TableFileError> {
    let meta = std::fs::metadata(path).map_err(|e| err(path, e))?;
    if !meta.is_file() {
        return Err(err(path, "not a regular file"));
    }
    no_locking().open(path).map_err(|e| err(path, format!("not a readable HDF5 file ({e})")))
}

/// Writes an HDF5 file through `write` the way bridge tables are written: the 1.10 format
/// (checksummed metadata), through the one output writer (a temporary file renamed over a
/// regular file, through a symlink to its target).
pub(crate) fn write_atomically(
    path: &Path,
    write: impl FnOnce(&hdf5::File) -> hdf5::Result<()>,
) -> Result<(), TableFileError> {
    outfile::write_with(path, |tmp| {
        let f =
            table_file_builder().create(tmp).map_err(|e| std::io::Error::other(e.to_string()))?;
        write(&f).map_err(|e| std::io::Error::other(e.to_string()))?;
        f.close().map_err(|e| std::io::Error::other(e.to_string()))
    })
    .map_err(|e| err(path, e))
}
