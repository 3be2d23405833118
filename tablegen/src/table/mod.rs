//! Bridge tables: one data set type that is built, saved, loaded and evaluated (after CoolProp's
//! tabular backends), and that records how it was made.
//!
//! Axes: r (uniform in ln r), theta (uniform, degrees; one node = a single contact angle), H
//! (uniform in ln H) and the gap coordinate s = sqrt(1 - D*/D*_rupt) in [0, 1] (s = 0 at
//! rupture, 1 at contact). Near the fold V*, F* and the filling angles have a square-root
//! singularity in D*; in s they are smooth, so a cubic in s holds them to the last per cent
//! before rupture. D*_rupt(r, theta, H) is a table of its own, on a grid `rupture_refine` times
//! finer along each axis: near the fold an error e in D*_rupt moves s by about e/(2s), so the
//! rupture gap must be known far better than the other quantities (and it is only a 3D table).
//! Stored quantities: ln V*, ln F*, delta1, delta2 (degrees) per node, ln D*_rupt per (r, theta,
//! H); logarithms keep the relative accuracy uniform over the decades of H.
//! A mask marks nodes where the exact solver failed (values there are 0, never NaN); a query
//! whose stencil touches a masked node answers [`TableError::Masked`], never a guess.

mod at_volume;
pub mod build;
mod grid;
pub mod interp;
pub mod io;
mod prepared;
mod reach;
pub mod scene;
mod slab;
pub mod volume;

pub use at_volume::VolumeOutcome;
pub use grid::{preset, GridAxis, TableSpec, Transform};
pub use reach::{bridge_reach, max_bridge_reach};
pub use slab::Slab;

use crate::geometry::InputError;
use interp::{stencil, Stencil};
pub use prepared::ContactAtSuction;
use std::fmt;

/// Quantities stored per 4D node, in this order.
pub const QUANTITIES: [&str; 4] = ["ln_volume", "ln_force", "delta1_deg", "delta2_deg"];

/// How a table was made (stored as HDF5 attributes).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Provenance {
    /// Generator name and version.
    pub generator: String,
    /// The command line that built it.
    pub command: String,
    /// Quadrature bound and root tolerance of the solver.
    pub solver: String,
}

/// Measured interpolation error of one quantity at held-out points.
#[derive(Clone, Debug, PartialEq)]
pub struct ErrorStat {
    /// Quantity (volume, force, delta1, delta2, rupture_gap).
    pub quantity: String,
    /// Held-out points compared.
    pub points: usize,
    /// Largest relative error.
    pub max: f64,
    /// Median relative error.
    pub median: f64,
    /// 99th percentile.
    pub p99: f64,
}

/// Error statistics of five quantities over points (`None`: the table or the exact solver gave
/// no answer there, counted as "failures"): one definition for suction and volume tables.
pub fn error_stats(names: [&str; 5], errs: &[Option<[f64; 5]>]) -> Vec<ErrorStat> {
    let ok: Vec<[f64; 5]> = errs.iter().flatten().copied().collect();
    let mut out: Vec<ErrorStat> = (0..5)
        .map(|k| {
            let mut v: Vec<f64> = ok.iter().map(|e| e[k]).collect();
            v.sort_by(f64::total_cmp);
            // No points: zeros with points = 0 (the file holds no NaN).
            let at = |p: f64| {
                if v.is_empty() {
                    0.0
                } else {
                    v[((v.len() - 1) as f64 * p).round() as usize]
                }
            };
            ErrorStat {
                quantity: names[k].into(),
                points: v.len(),
                max: v.last().copied().unwrap_or(0.0),
                median: at(0.5),
                p99: at(0.99),
            }
        })
        .collect();
    out.push(ErrorStat {
        quantity: "failures".into(),
        points: errs.len() - ok.len(),
        max: 0.0,
        median: 0.0,
        p99: 0.0,
    });
    out
}

/// A bridge table.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Grid and order.
    pub spec: TableSpec,
    /// Node values, `QUANTITIES.len()` per node, nodes in (r, theta, H, s) row-major order.
    pub data: Vec<f64>,
    /// Per node: 0 valid, 1 the exact solver failed there, 2 not computed (in a shard).
    pub mask: Vec<u8>,
    /// ln D*_rupt on the refined grid ([`TableSpec::rupture_axes`]).
    pub rupture: Vec<f64>,
    /// Per D*_rupt node: 0 valid, 1 the fold could not be found.
    pub rupture_mask: Vec<u8>,
    /// How it was made.
    pub provenance: Provenance,
    /// Measured interpolation errors (empty until checked).
    pub check: Vec<ErrorStat>,
    /// `Some((k, n))` for shard k of n of a build (1-based), not a usable table until merged.
    pub shard: Option<(usize, usize)>,
    /// Coordinate maps of the (r, theta, H) axes and whether any node is masked (data,
    /// rupture), computed on first use.
    pub(crate) maps: std::sync::OnceLock<([AxisMap; 3], bool, bool)>,
}

