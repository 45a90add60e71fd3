//! The Optimise window: design variables with bounds, the objective, the constraints; the search
//! on a worker thread with progress and Cancel; the answer against the start (its figures and
//! the two linkages side by side), applied as one undo step.

use egui::{Color32, Pos2, Sense, Stroke, Vec2};
use poise_core::Param;
use poise_core::robust::optimise::{Objective, OptimiseStatus};

use super::{OptimiseAction, OptimiseView, Sketch};
use crate::action::Action;
use crate::panels::{BAD, GOOD, RangeRow, range_row};
use crate::tools::Show;

impl OptimiseView {
    /// The window, given what it shows.
    pub(super) fn show_window(&mut self, ctx: &egui::Context, show: &Show, actions: &mut Vec<Action>) {
        let doc = show.doc;
        let candidates = super::candidates(doc);
        let current = candidates.iter().map(|p| doc.design().get(*p)).collect();
        let followers = doc.unknowns().iter().map(|p| p.to_string()).collect();
        let busy = self.run.progress();
        // Objectives and constraints the project cannot have, with the reason, before a search.
        let offers = poise_core::robust::optimise::Offers::of(doc.project());
        let unavailable = Objective::ALL.map(|o| o.unavailable(offers));
        let stretch_unavailable = (!offers.banded_springs).then(|| "needs banded springs".to_string());
        let clearance_unavailable = (!offers.limb_clearance).then(|| "needs subdivided springs and limbs".to_string());
        // An error of a search for an earlier design, or another form, no longer applies.
        if matches!(self.run.result(), Some(Err(_))) && self.run.is_stale(doc.revision()) {
            self.run.take_result();
        }
        let stale = self.run.is_stale(doc.revision());
        OptimiseWindow {
            view: self,
            candidates,
            current,
            followers,
            busy,
            unavailable,
            has_steel: offers.steel_springs,
            stretch_unavailable,
            clearance_unavailable,
            stale,
            actions,
        }
        .show(ctx);
    }
}

#[derive(Debug)]
pub struct OptimiseWindow<'a> {
    pub view: &'a mut OptimiseView,
    /// Parameters that may be varied (not the followers, not g), and their values now.
    pub candidates: Vec<Param>,
    pub current: Vec<f64>,
    /// The followers, by name.
    pub followers: Vec<String>,
    /// Evaluations done and in all, seconds, while the search runs.
    pub busy: Option<(usize, usize, f64)>,
    /// Per objective (as [`Objective::ALL`]): why it cannot apply to this project, if it cannot.
    pub unavailable: [Option<String>; 7],
    /// The project has steel springs (their range constraint is offered).
    pub has_steel: bool,
    /// Why the stretch and the clearance constraints cannot apply, if they cannot.
    pub stretch_unavailable: Option<String>,
    pub clearance_unavailable: Option<String>,
    /// The design changed since the search: its answer is for an earlier design.
    pub stale: bool,
    pub actions: &'a mut Vec<Action>,
}

