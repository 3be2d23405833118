//! The retention curve at the cost of a Chebyshev series per bridge: a scene-level structure
//! built from the (theta-sliced) table once, per pair a few rupture evaluations, per pair and
//! suction one Clenshaw sum and one exp per quantity. Nothing of size pairs x suctions is kept.
//!
//! At a fixed contact angle the bridges of a pair (r, D*) form a curve in x = ln H that ends at
//! the rupture suction x_rupt, where D*_rupt(r, x_rupt) = D*, with a square-root fold there.
//! Two families cover every pair of a scene whose suctions lie in [x_lo, x_hi]:
//!
//! - **rupturing** pairs, x_rupt <= X_R = x_hi + 2: in w = sqrt(x_rupt - x) the quantities are
//!   smooth through the fold. On a uniform grid of x_rupt nodes at each table r node, the table
//!   is sampled at Chebyshev points of t = w / W(x_rupt) in [0, 1], W = sqrt(x_rupt - x_lo'),
//!   and each quantity (ln V*, ln F*, delta1, delta2) becomes `K` Chebyshev coefficients in t.
//! - **deep** pairs, D* <= D*_rupt(r, X_R) (contacts included): bridges at every suction of
//!   the scene, smooth in x over [x_lo', x_hi] (the fold lies beyond X_R); on a grid of
//!   q = D* / D*_rupt(r, X_R) in [0, 1] the coefficients are in x.
//!
//! A pair interpolates its coefficient vector from the grid (the table's own Lagrange weights
//! in r, order-4 Lagrange along the parameter): some two thousand multiply-adds, once. Its
//! rupture suction comes from the table's rupture interpolant (secant steps on
//! ln D*_rupt(x) - ln D* from the guess of a model, ln D*_rupt at the grid's nodes, which also
//! classifies the pairs far from their fold without the table) and, since D*_rupt falls with H,
//! its bridged suctions are the sorted suctions up to x_rupt (a binary search). Where a suction
//! lies within the table's measured rupture error of x_rupt, the exact solver decides, so bridge
//! counts are those of the exact rupture test.
//!
//! The merged-menisci fraction uses the fall of the filling angles with suction (tested):
//! two menisci on a grain overlap on a prefix of the sorted suctions, found by bisection, so a
//! grain is merged below a threshold suction, its largest over its pairs of menisci.
//!
//! Sums run over fixed chunks of pairs (a function of the pair count only) and are added in
//! chunk order, so the curve has the same bits for any number of threads. With the environment
//! variable `CAPBRIDGE_FAST_TIMING` set, the phases' times (structure, pairs, merged fraction)
//! are printed on stderr; with `CAPBRIDGE_PORTABLE` set, the portable kernels run instead of
//! the AVX2 + FMA ones (chosen at run time where the CPU has them).

use crate::scene::{mean_and_deviator, Material, PairGeom, Point, Scene, WaterPath};
use tablegen::table::interp::{stencil, Stencil};
use tablegen::table::{PairStencil, Table, TableOutcome};
use tablegen::{BridgeSpec, Outcome, SolveOptions};

/// Chebyshev terms per quantity.
const K: usize = 24;
/// Terms of the filling-angle series kept per pair for the merged fraction.
const KD: usize = 16;
/// Quantities: ln V*, ln F*, delta1, delta2 (degrees).
const NQ: usize = 4;
/// A coefficient vector: K terms of ln V* and ln F*, KD of delta1 and delta2.
const STRIDE: usize = 2 * K + 2 * KD;
/// Lagrange order along the family parameter.
const ORDER: usize = 4;
/// Spacing of the x_rupt nodes (in ln H) and number of q nodes.
const X_STEP: f64 = 0.2;
const Q_NODES: usize = 17;
/// X_R - x_hi: how far beyond the scene's largest suction the deep family's fold lies.
const DEEP_MARGIN: f64 = 2.0;
/// How far (in ln D*_rupt) from a pair's gap the rupture model decides without the table.
const MODEL_GUARD: f64 = 1e-3;
/// x_lo - x_lo': room below the smallest suction for the rupturing family's w range.
const LOW_MARGIN: f64 = 0.5;

/// A grid of coefficient vectors over (table r node, uniform parameter).
struct Family {
    p_lo: f64,
    p_step: f64,
    np: usize,
    k0: usize,
    nr: usize,
    c: Vec<f64>,
}

