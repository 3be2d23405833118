//! Python bindings of capbridge (the module `capbridge._native`, wrapped by the pure-Python
//! package `capbridge`): suction and volume tables, vectorised bridge queries on numpy arrays,
//! retention curves of packings, and table building.
//!
//! Key design decision: nothing is computed here that the library crates do not compute. Every
//! bridge comes from [`tablegen::table::Table::query`] (the call behind the C ABI's
//! `cb_bridge_at_suction`), [`Table::bridge_at_volume`], [`Table::rupture_gap`] or
//! [`VolumeTable::query`] (behind `cb_volume_bridge`), and every curve from
//! [`evaluator::retention::curve_by`] (behind `evaluator curve`), so Python, C and the CLIs give
//! the same numbers. This crate only broadcasts numpy arrays, loops over them with the GIL
//! released, and turns answers into arrays with a per-element status (the C ABI's codes: 0 a
//! bridge, 1 none, 2 outside the table) and errors into Python exceptions naming the argument,
//! the element, the file. Nothing panics across the boundary: PyO3 turns a panic into a Python
//! `PanicException`, and the code below returns errors instead of panicking.
#![deny(missing_docs)]

use evaluator::retention::{self, Material, SampleVolume, Scene, Source, WaterPath};
use ndarray::{ArrayD, ArrayViewD, IxDyn};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArrayLikeDyn, PyReadonlyArrayDyn, PyUntypedArrayMethods,
};
use pyo3::create_exception;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use tablegen::table::volume::{VolumeTable as VTable, VolumeTableOutcome};
use tablegen::table::{Table as STable, TableError, TableOutcome, VolumeOutcome};

create_exception!(
    _native,
    TableFileError,
    PyOSError,
    "A table file that cannot be read: missing, not HDF5, the wrong schema, a shard, corrupt \
     (the message names the file and what is wrong)."
);
create_exception!(
    _native,
    PackingError,
    PyValueError,
    "A packing that cannot be used: a file that cannot be parsed (the message names the file, \
     line and field), or arrays that do not make a valid packing."
);
create_exception!(
    _native,
    CurveError,
    PyRuntimeError,
    "A retention curve that could not be computed: a pair the table cannot answer (named), \
     the exact solver failing on a pair, or a memory budget exceeded."
);

/// Status of an element: a stable bridge exists (every field holds its value).
const BRIDGE: i32 = 0;
/// Status: no bridge (beyond rupture).
const NO_BRIDGE: i32 = 1;
/// Status: outside the table's range, or no valid data there.
const OUT_OF_RANGE: i32 = 2;

/// The arrays of one vectorised call, broadcast to one shape.
struct Broadcast<'py, const N: usize> {
    arrays: [PyArrayLikeDyn<'py, f64, AllowTypeChange>; N],
    shape: Vec<usize>,
}

/// Converts each argument to a float64 array (any shape, scalars and lists included) and
/// broadcasts them together with numpy's rules; errors name the argument.
fn broadcast<'py, const N: usize>(
    names: [&'static str; N],
    args: [&Bound<'py, PyAny>; N],
) -> PyResult<Broadcast<'py, N>> {
    let mut arrays = Vec::with_capacity(N);
    for (name, a) in names.iter().zip(args) {
        let arr: PyArrayLikeDyn<'py, f64, AllowTypeChange> = a.extract().map_err(|e| {
            PyValueError::new_err(format!("{name}: cannot be read as an array of float64: {e}"))
        })?;
        arrays.push(arr);
    }
    let ndim = arrays.iter().map(|a| a.ndim()).max().unwrap_or(0);
    let mut shape = vec![1usize; ndim];
    for (name, a) in names.iter().zip(&arrays) {
        let s = a.shape();
        for (k, &n) in s.iter().enumerate() {
            let slot = &mut shape[ndim - s.len() + k];
            if *slot == 1 {
                *slot = n;
            } else if n != 1 && n != *slot {
                let shapes: Vec<String> = names
                    .iter()
                    .zip(&arrays)
                    .map(|(m, a)| format!("{m} {:?}", a.shape()))
                    .collect();
                return Err(PyValueError::new_err(format!(
                    "{name}: shape {s:?} does not broadcast with the others ({})",
                    shapes.join(", ")
                )));
            }
        }
    }
    let arrays: [PyArrayLikeDyn<'py, f64, AllowTypeChange>; N] =
        arrays.try_into().map_err(|_| PyRuntimeError::new_err("internal: argument count"))?;
    Ok(Broadcast { arrays, shape })
}

/// A failing element: its flat index and the message.
struct ElementError {
    index: usize,
    message: String,
}

