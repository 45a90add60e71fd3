//! Keeping a design balanced while a point moves: warm-started Newton on the design equations
//! for the point's followers (and, where the point cannot be where it is asked to be, for the
//! point too: the nearest balanced position), every accepted step verified by the residual rule
//! of the solver and the independent energy check.
//!
//! This is what a keep-balanced drag runs once per frame, and what the locus tracer uses as its
//! corrector. The equations and their exact derivatives are prepared once, in [`Tracker::new`].

use nalgebra::{DMatrix, DVector};

use crate::error::{CoreError, Result};
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::linkage::point::{LocusPoint, STIFFNESS_GROWTH};
use crate::linkage::solve::{Scales, judge_equations};
use crate::linkage::stiffness::DesignEquations;
use crate::math::poly::Poly;

/// Poses of the energy check of each step: fewer than a solve's, as a step is one of many
/// (a drag runs one per frame); still an independent check from the geometry at random poses.
pub const STEP_ENERGY_POSES: usize = 48;

/// The residual rule of the solver (see [`crate::linkage::solve::SolveOptions`]).
const TOL: f64 = 1e-9;

/// How much more a point's coordinate costs to move than a follower in a projection.
const POINT_COST: f64 = 100.0;

/// Most Newton iterations of a step.
const MAX_NEWTON: usize = 30;

/// Where a step put the point, and the balanced design there.
#[derive(Debug, Clone)]
pub struct Step {
    pub design: Design,
    /// The point's position (m, its link's coordinates).
    pub position_m: [f64; 2],
    /// Whether the point is where it was asked to be (else: the nearest balanced position found).
    pub reached: bool,
    pub iterations: usize,
}

/// Why a step found no balanced design; the caller keeps the last one.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// Newton did not meet the equations from the last balanced design.
    NoBalance,
    /// A stiffness follower would reach zero or below.
    StiffnessSign(Param),
    /// The equations are met but the energy check disagrees.
    Unverified { energy_spread_j: f64 },
    /// A value left its quantity's plausible range (e.g. a stiffness growing without bound).
    OutOfRange(String),
    /// A stiffness follower would grow past [`STIFFNESS_GROWTH`] times its reference value
    /// (towards a pole of the balanced family, where it would be infinite).
    StiffnessGrowth(Param),
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::NoBalance => write!(f, "no balanced design there with these followers"),
            Stop::StiffnessSign(k) => write!(f, "{k} would reach zero: the balanced positions end here"),
            Stop::Unverified { energy_spread_j } => {
                write!(
                    f,
                    "the equations are met but the energy check spreads {}",
                    crate::units::Unit::Energy.residual(*energy_spread_j)
                )
            }
            Stop::OutOfRange(why) => write!(f, "{why}"),
            Stop::StiffnessGrowth(k) => write!(
                f,
                "{k} would grow past {STIFFNESS_GROWTH} times its value at the start: the balanced positions run towards one where it is infinite"
            ),
        }
    }
}

/// A point with its followers, prepared for repeated balanced moves.
#[derive(Debug, Clone)]
pub struct Tracker {
    eqs: DesignEquations,
    point: [Param; 2],
    followers: Vec<Param>,
    /// Variable index of each of point[0], point[1], followers…
    vars: Vec<usize>,
    /// ∂(equation i)/∂(vars[c]), exact.
    derivs: Vec<Vec<Poly>>,
}

impl Tracker {
    /// Prepares the equations of `design`'s linkage for `point` moving with `followers`.
    pub fn new(design: &Design, point: LocusPoint, followers: &[Param]) -> Result<Tracker> {
        let linkage = design.linkage();
        let pp = point.params();
        let mut vars = Vec::new();
        for p in pp.iter().chain(followers) {
            let v = linkage.require_var(*p)?;
            if vars.contains(&v) {
                return Err(CoreError::Locus(format!(
                    "{p} is named twice (the followers cannot include the point's own {} or {}, nor repeat)",
                    pp[0], pp[1]
                )));
            }
            vars.push(v);
        }
        if followers.is_empty() {
            return Err(CoreError::Locus(
                "name at least one follower: a parameter re-solved as the point moves".into(),
            ));
        }
        let eqs = DesignEquations::derive(linkage);
        let derivs = eqs.equations().iter().map(|e| vars.iter().map(|&v| e.poly.derivative(v)).collect()).collect();
        Ok(Tracker { eqs, point: pp, followers: followers.to_vec(), vars, derivs })
    }

    pub fn point(&self) -> [Param; 2] {
        self.point
    }

    pub fn followers(&self) -> &[Param] {
        &self.followers
    }