impl Family {
    /// The pair's coefficient vector at r stencil `sr` and parameter `p`, into `out`.
    #[inline]
    fn interpolate(&self, avx2: bool, sr: &Stencil, p: f64, out: &mut [f64; STRIDE]) {
        #[cfg(target_arch = "x86_64")]
        {
            if avx2 {
                // SAFETY: `avx2` is only true when the CPU has AVX2 and FMA (`has_avx2_fma`).
                unsafe { self.interpolate_avx2(sr, p, out) };
                return;
            }
        }
        let _ = avx2;
        self.interpolate_body(sr, p, out);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn interpolate_avx2(&self, sr: &Stencil, p: f64, out: &mut [f64; STRIDE]) {
        self.interpolate_body(sr, p, out);
    }

    #[inline(always)]
    fn interpolate_body(&self, sr: &Stencil, p: f64, out: &mut [f64; STRIDE]) {
        let tp = ((p - self.p_lo) / self.p_step).clamp(0.0, (self.np - 1) as f64);
        let sp = stencil(tp, self.np, ORDER);
        *out = [0.0; STRIDE];
        for a in 0..sr.len {
            let kk = sr.start + a - self.k0;
            for b in 0..sp.len {
                let w = sr.w[a] * sp.w[b];
                let base = (kk * self.np + sp.start + b) * STRIDE;
                for (o, v) in out.iter_mut().zip(&self.c[base..base + STRIDE]) {
                    *o += w * v;
                }
            }
        }
    }
}

/// Chebyshev points of the first kind on [-1, 1], and the DCT that turns samples there into
/// coefficients (c_0 halved, so that the series is sum c_n T_n).
fn cheb_nodes() -> [f64; K] {
    std::array::from_fn(|i| (std::f64::consts::PI * (i as f64 + 0.5) / K as f64).cos())
}

/// The DCT matrix: coefficient n = sum_i M[n][i] f_i.
fn cheb_matrix() -> Vec<[f64; K]> {
    (0..K)
        .map(|n| {
            let s = if n == 0 { 1.0 } else { 2.0 } / K as f64;
            std::array::from_fn(|i| {
                s * (std::f64::consts::PI * n as f64 * (i as f64 + 0.5) / K as f64).cos()
            })
        })
        .collect()
}

fn cheb_fit(m: &[[f64; K]], f: &[f64; K]) -> [f64; K] {
    std::array::from_fn(|n| (0..K).map(|i| m[n][i] * f[i]).sum())
}

/// sum c_n T_n(u) by Clenshaw's recurrence.
#[inline(always)]
fn clenshaw<T: Copy + Into<f64>>(c: &[T], u: f64) -> f64 {
    let u2 = 2.0 * u;
    let (mut b1, mut b2) = (0.0f64, 0.0f64);
    for &cn in c[1..].iter().rev() {
        let b = u2 * b1 - b2 + cn.into();
        b2 = b1;
        b1 = b;
    }
    u * b1 - b2 + c[0].into()
}

/// Suctions evaluated together: independent Clenshaw chains in SIMD lanes.
const L: usize = 8;

/// exp of each lane (|x| < 700): 2^k e^r, |r| <= ln2/2, e^r by its Taylor series to degree
/// 12 (relative error ~2e-16), 2^k built from the bits; vectorisable, unlike libm's exp.
const EXP_MAGIC: f64 = 6755399441055744.0; // 1.5 * 2^52: adding it rounds to an integer
const LN2_HI: f64 = 0.693_147_180_369_123_816_49;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
/// Taylor coefficients of e^r from degree 12 down to 0.
const EXP_C: [f64; 13] = [
    1.0 / 479_001_600.0,
    1.0 / 39_916_800.0,
    1.0 / 3_628_800.0,
    1.0 / 362_880.0,
    1.0 / 40_320.0,
    1.0 / 5_040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    0.5,
    1.0,
    1.0,
];

#[inline(always)]
fn exp_lanes<const FUSED: bool>(x: &mut [f64; L]) {
    #[cfg(target_arch = "x86_64")]
    if FUSED {
        // SAFETY: FUSED is only set in `accumulate_avx2`, called after checking AVX2 and FMA.
        unsafe { exp_lanes_avx2(x) };
        return;
    }
    for v in x.iter_mut() {
        let xv = v.max(-700.0).min(700.0);
        let t = xv * std::f64::consts::LOG2_E + EXP_MAGIC;
        let k = t - EXP_MAGIC;
        let r = (xv - k * LN2_HI) - k * LN2_LO;
        let p = EXP_C.iter().fold(0.0, |p, &c| p * r + c);
        let ki = (t.to_bits() as i64).wrapping_sub(EXP_MAGIC.to_bits() as i64);
        *v = p * f64::from_bits(((ki + 1023) as u64) << 52);
    }
}

/// [`exp_lanes`] in AVX2 + FMA, four lanes at a time.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn exp_lanes_avx2(x: &mut [f64; L]) {
    use std::arch::x86_64::*;
    for q in 0..L / 4 {
        let p = x.as_mut_ptr().add(4 * q);
        let xv = _mm256_min_pd(
            _mm256_max_pd(_mm256_loadu_pd(p), _mm256_set1_pd(-700.0)),
            _mm256_set1_pd(700.0),
        );
        let magic = _mm256_set1_pd(EXP_MAGIC);
        let t = _mm256_fmadd_pd(xv, _mm256_set1_pd(std::f64::consts::LOG2_E), magic);
        let k = _mm256_sub_pd(t, magic);
        let r = _mm256_fnmadd_pd(k, _mm256_set1_pd(LN2_HI), xv);
        let r = _mm256_fnmadd_pd(k, _mm256_set1_pd(LN2_LO), r);
        let mut e = _mm256_set1_pd(EXP_C[0]);
        for &c in &EXP_C[1..] {
            e = _mm256_fmadd_pd(e, r, _mm256_set1_pd(c));
        }
        let ki = _mm256_sub_epi64(_mm256_castpd_si256(t), _mm256_castpd_si256(magic));
        let scale = _mm256_slli_epi64::<52>(_mm256_add_epi64(ki, _mm256_set1_epi64x(1023)));
        _mm256_storeu_pd(p, _mm256_mul_pd(e, _mm256_castsi256_pd(scale)));
    }
}

/// V* and F* of one pair at the suctions of `us` (Chebyshev variable, `n` of them), summed
/// into `vw` (times `r23`) and, with `nn` (the pair's 2 pi sigma R2 |l| n (x) n, 6 components),
/// into `stress` (component-major, `ns` per component). `scratch` holds 2 (n + L) values.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn accumulate_body<const FUSED: bool>(
    cv: &[f64],
    cf: &[f64],
    us: &[f64],
    r23: f64,
    nn: Option<&[f64; 6]>,
    vw: &mut [f64],
    stress: &mut [f64],
    scratch: &mut [f64],
) {
    let fma = |a: f64, b: f64, c: f64| if FUSED { a.mul_add(b, c) } else { a * b + c };
    let n = us.len();
    let ns = vw.len();
    let pad = n.div_ceil(L) * L;
    let (vs, fs) = scratch[..2 * pad].split_at_mut(pad);
    let mut j0 = 0;
    while j0 < n {
        let m = (n - j0).min(L);
        let u: [f64; L] = std::array::from_fn(|l| us[j0 + l.min(m - 1)]);
        let u2: [f64; L] = std::array::from_fn(|l| 2.0 * u[l]);
        let (mut v1, mut v2, mut f1, mut f2) = ([0.0; L], [0.0; L], [0.0; L], [0.0; L]);
        if nn.is_some() {
            for k in (1..K).rev() {
                for l in 0..L {
                    let b = fma(u2[l], v1[l], cv[k] - v2[l]);
                    v2[l] = v1[l];
                    v1[l] = b;
                    let b = fma(u2[l], f1[l], cf[k] - f2[l]);
                    f2[l] = f1[l];
                    f1[l] = b;
                }
            }
            let mut f: [f64; L] = std::array::from_fn(|l| fma(u[l], f1[l], cf[0] - f2[l]));
            exp_lanes::<FUSED>(&mut f);
            fs[j0..j0 + L].copy_from_slice(&f);
        } else {
            for k in (1..K).rev() {
                for l in 0..L {
                    let b = fma(u2[l], v1[l], cv[k] - v2[l]);
                    v2[l] = v1[l];
                    v1[l] = b;
                }
            }
        }
        let mut v: [f64; L] = std::array::from_fn(|l| fma(u[l], v1[l], cv[0] - v2[l]));
        exp_lanes::<FUSED>(&mut v);
        vs[j0..j0 + L].copy_from_slice(&v);
        j0 += L;
    }
    for (w, v) in vw[..n].iter_mut().zip(&vs[..n]) {
        *w = fma(*v, r23, *w);
    }
    if let Some(nn) = nn {
        for (c, &w) in nn.iter().enumerate() {
            for (st, f) in stress[c * ns..c * ns + n].iter_mut().zip(&fs[..n]) {
                *st = fma(*f, w, *st);
            }
        }
    }
}

