//! The payload range (Robustness tab): the payloads that the design's adjustments re-balance,
//! with their travel, computed on a worker thread with progress and cancel.

pub mod action;
pub use action::PayloadAction;
mod panel;

use std::collections::BTreeMap;

use poise_core::Param;
use poise_core::robust::payload::PayloadReport;
use poise_core::robust::{payload, tolerance};

use crate::document::Document;
use crate::tools::{Cx, Place, Session, Show, Tool};

#[derive(Debug, Clone)]
pub struct PayloadView {
    pub from_kg: f64,
    pub to_kg: f64,
    pub step_kg: f64,
    /// What re-balances: the arm's `d,b` or `d,c`, or linkage parameters (empty: the default).
    pub adjust: String,
    /// Per adjusted name: its travel is limited, and the limits (SI).
    pub travel: BTreeMap<String, (bool, [f64; 2])>,
    /// The payload range on a worker thread and its last answer, with the revision it is for.
    pub run: crate::job::JobSlot<PayloadReport>,
}

impl Default for PayloadView {
    fn default() -> Self {
        PayloadView {
            from_kg: 0.0,
            to_kg: 2.0,
            step_kg: 0.25,
            adjust: String::new(),
            travel: BTreeMap::new(),
            run: Default::default(),
        }
    }
}

impl Tool for PayloadView {
    type Action = PayloadAction;
    const NAME: &'static str = "payload";
    const PLACE: Place = Place::Tab(crate::view::Tab::Robustness);

    fn apply(&mut self, action: PayloadAction, cx: &mut Cx) {
        match action {
            PayloadAction::Run => self.start(cx),
            PayloadAction::Cancel => self.run.cancel(),
        }
    }

    crate::tools::unit::job_slot_hooks!(run);

    fn session(&self, revision: u64, into: &mut Session) {
        into.payload = self.run.ok().map(|r| (r.clone(), self.run.is_stale(revision)));
    }

    fn ui(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<crate::action::Action>) {
        self.panel(ui, show, actions);
    }
}

/// What the payload re-balances by default: the arm's d and b, or the unknowns.
pub fn default_adjust(doc: &Document) -> String {
    if doc.arm().is_some() {
        "d,b".into()
    } else {
        doc.unknowns().iter().map(|p| p.to_string()).collect::<Vec<_>>().join(",")
    }
}

impl PayloadView {
    fn start(&mut self, cx: &mut Cx) {
        if self.run.is_running() {
            return;
        }
        let v = &*self;
        let range = payload::MassRange { from_kg: v.from_kg, to_kg: v.to_kg, step_kg: v.step_kg };
        let masses = match range.masses() {
            Ok(m) => m,
            Err(e) => {
                cx.error(format!("Payload: {e}"));
                return;
            }
        };
        let text = if v.adjust.trim().is_empty() { default_adjust(cx.doc) } else { v.adjust.clone() };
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
                    names.iter().map(|n| cx.doc.design().linkage().parse_param(n)).collect();
                match parsed {
                    Ok(ps) => payload::Adjust::Params(ps),
                    Err(e) => {
                        cx.error(format!("Payload: {e}"));
                        return;
                    }
                }
            }
        };
        let travel: std::collections::BTreeMap<payload::Adjuster, [f64; 2]> = adjust
            .adjusters()
            .into_iter()
            .filter_map(|a| match self.travel.get(&a.name()) {
                Some((true, r)) => Some((a, *r)),
                _ => None,
            })
            .collect();
        let project = cx.doc.project().clone();
        let arm = match cx.doc.arm().map(|a| a.design()).transpose() {
            Ok(a) => a,
            Err(e) => {
                cx.error(format!("Payload: {e}"));
                return;
            }
        };
        self.run.clear();
        self.run.start_stoppable("payload range", cx.doc.revision(), masses.len(), move |ctx| {
            let b = poise_core::Balanced::from_project(&project).map_err(|e| e.to_string())?;
            let at = tolerance::hand(b.design());
            let hooks = payload::Hooks { progress: Some(ctx.progress_counter()), cancel: Some(ctx.cancel_flag()) };
            payload::payload(&b, arm.as_ref(), at, &masses, &adjust, &travel, &hooks).map_err(|e| e.to_string())
        });
    }
}
