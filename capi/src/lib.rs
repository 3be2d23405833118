//! C ABI over the bridge tables ([`tablegen::table::Table`]), so that DEM codes (Yade, LIGGGHTS,
//! MercuryDPM in C++, LMGC90 in Fortran or Python) call the same tables per contact as the rest
//! of the project. The C header `include/capbridge.h` is generated from this file by cbindgen
//! (build.rs); a test keeps the committed copy current.
//!
//! Key design decision: a table is an opaque handle (`cb_table`) around one immutable [`Table`],
//! opened once and then queried from any number of threads without locking. Every entry point
//! wraps its body in [`std::panic::catch_unwind`] and returns an error code (`CB_OK` or
//! `CB_ERR_*`), so no panic crosses the boundary; the message of the last failure is kept per
//! thread (`cb_last_error`). A successful call says in `status` whether there is a bridge, none
//! (beyond rupture) or no answer (outside the table): those are answers a DEM force loop handles
//! per contact, not errors.
#![deny(missing_docs)]
#![allow(non_camel_case_types)]

use std::cell::RefCell;
use std::ffi::{c_char, c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use tablegen::table::{Table, TableBridge, TableError, TableOutcome, VolumeOutcome};
use tablegen::units::{OrderedPair, Scale};

/// The call succeeded (its answer is in `status`).
pub const CB_OK: c_int = 0;
/// A required pointer argument was NULL.
pub const CB_ERR_NULL: c_int = 1;
/// An invalid argument: NaN or infinite, r outside (0, 1], a negative gap, theta outside
/// [0, 90) degrees, a volume, radius or surface tension not > 0.
pub const CB_ERR_INVALID: c_int = 2;
/// The table file could not be read (missing, not HDF5, wrong schema, a shard).
pub const CB_ERR_FILE: c_int = 3;
/// An internal error (a Rust panic, caught at the boundary): please report it.
pub const CB_ERR_PANIC: c_int = 4;
/// The exact solver could not answer (no bridge of that volume at contact, or a family it
/// cannot follow to its rupture): an explicit failure, never a wrong bridge.
pub const CB_ERR_SOLVE: c_int = 5;

/// status: a stable bridge exists; every field holds its value.
pub const CB_STATUS_BRIDGE: c_int = 0;
/// status: no bridge, the gap is beyond rupture (or, at constant volume, the volume no longer
/// fits at this gap).
pub const CB_STATUS_NO_BRIDGE: c_int = 1;
/// status: outside the table's range (r, theta, suction or volume), or the table has no valid
/// data in that neighbourhood.
pub const CB_STATUS_OUT_OF_RANGE: c_int = 2;

/// Major version of the library this header belongs to (compare with cb_version()).
pub const CB_VERSION_MAJOR: c_int = 0;
/// Minor version.
pub const CB_VERSION_MINOR: c_int = 1;
/// Patch version.
pub const CB_VERSION_PATCH: c_int = 0;

/// An open bridge table: opaque and immutable. Opened by cb_table_open, freed by
/// cb_table_close; one handle may be queried from many threads at once.
pub struct cb_table {
    table: Table,
}

// C callers share one handle between threads: the table must be Send and Sync.
const _: fn() = || {
    fn shareable<T: Send + Sync>() {}
    shareable::<cb_table>();
};

/// A bridge, dimensionless (lengths over R2, the larger radius). Unless
/// `status == CB_STATUS_BRIDGE` the fields are meaningless and set to 0.0 (never NaN), except
/// `rupture_gap` where it is known and `suction` at constant suction.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct cb_bridge {
    /// Liquid volume V* = V/R2^3.
    pub volume: f64,
    /// Capillary force F* = F/(2 pi sigma R2), attractive positive.
    pub force: f64,
    /// Filling angle on the smaller sphere, degrees.
    pub delta1: f64,
    /// Filling angle on the larger sphere, degrees.
    pub delta2: f64,
    /// D*_rupt, the constant-suction rupture gap at this suction (>= gap when status is 0; also
    /// given when status is 1 at constant suction).
    pub rupture_gap: f64,
    /// H = s R2/sigma: the one given (constant suction) or the one found (constant volume).
    pub suction: f64,
    /// CB_STATUS_BRIDGE, CB_STATUS_NO_BRIDGE or CB_STATUS_OUT_OF_RANGE.
    pub status: c_int,
}

/// A bridge in SI units, as cb_bridge.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct cb_bridge_si {
    /// Liquid volume, m^3.
    pub volume_m3: f64,
    /// Capillary force, N, attractive positive.
    pub force_n: f64,
    /// Filling angle on the smaller sphere, degrees.
    pub delta1_deg: f64,
    /// Filling angle on the larger sphere, degrees.
    pub delta2_deg: f64,
    /// Constant-suction rupture gap at this suction, m.
    pub rupture_gap_m: f64,
    /// Suction s = p_air - p_water, Pa: the one given or the one found.
    pub suction_pa: f64,
    /// CB_STATUS_BRIDGE, CB_STATUS_NO_BRIDGE or CB_STATUS_OUT_OF_RANGE.
    pub status: c_int,
}

/// The range a table covers (dimensionless; theta in degrees).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct cb_range {
    /// Smallest radius ratio r = R1/R2.
    pub r_min: f64,
    /// Largest radius ratio.
    pub r_max: f64,
    /// Smallest contact angle, degrees.
    pub theta_min: f64,
    /// Largest contact angle, degrees.
    pub theta_max: f64,
    /// Smallest reduced suction H.
    pub suction_min: f64,
    /// Largest reduced suction H.
    pub suction_max: f64,
}

