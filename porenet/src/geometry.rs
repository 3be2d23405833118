//! Pore and throat geometry: void volume and inscribed sphere of a tetrahedron of four spheres,
//! the inscribed circle and the Mayer–Stowe–Princen entry radius of a throat of three spheres.

use std::f64::consts::PI;

pub(crate) type V3 = [f64; 3];

pub(crate) fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub(crate) fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

/// Volume of the lens shared by two spheres of radii `a`, `b` whose centres are `d` apart
/// (0 when they do not overlap; the smaller sphere when one contains the other).
pub fn lens_volume(a: f64, b: f64, d: f64) -> f64 {
    if d >= a + b {
        return 0.0;
    }
    if d <= (a - b).abs() {
        let m = a.min(b);
        return 4.0 / 3.0 * PI * m * m * m;
    }
    let h = a + b - d;
    PI * h * h * (d * d + 2.0 * d * (a + b) - 3.0 * (a - b) * (a - b)) / (12.0 * d)
}

/// Area of the lens shared by two circles of radii `a`, `b` whose centres are `d` apart.
pub fn lens_area(a: f64, b: f64, d: f64) -> f64 {
    if d >= a + b {
        return 0.0;
    }
    if d <= (a - b).abs() {
        let m = a.min(b);
        return PI * m * m;
    }
    let ca = ((d * d + a * a - b * b) / (2.0 * d * a)).clamp(-1.0, 1.0).acos();
    let cb = ((d * d + b * b - a * a) / (2.0 * d * b)).clamp(-1.0, 1.0).acos();
    a * a * (ca - ca.sin() * ca.cos()) + b * b * (cb - cb.sin() * cb.cos())
}

/// Geometry of one pore: the tetrahedron of four sphere centres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TetGeometry {
    /// Volume of the tetrahedron (m^3, >= 0).
    pub volume: f64,
    /// Void: the tetrahedron minus the four spheres' sectors, overlap lenses added back
    /// (m^3, clamped at 0; see [`tet_geometry`]).
    pub void_volume: f64,
    /// Whether the void was clamped at 0 (the four sectors covered the tetrahedron).
    pub clamped: bool,
    /// Radius of the largest sphere in the void touching the four spheres (m; 0 when none).
    pub inscribed_radius: f64,
}

/// The solid angle at vertex `a` of the tetrahedron (a, b, c, d) (Van Oosterom and Strackee).
fn solid_angle(a: V3, b: V3, c: V3, d: V3) -> f64 {
    let (x, y, z) = (sub(b, a), sub(c, a), sub(d, a));
    let (lx, ly, lz) = (norm(x), norm(y), norm(z));
    let num = dot(x, cross(y, z)).abs();
    let den = lx * ly * lz + dot(x, y) * lz + dot(x, z) * ly + dot(y, z) * lx;
    let o = 2.0 * num.atan2(den);
    if o < 0.0 {
        o + 4.0 * PI
    } else {
        o
    }
}

/// The dihedral angle of a tetrahedron at edge (p, q), the other two vertices being u and v.
fn dihedral(p: V3, q: V3, u: V3, v: V3) -> f64 {
    let e = sub(q, p);
    let e2 = dot(e, e);
    let perp = |w: V3| {
        let w = sub(w, p);
        let t = dot(w, e) / e2;
        [w[0] - t * e[0], w[1] - t * e[1], w[2] - t * e[2]]
    };
    let (a, b) = (perp(u), perp(v));
    (dot(a, b) / (norm(a) * norm(b))).clamp(-1.0, 1.0).acos()
}

/// Solves the 3x3 system m x = r (Cramer's rule); `None` when singular relative to the scale.
fn solve3(m: [V3; 3], r: V3) -> Option<V3> {
    let det = dot(m[0], cross(m[1], m[2]));
    let scale = norm(m[0]) * norm(m[1]) * norm(m[2]);
    if !(det.abs() > 1e-12 * scale) {
        return None;
    }
    // Columns replaced by r.
    let col = |k: usize| -> f64 {
        let mut mm = m;
        for (row, rv) in mm.iter_mut().zip(r) {
            row[k] = rv;
        }
        dot(mm[0], cross(mm[1], mm[2]))
    };
    Some([col(0) / det, col(1) / det, col(2) / det])
}