    pub fn equations(&self) -> &DesignEquations {
        &self.eqs
    }

    /// Column scales: a step is measured relative to each unknown's typical size (its value,
    /// or the design's typical value of its kind); the point's coordinates cost
    /// [`POINT_COST`] times more to move than a follower, so the followers move first.
    fn scales(&self, design: &Design) -> Vec<f64> {
        let known: Vec<Option<usize>> = {
            let mut k = vec![None; design.linkage().param_count()];
            for (i, &v) in self.vars.iter().enumerate() {
                k[v] = Some(i);
            }
            k
        };
        let typical = Scales::of(design, &known);
        let all = [self.point[0], self.point[1]];
        all.iter()
            .chain(&self.followers)
            .enumerate()
            .map(|(c, &p)| {
                let t = typical.of_param(p);
                if c < 2 { t / POINT_COST } else { design.get(p).abs().max(t) }
            })
            .collect()
    }

    /// The scaled Jacobian of every design equation at `x` over the columns `cols`, and the
    /// residuals.
    fn linearise(&self, x: &[f64], cols: &[usize], scale: &[f64], f: &mut DVector<f64>, j: &mut DMatrix<f64>) -> bool {
        for (r, e) in self.eqs.equations().iter().enumerate() {
            f[r] = e.poly.eval(x);
            for (k, &c) in cols.iter().enumerate() {
                j[(r, k)] = self.derivs[r][c].eval(x) * scale[c];
            }
        }
        f.iter().chain(j.iter()).all(|v| v.is_finite())
    }

    /// Minimum-norm Newton (in the scaled unknowns) from `x` over the columns `cols` (0 and 1
    /// the point, then the followers), so an under-determined set of followers is fine.
    /// Returns the values once every design equation is met, and the iterations.
    fn newton(&self, mut x: Vec<f64>, cols: &[usize], scale: &[f64]) -> Option<(Vec<f64>, usize)> {
        let m = self.eqs.len();
        let mut f = DVector::zeros(m);
        let mut j = DMatrix::zeros(m, cols.len());
        for it in 0..=MAX_NEWTON {
            if judge_equations(&self.eqs, &x, TOL).iter().all(|r| r.met) {
                return Some((x, it));
            }
            if it == MAX_NEWTON || !self.linearise(&x, cols, scale, &mut f, &mut j) {
                break;
            }
            let svd = j.clone().svd(true, true);
            let top = svd.singular_values.iter().fold(0.0f64, |a, b| a.max(*b));
            let delta = svd.solve(&(-&f), 1e-12 * top.max(1e-300)).ok()?;
            for (k, &c) in cols.iter().enumerate() {
                x[self.vars[c]] += delta[k] * scale[c];
            }
            if !x.iter().all(|v| v.is_finite()) {
                return None;
            }
        }
        None
    }

    /// The values of `design` with the point at `target`.
    fn at(&self, design: &Design, target: [f64; 2]) -> Vec<f64> {
        let mut x = design.values().to_vec();
        x[self.vars[0]] = target[0];
        x[self.vars[1]] = target[1];
        x
    }

    /// The followers solved with the point held at `target`.
    fn newton_hold(&self, design: &Design, target: [f64; 2]) -> Option<(Vec<f64>, usize)> {
        let cols: Vec<usize> = (2..self.vars.len()).collect();
        self.newton(self.at(design, target), &cols, &self.scales(design))
    }