impl cb_bridge {
    fn empty(status: c_int) -> Self {
        cb_bridge {
            volume: 0.0,
            force: 0.0,
            delta1: 0.0,
            delta2: 0.0,
            rupture_gap: 0.0,
            suction: 0.0,
            status,
        }
    }

    /// An all-zero answer with status CB_STATUS_OUT_OF_RANGE (for tests and callers' storage).
    pub fn empty_for_tests() -> Self {
        Self::empty(CB_STATUS_OUT_OF_RANGE)
    }

    /// The same, in SI units.
    pub fn si_for_tests(&self) -> cb_bridge_si {
        self.si(1.0, 1.0)
    }

    fn of(b: &TableBridge, suction: f64) -> Self {
        cb_bridge {
            volume: b.volume,
            force: b.force,
            delta1: b.delta1,
            delta2: b.delta2,
            rupture_gap: b.rupture_gap,
            suction,
            status: CB_STATUS_BRIDGE,
        }
    }

    /// In SI units for the larger radius `r2` (m) and surface tension `sigma` (N/m).
    fn si(&self, r2: f64, sigma: f64) -> cb_bridge_si {
        // The SI entry points have checked r2 and sigma; a failure here is a bug, reported as
        // non-finite results by `finite_si`, never a panic.
        let scale = Scale::new(r2, sigma).unwrap_or(Scale::UNIT);
        cb_bridge_si {
            volume_m3: scale.volume_m3(self.volume),
            force_n: scale.force_n(self.force),
            delta1_deg: self.delta1,
            delta2_deg: self.delta2,
            rupture_gap_m: scale.metres(self.rupture_gap),
            suction_pa: scale.suction_pa(self.suction),
            status: self.status,
        }
    }
}

/// Why a call failed: its code and message.
struct Failure {
    code: c_int,
    message: String,
}

fn fail(code: c_int, message: impl Into<String>) -> Failure {
    Failure { code, message: message.into() }
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

/// Runs an entry point's body: CB_OK, or the failure's code with its message kept for
/// cb_last_error; a panic becomes CB_ERR_PANIC.
fn guard(body: impl FnOnce() -> Result<(), Failure>) -> c_int {
    let (code, message) = match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => return CB_OK,
        Ok(Err(f)) => (f.code, f.message),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            (CB_ERR_PANIC, format!("internal error (a panic, caught at the C boundary): {what}"))
        }
    };
    let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
    let _ = LAST_ERROR.try_with(|e| *e.borrow_mut() = message);
    code
}

unsafe fn table_ref<'a>(t: *const cb_table) -> Result<&'a Table, Failure> {
    t.as_ref().map(|t| &t.table).ok_or_else(|| fail(CB_ERR_NULL, "table is NULL"))
}

unsafe fn out_ref<'a, T>(p: *mut T, name: &str) -> Result<&'a mut T, Failure> {
    p.as_mut().ok_or_else(|| fail(CB_ERR_NULL, format!("{name} is NULL")))
}

/// `n` values at `p` (n > 0).
unsafe fn array<'a>(p: *const f64, n: usize, name: &str) -> Result<&'a [f64], Failure> {
    if p.is_null() {
        return Err(fail(CB_ERR_NULL, format!("{name} is NULL with n = {n} > 0")));
    }
    Ok(std::slice::from_raw_parts(p, n))
}

/// A table's answer as a cb_bridge: invalid input is a failure, everything else a status.
fn answer(res: Result<TableOutcome, TableError>, suction: f64) -> Result<cb_bridge, Failure> {
    finite(match res {
        Ok(TableOutcome::Bridge(b)) => Ok(cb_bridge::of(&b, suction)),
        Ok(TableOutcome::NoBridge { rupture_gap }) => {
            Ok(cb_bridge { rupture_gap, suction, ..cb_bridge::empty(CB_STATUS_NO_BRIDGE) })
        }
        Err(e) => refused(e),
    })
}

/// A bridge whose every field is finite (the table's values are bounded at load; this makes
/// sure whatever the interpolation gives): else a failure, never NaN or inf to the caller.
fn finite(b: Result<cb_bridge, Failure>) -> Result<cb_bridge, Failure> {
    let b = b?;
    let fields = [b.volume, b.force, b.delta1, b.delta2, b.rupture_gap, b.suction];
    if fields.iter().all(|x| x.is_finite()) {
        Ok(b)
    } else {
        Err(fail(CB_ERR_INVALID, format!("the table's answer is not finite: {b:?}")))
    }
}

fn volume_answer(res: Result<VolumeOutcome, TableError>) -> Result<cb_bridge, Failure> {
    match res {
        Ok(VolumeOutcome::Bridge { bridge, suction }) => Ok(cb_bridge::of(&bridge, suction)),
        Ok(VolumeOutcome::Ruptured { .. }) => Ok(cb_bridge::empty(CB_STATUS_NO_BRIDGE)),
        Err(e) => refused(e),
    }
}

fn refused(e: TableError) -> Result<cb_bridge, Failure> {
    match e {
        TableError::Input(e) => Err(fail(CB_ERR_INVALID, e.to_string())),
        TableError::OutOfRange { .. } | TableError::Masked { .. } => {
            Ok(cb_bridge::empty(CB_STATUS_OUT_OF_RANGE))
        }
    }
}

