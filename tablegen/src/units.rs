//! Units and domain: the one place where physical quantities become the workspace's
//! dimensionless ones and back, where two radii become an ordered pair, and where a bridge's
//! inputs are checked.
//!
//! Lengths are over R2, the larger radius: r = R1/R2, D* = D/R2, H = s R2/sigma, V* = V/R2^3,
//! F* = F/(2 pi sigma R2). The solver, the tables, the evaluator and the C ABI all convert
//! through [`Scale`] and order through [`OrderedPair`], so a convention cannot differ between
//! them.

use std::f64::consts::PI;
use std::fmt;

/// Why an input was refused.
#[derive(Clone, Debug, PartialEq)]
pub struct InputError {
    /// The offending field (`r`, `gap`, `theta`, `h` (the reduced suction H), ...).
    pub field: &'static str,
    /// The value given.
    pub value: f64,
    /// What is allowed.
    pub allowed: &'static str,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = num(self.value);
        // `h` is `--h` on the command lines and `suction` (documented as H) in the C ABI.
        let name = if self.field == "h" { "H (reduced suction)" } else { self.field };
        write!(f, "invalid {name} = {v}: must be {}", self.allowed)
    }
}

impl std::error::Error for InputError {}

/// A number for a message: plain when it reads well (0.0728, 1500), in exponent form when it is
/// very large or very small (1e300, not 301 digits), as Rust prints NaN and inf otherwise.
pub fn num(x: f64) -> String {
    let a = x.abs();
    if x.is_finite() && x != 0.0 && !(1e-4..1e6).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The scale of one pair: its larger radius R2 (m) and the surface tension sigma (N/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    r2: f64,
    sigma: f64,
}

impl Scale {
    /// R2 = 1, sigma = 1: dimensionless quantities unchanged.
    pub const UNIT: Scale = Scale { r2: 1.0, sigma: 1.0 };

    /// A scale from R2 (m) and sigma (N/m).
    ///
    /// # Errors
    /// Either not finite and > 0 (the field is named `r2` or `sigma`).
    ///
    /// ```
    /// let s = tablegen::units::Scale::new(1e-4, 0.0728).unwrap();
    /// assert!((s.h(1000.0) - 1000.0 * 1e-4 / 0.0728).abs() < 1e-15);
    /// assert!((s.suction_pa(s.h(1000.0)) - 1000.0).abs() < 1e-9);
    /// assert!(tablegen::units::Scale::new(0.0, 0.0728).is_err());
    /// ```
    pub fn new(r2: f64, sigma: f64) -> Result<Self, InputError> {
        positive("r2", r2)?;
        positive("sigma", sigma)?;
        Ok(Scale { r2, sigma })
    }

    /// R2, m.
    #[inline]
    pub fn r2(&self) -> f64 {
        self.r2
    }

    /// Surface tension, N/m.
    #[inline]
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Reduced suction H = s R2 / sigma of a suction in Pa.
    #[inline]
    pub fn h(&self, suction_pa: f64) -> f64 {
        suction_pa * self.r2 / self.sigma
    }

    /// Suction in Pa of a reduced suction H.
    #[inline]
    pub fn suction_pa(&self, h: f64) -> f64 {
        h * self.sigma / self.r2
    }

    /// D* = D / R2 of a length in m.
    #[inline]
    pub fn length_star(&self, metres: f64) -> f64 {
        metres / self.r2
    }

    /// Metres of a dimensionless length.
    #[inline]
    pub fn metres(&self, star: f64) -> f64 {
        star * self.r2
    }

    /// V* = V / R2^3 of a volume in m^3.
    #[inline]
    pub fn volume_star(&self, m3: f64) -> f64 {
        m3 / self.r2.powi(3)
    }

    /// m^3 of a V*.
    #[inline]
    pub fn volume_m3(&self, star: f64) -> f64 {
        star * self.r2.powi(3)
    }

    /// F* = F / (2 pi sigma R2) of a force in N.
    #[inline]
    pub fn force_star(&self, newtons: f64) -> f64 {
        newtons / (2.0 * PI * self.sigma * self.r2)
    }

    /// N of an F*.
    #[inline]
    pub fn force_n(&self, star: f64) -> f64 {
        star * 2.0 * PI * self.sigma * self.r2
    }
}

/// Two radii in either order, as the workspace's pair: sphere 1 the smaller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrderedPair {
    /// r = R1/R2 in (0, 1].
    pub r: f64,
    /// The smaller radius R1.
    pub r1: f64,
    /// The larger radius R2.
    pub r2: f64,
    /// True when the first radius given was the larger (the pair's sphere 1 is the second
    /// given): callers swap indices and flip normals by it.
    pub swapped: bool,
}

