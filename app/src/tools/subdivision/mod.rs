//! The Subdivision tab: each spring's subdivision (scheme, limbs, workspace) edited, its
//! physical springs checked over the workspace on a worker thread ([`live`]), drawn beside the
//! editor, in cross-section and in 3D.

pub mod action;
pub use action::SubdivisionAction;
pub mod live;
mod panel;
mod section;
mod view3d;

use crate::action::Action;
use crate::document::Document;
use crate::tools::{Cx, Place, Show, Tool};
use crate::undo::SubdivisionState;
use live::SubdivisionLive;

/// What the Subdivision tab shows (not part of the project).
#[derive(Debug, Clone, PartialEq)]
pub struct SubView {
    /// The spring being subdivided (1-based).
    pub spring: usize,
    /// The selected node of its tree (element indices from the root).
    pub path: Vec<usize>,
    /// Where along the working line the cross-section is taken (0 at P, 1 at Q).
    pub section_fraction: f64,
    pub camera: Orbit,
}

impl Default for SubView {
    fn default() -> Self {
        SubView { spring: 1, path: Vec::new(), section_fraction: 0.3, camera: Orbit::default() }
    }
}

pub use crate::gpu3d::Orbit;

/// The Subdivision tool: what the tab shows and the live workspace check.
#[derive(Debug, Clone, Default)]
pub struct SubdivisionTool {
    pub view: SubView,
    pub live: SubdivisionLive,
}

impl Tool for SubdivisionTool {
    type Action = SubdivisionAction;
    const NAME: &'static str = "subdivision";
    const PLACE: Place = Place::Tab(crate::view::Tab::Subdivision);

    fn overlay<'a>(&'a self, _: &Document, _: &crate::view::ViewState, into: &mut crate::tools::Overlay<'a>) {
        into.subdivisions = &self.live.scenes;
    }

    fn realisations(&self, doc: &Document, spring: usize, into: &mut Vec<crate::tools::Realisation>) {
        if doc.realisation(spring) == "subdivided" {
            into.push(crate::tools::Realisation {
                order: 3,
                label: "subdivided",
                tip: "Several physical springs: the Subdivision tab",
                chosen: true,
                then: vec![Action::Command(crate::commands::Command::ViewSubdivision)],
            });
        }
    }

    fn panel_ui(&mut self, panel: crate::action::PanelKind, ui: &mut egui::Ui, gpu_3d: bool) -> bool {
        match panel {
            crate::action::PanelKind::Section => self.section_ui(ui),
            crate::action::PanelKind::View3d => self.view3d_ui(ui, gpu_3d),
            _ => return false,
        }
        true
    }

    fn apply(&mut self, action: SubdivisionAction, cx: &mut Cx) {
        let SubdivisionAction::Set(label, state) = action;
        set_subdivision(&label, *state, cx);
    }

    fn refresh(&mut self, cx: &mut Cx) {
        self.live.update(cx.doc, &cx.live.pose_rad, (self.view.spring, &self.view.path));
    }

    fn wait(&mut self, cx: &mut Cx) {
        self.live.wait(cx.doc);
    }

    fn busy(&self) -> bool {
        self.live.progress().is_some()
    }

    /// The old project's springs must never be drawn on the new one.
    fn forget(&mut self) {
        self.live = Default::default();
    }

    /// The panel on the left and the cross-section and 3D view at the foot; the editor (the
    /// tab's host draws it) takes the rest.
    fn ui(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        crate::panels::controls_panel(ui, "subdivision_panel", 440.0).show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| self.panel(ui, show, actions));
        });
        let h = ui.available_height();
        egui::Panel::bottom("subdivision_views")
            .frame(crate::panels::bare_side(ui))
            .resizable(true)
            .default_size(0.45 * h)
            .show(ui, |ui| {
                ui.columns(2, |cols| {
                    self.section_ui(&mut cols[0]);
                    self.view3d_ui(&mut cols[1], show.gpu_3d);
                });
            });
    }
}

/// A new subdivision state, checked as a project would be on load: a state that would make the
/// project invalid is refused with the reason and changes nothing.
fn set_subdivision(label: &str, state: SubdivisionState, cx: &mut Cx) {
    let linkage = cx.doc.design().linkage();
    let valid = poise_core::subdivision::spec::validate_subdivisions(
        &state.subdivisions,
        &state.limbs,
        state.workspace.as_ref(),
        linkage.links(),
        linkage.springs().len(),
        cx.doc.project().stock(),
    );
    match valid {
        Ok(()) => cx.doc.set_subdivision(label, state),
        Err(e) => cx.error(format!("Cannot {label}: {e}")),
    }
}
