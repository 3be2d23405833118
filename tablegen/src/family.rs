//! The whole bridge family of a pair: every axisymmetric bridge between a sphere and a second
//! sphere or a flat wall, for any sign of H, as a function of the filling angle on sphere 1.
//!
//! A member is fixed by (delta1, H): the contact line on sphere 1 gives the curve
//! ([`crate::meridian::Meridian`]); the force condition on the second body gives its contact
//! line in closed form (as in [`crate::geometry`] for a sphere; for a wall, k y2^2 +
//! sin(theta) y2 = F); the span between the two contact points on the curve gives the gap, the
//! volume and the area. Nothing here assumes a neck or a monotone tangent angle, so the same
//! evaluation serves both sides of the suction fold, H <= 0, bulging bridges and the
//! constant-volume family ([`crate::volume`]).
//!
//! Lengths: over R2 for two spheres (sphere 1 has radius r), over the sphere's radius for a
//! sphere at a wall (sphere 1 has radius 1, the wall is the r -> 0 limit of a second sphere
//! with lengths over R1).

use crate::geometry::{BridgeSpec, InputError};
use crate::meridian::{Meridian, Span};
use std::cell::Cell;
use std::f64::consts::{FRAC_PI_2, PI};

/// What sphere 1 faces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Body {
    /// A second sphere of radius 1 (lengths over R2); sphere 1 has radius r = R1/R2 in (0, 1].
    Sphere {
        /// r = R1/R2.
        r: f64,
    },
    /// A flat wall (lengths over the sphere's radius R1).
    Wall,
}

/// A pair and a contact angle: everything but the suction or the volume and the gap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair {
    body: Body,
    theta: f64,
    theta_deg: f64,
}

impl Pair {
    /// Two spheres of radius ratio `r`, or (`r` = None) a sphere at a wall, with contact angle
    /// `theta_deg`.
    ///
    /// # Errors
    /// When r is not in (0, 1] or theta not in [0, 90) degrees.
    ///
    /// ```
    /// use tablegen::family::Pair;
    /// assert!(Pair::spheres(0.5, 30.0).is_ok());
    /// assert_eq!(Pair::spheres(0.0, 30.0).unwrap_err().field, "r");
    /// assert!(Pair::wall(95.0).is_err());
    /// ```
    pub fn spheres(r: f64, theta_deg: f64) -> Result<Self, InputError> {
        BridgeSpec::new(r, theta_deg, 0.0)?;
        Ok(Self { body: Body::Sphere { r }, theta: theta_deg.to_radians(), theta_deg })
    }

    /// A sphere at a flat wall with contact angle `theta_deg` (same on both).
    ///
    /// # Errors
    /// When theta is not in [0, 90) degrees.
    pub fn wall(theta_deg: f64) -> Result<Self, InputError> {
        BridgeSpec::new(1.0, theta_deg, 0.0)?;
        Ok(Self { body: Body::Wall, theta: theta_deg.to_radians(), theta_deg })
    }

    /// The second body.
    pub fn body(&self) -> Body {
        self.body
    }

    /// Radius of sphere 1 in this pair's length unit (r, or 1 at a wall).
    pub fn r1(&self) -> f64 {
        match self.body {
            Body::Sphere { r } => r,
            Body::Wall => 1.0,
        }
    }

    /// Contact angle (radians).
    pub fn theta(&self) -> f64 {
        self.theta
    }

    /// Contact angle (degrees, as given).
    pub fn theta_deg(&self) -> f64 {
        self.theta_deg
    }

    /// The member with filling angle `d1` (radians) on sphere 1 at reduced suction `h`, or
    /// `None` where no profile of the family joins the two bodies there. Where the force
    /// condition on the second body has two roots, the one nearer contact (smaller delta2 or
    /// contact radius) is taken; see [`Pair::member_near`].
    pub fn member(&self, d1: f64, h: f64, eps: f64) -> Option<Member> {
        self.member_near(d1, h, eps, None)
    }

