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
        // Each equation wraps at the panel's width (scrolling down when there are many), beside
        // its name and residual; the whole one is in the tooltip too.
        egui::ScrollArea::vertical().id_salt("equations_scroll").auto_shrink([false, false]).show(ui, |ui| {
            for i in 0..self.live.names.len() {
                let (r, met) = (summary.residuals[i], summary.met[i]);
                ui.horizontal_top(|ui| {
                    ui.add_sized([62.0, 16.0], egui::Label::new(egui::RichText::new(&self.live.names[i]).monospace()));
                    ui.add_sized(
                        [92.0, 16.0],
                        egui::Label::new(
                            egui::RichText::new(poise_core::units::Unit::Torque.residual(r))
                                .monospace()
                                .color(if met { GOOD } else { BAD }),
                        ),
                    )
                    .on_hover_text(if met {
                        "met"
                    } else {
                        "not met: the design is unbalanced here"
                    });
                    ui.add(egui::Label::new(egui::RichText::new(&self.live.texts[i]).monospace()).wrap())
                        .on_hover_text(format!("{} = {} = 0", self.live.names[i], self.live.texts[i]));
                });
            }
        });
    }
}
