//! Design-equations panel: the symbolic equations as the engineer writes them, each with its
//! current residual.

use crate::live::LiveAnalysis;
use crate::panels::{BAD, GOOD};

#[derive(Debug)]
pub struct EquationsPanel<'a> {
    pub live: &'a LiveAnalysis,
}

impl EquationsPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Design equations").on_hover_text(
            "The off-diagonal blocks of the stiffness matrix K_t: the design is balanced exactly when every one is 0",
        );
        let Some(summary) = &self.live.summary else { return };
        ui.label(egui::RichText::new("each = 0; residual in N·m").small());
        egui::ScrollArea::both().id_salt("equations_scroll").auto_shrink([false, false]).show(ui, |ui| {
            egui::Grid::new("equations_grid").num_columns(3).striped(true).spacing([12.0, 3.0]).show(ui, |ui| {
                for i in 0..self.live.names.len() {
                    ui.label(egui::RichText::new(&self.live.names[i]).monospace());
                    let (r, met) = (summary.residuals[i], summary.met[i]);
                    ui.label(egui::RichText::new(format!("{r:+.2e}")).monospace().color(if met { GOOD } else { BAD }))
                        .on_hover_text(if met { "met" } else { "not met: the design is unbalanced here" });
                    // Long equations scroll sideways; the whole one is in the tooltip too.
                    ui.label(egui::RichText::new(&self.live.texts[i]).monospace())
                        .on_hover_text(format!("{} = {} = 0", self.live.names[i], self.live.texts[i]));
                    ui.end_row();
                }
            });
        });
    }
}
