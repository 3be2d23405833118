//! Volume-indexed tables: the constant-volume bridge family (what DEM codes stretch) on a grid of
//! (r, theta, V/R1^3, s), answered with one interpolation and no root search.
//!
//! Key decision: the table is written in units of the **smaller** sphere's radius R1 (gap D/R1,
//! volume V/R1^3, force F/(2 pi sigma R1), suction s R1/sigma, contact radius on the second body
//! over R1). In those units a sphere at a flat wall is the limit r -> 0 of two spheres, so the
//! r axis runs over [0, 1] with the wall at r = 0 and every sphere–sphere and sphere–wall
//! contact is one interpolation in the same table. Callers in the project's R2 convention
//! convert with [`VolumeTableBridge::to_r2`]. The gap coordinate is q with
//! s = sqrt(1 - D/D_rupt) = 1 - (1 - q)^2: near rupture q ~ s/2 makes the square-root fold
//! smooth (as s does in the suction tables), near contact D/D_rupt ~ 2 (1 - q)^2 clusters the
//! nodes where the force of a small bridge falls fastest. The rupture gap itself is stored on
//! the (r, theta, V) grid.
//!
//! The grid is uniform in rho = sqrt(1 - r) (r = 1 - rho^2) and in w = sqrt(theta_deg): the
//! rupture gap approaches the equal-sphere branch point like sqrt(1 - r), and near theta = 0 it
//! bends on a scale of a few degrees (where the second contact line passes the double root of
//! its force condition); both become smooth in these coordinates.
//!
//! Quantities per node: asinh(H1), asinh(F1/1e-4) (logarithmic for F1 >> 1e-4, smooth through
//! zero: large bulging bridges can push), delta1 in degrees, ln of the second contact radius.

use super::interp::{stencil, Stencil};
use super::{ErrorStat, GridAxis, Provenance, TableError, Transform};
use crate::family::Pair;
use crate::geometry::InputError;
use crate::volume::{VolumeFamily, VolumeOptions, VolumeOutcome};
use rayon::prelude::*;
use std::path::Path;

/// Quantities stored per node, in this order.
pub const VOLUME_QUANTITIES: [&str; 4] =
    ["asinh_suction", "asinh_force_1e4", "delta1_deg", "ln_contact_radius2"];

/// Scale of the force transform asinh(F1 / FORCE_SCALE).
const FORCE_SCALE: f64 = 1e-4;

/// The grid of a volume table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeSpec {
    /// rho = sqrt(1 - r) (linear in [0, 1]; rho = 0 equal spheres, rho = 1 a sphere at a wall).
    pub r: GridAxis,
    /// w = sqrt(theta in degrees) (linear).
    pub theta: GridAxis,
    /// Volume over R1^3 (ln-uniform).
    pub v: GridAxis,
    /// q in [0, 1] (linear) with sqrt(1 - D/D_rupt) = 1 - (1 - q)^2: 0 at rupture, 1 at contact.
    pub s: GridAxis,
    /// Interpolation order along each axis (2..=6).
    pub order: usize,
}

impl VolumeSpec {
    /// A grid: `n_r` nodes of rho over r in [0, 1], (theta_max in degrees, n) in sqrt(theta),
    /// (lo, hi, n) for V/R1^3, `n_s` gap nodes, order `order`.
    pub fn new(
        n_r: usize,
        theta: (f64, usize),
        v: (f64, f64, usize),
        n_s: usize,
        order: usize,
    ) -> Self {
        let r = (0.0, 1.0, n_r);
        let theta = (0.0, theta.0.sqrt(), theta.1);
        let ax = |name, transform, (lo, hi, n): (f64, f64, usize)| GridAxis {
            name,
            transform,
            lo,
            hi,
            n,
        };
        VolumeSpec {
            r: ax("rho", Transform::Linear, r),
            theta: ax("sqrt_theta_deg", Transform::Linear, theta),
            v: ax("volume_r1", Transform::Ln, v),
            s: ax("q", Transform::Linear, (0.0, 1.0, n_s)),
            order,
        }
    }

    /// Checks the grid.
    ///
    /// # Errors
    /// When an axis is invalid, r is outside [0, 1], theta outside [0, 90), the order outside
    /// 2..=6 or an axis has fewer nodes than the order.
    pub fn validate(&self) -> Result<(), String> {
        for a in [&self.r, &self.theta, &self.v, &self.s] {
            a.validate()?;
            if a.n < self.order {
                return Err(format!("axis {} has {} nodes, fewer than the order", a.name, a.n));
            }
        }
        if !(self.r.lo >= 0.0 && self.r.hi <= 1.0) {
            return Err("the rho axis must lie in [0, 1]".into());
        }
        if !(self.theta.lo >= 0.0 && self.theta.hi * self.theta.hi < 90.0) {
            return Err("the theta axis must lie in [0, 90) degrees".into());
        }
        if !(2..=6).contains(&self.order) {
            return Err(format!("interpolation order {} is not in 2..=6", self.order));
        }
        Ok(())
    }