/// The affine map from an axis coordinate (x or ln x) to the fractional node index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct AxisMap {
    axis: GridAxis,
    a: f64,
    scale: f64,
}

impl AxisMap {
    fn new(axis: &GridAxis) -> Self {
        let (a, b) = (axis.coord(axis.lo), axis.coord(axis.hi));
        let scale = if axis.n > 1 { (axis.n - 1) as f64 / (b - a) } else { 0.0 };
        AxisMap { axis: *axis, a, scale }
    }

    /// Fractional node index of `x`, as [`GridAxis::locate`], with one ln at most.
    #[inline]
    fn locate(&self, x: f64) -> Result<f64, TableError> {
        let ax = &self.axis;
        let out = || TableError::OutOfRange { axis: ax.name, value: x, range: (ax.lo, ax.hi) };
        if ax.n == 1 {
            let tol = 1e-9 * ax.lo.abs().max(1e-9);
            return if (x - ax.lo).abs() <= tol { Ok(0.0) } else { Err(out()) };
        }
        self.locate_coord(ax.coord(x)).ok_or_else(out)
    }

    /// The fractional node index of axis coordinate `c` (x or ln x) on an axis of two nodes
    /// or more, `None` outside it.
    #[inline]
    fn locate_coord(&self, c: f64) -> Option<f64> {
        let last = (self.axis.n - 1) as f64;
        let t = (c - self.a) * self.scale;
        let slack = 1e-12 * last + 1e-12;
        (t >= -slack && t <= last + slack).then(|| t.clamp(0.0, last))
    }
}

/// The interpolation stencils of one (r, theta) pair (see [`Table::prepare`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairStencil {
    r: interp::Stencil,
    theta: interp::Stencil,
    rupture_r: interp::Stencil,
    rupture_theta: interp::Stencil,
    at: (f64, f64),
}

/// A bridge interpolated from a table (dimensionless, as [`crate::Bridge`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableBridge {
    /// V*.
    pub volume: f64,
    /// F*.
    pub force: f64,
    /// delta1, degrees.
    pub delta1: f64,
    /// delta2, degrees.
    pub delta2: f64,
    /// D*_rupt at (r, theta, H).
    pub rupture_gap: f64,
}

/// What a table answers when the query is inside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TableOutcome {
    /// A bridge.
    Bridge(TableBridge),
    /// Beyond rupture: no bridge (D* > D*_rupt).
    NoBridge {
        /// D*_rupt at (r, theta, H).
        rupture_gap: f64,
    },
}

/// Why a table could not answer.
#[derive(Clone, Debug, PartialEq)]
pub enum TableError {
    /// Bad input (non-finite, r outside (0, 1], negative gap).
    Input(InputError),
    /// Outside the table's range on an axis.
    OutOfRange {
        /// Axis name.
        axis: &'static str,
        /// The value asked for.
        value: f64,
        /// The table's range on that axis.
        range: (f64, f64),
    },
    /// The stencil touches a node where the exact solver failed when the table was built.
    Masked {
        /// Where.
        at: String,
    },
}

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TableError::Input(e) => write!(f, "{e}"),
            TableError::OutOfRange { axis, value, range } => write!(
                f,
                "{axis} = {} is outside the table's range [{}, {}]",
                crate::geometry::num(*value),
                range.0,
                range.1
            ),
            TableError::Masked { at } => {
                write!(f, "the table has no valid data near {at} (the solver failed there)")
            }
        }
    }
}

impl std::error::Error for TableError {}

impl Table {
    /// An empty (all-masked) table for `spec`.
    pub fn empty(spec: TableSpec, provenance: Provenance) -> Self {
        Table {
            spec,
            data: vec![0.0; spec.nodes() * QUANTITIES.len()],
            mask: vec![1; spec.nodes()],
            rupture: vec![0.0; spec.rupture_nodes()],
            rupture_mask: vec![1; spec.rupture_nodes()],
            provenance,
            check: Vec::new(),
            shard: None,
            maps: std::sync::OnceLock::new(),
        }
    }

    fn cache(&self) -> &([AxisMap; 3], bool, bool) {
        self.maps.get_or_init(|| {
            let s = &self.spec;
            (
                [AxisMap::new(&s.r), AxisMap::new(&s.theta), AxisMap::new(&s.h)],
                self.mask.iter().any(|&m| m != 0),
                self.rupture_mask.iter().any(|&m| m != 0),
            )
        })
    }

