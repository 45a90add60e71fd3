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
    pub sub: Option<&'a crate::tools::subdivision::live::SubScene>,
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
        if let Some(j) = self.view.selection.spring() {
            realise_as(ui, self.doc, j, self.actions);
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
pub fn limb_cuts(sub: &crate::tools::subdivision::live::SubScene) -> Vec<String> {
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

/// "Realise as": how spring `j` is made (ideal, bands, a steel spring, or subdivided), the
/// choice of another, and the steel spring's numbers when it is one.
fn realise_as(ui: &mut egui::Ui, doc: &Document, j: usize, actions: &mut Vec<Action>) {
    use crate::commands::Command;
    use crate::tools::bands::BandsAction;
    use crate::tools::steel::SteelAction;
    use crate::tools::steel::{coil_lines, coil_name, realisation};
    ui.add_space(4.0);
    let now = realisation(doc, j);
    ui.label("Realise as");
    ui.horizontal_wrapped(|ui| {
        if ui
            .selectable_label(now == "ideal", "ideal")
            .on_hover_text("An ideal zero-free-length spring of rate k (what the design equations assume)")
            .clicked()
            && now != "ideal"
        {
            actions.push(SteelAction::MakeIdeal(j).into());
        }
        if ui
            .selectable_label(now == "bands", "bands")
            .on_hover_text("Rubber bands of a fitted material: the Bands tab assigns them")
            .clicked()
        {
            actions.push(BandsAction::ForSpring(j).into());
            actions.push(Action::Command(Command::ViewBands));
        }
        if ui
            .selectable_label(now == "steel spring", "steel spring")
            .on_hover_text(
                "A helical extension spring behind a wire and pulley: the Steel springs tab sizes or picks one",
            )
            .clicked()
        {
            actions.push(SteelAction::RealiseAsSteel(j).into());
            actions.push(Action::Command(Command::ViewSteel));
        }
        if now == "subdivided" {
            ui.label(egui::RichText::new("subdivided").strong())
                .on_hover_text("Several physical springs: the Subdivision tab");
        }
    });
    if let Some(c) = doc.spring_coil(j) {
        ui.label(egui::RichText::new(coil_name(c)).strong());
        for line in coil_lines(c) {
            ui.label(line);
        }
    }
}
