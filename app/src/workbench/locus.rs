//! The selected point's locus (traced on a worker thread, drawn on the canvas) and
//! keep-balanced dragging (the followers re-solved every frame, warm-started; one undo step).

use poise_core::linkage::locus::{Locus, LocusPoint};
use poise_core::linkage::track::Tracker;

use super::*;

/// How far from its position a point's locus is traced: this many times the longest link.
const LOCUS_RADIUS_LINKS: f64 = 1.0;

impl Workbench {
    /// The selected point, if the selection is an attachment or a centre of mass of the design.
    pub fn selected_point(&self) -> Option<LocusPoint> {
        let p = self.view.selection.point()?;
        p.link(self.doc.design().linkage()).map(|_| p)
    }

    /// The parameters that may follow `point`: all but its own two and g.
    pub fn follower_candidates(&self, point: LocusPoint) -> Vec<Param> {
        let own = point.params();
        self.doc.design().linkage().params().into_iter().filter(|p| !own.contains(p) && *p != Param::G).collect()
    }

    /// Followers for a newly selected point: the document's unknowns (but the point's own).
    fn default_followers(&mut self, point: LocusPoint) {
        if self.view.followers_for == Some(point) {
            return;
        }
        let own = point.params();
        self.view.followers = self.doc.unknowns().iter().copied().filter(|p| !own.contains(p)).collect();
        self.view.followers_for = Some(point);
        self.tracker = None;
    }

    pub(super) fn toggle_follower(&mut self, p: Param) {
        let Some(point) = self.selected_point() else { return };
        self.default_followers(point);
        if point.params().contains(&p) || self.doc.design().linkage().var(p).is_none() {
            return;
        }
        match self.view.followers.iter().position(|f| *f == p) {
            Some(i) => {
                self.view.followers.remove(i);
            }
            None => self.view.followers.push(p),
        }
        self.tracker = None;
    }

    /// Takes a finished locus, and starts one when the selected point, its followers or the
    /// design changed (not while a drag is on: the locus is drawn as it was).
    pub fn update_locus(&mut self) {
        self.locus.run.poll();
        let Some(point) = self.selected_point() else {
            self.locus = Default::default();
            return;
        };
        self.default_followers(point);
        if self.view.dragging.is_some() || self.doc.has_preview() {
            return;
        }
        let key = (point, self.view.followers.clone(), self.doc.revision());
        if self.locus.key.as_ref() == Some(&key) {
            return;
        }
        self.locus.key = Some(key);
        if self.view.followers.is_empty() {
            self.locus.run.clear();
            return;
        }
        let design = self.doc.design().clone();
        let followers = self.view.followers.clone();
        let params = design.linkage().params();
        let longest =
            params.iter().filter(|p| matches!(p, Param::L(_))).map(|p| design.get(*p).abs()).fold(0.0, f64::max);
        let radius_m = (LOCUS_RADIUS_LINKS * longest).clamp(0.05, 100.0);
        self.locus.run.start(format!("tracing the locus of {}", point.name()), self.doc.revision(), 0, move |_| {
            poise_core::linkage::locus::locus(&design, point, &followers, radius_m).map_err(|e| e.to_string())
        });
    }

    /// Waits for the locus (tests, headless rendering).
    pub fn locus_wait(&mut self) {
        self.update_locus();
        self.locus.run.wait();
        self.update_locus();
    }

    /// The locus drawn for the selected point, with the link whose coordinates it is in.
    pub fn shown_locus(&self) -> Option<(&Locus, usize)> {
        let point = self.selected_point()?;
        let link = point.link(self.doc.design().linkage())?;
        self.locus.shown_for(point).map(|l| (l, link))
    }

    /// One frame of a keep-balanced drag: `point` towards `target_m` (its link's coordinates)
    /// with the followers re-solved from the current design; where no balanced design has it
    /// there, the nearest balanced position. Part of the drag's one undo step. Where there is
    /// none, nothing moves and the status says why.
    pub(super) fn drag_balanced(&mut self, point: LocusPoint, target_m: [f64; 2]) {
        self.default_followers(point);
        if self.view.followers.is_empty() {
            self.error(format!(
                "Keep balanced: choose followers for {} in the inspector (click their parameters)",
                point.name()
            ));
            return;
        }
        let linkage = self.doc.design().linkage();
        let fresh = self.tracker.as_ref().is_some_and(|t| {
            t.point() == point.params() && t.followers() == self.view.followers && t.equations().linkage() == linkage
        });
        if !fresh {
            match Tracker::new(self.doc.design(), point, &self.view.followers) {
                Ok(t) => self.tracker = Some(t),
                Err(e) => {
                    self.error(format!("Keep balanced: {e}"));
                    return;
                }
            }
        }
        // The drag's start: where its stiffnesses are measured from.
        if !self.doc.has_preview() || self.drag_start.is_none() {
            self.drag_start = Some(self.doc.design().clone());
        }
        let (Some(tracker), Some(start)) = (&self.tracker, &self.drag_start) else { return };
        match tracker.step_bounded(self.doc.design(), target_m, start) {
            Ok(step) => {
                let changed: Vec<(Param, f64)> = point
                    .params()
                    .into_iter()
                    .chain(tracker.followers().iter().copied())
                    .map(|p| (p, step.design.get(p)))
                    .collect();
                for (p, v) in changed {
                    self.doc.preview(p, v);
                }
                if step.reached {
                    self.info(format!(
                        "{} moved, kept balanced ({} re-solved)",
                        point.name(),
                        names(tracker.followers())
                    ));
                } else {
                    self.info(format!(
                        "{} stays on its locus: no balanced position at the pointer with {} following",
                        point.name(),
                        names(tracker.followers())
                    ));
                }
            }
            Err(stop) => self.error(format!("{} stops here: {stop}", point.name())),
        }
    }
}

fn names(ps: &[Param]) -> String {
    ps.iter().map(|p| p.to_string()).collect::<Vec<_>>().join(", ")
}