impl OptimiseWindow<'_> {
    pub fn show(&mut self, ctx: &egui::Context) {
        let mut open = self.view.open;
        egui::Window::new("Optimise")
            .open(&mut open)
            .default_pos([150.0, 60.0])
            .default_size([820.0, 560.0])
            .vscroll(true)
            .show(ctx, |ui| self.ui(ui));
        if !open {
            self.actions.push(OptimiseAction::Show(false).into());
        }
    }

    /// The form beside the answer.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.columns(2, |cols| {
            self.form(&mut cols[0]);
            self.answer(&mut cols[1]);
        });
    }

    fn form(&mut self, ui: &mut egui::Ui) {
        let v = &mut *self.view;
        let before = form_state(v);
        ui.label(if self.followers.is_empty() {
            "No unknowns: every candidate must be balanced as it is (tick the parameters to re-solve in Parameters)"
                .to_string()
        } else {
            format!("Re-solved for every candidate: {} (the unknowns in Parameters)", self.followers.join(", "))
        });
        ui.separator();
        ui.label(egui::RichText::new("Variables, within their bounds").strong());
        let mut remove = None;
        let chosen: Vec<Param> = v.vars.iter().map(|r| r.param).collect();
        egui::Grid::new("opt_vars").num_columns(5).show(ui, |ui| {
            for (i, row) in v.vars.iter_mut().enumerate() {
                if range_row(ui, &format!("variable {}", i + 1), &self.candidates, row) {
                    remove = Some(i);
                }
            }
        });
        around_new_choices(&mut v.vars, &chosen, &self.candidates, &self.current);
        if let Some(i) = remove {
            v.vars.remove(i);
        }
        if let Some(i) = self.candidates.iter().position(|p| !v.vars.iter().any(|r| r.param == *p))
            && ui.button("+ variable").on_hover_text("Vary another parameter (±25 % around its value)").clicked()
        {
            v.vars.push(RangeRow::around(self.candidates[i], self.current[i], 0.25));
        }
        ui.separator();
        ui.label(egui::RichText::new("Objective (a weighted sum of those ticked)").strong());
        egui::Grid::new("opt_objectives").num_columns(3).show(ui, |ui| {
            for ((o, (on, w)), why) in Objective::ALL.iter().zip(v.objectives.iter_mut()).zip(&self.unavailable) {
                let what = if o.maximise() { "maximise" } else { "minimise" };
                if why.is_some() {
                    // Disabled, with the reason, before any search: never refused after one.
                    *on = false;
                }
                let tip = why.clone().unwrap_or_else(|| format!("{what} {}", o.name()));
                ui.add_enabled(why.is_none(), egui::Checkbox::new(on, o.name()))
                    .on_hover_text(&tip)
                    .on_disabled_hover_text(&tip);
                let l = ui.label("weight");
                ui.add_enabled(*on, egui::DragValue::new(w).update_while_editing(false).speed(0.05).range(0.001..=1e6))
                    .labelled_by(l.id)
                    .on_hover_text(format!("The weight of {}", o.name()));
                match why {
                    Some(why) => ui.label(egui::RichText::new(why).small().weak()),
                    None => ui.label(""),
                };
                ui.end_row();
            }
        });
        ui.separator();
        ui.label(egui::RichText::new("Constraints").strong());
        ui.checkbox(&mut v.k_positive, "every stiffness k > 0");
        if self.has_steel {
            ui.checkbox(&mut v.steel_range, "steel springs within their zero-free-length range")
                .on_hover_text("Every steel spring's wire extension within [F_i/k, F_max/k] at every pose");
        }
        ui.horizontal(|ui| {
            if !constraint_checkbox(ui, &mut v.stretch.0, "band stretch within", self.stretch_unavailable.as_deref()) {
                return;
            }
            let [lo, hi] = &mut v.stretch.1;
            for (which, x) in [("lowest", lo), ("highest", hi)] {
                let l = ui.label(which);
                ui.add(egui::DragValue::new(x).update_while_editing(false).speed(0.01).range(1.0..=100.0))
                    .labelled_by(l.id)
                    .on_hover_text(format!("The {which} band stretch allowed at any pose"));
            }
        });
        ui.horizontal(|ui| {
            if !constraint_checkbox(ui, &mut v.clearance.0, "limb clearance", self.clearance_unavailable.as_deref()) {
                return;
            }
            let mut mm = v.clearance.1 * 1e3;
            let l = ui.label("at least");
            if ui
                .add(crate::panels::drag(&mut mm, poise_core::units::Unit::Length).speed(0.1).range(-1000.0..=1000.0))
                .labelled_by(l.id)
                .on_hover_text("The subdivided springs' smallest distance to a limb")
                .changed()
            {
                v.clearance.1 = mm / 1e3;
            }
        });
        let mut remove = None;
        let chosen: Vec<Param> = v.boxes.iter().map(|r| r.param).collect();
        egui::Grid::new("opt_boxes").num_columns(5).show(ui, |ui| {
            for (i, row) in v.boxes.iter_mut().enumerate() {
                if range_row(ui, &format!("box {}", i + 1), &self.candidates, row) {
                    remove = Some(i);
                }
            }
        });
        around_new_choices(&mut v.boxes, &chosen, &self.candidates, &self.current);
        if let Some(i) = remove {
            v.boxes.remove(i);
        }
        if let (Some(&p), Some(&x)) = (self.candidates.first(), self.current.first())
            && ui.button("+ box").on_hover_text("Keep a parameter within a box").clicked()
        {
            v.boxes.push(RangeRow::around(p, x, 0.25));
        }
        ui.separator();
        ui.horizontal(|ui| {
            let l = ui.label("starts");
            ui.add(egui::DragValue::new(&mut v.starts).update_while_editing(false).range(1..=64))
                .labelled_by(l.id)
                .on_hover_text("The current design and seeded random points within the bounds, searched in parallel");
            let l = ui.label("seed");
            ui.add(egui::DragValue::new(&mut v.seed).update_while_editing(false).range(0..=1_000_000))
                .labelled_by(l.id)
                .on_hover_text("The same seed gives the same answer");
        });
        // An error about the form clears once the form changes (its cause may be fixed).
        if form_state(v) != before && matches!(v.run.result(), Some(Err(_))) {
            v.run.take_result();
        }
        let form = !v.vars.is_empty() && v.objectives.iter().any(|(on, _)| *on);
        let why = "not ready: fill in the form above (a variable, an objective)";
        let ready = ("Optimise", "Search on a worker thread", (!form).then_some(why));
        let actions = (OptimiseAction::Run.into(), OptimiseAction::Cancel.into());
        crate::panels::run_row(ui, ready, self.busy, "candidates", actions, self.actions);
    }

    fn answer(&mut self, ui: &mut egui::Ui) {
        let v = &mut *self.view;
        let Some(result) = v.run.result() else {
            ui.label("Vary parameters, tick an objective and Optimise: every candidate is balanced, its unknowns re-solved; the answer is re-checked on a four times finer workspace grid.");
            return;
        };
        let Ok(r) = result else {
            crate::panels::outcome(ui, v.run.result());
            return;
        };
        if self.stale {
            ui.colored_label(BAD, "for the design before the last edit: Optimise again (Apply is off)");
        }
        let (status, color) = match r.status {
            OptimiseStatus::Optimal => ("optimal", GOOD),
            OptimiseStatus::Feasible => ("feasible (the search stopped before it converged)", GOOD),
            OptimiseStatus::Infeasible => ("infeasible", BAD),
        };
        // A search that moved nothing is not a success to celebrate: say so plainly.
        let same = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => poise_core::finite::same_to_round_off(a, b),
            _ => false,
        };
        let unchanged = same(r.objective.before, r.objective.after)
            && r.changed.iter().all(|(n, x)| {
                self.candidates
                    .iter()
                    .position(|p| p.to_string() == *n)
                    .and_then(|i| self.current.get(i))
                    .is_none_or(|c| poise_core::finite::same_to_round_off(*c, *x))
            });
        if unchanged && r.status != OptimiseStatus::Infeasible {
            ui.label(format!(
                "no better design found within the bounds: the start is kept ({} candidates in {:.2} s)",
                r.evaluations, r.seconds
            ));
        } else {
            ui.colored_label(color, format!("{status}: {} candidates in {:.2} s", r.evaluations, r.seconds));
        }
        let unit = r.objective.unit;
        let fmt = |x: Option<f64>| x.map_or("undefined".to_string(), |x| unit.show(x));
        ui.label(format!("{}: {} before, {} after", r.objective.name, fmt(r.objective.before), fmt(r.objective.after)));
        if let Some(s) = &r.infeasible {
            let u = r
                .constraints
                .iter()
                .find(|c| c.name == s.constraint)
                .map_or(poise_core::units::Unit::Plain, |c| c.unit);
            ui.colored_label(BAD, format!("no candidate met {} (best margin {})", s.constraint, u.show(s.best_value)));
        }
        egui::Grid::new("opt_constraints").num_columns(3).striped(true).show(ui, |ui| {
            for c in &r.constraints {
                ui.label(&c.name);
                ui.label(format!("{} (limit {})", short(&c.value, c.unit), short(&c.limit, c.unit)));
                ui.colored_label(if c.met { GOOD } else { BAD }, if c.met { "met" } else { "not met" });
                ui.end_row();
            }
        });
        if let (Some(a), Some(b)) = (r.before.stretch_range, r.after.stretch_range) {
            let r = |x: [f64; 2]| poise_core::units::Unit::Ratio.range(x[0], x[1]);
            ui.label(format!("band stretch {} before, {} after", r(a), r(b)));
        }
        egui::Grid::new("opt_parameters").num_columns(2).striped(true).show(ui, |ui| {
            for (name, x) in &r.changed {
                ui.label(egui::RichText::new(name).monospace());
                let shown = name
                    .parse::<Param>()
                    .map_or(poise_core::units::Unit::Plain.show(*x), |p| poise_core::units::Unit::of_param(p).show(*x));
                ui.label(shown);
                ui.end_row();
            }
        });
        if let Some((before, after)) = &v.sketches {
            sketches(ui, before, after);
        }
        let can_apply = r.status != OptimiseStatus::Infeasible && self.busy.is_none() && !self.stale;
        if ui
            .add_enabled(can_apply, egui::Button::new("Apply"))
            .on_hover_text("Make the design the optimised one (one undo step)")
            .clicked()
        {
            self.actions.push(OptimiseAction::Apply.into());
        }
    }
}