    fn maps(&self) -> &[AxisMap; 3] {
        &self.cache().0
    }

    /// Fractional node positions of (r, theta, H) on the data grid.
    #[inline]
    fn positions(&self, r: f64, theta: f64, h: f64) -> Result<[f64; 3], TableError> {
        let m = self.maps();
        Ok([m[0].locate(r)?, m[1].locate(theta)?, m[2].locate(h)?])
    }

    /// The table at one contact angle (a theta axis of one node), for scenes with a single
    /// angle: queries then interpolate in three dimensions, not four. At a theta node the slice
    /// holds that node's values exactly.
    ///
    /// # Errors
    /// Theta outside the table. Masked neighbourhoods stay masked in the slice.
    pub fn slice_theta(&self, theta: f64) -> Result<Table, TableError> {
        let s = &self.spec;
        let t = self.maps()[1].locate(theta)?;
        let st = stencil(t, s.theta.n, s.order);
        let mut spec = *s;
        spec.theta = GridAxis { lo: theta, hi: theta, n: 1, ..s.theta };
        let mut out = Table::empty(spec, self.provenance.clone());
        out.check = self.check.clone();
        let ns = s.s.n;
        for ir in 0..s.r.n {
            for ih in 0..s.h.n {
                for k in 0..ns {
                    let node_out = spec.line(ir, 0, ih) * ns + k;
                    let mut acc = [0.0; 4];
                    let mut masked = 0;
                    for b in 0..st.len {
                        let node = s.line(ir, st.start + b, ih) * ns + k;
                        masked |= self.mask[node];
                        for (q, a) in acc.iter_mut().enumerate() {
                            *a += st.w[b] * self.data[node * 4 + q];
                        }
                    }
                    out.mask[node_out] = masked.min(1);
                    let v = if masked == 0 { acc } else { [0.0; 4] };
                    out.data[node_out * 4..node_out * 4 + 4].copy_from_slice(&v);
                }
            }
        }
        let [ra, ta, ha] = s.rupture_axes();
        let rs = stencil(t * s.rupture_refine as f64, ta.n, s.order);
        for ir in 0..ra.n {
            for ih in 0..ha.n {
                let (mut acc, mut masked) = (0.0, 0);
                for b in 0..rs.len {
                    let l = s.rupture_index(ir, rs.start + b, ih);
                    masked |= self.rupture_mask[l];
                    acc += rs.w[b] * self.rupture[l];
                }
                let l = spec.rupture_index(ir, 0, ih);
                out.rupture_mask[l] = masked.min(1);
                out.rupture[l] = if masked == 0 { acc } else { 0.0 };
            }
        }
        Ok(out)
    }

    /// D*_rupt at (r, theta, H).
    ///
    /// # Errors
    /// Out of range or masked.
    pub fn rupture_gap(&self, r: f64, theta: f64, h: f64) -> Result<f64, TableError> {
        let pos = self.positions(r, theta, h)?;
        self.rupture_at(pos, (r, theta, h))
    }

    /// D*_rupt at data-grid positions `pos` (the refined grid's positions are k times these).
    #[inline]
    fn rupture_at(&self, pos: [f64; 3], at: (f64, f64, f64)) -> Result<f64, TableError> {
        let ax = self.spec.rupture_axes();
        let k = self.spec.rupture_refine as f64;
        let o = self.spec.order;
        let st = [
            stencil(pos[0] * k, ax[0].n, o),
            stencil(pos[1] * k, ax[1].n, o),
            stencil(pos[2] * k, ax[2].n, o),
        ];
        self.rupture_from(&st, at)
    }

    /// D*_rupt from stencils on the refined (r, theta, H) grid.
    #[inline(always)]
    fn rupture_from(&self, st: &[Stencil; 3], at: (f64, f64, f64)) -> Result<f64, TableError> {
        self.ln_rupture_from(st, at).map(f64::exp)
    }

