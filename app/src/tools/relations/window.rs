//! Relations window: the unknowns ticked in the Parameters panel eliminated exactly, each as a
//! formula in the other parameters, with its value at the current design.

use poise_core::linkage::relations::RelationStatus;

use poise_core::units::Unit;

use super::{RelationsAction, RelationsView};
use crate::action::Action;
use crate::tools::Show;

/// The unit a symbol is shown in (millimetres for lengths), from its name.
fn unit_of(name: &str) -> Unit {
    name.parse::<poise_core::Param>().map_or(Unit::Plain, Unit::of_param)
}

impl RelationsView {
    /// The window, given what it shows.
    pub(super) fn show_window(&self, ctx: &egui::Context, show: &Show, actions: &mut Vec<Action>) {
        let unknowns: Vec<String> = show.doc.unknowns().iter().map(|p| p.to_string()).collect();
        let busy = self.run.progress().map(|p| p.2);
        // For an earlier design when the unknowns or the linkage's parameters changed since.
        let names: Vec<String> = show.doc.design().linkage().params().iter().map(|p| p.to_string()).collect();
        let stale = match &self.result {
            Some((for_unknowns, Ok(r))) => {
                *for_unknowns != unknowns || r.relations.first().is_some_and(|x| x.variables != names)
            }
            Some((for_unknowns, Err(_))) => *for_unknowns != unknowns,
            None => false,
        };
        RelationsWindow { view: self, unknowns, busy, stale, actions }.show(ctx);
    }
}

#[derive(Debug)]
pub struct RelationsWindow<'a> {
    pub view: &'a RelationsView,
    /// The document's unknowns, by name.
    pub unknowns: Vec<String>,
    /// The elimination running, if one is.
    pub busy: Option<f64>,
    /// The design's linkage or unknowns changed since the elimination: it is for an earlier
    /// design.
    pub stale: bool,
    pub actions: &'a mut Vec<Action>,
}

