//! The tolerance analysis (Robustness tab): the tolerances table, a Monte Carlo on a worker
//! thread with progress and cancel, and its report (fans, sensitivity, variance shares).

mod panel;

use poise_core::Param;
use poise_core::robust::tolerance::{self, ToleranceReport};

use crate::tools::{Cx, IsToolAction, Peers, Place, Session, Show, Tool};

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
}

#[derive(Debug)]
pub struct ToleranceView {
    pub rows: Vec<TolRow>,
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
}

/// Samples of the analysis while a drag is on: within a frame's CPU budget on the workspace
/// kernel (about 2 ms for Example 2's 625 poses, 6 ms for the banded arm support; see the README).
pub const LIVE_SAMPLES: usize = 100;

impl Default for ToleranceView {
    fn default() -> Self {
        ToleranceView {
            rows: Vec::new(),
            normal: false,
            samples: 2000,
            seed: 1,
            band_scatter: true,
            fan_joint: 1,
            run: Default::default(),
            live: true,
            following: false,
            requested: 0,
        }
    }
}

/// What the Tolerance panel asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ToleranceAction {
    Run,
    Cancel,
}

impl IsToolAction for ToleranceAction {}

impl Tool for ToleranceView {
    type Action = ToleranceAction;
    const NAME: &'static str = "tolerance";
    const PLACE: Place = Place::Tab(crate::view::Tab::Robustness);

    fn apply(&mut self, action: ToleranceAction, cx: &mut Cx, _: &dyn Peers) {
        match action {
            ToleranceAction::Run => {
                self.following = true;
                self.start(cx, self.samples);
            }
            ToleranceAction::Cancel => self.run.cancel(),
        }
    }

    fn poll(&mut self, _: &mut Cx) {
        self.run.poll();
    }

    fn wait(&mut self, _: &mut Cx) {
        self.run.wait();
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
        if self.run.result().is_none() || self.run.is_stale(rev) || reduced || computing.is_some() {
            self.start(cx, want);
        }
    }

    fn busy(&self) -> bool {
        self.run.is_running()
    }

    fn forget(&mut self) {
        self.run.clear();
        self.following = false;
    }

    fn session(&self, revision: u64, into: &mut Session) {
        into.tolerance = self.run.ok().map(|r| (r.clone(), self.run.is_stale(revision)));
    }

    fn copy_view(&self) -> Self {
        ToleranceView { rows: self.rows.clone(), run: Default::default(), following: false, requested: 0, ..*self }
    }

    fn ui(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<crate::action::Action>) {
        self.panel(ui, show, actions);
    }
}

impl ToleranceView {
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
        let project = cx.doc.project().clone();
        let (seed, normal, band_scatter) = (self.seed, self.normal, self.band_scatter);
        // The last answer stays shown (marked stale) until the new one.
        self.requested = samples;
        self.run.start_stoppable("tolerance analysis", cx.doc.revision(), samples, move |ctx| {
            let opts = tolerance::ToleranceOptions {
                samples,
                seed,
                distribution: if normal { tolerance::Distribution::Normal } else { tolerance::Distribution::Uniform },
                band_scatter,
                progress: Some(ctx.progress_counter()),
                cancel: Some(ctx.cancel_flag()),
                ..Default::default()
            };
            let sc = crate::tools::unit::scenario(&project)?;
            tolerance::tolerance(&sc, &tols, &opts).map_err(|e| e.to_string())
        });
    }
}
