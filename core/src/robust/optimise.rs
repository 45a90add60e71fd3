//! Constrained optimisation within the balanced family: the design variables move within their
//! bounds, the followers are re-solved for every candidate (so every candidate is balanced; one
//! whose followers do not solve is infeasible, never "nearly balanced"), and an objective over
//! the workspace is maximised or minimised subject to constraints.
//!
//! The search is COBYLA (the `cobyla` crate: Powell's derivative-free method for inequality
//! constraints, as in NLopt): the objectives and constraints are workspace extrema of solved
//! designs, with no derivatives to give, and COBYLA takes constraints as they are rather than as
//! penalties. It runs from several starts (the current design and seeded random points) in
//! parallel (rayon), each deterministic, so the answer depends on the seed only. The answer is
//! re-checked on a workspace grid at least four times finer per joint than the one searched and
//! by the full independent energy check.

use crate::balanced::Verification;
use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{CoreError, Result};
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::math::rng::Rng;
use crate::robust::metrics::{Metrics, evaluate};
use crate::robust::{CANDIDATE_ENERGY_POSES, Scenario};

/// What to make best.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// Maximise the smallest distance of any banded spring's stretch from its zero-free-length
    /// range's bounds, relative to the range.
    StretchMargin,
    /// Maximise the smallest limb clearance of the subdivided springs.
    Clearance,
    /// Minimise the largest spring force.
    PeakForce,
    /// Minimise the total band count.
    Bands,
    /// Minimise the largest residual joint torque with the bands' real law.
    Torque,
    /// Minimise the steel springs' largest utilisation of their allowable load.
    Utilisation,
    /// Minimise the steel springs' mass, each sized anew for the candidate (its k and its wire's
    /// extensions).
    SteelMass,
}

impl Objective {
    pub const ALL: [Objective; 7] = [
        Objective::StretchMargin,
        Objective::Clearance,
        Objective::PeakForce,
        Objective::Bands,
        Objective::Torque,
        Objective::Utilisation,
        Objective::SteelMass,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Objective::StretchMargin => "stretch-margin",
            Objective::Clearance => "clearance",
            Objective::PeakForce => "peak-force",
            Objective::Bands => "bands",
            Objective::Torque => "torque",
            Objective::Utilisation => "utilisation",
            Objective::SteelMass => "steel-mass",
        }
    }

    /// The unit of its value.
    pub fn unit(self) -> crate::units::Unit {
        use crate::units::Unit;
        match self {
            Objective::StretchMargin => Unit::Ratio,
            Objective::Clearance => Unit::Length,
            Objective::PeakForce => Unit::Force,
            Objective::Bands => Unit::Count,
            Objective::Torque => Unit::Torque,
            Objective::Utilisation => Unit::Ratio,
            Objective::SteelMass => Unit::Mass,
        }
    }

    pub fn names() -> Vec<&'static str> {
        Objective::ALL.iter().map(|o| o.name()).collect()
    }

    pub fn from_name(s: &str) -> Result<Objective> {
        Objective::ALL.iter().copied().find(|o| o.name() == s.trim()).ok_or_else(|| {
            CoreError::Optimise(format!("`{s}` is not an objective (one of {})", Objective::names().join(", ")))
        })
    }

    /// Larger is better.
    pub fn maximise(self) -> bool {
        matches!(self, Objective::StretchMargin | Objective::Clearance)
    }

    /// Its value in the metrics; `None` where the design has nothing it measures.
    pub fn value(self, m: &Metrics) -> Option<f64> {
        match self {
            Objective::StretchMargin => m.stretch_margin,
            Objective::Clearance => m.clearance_m,
            Objective::PeakForce => Some(m.peak_force_n),
            Objective::Bands => (m.bands > 0).then_some(m.bands as f64),
            Objective::Torque => Some(m.max_joint_torque_nm),
            // None where a subdivision's steel physical spring cannot be made at all.
            Objective::Utilisation => m.steel_utilisation.filter(|_| m.steel_unmade == 0),
            // Every steel spring sized anew: none where one of them cannot be.
            Objective::SteelMass => (!m.steel.is_empty() && m.steel_unmade == 0)
                .then(|| m.steel.iter().map(|s| s.resized_mass_kg()).sum::<Option<f64>>())
                .flatten(),
        }
    }

    /// Why this objective cannot apply to a project that `offers` this, before any search (`None`: it can):
    /// a stretch margin or a band count needs banded springs, a clearance subdivided springs and
    /// limbs.
    pub fn unavailable(self, offers: Offers) -> Option<String> {
        let ok = match self {
            Objective::StretchMargin | Objective::Bands => offers.banded_springs,
            Objective::Clearance => offers.limb_clearance,
            Objective::PeakForce | Objective::Torque => true,
            Objective::Utilisation | Objective::SteelMass => offers.steel_springs,
        };
        (!ok).then(|| format!("{} needs {}", self.name(), self.needs()))
    }

    fn needs(self) -> &'static str {
        match self {
            Objective::StretchMargin => "banded springs (springs made of a fitted band material)",
            Objective::Clearance => "subdivided springs and limbs",
            Objective::Bands => "banded springs",
            Objective::Utilisation | Objective::SteelMass => {
                "steel springs (a spring realised as one, or a steel subdivision)"
            }
            _ => "",
        }
    }
}

