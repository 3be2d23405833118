//! III: an even-power polynomial profile fitted to the Laplace equation (the seed's Method III).
//!
//! The meridian is written y(x) = sum_{k=0..n} a_k (x - x0)^(2k), even about the neck position
//! x0 (the exact profile is symmetric about its neck), with `degree` = 2n the highest power.
//! Sphere 1 (radius r) is centred at x = 0, sphere 2 (radius 1) at c2 = r + D* + 1.
//!
//! Unknowns: the n + 1 coefficients, x0, delta1 and delta2. Equations, solved together as one
//! nonlinear least-squares problem (Levenberg–Marquardt, QR least-squares solves by `faer`):
//!
//! - the four boundary conditions, with weight 1e6 so they hold to (nearly) machine accuracy:
//!   the profile passes through the contact points (r cos delta1, r sin delta1) and
//!   (c2 - cos delta2, sin delta2), with slopes tan(phi1), phi1 = delta1 + theta - 90 deg, and
//!   tan(phi2), phi2 = 90 deg - delta2 - theta (imposed as y' cos(phi) - sin(phi) = 0, finite
//!   at any phi). After each step the iterate is moved back onto them (they are nearly linear
//!   in the coefficients): without that, their curvature times the weight confines the
//!   iteration to tiny steps;
//! - the Laplace equation at m = 3 (n + 4) Chebyshev points between the contact points (more
//!   than the unknowns), in mean-curvature form H + 1/(y w) - y''/w^3 = 0, w = sqrt(1 + y'^2),
//!   divided by the curvature |H| + 1/h of the initial guess.
//!
//! The polynomial is carried in the even Chebyshev basis T_2k((x - x0)/L) (L fixed from the
//! initial guess): the same functions as the seed's powers, better conditioned at high degree.
//! [`PolynomialFit::coefficients`] gives the power-series a_k.
//!
//! Start: a circular (toroidal) meridian that meets both spheres with the contact angle and obeys
//! the Laplace law at its lowest point, H = 1/rho - 1/h, taken on the stable (large-rho) side of
//! the arc family's maximum of H; degree 4 starts from the least-squares fit of that arc, and
//! each higher degree from the converged fit of about half its degree (degree 2 starts from the
//! arc, degree 4 from degree 2). The exact solver is never called.
//!
//! Outputs: V* by the seed's Eq. 1, pi * integral of y^2 dx between the contact points
//! (Gauss–Legendre, exact for the polynomial) minus the two wetted caps; F* = y cos(phi) +
//! (H/2) y^2 at the neck, where phi = 0 and y = a_0: F* = a_0 + H a_0^2 / 2.
//!
//! Failure is explicit ([`MethodError`]), never NaN or a silent zero:
//! - `Input`: negative or non-finite gap, degree not even or outside 2..=48, too few
//!   collocation points, bad options;
//! - `NotConverged`: Levenberg–Marquardt stalled or ran out of iterations (final residual given);
//! - `NoSolution`, the converged polynomial is not a bridge this method can vouch for:
//!   - x0 outside the contact points: no neck. The seed's polynomial assumes one, so bridges
//!     without a neck (delta1 + theta > 90 deg) are refused rather than answered wrongly;
//!   - a_0 <= 0 or y <= 0 between the contact points, boundary conditions not met, filling
//!     angles out of range, a singular Jacobian;
//!   - the unstable branch (below);
//!   - the Laplace residual, relative to the size of its terms at each point, exceeds
//!     [`PolynomialOptions::max_residual`] (default 0.1) somewhere: the polynomial is not a
//!     Laplace profile (steep contact lines, small theta at high H, need high degrees). Over the
//!     test sweeps the relative V* error of a returned bridge stayed below 0.9 x its residual
//!     up to half the rupture gap, below 3 x at 0.95 D*_rupt, and reached 10 x at H = 1e5 just
//!     below rupture, where dV*/dD* diverges;
//!   - no self-convergence in degree: the residual is not at most
//!     [`PolynomialOptions::max_residual_ratio`] (default 0.5) of the fit at about half the
//!     degree. A bridge is the limit of the fits (the residual falls with the degree); beyond
//!     rupture the fit is infeasible and its residual stays at a floor. This refuses most gaps
//!     beyond rupture; near rupture, and at low degree or small theta (where the approximation
//!     error hides the floor), a bridge up to a few percent (at theta = 0, H <= 1 and degree
//!     <= 8, up to 20 %) beyond the exact rupture gap can still be returned.
//!
//! Stable branch: at fixed suction the bridges form a family along which D* rises to the fold
//! and falls again; the stable bridge is the one where the gap shrinks as delta1 grows,
//! d(delta1)/dD* < 0 (on the unstable one d(delta1)/dD* > 0). The converged Jacobian gives that
//! derivative for the polynomial's own family (implicit function theorem, Gauss–Newton
//! approximation), so the check needs no exact solve: a fit with d(delta1)/dD* >= 0 is refused
//! as the unstable branch (started from the arc's unstable root, the fit does converge there).
//!
//! The method never answers [`MethodOutcome::NoBridge`]: a least-squares fit exists at any gap,
//! so it has no clean rupture criterion of its own; gaps beyond rupture end as `NoSolution`
//! (or `NotConverged`), with a note when the circular-arc start already had no bridge.

use super::{check_gap, MethodBridge, MethodError, MethodOutcome};
use crate::geometry::{BridgeSpec, InputError};
use faer::linalg::solvers::{Solve, SolveLstsq};
use faer::Mat;
use std::f64::consts::{FRAC_PI_2, PI};

mod levenberg;
mod start;

use levenberg::{levenberg_marquardt, lstsq, norm, Lm};
use start::{toroidal_guess, Arc};

/// Largest accepted degree (highest power).
pub const MAX_DEGREE: usize = 48;

/// Laplace residual below which a fit counts as converged whatever its lower-degree fit did
/// (rounding level, far below any approximation error that matters).
const RESIDUAL_FLOOR: f64 = 1e-6;

