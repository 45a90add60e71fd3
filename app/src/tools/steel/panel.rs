//! Steel springs panel: which spring, where its steel spring comes from and behind what pulley;
//! the candidates found, with a pick; the realised spring's law against the wire's extension
//! with its zero-free-length range and the workspace's extensions; the design's balance by the
//! steel law.

use egui::RichText;
use egui_plot::{Legend, Line, PlotPoints, Polygon};
use poise_core::coil::Rank;
use poise_core::units::Unit;

use super::{Found, SourceChoice, SteelAction, SteelView, candidate_name, coil_lines, coil_name};
use crate::action::Action;
use crate::document::Document;
use crate::live::LiveAnalysis;
use crate::panels::{BAD, GOOD, OUT_OF_RANGE, STEEL, WARN};
use crate::tools::Show;

/// Candidates listed at most (the rest are worse by the ranking).
pub const LISTED: usize = 40;

impl SteelView {
    pub(super) fn panel(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        let spring = self.shown_spring(show.doc);
        let busy = self.found.job().map(|j| (j.label().to_string(), j.status().elapsed_s));
        let found = self.found_now(show.doc).cloned();
        let stale = found.is_none() && self.found.result().is_some();
        let law = self.shown.as_ref().filter(|s| s.spring == spring).and_then(|s| s.law.clone());
        let gpu = show.gpu_3d;
        SteelPanel { doc: show.doc, live: show.live, view: self, spring, busy, found, stale, law, gpu, actions }.ui(ui);
    }
}

#[derive(Debug)]
pub struct SteelPanel<'a> {
    pub doc: &'a Document,
    pub live: &'a LiveAnalysis,
    pub view: &'a mut SteelView,
    pub spring: usize,
    /// A running search: what it does and for how long.
    pub busy: Option<(String, f64)>,
    pub found: Option<Result<Found, String>>,
    /// A search was made for another spring or an earlier design.
    pub stale: bool,
    pub law: Option<poise_core::coil::fit::LawPlot>,
    /// The wgpu 3D renderer is installed.
    pub gpu: bool,
    pub actions: &'a mut Vec<Action>,
}

fn number(
    ui: &mut egui::Ui,
    label: &str,
    v: &mut f64,
    unit: Unit,
    range: std::ops::RangeInclusive<f64>,
    speed: f64,
    tip: &str,
) {
    let l = ui.label(label);
    ui.add(crate::panels::drag(v, unit).range(range).speed(speed)).labelled_by(l.id).on_hover_text(tip);
    ui.end_row();
}