/// What a project offers the objectives and constraints that need more than a linkage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Offers {
    /// Springs made of bands (banded as a whole, or a subdivision's physical springs).
    pub banded_springs: bool,
    /// Subdivided springs and limbs to keep clear of.
    pub limb_clearance: bool,
    /// Springs realised as steel springs behind wires and pulleys (whole, or a subdivision's
    /// physical springs).
    pub steel_springs: bool,
}

impl Offers {
    pub fn of(project: &crate::Project) -> Offers {
        Offers {
            banded_springs: !project.spring_bands.is_empty()
                || project.subdivisions.iter().any(|s| s.material.is_some()),
            limb_clearance: !project.subdivisions.is_empty() && !project.limbs.is_empty(),
            steel_springs: !project.spring_coils.is_empty() || project.subdivisions.iter().any(|s| s.steel.is_some()),
        }
    }
}

/// One objective with its weight; a weighted sum of several is maximised (each term counted
/// with its sign: + for one to maximise, − for one to minimise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    pub objective: Objective,
    pub weight: f64,
}

impl Term {
    /// A weight is above 0 and at most 1e6.
    pub fn check(&self) -> Result<()> {
        if !(self.weight.is_finite() && self.weight > 0.0 && self.weight <= 1e6) {
            return Err(CoreError::Optimise(format!(
                "{}: the weight must be above 0 and at most 1e6 (got {})",
                self.objective.name(),
                self.weight
            )));
        }
        Ok(())
    }
}

/// The weighted score (larger is better) and its name.
fn score(terms: &[Term], m: &Metrics) -> Option<f64> {
    let mut s = 0.0;
    for t in terms {
        let v = t.objective.value(m)?;
        s += t.weight * if t.objective.maximise() { v } else { -v };
    }
    Some(s)
}

fn objective_name(terms: &[Term]) -> String {
    if terms.len() == 1 && terms[0].weight == 1.0 {
        return terms[0].objective.name().to_string();
    }
    terms.iter().map(|t| format!("{}={}", t.objective.name(), t.weight)).collect::<Vec<_>>().join(",")
}

/// A limit every candidate must meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Constraint {
    /// Every banded spring's stretch within `[lo, hi]` at every pose of the workspace.
    Stretch([f64; 2]),
    /// The subdivided springs' clearance to the limbs at least this (m).
    Clearance(f64),
    /// Every stiffness above `min` (`strict`: `k > min`, else `k ≥ min`; N/m).
    Stiffness { min_n_per_m: f64, strict: bool },
    /// A parameter within a box.
    Box { param: Param, bounds: [f64; 2] },
    /// Every steel spring's wire extension within its zero-free-length range over the workspace.
    SteelRange,
}

impl Constraint {
    pub fn name(&self) -> String {
        match self {
            Constraint::Stretch(_) => "stretch".into(),
            Constraint::Clearance(_) => "clearance".into(),
            Constraint::Stiffness { .. } => "k".into(),
            Constraint::Box { param, .. } => param.to_string(),
            Constraint::SteelRange => "zfl".into(),
        }
    }

