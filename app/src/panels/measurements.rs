//! Measurements panel: import rig readings (either convention, columns remappable), and per
//! measurement set the measured points (down and up runs apart, the scales' resolution as error
//! bars) against the dashed ideal line and the predicted line of banded springs, the deviations,
//! and the statistics.

use std::sync::Arc;

use egui_plot::{Legend, Line, LineStyle, Plot, PlotPoints, Points};
use poise_core::arm::rig::{Convention, SetComparison, Site};
use poise_core::io::import::Table;

use crate::action::Action;
use crate::panels::printable;

/// The expected column keys of each convention.
pub fn keys(c: Convention) -> &'static [&'static str] {
    match c {
        Convention::PaperStates => &["phi1", "phi2", "phi3", "phi4", "type", "sequence", "elbow", "wrist"],
        Convention::RawTable => &["plane", "alpha", "x", "y", "e", "w", "run"],
    }
}

/// Half the spring scales' 0.5 N resolution: the error bar of a reading (N).
pub const SCALE_HALF_RESOLUTION_N: f64 = 0.25;

#[derive(Debug, Clone, PartialEq)]
pub struct MeasureView {
    pub path: String,
    pub table: Option<Arc<Table>>,
    pub convention: Convention,
    /// Column index for each key of the convention.
    pub mapping: Vec<usize>,
    pub sets: Vec<SetComparison>,
    pub error: Option<String>,
    pub selected: usize,
    /// What `sets` were computed for: the document revision, the mapping and the table (its
    /// import number); the workbench recomputes when any of them changed (an undone arm edit too).
    pub computed_for: Option<(u64, Vec<usize>, u64)>,
    /// Counts the tables imported, so a new table is told from the old one by number.
    pub table_number: u64,
}

impl Default for MeasureView {
    fn default() -> Self {
        MeasureView {
            path: String::new(),
            table: None,
            convention: Convention::PaperStates,
            mapping: Vec::new(),
            sets: Vec::new(),
            error: None,
            selected: 0,
            computed_for: None,
            table_number: 0,
        }
    }
}

impl MeasureView {
    /// The key of a comparison of this table and mapping at document revision `revision`.
    pub fn key(&self, revision: u64) -> Option<(u64, Vec<usize>, u64)> {
        self.table.as_ref()?;
        Some((revision, self.mapping.clone(), self.table_number))
    }

    /// Takes a newly imported table.
    pub fn set_table(&mut self, table: Table) {
        self.table = Some(Arc::new(table));
        self.table_number += 1;
    }

    /// The table with the mapped columns renamed to the expected keys.
    pub fn mapped_table(&self) -> Option<Table> {
        let t = self.table.as_ref()?;
        let mut out = (**t).clone();
        for c in &mut out.columns {
            c.name = format!("_{}", c.name);
        }
        for (k, &i) in keys(self.convention).iter().zip(&self.mapping) {
            if let Some(c) = out.columns.get_mut(i) {
                c.name = (*k).to_string();
            }
        }
        Some(out)
    }

    /// Guesses the convention and the mapping from the column names.
    pub fn auto_map(&mut self) {
        let Some(t) = &self.table else { return };
        let find = |k: &str| t.columns.iter().position(|c| c.name.trim().to_lowercase().starts_with(k));
        self.convention = if find("phi1").is_some() || find("φ1").is_some() {
            Convention::PaperStates
        } else {
            Convention::RawTable
        };
        self.mapping = keys(self.convention)
            .iter()
            .enumerate()
            .map(|(i, k)| find(k).unwrap_or(i.min(t.columns.len().saturating_sub(1))))
            .collect();
    }
}

#[derive(Debug)]
pub struct MeasurementsPanel<'a> {
    pub view: &'a mut MeasureView,
    pub is_arm: bool,
    pub busy: Option<(String, f64)>,
    /// The Identify section's form and result, its job's progress, and whether the design
    /// changed since.
    pub identify: &'a mut super::identify::IdentifyView,
    pub identify_busy: Option<(usize, usize, f64)>,
    pub identify_stale: bool,
    /// Which springs (top, bottom) are made of bands.
    pub banded: [bool; 2],
    pub actions: &'a mut Vec<Action>,
}

