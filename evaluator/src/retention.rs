//! Water retention: the sum of the bridges of a packing at one suction, for a list of suctions.
//!
//! Every pair (periodic images included) with R2 = max(Ri, Rj), r = min/max and surface gap
//! D = |xi - xj| - Ri - Rj (0 where the grains overlap) holds, at suction s, the stable bridge at
//! H = s R2/sigma when D/R2 <= D*_rupt(r, theta, H) (drying path), or only when the grains touch
//! (wetting path). Its volume is V* R2^3 and its force F* 2 pi sigma R2. The liquid phase is
//! continuous through films, so every bridge sees the same suction.

use tablegen::table::{Table, TableError, TableOutcome};
use tablegen::{BridgeSpec, Outcome, SolveOptions};

use crate::scene::mean_and_deviator;
pub use crate::scene::{
    Material, PairGeom, Point, SampleVolume, Scene, VolumeSource, WaterPath, DEFAULT_GRAIN_DENSITY,
    DEFAULT_WATER_DENSITY,
};

/// Where bridges come from.
#[derive(Clone, Copy, Debug)]
pub enum Source<'a> {
    /// Interpolated from a table (sliced at the contact angle).
    Table(&'a Table),
    /// The table, and the exact solver for pairs outside the table's range.
    TableOrExact(&'a Table),
    /// The exact solver for every pair (the accuracy reference).
    Exact,
}

/// Why a curve could not be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum EvalError {
    /// A pair the table cannot answer (and no fall-back asked for).
    Table {
        /// Pair index.
        pair: usize,
        /// Its r, D/R2, H.
        at: (f64, f64, f64),
        /// The table's answer.
        error: TableError,
    },
    /// The exact solver failed on a pair.
    Solver {
        /// Pair index.
        pair: usize,
        /// Its r, D/R2, H.
        at: (f64, f64, f64),
        /// The solver's message.
        message: String,
    },
    /// The path chosen would need more memory than the caller allows (see [`curve_by`]).
    Memory(String),
}