/// Radii the SI entry points accept, m: wide enough for any grain from nanometres to
/// kilometres, narrow enough that R2^3 and every SI result stay finite.
const SI_RADIUS_RANGE_M: (f64, f64) = (1e-12, 1e6);
/// Surface tensions the SI entry points accept, N/m.
const SI_SIGMA_RANGE_N_PER_M: (f64, f64) = (1e-9, 1e3);

/// Checks SI arguments; returns (r = R1/R2, R2) with R2 the larger radius.
fn si_pair(r1: f64, r2: f64, gap: f64, sigma: f64) -> Result<(f64, f64), Failure> {
    for (name, v, (lo, hi)) in [
        ("r1_m", r1, SI_RADIUS_RANGE_M),
        ("r2_m", r2, SI_RADIUS_RANGE_M),
        ("sigma_n_per_m", sigma, SI_SIGMA_RANGE_N_PER_M),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(fail(
                CB_ERR_INVALID,
                format!("invalid {name} = {v}: must be finite and > 0"),
            ));
        }
        if !(lo..=hi).contains(&v) {
            return Err(fail(
                CB_ERR_INVALID,
                format!("invalid {name} = {v:e}: outside [{lo:e}, {hi:e}]"),
            ));
        }
    }
    if !(gap.is_finite() && gap >= 0.0) {
        return Err(fail(
            CB_ERR_INVALID,
            format!("invalid gap_m = {gap}: must be finite and >= 0"),
        ));
    }
    let pair = OrderedPair::of(r1, r2);
    Ok((pair.r, pair.r2))
}

/// A dimensionless argument computed from SI ones, refused when not finite (naming them).
fn si_scaled(v: f64, what: impl FnOnce() -> String) -> Result<f64, Failure> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(fail(CB_ERR_INVALID, format!("invalid {}: the dimensionless value is {v}", what())))
    }
}

/// An SI answer whose every field is finite, or a failure naming the arguments.
fn finite_si(b: cb_bridge_si, what: impl FnOnce() -> String) -> Result<cb_bridge_si, Failure> {
    let fields =
        [b.volume_m3, b.force_n, b.delta1_deg, b.delta2_deg, b.rupture_gap_m, b.suction_pa];
    if fields.iter().all(|x| x.is_finite()) {
        Ok(b)
    } else {
        Err(fail(CB_ERR_INVALID, format!("the answer is not finite for {}", what())))
    }
}

/// A C path argument as a path (the bytes as they are on Unix).
unsafe fn c_path(path: *const c_char) -> Result<PathBuf, Failure> {
    if path.is_null() {
        return Err(fail(CB_ERR_NULL, "path is NULL"));
    }
    let bytes = CStr::from_ptr(path).to_bytes();
    #[cfg(unix)]
    let path = PathBuf::from(<std::ffi::OsStr as std::os::unix::ffi::OsStrExt>::from_bytes(bytes));
    #[cfg(not(unix))]
    let path = PathBuf::from(String::from_utf8_lossy(bytes).into_owned());
    Ok(path)
}

/// Frees a boxed handle (NULL is fine); a panic in the drop stays on this side.
unsafe fn free_box<T>(p: *mut T) {
    if !p.is_null() {
        let _ = catch_unwind(AssertUnwindSafe(|| drop(Box::from_raw(p))));
    }
}

/// Opens the bridge table at `path` (an HDF5 file written by `tablegen build`, e.g.
/// tables/default.h5) and stores a new handle in `*out`. The caller owns the handle and frees it
/// with cb_table_close. Returns CB_OK, or CB_ERR_FILE (the message names the file and what is
/// wrong) with `*out` set to NULL.
///
/// # Safety
/// `path` is NULL or a NUL-terminated string; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_table_open(path: *const c_char, out: *mut *mut cb_table) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = std::ptr::null_mut();
        let path = c_path(path)?;
        let table = Table::load_complete(&path).map_err(|e| fail(CB_ERR_FILE, e.to_string()))?;
        *out = Box::into_raw(Box::new(cb_table { table }));
        Ok(())
    })
}

/// Frees a table opened by cb_table_open. NULL is fine (nothing happens). No thread may use the
/// handle during or after this call.
///
/// # Safety
/// `table` is NULL or a handle from cb_table_open not yet closed.
#[no_mangle]
pub unsafe extern "C" fn cb_table_close(table: *mut cb_table) {
    guard(|| {
        if !table.is_null() {
            drop(Box::from_raw(table));
        }
        Ok(())
    });
}

/// The message of the last failing call on the calling thread ("" if none failed yet). The
/// string belongs to the library and stays valid until the next failing call on this thread.
#[no_mangle]
pub extern "C" fn cb_last_error() -> *const c_char {
    LAST_ERROR.try_with(|e| e.borrow().as_ptr()).unwrap_or(c"".as_ptr())
}

/// The library's version, "MAJOR.MINOR.PATCH" (a static string).
#[no_mangle]
pub extern "C" fn cb_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// The range the table covers, in `*out`.
///
/// # Safety
/// `table` is NULL or an open handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_table_range(table: *const cb_table, out: *mut cb_range) -> c_int {
    guard(|| {
        let (s, out) = (&table_ref(table)?.spec, out_ref(out, "out")?);
        *out = cb_range {
            r_min: s.r.lo,
            r_max: s.r.hi,
            theta_min: s.theta.lo,
            theta_max: s.theta.hi,
            suction_min: s.h.lo,
            suction_max: s.h.hi,
        };
        Ok(())
    })
}

