//! The pair geometry: two spheres, a contact angle and a suction, and the profile that meets both
//! spheres for a given filling angle on the smaller one.
//!
//! Lengths are over R2 (the larger radius): sphere 1 has radius r = R1/R2 in (0, 1], sphere 2 has
//! radius 1, their surfaces are D* apart. The filling angle delta is measured at each sphere's
//! centre from the line of centres (pointing to the other sphere) to the contact line.
//!
//! Contact-angle condition: at sphere 1 the profile leaves with tangent angle
//! phi1 = delta1 + theta - 90 deg, at sphere 2 it arrives with phi2 = 90 deg - delta2 - theta.
//! The axial force at each contact line must equal the profile's F, which fixes delta2 from
//! delta1 in closed form (no iteration): with u = 2 delta2,
//! cos(u + theta) + (H/2) cos u = cos theta + H/2 - 2F.

use crate::profile::Profile;

pub use crate::units::{num, InputError};

/// Two spheres, a contact angle and a suction: everything but the gap.
///
/// Invariants (checked by [`BridgeSpec::new`]): 0 < r <= 1, 0 <= theta < 90 deg, H finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BridgeSpec {
    r: f64,
    theta: f64,
    theta_deg: f64,
    h: f64,
    // Derived constants of the sphere-2 condition.
    alpha: f64,
    amp: f64,
    c_theta: f64,
}

impl BridgeSpec {
    /// A pair with radius ratio `r`, contact angle `theta_deg` (degrees) and reduced suction
    /// `h` = s R2 / sigma.
    ///
    /// # Errors
    /// [`InputError`] when r is not in (0, 1], theta not in [0, 90) or H not finite.
    ///
    /// ```
    /// let spec = tablegen::BridgeSpec::new(0.5, 20.0, 100.0).unwrap();
    /// assert_eq!(spec.r(), 0.5);
    /// assert!(tablegen::BridgeSpec::new(1.5, 20.0, 100.0).is_err());
    /// ```
    pub fn new(r: f64, theta_deg: f64, h: f64) -> Result<Self, InputError> {
        crate::units::domain::r(r)?;
        crate::units::domain::theta_deg(theta_deg)?;
        crate::units::domain::h(h)?;
        let theta = theta_deg.to_radians();
        let c_theta = theta.cos() + 0.5 * h;
        let amp = c_theta.hypot(theta.sin());
        let alpha = theta.sin().atan2(c_theta);
        Ok(Self { r, theta, theta_deg, h, alpha, amp, c_theta })
    }

    /// Radius ratio r = R1/R2.
    pub fn r(&self) -> f64 {
        self.r
    }
    /// Contact angle in radians.
    pub fn theta(&self) -> f64 {
        self.theta
    }
    /// Contact angle in degrees, as given.
    pub fn theta_deg(&self) -> f64 {
        self.theta_deg
    }
    /// Reduced suction H = s R2 / sigma.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The contact state for filling angle `d1` (radians) on sphere 1, or `None` where no profile
    /// on the increasing-tangent-angle branch joins the two spheres.
    pub fn contact(&self, d1: f64) -> Option<Contact> {
        let (r, th, h) = (self.r, self.theta, self.h);
        if !(d1 > 0.0 && d1 < std::f64::consts::PI) {
            return None;
        }
        let (s1, c1) = d1.sin_cos();
        let y1 = r * s1;
        let cos_phi1 = (d1 + th).sin();
        let f = y1 * (cos_phi1 + 0.5 * h * y1);
        if !(f > 0.0) {
            return None;
        }
        // Sphere 2: cos(u + alpha) = q with q = (cos th + H/2 - 2F)/A; want the smaller root.
        let beta = self.beta(f)?;
        let d2 = 0.5 * (beta - self.alpha);
        if !(d2 > 0.0) {
            return None;
        }
        let phi1 = d1 + th - std::f64::consts::FRAC_PI_2;
        let phi2 = std::f64::consts::FRAC_PI_2 - th - d2;
        if !(phi2 > phi1) {
            return None;
        }
        let (s2, c2) = d2.sin_cos();
        // phi' > 0 at both ends (automatic for H >= 0, F > 0; checked for H < 0).
        if h < 0.0 && !(h * y1 + cos_phi1 > 0.0 && h * s2 + phi2.cos() > 0.0) {
            return None;
        }
        // dF/dd1 and dd2/dd1 from the force condition on sphere 2.
        let df = r * (2.0 * d1 + th).sin() + 0.5 * h * r * r * (2.0 * d1).sin();
        let g2 = (2.0 * d2 + th).sin() + 0.5 * h * (2.0 * d2).sin();
        let dd2 = df / g2;
        Some(Contact {
            d1,
            d2,
            phi1,
            phi2,
            profile: Profile { h, f },
            df,
            dd2,
            cap1: r * 2.0 * (0.5 * d1).sin().powi(2),
            cap2: 2.0 * (0.5 * d2).sin().powi(2),
            sin1: s1,
            cos1: c1,
            sin2: s2,
            cos2: c2,
        })
    }

