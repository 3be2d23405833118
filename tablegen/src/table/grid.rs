//! The grid of a table: its axes (r, theta, H, and the gap coordinate s) with their coordinate
//! transforms, the spec that fixes them with the interpolation order, and the named presets.

use super::*;

/// How an axis maps physical values to its uniform coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transform {
    /// Uniform in the value.
    Linear,
    /// Uniform in its natural logarithm.
    Ln,
}

/// A uniform grid axis (in its transformed coordinate) between two physical values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridAxis {
    /// Name (r, theta_deg, H, s).
    pub name: &'static str,
    /// Coordinate transform.
    pub transform: Transform,
    /// Smallest physical value.
    pub lo: f64,
    /// Largest physical value (equal to `lo` when `n` = 1).
    pub hi: f64,
    /// Number of nodes.
    pub n: usize,
}

impl GridAxis {
    pub(super) fn coord(&self, x: f64) -> f64 {
        match self.transform {
            Transform::Linear => x,
            Transform::Ln => x.ln(),
        }
    }

    /// Physical value of node `i`.
    pub fn node(&self, i: usize) -> f64 {
        if self.n == 1 {
            return self.lo;
        }
        let (a, b) = (self.coord(self.lo), self.coord(self.hi));
        let u = a + (b - a) * i as f64 / (self.n - 1) as f64;
        let v = match self.transform {
            Transform::Linear => u,
            Transform::Ln => u.exp(),
        };
        // Ends exactly as given.
        if i == 0 {
            self.lo
        } else if i == self.n - 1 {
            self.hi
        } else {
            v
        }
    }

    /// Fractional node index of `x`, or `None` outside the axis (a relative slack of 1e-12).
    pub fn locate(&self, x: f64) -> Option<f64> {
        if self.n == 1 {
            let tol = 1e-9 * self.lo.abs().max(1e-9);
            return ((x - self.lo).abs() <= tol).then_some(0.0);
        }
        let (a, b) = (self.coord(self.lo), self.coord(self.hi));
        let t = (self.coord(x) - a) / (b - a) * (self.n - 1) as f64;
        let slack = 1e-12 * (self.n - 1) as f64 + 1e-12;
        if !(t >= -slack && t <= (self.n - 1) as f64 + slack) {
            return None;
        }
        Some(t.clamp(0.0, (self.n - 1) as f64))
    }

    /// Checks the axis.
    ///
    /// # Errors
    /// When bounds are not finite or ordered, `n` is 0, a log axis is not positive, or a
    /// one-node axis has `lo != hi`.
    pub fn validate(&self) -> Result<(), String> {
        let ok = self.n >= 1
            && self.lo.is_finite()
            && self.hi.is_finite()
            && (if self.n == 1 { self.lo == self.hi } else { self.hi > self.lo })
            && (self.transform == Transform::Linear || self.lo > 0.0);
        if ok {
            Ok(())
        } else {
            Err(format!(
                "axis {}: [{}, {}] with {} nodes is not a valid grid",
                self.name, self.lo, self.hi, self.n
            ))
        }
    }
}

/// The grid and interpolation order of a table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableSpec {
    /// Radius ratio axis (ln-uniform).
    pub r: GridAxis,
    /// Contact angle axis, degrees (uniform).
    pub theta: GridAxis,
    /// Reduced suction axis (ln-uniform).
    pub h: GridAxis,
    /// Gap coordinate s = sqrt(1 - D*/D*_rupt) (uniform on [0, 1]).
    pub s: GridAxis,
    /// Interpolation order (2, 4 or 6).
    pub order: usize,
    /// Refinement of the D*_rupt grid over the (r, theta, H) grid (>= 1).
    pub rupture_refine: usize,
}

impl TableSpec {
    /// A spec from ranges and counts (the s axis always spans [0, 1]).
    pub fn new(
        r: (f64, f64, usize),
        theta: (f64, f64, usize),
        h: (f64, f64, usize),
        ns: usize,
        order: usize,
    ) -> Self {
        let ax = |name, transform, (lo, hi, n): (f64, f64, usize)| GridAxis {
            name,
            transform,
            lo,
            hi,
            n,
        };
        TableSpec {
            r: ax("r", Transform::Ln, r),
            theta: ax("theta_deg", Transform::Linear, theta),
            h: ax("H", Transform::Ln, h),
            s: ax("s", Transform::Linear, (0.0, 1.0, ns)),
            order,
            rupture_refine: 4,
        }
    }