/// Options of the polynomial method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolynomialOptions {
    /// Highest power 2n of the even polynomial (even, 2..=[`MAX_DEGREE`]).
    pub degree: usize,
    /// Number of collocation points for the Laplace equation; `None`: 3 (n + 4). Must exceed the
    /// number of unknowns, n + 4.
    pub collocation: Option<usize>,
    /// Levenberg–Marquardt iteration budget.
    pub max_iterations: usize,
    /// Convergence: the scaled Levenberg–Marquardt step relative to the scaled unknowns.
    pub tolerance: f64,
    /// Weight of the boundary conditions relative to the (relative) Laplace residual.
    pub boundary_weight: f64,
    /// Largest Laplace residual accepted anywhere between the contact points, relative to the
    /// size of its terms, |H + 1/(y w) - y''/w^3| / (|H| + 1/(y w) + |y''|/w^3) (0: exact,
    /// 1: no balance at all); beyond it the polynomial is not a Laplace profile and the method
    /// refuses ([`MethodError::NoSolution`]). `f64::INFINITY` accepts any fit.
    pub max_residual: f64,
    /// Self-convergence in degree: from degree 4 on, the largest Laplace residual must be at
    /// most this fraction of that of the fit at about half the degree (degree 4: degree 2),
    /// unless it is below 1e-6, else [`MethodError::NoSolution`]. A bridge is the limit of the fits (the residual
    /// falls with the degree); beyond rupture the residual is the floor of an infeasible fit
    /// and stays. `f64::INFINITY` disables the check.
    pub max_residual_ratio: f64,
}

impl PolynomialOptions {
    /// Defaults for a polynomial of highest power `degree`.
    pub fn new(degree: usize) -> Self {
        Self {
            degree,
            collocation: None,
            max_iterations: 200,
            tolerance: 1e-10,
            boundary_weight: 1e6,
            max_residual: 0.1,
            max_residual_ratio: 0.5,
        }
    }
}

impl Default for PolynomialOptions {
    fn default() -> Self {
        Self::new(8)
    }
}

/// How a polynomial fit went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolynomialDiagnostics {
    /// Levenberg–Marquardt iterations (accepted and rejected steps).
    pub iterations: usize,
    /// Number of collocation points used.
    pub collocation: usize,
    /// RMS of the Laplace residual at the collocation points, over one curvature scale
    /// |H| + 1/h for the whole profile: the quantity the fit minimises.
    pub residual_rms: f64,
    /// Largest Laplace residual relative to its terms (see [`PolynomialOptions::max_residual`])
    /// on a fine sample between the contact points: the approximation error.
    pub residual_max: f64,
    /// The same for the fit at about half the degree (the continuation's previous stage), when
    /// there is one: the self-convergence check compares the two.
    pub residual_max_half: Option<f64>,
    /// Largest boundary-condition residual (positions over the length scale, slope conditions).
    pub boundary_residual: f64,
    /// Spread of y cos(phi) + (H/2) y^2 between the neck and the two contact lines, over F*: zero
    /// for an exact profile, so a measure of the force error.
    pub force_spread: f64,
    /// d(delta1)/dD* along the polynomial's family (radians per unit gap): < 0 on the stable branch.
    pub gap_sensitivity: f64,
    /// (profile volume + caps) / V*: how much Eq. 1's cancellation amplifies a relative error
    /// of the profile into V* (large for tiny bridges at high suction).
    pub volume_amplification: f64,
}

/// A converged polynomial bridge with its profile and diagnostics.
#[derive(Clone, Debug, PartialEq)]
pub struct PolynomialFit {
    /// The bridge.
    pub bridge: MethodBridge,
    /// Neck position x0 (sphere 1 centred at x = 0).
    pub neck_position: f64,
    /// Power-series coefficients a_0..a_n of y = sum a_k (x - x0)^(2k), converted from the
    /// Chebyshev representation of the fit (digits are lost to cancellation at high degree).
    pub coefficients: Vec<f64>,
    /// Diagnostics.
    pub diagnostics: PolynomialDiagnostics,
}

/// Solves with an even polynomial profile of highest power `degree` (default options otherwise).
///
/// # Errors
/// See [`solve_with`]. Never returns [`MethodOutcome::NoBridge`].
///
/// ```
/// use tablegen::methods::{polynomial, MethodOutcome};
/// let spec = tablegen::BridgeSpec::new(1.0, 40.0, 100.0).unwrap();
/// let Ok(MethodOutcome::Bridge(b)) = polynomial::solve(&spec, 0.005, 8) else { panic!() };
/// assert!((b.delta1 - b.delta2).abs() < 1e-6); // equal spheres: symmetric
/// assert!(polynomial::solve(&spec, 0.005, 7).is_err()); // odd degree refused
/// ```
pub fn solve(spec: &BridgeSpec, gap: f64, degree: usize) -> Result<MethodOutcome, MethodError> {
    solve_with(spec, gap, &PolynomialOptions::new(degree)).map(|f| MethodOutcome::Bridge(f.bridge))
}

/// Solves with the given options, returning the profile and the diagnostics.
///
/// # Errors
/// [`MethodError::Input`] for a bad gap, degree or collocation count;
/// [`MethodError::NotConverged`] when the iteration does not converge;
/// [`MethodError::NoSolution`] when the converged profile is not a stable necked bridge (see
/// the module documentation).
pub fn solve_with(
    spec: &BridgeSpec,
    gap: f64,
    opts: &PolynomialOptions,
) -> Result<PolynomialFit, MethodError> {
    check_gap(gap)?;
    let setup = Setup::new(opts)?;
    let (arc, note) = toroidal_guess(spec, gap);
    let arc = arc.ok_or_else(|| {
        MethodError::NoSolution(format!("no circular-arc starting profile at D* = {gap}"))
    })?;
    fit(spec, gap, opts, &setup, &arc).map_err(|e| match (e, note) {
        (MethodError::NoSolution(m), Some(n)) => MethodError::NoSolution(format!("{m} ({n})")),
        (MethodError::NotConverged(m), Some(n)) => MethodError::NotConverged(format!("{m} ({n})")),
        (e, _) => e,
    })
}

/// Checked sizes of the problem.
struct Setup {
    /// Number of collocation points.
    m: usize,
}

