//! The Arm form's Patient section (issue 26): the person (sex, body mass, the lengths and masses
//! measured, a mass factor), the table's values it gives, the arm parameters and the adjustment
//! that balances them on this frame within its travel, and a button that fits the arm to them.
//!
//! The fit is computed into [`PatientView::preview`] when the inputs or the project change (a
//! plain [`PatientReport`]), then drawn.

use poise_core::arm::design::ArmParam;
use poise_core::arm::patient::{AdjustPair, Patient, PatientReport, Segment, Sex};
use poise_core::units::Unit;

use crate::action::Action;
use crate::document::Document;
use crate::panels::{BAD, GOOD};

/// The person typed into the section (lengths in mm, masses in kg at this edge).
#[derive(Debug, Clone, PartialEq)]
pub struct PatientForm {
    pub sex: Sex,
    pub body_mass_kg: f64,
    /// Measured (`Some`) or estimated by the table (`None`): upper arm, forearm, hand (mm).
    pub lengths_mm: [Option<f64>; 3],
    pub masses_kg: [Option<f64>; 3],
    pub mass_factor: f64,
    /// b or c, adjusted with d.
    pub lower: ArmParam,
}

impl Default for PatientForm {
    fn default() -> Self {
        PatientForm {
            sex: Sex::Male,
            body_mass_kg: 40.0,
            lengths_mm: [None; 3],
            masses_kg: [None; 3],
            mass_factor: 1.0,
            lower: ArmParam::B,
        }
    }
}

impl PatientForm {
    /// The form of a stored patient.
    pub fn of(f: &poise_core::arm::patient::FittedTo) -> PatientForm {
        let p = &f.patient;
        PatientForm {
            sex: p.sex,
            body_mass_kg: p.body_mass_kg,
            lengths_mm: p.lengths_m.map(|l| l.map(|v| v * 1e3)),
            masses_kg: p.masses_kg,
            mass_factor: p.mass_factor,
            lower: f.pair().map_or(ArmParam::B, |p| p.lower),
        }
    }

    pub fn patient(&self) -> Patient {
        Patient {
            id: String::new(),
            sex: self.sex,
            body_mass_kg: self.body_mass_kg,
            lengths_m: self.lengths_mm.map(|l| l.map(|v| v * 1e-3)),
            masses_kg: self.masses_kg,
            mass_factor: self.mass_factor,
        }
    }

    pub fn pair(&self) -> AdjustPair {
        AdjustPair { lower: self.lower }
    }
}

/// The section's state: the form, and its fit for the project's revision.
#[derive(Debug, Clone, Default)]
pub struct PatientView {
    pub open: bool,
    pub form: PatientForm,
    /// The form filled from the project's stored patient (once per project revision it changed).
    pub loaded_for: Option<u64>,
    /// (project revision, form) → the fit or why not.
    pub preview: Option<(u64, PatientForm, Result<PatientReport, String>)>,
}

impl PatientView {
    /// Fits the form's person to the document's frame where the inputs or the project changed.
    pub fn refresh(&mut self, doc: &Document) {
        if self.loaded_for.is_none()
            && let Some(f) = doc.arm().and_then(|a| a.patient.as_ref())
        {
            self.form = PatientForm::of(f);
        }
        self.loaded_for = Some(doc.revision());
        let fresh = self.preview.as_ref().is_some_and(|(r, f, _)| *r == doc.revision() && *f == self.form);
        if fresh {
            return;
        }
        let fit = (|| -> Result<PatientReport, String> {
            let spec = doc.arm().ok_or("not an arm-support project")?;
            let arm = spec.design().map_err(|e| e.to_string())?;
            let l3 = doc.design().get(poise_core::Param::L(3));
            poise_core::arm::patient::fit(&arm, l3, &spec.device, &self.form.patient(), self.form.pair(), &spec.travel)
                .map_err(|e| e.to_string())
        })();
        self.preview = Some((doc.revision(), self.form.clone(), fit));
    }
}

#[derive(Debug)]
pub struct PatientSection<'a> {
    pub view: &'a mut PatientView,
    pub actions: &'a mut Vec<Action>,
}