/// The stable bridge at constant suction: radius ratio `r`, gap D* = `gap`, contact angle
/// `theta_deg` and reduced suction H = `suction`, dimensionless as `tablegen solve`. Returns
/// CB_OK with the answer in `*out` (status 0, 1 or 2), or CB_ERR_NULL / CB_ERR_INVALID (then
/// `*out`, when not NULL, is zeroed with status CB_STATUS_OUT_OF_RANGE).
///
/// # Safety
/// `table` is NULL or an open handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_bridge_at_suction(
    table: *const cb_table,
    r: f64,
    gap: f64,
    theta_deg: f64,
    suction: f64,
    out: *mut cb_bridge,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = cb_bridge::empty(CB_STATUS_OUT_OF_RANGE);
        *out = answer(table_ref(table)?.query(r, gap, theta_deg, suction), suction)?;
        Ok(())
    })
}

/// The stable bridge of volume V* = `volume` (> 0) at gap `gap`, for bridges that keep their
/// liquid as the grains move; the suction found is in `out->suction`. This is the table's stable
/// (suction-controlled) branch: a bridge stretched at constant volume gets status
/// CB_STATUS_NO_BRIDGE where its volume no longer fits at the gap on that branch, earlier than
/// its true constant-volume rupture (on the thin-neck branch, not in the table). Status
/// CB_STATUS_OUT_OF_RANGE when it would need a suction outside the table. Returns as
/// cb_bridge_at_suction; `rupture_gap` is D*_rupt at the suction found (status 0), else 0.
///
/// # Safety
/// `table` is NULL or an open handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_bridge_at_volume(
    table: *const cb_table,
    r: f64,
    gap: f64,
    theta_deg: f64,
    volume: f64,
    out: *mut cb_bridge,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = cb_bridge::empty(CB_STATUS_OUT_OF_RANGE);
        *out = volume_answer(table_ref(table)?.bridge_at_volume(r, gap, theta_deg, volume))?;
        Ok(())
    })
}

/// cb_bridge_at_suction for `n` contacts at one contact angle: `r`, `gap`, `suction` and `out`
/// are arrays of `n` (n = 0 is fine, with any pointers). On an invalid element the call returns
/// its error (the message names the index) and leaves the later elements of `out` unwritten.
///
/// # Safety
/// `table` is NULL or an open handle; each array is NULL or holds `n` elements.
#[no_mangle]
pub unsafe extern "C" fn cb_bridges_at_suction(
    table: *const cb_table,
    n: usize,
    r: *const f64,
    gap: *const f64,
    theta_deg: f64,
    suction: *const f64,
    out: *mut cb_bridge,
) -> c_int {
    guard(|| {
        let t = table_ref(table)?;
        if n == 0 {
            return Ok(());
        }
        let (r, gap, h) = (array(r, n, "r")?, array(gap, n, "gap")?, array(suction, n, "suction")?);
        if out.is_null() {
            return Err(fail(CB_ERR_NULL, format!("out is NULL with n = {n} > 0")));
        }
        let out = std::slice::from_raw_parts_mut(out, n);
        for i in 0..n {
            out[i] = answer(t.query(r[i], gap[i], theta_deg, h[i]), h[i])
                .map_err(|f| fail(f.code, format!("element {i}: {}", f.message)))?;
        }
        Ok(())
    })
}

/// cb_bridge_at_suction in SI units: sphere radii `r1_m` and `r2_m` (either order; delta1 is on
/// the smaller sphere), surface gap `gap_m`, contact angle `theta_deg`, surface tension
/// `sigma_n_per_m` and suction `suction_pa` = p_air - p_water.
///
/// # Safety
/// `table` is NULL or an open handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_bridge_si_at_suction(
    table: *const cb_table,
    r1_m: f64,
    r2_m: f64,
    gap_m: f64,
    theta_deg: f64,
    sigma_n_per_m: f64,
    suction_pa: f64,
    out: *mut cb_bridge_si,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = cb_bridge::empty(CB_STATUS_OUT_OF_RANGE).si(1.0, 1.0);
        let (r, r2) = si_pair(r1_m, r2_m, gap_m, sigma_n_per_m)?;
        let args = || {
            format!(
                "r1_m = {r1_m:e}, r2_m = {r2_m:e}, gap_m = {gap_m:e}, sigma_n_per_m = \
                 {sigma_n_per_m:e}, suction_pa = {suction_pa:e}"
            )
        };
        let scale =
            Scale::new(r2, sigma_n_per_m).map_err(|e| fail(CB_ERR_INVALID, e.to_string()))?;
        let h = si_scaled(scale.h(suction_pa), || format!("suction ({})", args()))?;
        let gap = si_scaled(scale.length_star(gap_m), || format!("gap ({})", args()))?;
        let b = answer(table_ref(table)?.query(r, gap, theta_deg, h), h)?;
        *out = finite_si(b.si(r2, sigma_n_per_m), args)?;
        Ok(())
    })
}

