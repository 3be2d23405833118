//! The starting profile of the polynomial fit: a circular (toroidal) meridian that meets both
//! spheres with the contact angle and obeys the Laplace law at its lowest point, on the stable
//! side of the arc family's maximum of H. (Method I's torus fixes delta2 from delta1 in closed
//! form; this arc is parametrised by its radius and meets the contact-angle condition exactly,
//! which the fit needs to start on both boundary conditions.)

use super::*;

/// A circular meridian (radius `rho`, centre (xc, yc)) meeting both spheres with the contact
/// angle: the starting profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Arc {
    pub(super) rho: f64,
    pub(super) xc: f64,
    pub(super) yc: f64,
    pub(super) d1: f64,
    pub(super) d2: f64,
}

impl Arc {
    /// The arc of radius `rho`: its centre lies at distance sqrt(R^2 + rho^2 + 2 R rho cos theta)
    /// from each sphere's centre (the two circles cross at the contact angle).
    pub(super) fn new(r: f64, theta: f64, c2: f64, rho: f64) -> Option<Self> {
        let (st, ct) = theta.sin_cos();
        let da2 = r * r + rho * rho + 2.0 * r * rho * ct;
        let db2 = 1.0 + rho * rho + 2.0 * rho * ct;
        let xc = (da2 - db2 + c2 * c2) / (2.0 * c2);
        let yc2 = da2 - xc * xc;
        if !(yc2 > 0.0) {
            return None;
        }
        let yc = yc2.sqrt();
        // The contact point is rotated from the centre's direction toward the axis.
        let d1 = yc.atan2(xc) - (rho * st).atan2(r + rho * ct);
        let d2 = yc.atan2(c2 - xc) - (rho * st).atan2(1.0 + rho * ct);
        (d1 > 0.0 && d2 > 0.0 && d1 + d2 + 2.0 * theta < PI).then_some(Self { rho, xc, yc, d1, d2 })
    }

    /// Radius at the arc's lowest point (its neck, possibly outside the contact points).
    pub(super) fn neck(&self) -> f64 {
        self.yc - self.rho
    }

    /// Laplace law at the lowest point, H = 1/rho - 1/h (-inf when h <= 0).
    pub(super) fn laplace_h(&self) -> f64 {
        let h = self.neck();
        if h > 0.0 {
            1.0 / self.rho - 1.0 / h
        } else {
            f64::NEG_INFINITY
        }
    }
}

/// The circular-arc starting profile at suction H: the largest-rho root of the Laplace law
/// (the stable side of the arc family's maximum of H), or the arc at that maximum when H lies
/// above it (with a note saying so).
pub(super) fn toroidal_guess(spec: &BridgeSpec, gap: f64) -> (Option<Arc>, Option<String>) {
    let arcs = toroidal_roots(spec, gap);
    match arcs.stable {
        Some(a) => (Some(a), None),
        None => {
            let note = arcs.peak.map(|(_, hmax)| {
                format!(
                    "the circular-arc estimate has no bridge at H = {}: its largest H at this gap \
                     is {hmax:.6e}, so the gap is probably beyond rupture",
                    spec.h()
                )
            });
            (arcs.peak.map(|(a, _)| a), note)
        }
    }
}

/// Roots of H_arc(rho) = H on a log scan of rho: the stable and unstable ones and the peak.
pub(super) struct ArcRoots {
    pub(super) stable: Option<Arc>,
    // The tests start from it to check that the unstable branch is refused.
    #[cfg_attr(not(test), allow(dead_code))]
    pub(super) unstable: Option<Arc>,
    pub(super) peak: Option<(Arc, f64)>,
}

/// Scans rho from 1e-9 to 1e4 (log grid), then bisects the crossings of H_arc = H.
pub(super) fn toroidal_roots(spec: &BridgeSpec, gap: f64) -> ArcRoots {
    let (r, th, h) = (spec.r(), spec.theta(), spec.h());
    let c2 = r + gap + 1.0;
    let at = |lr: f64| Arc::new(r, th, c2, lr.exp());
    let hv = |lr: f64| at(lr).map_or(f64::NEG_INFINITY, |a| a.laplace_h());
    let (lo, hi, k) = ((1e-9f64).ln(), (1e4f64).ln(), 800);
    let grid: Vec<f64> = (0..=k).map(|i| lo + (hi - lo) * i as f64 / k as f64).collect();
    let vals: Vec<f64> = grid.iter().map(|&g| hv(g)).collect();
    let bisect = |mut a: f64, mut b: f64| {
        // H - target changes sign between a and b; 80 halvings of a log-step are plenty.
        let fa = hv(a) - h;
        for _ in 0..80 {
            let mid = 0.5 * (a + b);
            if (hv(mid) - h > 0.0) == (fa > 0.0) {
                a = mid;
            } else {
                b = mid;
            }
        }
        at(0.5 * (a + b))
    };
    let mut stable = None;
    let mut unstable = None;
    for i in (0..k).rev() {
        if stable.is_none() && vals[i] >= h && vals[i + 1] < h {
            stable = bisect(grid[i], grid[i + 1]);
        }
        if vals[i] < h && vals[i + 1] >= h {
            unstable = bisect(grid[i], grid[i + 1]);
            break;
        }
    }
    let peak = vals
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))
        .and_then(|(i, &v)| at(grid[i]).map(|a| (a, v)));
    ArcRoots { stable, unstable, peak }
}
