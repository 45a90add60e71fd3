//! The tolerance analysis (Robustness tab): the tolerances table, a Monte Carlo on a worker
//! thread with progress and cancel, and its report (fans, sensitivity, variance shares).

pub mod action;
pub use action::ToleranceAction;
mod panel;

use poise_core::Param;
use poise_core::robust::tolerance::{self, ToleranceReport};

use crate::tools::{Cx, Place, Session, Show, Tool};

/// One tolerance: absolute (SI) or relative (a fraction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TolRow {
    pub param: Param,
    pub value: f64,
    pub relative: bool,
}

impl TolRow {
    /// A workshop's usual tolerance: ±1 mm on a length, ±5 % otherwise; absolute ones of other
    /// quantities start at 10 g, 1 N/m or 0.01 m/s².
    pub fn typical(param: Param, relative: bool) -> TolRow {
        use poise_core::Dimension;
        let value = match (relative, param.dimension()) {
            (true, _) => 0.05,
            (false, Dimension::Length) => 0.001,
            (false, Dimension::Mass) => 0.01,
            (false, Dimension::Stiffness) => 1.0,
            (false, Dimension::Acceleration) => 0.01,
        };
        TolRow { param, value, relative }
    }

    /// This tolerance moved to `param`: its value kept where it still means the same (relative,
    /// or the same quantity), else the new quantity's usual one (1 mm of a length is no 0.001 kg
    /// of a mass).
    pub fn with_param(self, param: Param) -> TolRow {
        if self.relative || param.dimension() == self.param.dimension() {
            TolRow { param, ..self }
        } else {
            TolRow::typical(param, false)
        }
    }
}

/// A steel spring's tolerance: its initial tension (relative or N) or its pulley's radius (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteelRow {
    pub spring: usize,
    pub quantity: tolerance::SteelQuantity,
    pub value: f64,
    pub relative: bool,
}

impl SteelRow {
    /// F_i ± 15 % (stock springs' initial tension scatters by 10–20 %), or the radius ± 0.5 mm.
    pub fn typical(spring: usize, quantity: tolerance::SteelQuantity) -> SteelRow {
        match quantity {
            tolerance::SteelQuantity::InitialTension => SteelRow { spring, quantity, value: 0.15, relative: true },
            tolerance::SteelQuantity::PulleyRadius => SteelRow { spring, quantity, value: 0.0005, relative: false },
        }
    }

    /// As the analysis takes it.
    pub fn tolerance(&self) -> tolerance::SteelTolerance {
        tolerance::SteelTolerance {
            spring: self.spring,
            quantity: self.quantity,
            spread: if self.relative {
                tolerance::Spread::Relative(self.value)
            } else {
                tolerance::Spread::Absolute(self.value)
            },
        }
    }
}

#[derive(Debug, Clone)]
pub struct ToleranceView {
    pub rows: Vec<TolRow>,
    /// Tolerances on the steel springs (shown when the design has some).
    pub steel_rows: Vec<SteelRow>,
    pub normal: bool,
    pub samples: usize,
    pub seed: u64,
    pub band_scatter: bool,
    /// The joint whose fan is drawn (1-based).
    pub fan_joint: usize,
    /// The Monte Carlo on a worker thread and its last answer, with the revision it is for.
    pub run: crate::job::JobSlot<ToleranceReport>,
    /// Once run, the analysis follows every edit: with [`LIVE_SAMPLES`] while a drag is on,
    /// with `samples` once it ends.
    pub live: bool,
    /// The user has run it on this document (live follows an analysis, it never starts one).
    following: bool,
    /// The samples the last run started was asked for.
    requested: usize,
    /// The form the last run was started with (its result is stale once the form changes).
    form_run: Option<Form>,
    /// The last run was started by an edit (live), not by Run, and the answer it replaces.
    live_run: Option<Option<(ToleranceReport, u64)>>,
    /// Why the last live run has no answer (the edited design did not balance): its previous
    /// answer stays shown, marked stale.
    pub live_note: Option<String>,
    /// The revision that live run failed for (not tried again until something changes).
    live_failed: Option<u64>,
}

/// What a run is asked for: the tolerances and the options.
#[derive(Debug, Clone, PartialEq)]
pub struct Form {
    rows: Vec<TolRow>,
    steel_rows: Vec<SteelRow>,
    normal: bool,
    samples: usize,
    seed: u64,
    band_scatter: bool,
}

/// Samples of the analysis while a drag is on: within a frame's CPU budget on the workspace
/// kernel (about 2 ms for Example 2's 625 poses, 6 ms for the banded arm support; see the README).
pub const LIVE_SAMPLES: usize = 100;

impl Default for ToleranceView {
    fn default() -> Self {
        ToleranceView {
            rows: Vec::new(),
            steel_rows: Vec::new(),
            normal: false,
            samples: 2000,
            seed: 1,
            band_scatter: true,
            fan_joint: 1,
            run: Default::default(),
            live: true,
            following: false,
            requested: 0,
            form_run: None,
            live_run: None,
            live_note: None,
            live_failed: None,
        }
    }
}

impl Tool for ToleranceView {
    type Action = ToleranceAction;
    const NAME: &'static str = "tolerance";
    const PLACE: Place = Place::Tab(crate::view::Tab::Robustness);