    /// The D*_rupt grid: the (r, theta, H) axes refined `rupture_refine` times.
    pub fn rupture_axes(&self) -> [GridAxis; 3] {
        let k = self.rupture_refine.max(1);
        let refine = |a: &GridAxis| GridAxis { n: (a.n - 1) * k + 1, ..*a };
        [refine(&self.r), refine(&self.theta), refine(&self.h)]
    }

    /// Number of D*_rupt nodes.
    pub fn rupture_nodes(&self) -> usize {
        self.rupture_axes().iter().map(|a| a.n).product()
    }

    /// Index of a D*_rupt node.
    pub fn rupture_index(&self, ir: usize, it: usize, ih: usize) -> usize {
        let [_, t, h] = self.rupture_axes();
        (ir * t.n + it) * h.n + ih
    }

    /// Checks every axis, the domain (r in (0, 1], theta in [0, 90), H > 0) and the order.
    ///
    /// # Errors
    /// A message naming what is wrong.
    pub fn validate(&self) -> Result<(), String> {
        for a in [&self.r, &self.theta, &self.h, &self.s] {
            a.validate()?;
        }
        if !(self.r.lo > 0.0 && self.r.hi <= 1.0) {
            return Err(format!("r range [{}, {}] must lie in (0, 1]", self.r.lo, self.r.hi));
        }
        if !(self.theta.lo >= 0.0 && self.theta.hi < 90.0) {
            return Err("theta range must lie in [0, 90) degrees".into());
        }
        if self.s.n < 2 || self.s.lo != 0.0 || self.s.hi != 1.0 {
            return Err("the s axis must span [0, 1] with at least 2 nodes".into());
        }
        if ![2, 4, 6].contains(&self.order) {
            return Err(format!("interpolation order {} must be 2, 4 or 6", self.order));
        }
        if !(1..=16).contains(&self.rupture_refine) {
            return Err(format!("rupture refinement {} must be in 1..=16", self.rupture_refine));
        }
        Ok(())
    }

    /// Number of (r, theta, H) lines.
    pub fn lines(&self) -> usize {
        self.r.n * self.theta.n * self.h.n
    }

    /// Number of 4D nodes.
    pub fn nodes(&self) -> usize {
        self.lines() * self.s.n
    }

    /// Line index of (ir, it, ih).
    pub fn line(&self, ir: usize, it: usize, ih: usize) -> usize {
        (ir * self.theta.n + it) * self.h.n + ih
    }

    /// (ir, it, ih) of a line index.
    pub fn line_coords(&self, l: usize) -> (usize, usize, usize) {
        let ih = l % self.h.n;
        let it = (l / self.h.n) % self.theta.n;
        (l / (self.h.n * self.theta.n), it, ih)
    }

    /// Bytes the node data takes in memory.
    pub fn bytes(&self) -> usize {
        self.nodes() * (QUANTITIES.len() * 8 + 1) + self.rupture_nodes() * 9
    }
}

/// Named grids: `default` (the table shipped in `tables/`), `accurate`, `million`, `tiny`.
/// H spans 0.1 to 1e5 (grains of 0.05-1 mm at 1 kPa to 1 MPa of water suction), r 0.1 to 1,
/// theta 0 to 60 degrees; order 6.
///
/// # Errors
/// An unknown name.
pub fn preset(name: &str) -> Result<TableSpec, String> {
    let (r, t, h, s) = match name {
        "default" => (14, 13, 31, 16),
        "accurate" => (20, 25, 49, 24),
        "million" => (30, 25, 61, 24),
        "tiny" => (5, 3, 7, 6),
        _ => return Err(format!("unknown preset {name:?} (default, accurate, million, tiny)")),
    };
    Ok(TableSpec::new((0.1, 1.0, r), (0.0, 60.0, t), (0.1, 1e5, h), s, 6))
}
