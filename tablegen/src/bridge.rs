//! A pendular bridge and its family at one suction (the exact method, the seed's Method IV): the
//! bridge type, the solve options and errors, and the evaluation of the family D*(delta1); the
//! fold is found by [`crate::rupture()`] and the stable root by [`crate::suction`], above it.
//!
//! At fixed (r, theta, H) the bridges form a one-parameter family, parametrised here by the filling
//! angle delta1 on the smaller sphere. Along it the gap D*(delta1) rises from 0 (thin-neck end),
//! reaches its maximum D*_rupt at the fold, and falls back through 0 (the bridge at contact) into
//! overlap. The stable bridge under suction control is the root of D*(delta1) = D* on the
//! large-delta1 side of the fold; the small-delta1 root is the unstable one and is never returned.
//! D*(delta1) and dD*/d(delta1) are computed by quadrature (see [`crate::profile`]), so the fold
//! is a well-conditioned root of dD*/d(delta1) and the bridge a bracketed root of D*(delta1) - D*.

use crate::geometry::{BridgeSpec, Contact, InputError};
use std::f64::consts::PI;
use std::fmt;

/// Solver options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveOptions {
    /// A-priori relative error bound asked of each quadrature.
    pub quadrature_eps: f64,
    /// Absolute tolerance on the filling angle delta1 (radians), relative to delta1.
    pub delta_rtol: f64,
    /// Budget of gap evaluations for one solve.
    pub max_evaluations: usize,
    /// A neighbouring solution to start from (a warm solve), if any.
    pub guess: Option<Guess>,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self { quadrature_eps: 1e-16, delta_rtol: 4e-15, max_evaluations: 400, guess: None }
    }
}

/// Where a warm solve starts: the filling angles of a neighbouring solution (radians).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Guess {
    /// delta1 of the neighbouring bridge.
    pub delta1: f64,
    /// delta1 at the neighbouring fold.
    pub delta1_fold: f64,
}

/// Which bridge of the family was returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Branch {
    /// The large-volume side of the fold (stable under suction control).
    Stable,
    /// Exactly at the fold (D* = D*_rupt).
    Fold,
}

impl Branch {
    /// Name used in JSON.
    pub fn as_str(&self) -> &'static str {
        match self {
            Branch::Stable => "stable",
            Branch::Fold => "fold",
        }
    }
}

/// How a solve went.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Diagnostics {
    /// Gap evaluations (each one quadrature) in the whole solve, fold included.
    pub evaluations: usize,
    /// Root-finding iterations spent on the gap equation (after the fold).
    pub iterations: usize,
    /// Integrand evaluations in the final quadrature.
    pub quadrature_nodes: usize,
    /// A-priori relative error bound of the quadratures.
    pub quadrature_error_bound: f64,
    /// Width of the final bracket on delta1 (radians): the root's uncertainty.
    pub delta1_uncertainty: f64,
    /// |D*(delta1) - D*| at the returned bridge.
    pub gap_residual: f64,
    /// Estimated relative error of V*: the quadrature bound plus rounding, amplified by the
    /// cancellation in V* = V_profile - caps (large for tiny bridges far outside the domain).
    pub volume_error_estimate: f64,
}

/// A liquid bridge, dimensionless (lengths over R2, V* = V/R2^3, F* = F/(2 pi sigma R2)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bridge {
    /// Gap D*.
    pub gap: f64,
    /// Liquid volume V* (profile volume minus both wetted caps, the seed's Eq. 1).
    pub volume: f64,
    /// Axial force F* (attractive positive).
    pub force: f64,
    /// Filling angle on the smaller sphere (degrees).
    pub delta1: f64,
    /// Filling angle on the larger sphere (degrees).
    pub delta2: f64,
    /// Neck radius, when the profile has a neck between the contact lines.
    pub neck_radius: Option<f64>,
    /// Smallest profile radius (the neck, or the smaller contact-line radius).
    pub min_radius: f64,
    /// Liquid–gas area over R2^2.
    pub area: f64,
    /// Rupture gap D*_rupt at this (r, theta, H).
    pub rupture_gap: f64,
    /// Tangent angles of the profile at sphere 1 and sphere 2 (radians).
    pub phi: (f64, f64),
    /// Which bridge of the family.
    pub branch: Branch,
    /// Solver diagnostics.
    pub diagnostics: Diagnostics,
    /// delta1 at the fold (radians), for warm starts.
    pub delta1_fold: f64,
}

impl Bridge {
    /// This bridge as a starting point for a neighbouring solve.
    pub fn guess(&self) -> Guess {
        Guess { delta1: self.delta1.to_radians(), delta1_fold: self.delta1_fold }
    }
}

/// The outcome of a solve that did not fail.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// A stable bridge exists.
    Bridge(Bridge),
    /// D* > D*_rupt: no bridge at this suction; the fold bridge is given.
    NoBridge(Bridge),
}