    fn apply(&mut self, action: ToleranceAction, cx: &mut Cx) {
        match action {
            ToleranceAction::Run => {
                self.following = true;
                self.live_run = None;
                self.start(cx, self.samples);
            }
            ToleranceAction::Cancel => self.run.cancel(),
        }
    }

    fn poll(&mut self, _: &mut Cx) {
        if self.run.poll() {
            self.answered();
        }
    }

    fn wait(&mut self, _: &mut Cx) {
        if self.run.wait() {
            self.answered();
        }
    }

    /// Live: a result for an earlier design is recomputed, with fewer samples while a drag is
    /// on; a reduced result is completed once the drag ends.
    fn refresh(&mut self, cx: &mut Cx) {
        if !(self.live && self.following) || self.rows.is_empty() {
            return;
        }
        let rev = cx.doc.revision();
        let dragging = cx.doc.has_preview();
        let want = if dragging { LIVE_SAMPLES.min(self.samples) } else { self.samples };
        let computing = self.run.job().map(|j| (j.revision(), j.progress().1));
        if computing == Some((rev, want)) {
            return;
        }
        // While a drag is on, a run goes to its end (the next one follows it): restarting on
        // every frame would never show one.
        if dragging && computing.is_some() {
            return;
        }
        let reduced = !dragging && self.requested < want;
        let failed_here = self.live_failed == Some(rev) && !self.form_changed();
        if failed_here {
            return;
        }
        if self.run.result().is_none()
            || self.run.is_stale(rev)
            || self.form_changed()
            || reduced
            || computing.is_some()
        {
            self.live_run = Some(self.run.ok().cloned().map(|r| (r, self.run.revision())));
            self.start(cx, want);
        }
    }

    fn busy(&self) -> bool {
        self.run.is_running()
    }

    fn forget(&mut self) {
        self.run.clear();
        self.following = false;
        self.form_run = None;
        self.live_run = None;
        self.live_note = None;
        self.live_failed = None;
    }

    fn session(&self, revision: u64, into: &mut Session) {
        into.tolerance = self.run.ok().map(|r| (r.clone(), self.run.is_stale(revision)));
    }

    fn ui(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<crate::action::Action>) {
        self.panel(ui, show, actions);
    }
}

impl ToleranceView {
    /// The form as it is now.
    pub fn form(&self) -> Form {
        Form {
            rows: self.rows.clone(),
            steel_rows: self.steel_rows.clone(),
            normal: self.normal,
            samples: self.samples,
            seed: self.seed,
            band_scatter: self.band_scatter,
        }
    }

    /// The form changed since the last run started: its answer is for other tolerances.
    pub fn form_changed(&self) -> bool {
        self.form_run.as_ref().is_some_and(|f| *f != self.form())
    }

    /// A run answered. A live run that failed (the edited design does not balance, say) leaves
    /// the answer there was, marked stale, and says why.
    fn answered(&mut self) {
        let Some(previous) = self.live_run.take() else {
            (self.live_note, self.live_failed) = (None, None);
            return;
        };
        match self.run.result() {
            Some(Err(e)) if !e.contains("cancelled") => {
                self.live_note = Some(e.clone());
                self.live_failed = Some(self.run.revision());
                if let Some((r, revision)) = previous {
                    self.run.set_result(Ok(r), revision);
                }
            }
            _ => (self.live_note, self.live_failed) = (None, None),
        }
    }

    /// Starts the analysis with `samples` (a run for an earlier design is dropped).
    fn start(&mut self, cx: &mut Cx, samples: usize) {
        if self.run.job().is_some_and(|j| j.revision() == cx.doc.revision() && j.progress().1 == samples) {
            return;
        }
        let tols: Vec<tolerance::Tolerance> = self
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
        if let Some(r) = self.rows.iter().find(|r| r.value <= 0.0 || !r.value.is_finite()) {
            cx.error(format!("Tolerance: {}'s tolerance must be above zero", r.param));
            return;
        }
        // Steel tolerances on springs that are still steel springs (a row for one that is no
        // longer one is said, not dropped).
        let steel: Vec<tolerance::SteelTolerance> = self.steel_rows.iter().map(SteelRow::tolerance).collect();
        if let Some(t) = steel.iter().find(|t| cx.doc.spring_coil(t.spring).is_none()) {
            cx.error(format!("Tolerance: {}: spring {} is not a steel spring; remove the row", t.name(), t.spring));
            return;
        }
        let project = cx.doc.project().clone();
        let (seed, normal, band_scatter) = (self.seed, self.normal, self.band_scatter);
        // The last answer stays shown (marked stale) until the new one.
        self.requested = samples;
        self.form_run = Some(self.form());
        self.run.start_stoppable("tolerance analysis", cx.doc.revision(), samples, move |ctx| {
            let opts = tolerance::ToleranceOptions {
                samples,
                seed,
                distribution: if normal { tolerance::Distribution::Normal } else { tolerance::Distribution::Uniform },
                band_scatter,
                steel,
                progress: Some(ctx.progress_counter()),
                cancel: Some(ctx.cancel_flag()),
                ..Default::default()
            };
            // A design that names no unknowns is analysed as it stands, balanced or not (the
            // report says where it is not): the spread follows every edit either way.
            let built = poise_core::Built::of_project(&project).map_err(|e| e.to_string())?;
            let sc = poise_core::robust::Scenario::from_built(&built).map_err(|e| e.to_string())?;
            tolerance::tolerance(&sc, &tols, &opts).map_err(|e| e.to_string())
        });
    }
}
