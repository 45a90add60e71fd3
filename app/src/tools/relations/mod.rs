//! The Relations window: the document's unknowns eliminated exactly (on a worker thread), each
//! as a formula in the other parameters, with its value at the current design.

pub mod action;
pub use action::RelationsAction;
pub mod window;

use poise_core::linkage::relations::Relations;

use crate::commands::Command;
use crate::document::Document;
use crate::tools::{Cx, Place, Show, Tool};

/// The last elimination and what the window shows of it.
#[derive(Debug, Clone, Default)]
pub struct RelationsView {
    pub open: bool,
    /// The unknowns it was for, its outcome, and each relation's value at the design (by the
    /// document revision `values_revision`).
    pub result: Option<(Vec<String>, Result<Relations, String>)>,
    /// Per relation: its value at the current design, or why it has none (a symbol the design
    /// no longer has).
    pub values: Vec<Result<f64, String>>,
    /// Per relation: the design's current value of its unknown, and of each symbol it depends on.
    pub current: Vec<f64>,
    pub inputs: Vec<Vec<(String, f64)>>,
    pub values_revision: u64,
    /// The relation whose symbol was clicked: its inputs shown.
    pub picked: Option<usize>,
    /// The elimination on a worker thread (its answer moves into `result`).
    pub run: crate::job::JobSlot<Relations>,
}

impl Tool for RelationsView {
    type Action = RelationsAction;
    const NAME: &'static str = "relations";
    const PLACE: Place = Place::Window;

    fn command(&self, cmd: Command) -> Option<RelationsAction> {
        (cmd == Command::ShowRelations).then_some(RelationsAction::Show(!self.open))
    }

    fn apply(&mut self, action: RelationsAction, cx: &mut Cx) {
        match action {
            RelationsAction::Show(open) => self.open = open,
            RelationsAction::Compute => self.start(cx),
            RelationsAction::Pick(i) => self.picked = i,
        }
    }

    fn poll(&mut self, cx: &mut Cx) {
        if self.run.poll() {
            self.answered(cx.doc);
        }
    }

    fn wait(&mut self, cx: &mut Cx) {
        if self.run.wait() {
            self.answered(cx.doc);
        }
    }

    fn refresh(&mut self, cx: &mut Cx) {
        self.refresh_values(cx.doc);
    }

    fn busy(&self) -> bool {
        self.run.is_running()
    }

    fn forget(&mut self) {
        *self = RelationsView { open: self.open, ..Default::default() };
    }

    fn window(&mut self, ctx: &egui::Context, show: &Show, actions: &mut Vec<crate::action::Action>) {
        if self.open {
            self.show_window(ctx, show, actions);
        }
    }
}

impl RelationsView {
    /// Starts eliminating the document's unknowns on a worker thread.
    fn start(&mut self, cx: &mut Cx) {
        if self.run.is_running() {
            return;
        }
        let unknowns = cx.doc.unknowns().to_vec();
        if unknowns.is_empty() {
            cx.error("No unknowns: tick the parameters to eliminate in the Parameters panel");
            return;
        }
        let design = cx.doc.design().clone();
        self.run.start("eliminating the unknowns", cx.doc.revision(), 0, move |_| {
            let eqs = poise_core::DesignEquations::derive(design.linkage());
            // An elimination that is not 0/0 at the design's values, where one is open.
            poise_core::linkage::relations::relations_at(&eqs, &unknowns, &[], Some(design.values()))
                .map_err(|e| e.to_string())
        });
    }

    fn answered(&mut self, doc: &Document) {
        let Some(r) = self.run.take_result() else { return };
        let names: Vec<String> = doc.unknowns().iter().map(|p| p.to_string()).collect();
        self.result = Some((names, r));
        self.picked = None;
        self.values_revision = 0;
        self.refresh_values(doc);
    }

    /// Each relation's value at the current design, once per document revision. The symbols are
    /// looked up by name, so a relation whose symbols the design no longer has (a spring or link
    /// removed since) has no value rather than another parameter's.
    fn refresh_values(&mut self, doc: &Document) {
        if self.values_revision == doc.revision() {
            return;
        }
        self.values_revision = doc.revision();
        let d = doc.design();
        let value_of = |n: &str| d.linkage().parse_param(n).ok().map(|p| d.get(p));
        let named = |n: &str| value_of(n).unwrap_or(f64::NAN);
        let rels = match &self.result {
            Some((_, Ok(r))) => r.relations.as_slice(),
            _ => &[],
        };
        self.values = rels.iter().map(|rel| rel.value_by_name(value_of).map_err(|e| e.to_string())).collect();
        self.current = rels.iter().map(|rel| named(&rel.unknown)).collect();
        self.inputs = rels.iter().map(|rel| rel.depends_on.iter().map(|n| (n.clone(), named(n))).collect()).collect();
    }
}