    /// As [`Pair::member`], with the second body's contact line (delta2 in radians, or the
    /// contact radius at a wall) taken as the root of the force condition nearest `hint`.
    /// For H < 0 the force on the second body peaks at a small filling angle and both roots are
    /// bridges: a family that follows its members passes from one root to the other where they
    /// meet, and the hint (extrapolated along the family) keeps it on its own.
    pub fn member_near(&self, d1: f64, h: f64, eps: f64, hint: Option<f64>) -> Option<Member> {
        if !(d1 > 0.0 && d1 < PI && h.is_finite()) {
            return None;
        }
        let th = self.theta;
        let a = self.r1();
        let s1 = d1.sin();
        let y1 = a * s1;
        let phi1 = d1 + th - FRAC_PI_2;
        let m = Meridian::through(h, y1, phi1)?;
        let k = m.k;
        let f = m.f;
        let split = Cell::new(f64::INFINITY);
        let pick = |roots: [Option<f64>; 2]| -> Option<f64> {
            if let [Some(a), Some(b)] = roots {
                split.set((a - b).abs());
            }
            match (roots, hint) {
                ([Some(a), Some(b)], Some(x)) => {
                    Some(if (a - x).abs() <= (b - x).abs() { a } else { b })
                }
                ([Some(a), _], _) => Some(a),
                ([None, b], _) => b,
            }
        };
        // Second contact line from the force condition.
        let (d2, y2, phi2, cap2, cap2_volume) = match self.body {
            Body::Sphere { r } => {
                let spec = BridgeSpec::new(1.0, self.theta_deg, h).ok()?;
                let roots = spec.delta2_roots_for_force(f);
                // Equal spheres: the symmetric bridge (delta2 = delta1 solves the force
                // condition identically); asymmetric ones branch off it where the two roots
                // meet (see VolumeFamily's branch point).
                let mut d2 = if r == 1.0 {
                    pick(roots);
                    d1
                } else {
                    pick(roots)?
                };
                // The closed form loses digits to cancellation when H is large and negative
                // (1 + q ~ 0); Newton on the force condition itself restores them. (Not for
                // the symmetric bridge, exact as it is, whose polish would divide rounding by
                // the vanishing slope at the branch point.)
                for _ in 0..if r == 1.0 { 0 } else { 3 } {
                    let (s, c2) = (d2.sin(), (2.0 * d2 + th).sin() + k * (2.0 * d2).sin());
                    let g = s * ((d2 + th).sin() + k * s) - f;
                    if !(c2.abs() > 0.0) {
                        break;
                    }
                    let next = d2 - g / c2;
                    // A polish only: never a jump to the other root of the condition.
                    if !(next > 0.0 && (next - d2).abs() < 1e-6 * d2) {
                        break;
                    }
                    d2 = next;
                }
                let s2 = d2.sin();
                let cap = 2.0 * (0.5 * d2).sin().powi(2);
                (Some(d2), s2, FRAC_PI_2 - th - d2, cap, PI * cap * cap * (3.0 - cap) / 3.0)
            }
            Body::Wall => {
                // k y2^2 + sin(theta) y2 - F = 0.
                let st = th.sin();
                let disc = st * st + 4.0 * k * f;
                if !(disc >= 0.0) {
                    return None;
                }
                let sq = disc.sqrt();
                let near = 2.0 * f / (st + sq);
                let far = if k < 0.0 { Some((st + sq) / (-2.0 * k)) } else { None };
                let ok = |y: f64| (y > 0.0 && y.is_finite()).then_some(y);
                let y2 = pick([ok(near), far.and_then(ok)])?;
                (None, y2, FRAC_PI_2 - th, 0.0, 0.0)
            }
        };
        let sig1 = m.sigma_at(y1, phi1);
        let mut sig2 = m.sigma_at(y2, phi2);
        let p = m.period();
        if p.is_finite() {
            // The first point with the second contact line's radius and slope after sphere 1.
            let n = ((sig1 - sig2) / p).floor() + 1.0;
            sig2 += n * p;
            if sig2 - sig1 >= p {
                sig2 -= p;
            }
        }
        if !(sig2 > sig1) {
            return None;
        }
        let span = m.span(sig1, sig2, eps).ok()?;
        let cap1 = a * 2.0 * (0.5 * d1).sin().powi(2);
        let caps = PI * cap1 * cap1 * (3.0 * a - cap1) / 3.0 + cap2_volume;
        let gap = span.dx - cap1 - cap2;
        let volume = span.volume - caps;
        if !(gap.is_finite() && volume.is_finite()) {
            return None;
        }
        Some(Member {
            delta1: d1,
            delta2: d2,
            contact_radius: (y1, y2),
            phi: (phi1, phi2),
            h,
            force: f,
            gap,
            volume,
            caps,
            span,
            sigma: (sig1, sig2),
            meridian: m,
            root_split: split.get(),
        })
    }
}