impl Setup {
    fn new(opts: &PolynomialOptions) -> Result<Self, MethodError> {
        let d = opts.degree;
        if d < 2 || d % 2 != 0 || d > MAX_DEGREE {
            return Err(InputError {
                field: "degree",
                value: d as f64,
                allowed: "an even integer in 2..=48",
            }
            .into());
        }
        let nc = d / 2 + 1;
        let nu = nc + 3;
        let m = opts.collocation.unwrap_or(3 * nu);
        if m <= nu {
            return Err(InputError {
                field: "collocation",
                value: m as f64,
                allowed: "more points than unknowns (degree/2 + 4)",
            }
            .into());
        }
        if !(opts.tolerance > 0.0 && opts.tolerance < 1.0) {
            return Err(InputError {
                field: "tolerance",
                value: opts.tolerance,
                allowed: "in (0, 1)",
            }
            .into());
        }
        if !(opts.boundary_weight >= 1.0 && opts.boundary_weight.is_finite()) {
            return Err(InputError {
                field: "boundary_weight",
                value: opts.boundary_weight,
                allowed: "finite and >= 1",
            }
            .into());
        }
        if !(opts.max_residual_ratio > 0.0) {
            return Err(InputError {
                field: "max_residual_ratio",
                value: opts.max_residual_ratio,
                allowed: "> 0",
            }
            .into());
        }
        if !(opts.max_residual > 0.0) {
            return Err(InputError {
                field: "max_residual",
                value: opts.max_residual,
                allowed: "> 0",
            }
            .into());
        }
        Ok(Self { m })
    }
}

/// The least-squares problem at fixed (spec, gap): unknowns u = [b_0..b_n, x0, delta1, delta2].
struct Problem {
    r: f64,
    theta: f64,
    h: f64,
    c2: f64,
    nc: usize,
    /// Collocation points as fractions of the way from contact point 1 to contact point 2.
    s: Vec<f64>,
    /// Length scale of the Chebyshev variable tau = (x - x0)/L.
    len: f64,
    /// Curvature scale of the Laplace residual.
    kappa: f64,
    /// Length scale of the position conditions.
    ly: f64,
    /// Boundary-condition weight.
    weight: f64,
}

/// y and its first three x-derivatives.
#[derive(Clone, Copy, Debug, Default)]
struct Jet {
    y: f64,
    p: f64,
    q: f64,
    y3: f64,
}

impl Problem {
    fn nu(&self) -> usize {
        self.nc + 3
    }
    fn rows(&self) -> usize {
        4 + self.s.len()
    }

    /// Even Chebyshev basis T_2k((x - x0)/L) and its x-derivatives up to the third, at t = x - x0.
    fn basis(&self, t: f64, out: &mut [[f64; 4]]) {
        let tau = t / self.len;
        let kmax = 2 * (self.nc - 1);
        // (T, T', T'', T''') in tau for orders k-1 and k.
        let mut prev = [1.0, 0.0, 0.0, 0.0];
        let mut cur = [tau, 1.0, 0.0, 0.0];
        let inv = 1.0 / self.len;
        let scale = [1.0, inv, inv * inv, inv * inv * inv];
        let mut put = |k: usize, v: &[f64; 4]| {
            if k % 2 == 0 {
                let o = &mut out[k / 2];
                for d in 0..4 {
                    o[d] = v[d] * scale[d];
                }
            }
        };
        put(0, &prev);
        for k in 1..=kmax {
            put(k, &cur);
            // T_{k+1} = 2 tau T_k - T_{k-1}, differentiated term by term.
            let next = [
                2.0 * tau * cur[0] - prev[0],
                2.0 * cur[0] + 2.0 * tau * cur[1] - prev[1],
                4.0 * cur[1] + 2.0 * tau * cur[2] - prev[2],
                6.0 * cur[2] + 2.0 * tau * cur[3] - prev[3],
            ];
            prev = cur;
            cur = next;
        }
    }

    fn jet(&self, b: &[f64], basis: &[[f64; 4]]) -> Jet {
        let mut j = Jet::default();
        for (bk, v) in b.iter().zip(basis) {
            j.y += bk * v[0];
            j.p += bk * v[1];
            j.q += bk * v[2];
            j.y3 += bk * v[3];
        }
        j
    }

    /// Contact-point abscissae for (delta1, delta2).
    fn contacts(&self, d1: f64, d2: f64) -> (f64, f64) {
        (self.r * d1.cos(), self.c2 - d2.cos())
    }

    /// The profile of `u` on a fine sample between its contact points (the fit only sees its
    /// nodes): `Ok((a_0, largest relative Laplace residual))`, or `Err((x, y))` at a point where
    /// y <= 0.
    fn sample(&self, u: &[f64]) -> Result<(f64, f64), (f64, f64)> {
        let nc = self.nc;
        let b = &u[..nc];
        let (xa, xb) = self.contacts(u[nc + 1], u[nc + 2]);
        let mut bas = vec![[0.0; 4]; nc];
        self.basis(0.0, &mut bas);
        let a0 = self.jet(b, &bas).y;
        let n = 16 * nc + 64;
        let mut res_max = 0.0f64;
        for i in 0..=n {
            let x = xa + (xb - xa) * i as f64 / n as f64;
            self.basis(x - u[nc], &mut bas);
            let j = self.jet(b, &bas);
            if !(j.y > 0.0) {
                return Err((x, j.y));
            }
            res_max = res_max.max(self.local_residual(&j));
        }
        Ok((a0, res_max))
    }

    /// Laplace residual relative to the size of its terms at the point,
    /// |H + 1/(y w) - y''/w^3| / (|H| + 1/(y w) + |y''|/w^3), in [0, 1]: 1 means the terms do not
    /// balance at all. (The fit's own residual uses one curvature scale for the whole profile,
    /// which understates errors where the local curvature is small.)
    fn local_residual(&self, j: &Jet) -> f64 {
        let w2 = 1.0 + j.p * j.p;
        let w = w2.sqrt();
        let (a, c) = (1.0 / (j.y * w), j.q / (w2 * w));
        (self.h + a - c).abs() / (self.h.abs() + a.abs() + c.abs())
    }

    /// Relative Laplace residual and its partial derivatives in (y, y', y'').
    fn laplace(&self, j: &Jet) -> (f64, [f64; 3]) {
        let w2 = 1.0 + j.p * j.p;
        let w = w2.sqrt();
        let w3 = w2 * w;
        let g = self.h + 1.0 / (j.y * w) - j.q / w3;
        let dy = -1.0 / (j.y * j.y * w);
        let dp = -j.p / (j.y * w3) + 3.0 * j.q * j.p / (w3 * w2);
        let dq = -1.0 / w3;
        let k = 1.0 / self.kappa;
        (g * k, [dy * k, dp * k, dq * k])
    }