/// cb_bridge_at_volume in SI units: the liquid volume `volume_m3` (m^3) at gap `gap_m`; the
/// suction found is in `out->suction_pa`.
///
/// # Safety
/// `table` is NULL or an open handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_bridge_si_at_volume(
    table: *const cb_table,
    r1_m: f64,
    r2_m: f64,
    gap_m: f64,
    theta_deg: f64,
    sigma_n_per_m: f64,
    volume_m3: f64,
    out: *mut cb_bridge_si,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = cb_bridge::empty(CB_STATUS_OUT_OF_RANGE).si(1.0, 1.0);
        let (r, r2) = si_pair(r1_m, r2_m, gap_m, sigma_n_per_m)?;
        let t = table_ref(table)?;
        let args = || format!("r1_m = {r1_m:e}, r2_m = {r2_m:e}, volume_m3 = {volume_m3:e}");
        let scale =
            Scale::new(r2, sigma_n_per_m).map_err(|e| fail(CB_ERR_INVALID, e.to_string()))?;
        let v = si_scaled(scale.volume_star(volume_m3), || format!("volume ({})", args()))?;
        let gap = si_scaled(scale.length_star(gap_m), || format!("gap ({})", args()))?;
        let b = volume_answer(t.bridge_at_volume(r, gap, theta_deg, v))?;
        *out = finite_si(b.si(r2, sigma_n_per_m), args)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_an_error_code_with_its_message() {
        assert_eq!(guard(|| panic!("boom")), CB_ERR_PANIC);
        let msg = unsafe { CStr::from_ptr(cb_last_error()) }.to_str().unwrap();
        assert!(msg.contains("panic") && msg.contains("boom"), "{msg}");
        assert_eq!(guard(|| Ok(())), CB_OK);
    }

    #[test]
    fn header_version_matches_the_package() {
        let v = unsafe { CStr::from_ptr(cb_version()) }.to_str().unwrap();
        assert_eq!(v, env!("CARGO_PKG_VERSION"));
        let header = format!("{CB_VERSION_MAJOR}.{CB_VERSION_MINOR}.{CB_VERSION_PATCH}");
        assert_eq!(header, v, "update CB_VERSION_* in capi/src/lib.rs");
    }
}

/// A prepared constant-suction contact: one pair (r), one contact angle, one suction H, the
/// gap free. Made by cb_suction_contact_new from a cb_table (the table collapsed along r, theta
/// and H once, some microseconds), queried with cb_suction_contact_bridge (one interpolation in
/// the gap coordinate, tens of nanoseconds, the same answer as cb_bridge_at_suction), freed by
/// cb_suction_contact_free; immutable, so one handle may be used from many threads. It does
/// not refer to the table: the table may be closed while contacts live.
pub struct cb_suction_contact {
    contact: tablegen::table::ContactAtSuction,
    suction: f64,
}

const _: fn() = || {
    fn shareable<T: Send + Sync>() {}
    shareable::<cb_suction_contact>();
};

/// Prepares the contact of radius ratio `r`, contact angle `theta_deg` and reduced suction H =
/// `suction` (dimensionless, as cb_bridge_at_suction) and stores a new handle in `*out`, which
/// the caller frees with cb_suction_contact_free. Returns CB_OK, CB_ERR_NULL, or
/// CB_ERR_INVALID (bad arguments, or outside the table's range or its valid data: the message
/// says which) with `*out` set to NULL.
///
/// # Safety
/// `table` is NULL or an open handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_suction_contact_new(
    table: *const cb_table,
    r: f64,
    theta_deg: f64,
    suction: f64,
    out: *mut *mut cb_suction_contact,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = std::ptr::null_mut();
        let t = table_ref(table)?;
        let contact = t
            .prepare_contact(r, theta_deg, suction)
            .map_err(|e| fail(CB_ERR_INVALID, e.to_string()))?;
        *out = Box::into_raw(Box::new(cb_suction_contact { contact, suction }));
        Ok(())
    })
}

/// The stable bridge of a prepared constant-suction contact at gap D* = `gap`: what
/// cb_bridge_at_suction answers for the contact's (r, theta, H) at that gap, to the last bit.
/// Overlapping grains (`gap` < 0, normal in DEM) are answered as touching (gap 0). Status
/// CB_STATUS_NO_BRIDGE beyond rupture, with `out->rupture_gap`. Returns CB_OK, CB_ERR_NULL, or
/// CB_ERR_INVALID for a gap that is NaN or infinite.
///
/// # Safety
/// `contact` is NULL or a live handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_suction_contact_bridge(
    contact: *const cb_suction_contact,
    gap: f64,
    out: *mut cb_bridge,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = cb_bridge::empty(CB_STATUS_OUT_OF_RANGE);
        let c = contact.as_ref().ok_or_else(|| fail(CB_ERR_NULL, "contact is NULL"))?;
        if !gap.is_finite() {
            return Err(fail(CB_ERR_INVALID, format!("invalid gap = {gap}: must be finite")));
        }
        *out = answer(Ok(c.contact.at(gap.max(0.0))), c.suction)?;
        Ok(())
    })
}

/// The constant-suction rupture gap D*_rupt of a prepared contact, in `*out`.
///
/// # Safety
/// `contact` is NULL or a live handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_suction_contact_rupture_gap(
    contact: *const cb_suction_contact,
    out: *mut f64,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = 0.0;
        let c = contact.as_ref().ok_or_else(|| fail(CB_ERR_NULL, "contact is NULL"))?;
        *out = c.contact.rupture_gap();
        Ok(())
    })
}

/// Frees a prepared constant-suction contact (NULL is fine).
///
/// # Safety
/// `contact` is NULL or a handle from cb_suction_contact_new not freed before.
#[no_mangle]
pub unsafe extern "C" fn cb_suction_contact_free(contact: *mut cb_suction_contact) {
    free_box(contact);
}

/// A prepared constant-volume contact: one pair, one contact angle, one liquid volume. Made by
/// cb_volume_contact_new (the exact solver: the whole family solved once, about a millisecond;
/// then tens of microseconds a gap) or by cb_volume_table_contact (a volume table: its line
/// interpolated once, then one 1-D interpolation a gap). Freed by cb_volume_contact_free;
/// immutable, so one handle may be used from many threads.
pub struct cb_volume_contact {
    source: ContactSource,
}