    /// The unit of its value and limit.
    pub fn unit(&self) -> crate::units::Unit {
        use crate::units::Unit;
        match self {
            Constraint::Stretch(_) => Unit::Ratio,
            Constraint::Clearance(_) => Unit::Length,
            Constraint::Stiffness { .. } => Unit::Stiffness,
            Constraint::Box { param, .. } => Unit::of_param(*param),
            Constraint::SteelRange => Unit::Ratio,
        }
    }

    /// The margin (≥ 0 when met) at a solved candidate, and its value.
    fn margin(&self, design: &Design, m: &Metrics) -> (f64, serde_json::Value) {
        use serde_json::json;
        match *self {
            Constraint::Stretch([lo, hi]) => match m.stretch_range {
                Some(r) => ((r[0] - lo).min(hi - r[1]), json!(r)),
                None => (f64::NEG_INFINITY, serde_json::Value::Null),
            },
            Constraint::Clearance(c) => match m.clearance_m {
                Some(v) => (v - c, json!(v)),
                None => (f64::NEG_INFINITY, serde_json::Value::Null),
            },
            Constraint::Stiffness { min_n_per_m, .. } => {
                let k = (1..=design.linkage().springs().len())
                    .map(|j| design.get(Param::K(j)))
                    .fold(f64::INFINITY, f64::min);
                (k - min_n_per_m, json!(k))
            }
            Constraint::Box { param, bounds } => {
                let v = design.get(param);
                ((v - bounds[0]).min(bounds[1] - v), json!(v))
            }
            // A subdivision's steel physical spring that no wire can make breaks it outright.
            Constraint::SteelRange => match m.steel_margin {
                _ if m.steel_unmade > 0 => (f64::NEG_INFINITY, serde_json::Value::Null),
                Some(v) => (v, json!(v)),
                None => (f64::NEG_INFINITY, serde_json::Value::Null),
            },
        }
    }

    fn limit(&self) -> serde_json::Value {
        use serde_json::json;
        match *self {
            Constraint::Stretch(r) => json!(r),
            Constraint::Clearance(c) => json!(c),
            Constraint::Stiffness { min_n_per_m, strict } => {
                json!(format!("{} {min_n_per_m}", if strict { ">" } else { ">=" }))
            }
            Constraint::Box { bounds, .. } => json!(bounds),
            Constraint::SteelRange => json!("margin >= 0"),
        }
    }

    fn met(&self, margin: f64) -> bool {
        match self {
            Constraint::Stiffness { strict: true, .. } => margin > 0.0,
            _ => margin >= 0.0,
        }
    }
}

impl Constraint {
    /// Whether the limit makes sense for `design`: [`Constraint::check_limit`], and a box on one
    /// of the design's parameters with bounds of a plausible magnitude.
    pub fn check(&self, design: &Design) -> Result<()> {
        self.check_limit()?;
        match *self {
            Constraint::Box { param, bounds } => crate::robust::check_bounds(design, param, bounds),
            _ => Ok(()),
        }
    }

    /// Whether the limit makes sense whatever the design: a stretch range between 1 and 100, a
    /// clearance within ±1 m, a finite stiffness, a box with finite LO < HI.
    pub fn check_limit(&self) -> Result<()> {
        let bad = |why: String| Err(CoreError::Optimise(format!("constraint {}: {why}", self.name())));
        match *self {
            Constraint::Stretch([lo, hi]) => {
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    return bad(format!("the stretch range {lo} to {hi} needs finite LO < HI"));
                }
                if lo < 1.0 || hi > 100.0 {
                    return bad("a band's stretch lies between 1 and 100".into());
                }
                Ok(())
            }
            Constraint::Clearance(c) => {
                if !c.is_finite() || c.abs() > 1.0 {
                    return bad(format!("a clearance is within ±1 m (got {c} m)"));
                }
                Ok(())
            }
            Constraint::Stiffness { min_n_per_m, .. } => {
                if !min_n_per_m.is_finite() {
                    return bad("the least stiffness must be a finite number".into());
                }
                Ok(())
            }
            Constraint::Box { bounds: [lo, hi], .. } => {
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    return bad(format!("the bounds {lo} to {hi} must be finite with LO < HI"));
                }
                Ok(())
            }
            Constraint::SteelRange => Ok(()),
        }
    }
}