impl std::fmt::Display for EvalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EvalError::Table { pair, at, error } => write!(
                f,
                "pair {pair} (r = {:.6}, D/R2 = {:.3e}, H = {:.4e}): {error}; use --fallback-exact to \
                 solve such pairs exactly, or a table that covers them",
                at.0, at.1, at.2
            ),
            EvalError::Solver { pair, at, message } => write!(
                f,
                "pair {pair} (r = {:.6}, D/R2 = {:.3e}, H = {:.4e}): exact solver: {message}",
                at.0, at.1, at.2
            ),
            EvalError::Memory(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for EvalError {}

/// A bridge of one pair: (V*, F*, delta1, delta2) or `None`; `slab` is the pair's slab of the
/// table when the source is a table and the pair is inside it.
fn bridge(
    q: &PairGeom,
    slab: Option<&tablegen::table::Slab<'_>>,
    idx: usize,
    h: f64,
    m: &Material,
    src: Source<'_>,
    fallback: &mut usize,
) -> Result<Option<[f64; 4]>, EvalError> {
    let at = (q.r, q.dstar, h);
    let exact = |fallback: &mut usize, count: bool| -> Result<Option<[f64; 4]>, EvalError> {
        if count {
            *fallback += 1;
        }
        let spec = BridgeSpec::new(q.r, m.theta_deg, h).map_err(|e| EvalError::Solver {
            pair: idx,
            at,
            message: e.to_string(),
        })?;
        match tablegen::solve(&spec, q.dstar, &SolveOptions::default()) {
            Ok(Outcome::Bridge(b)) => Ok(Some([b.volume, b.force, b.delta1, b.delta2])),
            Ok(Outcome::NoBridge(_)) => Ok(None),
            Err(e) => Err(EvalError::Solver { pair: idx, at, message: e.to_string() }),
        }
    };
    let answer = match (src, slab) {
        (Source::Exact, _) => return exact(fallback, false),
        (_, Some(sl)) => sl.query(q.dstar, h),
        (Source::Table(t) | Source::TableOrExact(t), None) => t.query(q.r, q.dstar, m.theta_deg, h),
    };
    match answer {
        Ok(TableOutcome::Bridge(b)) => Ok(Some([b.volume, b.force, b.delta1, b.delta2])),
        Ok(TableOutcome::NoBridge { .. }) => Ok(None),
        Err(error) => match (src, &error) {
            (
                Source::TableOrExact(_),
                TableError::OutOfRange { .. } | TableError::Masked { .. },
            ) => exact(fallback, true),
            _ => Err(EvalError::Table { pair: idx, at, error }),
        },
    }
}

/// Per-suction sums of one chunk of pairs.
#[derive(Clone)]
struct Sums {
    vw: Vec<f64>,
    bridges: Vec<usize>,
    stress: Vec<[[f64; 3]; 3]>,
    fallback: Vec<usize>,
}

impl Sums {
    fn new(n: usize) -> Self {
        Sums {
            vw: vec![0.0; n],
            bridges: vec![0; n],
            stress: vec![[[0.0; 3]; 3]; n],
            fallback: vec![0; n],
        }
    }
    fn add(&mut self, o: &Sums) {
        for j in 0..self.vw.len() {
            self.vw[j] += o.vw[j];
            self.bridges[j] += o.bridges[j];
            self.fallback[j] += o.fallback[j];
            for a in 0..3 {
                for b in 0..3 {
                    self.stress[j][a][b] += o.stress[j][a][b];
                }
            }
        }
    }
}

/// Pairs per parallel chunk: fixed, so the sums are the same whatever the thread count.
const CHUNK: usize = 512;

/// Bytes [`curve`] allocates for `scene` at `suctions` suctions (filling angles per pair and
/// suction, twice; per-chunk sums; the points and their text), with checked arithmetic.
pub fn curve_memory(scene: &Scene, suctions: usize) -> Option<u64> {
    use tablegen::limits::{add, bytes};
    let chunks = scene.pairs.len() / CHUNK + 2;
    let deltas = bytes(&[scene.pairs.len(), suctions], 16);
    add(add(deltas, bytes(&[chunks, suctions], 96)), bytes(&[suctions], 1024))
}

/// The retention curve of `scene` at `suctions_pa`, in the order given.
///
/// From a table (sliced at the scene's contact angle), the scene-level Chebyshev structure of
/// [`crate::fast`] answers when it covers the scene; otherwise (pairs outside the table, the
/// exact solver) [`curve_slabs`].
///
/// # Errors
/// The first pair the source cannot answer.
pub fn curve(
    scene: &Scene,
    m: &Material,
    path: WaterPath,
    src: Source<'_>,
    suctions_pa: &[f64],
) -> Result<Vec<Point>, EvalError> {
    curve_by(scene, m, path, src, suctions_pa, false, &|_| Ok(())).map(|(pts, _)| pts)
}

/// Which implementation computed a curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CurvePath {
    /// The scene-level Chebyshev structure ([`crate::fast`]).
    Chebyshev,
    /// Pair by pair ([`curve_slabs`]).
    Slabs,
}

/// [`curve`], and which path computed it: the scene-level path from a table unless
/// `slabs_only`, else (or where it does not cover the scene) the slab path. Before either runs,
/// `budget` is given its memory estimate ([`crate::fast::curve_memory`], [`curve_memory`]) and
/// may refuse it, which ends the call with [`EvalError::Memory`].
///
/// # Errors
/// As [`curve`], and the budget's refusal.
pub fn curve_by(
    scene: &Scene,
    m: &Material,
    path: WaterPath,
    src: Source<'_>,
    suctions_pa: &[f64],
    slabs_only: bool,
    budget: &dyn Fn(Option<u64>) -> Result<(), String>,
) -> Result<(Vec<Point>, CurvePath), EvalError> {
    let n = suctions_pa.len();
    if let (false, Source::Table(t) | Source::TableOrExact(t)) = (slabs_only, src) {
        budget(crate::fast::curve_memory(scene, n)).map_err(EvalError::Memory)?;
        if let Ok(pts) = crate::fast::curve(scene, m, path, t, suctions_pa) {
            return Ok((pts, CurvePath::Chebyshev));
        }
    }
    budget(curve_memory(scene, n)).map_err(EvalError::Memory)?;
    Ok((curve_slabs(scene, m, path, src, suctions_pa)?, CurvePath::Slabs))
}

