//! The Optimise window: design variables with bounds, objectives and constraints; the search on
//! a worker thread with progress and cancel; the answer applied as one undo step.

pub mod action;
pub use action::OptimiseAction;
mod window;

use poise_core::Param;
use poise_core::robust::optimise::{
    self, Constraint, Objective, OptimiseOptions, OptimiseReport, OptimiseStatus, Term, Variable,
};

use crate::commands::Command;
use crate::document::Document;
use crate::panels::RangeRow;
use crate::tools::{Cx, Place, Show, Tool};
use crate::undo::{Edit, ParamChange};

/// A linkage drawn small: links, springs and centres of mass in world coordinates (m).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sketch {
    pub links: Vec<[[f64; 2]; 2]>,
    pub springs: Vec<[[f64; 2]; 2]>,
    pub coms: Vec<[f64; 2]>,
}

impl Sketch {
    /// The design at a pose (absolute link angles).
    pub fn of(design: &poise_core::Design, pose: &[f64]) -> Sketch {
        let g = design.geometry(pose);
        let mut pts = g.joints.clone();
        pts.push(g.tip);
        Sketch {
            links: pts.windows(2).map(|w| [w[0], w[1]]).collect(),
            springs: g.springs.iter().map(|(a, b)| [*a, *b]).collect(),
            coms: g.centres.clone(),
        }
    }

    pub(super) fn points(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.links.iter().chain(&self.springs).flat_map(|s| s.iter().copied()).chain(self.coms.iter().copied())
    }
}

/// The form and the last answer.
#[derive(Debug, Clone)]
pub struct OptimiseView {
    pub open: bool,
    pub vars: Vec<RangeRow>,
    /// Per [`Objective::ALL`]: on, and its weight.
    pub objectives: [(bool, f64); 7],
    pub k_positive: bool,
    /// Every steel spring's wire extension within its zero-free-length range.
    pub steel_range: bool,
    pub stretch: (bool, [f64; 2]),
    /// Clearance to the limbs (m).
    pub clearance: (bool, f64),
    pub boxes: Vec<RangeRow>,
    pub starts: usize,
    pub seed: u64,
    /// The search on a worker thread and its last answer, with the revision it is for.
    pub run: crate::job::JobSlot<OptimiseReport>,
    /// The start and the answer at the current pose, side by side.
    pub sketches: Option<(Sketch, Sketch)>,
}

impl Default for OptimiseView {
    fn default() -> Self {
        OptimiseView {
            open: false,
            vars: Vec::new(),
            objectives: [
                (false, 1.0),
                (false, 1.0),
                (true, 1.0),
                (false, 1.0),
                (false, 1.0),
                (false, 1.0),
                (false, 1.0),
            ],
            k_positive: true,
            steel_range: true,
            stretch: (false, [1.5, 3.5]),
            clearance: (false, 0.005),
            boxes: Vec::new(),
            starts: 8,
            seed: 1,
            run: Default::default(),
            sketches: None,
        }
    }
}

/// Parameters the Optimise window may vary: all but the unknowns and g.
pub fn candidates(doc: &Document) -> Vec<Param> {
    let u = doc.unknowns();
    doc.design().linkage().params().into_iter().filter(|p| *p != Param::G && !u.contains(p)).collect()
}

impl Tool for OptimiseView {
    type Action = OptimiseAction;
    const NAME: &'static str = "optimise";
    const PLACE: Place = Place::Window;

    fn command(&self, cmd: Command) -> Option<OptimiseAction> {
        (cmd == Command::ShowOptimise).then_some(OptimiseAction::Show(true))
    }