/// [`accumulate_body`] with AVX2 and FMA where the CPU has them (`avx2`, checked once).
#[allow(clippy::too_many_arguments)]
fn accumulate(
    avx2: bool,
    cv: &[f64],
    cf: &[f64],
    us: &[f64],
    r23: f64,
    nn: Option<&[f64; 6]>,
    vw: &mut [f64],
    stress: &mut [f64],
    scratch: &mut [f64],
) {
    #[cfg(target_arch = "x86_64")]
    {
        if avx2 {
            // SAFETY: `avx2` is only true when the CPU has AVX2 and FMA (see `has_avx2_fma`).
            unsafe { accumulate_avx2(cv, cf, us, r23, nn, vw, stress, scratch) };
            return;
        }
    }
    let _ = avx2;
    accumulate_body::<false>(cv, cf, us, r23, nn, vw, stress, scratch);
}

/// Whether this CPU runs the AVX2 + FMA kernels (not when `CAPBRIDGE_PORTABLE` is set: the
/// portable kernels then run, as on CPUs without them).
fn has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::env::var_os("CAPBRIDGE_PORTABLE").is_none()
            && std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::too_many_arguments)]
unsafe fn accumulate_avx2(
    cv: &[f64],
    cf: &[f64],
    us: &[f64],
    r23: f64,
    nn: Option<&[f64; 6]>,
    vw: &mut [f64],
    stress: &mut [f64],
    scratch: &mut [f64],
) {
    accumulate_body::<true>(cv, cf, us, r23, nn, vw, stress, scratch);
}

/// The sum of two series, `a` at `ua` and `b` at `ub`, by two interleaved Clenshaw recurrences.
#[inline(always)]
fn clenshaw2(a: &[f32; KD], ua: f64, b: &[f32; KD], ub: f64) -> f64 {
    let (ua2, ub2) = (2.0 * ua, 2.0 * ub);
    let (mut a1, mut a2, mut b1, mut b2) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for k in (1..KD).rev() {
        let x = ua2 * a1 - a2 + a[k] as f64;
        let y = ub2 * b1 - b2 + b[k] as f64;
        (a2, a1, b2, b1) = (a1, x, b1, y);
    }
    (ua * a1 - a2 + a[0] as f64) + (ub * b1 - b2 + b[0] as f64)
}

/// The scene grid covering every pair of `scene` at the ln(s/sigma) values `ls` (ascending):
/// r over the pairs' range, H from the smallest R2 at the lowest suction to the largest at the
/// highest.
fn scene_grid<'t>(
    table: &'t Table,
    scene: &Scene,
    m: &Material,
    ls: &[f64],
) -> Result<SceneGrid<'t>, NotCovered> {
    let (mut r_lo, mut r_hi, mut r2_lo, mut r2_hi) = (1.0f64, 0.0f64, f64::INFINITY, 0.0f64);
    for q in &scene.pairs {
        r_lo = r_lo.min(q.r);
        r_hi = r_hi.max(q.r);
        r2_lo = r2_lo.min(q.r2);
        r2_hi = r2_hi.max(q.r2);
    }
    let h_lo = (ls[0].exp() * r2_lo).min(1e300);
    let h_hi = ls[ls.len() - 1].exp() * r2_hi;
    SceneGrid::new(table, m.theta_deg, (r_lo, r_hi), (h_lo, h_hi))
}

/// The scene-level structure: both families, for suctions x = ln H in [x_lo, x_hi].
pub struct SceneGrid<'t> {
    table: &'t Table,
    theta: f64,
    /// x_lo' (bottom of the w range and of the deep family's x range), x_hi, X_R.
    x_lo: f64,
    x_hi: f64,
    x_r: f64,
    rupt: Family,
    deep: Family,
    /// ln D*_rupt at (table r node k0 + k, x_rupt node j): `rupt.np` per r node. A model for
    /// the first guess and slope of the rupture search; the table decides.
    ln_rupt: Vec<f64>,
    /// Relative rupture-gap band within which the exact solver decides.
    margin: f64,
    /// Whether the CPU runs the AVX2 + FMA kernels.
    avx2: bool,
}

/// How a pair's suction maps to the Chebyshev variable u in [-1, 1].
#[derive(Clone, Copy, Debug)]
enum Map {
    /// u = 2 sqrt(x_rupt - x) / W - 1.
    Rupt { x_rupt: f64, inv_w: f64 },
    /// u = a x + b.
    Deep { a: f64, b: f64 },
}

impl Map {
    #[inline(always)]
    fn u(&self, x: f64) -> f64 {
        match *self {
            Map::Rupt { x_rupt, inv_w } => 2.0 * (x_rupt - x).max(0.0).sqrt() * inv_w - 1.0,
            Map::Deep { a, b } => (a * x + b).clamp(-1.0, 1.0),
        }
    }
}

/// Why the fast path does not apply (the caller then takes the slab path, which reports
/// what the table cannot answer, or falls back to the exact solver).
#[derive(Debug)]
pub struct NotCovered(pub String);