impl Pair {
    /// The member whose second contact line is `second` (delta2 in radians on a sphere, the
    /// contact radius on a wall) at suction `h`: the force follows from the second body's
    /// condition, delta1 from sphere 1's (the root nearest `hint_d1`). Near the point where the
    /// force condition on the second body has a double root (H < 0), this coordinate stays
    /// smooth where delta1 and H fold.
    pub fn member_from_second(
        &self,
        second: f64,
        h: f64,
        eps: f64,
        hint_d1: Option<f64>,
    ) -> Option<Member> {
        if !(second > 0.0 && h.is_finite()) {
            return None;
        }
        let (th, k) = (self.theta, 0.5 * h);
        let f = match self.body {
            Body::Sphere { .. } => {
                if !(second < PI) {
                    return None;
                }
                let s2 = second.sin();
                s2 * ((second + th).sin() + k * s2)
            }
            Body::Wall => second * (th.sin() + k * second),
        };
        // Sphere 1 (radius a): a s1 sin(d1 + theta) + k a^2 s1^2 = F, i.e. the unit-sphere
        // condition at suction H a for the force F / a.
        if self.body == (Body::Sphere { r: 1.0 }) {
            return self.member_near(second, h, eps, Some(second));
        }
        let a = self.r1();
        let spec = BridgeSpec::new(1.0, self.theta_deg, h * a).ok()?;
        let roots = spec.delta2_roots_for_force(f / a);
        let d1 = match (roots, hint_d1) {
            ([Some(p), Some(q)], Some(x)) => {
                if (p - x).abs() <= (q - x).abs() {
                    p
                } else {
                    q
                }
            }
            ([Some(p), _], _) => p,
            ([None, q], _) => q?,
        };
        self.member_near(d1, h, eps, Some(second))
    }
}

/// One member of the family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Member {
    /// Filling angle on sphere 1 (radians).
    pub delta1: f64,
    /// Filling angle on the second sphere (radians); `None` at a wall.
    pub delta2: Option<f64>,
    /// Radii of the two contact lines.
    pub contact_radius: (f64, f64),
    /// Tangent angles at the two contact lines (radians).
    pub phi: (f64, f64),
    /// Reduced suction H (any sign).
    pub h: f64,
    /// Axial force F* (attractive positive).
    pub force: f64,
    /// Gap (negative: the member exists only for overlapping bodies).
    pub gap: f64,
    /// Liquid volume (profile volume minus the wetted caps).
    pub volume: f64,
    /// Volume of the wetted caps (what the cancellation in `volume` is measured against).
    pub caps: f64,
    /// The profile's integrals.
    pub span: Span,
    /// Arc-length coordinates of the two contact lines on the meridian.
    pub sigma: (f64, f64),
    /// The curve.
    pub meridian: Meridian,
    /// Distance between the two roots of the second body's force condition (infinite when it
    /// has one): small near the double root, where delta1 and H fold along a family.
    pub root_split: f64,
}

impl Member {
    /// The second body's contact coordinate: delta2 (radians) on a sphere, the contact radius
    /// on a wall (what [`Pair::member_near`] takes as its hint).
    pub fn second(&self) -> f64 {
        self.delta2.unwrap_or(self.contact_radius.1)
    }

    /// Where the second contact line lies against the double root of its force condition:
    /// negative on the root nearer contact, positive beyond, `None` when the condition has a
    /// single root at this suction (H >= 0 on a wall). Along the symmetric family of equal
    /// spheres the sign changes at the branch point of the asymmetric bridges.
    pub fn second_root_side(&self, pair: &Pair) -> Option<f64> {
        let (th, k) = (pair.theta(), 0.5 * self.h);
        match self.delta2 {
            Some(d2) => Some(d2 - 0.5 * th.sin().atan2(-(th.cos() + k))),
            None => (k < 0.0).then(|| self.contact_radius.1 - th.sin() / (-2.0 * k)),
        }
    }

    /// Liquid–gas area.
    pub fn area(&self) -> f64 {
        self.span.area
    }

    /// Estimated relative error of the volume: the quadrature bound and rounding, amplified by
    /// the cancellation against the caps.
    pub fn volume_error_estimate(&self) -> f64 {
        (self.span.report.error_bound + 1e-15) * (self.span.volume.abs() + self.caps)
            / self.volume.abs()
    }

    /// Wetted solid area (both bodies; the wall's wetted disc included).
    pub fn wetted_area(&self, pair: &Pair) -> f64 {
        let a = pair.r1();
        let cap1 = 2.0 * PI * a * a * (1.0 - self.delta1.cos());
        let cap2 = match self.delta2 {
            Some(d2) => 2.0 * PI * (1.0 - d2.cos()),
            None => PI * self.contact_radius.1.powi(2),
        };
        cap1 + cap2
    }