/// The smallest positive root of a r^2 + b r + c = 0, if any.
fn smallest_positive_root(a: f64, b: f64, c: f64) -> Option<f64> {
    if a.abs() < 1e-14 * (b.abs() + c.abs()) {
        let r = -c / b;
        return (r > 0.0 && r.is_finite()).then_some(r);
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    // Numerically stable pair of roots.
    let q = -0.5 * (b + b.signum() * s);
    let mut roots = [q / a, if q != 0.0 { c / q } else { f64::NAN }];
    roots.sort_by(|x, y| x.total_cmp(y));
    roots.into_iter().find(|r| *r > 0.0 && r.is_finite())
}

/// Radius of the sphere tangent (from outside) to the four spheres (centres `x`, radii `r`):
/// |c - x_i| = r_i + rho, the smallest positive rho; 0 when there is none (the spheres leave
/// no void at the pore's centre) or the tetrahedron is flat.
pub fn inscribed_sphere(x: [V3; 4], r: [f64; 4]) -> f64 {
    let y: [V3; 3] = std::array::from_fn(|i| sub(x[i + 1], x[0]));
    let m: [V3; 3] = std::array::from_fn(|i| y[i].map(|v| 2.0 * v));
    let a: V3 = std::array::from_fn(|i| dot(y[i], y[i]) - r[i + 1] * r[i + 1] + r[0] * r[0]);
    let b: V3 = std::array::from_fn(|i| -2.0 * (r[i + 1] - r[0]));
    let (Some(p), Some(q)) = (solve3(m, a), solve3(m, b)) else {
        return 0.0;
    };
    let qa = dot(q, q) - 1.0;
    let qb = 2.0 * (dot(p, q) - r[0]);
    let qc = dot(p, p) - r[0] * r[0];
    smallest_positive_root(qa, qb, qc).unwrap_or(0.0)
}

/// Volume, void and inscribed sphere of the tetrahedron of four spheres.
///
/// Void = tetrahedron - sum of the four sectors R_i^3 Omega_i / 3 (Omega_i the solid angle at
/// vertex i) + for each edge whose spheres overlap, the lens volume times dihedral / 2 pi (the
/// part of the lens inside the tetrahedron, exact while the lens stays near the edge). A sphere
/// that pokes through the opposite face (possible in a regular triangulation of very unequal
/// spheres) is over-subtracted; the void is then clamped at 0 and flagged.
pub fn tet_geometry(x: [V3; 4], r: [f64; 4]) -> TetGeometry {
    let volume = dot(sub(x[1], x[0]), cross(sub(x[2], x[0]), sub(x[3], x[0]))).abs() / 6.0;
    let mut solid = 0.0;
    for i in 0..4 {
        let o = [x[(i + 1) % 4], x[(i + 2) % 4], x[(i + 3) % 4]];
        solid += r[i].powi(3) * solid_angle(x[i], o[0], o[1], o[2]) / 3.0;
    }
    for i in 0..4 {
        for j in i + 1..4 {
            let d = norm(sub(x[i], x[j]));
            let l = lens_volume(r[i], r[j], d);
            if l > 0.0 {
                let others: Vec<usize> = (0..4).filter(|&k| k != i && k != j).collect();
                let phi = dihedral(x[i], x[j], x[others[0]], x[others[1]]);
                solid -= l * phi / (2.0 * PI);
            }
        }
    }
    let raw = volume - solid;
    let clamped = !(raw > 0.0);
    TetGeometry {
        volume,
        void_volume: raw.max(0.0),
        clamped,
        inscribed_radius: if volume > 0.0 { inscribed_sphere(x, r) } else { 0.0 },
    }
}

#[derive(Clone, Copy, Debug, Default)]
struct EdgeGeom {
    i: usize,
    j: usize,
    d: f64,
    half_lens: f64,
}

/// The radius-independent part of the MS-P balance.
struct Prepared {
    angle: [f64; 3],
    edges: [EdgeGeom; 3],
    /// Triangle minus the three sectors plus the half lenses: the void of the section.
    a_void: f64,
}

/// A throat in its own plane: three circles (the spheres cut through their centres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// Centres in the plane of the three sphere centres (m).
    pub c: [[f64; 2]; 3],
    /// Radii (m).
    pub r: [f64; 3],
}