impl SteelPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        crate::panels::controls_panel(ui, "steel_controls", 320.0)
            .show(ui, |ui| egui::ScrollArea::vertical().show(ui, |ui| self.controls(ui)));
        egui::CentralPanel::default().frame(crate::panels::bare_central(ui)).show(ui, |ui| {
            let h = ui.available_height();
            egui::Panel::bottom("steel_law")
                .frame(crate::panels::bare_side(ui))
                .resizable(true)
                .min_size(160.0)
                .default_size((0.45 * h).max(160.0))
                .show(ui, |ui| {
                    ui.columns(2, |cols| {
                        self.law_plot(&mut cols[0]);
                        super::view3d::Steel3dPanel {
                            doc: self.doc,
                            live: self.live,
                            camera: &mut self.view.camera,
                            gpu: self.gpu,
                        }
                        .ui(&mut cols[1]);
                    })
                });
            egui::ScrollArea::both().id_salt("steel_candidates").show(ui, |ui| self.candidates(ui));
        });
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.heading("Steel springs");
        ui.label("A helical extension spring behind a wire and pulley acts as a zero-free-length spring while its coils are open and its stress allowable.");
        ui.add_space(4.0);
        let n = self.doc.design().linkage().springs().len();
        if n == 0 {
            ui.label("The design has no spring: add one in the Linkage tab.");
            return;
        }
        let name = |j: usize| format!("spring {j} ({})", self.doc.realisation(j));
        egui::ComboBox::from_label("realise")
            .selected_text(name(self.spring))
            .show_ui(ui, |ui| {
                for j in 1..=n {
                    if ui.selectable_label(j == self.spring, name(j)).clicked() {
                        self.actions.push(SteelAction::Show(j).into());
                    }
                }
            })
            .response
            .on_hover_text("The design's spring to realise as a steel spring");
        self.settings(ui);
        ui.add_space(6.0);
        ui.horizontal(|ui| {
            let go = ui
                .add_enabled(self.busy.is_none(), egui::Button::new(format!("Find springs for spring {}", self.spring)))
                .on_hover_text(
                    "Size springs, or search the catalogue, for this spring over the workspace (in the background)",
                );
            if go.clicked() {
                self.actions.push(SteelAction::Search.into());
            }
            if let Some((what, s)) = &self.busy {
                ui.spinner();
                ui.label(format!("{what} ({s:.0} s)"));
            }
        });
        ui.separator();
        self.realised(ui);
    }

    fn settings(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.view.settings;
        ui.horizontal_wrapped(|ui| {
            ui.label("from");
            ui.radio_value(&mut s.source, SourceChoice::Size, "sizing")
                .on_hover_text("Size springs over the standard wire diameters and the index range");
            ui.radio_value(&mut s.source, SourceChoice::Sample, "sample catalogue")
                .on_hover_text("The bundled sample of 208 illustrative music-wire springs (not supplier data)");
            ui.radio_value(&mut s.source, SourceChoice::File, "catalogue file")
                .on_hover_text("A spring maker's CSV: part, k, F_i, L_f, L_max or F_max, d, D (units in the header)");
        });
        if s.source == SourceChoice::File {
            ui.horizontal(|ui| {
                ui.add(
                    egui::TextEdit::singleline(&mut s.catalogue_path).desired_width(180.0).hint_text("catalogue.csv"),
                );
                if ui.button("Browse…").clicked() {
                    self.actions.push(SteelAction::BrowseCatalogue.into());
                }
            });
        }
        egui::Grid::new("steel_settings").num_columns(2).spacing([8.0, 3.0]).show(ui, |ui| {
            let l = ui.label("wire");
            egui::ComboBox::from_id_salt("steel_wire")
                .selected_text(s.material.clone())
                .show_ui(ui, |ui| {
                    for w in self.doc.wires().iter().cloned().chain(poise_core::coil::wires()) {
                        ui.selectable_value(&mut s.material, w.name.clone(), &w.name).on_hover_text(&w.label);
                    }
                })
                .response
                .labelled_by(l.id)
                .on_hover_text("The wire's material: its strength, shear modulus and density");
            ui.end_row();
            if s.source == SourceChoice::Size {
                number(ui, "index from", &mut s.index[0], Unit::Ratio, 2.0..=30.0, 0.1, "Smallest spring index C = D/d (4 is usual)");
                number(ui, "index to", &mut s.index[1], Unit::Ratio, 2.0..=30.0, 0.1, "Largest spring index C = D/d (12 is usual)");
            } else {
                let l = ui.label("up to");
                ui.add(egui::DragValue::new(&mut s.max_parallel).range(1..=6).speed(0.05).suffix(" in parallel"))
                    .labelled_by(l.id)
                    .on_hover_text("Stock springs side by side where one is too weak");
                ui.end_row();
            }
            number(
                ui,
                "utilisation ≤",
                &mut s.max_utilisation,
                Unit::Ratio,
                0.05..=1.0,
                0.01,
                "The largest share of the allowable stresses at the longest extension (0.8 keeps a 25 % margin)",
            );
            ui.label("rank by");
            ui.horizontal(|ui| {
                ui.radio_value(&mut s.rank, Rank::Mass, "mass");
                ui.radio_value(&mut s.rank, Rank::Length, "length");
            });
            ui.end_row();
            number(
                ui,
                "pulley radius",
                &mut s.pulley_radius_mm,
                Unit::Length,
                0.0..=100.0,
                0.1,
                "The pulley at A: 0 is a pin (exact); a real pulley moves the force line, and its torque error is computed over the workspace",
            );
            let l = ui.label("spring axis");
            ui.horizontal(|ui| {
                let mut auto = s.axis_deg.is_none();
                if ui
                    .checkbox(&mut auto, "auto")
                    .on_hover_text("B's mean direction from A turned by 90°, so that the wire wraps about a quarter turn")
                    .changed()
                {
                    s.axis_deg = if auto { None } else { Some(90.0) };
                }
                if let Some(a) = &mut s.axis_deg {
                    ui.add(crate::panels::drag(a, Unit::Angle).range(-360.0..=360.0).speed(0.5))
                        .labelled_by(l.id)
                        .on_hover_text("The spring's axis from the pulley towards its anchor, in A's link (0° along the link)");
                }
            });
            ui.end_row();
            number(ui, "friction μ", &mut s.friction, Unit::Ratio, 0.0..=0.5, 0.005, "The pulley's friction (capstan): reported as a band of torque error");
        });
        if s.index[0] > s.index[1] {
            s.index.swap(0, 1);
        }
    }

    /// The shown spring's steel spring, its range and the design's balance by the steel law.
    fn realised(&mut self, ui: &mut egui::Ui) {
        let j = self.spring;
        let Some(c) = self.doc.spring_coil(j) else {
            ui.label(format!(
                "Spring {j} is {}: pick a steel spring from the list to realise it.",
                self.doc.realisation(j)
            ));
            return;
        };
        ui.label(RichText::new(format!("Spring {j}: {}", coil_name(c))).strong());
        for line in coil_lines(c) {
            ui.label(line);
        }
        // The settings are for the next search: say so where they differ from the spring in use.
        let s = &self.view.settings;
        let same = poise_core::finite::same_to_round_off;
        let differs = !same(s.pulley_radius_mm / 1e3, c.pulley.radius_m)
            || s.friction != c.pulley.friction
            || s.axis_deg.is_some_and(|a| !same(a.to_radians(), c.pulley.axis_rad));
        if differs {
            ui.colored_label(
                WARN,
                "The pulley settings above differ from this spring's: find springs and use one to apply them",
            );
        }
        if let Some(check) = self.live.steel.checks.iter().find(|s| s.spring == j) {
            match &check.placed {
                Ok((r, layout, in_range)) => {
                    let ext = [r.path_range_m[0] - c.offset_m, r.path_range_m[1] - c.offset_m];
                    ui.colored_label(
                        if *in_range { GOOD } else { OUT_OF_RANGE },
                        format!(
                            "wire extension {} over the workspace: {}",
                            Unit::Length.range(ext[0], ext[1]),
                            if *in_range { "in range" } else { "out of range" }
                        ),
                    );
                    ui.label(format!(
                        "wire {}; anchor at {} on link {}; pulley error ≤ {}",
                        Unit::Length.show(layout.wire_length_m),
                        poise_core::units::point_mm(layout.anchor_m[0], layout.anchor_m[1]),
                        layout.link,
                        r.torque_error_nm.iter().map(|e| Unit::Torque.residual(*e)).collect::<Vec<_>>().join(", ")
                    ));
                }
                Err(e) => {
                    ui.colored_label(BAD, format!("cannot be laid out: {e}"));
                }
            }
            for m in crate::live::steel_marks(check) {
                if m.kind == crate::live::MarkKind::Note {
                    ui.colored_label(WARN, m.text);
                }
            }
            if let Some((rate, _)) = check.rate_mismatch
                && ui
                    .button(format!("Take {} as k{j}", Unit::Stiffness.show(rate)))
                    .on_hover_text(
                        "Set the design's k to the steel springs' rate (undoable), then solve the other unknowns again",
                    )
                    .clicked()
            {
                self.actions.push(Action::SetParam(poise_core::Param::K(j), rate));
            }
        }
        match &self.live.steel.balance {
            Some(Ok(b)) => {
                ui.colored_label(
                    if b.balanced { GOOD } else { WARN },
                    format!(
                        "By the steel law the design is {}: energy spread {} of {}",
                        if b.balanced { "balanced" } else { "not balanced" },
                        poise_core::units::Unit::Energy.residual(b.energy_spread_j),
                        poise_core::units::Unit::Energy.show(b.energy_scale_j)
                    ),
                );
            }
            Some(Err(e)) => {
                ui.colored_label(BAD, format!("The steel check could not run: {e}"));
            }
            None => {}
        }
        if ui.button(format!("Make spring {j} ideal")).on_hover_text("Its steel spring goes (undoable)").clicked() {
            self.actions.push(SteelAction::MakeIdeal(j).into());
        }
    }

    fn candidates(&mut self, ui: &mut egui::Ui) {
        let found = match &self.found {
            None => {
                let text = if self.stale {
                    "The design or the spring changed since the last search: find springs again."
                } else {
                    "Find springs to list the candidates here, the best first."
                };
                ui.label(text);
                return;
            }
            Some(Err(e)) => {
                ui.colored_label(BAD, format!("Nothing found: {e}"));
                return;
            }
            Some(Ok(f)) => f,
        };
        let p = &found.prep;
        ui.label(
            RichText::new(format!(
                "{} candidates {} for spring {}: k = {}, wire extension {}{}",
                found.candidates.len(),
                found.source,
                p.spring,
                Unit::Stiffness.show(p.k_n_per_m),
                Unit::Length.range(p.extension_range_m[0], p.extension_range_m[1]),
                if found.left_out > 0 {
                    format!(" ({} catalogue rows left out)", found.left_out)
                } else {
                    String::new()
                }
            ))
            .strong(),
        );
        let current = self.doc.spring_coil(p.spring).map(|c| (c.coil.clone(), c.parallel));
        // Scrolled sideways in a narrow window, so that the Use column is never cut off.
        egui::ScrollArea::horizontal().id_salt("steel_candidates_scroll").show(ui, |ui| {
            egui::Grid::new("steel_candidates_grid").striped(true).num_columns(11).spacing([10.0, 3.0]).show(
                ui,
                |ui| {
                    for h in [
                        "",
                        "spring",
                        "n",
                        "k (N/m)",
                        "Δk",
                        "F_i (N)",
                        "L_f (mm)",
                        "ZFL range (mm)",
                        "utilisation",
                        "mass (kg)",
                        "",
                    ] {
                        ui.label(RichText::new(h).small().strong());
                    }
                    ui.end_row();
                    for (i, c) in found.candidates.iter().take(LISTED).enumerate() {
                        ui.label(format!("{}", i + 1));
                        ui.label(candidate_name(&c.coil));
                        ui.label(c.parallel.to_string());
                        ui.label(Unit::Stiffness.number(c.rate_n_per_m));
                        // What rounds to zero reads 0.00 %, unsigned.
                        let pct = Unit::Percent.show(c.rate_error);
                        ui.label(if pct == Unit::Percent.show(0.0) { pct } else { Unit::Percent.signed(c.rate_error) });
                        ui.label(Unit::Force.number(c.coil.initial_tension_n));
                        ui.label(Unit::Length.number(c.coil.free_length_m));
                        let z = c.coil.zfl_range_m();
                        ui.label(format!("{}–{}", Unit::Length.number(z[0]), Unit::Length.number(z[1])));
                        ui.label(Unit::Ratio.number(c.utilisation));
                        ui.label(c.mass_kg.map_or("–".into(), |m| Unit::Mass.number(m)));
                        let here = current.as_ref().is_some_and(|(coil, n)| *coil == c.coil && *n == c.parallel);
                        if here {
                            ui.colored_label(GOOD, "in use");
                        } else if ui
                            .button("Use")
                            .on_hover_text(format!("Realise spring {} by this spring (undoable)", p.spring))
                            .clicked()
                        {
                            self.actions.push(SteelAction::Pick(i).into());
                        }
                        ui.end_row();
                    }
                },
            );
        });
        if found.candidates.len() > LISTED {
            ui.label(format!("… and {} more, worse by the ranking", found.candidates.len() - LISTED));
        }
    }

    fn law_plot(&mut self, ui: &mut egui::Ui) {
        let Some(p) = &self.law else {
            ui.label(format!("Spring {}'s law appears here once it is realised as a steel spring.", self.spring));
            return;
        };
        let mm = |v: &[[f64; 2]]| -> Vec<[f64; 2]> { v.iter().map(|q| [q[0] * 1e3, q[1]]).collect() };
        let top = p.ideal.iter().chain(&p.law).map(|q| q[1]).fold(0.0, f64::max);
        let band = |name: &str, [a, b]: [f64; 2], color: egui::Color32| {
            Polygon::new(name, PlotPoints::from(vec![[a * 1e3, 0.0], [b * 1e3, 0.0], [b * 1e3, top], [a * 1e3, top]]))
                .fill_color(color.gamma_multiply(0.15))
                .stroke(egui::Stroke::new(1.0, color))
        };
        let in_range = p.zfl_range_m[0] <= p.workspace_extension_m[0] && p.workspace_extension_m[1] <= p.zfl_range_m[1];
        ui.label(format!(
            "Spring {}: tension against the wire's extension s − δ; utilisation {} at the longest",
            p.spring,
            Unit::Ratio.number(p.utilisation)
        ));
        crate::panels::plot("steel_law")
            .legend(
                Legend::default()
                    .text_style(egui::TextStyle::Small)
                    .background_alpha(0.6)
                    .position(egui_plot::Corner::LeftTop),
            )
            .include_y(crate::panels::legend_headroom([top]).unwrap_or(top))
            .x_axis_label("extension (mm)")
            .y_axis_label("force (N)")
            .show(ui, |pu| {
                pu.polygon(band("zero-free-length range", p.zfl_range_m, GOOD));
                pu.polygon(band("workspace", p.workspace_extension_m, if in_range { STEEL } else { OUT_OF_RANGE }));
                pu.line(
                    Line::new("ideal: F = k e", PlotPoints::from(mm(&p.ideal)))
                        .allow_band(false)
                        .width(1.5)
                        .style(egui_plot::LineStyle::dashed_loose()),
                );
                pu.line(
                    Line::new("steel spring behind its wire", PlotPoints::from(mm(&p.law)))
                        .allow_band(false)
                        .width(2.5)
                        .color(STEEL),
                );
            });
    }
}