    /// Residuals at `u` (only the four boundary rows when `bc_only`); with `jac`, also the
    /// Jacobian, whose extra last column is d/dD*. Returns false where the profile is not
    /// positive at a node (the residual is undefined) or a value is not finite.
    fn eval(
        &self,
        u: &[f64],
        res: &mut [f64],
        mut jac: Option<&mut Mat<f64>>,
        bc_only: bool,
    ) -> bool {
        let nc = self.nc;
        let b = &u[..nc];
        let (x0, d1, d2) = (u[nc], u[nc + 1], u[nc + 2]);
        let (ix0, id1, id2, igap) = (nc, nc + 1, nc + 2, nc + 3);
        // Filling angles outside (0, pi) are no contact points: reject, so the iteration
        // cannot wander round the sphere.
        if !(d1 > 0.0 && d1 < PI && d2 > 0.0 && d2 < PI) {
            return false;
        }
        let (s1, c1) = d1.sin_cos();
        let (s2, c2) = d2.sin_cos();
        let (xa, xb) = self.contacts(d1, d2);
        let phi1 = d1 + self.theta - FRAC_PI_2;
        let phi2 = FRAC_PI_2 - self.theta - d2;
        let (sp1, cp1) = phi1.sin_cos();
        let (sp2, cp2) = phi2.sin_cos();
        let w = self.weight;
        let wl = w / self.ly;
        let mut bas = vec![[0.0; 4]; nc];
        if let Some(jm) = jac.as_deref_mut() {
            jm.fill(0.0);
        }

        // Sphere 1: position and slope.
        self.basis(xa - x0, &mut bas);
        let j1 = self.jet(b, &bas);
        res[0] = wl * (j1.y - self.r * s1);
        res[1] = w * (j1.p * cp1 - sp1);
        if let Some(jm) = jac.as_deref_mut() {
            let dt = -self.r * s1; // dt/d(delta1) of the contact abscissa
            for k in 0..nc {
                jm[(0, k)] = wl * bas[k][0];
                jm[(1, k)] = w * bas[k][1] * cp1;
            }
            jm[(0, ix0)] = -wl * j1.p;
            jm[(0, id1)] = wl * (j1.p * dt - self.r * c1);
            jm[(1, ix0)] = -w * j1.q * cp1;
            jm[(1, id1)] = w * (j1.q * dt * cp1 - j1.p * sp1 - cp1);
        }
        // Sphere 2: position and slope.
        self.basis(xb - x0, &mut bas);
        let j2 = self.jet(b, &bas);
        res[2] = wl * (j2.y - s2);
        res[3] = w * (j2.p * cp2 - sp2);
        if let Some(jm) = jac.as_deref_mut() {
            for k in 0..nc {
                jm[(2, k)] = wl * bas[k][0];
                jm[(3, k)] = w * bas[k][1] * cp2;
            }
            jm[(2, ix0)] = -wl * j2.p;
            jm[(2, id2)] = wl * (j2.p * s2 - c2);
            jm[(2, igap)] = wl * j2.p;
            jm[(3, ix0)] = -w * j2.q * cp2;
            jm[(3, id2)] = w * (j2.q * s2 * cp2 + j2.p * sp2 + cp2);
            jm[(3, igap)] = w * j2.q * cp2;
        }
        if bc_only {
            return res[..4].iter().all(|v| v.is_finite());
        }
        // Laplace equation at the collocation points (weights 1/sqrt(m): an RMS).
        let cw = 1.0 / (self.s.len() as f64).sqrt();
        for (i, &s) in self.s.iter().enumerate() {
            let row = 4 + i;
            let x = xa + (xb - xa) * s;
            self.basis(x - x0, &mut bas);
            let jt = self.jet(b, &bas);
            if !(jt.y > 0.0) {
                return false;
            }
            let (g, [gy, gp, gq]) = self.laplace(&jt);
            res[row] = cw * g;
            if let Some(jm) = jac.as_deref_mut() {
                for k in 0..nc {
                    jm[(row, k)] = cw * (gy * bas[k][0] + gp * bas[k][1] + gq * bas[k][2]);
                }
                let gt = cw * (gy * jt.p + gp * jt.q + gq * jt.y3);
                jm[(row, ix0)] = -gt;
                jm[(row, id1)] = gt * (1.0 - s) * (-self.r * s1);
                jm[(row, id2)] = gt * s * s2;
                jm[(row, igap)] = gt * s;
            }
        }
        res.iter().all(|v| v.is_finite())
    }
}

/// Moves `u` back onto the boundary conditions by Newton steps of least scaled norm (scaling
/// `diag`). A Gauss–Newton step satisfies the weighted boundary conditions only to first order;
/// the second-order violation, amplified by the weight, would otherwise confine the iteration to
/// tiny steps along the curved constraint set. Returns false when the restoration fails.
fn project(prob: &Problem, u: &mut [f64], diag: &[f64]) -> bool {
    let nu = prob.nu();
    let mut r = [0.0; 4];
    let mut jb = Mat::<f64>::zeros(4, nu + 1);
    let mut last = f64::INFINITY;
    for _ in 0..40 {
        if !prob.eval(u, &mut r, Some(&mut jb), true) {
            return false;
        }
        let rmax = r.iter().map(|v| v.abs()).fold(0.0, f64::max) / prob.weight;
        // Done at rounding level, or when Newton stops gaining once close.
        if rmax <= 1e-15 || (rmax <= 1e-11 && rmax > 0.25 * last) {
            return true;
        }
        last = rmax;
        // Scaled Jacobian A = J_b D^-1; least-norm step D du = -A^T (A A^T)^-1 r.
        let a = Mat::from_fn(4, nu, |i, j| jb[(i, j)] / diag[j]);
        let aat = Mat::from_fn(4, 4, |i, k| (0..nu).map(|j| a[(i, j)] * a[(k, j)]).sum::<f64>());
        let rhs = Mat::from_fn(4, 1, |i, _| r[i]);
        let z = aat.partial_piv_lu().solve(&rhs);
        for j in 0..nu {
            let dj: f64 = (0..4).map(|i| a[(i, j)] * z[(i, 0)]).sum();
            u[j] -= dj / diag[j];
        }
        if !u.iter().all(|v| v.is_finite()) {
            return false;
        }
    }
    last <= 1e-11
}

