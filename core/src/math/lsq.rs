//! Least squares: the one bounded Levenberg–Marquardt iteration of Poise
//! ([`levenberg_marquardt`], a Cholesky or truncated-SVD step, an honest stop: converged,
//! stalled, out of iterations), the curve-fit front end [`least_squares`] with the statistics of
//! a fit (standard errors from the Jacobian), and small linear least squares.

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
    /// At a minimum ([`Stop::Converged`]); not when it stalled, ran out of iterations or met a
    /// non-finite number.
    pub converged: bool,
    pub stop: Stop,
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

/// A [`Residuals`] problem as the iteration sees it: the normal equations, accumulated residual
/// by residual (no Jacobian stored, however long the record).
struct Normal<'a>(&'a dyn Residuals);

impl System for Normal<'_> {
    fn cols(&self) -> usize {
        self.0.params()
    }

    fn cost(&self, x: &[f64]) -> Option<f64> {
        Some(ssr_only(self.0, x))
    }

    fn linearise(&self, x: &[f64]) -> Option<Linearisation> {
        let (jtj, jtr, ssr) = normal_equations(self.0, x);
        Some(Linearisation { ssr, jtj, jtr, jacobian: None })
    }
}

/// Minimises Σ r_i(x)² from `x0` within the box `[lo, hi]` (steps are projected onto it), by
/// [`levenberg_marquardt`] with its default schedule; with the fit's statistics.
pub fn least_squares(p: &dyn Residuals, x0: &[f64], lo: &[f64], hi: &[f64], max_iter: usize) -> LsResult {
    let n = p.params();
    let out = levenberg_marquardt(&Normal(p), x0, Some((lo, hi)), &LmOptions { max_iter, ..LmOptions::default() });
    let converged = out.converged();
    let dof = p.len().saturating_sub(n).max(1) as f64;
    let s2 = out.ssr / dof;
    let (std_errors, correlations) = match out.at.as_ref().and_then(|l| l.jtj.clone().try_inverse()) {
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
    LsResult { x: out.x, ssr: out.ssr, iterations: out.iterations, converged, stop: out.stop, std_errors, correlations }
}

/// A linearisation at a point: Σ r², JᵀJ and Jᵀr (all a Cholesky step needs, without storing J
/// for a long record), and J with r where a step rule needs them (the truncated SVD).
#[derive(Debug, Clone, PartialEq)]
pub struct Linearisation {
    pub ssr: f64,
    pub jtj: DMatrix<f64>,
    pub jtr: DVector<f64>,
    pub jacobian: Option<(DMatrix<f64>, DVector<f64>)>,
}

impl Linearisation {
    /// From the Jacobian `j` and residuals `r` (kept, for the truncated SVD).
    pub fn from_jacobian(j: DMatrix<f64>, r: DVector<f64>) -> Linearisation {
        Linearisation {
            ssr: r.norm_squared(),
            jtj: j.transpose() * &j,
            jtr: j.transpose() * &r,
            jacobian: Some((j, r)),
        }
    }

    fn is_finite(&self) -> bool {
        self.ssr.is_finite() && self.jtj.iter().all(|v| v.is_finite()) && self.jtr.iter().all(|v| v.is_finite())
    }
}

/// A least-squares problem as the one iteration sees it.
pub trait System {
    /// Number of unknowns.
    fn cols(&self) -> usize;
    /// Σ r² at `x`; `None` where the problem cannot be evaluated there (a trial is refused).
    fn cost(&self, x: &[f64]) -> Option<f64>;
    /// The linearisation at `x`; `None` where it cannot be evaluated.
    fn linearise(&self, x: &[f64]) -> Option<Linearisation>;
    /// The caller's own success test at `x`, checked before every step (every equation met to
    /// its tolerance, say); none by default.
    fn done(&self, _x: &[f64]) -> bool {
        false
    }
}

/// How a damped step is taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepRule {
    /// (JᵀJ + λ·(diag JᵀJ + `floor`)) δ = −Jᵀr, by Cholesky (a failed factorisation raises λ
    /// tenfold).
    Cholesky { floor: f64 },
    /// The truncated SVD of J: directions with σ ≤ `rank_tol`·σ_max are not moved (what the data
    /// do not see stays where it started); δ = −Σ σ/(σ² + λ σ_max²) (uᵀr) v.
    TruncatedSvd { rank_tol: f64 },
}

/// Why the iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The cost stopped falling (relative change below `ftol`, or a step below `xtol`), or no
    /// step lowers it and the undamped model predicts no worthwhile decrease: a minimum.
    Converged,
    /// The caller's own test ([`System::done`]) holds.
    Done,
    /// No damped step lowers the cost although the model predicts it could fall further: the
    /// problem is ill-conditioned or not smooth there. Not a minimum.
    Stalled,
    /// The iteration budget ran out while the cost was still falling.
    MaxIterations,
    /// The cost or its derivatives are not finite (at the start, or after a step).
    NonFinite,
    /// The damped normal equations could not be factorised at any damping tried: no step was
    /// taken from this point, which is therefore not known to be a minimum.
    Singular,
}

