//! Status bar: the balance badge (balanced or not, with the energy spread and the largest
//! residual joint torque) and the last message.

use crate::panels::{BAD, GOOD, WARN};
use crate::workbench::Workbench;

#[derive(Debug)]
pub struct StatusBar<'a> {
    pub wb: &'a Workbench,
}

impl StatusBar<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            if let Some(s) = &self.wb.live.summary {
                // Balanced is a success only when every spring can be built and every band law is
                // used within the stretch it was fitted to.
                let not_realisable = poise_core::balanced::not_realisable(self.wb.doc.design());
                let beyond = poise_core::bands::material::extrapolations(&self.wb.live.band_checks);
                let (text, color) = match (s.balanced, not_realisable.is_empty(), beyond.is_empty()) {
                    (false, _, _) => ("UNBALANCED", BAD),
                    (true, false, _) => ("NOT REALISABLE", WARN),
                    (true, true, false) => ("BALANCED · BANDS EXTRAPOLATED", WARN),
                    (true, true, true) => ("BALANCED", GOOD),
                };
                let badge = egui::RichText::new(text).strong().color(egui::Color32::WHITE);
                egui::Frame::new().fill(color).inner_margin(egui::Margin::symmetric(6, 1)).corner_radius(3).show(ui, |ui| {
                    ui.label(badge)
                }).inner.on_hover_text(
                    "Balanced when every design equation is met and the energy, computed from the geometry at 512 random poses, is constant",
                );
                ui.label(format!(
                    "energy spread {:.2e} J · max joint torque {:.2e} N·m · max residual {:.2e} N·m",
                    s.energy.energy_spread, s.energy.max_joint_torque, s.max_residual
                ))
                .on_hover_text(format!(
                    "energy scale {:.3e} J; analysis took {:.2} ms",
                    s.energy.energy_scale,
                    self.wb.live.compute_time.as_secs_f64() * 1e3
                ));
                if s.balanced && !not_realisable.is_empty() {
                    ui.colored_label(WARN, format!("balanced but not realisable: {}", not_realisable.join(", ")));
                } else if s.balanced && !beyond.is_empty() {
                    ui.colored_label(WARN, format!("band law extrapolated: {}", beyond.join("; ")));
                }
            }
            // The message takes the room that is left, elided, with the whole text on hover: it
            // never runs over the readout.
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                let m = &self.wb.message;
                if !m.text.is_empty() {
                    let t = egui::RichText::new(&m.text);
                    ui.add(egui::Label::new(if m.is_error { t.color(BAD) } else { t }).truncate())
                        .on_hover_text(&m.text);
                }
            });
        });
    }
}