/// Power-series coefficients of T_2k(tau), k = 0..nc-1, in powers tau^(2j).
fn chebyshev_even_monomials(nc: usize) -> Vec<Vec<f64>> {
    let kmax = 2 * (nc - 1);
    let mut t: Vec<Vec<f64>> = vec![vec![1.0], vec![0.0, 1.0]];
    for k in 1..kmax {
        let mut next = vec![0.0; k + 2];
        for (i, c) in t[k].iter().enumerate() {
            next[i + 1] += 2.0 * c;
        }
        for (i, c) in t[k - 1].iter().enumerate() {
            next[i] -= c;
        }
        t.push(next);
    }
    (0..nc).map(|k| t[2 * k].iter().step_by(2).copied().collect()).collect()
}

/// Degree continuation: the degrees of the stages, each about twice the previous one, from
/// degree 4 (degree 2 for degree 4 itself, which needs a lower fit to compare with) up to
/// `degree`.
fn stages(degree: usize) -> Vec<usize> {
    if degree <= 2 {
        return vec![degree];
    }
    let lower = if degree == 4 { 2 } else { (2 * (degree / 4)).max(4) };
    let mut v = stages(lower);
    v.push(degree);
    v
}

/// Fits the polynomial from the arc `arc` and checks the result.
///
/// Each degree above 4 starts from the converged fit of about half the degree (padded with zero
/// coefficients, the same function), down to degree 4 started from the arc: a high-degree
/// polynomial started from the arc has to bend its steep ends onto the contact slopes all at
/// once, overshoots and dips below the axis. The half-degree fit also serves the
/// self-convergence check in [`finish`].
fn fit(
    spec: &BridgeSpec,
    gap: f64,
    opts: &PolynomialOptions,
    setup: &Setup,
    arc: &Arc,
) -> Result<PolynomialFit, MethodError> {
    let (r, th, h) = (spec.r(), spec.theta(), spec.h());
    let c2 = r + gap + 1.0;
    let (xa, xb) = (r * arc.d1.cos(), c2 - arc.d2.cos());
    let len = (xa - arc.xc).abs().max((xb - arc.xc).abs()).max(1e-300);
    let y_contact = (r * arc.d1.sin()).min(arc.d2.sin());
    let hn = arc.neck();
    let y_ref = if hn > 0.0 { hn.min(y_contact) } else { y_contact };
    let problem = |nc: usize, m: usize| Problem {
        r,
        theta: th,
        h,
        c2,
        nc,
        // Chebyshev–Gauss points in (0, 1): clustered toward the contact lines, where y' is
        // largest.
        s: (0..m).map(|j| 0.5 * (1.0 - (PI * (j as f64 + 0.5) / m as f64).cos())).collect(),
        len,
        kappa: h.abs() + 1.0 / y_ref,
        ly: y_ref.min(xb - xa),
        weight: opts.boundary_weight,
    };
    let stages = stages(opts.degree);
    let last = stages.len() - 1;
    // Intermediate stages use the default collocation count of their degree.
    let colloc = |i: usize| if i == last { setup.m } else { 3 * (stages[i] / 2 + 4) };
    let first = problem(stages[0] / 2 + 1, colloc(0));

    // Starting coefficients: least-squares fit of the arc at the collocation points and ends.
    let mut u = {
        let nc = first.nc;
        let pts: Vec<f64> = std::iter::once(0.0)
            .chain(first.s.iter().copied())
            .chain(std::iter::once(1.0))
            .map(|s| xa + (xb - xa) * s)
            .collect();
        let mut bas = vec![[0.0; 4]; nc];
        let mut a = Mat::<f64>::zeros(pts.len(), nc);
        let mut rhs = vec![0.0; pts.len()];
        for (i, &x) in pts.iter().enumerate() {
            first.basis(x - arc.xc, &mut bas);
            for k in 0..nc {
                a[(i, k)] = bas[k][0];
            }
            let dx = (x - arc.xc).clamp(-arc.rho, arc.rho);
            rhs[i] = arc.yc - (arc.rho * arc.rho - dx * dx).sqrt();
        }
        let mut u = lstsq(&a, &rhs);
        u.extend([arc.xc, arc.d1, arc.d2]);
        u
    };
    let mut iterations = 0;
    let mut prob = first;
    let mut half_fit = None;
    for (i, &deg) in stages.iter().enumerate() {
        if i > 0 {
            let tail = u.split_off(prob.nc);
            u.resize(deg / 2 + 1, 0.0);
            u.extend(tail);
            prob = problem(deg / 2 + 1, colloc(i));
        }
        // Intermediate fits only start the next stage and give a residual to compare with.
        let stage_opts = if i < last {
            PolynomialOptions { tolerance: opts.tolerance.max(1e-6), ..*opts }
        } else {
            *opts
        };
        let lm = levenberg_marquardt(&prob, u, &stage_opts).map_err(|e| match e {
            MethodError::NotConverged(m) if i < last => MethodError::NotConverged(format!(
                "{m}, at degree {deg} on the way to {}",
                opts.degree
            )),
            e => e,
        })?;
        iterations += lm.iterations;
        if i == last {
            return finish(spec, gap, opts, &prob, &Lm { iterations, ..lm }, half_fit);
        }
        half_fit = prob.sample(&lm.u).ok().map(|(_, res_max)| (deg, res_max));
        u = lm.u;
    }
    unreachable!("the last stage returns")
}