/// A design variable and its bounds (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub param: Param,
    pub bounds: [f64; 2],
}

/// How hard to search.
#[derive(Debug, Clone)]
pub struct OptimiseOptions {
    /// Starts: the current design, then seeded random points within the bounds.
    pub starts: usize,
    pub seed: u64,
    /// Candidate evaluations per start.
    pub max_evaluations: usize,
    /// Steps per joint of the workspace searched (the project's divided by four unless given);
    /// the answer is re-checked with at least four times as many.
    pub search_steps: Option<usize>,
    /// Counts evaluations, for a progress bar.
    pub progress: Option<Arc<AtomicUsize>>,
    /// Stops the search early (the best so far is reported).
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Default for OptimiseOptions {
    fn default() -> Self {
        OptimiseOptions { starts: 8, seed: 1, max_evaluations: 300, search_steps: None, progress: None, cancel: None }
    }
}

/// The outcome.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OptimiseStatus {
    /// The search converged to a candidate that meets every constraint on the fine grid.
    Optimal,
    /// A candidate meets every constraint on the fine grid, but the search stopped before it
    /// converged (evaluations spent, or cancelled).
    Feasible,
    /// No candidate met the constraints.
    Infeasible,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObjectiveReport {
    pub name: String,
    /// What its value is (a weighted sum of several objectives is a plain number).
    #[serde(skip)]
    pub unit: crate::units::Unit,
    /// At the starting design and at the answer, on the fine grid (`null` where undefined).
    pub before: Option<f64>,
    pub after: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintReport {
    pub name: String,
    /// The unit of its value and limit.
    #[serde(skip)]
    pub unit: crate::units::Unit,
    pub value: serde_json::Value,
    pub limit: serde_json::Value,
    /// ≥ 0 when met (the units of the value).
    pub margin: f64,
    pub met: bool,
}

/// The constraint no candidate met, and the best it reached.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Shortfall {
    pub constraint: String,
    /// The best margin (value less limit) any solved candidate reached (negative: short of it).
    pub best_value: f64,
}

/// What `optimise` found.
#[derive(Debug, Clone, Serialize)]
pub struct OptimiseReport {
    pub status: OptimiseStatus,
    pub objective: ObjectiveReport,
    pub constraints: Vec<ConstraintReport>,
    /// The variables and the followers at the answer (SI): what the search changed.
    pub changed: BTreeMap<String, f64>,
    /// The answer's verification (design equations, full energy check, realisable).
    pub verification: Verification,
    pub evaluations: usize,
    pub seconds: f64,
    /// Poses of the grid searched and of the re-check.
    pub search_poses: usize,
    pub check_poses: usize,
    /// The workspace figures at the start and at the answer (fine grid).
    pub before: Metrics,
    pub after: Metrics,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub infeasible: Option<Shortfall>,
    pub notes: Vec<String>,
    /// The answer (the starting design when infeasible).
    #[serde(skip)]
    pub design: Design,
}

/// A solved candidate.
#[derive(Debug, Clone)]
struct Candidate {
    design: Design,
    score: f64,
    margins: Vec<f64>,
    feasible: bool,
}

/// One start's search: its best feasible candidate, the best margin of each constraint, the
/// evaluations and whether COBYLA converged.
struct StartResult {
    best: Option<Candidate>,
    best_margins: Vec<f64>,
    evaluations: usize,
    converged: bool,
}

/// Most starts, evaluations per start and evaluations in all of one search (a search stays
/// within seconds).
pub const MAX_STARTS: usize = 64;
pub const MAX_EVALUATIONS: usize = 5_000;
pub const MAX_TOTAL_EVALUATIONS: usize = 20_000;

/// A COBYLA constraint: ≥ 0 when met.
type ConstraintFn<'a> = dyn Fn(&[f64], &mut ()) -> f64 + 'a;

struct Problem<'a> {
    sc: &'a Scenario,
    vars: &'a [Variable],
    terms: &'a [Term],
    constraints: &'a [Constraint],
    search: crate::linkage::pose::Workspace,
}

