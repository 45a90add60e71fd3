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
                // Bands that leave their zero-free-length range somewhere in the workspace (a
                // banded spring's, or a subdivided spring's physical ones).
                let mut out_of_range: Vec<String> = self
                    .wb
                    .live
                    .band_checks
                    .iter()
                    .filter(|c| !c.within_zfls_range)
                    .map(|c| format!("spring {}", c.spring))
                    .collect();
                let mut steel_out: Vec<String> =
                    self.wb.live.steel.iter().filter(|c| !c.in_range()).map(|c| format!("spring {}", c.spring)).collect();
                for sc in &self.wb.tools.subdivision.live.scenes {
                    if sc.leaves.iter().any(|l| l.out_of_range) {
                        let list = if sc.steel { &mut steel_out } else { &mut out_of_range };
                        list.push(format!("spring {} (physical springs)", sc.spring));
                    }
                }
                // Steel springs by their own law: the design may balance with ideal springs and
                // not with them (a pulley's radius, a stock rate).
                let steel_off =
                    self.wb.live.steel_balance.as_ref().is_some_and(|r| !r.as_ref().is_ok_and(|b| b.balanced));
                let (text, color) = match (s.balanced, not_realisable.is_empty(), beyond.is_empty(), out_of_range.is_empty()) {
                    (false, ..) => ("UNBALANCED", BAD),
                    (true, false, ..) => ("NOT REALISABLE", WARN),
                    (true, true, false, _) => ("BALANCED · BANDS EXTRAPOLATED", WARN),
                    (true, true, true, false) => ("BALANCED · BANDS OUT OF RANGE", WARN),
                    (true, true, true, true) if !steel_out.is_empty() => ("BALANCED · STEEL SPRING OUT OF RANGE", WARN),
                    (true, true, true, true) if steel_off => ("BALANCED IDEALLY · NOT WITH ITS STEEL SPRINGS", WARN),
                    (true, true, true, true) => ("BALANCED", GOOD),
                };
                let badge = egui::RichText::new(text).strong().color(egui::Color32::WHITE);
                egui::Frame::new().fill(color).inner_margin(egui::Margin::symmetric(6, 1)).corner_radius(3).show(ui, |ui| {
                    ui.label(badge)
                }).inner.on_hover_text(
                    "Balanced when every design equation is met and the energy, computed from the geometry at 512 random poses, is constant",
                );
                use poise_core::units::Unit;
                ui.label(format!(
                    "energy spread {} · max joint torque {} · max residual {}",
                    Unit::Energy.residual(s.energy.energy_spread),
                    Unit::Torque.residual(s.energy.max_joint_torque),
                    Unit::Torque.residual(s.max_residual)
                ))
                .on_hover_text(format!(
                    "energy scale {}; analysis took {:.2} ms",
                    Unit::Energy.show(s.energy.energy_scale),
                    self.wb.live.compute_time.as_secs_f64() * 1e3
                ));
                if s.balanced && !not_realisable.is_empty() {
                    ui.colored_label(WARN, format!("balanced but not realisable: {}", not_realisable.join(", ")));
                } else if s.balanced && !beyond.is_empty() {
                    ui.colored_label(WARN, format!("band law extrapolated: {}", beyond.join("; ")));
                } else if s.balanced && !out_of_range.is_empty() {
                    ui.colored_label(
                        WARN,
                        format!("bands leave their zero-free-length range: {}", out_of_range.join(", ")),
                    );
                } else if s.balanced && !steel_out.is_empty() {
                    ui.colored_label(
                        WARN,
                        format!(
                            "steel springs out of their zero-free-length range or not buildable (the Subdivision tab says why): {}",
                            steel_out.join(", ")
                        ),
                    );
                } else if s.balanced && steel_off {
                    let why = match &self.wb.live.steel_balance {
                        Some(Ok(b)) => format!(
                            "with its steel springs: energy spread {} (the Steel springs tab says why)",
                            Unit::Energy.residual(b.energy_spread_j)
                        ),
                        Some(Err(e)) => format!("the steel check could not run: {e}"),
                        None => String::new(),
                    };
                    ui.colored_label(WARN, why);
                }
            }
            // The message takes the room that is left, elided, with the whole text on hover: it
            // never runs over the readout.
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                let m = &self.wb.message;
                if !m.text.is_empty() {
                    let t = egui::RichText::new(&m.text);
                    // An elided label shows its whole text on hover by itself (one tooltip).
                    ui.add(egui::Label::new(if m.is_error { t.color(BAD) } else { t }).truncate());
                }
            });
        });
    }
}