    /// Whether the profile passes through either solid between its contact lines (checked at
    /// 32 points along it): such a member solves the equations but is no bridge. A member
    /// whose profile cannot be sampled counts as entering.
    pub fn enters_solid(&self, pair: &Pair) -> bool {
        let a = pair.r1();
        let (s1, s2) = self.sigma;
        let n = 32;
        let c2 = a + self.gap + 1.0;
        let mut x = a * self.delta1.cos();
        let scale = self.contact_radius.0.max(self.contact_radius.1);
        for i in 1..n {
            let lo = s1 + (s2 - s1) * (i - 1) as f64 / n as f64;
            let hi = s1 + (s2 - s1) * i as f64 / n as f64;
            let Ok(sp) = self.meridian.span(lo, hi, 1e-10) else { return true };
            x += sp.dx;
            let y = self.meridian.u(hi).sqrt();
            let clear1 = x.hypot(y) - a;
            let clear2 = match self.delta2 {
                Some(_) => (x - c2).hypot(y) - 1.0,
                None => a + self.gap - x,
            };
            if clear1.min(clear2) < -1e-9 * scale {
                return true;
            }
        }
        false
    }

    /// Surface energy over sigma: liquid–gas area minus cos(theta) times the wetted area.
    pub fn energy(&self, pair: &Pair) -> f64 {
        self.area() - pair.theta().cos() * self.wetted_area(pair)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn members_at_positive_suction_match_the_tangent_angle_formulation() {
        // The phi formulation (crate::geometry + crate::profile) is independent of the sigma one.
        for &(r, th, h) in &[(1.0, 0.0, 50.0), (0.5, 30.0, 5.0), (0.2, 60.0, 0.5)] {
            let pair = Pair::spheres(r, th).unwrap();
            let spec = BridgeSpec::new(r, th, h).unwrap();
            for &d1 in &[0.05, 0.2, 0.4] {
                let (Some(m), Some(c)) = (pair.member(d1, h, 1e-16), spec.contact(d1)) else {
                    continue;
                };
                let ints = c.profile.integrals(c.phi1, c.phi2, 1e-16).unwrap();
                let gap = ints.dx - c.cap1 - c.cap2;
                assert!((m.gap - gap).abs() < 1e-13, "{r} {th} {h} {d1}: {} {gap}", m.gap);
                let v = ints.volume - c.caps_volume(r);
                assert!((m.volume - v).abs() < 1e-12 * v.abs(), "{}: {v}", m.volume);
                assert!((m.area() - ints.area).abs() < 1e-12 * ints.area);
            }
        }
    }
}

/// The bridges of a pair at one suction from the general family: its fold (the rupture at
/// constant suction) and the stable bridge (large-delta1 side of the fold) at any gap. For two
/// spheres at H > 0 the tangent-angle solver ([`crate::Suction`]) is faster and is what the
/// tables use; this serves walls, and any H where the profile's tangent angle turns.
///
/// ```
/// use tablegen::family::{Pair, SuctionFamily};
/// let at = SuctionFamily::new(Pair::wall(20.0).unwrap(), 50.0, 1e-16).unwrap();
/// let b = at.solve(0.5 * at.rupture_gap()).unwrap().unwrap();
/// assert!(b.force > 0.0 && b.volume > 0.0);
/// ```
#[derive(Clone, Debug)]
pub struct SuctionFamily {
    pair: Pair,
    h: f64,
    eps: f64,
    fold: Member,
    /// ln(delta1) at the fold and at the family's end (where the gap has fallen below zero or
    /// the members end).
    t_fold: f64,
    t_end: f64,
}

impl SuctionFamily {
    /// Finds the fold of the family at suction `h`.
    ///
    /// # Errors
    /// Non-finite H; [`crate::SolveError::NoFold`] when the gap has no maximum along the
    /// family (never a guessed rupture).
    pub fn new(pair: Pair, h: f64, eps: f64) -> Result<Self, crate::SolveError> {
        use crate::SolveError;
        crate::units::domain::h(h)?;
        let gap = |t: f64| pair.member(t.exp(), h, eps).map(|m| m.gap);
        // Scan ln(delta1) from thin bridges to the end of the family.
        let (t0, t1) = ((1e-7f64).ln(), (PI - 2.0 * pair.theta()).max(1e-3).ln());
        let n = 120;
        let ts: Vec<f64> = (0..=n).map(|i| t0 + (t1 - t0) * i as f64 / n as f64).collect();
        let gs: Vec<Option<f64>> = ts.iter().map(|&t| gap(t)).collect();
        let best = (0..=n)
            .filter(|&i| gs[i].is_some())
            .max_by(|&a, &b| gs[a].unwrap().total_cmp(&gs[b].unwrap()))
            .ok_or_else(|| SolveError::NoFold(format!("no member at H = {h:e}")))?;
        if best == 0 || best == n || gs[best - 1].is_none() || gs[best + 1].is_none() {
            return Err(SolveError::NoFold(format!(
                "the gap has no interior maximum along the family at H = {h:e}"
            )));
        }
        // Golden-section search on the maximum (its value is insensitive to delta1).
        let (mut a, mut b) = (ts[best - 1], ts[best + 1]);
        let g = |t: f64| gap(t).unwrap_or(f64::NEG_INFINITY);
        let gr = 0.5 * (5f64.sqrt() - 1.0);
        let (mut c, mut d) = (b - gr * (b - a), a + gr * (b - a));
        let (mut gc, mut gd) = (g(c), g(d));
        while b - a > 1e-9 * (1.0 + a.abs()) {
            if gc > gd {
                b = d;
                d = c;
                gd = gc;
                c = b - gr * (b - a);
                gc = g(c);
            } else {
                a = c;
                c = d;
                gc = gd;
                d = a + gr * (b - a);
                gd = g(d);
            }
        }
        let t_fold = if gc > gd { c } else { d };
        let fold = pair
            .member(t_fold.exp(), h, eps)
            .ok_or_else(|| SolveError::NoFold("no member at the fold".into()))?;
        // The end of the stable side: the first scan point past the fold where the gap is
        // negative or the members end.
        let t_end = (best + 1..=n).find(|&i| gs[i].is_none_or(|x| x < 0.0)).map_or(t1, |i| ts[i]);
        Ok(Self { pair, h, eps, fold, t_fold, t_end })
    }

