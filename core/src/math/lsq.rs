//! Bounded Levenberg–Marquardt least squares with analytic gradients, and the statistics of a
//! fit (standard errors from the Jacobian).

use nalgebra::{DMatrix, DVector};

/// A least-squares problem: residuals r_i(x) and their gradients.
pub trait Residuals {
    /// Number of residuals.
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Number of parameters.
    fn params(&self) -> usize;
    /// Residual `i` at `x`; its gradient written to `grad` (length [`Residuals::params`]).
    fn residual(&self, x: &[f64], i: usize, grad: &mut [f64]) -> f64;
}

/// Result of [`least_squares`].
#[derive(Debug, Clone, PartialEq)]
pub struct LsResult {
    pub x: Vec<f64>,
    /// Σ r² at `x`.
    pub ssr: f64,
    pub iterations: usize,
    pub converged: bool,
    /// Standard errors √diag(s² (JᵀJ)⁻¹), s² = SSR/(m − p); NaN where JᵀJ is singular.
    pub std_errors: Vec<f64>,
    /// The parameters' correlations from (JᵀJ)⁻¹ (empty where JᵀJ is singular).
    pub correlations: Vec<Vec<f64>>,
}

fn normal_equations(p: &dyn Residuals, x: &[f64]) -> (DMatrix<f64>, DVector<f64>, f64) {
    let n = p.params();
    let mut jtj = DMatrix::zeros(n, n);
    let mut jtr = DVector::zeros(n);
    let mut g = vec![0.0; n];
    let mut ssr = 0.0;
    for i in 0..p.len() {
        let r = p.residual(x, i, &mut g);
        ssr += r * r;
        for a in 0..n {
            jtr[a] += g[a] * r;
            for b in a..n {
                jtj[(a, b)] += g[a] * g[b];
            }
        }
    }
    for a in 0..n {
        for b in 0..a {
            jtj[(a, b)] = jtj[(b, a)];
        }
    }
    (jtj, jtr, ssr)
}

fn ssr_only(p: &dyn Residuals, x: &[f64]) -> f64 {
    let mut g = vec![0.0; p.params()];
    (0..p.len()).map(|i| p.residual(x, i, &mut g).powi(2)).sum()
}