impl PatientSection<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let f = &mut self.view.form;
        egui::Grid::new("patient_form").num_columns(2).spacing([8.0, 2.0]).show(ui, |ui| {
            let l = ui.label("sex");
            egui::ComboBox::from_id_salt("patient_sex")
                .selected_text(f.sex.name())
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut f.sex, Sex::Male, "male");
                    ui.selectable_value(&mut f.sex, Sex::Female, "female");
                })
                .response
                .labelled_by(l.id);
            ui.end_row();
            let l = ui.label("body mass");
            ui.add(crate::panels::drag(&mut f.body_mass_kg, Unit::Mass).speed(0.2).range(5.0..=300.0))
                .labelled_by(l.id);
            ui.end_row();
            for s in Segment::ALL {
                let i = s as usize;
                let name = s.name().replace('_', " ");
                let mut measured = f.lengths_mm[i].is_some();
                let l = ui.checkbox(&mut measured, format!("{name} length")).on_hover_text(
                    "Ticked: measured (joint centre to joint centre; the hand to the third metacarpale). \
                     Unticked: estimated from de Leva's table",
                );
                if measured != f.lengths_mm[i].is_some() {
                    f.lengths_mm[i] = measured.then(|| self.view.preview.as_ref().and_then(|(_, _, r)| r.as_ref().ok()).map_or(250.0, |r| r.segments.get(s).length_m * 1e3));
                }
                match &mut f.lengths_mm[i] {
                    Some(v) => {
                        ui.add(crate::panels::drag(v, Unit::Length).speed(0.5).range(20.0..=1000.0)).labelled_by(l.id);
                    }
                    None => {
                        ui.label("estimated");
                    }
                }
                ui.end_row();
            }
            for s in Segment::ALL {
                let i = s as usize;
                let mut measured = f.masses_kg[i].is_some();
                let l = ui
                    .checkbox(&mut measured, format!("{} mass", s.name().replace('_', " ")))
                    .on_hover_text("Ticked: measured, overriding the table");
                if measured != f.masses_kg[i].is_some() {
                    f.masses_kg[i] = measured.then_some(0.5);
                }
                match &mut f.masses_kg[i] {
                    Some(v) => {
                        ui.add(crate::panels::drag(v, Unit::Mass).speed(0.01).range(0.01..=50.0)).labelled_by(l.id);
                    }
                    None => {
                        ui.label("from the table");
                    }
                }
                ui.end_row();
            }
            let l = ui.label("mass factor").on_hover_text(
                "On the table's masses: 1 for the healthy adults it describes (in Duchenne muscular dystrophy fat replaces muscle)",
            );
            ui.add(egui::DragValue::new(&mut f.mass_factor).speed(0.01).range(0.2..=3.0)).labelled_by(l.id);
            ui.end_row();
            adjust_combo(ui, "patient_adjust", &mut f.lower);
            ui.end_row();
        });
        let Some((_, form, fit)) = &self.view.preview else { return };
        match fit {
            Err(e) => {
                ui.colored_label(BAD, e);
            }
            Ok(r) => {
                report_ui(ui, r);
                let b = ui
                    .add_enabled(r.balanced && r.within_travel, egui::Button::new("Fit the arm to this patient"))
                    .on_hover_text(
                        "Sets m1, s1, m2, s2, L from the person and d and b (or c) from the design equations, in one undo step",
                    )
                    .on_disabled_hover_text("The adjustment is beyond the frame's travel: this frame does not fit the person");
                if b.clicked() {
                    self.actions.push(Action::FitPatient(Box::new((form.patient(), form.pair()))));
                }
            }
        }
    }
}

/// The table's values used, the arm parameters, and the adjustment against its travel.
fn report_ui(ui: &mut egui::Ui, r: &PatientReport) {
    egui::Grid::new("patient_segments").num_columns(4).striped(true).show(ui, |ui| {
        for h in ["segment", "length (mm)", "mass (kg)", "centre (mm)"] {
            ui.label(egui::RichText::new(h).size(11.0).strong());
        }
        ui.end_row();
        for s in Segment::ALL {
            let v = r.segments.get(s);
            ui.label(s.name().replace('_', " ")).on_hover_text(format!(
                "de Leva (1996), Table 4: mass {} of body mass, centre of mass at {} of the length from the proximal joint",
                Unit::Percent.show(v.table.mass_fraction),
                Unit::Percent.show(v.table.com_fraction)
            ));
            ui.label(format!("{}{}", Unit::Length.number(v.length_m), if v.estimated { " est." } else { "" }));
            ui.label(format!("{}{}", Unit::Mass.number(v.mass_kg), if v.mass_measured { " meas." } else { "" }));
            ui.label(Unit::Length.number(v.com_m));
            ui.end_row();
        }
    });
    let a = &r.arm;
    ui.add(
        egui::Label::new(format!(
            "m1 {} · s1 {} · m2 {} · s2 {} · L {}",
            Unit::Mass.show(a.m1),
            Unit::Length.show(a.s1),
            Unit::Mass.show(a.m2),
            Unit::Length.show(a.s2),
            Unit::Length.show(a.l)
        ))
        .wrap(),
    );
    for (n, v) in &r.adjustment {
        let [lo, hi] = r.travel[n];
        let ok = (lo..=hi).contains(v);
        ui.colored_label(
            if ok { GOOD } else { BAD },
            format!("{n} = {} (travel {} to {})", Unit::Length.show(*v), Unit::Length.show(lo), Unit::Length.show(hi)),
        )
        .on_hover_text(&r.travel_from[n]);
    }
    if !r.within_travel {
        ui.colored_label(BAD, format!("not within travel: {}", r.reasons.join("; ")));
    }
    for n in &r.notes {
        ui.add(egui::Label::new(egui::RichText::new(n).size(11.0).weak()).wrap());
    }
}

/// "adjust: d and b | d and c" (a grid row's two cells): the lower arm's adjustment beside d.
pub fn adjust_combo(ui: &mut egui::Ui, id: &str, lower: &mut ArmParam) {
    let l = ui.label("adjust");
    egui::ComboBox::from_id_salt(id)
        .selected_text(format!("d and {}", lower.name()))
        .show_ui(ui, |ui| {
            ui.selectable_value(lower, ArmParam::B, "d and b");
            ui.selectable_value(lower, ArmParam::C, "d and c");
        })
        .response
        .labelled_by(l.id)
        .on_hover_text("d moves the world attachments' point (the upper arm); b or c the lower arm's balance");
}