impl Problem<'_> {
    /// The design at unit coordinates `u` (each in [0, 1]) with the followers solved.
    fn candidate(&self, base: &Design, u: &[f64]) -> Option<Candidate> {
        let mut d = base.clone();
        for (v, ui) in self.vars.iter().zip(u) {
            let x = v.bounds[0] + ui.clamp(0.0, 1.0) * (v.bounds[1] - v.bounds[0]);
            d.set(v.param, x).ok()?;
        }
        let solved = self.sc.balanced(&d, CANDIDATE_ENERGY_POSES, 4)?;
        let m = evaluate(self.sc, &solved, &self.search).ok()?;
        let score = score(self.terms, &m)?;
        if !score.is_finite() {
            return None;
        }
        let margins: Vec<f64> = self.constraints.iter().map(|c| c.margin(&solved, &m).0).collect();
        let feasible = self.constraints.iter().zip(&margins).all(|(c, g)| c.met(*g));
        Some(Candidate { design: solved, score, margins, feasible })
    }

    fn run_start(&self, base: &Design, u0: Vec<f64>, opts: &OptimiseOptions) -> StartResult {
        use std::cell::RefCell;
        let n = self.vars.len();
        let state = RefCell::new((None::<(Vec<f64>, Option<Candidate>)>, 0usize, None::<Candidate>));
        let best_margins = RefCell::new(vec![f64::NEG_INFINITY; self.constraints.len()]);
        // COBYLA asks for the objective and each constraint at the same point: one evaluation.
        let eval = |u: &[f64]| -> Option<Candidate> {
            let mut st = state.borrow_mut();
            if let Some((at, c)) = &st.0
                && at.as_slice() == u
            {
                return c.clone();
            }
            if opts.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed)) {
                return None;
            }
            let c = self.candidate(base, u);
            st.1 += 1;
            if let Some(p) = &opts.progress {
                p.fetch_add(1, Ordering::Relaxed);
            }
            if let Some(c) = &c {
                let mut bm = best_margins.borrow_mut();
                for (b, m) in bm.iter_mut().zip(&c.margins) {
                    *b = b.max(*m);
                }
                if c.feasible && st.2.as_ref().is_none_or(|b: &Candidate| c.score > b.score) {
                    st.2 = Some(c.clone());
                }
            }
            st.0 = Some((u.to_vec(), c.clone()));
            c
        };
        // Unsolved candidates: a large objective and every constraint violated.
        let f = |u: &[f64], _: &mut ()| eval(u).map_or(1e9, |c| -c.score);
        let cons: Vec<Box<ConstraintFn<'_>>> = (0..self.constraints.len())
            .map(|i| {
                let e = &eval;
                Box::new(move |u: &[f64], _: &mut ()| e(u).map_or(-1.0, |c| c.margins[i].clamp(-1e9, 1e9)))
                    as Box<ConstraintFn<'_>>
            })
            .collect();
        let bounds = vec![(0.0, 1.0); n];
        let stop = cobyla::StopTols { ftol_rel: 1e-6, xtol_abs: vec![1e-5; n], ..Default::default() };
        let out = cobyla::minimize(
            f,
            &u0,
            &bounds,
            &cons,
            (),
            opts.max_evaluations.max(n + 2),
            cobyla::RhoBeg::All(0.2),
            Some(stop),
        );
        let converged = matches!(
            out,
            Ok((
                cobyla::SuccessStatus::Success
                    | cobyla::SuccessStatus::FtolReached
                    | cobyla::SuccessStatus::XtolReached,
                _,
                _
            ))
        );
        let (best, evaluations) = {
            let st = state.borrow();
            (st.2.clone(), st.1)
        };
        let best_margins = best_margins.borrow().clone();
        StartResult { best, best_margins, evaluations, converged }
    }
}