/// The multi-index of flat index `i` in `shape` (C order), as Python prints a tuple.
fn multi_index(mut i: usize, shape: &[usize]) -> String {
    let mut idx = vec![0usize; shape.len()];
    for (k, &n) in shape.iter().enumerate().rev() {
        if n > 0 {
            idx[k] = i % n;
            i /= n;
        }
    }
    match idx.len() {
        0 => "()".into(),
        1 => format!("({},)", idx[0]),
        _ => format!("({})", idx.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// Runs `kernel` on every element of the broadcast arguments with the GIL released; returns
/// the shape, `K` float columns and the status column, or the first element's error.
fn run<'py, const N: usize, const K: usize>(
    py: Python<'py>,
    b: &Broadcast<'py, N>,
    kernel: impl Fn([f64; N]) -> Result<([f64; K], i32), String> + Send + Sync,
) -> PyResult<(Vec<usize>, Vec<Vec<f64>>, Vec<i32>)> {
    let shape = IxDyn(&b.shape);
    let base: Vec<ArrayViewD<'_, f64>> = b.arrays.iter().map(|a| a.as_array()).collect();
    let mut views: Vec<ArrayViewD<'_, f64>> = Vec::with_capacity(N);
    for v in &base {
        views.push(
            v.broadcast(shape.clone())
                .ok_or_else(|| PyRuntimeError::new_err("internal: broadcast failed"))?,
        );
    }
    let n: usize = b.shape.iter().product();
    let result = py.detach(|| -> Result<(Vec<Vec<f64>>, Vec<i32>), ElementError> {
        let mut cols: Vec<Vec<f64>> = (0..K).map(|_| Vec::with_capacity(n)).collect();
        let mut status = Vec::with_capacity(n);
        // Each argument is read the cheapest way: a contiguous array of the full shape as a
        // slice, a single value (a scalar, broadcast) as a constant, anything else through
        // ndarray's iterator in logical order.
        enum Col<'a> {
            Slice(&'a [f64]),
            Const(f64),
            Iter(ndarray::iter::Iter<'a, f64, IxDyn>),
        }
        let mut srcs: Vec<Col<'_>> = views
            .iter()
            .zip(&base)
            .map(|(v, b)| match (v.as_slice(), b.len() == 1) {
                (Some(s), _) => Col::Slice(s),
                (None, true) => Col::Const(b.iter().next().copied().unwrap_or(f64::NAN)),
                (None, false) => Col::Iter(v.iter()),
            })
            .collect();
        for i in 0..n {
            let mut x = [0.0; N];
            for (k, c) in srcs.iter_mut().enumerate() {
                x[k] = match c {
                    Col::Slice(s) => s[i],
                    Col::Const(v) => *v,
                    Col::Iter(it) => it.next().copied().unwrap_or(f64::NAN),
                };
            }
            let (vals, st) = kernel(x).map_err(|message| ElementError { index: i, message })?;
            for (c, v) in cols.iter_mut().zip(vals) {
                c.push(v);
            }
            status.push(st);
        }
        Ok((cols, status))
    });
    match result {
        Ok((cols, status)) => Ok((b.shape.clone(), cols, status)),
        Err(e) => Err(PyValueError::new_err(format!(
            "{} (element {} of the broadcast shape {:?})",
            e.message,
            multi_index(e.index, &b.shape),
            b.shape
        ))),
    }
}

/// The answer dictionary: one array per name, the status, and `exists` (status == 0).
fn answer_dict<'py>(
    py: Python<'py>,
    names: &[&str],
    (shape, cols, status): (Vec<usize>, Vec<Vec<f64>>, Vec<i32>),
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let arr = |v: Vec<f64>| {
        ArrayD::from_shape_vec(IxDyn(&shape), v)
            .map_err(|e| PyRuntimeError::new_err(format!("internal: {e}")))
    };
    for (name, c) in names.iter().zip(cols) {
        d.set_item(name, arr(c)?.into_pyarray(py))?;
    }
    let exists: Vec<bool> = status.iter().map(|&s| s == BRIDGE).collect();
    let st = ArrayD::from_shape_vec(IxDyn(&shape), status)
        .map_err(|e| PyRuntimeError::new_err(format!("internal: {e}")))?;
    let ex = ArrayD::from_shape_vec(IxDyn(&shape), exists)
        .map_err(|e| PyRuntimeError::new_err(format!("internal: {e}")))?;
    d.set_item("status", st.into_pyarray(py))?;
    d.set_item("exists", ex.into_pyarray(py))?;
    Ok(d)
}

/// The library's message for invalid input, led by the Python argument it concerns when the
/// library names the quantity otherwise (its "H (reduced suction)" is the argument `suction`).
fn input_error(e: &tablegen::geometry::InputError) -> String {
    let arg = match e.field {
        f if f.starts_with('H') || f == "h" || f == "suction" => "suction",
        f if f.starts_with("theta") => "theta",
        f => f,
    };
    let m = e.to_string();
    if m.starts_with(&format!("invalid {arg} ")) {
        m
    } else {
        format!("{arg}: {m}")
    }
}

/// Values that are all finite, or the error the C ABI gives for such an answer.
fn finite<const K: usize>(v: [f64; K], st: i32) -> Result<([f64; K], i32), String> {
    if v.iter().all(|x| x.is_finite()) {
        Ok((v, st))
    } else {
        Err(format!("the table's answer is not finite: {v:?}"))
    }
}

fn file_error(e: tablegen::table::io::TableFileError) -> PyErr {
    TableFileError::new_err(e.to_string())
}

fn provenance_dict<'py>(
    py: Python<'py>,
    p: &tablegen::table::Provenance,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("generator", &p.generator)?;
    d.set_item("command", &p.command)?;
    d.set_item("solver", &p.solver)?;
    Ok(d)
}

fn check_list<'py>(
    py: Python<'py>,
    c: &[tablegen::table::ErrorStat],
) -> PyResult<Bound<'py, PyList>> {
    let l = PyList::empty(py);
    for s in c {
        let d = PyDict::new(py);
        d.set_item("quantity", &s.quantity)?;
        d.set_item("points", s.points)?;
        d.set_item("max", s.max)?;
        d.set_item("median", s.median)?;
        d.set_item("p99", s.p99)?;
        l.append(d)?;
    }
    Ok(l)
}

/// A bridge table at constant suction (HDF5, written by `tablegen build` or
/// `capbridge.build_table`): immutable, shareable between threads.
#[pyclass(frozen, module = "capbridge._native")]
pub struct Table {
    table: std::sync::Arc<STable>,
    path: PathBuf,
}

#[pymethods]
impl Table {
    /// Opens the table at `path` (e.g. tables/default.h5). Raises TableFileError naming the
    /// file and what is wrong.
    #[staticmethod]
    fn open(py: Python<'_>, path: PathBuf) -> PyResult<Table> {
        let p = path.clone();
        let table = py.detach(move || STable::load_complete(&p)).map_err(file_error)?;
        Ok(Table { table: std::sync::Arc::new(table), path })
    }

    /// The file the table was opened from (or written to).
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// (min, max) of the radius ratio r = R1/R2.
    #[getter]
    fn r_range(&self) -> (f64, f64) {
        (self.table.spec.r.lo, self.table.spec.r.hi)
    }

    /// (min, max) of the contact angle, degrees.
    #[getter]
    fn theta_range(&self) -> (f64, f64) {
        (self.table.spec.theta.lo, self.table.spec.theta.hi)
    }

    /// (min, max) of the reduced suction H = s R2/sigma.
    #[getter]
    fn suction_range(&self) -> (f64, f64) {
        (self.table.spec.h.lo, self.table.spec.h.hi)
    }

