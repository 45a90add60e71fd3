//! Arm panel: an arm-support project's own parameters in a form beside the editor, its two
//! balance errors, solving for the masses, and the adjustment for an arm of unknown mass.

use poise_core::arm::design::{ArmDesign, ArmParam};
use poise_core::units::Unit;

use crate::action::Action;
use crate::document::Document;
use crate::panels::{BAD, GOOD};

/// Lift errors typed by the engineer (N), for the adjustment rule.
#[derive(Debug, Clone, Default)]
pub struct ArmView {
    pub lift_error_upper_n: f64,
    pub lift_error_lower_n: f64,
    /// The Patient section (issue 26).
    pub patient: crate::panels::patient::PatientView,
}

#[derive(Debug)]
pub struct ArmPanel<'a> {
    pub doc: &'a Document,
    /// The linkage's live balance (the status bar's numbers).
    pub live: &'a crate::live::LiveAnalysis,
    pub view: &'a mut ArmView,
    pub actions: &'a mut Vec<Action>,
}

/// (name, unit, what) of the form's fields; lengths in mm, α in degrees.
const FIELDS: [(ArmParam, Unit, &str); 11] = [
    (ArmParam::F, Unit::Ratio, "k1/(k1 + k2)"),
    (ArmParam::K, Unit::Stiffness, "total stiffness"),
    (ArmParam::B, Unit::Length, "distance between the lower-arm attachments"),
    (ArmParam::C, Unit::Length, "distance between the fixed-world attachments"),
    (ArmParam::D, Unit::Length, "height of the force-free point above the shoulder"),
    (ArmParam::L, Unit::Length, "upper-arm length"),
    (ArmParam::S1, Unit::Length, "upper-arm centre of mass from the shoulder"),
    (ArmParam::S2, Unit::Length, "lower-arm centre of mass from the elbow"),
    (ArmParam::M1, Unit::Mass, "upper-arm mass"),
    (ArmParam::M2, Unit::Mass, "lower-arm mass"),
    (ArmParam::Alpha, Unit::Angle, "rotation of the attachments (0: balanced out of the plane too)"),
];

impl ArmPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let Some(spec) = self.doc.arm() else { return };
        let Ok(arm) = spec.design() else { return };
        ui.heading("Arm support");
        egui::Grid::new("arm_form").num_columns(2).spacing([8.0, 2.0]).show(ui, |ui| {
            for (param, unit, what) in FIELDS {
                // Where the arm's name differs from the linkage's, both are shown.
                let text = match linkage_name(param) {
                    Some(other) => format!("{param} ({other})"),
                    None => param.to_string(),
                };
                let l = ui.label(egui::RichText::new(text).monospace()).on_hover_text(what);
                let factor = unit.factor();
                let mut v = arm.get(param) * factor;
                let r = ui
                    .add(crate::panels::drag(&mut v, unit).speed(if factor > 1.0 { 0.5 } else { 0.01 }))
                    .labelled_by(l.id)
                    .on_hover_text(what);
                if r.changed() && v.is_finite() {
                    self.actions.push(Action::SetArm(param, v / factor));
                }
                ui.end_row();
            }
        });
        // The form describes the linkage only while the linkage follows it; an edit in the
        // editor (a dragged attachment) leaves it, and then the linkage's own balance is shown.
        let deviation = arm.linkage_deviation(self.doc.design()).unwrap_or_default();
        if deviation.is_empty() {
            let e = arm.balance_error();
            ui.label("Balance error of the design equations:");
            let met = e.met(arm.get(ArmParam::K));
            for ((limb, err), ok) in [("upper arm", e.upper), ("lower arm", e.lower)].into_iter().zip(met) {
                ui.colored_label(
                    if ok { GOOD } else { BAD },
                    format!("{limb}: {}", poise_core::units::Unit::Torque.residual(err)),
                );
            }
        } else {
            ui.colored_label(
                BAD,
                format!(
                    "The linkage was edited away from these arm parameters ({}): the form no longer describes it.",
                    deviation.join(", ")
                ),
            );
            if let Some(s) = &self.live.summary {
                for (i, t) in s.energy.joint_torques.iter().enumerate() {
                    let joint = if i == 0 { "shoulder J1" } else { "elbow J2" };
                    let ok = s.balanced;
                    ui.colored_label(
                        if ok { GOOD } else { BAD },
                        format!(
                            "{joint}: residual torque up to {} (the linkage's)",
                            poise_core::units::Unit::Torque.residual(*t)
                        ),
                    );
                }
            }
            if ui.button("Rebuild the linkage from the arm parameters").clicked() {
                self.actions.push(Action::SetArm(ArmParam::F, arm.get(ArmParam::F)));
            }
        }
        if ui.button("Solve masses").on_hover_text("m1 and m2 from the two design equations").clicked() {
            self.actions.push(Action::SolveArm(vec![ArmParam::M1, ArmParam::M2]));
        }
        ui.separator();
        ui.label(egui::RichText::new("Adjust for an arm of unknown mass").strong());
        egui::Grid::new("arm_adjust").num_columns(2).show(ui, |ui| {
            for (label, v, tip) in [
                ("lift error, upper", &mut self.view.lift_error_upper_n, "Extra upward force needed at the elbow (N)"),
                (
                    "lift error, lower",
                    &mut self.view.lift_error_lower_n,
                    "Extra upward force needed at the lower arm's centre of mass (N)",
                ),
            ] {
                let l = ui.label(label);
                ui.add(crate::panels::drag(v, Unit::Force).speed(0.05)).labelled_by(l.id).on_hover_text(tip);
                ui.end_row();
            }
        });
        let adj = arm.adjustments(self.view.lift_error_upper_n, self.view.lift_error_lower_n);
        let mm = |v: f64| Unit::Length.signed(v * 1e-3);
        ui.label(format!(
            "change d by {}; lower arm: b by {} or c by {}",
            mm(adj.delta_d_mm),
            mm(adj.delta_b_mm),
            mm(adj.delta_c_mm)
        ));
        if arm.get(ArmParam::Alpha) != 0.0 {
            ui.colored_label(BAD, "α ≠ 0: balanced in the plane only, not out of it");
        }
        ui.separator();
        let open = egui::CollapsingHeader::new(egui::RichText::new("Patient").strong())
            .id_salt("patient_section")
            .default_open(self.view.patient.open)
            .show(ui, |ui| {
                crate::panels::patient::PatientSection { view: &mut self.view.patient, actions: self.actions }.ui(ui)
            });
        self.view.patient.open = !open.fully_closed();
    }
}

/// The linkage's name of an arm parameter that is one parameter there too.
pub fn linkage_name(p: ArmParam) -> Option<&'static str> {
    match p {
        ArmParam::L => Some("link 2: L2"),
        ArmParam::S1 => Some("link 2: sx2"),
        ArmParam::S2 => Some("link 3: sx3"),
        ArmParam::M1 => Some("link 2: m2"),
        ArmParam::M2 => Some("link 3: m3"),
        _ => None,
    }
}

/// The arm with one parameter changed.
pub fn with_param(arm: &ArmDesign, p: ArmParam, v: f64) -> Option<ArmDesign> {
    let mut a = arm.clone();
    a.set(p, v).ok()?;
    Some(a)
}
