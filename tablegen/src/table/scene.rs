//! Tables for one scene: the radius ratios and reduced suctions a packing's candidate pairs
//! need at one contact angle over a suction range, and the smallest grid of the family (nodes
//! scaled together) whose measured error in V* and F* at held-out points is within a tolerance.
//! One definition for `tablegen build --scene` and the Python package's `build_scene_table`
//! (the pair search itself, on a packing, is theirs: this crate does not read packings).

use super::{build, Provenance, Table, TableSpec};

/// What a scene needs of a table: the radius ratios and reduced suctions of its candidate
/// pairs over the suction range, at one contact angle.
pub struct SceneNeeds {
    /// Smallest radius ratio among the candidate pairs.
    pub r_min: f64,
    /// H range over the pairs and suctions.
    pub h: (f64, f64),
    /// Candidate pairs.
    pub pairs: usize,
}

impl SceneNeeds {
    /// The needs of the candidate pairs with radii `pairs` (R1, R2 in m, either order; the
    /// pairs within the rupture distance at `s_lo`, found by the caller's pair search with
    /// [`super::bridge_reach`]) at surface tension `sigma` (N/m) and suctions `s_lo..=s_hi`
    /// (Pa): their smallest radius ratio and their H range. `None` without pairs.
    pub fn of_pairs(
        pairs: impl IntoIterator<Item = (f64, f64)>,
        sigma: f64,
        s_lo: f64,
        s_hi: f64,
    ) -> Option<SceneNeeds> {
        let mut r_min = 1.0f64;
        let (mut r2_min, mut r2_max) = (f64::INFINITY, 0.0f64);
        let mut n = 0;
        for (a, b) in pairs {
            let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
            r_min = r_min.min(lo / hi);
            r2_min = r2_min.min(hi);
            r2_max = r2_max.max(hi);
            n += 1;
        }
        (n > 0).then(|| SceneNeeds {
            r_min,
            h: (s_lo * r2_min / sigma, s_hi * r2_max / sigma),
            pairs: n,
        })
    }
}

/// The smallest grid of the family (nodes scaled together) whose measured error in V* and F*
/// at held-out points is within `tol`: built, measured and refined until it is, or until
/// 64 MiB. `report` receives one line per grid tried.
///
/// # Errors
/// No grid under 64 MiB meets the tolerance, or an invalid grid.
pub fn scene_table(
    needs: &SceneNeeds,
    theta: f64,
    tol: f64,
    provenance: Provenance,
    report: &dyn Fn(&str),
) -> Result<Table, String> {
    let r_lo = (needs.r_min * 0.999).min(0.999);
    let decades = (needs.h.1 / needs.h.0).log10().max(0.1);
    let (h_lo, h_hi) = (needs.h.0 * 0.999, needs.h.1 * 1.001);
    let mut f = 1.0;
    loop {
        let n = |base: f64| ((base * f).ceil() as usize).max(7);
        let nr = if r_lo >= 0.999 { 1 } else { n(3.0 + 4.0 * (1.0 - r_lo)) };
        let spec = TableSpec::new(
            (r_lo.min(1.0), 1.0, nr.max(7)),
            (theta, theta, 1),
            (h_lo, h_hi, n(2.0 * decades + 2.0)),
            n(6.0),
            6,
        );
        let spec = if r_lo >= 0.999 {
            TableSpec { r: super::GridAxis { lo: 1.0, hi: 1.0, n: 1, ..spec.r }, ..spec }
        } else {
            spec
        };
        spec.validate()?;
        if spec.bytes() > 64 << 20 {
            return Err(format!(
                "no grid under 64 MiB meets the tolerance {tol:e} (last tried {} nodes)",
                spec.nodes()
            ));
        }
        let mut t = build::build(&spec, provenance.clone(), None)?;
        // The held-out points of `tablegen build`'s check (2000: cell centres and random ones).
        t.check = build::measure(&t, &build::check_points(&t.spec, 1000, 1000, 20110296));
        let worst = t
            .check
            .iter()
            .filter(|s| s.quantity == "volume" || s.quantity == "force")
            .map(|s| s.max)
            .fold(0.0, f64::max);
        let failures = t.check.iter().find(|s| s.quantity == "failures").map_or(0, |s| s.points);
        report(&format!(
            "scene: grid {} x {} x {} x {} ({:.2} MiB): max error in V*, F* {worst:.2e}, {failures} failures",
            spec.r.n, spec.theta.n, spec.h.n, spec.s.n, spec.bytes() as f64 / 1048576.0
        ));
        if worst <= tol && failures == 0 {
            return Ok(t);
        }
        f *= 1.3;
    }
}