    /// Node counts per axis: {"r", "theta", "suction", "gap"} (gap: nodes of s = sqrt(1 - D*/D*_rupt)).
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.table.spec;
        let d = PyDict::new(py);
        d.set_item("r", s.r.n)?;
        d.set_item("theta", s.theta.n)?;
        d.set_item("suction", s.h.n)?;
        d.set_item("gap", s.s.n)?;
        Ok(d)
    }

    /// Interpolation order (2, 4 or 6).
    #[getter]
    fn order(&self) -> usize {
        self.table.spec.order
    }

    /// How the table was made: {"generator", "command", "solver"}.
    #[getter]
    fn provenance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        provenance_dict(py, &self.table.provenance)
    }

    /// The interpolation error measured at held-out points when the table was built: a list of
    /// {"quantity", "points", "max", "median", "p99"} (relative errors; "failures" counts
    /// points where the table or the solver gave no bridge).
    #[getter]
    fn accuracy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        check_list(py, &self.table.check)
    }

    /// Nodes where the exact solver failed when the table was built (masked: queries touching
    /// them answer status 2).
    #[getter]
    fn failed_nodes(&self) -> usize {
        self.table.mask.iter().filter(|&&m| m != 0).count()
    }

    fn __repr__(&self) -> String {
        let s = &self.table.spec;
        format!(
            "Table({:?}: r {}..{}, theta {}..{} deg, H {:e}..{:e}, order {})",
            self.path.display().to_string(),
            s.r.lo,
            s.r.hi,
            s.theta.lo,
            s.theta.hi,
            s.h.lo,
            s.h.hi,
            s.order
        )
    }

    /// Stable bridges at constant suction, element by element over numpy-broadcast arrays.
    ///
    /// Arguments (float64 arrays of any shape, or scalars, broadcast together): r = R1/R2 in
    /// (0, 1], gap D* = D/R2 >= 0, theta (contact angle, degrees, [0, 90)), suction H = s R2/sigma.
    /// Returns a dict of arrays of the broadcast shape: volume (V* = V/R2^3), force
    /// (F* = F/(2 pi sigma R2), attractive positive), delta1, delta2 (filling angles, degrees, on
    /// the smaller and the larger sphere), rupture_gap (D*_rupt at this suction), status (int32:
    /// 0 BRIDGE, 1 NO_BRIDGE beyond rupture, 2 OUT_OF_RANGE outside the table) and exists
    /// (status == 0). NO_BRIDGE: volume, force, delta1, delta2 are 0 (no bridge holds no liquid
    /// and no force), rupture_gap is given. OUT_OF_RANGE: every float is NaN. The numbers are
    /// those of Table::query, the C ABI's cb_bridge_at_suction. Raises ValueError naming the
    /// argument and the element for invalid input (NaN, r outside (0, 1], a negative gap, theta
    /// outside [0, 90)) or shapes that do not broadcast. The GIL is released during the loop.
    fn bridge_at_suction<'py>(
        &self,
        py: Python<'py>,
        r: &Bound<'py, PyAny>,
        gap: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        suction: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let b = broadcast(["r", "gap", "theta", "suction"], [r, gap, theta, suction])?;
        let t = &self.table;
        let out = run(py, &b, |[r, g, th, h]| match t.query(r, g, th, h) {
            Ok(TableOutcome::Bridge(b)) => {
                finite([b.volume, b.force, b.delta1, b.delta2, b.rupture_gap], BRIDGE)
            }
            Ok(TableOutcome::NoBridge { rupture_gap }) => {
                finite([0.0, 0.0, 0.0, 0.0, rupture_gap], NO_BRIDGE)
            }
            Err(TableError::Input(e)) => Err(input_error(&e)),
            Err(_) => Ok(([f64::NAN; 5], OUT_OF_RANGE)),
        })?;
        answer_dict(py, &["volume", "force", "delta1", "delta2", "rupture_gap"], out)
    }

    /// Bridges of given volume V* = V/R2^3 at gap D*, found by inverting the suction table in H
    /// (the C ABI's cb_bridge_at_volume): only the suction-stable branch, so a bridge stretched
    /// at constant volume is reported NO_BRIDGE before its true rupture (use VolumeTable for
    /// that). Arguments r, gap, theta, volume broadcast as in bridge_at_suction. Returns the
    /// dict of bridge_at_suction plus suction (the H found). NO_BRIDGE: volume, force, delta1,
    /// delta2 are 0, rupture_gap and suction NaN (not defined). OUT_OF_RANGE: all NaN.
    fn bridge_at_volume<'py>(
        &self,
        py: Python<'py>,
        r: &Bound<'py, PyAny>,
        gap: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        volume: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let b = broadcast(["r", "gap", "theta", "volume"], [r, gap, theta, volume])?;
        let t = &self.table;
        let nan = f64::NAN;
        let out = run(py, &b, |[r, g, th, v]| match t.bridge_at_volume(r, g, th, v) {
            Ok(VolumeOutcome::Bridge { bridge: b, suction }) => {
                finite([b.volume, b.force, b.delta1, b.delta2, b.rupture_gap, suction], BRIDGE)
            }
            Ok(VolumeOutcome::Ruptured { .. }) => Ok(([0.0, 0.0, 0.0, 0.0, nan, nan], NO_BRIDGE)),
            Err(TableError::Input(e)) => Err(input_error(&e)),
            Err(_) => Ok(([nan; 6], OUT_OF_RANGE)),
        })?;
        answer_dict(py, &["volume", "force", "delta1", "delta2", "rupture_gap", "suction"], out)
    }

    /// The constant-suction rupture gap D*_rupt(r, theta, H), the largest gap holding a bridge.
    /// Arguments broadcast; returns {"rupture_gap", "status", "exists"} with status 0 where the
    /// table answers, 2 (and NaN) outside it. Invalid input raises ValueError.
    fn rupture_gap<'py>(
        &self,
        py: Python<'py>,
        r: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        suction: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let b = broadcast(["r", "theta", "suction"], [r, theta, suction])?;
        let t = &self.table;
        let out = run(py, &b, |[r, th, h]| {
            // The input checks of a query at contact (the same as bridge_at_suction's).
            match t.query(r, 0.0, th, h) {
                Err(TableError::Input(e)) => Err(input_error(&e)),
                Err(_) => Ok(([f64::NAN], OUT_OF_RANGE)),
                Ok(_) => match t.rupture_gap(r, th, h) {
                    Ok(d) => finite([d], BRIDGE),
                    Err(_) => Ok(([f64::NAN], OUT_OF_RANGE)),
                },
            }
        })?;
        answer_dict(py, &["rupture_gap"], out)
    }
}

/// A constant-volume bridge table (HDF5, written by `tablegen build-volume`): immutable.
#[pyclass(frozen, module = "capbridge._native")]
pub struct VolumeTable {
    table: VTable,
    path: PathBuf,
}

/// The volume table's answer in the caller's units (as the C ABI's cb_volume_bridge): lengths
/// over R2 for two spheres (r > 0), over the sphere's radius at a wall (r = 0).
/// Columns: volume, force, delta1, delta2, rupture_gap, suction.
fn volume_kernel(
    t: &VTable,
    r: f64,
    gap: f64,
    theta: f64,
    volume: f64,
) -> Result<([f64; 6], i32), String> {
    // The C ABI's argument checks: a pair (r in (0, 1], or 0 for a wall; theta in [0, 90)),
    // a finite positive volume, a gap that is not NaN.
    let pair = if r == 0.0 {
        tablegen::family::Pair::wall(theta)
    } else {
        tablegen::family::Pair::spheres(r, theta)
    };
    pair.map_err(|e| input_error(&e))?;
    if !(volume > 0.0 && volume.is_finite()) {
        return Err(format!("invalid volume = {volume}: must be finite and > 0"));
    }
    if gap.is_nan() {
        return Err("invalid gap = NaN".into());
    }
    let scale = if r == 0.0 { 1.0 } else { r };
    let v1 = volume / (scale * scale * scale);
    let nan = f64::NAN;
    match t.query(r, theta, v1, gap / scale) {
        Err(TableError::Input(e)) => Err(input_error(&e)),
        Err(_) => Ok(([nan; 6], OUT_OF_RANGE)),
        Ok(VolumeTableOutcome::NoBridge { rupture_gap }) => {
            let d = finite([rupture_gap * scale], NO_BRIDGE)?.0[0];
            Ok(([0.0, 0.0, 0.0, 0.0, d, nan], NO_BRIDGE))
        }
        Ok(VolumeTableOutcome::Bridge(b)) if r == 0.0 => {
            finite([volume, b.force, b.delta1, 0.0, b.rupture_gap, b.suction], BRIDGE)
        }
        Ok(VolumeTableOutcome::Bridge(b)) => {
            let q = b.to_r2(r);
            finite([volume, q.force, q.delta1, q.delta2, q.rupture_gap, q.suction], BRIDGE)
        }
    }
}