/// A constraint's checkbox; where the project cannot have the constraint (`unavailable`: why),
/// unticked and disabled with the reason beside it. Returns whether the constraint is available.
fn constraint_checkbox(ui: &mut egui::Ui, on: &mut bool, label: &str, unavailable: Option<&str>) -> bool {
    match unavailable {
        Some(why) => {
            *on = false;
            ui.add_enabled(false, egui::Checkbox::new(on, label)).on_disabled_hover_text(why);
            ui.label(egui::RichText::new(why).small().weak());
            false
        }
        None => {
            ui.checkbox(on, label);
            true
        }
    }
}

/// What the form asks for (to see whether it changed this frame).
fn form_state(v: &OptimiseView) -> String {
    format!(
        "{:?}{:?}{}{:?}{:?}{:?}{}{}",
        v.vars, v.objectives, v.k_positive, v.stretch, v.clearance, v.boxes, v.starts, v.seed
    ) + if v.steel_range { "zfl" } else { "" }
}

/// Rows whose parameter was just chosen anew start ±25 % around its value.
fn around_new_choices(rows: &mut [RangeRow], before: &[Param], candidates: &[Param], current: &[f64]) {
    for (row, was) in rows.iter_mut().zip(before) {
        if row.param != *was
            && let Some(i) = candidates.iter().position(|p| *p == row.param)
        {
            *row = RangeRow::around(row.param, current[i], 0.25);
        }
    }
}

