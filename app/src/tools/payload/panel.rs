//! The Payload panel: the payload range, the adjustments that re-balance each payload with their
//! travel, as a table and a plot against the payload.

use egui_plot::{Legend, Line, PlotPoints, Points};
use poise_core::units::Unit;

use super::{PayloadAction, PayloadView};
use crate::action::Action;
use crate::panels::{BAD, GOOD};
use crate::tools::Show;

/// Lengths show in mm: every arm adjustment is one, and so are the linkage's but k, m and g.
fn is_length(name: &str) -> bool {
    match name.parse::<poise_core::Param>() {
        Ok(p) => p.dimension() == poise_core::Dimension::Length,
        Err(_) => matches!(name, "d" | "b" | "c"),
    }
}

use poise_core::robust::payload::adjustment_unit as unit_of;

/// An adjustment's plot: its name, its line and its points beyond travel (payload kg, value in
/// its unit).
type Series<'a> = (&'a String, Vec<[f64; 2]>, Vec<[f64; 2]>);

impl PayloadView {
    /// The panel, given what it shows.
    pub(super) fn panel(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        let default_adjust = super::default_adjust(show.doc);
        let busy = self.run.progress();
        let stale = self.run.is_stale(show.doc.revision());
        PayloadPanel { view: self, default_adjust, busy, stale, actions }.ui(ui);
    }
}

#[derive(Debug)]
pub struct PayloadPanel<'a> {
    pub view: &'a mut PayloadView,
    /// What is adjusted when the field is empty (shown as its hint).
    pub default_adjust: String,
    /// Payloads done and in all, seconds, while it runs.
    pub busy: Option<(usize, usize, f64)>,
    /// The design changed since the result.
    pub stale: bool,
    pub actions: &'a mut Vec<Action>,
}

impl PayloadPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let v = &mut *self.view;
        ui.heading("Payload");
        ui.horizontal(|ui| {
            for (what, x) in [("from", &mut v.from_kg), ("to", &mut v.to_kg), ("step", &mut v.step_kg)] {
                let l = ui.label(what);
                ui.add(crate::panels::drag(x, Unit::Mass).speed(0.01).range(0.0..=1e4))
                    .labelled_by(l.id)
                    .on_hover_text(format!("Payload {what} (kg), at the hand"));
            }
        });
        ui.horizontal(|ui| {
            let l = ui.label("adjust");
            ui.add(
                egui::TextEdit::singleline(&mut v.adjust).hint_text(self.default_adjust.as_str()).desired_width(140.0),
            )
            .labelled_by(l.id)
            .on_hover_text("The arm support's d,b or d,c; or linkage parameters to re-solve, e.g. ay1,bx1");
        });
        let names: Vec<String> =
            if v.adjust.trim().is_empty() { self.default_adjust.clone() } else { v.adjust.clone() }
                .split(',')
                .map(|s| s.trim().to_string())
                .filter(|s| !s.is_empty())
                .collect();
        egui::Grid::new("payload_travel").num_columns(3).show(ui, |ui| {
            for n in &names {
                let unit = unit_of(n);
                let factor = unit.factor();
                let entry =
                    v.travel.entry(n.clone()).or_insert((false, [0.0, if is_length(n) { 0.1 } else { 1000.0 }]));
                ui.checkbox(&mut entry.0, format!("{n} travel")).on_hover_text(format!("Limit {n}'s travel"));
                let on = entry.0;
                let [lo, hi] = &mut entry.1;
                for (which, x) in [("from", lo), ("to", hi)] {
                    let mut shown = *x * factor;
                    let l = ui.label(which);
                    if ui
                        .add_enabled(on, crate::panels::drag(&mut shown, unit).speed(0.5).range(-1e6..=1e6))
                        .labelled_by(l.id)
                        .on_hover_text(format!("{n}'s travel {which} ({})", unit.symbol()))
                        .changed()
                    {
                        *x = shown / factor;
                    }
                }
                ui.end_row();
            }
        });
        let ready = ("Compute", "Re-balance each payload (on a worker thread)", None);
        let actions = (PayloadAction::Run.into(), PayloadAction::Cancel.into());
        crate::panels::run_row(ui, ready, self.busy, "payloads", actions, self.actions);
        let Some(r) = crate::panels::outcome(ui, v.run.result()) else { return };
        report_ui(ui, r, self.stale);
    }
}

