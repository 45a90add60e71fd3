//! Bands panel: import a tensile-test export (preview and column mapping), set the band's
//! geometry and the model, fit in the background, and see the data by cycle with the fitted
//! curve, the residuals, the softening per cycle and the zero-free-length range; assign bands to
//! the design's springs and see whether they stay in range over the workspace.

use egui_plot::{Legend, Line, PlotPoints, Points, Polygon};
use poise_core::bands::hyperelastic::Model;
use poise_core::bands::material::SpringBands;
use poise_core::units::Unit;

use super::{BandsAction, BandsView, LENGTH_MM, thin};
use crate::action::Action;
use crate::document::Document;
use crate::live::LiveAnalysis;
use crate::panels::{BAD, GOOD, printable};
use crate::tools::Show;

impl BandsView {
    /// The panel, given what it shows (its plots brought up to date first).
    pub(super) fn panel(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        self.refresh_plots(show.doc);
        let busy = self.status();
        BandsPanel { doc: show.doc, live: show.live, view: self, busy, actions }.ui(ui);
    }
}

#[derive(Debug)]
pub struct BandsPanel<'a> {
    pub doc: &'a Document,
    pub live: &'a LiveAnalysis,
    pub view: &'a mut BandsView,
    /// A running import or fit: what it does and for how long.
    pub busy: Option<(String, f64)>,
    pub actions: &'a mut Vec<Action>,
}

fn number(ui: &mut egui::Ui, label: &str, v: &mut f64, unit: Unit, range: std::ops::RangeInclusive<f64>, tip: &str) {
    let l = ui.label(label);
    ui.add(crate::panels::drag(v, unit).range(range)).labelled_by(l.id).on_hover_text(tip);
}

