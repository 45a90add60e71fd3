//! The Tolerance panel: the tolerances table, the Monte Carlo on a worker thread, a fan chart of
//! the force error over a joint's range (P50 / P95 / max) and the sensitivity bars.

use egui::{Color32, Sense, Vec2};
use egui_plot::{Legend, Line, PlotPoints};
use poise_core::Param;
use poise_core::units::Unit;

use super::{SteelRow, TolRow, ToleranceAction, ToleranceView};
use crate::action::Action;
use crate::tools::Show;

impl ToleranceView {
    /// The panel, given what it shows.
    pub(super) fn panel(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        let candidates: Vec<Param> =
            show.doc.design().linkage().params().into_iter().filter(|p| *p != Param::G).collect();
        let busy = self.run.progress();
        let stale = self.run.is_stale(show.doc.revision()) || self.form_changed();
        let joints = show.doc.design().linkage().links().saturating_sub(1);
        let max_samples = poise_core::robust::tolerance::max_samples(show.doc.workspace().poses(joints).len());
        TolerancePanel { doc: show.doc, view: self, candidates, busy, stale, max_samples, actions }.ui(ui);
    }
}

#[derive(Debug)]
pub struct TolerancePanel<'a> {
    pub doc: &'a crate::document::Document,
    pub view: &'a mut ToleranceView,
    pub candidates: Vec<Param>,
    /// Samples done and in all, seconds, while it runs.
    pub busy: Option<(usize, usize, f64)>,
    /// The design changed since the result.
    pub stale: bool,
    /// The most samples the workspace allows.
    pub max_samples: usize,
    pub actions: &'a mut Vec<Action>,
}

impl TolerancePanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let v = &mut *self.view;
        ui.heading("Tolerance");
        ui.label(egui::RichText::new("± each tolerance: absolute, or % of the value").small());
        let mut remove = None;
        egui::Grid::new("tol_rows").num_columns(5).show(ui, |ui| {
            for (i, row) in v.rows.iter_mut().enumerate() {
                let l = ui.label(egui::RichText::new(format!("tolerance {}", i + 1)).small());
                let before = *row;
                egui::ComboBox::from_id_salt(format!("tol_param_{i}"))
                    .selected_text(row.param.to_string())
                    .width(60.0)
                    .show_ui(ui, |ui| {
                        for p in &self.candidates {
                            ui.selectable_value(&mut row.param, *p, p.to_string());
                        }
                    })
                    .response
                    .labelled_by(l.id)
                    .on_hover_text("The parameter");
                if row.param != before.param {
                    *row = before.with_param(row.param);
                }
                let unit = if row.relative { Unit::Percent } else { Unit::of_param(row.param) };
                spread_value(ui, &mut row.value, unit, l.id, &row.param.to_string());
                let was = row.relative;
                ui.toggle_value(&mut row.relative, "%").labelled_by(l.id).on_hover_text("Relative (% of the value)");
                if row.relative != was {
                    *row = TolRow::typical(row.param, row.relative);
                }
                if ui.small_button("remove").on_hover_text("Remove this tolerance").clicked() {
                    remove = Some(i);
                }
                ui.end_row();
            }
        });
        if let Some(i) = remove {
            v.rows.remove(i);
        }
        if let Some(&p) = self.candidates.iter().find(|p| !v.rows.iter().any(|r| r.param == **p))
            && ui.button("+ tolerance").on_hover_text("Add a parameter's tolerance").clicked()
        {
            let relative = p.dimension() != poise_core::Dimension::Length;
            v.rows.push(TolRow::typical(p, relative));
        }
        if !self.doc.project().spring_coils.is_empty() {
            steel_rows(ui, self.doc, v);
        }
        // A count the workspace does not allow (a file's, or before the workspace grew) is brought within it.
        v.samples = v.samples.min(self.max_samples.max(10));
        ui.horizontal(|ui| {
            ui.radio_value(&mut v.normal, false, "uniform").on_hover_text("Uniform within ± each tolerance");
            ui.radio_value(&mut v.normal, true, "normal").on_hover_text("Normal with σ the tolerance");
            let l = ui.label("samples");
            ui.add(
                egui::DragValue::new(&mut v.samples)
                    .update_while_editing(false)
                    .range(10..=self.max_samples.max(10))
                    .speed(10),
            )
            .labelled_by(l.id)
            .on_hover_text(format!(
                "Monte Carlo samples, each over the whole workspace (at most {} over its poses)",
                self.max_samples
            ));
            let l = ui.label("seed");
            ui.add(egui::DragValue::new(&mut v.seed).update_while_editing(false).range(0..=1_000_000))
                .labelled_by(l.id)
                .on_hover_text("The same seed gives the same samples");
        });
        ui.checkbox(&mut v.band_scatter, "bands' scatter (their fits' standard errors)");
        ui.checkbox(&mut v.live, format!("follow every edit ({} samples while dragging)", super::LIVE_SAMPLES))
            .on_hover_text("Once run, the analysis is recomputed after each edit: with fewer samples while a value is dragged, with all of them when the drag ends");
        if !v.rows.is_empty() {
            // The toleranced parameters' values, to drag here: the fan and P95 follow.
            egui::CollapsingHeader::new("nominal values").id_salt("tol_nominal").default_open(true).show(ui, |ui| {
                egui::Grid::new("tol_nominal_grid").num_columns(3).show(ui, |ui| {
                    for row in &v.rows {
                        crate::panels::param_row(ui, self.doc, row.param, true, self.actions);
                    }
                });
                let solved: Vec<String> =
                    v.rows.iter().filter(|r| self.doc.is_unknown(r.param)).map(|r| r.param.to_string()).collect();
                if !solved.is_empty() {
                    ui.colored_label(
                        crate::panels::WARN,
                        format!(
                            "{} {}: the analysis re-solves {} for balance, from the value{} shown as a start; mark one \
                             known to hold it where you drag it",
                            solved.join(", "),
                            if solved.len() == 1 { "is an unknown" } else { "are unknowns" },
                            if solved.len() == 1 { "it" } else { "them" },
                            if solved.len() == 1 { "" } else { "s" },
                        ),
                    );
                }
            });
        }
        let none = v.rows.is_empty() && v.steel_rows.is_empty();
        let ready =
            ("Run", "Monte Carlo on a worker thread", none.then_some("not ready: add a tolerance (+ tolerance)"));
        let actions = (ToleranceAction::Run.into(), ToleranceAction::Cancel.into());
        crate::panels::run_row(ui, ready, self.busy, "samples", actions, self.actions);
        let Some(r) = crate::panels::outcome(ui, v.run.result()) else { return };
        report_ui(ui, r, (self.doc, self.stale, &v.live_note), &mut v.fan_joint);
    }
}