/// The payload range's answer: what it covers, each adjustment's travel, the table and the plot.
fn report_ui(ui: &mut egui::Ui, r: &poise_core::robust::payload::PayloadReport, stale: bool) {
    ui.separator();
    if stale {
        ui.colored_label(BAD, "for the design before the last edit: Compute again");
    }
    match r.covered_kg {
        Some([a, b]) => ui.colored_label(GOOD, format!("covers {} to {}", Unit::Mass.show(a), Unit::Mass.show(b))),
        None => ui.colored_label(BAD, "covers no payload"),
    };
    if r.adjust.len() > 1 {
        let each: Vec<String> = r
            .covered_by
            .iter()
            .map(|(n, c)| match c {
                Some([a, b]) => format!("{n} {}", Unit::Mass.range(*a, *b)),
                None => format!("{n} none"),
            })
            .collect();
        ui.label(egui::RichText::new(format!("within its own travel: {}", each.join(", "))).small());
    }
    // The travel the design gives an adjustment that was not given one, and its rule.
    for (n, t) in &r.travel {
        if let Some(rule) = r.travel_from.get(n).filter(|w| w.as_str() != "given") {
            let unit = unit_of(n);
            ui.label(
                egui::RichText::new(format!("{n} travel from {} to {}: {rule}", unit.show(t[0]), unit.show(t[1])))
                    .small(),
            );
        }
    }
    // The table scrolls where it is long, so that the plot below it stays whole on a small
    // screen (its axis titles included).
    let table_h = (ui.available_height() - 190.0).max(90.0);
    egui::ScrollArea::vertical().id_salt("payload_table_scroll").max_height(table_h).show(ui, |ui| {
        egui::Grid::new("payload_table").num_columns(r.adjust.len() + 2).striped(true).show(ui, |ui| {
            ui.label(egui::RichText::new("payload").strong());
            for n in &r.adjust {
                ui.label(egui::RichText::new(format!("{n} ({})", unit_of(n).symbol())).strong());
            }
            ui.label("");
            ui.end_row();
            for p in &r.points {
                ui.label(Unit::Mass.show(p.mass_kg));
                for n in &r.adjust {
                    ui.label(p.adjustment.get(n).map_or("—".to_string(), |x| unit_of(n).number(*x)));
                }
                let (text, color) = match (p.balanced, p.within_travel) {
                    (true, true) => ("balanced".to_string(), GOOD),
                    (true, false) => ("beyond travel".to_string(), BAD),
                    _ => (p.note.clone().unwrap_or_else(|| "not balanced".into()), BAD),
                };
                ui.colored_label(color, text);
                ui.end_row();
            }
        });
    });
    // The legend in the upper left, which the rising curves leave free, with headroom above
    // the highest point so it never covers a curve's end.
    let height = (ui.available_height() - 8.0).clamp(150.0, 260.0);
    // Each adjustment's line and its points beyond its own travel (not another's), in its unit;
    // the legend lists a line per adjustment and a set of points where there are any.
    let series: Vec<Series> = r
        .adjust
        .iter()
        .map(|n| {
            let f = unit_of(n).factor();
            let travel = r.travel.get(n).copied();
            let at = |p: &poise_core::robust::payload::PayloadPoint| p.adjustment.get(n).map(|x| (p.mass_kg, *x));
            let pts = r.points.iter().filter_map(at).map(|(m, x)| [m, x * f]).collect();
            let beyond = r
                .points
                .iter()
                .filter_map(at)
                .filter(|(_, x)| travel.is_some_and(|t| !poise_core::arm::patient::within_travel(*x, t)))
                .map(|(m, x)| [m, x * f])
                .collect();
            (n, pts, beyond)
        })
        .collect();
    let entries = series.len() + series.iter().filter(|(_, _, beyond)| !beyond.is_empty()).count();
    let top =
        crate::panels::legend_room(series.iter().flat_map(|(_, pts, _)| pts.iter().map(|q| q[1])), entries, height);
    crate::panels::plot("payload_plot")
        .height(height)
        .include_y(top.unwrap_or(0.0))
        .legend(
            Legend::default()
                .text_style(egui::TextStyle::Small)
                .background_alpha(0.6)
                .position(egui_plot::Corner::LeftTop),
        )
        .x_axis_label("payload (kg)")
        .y_axis_label(format!("adjustment ({})", r.adjust.first().map_or("", |n| unit_of(n).symbol())))
        .allow_scroll(false)
        .show(ui, |plot| {
            for (n, pts, beyond) in series {
                let unit = unit_of(n).symbol();
                let colour = if Some(n) == r.adjust.first() {
                    egui::Color32::from_rgb(31, 119, 180)
                } else {
                    egui::Color32::from_rgb(44, 160, 44)
                };
                plot.line(Line::new(format!("{n} ({unit})"), PlotPoints::from(pts)).width(2.0).color(colour));
                if !beyond.is_empty() {
                    plot.points(
                        Points::new(format!("{n} beyond travel"), PlotPoints::from(beyond)).radius(4.0).color(BAD),
                    );
                }
            }
        });
}