    fn apply(&mut self, action: OptimiseAction, cx: &mut Cx) {
        match action {
            OptimiseAction::Show(true) => {
                self.open = true;
                // A first objective the project can measure: the bands' stretch where it has bands.
                if self.run.result().is_none() && !cx.doc.spring_bands().is_empty() {
                    self.objectives = [
                        (true, 1.0),
                        (false, 1.0),
                        (false, 1.0),
                        (false, 1.0),
                        (false, 1.0),
                        (false, 1.0),
                        (false, 1.0),
                    ];
                }
            }
            OptimiseAction::Show(false) => self.open = false,
            OptimiseAction::Run => self.start(cx),
            OptimiseAction::Cancel => self.run.cancel(),
            OptimiseAction::Apply => self.apply_answer(cx),
        }
    }

    fn poll(&mut self, cx: &mut Cx) {
        if self.run.poll() {
            self.answered(cx);
        }
    }

    fn wait(&mut self, cx: &mut Cx) {
        if self.run.wait() {
            self.answered(cx);
        }
    }

    fn busy(&self) -> bool {
        self.run.is_running()
    }

    fn forget(&mut self) {
        self.run.clear();
        self.sketches = None;
    }

    fn window(&mut self, ctx: &egui::Context, show: &Show, actions: &mut Vec<crate::action::Action>) {
        if self.open {
            self.show_window(ctx, show, actions);
        }
    }
}

impl OptimiseView {
    fn start(&mut self, cx: &mut Cx) {
        if self.run.is_running() {
            return;
        }
        let v = &*self;
        let mut vars = Vec::new();
        for r in &v.vars {
            if r.lo >= r.hi || !r.lo.is_finite() || !r.hi.is_finite() {
                cx.error(format!("Optimise: {}'s bounds must have from below to", r.param));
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
            cx.error("Optimise: tick an objective");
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
        if v.steel_range && !cx.doc.project().spring_coils.is_empty() {
            constraints.push(Constraint::SteelRange);
        }
        for b in &v.boxes {
            constraints.push(Constraint::Box { param: b.param, bounds: [b.lo, b.hi] });
        }
        let project = cx.doc.project().clone();
        let (starts, seed) = (v.starts, v.seed);
        let evaluations = OptimiseOptions::default().max_evaluations;
        self.run.clear();
        self.sketches = None;
        self.run.start_stoppable("optimising", cx.doc.revision(), starts * evaluations, move |ctx| {
            let opts = OptimiseOptions {
                starts,
                seed,
                max_evaluations: evaluations,
                search_steps: None,
                progress: Some(ctx.progress_counter()),
                cancel: Some(ctx.cancel_flag()),
            };
            let sc = crate::tools::unit::scenario(&project)?;
            optimise::optimise(&sc, &vars, &terms, &constraints, &opts).map_err(|e| e.to_string())
        });
    }

    /// A search answered: the start and the answer sketched side by side, and said.
    fn answered(&mut self, cx: &mut Cx) {
        let Some(Ok(rep)) = self.run.result() else { return };
        let pose = cx.live.pose_rad.clone();
        let sketches = (Sketch::of(cx.doc.design(), &pose), Sketch::of(&rep.design, &pose));
        let text = format!("Optimise: {:?} after {} candidates", rep.status, rep.evaluations);
        self.sketches = Some(sketches);
        cx.info(text);
    }

    fn apply_answer(&mut self, cx: &mut Cx) {
        let Some(Ok(r)) = self.run.result() else { return };
        if r.status == OptimiseStatus::Infeasible {
            return;
        }
        if self.run.revision() != cx.doc.revision() {
            cx.error("The design changed since the search: optimise again before applying");
            return;
        }
        let changes: Vec<ParamChange> = r
            .changed
            .keys()
            .filter_map(|n| cx.doc.design().linkage().parse_param(n).ok())
            .map(|p| ParamChange { param: p, old: cx.doc.design().get(p), new: r.design.get(p) })
            .collect();
        let text = format!("Applied the optimised design ({}): one undo step", r.objective.name);
        cx.doc.apply(Edit::SetParams(changes));
        // The answer is the design now: it is not stale.
        self.run.renew(cx.doc.revision());
        cx.view.canvas.fit_if_outside = true;
        cx.info(text);
    }
}