impl RelationsWindow<'_> {
    pub fn show(&mut self, ctx: &egui::Context) {
        let mut open = self.view.open;
        egui::Window::new("Relations")
            .open(&mut open)
            .default_pos([120.0, 90.0])
            .default_size([560.0, 380.0])
            .vscroll(true)
            .show(ctx, |ui| self.ui(ui));
        if !open {
            self.actions.push(RelationsAction::Show(false).into());
        }
    }

    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.label(format!(
            "Unknowns (tick them in Parameters): {}",
            if self.unknowns.is_empty() { "none".to_string() } else { self.unknowns.join(", ") }
        ));
        ui.horizontal(|ui| {
            let enabled = self.busy.is_none() && !self.unknowns.is_empty();
            if ui
                .add_enabled(enabled, egui::Button::new("Eliminate"))
                .on_hover_text("Each unknown as a formula in the other parameters, all kept symbolic")
                .clicked()
            {
                self.actions.push(RelationsAction::Compute.into());
            }
            if let Some(s) = self.busy {
                ui.spinner();
                ui.label(format!("eliminating… {s:.0} s"));
            }
        });
        let view: &RelationsView = self.view;
        let Some((for_unknowns, outcome)) = &view.result else { return };
        ui.separator();
        if self.stale {
            ui.colored_label(
                crate::panels::WARN,
                "These relations are for an earlier design (its springs, links or unknowns have changed since): Eliminate again.",
            );
        }
        match outcome {
            Err(e) => {
                ui.colored_label(crate::panels::BAD, e);
            }
            Ok(r) => {
                let status = match r.status {
                    RelationStatus::ClosedForm => "closed form for every unknown",
                    RelationStatus::Partial => "closed form for some; the rest is not linear (numbers only: Solve)",
                    RelationStatus::None => "no closed form by elimination (numbers only: Solve)",
                };
                ui.label(format!("{}: {status}", for_unknowns.join(", ")));
                for b in &r.blocks {
                    ui.label(
                        egui::RichText::new(format!(
                            "{} from {}{}",
                            b.unknowns.join(", "),
                            b.equations.join(", "),
                            if b.linear { "" } else { " (not linear)" }
                        ))
                        .small(),
                    );
                }
                ui.separator();
                // A denominator that several relations share, or a long one, is named once
                // (D1 = …) and each relation written over its name.
                let named = common_denominators(&r.relations);
                for (name, den) in &named {
                    ui.add(egui::Label::new(egui::RichText::new(format!("{name} = {den}")).monospace()).wrap());
                }
                if !named.is_empty() {
                    ui.separator();
                }
                for (i, rel) in r.relations.iter().enumerate() {
                    self.relation_row(ui, i, rel, &named);
                }
                for d in &r.degenerate_at_design {
                    ui.colored_label(crate::panels::BAD, d);
                }
                if !r.conditions.is_empty() {
                    // The named denominators by their names; every condition as ≠ 0.
                    let named_sympy: Vec<(String, String)> = named
                        .iter()
                        .filter_map(|(name, text)| {
                            r.relations
                                .iter()
                                .find(|x| &x.denominator_text == text)
                                .map(|x| (name.clone(), x.denominator.clone()))
                        })
                        .collect();
                    let shown: Vec<String> = r
                        .conditions
                        .iter()
                        .map(|c| {
                            let lhs = c.trim_end_matches(" != 0");
                            match named_sympy.iter().find(|(_, d)| d == lhs) {
                                Some((name, _)) => format!("{name} ≠ 0"),
                                None => format!("{lhs} ≠ 0"),
                            }
                        })
                        .collect();
                    ui.add(egui::Label::new(format!("where {}", shown.join(", "))).wrap());
                }
                if !r.remaining_text.is_empty() {
                    ui.label("Conditions on the other parameters:");
                    for c in &r.remaining_text {
                        ui.label(egui::RichText::new(c).monospace().small());
                    }
                }
                if !r.free.is_empty() {
                    ui.label(format!("Free (no equation holds them): {}", r.free.join(", ")));
                }
            }
        }
    }

    /// One relation: its symbol (click for its value), its formula over the named denominators,
    /// a copy button, and its value at the current design.
    fn relation_row(
        &mut self,
        ui: &mut egui::Ui,
        i: usize,
        rel: &poise_core::linkage::relations::Relation,
        named: &[(String, String)],
    ) {
        let value = match self.view.values.get(i) {
            Some(Ok(v)) => *v,
            _ => f64::NAN,
        };
        let unit = unit_of(&rel.unknown);
        let shown = match self.view.values.get(i) {
            Some(Ok(v)) if v.is_finite() => unit.show(*v),
            Some(Ok(_)) => "undefined (its denominator vanishes here)".into(),
            Some(Err(e)) => format!("no value: {e}"),
            None => "not yet evaluated".into(),
        };
        let picked = self.view.picked == Some(i);
        ui.horizontal_wrapped(|ui| {
            let symbol = ui.selectable_label(picked, egui::RichText::new(&rel.unknown).monospace().strong());
            symbol.widget_info(|| {
                let label = format!("symbol {}", rel.unknown);
                egui::WidgetInfo::selected(egui::Role::Button, true, picked, label)
            });
            let symbol = symbol.on_hover_text(format!("{}: click for its value at the current design", rel.unknown));
            if symbol.clicked() {
                self.actions.push(RelationsAction::Pick(if picked { None } else { Some(i) }).into());
            }
            let body = match named.iter().find(|(_, d)| *d == rel.denominator_text) {
                Some((name, _)) => format!("({}) / {name}", rel.numerator_text),
                None => rel.text.split_once('=').map_or(rel.text.clone(), |(_, r)| r.trim().to_string()),
            };
            ui.add(egui::Label::new(egui::RichText::new(format!("= {body}")).monospace()).wrap()).on_hover_text(
                format!("{} = {shown} at the current design; depends on {}", rel.unknown, rel.depends_on.join(", ")),
            );
            if ui
                .small_button("copy")
                .on_hover_text(format!("Copy {} = … in SymPy's form (the whole expression)", rel.unknown))
                .clicked()
            {
                ui.ctx().copy_text(format!("{} = {}", rel.unknown, rel.expr));
            }
        });
        if picked {
            let now = self.view.current.get(i).copied().unwrap_or(f64::NAN);
            ui.label(
                egui::RichText::new(format!(
                    "    = {shown} at the current design (the design has {} = {}{})",
                    rel.unknown,
                    unit.show(now),
                    if poise_core::linkage::relations::Relation::holds(value, now) {
                        ": on its relation"
                    } else {
                        ": not on its relation"
                    }
                ))
                .small(),
            );
            if let Some(inputs) = self.view.inputs.get(i) {
                let list: Vec<String> = inputs.iter().map(|(n, v)| format!("{n} = {}", unit_of(n).show(*v))).collect();
                ui.label(egui::RichText::new(format!("    with {}", list.join(", "))).small().weak());
            }
        } else {
            ui.label(egui::RichText::new(format!("    = {shown} at the current design")).small());
        }
    }
}

/// The denominators worth naming: those two or more relations share, and any longer than a
/// line (60 characters); named D1, D2, … in the order they first appear.
pub fn common_denominators(relations: &[poise_core::linkage::relations::Relation]) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    for r in relations {
        let d = &r.denominator_text;
        if d == "1" || out.iter().any(|(_, x)| x == d) {
            continue;
        }
        let shared = relations.iter().filter(|x| &x.denominator_text == d).count() >= 2;
        if shared || d.chars().count() > 60 {
            out.push((format!("D{}", out.len() + 1), d.clone()));
        }
    }
    out
}
