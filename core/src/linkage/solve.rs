//! Solving the design equations for the unknowns the engineer names, with a diagnosis
//! (rank, dependent, free and inconsistent) and the double check (equation residuals and the
//! independent energy check).

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result};
use crate::linkage::energy::EnergyReport;
use crate::linkage::model::Design;
use crate::linkage::param::{Dimension, Param};
use crate::linkage::stiffness::DesignEquations;
use crate::math::poly::NumPoly;
use crate::math::rng::Rng;

/// Options of [`solve`].
#[derive(Debug, Clone)]
pub struct SolveOptions {
    /// Incremented once per starting point tried, so a UI can poll the progress of a solve
    /// running on another thread.
    pub progress: Option<std::sync::Arc<std::sync::atomic::AtomicUsize>>,
    /// Starting values for some unknowns (the design's current values are used otherwise).
    pub guess: Vec<(Param, f64)>,
    /// Most starting points tried by the nonlinear solver.
    pub max_starts: usize,
    /// Most Levenberg–Marquardt iterations per start.
    pub max_iterations: usize,
    /// An equation counts as met when |residual| ≤ tol · (Σ|its terms|).
    pub residual_rel_tol: f64,
    /// Poses of the energy check.
    pub energy_poses: usize,
}

impl SolveOptions {
    fn tick(&self) {
        if let Some(p) = &self.progress {
            p.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
    }
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            progress: None,
            guess: Vec::new(),
            max_starts: 40,
            max_iterations: 200,
            residual_rel_tol: 1e-9,
            energy_poses: crate::linkage::energy::DEFAULT_POSES,
        }
    }
}

/// Outcome of a solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolveStatus {
    /// Unique (locally) solution, every equation met and the energy check passed.
    Solved,
    /// Equations met, but some unknowns are left free (fewer independent equations than unknowns).
    Underdetermined,
    /// Some equations cannot be met together with the others.
    Inconsistent,
    /// The solver found no solution from any starting point.
    NotConverged,
    /// Equations met, yet the independent energy check disagrees (a defect to report).
    Unverified,
}

impl SolveStatus {
    pub fn as_str(self) -> &'static str {
        match self {
            SolveStatus::Solved => "solved",
            SolveStatus::Underdetermined => "underdetermined",
            SolveStatus::Inconsistent => "inconsistent",
            SolveStatus::NotConverged => "not_converged",
            SolveStatus::Unverified => "unverified",
        }
    }
}

/// How the answer was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolveMethod {
    /// The system was linear in the unknowns: exact elimination.
    Linear,
    /// Levenberg–Marquardt with the exact polynomial Jacobian, multi-start.
    LevenbergMarquardt,
    /// No equation involved the unknowns.
    None,
}

/// The full answer of a solve, including its verification.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveReport {
    pub status: SolveStatus,
    pub method: SolveMethod,
    pub unknowns: Vec<Param>,
    /// Values of the unknowns (the best attempt when not solved).
    pub solution: Vec<(Param, f64)>,
    /// The design with the solution substituted (when status is not solved, callers should keep
    /// their own design: this one is only the best attempt).
    pub design: Design,
    /// Largest |residual| over all design equations at `design` (N·m).
    pub max_residual: f64,
    /// Largest |residual| / Σ|terms| over the equations.
    pub max_relative_residual: f64,
    /// The independent energy check at `design`.
    pub energy: EnergyReport,
    /// Number of independent equations.
    pub rank: usize,
    /// Equations that still involve the unknowns after substitution.
    pub equations: usize,
    /// All design equations of the model.
    pub total_equations: usize,
    /// Equations that vanish identically once the known values are substituted.
    pub dropped: Vec<String>,
    /// Equations implied by earlier ones (consistent, redundant).
    pub dependent: Vec<String>,
    /// Unknowns left free by the equations.
    pub free: Vec<Param>,
    /// Equations that cannot be met together with the others.
    pub inconsistent: Vec<String>,
    /// Valid answers the engineer should look at (negative stiffness, mass or length).
    pub warnings: Vec<String>,
    /// Starting points tried.
    pub starts: usize,
    /// Solver iterations in total.
    pub iterations: usize,
}

impl SolveReport {
    pub fn is_solved(&self) -> bool {
        self.status == SolveStatus::Solved
    }

