//! Gauss–Legendre quadrature with a-priori error control from the integrand's complex singularities.
//!
//! The profile integrands are analytic on the integration interval; their only singularities are
//! known branch points in the complex plane. For an N-point Gauss–Legendre rule on an interval whose
//! Bernstein ellipse through the nearest singularity has parameter rho, the error decays like
//! rho^(-2N). So the rule size and the panels are chosen before any evaluation, and the bound is
//! reported with the result: no adaptive re-evaluation in the hot path.

use std::sync::OnceLock;

/// A complex number, just what the singularity bookkeeping needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// `re + i im`.
    pub const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }
    fn mul(self, o: Self) -> Self {
        Self::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
    fn abs(self) -> f64 {
        (self.re * self.re + self.im * self.im).sqrt()
    }
    fn sqrt(self) -> Self {
        let m = self.abs();
        let re = ((m + self.re) / 2.0).max(0.0).sqrt();
        let im = ((m - self.re) / 2.0).max(0.0).sqrt();
        Self::new(re, if self.im < 0.0 { -im } else { im })
    }
}

/// Rule sizes available; the smallest that meets the bound is used on each panel.
const SIZES: [usize; 7] = [6, 8, 12, 16, 24, 32, 48];

struct Rule {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

fn rules() -> &'static [Rule] {
    static RULES: OnceLock<Vec<Rule>> = OnceLock::new();
    RULES.get_or_init(|| {
        SIZES
            .iter()
            .map(|&n| {
                let (nodes, weights) = gauss_legendre(n);
                Rule { nodes, weights }
            })
            .collect()
    })
}

/// Nodes (ascending) and weights of the n-point Gauss–Legendre rule on [-1, 1], by Newton on
/// P_n: the one rule of the workspace (the solver's panels and the polynomial method's volume).
///
/// ```
/// let (x, w) = tablegen::quadrature::gauss_legendre(5);
/// // Exact for x^8 (degree <= 2n - 1): the integral over [-1, 1] is 2/9.
/// let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(8)).sum();
/// assert!((q - 2.0 / 9.0).abs() < 1e-15);
/// ```
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    for i in 0..n.div_ceil(2) {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        nodes[i] = -x;
        nodes[n - 1 - i] = x;
        weights[i] = w;
        weights[n - 1 - i] = w;
    }
    (nodes, weights)
}

/// How a quadrature went: the panels, nodes and the a-priori relative error bound.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QuadratureReport {
    /// Number of panels the interval was split into.
    pub panels: usize,
    /// Integrand evaluations.
    pub nodes: usize,
    /// Largest rho^(-2N) over the panels (the a-priori relative error bound).
    pub error_bound: f64,
}

/// The quadrature could not meet its bound (a singularity on or too near the interval).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadratureError {
    /// Distance of the nearest singularity to the interval, when one is that close.
    pub distance: f64,
}

/// Bernstein-ellipse parameter of the point `s` for the interval [a, b] (>= 1; 1 on the interval).
fn bernstein_rho(a: f64, b: f64, s: Complex) -> f64 {
    let half = 0.5 * (b - a);
    let z = Complex::new((s.re - 0.5 * (a + b)) / half, s.im / half);
    let w = z.mul(z);
    let w = Complex::new(w.re - 1.0, w.im).sqrt();
    let p = Complex::new(z.re + w.re, z.im + w.im).abs();
    let m = Complex::new(z.re - w.re, z.im - w.im).abs();
    p.max(m)
}

/// Integrates the K-vector function `f` over [a, b] to relative accuracy `eps` (a-priori bound),
/// given the integrand's singular points `sings` (complex, outside the interval).
///
/// # Errors
/// When a singularity lies on the interval or so close that more than `max_depth` bisections would
/// be needed.
pub fn integrate<const K: usize>(
    a: f64,
    b: f64,
    sings: &[Complex],
    eps: f64,
    f: impl Fn(f64) -> [f64; K],
) -> Result<([f64; K], QuadratureReport), QuadratureError> {
    let mut acc = [0.0; K];
    let mut rep = QuadratureReport::default();
    // Explicit stack: (a, b, depth).
    let mut stack: [(f64, f64, u32); 64] = [(0.0, 0.0, 0); 64];
    let mut top = 1;
    stack[0] = (a, b, 0);
    let target = eps.ln();
    while top > 0 {
        top -= 1;
        let (lo, hi, depth) = stack[top];
        let rho = sings.iter().map(|&s| bernstein_rho(lo, hi, s)).fold(f64::INFINITY, f64::min);
        let ln_rho = rho.ln();
        // Smallest rule with -2 N ln(rho) <= ln(eps); an empty singularity list takes the smallest.
        let pick = SIZES.iter().position(|&n| -2.0 * n as f64 * ln_rho <= target);
        match pick {
            Some(k) => {
                let rule = &rules()[k];
                let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
                for (x, w) in rule.nodes.iter().zip(&rule.weights) {
                    let v = f(mid + half * x);
                    for j in 0..K {
                        acc[j] += w * half * v[j];
                    }
                }
                rep.panels += 1;
                rep.nodes += rule.nodes.len();
                let bound = (-2.0 * SIZES[k] as f64 * ln_rho).exp();
                rep.error_bound = rep.error_bound.max(bound);
            }
            None => {
                if depth >= 48 || top + 2 > stack.len() || !(hi - lo > 1e-300) {
                    let d = sings
                        .iter()
                        .map(|s| {
                            let dx = (s.re.clamp(lo, hi) - s.re).abs();
                            dx.hypot(s.im)
                        })
                        .fold(f64::INFINITY, f64::min);
                    return Err(QuadratureError { distance: d });
                }
                let m = 0.5 * (lo + hi);
                stack[top] = (m, hi, depth + 1);
                stack[top + 1] = (lo, m, depth + 1);
                top += 2;
            }
        }
    }
    Ok((acc, rep))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_integrate_polynomials_exactly() {
        for (k, &n) in SIZES.iter().enumerate() {
            let r = &rules()[k];
            let deg = 2 * n - 1;
            let s: f64 =
                r.nodes.iter().zip(&r.weights).map(|(x, w)| w * x.powi(deg as i32 - 1)).sum();
            // Integral of x^(2n-2) over [-1, 1].
            let exact = 2.0 / (deg as f64);
            assert!((s - exact).abs() < 1e-14, "n={n}: {s} vs {exact}");
        }
    }

    #[test]
    fn near_singularity_is_resolved_and_bound_holds() {
        // 1/sqrt(x^2 + e^2) on [-1, 1] has branch points at +-i e; exact 2 asinh(1/e).
        for e in [1.0, 1e-2, 1e-5, 1e-9] {
            let sings = [Complex::new(0.0, e), Complex::new(0.0, -e)];
            let (v, rep) =
                integrate(-1.0, 1.0, &sings, 1e-15, |x| [1.0 / (x * x + e * e).sqrt()]).unwrap();
            let exact = 2.0 * (1.0 / e).asinh();
            assert!(((v[0] - exact) / exact).abs() < 1e-13, "e={e}: {} {exact} {rep:?}", v[0]);
        }
    }

    #[test]
    fn singularity_on_the_interval_is_an_error() {
        let sings = [Complex::new(0.3, 0.0)];
        let r = integrate(-1.0, 1.0, &sings, 1e-15, |x| [1.0 / (x - 0.3).abs().sqrt()]);
        assert!(r.is_err());
    }
}