/// Whether the search is well posed: variables on the design, not followers, named once, with
/// plausible bounds; an objective with sensible weights; constraints that make sense; a budget
/// within the limits.
fn check_inputs(
    sc: &Scenario,
    vars: &[Variable],
    terms: &[Term],
    constraints: &[Constraint],
    opts: &OptimiseOptions,
) -> Result<()> {
    if vars.is_empty() {
        return Err(CoreError::Optimise("name the design variables to vary".into()));
    }
    if vars.len() > 32 {
        return Err(CoreError::Optimise(format!("{} variables: at most 32", vars.len())));
    }
    for (i, v) in vars.iter().enumerate() {
        crate::robust::check_bounds(&sc.design, v.param, v.bounds)?;
        if sc.followers.contains(&v.param) {
            return Err(CoreError::Optimise(format!(
                "{} is a follower (an unknown, re-solved for every candidate): it cannot also be varied",
                v.param
            )));
        }
        if vars[..i].iter().any(|w| w.param == v.param) {
            return Err(CoreError::Optimise(format!("{} is varied twice", v.param)));
        }
    }
    if terms.is_empty() {
        return Err(CoreError::Optimise(format!("name an objective: {}", Objective::names().join(", "))));
    }
    for t in terms {
        t.check()?;
    }
    for c in constraints {
        c.check(&sc.design)?;
    }
    if !(1..=MAX_STARTS).contains(&opts.starts)
        || !(1..=MAX_EVALUATIONS).contains(&opts.max_evaluations)
        || opts.starts * opts.max_evaluations > MAX_TOTAL_EVALUATIONS
    {
        return Err(CoreError::Optimise(format!(
            "starts must be 1 to {MAX_STARTS} and evaluations per start 1 to {MAX_EVALUATIONS}, at most {MAX_TOTAL_EVALUATIONS} in all (got {} × {})",
            opts.starts, opts.max_evaluations
        )));
    }
    Ok(())
}