    /// The diagnosis in words, one line per finding (the solver's own; with the verdict on what
    /// was found, as every tool says it: [`crate::balanced::diagnosis`]).
    pub fn diagnosis(&self) -> Vec<String> {
        use crate::units::Unit;
        let names = |v: &[String]| v.join(", ");
        let n = self.unknowns.len();
        use crate::units::count;
        let (unknowns, equations) =
            (count(n, "unknown", "unknowns"), count(self.rank, "independent equation", "independent equations"));
        let mut out = Vec::new();
        out.push(match self.status {
            SolveStatus::Solved => format!(
                "solved: {unknowns} from {equations}; largest residual {}, energy spread {} over {} poses",
                Unit::Torque.residual(self.max_residual),
                Unit::Energy.residual(self.energy.energy_spread),
                self.energy.poses
            ),
            SolveStatus::Underdetermined => format!(
                "underdetermined: {equations} for {unknowns}, so a family of designs balances{}; \
                 unknowns left free: {}. Mark {} of them known (give each a value) to pick one",
                if self.energy.balanced { " (the values shown are one of them)" } else { "" },
                self.free.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(", "),
                match self.free.len() {
                    0 | 1 => "one".to_string(),
                    2 => "two".to_string(),
                    3 => "three".to_string(),
                    n => n.to_string(),
                }
            ),
            SolveStatus::Inconsistent => format!(
                "inconsistent: equations {} cannot be met together with the others for these unknowns (free another parameter or change the known values)",
                names(&self.inconsistent)
            ),
            SolveStatus::NotConverged => format!(
                "not converged: no solution found from {} starting points (largest relative residual {}); a starting guess near an expected answer may help",
                self.starts,
                crate::units::Unit::Plain.residual(self.max_relative_residual)
            ),
            SolveStatus::Unverified => format!(
                "unverified: the equations are met (residual {}) but the energy check reports a spread of {} (scale {})",
                crate::units::Unit::Torque.residual(self.max_residual),
                crate::units::Unit::Energy.residual(self.energy.energy_spread),
                crate::units::Unit::Energy.show(self.energy.energy_scale)
            ),
        });
        if !self.dropped.is_empty() {
            out.push(format!(
                "{} {} identically with the known values: {} whatever the unknowns are, so {} no condition on them",
                names(&self.dropped),
                if self.dropped.len() == 1 { "vanishes" } else { "vanish" },
                if self.dropped.len() == 1 { "it holds" } else { "they hold" },
                if self.dropped.len() == 1 { "it puts" } else { "they put" },
            ));
        }
        if !self.dependent.is_empty() {
            out.push(format!("dependent on earlier equations: {}", names(&self.dependent)));
        }
        for w in &self.warnings {
            out.push(format!("warning: {w}"));
        }
        out
    }
}

/// Typical magnitudes of the parameter kinds, taken from the known values, for starting points.
pub(crate) struct Scales {
    length_m: f64,
    mass_kg: f64,
    stiffness_n_per_m: f64,
}

impl Scales {
    pub(crate) fn of(design: &Design, unknown: &[Option<usize>]) -> Scales {
        let mut sums = [(0.0, 0usize); 4];
        for (i, (p, v)) in design.named_values().into_iter().enumerate() {
            if unknown[i].is_some() || v == 0.0 {
                continue;
            }
            let slot = match p.dimension() {
                Dimension::Length => 0,
                Dimension::Mass => 1,
                Dimension::Stiffness => 2,
                Dimension::Acceleration => 3,
            };
            sums[slot].0 += v.abs();
            sums[slot].1 += 1;
        }
        let mean = |s: (f64, usize), fallback: f64| if s.1 > 0 { s.0 / s.1 as f64 } else { fallback };
        let length_m = mean(sums[0], 0.3);
        let mass_kg = mean(sums[1], 1.0);
        let g = mean(sums[3], crate::linkage::param::STANDARD_GRAVITY);
        let stiffness_n_per_m = mean(sums[2], mass_kg * g / length_m);
        Scales { length_m, mass_kg, stiffness_n_per_m }
    }

    pub(crate) fn of_param(&self, p: Param) -> f64 {
        match p.dimension() {
            Dimension::Length => self.length_m,
            Dimension::Mass => self.mass_kg,
            Dimension::Stiffness => self.stiffness_n_per_m,
            Dimension::Acceleration => crate::linkage::param::STANDARD_GRAVITY,
        }
    }
}

/// The system after substitution of the known values.
struct System<'a> {
    polys: Vec<NumPoly>,
    /// Index of each active equation in the full list.
    index: Vec<usize>,
    eqs: &'a DesignEquations,
    n: usize,
}