    /// Lines (r, theta, V): one constant-volume family each.
    pub fn lines(&self) -> usize {
        self.r.n * self.theta.n * self.v.n
    }

    /// Nodes.
    pub fn nodes(&self) -> usize {
        self.lines() * self.s.n
    }

    fn line(&self, ir: usize, it: usize, iv: usize) -> usize {
        (ir * self.theta.n + it) * self.v.n + iv
    }

    /// (r, theta in degrees, V/R1^3) at a line's nodes.
    pub fn physical(&self, ir: usize, it: usize, iv: usize) -> (f64, f64, f64) {
        let (rho, w) = (self.r.node(ir), self.theta.node(it));
        ((1.0 - rho * rho).clamp(0.0, 1.0), w * w, self.v.node(iv))
    }

    fn line_coords(&self, l: usize) -> (usize, usize, usize) {
        (l / (self.theta.n * self.v.n), (l / self.v.n) % self.theta.n, l % self.v.n)
    }
}

/// The named volume-table grids.
///
/// # Errors
/// An unknown name.
pub fn volume_preset(name: &str) -> Result<VolumeSpec, String> {
    match name {
        // 21 nodes of sqrt(1 - r) from equal spheres to the wall, 17 of sqrt(theta) to 60 deg,
        // four volumes a decade from 1e-6 to 1e-1 R1^3, 24 gap nodes.
        "default" => Ok(VolumeSpec::new(21, (60.0, 17), (1e-6, 1e-1, 21), 24, 6)),
        "small" => Ok(VolumeSpec::new(11, (60.0, 9), (1e-6, 1e-1, 11), 12, 4)),
        _ => Err(format!("unknown volume preset {name:?} (default, small)")),
    }
}

/// A bridge from a volume table, in R1 units (see the module's note).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeTableBridge {
    /// H1 = s R1 / sigma (any sign).
    pub suction: f64,
    /// F1 = F / (2 pi sigma R1), attractive positive.
    pub force: f64,
    /// Filling angle on sphere 1, degrees.
    pub delta1: f64,
    /// Contact radius on the second body over R1.
    pub contact_radius2: f64,
    /// The constant-volume rupture gap over R1.
    pub rupture_gap: f64,
}

/// The same bridge in the project's R2 convention (lengths over R2, H = s R2/sigma,
/// F* = F/(2 pi sigma R2)), for two spheres of ratio r > 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct R2Bridge {
    /// H = s R2 / sigma.
    pub suction: f64,
    /// F* = F / (2 pi sigma R2).
    pub force: f64,
    /// delta1, degrees.
    pub delta1: f64,
    /// delta2, degrees.
    pub delta2: f64,
    /// D*_rupt over R2.
    pub rupture_gap: f64,
}

impl VolumeTableBridge {
    /// In R2 units for spheres of ratio `r` > 0 (delta2 from the contact radius, below 90 deg).
    pub fn to_r2(&self, r: f64) -> R2Bridge {
        R2Bridge {
            suction: self.suction / r,
            force: self.force * r,
            delta1: self.delta1,
            delta2: (self.contact_radius2 * r).min(1.0).asin().to_degrees(),
            rupture_gap: self.rupture_gap * r,
        }
    }
}

/// What a volume table answers inside its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VolumeTableOutcome {
    /// A bridge.
    Bridge(VolumeTableBridge),
    /// Beyond the constant-volume rupture (gap over R1 given).
    NoBridge {
        /// The rupture gap over R1.
        rupture_gap: f64,
    },
}

/// A constant-volume bridge table: built, saved, loaded and evaluated (see the module's note).
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeTable {
    /// The grid.
    pub spec: VolumeSpec,
    /// Node values, 4 per node, s fastest.
    pub data: Vec<f64>,
    /// 1 where the node is valid, 0 where the exact solver failed.
    pub mask: Vec<u8>,
    /// ln(D_rupt/R1) per line (NaN where the family failed).
    pub rupture: Vec<f64>,
    /// How it was made.
    pub provenance: Provenance,
    /// Measured interpolation error at held-out points.
    pub check: Vec<ErrorStat>,
}

/// One line of a build: the rupture gap and the s nodes.
type Line = (Option<f64>, Vec<Option<[f64; 4]>>);