enum ContactSource {
    Exact(tablegen::volume::VolumeFamily),
    /// The table's line, the ratio r that converts R1 units to the caller's (r = 0: a wall,
    /// R1 units throughout) and the volume in the caller's units.
    Table(tablegen::table::volume::VolumeContact, f64, f64),
}

/// A volume table, opened by cb_volume_table_open, freed by cb_volume_table_close; immutable,
/// one handle may be shared by any number of threads.
pub struct cb_volume_table {
    table: tablegen::table::volume::VolumeTable,
}

const _: fn() = || {
    fn shareable<T: Send + Sync>() {}
    shareable::<cb_volume_table>();
    shareable::<cb_volume_contact>();
};

fn pair_for(r: f64, theta_deg: f64) -> Result<tablegen::family::Pair, Failure> {
    if r == 0.0 {
        tablegen::family::Pair::wall(theta_deg)
    } else {
        tablegen::family::Pair::spheres(r, theta_deg)
    }
    .map_err(|e| fail(CB_ERR_INVALID, e.to_string()))
}

fn finite_or_fail(b: cb_bridge) -> Result<cb_bridge, Failure> {
    let v = [b.volume, b.force, b.delta1, b.delta2, b.rupture_gap, b.suction];
    if v.iter().all(|x| x.is_finite()) {
        Ok(b)
    } else {
        Err(fail(CB_ERR_SOLVE, "non-finite bridge"))
    }
}

/// A volume table's answer (R1 units) in the caller's units: R2 for two spheres of ratio
/// `r`, R1 at a wall (`r` = 0). Bad input is a failure; outside the table or a masked stencil,
/// status CB_STATUS_OUT_OF_RANGE.
fn volume_table_answer(
    res: Result<tablegen::table::volume::VolumeTableOutcome, tablegen::table::TableError>,
    r: f64,
    volume: f64,
) -> Result<cb_bridge, Failure> {
    use tablegen::table::volume::VolumeTableOutcome as O;
    let scale = if r == 0.0 { 1.0 } else { r };
    let res = match res {
        Ok(o) => o,
        Err(tablegen::table::TableError::Input(e)) => {
            return Err(fail(CB_ERR_INVALID, e.to_string()))
        }
        Err(_) => return Ok(cb_bridge::empty(CB_STATUS_OUT_OF_RANGE)),
    };
    finite_or_fail(match res {
        O::NoBridge { rupture_gap } => {
            cb_bridge { rupture_gap: rupture_gap * scale, ..cb_bridge::empty(CB_STATUS_NO_BRIDGE) }
        }
        O::Bridge(b) if r == 0.0 => cb_bridge {
            volume,
            force: b.force,
            delta1: b.delta1,
            delta2: 0.0,
            rupture_gap: b.rupture_gap,
            suction: b.suction,
            status: CB_STATUS_BRIDGE,
        },
        O::Bridge(b) => {
            let q = b.to_r2(r);
            cb_bridge {
                volume,
                force: q.force,
                delta1: q.delta1,
                delta2: q.delta2,
                rupture_gap: q.rupture_gap,
                suction: q.suction,
                status: CB_STATUS_BRIDGE,
            }
        }
    })
}

/// The checks of a constant-volume contact's arguments (r in [0, 1] with 0 a wall, theta, a
/// positive volume), and the volume over R1^3.
fn volume_args(r: f64, theta_deg: f64, volume: f64) -> Result<f64, Failure> {
    pair_for(r, theta_deg)?;
    if !(volume > 0.0 && volume.is_finite()) {
        return Err(fail(CB_ERR_INVALID, format!("invalid volume = {volume}: must be > 0")));
    }
    Ok(if r == 0.0 { volume } else { volume / (r * r * r) })
}

/// [`cb_volume_bridge`] without the C boundary (shared by its SI twin).
fn volume_bridge(
    t: &tablegen::table::volume::VolumeTable,
    r: f64,
    gap: f64,
    theta_deg: f64,
    volume: f64,
) -> Result<cb_bridge, Failure> {
    let v1 = volume_args(r, theta_deg, volume)?;
    if gap.is_nan() {
        return Err(fail(CB_ERR_INVALID, "invalid gap = NaN"));
    }
    let scale = if r == 0.0 { 1.0 } else { r };
    volume_table_answer(t.query(r, theta_deg, v1, gap / scale), r, volume)
}

/// Prepares the constant-volume contact of spheres of radius ratio `r` in (0, 1] (lengths over
/// R2) or, with `r` = 0, of a sphere at a flat wall (lengths and volume over the sphere's
/// radius), contact angle `theta_deg` in [0, 90) and volume V* = `volume` > 0, with the exact
/// solver. On success `*out` holds the handle. Returns CB_ERR_INVALID for bad arguments,
/// CB_ERR_SOLVE when no bridge of that volume exists at contact or the family cannot be
/// followed to its rupture (never a wrong rupture gap).
///
/// # Safety
/// `out` is NULL or points to writable storage for one pointer.
#[no_mangle]
pub unsafe extern "C" fn cb_volume_contact_new(
    r: f64,
    theta_deg: f64,
    volume: f64,
    out: *mut *mut cb_volume_contact,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = std::ptr::null_mut();
        let pair = pair_for(r, theta_deg)?;
        let opts = tablegen::volume::VolumeOptions::default();
        let family =
            tablegen::volume::VolumeFamily::new(pair, volume, &opts).map_err(|e| match e {
                tablegen::SolveError::Input(e) => fail(CB_ERR_INVALID, e.to_string()),
                e => fail(CB_ERR_SOLVE, e.to_string()),
            })?;
        *out = Box::into_raw(Box::new(cb_volume_contact { source: ContactSource::Exact(family) }));
        Ok(())
    })
}