    /// ln D*_rupt from stencils on the refined (r, theta, H) grid: the one rupture interpolation.
    #[inline(always)]
    fn ln_rupture_from(&self, st: &[Stencil; 3], at: (f64, f64, f64)) -> Result<f64, TableError> {
        let any_masked = self.cache().2;
        let [_, ta, ha] = self.spec.rupture_axes(); // strides of rupture_index, once
        let mut acc = 0.0;
        for a in 0..st[0].len {
            for b in 0..st[1].len {
                let w2 = st[0].w[a] * st[1].w[b];
                let base = ((st[0].start + a) * ta.n + st[1].start + b) * ha.n + st[2].start;
                let line = base..base + st[2].len;
                if any_masked && self.rupture_mask[line.clone()].iter().any(|&m| m != 0) {
                    return Err(TableError::Masked {
                        at: format!("r = {}, theta = {}, H = {} (rupture gap)", at.0, at.1, at.2),
                    });
                }
                for (w, v) in st[2].w[..st[2].len].iter().zip(&self.rupture[line]) {
                    acc += w2 * w * v;
                }
            }
        }
        Ok(acc)
    }

    /// The stable bridge at (r, D*, theta in degrees, H), interpolated.
    ///
    /// # Errors
    /// Bad input, out of the table's range, or a masked neighbourhood (never a silent zero).
    ///
    /// ```
    /// use tablegen::table::{build::build, Provenance, TableOutcome, TableSpec};
    /// let spec = TableSpec::new((0.5, 1.0, 4), (20.0, 20.0, 1), (10.0, 100.0, 5), 6, 4);
    /// let table = build(&spec, Provenance::default(), None).unwrap();
    /// let TableOutcome::Bridge(b) = table.query(0.7, 0.001, 20.0, 30.0).unwrap() else { panic!() };
    /// assert!(b.volume > 0.0 && b.force > 0.0);
    /// assert!(table.query(0.7, 0.001, 30.0, 30.0).is_err()); // another contact angle
    /// ```
    pub fn query(&self, r: f64, gap: f64, theta: f64, h: f64) -> Result<TableOutcome, TableError> {
        use crate::units::domain;
        domain::r(r)
            .and(domain::gap(gap))
            .and(domain::theta_deg(theta))
            .and(domain::h(h))
            .map_err(TableError::Input)?;
        let p = self.prepare(r, theta)?;
        self.query_prepared(&p, gap, h)
    }

    /// The stencils of a (r, theta) pair, to query many suctions and gaps of one grain pair
    /// without recomputing them (the retention curve's inner loop).
    ///
    /// # Errors
    /// r or theta outside the table.
    pub fn prepare(&self, r: f64, theta: f64) -> Result<PairStencil, TableError> {
        let m = self.maps();
        let (tr, tt) = (m[0].locate(r)?, m[1].locate(theta)?);
        let (sp, k) = (&self.spec, self.spec.rupture_refine as f64);
        let ax = sp.rupture_axes();
        Ok(PairStencil {
            r: stencil(tr, sp.r.n, sp.order),
            theta: stencil(tt, sp.theta.n, sp.order),
            rupture_r: stencil(tr * k, ax[0].n, sp.order),
            rupture_theta: stencil(tt * k, ax[1].n, sp.order),
            at: (r, theta),
        })
    }