impl MeasurementsPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        egui::Panel::left("measure_controls").frame(super::bare_side(ui)).resizable(true).default_size(320.0).show(
            ui,
            |ui| {
                if !self.view.sets.is_empty() {
                    egui::Panel::bottom("measure_exports").frame(super::bare_side(ui)).show(ui, |ui| self.exports(ui));
                }
                egui::ScrollArea::vertical().show(ui, |ui| {
                    self.controls(ui);
                    if self.is_arm {
                        ui.separator();
                        super::identify::IdentifyPanel {
                            view: self.identify,
                            busy: self.identify_busy,
                            stale: self.identify_stale,
                            banded: self.banded,
                            ready: !self.view.sets.is_empty(),
                            actions: self.actions,
                        }
                        .ui(ui);
                    }
                });
            },
        );
        egui::CentralPanel::default().frame(super::bare_central(ui)).show(ui, |ui| self.plots(ui));
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("Measurements");
        if !self.is_arm {
            ui.label("Open an arm-support project (it has arm parameters and a rig) to compare rig readings.");
        }
        match super::import_row(
            ui,
            &mut self.view.path,
            "A rig table: the paper's states or the rig's raw table",
            &self.busy,
        ) {
            super::ImportRow::Import => self.actions.push(Action::MeasureImport(self.view.path.clone().into())),
            super::ImportRow::Browse => self.actions.push(Action::Browse(super::files::FilePurpose::ImportRig)),
            super::ImportRow::None => {}
        }
        if let Some(e) = &self.view.error {
            ui.colored_label(super::BAD, e);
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
            self.actions.push(Action::MeasureRecompute);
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
                        let cell = if c.text.is_empty() { format!("{}", c.values[r]) } else { printable(&c.text[r]) };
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
                for h in ["φ1", "φ2", "φ4", "type", "RMS", "max", "hyst.", "repeat."] {
                    ui.label(egui::RichText::new(h).strong());
                }
                ui.end_row();
                let opt = |v: Option<f64>| v.map_or("—".to_string(), |x| format!("{x:.2}"));
                for (i, s) in self.view.sets.iter().enumerate() {
                    if ui
                        .selectable_label(self.view.selected == i, format!("{:.0}", s.phi1_deg))
                        .on_hover_text("Show this set")
                        .clicked()
                    {
                        self.view.selected = i;
                    }
                    ui.label(format!("{:.0}", s.phi2_deg));
                    ui.label(format!("{:.0}", s.phi4_deg));
                    ui.label(s.kind.to_string());
                    ui.label(format!("{:.2}", s.all.rms))
                        .on_hover_text(format!("φ3 ≤ 70°: {:.2}; φ3 ≥ 90°: {:.2}", s.low.rms, s.high.rms));
                    ui.label(format!("{:.2}", s.all.max));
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
                self.actions.push(Action::MeasureExportCsv);
            }
            if ui.button("Export PNG").on_hover_text("This panel drawn offscreen to a PNG").clicked() {
                self.actions.push(Action::MeasureExportPng);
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
            "set φ1 = {:.0}°, φ2 = {:.0}°, φ4 = {:.0}°, type {}",
            s.phi1_deg, s.phi2_deg, s.phi4_deg, s.kind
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
        let result = self.identify.run.ok();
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
        let top = super::legend_headroom(s.points.iter().flat_map(|p| [p.measured_n, p.ideal_n]));
        Plot::new("rig_forces")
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
                        pu.line(Line::new(format!("{tag}, predicted (bands)"), PlotPoints::from(pred)).width(2.0));
                    }
                    let fitted = identified(site, &|r| r.model_n);
                    if !fitted.is_empty() {
                        pu.line(Line::new(format!("{tag}, identified"), PlotPoints::from(fitted)).width(2.0));
                    }
                }
            });
        Plot::new("rig_deviation")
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

/// The comparison as CSV.
pub fn comparison_csv(sets: &[SetComparison]) -> String {
    let mut s = String::from(
        "phi1_deg,phi2_deg,phi4_deg,type,phi3_deg,sequence,site,measured_N,ideal_N,predicted_N,deviation_N\n",
    );
    for set in sets {
        for p in &set.points {
            s.push_str(&format!(
                "{},{},{},{},{},{},{},{},{},{},{}\n",
                set.phi1_deg,
                set.phi2_deg,
                set.phi4_deg,
                set.kind,
                p.phi3_deg,
                p.sequence,
                if p.site == Site::Elbow { "elbow" } else { "wrist" },
                p.measured_n,
                p.ideal_n,
                p.predicted_n.map_or(String::new(), |v| v.to_string()),
                p.deviation_n
            ));
        }
    }
    s
}