/// Optimises `sc`'s design over `vars` for `terms` subject to `constraints`.
pub fn optimise(
    sc: &Scenario,
    vars: &[Variable],
    terms: &[Term],
    constraints: &[Constraint],
    opts: &OptimiseOptions,
) -> Result<OptimiseReport> {
    let started = std::time::Instant::now();
    check_inputs(sc, vars, terms, constraints, opts)?;
    let linkage = sc.design.linkage();
    let joints = linkage.links() - 1;
    let search_steps = opts.search_steps.unwrap_or((sc.workspace.steps / 4).max(3)).clamp(2, 64);
    let check_steps = sc.workspace.steps.max(4 * search_steps);
    let search = sc.workspace_with_steps(search_steps);
    let fine = sc.workspace_with_steps(check_steps);
    let problem = Problem { sc, vars, terms, constraints, search };

    // The start: balanced, and every objective defined there.
    let base = sc.balanced(&sc.design, crate::linkage::energy::DEFAULT_POSES, 40).ok_or_else(|| {
        CoreError::Optimise(
            "the starting design is not balanced with its followers solved: solve it first, or choose the unknowns"
                .into(),
        )
    })?;
    let before = evaluate(sc, &base, &fine)?;
    check_at_start(terms, constraints, &before, linkage)?;

    // The starts: the current design, then seeded random points (each start its own stream).
    let unit = |p: Param, b: [f64; 2]| ((base.get(p) - b[0]) / (b[1] - b[0])).clamp(0.0, 1.0);
    let starts: Vec<Vec<f64>> = (0..opts.starts)
        .map(|s| {
            if s == 0 {
                vars.iter().map(|v| unit(v.param, v.bounds)).collect()
            } else {
                let mut rng = Rng::new(opts.seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ s as u64);
                vars.iter().map(|_| rng.range(0.0, 1.0)).collect()
            }
        })
        .collect();
    let results: Vec<StartResult> = starts.into_par_iter().map(|u0| problem.run_start(&base, u0, opts)).collect();
    let evaluations: usize = results.iter().map(|r| r.evaluations).sum();
    let mut best_margins = vec![f64::NEG_INFINITY; constraints.len()];
    for r in &results {
        for (b, m) in best_margins.iter_mut().zip(&r.best_margins) {
            *b = b.max(*m);
        }
    }
    // Feasible candidates, best first (ties: the earlier start), re-checked on the fine grid.
    let mut ranked: Vec<(usize, &Candidate)> =
        results.iter().enumerate().filter_map(|(i, r)| r.best.as_ref().map(|c| (i, c))).collect();
    ranked.sort_by(|a, b| b.1.score.total_cmp(&a.1.score).then(a.0.cmp(&b.0)));
    let mut notes = Vec::new();
    if sc.followers.is_empty() {
        notes.push(
            "no unknowns re-solved: every candidate must be balanced as it is, so the search can only keep \
             what balances (mark parameters to re-solve as the project's unknowns, or name them to follow)"
                .to_string(),
        );
    }
    let cancelled = opts.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed));
    if cancelled {
        notes.push("cancelled: the best candidate found so far".into());
    }
    for (i, c) in &ranked {
        // The answer: followers re-solved with the full energy check, the fine grid.
        let Some(d) = sc.balanced(&c.design, crate::linkage::energy::DEFAULT_POSES, 40) else {
            notes.push(format!("start {i}'s best did not verify with the full energy check; next"));
            continue;
        };
        let after = evaluate(sc, &d, &fine)?;
        let reports = constraint_reports(constraints, &d, &after);
        if !reports.iter().all(|r| r.met) {
            let failed: Vec<&str> = reports.iter().filter(|r| !r.met).map(|r| r.name.as_str()).collect();
            notes.push(format!(
                "start {i}'s best meets the constraints on the searched grid but not {} on the fine grid; next",
                failed.join(", ")
            ));
            continue;
        }
        if !sc.spring_bands.is_empty()
            && let Ok(checks) =
                crate::bands::material::check_bands_in(&d, &sc.materials, &sc.spring_bands, &sc.workspace)
        {
            for w in crate::bands::material::extrapolations(&checks) {
                notes.push(format!("the answer's band law is extrapolated: {w}"));
            }
        }
        for w in beyond_links(&d) {
            notes.push(format!("the answer puts {w}: bound it (a constraint PARAM=LO:HI) or do not let it follow"));
        }
        let status =
            if results[*i].converged && !cancelled { OptimiseStatus::Optimal } else { OptimiseStatus::Feasible };
        let parts = Outcome { status, reports, before, after, design: d, infeasible: None, notes, evaluations };
        return Ok(parts.report(terms, vars, sc, started, problem.search.poses(joints).len()));
    }
    // Nothing feasible: the constraint furthest from being met names the shortfall.
    let (worst, margin) = best_margins
        .iter()
        .enumerate()
        .filter(|(i, m)| !constraints[*i].met(**m))
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, m)| (constraints[i].name(), *m))
        .unwrap_or_else(|| ("all together".to_string(), 0.0));
    if best_margins.iter().all(|m| *m == f64::NEG_INFINITY) && !constraints.is_empty() {
        notes.push("no candidate's followers solved".into());
    }
    let infeasible =
        Some(Shortfall { constraint: worst, best_value: if margin.is_finite() { margin } else { -1e300 } });
    let reports = constraint_reports(constraints, &base, &before);
    let parts = Outcome {
        status: OptimiseStatus::Infeasible,
        reports,
        after: before.clone(),
        before,
        design: base,
        infeasible,
        notes,
        evaluations,
    };
    Ok(parts.report(terms, vars, sc, started, problem.search.poses(joints).len()))
}

/// What a search ends with, before it is reported.
struct Outcome {
    status: OptimiseStatus,
    reports: Vec<ConstraintReport>,
    before: Metrics,
    after: Metrics,
    design: Design,
    infeasible: Option<Shortfall>,
    notes: Vec<String>,
    evaluations: usize,
}

