//! The Cohort window's drawing: the table, the travel, the answer.

use egui_plot::{HLine, Legend, PlotPoints, Points};
use poise_core::arm::cohort::CohortReport;
use poise_core::units::Unit;

use super::{CohortAction, CohortView};
use crate::action::Action;
use crate::panels::{BAD, GOOD};
use crate::tools::Show;

impl CohortView {
    pub(super) fn show_window(&mut self, ctx: &egui::Context, show: &Show, actions: &mut Vec<Action>) {
        let mut open = self.open;
        let stale = self.run.is_stale(show.doc.revision());
        egui::Window::new("Cohort").open(&mut open).default_size([760.0, 560.0]).vscroll(true).show(ctx, |ui| {
            if show.doc.arm().is_none() {
                ui.colored_label(BAD, "The cohort is checked against an arm support: this project is not one.");
                return;
            }
            self.form_ui(ui, actions);
            ui.separator();
            if let Some((done, _, _)) = self.run.progress().map(|p| (p.0, p.1, p.2)) {
                ui.horizontal(|ui| {
                    ui.spinner();
                    ui.label(format!("checking… {done}"));
                });
            }
            match self.run.result() {
                Some(Ok(r)) => {
                    if stale {
                        ui.colored_label(BAD, "The design changed since: Check again.");
                    }
                    answer_ui(ui, r);
                }
                Some(Err(e)) => {
                    ui.colored_label(BAD, e);
                }
                None => {
                    ui.label("Import a patient table: id, sex, body mass (kg), and the lengths and masses measured.");
                }
            }
        });
        if !open {
            actions.push(CohortAction::Show(false).into());
        }
    }

    fn form_ui(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.horizontal(|ui| {
            let l = ui.label("patients");
            ui.add(egui::TextEdit::singleline(&mut self.path).desired_width(320.0).hint_text("patients.csv"))
                .labelled_by(l.id);
            if ui.button("Browse…").clicked() {
                actions.push(CohortAction::Browse.into());
            }
            if ui.button("Check").on_hover_text("Import the table and check every patient against this frame").clicked()
            {
                actions.push(CohortAction::Run.into());
            }
        });
        egui::Grid::new("cohort_travel").num_columns(4).show(ui, |ui| {
            crate::panels::patient::adjust_combo(ui, "cohort_adjust", &mut self.lower);
            ui.end_row();
            for (i, name) in ["d", self.lower.name()].into_iter().enumerate() {
                let (on, r) = &mut self.travel_mm[i];
                ui.checkbox(on, format!("{name} travel"))
                    .on_hover_text("Unticked: the frame's own rule (as the payload range's)");
                ui.add_enabled(*on, crate::panels::drag(&mut r[0], Unit::Length).speed(0.5));
                ui.label("to");
                ui.add_enabled(*on, crate::panels::drag(&mut r[1], Unit::Length).speed(0.5));
                ui.end_row();
            }
        });
    }
}

/// The share covered, the coverage plots and who is not covered.
fn answer_ui(ui: &mut egui::Ui, r: &CohortReport) {
    ui.colored_label(
        if r.covered == r.patients { GOOD } else { BAD },
        format!("{} of {} patients covered ({})", r.covered, r.patients, Unit::Percent.show(r.share_covered)),
    );
    if r.left_out_count > 0 {
        ui.colored_label(BAD, format!("{} rows of the table left out (see below)", r.left_out_count));
    }
    let names: Vec<String> = r.travel.keys().cloned().collect();
    ui.columns(names.len().max(1), |cols| {
        for (col, n) in cols.iter_mut().zip(&names) {
            let travel = r.travel[n];
            // Coloured by this adjustment's own travel (a patient may need the other beyond its).
            let within = |v: f64| poise_core::arm::patient::within_travel(v, travel);
            let pts = |inside: bool| -> Vec<[f64; 2]> {
                r.rows
                    .iter()
                    .filter_map(|x| x.adjustment.get(n).copied().map(|v| (x.body_mass_kg, v)))
                    .filter(|(_, v)| within(*v) == inside)
                    .map(|(m, v)| [m, v * 1e3])
                    .collect()
            };
            col.label(match r.needed.get(n).copied().flatten() {
                Some([lo, hi]) => format!(
                    "{n} needed {} to {}; travel {} to {}",
                    Unit::Length.show(lo),
                    Unit::Length.show(hi),
                    Unit::Length.show(travel[0]),
                    Unit::Length.show(travel[1])
                ),
                None => {
                    format!("{n}: none; travel {} to {}", Unit::Length.show(travel[0]), Unit::Length.show(travel[1]))
                }
            });
            crate::panels::plot(format!("cohort_{n}"))
                .height(220.0)
                .legend(Legend::default().text_style(egui::TextStyle::Small).position(egui_plot::Corner::LeftTop))
                .x_axis_label("body mass (kg)")
                .y_axis_label(format!("{n} (mm)"))
                .allow_scroll(false)
                .show(col, |plot| {
                    plot.points(
                        Points::new(format!("{n} within its travel"), PlotPoints::from(pts(true)))
                            .radius(2.5)
                            .color(GOOD),
                    );
                    plot.points(
                        Points::new(format!("{n} beyond it"), PlotPoints::from(pts(false))).radius(2.5).color(BAD),
                    );
                    for v in travel {
                        plot.hline(
                            HLine::new(format!("{n}'s travel"), v * 1e3)
                                .color(egui::Color32::from_rgb(217, 130, 43))
                                .width(2.0)
                                .style(egui_plot::LineStyle::dashed_loose()),
                        );
                    }
                });
        }
    });
    let not: Vec<_> = r.rows.iter().filter(|x| !x.covered).collect();
    if !not.is_empty() {
        ui.label(egui::RichText::new(format!("Not covered ({})", not.len())).strong());
        egui::Grid::new("cohort_not_covered").num_columns(3).striped(true).show(ui, |ui| {
            for x in not.iter().take(200) {
                ui.label(&x.id);
                ui.label(poise_core::units::Unit::Mass.show(x.body_mass_kg));
                ui.label(x.reason.as_deref().unwrap_or(""));
                ui.end_row();
            }
        });
        if not.len() > 200 {
            ui.label(format!("… and {} more (poise cohort lists them all)", not.len() - 200));
        }
    }
    for l in &r.left_out {
        ui.colored_label(BAD, format!("left out: line {}: {}", l.line, l.reason));
    }
    for n in &r.notes {
        ui.colored_label(BAD, format!("note: {n}"));
    }
    for u in &r.units_assumed {
        ui.colored_label(crate::panels::WARN, format!("unit assumed: \"{}\" in {} ({})", u.column, u.unit, u.why));
    }
}
