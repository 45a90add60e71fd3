//! Optimise, Tolerance and Payload: their forms turned into the core's inputs, run on worker
//! threads with progress and cancel, and the optimised design applied as one undo step.

use poise_core::robust::optimise::{Constraint, Objective, OptimiseOptions, OptimiseStatus, Term, Variable};
use poise_core::robust::{Scenario, optimise, payload, tolerance};

use super::*;
use crate::panels::optimise::Sketch;

impl Workbench {
    /// The scenario of a project: its balanced design (its unknowns solved and verified). Run
    /// on the worker thread: the solve may take a while.
    fn scenario(project: &poise_core::Project) -> Result<Scenario, String> {
        let b = poise_core::Balanced::from_project(project).map_err(|e| e.to_string())?;
        Scenario::from_balanced(&b).map_err(|e| e.to_string())
    }

    /// Parameters the Optimise window may vary: all but the unknowns and g.
    pub fn optimise_candidates(&self) -> Vec<Param> {
        let u = self.doc.unknowns();
        self.doc.design().linkage().params().into_iter().filter(|p| *p != Param::G && !u.contains(p)).collect()
    }

    pub(super) fn open_optimise(&mut self) {
        self.optimise.open = true;
        // A first objective that the project can measure: the bands' stretch where it has bands.
        if self.optimise.run.result().is_none() && !self.doc.spring_bands().is_empty() {
            self.optimise.objectives = [(true, 1.0), (false, 1.0), (false, 1.0), (false, 1.0), (false, 1.0)];
        }
    }

    pub(super) fn start_optimise(&mut self) {
        if self.optimise.run.is_running() {
            return;
        }
        let v = &self.optimise;
        let mut vars = Vec::new();
        for r in &v.vars {
            if r.lo >= r.hi || !r.lo.is_finite() || !r.hi.is_finite() {
                self.error(format!("Optimise: {}'s bounds must have from below to", r.param));
                return;
            }
            vars.push(Variable { param: r.param, bounds: [r.lo, r.hi] });
        }
        let terms: Vec<Term> = Objective::ALL
            .iter()
            .zip(&v.objectives)
            .filter(|(_, (on, _))| *on)
            .map(|(o, (_, w))| Term { objective: *o, weight: *w })
            .collect();
        if terms.is_empty() {
            self.error("Optimise: tick an objective");
            return;
        }
        let mut constraints = Vec::new();
        if v.k_positive {
            constraints.push(Constraint::Stiffness { min_n_per_m: 0.0, strict: true });
        }
        if v.stretch.0 {
            constraints.push(Constraint::Stretch(v.stretch.1));
        }
        if v.clearance.0 {
            constraints.push(Constraint::Clearance(v.clearance.1));
        }
        for b in &v.boxes {
            constraints.push(Constraint::Box { param: b.param, bounds: [b.lo, b.hi] });
        }
        let project = self.doc.project().clone();
        let (starts, seed) = (v.starts, v.seed);
        let evaluations = OptimiseOptions::default().max_evaluations;
        self.optimise.run.clear();
        self.optimise.sketches = None;
        self.optimise.run.start_stoppable("optimising", self.doc.revision(), starts * evaluations, move |ctx| {
            let opts = OptimiseOptions {
                starts,
                seed,
                max_evaluations: evaluations,
                search_steps: None,
                progress: Some(ctx.progress_counter()),
                cancel: Some(ctx.cancel_flag()),
            };
            let sc = Self::scenario(&project)?;
            optimise::optimise(&sc, &vars, &terms, &constraints, &opts).map_err(|e| e.to_string())
        });
    }

    /// Takes the answers of finished jobs.
    pub fn poll_robust(&mut self) {
        if self.optimise.run.poll() {
            self.optimise_answered();
        }
        self.tolerance.run.poll();
        self.payload.run.poll();
    }

    /// A search answered: the start and the answer sketched side by side, and said.
    fn optimise_answered(&mut self) {
        let Some(Ok(rep)) = self.optimise.run.result() else { return };
        let pose = self.live.pose_rad.clone();
        let sketches = (Sketch::of(self.doc.design(), &pose), Sketch::of(&rep.design, &pose));
        let text = format!("Optimise: {:?} after {} candidates", rep.status, rep.evaluations);
        self.optimise.sketches = Some(sketches);
        self.info(text);
    }

    /// Waits for every robustness job (tests, headless rendering).
    pub fn robust_wait(&mut self) {
        if self.optimise.run.wait() {
            self.optimise_answered();
        }
        self.tolerance.run.wait();
        self.payload.run.wait();
    }

    pub fn robust_busy(&self) -> bool {
        self.optimise.run.is_running() || self.tolerance.run.is_running() || self.payload.run.is_running()
    }