fn pair_of(r: f64, theta: f64) -> Result<Pair, InputError> {
    if r == 0.0 {
        Pair::wall(theta)
    } else {
        Pair::spheres(r, theta)
    }
}

/// The exact family at (r, theta, V/R1^3), in R1 units: (pair, V in the pair's units, scale
/// of the pair's lengths in R1).
fn exact_family(r: f64, theta: f64, v1: f64) -> Result<(VolumeFamily, f64), String> {
    let pair = pair_of(r, theta).map_err(|e| e.to_string())?;
    let (v, scale) = if r == 0.0 { (v1, 1.0) } else { (v1 * r * r * r, r) };
    let fam = VolumeFamily::new(pair, v, &VolumeOptions::default()).map_err(|e| e.to_string())?;
    Ok((fam, scale))
}

/// The exact answer at a gap over R1, in R1 units (the reference of the tables and the tests).
///
/// # Errors
/// When the exact solver fails (explicitly).
pub fn exact_bridge(r: f64, theta: f64, v1: f64, gap1: f64) -> Result<VolumeTableOutcome, String> {
    let (fam, scale) = exact_family(r, theta, v1)?;
    let d1 = fam.rupture_gap() / scale;
    match fam.solve(gap1 * scale).map_err(|e| e.to_string())? {
        VolumeOutcome::NoBridge(_) => Ok(VolumeTableOutcome::NoBridge { rupture_gap: d1 }),
        VolumeOutcome::Bridge(b) => {
            let m = b.member;
            Ok(VolumeTableOutcome::Bridge(VolumeTableBridge {
                suction: m.h * scale,
                force: m.force / scale,
                delta1: m.delta1.to_degrees(),
                contact_radius2: m.contact_radius.1 / scale,
                rupture_gap: d1,
            }))
        }
    }
}

fn solve_line(spec: &VolumeSpec, l: usize) -> Line {
    let (ir, it, iv) = spec.line_coords(l);
    let (r, th, v1) = spec.physical(ir, it, iv);
    let Ok((fam, scale)) = exact_family(r, th, v1) else {
        return (None, vec![None; spec.s.n]);
    };
    let d = fam.rupture_gap();
    let vals = (0..spec.s.n)
        .map(|j| {
            // q = 1 is contact, q = 0 the rupture: D/D_rupt = 1 - s^2 = (1 - s)(1 + s).
            let q = spec.s.node(j);
            let one_minus_s = (1.0 - q) * (1.0 - q);
            let gap = if j + 1 == spec.s.n { 0.0 } else { d * one_minus_s * (2.0 - one_minus_s) };
            let m = match fam.solve(gap).ok()? {
                VolumeOutcome::Bridge(b) => b.member,
                VolumeOutcome::NoBridge(_) => return None,
            };
            let q = [
                (m.h * scale).asinh(),
                (m.force / scale / FORCE_SCALE).asinh(),
                m.delta1.to_degrees(),
                (m.contact_radius.1 / scale).ln(),
            ];
            q.iter().all(|x| x.is_finite()).then_some(q)
        })
        .collect();
    (Some((d / scale).ln()), vals)
}

impl VolumeTable {
    /// Builds the table with the exact constant-volume solver (parallel; the same bytes for any
    /// number of threads), then measures its error at `check_points` held-out points;
    /// `progress` is called with units of work done (one per line of the grid).
    ///
    /// # Errors
    /// An invalid grid.
    pub fn build(
        spec: VolumeSpec,
        provenance: Provenance,
        check_points: usize,
        progress: Option<&(dyn Fn(usize) + Sync)>,
    ) -> Result<Self, String> {
        spec.validate()?;
        let lines: Vec<Line> = (0..spec.lines())
            .into_par_iter()
            .map(|l| {
                let out = solve_line(&spec, l);
                if let Some(p) = progress {
                    p(1);
                }
                out
            })
            .collect();
        let n = spec.nodes();
        let mut t = VolumeTable {
            spec,
            data: vec![f64::NAN; 4 * n],
            mask: vec![0; n],
            rupture: vec![f64::NAN; spec.lines()],
            provenance,
            check: Vec::new(),
        };
        for (l, (rupt, vals)) in lines.into_iter().enumerate() {
            t.rupture[l] = rupt.unwrap_or(f64::NAN);
            for (j, v) in vals.into_iter().enumerate() {
                if let (Some(v), Some(_)) = (v, rupt) {
                    let k = l * spec.s.n + j;
                    t.data[4 * k..4 * k + 4].copy_from_slice(&v);
                    t.mask[k] = 1;
                }
            }
        }
        if check_points > 0 {
            t.check = t.measure(&t.check_points(check_points, 2026));
        }
        Ok(t)
    }

