//! The stable bridge at a suction: the fold of the pair's family is found once
//! ([`crate::rupture()`]), then any gap is solved on its stable side ([`Suction`], [`solve`]).

use crate::bridge::{
    finish, Branch, Bridge, Diagnostics, Eval, Family, Guess, Outcome, SolveError, SolveOptions,
};
use crate::geometry::BridgeSpec;

/// The stable bridge at gap `gap` (D* >= 0) for `spec`.
///
/// # Errors
/// [`SolveError::Input`] for a negative or non-finite gap; the other variants when the fold or
/// the root cannot be found to the requested accuracy (never a silent wrong answer).
///
/// ```
/// use tablegen::{solve, BridgeSpec, Outcome, SolveOptions};
/// let spec = BridgeSpec::new(1.0, 0.0, 100.0).unwrap();
/// let Outcome::Bridge(b) = solve(&spec, 0.0, &SolveOptions::default()).unwrap() else { panic!() };
/// assert!((b.delta1 - b.delta2).abs() < 1e-9); // equal spheres: symmetric bridge
/// assert!(b.force > 0.9 && b.force < 1.0);     // F* -> cos(theta) for small bridges at contact
/// ```
pub fn solve(spec: &BridgeSpec, gap: f64, opts: &SolveOptions) -> Result<Outcome, SolveError> {
    Suction::new(spec, opts)?.solve(gap, opts.guess)
}

/// The bridges of one pair at one suction: the fold is found once, then any number of gaps
/// are solved from it (a table line, a sweep over gaps) without searching it again.
///
/// ```
/// use tablegen::{BridgeSpec, Outcome, SolveOptions, Suction};
/// let spec = BridgeSpec::new(0.5, 20.0, 50.0).unwrap();
/// let at = Suction::new(&spec, &SolveOptions::default()).unwrap();
/// let d = at.rupture_gap();
/// let Outcome::Bridge(b) = at.solve(0.5 * d, None).unwrap() else { panic!() };
/// assert!(b.volume > at.fold().unwrap().volume);
/// ```
#[derive(Clone, Debug)]
pub struct Suction<'a> {
    spec: &'a BridgeSpec,
    opts: SolveOptions,
    fold: crate::rupture::FoldPoint,
    fold_evaluations: usize,
    fold_bound: f64,
}

impl<'a> Suction<'a> {
    /// Finds the fold of `spec` (from `opts.guess` when given).
    ///
    /// # Errors
    /// As [`solve`] when the fold cannot be found.
    pub fn new(spec: &'a BridgeSpec, opts: &SolveOptions) -> Result<Self, SolveError> {
        let mut fam = Family::new(spec, opts);
        let fold = crate::rupture::find_fold(&mut fam)?;
        Ok(Suction {
            spec,
            opts: *opts,
            fold,
            fold_evaluations: fam.evaluations,
            fold_bound: fam.worst_bound,
        })
    }

    /// The filling angle delta1 at the fold (radians): the guess for a neighbouring fold search
    /// (`SolveOptions::guess`'s `delta1_fold`).
    pub fn fold_delta1(&self) -> f64 {
        self.fold.d1
    }

    /// Gap evaluations the fold search took.
    pub fn fold_evaluations(&self) -> usize {
        self.fold_evaluations
    }

    /// As [`Suction::new`], with the fold searched from `delta1_fold` (radians, e.g. extrapolated
    /// from neighbouring folds) in bracketing steps of relative size `rel_step` (clamped to
    /// [1e-12, 1]); the same fold to the solver's tolerance, in fewer gap evaluations when the
    /// guess is within a few steps of it. Invalid guesses fall back to the cold search.
    ///
    /// # Errors
    /// As [`Suction::new`].
    pub fn near(
        spec: &'a BridgeSpec,
        opts: &SolveOptions,
        delta1_fold: f64,
        rel_step: f64,
    ) -> Result<Self, SolveError> {
        let mut fam = Family::new(spec, opts);
        let fold = if delta1_fold > 0.0 && delta1_fold < fam.d1_max() && rel_step.is_finite() {
            crate::rupture::find_fold_from(&mut fam, delta1_fold, 1.0 + rel_step.clamp(1e-12, 1.0))?
        } else {
            crate::rupture::find_fold(&mut fam)?
        };
        Ok(Suction {
            spec,
            opts: *opts,
            fold,
            fold_evaluations: fam.evaluations,
            fold_bound: fam.worst_bound,
        })
    }

    /// D*_rupt at this suction.
    pub fn rupture_gap(&self) -> f64 {
        self.fold.eval.gap
    }

    fn fold_bridge(&self, evaluations: usize) -> Result<Bridge, SolveError> {
        let diag = Diagnostics {
            evaluations,
            quadrature_error_bound: self.fold_bound,
            ..Default::default()
        };
        let f = &self.fold;
        finish(self.spec, &self.opts, &f.eval, f.eval.gap, f.d1, Branch::Fold, diag)
    }