    /// [`Table::query`] for a prepared (r, theta) pair.
    ///
    /// # Errors
    /// H out of range, or a masked neighbourhood.
    pub fn query_prepared(
        &self,
        p: &PairStencil,
        gap: f64,
        h: f64,
    ) -> Result<TableOutcome, TableError> {
        let sp = &self.spec;
        let (maps, any_masked, _) = self.cache();
        let any_masked = *any_masked;
        let th = maps[2].locate(h)?;
        let (r, theta) = p.at;
        // Rupture gap on the refined grid.
        let sh = stencil(th * sp.rupture_refine as f64, sp.rupture_axes()[2].n, sp.order);
        let d_rupt = self.rupture_from(&[p.rupture_r, p.rupture_theta, sh], (r, theta, h))?;
        if gap > d_rupt {
            return Ok(TableOutcome::NoBridge { rupture_gap: d_rupt });
        }
        let sth = stencil(th, sp.h.n, sp.order);
        let ss = s_stencil(sp, gap, d_rupt);
        if any_masked {
            let ns = sp.s.n;
            for a in 0..p.r.len {
                for b in 0..p.theta.len {
                    for c in 0..sth.len {
                        let l = sp.line(p.r.start + a, p.theta.start + b, sth.start + c);
                        let base = l * ns + ss.start;
                        if self.mask[base..base + ss.len].iter().any(|&m| m != 0) {
                            return Err(TableError::Masked {
                                at: format!("r = {r}, theta = {theta}, H = {h}, D* = {gap}"),
                            });
                        }
                    }
                }
            }
        }
        // The stencil's s nodes collapsed along r, theta and H, then weighed in s: the order of
        // `ContactAtSuction`, so that a prepared contact answers these bits.
        let lines = collapse(&self.data, sp, p, &sth, &ss);
        let mut acc = [0.0f64; 4];
        for (w, v) in ss.w[..ss.len].iter().zip(&lines) {
            for q in 0..4 {
                acc[q] += w * v[q];
            }
        }
        Ok(bridge_of(acc, d_rupt))
    }
}
/// The `ss.len` s nodes from `ss.start` of the lines of the (r, theta, H) stencils, each
/// quantity summed with the tensor-product weights in the order r, theta, H (the order of
/// [`Table::prepare_contact`]). With AVX where the CPU has it (chosen at run time; the same
/// additions and products in the same order, so the same bits: no fused multiply-add).
#[inline]
fn collapse(
    data: &[f64],
    sp: &TableSpec,
    p: &PairStencil,
    sth: &Stencil,
    ss: &Stencil,
) -> [[f64; 4]; 6] {
    #[cfg(target_arch = "x86_64")]
    {
        use std::sync::atomic::{AtomicU8, Ordering};
        static AVX: AtomicU8 = AtomicU8::new(0);
        let mut f = AVX.load(Ordering::Relaxed);
        if f == 0 {
            f = if std::arch::is_x86_feature_detected!("avx") { 2 } else { 1 };
            AVX.store(f, Ordering::Relaxed);
        }
        if f == 2 {
            // SAFETY: the CPU has AVX (checked above).
            return unsafe { collapse_avx(data, sp, p, sth, ss) };
        }
    }
    collapse_body(data, sp, p, sth, ss)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn collapse_avx(
    data: &[f64],
    sp: &TableSpec,
    p: &PairStencil,
    sth: &Stencil,
    ss: &Stencil,
) -> [[f64; 4]; 6] {
    collapse_body(data, sp, p, sth, ss)
}

#[inline(always)]
fn collapse_body(
    data: &[f64],
    sp: &TableSpec,
    p: &PairStencil,
    sth: &Stencil,
    ss: &Stencil,
) -> [[f64; 4]; 6] {
    match ss.len {
        1 => collapse_l::<1>(data, sp, p, sth, ss.start),
        2 => collapse_l::<2>(data, sp, p, sth, ss.start),
        3 => collapse_l::<3>(data, sp, p, sth, ss.start),
        4 => collapse_l::<4>(data, sp, p, sth, ss.start),
        5 => collapse_l::<5>(data, sp, p, sth, ss.start),
        _ => collapse_l::<6>(data, sp, p, sth, ss.start),
    }
}

#[inline(always)]
fn collapse_l<const L: usize>(
    data: &[f64],
    sp: &TableSpec,
    p: &PairStencil,
    sth: &Stencil,
    s0: usize,
) -> [[f64; 4]; 6] {
    let mut out = [[0.0f64; 4]; 6];
    let ns = sp.s.n;
    for a in 0..p.r.len {
        for b in 0..p.theta.len {
            let w2 = p.r.w[a] * p.theta.w[b];
            for c in 0..sth.len {
                let w = w2 * sth.w[c];
                let base = (sp.line(p.r.start + a, p.theta.start + b, sth.start + c) * ns + s0) * 4;
                let src = &data[base..base + 4 * L]; // one bounds check per line
                for (d, o) in out.iter_mut().enumerate().take(L) {
                    for q in 0..4 {
                        o[q] += w * src[4 * d + q];
                    }
                }
            }
        }
    }
    out
}

/// The stencil along the gap coordinate s = sqrt(1 - D*/D*_rupt) of a bridge below rupture.
#[inline(always)]
fn s_stencil(spec: &TableSpec, gap: f64, d_rupt: f64) -> Stencil {
    let s = (1.0 - gap / d_rupt).max(0.0).sqrt();
    stencil(s * (spec.s.n - 1) as f64, spec.s.n, spec.order)
}

/// Adds `w` times the s-stencil's nodes of one line, `q` (4 quantities per node, from the
/// stencil's first node), to `acc`.
#[inline(always)]
fn add_line(acc: &mut [f64; 4], w: f64, q: &[f64], ss: &Stencil) {
    for (d, node) in q.chunks_exact(4).take(ss.len).enumerate() {
        let wd = w * ss.w[d];
        for k in 0..4 {
            acc[k] += wd * node[k];
        }
    }
}

/// The interpolated bridge from the accumulated (ln V*, ln F*, delta1, delta2).
#[inline(always)]
fn bridge_of(acc: [f64; 4], d_rupt: f64) -> TableOutcome {
    TableOutcome::Bridge(TableBridge {
        volume: acc[0].exp(),
        force: acc[1].exp(),
        delta1: acc[2],
        delta2: acc[3],
        rupture_gap: d_rupt,
    })
}