    /// Nodes where the exact solver failed.
    pub fn failed_nodes(&self) -> usize {
        self.mask.iter().filter(|&&m| m == 0).count()
    }

    fn locate(&self, axis: &GridAxis, x: f64) -> Result<Stencil, TableError> {
        let t = axis.locate(x).ok_or(TableError::OutOfRange {
            axis: axis.name,
            value: x,
            range: (axis.lo, axis.hi),
        })?;
        Ok(stencil(t, axis.n, self.spec.order))
    }

    /// Prepares a contact (r, theta, V/R1^3): its line in s, interpolated once. Then each gap
    /// costs one interpolation along s.
    ///
    /// # Errors
    /// Bad input, outside the table, or a stencil touching a failed node.
    pub fn prepare(&self, r: f64, theta: f64, v1: f64) -> Result<VolumeContact, TableError> {
        let [sr, st, sv] = self.stencils(r, theta, v1)?;
        let sp = &self.spec;
        let ns = sp.s.n;
        let mut line = vec![[0.0; 4]; ns];
        let mut ln_rupt = 0.0;
        for a in 0..sr.len {
            for b in 0..st.len {
                for c in 0..sv.len {
                    let w = sr.w[a] * st.w[b] * sv.w[c];
                    let l = sp.line(sr.start + a, st.start + b, sv.start + c);
                    let rp = self.rupture[l];
                    if !rp.is_finite() {
                        return Err(TableError::Masked {
                            at: format!("r = {r}, theta = {theta}, V/R1^3 = {v1:e}"),
                        });
                    }
                    ln_rupt += w * rp;
                    for (j, acc) in line.iter_mut().enumerate() {
                        let k = l * ns + j;
                        if self.mask[k] == 0 {
                            return Err(TableError::Masked {
                                at: format!(
                                    "r = {r}, theta = {theta}, V/R1^3 = {v1:e}, s node {j}"
                                ),
                            });
                        }
                        for q in 0..4 {
                            acc[q] += w * self.data[4 * k + q];
                        }
                    }
                }
            }
        }
        Ok(VolumeContact { line, rupture_gap: ln_rupt.exp(), s: sp.s, order: sp.order })
    }

    /// The stencils of (r, theta, V/R1^3), with the input checks.
    fn stencils(&self, r: f64, theta: f64, v1: f64) -> Result<[Stencil; 3], TableError> {
        for (field, x) in [("r", r), ("theta", theta), ("volume", v1)] {
            if !x.is_finite() {
                return Err(TableError::Input(InputError { field, value: x, allowed: "finite" }));
            }
        }
        if !(v1 > 0.0) {
            return Err(TableError::Input(InputError {
                field: "volume",
                value: v1,
                allowed: "> 0",
            }));
        }
        if !(0.0..=1.0).contains(&r) {
            return Err(TableError::Input(InputError {
                field: "r",
                value: r,
                allowed: "in [0, 1] (0: a wall)",
            }));
        }
        let sp = &self.spec;
        if !(theta >= 0.0) {
            return Err(TableError::OutOfRange {
                axis: "theta_deg",
                value: theta,
                range: (0.0, sp.theta.hi * sp.theta.hi),
            });
        }
        Ok([
            self.locate(&sp.r, (1.0 - r).sqrt())?,
            self.locate(&sp.theta, theta.sqrt())?,
            self.locate(&sp.v, v1)?,
        ])
    }

    /// The bridge at (r, theta, V/R1^3, gap over R1): one 4D interpolation (the rupture gap on
    /// the (r, theta, V) stencil first, then the gap coordinate's six nodes of each line).
    ///
    /// # Errors
    /// As [`VolumeTable::prepare`], and a NaN gap.
    pub fn query(
        &self,
        r: f64,
        theta: f64,
        v1: f64,
        gap1: f64,
    ) -> Result<VolumeTableOutcome, TableError> {
        if gap1.is_nan() {
            return Err(TableError::Input(InputError {
                field: "gap",
                value: gap1,
                allowed: "not NaN",
            }));
        }
        let [sr, st, sv] = self.stencils(r, theta, v1)?;
        let sp = &self.spec;
        let masked =
            || TableError::Masked { at: format!("r = {r}, theta = {theta}, V/R1^3 = {v1:e}") };
        let mut ln_rupt = 0.0;
        for a in 0..sr.len {
            for b in 0..st.len {
                let base = sp.line(sr.start + a, st.start + b, sv.start);
                let wab = sr.w[a] * st.w[b];
                for c in 0..sv.len {
                    let rp = self.rupture[base + c];
                    if !rp.is_finite() {
                        return Err(masked());
                    }
                    ln_rupt += wab * sv.w[c] * rp;
                }
            }
        }
        let d = ln_rupt.exp();
        if gap1 > d {
            return Ok(VolumeTableOutcome::NoBridge { rupture_gap: d });
        }
        let sq = q_stencil(gap1, d, &sp.s, sp.order);
        let ns = sp.s.n;
        let mut acc = [0.0; 4];
        for a in 0..sr.len {
            for b in 0..st.len {
                let base = sp.line(sr.start + a, st.start + b, sv.start);
                let wab = sr.w[a] * st.w[b];
                for c in 0..sv.len {
                    let wabc = wab * sv.w[c];
                    let k0 = (base + c) * ns + sq.start;
                    for j in 0..sq.len {
                        let k = k0 + j;
                        if self.mask[k] == 0 {
                            return Err(masked());
                        }
                        let w = wabc * sq.w[j];
                        let q = &self.data[4 * k..4 * k + 4];
                        for i in 0..4 {
                            acc[i] += w * q[i];
                        }
                    }
                }
            }
        }
        Ok(VolumeTableOutcome::Bridge(bridge_of(acc, d)))
    }

