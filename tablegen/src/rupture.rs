//! Rupture at constant suction: the fold of the bridge family, where the gap is largest.
//!
//! D*_rupt(r, theta, H) = max over delta1 of D*(delta1). It is found as the root of the analytic
//! derivative dD*/d(delta1), which is well conditioned (the maximum value itself is insensitive to
//! delta1 to first order, so D*_rupt comes out to the quadrature's accuracy).

use crate::bridge::{Bridge, Eval, Family, SolveError, SolveOptions};
use crate::geometry::BridgeSpec;
use crate::roots::brent;

/// The fold located on the family.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FoldPoint {
    /// delta1 at the fold (radians).
    pub d1: f64,
    /// The evaluation there.
    pub eval: Eval,
    /// A delta1 beyond the fold where the slope is negative (bracket end).
    pub right: f64,
    /// The slope dD*/d(delta1) at `right`.
    pub right_slope: f64,
}

/// Finds the fold of `fam`, from a guess when one is given.
pub(crate) fn find_fold(fam: &mut Family<'_>) -> Result<FoldPoint, SolveError> {
    let d1_max = fam.d1_max();
    let (start, factor) = match fam.opts.guess {
        Some(g) if g.delta1_fold > 0.0 && g.delta1_fold < d1_max => (g.delta1_fold, 1.02),
        _ => (0.5 * crate::bridge::contact_estimate(fam.spec), 2.0),
    };
    find_fold_from(fam, start, factor)
}

/// Finds the fold of `fam` from `start`, hunting for the bracket with steps of `factor` (> 1)
/// in delta1, squared at each further step.
pub(crate) fn find_fold_from(
    fam: &mut Family<'_>,
    start: f64,
    factor: f64,
) -> Result<FoldPoint, SolveError> {
    let d1_max = fam.d1_max();
    // Hunt for a bracket: slope > 0 at `left`, slope < 0 (or no profile) at `right`.
    let mut x = start;
    let first = fam.eval(x)?;
    let (mut left, mut sl, mut right, mut sr): (f64, f64, f64, Option<f64>);
    match first {
        Some(e) if e.slope > 0.0 => {
            left = x;
            sl = e.slope;
            // March right.
            let mut hi_invalid = d1_max;
            let mut f = factor;
            loop {
                let next = (x * f).min(0.5 * (x + hi_invalid));
                match fam.eval(next)? {
                    Some(e) if e.slope > 0.0 => {
                        left = next;
                        sl = e.slope;
                        x = next;
                        f *= f;
                    }
                    Some(e) => {
                        right = next;
                        sr = Some(e.slope);
                        break;
                    }
                    None => {
                        hi_invalid = next;
                        if hi_invalid - x < fam.xtol(x) {
                            return Err(SolveError::NoFold(format!(
                                "the gap still rises at the end of the family (delta1 = {:.6} deg)",
                                x.to_degrees()
                            )));
                        }
                    }
                }
            }
        }
        Some(e) => {
            right = x;
            sr = Some(e.slope);
            let mut f = factor;
            loop {
                let next = x / f;
                if next < 1e-12 {
                    return Err(SolveError::NoFold(
                        "the gap falls along the whole family (no maximum)".into(),
                    ));
                }
                match fam.eval(next)? {
                    Some(e) if e.slope > 0.0 => {
                        left = next;
                        sl = e.slope;
                        break;
                    }
                    Some(e) => {
                        right = next;
                        sr = Some(e.slope);
                        x = next;
                        f *= f;
                    }
                    None => {
                        return Err(SolveError::NoFold(format!(
                            "no profile at delta1 = {:.6e} deg below the contact bridge",
                            next.to_degrees()
                        )))
                    }
                }
            }
        }
        None => {
            // Start is past the family's end: walk down.
            let mut hi = x;
            loop {
                x *= 0.5;
                if x < 1e-12 {
                    return Err(SolveError::NoFold("no profile joins the spheres".into()));
                }
                if let Some(e) = fam.eval(x)? {
                    if e.slope > 0.0 {
                        left = x;
                        sl = e.slope;
                        right = hi;
                        sr = None;
                        break;
                    }
                    hi = x;
                }
            }
        }
    }
    // Make the right end a valid point (bisect back from the family's end).
    let mut right_slope = loop {
        if let Some(s) = sr {
            break s;
        }
        let mid = 0.5 * (left + right);
        match fam.eval(mid)? {
            Some(e) if e.slope > 0.0 => {
                left = mid;
                sl = e.slope;
            }
            Some(e) => {
                right = mid;
                sr = Some(e.slope);
            }
            None => right = mid,
        }
        if right - left < fam.xtol(left) {
            return Err(SolveError::NoFold("fold at the end of the family".into()));
        }
    };
    if right_slope == 0.0 {
        right_slope = -0.0;
    }
    // The last few evaluations: Brent's answer is one of its iterates, often not the last one,
    // and evaluating it again would give the same bits.
    let mut seen: [Option<Eval>; 4] = [None; 4];
    let mut k = 0;
    let xtol = fam.xtol(right);
    let max_eval = fam.opts.max_evaluations;
    let root = brent(left, sl, right, right_slope, xtol, max_eval, |d1| match fam.eval(d1)? {
        Some(e) => {
            seen[k % 4] = Some(e);
            k += 1;
            Ok(e.slope)
        }
        None => Err(SolveError::NoFold("bracket interior has no profile".into())),
    })
    .map_err(|e| e.unwrap_or_else(|| SolveError::NotConverged("fold".into())))?;
    let eval = match seen.iter().flatten().find(|e| e.contact.d1 == root.x) {
        Some(e) => *e,
        None => fam
            .eval(root.x)?
            .ok_or_else(|| SolveError::NoFold("fold point has no profile".into()))?,
    };
    Ok(FoldPoint { d1: root.x, eval, right, right_slope })
}

/// The rupture gap D*_rupt at constant suction, and the bridge at the fold.
///
/// # Errors
/// As [`crate::solve`].
///
/// ```
/// use tablegen::{rupture, BridgeSpec, SolveOptions};
/// let spec = BridgeSpec::new(1.0, 0.0, 100.0).unwrap();
/// let fold = rupture(&spec, &SolveOptions::default()).unwrap();
/// assert!(fold.rupture_gap > 0.0 && fold.rupture_gap < 0.1);
/// ```
pub fn rupture(spec: &BridgeSpec, opts: &SolveOptions) -> Result<Bridge, SolveError> {
    crate::Suction::new(spec, opts)?.fold()
}