impl OrderedPair {
    /// Orders radii `a` and `b` (any positive lengths, in any unit).
    ///
    /// ```
    /// let p = tablegen::units::OrderedPair::of(2.0, 1.0);
    /// assert_eq!((p.r, p.r1, p.r2, p.swapped), (0.5, 1.0, 2.0, true));
    /// assert!(!tablegen::units::OrderedPair::of(1.0, 1.0).swapped);
    /// ```
    pub fn of(a: f64, b: f64) -> Self {
        let (r1, r2, swapped) = if a <= b { (a, b, false) } else { (b, a, true) };
        OrderedPair { r: r1 / r2, r1, r2, swapped }
    }
}

fn positive(field: &'static str, v: f64) -> Result<(), InputError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(InputError { field, value: v, allowed: "finite and > 0" })
    }
}

/// The domain of a bridge's inputs: every solver, table and binary checks through these.
pub mod domain {
    use super::InputError;

    /// r in (0, 1].
    ///
    /// # Errors
    /// Outside it, or not a number.
    pub fn r(r: f64) -> Result<(), InputError> {
        if r > 0.0 && r <= 1.0 {
            Ok(())
        } else {
            Err(InputError { field: "r", value: r, allowed: "in (0, 1]" })
        }
    }

    /// theta in [0, 90) degrees.
    ///
    /// # Errors
    /// Outside it, or not a number.
    pub fn theta_deg(theta: f64) -> Result<(), InputError> {
        if (0.0..90.0).contains(&theta) {
            Ok(())
        } else {
            Err(InputError { field: "theta", value: theta, allowed: "in [0, 90) degrees" })
        }
    }

    /// H finite (any sign).
    ///
    /// # Errors
    /// Not finite.
    #[inline]
    pub fn h(h: f64) -> Result<(), InputError> {
        if h.is_finite() {
            Ok(())
        } else {
            Err(InputError { field: "h", value: h, allowed: "finite" })
        }
    }

    /// D* finite and >= 0.
    ///
    /// # Errors
    /// Negative or not finite.
    pub fn gap(gap: f64) -> Result<(), InputError> {
        if gap.is_finite() && gap >= 0.0 {
            Ok(())
        } else {
            Err(InputError { field: "gap", value: gap, allowed: "finite and >= 0" })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_invert_each_other_and_match_the_definitions() {
        let s = Scale::new(2.5e-4, 0.072).unwrap();
        let (r2, sg) = (2.5e-4, 0.072);
        assert_eq!(s.h(1e4), 1e4 * r2 / sg);
        assert_eq!(s.volume_star(1e-12), 1e-12 / (r2 * r2 * r2));
        assert!((s.force_star(1e-5) - 1e-5 / (2.0 * PI * sg * r2)).abs() < 1e-18);
        for x in [1e-9, 0.3, 7.0] {
            assert!((s.suction_pa(s.h(x)) / x - 1.0).abs() < 1e-15);
            assert!((s.volume_m3(s.volume_star(x)) / x - 1.0).abs() < 1e-15);
            assert!((s.force_n(s.force_star(x)) / x - 1.0).abs() < 1e-15);
            assert!((s.metres(s.length_star(x)) / x - 1.0).abs() < 1e-15);
        }
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(Scale::new(bad, 0.07).unwrap_err().field, "r2");
            assert_eq!(Scale::new(1e-3, bad).unwrap_err().field, "sigma");
        }
    }

    #[test]
    fn domain_edges() {
        assert!(domain::r(1.0).is_ok() && domain::r(0.0).is_err() && domain::r(f64::NAN).is_err());
        assert!(domain::theta_deg(0.0).is_ok() && domain::theta_deg(90.0).is_err());
        assert!(domain::h(-3.0).is_ok() && domain::h(f64::INFINITY).is_err());
        assert!(domain::gap(0.0).is_ok() && domain::gap(-1e-300).is_err());
    }
}