    /// Held-out points (r, theta, V/R1^3, s): cell centres and random points, a quarter of them
    /// in the last per cent before rupture, a tenth at walls (r = 0) and a tenth at r = 1.
    pub fn check_points(&self, n: usize, seed: u64) -> Vec<[f64; 4]> {
        let sp = &self.spec;
        let mut g = crate::sample::Rng(seed);
        let rnd = |a: &GridAxis, g: &mut crate::sample::Rng| match a.transform {
            Transform::Linear => g.range(a.lo, a.hi),
            Transform::Ln => g.range(a.lo.ln(), a.hi.ln()).exp(),
        };
        (0..n)
            .map(|i| {
                // r and theta uniform in the physical values (not the grid's coordinates).
                let r = match i % 10 {
                    0 => 0.0,
                    1 => 1.0,
                    _ => g.range(0.0, 1.0),
                };
                let th = g.range(0.0, sp.theta.hi * sp.theta.hi);
                let v = rnd(&sp.v, &mut g);
                // D/D_rupt: a quarter in [0.99, 1), the rest uniform.
                let frac = if i % 4 == 0 { g.range(0.99, 1.0) } else { g.next_f64() };
                [r, th, v, frac]
            })
            .collect()
    }

    /// Relative errors against the exact solver at `points` (r, theta, V/R1^3, D/D_rupt):
    /// suction (relative to max(|H1|, 1)), force, delta1, contact radius, rupture gap; a point
    /// where the exact solver or the table fails is counted under "failures".
    pub fn measure(&self, points: &[[f64; 4]]) -> Vec<ErrorStat> {
        let errs: Vec<Option<[f64; 5]>> = points
            .par_iter()
            .map(|p| {
                let (fam, scale) = exact_family(p[0], p[1], p[2]).ok()?;
                let d = fam.rupture_gap();
                let VolumeOutcome::Bridge(e) = fam.solve(p[3] * d).ok()? else { return None };
                let m = e.member;
                let Ok(VolumeTableOutcome::Bridge(t)) =
                    self.query(p[0], p[1], p[2], p[3] * d / scale)
                else {
                    return None;
                };
                let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
                let h = m.h * scale;
                Some([
                    (t.suction - h).abs() / h.abs().max(1.0),
                    rel(t.force, m.force / scale),
                    rel(t.delta1, m.delta1.to_degrees()),
                    rel(t.contact_radius2, m.contact_radius.1 / scale),
                    rel(t.rupture_gap, d / scale),
                ])
            })
            .collect();
        super::error_stats(["suction", "force", "delta1", "contact_radius2", "rupture_gap"], &errs)
    }
}

/// A prepared constant-volume contact from a table: its line in s. Copyable, immutable.
#[derive(Clone, Debug, PartialEq)]
pub struct VolumeContact {
    line: Vec<[f64; 4]>,
    rupture_gap: f64,
    s: GridAxis,
    order: usize,
}

impl VolumeContact {
    /// The constant-volume rupture gap over R1.
    pub fn rupture_gap(&self) -> f64 {
        self.rupture_gap
    }