#[pymethods]
impl VolumeTable {
    /// Opens the volume table at `path` (e.g. tables/volume.h5). Raises TableFileError.
    #[staticmethod]
    fn open(py: Python<'_>, path: PathBuf) -> PyResult<VolumeTable> {
        let p = path.clone();
        let table = py.detach(move || VTable::load(&p)).map_err(file_error)?;
        Ok(VolumeTable { table, path })
    }

    /// The file the table was opened from.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// (min, max) of r = R1/R2 (0 is a sphere at a flat wall).
    #[getter]
    fn r_range(&self) -> (f64, f64) {
        let a = &self.table.spec.r;
        let r = |rho: f64| (1.0 - rho * rho).clamp(0.0, 1.0);
        (r(a.hi), r(a.lo))
    }

    /// (min, max) of the contact angle, degrees.
    #[getter]
    fn theta_range(&self) -> (f64, f64) {
        let a = &self.table.spec.theta;
        (a.lo * a.lo, a.hi * a.hi)
    }

    /// (min, max) of the volume over the smaller radius cubed, V/R1^3 (in R2 units
    /// V* = V/R2^3 = r^3 V/R1^3).
    #[getter]
    fn volume_r1_range(&self) -> (f64, f64) {
        (self.table.spec.v.lo, self.table.spec.v.hi)
    }

    /// Node counts per axis: {"r", "theta", "volume", "gap"}.
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.table.spec;
        let d = PyDict::new(py);
        d.set_item("r", s.r.n)?;
        d.set_item("theta", s.theta.n)?;
        d.set_item("volume", s.v.n)?;
        d.set_item("gap", s.s.n)?;
        Ok(d)
    }

    /// Interpolation order.
    #[getter]
    fn order(&self) -> usize {
        self.table.spec.order
    }

    /// How the table was made: {"generator", "command", "solver"}.
    #[getter]
    fn provenance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        provenance_dict(py, &self.table.provenance)
    }

    /// Measured interpolation error at held-out points (as Table.accuracy; quantities suction,
    /// force, delta1, contact_radius2, rupture_gap).
    #[getter]
    fn accuracy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        check_list(py, &self.table.check)
    }

    /// Nodes where the exact solver failed when the table was built.
    #[getter]
    fn failed_nodes(&self) -> usize {
        self.table.failed_nodes()
    }

    fn __repr__(&self) -> String {
        let (lo, hi) = self.volume_r1_range();
        let (tl, th) = self.theta_range();
        format!(
            "VolumeTable({:?}: r 0..1 (0: wall), theta {tl}..{th} deg, V/R1^3 {lo:e}..{hi:e})",
            self.path.display().to_string()
        )
    }

    /// Constant-volume bridges from the volume table, one interpolation each (the C ABI's
    /// cb_volume_bridge): r = R1/R2 in (0, 1] with lengths over R2 (gap D* = D/R2, volume
    /// V* = V/R2^3), or r = 0 for a sphere at a flat wall with lengths and volume over the
    /// sphere's radius; theta in degrees. A negative gap (overlap) is answered as contact.
    /// Returns the dict of bridge_at_suction plus suction (the H found, any sign); volume is the
    /// volume given; delta2 is 0 at a wall. NO_BRIDGE beyond the constant-volume rupture:
    /// volume, force, delta1, delta2 0, rupture_gap given, suction NaN. OUT_OF_RANGE: all NaN.
    /// Invalid input (NaN, r outside [0, 1], theta outside [0, 90), volume <= 0) raises
    /// ValueError naming the argument and element.
    fn bridge_at_volume<'py>(
        &self,
        py: Python<'py>,
        r: &Bound<'py, PyAny>,
        gap: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        volume: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let b = broadcast(["r", "gap", "theta", "volume"], [r, gap, theta, volume])?;
        let t = &self.table;
        let out = run(py, &b, |[r, g, th, v]| volume_kernel(t, r, g, th, v))?;
        answer_dict(py, &["volume", "force", "delta1", "delta2", "rupture_gap", "suction"], out)
    }

    /// The constant-volume rupture gap of (r, theta, volume), in the units of bridge_at_volume.
    /// Returns {"rupture_gap", "status", "exists"}: status 0 where the table answers, 2 (NaN)
    /// outside it.
    fn rupture_gap<'py>(
        &self,
        py: Python<'py>,
        r: &Bound<'py, PyAny>,
        theta: &Bound<'py, PyAny>,
        volume: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let b = broadcast(["r", "theta", "volume"], [r, theta, volume])?;
        let t = &self.table;
        let out = run(py, &b, |[r, th, v]| {
            // Beyond any rupture: the answer is "no bridge" with the rupture gap.
            let (vals, st) = volume_kernel(t, r, f64::INFINITY, th, v)?;
            Ok(([vals[4]], if st == NO_BRIDGE { BRIDGE } else { st }))
        })?;
        answer_dict(py, &["rupture_gap"], out)
    }
}

