//! The Measurements tab's Identify section: which parameters of the rig model to fit, friction
//! and the orientation option; the identified values with their intervals, what the readings
//! cannot tell apart (in words), the fit's RMS, and "Apply adjustment".

use poise_core::arm::identify::show_value as shown;
use poise_core::units::Unit;

use super::MeasureAction;
use super::identify::{BAND_FITTABLE, FITTABLE, IdentifyView, STEEL_FITTABLE};
use crate::action::Action;
use crate::panels::BAD;

#[derive(Debug)]
pub struct IdentifyPanel<'a> {
    pub view: &'a mut IdentifyView,
    pub busy: Option<(usize, usize, f64)>,
    /// The design changed since the result.
    pub stale: bool,
    /// Readings are there to identify from.
    pub ready: bool,
    /// Which springs (top, bottom) are made of bands.
    pub banded: [bool; 2],
    /// Which springs (top, bottom) are steel springs.
    pub steel: [bool; 2],
    pub actions: &'a mut Vec<Action>,
}

impl IdentifyPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let v = &mut *self.view;
        ui.label(egui::RichText::new("Identify the prototype as built").strong());
        // Two rows of six: the side panel's width does not decide where they break.
        for (names, ons) in FITTABLE.chunks(6).zip(v.fit.chunks_mut(6)) {
            ui.horizontal(|ui| {
                for (name, on) in names.iter().zip(ons) {
                    ui.checkbox(on, *name).on_hover_text(format!("Fit {name} to the readings"));
                }
            });
        }
        let band_tip = |name: &str| {
            if name.starts_with("band_scale") {
                "Fit a scale on this spring's band law (the bands pull that many times their characterised force)"
            } else {
                "Fit this band's mount offset (its length = the spring's + the offset)"
            }
        };
        spring_rows(ui, "bands:", &BAND_FITTABLE, &mut v.band, self.banded, band_tip);
        let steel_tip = |name: &str| {
            if name.starts_with("initial_tension") {
                "Fit this steel spring's initial tension as built (each spring, N)"
            } else {
                "Fit this steel spring's rate as built (each spring, N/m)"
            }
        };
        spring_rows(ui, "steel springs:", &STEEL_FITTABLE, &mut v.steel, self.steel, steel_tip);
        ui.horizontal(|ui| {
            let l = ui.label("linkage:");
            ui.add(egui::TextEdit::singleline(&mut v.linkage).hint_text("ay1, bx2").desired_width(120.0))
                .labelled_by(l.id)
                .on_hover_text(
                    "Spring parameters of the arm-as-linkage to fit apart from the arm's: ax, ay, bx, by, k of spring 1 (top) or 2 (bottom)",
                );
        });
        ui.checkbox(&mut v.friction, "friction per set").on_hover_text("Down runs read low, up runs high");
        ui.label("attachment riding with the elevation:");
        ui.horizontal(|ui| {
            for (i, what) in ["none", "top", "bottom"].iter().enumerate() {
                ui.radio_value(&mut v.shift, i, *what)
                    .on_hover_text("Its height = nominal + a·(90° − φ3), a identified");
            }
        });
        let why = if !self.ready {
            Some("not ready: import rig readings first")
        } else if v.targets(self.banded, self.steel).is_empty() {
            Some("not ready: tick a parameter to identify")
        } else {
            None
        };
        let ready = ("Identify", "Least squares over every set at once", why);
        crate::panels::run_row(
            ui,
            ready,
            self.busy,
            "",
            (MeasureAction::IdentifyRun.into(), MeasureAction::IdentifyCancel.into()),
            self.actions,
        );
        let Some(r) = crate::panels::outcome(ui, v.run.result()) else { return };
        report_ui(ui, r, self.actions, self.stale);
    }
}