/// Minimises Σ r_i(x)² from `x0` within the box `[lo, hi]` (steps are projected onto it).
pub fn least_squares(p: &dyn Residuals, x0: &[f64], lo: &[f64], hi: &[f64], max_iter: usize) -> LsResult {
    let n = p.params();
    // `max`/`min` rather than `clamp`: never a panic on NaN or crossed bounds from odd data.
    let clamp = |x: &mut [f64]| {
        for i in 0..n {
            let v = if x[i].is_nan() { x0[i] } else { x[i] };
            x[i] = v.max(lo[i]).min(hi[i]);
        }
    };
    let mut x = x0.to_vec();
    clamp(&mut x);
    let (mut jtj, mut jtr, mut ssr) = normal_equations(p, &x);
    if !(ssr.is_finite() && jtj.iter().all(|v| v.is_finite()) && jtr.iter().all(|v| v.is_finite())) {
        // Nothing to descend on: the start is returned as not converged, with an infinite cost.
        return LsResult {
            x,
            ssr: f64::INFINITY,
            iterations: 0,
            converged: false,
            std_errors: vec![f64::NAN; n],
            correlations: Vec::new(),
        };
    }
    let mut lambda = 1e-3;
    let mut converged = false;
    let mut overflow = false;
    let mut iterations = 0;
    for it in 0..max_iter {
        iterations = it + 1;
        let mut improved = false;
        for _ in 0..16 {
            let mut a = jtj.clone();
            for d in 0..n {
                a[(d, d)] += lambda * (jtj[(d, d)].max(1e-300)) + 1e-300;
            }
            let Some(ch) = a.cholesky() else {
                lambda *= 10.0;
                continue;
            };
            let step = ch.solve(&(-&jtr));
            let mut trial: Vec<f64> = x.iter().zip(step.iter()).map(|(a, d)| a + d).collect();
            clamp(&mut trial);
            let s = ssr_only(p, &trial);
            if s.is_finite() && s < ssr {
                let rel = (ssr - s) / ssr.max(1e-300);
                let moved = trial.iter().zip(&x).map(|(a, b)| (a - b).abs() / (b.abs() + 1e-12)).fold(0.0, f64::max);
                x = trial;
                let ne = normal_equations(p, &x);
                if !(ne.0.iter().all(|v| v.is_finite()) && ne.1.iter().all(|v| v.is_finite())) {
                    // The gradient overflowed at a finite cost: stop at this point, not converged.
                    ssr = s;
                    overflow = true;
                    break;
                }
                jtj = ne.0;
                jtr = ne.1;
                ssr = ne.2;
                lambda = (lambda / 3.0).max(1e-12);
                improved = true;
                // ftol 1e-10 on the cost, xtol 1e-9 on the parameters.
                if rel < 1e-10 || moved < 1e-9 {
                    converged = true;
                }
                break;
            }
            lambda *= 4.0;
        }
        if overflow {
            break;
        }
        if !improved {
            // No step lowers the cost: a (constrained) minimum.
            converged = true;
            break;
        }
        if converged {
            break;
        }
    }
    let dof = p.len().saturating_sub(n).max(1) as f64;
    let s2 = ssr / dof;
    let (std_errors, correlations) = match jtj.clone().try_inverse() {
        Some(inv) => {
            let se = (0..n).map(|i| (s2 * inv[(i, i)]).max(0.0).sqrt()).collect();
            let corr = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| {
                            let d = (inv[(i, i)] * inv[(j, j)]).sqrt();
                            let c = inv[(i, j)] / d;
                            if d > 0.0 && c.is_finite() { c.clamp(-1.0, 1.0) } else { 0.0 }
                        })
                        .collect()
                })
                .collect();
            (se, corr)
        }
        None => (vec![f64::NAN; n], Vec::new()),
    };
    LsResult { x, ssr, iterations, converged, std_errors, correlations }
}

/// Linear least squares `min ‖A c − y‖` (small dense problems), `None` when singular.
/// Non-finite entries give `None` (the SVD would fail on them).
pub fn linear_least_squares(a: &DMatrix<f64>, y: &DVector<f64>) -> Option<DVector<f64>> {
    if a.is_empty() || !(a.iter().all(|v| v.is_finite()) && y.iter().all(|v| v.is_finite())) {
        return None;
    }
    let svd = a.clone().svd(true, true);
    svd.solve(y, 1e-12).ok().filter(|c| c.iter().all(|v| v.is_finite()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y = a·exp(b·t) with noise-free data.
    struct Exp {
        t: Vec<f64>,
        y: Vec<f64>,
    }

    impl Residuals for Exp {
        fn len(&self) -> usize {
            self.t.len()
        }
        fn params(&self) -> usize {
            2
        }
        fn residual(&self, x: &[f64], i: usize, g: &mut [f64]) -> f64 {
            let e = (x[1] * self.t[i]).exp();
            g[0] = e;
            g[1] = x[0] * self.t[i] * e;
            x[0] * e - self.y[i]
        }
    }

    #[test]
    fn recovers_an_exponential_within_bounds() {
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let y = t.iter().map(|t| 2.0 * (-0.7 * t).exp()).collect();
        let r = least_squares(&Exp { t, y }, &[1.0, -0.1], &[0.0, -5.0], &[10.0, 5.0], 200);
        assert!(r.converged);
        assert!((r.x[0] - 2.0).abs() < 1e-8 && (r.x[1] + 0.7).abs() < 1e-8, "{:?}", r.x);
        // Bounds hold.
        let r = least_squares(&r_problem(), &[1.0, -0.1], &[0.0, -0.5], &[10.0, 5.0], 200);
        assert!(r.x[1] >= -0.5);
    }

    fn r_problem() -> Exp {
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let y = t.iter().map(|t| 2.0 * (-0.7 * t).exp()).collect();
        Exp { t, y }
    }
}