fn sub2(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
fn dot2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn cross2(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn norm2(a: [f64; 2]) -> f64 {
    dot2(a, a).sqrt()
}
fn angle2(a: [f64; 2], b: [f64; 2]) -> f64 {
    cross2(a, b).abs().atan2(dot2(a, b))
}

impl Triangle {
    /// The throat of three spheres (centres in 3-D, radii), in the plane of the centres.
    pub fn from_spheres(x: [V3; 3], r: [f64; 3]) -> Triangle {
        let e1 = sub(x[1], x[0]);
        let l1 = norm(e1);
        let u = e1.map(|v| v / l1);
        let w = sub(x[2], x[0]);
        let t = dot(w, u);
        let v = [w[0] - t * u[0], w[1] - t * u[1], w[2] - t * u[2]];
        let h = norm(v);
        Triangle { c: [[0.0, 0.0], [l1, 0.0], [t, h]], r }
    }

    /// Area of the triangle of centres.
    pub fn area(&self) -> f64 {
        0.5 * cross2(sub2(self.c[1], self.c[0]), sub2(self.c[2], self.c[0])).abs()
    }

    /// Interior angle at vertex i.
    fn angle(&self, i: usize) -> f64 {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        angle2(sub2(self.c[j], self.c[i]), sub2(self.c[k], self.c[i]))
    }

    /// Radius of the circle tangent to the three circles from outside in the gap between them
    /// (the throat's inscribed circle), 0 when the circles close the throat.
    pub fn inscribed_radius(&self) -> f64 {
        // |p - c_i| = r_i + rho: two linear equations in p with rho as a parameter.
        let (c, r) = (self.c, self.r);
        let y1 = sub2(c[1], c[0]);
        let y2 = sub2(c[2], c[0]);
        let det = 4.0 * cross2(y1, y2);
        if !(det.abs() > 1e-12 * norm2(y1) * norm2(y2)) {
            return 0.0;
        }
        let a =
            [dot2(y1, y1) - r[1] * r[1] + r[0] * r[0], dot2(y2, y2) - r[2] * r[2] + r[0] * r[0]];
        let b = [-2.0 * (r[1] - r[0]), -2.0 * (r[2] - r[0])];
        let solve = |v: [f64; 2]| -> [f64; 2] {
            [
                (v[0] * 2.0 * y2[1] - v[1] * 2.0 * y1[1]) / det,
                (2.0 * y1[0] * v[1] - 2.0 * y2[0] * v[0]) / det,
            ]
        };
        let (p, q) = (solve(a), solve(b));
        smallest_positive_root(
            dot2(q, q) - 1.0,
            2.0 * (dot2(p, q) - r[0]),
            dot2(p, p) - r[0] * r[0],
        )
        .unwrap_or(0.0)
    }

    /// What the MS-P balance needs of the triangle whatever the meniscus radius.
    fn prepared(&self) -> Prepared {
        let c = self.c;
        let angle: [f64; 3] = std::array::from_fn(|i| self.angle(i));
        let mut edges = [EdgeGeom::default(); 3];
        let mut a_void = self.area();
        for i in 0..3 {
            a_void -= 0.5 * self.r[i] * self.r[i] * angle[i];
        }
        for (m, (i, j)) in [(0, 1), (1, 2), (2, 0)].into_iter().enumerate() {
            let e = sub2(c[j], c[i]);
            let d = norm2(e);
            let half_lens = 0.5 * lens_area(self.r[i], self.r[j], d);
            a_void += half_lens;
            edges[m] = EdgeGeom { i, j, d, half_lens };
        }
        Prepared { angle, edges, a_void }
    }

    /// The Mayer–Stowe–Princen balance at meniscus radius `rm` and contact angle `theta`:
    /// A_eff - rm (L_nw + L_ns cos theta), with A_eff the area left to the non-wetting phase
    /// when the wetting phase fills the three corners behind arcs of radius `rm`, L_nw the
    /// length of those arcs, L_ns the length of circle the non-wetting phase touches. `None`
    /// when the corners' menisci meet or leave no non-wetting area (`rm` too large).
    pub fn msp_balance(&self, rm: f64, theta: f64) -> Option<f64> {
        self.balance_prepared(&self.prepared(), rm, theta.cos())
    }

    fn balance_prepared(&self, pr: &Prepared, rm: f64, ct: f64) -> Option<f64> {
        let r = self.r;
        let mut a_eff = pr.a_void;
        let mut lnw = 0.0;
        let mut used = [0.0f64; 3]; // angle taken by the corners on each circle
        for eg in &pr.edges {
            let (i, j, d) = (eg.i, eg.j, eg.d);
            let ri2 = r[i] * r[i] + rm * rm + 2.0 * r[i] * rm * ct;
            let rj2 = r[j] * r[j] + rm * rm + 2.0 * r[j] * rm * ct;
            let (ri, rj) = (ri2.sqrt(), rj2.sqrt());
            if ri + rj < d {
                // The meniscus cannot span this gap: no corner here, the non-wetting phase
                // reaches the edge between the circles.
                continue;
            }
            // Centre of the meniscus circle, on the side of the third vertex, in the edge's
            // frame (along u from c_i, along n).
            let xa = (d * d + ri2 - rj2) / (2.0 * d);
            let ya = (ri2 - xa * xa).max(0.0).sqrt();
            // Angles at c_i (and c_j) from the edge to the centre and from the centre to the
            // contact point.
            // phi: the angle from the edge to the centre, psi: from the centre to the contact
            // point; beta = phi - psi by the difference formulas (no trigonometric call but
            // one atan2 per side).
            let (cpi, spi) = (xa / ri, ya / ri);
            let (cpj, spj) = ((d - xa) / rj, ya / rj);
            let cqi = ((r[i] * r[i] + ri2 - rm * rm) / (2.0 * r[i] * ri)).clamp(-1.0, 1.0);
            let cqj = ((r[j] * r[j] + rj2 - rm * rm) / (2.0 * r[j] * rj)).clamp(-1.0, 1.0);
            let (sqi, sqj) = ((1.0 - cqi * cqi).sqrt(), (1.0 - cqj * cqj).sqrt());
            let (ci, si) = (cpi * cqi + spi * sqi, spi * cqi - cpi * sqi);
            let (cj, sj) = (cpj * cqj + spj * sqj, spj * cqj - cpj * sqj);
            if si < 0.0 || sj < 0.0 {
                return None;
            }
            let (bi, bj) = (si.atan2(ci), sj.atan2(cj));
            used[i] += bi;
            used[j] += bj;
            // Contact points and meniscus centre in the edge frame (c_i at the origin).
            let pi = [r[i] * ci, r[i] * si];
            let pj = [d - r[j] * cj, r[j] * sj];
            let cm = [xa, ya];
            let gamma = angle2(sub2(pi, cm), sub2(pj, cm));
            // Quadrilateral (c_i, c_j, p_j, p_i), convex, counter-clockwise in this frame.
            let quad = 0.5 * (d * pj[1] + cross2(pj, pi));
            let corner = quad - 0.5 * r[i] * r[i] * bi - 0.5 * r[j] * r[j] * bj + eg.half_lens
                - 0.5 * rm * rm * (gamma - gamma.sin());
            a_eff -= corner;
            lnw += rm * gamma;
        }
        let mut lns = 0.0;
        for i in 0..3 {
            let free = pr.angle[i] - used[i];
            if free < 0.0 {
                return None;
            }
            lns += r[i] * free;
        }
        if !(a_eff > 0.0) {
            return None;
        }
        Some(a_eff - rm * (lnw + lns * ct))
    }

    /// The MS-P entry radius at contact angle `theta` (radians, [0, pi/2)): the meniscus radius
    /// where the balance vanishes, bracketed from the inscribed circle (the balance is positive
    /// at a small radius, and negative, or the menisci meet, at a large one) and refined by the
    /// Illinois variant of regula falsi to 1e-10 relative. The entry suction is sigma / r.
    ///
    /// # Errors
    /// When no bracket is found (a degenerate throat), naming the radii.
    pub fn msp_radius(&self, theta: f64) -> Result<f64, String> {
        let pr = self.prepared();
        let ct = theta.cos();
        let f = |rm: f64| self.balance_prepared(&pr, rm, ct).unwrap_or(-1.0);
        let scale = self.r.iter().fold(0.0f64, |a, &b| a.max(b));
        let rt = self.inscribed_radius();
        let mut lo = if rt > 0.0 { 0.4 * rt } else { 0.1 * scale };
        let mut flo = f(lo);
        let mut k = 0;
        while !(flo > 0.0) {
            lo *= 0.5;
            flo = f(lo);
            k += 1;
            if k > 60 {
                return Err(format!(
                    "throat of radii {:?}: no non-wetting area even at meniscus radius {lo:e}",
                    self.r
                ));
            }
        }
        let mut hi = lo.max(0.8 * rt);
        let mut fhi = f(hi);
        while fhi > 0.0 {
            lo = hi;
            flo = fhi;
            hi *= 1.5;
            fhi = f(hi);
            if hi > 1e3 * scale {
                return Err(format!(
                    "throat of radii {:?}: MS-P balance never changes sign",
                    self.r
                ));
            }
        }
        // Where the menisci meet (no balance), bisect until the far end is a genuine negative
        // balance: the balance is continuous where it exists, so regula falsi then converges
        // fast. If the balance stays positive up to where the menisci meet, that boundary is
        // the entry radius (the non-wetting region closes there).
        if self.balance_prepared(&pr, hi, ct).is_none() {
            let mut found = false;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                match self.balance_prepared(&pr, mid, ct) {
                    Some(v) if v <= 0.0 => {
                        hi = mid;
                        fhi = v;
                        found = true;
                        break;
                    }
                    Some(v) => {
                        lo = mid;
                        flo = v;
                    }
                    None => hi = mid,
                }
                if hi - lo <= 1e-11 * hi {
                    break;
                }
            }
            if !found {
                return Ok(0.5 * (lo + hi));
            }
        }
        let mut side = 0;
        for _ in 0..100 {
            if hi - lo <= 1e-10 * hi || flo == 0.0 {
                break;
            }
            // Regula falsi, halving the stale end's value (Illinois); bisection if the step
            // leaves the bracket (rounding).
            let mut x = (lo * fhi - hi * flo) / (fhi - flo);
            if !(x > lo && x < hi) {
                x = 0.5 * (lo + hi);
            }
            let fx = f(x);
            if fx == 0.0 {
                return Ok(x);
            }
            if fx > 0.0 {
                lo = x;
                flo = fx;
                if side == 1 {
                    fhi *= 0.5;
                }
                side = 1;
            } else {
                hi = x;
                fhi = fx;
                if side == -1 {
                    flo *= 0.5;
                }
                side = -1;
            }
        }
        Ok(0.5 * (lo + hi))
    }
}