/// The identification's answer: the fit's RMS, the values with their intervals, what the readings cannot tell apart, the adjustment to apply.
fn report_ui(ui: &mut egui::Ui, r: &poise_core::arm::identify::Identified, actions: &mut Vec<Action>, stale: bool) {
    if stale {
        ui.colored_label(BAD, "for the design before the last edit: Identify again");
    }
    ui.label(format!(
        "RMS {} before, {} after, over {} forces; rank {}, condition {:.1}",
        Unit::Force.show(r.rms_before_n),
        Unit::Force.show(r.rms_after_n),
        r.readings,
        r.rank,
        r.condition
    ));
    let region = |g: poise_core::arm::identify::FitStats| {
        format!(
            "RMS {} to {}, max {} to {}",
            poise_core::units::Unit::Force.show(g.rms_before_n),
            poise_core::units::Unit::Force.show(g.rms_after_n),
            poise_core::units::Unit::Force.show(g.max_before_n),
            poise_core::units::Unit::Force.show(g.max_after_n)
        )
    };
    if r.regions.low.readings > 0 {
        ui.label(format!("φ3 ≤ 70°: {}", region(r.regions.low)));
    }
    if r.regions.high.readings > 0 {
        ui.label(format!("φ3 ≥ 90°: {}", region(r.regions.high)));
    }
    // Two columns, the interval on a row of its own: the panel keeps its width.
    egui::Grid::new("identified").num_columns(2).striped(true).show(ui, |ui| {
        for (name, e) in &r.parameters {
            ui.label(egui::RichText::new(name).monospace());
            match (e.value, e.std_error, e.ci95) {
                (Some(x), Some(_), Some(ci)) => {
                    ui.label(format!("{} (was {})", shown(name, x), shown(name, e.start)));
                    ui.end_row();
                    ui.label("");
                    ui.label(
                        egui::RichText::new(format!("95 %: {} to {}", shown(name, ci[0]), shown(name, ci[1]))).small(),
                    );
                }
                _ => {
                    ui.colored_label(BAD, "not identified alone");
                }
            }
            ui.end_row();
        }
    });
    for c in &r.combinations {
        ui.colored_label(
            BAD,
            format!(
                "{} cannot be told apart: the readings see only {} = {:.6}",
                c.params.join(" and "),
                c.expr,
                c.value
            ),
        );
    }
    for g in r.confounded.iter().filter(|g| !r.combinations.iter().any(|c| &c.params == *g)) {
        ui.colored_label(BAD, format!("not determined by these readings: {}", g.join(", ")));
    }
    if let Some(f) = &r.friction_n {
        let v: Vec<String> = f.iter().map(|x| Unit::Force.number(x.value)).collect();
        ui.label(format!("friction per set (N): {}", v.join(" ")));
    }
    let mm = |x: Option<f64>| x.map_or("none".to_string(), |x| Unit::Length.signed(x * 1e-3));
    ui.label(format!(
        "re-balance as built: d {}, and b {} (or c {})",
        mm(r.adjustment.d_mm),
        mm(r.adjustment.b_mm),
        mm(r.adjustment.c_mm)
    ));
    if let Some(k) = r.effective_k_n_per_m {
        ui.label(format!(
            "the springs' effective stiffness (bands, steel as built): top {}, bottom {}",
            Unit::Stiffness.show(k[0]),
            Unit::Stiffness.show(k[1])
        ));
    }
    if let Some(n) = &r.adjustment_note {
        ui.colored_label(BAD, n);
    }
    for w in &r.band_extrapolation {
        ui.colored_label(BAD, format!("band law extrapolated at the rig's poses: {w}"));
    }
    let can = r.adjustment.d_mm.is_some() && r.adjustment.b_mm.is_some() && !stale && r.confounded.is_empty();
    if ui
        .add_enabled(can, egui::Button::new("Apply adjustment"))
        .on_hover_text("Make the project the prototype as identified, re-balanced by d and b (one undo step)")
        .on_disabled_hover_text(
            "Identify parameters the readings can tell apart (no confounded ones) for the design as it is",
        )
        .clicked()
    {
        actions.push(MeasureAction::IdentifyApply.into());
    }
}

/// The checkboxes of the parameters `list` names for the springs (top, bottom) that `has` them,
/// two to a row, under `title`; none when neither spring has them.
fn spring_rows(
    ui: &mut egui::Ui,
    title: &str,
    list: &[(&str, usize); 4],
    ons: &mut [bool; 4],
    has: [bool; 2],
    tip: impl Fn(&str) -> &'static str,
) {
    if !has.iter().any(|b| *b) {
        return;
    }
    ui.label(title);
    for (pair, ons) in list.chunks(2).zip(ons.chunks_mut(2)) {
        ui.horizontal(|ui| {
            for ((name, spring), on) in pair.iter().zip(ons) {
                if has[spring - 1] {
                    ui.checkbox(on, *name).on_hover_text(tip(name));
                }
            }
        });
    }
}
