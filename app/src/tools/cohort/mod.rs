//! The Cohort window (issue 26): a table of patients imported and checked against this
//! arm-support frame on a worker thread: the share covered, a coverage plot of body mass against
//! the d and b (or c) each needs with the travel drawn, and the patients not covered and why.

pub mod action;
pub use action::CohortAction;
mod window;

use poise_core::arm::cohort::CohortReport;
use poise_core::arm::design::ArmParam;

use crate::action::{Action, FilePurpose};
use crate::commands::Command;
use crate::tools::{Cx, Place, Show, Tool};

pub const OPEN_PATIENTS: FilePurpose = FilePurpose {
    title: "Open a patient table (CSV)",
    verb: "Open",
    extensions: &["csv", "txt", "tsv"],
    writes: false,
    file_name: "",
    then: |p| CohortAction::File(p.display().to_string()).into(),
};

#[derive(Debug, Clone)]
pub struct CohortView {
    pub open: bool,
    /// The patient table's path.
    pub path: String,
    /// b or c, adjusted with d.
    pub lower: ArmParam,
    /// Per adjustment (d, then b or c): a travel given, and its limits (mm); else the frame's.
    pub travel_mm: [(bool, [f64; 2]); 2],
    pub run: crate::job::JobSlot<CohortReport>,
}

impl Default for CohortView {
    fn default() -> Self {
        CohortView {
            open: false,
            path: String::new(),
            lower: ArmParam::B,
            travel_mm: [(false, [10.0, 50.0]), (false, [0.0, 100.0])],
            run: Default::default(),
        }
    }
}

impl Tool for CohortView {
    type Action = CohortAction;
    const NAME: &'static str = "cohort";
    const PLACE: Place = Place::Window;

    fn command(&self, cmd: Command) -> Option<CohortAction> {
        (cmd == Command::ShowCohort).then_some(CohortAction::Show(true))
    }

    fn apply(&mut self, action: CohortAction, cx: &mut Cx) {
        match action {
            CohortAction::Show(open) => self.open = open,
            CohortAction::Browse => cx.then.push(Action::Browse(OPEN_PATIENTS)),
            CohortAction::File(p) => {
                self.path = p;
                self.start(cx);
            }
            CohortAction::Run => self.start(cx),
        }
    }

    crate::tools::unit::job_slot_hooks!(run);

    fn window(&mut self, ctx: &egui::Context, show: &Show, actions: &mut Vec<Action>) {
        if self.open {
            self.show_window(ctx, show, actions);
        }
    }
}

impl CohortView {
    /// Imports the table and checks it against the frame on a worker thread.
    fn start(&mut self, cx: &mut Cx) {
        if self.run.is_running() {
            return;
        }
        let Some(spec) = cx.doc.arm().cloned() else {
            cx.error("Cohort: the project is not an arm support");
            return;
        };
        if self.path.trim().is_empty() {
            cx.error("Cohort: choose a patient table first (Browse…)");
            return;
        }
        let path = std::path::PathBuf::from(self.path.trim());
        let pair = poise_core::arm::patient::AdjustPair { lower: self.lower };
        // The frame's stored travel, then the one ticked here.
        let mut given = spec.travel.clone();
        given.extend(
            pair.names()
                .iter()
                .zip(&self.travel_mm)
                .filter(|(_, (on, _))| *on)
                .map(|(n, (_, r))| (n.to_string(), [r[0] * 1e-3, r[1] * 1e-3])),
        );
        let l3 = cx.doc.design().get(poise_core::Param::L(3));
        self.run.clear();
        self.run.start("checking the patients against the frame", cx.doc.revision(), 0, move |_| {
            let arm = spec.design().map_err(|e| e.to_string())?;
            let cohort = poise_core::arm::cohort::Cohort::from_file(&path).map_err(|e| e.to_string())?;
            let (tr, _) = poise_core::arm::patient::travel(&arm, l3, pair, &given).map_err(|e| e.to_string())?;
            poise_core::arm::cohort::check(&arm, &spec.device, &cohort, pair, &tr).map_err(|e| e.to_string())
        });
    }
}