/// A constraint's value or limit in its unit (a range as `lo–hi`).
fn short(v: &serde_json::Value, unit: poise_core::units::Unit) -> String {
    match v {
        serde_json::Value::Number(n) => n.as_f64().map_or(n.to_string(), |x| unit.show(x)),
        serde_json::Value::Array(a) => {
            let n: Vec<String> = a.iter().map(|x| x.as_f64().map_or(x.to_string(), |x| unit.number(x))).collect();
            let sym = unit.symbol();
            format!("{}{}{sym}", n.join("–"), if sym.is_empty() { "" } else { " " })
        }
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The start and the answer side by side, to one scale.
fn sketches(ui: &mut egui::Ui, before: &Sketch, after: &Sketch) {
    let w = (ui.available_width() - 8.0).max(120.0) / 2.0;
    let size = Vec2::new(w, 150.0);
    let (lo, hi) =
        before.points().chain(after.points()).fold(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]), |(lo, hi), p| {
            ([lo[0].min(p[0]), lo[1].min(p[1])], [hi[0].max(p[0]), hi[1].max(p[1])])
        });
    if !(lo[0].is_finite() && hi[0].is_finite()) {
        return;
    }
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-3);
    let scale = ((size.x.min(size.y) - 24.0) as f64 / span) as f32;
    let dark = ui.visuals().dark_mode;
    let ink = if dark { Color32::from_gray(210) } else { Color32::from_gray(40) };
    ui.horizontal(|ui| {
        for (title, s, link) in [("start", before, Color32::GRAY), ("optimised", after, Color32::from_rgb(45, 85, 150))]
        {
            let (rect, _) = ui.allocate_exact_size(size, Sense::hover());
            let p = ui.painter_at(rect);
            p.rect_stroke(rect, 2.0, Stroke::new(1.0, ink.gamma_multiply(0.3)), egui::StrokeKind::Inside);
            let c = rect.center();
            let mid = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
            let at =
                |q: [f64; 2]| Pos2::new(c.x + (q[0] - mid[0]) as f32 * scale, c.y - (q[1] - mid[1]) as f32 * scale);
            for sp in &s.springs {
                p.line_segment([at(sp[0]), at(sp[1])], Stroke::new(1.5, crate::panels::SPRING));
            }
            for l in &s.links {
                p.line_segment([at(l[0]), at(l[1])], Stroke::new(4.0, link));
            }
            for m in &s.coms {
                p.circle_filled(at(*m), 3.0, ink);
            }
            p.text(
                rect.left_top() + Vec2::new(6.0, 4.0),
                egui::Align2::LEFT_TOP,
                title,
                egui::FontId::proportional(12.0),
                ink,
            );
        }
    });
}