    /// Filling angles (radians) on sphere 2 at which a profile of force `f` meets it with the
    /// contact angle: both roots of the force condition in (0, pi), the smaller first.
    /// For H >= 0 the second is beyond the force maximum (delta2 past about 90 deg); for H < 0
    /// the maximum comes early and both can be bridges.
    pub fn delta2_roots_for_force(&self, f: f64) -> [Option<f64>; 2] {
        let Some(beta) = self.beta(f) else { return [None, None] };
        let pi = std::f64::consts::PI;
        let ok = |d: f64| (d > 0.0 && d < pi).then_some(d);
        [ok(0.5 * (beta - self.alpha)), ok(0.5 * (2.0 * pi - beta - self.alpha))]
    }

    /// beta = acos(q) computed without cancellation near q = +-1.
    fn beta(&self, f: f64) -> Option<f64> {
        let a = self.amp;
        let ct = self.c_theta;
        // 1 - q = (A - ct + 2F)/A, A - ct = sin^2(theta)/(A + ct) when ct > 0.
        let a_minus = if ct > 0.0 { self.theta.sin().powi(2) / (a + ct) } else { a - ct };
        let one_minus_q = (a_minus + 2.0 * f) / a;
        let q = 1.0 - one_minus_q;
        if !(one_minus_q >= 0.0 && one_minus_q <= 2.0) {
            return None;
        }
        Some(if q > 0.5 {
            2.0 * (0.5 * one_minus_q).sqrt().asin()
        } else if q < -0.5 {
            std::f64::consts::PI - 2.0 * (0.5 * (2.0 - one_minus_q)).sqrt().asin()
        } else {
            q.acos()
        })
    }
}

/// A profile that meets both spheres with the contact angle, for a given filling angle on sphere 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Filling angle on sphere 1 (radians).
    pub d1: f64,
    /// Filling angle on sphere 2 (radians).
    pub d2: f64,
    /// Tangent angle of the profile at sphere 1.
    pub phi1: f64,
    /// Tangent angle of the profile at sphere 2.
    pub phi2: f64,
    /// The profile (H, F).
    pub profile: Profile,
    /// dF/d(delta1).
    pub df: f64,
    /// d(delta2)/d(delta1).
    pub dd2: f64,
    /// Height of the wetted cap of sphere 1, r (1 - cos delta1).
    pub cap1: f64,
    /// Height of the wetted cap of sphere 2, 1 - cos delta2.
    pub cap2: f64,
    /// sin(delta1), cos(delta1), sin(delta2), cos(delta2).
    pub sin1: f64,
    #[allow(missing_docs)]
    pub cos1: f64,
    #[allow(missing_docs)]
    pub sin2: f64,
    #[allow(missing_docs)]
    pub cos2: f64,
}

impl Contact {
    /// Gap D* = x extent - both cap heights, and dD*/d(delta1), given the profile's extent
    /// and its F-derivative.
    pub fn gap_and_slope(&self, r: f64, dx: f64, ddx_df: f64) -> (f64, f64) {
        let gap = dx - self.cap1 - self.cap2;
        // d(dx)/dd1 = g(phi2) dphi2/dd1 - g(phi1) dphi1/dd1 + ddx_df dF/dd1, g = y cos(phi)/S.
        let g = |phi: f64, y: f64| {
            let c = phi.cos();
            y * c / (c * c + 2.0 * self.profile.h * self.profile.f).sqrt()
        };
        let g1 = g(self.phi1, r * self.sin1);
        let g2 = g(self.phi2, self.sin2);
        let ddx = -g2 * self.dd2 - g1 + ddx_df * self.df;
        let slope = ddx - r * self.sin1 - self.sin2 * self.dd2;
        (gap, slope)
    }

    /// Volume of the two wetted caps (the seed's Eq. 1 subtracts them from the profile volume).
    pub fn caps_volume(&self, r: f64) -> f64 {
        let cap = |h: f64, rad: f64| std::f64::consts::PI * h * h * (3.0 * rad - h) / 3.0;
        cap(self.cap1, r) + cap(self.cap2, 1.0)
    }
}
