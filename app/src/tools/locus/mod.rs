//! The selected point's locus (traced on a worker thread, drawn on the canvas, described in the
//! inspector) and keep-balanced dragging (the followers re-solved every frame, warm-started; one
//! undo step).

pub mod action;
pub use action::LocusAction;
mod section;

use poise_core::linkage::locus::{Locus, LocusPoint};
use poise_core::linkage::track::Tracker;
use poise_core::{Design, Param};

use crate::document::Document;
use crate::tools::{Cx, Place, Show, Tool};
use crate::view::ViewState;

/// How far from its position a point's locus is traced: this many times the longest link.
const LOCUS_RADIUS_LINKS: f64 = 1.0;

/// The locus shown on the canvas and how it came about.
#[derive(Debug, Clone, Default)]
pub struct LocusView {
    /// The point, followers and document revision the result is for.
    pub key: Option<(LocusPoint, Vec<Param>, u64)>,
    /// The locus traced on a worker thread, and the last one found.
    pub run: crate::job::JobSlot<Locus>,
    /// The keep-balanced drag's prepared equations (for a point, its followers and the linkage).
    tracker: Option<Tracker>,
    /// The design when the current keep-balanced drag began.
    drag_start: Option<Design>,
    /// The parameters re-solved as the selected point moves (keep balanced, its locus); by
    /// default the project's unknowns, chosen in the Locus section.
    pub followers: Vec<Param>,
    /// The point `followers` were chosen for (a new point starts from the defaults).
    followers_for: Option<LocusPoint>,
}

impl LocusView {
    /// The locus to draw for `point`: the last one found for it, whatever the followers' values.
    pub fn shown_for(&self, point: LocusPoint) -> Option<&Locus> {
        match (&self.key, self.run.result()) {
            (Some((p, _, _)), Some(Ok(l))) if *p == point => Some(l),
            _ => None,
        }
    }
}

/// The selected point, if the selection is an attachment or a centre of mass of the design.
pub fn selected_point(doc: &Document, view: &ViewState) -> Option<LocusPoint> {
    let p = view.selection.point()?;
    p.link(doc.design().linkage()).map(|_| p)
}

/// The parameters that may follow `point`: all but its own two and g.
pub fn follower_candidates(doc: &Document, point: LocusPoint) -> Vec<Param> {
    let own = point.params();
    doc.design().linkage().params().into_iter().filter(|p| !own.contains(p) && *p != Param::G).collect()
}

impl Tool for LocusView {
    type Action = LocusAction;
    const NAME: &'static str = "locus";
    const PLACE: Place = Place::Inspector;

    fn overlay<'a>(&'a self, doc: &Document, view: &ViewState, into: &mut crate::tools::Overlay<'a>) {
        let Some(p) = view.selection.point() else { return };
        into.locus = self.shown_for(p).zip(p.link(doc.design().linkage()));
    }

    fn drag_balanced(&self, point: LocusPoint, target_m: [f64; 2]) -> Option<LocusAction> {
        Some(LocusAction::DragBalanced(point, target_m))
    }

    fn apply(&mut self, action: LocusAction, cx: &mut Cx) {
        match action {
            LocusAction::ToggleFollower(p) => self.toggle_follower(p, cx),
            LocusAction::DragBalanced(point, target) => self.drag_balanced(point, target, cx),
        }
    }

    /// Takes a finished locus, and starts one when the selected point, its followers or the
    /// design changed.
    fn poll(&mut self, cx: &mut Cx) {
        self.update(cx);
    }

    fn wait(&mut self, cx: &mut Cx) {
        self.update(cx);
        self.run.wait();
        self.update(cx);
    }

    fn busy(&self) -> bool {
        self.run.is_running()
    }

    fn forget(&mut self) {
        *self = LocusView::default();
    }

    fn ui(&mut self, ui: &mut egui::Ui, show: &Show, actions: &mut Vec<crate::action::Action>) {
        self.section(ui, show, actions);
    }
}

impl LocusView {
    /// The locus drawn for the selected point, with the link whose coordinates it is in.
    pub fn shown(&self, doc: &Document, view: &ViewState) -> Option<(&Locus, usize)> {
        let point = selected_point(doc, view)?;
        let link = point.link(doc.design().linkage())?;
        self.shown_for(point).map(|l| (l, link))
    }

