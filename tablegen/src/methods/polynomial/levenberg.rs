//! The fit's nonlinear least squares: Levenberg–Marquardt with Moré's scaling, each step a QR
//! least-squares solve (faer), the iterate projected back onto the boundary conditions.

use super::*;

pub(super) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Least-squares solution of `a x = rhs`.
pub(super) fn lstsq(a: &Mat<f64>, rhs: &[f64]) -> Vec<f64> {
    let b = Mat::from_fn(rhs.len(), 1, |i, _| rhs[i]);
    let x = a.col_piv_qr().solve_lstsq(&b);
    (0..a.ncols()).map(|i| x[(i, 0)]).collect()
}

/// Result of the Levenberg–Marquardt iteration.
pub(super) struct Lm {
    pub(super) u: Vec<f64>,
    pub(super) res: Vec<f64>,
    pub(super) jac: Mat<f64>,
    pub(super) iterations: usize,
}

/// Levenberg–Marquardt with Marquardt's column scaling (kept at its running maximum, as MINPACK
/// does) and Nielsen's damping update; each step is a QR least-squares solve of the damped system,
/// followed by the projection back onto the boundary conditions. The scaling comes from the
/// Laplace rows only: the heavily weighted boundary rows would otherwise damp every step that
/// moves along the boundary conditions. Converged when the scaled step falls below `tolerance`
/// relative to the scaled unknowns.
pub(super) fn levenberg_marquardt(
    prob: &Problem,
    mut u: Vec<f64>,
    opts: &PolynomialOptions,
) -> Result<Lm, MethodError> {
    let (nu, rows) = (prob.nu(), prob.rows());
    let mut res = vec![0.0; rows];
    let mut jac = Mat::<f64>::zeros(rows, nu + 1);
    let mut diag = vec![1.0f64; nu];
    if prob.eval(&u, &mut res, Some(&mut jac), false) {
        for j in 0..nu {
            diag[j] = (4..rows).map(|i| jac[(i, j)].powi(2)).sum::<f64>().sqrt().max(1e-300);
        }
    }
    if !(project(prob, &mut u, &diag) && prob.eval(&u, &mut res, Some(&mut jac), false)) {
        return Err(MethodError::NoSolution(
            "the starting profile cannot be made to meet both spheres with a positive radius"
                .into(),
        ));
    }
    let mut cost = norm(&res);
    let mut lambda: f64 = 1e-3;
    let mut nu_fac: f64 = 2.0;
    let tol = opts.tolerance;
    let mut trial = vec![0.0; rows];
    for it in 1..=opts.max_iterations {
        if cost == 0.0 {
            return Ok(Lm { u, res, jac, iterations: it - 1 });
        }
        for j in 0..nu {
            let col: f64 = (4..rows).map(|i| jac[(i, j)] * jac[(i, j)]).sum::<f64>().sqrt();
            diag[j] = diag[j].max(col);
        }
        let sl = lambda.sqrt();
        let a = Mat::from_fn(rows + nu, nu, |i, j| {
            if i < rows {
                jac[(i, j)]
            } else if i - rows == j {
                sl * diag[j]
            } else {
                0.0
            }
        });
        let rhs: Vec<f64> = res.iter().map(|v| -v).chain(std::iter::repeat_n(0.0, nu)).collect();
        let step = lstsq(&a, &rhs);
        let mut ut: Vec<f64> = u.iter().zip(&step).map(|(a, b)| a + b).collect();
        // Predicted residual norm from the linear model.
        let lin: Vec<f64> = (0..rows)
            .map(|i| res[i] + (0..nu).map(|j| jac[(i, j)] * step[j]).sum::<f64>())
            .collect();
        let pred = cost * cost - norm(&lin).powi(2);
        let step_scaled = norm(&step.iter().zip(&diag).map(|(s, d)| s * d).collect::<Vec<_>>());
        // The neck position counts with the bridge's length scale, not its distance from the
        // origin (which says nothing about how well it is known).
        let u_scaled = norm(
            &u.iter()
                .enumerate()
                .map(|(j, v)| if j == prob.nc { prob.len } else { *v } * diag[j])
                .collect::<Vec<_>>(),
        );
        let ok = step.iter().all(|v| v.is_finite())
            && project(prob, &mut ut, &diag)
            && prob.eval(&ut, &mut trial, None, false);
        let cost_t = if ok { norm(&trial) } else { f64::INFINITY };
        let actual = cost * cost - cost_t * cost_t;
        let rho = if pred > 0.0 { actual / pred } else { -1.0 };
        if ok && rho > 1e-4 {
            u = ut;
            prob.eval(&u, &mut res, Some(&mut jac), false);
            cost = cost_t;
            lambda *= (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
            nu_fac = 2.0;
            if step_scaled <= tol * u_scaled {
                return Ok(Lm { u, res, jac, iterations: it });
            }
        } else {
            // A step this small that no longer reduces the residual: the minimum, to rounding.
            if ok && step_scaled <= tol * u_scaled {
                return Ok(Lm { u, res, jac, iterations: it });
            }
            lambda *= nu_fac;
            nu_fac *= 2.0;
            if lambda > 1e20 {
                return Err(MethodError::NotConverged(format!(
                    "Levenberg–Marquardt stalled after {it} iterations (residual norm {cost:.3e})"
                )));
            }
        }
    }
    Err(MethodError::NotConverged(format!(
        "{} iterations without convergence (residual norm {cost:.3e})",
        opts.max_iterations
    )))
}