/// Opens a volume table (written by `tablegen build-volume`, e.g. tables/volume.h5) into
/// `*out`. Returns CB_OK, or CB_ERR_FILE with `*out` set to NULL.
///
/// # Safety
/// `path` is NULL or a NUL-terminated string; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_volume_table_open(
    path: *const c_char,
    out: *mut *mut cb_volume_table,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = std::ptr::null_mut();
        let path = c_path(path)?;
        let table = tablegen::table::volume::VolumeTable::load(&path)
            .map_err(|e| fail(CB_ERR_FILE, e.to_string()))?;
        *out = Box::into_raw(Box::new(cb_volume_table { table }));
        Ok(())
    })
}

/// Frees a volume table (NULL is fine).
///
/// # Safety
/// `table` is NULL or a handle from cb_volume_table_open not yet closed.
#[no_mangle]
pub unsafe extern "C" fn cb_volume_table_close(table: *mut cb_volume_table) {
    free_box(table);
}

/// Prepares a constant-volume contact from a volume table: arguments as cb_volume_contact_new
/// (r in (0, 1] with lengths over R2, or r = 0 for a wall with lengths over R1). Status
/// CB_STATUS_OUT_OF_RANGE is not used here: a contact outside the table is CB_ERR_INVALID with
/// the axis named (no handle is made).
///
/// # Safety
/// `table` is NULL or an open handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_volume_table_contact(
    table: *const cb_volume_table,
    r: f64,
    theta_deg: f64,
    volume: f64,
    out: *mut *mut cb_volume_contact,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = std::ptr::null_mut();
        let t = &table.as_ref().ok_or_else(|| fail(CB_ERR_NULL, "table is NULL"))?.table;
        let v1 = volume_args(r, theta_deg, volume)?;
        let c = t.prepare(r, theta_deg, v1).map_err(|e| fail(CB_ERR_INVALID, e.to_string()))?;
        let source = ContactSource::Table(c, r, volume);
        *out = Box::into_raw(Box::new(cb_volume_contact { source }));
        Ok(())
    })
}

/// The stable bridge of volume V* = `volume` at gap `gap` from a volume table, with one
/// interpolation (no root search), for spheres of radius ratio `r` in (0, 1] (lengths over
/// R2) or a sphere at a wall (`r` = 0, lengths over the sphere's radius; `delta2` is 0).
/// Status CB_STATUS_NO_BRIDGE beyond the constant-volume rupture (given in `rupture_gap`),
/// CB_STATUS_OUT_OF_RANGE outside the table; overlap (`gap` < 0) is answered as contact.
/// `suction` is the suction H found (any sign).
///
/// # Safety
/// `table` is NULL or an open handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_volume_bridge(
    table: *const cb_volume_table,
    r: f64,
    gap: f64,
    theta_deg: f64,
    volume: f64,
    out: *mut cb_bridge,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = cb_bridge::empty(CB_STATUS_OUT_OF_RANGE);
        let t = &table.as_ref().ok_or_else(|| fail(CB_ERR_NULL, "table is NULL"))?.table;
        *out = volume_bridge(t, r, gap, theta_deg, volume)?;
        Ok(())
    })
}

/// cb_volume_bridge in SI units: radii `r1_m`, `r2_m` in m (either order; `r2_m` = +infinity
/// for a sphere of radius `r1_m` at a flat wall), gap `gap_m` (m, overlap answered as contact),
/// contact angle `theta_deg`, surface tension `sigma` (N/m), liquid volume `volume_m3`.
///
/// # Safety
/// `table` is NULL or an open handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_volume_bridge_si(
    table: *const cb_volume_table,
    r1_m: f64,
    r2_m: f64,
    gap_m: f64,
    theta_deg: f64,
    sigma: f64,
    volume_m3: f64,
    out: *mut cb_bridge_si,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = cb_bridge::empty(CB_STATUS_OUT_OF_RANGE).si(1.0, 1.0);
        for (name, x) in [("r1_m", r1_m), ("sigma", sigma), ("volume_m3", volume_m3)] {
            if !(x > 0.0 && x.is_finite()) {
                return Err(fail(CB_ERR_INVALID, format!("invalid {name} = {x}: must be > 0")));
            }
        }
        if !(r2_m > 0.0) || r2_m.is_nan() {
            return Err(fail(CB_ERR_INVALID, format!("invalid r2_m = {r2_m}: must be > 0")));
        }
        if gap_m.is_nan() || gap_m.is_infinite() {
            return Err(fail(CB_ERR_INVALID, format!("invalid gap_m = {gap_m}")));
        }
        let wall = r2_m.is_infinite();
        let (small, large) =
            if wall { (r1_m, f64::INFINITY) } else { (r1_m.min(r2_m), r1_m.max(r2_m)) };
        let (r, unit) = if wall { (0.0, small) } else { (small / large, large) };
        let v = volume_m3 / unit.powi(3);
        let g = gap_m / unit;
        let t = &table.as_ref().ok_or_else(|| fail(CB_ERR_NULL, "table is NULL"))?.table;
        let si = volume_bridge(t, r, g, theta_deg, v)?.si(unit, sigma);
        if ![si.volume_m3, si.force_n, si.rupture_gap_m, si.suction_pa]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err(fail(
                CB_ERR_INVALID,
                "the SI answer overflows: radii or sigma out of range",
            ));
        }
        *out = si;
        Ok(())
    })
}

