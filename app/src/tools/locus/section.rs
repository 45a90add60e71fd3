//! The inspector's Locus section for a selected point: its followers chosen with a click on
//! their parameters, the Keep balanced toggle, and what the locus is (drawn on the canvas).

use poise_core::Param;
use poise_core::linkage::locus::{LocusKind, LocusPoint};

use super::{LocusAction, LocusView};
use crate::action::Action;
use crate::commands::Command;
use crate::tools::Show;

impl LocusView {
    /// The section for the selected point, if one is.
    pub(super) fn section(&self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<Action>) {
        let Some(point) = super::selected_point(show.doc, show.view) else { return };
        ui.separator();
        LocusSection {
            point,
            candidates: super::follower_candidates(show.doc, point),
            followers: &self.followers,
            keep_balanced: show.view.keep_balanced,
            view: self,
            actions,
        }
        .ui(ui);
    }
}

#[derive(Debug)]
pub struct LocusSection<'a> {
    pub point: LocusPoint,
    /// Every parameter of the design that can follow (the point's own and g left out).
    pub candidates: Vec<Param>,
    pub followers: &'a [Param],
    pub keep_balanced: bool,
    pub view: &'a LocusView,
    pub actions: &'a mut Vec<Action>,
}

impl LocusSection<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let name = self.point.name();
        ui.label(egui::RichText::new(format!("Locus of {name}")).strong());
        ui.label(
            egui::RichText::new("Followers, re-solved as the point moves (click a parameter to add or remove it):")
                .small(),
        );
        ui.horizontal_wrapped(|ui| {
            for &p in &self.candidates {
                let on = self.followers.contains(&p);
                let tip = if on {
                    format!("{p} follows {name}: click to hold it")
                } else {
                    format!("{p} is held: click to let it follow {name}")
                };
                let r = ui.selectable_label(on, p.to_string());
                r.widget_info(|| egui::WidgetInfo::selected(egui::Role::Button, true, on, format!("follower {p}")));
                if r.on_hover_text(tip).clicked() {
                    self.actions.push(LocusAction::ToggleFollower(p).into());
                }
            }
        });
        let cmd = Command::ToggleKeepBalanced;
        let mut keep = self.keep_balanced;
        let tip = format!("{} ({}; or hold Alt while dragging)", cmd.tooltip(), cmd.shortcut_text(ui.ctx()));
        if ui.checkbox(&mut keep, cmd.label()).on_hover_text(tip).changed() {
            self.actions.push(Action::Command(cmd));
        }
        let text = if self.followers.is_empty() {
            Some((format!("Choose followers to see where {name} may move while balance holds"), false))
        } else if self.view.run.is_running() {
            Some(("tracing the locus…".to_string(), false))
        } else {
            match self.view.run.result() {
                Some(Ok(l)) => {
                    let what = match l.kind {
                        LocusKind::Point => format!("{name} cannot move: a single balanced position"),
                        LocusKind::Curve => format!("a curve of {} balanced positions (drawn dashed)", l.points.len()),
                        LocusKind::Region => format!("a region: {} balanced grid positions (shaded)", l.points.len()),
                    };
                    Some((what, false))
                }
                Some(Err(e)) => Some((e.clone(), true)),
                None => None,
            }
        };
        if let Some((t, bad)) = text {
            if bad {
                ui.colored_label(crate::panels::BAD, t);
            } else {
                ui.label(egui::RichText::new(t).small());
            }
        }
        if let Some(l) = self.view.run.ok() {
            for n in &l.notes {
                ui.label(egui::RichText::new(n).small().weak());
            }
        }
    }
}
