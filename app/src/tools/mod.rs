//! The workbench's tools. Each is one folder owning its settings, its background job, its cache,
//! its actions and its panels ([`unit::Tool`]); this file registers them, one line each in
//! [`tools!`], and is the only place that names them all. Adding a tool: a folder here with a
//! type that implements `Tool`, its `mod` line and its line in the list.

pub mod bands;
pub mod cohort;
pub mod export;
pub mod locus;
pub mod measurements;
pub mod optimise;
pub mod payload;
pub mod relations;
pub mod steel;
pub mod subdivision;
pub mod tolerance;
pub mod unit;

pub use actions::ToolAction;
pub use unit::{Cx, IsToolAction, Overlay, Place, Realisation, Session, Show, Tool};

use crate::action::Action;

/// A tool as the layout draws it (an object-safe view of [`Tool`]).
trait Drawn {
    fn draw(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>);
    fn name(&self) -> &'static str;
}

impl<T: Tool> Drawn for T {
    fn draw(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        self.ui(ui, show, actions);
    }
    fn name(&self) -> &'static str {
        T::NAME
    }
}

/// Declares [`Tools`], the closed [`ToolAction`] enum (one variant per tool) and their dispatch
/// over the tools listed: an action reaches its tool by a `match` the compiler checks.
macro_rules! tools {
    ($($field:ident: $ty:ident, $act:path => $variant:ident),* $(,)?) => {
        /// Every tool of the workbench, by name.
        #[derive(Debug, Default)]
        pub struct Tools {
            $(pub $field: $field::$ty,)*
        }

        $(
            impl From<$act> for Action {
                fn from(a: $act) -> Action {
                    Action::Tool(ToolAction::$variant(a))
                }
            }
        )*

        impl Tools {
            /// The tools' names, in the order they are listed.
            pub const NAMES: &[&str] = &[$(<$field::$ty as Tool>::NAME),*];

            /// Applies a tool's action to the tool it belongs to; an action that asks for the
            /// session's results ([`Tool::needs_session`]) finds them in `cx.session`.
            pub fn apply(&mut self, action: ToolAction, cx: &mut Cx) {
                match action {
                    $(
                        ToolAction::$variant(a) => {
                            if <$field::$ty as Tool>::needs_session(&a) {
                                cx.session = Some(self.session(cx.doc.revision()));
                            }
                            self.$field.apply(a, cx);
                            cx.session = None;
                        }
                    )*
                }
            }

            /// The action of the tool that owns command `cmd` (see [`Tool::command`]).
            pub fn command(&self, cmd: crate::commands::Command) -> Option<ToolAction> {
                $(
                    if let Some(a) = self.$field.command(cmd) {
                        return Some(ToolAction::$variant(a));
                    }
                )*
                None
            }

            /// Whether command `cmd` can run now (every tool that owns it agrees).
            pub fn can_run(&self, cmd: crate::commands::Command) -> bool {
                true $(&& self.$field.can_run(cmd))*
            }

            /// What the tools draw on the linkage canvas.
            pub fn overlay(&self, doc: &crate::document::Document, view: &crate::view::ViewState) -> Overlay<'_> {
                let mut o = Overlay::default();
                $(self.$field.overlay(doc, view, &mut o);)*
                o
            }

            /// The action of the tool that keeps balance while `point` is dragged to `target_m`.
            pub fn drag_balanced(
                &self,
                point: poise_core::linkage::locus::LocusPoint,
                target_m: [f64; 2],
            ) -> Option<ToolAction> {
                $(
                    if let Some(a) = self.$field.drag_balanced(point, target_m) {
                        return Some(ToolAction::$variant(a));
                    }
                )*
                None
            }

            /// The ways the tools offer to make spring `spring`, in their order.
            pub fn realisations(&self, doc: &crate::document::Document, spring: usize) -> Vec<Realisation> {
                let mut all = Vec::new();
                $(self.$field.realisations(doc, spring, &mut all);)*
                all.sort_by_key(|r| r.order);
                all
            }

            /// Draws the tools' inspector sections under the selection.
            pub fn inspector_sections(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
                $(self.$field.inspector_section(ui, show, actions);)*
            }

            /// Draws panel `panel` where a tool owns it; whether one did.
            pub fn panel_ui(&mut self, panel: crate::action::PanelKind, ui: &mut egui::Ui, gpu_3d: bool) -> bool {
                false $(|| self.$field.panel_ui(panel, ui, gpu_3d))*
            }

            /// Takes finished background work.
            pub fn poll(&mut self, cx: &mut Cx) {
                $(self.$field.poll(cx);)*
            }

            /// Brings every cache up to date with the document and the pose.
            pub fn refresh(&mut self, cx: &mut Cx) {
                $(self.$field.refresh(cx);)*
            }

            /// Waits for every tool's background work.
            pub fn wait(&mut self, cx: &mut Cx) {
                $(self.$field.wait(cx);)*
            }

            pub fn busy(&self) -> bool {
                false $(|| self.$field.busy())*
            }

            /// The document was replaced.
            pub fn forget(&mut self) {
                $(self.$field.forget();)*
            }

            /// The tools' state for an offscreen copy of the workbench: settings and results,
            /// never a running job.
            pub fn copy_view(&self) -> Tools {
                Tools { $($field: self.$field.clone(),)* }
            }

            /// Draws the windows of the tools that have one.
            pub fn windows(&mut self, ctx: &egui::Context, show: &Show, actions: &mut Vec<Action>) {
                $(
                    if <$field::$ty as Tool>::PLACE == Place::Window {
                        self.$field.window(ctx, show, actions);
                    }
                )*
            }

            fn at(&mut self, place: Place) -> Vec<&mut dyn Drawn> {
                let mut here: Vec<&mut dyn Drawn> = Vec::new();
                $(
                    if <$field::$ty as Tool>::PLACE == place {
                        here.push(&mut self.$field);
                    }
                )*
                here
            }
        }

        impl Tools {
            /// Every tool's results for the report, at document revision `revision`.
            pub fn session(&self, revision: u64) -> Session {
                let mut s = Session::default();
                $(self.$field.session(revision, &mut s);)*
                s
            }
        }
    };
}