impl Outcome {
    /// The report, with the full energy check of the design it ends with.
    fn report(
        self,
        terms: &[Term],
        vars: &[Variable],
        sc: &Scenario,
        started: std::time::Instant,
        search_poses: usize,
    ) -> OptimiseReport {
        OptimiseReport {
            status: self.status,
            objective: ObjectiveReport {
                name: objective_name(terms),
                unit: match terms {
                    [t] => t.objective.unit(),
                    _ => crate::units::Unit::Plain,
                },
                before: score_report(terms, &self.before),
                after: score_report(terms, &self.after),
            },
            constraints: self.reports,
            changed: parameters(vars, &sc.followers, &self.design),
            verification: Verification::of(&self.design),
            evaluations: self.evaluations,
            seconds: started.elapsed().as_secs_f64(),
            search_poses,
            check_poses: self.after.poses,
            before: self.before,
            after: self.after,
            infeasible: self.infeasible,
            notes: self.notes,
            design: self.design,
        }
    }
}

fn score_report(terms: &[Term], m: &Metrics) -> Option<f64> {
    score(terms, m).map(|s| if terms.len() == 1 && !terms[0].objective.maximise() { -s / terms[0].weight } else { s })
}

fn constraint_reports(constraints: &[Constraint], d: &Design, m: &Metrics) -> Vec<ConstraintReport> {
    constraints
        .iter()
        .map(|c| {
            let (margin, value) = c.margin(d, m);
            ConstraintReport {
                name: c.name(),
                unit: c.unit(),
                value,
                limit: c.limit(),
                margin: if margin.is_finite() { margin } else { -1e300 },
                met: c.met(margin),
            }
        })
        .collect()
}

fn parameters(vars: &[Variable], followers: &[Param], d: &Design) -> BTreeMap<String, f64> {
    vars.iter().map(|v| v.param).chain(followers.iter().copied()).map(|p| (p.to_string(), d.get(p))).collect()
}

/// The attachments of `design` farther along their moving link than the link is long (`bx2 =
/// -4020 mm on link 3, 254 mm long`): a balanced answer a workshop cannot build as drawn.
fn beyond_links(design: &Design) -> Vec<String> {
    let mut out = Vec::new();
    for (i, s) in design.linkage().springs().iter().enumerate() {
        let j = i + 1;
        for (p, u) in [(Param::Ax(j), s.from), (Param::Bx(j), s.to)] {
            if u < 2 {
                continue;
            }
            let (x, l) = (design.get(p), design.get(Param::L(u)).abs());
            if x.abs() > l * (1.0 + 1e-9) + 1e-9 {
                out.push(format!("{p} = {:.1} mm on link {u}, {:.1} mm long", x * 1e3, l * 1e3));
            }
        }
    }
    out
}

/// Every objective and constraint defined at the starting design's metrics `before` (what they
/// need is there), and every boxed parameter a variable of `linkage`.
fn check_at_start(
    terms: &[Term],
    constraints: &[Constraint],
    before: &Metrics,
    linkage: &crate::linkage::model::Linkage,
) -> Result<()> {
    for t in terms {
        if matches!(t.objective, Objective::SteelMass | Objective::Utilisation) && before.steel_unmade > 0 {
            return Err(CoreError::Optimise(format!(
                "{}: {} of the subdivisions' steel physical springs cannot be made for the starting design \
                 (no standard wire sizes one for its k over its lengths: see the subdivision's check)",
                t.objective.name(),
                before.steel_unmade
            )));
        }
        if t.objective == Objective::SteelMass && !before.steel.is_empty() && t.objective.value(before).is_none() {
            return Err(CoreError::Optimise(
                "steel-mass: no standard wire sizes a steel spring for the starting design's k and extensions".into(),
            ));
        }
        if t.objective.value(before).is_none() {
            return Err(CoreError::Optimise(format!("{} needs {}", t.objective.name(), t.objective.needs())));
        }
    }
    for c in constraints {
        if let (Constraint::Stretch(_), None) = (c, before.stretch_range) {
            return Err(CoreError::Optimise("the stretch constraint needs banded springs".into()));
        }
        if let (Constraint::Clearance(_), None) = (c, before.clearance_m) {
            return Err(CoreError::Optimise("the clearance constraint needs subdivided springs and limbs".into()));
        }
        if let (Constraint::SteelRange, None, 0) = (c, before.steel_margin, before.steel_unmade) {
            return Err(CoreError::Optimise("the zfl constraint needs steel springs".into()));
        }
        if let Constraint::Box { param, .. } = c {
            linkage.require_var(*param)?;
        }
    }
    Ok(())
}
