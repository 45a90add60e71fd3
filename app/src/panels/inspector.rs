//! Inspector: the selected element's parameters as editable numbers with units.

use poise_core::Param;

use crate::action::Action;
use crate::document::Document;
use crate::panels::param_row;
use crate::view::{End, Selection, ViewState};

#[derive(Debug)]
pub struct Inspector<'a> {
    pub doc: &'a Document,
    pub live: &'a crate::live::LiveAnalysis,
    pub view: &'a ViewState,
    /// The selected spring's subdivision at this pose, when it is subdivided.
    pub sub: Option<&'a crate::scene::SubScene>,
    /// The ways the tools offer to make the selected spring.
    pub realisations: Vec<crate::tools::Realisation>,
    pub actions: &'a mut Vec<Action>,
}

impl Inspector<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Inspector");
        let linkage = self.doc.design().linkage();
        let (title, params): (String, Vec<Param>) = match self.view.selection {
            Selection::None => {
                ui.label("Click a link, a spring, an attachment point or a centre of mass to inspect it.");
                return;
            }
            Selection::Link(u) => (format!("Link {u}"), vec![Param::L(u), Param::M(u), Param::Sx(u), Param::Sy(u)]),
            Selection::Com(u) => (format!("Centre of mass of link {u}"), vec![Param::M(u), Param::Sx(u), Param::Sy(u)]),
            Selection::Spring(j) => {
                let s = linkage.springs()[j - 1];
                (
                    format!("Spring {j}: link {} to link {}", s.from, s.to),
                    vec![Param::K(j), Param::Ax(j), Param::Ay(j), Param::Bx(j), Param::By(j)],
                )
            }
            Selection::Attachment(j, End::A) => {
                let s = linkage.springs()[j - 1];
                (format!("A{j}: spring {j} on link {}", s.from), vec![Param::Ax(j), Param::Ay(j), Param::K(j)])
            }
            Selection::Attachment(j, End::B) => {
                let s = linkage.springs()[j - 1];
                (format!("B{j}: spring {j} on link {}", s.to), vec![Param::Bx(j), Param::By(j), Param::K(j)])
            }
        };
        ui.label(egui::RichText::new(title).strong());
        // Why the editor marks it.
        let marks = match self.view.selection {
            Selection::Link(u) => self.live.marks(u, true),
            Selection::Spring(j) | Selection::Attachment(j, _) => self.live.marks(j, false),
            _ => Vec::new(),
        };
        for m in marks {
            use crate::live::MarkKind;
            let color = match m.kind {
                MarkKind::Unmet => crate::panels::BAD,
                MarkKind::OutOfRange => crate::panels::OUT_OF_RANGE,
                MarkKind::Note => crate::panels::WARN,
            };
            ui.colored_label(color, m.text);
        }
        if let Some(sub) = self.sub {
            for line in limb_cuts(sub) {
                ui.colored_label(crate::panels::CUTS_LIMB, line);
            }
        }
        egui::Grid::new("inspector_grid").num_columns(3).spacing([8.0, 2.0]).show(ui, |ui| {
            for p in params {
                param_row(ui, self.doc, p, true, self.actions);
            }
        });
        if self.view.selection.spring().is_some() {
            realise_as(ui, &self.realisations, self.actions);
        }
        if let Some(j) = self.view.selection.spring()
            && ui.button(format!("Remove spring {j}")).on_hover_text("Remove this spring (undoable)").clicked()
        {
            self.actions.push(Action::RemoveSpring(j));
        }
    }
}

/// Why a subdivided spring's physical springs are drawn magenta: which leaf, which limb, by how
/// much (here and at worst over the workspace), and what to do when an end lies inside the limb.
pub fn limb_cuts(sub: &crate::scene::SubScene) -> Vec<String> {
    use poise_core::units::Unit;
    let mut out = Vec::new();
    for (i, l) in sub.leaves.iter().enumerate() {
        if !crate::panels::leaf_cuts(l) {
            continue;
        }
        let limb = l.nearest_limb.as_deref().unwrap_or("the limb");
        let here = match l.clearance_now_m {
            Some(c) if c < 0.0 => format!("cuts {limb} by {} here", Unit::Length.show(-c)),
            Some(c) => format!("clears {limb} by {} here", Unit::Length.show(c)),
            None => String::new(),
        };
        let worst = match l.min_clearance_ws_m {
            Some(c) if c < 0.0 => format!("by {} at worst over the workspace", Unit::Length.show(-c)),
            _ => String::new(),
        };
        let joined = [here, worst].into_iter().filter(|x| !x.is_empty()).collect::<Vec<_>>().join(", ");
        out.push(format!("magenta: physical spring {} (k = {}) {joined}", i + 1, Unit::Stiffness.show(l.k)));
        for (end, inside) in ["P", "Q"].iter().zip(l.ends_inside) {
            if inside {
                out.push(format!(
                    "    its end {end} lies inside {limb}, so it cuts in every pose: attach it outside the limb (further than the limb's radius from its axis), or make the limb thinner"
                ));
            }
        }
    }
    out
}

/// "Realise as": how the selected spring is made (ideal, bands, a steel spring, or subdivided)
/// and the choice of another, as the tools offer them.
fn realise_as(ui: &mut egui::Ui, choices: &[crate::tools::Realisation], actions: &mut Vec<Action>) {
    ui.add_space(4.0);
    ui.label("Realise as");
    ui.horizontal_wrapped(|ui| {
        for c in choices {
            if ui.selectable_label(c.chosen, c.label).on_hover_text(c.tip).clicked() {
                actions.extend(c.then.iter().cloned());
            }
        }
    });
}