    /// The bridge at `gap1` (over R1; overlap, gap1 < 0, is answered as contact).
    ///
    /// # Errors
    /// A NaN gap.
    #[inline]
    pub fn bridge(&self, gap1: f64) -> Result<VolumeTableOutcome, TableError> {
        if gap1.is_nan() {
            return Err(TableError::Input(InputError {
                field: "gap",
                value: gap1,
                allowed: "not NaN",
            }));
        }
        let d = self.rupture_gap;
        if gap1 > d {
            return Ok(VolumeTableOutcome::NoBridge { rupture_gap: d });
        }
        let st = q_stencil(gap1, d, &self.s, self.order);
        let mut q = [0.0; 4];
        for i in 0..st.len {
            let v = &self.line[st.start + i];
            for k in 0..4 {
                q[k] += st.w[i] * v[k];
            }
        }
        Ok(VolumeTableOutcome::Bridge(bridge_of(q, d)))
    }
}

/// The stencil of the gap coordinate q at `gap1` (0 <= gap1 <= d; overlap is contact):
/// q = 1 - sqrt(1 - s), 1 - s = x / (1 + s) with x = D/D_rupt (no cancellation).
#[inline]
fn q_stencil(gap1: f64, d: f64, axis: &GridAxis, order: usize) -> Stencil {
    let x = (gap1.max(0.0) / d).min(1.0);
    let s = (1.0 - x).sqrt();
    let q = 1.0 - (x / (1.0 + s)).sqrt();
    stencil(q * (axis.n - 1) as f64, axis.n, order)
}

/// The bridge from interpolated node quantities and the rupture gap.
#[inline]
fn bridge_of(q: [f64; 4], d: f64) -> VolumeTableBridge {
    VolumeTableBridge {
        suction: q[0].sinh(),
        force: FORCE_SCALE * q[1].sinh(),
        delta1: q[2],
        contact_radius2: q[3].exp(),
        rupture_gap: d,
    }
}

fn f64_attr_ok(f: &hdf5::File, name: &str) -> Option<f64> {
    f.attr(name).and_then(|a| a.read_scalar::<f64>()).ok()
}

/// Schema name of volume tables.
pub const VOLUME_SCHEMA: &str = "capbridge-volume-table";
/// Schema version of volume tables.
pub const VOLUME_SCHEMA_VERSION: u64 = 1;

impl VolumeTable {
    /// Writes the table (through a temporary file renamed at the end).
    ///
    /// # Errors
    /// When the file cannot be written.
    pub fn save(&self, path: &Path) -> Result<(), super::io::TableFileError> {
        super::io::write_atomically(path, |f| self.write(f))
    }

    fn write(&self, f: &hdf5::File) -> hdf5::Result<()> {
        use super::io::{checked_dataset, f64_attr, fixed_str_attr as str_attr, u64_attr};
        let s = &self.spec;
        str_attr(f, "schema", VOLUME_SCHEMA)?;
        u64_attr(f, "schema_version", VOLUME_SCHEMA_VERSION)?;
        str_attr(
            f,
            "conventions",
            "Lengths over R1, the SMALLER radius (r = R1/R2 in [0, 1], r = 0: a sphere at a flat \
             wall). Axes: rho = sqrt(1 - r), sqrt_theta_deg = sqrt(theta in degrees), volume_r1 = V/R1^3, gap D/R1, q with sqrt(1 - D/D_rupt) = 1 - (1 - q)^2, \
             suction H1 = s R1/sigma, \
             force F1 = F/(2 pi sigma R1) attractive positive, delta1 degrees, contact_radius2 = \
             radius of the contact line on the second body over R1. In the R2 convention: \
             D* = r D1, V* = r^3 V1, H = H1/r, F* = r F1.",
        )?;
        str_attr(f, "generator", &self.provenance.generator)?;
        str_attr(f, "command", &self.provenance.command)?;
        str_attr(f, "solver", &self.provenance.solver)?;
        u64_attr(f, "interpolation_order", s.order as u64)?;
        f64_attr(f, "force_scale", FORCE_SCALE)?;
        for st in &self.check {
            let k = format!("check_{}", st.quantity);
            u64_attr(f, &format!("{k}_points"), st.points as u64)?;
            if st.quantity != "failures" {
                f64_attr(f, &format!("{k}_max_rel_error"), st.max)?;
                f64_attr(f, &format!("{k}_median_rel_error"), st.median)?;
                f64_attr(f, &format!("{k}_p99_rel_error"), st.p99)?;
            }
        }
        let axes = f.create_group_builder().obj_track_times(false).create("axes")?;
        for a in [&s.r, &s.theta, &s.v, &s.s] {
            let v = ndarray::Array1::from_iter((0..a.n).map(|i| a.node(i)));
            let ds = checked_dataset(&axes, a.name, &v)?;
            f64_attr(&ds, "lo", a.lo)?;
            f64_attr(&ds, "hi", a.hi)?;
        }
        let data = f.create_group_builder().obj_track_times(false).create("data")?;
        let shape4 = [s.r.n, s.theta.n, s.v.n, s.s.n];
        for (k, name) in VOLUME_QUANTITIES.iter().enumerate() {
            let v: Vec<f64> = self.data.iter().skip(k).step_by(4).copied().collect();
            let arr = ndarray::Array::from_shape_vec(shape4, v).map_err(|e| e.to_string())?;
            checked_dataset(&data, name, &arr)?;
        }
        let m =
            ndarray::Array::from_shape_vec(shape4, self.mask.clone()).map_err(|e| e.to_string())?;
        checked_dataset(&data, "mask", &m)?;
        let rp = ndarray::Array::from_shape_vec([s.r.n, s.theta.n, s.v.n], self.rupture.clone())
            .map_err(|e| e.to_string())?;
        checked_dataset(&data, "ln_rupture_gap", &rp)?;
        Ok(())
    }