    /// Followers for a newly selected point: the document's unknowns (but the point's own).
    fn default_followers(&mut self, point: LocusPoint, cx: &mut Cx) {
        if self.followers_for == Some(point) {
            return;
        }
        let own = point.params();
        self.followers = cx.doc.unknowns().iter().copied().filter(|p| !own.contains(p)).collect();
        self.followers_for = Some(point);
        self.tracker = None;
    }

    fn toggle_follower(&mut self, p: Param, cx: &mut Cx) {
        let Some(point) = selected_point(cx.doc, cx.view) else { return };
        self.default_followers(point, cx);
        if point.params().contains(&p) || cx.doc.design().linkage().var(p).is_none() {
            return;
        }
        match self.followers.iter().position(|f| *f == p) {
            Some(i) => {
                self.followers.remove(i);
            }
            None => self.followers.push(p),
        }
        self.tracker = None;
    }

    /// Takes a finished locus, and starts one when the selected point, its followers or the
    /// design changed (not while a drag is on: the locus is drawn as it was).
    fn update(&mut self, cx: &mut Cx) {
        self.run.poll();
        let Some(point) = selected_point(cx.doc, cx.view) else {
            let keep = (self.tracker.take(), self.drag_start.take());
            *self = LocusView { tracker: keep.0, drag_start: keep.1, ..Default::default() };
            return;
        };
        self.default_followers(point, cx);
        if cx.view.dragging.is_some() || cx.doc.has_preview() {
            return;
        }
        let key = (point, self.followers.clone(), cx.doc.revision());
        if self.key.as_ref() == Some(&key) {
            return;
        }
        self.key = Some(key);
        if self.followers.is_empty() {
            self.run.clear();
            return;
        }
        let design = cx.doc.design().clone();
        let followers = self.followers.clone();
        let params = design.linkage().params();
        let longest =
            params.iter().filter(|p| matches!(p, Param::L(_))).map(|p| design.get(*p).abs()).fold(0.0, f64::max);
        let radius_m = (LOCUS_RADIUS_LINKS * longest).clamp(0.05, 100.0);
        self.run.start(format!("tracing the locus of {}", point.name()), cx.doc.revision(), 0, move |_| {
            poise_core::linkage::locus::locus(&design, point, &followers, radius_m).map_err(|e| e.to_string())
        });
    }

    /// One frame of a keep-balanced drag: `point` towards `target_m` (its link's coordinates)
    /// with the followers re-solved from the current design; where no balanced design has it
    /// there, the nearest balanced position. Part of the drag's one undo step. Where there is
    /// none, nothing moves and the status says why.
    fn drag_balanced(&mut self, point: LocusPoint, target_m: [f64; 2], cx: &mut Cx) {
        self.default_followers(point, cx);
        if self.followers.is_empty() {
            cx.error(format!(
                "Keep balanced: choose followers for {} in the inspector (click their parameters)",
                point.name()
            ));
            return;
        }
        let linkage = cx.doc.design().linkage();
        let fresh = self.tracker.as_ref().is_some_and(|t| {
            t.point() == point.params() && t.followers() == self.followers && t.equations().linkage() == linkage
        });
        if !fresh {
            match Tracker::new(cx.doc.design(), point, &self.followers) {
                Ok(t) => self.tracker = Some(t),
                Err(e) => {
                    cx.error(format!("Keep balanced: {e}"));
                    return;
                }
            }
        }
        // The drag's start: where its stiffnesses are measured from.
        if !cx.doc.has_preview() || self.drag_start.is_none() {
            self.drag_start = Some(cx.doc.design().clone());
        }
        let (Some(tracker), Some(start)) = (&self.tracker, &self.drag_start) else { return };
        match tracker.step_bounded(cx.doc.design(), target_m, start) {
            Ok(step) => {
                let changed: Vec<(Param, f64)> = point
                    .params()
                    .into_iter()
                    .chain(tracker.followers().iter().copied())
                    .map(|p| (p, step.design.get(p)))
                    .collect();
                for (p, v) in changed {
                    cx.doc.preview(p, v);
                }
                if step.reached {
                    cx.info(format!(
                        "{} moved, kept balanced ({} re-solved)",
                        point.name(),
                        names(tracker.followers())
                    ));
                } else {
                    cx.info(format!(
                        "{} stays on its locus: no balanced position at the pointer with {} following",
                        point.name(),
                        names(tracker.followers())
                    ));
                }
            }
            Err(stop) => cx.error(format!("{} stops here: {stop}", point.name())),
        }
    }
}

fn names(ps: &[Param]) -> String {
    ps.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(", ")
}