impl System<'_> {
    fn name(&self, row: usize) -> String {
        self.eqs.equations()[self.index[row]].name()
    }

    /// Residuals, their scales and the Jacobian of the rows `rows` at x.
    fn eval(&self, rows: &[usize], x: &[f64], f: &mut DVector<f64>, scale: &mut [f64], jac: &mut DMatrix<f64>) {
        let mut grad = vec![0.0; self.n];
        for (r, &row) in rows.iter().enumerate() {
            f[r] = self.polys[row].eval_grad(x, &mut grad);
            scale[r] = self.polys[row].eval_with_scale(x).1;
            for c in 0..self.n {
                jac[(r, c)] = grad[c];
            }
        }
    }

    /// Whether every row is met at x; also returns the largest relative residual.
    fn met(&self, rows: &[usize], x: &[f64], tol: f64) -> (bool, f64) {
        let vals: Vec<(f64, f64)> = rows.iter().map(|&r| self.polys[r].eval_with_scale(x)).collect();
        let floor = 1e-13 * vals.iter().map(|v| v.1).fold(0.0, f64::max) + 1e-300;
        let mut ok = true;
        let mut worst = 0.0f64;
        for (v, s) in vals {
            let rel = v.abs() / (s + floor);
            worst = worst.max(rel);
            // NaN counts as not met.
            if v.abs() > tol * s + floor || v.is_nan() {
                ok = false;
            }
        }
        (ok, worst)
    }

    fn jacobian(&self, rows: &[usize], x: &[f64]) -> DMatrix<f64> {
        let m = rows.len();
        let mut f = DVector::zeros(m);
        let mut s = vec![0.0; m];
        let mut j = DMatrix::zeros(m, self.n);
        self.eval(rows, x, &mut f, &mut s, &mut j);
        j
    }

    /// A few Newton steps through the pseudo-inverse, each kept only if it lowers the largest
    /// relative residual: takes a converged answer to full double precision.
    fn polish(&self, rows: &[usize], x: &mut [f64]) {
        let m = rows.len();
        let mut f = DVector::zeros(m);
        let mut s = vec![0.0; m];
        let mut j = DMatrix::zeros(m, self.n);
        let mut worst = self.met(rows, x, 0.0).1;
        for _ in 0..3 {
            self.eval(rows, x, &mut f, &mut s, &mut j);
            let Ok(delta) = j.clone().svd(true, true).solve(&(-&f), 1e-13) else { return };
            let trial: Vec<f64> = x.iter().zip(delta.iter()).map(|(a, d)| a + d).collect();
            let w = self.met(rows, &trial, 0.0).1;
            if w >= worst || w.is_nan() {
                return;
            }
            x.copy_from_slice(&trial);
            worst = w;
        }
    }

    /// Levenberg–Marquardt ([`crate::math::lsq::levenberg_marquardt`]) on `rows` from `x`, done
    /// when every row is met; where it converges or stalls short of that, one Gauss–Newton step
    /// through the pseudo-inverse. Returns (every row met, iterations).
    fn levenberg_marquardt(&self, rows: &[usize], x: &mut [f64], max_iter: usize, tol: f64) -> (bool, usize) {
        use crate::math::lsq::{self, LmOptions, StepRule, Stop};
        let rows_sys = Rows { sys: self, rows, tol, last: Default::default() };
        let opts = LmOptions {
            max_iter,
            step: StepRule::Cholesky { floor: 1e-12 },
            tries: 12,
            lambda0: 1e-3,
            lambda_down: 1.0 / 3.0,
            lambda_min: 1e-15,
            lambda_up: 4.0,
            // Done is the rows met (below), not the cost levelling off.
            ftol: 0.0,
            xtol: 0.0,
        };
        let out = lsq::levenberg_marquardt(&rows_sys, x, None, &opts);
        x.copy_from_slice(&out.x);
        match out.stop {
            Stop::Done => (true, out.iterations),
            Stop::Converged | Stop::Stalled => {
                // No descent: try a Gauss–Newton step through the pseudo-inverse before giving up.
                if let Some((j, f)) = out.at.as_ref().and_then(|l| l.jacobian.as_ref())
                    && let Ok(delta) = j.clone().svd(true, true).solve(&(-f), 1e-14)
                {
                    let trial: Vec<f64> = x.iter().zip(delta.iter()).map(|(a, d)| a + d).collect();
                    if self.met(rows, &trial, tol).0 {
                        x.copy_from_slice(&trial);
                        return (true, out.iterations);
                    }
                }
                (self.met(rows, x, tol).0, out.iterations)
            }
            Stop::MaxIterations | Stop::NonFinite | Stop::Singular => (self.met(rows, x, tol).0, out.iterations),
        }
    }
}

/// Rows of the system as a least-squares problem, done when every row is met to a hundredth of
/// the tolerance. A trial's evaluation gives its Jacobian too: kept, so the accepted step's
/// linearisation costs nothing more.
struct Rows<'a, 'b> {
    sys: &'a System<'b>,
    rows: &'a [usize],
    tol: f64,
    last: std::cell::RefCell<Option<Evaluated>>,
}

/// A point with its residuals and Jacobian.
type Evaluated = (Vec<f64>, DVector<f64>, DMatrix<f64>);

impl Rows<'_, '_> {
    /// The residuals and Jacobian at `x`.
    fn evaluate(&self, x: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let m = self.rows.len();
        let (mut f, mut s, mut j) = (DVector::zeros(m), vec![0.0; m], DMatrix::zeros(m, self.sys.n));
        self.sys.eval(self.rows, x, &mut f, &mut s, &mut j);
        (f, j)
    }
}

impl crate::math::lsq::System for Rows<'_, '_> {
    fn cols(&self) -> usize {
        self.sys.n
    }

    fn cost(&self, x: &[f64]) -> Option<f64> {
        let (f, j) = self.evaluate(x);
        let ssr = f.norm_squared();
        *self.last.borrow_mut() = Some((x.to_vec(), f, j));
        Some(ssr)
    }