/// The retention curve pair by pair (the path before [`crate::fast`], kept for the exact
/// solver, for pairs the fast structure does not cover, and as its reference).
///
/// Pairs are the outer loop: each pair's (r, theta) slab of the table is built once and then
/// queried at every suction (a 2D interpolation per bridge). Filling angles of every pair and
/// suction are kept for the merged fraction.
///
/// # Errors
/// The first pair the source cannot answer.
pub fn curve_slabs(
    scene: &Scene,
    m: &Material,
    path: WaterPath,
    src: Source<'_>,
    suctions_pa: &[f64],
) -> Result<Vec<Point>, EvalError> {
    use rayon::prelude::*;
    let ns = suctions_pa.len();
    let (s_lo, s_hi) =
        suctions_pa.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &s| (a.min(s), b.max(s)));
    let has_geometry = scene.pairs.iter().all(|q| q.geometry.is_some());
    // Filling angles of every (pair, suction) bridge for the merged fraction; -1: no bridge.
    type Chunk = (Sums, Vec<[f32; 2]>);
    let chunks: Vec<Result<Chunk, EvalError>> = scene
        .pairs
        .par_chunks(CHUNK)
        .enumerate()
        .map(|(ci, pairs)| {
            let mut sums = Sums::new(ns);
            let mut deltas = vec![[-1.0f32; 2]; if has_geometry { pairs.len() * ns } else { 0 }];
            for (k, q) in pairs.iter().enumerate() {
                let idx = ci * CHUNK + k;
                if let WaterPath::Wetting { tolerance } = path {
                    if q.dstar > tolerance {
                        continue;
                    }
                }
                let hs = |s: f64| s * q.r2 / m.surface_tension;
                let slab = match src {
                    Source::Table(t) | Source::TableOrExact(t) => t
                        .prepare(q.r, m.theta_deg)
                        .and_then(|p| t.slab(&p, hs(s_lo), hs(s_hi)))
                        .ok(),
                    Source::Exact => None,
                };
                for (j, &s) in suctions_pa.iter().enumerate() {
                    let Some([v, f, d1, d2]) =
                        bridge(q, slab.as_ref(), idx, hs(s), m, src, &mut sums.fallback[j])?
                    else {
                        continue;
                    };
                    sums.bridges[j] += 1;
                    sums.vw[j] += v * q.r2.powi(3);
                    if let Some((n, l)) = q.geometry {
                        // F n (x) l with l parallel to n: F |l| n (x) n.
                        let fl = f
                            * 2.0
                            * std::f64::consts::PI
                            * m.surface_tension
                            * q.r2
                            * (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
                        let st = &mut sums.stress[j];
                        for a in 0..3 {
                            for b in 0..3 {
                                st[a][b] += fl * n[a] * n[b];
                            }
                        }
                        deltas[k * ns + j] = [d1 as f32, d2 as f32];
                    }
                }
            }
            Ok((sums, deltas))
        })
        .collect();
    let mut total = Sums::new(ns);
    let mut deltas: Vec<[f32; 2]> =
        Vec::with_capacity(if has_geometry { scene.pairs.len() * ns } else { 0 });
    for c in chunks {
        let (s, d) = c?;
        total.add(&s);
        deltas.extend(d);
    }
    let merged: Vec<Option<f64>> = (0..ns)
        .into_par_iter()
        .map(|j| {
            has_geometry
                .then(|| merged_grains(scene, &deltas, ns, j) as f64 / scene.grains.max(1) as f64)
        })
        .collect();
    let vv = scene.cell_volume - scene.grains_volume;
    Ok((0..ns)
        .map(|j| {
            let vw = total.vw[j];
            let (stress, mean, dev) = if has_geometry {
                let mut st = total.stress[j];
                for row in st.iter_mut() {
                    for x in row.iter_mut() {
                        *x /= scene.cell_volume;
                    }
                }
                let (mean, dev) = mean_and_deviator(&st);
                (Some(st), Some(mean), Some(dev))
            } else {
                (None, None, None)
            };
            Point {
                suction_pa: suctions_pa[j],
                bridges: total.bridges[j],
                coordination_number: 2.0 * total.bridges[j] as f64 / scene.grains.max(1) as f64,
                water_volume: vw,
                saturation: vw / vv,
                water_content_volumetric: vw / scene.cell_volume,
                water_content_gravimetric: m.water_density * vw
                    / (m.grain_density * scene.grains_volume),
                merged_fraction: merged[j],
                stress,
                capillary_stress_mean: mean,
                capillary_stress_deviator: dev,
                exact_fallback_pairs: total.fallback[j],
            }
        })
        .collect())
}