    /// The constant-suction rupture gap.
    pub fn rupture_gap(&self) -> f64 {
        self.fold.gap
    }

    /// The bridge at the fold.
    pub fn fold(&self) -> &Member {
        &self.fold
    }

    /// The stable bridge at `gap` (>= 0), `None` beyond the rupture gap.
    ///
    /// # Errors
    /// A negative or non-finite gap; a failed root search.
    pub fn solve(&self, gap: f64) -> Result<Option<Member>, crate::SolveError> {
        use crate::SolveError;
        crate::units::domain::gap(gap)?;
        if gap > self.fold.gap {
            return Ok(None);
        }
        let (pair, h, eps) = (&self.pair, self.h, self.eps);
        let f = |t: f64| -> Result<f64, SolveError> {
            match pair.member(t.exp(), h, eps) {
                Some(m) => Ok(m.gap - gap),
                // Past the family's end counts as below the target gap (it ends in overlap).
                None => Ok(-1.0),
            }
        };
        let (a, b) = (self.t_fold, self.t_end);
        let (fa, fb) = (self.fold.gap - gap, f(b)?);
        if fb > 0.0 {
            return Err(SolveError::NotConverged(format!(
                "no stable bridge at gap {gap:e}: the family ends above it"
            )));
        }
        let root = crate::roots::brent(a, fa, b, fb, 1e-15 * (1.0 + a.abs()), 200, f)
            .map_err(|e| e.unwrap_or_else(|| SolveError::NotConverged("stable root".into())))?;
        let m = pair
            .member(root.x.exp(), h, eps)
            .ok_or_else(|| SolveError::NotConverged("no member at the root".into()))?;
        Ok(Some(m))
    }
}

#[cfg(test)]
mod solid_tests {
    use super::*;

    #[test]
    fn a_profile_through_the_spheres_is_seen_and_a_bridge_is_not() {
        // Equal spheres, theta = 60 deg, H = -7.05: the member at delta1 = 25.4 deg solves the
        // equations with a neck that dives into both spheres (a solution the constant-volume
        // search once returned for V* = 0.1 at contact); a pendular bridge stays outside.
        let pair = Pair::spheres(1.0, 60.0).unwrap();
        let bad = pair.member(25.374068f64.to_radians(), -7.053255, 1e-16).unwrap();
        assert!(bad.gap.abs() < 1e-3 && bad.enters_solid(&pair));
        let good = pair.member(5f64.to_radians(), 50.0, 1e-16).unwrap();
        assert!(good.gap > 0.0 && !good.enters_solid(&pair));
    }
}