    fn linearise(&self, x: &[f64]) -> Option<crate::math::lsq::Linearisation> {
        let (f, j) = match self.last.borrow_mut().take() {
            Some((at, f, j)) if at == x => (f, j),
            _ => self.evaluate(x),
        };
        Some(crate::math::lsq::Linearisation::from_jacobian(j, f))
    }

    fn done(&self, x: &[f64]) -> bool {
        self.sys.met(self.rows, x, self.tol * 1e-2).0
    }
}

/// Greedy selection of linearly independent vectors in the given order (modified Gram–Schmidt
/// with reorthogonalisation on normalised vectors). Returns `true` for each accepted vector.
fn greedy_independent(vectors: &[Vec<f64>], tol: f64) -> Vec<bool> {
    let mut basis: Vec<Vec<f64>> = Vec::new();
    vectors
        .iter()
        .map(|v| {
            let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
            if norm == 0.0 || !norm.is_finite() {
                return false;
            }
            let mut r: Vec<f64> = v.iter().map(|a| a / norm).collect();
            for _ in 0..2 {
                for b in &basis {
                    let d: f64 = r.iter().zip(b).map(|(x, y)| x * y).sum();
                    r.iter_mut().zip(b).for_each(|(x, y)| *x -= d * y);
                }
            }
            let rn = r.iter().map(|a| a * a).sum::<f64>().sqrt();
            if rn > tol {
                r.iter_mut().for_each(|a| *a /= rn);
                basis.push(r);
                true
            } else {
                false
            }
        })
        .collect()
}

/// Independent rows and pivot (determined) columns of a matrix.
fn rank_structure(j: &DMatrix<f64>) -> (Vec<bool>, Vec<bool>) {
    const TOL: f64 = 1e-8;
    let rows: Vec<Vec<f64>> = (0..j.nrows()).map(|r| j.row(r).iter().copied().collect()).collect();
    let indep = greedy_independent(&rows, TOL);
    let kept: Vec<usize> = (0..j.nrows()).filter(|&r| indep[r]).collect();
    let cols: Vec<Vec<f64>> = (0..j.ncols()).map(|c| kept.iter().map(|&r| j[(r, c)]).collect()).collect();
    (indep, greedy_independent(&cols, TOL))
}

/// What solving one component of the system found.
struct ComponentResult {
    converged: bool,
    rank: usize,
    /// Per local unknown: left free.
    free: Vec<bool>,
    dependent: Vec<String>,
    inconsistent: Vec<String>,
    starts: usize,
    iterations: usize,
}

/// Sorts residual rows that are not independent into dependent (met) and inconsistent (not met).
fn split_dependent(sys: &System, indep: &[bool], x: &[f64], tol: f64, out: &mut ComponentResult) {
    for r in (0..sys.polys.len()).filter(|&r| !indep[r]) {
        let (v, s) = sys.polys[r].eval_with_scale(x);
        if v.abs() <= tol * s + 1e-300 {
            out.dependent.push(sys.name(r));
        } else {
            out.inconsistent.push(sys.name(r));
        }
    }
}

/// Exact elimination of a system that is linear in its unknowns. Free unknowns keep their
/// starting values; the pivots follow from the independent rows.
fn solve_linear(sys: &System, x: &mut [f64], tol: f64) -> ComponentResult {
    let (m, n) = (sys.polys.len(), sys.n);
    let a = DMatrix::from_fn(m, n, |r, c| sys.polys[r].linear_coef(c));
    let b = DVector::from_fn(m, |r, _| -sys.polys[r].constant());
    let (indep, pivots) = rank_structure(&a);
    let rows: Vec<usize> = (0..m).filter(|&r| indep[r]).collect();
    let piv: Vec<usize> = (0..n).filter(|&c| pivots[c]).collect();
    let rank = rows.len();
    let sq = DMatrix::from_fn(rank, rank, |r, c| a[(rows[r], piv[c])]);
    let rhs = DVector::from_fn(rank, |r, _| {
        let row = rows[r];
        b[row] - (0..n).filter(|c| !pivots[*c]).map(|c| a[(row, c)] * x[c]).sum::<f64>()
    });
    let lu = sq.clone().lu();
    if let Some(sol) = lu.solve(&rhs) {
        // One step of iterative refinement.
        let res = &rhs - &sq * &sol;
        let sol = lu.solve(&res).map_or(sol.clone(), |d| sol + d);
        for (k, &c) in piv.iter().enumerate() {
            x[c] = sol[k];
        }
    }
    let mut out = ComponentResult {
        converged: sys.met(&rows, x, tol).0,
        rank,
        free: pivots.iter().map(|p| !p).collect(),
        dependent: Vec::new(),
        inconsistent: Vec::new(),
        starts: 1,
        iterations: 1,
    };
    split_dependent(sys, &indep, x, tol, &mut out);
    out
}