/// A table given as a Table object or a path.
fn table_arg(
    py: Python<'_>,
    t: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<(std::sync::Arc<STable>, String)>> {
    let Some(t) = t.filter(|t| !t.is_none()) else {
        return match std::env::var_os("CAPBRIDGE_TABLE") {
            Some(p) => {
                let p = PathBuf::from(p);
                let tb = Table::open(py, p.clone())?;
                Ok(Some((tb.table, p.display().to_string())))
            }
            None => Ok(None),
        };
    };
    if let Ok(tb) = t.cast::<Table>() {
        let tb = tb.get();
        return Ok(Some((tb.table.clone(), tb.path.display().to_string())));
    }
    let p: PathBuf = t.extract().map_err(|_| {
        PyValueError::new_err("table: give a capbridge.Table or the path of a table file")
    })?;
    let tb = Table::open(py, p.clone())?;
    Ok(Some((tb.table, p.display().to_string())))
}

fn unit_arg(u: &str) -> PyResult<packing::LengthUnit> {
    match u {
        "m" => Ok(packing::LengthUnit::Metre),
        "mm" => Ok(packing::LengthUnit::Millimetre),
        "um" => Ok(packing::LengthUnit::Micrometre),
        _ => Err(PyValueError::new_err(format!(
            "length_unit = {u:?}: must be \"m\", \"mm\" or \"um\""
        ))),
    }
}

fn unit_scale(u: &str) -> f64 {
    match u {
        "mm" => 1e-3,
        "um" => 1e-6,
        _ => 1.0,
    }
}

fn format_arg(f: Option<&str>) -> PyResult<Option<packing::Format>> {
    Ok(match f {
        None => None,
        Some("yade") => Some(packing::Format::Yade),
        Some("lammps") => Some(packing::Format::LammpsDump),
        Some("csv") => Some(packing::Format::Csv),
        Some("contacts") => Some(packing::Format::ContactList),
        Some(f) => {
            return Err(PyValueError::new_err(format!(
                "format = {f:?}: must be \"yade\", \"lammps\", \"csv\" or \"contacts\" (or None to detect)"
            )))
        }
    })
}

/// A vector of three positive lengths (a cell or a box), or None.
fn box_arg(name: &str, v: Option<Vec<f64>>) -> PyResult<Option<[f64; 3]>> {
    let Some(v) = v else { return Ok(None) };
    let a: [f64; 3] = v.try_into().map_err(|v: Vec<f64>| {
        PyValueError::new_err(format!("{name}: needs 3 lengths, got {}", v.len()))
    })?;
    if let Some(x) = a.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
        return Err(PyValueError::new_err(format!("{name}: length {x} must be finite and > 0")));
    }
    Ok(Some(a))
}

/// A packing given as a file or as arrays (read later, without the GIL).
enum Geometry {
    /// A file and how to read it.
    File(PathBuf, packing::LoadOptions),
    /// Spheres in metres and their cell or box.
    Arrays(Vec<packing::Sphere>, packing::Domain),
}

impl Geometry {
    /// The packing (or contact list) and its name for messages.
    fn load(self) -> Result<(packing::Input, String), String> {
        match self {
            Geometry::File(p, opts) => {
                let input = packing::Input::load(&p, &opts).map_err(|e| e.to_string())?;
                Ok((input, p.display().to_string()))
            }
            Geometry::Arrays(spheres, domain) => {
                let pk = packing::Packing::new(spheres, domain)
                    .map_err(|e| format!("centres/radii: {e}"))?;
                Ok((packing::Input::Packing(pk), "centres/radii".into()))
            }
        }
    }
}

/// The packing arguments of retention_curve and build_scene_table: a file, or centres (N, 3)
/// and radii (N,) in `length_unit` with a periodic cell or a box; `contacts` are a contact
/// list's cell volume, grains' volume and grain count when its header lacks them.
#[allow(clippy::too_many_arguments)]
fn geometry_arg(
    packing: Option<PathBuf>,
    centres: Option<PyReadonlyArrayDyn<'_, f64>>,
    radii: Option<PyReadonlyArrayDyn<'_, f64>>,
    cell: Option<Vec<f64>>,
    r#box: Option<Vec<f64>>,
    format: Option<&str>,
    length_unit: &str,
    contacts: (Option<f64>, Option<f64>, Option<usize>),
) -> PyResult<Geometry> {
    let scale = unit_scale(length_unit);
    // A cell or box: for arrays in their length unit (scaled to metres here); for a file that
    // gives none, in the file's unit (the packing crate scales it with the file).
    let (cell, r#box) = (box_arg("cell", cell)?, box_arg("box", r#box)?);
    let domain = match (cell, r#box) {
        (Some(l), None) => Some(packing::Domain::Periodic(l)),
        (None, Some(l)) => Some(packing::Domain::Bounded(l)),
        (None, None) => None,
        (Some(_), Some(_)) => {
            return Err(PyValueError::new_err("cell and box: give one, not both"))
        }
    };
    let opts = packing::LoadOptions {
        format: format_arg(format)?,
        unit: unit_arg(length_unit)?,
        domain: if packing.is_some() { domain } else { None },
        cell_volume: contacts.0,
        grains_volume: contacts.1,
        grains: contacts.2,
    };
    let geometry = match (packing, centres, radii) {
        (Some(p), None, None) => Geometry::File(p, opts),
        (None, Some(c), Some(r)) => {
            let (c, r) = (c.as_array(), r.as_array());
            if c.ndim() != 2 || c.shape()[1] != 3 {
                return Err(PackingError::new_err(format!(
                    "centres: shape {:?}, must be (N, 3)",
                    c.shape()
                )));
            }
            if r.ndim() != 1 || r.len() != c.shape()[0] {
                return Err(PackingError::new_err(format!(
                    "radii: shape {:?}, must be ({},) to match centres",
                    r.shape(),
                    c.shape()[0]
                )));
            }
            let spheres = (0..r.len())
                .map(|i| packing::Sphere {
                    pos: [c[[i, 0]] * scale, c[[i, 1]] * scale, c[[i, 2]] * scale],
                    radius: r[i] * scale,
                })
                .collect();
            let domain = match domain {
                Some(packing::Domain::Periodic(l)) => packing::Domain::Periodic(l.map(|x| x * scale)),
                Some(packing::Domain::Bounded(l)) => packing::Domain::Bounded(l.map(|x| x * scale)),
                _ => {
                    return Err(PackingError::new_err(
                        "centres/radii: give cell= (periodic) or box= (walls): the void volume needs one",
                    ))
                }
            };
            Geometry::Arrays(spheres, domain)
        }
        _ => {
            return Err(PyValueError::new_err(
                "give either a packing file, or centres= (N, 3) and radii= (N,) arrays",
            ))
        }
    };
    Ok(geometry)
}

/// The retention curve of a packing, as `evaluator curve` computes it (the same library calls,
/// the same numbers).
///
/// The packing: a file path (Yade spheres, LIGGGHTS/LAMMPS dump, CSV or contact list; the
/// format detected unless `format` is given), or arrays `centres` (N, 3) and `radii` (N,) in
/// `length_unit` with a periodic `cell` (3 edge lengths) or a `box` (walls). `suction`: an
/// array of suctions in Pa, or the CLI's text ("1:1000:50kPa", "1000,2000"). `table`: a Table
/// or a path (default $CAPBRIDGE_TABLE); `direct=True` uses the exact solver for every pair;
/// `fallback_exact=True` solves pairs outside the table exactly. Returns a dict: arrays per
/// suction (suction_pa, bridges, coordination_number, water_volume_m3, saturation,
/// water_content_volumetric, water_content_gravimetric, exact_fallback_pairs,
/// merged_fraction, capillary_stress_mean_pa, capillary_stress_deviator_pa,
/// capillary_stress_tensor_pa (n, 3, 3); the last four None for a contact list) and scalars
/// (grains, candidate_pairs, sample_volume_m3, sample_volume_source, porosity, source, method,
/// notes): the keys of `evaluator curve --json`. A packing without a cell or box needs
/// `sample_volume` (in `length_unit` cubed), `porosity` or `grains_box=True`. A contact list
/// without a header needs `cell_volume`, `grains_volume` (in the file's unit cubed) and
/// `grains`, as the CLI's --cell-volume, --grains-volume, --grains. Raises
/// PackingError (file, line, field), TableFileError, CurveError (the pair the table cannot
/// answer), ValueError (arguments). The GIL is released during the computation.
#[pyfunction]
#[pyo3(signature = (packing=None, *, centres=None, radii=None, cell=None, r#box=None,
    suction=None, theta=0.0, surface_tension=0.0728,
    grain_density=evaluator::retention::DEFAULT_GRAIN_DENSITY, path="drying",
    contact_tolerance=1e-9, table=None, direct=false, fallback_exact=false, format=None,
    length_unit="m", cell_volume=None, grains_volume=None, grains=None, sample_volume=None,
    porosity=None, grains_box=false))]