/// The fan plot's height (px).
const FAN_PX: f32 = 170.0;

/// The analysis's answer: what it analysed, the statistics, the worst case, the fan of one
/// joint (`fan_joint`, chosen here) and the tolerances' shares of the variance.
fn report_ui(
    ui: &mut egui::Ui,
    r: &poise_core::robust::tolerance::ToleranceReport,
    (doc, stale, live_note): (&crate::document::Document, bool, &Option<String>),
    fan_joint: &mut usize,
) {
    ui.separator();
    if let Some(n) = live_note.as_ref() {
        ui.colored_label(crate::panels::WARN, format!("not following the last edit: {n}"));
    } else if stale {
        ui.colored_label(crate::panels::BAD, "for the design before the last edit: Run again");
    }
    ui.label(format!(
        "{} samples over {} poses; the force a hand at link {} {} must add",
        r.samples,
        r.poses,
        r.point.link,
        poise_core::units::point_mm(r.point.local_m[0], r.point.local_m[1])
    ));
    // Which design: the balanced one (the unknowns re-solved for the values as edited), or
    // the stored one where the project names no unknowns.
    let unknowns: Vec<String> = doc.unknowns().iter().map(|p| p.to_string()).collect();
    ui.label(
        egui::RichText::new(if unknowns.is_empty() {
            "the design as stored (it names no unknowns to re-solve)".to_string()
        } else {
            format!("the balanced design: {} solved for the values as edited", unknowns.join(", "))
        })
        .small()
        .weak(),
    );
    if let Some(w) = &r.nominal_not_balanced {
        ui.colored_label(
            crate::panels::WARN,
            format!("the design as it stands is {w}: the spread is about a design off balance before any tolerance"),
        );
    }
    for p in &r.inert_tolerances {
        ui.colored_label(
            crate::panels::WARN,
            format!(
                "{p}'s tolerance acts on nothing over this workspace (a banded spring's k: its force is its bands' law, whose scatter is the bands: share); the worst case leaves it out"
            ),
        );
    }
    egui::Grid::new("tol_stats").num_columns(4).striped(true).show(ui, |ui| {
        for h in ["", "P50", "P95", "max"] {
            ui.label(egui::RichText::new(h).strong());
        }
        ui.end_row();
        for j in &r.joint_torque_nm {
            ui.label(format!("J{} torque (N·m)", j.joint));
            for x in [j.p50, j.p95, j.max] {
                ui.label(Unit::Torque.number(x));
            }
            ui.end_row();
        }
        let f = &r.point_force_error_n;
        ui.label("hand force (N)");
        for x in [f.p50, f.p95, f.max] {
            ui.label(Unit::Force.number(x));
        }
        ui.end_row();
    });
    ui.label(format!(
        "worst case {} ({} corners{}); the nominal design {}",
        poise_core::units::Unit::Force.show(r.worst_case.point_force_error_n),
        r.worst_case.corners,
        if r.worst_case.band_scatter_left_out { ", without the bands' scatter, which the max above has" } else { "" },
        poise_core::units::Unit::Force.error(r.nominal_point_force_error_n)
    ));
    if r.point_force_excluded_poses > 0 {
        ui.label(format!(
            "{} of {} poses left out of the hand force: the arm within about 3° of straight or folded, where the hand cannot resist a force along it",
            r.point_force_excluded_poses, r.poses
        ));
    }
    for w in &r.band_extrapolation {
        ui.colored_label(crate::panels::BAD, format!("band law extrapolated: {w}"));
    }
    ui.horizontal(|ui| {
        ui.label("fan over");
        for f in &r.fans {
            ui.selectable_value(&mut *fan_joint, f.joint, format!("J{}", f.joint));
        }
        // The fan is a slice: the table's figures are over the whole workspace.
        ui.label(
            egui::RichText::new("(the other joints at the reference pose; the table is over the whole workspace)")
                .small()
                .weak(),
        );
    });
    if let Some(f) = r.fans.iter().find(|f| f.joint == *fan_joint) {
        if f.reference_moved {
            let held: Vec<String> = f.held().iter().map(|(k, a)| format!("J{k} at {}", Unit::Angle.show(*a))).collect();
            ui.label(
                egui::RichText::new(format!(
                    "this fan holds {}: at the reference pose the arm is straight or folded all along it, where the hand force is undefined",
                    held.join(", ")
                ))
                .small(),
            );
        }
        let pts = |y: &[f64]| {
            // Angles where the force error is undefined are left out.
            PlotPoints::from(
                f.angle_rad
                    .iter()
                    .zip(y)
                    .filter(|(_, b)| b.is_finite())
                    .map(|(a, b)| [a.to_degrees(), *b])
                    .collect::<Vec<_>>(),
            )
        };
        // From 0 (the plot includes it), room above the curves for the legend's four lines.
        let top = crate::panels::legend_room(f.max.iter().copied().chain([0.0]), 4, FAN_PX);
        crate::panels::plot("tol_fan")
            .height(FAN_PX)
            .include_y(0.0)
            .include_y(top.unwrap_or(1.0))
            .legend(Legend::default().text_style(egui::TextStyle::Small).background_alpha(0.6))
            .x_axis_label(format!("J{} angle (°)", f.joint))
            .y_axis_label("force error (N)")
            .allow_scroll(false)
            .show(ui, |p| {
                p.line(Line::new("max", pts(&f.max)).width(1.0));
                p.line(Line::new("P95", pts(&f.p95)).width(2.0));
                p.line(Line::new("P50", pts(&f.p50)).width(2.0));
                p.line(Line::new("nominal", pts(&f.nominal)).width(1.0));
            });
    }
    ui.label(egui::RichText::new("Each tolerance's share of the variance (first order)").strong());
    let dark = ui.visuals().dark_mode;
    let bar = if dark { Color32::from_rgb(120, 160, 220) } else { Color32::from_rgb(45, 85, 150) };
    // A grid, so that the bars line up whatever the names' widths (`bands:vhb4910`).
    egui::Grid::new("tol_shares").num_columns(3).show(ui, |ui| {
        for s in &r.sensitivity {
            ui.label(egui::RichText::new(&s.param).monospace());
            let (rect, _) = ui.allocate_exact_size(Vec2::new(160.0, 12.0), Sense::hover());
            ui.painter().rect_filled(rect, 2.0, ui.visuals().faint_bg_color);
            let mut filled = rect;
            filled.set_width(rect.width() * s.share.clamp(0.0, 1.0) as f32);
            ui.painter().rect_filled(filled, 2.0, bar);
            ui.label(if s.share == 0.0 { "none".to_string() } else { Unit::Percent.show(s.share) });
            ui.end_row();
        }
    });
}