/// One point of the curve.
///
/// # Errors
/// As [`curve`].
pub fn point(
    scene: &Scene,
    m: &Material,
    path: WaterPath,
    src: Source<'_>,
    s: f64,
) -> Result<Point, EvalError> {
    Ok(curve(scene, m, path, src, &[s])?.remove(0))
}

/// Number of grains carrying two bridges whose menisci overlap at suction `j`.
fn merged_grains(scene: &Scene, deltas: &[[f32; 2]], ns: usize, j: usize) -> usize {
    // Menisci per grain: (direction away from the grain, cos and sin of its filling angle).
    let mut per: Vec<Vec<([f64; 3], f64, f64)>> = vec![Vec::new(); scene.grains];
    for (i, q) in scene.pairs.iter().enumerate() {
        let [d1, d2] = deltas[i * ns + j];
        if let (true, Some((n, _))) = (d1 >= 0.0, q.geometry) {
            let (s1, c1) = (d1 as f64).to_radians().sin_cos();
            let (s2, c2) = (d2 as f64).to_radians().sin_cos();
            per[q.grains.0].push((n, c1, s1));
            per[q.grains.1].push(([-n[0], -n[1], -n[2]], c2, s2));
        }
    }
    per.iter().filter(|ms| overlapping(ms)).count()
}

/// Whether two menisci on one grain overlap: the angle between their directions is below the
/// sum of their filling angles on that grain, i.e. cos(angle) > cos(da + db) (no trigonometry in
/// the pair loop).
fn overlapping(ms: &[([f64; 3], f64, f64)]) -> bool {
    for (k, (a, ca, sa)) in ms.iter().enumerate() {
        for (b, cb, sb) in &ms[k + 1..] {
            // da + db > pi (sin of the sum < 0): the menisci overlap whatever the angle.
            let sin_sum = sa * cb + ca * sb;
            let cos_sum = ca * cb - sa * sb;
            let c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            if sin_sum < 0.0 || c > cos_sum {
                return true;
            }
        }
    }
    false
}

/// Where the pendular model holds along a curve, by its merged-menisci fraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PendularRange {
    /// At every suction of the curve fewer than the threshold's share of grains have merged
    /// menisci.
    Everywhere,
    /// From this suction (Pa) up; below it, menisci merge (the funicular range: `--model full`).
    From(f64),
    /// At no suction of the curve.
    Nowhere,
    /// Unknown: the curve has no merged fraction (a contact list, no positions).
    Unknown,
}

/// The pendular range of a curve: the smallest suction above which (every point of the curve
/// at or above it) fewer than `max_merged` of the grains have merged menisci.
///
/// ```
/// use evaluator::retention::{pendular_range, PendularRange, Point};
/// let p = |s: f64, m: f64| Point { suction_pa: s, merged_fraction: Some(m), ..Point::empty() };
/// let c = [p(1e3, 0.5), p(2e3, 0.1), p(4e3, 0.01), p(8e3, 0.0)];
/// assert_eq!(pendular_range(&c, 0.05), PendularRange::From(4e3));
/// assert_eq!(pendular_range(&c[2..], 0.05), PendularRange::Everywhere);
/// assert_eq!(pendular_range(&c[..2], 0.05), PendularRange::Nowhere);
/// ```
pub fn pendular_range(points: &[Point], max_merged: f64) -> PendularRange {
    if points.is_empty() || points.iter().any(|q| q.merged_fraction.is_none()) {
        return PendularRange::Unknown;
    }
    let mut p: Vec<&Point> = points.iter().collect();
    p.sort_by(|a, b| a.suction_pa.total_cmp(&b.suction_pa));
    match p.iter().rposition(|q| q.merged_fraction.unwrap_or(0.0) >= max_merged) {
        None => PendularRange::Everywhere,
        Some(k) => {
            p.get(k + 1).map_or(PendularRange::Nowhere, |q| PendularRange::From(q.suction_pa))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn menisci_overlap_by_angle() {
        let x = [1.0, 0.0, 0.0];
        let y = [0.0, 1.0, 0.0];
        let m = |d: f64| (d.cos(), d.sin());
        let (a, b, c) = (m(0.7), m(0.8), m(1.5));
        // 90 degrees apart: overlap only when the filling angles add up to more.
        assert!(!overlapping(&[(x, a.0, a.1), (y, b.0, b.1)]));
        assert!(overlapping(&[(x, b.0, b.1), (y, b.0, b.1)]));
        assert!(!overlapping(&[(x, c.0, c.1)]));
    }
}
