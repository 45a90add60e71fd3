//! Pose panel: one angle slider per joint and the animate toggle. The pose is view state: it
//! never changes the design.

use crate::action::Action;
use crate::commands::Command;
use crate::view::{ViewState, default_pose_deg};

#[derive(Debug)]
pub struct PosePanel<'a> {
    pub view: &'a ViewState,
    pub actions: &'a mut Vec<Action>,
}

impl PosePanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Pose");
        egui::Grid::new("pose_grid").num_columns(2).show(ui, |ui| {
            for (i, deg) in self.view.joint_deg.iter().enumerate() {
                let j = i + 1;
                let name = ui
                    .label(format!("J{j}"))
                    .on_hover_text(format!("Joint J{j}: angle of link {} relative to link {j}", j + 1));
                let mut v = *deg;
                let r = ui
                    .add(egui::Slider::new(&mut v, -180.0..=180.0).suffix("°").custom_formatter(|x, _| {
                        poise_core::units::fixed(x, poise_core::units::Unit::Angle.decimals())
                    }))
                    .labelled_by(name.id)
                    .on_hover_text("Drag to pose the linkage; a balanced design stays put in every pose");
                if r.changed() {
                    self.actions.push(Action::SetJoint(j, v));
                }
                ui.end_row();
            }
        });
        ui.horizontal(|ui| {
            let mut animate = self.view.animation.on;
            if ui
                .checkbox(&mut animate, Command::ToggleAnimate.label())
                .on_hover_text(Command::ToggleAnimate.tooltip())
                .changed()
            {
                self.actions.push(Action::Command(Command::ToggleAnimate));
            }
            if ui.button("Reset pose").on_hover_text("Back to the default pose").clicked() {
                for (i, d) in default_pose_deg(self.view.joint_deg.len() + 1).into_iter().enumerate() {
                    self.actions.push(Action::SetJoint(i + 1, d));
                }
            }
        });
    }
}