impl<'t> SceneGrid<'t> {
    /// The structure for pairs with radius ratios in [r_min, r_max] and reduced suctions
    /// in [h_lo, h_hi], from `table` sliced at `theta` (degrees).
    ///
    /// # Errors
    /// When the table does not cover that range with the margins the families need, or a
    /// sample falls on a masked node.
    pub fn new(
        table: &'t Table,
        theta: f64,
        (r_min, r_max): (f64, f64),
        (h_lo, h_hi): (f64, f64),
    ) -> Result<Self, NotCovered> {
        use rayon::prelude::*;
        let sp = &table.spec;
        let nc = |m: String| NotCovered(m);
        if sp.theta.n != 1 {
            return Err(nc("the table is not sliced at one contact angle".into()));
        }
        let (tx_lo, tx_hi) = (sp.h.lo.ln(), sp.h.hi.ln());
        let (x_lo, x_hi) = (h_lo.ln(), h_hi.ln());
        if !(x_lo - LOW_MARGIN >= tx_lo && x_hi + DEEP_MARGIN <= tx_hi) {
            return Err(nc(format!(
                "H range [{h_lo}, {h_hi}] too close to the table's [{}, {}]",
                sp.h.lo, sp.h.hi
            )));
        }
        let (xl, x_r) = (x_lo - LOW_MARGIN, x_hi + DEEP_MARGIN);
        let loc = |r: f64| sp.r.locate(r).ok_or_else(|| nc(format!("r = {r} outside the table")));
        let (s_lo, s_hi) =
            (stencil(loc(r_min)?, sp.r.n, sp.order), stencil(loc(r_max)?, sp.r.n, sp.order));
        let (k0, k1) = (s_lo.start, s_hi.start + s_hi.len);
        let nr = k1 - k0;
        let u = cheb_nodes();
        let dct = cheb_matrix();
        let t: [f64; K] = std::array::from_fn(|i| 0.5 * (1.0 + u[i])); // t in (0, 1), u = 2t - 1
        let np_r = ((x_r - x_lo) / X_STEP).ceil() as usize + 1;
        let step_r = (x_r - x_lo) / (np_r - 1) as f64;
        let q_step = 1.0 / (Q_NODES - 1) as f64;
        // Per r node: both families' coefficient vectors.
        type Node = Result<(Vec<f64>, Vec<f64>, Vec<f64>), String>;
        let nodes: Vec<Node> = (k0..k1)
            .into_par_iter()
            .map(|k| {
                let r = sp.r.node(k);
                let p = table.prepare(r, theta).map_err(|e| e.to_string())?;
                let slab = table.slab(&p, xl.exp(), x_r.exp()).map_err(|e| e.to_string())?;
                let q = |gap: f64, x: f64| -> Result<[f64; NQ], String> {
                    match slab.query(gap, x.exp()).map_err(|e| e.to_string())? {
                        TableOutcome::Bridge(b) => {
                            Ok([b.volume.ln(), b.force.ln(), b.delta1, b.delta2])
                        }
                        TableOutcome::NoBridge { .. } => {
                            Err(format!("no bridge at r = {r}, D* = {gap}, ln H = {x}"))
                        }
                    }
                };
                let d_rupt = |x: f64| -> Result<f64, String> {
                    match slab.query(0.0, x.exp()).map_err(|e| e.to_string())? {
                        TableOutcome::Bridge(b) => Ok(b.rupture_gap),
                        TableOutcome::NoBridge { rupture_gap } => Ok(rupture_gap),
                    }
                };
                let fit = |samples: &[[f64; NQ]; K], out: &mut Vec<f64>| {
                    for qi in 0..NQ {
                        let f: [f64; K] = std::array::from_fn(|i| samples[i][qi]);
                        let keep = if qi < 2 { K } else { KD };
                        out.extend_from_slice(&cheb_fit(&dct, &f)[..keep]);
                    }
                };
                let mut cr = Vec::with_capacity(np_r * STRIDE);
                let mut lr = Vec::with_capacity(np_r);
                for j in 0..np_r {
                    let xj = x_lo + step_r * j as f64;
                    let w = (xj - xl).sqrt();
                    let gap = d_rupt(xj)?;
                    lr.push(gap.ln());
                    let mut s = [[0.0; NQ]; K];
                    for i in 0..K {
                        let wi = t[i] * w;
                        s[i] = q(gap, xj - wi * wi)?;
                    }
                    fit(&s, &mut cr);
                }
                let d_r = d_rupt(x_r)?;
                let mut cd = Vec::with_capacity(Q_NODES * STRIDE);
                for j in 0..Q_NODES {
                    let gap = d_r * q_step * j as f64;
                    let mut s = [[0.0; NQ]; K];
                    for i in 0..K {
                        s[i] = q(gap, xl + (x_hi - xl) * t[i])?;
                    }
                    fit(&s, &mut cd);
                }
                Ok((cr, cd, lr))
            })
            .collect();
        let (mut cr, mut cd, mut ln_rupt) = (Vec::new(), Vec::new(), Vec::new());
        for n in nodes {
            let (a, b, c) = n.map_err(nc)?;
            cr.extend(a);
            cd.extend(b);
            ln_rupt.extend(c);
        }
        let margin = table
            .check
            .iter()
            .find(|c| c.quantity == "rupture_gap")
            .map_or(1e-4, |c| (50.0 * c.max).max(1e-7));
        Ok(SceneGrid {
            table,
            theta,
            x_lo: xl,
            x_hi,
            x_r,
            rupt: Family { p_lo: x_lo, p_step: step_r, np: np_r, k0, nr, c: cr },
            deep: Family { p_lo: 0.0, p_step: q_step, np: Q_NODES, k0, nr, c: cd },
            ln_rupt,
            margin,
            avx2: has_avx2_fma(),
        })
    }

    fn ln_rupture(&self, p: &PairStencil, x: f64) -> Result<f64, String> {
        self.table.ln_rupture_prepared(p, x).map_err(|e| e.to_string())
    }

    /// The rupture model at x_rupt node j for r stencil `sr`.
    #[inline]
    fn model_node(&self, sr: &Stencil, j: usize) -> f64 {
        let np = self.rupt.np;
        (0..sr.len).map(|a| sr.w[a] * self.ln_rupt[(sr.start + a - self.rupt.k0) * np + j]).sum()
    }

