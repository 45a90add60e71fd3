//! Parameters panel: every parameter with its value and a known/unknown toggle, and Solve.

use poise_core::Param;

use crate::action::Action;
use crate::commands::Command;
use crate::document::Document;
use crate::panels::param_row;

#[derive(Debug)]
pub struct ParametersPanel<'a> {
    pub doc: &'a Document,
    pub diagnosis: &'a [String],
    /// Free unknowns of an under-determined solve: a click marks one known.
    pub free: &'a [Param],
    /// Starting points tried so far, while a solve runs.
    pub progress: Option<usize>,
    pub actions: &'a mut Vec<Action>,
}

impl ParametersPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Parameters");
        ui.horizontal(|ui| {
            let solving = self.progress.is_some();
            let b = ui
                .add_enabled(!solving, egui::Button::new(Command::Solve.label()))
                .on_hover_text(Command::Solve.tooltip());
            if b.clicked() {
                self.actions.push(Action::Command(Command::Solve));
            }
            if let Some(n) = self.progress {
                ui.spinner();
                ui.label(format!("solving… {n} starts"));
            } else {
                let u = self.doc.unknowns();
                ui.label(format!("{} unknown{}", u.len(), if u.len() == 1 { "" } else { "s" }))
                    .on_hover_text("Tick the box beside a parameter to solve for it");
            }
        });
        for line in self.diagnosis {
            ui.add(egui::Label::new(line.as_str()).wrap());
        }
        if !self.free.is_empty() {
            ui.horizontal_wrapped(|ui| {
                for p in self.free {
                    if ui.button(format!("keep {p}")).on_hover_text(format!("Keep {p} at its value (known)")).clicked()
                    {
                        self.actions.push(Action::SetUnknown(*p, false));
                    }
                }
            });
        }
        ui.separator();
        let design = self.doc.design();
        let linkage = design.linkage();
        egui::ScrollArea::vertical().auto_shrink([false, false]).show(ui, |ui| {
            let grid = |ui: &mut egui::Ui, id: String, params: Vec<Param>, actions: &mut Vec<Action>| {
                egui::Grid::new(id).num_columns(3).striped(true).spacing([8.0, 2.0]).show(ui, |ui| {
                    for p in params {
                        param_row(ui, self.doc, p, true, actions);
                    }
                });
            };
            ui.horizontal(|ui| {
                ui.label(egui::RichText::new("name · value · known or unknown (click to switch)").small().weak());
            });
            ui.label(egui::RichText::new("World").strong());
            grid(ui, "params_world".into(), vec![Param::G], self.actions);
            for u in 2..=linkage.links() {
                ui.label(egui::RichText::new(format!("Link {u}")).strong());
                grid(
                    ui,
                    format!("params_link{u}"),
                    vec![Param::L(u), Param::M(u), Param::Sx(u), Param::Sy(u)],
                    self.actions,
                );
            }
            for (i, s) in linkage.springs().iter().enumerate() {
                let j = i + 1;
                ui.label(egui::RichText::new(format!("Spring {j}  (link {} to link {})", s.from, s.to)).strong());
                grid(
                    ui,
                    format!("params_spring{j}"),
                    vec![Param::K(j), Param::Ax(j), Param::Ay(j), Param::Bx(j), Param::By(j)],
                    self.actions,
                );
            }
        });
    }
}
