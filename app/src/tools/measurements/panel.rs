//! Measurements panel: import rig readings (either convention, columns remappable), and per
//! measurement set the measured points (down and up runs apart, the scales' resolution as error
//! bars) against the dashed ideal line and the predicted line of bands or steel springs, the deviations,
//! and the statistics.

use egui_plot::{Legend, Line, LineStyle, PlotPoints, Points};
use poise_core::arm::rig::{Convention, Site};
use poise_core::units::Unit;

use super::{MeasureAction, MeasureView, SCALE_HALF_RESOLUTION_N, keys};
use crate::action::Action;
use crate::panels::printable;
use crate::tools::Show;

impl MeasureView {
    /// The panel, given what it shows.
    pub(super) fn panel(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        let busy = self.import.status().map(|s| (s.label, s.elapsed_s));
        let is_arm = show.doc.arm().is_some();
        let identify_stale = self.identify.run.is_stale(show.doc.revision());
        let banded = super::banded_springs(show.doc);
        let steel = super::steel_springs(show.doc);
        MeasurementsPanel { view: self, is_arm, busy, identify_stale, banded, steel, actions }.ui(ui);
    }
}

#[derive(Debug)]
pub struct MeasurementsPanel<'a> {
    pub view: &'a mut MeasureView,
    pub is_arm: bool,
    pub busy: Option<(String, f64)>,
    /// The design changed since the identification.
    pub identify_stale: bool,
    /// Which springs (top, bottom) are made of bands.
    pub banded: [bool; 2],
    /// Which springs (top, bottom) are steel springs.
    pub steel: [bool; 2],
    pub actions: &'a mut Vec<Action>,
}