    /// The rupture model at x: the quadratic through the three nodes around it.
    #[inline]
    fn model_at(&self, sr: &Stencil, x: f64) -> f64 {
        let np = self.rupt.np;
        let t = ((x - self.rupt.p_lo) / self.rupt.p_step).clamp(0.0, (np - 1) as f64);
        let j0 = (t as usize).min(np - 3);
        let tau = t - j0 as f64;
        let g = [0, 1, 2].map(|i| self.model_node(sr, j0 + i));
        g[0] + tau * (g[1] - g[0]) + 0.5 * tau * (tau - 1.0) * (g[2] - 2.0 * g[1] + g[0])
    }

    /// Whether the exact solver holds a bridge at (r, D*, H).
    fn exact_bridge(&self, r: f64, dstar: f64, h: f64) -> Result<bool, String> {
        let spec = BridgeSpec::new(r, self.theta, h).map_err(|e| e.to_string())?;
        match tablegen::solve(&spec, dstar, &SolveOptions::default()) {
            Ok(Outcome::Bridge(_)) => Ok(true),
            Ok(Outcome::NoBridge(_)) => Ok(false),
            Err(e) => Err(e.to_string()),
        }
    }

    /// A pair's bridged prefix of the sorted suctions `xs` (ln H, ascending), its map to u
    /// and its coefficient vector.
    fn pair(
        &self,
        r: f64,
        dstar: f64,
        xs: &[f64],
        coef: &mut [f64; STRIDE],
    ) -> Result<(usize, Map), String> {
        let sp = &self.table.spec;
        let tr = sp.r.locate(r).ok_or_else(|| format!("r = {r} outside the table"))?;
        let sr = stencil(tr, sp.r.n, sp.order);
        if sr.start < self.rupt.k0 || sr.start + sr.len > self.rupt.k0 + self.rupt.nr {
            return Err(format!("r = {r} outside the scene grid"));
        }
        let ln_d = dstar.ln();
        let ps = self.table.prepare(r, self.theta).map_err(|e| e.to_string())?;
        // The model decides where it is far from ln D* (it is within ~1e-6 of the table), the
        // table elsewhere.
        let l_r = match self.model_at(&sr, self.x_r) {
            _ if dstar == 0.0 => f64::INFINITY,
            m if (m - ln_d).abs() > MODEL_GUARD => m,
            _ => self.ln_rupture(&ps, self.x_r)?,
        };
        if ln_d <= l_r {
            // Deep: bridged at every suction of the scene.
            let q = (dstar / l_r.exp()).min(1.0);
            self.deep.interpolate(self.avx2, &sr, q, coef);
            let a = 2.0 / (self.x_hi - self.x_lo);
            return Ok((xs.len(), Map::Deep { a, b: -1.0 - a * self.x_lo }));
        }
        let f = |x: f64| self.ln_rupture(&ps, x).map(|l| l - ln_d);
        let x0 = xs[0];
        let f0 = match self.model_at(&sr, x0) - ln_d {
            m if m > MODEL_GUARD => m, // only its sign is used: bridged at x0
            _ => f(x0)?,
        };
        // ln D*_rupt falls with x: secant steps on the table's rupture interpolant from the
        // model's guess and slope (the model is within ~1e-4 of it), to 1e-10 in ln H.
        let (x_rupt, slope) = if f0 < 0.0 {
            (x0, (l_r - ln_d - f0) / (self.x_r - x0))
        } else {
            let (mut a, mut b) = (x0, self.x_r);
            // First guess: bisection on the model's nodes, then its local inverse.
            let (mut lo, mut hi) = (0usize, self.rupt.np - 1);
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if self.model_node(&sr, mid) >= ln_d {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            // The quadratic through three model nodes around the root, solved by Newton.
            let j0 = lo.min(self.rupt.np - 3);
            let g = [0, 1, 2].map(|i| self.model_node(&sr, j0 + i));
            let (d1, d2) = (g[1] - g[0], g[2] - 2.0 * g[1] + g[0]);
            let mut tau = (lo - j0) as f64
                + ((g[lo - j0] - ln_d) / (g[lo - j0] - g[hi - j0])).clamp(0.0, 1.0);
            let mut slope = d1;
            for _ in 0..2 {
                slope = d1 + (tau - 0.5) * d2;
                tau -= (g[0] + tau * d1 + 0.5 * tau * (tau - 1.0) * d2 - ln_d) / slope;
            }
            let step = self.rupt.p_step;
            slope /= step;
            // Secant steps on the table's interpolant, safeguarded by the bracket [a, b].
            let mut x = (self.rupt.p_lo + step * (j0 as f64 + tau)).clamp(a, b);
            let mut fx = f(x)?;
            for _ in 0..50 {
                if fx >= 0.0 {
                    a = x;
                } else {
                    b = x;
                }
                if fx == 0.0 {
                    break;
                }
                let mut x_new = x - fx / slope;
                // 1e-10 in ln H moves V* near the fold by far less than the table's error.
                if (x_new - x).abs() < 1e-10 {
                    x = x_new.clamp(a, b);
                    break;
                }
                if !(x_new > a && x_new < b) {
                    x_new = 0.5 * (a + b);
                }
                let f_new = f(x_new)?;
                let s = (f_new - fx) / (x_new - x);
                if s < 0.0 && s.is_finite() {
                    slope = s;
                }
                (x, fx) = (x_new, f_new);
            }
            (x, slope)
        };
        let mut n = if f0 < 0.0 { 0 } else { xs.partition_point(|&x| x <= x_rupt) };
        // Suctions within the table's rupture error of the fold: the exact solver decides.
        // |ln D*_rupt(x_j) - ln D*| ~ |slope (x_j - x_rupt)|; the slope is a secant's, so the
        // band is widened fourfold before the table is asked.
        let near = |j: usize| -> Result<bool, String> {
            if (slope * (xs[j] - x_rupt)).abs() > 4.0 * self.margin {
                return Ok(false);
            }
            Ok(f(xs[j])?.abs() < self.margin)
        };
        let exact = |j: usize| self.exact_bridge(r, dstar, xs[j].exp());
        while n > 0 && near(n - 1)? && !exact(n - 1)? {
            n -= 1;
        }
        while n < xs.len() && near(n)? && exact(n)? {
            n += 1;
        }
        if n == 0 {
            return Ok((0, Map::Deep { a: 0.0, b: 0.0 }));
        }
        self.rupt.interpolate(self.avx2, &sr, x_rupt.max(self.rupt.p_lo), coef);
        let w = (x_rupt - self.x_lo).sqrt();
        Ok((n, Map::Rupt { x_rupt, inv_w: 1.0 / w }))
    }
}

/// What the merged fraction keeps of a pair: its bridged prefix, its map and the filling-angle
/// series (truncated to `KD` terms).
#[derive(Clone, Copy)]
struct Lite {
    n: u32,
    map: Map,
    lr: f64,
    d: [[f32; KD]; 2],
}

impl Lite {
    #[inline]
    fn delta(&self, side: usize, x: f64) -> f64 {
        clenshaw(&self.d[side], self.map.u(x))
    }
}

/// Per-suction sums of one chunk (sorted suction order).
struct Sums {
    vw: Vec<f64>,
    /// Component-major: 6 x ns.
    stress: Vec<f64>,
    ends: Vec<usize>,
}

/// Pairs per chunk: fixed chunks, a function of the pair count only, so the sums are the same
/// for any thread count.
fn chunk_len(np: usize) -> usize {
    np.div_ceil(256).max(256)
}

/// Memory [`curve`] needs beyond the scene (bytes; `None` on overflow): per chunk of pairs, the
/// sums and scratch of every suction; per suction, its point.
pub fn curve_memory(scene: &Scene, suctions: usize) -> Option<u64> {
    use tablegen::limits::{add, bytes};
    let chunks = scene.pairs.len() / chunk_len(scene.pairs.len()) + 2;
    add(bytes(&[chunks, suctions], 12 * 8), bytes(&[suctions], 1024))
}

/// The retention curve from the scene grid (see the module documentation).
///
/// # Errors
/// A pair the structure cannot answer (the caller falls back to the slab path).
pub fn curve(
    scene: &Scene,
    m: &Material,
    path: WaterPath,
    table: &Table,
    suctions_pa: &[f64],
) -> Result<Vec<Point>, NotCovered> {
    use rayon::prelude::*;
    let ns = suctions_pa.len();
    let nc = |s: String| NotCovered(s);
    if ns == 0 || scene.pairs.is_empty() {
        return Err(nc("nothing to evaluate".into()));
    }
    // Sorted suctions: every pair is bridged on a prefix of them.
    let mut order: Vec<usize> = (0..ns).collect();
    order.sort_by(|&a, &b| suctions_pa[a].total_cmp(&suctions_pa[b]));
    let ls: Vec<f64> = order.iter().map(|&j| (suctions_pa[j] / m.surface_tension).ln()).collect();
    let t0 = std::time::Instant::now();
    let grid = scene_grid(table, scene, m, &ls)?;
    let t1 = std::time::Instant::now();
    let has_geometry = scene.pairs.iter().all(|q| q.geometry.is_some());
    let np = scene.pairs.len();
    let avx2 = has_avx2_fma();
    let chunk = chunk_len(np);
    // What the merged fraction needs of each pair, written in place (one allocation).
    let empty = Lite { n: 0, map: Map::Deep { a: 0.0, b: 0.0 }, lr: 0.0, d: [[0.0; KD]; 2] };
    let mut lites = if has_geometry { vec![empty; np] } else { Vec::new() };
    let body = |pairs: &[PairGeom], lites: &mut [Lite]| -> Result<Sums, String> {
        let mut s = Sums { vw: vec![0.0; ns], stress: vec![0.0; 6 * ns], ends: vec![0; ns + 1] };
        let mut coef = [0.0; STRIDE];
        let mut xs = vec![0.0; ns];
        let mut us = vec![0.0; ns];
        let mut scratch = vec![0.0; 2 * (ns + L)];
        for (k, q) in pairs.iter().enumerate() {
            let wet_ok = match path {
                WaterPath::Drying => true,
                WaterPath::Wetting { tolerance } => q.dstar <= tolerance,
            };
            let lr = q.r2.ln();
            for (x, l) in xs.iter_mut().zip(&ls) {
                *x = l + lr;
            }
            let (n, map) = if wet_ok {
                grid.pair(q.r, q.dstar, &xs, &mut coef)?
            } else {
                (0, Map::Deep { a: 0.0, b: 0.0 })
            };
            s.ends[n] += 1;
            match map {
                Map::Rupt { x_rupt, inv_w } => {
                    for (u, &x) in us.iter_mut().zip(&xs[..n]) {
                        *u = 2.0 * (x_rupt - x).max(0.0).sqrt() * inv_w - 1.0;
                    }
                }
                Map::Deep { .. } => {
                    for (u, &x) in us.iter_mut().zip(&xs[..n]) {
                        *u = map.u(x);
                    }
                }
            }
            let r23 = q.r2 * q.r2 * q.r2;
            let (cv, cf) = (&coef[..K], &coef[K..2 * K]);
            let nn = q.geometry.map(|(nv, l)| {
                let fl = 2.0
                    * std::f64::consts::PI
                    * m.surface_tension
                    * q.r2
                    * (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
                [
                    fl * nv[0] * nv[0],
                    fl * nv[1] * nv[1],
                    fl * nv[2] * nv[2],
                    fl * nv[0] * nv[1],
                    fl * nv[0] * nv[2],
                    fl * nv[1] * nv[2],
                ]
            });
            accumulate(
                avx2,
                cv,
                cf,
                &us[..n],
                r23,
                nn.as_ref(),
                &mut s.vw,
                &mut s.stress,
                &mut scratch,
            );
            if has_geometry {
                let d = |qi: usize| -> [f32; KD] {
                    std::array::from_fn(|i| coef[2 * K + qi * KD + i] as f32)
                };
                lites[k] = Lite { n: n as u32, map, lr, d: [d(0), d(1)] };
            }
        }
        Ok(s)
    };
    let chunks: Vec<Result<Sums, String>> = if has_geometry {
        let out = lites.par_chunks_mut(chunk);
        scene.pairs.par_chunks(chunk).zip(out).map(|(p, l)| body(p, l)).collect()
    } else {
        scene.pairs.par_chunks(chunk).map(|p| body(p, &mut [])).collect()
    };
    let mut vw = vec![0.0; ns];
    let mut stress = vec![0.0; 6 * ns];
    let mut ends = vec![0usize; ns + 1];
    for c in chunks {
        let s = c.map_err(nc)?;
        for j in 0..ns {
            vw[j] += s.vw[j];
            for c in 0..6 {
                stress[c * ns + j] += s.stress[c * ns + j];
            }
        }
        for (e, x) in ends.iter_mut().zip(&s.ends) {
            *e += x;
        }
    }
    // Bridges at sorted suction j: pairs whose prefix is longer than j.
    let mut bridges = vec![0usize; ns];
    let mut acc = 0;
    for j in (0..ns).rev() {
        acc += ends[j + 1];
        bridges[j] = acc;
    }
    let t2 = std::time::Instant::now();
    let merged = has_geometry.then(|| merged_counts(scene, &lites, &ls, ns));
    if std::env::var_os("CAPBRIDGE_FAST_TIMING").is_some() {
        eprintln!(
            "fast: grid {:.2} ms, pairs {:.2} ms, merged {:.2} ms",
            (t1 - t0).as_secs_f64() * 1e3,
            (t2 - t1).as_secs_f64() * 1e3,
            t2.elapsed().as_secs_f64() * 1e3
        );
    }
    let vv = scene.cell_volume - scene.grains_volume;
    let mut out: Vec<Option<Point>> = vec![None; ns];
    for (j, &oj) in order.iter().enumerate() {
        let w = vw[j];
        let (st, mean, dev) = if has_geometry {
            let s: [f64; 6] = std::array::from_fn(|c| stress[c * ns + j]);
            let v = scene.cell_volume;
            let st = [
                [s[0] / v, s[3] / v, s[4] / v],
                [s[3] / v, s[1] / v, s[5] / v],
                [s[4] / v, s[5] / v, s[2] / v],
            ];
            let (mean, dev) = mean_and_deviator(&st);
            (Some(st), Some(mean), Some(dev))
        } else {
            (None, None, None)
        };
        let g = scene.grains.max(1) as f64;
        out[oj] = Some(Point {
            suction_pa: suctions_pa[oj],
            bridges: bridges[j],
            coordination_number: 2.0 * bridges[j] as f64 / g,
            water_volume: w,
            saturation: w / vv,
            water_content_volumetric: w / scene.cell_volume,
            water_content_gravimetric: m.water_density * w
                / (m.grain_density * scene.grains_volume),
            merged_fraction: merged.as_ref().map(|c| c[j] as f64 / g),
            stress: st,
            capillary_stress_mean: mean,
            capillary_stress_deviator: dev,
            exact_fallback_pairs: 0,
        });
    }
    Ok(out.into_iter().map(|p| p.expect("every suction evaluated")).collect())
}

/// The bridges of every pair at every suction, from the same scene grid as [`curve`]: what a
/// caller needs to weigh each bridge on its own (the pore-network hand-off, `crate::full`).
#[derive(Clone, Debug, PartialEq)]
pub struct PairValues {
    /// Number of suctions (ascending, as given).
    pub suctions: usize,
    /// Bridge volume (m^3) of pair k at suction j at `[k * suctions + j]`, 0 without a bridge.
    pub volume: Vec<f64>,
    /// Attractive force (N), same layout.
    pub force: Vec<f64>,
}

/// Memory [`pair_values`] needs (bytes; `None` on overflow).
pub fn pair_values_memory(scene: &Scene, suctions: usize) -> Option<u64> {
    tablegen::limits::bytes(&[scene.pairs.len(), suctions], 16)
}

/// Every pair's bridge volume and force at each of `suctions_pa` (ascending), in the pair
/// order of the scene, on the drying rule (bridges wherever D/R2 <= D*_rupt, the table's
/// rupture test as in [`curve`]).
///
/// # Errors
/// Suctions not ascending, or a pair the structure cannot answer.
pub fn pair_values(
    scene: &Scene,
    m: &Material,
    table: &Table,
    suctions_pa: &[f64],
) -> Result<PairValues, NotCovered> {
    use rayon::prelude::*;
    let ns = suctions_pa.len();
    let nc = |s: String| NotCovered(s);
    if ns == 0 || scene.pairs.is_empty() {
        return Err(nc("nothing to evaluate".into()));
    }
    if suctions_pa.windows(2).any(|w| !(w[0] < w[1])) {
        return Err(nc("pair_values needs ascending suctions".into()));
    }
    let ls: Vec<f64> = suctions_pa.iter().map(|s| (s / m.surface_tension).ln()).collect();
    let grid = scene_grid(table, scene, m, &ls)?;
    let np = scene.pairs.len();
    let mut volume = vec![0.0f64; np * ns];
    let mut force = vec![0.0f64; np * ns];
    let chunk = chunk_len(np);
    let res: Result<(), String> = scene
        .pairs
        .par_chunks(chunk)
        .zip(volume.par_chunks_mut(chunk * ns).zip(force.par_chunks_mut(chunk * ns)))
        .try_for_each(|(pairs, (vo, fo))| {
            let mut coef = [0.0; STRIDE];
            let mut xs = vec![0.0; ns];
            for (k, q) in pairs.iter().enumerate() {
                let lr = q.r2.ln();
                for (x, l) in xs.iter_mut().zip(&ls) {
                    *x = l + lr;
                }
                let (n, map) = grid.pair(q.r, q.dstar, &xs, &mut coef)?;
                let r23 = q.r2 * q.r2 * q.r2;
                let f0 = 2.0 * std::f64::consts::PI * m.surface_tension * q.r2;
                for j in 0..n {
                    let u = map.u(xs[j]);
                    vo[k * ns + j] = clenshaw(&coef[..K], u).exp() * r23;
                    fo[k * ns + j] = clenshaw(&coef[K..2 * K], u).exp() * f0;
                }
            }
            Ok(())
        });
    res.map_err(nc)?;
    Ok(PairValues { suctions: ns, volume, force })
}

/// Grains whose menisci overlap, per sorted suction. Two menisci a, b on a grain, at angle
/// alpha between their directions, overlap where delta_a + delta_b > alpha; the filling
/// angles fall with suction, so they overlap on a prefix of the suctions both are bridged at,
/// and a grain is merged on the longest such prefix over its pairs of menisci.
fn merged_counts(scene: &Scene, lites: &[Lite], ls: &[f64], ns: usize) -> Vec<usize> {
    use rayon::prelude::*;
    let ng = scene.grains;
    // Menisci per grain (CSR): (pair, side), side 0 on the smaller grain (delta1).
    let mut start = vec![0u32; ng + 1];
    for (p, q) in scene.pairs.iter().enumerate() {
        if lites[p].n > 0 {
            start[q.grains.0 + 1] += 1;
            start[q.grains.1 + 1] += 1;
        }
    }
    for g in 0..ng {
        start[g + 1] += start[g];
    }
    let mut fill = start.clone();
    let mut men = vec![(0u32, 0u8); start[ng] as usize];
    for (p, q) in scene.pairs.iter().enumerate() {
        if lites[p].n > 0 {
            for (g, side) in [(q.grains.0, 0u8), (q.grains.1, 1u8)] {
                men[fill[g] as usize] = (p as u32, side);
                fill[g] += 1;
            }
        }
    }
    let deg = |d: f64| d.to_radians();
    // Longest merged prefix per grain, in fixed chunks of grains; integer counts.
    let chunk = 1024;
    let hist: Vec<Vec<usize>> = (0..ng)
        .collect::<Vec<_>>()
        .par_chunks(chunk)
        .map(|gs| {
            let mut h = vec![0usize; ns + 1];
            let mut d0: Vec<f64> = Vec::new();
            let mut cand: Vec<(f64, f64, u32, u32)> = Vec::new();
            for &g in gs {
                let ms = &men[start[g] as usize..start[g + 1] as usize];
                if ms.len() < 2 {
                    continue;
                }
                // Filling angles at the smallest suction (the largest they get), radians.
                d0.clear();
                let mut dmax = 0.0f64;
                for &(p, side) in ms {
                    let l = &lites[p as usize];
                    let d = deg(l.delta(side as usize, ls[0] + l.lr));
                    dmax = dmax.max(d);
                    d0.push(d);
                }
                let c_min = (2.0 * dmax).min(std::f64::consts::PI).cos();
                let dir = |p: u32, side: u8| {
                    let n = scene.pairs[p as usize].geometry.expect("positions").0;
                    if side == 0 {
                        n
                    } else {
                        [-n[0], -n[1], -n[2]]
                    }
                };
                // Pairs of menisci that overlap at the smallest suction, the most overlapping
                // first (their prefix tends to be the longest, so the others are settled by
                // one look at the current longest).
                cand.clear();
                for a in 0..ms.len() {
                    let na = dir(ms[a].0, ms[a].1);
                    for b in a + 1..ms.len() {
                        let nb = dir(ms[b].0, ms[b].1);
                        let c = na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2];
                        if c <= c_min {
                            continue;
                        }
                        let alpha = c.clamp(-1.0, 1.0).acos();
                        if d0[a] + d0[b] > alpha {
                            cand.push((d0[a] + d0[b] - alpha, alpha, a as u32, b as u32));
                        }
                    }
                }
                cand.sort_by(|x, y| y.0.total_cmp(&x.0).then(x.2.cmp(&y.2)).then(x.3.cmp(&y.3)));
                let mut best = 0usize;
                for &(_, alpha, a, b) in cand.iter() {
                    let ((pa, sa), (pb, sb)) = (ms[a as usize], ms[b as usize]);
                    let (la, lb) = (&lites[pa as usize], &lites[pb as usize]);
                    let both = la.n.min(lb.n) as usize;
                    if both <= best {
                        continue;
                    }
                    let (ca, cb) = (&la.d[sa as usize], &lb.d[sb as usize]);
                    let over = |j: usize| {
                        let (ua, ub) = (la.map.u(ls[j] + la.lr), lb.map.u(ls[j] + lb.lr));
                        deg(clenshaw2(ca, ua, cb, ub)) > alpha
                    };
                    // Overlap at suction 0. Only a longer prefix than `best` matters: overlap
                    // at `best` first, then the end of the prefix by bisection (overlap on
                    // [0, lo), none from hi on).
                    if best > 0 && !over(best) {
                        continue;
                    }
                    let (mut lo, mut hi) = (best + 1, both);
                    while lo < hi {
                        let mid = (lo + hi) / 2;
                        if over(mid) {
                            lo = mid + 1;
                        } else {
                            hi = mid;
                        }
                    }
                    best = best.max(lo);
                }
                h[best] += 1;
            }
            h
        })
        .collect();
    let mut total = vec![0usize; ns + 1];
    for h in hist {
        for (t, x) in total.iter_mut().zip(h) {
            *t += x;
        }
    }
    // Merged at sorted suction j: grains whose prefix is longer than j.
    let mut out = vec![0usize; ns];
    let mut acc = 0;
    for j in (0..ns).rev() {
        acc += total[j + 1];
        out[j] = acc;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_exp_matches_libm() {
        let xs: Vec<f64> = (0..4000).map(|i| -40.0 + 80.0 * i as f64 / 3999.0).collect();
        let mut worst = [0.0f64; 2];
        for c in xs.chunks_exact(L) {
            let mut a: [f64; L] = c.try_into().unwrap();
            let mut b = a;
            exp_lanes::<false>(&mut a);
            if has_avx2_fma() {
                exp_lanes::<true>(&mut b);
            } else {
                b = a;
            }
            for l in 0..L {
                let e = c[l].exp();
                worst[0] = worst[0].max((a[l] / e - 1.0).abs());
                worst[1] = worst[1].max((b[l] / e - 1.0).abs());
            }
        }
        assert!(worst[0] < 1e-15 && worst[1] < 1e-15, "{worst:?}");
    }

    #[test]
    fn chebyshev_fit_and_clenshaw_reproduce_a_smooth_function() {
        let (u, m) = (cheb_nodes(), cheb_matrix());
        let f = |x: f64| (0.7 * x).exp() * (1.0 + 0.3 * x * x).ln();
        let c = cheb_fit(&m, &std::array::from_fn(|i| f(u[i])));
        for k in 0..=100 {
            let x = -1.0 + 2.0 * k as f64 / 100.0;
            assert!((clenshaw(&c, x) - f(x)).abs() < 1e-13, "x = {x}");
        }
        // The truncated f32 series of the filling angles.
        let d: [f32; KD] = std::array::from_fn(|i| c[i] as f32);
        assert!((clenshaw(&d, 0.3) - f(0.3)).abs() < 1e-6);
    }
}