/// Levenberg–Marquardt from the start and then from random starts scaled to the problem.
/// When no start meets every equation, the independent equations are solved alone and the
/// others are reported as inconsistent.
fn solve_nonlinear(
    sys: &System,
    x: &mut [f64],
    params: &[Param],
    scales: &Scales,
    opts: &SolveOptions,
    rng: &mut Rng,
) -> ComponentResult {
    let (m, n) = (sys.polys.len(), sys.n);
    let tol = opts.residual_rel_tol;
    let all_rows: Vec<usize> = (0..m).collect();
    let mut out = ComponentResult {
        converged: false,
        rank: 0,
        free: vec![true; n],
        dependent: Vec::new(),
        inconsistent: Vec::new(),
        starts: 0,
        iterations: 0,
    };
    let random_start = |rng: &mut Rng, s: usize| -> Vec<f64> {
        params
            .iter()
            .map(|&p| {
                let t = scales.of_param(p);
                match p.dimension() {
                    // Positive stiffness and mass first; either sign in later starts.
                    Dimension::Stiffness | Dimension::Mass if s < opts.max_starts / 2 => t * rng.range(0.3, 3.0),
                    _ => t * rng.range(-2.0, 2.0),
                }
            })
            .collect()
    };
    let x0 = x.to_vec();
    let mut best = (f64::INFINITY, x0.clone());
    for s in 0..opts.max_starts.max(1) {
        let mut xs = if s == 0 { x0.clone() } else { random_start(rng, s) };
        out.starts += 1;
        opts.tick();
        let (ok, it) = sys.levenberg_marquardt(&all_rows, &mut xs, opts.max_iterations, tol);
        out.iterations += it;
        if ok {
            sys.polish(&all_rows, &mut xs);
            x.copy_from_slice(&xs);
            let (indep, pivots) = rank_structure(&sys.jacobian(&all_rows, x));
            out.rank = indep.iter().filter(|&&b| b).count();
            out.free = pivots.iter().map(|p| !p).collect();
            out.converged = true;
            split_dependent(sys, &indep, x, tol, &mut out);
            return out;
        }
        let worst = sys.met(&all_rows, &xs, tol).1;
        if worst < best.0 {
            best = (worst, xs);
        }
    }
    // Over-determined? Meet the independent equations alone; those left over are inconsistent.
    x.copy_from_slice(&best.1);
    let (indep, pivots) = rank_structure(&sys.jacobian(&all_rows, x));
    let rows: Vec<usize> = (0..m).filter(|&r| indep[r]).collect();
    out.rank = rows.len();
    if out.rank == m {
        return out;
    }
    let mut xs = x.to_vec();
    for s in 0..opts.max_starts.max(1) {
        if s > 0 {
            xs = random_start(rng, opts.max_starts);
        }
        out.starts += 1;
        let (ok, it) = sys.levenberg_marquardt(&rows, &mut xs, opts.max_iterations, tol);
        out.iterations += it;
        if ok {
            sys.polish(&rows, &mut xs);
            x.copy_from_slice(&xs);
            out.free = pivots.iter().map(|p| !p).collect();
            out.converged = true;
            split_dependent(sys, &indep, x, tol, &mut out);
            return out;
        }
    }
    out
}

/// Groups equations that share unknowns (union–find over the unknowns): each group is an
/// independent system. Returns, per group, its equation indices and its unknowns, both sorted.
fn components(polys: &[NumPoly], n: usize) -> Vec<(Vec<usize>, Vec<usize>)> {
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    let mut parent: Vec<usize> = (0..n).collect();
    for p in polys {
        let u = p.unknowns();
        for w in u.windows(2) {
            let (a, b) = (find(&mut parent, w[0]), find(&mut parent, w[1]));
            if a != b {
                parent[b] = a;
            }
        }
    }
    let mut groups: Vec<(Vec<usize>, Vec<usize>)> = Vec::new();
    let mut group_of_root = vec![usize::MAX; n];
    for (i, p) in polys.iter().enumerate() {
        let Some(&first) = p.unknowns().first() else { continue };
        let root = find(&mut parent, first);
        if group_of_root[root] == usize::MAX {
            group_of_root[root] = groups.len();
            groups.push((Vec::new(), Vec::new()));
        }
        groups[group_of_root[root]].0.push(i);
    }
    for u in 0..n {
        let g = group_of_root[find(&mut parent, u)];
        if g != usize::MAX {
            groups[g].1.push(u);
        }
    }
    groups
}