#[allow(clippy::too_many_arguments)]
fn retention_curve<'py>(
    py: Python<'py>,
    packing: Option<PathBuf>,
    centres: Option<PyReadonlyArrayDyn<'py, f64>>,
    radii: Option<PyReadonlyArrayDyn<'py, f64>>,
    cell: Option<Vec<f64>>,
    r#box: Option<Vec<f64>>,
    suction: Option<&Bound<'py, PyAny>>,
    theta: f64,
    surface_tension: f64,
    grain_density: f64,
    path: &str,
    contact_tolerance: f64,
    table: Option<&Bound<'py, PyAny>>,
    direct: bool,
    fallback_exact: bool,
    format: Option<&str>,
    length_unit: &str,
    cell_volume: Option<f64>,
    grains_volume: Option<f64>,
    grains: Option<usize>,
    sample_volume: Option<f64>,
    porosity: Option<f64>,
    grains_box: bool,
) -> PyResult<Bound<'py, PyDict>> {
    // The sample's volume (as `evaluator curve`'s --sample-volume, --porosity, --grains-box).
    let sample = match (sample_volume, porosity, grains_box) {
        (Some(v), None, false) if v > 0.0 && v.is_finite() => {
            SampleVolume::Given(v * unit_scale(length_unit).powi(3))
        }
        (Some(v), None, false) => {
            return Err(PyValueError::new_err(format!(
                "sample_volume = {v}: must be finite and > 0"
            )))
        }
        (None, Some(n), false) if n > 0.0 && n < 1.0 => SampleVolume::Porosity(n),
        (None, Some(n), false) => {
            return Err(PyValueError::new_err(format!("porosity = {n}: must be in (0, 1)")))
        }
        (None, None, true) => SampleVolume::GrainsBox,
        (None, None, false) => SampleVolume::FromFile,
        _ => {
            return Err(PyValueError::new_err(
                "sample_volume, porosity, grains_box: give at most one",
            ))
        }
    };
    // Suctions: the CLI's text form, or an array of Pa.
    let default = pyo3::types::PyString::new(py, "1:1000:50kPa").into_any();
    let suction = suction.filter(|s| !s.is_none()).unwrap_or(&default);
    let suctions: Vec<f64> = if let Ok(text) = suction.extract::<String>() {
        clikit::suction::parse(&text).map_err(|m| PyValueError::new_err(format!("suction: {m}")))?
    } else {
        let a: PyArrayLikeDyn<'py, f64, AllowTypeChange> = suction.extract().map_err(|e| {
            PyValueError::new_err(format!(
                "suction: a text like \"1:1000:50kPa\" or an array of Pa: {e}"
            ))
        })?;
        let v: Vec<f64> = a.as_array().iter().copied().collect();
        if v.is_empty() {
            return Err(PyValueError::new_err("suction: no suction given"));
        }
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !(x.is_finite() && **x > 0.0)) {
            return Err(PyValueError::new_err(format!(
                "suction[{i}] = {x}: must be finite and > 0 (Pa)"
            )));
        }
        v
    };
    let positive = |name: &str, x: f64| {
        if x > 0.0 && x.is_finite() {
            Ok(())
        } else {
            Err(PyValueError::new_err(format!("{name} = {x}: must be finite and > 0")))
        }
    };
    positive("surface_tension", surface_tension)?;
    positive("grain_density", grain_density)?;
    if !(0.0..90.0).contains(&theta) {
        return Err(PyValueError::new_err(format!("theta = {theta}: must be in [0, 90) degrees")));
    }
    if !(contact_tolerance >= 0.0 && contact_tolerance.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "contact_tolerance = {contact_tolerance}: must be finite and >= 0"
        )));
    }
    let wpath = match path {
        "drying" => WaterPath::Drying,
        "wetting" => WaterPath::Wetting { tolerance: contact_tolerance },
        p => {
            return Err(PyValueError::new_err(format!(
                "path = {p:?}: must be \"drying\" or \"wetting\""
            )))
        }
    };
    let m = Material {
        theta_deg: theta,
        surface_tension,
        grain_density,
        water_density: retention::DEFAULT_WATER_DENSITY,
    };
    let mut notes: Vec<String> = Vec::new();
    // The table, sliced at the contact angle (as `evaluator curve`).
    let (table, source_name) = if direct {
        (None, "exact".to_string())
    } else {
        let Some((t, name)) = table_arg(py, table)? else {
            return Err(PyValueError::new_err(
                "table: give a capbridge.Table or a path (or set CAPBRIDGE_TABLE), or direct=True",
            ));
        };
        match t.slice_theta(theta) {
            Ok(s) => (Some(s), name),
            Err(e) if fallback_exact => {
                notes.push(format!("{name}: {e}: every pair is solved exactly (fallback_exact)"));
                (None, "exact".to_string())
            }
            Err(e) => return Err(TableFileError::new_err(format!("{name}: {e}"))),
        }
    };
    let geometry = geometry_arg(
        packing,
        centres,
        radii,
        cell,
        r#box,
        format,
        length_unit,
        (cell_volume, grains_volume, grains),
    )?;
    let s_min = suctions.iter().copied().fold(f64::INFINITY, f64::min);
    enum Failure {
        Packing(String),
        Curve(String),
        Memory(String),
    }
    let result = py.detach(|| -> Result<_, Failure> {
        let (input, name) = geometry.load().map_err(Failure::Packing)?;
        let (scene, pnotes) = match input {
            packing::Input::Contacts(c) => (Scene::from_contacts(&c), vec![]),
            packing::Input::Packing(pk) => {
                let sc = Scene::for_curve(&pk, sample, &m, table.as_ref(), s_min, wpath)
                    .map_err(|e| Failure::Packing(format!("{name}: {e}")))?;
                (sc, pk.notes().to_vec())
            }
        };
        let src = match (&table, fallback_exact) {
            (None, _) => Source::Exact,
            (Some(t), false) => Source::Table(t),
            (Some(t), true) => Source::TableOrExact(t),
        };
        let what = format!("{name}: {} pairs at {} suctions", scene.pairs.len(), suctions.len());
        let budget = |need| tablegen::limits::check_memory(&what, need);
        let (pts, how) = retention::curve_by(&scene, &m, wpath, src, &suctions, false, &budget)
            .map_err(|e| match e {
                retention::EvalError::Memory(m) => Failure::Memory(m),
                e => Failure::Curve(format!("{name}: {e}")),
            })?;
        if let Some((p, field)) = pts.iter().find_map(|p| p.non_finite().map(|n| (p, n))) {
            return Err(Failure::Curve(format!(
                "{name}: the curve at {:e} Pa has a non-finite {field}",
                p.suction_pa
            )));
        }
        Ok((scene, pts, how, pnotes))
    });
    let (scene, pts, how, pnotes) = result.map_err(|f| match f {
        Failure::Packing(m) => PackingError::new_err(m),
        Failure::Curve(m) => CurveError::new_err(m),
        Failure::Memory(m) => PyValueError::new_err(m),
    })?;
    notes.extend(pnotes);
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&retention::Point) -> f64| {
        pts.iter().map(f).collect::<Vec<f64>>().into_pyarray(py)
    };
    d.set_item("suction_pa", col(&|p| p.suction_pa))?;
    d.set_item(
        "bridges",
        pts.iter().map(|p| p.bridges as i64).collect::<Vec<_>>().into_pyarray(py),
    )?;
    d.set_item("coordination_number", col(&|p| p.coordination_number))?;
    d.set_item("water_volume_m3", col(&|p| p.water_volume))?;
    d.set_item("saturation", col(&|p| p.saturation))?;
    d.set_item("water_content_volumetric", col(&|p| p.water_content_volumetric))?;
    d.set_item("water_content_gravimetric", col(&|p| p.water_content_gravimetric))?;
    d.set_item(
        "exact_fallback_pairs",
        pts.iter().map(|p| p.exact_fallback_pairs as i64).collect::<Vec<_>>().into_pyarray(py),
    )?;
    // Quantities that need grain positions: None for a contact list (never NaN or zero).
    if pts.iter().all(|p| p.stress.is_some()) {
        d.set_item("merged_fraction", col(&|p| p.merged_fraction.unwrap_or(f64::NAN)))?;
        d.set_item(
            "capillary_stress_mean_pa",
            col(&|p| p.capillary_stress_mean.unwrap_or(f64::NAN)),
        )?;
        d.set_item(
            "capillary_stress_deviator_pa",
            col(&|p| p.capillary_stress_deviator.unwrap_or(f64::NAN)),
        )?;
        let flat: Vec<f64> =
            pts.iter().flat_map(|p| p.stress.unwrap_or_default().into_iter().flatten()).collect();
        let arr = ndarray::Array3::from_shape_vec((pts.len(), 3, 3), flat)
            .map_err(|e| PyRuntimeError::new_err(format!("internal: {e}")))?;
        d.set_item("capillary_stress_tensor_pa", arr.into_pyarray(py))?;
    } else {
        for k in [
            "merged_fraction",
            "capillary_stress_mean_pa",
            "capillary_stress_deviator_pa",
            "capillary_stress_tensor_pa",
        ] {
            d.set_item(k, py.None())?;
        }
    }
    d.set_item("grains", scene.grains)?;
    d.set_item("candidate_pairs", scene.pairs.len())?;
    d.set_item("sample_volume_m3", scene.cell_volume)?;
    d.set_item("sample_volume_source", scene.volume_source.name())?;
    d.set_item("porosity", 1.0 - scene.grains_volume / scene.cell_volume)?;
    d.set_item("source", source_name)?;
    d.set_item(
        "method",
        match how {
            _ if table.is_none() => "exact solver",
            retention::CurvePath::Chebyshev => "Chebyshev path",
            retention::CurvePath::Slabs => "slab path",
        },
    )?;
    d.set_item("notes", notes)?;
    Ok(d)
}