/// Checks the converged profile and assembles the bridge.
fn finish(
    spec: &BridgeSpec,
    gap: f64,
    opts: &PolynomialOptions,
    prob: &Problem,
    lm: &Lm,
    half_fit: Option<(usize, f64)>,
) -> Result<PolynomialFit, MethodError> {
    let (r, th, h) = (spec.r(), spec.theta(), spec.h());
    let (nc, nu, rows) = (prob.nc, prob.nu(), prob.rows());
    let u = &lm.u;
    let b = &u[..nc];
    let (x0, d1, d2) = (u[nc], u[nc + 1], u[nc + 2]);
    let (xa, xb) = prob.contacts(d1, d2);
    if !(d1 > 0.0 && d2 > 0.0 && d1 + d2 + 2.0 * th < PI && xb > xa) {
        return Err(MethodError::NoSolution(format!(
            "filling angles out of range (delta1 = {:.4} deg, delta2 = {:.4} deg)",
            d1.to_degrees(),
            d2.to_degrees()
        )));
    }
    let bc = lm.res[..4].iter().map(|v| v.abs()).fold(0.0, f64::max) / prob.weight;
    if !(bc <= 1e-6) {
        return Err(MethodError::NoSolution(format!(
            "the boundary conditions cannot be met (residual {bc:.3e})"
        )));
    }
    if !(x0 > xa && x0 < xb) {
        return Err(MethodError::NoSolution(format!(
            "no neck between the contact lines (x0 = {x0:.6}, contact points at {xa:.6} and \
             {xb:.6}): the even polynomial assumes a neck, and bridges without one \
             (delta1 + theta > 90 deg) are out of its reach"
        )));
    }
    let (a0, res_max) = prob.sample(u).map_err(|(x, y)| {
        MethodError::NoSolution(format!("the profile reaches y = {y:.3e} <= 0 at x = {x:.6}"))
    })?;
    if !(a0 > 0.0) {
        return Err(MethodError::NoSolution(format!("neck radius a_0 = {a0:.3e} is not positive")));
    }
    if !(res_max <= opts.max_residual) {
        return Err(MethodError::NoSolution(format!(
            "a polynomial of degree {} cannot represent a bridge here: its Laplace residual \
             reaches {:.0}% of the curvature (limit {:.0}%); steep contact lines (small theta \
             and filling angle) need high degrees, and beyond rupture no degree helps",
            opts.degree,
            100.0 * res_max,
            100.0 * opts.max_residual
        )));
    }
    // Self-convergence: a bridge is the limit of the fits as the degree grows (residual -> 0);
    // beyond rupture the residual is the floor of an infeasible fit and does not fall.
    if let Some((dh, rh)) = half_fit {
        if res_max > RESIDUAL_FLOOR && !(res_max <= opts.max_residual_ratio * rh) {
            return Err(MethodError::NoSolution(format!(
                "no bridge the polynomial converges to: the Laplace residual does not fall with \
                 the degree ({rh:.3e} at degree {dh}, {res_max:.3e} at degree {}), the floor of \
                 an infeasible fit; the gap is probably beyond rupture",
                opts.degree
            )));
        }
    }
    // Stable branch: d(delta1)/dD* < 0 along the polynomial's own family.
    let jm = Mat::from_fn(rows, nu, |i, j| lm.jac[(i, j)]);
    let dgap: Vec<f64> = (0..rows).map(|i| -lm.jac[(i, nu)]).collect();
    let du = lstsq(&jm, &dgap);
    let sens = du[nc + 1];
    if !sens.is_finite() {
        return Err(MethodError::NoSolution(
            "the Jacobian is singular at the solution: no isolated bridge (a fold?)".into(),
        ));
    }
    if !(sens < 0.0) {
        return Err(MethodError::NoSolution(format!(
            "unstable branch: d(delta1)/dD* = {sens:.3e} >= 0 (the stable bridge has the gap \
             shrinking as delta1 grows)"
        )));
    }
    // Volume (Eq. 1): Gauss–Legendre exact for y^2 (degree 4n), minus the caps.
    let (gx, gw) = crate::quadrature::gauss_legendre(2 * nc);
    let (mid, half) = (0.5 * (xa + xb), 0.5 * (xb - xa));
    let mut bas = vec![[0.0; 4]; nc];
    let mut vp = 0.0;
    for (t, wq) in gx.iter().zip(&gw) {
        prob.basis(mid + half * t - x0, &mut bas);
        let y = prob.jet(b, &bas).y;
        vp += wq * half * y * y;
    }
    vp *= PI;
    let cap = |hh: f64, rad: f64| PI * hh * hh * (3.0 * rad - hh) / 3.0;
    let vers = |d: f64| 2.0 * (0.5 * d).sin().powi(2);
    let caps = cap(r * vers(d1), r) + cap(vers(d2), 1.0);
    let volume = vp - caps;
    let force = a0 + 0.5 * h * a0 * a0;
    // Force spread: F from the contact-line data, which an exact profile would share.
    let f_contact = |y: f64, phi: f64| y * phi.cos() + 0.5 * h * y * y;
    let f1 = f_contact(r * d1.sin(), d1 + th - FRAC_PI_2);
    let f2 = f_contact(d2.sin(), FRAC_PI_2 - th - d2);
    let spread = ((f1 - force).abs().max((f2 - force).abs())) / force.abs();
    if !(volume.is_finite() && force.is_finite() && volume > 0.0) {
        return Err(MethodError::NoSolution(format!(
            "unphysical volume or force (V* = {volume:.3e}, F* = {force:.3e})"
        )));
    }
    let colloc = &lm.res[4..];
    let residual_rms = norm(colloc); // rows carry 1/sqrt(m): this is the RMS
                                     // Power series: a_j = sum_k b_k c_{k,j} / L^(2j).
    let mono = chebyshev_even_monomials(nc);
    let coefficients = (0..nc)
        .map(|j| {
            let s: f64 = (j..nc).map(|k| b[k] * mono[k][j]).sum();
            s / prob.len.powi(2 * j as i32)
        })
        .collect();
    Ok(PolynomialFit {
        bridge: MethodBridge {
            gap,
            volume,
            force,
            delta1: d1.to_degrees(),
            delta2: d2.to_degrees(),
            neck_radius: Some(a0),
            rupture_gap: None,
            iterations: lm.iterations,
        },
        neck_position: x0,
        coefficients,
        diagnostics: PolynomialDiagnostics {
            iterations: lm.iterations,
            collocation: prob.s.len(),
            residual_rms,
            residual_max: res_max,
            residual_max_half: half_fit.map(|(_, r)| r),
            boundary_residual: bc,
            force_spread: spread,
            gap_sensitivity: sens,
            volume_amplification: (vp + caps) / volume,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::start::toroidal_roots;
    use super::*;
    use crate::{rupture, solve as exact, Outcome, SolveOptions};

    fn exact_bridge(spec: &BridgeSpec, gap: f64) -> crate::Bridge {
        match exact(spec, gap, &SolveOptions::default()).unwrap() {
            Outcome::Bridge(b) => b,
            Outcome::NoBridge(_) => panic!("no exact bridge at D* = {gap}"),
        }
    }

    fn rupt(spec: &BridgeSpec) -> f64 {
        rupture(spec, &SolveOptions::default()).unwrap().rupture_gap
    }

    /// Relative V* and F* errors of a polynomial fit against the exact solver.
    fn errors(
        spec: &BridgeSpec,
        gap: f64,
        opts: &PolynomialOptions,
    ) -> Result<(f64, f64), MethodError> {
        let f = solve_with(spec, gap, opts)?;
        let e = exact_bridge(spec, gap);
        Ok(((f.bridge.volume - e.volume) / e.volume, (f.bridge.force - e.force) / e.force))
    }

    fn no_gates(degree: usize) -> PolynomialOptions {
        PolynomialOptions {
            max_residual: f64::INFINITY,
            max_residual_ratio: f64::INFINITY,
            ..PolynomialOptions::new(degree)
        }
    }

    const FRACS: [f64; 3] = [0.0, 0.4, 0.8];

    #[test]
    fn equal_spheres_agree_with_the_exact_solver() {
        // Measured worst |dV|, |dF| over H in {10, 100, 1000} and D*/D*_rupt in {0, 0.4, 0.8}
        // (release build): degree 8: theta 30: 1.3e-2, theta 40: 1.5e-3; degree 12: theta 20:
        // 1.0e-2, theta 30: 5.5e-4, theta 40: 2.3e-5. Bounds about twice that.
        let cases = [
            (8, 30.0, 2.5e-2),
            (8, 40.0, 3e-3),
            (12, 20.0, 2e-2),
            (12, 30.0, 1.2e-3),
            (12, 40.0, 5e-5),
        ];
        for (deg, th, bound) in cases {
            for hh in [10.0, 100.0, 1000.0] {
                let spec = BridgeSpec::new(1.0, th, hh).unwrap();
                let dr = rupt(&spec);
                for frac in FRACS {
                    let opts = PolynomialOptions::new(deg);
                    let (dv, df) = errors(&spec, frac * dr, &opts)
                        .unwrap_or_else(|e| panic!("deg {deg} theta {th} H {hh} {frac}: {e}"));
                    assert!(
                        dv.abs() <= bound && df.abs() <= bound,
                        "deg {deg} theta {th} H {hh} {frac}: dV {dv:.2e} dF {df:.2e} > {bound:.1e}"
                    );
                }
            }
        }
    }

    #[test]
    fn small_contact_angles_are_refused_or_accurate() {
        // theta <= 10 deg: steep contact lines; the residual checks refuse what the degree
        // cannot represent (at theta = 0, H = 1000 the degree-4 start may not even converge),
        // and what is returned is within 2e-2 (measured <= 1.2e-2).
        for th in [0.0, 10.0] {
            for hh in [10.0, 100.0, 1000.0] {
                let spec = BridgeSpec::new(1.0, th, hh).unwrap();
                let dr = rupt(&spec);
                for frac in FRACS {
                    for deg in [8, 16] {
                        match errors(&spec, frac * dr, &PolynomialOptions::new(deg)) {
                            Ok((dv, _)) => assert!(
                                dv.abs() <= 2e-2 && !(th == 0.0 && hh == 1000.0),
                                "theta {th} H {hh} {frac} deg {deg}: dV {dv:.2e}"
                            ),
                            Err(MethodError::NoSolution(_) | MethodError::NotConverged(_)) => {}
                            Err(e) => panic!("theta {th} H {hh} {frac} deg {deg}: {e}"),
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn error_decreases_with_degree() {
        // Without the acceptance checks, from the parabola up: every 4 degrees the V* error
        // falls, down to <= 1e-3 at degree 18.
        let cases = [
            (1.0, 40.0, 1000.0, 0.8),
            (1.0, 20.0, 100.0, 0.4),
            (1.0, 0.0, 10.0, 0.0),
            (1.0, 10.0, 100.0, 0.4),
            (0.5, 30.0, 10.0, 0.4),
        ];
        for (r, th, hh, frac) in cases {
            let spec = BridgeSpec::new(r, th, hh).unwrap();
            let gap = frac * rupt(&spec);
            let errs: Vec<f64> = [2, 6, 10, 14, 18]
                .iter()
                .map(|&d| errors(&spec, gap, &no_gates(d)).unwrap().0.abs())
                .collect();
            assert!(errs.windows(2).all(|w| w[1] < w[0]), "r {r} theta {th} H {hh}: {errs:?}");
            assert!(errs[4] <= 1e-3, "r {r} theta {th} H {hh}: {errs:?}");
        }
    }

    #[test]
    fn bridge_without_neck_is_refused() {
        let spec = BridgeSpec::new(0.05, 0.0, 0.01).unwrap();
        let e = exact_bridge(&spec, 0.0);
        assert!(e.delta1 > 90.0 && e.neck_radius.is_none());
        for deg in [2, 4, 8, 16] {
            for opts in [PolynomialOptions::new(deg), no_gates(deg)] {
                match solve_with(&spec, 0.0, &opts) {
                    Err(MethodError::NoSolution(m)) => assert!(m.contains("no neck"), "{m}"),
                    other => panic!("degree {deg}: {other:?}"),
                }
            }
        }
    }

    #[test]
    fn unstable_branch_is_refused() {
        // Started from the arc on the unstable side, the fit converges to the unstable
        // polynomial bridge, which the sensitivity check refuses.
        for (r, th, hh, frac) in
            [(1.0, 20.0, 100.0, 0.5), (1.0, 40.0, 10.0, 0.8), (0.5, 30.0, 10.0, 0.3)]
        {
            let spec = BridgeSpec::new(r, th, hh).unwrap();
            let gap = frac * rupt(&spec);
            let arc = toroidal_roots(&spec, gap).unstable.unwrap();
            let opts = PolynomialOptions::new(8);
            let setup = Setup::new(&opts).unwrap();
            match fit(&spec, gap, &opts, &setup, &arc) {
                Err(MethodError::NoSolution(m)) => assert!(m.contains("unstable"), "{m}"),
                other => panic!("r {r} theta {th} H {hh}: {other:?}"),
            }
            // From the method's own (stable) start the same case is a bridge.
            assert!(solve(&spec, gap, 8).is_ok());
        }
    }

    #[test]
    fn gaps_well_beyond_rupture_are_refused() {
        for (r, th, hh, frac) in [
            (1.0, 30.0, 1.0, 1.2),
            (1.0, 30.0, 100.0, 1.2),
            (0.2, 30.0, 0.0, 1.05),
            (1.0, 80.0, 1.0, 1.05),
            (1.0, 60.0, 100.0, 1.2),
        ] {
            let spec = BridgeSpec::new(r, th, hh).unwrap();
            let gap = frac * rupt(&spec);
            for deg in [8, 16] {
                match solve(&spec, gap, deg) {
                    Err(MethodError::NoSolution(_)) | Err(MethodError::NotConverged(_)) => {}
                    other => panic!("r {r} theta {th} H {hh} {frac} deg {deg}: {other:?}"),
                }
            }
        }
    }

    #[test]
    fn bad_input_is_refused() {
        let spec = BridgeSpec::new(0.5, 30.0, 10.0).unwrap();
        for gap in [-1e-3, f64::NAN, f64::INFINITY] {
            match solve(&spec, gap, 8) {
                Err(MethodError::Input(e)) => assert_eq!(e.field, "gap"),
                other => panic!("gap {gap}: {other:?}"),
            }
        }
        for deg in [0, 1, 3, 7, MAX_DEGREE + 2] {
            match solve(&spec, 0.01, deg) {
                Err(MethodError::Input(e)) => assert_eq!(e.field, "degree"),
                other => panic!("degree {deg}: {other:?}"),
            }
        }
        let few = PolynomialOptions { collocation: Some(8), ..PolynomialOptions::new(8) };
        assert!(
            matches!(solve_with(&spec, 0.01, &few), Err(MethodError::Input(e)) if e.field == "collocation")
        );
        let tol = PolynomialOptions { tolerance: 0.0, ..PolynomialOptions::new(8) };
        assert!(matches!(solve_with(&spec, 0.01, &tol), Err(MethodError::Input(_))));
    }

    #[test]
    fn profile_is_consistent() {
        // Equal spheres: symmetric about the midpoint; the power series reproduces the contact
        // points; F* is the neck formula; iterations are reported.
        let spec = BridgeSpec::new(1.0, 30.0, 100.0).unwrap();
        let gap = 0.5 * rupt(&spec);
        let f = solve_with(&spec, gap, &PolynomialOptions::new(10)).unwrap();
        let b = f.bridge;
        assert!((b.delta1 - b.delta2).abs() < 1e-8, "{b:?}");
        assert!((f.neck_position - (1.0 + 0.5 * gap)).abs() < 1e-10);
        let a0 = b.neck_radius.unwrap();
        assert_eq!(a0, f.coefficients[0]);
        assert!((b.force - (a0 + 0.5 * spec.h() * a0 * a0)).abs() < 1e-15);
        let (d1, t1) =
            (b.delta1.to_radians(), spec.r() * b.delta1.to_radians().cos() - f.neck_position);
        let y1: f64 =
            f.coefficients.iter().enumerate().map(|(k, a)| a * t1.powi(2 * k as i32)).sum();
        assert!((y1 - d1.sin()).abs() < 1e-9 * d1.sin(), "{y1} {}", d1.sin());
        assert!(b.iterations > 0 && b.rupture_gap.is_none());
        let d = f.diagnostics;
        assert!(d.boundary_residual < 1e-9 && d.gap_sensitivity < 0.0);
        assert!(d.residual_max <= 0.1 && d.residual_max_half.unwrap() > d.residual_max);
        // Unequal spheres: the force at the neck and at the contact lines agree to the fit's
        // accuracy.
        let spec = BridgeSpec::new(0.5, 40.0, 10.0).unwrap();
        let f = solve_with(&spec, 0.0, &PolynomialOptions::new(12)).unwrap();
        assert!(f.diagnostics.force_spread < 1e-6, "{:?}", f.diagnostics);
    }

    #[test]
    fn answers_are_finite_or_explicit_errors() {
        // A sweep over the whole input domain and past rupture: every answer is a finite,
        // physical bridge or a typed error; inside the exact domain, returned volumes are
        // within 0.4 of the exact ones (the worst, 0.36, is at H = 1e5 just below rupture,
        // where dV*/dD* diverges; elsewhere <= 0.05).
        let mut n_ok = 0;
        for r in [0.05, 0.3, 1.0] {
            for th in [0.0, 30.0, 70.0] {
                for hh in [-0.5, 0.0, 1.0, 100.0, 1e5] {
                    let spec = BridgeSpec::new(r, th, hh).unwrap();
                    let dr = rupt(&spec);
                    for frac in [0.0, 0.5, 0.95, 1.3] {
                        let gap = frac * dr;
                        for deg in [4, 8] {
                            match solve_with(&spec, gap, &PolynomialOptions::new(deg)) {
                                Ok(f) => {
                                    let b = f.bridge;
                                    for v in [
                                        b.volume,
                                        b.force,
                                        b.delta1,
                                        b.delta2,
                                        b.neck_radius.unwrap(),
                                    ] {
                                        assert!(v.is_finite() && v > 0.0, "{b:?}");
                                    }
                                    assert!(b.delta1 < 180.0 && b.delta2 < 180.0);
                                    if let Ok(Outcome::Bridge(e)) =
                                        exact(&spec, gap, &SolveOptions::default())
                                    {
                                        let dv = ((b.volume - e.volume) / e.volume).abs();
                                        assert!(
                                            dv < 0.4,
                                            "r {r} theta {th} H {hh} {frac} {deg}: {dv:.2e}"
                                        );
                                        n_ok += 1;
                                    }
                                }
                                Err(MethodError::Input(e)) => panic!("valid input refused: {e}"),
                                Err(_) => {}
                            }
                        }
                    }
                }
            }
        }
        assert!(n_ok > 100, "only {n_ok} bridges");
    }
}
