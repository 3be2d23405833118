//! The second formulation: the profile ODE in arc length, integrated with classical RK4.
//!
//! x' = cos(phi), y' = sin(phi), phi' = H + cos(phi)/y, from the contact line on sphere 1, until the
//! profile reaches sphere 2. It shares nothing with the quadrature but the boundary conditions, so
//! it checks the closed-form profile, the branch choice on sphere 2 and the volume (Eq. 1). Slow by
//! design (thousands of steps): for verification and plotting, not for tables.

use crate::geometry::BridgeSpec;
use std::f64::consts::{FRAC_PI_2, PI};

/// The end of an arc-length integration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shot {
    /// Filling angle on sphere 2 where the profile met it (radians).
    pub delta2: f64,
    /// Tangent angle there.
    pub phi2: f64,
    /// Distance residual: |P - c2| - 1 at the point where the contact-angle condition holds.
    pub distance_residual: f64,
    /// Liquid volume (profile volume minus caps), V*.
    pub volume: f64,
    /// Largest deviation of y cos(phi) + (H/2) y^2 from its start value along the profile.
    pub invariant_drift: f64,
    /// Axial force at the start.
    pub force: f64,
    /// Axial force from the state where the integrated profile met sphere 2 (its end point
    /// and tangent angle there): an independent check of a solver's force, unlike `force`.
    pub force_end: f64,
    /// Arc length travelled.
    pub length: f64,
    /// Steps taken.
    pub steps: usize,
}

type State = [f64; 4]; // x, y, phi, pi * int y^2 dx

fn rhs(h: f64, s: &State) -> State {
    let (sp, cp) = s[2].sin_cos();
    [cp, sp, h + cp / s[1], PI * s[1] * s[1] * cp]
}

fn rk4(h: f64, s: &State, ds: f64) -> State {
    let add = |a: &State, k: &State, t: f64| {
        [a[0] + t * k[0], a[1] + t * k[1], a[2] + t * k[2], a[3] + t * k[3]]
    };
    let k1 = rhs(h, s);
    let k2 = rhs(h, &add(s, &k1, 0.5 * ds));
    let k3 = rhs(h, &add(s, &k2, 0.5 * ds));
    let k4 = rhs(h, &add(s, &k3, ds));
    let mut o = *s;
    for i in 0..4 {
        o[i] += ds / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    o
}

/// Integrates from sphere 1 at filling angle `delta1` (radians) with step `ds` towards sphere 2
/// placed at gap `gap`, until the contact-angle condition for sphere 2 holds,
/// phi = 90 deg - theta - delta2(P) with delta2(P) the polar angle of P seen from sphere 2's
/// centre. (An event on entering the sphere would miss theta = 0, where the profile only touches
/// it.) The distance residual then says whether that point is on sphere 2. `None` if the event
/// does not occur within `max_len`.
pub fn shoot(spec: &BridgeSpec, gap: f64, delta1: f64, ds: f64, max_len: f64) -> Option<Shot> {
    let (r, th, h) = (spec.r(), spec.theta(), spec.h());
    let c2 = r + gap + 1.0; // sphere 1 centred at x = 0, sphere 2 at x = c2
    let mut s: State = [r * delta1.cos(), r * delta1.sin(), delta1 + th - FRAC_PI_2, 0.0];
    let inv = |s: &State| s[1] * s[2].cos() + 0.5 * h * s[1] * s[1];
    let f0 = inv(&s);
    let event = |s: &State| s[2] - (FRAC_PI_2 - th - s[1].atan2(c2 - s[0]));
    let mut drift: f64 = 0.0;
    let mut len = 0.0;
    let mut steps = 0;
    while len < max_len {
        let next = rk4(h, &s, ds);
        steps += 1;
        if !(next[1] > 0.0) {
            return None;
        }
        if event(&next) >= 0.0 {
            // Bisect the last step for the crossing.
            let (mut a, mut b) = (0.0, ds);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if event(&rk4(h, &s, m)) >= 0.0 {
                    b = m;
                } else {
                    a = m;
                }
            }
            let end = rk4(h, &s, 0.5 * (a + b));
            len += 0.5 * (a + b);
            let d2 = end[1].atan2(c2 - end[0]);
            let cap = |hh: f64, rad: f64| PI * hh * hh * (3.0 * rad - hh) / 3.0;
            // 1 - cos(d) = 2 sin^2(d/2): no cancellation for small filling angles.
            let vers = |d: f64| 2.0 * (0.5 * d).sin().powi(2);
            let vol = end[3] - cap(r * vers(delta1), r) - cap(vers(d2), 1.0);
            drift = drift.max((inv(&end) - f0).abs());
            return Some(Shot {
                delta2: d2,
                phi2: end[2],
                distance_residual: (end[0] - c2).hypot(end[1]) - 1.0,
                volume: vol,
                invariant_drift: drift,
                force: f0,
                force_end: inv(&end),
                length: len,
                steps,
            });
        }
        s = next;
        len += ds;
        drift = drift.max((inv(&s) - f0).abs());
    }
    None
}

/// The end of a fixed-length march (see [`march`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct March {
    /// Axial position, radius and tangent angle at the end.
    pub end: (f64, f64, f64),
    /// pi * integral of y^2 dx along the march.
    pub volume: f64,
    /// Largest deviation of y cos(phi) + (H/2) y^2 from its start value.
    pub invariant_drift: f64,
    /// Smallest value of `clearance` met along the march (at the steps' ends).
    pub min_clearance: f64,
}

/// Integrates the profile ODE at suction `h` from (x, y, phi) = `start` over arc length
/// `length` in `steps` RK4 steps, tracking `clearance(x, y)` (e.g. the distance to a solid
/// minus its radius) so that a caller can check the profile never enters a solid.
pub fn march(
    h: f64,
    start: (f64, f64, f64),
    length: f64,
    steps: usize,
    clearance: impl Fn(f64, f64) -> f64,
) -> Option<March> {
    let mut s: State = [start.0, start.1, start.2, 0.0];
    let inv = |s: &State| s[1] * s[2].cos() + 0.5 * h * s[1] * s[1];
    let f0 = inv(&s);
    let ds = length / steps as f64;
    let (mut drift, mut min_clear) = (0.0f64, f64::INFINITY);
    for i in 0..steps {
        s = rk4(h, &s, ds);
        if !(s[1] > 0.0) {
            return None;
        }
        drift = drift.max((inv(&s) - f0).abs());
        // The ends touch the solids by construction: judge the interior.
        if i + 1 < steps && i > 0 {
            min_clear = min_clear.min(clearance(s[0], s[1]));
        }
    }
    Some(March {
        end: (s[0], s[1], s[2]),
        volume: s[3],
        invariant_drift: drift,
        min_clearance: min_clear,
    })
}