impl BandsPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        crate::panels::controls_panel(ui, "bands_controls", 330.0).show(ui, |ui| {
            if self.doc.materials().get(self.view.selected).is_some_and(|m| m.result.is_some()) {
                egui::Panel::bottom("bands_exports")
                    .frame(crate::panels::bare_side(ui))
                    .show(ui, |ui| self.exports(ui));
            }
            egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui));
        });
        egui::CentralPanel::default().frame(crate::panels::bare_central(ui)).show(ui, |ui| self.plots(ui));
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("Bands");
        ui.label(egui::RichText::new("Tensile-test export").strong());
        match crate::panels::import_row(
            ui,
            &mut self.view.path,
            "Path of the CSV as the tester exported it",
            &self.busy,
        ) {
            crate::panels::ImportRow::Import => {
                self.actions.push(BandsAction::Import(self.view.path.clone().into()).into())
            }
            crate::panels::ImportRow::Browse => self.actions.push(Action::Browse(super::IMPORT)),
            crate::panels::ImportRow::None => {}
        }
        if let Some(t) = self.view.table.clone() {
            self.preview(ui, &t);
        }
        ui.separator();
        ui.label(egui::RichText::new("Band and model").strong());
        egui::Grid::new("band_geometry").num_columns(2).show(ui, |ui| {
            number(ui, "unloaded length", &mut self.view.length0_mm, Unit::Length, 0.1..=1e5, "L0 of one band");
            ui.end_row();
            number(ui, "cross-section", &mut self.view.area_mm2, Unit::Area, 1e-4..=1e6, "A0 of one strand");
            ui.end_row();
            let l = ui.label("strands");
            ui.add(egui::DragValue::new(&mut self.view.strands).update_while_editing(false).range(1..=16))
                .labelled_by(l.id)
                .on_hover_text("A looped band is 2 strands");
            ui.end_row();
            let l = ui.label("model");
            egui::ComboBox::from_id_salt("band_model")
                .selected_text(self.view.settings.model.name())
                .show_ui(ui, |ui| {
                    for m in Model::ALL {
                        ui.selectable_value(&mut self.view.settings.model, m, m.name());
                    }
                })
                .response
                .labelled_by(l.id)
                .on_hover_text("The hyperelastic model fitted to the loading branch");
            ui.end_row();
            let l = ui.label("branch");
            let mut steady = self.view.settings.cycle.is_none();
            ui.horizontal(|ui| {
                ui.checkbox(&mut steady, "steady state")
                    .labelled_by(l.id)
                    .on_hover_text("Fit the last cycle's loading branch");
                if !steady {
                    let mut c = self.view.settings.cycle.unwrap_or(1);
                    ui.add(egui::DragValue::new(&mut c).update_while_editing(false).range(1..=1000).prefix("cycle "))
                        .labelled_by(l.id)
                        .on_hover_text("The cycle to fit");
                    self.view.settings.cycle = Some(c);
                } else {
                    self.view.settings.cycle = None;
                }
            });
            ui.end_row();
            number(
                ui,
                "min stretch",
                &mut self.view.settings.min_stretch,
                Unit::Ratio,
                1.0..=10.0,
                "Fit only points with at least this stretch",
            );
            ui.end_row();
            // A share, typed as a percentage (as the fit reports it).
            let before = self.view.settings.tol * Unit::Percent.factor();
            let mut pct = before;
            number(
                ui,
                "ZFLS tolerance",
                &mut pct,
                Unit::Percent,
                0.1..=50.0,
                "|F − k L| ≤ tol · F in the zero-free-length range",
            );
            if pct != before {
                self.view.settings.tol = pct / Unit::Percent.factor();
            }
            ui.end_row();
        });
        let can_fit = self.view.table.is_some() && self.busy.is_none();
        if ui
            .add_enabled(can_fit, egui::Button::new("Fit"))
            .on_hover_text("Fit the band in the background and add it as a material")
            .clicked()
        {
            self.actions.push(BandsAction::Fit.into());
        }
        ui.separator();
        self.materials(ui);
        ui.separator();
        self.assignments(ui);
    }

    fn preview(&mut self, ui: &mut egui::Ui, t: &poise_core::io::import::Table) {
        ui.label(format!(
            "{} rows ({} unreadable), delimiter {:?}, {}{}",
            t.rows(),
            t.rows_skipped_count,
            t.delimiter,
            t.encoding,
            if t.decimal_comma { ", decimal commas" } else { "" }
        ));
        egui::Grid::new("band_preview").striped(true).num_columns(t.columns.len()).show(ui, |ui| {
            for c in &t.columns {
                ui.label(egui::RichText::new(printable(&c.name)).strong());
            }
            ui.end_row();
            for c in &t.columns {
                ui.label(format!("{} {}", c.quantity.name(), c.unit.as_ref().map_or("", |u| u.symbol.as_str())));
            }
            ui.end_row();
            // The values in the units the header names (the table holds SI).
            for r in 0..t.rows().min(5) {
                for c in &t.columns {
                    let to_si = c.unit.as_ref().map_or(1.0, |u| u.to_si);
                    let v = c.values[r] / to_si;
                    let cell = match c.text.get(r) {
                        Some(text) => text.clone(),
                        None if v.is_finite() => format!("{v:.5}"),
                        None => "—".to_string(),
                    };
                    ui.label(cell);
                }
                ui.end_row();
            }
        });
        egui::Grid::new("band_mapping").num_columns(3).show(ui, |ui| {
            for (k, what) in ["time", "extension", "force"].iter().enumerate() {
                let l = ui.label(*what);
                let name =
                    |i: usize| t.columns.get(i).map_or("?".to_string(), |c| format!("{i}: {}", printable(&c.name)));
                egui::ComboBox::from_id_salt(format!("map_{what}"))
                    .selected_text(name(self.view.mapping[k]))
                    .show_ui(ui, |ui| {
                        for i in 0..t.columns.len() {
                            ui.selectable_value(&mut self.view.mapping[k], i, name(i));
                        }
                    })
                    .response
                    .labelled_by(l.id)
                    .on_hover_text(format!("The column holding the {what}"));
                let detected = t
                    .columns
                    .get(self.view.mapping[k])
                    .and_then(|c| c.unit.as_ref())
                    .map_or("none".to_string(), |u| u.symbol.clone());
                let shown = self.view.units[k].clone().unwrap_or_else(|| format!("{detected} (detected)"));
                let choices: &[&str] = match k {
                    0 => &["s", "ms", "min", "h"],
                    1 => &["mm", "m", "cm", "µm", "in", "%", "mm/mm", LENGTH_MM],
                    _ => &["N", "kN", "mN", "lbf", "kgf"],
                };
                egui::ComboBox::from_id_salt(format!("unit_{what}"))
                    .selected_text(shown)
                    .show_ui(ui, |ui| {
                        ui.selectable_value(&mut self.view.units[k], None, format!("{detected} (detected)"));
                        for c in choices {
                            ui.selectable_value(&mut self.view.units[k], Some(c.to_string()), *c);
                        }
                    })
                    .response
                    .labelled_by(l.id)
                    .on_hover_text(format!(
                        "The unit of the {what} column, when the file says it wrongly or not at all"
                    ));
                ui.end_row();
            }
        });
    }

    fn materials(&mut self, ui: &mut egui::Ui) {
        ui.label(egui::RichText::new("Materials").strong());
        let mats = self.doc.materials();
        if mats.is_empty() {
            ui.label("None yet: import a test and press Fit.");
            return;
        }
        self.view.selected = self.view.selected.min(mats.len() - 1);
        for (i, m) in mats.iter().enumerate() {
            ui.horizontal(|ui| {
                ui.selectable_value(&mut self.view.selected, i, printable(&m.name)).on_hover_text(printable(&m.source));
                if ui.small_button("remove").on_hover_text("Remove this material (undoable)").clicked() {
                    self.actions.push(BandsAction::RemoveMaterial(i).into());
                }
            });
        }
        let m = &mats[self.view.selected];
        let Some(c) = &m.result else { return };
        let f = &c.fit;
        ui.label(format!(
            "{} on {} points, λ {}–{}: RMS {}, max {}",
            f.model.name(),
            f.points,
            Unit::Ratio.number(f.stretch_range[0]),
            Unit::Ratio.number(f.stretch_range[1]),
            Unit::Percent.residual(f.rms_rel_error),
            Unit::Percent.residual(f.max_rel_error)
        ));
        if !f.stable {
            ui.colored_label(BAD, "not stable (dP/dλ ≤ 0) somewhere in the fitted range");
        }
        let determined = f.determined();
        egui::Grid::new("band_params").striped(true).num_columns(3).show(ui, |ui| {
            for (i, n) in f.names.iter().enumerate() {
                ui.label(egui::RichText::new(n).monospace());
                ui.label(Model::show_estimate(n, f.parameters[i], f.std_errors[i]));
                if !determined[i] {
                    ui.colored_label(BAD, "not determined by this record")
                        .on_hover_text("Its standard error exceeds its value: the record cannot tell it apart");
                }
                ui.end_row();
            }
        });
        for u in f.undetermined() {
            if !u.correlated_with.is_empty() {
                ui.label(format!("{} trades off against {}", u.parameter, u.correlated_with.join(", ")));
            }
        }
        if let Some(s) = &c.suggestion {
            let text = if s.fits_as_well {
                format!(
                    "{} fits this record as well with {} parameters (RMS {}, AIC {:.0} against {:.0}): choose it as the model",
                    s.model.name(),
                    s.parameters,
                    Unit::Percent.residual(s.rms_rel_error),
                    s.aic,
                    s.fitted_aic
                )
            } else {
                format!(
                    "no model with fewer parameters fits as well: the best, {}, has RMS {} (AIC {:.0} against {:.0})",
                    s.model.name(),
                    Unit::Percent.residual(s.rms_rel_error),
                    s.aic,
                    s.fitted_aic
                )
            };
            ui.label(text).on_hover_text(&s.rule);
        }
        ui.label(format!("cycles: {}", c.cycles));
        if let Some(s) = &c.softening {
            ui.label(format!(
                "softening: factor {:.4}, A = {:.4}, n_c = {:.3}, within 1 % from cycle {}; whole curves: A = {:.4}, n_c = {:.3}",
                s.steady_state_factor, s.a, s.n_c, s.cycles_to_steady, s.curve_a, s.curve_n_c
            ));
        }
        if let Some(z) = &c.zfls {
            ui.label(format!(
                "ZFLS: F = {} · L within {} for L = {} (λ {}–{})",
                Unit::Stiffness.show(z.zfls_k),
                Unit::Percent.show(z.tol),
                Unit::Length.range(z.range[0], z.range[1]),
                Unit::Ratio.number(z.range[0] / m.geometry.length0_m),
                Unit::Ratio.number(z.range[1] / m.geometry.length0_m)
            ));
        }
        for p in &c.relaxation {
            let taus: Vec<String> = p.time_constants_s.iter().map(|t| Unit::Time.show(*t)).collect();
            ui.label(format!("{} hold at {}: τ = {}", p.quantity, Unit::Time.show(p.start_time_s), taus.join(", ")));
        }
    }

    /// The exports, in a strip at the foot of the controls: always in sight.
    fn exports(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            if ui.button("Export curve CSV").on_hover_text("The fitted curve: stretch, length, force").clicked() {
                self.actions.push(BandsAction::ExportCsv.into());
            }
            if ui.button("Export plots PNG").on_hover_text("This panel drawn offscreen to a PNG").clicked() {
                self.actions.push(BandsAction::ExportPng.into());
            }
        });
    }

    fn assignments(&mut self, ui: &mut egui::Ui) {
        ui.label(egui::RichText::new("Springs made of bands").strong());
        let springs = self.doc.design().linkage().springs().len();
        let mats = self.doc.materials();
        for (i, sb) in self.doc.spring_bands().iter().enumerate() {
            let check = self.live.bands.checks.iter().find(|c| c.spring == sb.spring);
            ui.horizontal(|ui| {
                ui.label(format!("spring {}: {} × {}", sb.spring, sb.bands, printable(&sb.material)));
                if ui.small_button("remove").on_hover_text("Make it an ideal spring again (undoable)").clicked() {
                    self.actions.push(BandsAction::RemoveAssignment(i).into());
                }
            });
            if let Some(c) = check {
                let color = if c.within_zfls_range { GOOD } else { BAD };
                ui.colored_label(
                    color,
                    format!(
                        "length {} (band {}, range {}): {}; force error {} / {}; stiffness ×{}",
                        Unit::Length.range(c.length_range_m[0], c.length_range_m[1]),
                        Unit::Length.range(c.band_length_range_m[0], c.band_length_range_m[1]),
                        Unit::Length.range(c.zfls_range_m[0], c.zfls_range_m[1]),
                        if c.within_zfls_range { "in range" } else { "LEAVES its range" },
                        Unit::Percent.signed(c.force_error_at_min),
                        Unit::Percent.signed(c.force_error_at_max),
                        Unit::Ratio.number(c.stiffness_ratio)
                    ),
                );
                if let Some(w) = c.extrapolation_words() {
                    ui.colored_label(BAD, format!("the band law is extrapolated here: {w}"));
                }
            }
        }
        if let Some(e) = &self.live.bands.error {
            ui.colored_label(BAD, e);
        }
        if springs == 0 || mats.is_empty() {
            return;
        }
        let (mut j, mut mi, mut n, mut off) = self.view.assign;
        j = j.clamp(1, springs);
        mi = mi.min(mats.len() - 1);
        egui::Grid::new("band_assign").num_columns(2).show(ui, |ui| {
            let l = ui.label("spring");
            ui.add(egui::DragValue::new(&mut j).update_while_editing(false).range(1..=springs))
                .labelled_by(l.id)
                .on_hover_text("The spring of the linkage");
            ui.end_row();
            let l = ui.label("material");
            egui::ComboBox::from_id_salt("assign_material")
                .selected_text(printable(&mats[mi].name))
                .show_ui(ui, |ui| {
                    for (k, m) in mats.iter().enumerate() {
                        ui.selectable_value(&mut mi, k, printable(&m.name));
                    }
                })
                .response
                .labelled_by(l.id)
                .on_hover_text("The band material");
            ui.end_row();
            let l = ui.label("bands in parallel");
            ui.add(egui::DragValue::new(&mut n).update_while_editing(false).range(1..=100))
                .labelled_by(l.id)
                .on_hover_text("How many bands make the spring");
            ui.end_row();
            // The count the spring's stiffness needs, offered.
            let k = self.doc.design().get(poise_core::Param::K(j));
            if let Some(c) = mats[mi].bands_for(k) {
                ui.label("");
                ui.horizontal(|ui| {
                    use poise_core::units::Unit;
                    ui.label(
                        egui::RichText::new(format!(
                            "k{j} = {} needs {} bands of {} each",
                            Unit::Stiffness.show(k),
                            poise_core::units::fixed(c.exact, 2),
                            Unit::Stiffness.show(c.band_k_n_per_m)
                        ))
                        .small(),
                    );
                    if c.bands <= 100
                        && c.bands != n
                        && ui
                            .small_button(format!("use {}", c.bands))
                            .on_hover_text("The nearest whole count")
                            .clicked()
                    {
                        n = c.bands;
                    }
                });
                ui.end_row();
            }
            number(
                ui,
                "mount offset",
                &mut off,
                Unit::Length,
                -1e4..=1e4,
                "Band length minus spring length (cables, hooks)",
            );
            ui.end_row();
        });
        self.view.assign = (j, mi, n, off);
        if ui
            .button("Make spring of bands")
            .on_hover_text("Check this spring against the band over the workspace")
            .clicked()
        {
            self.actions.push(
                BandsAction::Assign(SpringBands {
                    spring: j,
                    material: mats[mi].name.clone(),
                    bands: n,
                    mount_offset_m: off / 1000.0,
                })
                .into(),
            );
        }
    }

    fn plots(&mut self, ui: &mut egui::Ui) {
        let (Some(_), Some((_, _, p))) = (self.doc.materials().get(self.view.selected), &self.view.plots) else {
            ui.centered_and_justified(|ui| ui.label("Import a tensile test and fit it to see the band here."));
            return;
        };
        let p = p.clone();
        let h = ui.available_height();
        let w = ui.available_width();
        let colors = [
            egui::Color32::from_rgb(31, 119, 180),
            egui::Color32::from_rgb(255, 127, 14),
            egui::Color32::from_rgb(44, 160, 44),
            egui::Color32::from_rgb(148, 103, 189),
            egui::Color32::from_rgb(140, 86, 75),
        ];
        let legend = || Legend::default().text_style(egui::TextStyle::Small).background_alpha(0.6);
        ui.horizontal(|ui| {
            ui.vertical(|ui| {
                ui.set_width(w * 0.5 - 6.0);
                let top = crate::panels::legend_room(
                    p.branches.iter().flat_map(|(_, pts)| pts.iter().map(|q| q[1])),
                    p.branches.len() + 1,
                    h * 0.5 - 12.0,
                );
                crate::panels::plot("band_force")
                    .height(h * 0.5 - 12.0)
                    .include_y(top.unwrap_or(0.0))
                    .legend(legend())
                    .x_axis_label("stretch λ")
                    .y_axis_label("force (N)")
                    .show(ui, |pu| {
                        for (i, (cycle, pts)) in p.branches.iter().enumerate() {
                            pu.points(
                                Points::new(format!("cycle {cycle}"), PlotPoints::from(pts.clone()))
                                    .radius(1.5)
                                    .color(colors[i % colors.len()]),
                            );
                        }
                        pu.line(
                            Line::new("fit", PlotPoints::from(p.curve.clone())).width(2.0).color(egui::Color32::BLACK),
                        );
                    });
                crate::panels::plot("band_residuals")
                    .height(h * 0.5 - 12.0)
                    .legend(legend())
                    .x_axis_label("stretch λ")
                    .y_axis_label("error (%)")
                    .show(ui, |pu| {
                        pu.points(Points::new("(model − data)/data", PlotPoints::from(thin(&p.residuals))).radius(1.5));
                    });
            });
            ui.vertical(|ui| {
                // A record of one or two cycles has no softening to plot: its note alone, and the
                // zero-free-length plot takes the whole column.
                let zfls_height = if p.softening.is_empty() {
                    ui.label(
                        egui::RichText::new("softening per cycle: needs a record of three or more cycles").small(),
                    );
                    h - 30.0
                } else {
                    crate::panels::plot("band_softening")
                        .height(h * 0.5 - 12.0)
                        .legend(legend())
                        .x_axis_label("cycle")
                        .y_axis_label("force at reference stretch (N)")
                        .show(ui, |pu| {
                            pu.points(Points::new("per cycle", PlotPoints::from(p.softening.clone())).radius(4.0));
                            pu.line(Line::new("F∞(1 + A e^(−(n−1)/n_c))", PlotPoints::from(p.softening_fit.clone())));
                        });
                    h * 0.5 - 12.0
                };
                // Lengths in millimetres, as everywhere else at the UI edge; the legend in the
                // upper left, which the rising force leaves free, with headroom above the data.
                let mm = |v: &[[f64; 2]]| -> Vec<[f64; 2]> { v.iter().map(|q| [q[0] * 1e3, q[1]]).collect() };
                let top_y = crate::panels::legend_headroom(p.force_length.iter().map(|q| q[1]));
                crate::panels::plot("band_zfls")
                    .height(zfls_height)
                    .legend(legend().position(egui_plot::Corner::LeftTop))
                    .include_y(top_y.unwrap_or(0.0))
                    .x_axis_label("length (mm)")
                    .y_axis_label("force (N)")
                    .show(ui, |pu| {
                        if let Some([a, b]) = p.zfls_range {
                            let top = p.force_length.iter().map(|q| q[1]).fold(0.0, f64::max);
                            let (a, b) = (a * 1e3, b * 1e3);
                            pu.polygon(
                                Polygon::new(
                                    "ZFLS range",
                                    PlotPoints::from(vec![[a, 0.0], [b, 0.0], [b, top], [a, top]]),
                                )
                                .fill_color(GOOD.gamma_multiply(0.15))
                                .stroke(egui::Stroke::new(1.0, GOOD)),
                            );
                        }
                        pu.points(Points::new("data", PlotPoints::from(mm(&p.force_length))).radius(1.5));
                        pu.line(Line::new("F = k L", PlotPoints::from(mm(&p.zfls_line))).width(2.0));
                    });
            });
        });
    }
}