    /// The bridge at the fold.
    ///
    /// # Errors
    /// When its volume quadrature fails.
    pub fn fold(&self) -> Result<Bridge, SolveError> {
        self.fold_bridge(self.fold_evaluations)
    }

    /// The stable bridge at gap `gap` (D* >= 0), from `guess` when given (a neighbouring
    /// solution's filling angle).
    ///
    /// # Errors
    /// As [`solve`].
    pub fn solve(&self, gap: f64, guess: Option<Guess>) -> Result<Outcome, SolveError> {
        crate::units::domain::gap(gap)?;
        let (spec, fold) = (self.spec, &self.fold);
        let d_rupt = fold.eval.gap;
        // Within rounding of the fold (a warm and a cold fold search differ in the last bits)
        // the answer is the fold bridge; beyond it, no bridge.
        if gap >= d_rupt && gap <= d_rupt * (1.0 + 1e-13) {
            let b = self.fold_bridge(self.fold_evaluations)?;
            return Ok(Outcome::Bridge(Bridge { gap, ..b }));
        }
        if gap > d_rupt {
            return Ok(Outcome::NoBridge(self.fold_bridge(self.fold_evaluations)?));
        }
        let mut fam = Family::new(spec, &self.opts);
        let start = match guess {
            // A guess at (or within rounding of) the fold is no use on the stable side.
            Some(gs) if gs.delta1 > fold.d1 * (1.0 + 1e-9) && gs.delta1 < fam.d1_max() => gs.delta1,
            // Quadratic model of the fold, D* = D*_rupt - a (delta1 - fold)^2, fitted to the
            // slope at the bracket's right end.
            _ => {
                let a = -fold.right_slope / (2.0 * (fold.right - fold.d1));
                if a > 0.0 && a.is_finite() {
                    fold.d1 + ((d_rupt - gap) / a).sqrt()
                } else {
                    fold.right
                }
            }
        };
        let (ev, unc) = stable_root(&mut fam, fold.d1, start, gap)?;
        if !(ev.slope < 0.0) {
            return Err(SolveError::NotConverged(format!(
                "root at delta1 = {:.6} deg is not on the stable side (dD/ddelta1 = {:.3e})",
                ev.contact.d1.to_degrees(),
                ev.slope
            )));
        }
        let diag = Diagnostics {
            evaluations: self.fold_evaluations + fam.evaluations,
            iterations: fam.evaluations,
            quadrature_error_bound: self.fold_bound.max(fam.worst_bound),
            delta1_uncertainty: unc,
            gap_residual: (ev.gap - gap).abs(),
            ..Default::default()
        };
        let b = finish(spec, &self.opts, &ev, d_rupt, fold.d1, Branch::Stable, diag)?;
        Ok(Outcome::Bridge(Bridge { gap, ..b }))
    }
}

/// Root of D*(delta1) = `gap` on the stable side of the fold at `fold_d1` (where D* > gap),
/// by Newton's method on the analytic slope, safeguarded by bisection inside the bracket it
/// builds; a delta1 with no profile counts as beyond the root (the family ends in overlap).
/// Returns the evaluation at the root and the uncertainty of delta1 (last correction).
fn stable_root(
    fam: &mut Family<'_>,
    fold_d1: f64,
    start: f64,
    gap: f64,
) -> Result<(Eval, f64), SolveError> {
    let mut lo = fold_d1;
    let mut hi: Option<f64> = None;
    let mut hi_invalid = fam.d1_max();
    let mut x = start;
    loop {
        let Some(ev) = fam.eval(x)? else {
            hi_invalid = x;
            x = 0.5 * (lo + x);
            if hi_invalid - lo < fam.xtol(lo) {
                return Err(SolveError::NotConverged(
                    "no stable bridge between the fold and the end of the family".into(),
                ));
            }
            continue;
        };
        let gx = ev.gap - gap;
        if gx > 0.0 {
            lo = x;
        } else {
            hi = Some(x);
        }
        if gx == 0.0 {
            return Ok((ev, f64::EPSILON * x));
        }
        let newton = if ev.slope < 0.0 { x - gx / ev.slope } else { f64::NAN };
        // Converged: a Newton correction below tolerance (tested before the bracket, which a
        // correction below one ulp would otherwise fail to enter).
        if newton.is_finite() && (newton - x).abs() <= fam.xtol(x) {
            return Ok((ev, (newton - x).abs().max(f64::EPSILON * x)));
        }
        let next = match hi {
            Some(h) if newton > lo && newton < h => newton,
            Some(h) => 0.5 * (lo + h),
            // No upper bracket yet: Newton if it moves right, else double the distance from the
            // fold; never past halfway to the family's end.
            None => {
                let n = if newton > x { newton } else { x + (x - fold_d1).max(1e-6 * x) };
                n.min(0.5 * (x + hi_invalid))
            }
        };
        // Converged: a bracket that narrow.
        let width = hi.map_or(f64::INFINITY, |h| h - lo);
        if width <= fam.xtol(x) {
            return Ok((ev, width.max(f64::EPSILON * x)));
        }
        x = next;
    }
}