impl MeasurementsPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        crate::panels::controls_panel(ui, "measure_controls", 320.0).show(ui, |ui| {
            if !self.view.sets.is_empty() {
                egui::Panel::bottom("measure_exports")
                    .frame(crate::panels::bare_side(ui))
                    .show(ui, |ui| self.exports(ui));
            }
            egui::ScrollArea::vertical().show(ui, |ui| {
                self.controls(ui);
                if self.is_arm {
                    ui.separator();
                    super::identify_panel::IdentifyPanel {
                        busy: self.view.identify.run.progress(),
                        stale: self.identify_stale,
                        view: &mut self.view.identify,
                        banded: self.banded,
                        steel: self.steel,
                        ready: !self.view.sets.is_empty(),
                        actions: self.actions,
                    }
                    .ui(ui);
                }
            });
        });
        egui::CentralPanel::default().frame(crate::panels::bare_central(ui)).show(ui, |ui| self.plots(ui));
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("Measurements");
        if !self.is_arm {
            ui.label("Open an arm-support project (it has arm parameters and a rig) to compare rig readings.");
        }
        match crate::panels::import_row(
            ui,
            &mut self.view.path,
            "A rig table: the paper's states or the rig's raw table",
            &self.busy,
        ) {
            crate::panels::ImportRow::Import => {
                self.actions.push(MeasureAction::Import(self.view.path.clone().into()).into())
            }
            crate::panels::ImportRow::Browse => self.actions.push(Action::Browse(super::IMPORT_RIG)),
            crate::panels::ImportRow::None => {}
        }
        if let Some(e) = &self.view.error {
            ui.colored_label(crate::panels::BAD, e);
        }
        let Some(t) = self.view.table.clone() else { return };
        ui.label(format!("{} rows ({} unreadable)", t.rows(), t.rows_skipped_count));
        // The preview and the column mapping fold away once the table is read, so that the
        // statistics and the Identify section stay above the fold on a small screen.
        let mut changed = false;
        egui::CollapsingHeader::new(format!(
            "Columns: {} convention",
            match self.view.convention {
                Convention::PaperStates => "paper's states",
                Convention::RawTable => "rig's raw table",
            }
        ))
        .id_salt("rig_columns")
        .default_open(self.view.sets.is_empty())
        .show(ui, |ui| changed = self.columns(ui, &t));
        if changed {
            self.actions.push(MeasureAction::Recompute.into());
        }
        self.statistics(ui);
    }

    /// The table's first rows, its convention and which column holds what; whether the user
    /// changed the mapping.
    fn columns(&mut self, ui: &mut egui::Ui, t: &poise_core::io::import::Table) -> bool {
        egui::ScrollArea::horizontal().id_salt("rig_preview_scroll").show(ui, |ui| {
            egui::Grid::new("rig_preview").striped(true).num_columns(t.columns.len()).show(ui, |ui| {
                for c in &t.columns {
                    ui.label(egui::RichText::new(printable(&c.name)).strong());
                }
                ui.end_row();
                for r in 0..t.rows().min(4) {
                    for c in &t.columns {
                        let cell = printable(&c.label(r).unwrap_or_default());
                        ui.label(cell);
                    }
                    ui.end_row();
                }
            });
        });
        let mut changed = false;
        let l = ui.label("convention");
        let mut conv = self.view.convention;
        egui::ComboBox::from_id_salt("rig_convention")
            .selected_text(match conv {
                Convention::PaperStates => "paper's states",
                Convention::RawTable => "rig's raw table",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut conv, Convention::PaperStates, "paper's states");
                ui.selectable_value(&mut conv, Convention::RawTable, "rig's raw table");
            })
            .response
            .labelled_by(l.id)
            .on_hover_text("How the table describes the rig's states");
        if conv != self.view.convention {
            self.view.convention = conv;
            self.view.mapping = (0..keys(conv).len()).map(|i| i.min(t.columns.len().saturating_sub(1))).collect();
            changed = true;
        }
        egui::Grid::new("rig_mapping").num_columns(2).show(ui, |ui| {
            for (k, key) in keys(self.view.convention).iter().enumerate() {
                let l = ui.label(*key);
                let name =
                    |i: usize| t.columns.get(i).map_or("?".to_string(), |c| format!("{i}: {}", printable(&c.name)));
                let mut sel = self.view.mapping.get(k).copied().unwrap_or(0);
                egui::ComboBox::from_id_salt(format!("rig_map_{key}"))
                    .selected_text(name(sel))
                    .show_ui(ui, |ui| {
                        for i in 0..t.columns.len() {
                            ui.selectable_value(&mut sel, i, name(i));
                        }
                    })
                    .response
                    .labelled_by(l.id)
                    .on_hover_text(format!("The column holding {key}"));
                if self.view.mapping.get(k) != Some(&sel) {
                    if let Some(m) = self.view.mapping.get_mut(k) {
                        *m = sel;
                    }
                    changed = true;
                }
                ui.end_row();
            }
        });
        changed
    }

    fn statistics(&mut self, ui: &mut egui::Ui) {
        if self.view.sets.is_empty() {
            return;
        }
        ui.separator();
        ui.label(egui::RichText::new("Statistics (N)").strong());
        // At most about six sets in sight (it scrolls), so the Identify section below stays in view.
        egui::ScrollArea::vertical().id_salt("rig_stats_scroll").max_height(150.0).show(ui, |ui| {
            egui::Grid::new("rig_stats").striped(true).num_columns(8).show(ui, |ui| {
                for h in ["φ1 (°)", "φ2 (°)", "φ4 (°)", "type", "RMS (N)", "max (N)", "hyst. (N)", "repeat. (N)"]
                {
                    ui.label(egui::RichText::new(h).strong());
                }
                ui.end_row();
                let opt = |v: Option<f64>| v.map_or("—".to_string(), |x| Unit::Force.number(x));
                let deg = |d: f64| Unit::Angle.number(d.to_radians());
                for (i, s) in self.view.sets.iter().enumerate() {
                    if ui
                        .selectable_label(self.view.selected == i, deg(s.phi1_deg))
                        .on_hover_text("Show this set")
                        .clicked()
                    {
                        self.view.selected = i;
                    }
                    ui.label(deg(s.phi2_deg));
                    ui.label(deg(s.phi4_deg));
                    ui.label(s.kind.to_string());
                    ui.label(Unit::Force.number(s.all.rms)).on_hover_text(format!(
                        "φ3 ≤ 70°: {}; φ3 ≥ 90°: {}",
                        Unit::Force.show(s.low.rms),
                        Unit::Force.show(s.high.rms)
                    ));
                    ui.label(Unit::Force.number(s.all.max));
                    ui.label(opt(s.hysteresis_n));
                    ui.label(opt(s.repeatability_n));
                    ui.end_row();
                }
            });
        });
    }

    /// The exports, in a strip at the foot of the controls: always in sight.
    fn exports(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            if ui
                .button("Export CSV")
                .on_hover_text("Every compared reading: measured, ideal, predicted, deviation")
                .clicked()
            {
                self.actions.push(MeasureAction::ExportCsv.into());
            }
            if ui.button("Export PNG").on_hover_text("This panel drawn offscreen to a PNG").clicked() {
                self.actions.push(MeasureAction::ExportPng.into());
            }
        });
    }

    fn plots(&mut self, ui: &mut egui::Ui) {
        let Some(s) = self.view.sets.get(self.view.selected) else {
            ui.centered_and_justified(|ui| ui.label("Import rig readings to compare them with the ideal lines."));
            return;
        };
        let h = ui.available_height();
        ui.label(format!(
            "set φ1 = {}, φ2 = {}, φ4 = {}, type {}",
            Unit::Angle.show(s.phi1_deg.to_radians()),
            Unit::Angle.show(s.phi2_deg.to_radians()),
            Unit::Angle.show(s.phi4_deg.to_radians()),
            s.kind
        ));
        let series = |site: Site, down: bool| -> Vec<[f64; 2]> {
            s.points
                .iter()
                .filter(|p| p.site == site && p.sequence.starts_with('D') == down)
                .map(|p| [p.phi3_deg, p.measured_n])
                .collect()
        };
        let line = |site: Site, f: &dyn Fn(&poise_core::arm::rig::Compared) -> Option<f64>| -> Vec<[f64; 2]> {
            let mut v: Vec<[f64; 2]> =
                s.points.iter().filter(|p| p.site == site).filter_map(|p| f(p).map(|y| [p.phi3_deg, y])).collect();
            v.sort_by(|a, b| a[0].total_cmp(&b[0]));
            v.dedup_by(|a, b| a[0] == b[0]);
            v
        };
        // The identified model over this set (readings of the same set index).
        let set_index = self.view.selected;
        let result = self.view.identify.run.ok();
        let identified = |site: Site, f: &dyn Fn(&poise_core::arm::identify::Residual) -> f64| -> Vec<[f64; 2]> {
            let want = if site == Site::Elbow { "elbow" } else { "wrist" };
            let mut v: Vec<[f64; 2]> = result
                .map(|r| {
                    r.residuals
                        .iter()
                        .filter(|x| x.set == set_index && x.site == want)
                        .map(|x| [x.phi3_deg, f(x)])
                        .collect()
                })
                .unwrap_or_default();
            v.sort_by(|a, b| a[0].total_cmp(&b[0]));
            v.dedup_by(|a, b| a[0] == b[0]);
            v
        };
        let top = crate::panels::legend_headroom(s.points.iter().flat_map(|p| [p.measured_n, p.ideal_n]));
        crate::panels::plot("rig_forces")
            .height(h * 0.62 - 20.0)
            .include_y(top.unwrap_or(0.0))
            .legend(Legend::default().text_style(egui::TextStyle::Small))
            .x_axis_label("φ3 elevation (°)")
            .y_axis_label("force (N)")
            .show(ui, |pu| {
                for site in [Site::Elbow, Site::Wrist] {
                    let tag = if site == Site::Elbow { "elbow" } else { "wrist" };
                    if s.points.iter().all(|p| p.site != site) {
                        continue;
                    }
                    for (down, name, shape) in
                        [(true, "down", egui_plot::MarkerShape::Down), (false, "up", egui_plot::MarkerShape::Up)]
                    {
                        let pts = series(site, down);
                        for p in &pts {
                            pu.line(
                                Line::new(
                                    "",
                                    PlotPoints::from(vec![
                                        [p[0], p[1] - SCALE_HALF_RESOLUTION_N],
                                        [p[0], p[1] + SCALE_HALF_RESOLUTION_N],
                                    ]),
                                )
                                .color(egui::Color32::GRAY),
                            );
                        }
                        pu.points(
                            Points::new(format!("{tag}, {name}"), PlotPoints::from(pts)).shape(shape).radius(4.0),
                        );
                    }
                    pu.line(
                        Line::new(format!("{tag}, ideal"), PlotPoints::from(line(site, &|p| Some(p.ideal_n))))
                            .style(LineStyle::dashed_loose())
                            .width(1.5),
                    );
                    let pred = line(site, &|p| p.predicted_n);
                    if !pred.is_empty() {
                        pu.line(
                            Line::new(format!("{tag}, predicted (real springs)"), PlotPoints::from(pred)).width(2.0),
                        );
                    }
                    let fitted = identified(site, &|r| r.model_n);
                    if !fitted.is_empty() {
                        pu.line(Line::new(format!("{tag}, identified"), PlotPoints::from(fitted)).width(2.0));
                    }
                }
            });
        crate::panels::plot("rig_deviation")
            .height(h * 0.38 - 20.0)
            .legend(Legend::default().text_style(egui::TextStyle::Small))
            .x_axis_label("φ3 elevation (°)")
            .y_axis_label("measured − ideal (N)")
            .include_y(-1.0)
            .include_y(1.0)
            .show(ui, |pu| {
                let pts: Vec<[f64; 2]> = s.points.iter().map(|p| [p.phi3_deg, p.deviation_n]).collect();
                pu.points(Points::new("deviation", PlotPoints::from(pts)).radius(3.0));
                if let Some(r) = result {
                    let after: Vec<[f64; 2]> =
                        r.residuals.iter().filter(|x| x.set == set_index).map(|x| [x.phi3_deg, x.after_n]).collect();
                    pu.points(Points::new("after identification", PlotPoints::from(after)).radius(3.0));
                }
            });
    }
}