/// The damping schedule and the stop rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmOptions {
    pub max_iter: usize,
    pub step: StepRule,
    /// Trial steps per iteration, each with λ raised by `lambda_up`.
    pub tries: usize,
    pub lambda0: f64,
    /// λ after an accepted step: λ·`lambda_down`, at least `lambda_min`.
    pub lambda_down: f64,
    pub lambda_min: f64,
    pub lambda_up: f64,
    /// Converged when the cost falls by less than this relative amount in a step.
    pub ftol: f64,
    /// Converged when no unknown moves by more than this relative amount in a step.
    pub xtol: f64,
}

impl Default for LmOptions {
    fn default() -> Self {
        LmOptions {
            max_iter: 100,
            step: StepRule::Cholesky { floor: 0.0 },
            tries: 16,
            lambda0: 1e-3,
            lambda_down: 1.0 / 3.0,
            lambda_min: 1e-12,
            lambda_up: 4.0,
            ftol: 1e-10,
            xtol: 1e-9,
        }
    }
}

/// What [`levenberg_marquardt`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct LmOutcome {
    pub x: Vec<f64>,
    /// Σ r² at `x`.
    pub ssr: f64,
    pub iterations: usize,
    pub stop: Stop,
    /// The linearisation at `x` (for standard errors), where finite.
    pub at: Option<Linearisation>,
}

impl LmOutcome {
    /// At a minimum, or the caller's test met.
    pub fn converged(&self) -> bool {
        matches!(self.stop, Stop::Converged | Stop::Done)
    }
}

/// The damped step for λ, or `None` where the factorisation fails.
fn damped_step(step: StepRule, lin: &Linearisation, lambda: f64) -> Option<DVector<f64>> {
    match step {
        StepRule::Cholesky { floor } => {
            let mut a = lin.jtj.clone();
            for d in 0..a.nrows() {
                a[(d, d)] += lambda * (lin.jtj[(d, d)].max(1e-300) + floor) + 1e-300;
            }
            a.cholesky().map(|ch| ch.solve(&(-&lin.jtr)))
        }
        StepRule::TruncatedSvd { rank_tol } => {
            let (j, r) = lin.jacobian.as_ref()?;
            let svd = j.clone().svd(true, true);
            let top = svd.singular_values.iter().fold(0.0f64, |a, b| a.max(*b));
            let (u, vt) = (svd.u.as_ref()?, svd.v_t.as_ref()?);
            let g = u.transpose() * r;
            let mut step = DVector::zeros(j.ncols());
            for (k, s) in svd.singular_values.iter().enumerate() {
                if *s > rank_tol * top {
                    step -= vt.row(k).transpose() * (s / (s * s + lambda * top * top) * g[k]);
                }
            }
            Some(step)
        }
    }
}

/// Levenberg–Marquardt on `sys` from `x0`, steps projected onto the box `bounds` where given:
/// the one damped least-squares iteration of Poise (band fits, the design-equation solver,
/// identification), with a stop that says honestly whether it converged or stalled.
pub fn levenberg_marquardt(
    sys: &dyn System,
    x0: &[f64],
    bounds: Option<(&[f64], &[f64])>,
    opts: &LmOptions,
) -> LmOutcome {
    let n = sys.cols();
    // `max`/`min` rather than `clamp`: never a panic on NaN or crossed bounds from odd data.
    let project = |x: &mut [f64]| {
        if let Some((lo, hi)) = bounds {
            for i in 0..n {
                let v = if x[i].is_nan() { x0[i] } else { x[i] };
                x[i] = v.max(lo[i]).min(hi[i]);
            }
        }
    };
    let mut x = x0.to_vec();
    project(&mut x);
    let mut lin = match sys.linearise(&x) {
        Some(l) if l.is_finite() => l,
        _ => return LmOutcome { x, ssr: f64::INFINITY, iterations: 0, stop: Stop::NonFinite, at: None },
    };
    let done = |x: Vec<f64>, lin: Linearisation, iterations: usize, stop: Stop| LmOutcome {
        x,
        ssr: lin.ssr,
        iterations,
        stop,
        at: lin.is_finite().then_some(lin),
    };
    let mut lambda = opts.lambda0;
    let mut trial = vec![0.0; n];
    for it in 0..opts.max_iter {
        if sys.done(&x) {
            return done(x, lin, it, Stop::Done);
        }
        let mut accepted = None;
        let mut factorised = false;
        for _ in 0..opts.tries {
            let Some(step) = damped_step(opts.step, &lin, lambda) else {
                lambda *= 10.0;
                continue;
            };
            factorised = true;
            for d in 0..n {
                trial[d] = x[d] + step[d];
            }
            project(&mut trial);
            match sys.cost(&trial) {
                Some(st) if st.is_finite() && st < lin.ssr => {
                    accepted = Some(st);
                    break;
                }
                _ => lambda *= opts.lambda_up,
            }
        }
        let Some(st) = accepted else {
            // No damped step lowers the cost. A minimum when even the undamped model predicts no
            // worthwhile decrease (within the box); else a stall; and nothing is known where no
            // damping could be factorised.
            let worth = opts.ftol.max(1e-12) * lin.ssr + 1e-300;
            let stop = if !factorised {
                Stop::Singular
            } else {
                match predicted_decrease(opts.step, &lin, &x, &project) {
                    Some(d) if d <= worth => Stop::Converged,
                    _ => Stop::Stalled,
                }
            };
            return done(x, lin, it + 1, stop);
        };
        let rel = (lin.ssr - st) / lin.ssr.max(1e-300);
        let moved = trial.iter().zip(&x).map(|(a, b)| (a - b).abs() / (b.abs() + 1e-12)).fold(0.0, f64::max);
        x.copy_from_slice(&trial);
        lin = match sys.linearise(&x) {
            Some(l) if l.is_finite() => l,
            // The derivatives overflowed at a finite cost: stop at this point, not converged.
            _ => {
                return LmOutcome { x, ssr: st, iterations: it + 1, stop: Stop::NonFinite, at: None };
            }
        };
        lambda = (lambda * opts.lambda_down).max(opts.lambda_min);
        if rel < opts.ftol || moved < opts.xtol {
            return done(x, lin, it + 1, Stop::Converged);
        }
    }
    let stop = if sys.done(&x) { Stop::Done } else { Stop::MaxIterations };
    done(x, lin, opts.max_iter, stop)
}