/// The stable bridge of a prepared contact at gap `gap` (dimensionless, as the contact was
/// prepared). Overlapping bodies (`gap` < 0, normal in DEM) are answered as touching (gap 0).
/// Status CB_STATUS_NO_BRIDGE beyond the constant-volume rupture gap (given in
/// `out->rupture_gap` in every answer); `out->suction` is the suction H found (any sign).
/// At a wall `delta2` is 0.
///
/// # Safety
/// `contact` is NULL or a live handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_volume_contact_bridge(
    contact: *const cb_volume_contact,
    gap: f64,
    out: *mut cb_bridge,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = cb_bridge::empty(CB_STATUS_OUT_OF_RANGE);
        let c = contact.as_ref().ok_or_else(|| fail(CB_ERR_NULL, "contact is NULL"))?;
        if gap.is_nan() {
            return Err(fail(CB_ERR_INVALID, "invalid gap = NaN"));
        }
        *out = match &c.source {
            ContactSource::Table(line, r, volume) => {
                let scale = if *r == 0.0 { 1.0 } else { *r };
                volume_table_answer(line.bridge(gap / scale), *r, *volume)?
            }
            ContactSource::Exact(fam) => {
                let d_rupt = fam.rupture_gap();
                let res = fam.solve(gap.max(0.0)).map_err(|e| fail(CB_ERR_SOLVE, e.to_string()))?;
                match res {
                    tablegen::volume::VolumeOutcome::Bridge(b) => {
                        let m = &b.member;
                        finite_or_fail(cb_bridge {
                            volume: m.volume,
                            force: m.force,
                            delta1: m.delta1.to_degrees(),
                            delta2: m.delta2.map_or(0.0, f64::to_degrees),
                            rupture_gap: d_rupt,
                            suction: m.h,
                            status: CB_STATUS_BRIDGE,
                        })?
                    }
                    tablegen::volume::VolumeOutcome::NoBridge(_) => {
                        cb_bridge { rupture_gap: d_rupt, ..cb_bridge::empty(CB_STATUS_NO_BRIDGE) }
                    }
                }
            }
        };
        Ok(())
    })
}

/// The constant-volume rupture gap of a prepared contact (hosts size their neighbour
/// cut-offs with it), in `*out`.
///
/// # Safety
/// `contact` is NULL or a live handle; `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_volume_contact_rupture_gap(
    contact: *const cb_volume_contact,
    out: *mut f64,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = 0.0;
        let c = contact.as_ref().ok_or_else(|| fail(CB_ERR_NULL, "contact is NULL"))?;
        *out = match &c.source {
            ContactSource::Exact(fam) => fam.rupture_gap(),
            ContactSource::Table(line, r, _) => {
                line.rupture_gap() * if *r == 0.0 { 1.0 } else { *r }
            }
        };
        Ok(())
    })
}

/// Frees a prepared contact (NULL is fine).
///
/// # Safety
/// `contact` is NULL or a handle from cb_volume_contact_new or cb_volume_table_contact not
/// freed before.
#[no_mangle]
pub unsafe extern "C" fn cb_volume_contact_free(contact: *mut cb_volume_contact) {
    free_box(contact);
}

/// The stable bridge between a sphere and a flat wall at constant suction, from the exact
/// solver (no table): gap `gap`, suction H1 = `suction` and the answer all over the sphere's
/// radius R (F* = F/(2 pi sigma R), V* = V/R^3), contact angle `theta_deg` on both. `delta2` is
/// 0; `rupture_gap` is the constant-suction rupture gap. About 0.1 ms a call: a host calls it
/// when a wall contact's suction or gap changes, or tabulates it itself.
///
/// # Safety
/// `out` is NULL or points to writable storage.
#[no_mangle]
pub unsafe extern "C" fn cb_wall_bridge_at_suction(
    gap: f64,
    theta_deg: f64,
    suction: f64,
    out: *mut cb_bridge,
) -> c_int {
    guard(|| {
        let out = out_ref(out, "out")?;
        *out = cb_bridge::empty(CB_STATUS_OUT_OF_RANGE);
        if gap.is_nan() {
            return Err(fail(CB_ERR_INVALID, "invalid gap = NaN"));
        }
        let pair = pair_for(0.0, theta_deg)?;
        let fam =
            tablegen::family::SuctionFamily::new(pair, suction, 1e-16).map_err(|e| match e {
                tablegen::SolveError::Input(e) => fail(CB_ERR_INVALID, e.to_string()),
                e => fail(CB_ERR_SOLVE, e.to_string()),
            })?;
        let d = fam.rupture_gap();
        *out = match fam.solve(gap.max(0.0)).map_err(|e| fail(CB_ERR_SOLVE, e.to_string()))? {
            None => cb_bridge { rupture_gap: d, suction, ..cb_bridge::empty(CB_STATUS_NO_BRIDGE) },
            Some(m) => finite_or_fail(cb_bridge {
                volume: m.volume,
                force: m.force,
                delta1: m.delta1.to_degrees(),
                delta2: 0.0,
                rupture_gap: d,
                suction,
                status: CB_STATUS_BRIDGE,
            })?,
        };
        Ok(())
    })
}