    pub(super) fn apply_optimised(&mut self) {
        let Some(Ok(r)) = self.optimise.run.result() else { return };
        if r.status == OptimiseStatus::Infeasible {
            return;
        }
        if self.optimise.run.revision() != self.doc.revision() {
            self.error("The design changed since the search: optimise again before applying");
            return;
        }
        let changes: Vec<ParamChange> = r
            .changed
            .keys()
            .filter_map(|n| self.doc.design().linkage().parse_param(n).ok())
            .map(|p| ParamChange { param: p, old: self.doc.design().get(p), new: r.design.get(p) })
            .collect();
        let text = format!("Applied the optimised design ({}): one undo step", r.objective.name);
        self.doc.apply(Edit::SetParams(changes));
        // The answer is the design now: it is not stale.
        self.optimise.run.renew(self.doc.revision());
        self.view.canvas.fit_if_outside = true;
        self.info(text);
    }

    pub(super) fn start_tolerance(&mut self) {
        if self.tolerance.run.is_running() {
            return;
        }
        let tols: Vec<tolerance::Tolerance> = self
            .tolerance
            .rows
            .iter()
            .map(|r| tolerance::Tolerance {
                param: r.param,
                spread: if r.relative {
                    tolerance::Spread::Relative(r.value)
                } else {
                    tolerance::Spread::Absolute(r.value)
                },
            })
            .collect();
        if let Some(r) = self.tolerance.rows.iter().find(|r| r.value <= 0.0 || !r.value.is_finite()) {
            self.error(format!("Tolerance: {}'s tolerance must be above zero", r.param));
            return;
        }
        let project = self.doc.project().clone();
        let v = &self.tolerance;
        let (samples, seed, normal, band_scatter) = (v.samples, v.seed, v.normal, v.band_scatter);
        self.tolerance.run.clear();
        self.tolerance.run.start_stoppable("tolerance analysis", self.doc.revision(), samples, move |ctx| {
            let opts = tolerance::ToleranceOptions {
                samples,
                seed,
                distribution: if normal { tolerance::Distribution::Normal } else { tolerance::Distribution::Uniform },
                band_scatter,
                progress: Some(ctx.progress_counter()),
                cancel: Some(ctx.cancel_flag()),
                ..Default::default()
            };
            let sc = Self::scenario(&project)?;
            tolerance::tolerance(&sc, &tols, &opts).map_err(|e| e.to_string())
        });
    }

    /// What the payload re-balances by default: the arm's d and b, or the unknowns.
    pub fn payload_default_adjust(&self) -> String {
        if self.doc.arm().is_some() {
            "d,b".into()
        } else {
            self.doc.unknowns().iter().map(|p| p.to_string()).collect::<Vec<_>>().join(",")
        }
    }

    pub(super) fn start_payload(&mut self) {
        if self.payload.run.is_running() {
            return;
        }
        let v = &self.payload;
        let range = payload::MassRange { from_kg: v.from_kg, to_kg: v.to_kg, step_kg: v.step_kg };
        let masses = match range.masses() {
            Ok(m) => m,
            Err(e) => {
                self.error(format!("Payload: {e}"));
                return;
            }
        };
        let text = if v.adjust.trim().is_empty() { self.payload_default_adjust() } else { v.adjust.clone() };
        let names: Vec<String> = text.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect();
        use poise_core::arm::design::ArmParam;
        let arm_of = |n: &str| match n {
            "d" => Some(ArmParam::D),
            "b" => Some(ArmParam::B),
            "c" => Some(ArmParam::C),
            _ => None,
        };
        let adjust = match names.iter().map(|n| arm_of(n)).collect::<Option<Vec<_>>>() {
            Some(ps) if !ps.is_empty() => payload::Adjust::Arm(ps),
            _ => {
                let parsed: Result<Vec<Param>, _> =
                    names.iter().map(|n| self.doc.design().linkage().parse_param(n)).collect();
                match parsed {
                    Ok(ps) => payload::Adjust::Params(ps),
                    Err(e) => {
                        self.error(format!("Payload: {e}"));
                        return;
                    }
                }
            }
        };
        let travel: std::collections::BTreeMap<payload::Adjuster, [f64; 2]> = adjust
            .adjusters()
            .into_iter()
            .filter_map(|a| match self.payload.travel.get(&a.name()) {
                Some((true, r)) => Some((a, *r)),
                _ => None,
            })
            .collect();
        let project = self.doc.project().clone();
        let arm = match self.doc.arm().map(|a| a.design()).transpose() {
            Ok(a) => a,
            Err(e) => {
                self.error(format!("Payload: {e}"));
                return;
            }
        };
        self.payload.run.clear();
        self.payload.run.start_stoppable("payload range", self.doc.revision(), masses.len(), move |ctx| {
            let b = poise_core::Balanced::from_project(&project).map_err(|e| e.to_string())?;
            let at = tolerance::hand(b.design());
            let hooks = payload::Hooks { progress: Some(ctx.progress_counter()), cancel: Some(ctx.cancel_flag()) };
            payload::payload(&b, arm.as_ref(), at, &masses, &adjust, &travel, &hooks).map_err(|e| e.to_string())
        });
    }
}