/// Why a solve failed.
#[derive(Clone, Debug, PartialEq)]
pub enum SolveError {
    /// Bad input.
    Input(InputError),
    /// The family has no fold on the increasing-tangent-angle branch (e.g. H <= 0 cases the
    /// solver does not cover).
    NoFold(String),
    /// A quadrature could not meet its bound.
    Quadrature(String),
    /// A root search did not converge within its budget.
    NotConverged(String),
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::Input(e) => write!(f, "{e}"),
            SolveError::NoFold(m) => write!(f, "no fold found: {m}"),
            SolveError::Quadrature(m) => write!(f, "quadrature failed: {m}"),
            SolveError::NotConverged(m) => write!(f, "did not converge: {m}"),
        }
    }
}

impl std::error::Error for SolveError {}

impl From<InputError> for SolveError {
    fn from(e: InputError) -> Self {
        SolveError::Input(e)
    }
}

/// One evaluation of the family at delta1.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Eval {
    pub contact: Contact,
    pub gap: f64,
    pub slope: f64,
}

/// The family at fixed (r, theta, H), with an evaluation counter.
pub(crate) struct Family<'a> {
    pub spec: &'a BridgeSpec,
    pub opts: &'a SolveOptions,
    pub evaluations: usize,
    pub worst_bound: f64,
}

impl<'a> Family<'a> {
    pub fn new(spec: &'a BridgeSpec, opts: &'a SolveOptions) -> Self {
        Self { spec, opts, evaluations: 0, worst_bound: 0.0 }
    }

    /// Largest delta1 with a profile: delta1 + delta2 + 2 theta < pi.
    pub fn d1_max(&self) -> f64 {
        PI - 2.0 * self.spec.theta()
    }

    /// `Ok(None)` where delta1 has no joining profile (beyond the family's end).
    pub fn eval(&mut self, d1: f64) -> Result<Option<Eval>, SolveError> {
        if self.evaluations >= self.opts.max_evaluations {
            return Err(SolveError::NotConverged(format!(
                "evaluation budget of {} spent",
                self.opts.max_evaluations
            )));
        }
        self.evaluations += 1;
        let Some(contact) = self.spec.contact(d1) else {
            return Ok(None);
        };
        let (dx, ddx, report) = contact
            .profile
            .extent(contact.phi1, contact.phi2, self.opts.quadrature_eps)
            .map_err(|e| {
                SolveError::Quadrature(format!(
                    "singularity {:.3e} from the tangent-angle interval at delta1 = {:.6} deg",
                    e.distance,
                    d1.to_degrees()
                ))
            })?;
        self.worst_bound = self.worst_bound.max(report.error_bound);
        let (gap, slope) = contact.gap_and_slope(self.spec.r(), dx, ddx);
        Ok(Some(Eval { contact, gap, slope }))
    }

    /// Tolerance on delta1 near `d1`.
    pub fn xtol(&self, d1: f64) -> f64 {
        self.opts.delta_rtol * d1.abs().max(1e-300)
    }
}

/// Small-bridge estimate of delta1 for the bridge at contact: the gap between the spheres at
/// radius y is y^2 (1 + r)/(2 r), the meniscus radius is about gap/(2 cos theta) = 1/H.
pub(crate) fn contact_estimate(spec: &BridgeSpec) -> f64 {
    let (r, th, h) = (spec.r(), spec.theta(), spec.h());
    let y2 = 4.0 * r * th.cos() / ((1.0 + r) * h.max(1e-12));
    let d = y2.sqrt() / r;
    d.min(0.5 * (PI - 2.0 * th)).max(1e-9)
}

/// Assembles the reported bridge from a converged evaluation.
pub(crate) fn finish(
    spec: &BridgeSpec,
    opts: &SolveOptions,
    ev: &Eval,
    rupture_gap: f64,
    delta1_fold: f64,
    branch: Branch,
    mut diag: Diagnostics,
) -> Result<Bridge, SolveError> {
    let c = &ev.contact;
    let ints = c.profile.integrals(c.phi1, c.phi2, opts.quadrature_eps).map_err(|e| {
        SolveError::Quadrature(format!("volume quadrature: singularity {:.3e} away", e.distance))
    })?;
    let caps = c.caps_volume(spec.r());
    let volume = ints.volume - caps;
    let neck = (c.phi1 < 0.0 && c.phi2 > 0.0).then(|| c.profile.y(0.0));
    let min_radius = neck.unwrap_or((spec.r() * c.sin1).min(c.sin2));
    diag.quadrature_nodes = ints.report.nodes;
    diag.quadrature_error_bound = diag.quadrature_error_bound.max(ints.report.error_bound);
    diag.volume_error_estimate =
        (diag.quadrature_error_bound + 1e-15) * (ints.volume.abs() + caps) / volume.abs();
    if !(volume.is_finite() && c.profile.f.is_finite() && ev.gap.is_finite()) {
        return Err(SolveError::NotConverged("non-finite result".into()));
    }
    Ok(Bridge {
        gap: ev.gap.max(0.0),
        volume,
        force: c.profile.f,
        delta1: c.d1.to_degrees(),
        delta2: c.d2.to_degrees(),
        neck_radius: neck,
        min_radius,
        area: ints.area,
        rupture_gap,
        phi: (c.phi1, c.phi2),
        branch,
        diagnostics: diag,
        delta1_fold,
    })
}