    /// The balanced position nearest to `target`: Newton with the point free lands on the
    /// locus near it; then slides along the locus's tangent (the null space of the scaled
    /// Jacobian, restricted to the point) towards `target` and back onto the locus, while that
    /// brings the point closer.
    fn newton_nearest(&self, design: &Design, target: [f64; 2]) -> Option<(Vec<f64>, usize)> {
        let cols: Vec<usize> = (0..self.vars.len()).collect();
        let scale = self.scales(design);
        let (mut x, mut its) = self.newton(self.at(design, target), &cols, &scale)?;
        let dist = |x: &[f64]| (x[self.vars[0]] - target[0]).hypot(x[self.vars[1]] - target[1]);
        let (m, n) = (self.eqs.len(), cols.len());
        let mut f = DVector::zeros(m);
        let mut j = DMatrix::zeros(m, n);
        for _ in 0..8 {
            let d0 = dist(&x);
            if d0 <= 1e-12 * (1.0 + target[0].hypot(target[1])) || !self.linearise(&x, &cols, &scale, &mut f, &mut j) {
                break;
            }
            // The null space projector I − J⁺J.
            let svd = j.clone().svd(false, true);
            let top = svd.singular_values.iter().fold(0.0f64, |a, b| a.max(*b));
            let vt = svd.v_t?;
            let mut proj = DMatrix::<f64>::identity(n, n);
            for (r, s) in svd.singular_values.iter().enumerate() {
                if *s > 1e-9 * top {
                    let v = vt.row(r).transpose();
                    proj -= &v * v.transpose();
                }
            }
            // The point's part of the tangent, in metres: rows 0 and 1 scaled back.
            let tp = DMatrix::from_fn(2, n, |r, c| proj[(r, c)] * scale[r]);
            let gap = DVector::from_vec(vec![target[0] - x[self.vars[0]], target[1] - x[self.vars[1]]]);
            let w = tp.clone().svd(true, true).solve(&gap, 1e-9).ok()?;
            let step = &proj * w;
            if step.norm() == 0.0 || !step.iter().all(|v| v.is_finite()) {
                break;
            }
            let mut trial = x.clone();
            for (k, &c) in cols.iter().enumerate() {
                trial[self.vars[c]] += step[k] * scale[c];
            }
            let Some((y, it)) = self.newton(trial, &cols, &scale) else { break };
            its += it;
            if dist(&y) >= d0 * (1.0 - 1e-9) {
                break;
            }
            x = y;
        }
        Some((x, its))
    }

    /// Verifies values Newton reached: stiffness followers positive where they were, and the
    /// energy check.
    fn accept(&self, design: &Design, x: Vec<f64>) -> std::result::Result<Design, Stop> {
        for &p in &self.followers {
            if let Param::K(_) = p
                && design.get(p) > 0.0
                && x[design.linkage().var(p).unwrap_or(0)] <= 0.0
            {
                return Err(Stop::StiffnessSign(p));
            }
        }
        // Every moved value within its quantity's range (what `Design::set` accepts).
        let mut d = design.clone();
        for (&p, &v) in self.point.iter().chain(&self.followers).zip(&self.vars) {
            d.set(p, x[v]).map_err(|e| Stop::OutOfRange(e.to_string()))?;
        }
        let e = d.energy_check_with(STEP_ENERGY_POSES, 0x005e_edb4_1ace);
        if e.balanced { Ok(d) } else { Err(Stop::Unverified { energy_spread_j: e.energy_spread }) }
    }

    /// One step from the balanced `design`: the point to `target` (m, its link's coordinates)
    /// with the followers re-solved; where no balanced design has the point there, the nearest
    /// balanced position to `target` reached from `design`. Every step returned is verified.
    pub fn step(&self, design: &Design, target: [f64; 2]) -> std::result::Result<Step, Stop> {
        if !(target[0].is_finite() && target[1].is_finite()) {
            return Err(Stop::NoBalance);
        }
        let mut last = Stop::NoBalance;
        if let Some((x, it)) = self.newton_hold(design, target) {
            match self.accept(design, x) {
                Ok(d) => return Ok(Step { design: d, position_m: target, reached: true, iterations: it }),
                Err(s) => last = s,
            }
        }
        if let Some((x, it)) = self.newton_nearest(design, target) {
            let pos = [x[self.vars[0]], x[self.vars[1]]];
            let d = self.accept(design, x)?;
            let reached = (pos[0] - target[0]).hypot(pos[1] - target[1]) <= 1e-9 * (1.0 + target[0].hypot(target[1]));
            return Ok(Step { design: d, position_m: pos, reached, iterations: it });
        }
        Err(last)
    }

    /// [`Tracker::step`], refused where a stiffness follower grows past [`STIFFNESS_GROWTH`]
    /// times its value in `reference` (a drag's start).
    pub fn step_bounded(
        &self,
        design: &Design,
        target: [f64; 2],
        reference: &Design,
    ) -> std::result::Result<Step, Stop> {
        let s = self.step(design, target)?;
        for &p in &self.followers {
            if let Param::K(_) = p
                && s.design.get(p).abs() > STIFFNESS_GROWTH * reference.get(p).abs()
            {
                return Err(Stop::StiffnessGrowth(p));
            }
        }
        Ok(s)
    }

    /// The followers solved with the point held at `target` (no projection); `None` when not
    /// balanced and verified.
    pub fn hold(&self, design: &Design, target: [f64; 2]) -> Option<Design> {
        let (x, _) = self.newton_hold(design, target)?;
        self.accept(design, x).ok()
    }

    /// The nearest balanced position to `target` from `design` (point and followers moved).
    pub fn project(&self, design: &Design, target: [f64; 2]) -> Option<Design> {
        let (x, _) = self.newton_nearest(design, target)?;
        self.accept(design, x).ok()
    }
}