/// ‖r‖² − ‖r + J δ‖² = −(2 δᵀJᵀr + δᵀJᵀJ δ) for the (nearly) undamped step δ, projected onto
/// the box; `None` where the nearly undamped system cannot be factorised (then no decrease is
/// known, and the point is not called a minimum).
fn predicted_decrease(step: StepRule, lin: &Linearisation, x: &[f64], project: &dyn Fn(&mut [f64])) -> Option<f64> {
    let d = damped_step(step, lin, 1e-12)?;
    let mut moved: Vec<f64> = x.iter().zip(d.iter()).map(|(a, b)| a + b).collect();
    project(&mut moved);
    let d = DVector::from_iterator(x.len(), moved.iter().zip(x).map(|(a, b)| a - b));
    let decrease = -(2.0 * d.dot(&lin.jtr) + d.dot(&(&lin.jtj * &d)));
    decrease.is_finite().then_some(decrease.max(0.0))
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

    /// r = x − 2 with its gradient reported with the wrong sign: the model promises a decrease
    /// that no step delivers.
    struct Wrong;

    impl System for Wrong {
        fn cols(&self) -> usize {
            1
        }
        fn cost(&self, x: &[f64]) -> Option<f64> {
            Some((x[0] - 2.0).powi(2))
        }
        fn linearise(&self, x: &[f64]) -> Option<Linearisation> {
            let j = DMatrix::from_element(1, 1, -1.0);
            Some(Linearisation::from_jacobian(j, DVector::from_element(1, x[0] - 2.0)))
        }
    }

    /// The stop says what happened: a minimum is converged, a step nobody can take is a stall.
    #[test]
    fn the_stop_is_honest() {
        let opts = LmOptions::default();
        let stalled = levenberg_marquardt(&Wrong, &[0.0], None, &opts);
        assert_eq!(stalled.stop, Stop::Stalled);
        assert!(!stalled.converged());
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let y = t.iter().map(|t| 2.0 * (-0.7 * t).exp()).collect();
        // Started at the answer: no step lowers the cost, and none could.
        let at = least_squares(&Exp { t, y }, &[2.0, -0.7], &[0.0, -5.0], &[10.0, 5.0], 200);
        assert!(at.converged, "{:?}", at.stop);
        // Out of iterations while still falling.
        let few = least_squares(&r_problem(), &[1.0, 3.0], &[0.0, -5.0], &[10.0, 5.0], 1);
        assert_eq!(few.stop, Stop::MaxIterations);
        assert!(!few.converged);
    }

    /// A system whose normal matrix is indefinite (a caller's hand-made JᵀJ gone wrong): no
    /// damping tried makes it factorisable, so no step is taken.
    struct Indefinite;

    impl System for Indefinite {
        fn cols(&self) -> usize {
            2
        }
        fn cost(&self, x: &[f64]) -> Option<f64> {
            Some(x[0] * x[0] + x[1] * x[1] + 1.0)
        }
        fn linearise(&self, x: &[f64]) -> Option<Linearisation> {
            Some(Linearisation {
                ssr: self.cost(x)?,
                jtj: DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1e300]),
                jtr: DVector::from_column_slice(&[x[0], x[1]]),
                jacobian: None,
            })
        }
    }

    /// Issue 38 §3: a failed factorisation is not reported as converged.
    #[test]
    fn a_factorisation_that_fails_is_not_converged() {
        let out = levenberg_marquardt(&Indefinite, &[1.0, 1.0], None, &LmOptions::default());
        assert_eq!(out.stop, Stop::Singular);
        assert!(!out.converged());
    }

    fn r_problem() -> Exp {
        let t: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let y = t.iter().map(|t| 2.0 * (-0.7 * t).exp()).collect();
        Exp { t, y }
    }
}