/// The registry: every tool, one line each (its folder, its type, its action type, the
/// [`ToolAction`] variant that carries that action). It feeds [`tools!`] here and the
/// [`actions::ToolAction`] enum, which the workbench's `Action` holds without depending on the
/// tools.
macro_rules! registry {
    ($then:ident) => {
        $then! {
            bands: BandsView, crate::tools::bands::action::BandsAction => Bands,
            measurements: MeasureView, crate::tools::measurements::action::MeasureAction => Measurements,
            subdivision: SubdivisionTool, crate::tools::subdivision::action::SubdivisionAction => Subdivision,
            relations: RelationsView, crate::tools::relations::action::RelationsAction => Relations,
            locus: LocusView, crate::tools::locus::action::LocusAction => Locus,
            optimise: OptimiseView, crate::tools::optimise::action::OptimiseAction => Optimise,
            tolerance: ToleranceView, crate::tools::tolerance::action::ToleranceAction => Tolerance,
            payload: PayloadView, crate::tools::payload::action::PayloadAction => Payload,
            export: Export, crate::tools::export::action::ExportAction => Export,
            steel: SteelView, crate::tools::steel::action::SteelAction => Steel,
            cohort: CohortView, crate::tools::cohort::action::CohortAction => Cohort,
        }
    };
}

pub mod actions;

registry!(tools);

impl Tools {
    /// Draws the tools placed in `tab`, side by side, each scrolling on its own; whether any
    /// tool is placed there.
    pub fn tab_ui(&mut self, tab: crate::view::Tab, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) -> bool {
        let mut here = self.at(Place::Tab(tab));
        match here.len() {
            0 => return false,
            1 => here[0].draw(ui, show, actions),
            n => ui.columns(n, |cols| {
                for (col, tool) in cols.iter_mut().zip(here.iter_mut()) {
                    egui::ScrollArea::vertical().id_salt(tool.name()).show(col, |ui| tool.draw(ui, show, actions));
                }
            }),
        }
        true
    }

    /// Draws the inspector's tool sections, one under the other.
    pub fn inspector_ui(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        for tool in self.at(Place::Inspector) {
            tool.draw(ui, show, actions);
        }
    }
}