    /// Reads a table written by [`VolumeTable::save`], checking its schema, its axes and that
    /// every dataset has the shape its axes promise before reading it.
    ///
    /// # Errors
    /// Each problem named with the file.
    pub fn load(path: &Path) -> Result<VolumeTable, super::io::TableFileError> {
        use super::io::{checked_storage, file_err as err, open_table_file, read_str_attr};
        // The checks of bridge tables: a regular file, fixed-length strings only (variable-length
        // ones live in an unchecksummed heap), every dataset chunked with exactly the fletcher32
        // filter and storage that holds what its shape promises, checked before it is read.
        let file_len = super::io::regular_file_len(path)?;
        let f = open_table_file(path)?;
        let sattr = |name: &str| -> Result<String, super::io::TableFileError> {
            let a = f.attr(name).map_err(|_| err(path, format!("missing attribute {name:?}")))?;
            read_str_attr(&a).map_err(|e| err(path, format!("attribute {name:?}: {e}")))
        };
        let uattr = |name: &str| -> Result<u64, super::io::TableFileError> {
            f.attr(name)
                .and_then(|a| a.read_scalar::<u64>())
                .map_err(|_| err(path, format!("missing or bad attribute {name:?}")))
        };
        let schema = sattr("schema")?;
        if schema != VOLUME_SCHEMA {
            return Err(err(path, format!("schema {schema:?} is not {VOLUME_SCHEMA:?}")));
        }
        let version = uattr("schema_version")?;
        if version != VOLUME_SCHEMA_VERSION {
            return Err(err(
                path,
                format!("schema version {version}, this program reads {VOLUME_SCHEMA_VERSION}"),
            ));
        }
        let order = uattr("interpolation_order")? as usize;
        let axis = |name: &'static str,
                    transform: Transform|
         -> Result<GridAxis, super::io::TableFileError> {
            let ds = f
                .dataset(&format!("axes/{name}"))
                .map_err(|_| err(path, format!("missing dataset axes/{name}")))?;
            if ds.shape().len() != 1 || ds.shape()[0] == 0 || ds.shape()[0] > 100_000 {
                return Err(err(
                    path,
                    format!("axes/{name}: shape {:?} is not a 1-D axis", ds.shape()),
                ));
            }
            checked_storage(path, &ds, &format!("axes/{name}"), None, 8, file_len)?;
            let v: Vec<f64> = ds.read_raw().map_err(|e| err(path, format!("axes/{name}: {e}")))?;
            let fa = |k: &str| {
                ds.attr(k)
                    .and_then(|a| a.read_scalar::<f64>())
                    .map_err(|_| err(path, format!("axes/{name}: missing attribute {k:?}")))
            };
            let a = GridAxis { name, transform, lo: fa("lo")?, hi: fa("hi")?, n: v.len() };
            a.validate().map_err(|m| err(path, m))?;
            for (i, x) in v.iter().enumerate() {
                if (x - a.node(i)).abs() > 1e-12 * x.abs().max(1.0) {
                    return Err(err(
                        path,
                        format!("axes/{name}: node {i} = {x} is not on the uniform grid"),
                    ));
                }
            }
            Ok(a)
        };
        let spec = VolumeSpec {
            r: axis("rho", Transform::Linear)?,
            theta: axis("sqrt_theta_deg", Transform::Linear)?,
            v: axis("volume_r1", Transform::Ln)?,
            s: axis("q", Transform::Linear)?,
            order,
        };
        spec.validate().map_err(|m| err(path, m))?;
        let n = spec.nodes();
        let shape4 = vec![spec.r.n, spec.theta.n, spec.v.n, spec.s.n];
        let read =
            |name: &str, shape: &[usize]| -> Result<hdf5::Dataset, super::io::TableFileError> {
                let ds = f
                    .dataset(&format!("data/{name}"))
                    .map_err(|_| err(path, format!("missing dataset data/{name}")))?;
                let elem = if name == "mask" { 1 } else { 8 };
                checked_storage(path, &ds, &format!("data/{name}"), Some(shape), elem, file_len)?;
                Ok(ds)
            };
        let mut data = vec![0.0; 4 * n];
        for (k, name) in VOLUME_QUANTITIES.iter().enumerate() {
            let v: Vec<f64> = read(name, &shape4)?
                .read_raw()
                .map_err(|e| err(path, format!("data/{name}: {e}")))?;
            for (i, x) in v.into_iter().enumerate() {
                data[4 * i + k] = x;
            }
        }
        let mask: Vec<u8> =
            read("mask", &shape4)?.read_raw().map_err(|e| err(path, format!("data/mask: {e}")))?;
        let shape3 = vec![spec.r.n, spec.theta.n, spec.v.n];
        let rupture: Vec<f64> = read("ln_rupture_gap", &shape3)?
            .read_raw()
            .map_err(|e| err(path, format!("data/ln_rupture_gap: {e}")))?;
        // Physical bounds on valid nodes: finite, |asinh H1| and |asinh(F1/1e-4)| below 40,
        // delta1 in (0, 180), a contact radius between 1e-12 and 1e6, a rupture gap in
        // (1e-12, 1e4): anything else is a damaged file, not a bridge.
        for i in 0..n {
            if mask[i] > 1 {
                return Err(err(path, format!("data/mask: value {} at node {i}", mask[i])));
            }
            if mask[i] == 1 {
                let q = &data[4 * i..4 * i + 4];
                let ok = q.iter().all(|x| x.is_finite())
                    && q[0].abs() < 40.0
                    && q[1].abs() < 40.0
                    && q[2] > 0.0
                    && q[2] < 180.0
                    && q[3].abs() < 28.0;
                if !ok {
                    return Err(err(
                        path,
                        format!("node {i}: values {q:?} outside physical bounds"),
                    ));
                }
            }
        }
        for (l, x) in rupture.iter().enumerate() {
            if !(x.is_nan() || (x.is_finite() && x.abs() < 28.0)) {
                return Err(err(
                    path,
                    format!("data/ln_rupture_gap: line {l} = {x} outside physical bounds"),
                ));
            }
        }
        let provenance = Provenance {
            generator: sattr("generator")?,
            command: sattr("command")?,
            solver: sattr("solver")?,
        };
        // The stored error check: all of it or none of it, and no attribute this schema does
        // not write (a damaged name must not pass as a missing statistic).
        const QS: [&str; 6] =
            ["suction", "force", "delta1", "contact_radius2", "rupture_gap", "failures"];
        let mut expected: Vec<String> = [
            "schema",
            "schema_version",
            "conventions",
            "generator",
            "command",
            "solver",
            "interpolation_order",
            "force_scale",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let names = f.attr_names().map_err(|e| err(path, format!("attributes: {e}")))?;
        let has_check = names.iter().any(|n| n.starts_with("check_"));
        let mut check = Vec::new();
        if has_check {
            for q in QS {
                let k = format!("check_{q}");
                expected.push(format!("{k}_points"));
                let points = uattr(&format!("{k}_points"))?;
                let fa = |s: &str| -> Result<f64, super::io::TableFileError> {
                    let name = format!("{k}_{s}");
                    f.attr(&name)
                        .and_then(|a| a.read_scalar::<f64>())
                        .ok()
                        .filter(|x| x.is_finite() && *x >= 0.0)
                        .ok_or_else(|| err(path, format!("missing or bad attribute {name:?}")))
                };
                let stat = if q == "failures" {
                    ErrorStat {
                        quantity: q.into(),
                        points: points as usize,
                        max: 0.0,
                        median: 0.0,
                        p99: 0.0,
                    }
                } else {
                    for s in ["max_rel_error", "median_rel_error", "p99_rel_error"] {
                        expected.push(format!("{k}_{s}"));
                    }
                    ErrorStat {
                        quantity: q.into(),
                        points: points as usize,
                        max: fa("max_rel_error")?,
                        median: fa("median_rel_error")?,
                        p99: fa("p99_rel_error")?,
                    }
                };
                check.push(stat);
            }
        }
        if let Some(extra) = names.iter().find(|n| !expected.contains(n)) {
            let shown: String = extra.escape_debug().take(60).collect();
            return Err(err(path, format!("unexpected attribute \"{shown}\"")));
        }
        if f64_attr_ok(&f, "force_scale") != Some(FORCE_SCALE) {
            return Err(err(path, "missing or bad attribute \"force_scale\""));
        }
        Ok(VolumeTable { spec, data, mask, rupture, provenance, check })
    }
}