/// Solves `eqs` (derived for `design`'s linkage) for `unknowns`.
///
/// The known values are substituted first; equations that vanish are dropped and equations
/// left without unknowns are inconsistent unless met. The rest splits into independent groups
/// of equations that share unknowns, each solved exactly when linear, by multi-start
/// Levenberg–Marquardt otherwise. The answer is then verified on the full design: every design
/// equation's residual and the independent energy check.
pub fn solve(eqs: &DesignEquations, design: &Design, unknowns: &[Param], opts: &SolveOptions) -> Result<SolveReport> {
    let linkage = design.linkage();
    if eqs.linkage() != linkage {
        return Err(CoreError::Project("the design equations were derived for another linkage".into()));
    }
    let (unknown_of, mut x) = start(design, unknowns, opts)?;
    let values = design.values();
    let n = unknowns.len();
    let tol = opts.residual_rel_tol;
    let scales = Scales::of(design, &unknown_of);
    let typical: Vec<f64> = unknowns.iter().zip(&x).map(|(&p, v)| v.abs().max(scales.of_param(p))).collect();
    // The rounding level of the whole system: terms far below the largest are zero.
    let mut at_typical = values.to_vec();
    for (i, &p) in unknowns.iter().enumerate() {
        at_typical[linkage.require_var(p)?] = typical[i];
    }
    let floor = 1e-13 * eqs.equations().iter().map(|e| e.poly.eval_abs(&at_typical)).fold(0.0, f64::max);
    let compiled = Compiled::of(eqs, values, &unknown_of, &typical, floor);
    let mut groups = solve_groups(eqs, &compiled, unknowns, &mut x, &scales, opts);
    let mut inconsistent = compiled.inconsistent;
    inconsistent.append(&mut groups.inconsistent);
    let mut dependent = std::mem::take(&mut groups.dependent);
    in_model_order(eqs, &mut dependent);
    in_model_order(eqs, &mut inconsistent);
    // Verification on the full design, from the exact polynomials and from the geometry.
    let (vals, check) = exact_zeros(eqs, design, unknowns, &mut x, &typical, tol)?;
    let solved_design = design.with_values(vals);
    let (max_residual, max_relative_residual, residual_ok) = check;
    let energy = solved_design.energy_check_with(opts.energy_poses, 0x005e_edb4_1ace);
    let free: Vec<Param> = (0..n).filter(|&i| groups.free[i]).map(|i| unknowns[i]).collect();
    let status = if !inconsistent.is_empty() {
        SolveStatus::Inconsistent
    } else if !groups.converged {
        SolveStatus::NotConverged
    } else if !free.is_empty() {
        SolveStatus::Underdetermined
    } else if !(residual_ok && energy.balanced) {
        SolveStatus::Unverified
    } else {
        SolveStatus::Solved
    };
    let warnings = physical_warnings(&solved_design);
    Ok(SolveReport {
        status,
        method: groups.method,
        unknowns: unknowns.to_vec(),
        solution: unknowns.iter().copied().zip(x.iter().copied()).collect(),
        design: solved_design,
        max_residual,
        max_relative_residual,
        energy,
        rank: groups.rank,
        equations: compiled.polys.len(),
        total_equations: eqs.len(),
        dropped: compiled.dropped,
        dependent,
        free,
        inconsistent,
        warnings,
        starts: groups.starts,
        iterations: groups.iterations,
    })
}

/// Each variable's unknown index (`None`: known) and the start: the design's values, with the
/// guesses put in.
fn start(design: &Design, unknowns: &[Param], opts: &SolveOptions) -> Result<(Vec<Option<usize>>, Vec<f64>)> {
    let linkage = design.linkage();
    if unknowns.is_empty() {
        return Err(CoreError::NoUnknowns);
    }
    let mut unknown_of = vec![None; linkage.param_count()];
    for (i, &p) in unknowns.iter().enumerate() {
        let v = linkage.require_var(p)?;
        if unknown_of[v].is_some() {
            return Err(CoreError::DuplicateUnknown(p.to_string()));
        }
        unknown_of[v] = Some(i);
    }
    let mut x: Vec<f64> = unknowns.iter().map(|&p| design.get(p)).collect();
    for &(p, v) in &opts.guess {
        let var = linkage.require_var(p)?;
        let Some(i) = unknown_of[var] else {
            return Err(CoreError::NotInModel {
                name: p.to_string(),
                why: "a guess was given for a parameter that is not an unknown".into(),
            });
        };
        if !v.is_finite() {
            return Err(CoreError::NotFinite { name: p.to_string(), value: v });
        }
        x[i] = v;
    }
    Ok((unknown_of, x))
}

/// The design equations at the known values, in the unknowns: those left to solve, and the names
/// of those that vanished (dropped) or hold no unknown but are not met (inconsistent).
struct Compiled {
    polys: Vec<NumPoly>,
    /// Per polynomial: its equation's index.
    index: Vec<usize>,
    dropped: Vec<String>,
    inconsistent: Vec<String>,
}

impl Compiled {
    fn of(
        eqs: &DesignEquations,
        values: &[f64],
        unknown_of: &[Option<usize>],
        typical: &[f64],
        floor: f64,
    ) -> Compiled {
        let mut c = Compiled { polys: Vec::new(), index: Vec::new(), dropped: Vec::new(), inconsistent: Vec::new() };
        for (i, e) in eqs.equations().iter().enumerate() {
            let p = e.poly.compile(values, unknown_of, typical, floor);
            if p.is_zero() {
                c.dropped.push(e.name());
            } else if !p.has_unknowns() {
                c.inconsistent.push(e.name());
            } else {
                c.polys.push(p);
                c.index.push(i);
            }
        }
        c
    }
}