/// Builds a suction table with the exact solver (the library's builder behind `tablegen build`,
/// in parallel), measures its interpolation error at `check_points` held-out points, writes it
/// to `out` (HDF5) and returns it opened. Axes as (min, max, nodes): r = R1/R2 (ln-uniform),
/// theta in degrees (uniform; one node for a single angle), suction H (ln-uniform); `gap_nodes`
/// nodes of s = sqrt(1 - D*/D*_rupt), interpolation `order` 2, 4 or 6. For a scene, give the
/// ranges its pairs need (r from the smallest ratio, H from s_min R2_min/sigma to
/// s_max R2_max/sigma). Raises ValueError for an invalid grid, TableFileError when it cannot
/// be written.
#[pyfunction]
#[pyo3(signature = (out, *, r, theta, suction, gap_nodes=16, order=6, check_points=2000))]
fn build_table(
    py: Python<'_>,
    out: PathBuf,
    r: (f64, f64, usize),
    theta: (f64, f64, usize),
    suction: (f64, f64, usize),
    gap_nodes: usize,
    order: usize,
    check_points: usize,
) -> PyResult<Table> {
    use tablegen::table::{build, Provenance, TableSpec};
    let spec = TableSpec::new(r, theta, suction, gap_nodes, order);
    spec.validate().map_err(PyValueError::new_err)?;
    let what = format!("build_table: {} nodes", spec.nodes());
    tablegen::limits::check_memory(&what, tablegen::limits::table_bytes(&spec))
        .map_err(PyValueError::new_err)?;
    let o = tablegen::SolveOptions::default();
    let provenance = Provenance {
        generator: format!("capbridge (Python) {}", env!("CARGO_PKG_VERSION")),
        command: format!(
            "capbridge.build_table({:?}, r={r:?}, theta={theta:?}, suction={suction:?}, \
             gap_nodes={gap_nodes}, order={order}, check_points={check_points})",
            out.display().to_string()
        ),
        solver: format!(
            "exact tangent-angle quadrature, a-priori bound {:e}, delta1 relative tolerance {:e}",
            o.quadrature_eps, o.delta_rtol
        ),
    };
    let path = out.clone();
    let table = py
        .detach(move || -> Result<STable, String> {
            let mut t = build::build(&spec, provenance, None)?;
            if check_points > 0 {
                // The held-out points of `tablegen build`'s check: cell centres and random ones.
                let pts = build::check_points(
                    &t.spec,
                    check_points / 2,
                    check_points - check_points / 2,
                    20110296,
                );
                t.check = build::measure(&t, &pts);
            }
            t.save(&path).map_err(|e| e.to_string())?;
            Ok(t)
        })
        .map_err(|m| TableFileError::new_err(format!("{}: {m}", out.display())))?;
    Ok(Table { table: std::sync::Arc::new(table), path: out })
}

