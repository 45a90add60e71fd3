//! Energy plot: spring, gravity and total potential energy against one joint's angle over a full
//! turn (other joints at the current pose), and the residual torque at that joint.

use egui_plot::{Legend, Line, LineStyle, PlotPoints, VLine};

use crate::action::Action;
use crate::live::LiveAnalysis;
use crate::view::ViewState;

#[derive(Debug)]
pub struct EnergyPanel<'a> {
    pub live: &'a LiveAnalysis,
    pub view: &'a ViewState,
    pub actions: &'a mut Vec<Action>,
}

/// The energy curves' colours, in the plot and in its key.
const SPRING_J: egui::Color32 = egui::Color32::from_rgb(214, 39, 40);
const GRAVITY_J: egui::Color32 = egui::Color32::from_rgb(31, 119, 180);
const TOTAL_J: egui::Color32 = egui::Color32::from_rgb(44, 160, 44);

fn series(x: &[f64], y: &[f64]) -> PlotPoints<'static> {
    PlotPoints::from(x.iter().zip(y).map(|(a, b)| [a.to_degrees(), *b]).collect::<Vec<[f64; 2]>>())
}

impl EnergyPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let joints = self.view.joint_deg.len();
        ui.horizontal(|ui| {
            ui.heading("Energy");
            let label = ui.label("sweep");
            let mut j = self.live.sweep_joint;
            egui::ComboBox::from_id_salt("sweep_joint")
                .selected_text(format!("J{j}"))
                .show_ui(ui, |ui| {
                    for k in 1..=joints {
                        ui.selectable_value(&mut j, k, format!("J{k}"));
                    }
                })
                .response
                .labelled_by(label.id)
                .on_hover_text("The joint swept through a full turn; the others stay at the current pose");
            if j != self.live.sweep_joint {
                self.actions.push(Action::SetSweepJoint(j));
            }
        });
        let s = &self.live.sweep;
        if s.angle_rad.is_empty() {
            ui.label("No joint to sweep.");
            return;
        }
        let current = self.view.joint_deg.get(self.live.sweep_joint - 1).copied().unwrap_or(0.0);
        let h = (ui.available_height() - 24.0).max(120.0);
        // A balanced design's residual torque is rounding noise: show it against the size of the
        // energies (J per radian) so that a flat line looks flat.
        let torque_floor = self.live.summary.as_ref().map_or(1.0, |s| (0.05 * s.energy.energy_scale).max(1e-3));
        // The key above the plot, not over the curves (a short plot has no room for it).
        ui.horizontal_wrapped(|ui| {
            for (name, colour) in [("spring", SPRING_J), ("gravity", GRAVITY_J), ("total", TOTAL_J)] {
                ui.colored_label(colour, egui::RichText::new(format!("— {name}")).small());
            }
        });
        crate::panels::plot("energy_plot")
            .height(h * 0.62 - 16.0)
            .x_axis_label(format!("J{} angle (°)", self.live.sweep_joint))
            .y_axis_label("energy (J)")
            .y_axis_min_width(48.0)
            .allow_scroll(false)
            .show(ui, |p| {
                p.line(Line::new("spring", series(&s.angle_rad, &s.spring_j)).width(1.5).color(SPRING_J));
                p.line(Line::new("gravity", series(&s.angle_rad, &s.gravity_j)).width(1.5).color(GRAVITY_J));
                p.line(Line::new("total", series(&s.angle_rad, &s.total_j)).width(2.5).color(TOTAL_J));
                p.vline(VLine::new("", current).style(LineStyle::dashed_loose()));
            });
        crate::panels::plot("torque_plot")
            .height(h * 0.38)
            .legend(Legend::default().text_style(egui::TextStyle::Small).background_alpha(0.6))
            .x_axis_label(format!("J{} angle (°)", self.live.sweep_joint))
            .y_axis_label("torque (N·m)")
            .allow_scroll(false)
            .include_y(-torque_floor)
            .include_y(torque_floor)
            .y_axis_min_width(48.0)
            .show(ui, |p| {
                p.line(Line::new("residual torque", series(&s.angle_rad, &s.torque_nm)).width(1.5));
                p.vline(VLine::new("", current).style(LineStyle::dashed_loose()));
            });
    }
}