/// What solving every independent group of equations found.
struct Groups {
    converged: bool,
    rank: usize,
    /// Per unknown: left free.
    free: Vec<bool>,
    dependent: Vec<String>,
    inconsistent: Vec<String>,
    starts: usize,
    iterations: usize,
    method: SolveMethod,
}

/// Solves each group of equations that shares no unknown with the others on its own: linear
/// ones directly, the others by Levenberg–Marquardt; `x` becomes the solution.
fn solve_groups(
    eqs: &DesignEquations,
    compiled: &Compiled,
    unknowns: &[Param],
    x: &mut [f64],
    scales: &Scales,
    opts: &SolveOptions,
) -> Groups {
    let (polys, index) = (&compiled.polys, &compiled.index);
    let n = unknowns.len();
    let tol = opts.residual_rel_tol;
    let mut out = Groups {
        converged: true,
        rank: 0,
        free: vec![true; n],
        dependent: Vec::new(),
        inconsistent: Vec::new(),
        starts: 0,
        iterations: 0,
        method: SolveMethod::None,
    };
    let (mut any_linear, mut any_nonlinear) = (false, false);
    let mut rng = Rng::new(0xba1a_4ce5);
    for (rows, unk) in &components(polys, n) {
        // Re-index the group's unknowns locally.
        let mut local = vec![usize::MAX; n];
        for (l, &u) in unk.iter().enumerate() {
            local[u] = l;
        }
        let sys = System {
            polys: rows.iter().map(|&r| polys[r].reindexed(&local)).collect(),
            index: rows.iter().map(|&r| index[r]).collect(),
            eqs,
            n: unk.len(),
        };
        let mut xl: Vec<f64> = unk.iter().map(|&u| x[u]).collect();
        let res = if sys.polys.iter().all(|p| p.degree() <= 1) {
            any_linear = true;
            solve_linear(&sys, &mut xl, tol)
        } else {
            any_nonlinear = true;
            let params: Vec<Param> = unk.iter().map(|&u| unknowns[u]).collect();
            solve_nonlinear(&sys, &mut xl, &params, scales, opts, &mut rng)
        };
        for (l, &u) in unk.iter().enumerate() {
            x[u] = xl[l];
            out.free[u] = res.free[l];
        }
        out.converged &= res.converged;
        out.rank += res.rank;
        out.starts += res.starts;
        out.iterations += res.iterations;
        out.dependent.extend(res.dependent);
        out.inconsistent.extend(res.inconsistent);
    }
    out.method = if any_nonlinear {
        SolveMethod::LevenbergMarquardt
    } else if any_linear {
        SolveMethod::Linear
    } else {
        SolveMethod::None
    };
    out
}

/// Equation names in the model's order, whatever group found them.
fn in_model_order(eqs: &DesignEquations, names: &mut [String]) {
    if names.len() < 2 {
        return;
    }
    // Each name formatted once (not on every comparison: long chains report thousands).
    let position: std::collections::HashMap<String, usize> =
        eqs.equations().iter().enumerate().map(|(i, e)| (e.name(), i)).collect();
    names.sort_by_cached_key(|n| position.get(n).copied().unwrap_or(usize::MAX));
}

/// The design's values with the solution `x` put in, and their residual check. Values at the
/// rounding level (say 1e-47 m) are zeros the arithmetic did not hit exactly: they become exact
/// (in `x` too) where that keeps every equation within its tolerance.
fn exact_zeros(
    eqs: &DesignEquations,
    design: &Design,
    unknowns: &[Param],
    x: &mut [f64],
    typical: &[f64],
    tol: f64,
) -> Result<(Vec<f64>, (f64, f64, bool))> {
    let linkage = design.linkage();
    let mut vals = design.values().to_vec();
    for (i, &p) in unknowns.iter().enumerate() {
        vals[linkage.require_var(p)?] = x[i];
    }
    let mut check = residual_check(eqs, &vals, tol);
    for (i, &p) in unknowns.iter().enumerate() {
        if x[i] != 0.0 && x[i].abs() <= 1e-12 * typical[i] {
            let v = linkage.require_var(p)?;
            let keep = vals[v];
            vals[v] = 0.0;
            let after = residual_check(eqs, &vals, tol);
            if after.2 || (!check.2 && after.1 <= check.1) {
                x[i] = 0.0;
                check = after;
            } else {
                vals[v] = keep;
            }
        }
    }
    Ok((vals, check))
}

/// (largest |residual|, largest relative residual, all within tolerance) over all equations.
pub fn residual_check(eqs: &DesignEquations, values: &[f64], tol: f64) -> (f64, f64, bool) {
    let js = judge_equations(eqs, values, tol);
    let max_abs = js.iter().map(|j| j.residual.abs()).fold(0.0, f64::max);
    let max_rel = js.iter().map(|j| j.relative).fold(0.0, f64::max);
    (max_abs, max_rel, js.iter().all(|j| j.met))
}

/// One design equation judged at some values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Judged {
    /// The residual (N·m).
    pub residual: f64,
    /// |residual| / (Σ|terms| + floor).
    pub relative: f64,
    /// |residual| ≤ tol · Σ|terms| + floor, the floor being the rounding level of the largest
    /// equation (1e-13 of its terms).
    pub met: bool,
}