/// Builds the smallest suction table a scene needs (the library's builder behind `tablegen
/// build --scene`): the candidate pairs of the packing (a file, or `centres`/`radii` arrays with
/// a `cell` or `box`, as retention_curve) within the exact rupture distance at the smallest
/// suction, their smallest radius ratio and their range of H = s R2/sigma over `suction`
/// ((min, max) in Pa, or the CLI's text "1:1000kPa"), at one contact angle `theta`; then grids
/// refined together until the measured error in V* and F* at 2000 held-out points is within
/// `tolerance`. Writes the table to `out` and returns it opened (its `accuracy` holds the
/// measured errors). Raises PackingError, ValueError, TableFileError.
#[pyfunction]
#[pyo3(signature = (out, packing=None, *, centres=None, radii=None, cell=None, r#box=None,
    theta, suction, surface_tension=0.0728, tolerance=1e-4, format=None, length_unit="m"))]
#[allow(clippy::too_many_arguments)]
fn build_scene_table<'py>(
    py: Python<'py>,
    out: PathBuf,
    packing: Option<PathBuf>,
    centres: Option<PyReadonlyArrayDyn<'py, f64>>,
    radii: Option<PyReadonlyArrayDyn<'py, f64>>,
    cell: Option<Vec<f64>>,
    r#box: Option<Vec<f64>>,
    theta: f64,
    suction: &Bound<'py, PyAny>,
    surface_tension: f64,
    tolerance: f64,
    format: Option<&str>,
    length_unit: &str,
) -> PyResult<Table> {
    use tablegen::table::{scene, Provenance};
    if !(0.0..90.0).contains(&theta) {
        return Err(PyValueError::new_err(format!("theta = {theta}: must be in [0, 90) degrees")));
    }
    for (name, x) in [("surface_tension", surface_tension), ("tolerance", tolerance)] {
        if !(x > 0.0 && x.is_finite()) {
            return Err(PyValueError::new_err(format!("{name} = {x}: must be finite and > 0")));
        }
    }
    // (min, max) in Pa, or MIN:MAX as the CLI's --suction (parsed as the list MIN,MAX).
    let s: Vec<f64> = if let Ok(text) = suction.extract::<String>() {
        clikit::suction::parse(&text.replacen(':', ",", 1))
            .map_err(|m| PyValueError::new_err(format!("suction: {m}")))?
    } else {
        suction.extract::<Vec<f64>>().map_err(|_| {
            PyValueError::new_err("suction: (min, max) in Pa, or a text like \"1:1000kPa\"")
        })?
    };
    if s.is_empty() || s.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
        return Err(PyValueError::new_err(format!("suction: {s:?}: must be finite and > 0 (Pa)")));
    }
    let (lo, hi) = s.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    let geometry = geometry_arg(
        packing,
        centres,
        radii,
        cell,
        r#box,
        format,
        length_unit,
        (None, None, None),
    )?;
    let o = tablegen::SolveOptions::default();
    let provenance = Provenance {
        generator: format!("capbridge (Python) {}", env!("CARGO_PKG_VERSION")),
        command: format!(
            "capbridge.build_scene_table({:?}, theta={theta}, suction=({lo:e}, {hi:e}), \
             surface_tension={surface_tension}, tolerance={tolerance:e})",
            out.display().to_string()
        ),
        solver: format!(
            "exact tangent-angle quadrature, a-priori bound {:e}, delta1 relative tolerance {:e}",
            o.quadrature_eps, o.delta_rtol
        ),
    };
    enum Failure {
        Packing(String),
        Build(String),
    }
    let path = out.clone();
    let table = py
        .detach(move || -> Result<STable, Failure> {
            let (input, name) = geometry.load().map_err(Failure::Packing)?;
            let packing::Input::Packing(p) = input else {
                return Err(Failure::Packing(format!("{name}: a contact list: give a packing")));
            };
            // The pair search of `tablegen build --scene`: pairs within the exact rupture
            // distance at the smallest suction.
            let sigma = surface_tension;
            let st = p.radius_stats();
            let reach =
                |a: f64, b: f64| tablegen::table::bridge_reach(None, theta, sigma, lo, a, b);
            let max_reach =
                tablegen::table::max_bridge_reach(None, theta, sigma, lo, st.min, st.max);
            let pairs = packing::pairs(&p, reach, max_reach)
                .map_err(|e| Failure::Packing(format!("{name}: {e}")))?;
            let needs =
                scene::SceneNeeds::of_pairs(pairs.iter().map(|q| (q.r1, q.r2)), sigma, lo, hi)
                    .ok_or_else(|| {
                        Failure::Packing(format!(
                            "{name}: no pair of grains can hold a bridge at these suctions"
                        ))
                    })?;
            let t = scene::scene_table(&needs, theta, tolerance, provenance, &|_| {})
                .map_err(Failure::Build)?;
            t.save(&path).map_err(|e| Failure::Build(e.to_string()))?;
            Ok(t)
        })
        .map_err(|f| match f {
            Failure::Packing(m) => PackingError::new_err(m),
            Failure::Build(m) => TableFileError::new_err(format!("{}: {m}", out.display())),
        })?;
    Ok(Table { table: std::sync::Arc::new(table), path: out })
}

/// The version of the Rust crates behind this module.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The compiled part of the capbridge package.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Table>()?;
    m.add_class::<VolumeTable>()?;
    m.add_function(wrap_pyfunction!(retention_curve, m)?)?;
    m.add_function(wrap_pyfunction!(build_table, m)?)?;
    m.add_function(wrap_pyfunction!(build_scene_table, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add("BRIDGE", BRIDGE)?;
    m.add("NO_BRIDGE", NO_BRIDGE)?;
    m.add("OUT_OF_RANGE", OUT_OF_RANGE)?;
    let py = m.py();
    m.add("TableFileError", py.get_type::<TableFileError>())?;
    m.add("PackingError", py.get_type::<PackingError>())?;
    m.add("CurveError", py.get_type::<CurveError>())?;
    Ok(())
}
