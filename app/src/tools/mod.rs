//! The workbench's tools. Each is one folder owning its settings, its background job, its cache,
//! its actions and its panels ([`unit::Tool`]); this file registers them, one line each in
//! [`tools!`], and is the only place that names them all. Adding a tool: a folder here with a
//! type that implements `Tool`, its `mod` line and its line in the list.

pub mod bands;
pub mod boxed;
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

pub use unit::{Cx, IsToolAction, Peers, Place, Session, Show, Tool, ToolAction};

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

/// Declares [`Tools`] and its dispatch over the tools listed.
macro_rules! tools {
    ($($field:ident: $ty:ty),* $(,)?) => {
        /// Every tool of the workbench, by name.
        #[derive(Debug, Default)]
        pub struct Tools {
            $(pub $field: $ty,)*
        }

        impl Tools {
            /// The tools' names, in the order they are listed.
            pub const NAMES: &[&str] = &[$(<$ty as Tool>::NAME),*];

            /// Applies a tool's action to the tool it belongs to. The tool is taken out while it
            /// acts, so that it sees the others (as [`Peers`]) but never itself.
            pub fn apply(&mut self, action: ToolAction, cx: &mut Cx) {
                $(
                    if action.is::<<$ty as Tool>::Action>() {
                        let Some(a) = action.downcast::<<$ty as Tool>::Action>() else { return };
                        let mut tool = std::mem::take(&mut self.$field);
                        tool.apply(a, cx, self);
                        self.$field = tool;
                        return;
                    }
                )*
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

            /// The tools' state for an offscreen copy of the workbench.
            pub fn copy_view(&self) -> Tools {
                Tools { $($field: self.$field.copy_view(),)* }
            }

            /// Draws the windows of the tools that have one.
            pub fn windows(&mut self, ctx: &egui::Context, show: &Show, actions: &mut Vec<Action>) {
                $(
                    if <$ty as Tool>::PLACE == Place::Window {
                        self.$field.window(ctx, show, actions);
                    }
                )*
            }

            fn at(&mut self, place: Place) -> Vec<&mut dyn Drawn> {
                let mut here: Vec<&mut dyn Drawn> = Vec::new();
                $(
                    if <$ty as Tool>::PLACE == place {
                        here.push(&mut self.$field);
                    }
                )*
                here
            }
        }

        impl Peers for Tools {
            fn session(&self, revision: u64) -> Session {
                let mut s = Session::default();
                $(self.$field.session(revision, &mut s);)*
                s
            }
        }
    };
}

tools! {
    bands: bands::BandsView,
    measurements: measurements::MeasureView,
    subdivision: subdivision::SubdivisionTool,
    relations: relations::RelationsView,
    locus: locus::LocusView,
    optimise: optimise::OptimiseView,
    tolerance: tolerance::ToleranceView,
    payload: payload::PayloadView,
    export: export::Export,
    steel: steel::SteelView,
    cohort: cohort::CohortView,
}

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