/// Every design equation judged at `values`: the one tolerance rule of the solver, the
/// verification and the live analysis.
pub fn judge_equations(eqs: &DesignEquations, values: &[f64], tol: f64) -> Vec<Judged> {
    let rs: Vec<(f64, f64)> = eqs.equations().iter().map(|e| e.poly.eval_with_abs(values)).collect();
    let floor = 1e-13 * rs.iter().map(|r| r.1).fold(0.0, f64::max) + 1e-300;
    rs.into_iter()
        .map(|(v, s)| Judged { residual: v, relative: v.abs() / (s + floor), met: v.abs() <= tol * s + floor })
        .collect()
}

/// Warnings for values that are valid mathematically but not physically plain.
pub fn physical_warnings(design: &Design) -> Vec<String> {
    let mut w = Vec::new();
    for (p, v) in design.named_values() {
        match p {
            Param::K(j) if v < 0.0 => w.push(format!("spring {j} has negative stiffness {p} = {v:.6} N/m")),
            Param::M(u) if v < 0.0 => w.push(format!("link {u} has negative mass {p} = {v:.6} kg")),
            Param::L(u) if v < 0.0 => w.push(format!("link {u} has negative length {p} = {v:.6} m")),
            _ => {}
        }
    }
    w
}

impl Design {
    /// Derives the design equations and solves them for `unknowns`.
    pub fn solve(&self, unknowns: &[Param], opts: &SolveOptions) -> Result<SolveReport> {
        let eqs = DesignEquations::derive(self.linkage());
        solve(&eqs, self, unknowns, opts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greedy_independence() {
        let v = vec![vec![1.0, 0.0], vec![2.0, 0.0], vec![1.0, 1.0], vec![0.0, 0.0]];
        assert_eq!(greedy_independent(&v, 1e-10), vec![true, false, true, false]);
    }
}

/// The balanced family through a design: the directions in the unknowns' space that keep every
/// design equation at zero to first order (the null space of the equations' Jacobian there).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Family {
    /// The number of independent directions.
    pub dimension: usize,
    /// The unknowns the solver left free.
    pub free: Vec<String>,
    /// A basis: each direction as coefficients by parameter name (unit length, its largest
    /// coefficient positive).
    pub tangent: Vec<std::collections::BTreeMap<String, f64>>,
}

/// The family of balanced designs through `design` in the `unknowns` (see [`Family`]); `free`
/// is what the solver reported. Directions are those of the Jacobian's singular values below
/// 1e-8 of the largest (unknowns scaled to their size).
pub fn family(eqs: &DesignEquations, design: &Design, unknowns: &[Param], free: &[Param]) -> Family {
    let linkage = design.linkage();
    let vars: Vec<usize> = unknowns.iter().filter_map(|p| linkage.var(*p)).collect();
    let values = design.values();
    let rows = eqs.len();
    let mut j = DMatrix::<f64>::zeros(rows.max(1), vars.len());
    for (i, e) in eqs.equations().iter().enumerate() {
        for (c, v) in vars.iter().enumerate() {
            j[(i, c)] = e.poly.derivative(*v).eval(values);
        }
    }
    // Columns scaled to the unknowns' sizes, so a stiffness and a length weigh alike.
    let scale: Vec<f64> = vars.iter().map(|v| values[*v].abs().max(1e-3)).collect();
    for (c, s) in scale.iter().enumerate() {
        for r in 0..j.nrows() {
            j[(r, c)] *= s;
        }
    }
    let mut tangent = Vec::new();
    if !vars.is_empty() && j.iter().all(|x| x.is_finite()) {
        // The null space: right singular vectors of J (padded to square) with σ ≤ 1e-8 σ_max.
        let n = vars.len();
        let mut sq = DMatrix::<f64>::zeros(j.nrows().max(n), n);
        sq.view_mut((0, 0), (j.nrows(), n)).copy_from(&j);
        let svd = sq.svd(false, true);
        let top = svd.singular_values.iter().fold(0.0f64, |a, b| a.max(*b));
        if let Some(vt) = &svd.v_t {
            for (k, sv) in svd.singular_values.iter().enumerate() {
                if *sv <= 1e-8 * top || top == 0.0 {
                    let mut dir: Vec<f64> = (0..n).map(|c| vt[(k, c)] * scale[c]).collect();
                    let norm = dir.iter().map(|x| x * x).sum::<f64>().sqrt();
                    if norm > 0.0 {
                        dir.iter_mut().for_each(|x| *x /= norm);
                    }
                    let big = dir.iter().copied().fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
                    if big < 0.0 {
                        dir.iter_mut().for_each(|x| *x = -*x);
                    }
                    tangent.push(unknowns.iter().zip(dir).map(|(p, x)| (p.to_string(), x)).collect());
                }
            }
        }
    }
    Family { dimension: tangent.len(), free: free.iter().map(|p| p.to_string()).collect(), tangent }
}
