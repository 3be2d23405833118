//! How far apart two grains can be and still hold a bridge at some suction: the reach of every
//! scene's pair search, from the table or the exact fold.

use super::*;

/// The largest surface gap (in the unit of the radii) at which grains of radii `r1`, `r2` can
/// hold a bridge at any suction `>= s_min` (Pa) with surface tension `sigma` (N/m):
/// D*_rupt(r, theta, H(s_min)) R2, the rupture gap being largest at the smallest suction. From
/// `table` when it covers the pair, else from the exact fold; a hair above, so that rounding
/// never drops a pair at the edge. The pair search of every scene uses this one definition.
pub fn bridge_reach(
    table: Option<&Table>,
    theta: f64,
    sigma: f64,
    s_min: f64,
    r1: f64,
    r2: f64,
) -> f64 {
    let pair = crate::units::OrderedPair::of(r1, r2);
    let (lo, hi) = (pair.r1, pair.r2);
    let h = s_min * hi / sigma;
    let d = table
        .and_then(|t| t.rupture_gap(lo / hi, theta, h).ok())
        .or_else(|| {
            let spec = crate::BridgeSpec::new(lo / hi, theta, h).ok()?;
            crate::rupture(&spec, &crate::SolveOptions::default()).ok().map(|b| b.rupture_gap)
        })
        // Neither answered: keep the pair (D* <= 1 is beyond any rupture gap) and let the bridge
        // evaluation report what is wrong, rather than drop it here.
        .unwrap_or(1.0);
    d * hi * (1.0 + 1e-6)
}

/// An upper bound of [`bridge_reach`] over grains with radii in [r_min, r_max] (checked on a
/// grid of radius ratios against the largest grain, with 1 % to spare).
pub fn max_bridge_reach(
    table: Option<&Table>,
    theta: f64,
    sigma: f64,
    s_min: f64,
    r_min: f64,
    r_max: f64,
) -> f64 {
    (0..=32)
        .map(|k| r_min + (r_max - r_min) * k as f64 / 32.0)
        .map(|r1| bridge_reach(table, theta, sigma, s_min, r1, r_max))
        .fold(0.0, f64::max)
        * 1.01
}