/// The steel springs' tolerances: a spring's initial tension (% or N) or its pulley's radius
/// (mm); their rate scatters with the spring's k above.
fn steel_rows(ui: &mut egui::Ui, doc: &crate::document::Document, v: &mut ToleranceView) {
    use poise_core::robust::tolerance::SteelQuantity;
    let springs: Vec<usize> = doc.project().spring_coils.iter().map(|c| c.spring).collect();
    ui.label(egui::RichText::new("steel springs (their rate: the spring's k above)").small());
    let mut remove = None;
    egui::Grid::new("tol_steel_rows").num_columns(5).show(ui, |ui| {
        for (i, row) in v.steel_rows.iter_mut().enumerate() {
            let l = ui.label(egui::RichText::new(format!("steel tolerance {}", i + 1)).small());
            let name = |r: &SteelRow| r.tolerance().name();
            egui::ComboBox::from_id_salt(format!("tol_steel_{i}"))
                .selected_text(name(row))
                .width(60.0)
                .show_ui(ui, |ui| {
                    for &j in &springs {
                        for q in [SteelQuantity::InitialTension, SteelQuantity::PulleyRadius] {
                            let pick = SteelRow::typical(j, q);
                            if ui.selectable_label(row.spring == j && row.quantity == q, name(&pick)).clicked() {
                                *row = pick;
                            }
                        }
                    }
                })
                .response
                .labelled_by(l.id)
                .on_hover_text("fiJ: spring J's initial tension; rJ: its pulley's radius");
            let unit = match (row.relative, row.quantity) {
                (true, _) => Unit::Percent,
                (false, SteelQuantity::InitialTension) => Unit::Force,
                (false, SteelQuantity::PulleyRadius) => Unit::Length,
            };
            let n = name(row);
            spread_value(ui, &mut row.value, unit, l.id, &n);
            let was = row.relative;
            ui.toggle_value(&mut row.relative, "%").labelled_by(l.id).on_hover_text("Relative (% of the value)");
            if row.relative != was {
                // A usual value of the new kind: 15 % or 1 N of tension, 5 % or 0.5 mm of radius.
                row.value = match (row.relative, row.quantity) {
                    (true, SteelQuantity::InitialTension) => 0.15,
                    (false, SteelQuantity::InitialTension) => 1.0,
                    (true, SteelQuantity::PulleyRadius) => 0.05,
                    (false, SteelQuantity::PulleyRadius) => 0.0005,
                };
            }
            if ui.small_button("remove").on_hover_text("Remove this tolerance").clicked() {
                remove = Some(i);
            }
            ui.end_row();
        }
    });
    if let Some(i) = remove {
        v.steel_rows.remove(i);
    }
    // Initial tensions first, then the radii of pulleys that have one (a pin cannot scatter).
    let pulleyed = |j: usize| doc.spring_coil(j).is_some_and(|c| c.pulley.radius_m > 0.0);
    let free = springs
        .iter()
        .map(|&j| (j, SteelQuantity::InitialTension))
        .chain(springs.iter().filter(|j| pulleyed(**j)).map(|&j| (j, SteelQuantity::PulleyRadius)))
        .find(|(j, q)| !v.steel_rows.iter().any(|r| r.spring == *j && r.quantity == *q));
    if let Some((j, q)) = free
        && ui
            .button("+ steel tolerance")
            .on_hover_text("Add a steel spring's initial tension or pulley radius tolerance")
            .clicked()
    {
        v.steel_rows.push(SteelRow::typical(j, q));
    }
}

/// A tolerance's ± value (SI) shown in `unit`, labelled by `label`.
fn spread_value(ui: &mut egui::Ui, value: &mut f64, unit: Unit, label: egui::Id, name: &str) {
    let factor = unit.factor();
    let mut shown = *value * factor;
    if ui
        .add(crate::panels::drag(&mut shown, unit).speed(0.01).range(0.0..=1e6))
        .labelled_by(label)
        .on_hover_text(format!("± {name} ({})", unit.symbol()))
        .changed()
    {
        *value = shown / factor;
    }
}
