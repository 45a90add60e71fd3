//! View state of the workbench (pose, canvas transform, selection): never saved in projects.

use egui::{Pos2, Rect, Vec2};

/// The workbench's main views.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tab {
    #[default]
    Linkage,
    Bands,
    Measurements,
    Subdivision,
    Robustness,
    Steel,
}

impl Tab {
    /// Whether the tab shows the linkage editor (beside its tools).
    pub fn has_editor(self) -> bool {
        matches!(self, Tab::Linkage | Tab::Subdivision)
    }
}

/// Which end of a spring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// On the proximal link (`ax`, `ay`).
    A,
    /// On the distal link (`bx`, `by`).
    B,
}

/// What is selected in the editor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Selection {
    #[default]
    None,
    /// Moving link u.
    Link(usize),
    /// Spring j as a whole.
    Spring(usize),
    /// One attachment point of spring j.
    Attachment(usize, End),
    /// The centre of mass of link u.
    Com(usize),
}

impl Selection {
    /// The point a locus or a keep-balanced drag is about: an attachment or a centre of mass.
    pub fn point(self) -> Option<poise_core::linkage::locus::LocusPoint> {
        use poise_core::linkage::locus::LocusPoint;
        match self {
            Selection::Attachment(j, End::A) => Some(LocusPoint::A(j)),
            Selection::Attachment(j, End::B) => Some(LocusPoint::B(j)),
            Selection::Com(u) => Some(LocusPoint::S(u)),
            _ => None,
        }
    }

    /// The spring the selection belongs to.
    pub fn spring(self) -> Option<usize> {
        match self {
            Selection::Spring(j) | Selection::Attachment(j, _) => Some(j),
            _ => None,
        }
    }
}

/// The editor's world-to-screen transform: `center_m` is shown at the canvas centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CanvasView {
    pub center_m: [f64; 2],
    pub px_per_m: f64,
    /// Fit to view on the next frame (after loading, on request).
    pub fit_pending: bool,
    /// Fit on the next frame only if the linkage does not lie inside the canvas (after a solve).
    pub fit_if_outside: bool,
    /// The canvas size last drawn (a resize re-fits).
    pub last_size: Option<[f32; 2]>,
    /// While animating, fits hold the pose on screen rather than all the sweep (F toggles it:
    /// a closer look, which the swinging arm may leave); Animate starts with the sweep.
    pub fit_pose: bool,
}

impl Default for CanvasView {
    fn default() -> Self {
        CanvasView {
            center_m: [0.0, 0.0],
            px_per_m: 800.0,
            fit_pending: true,
            fit_if_outside: false,
            last_size: None,
            fit_pose: false,
        }
    }
}

impl CanvasView {
    /// World to screen. Far-away (or non-finite) points are clamped to a finite box around the
    /// canvas, so that any design can be drawn.
    pub fn to_screen(&self, rect: Rect, p: [f64; 2]) -> Pos2 {
        let c = rect.center();
        let clamp = |v: f64| if v.is_finite() { v.clamp(-1e5, 1e5) as f32 } else { 0.0 };
        Pos2::new(
            c.x + clamp((p[0] - self.center_m[0]) * self.px_per_m),
            c.y - clamp((p[1] - self.center_m[1]) * self.px_per_m),
        )
    }

    pub fn to_world(&self, rect: Rect, s: Pos2) -> [f64; 2] {
        let c = rect.center();
        [self.center_m[0] + (s.x - c.x) as f64 / self.px_per_m, self.center_m[1] - (s.y - c.y) as f64 / self.px_per_m]
    }

    /// Pans by a screen delta.
    pub fn pan(&mut self, delta: Vec2) {
        self.center_m[0] -= delta.x as f64 / self.px_per_m;
        self.center_m[1] += delta.y as f64 / self.px_per_m;
    }

    /// Zooms by `factor` keeping the world point under `anchor` in place.
    pub fn zoom(&mut self, rect: Rect, anchor: Pos2, factor: f64) {
        let before = self.to_world(rect, anchor);
        self.px_per_m = (self.px_per_m * factor).clamp(5.0, 1e6);
        let after = self.to_world(rect, anchor);
        self.center_m[0] += before[0] - after[0];
        self.center_m[1] += before[1] - after[1];
    }

    /// Fits the world box `[min, max]` into `rect` with a margin.
    pub fn fit(&mut self, rect: Rect, min: [f64; 2], max: [f64; 2]) {
        self.fit_pending = false;
        if !(min.iter().chain(&max).all(|v| v.is_finite())) {
            return;
        }
        // Room for labels and the overlays (hint, gravity arrow, scale bar) around the linkage.
        let w = (max[0] - min[0]).max(0.05);
        let h = (max[1] - min[1]).max(0.05);
        let sx = ((rect.width() as f64 - 120.0).max(40.0)) / w;
        let sy = ((rect.height() as f64 - 110.0).max(40.0)) / h;
        self.px_per_m = sx.min(sy).clamp(5.0, 1e6);
        self.center_m = [(min[0] + max[0]) / 2.0, (min[1] + max[1]) / 2.0];
    }
}

/// Something the editor can grab.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handle {
    Attachment(usize, End),
    Com(usize),
    /// The distal end of link u: dragging it changes `L{u}`.
    LinkEnd(usize),
    /// The body of link u: dragging it rotates the link about its proximal joint (pose only).
    LinkBody(usize),
    /// The body of spring j: click to select it.
    Spring(usize),
    /// Nothing: dragging pans.
    Background,
}

/// Paces Animate by the CPU time its frames take: 30 frames a second where frames are cheap
/// (a GPU), fewer where they are not, so that Animate uses at most [`AnimPacer::CORES`] of the
/// machine. The software renderer shades on every core: a linkage frame at 1400×900 costs
/// ~0.1 CPU-s on this 2-core machine's lavapipe, which at 30 fps would be three cores.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AnimPacer {
    last_cpu: Option<std::time::Duration>,
}

impl AnimPacer {
    /// The nominal time between frames (30 fps).
    pub const FRAME_S: f64 = 1.0 / 30.0;
    /// The longest wait between frames: the motion stays visible however slow the frames.
    pub const MAX_DELAY_S: f64 = 0.5;
    /// The share of the machine Animate may use, in cores.
    pub const CORES: f64 = 0.5;

    /// The wait before the next frame when a frame costs `cpu_s` of processor time.
    pub fn delay_s(cpu_s: f64) -> f64 {
        (cpu_s / Self::CORES).clamp(Self::FRAME_S, Self::MAX_DELAY_S)
    }

    /// The wait before the next frame, given the process's CPU time now (all its threads, the
    /// renderer's included): the time used since the last frame is what one frame costs.
    pub fn next_delay_s(&mut self, cpu_now: Option<std::time::Duration>) -> f64 {
        let cost_s = match (self.last_cpu, cpu_now) {
            (Some(last), Some(now)) => now.saturating_sub(last).as_secs_f64(),
            _ => 0.0,
        };
        self.last_cpu = cpu_now;
        Self::delay_s(cost_s)
    }

    /// Forgets the last frame (Animate switched off): the next frame measures nothing.
    pub fn reset(&mut self) {
        *self = AnimPacer::default();
    }
}

/// Everything about how the design is shown.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewState {
    /// Relative joint angles φ1..φ(n−1) in degrees (UI edge; the core works in radians).
    pub joint_deg: Vec<f64>,
    pub canvas: CanvasView,
    pub selection: Selection,
    pub hovered: Option<Handle>,
    pub dragging: Option<Handle>,
    /// Animate: on or off, its clock, the pose it sweeps around and its frame pacing.
    pub animation: Animation,
    /// The joint swept by the energy plot (1-based).
    pub sweep_joint: usize,
    pub show_help: bool,
    pub show_about: bool,
    /// The "add spring" dialog: chosen links.
    pub add_spring: Option<(usize, usize)>,
    /// Where the editor canvas was last drawn (screen points).
    pub editor_rect: Option<egui::Rect>,
    /// The canvas was clicked last (a click elsewhere ends it): its bare-letter shortcuts act.
    pub canvas_active: bool,
    /// Dragging a point keeps the design balanced, its followers re-solved every frame (also
    /// while Alt is held).
    pub keep_balanced: bool,
}

/// Animate: each joint swinging ±60° about the pose it began at.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Animation {
    pub on: bool,
    /// The animation's clock (s).
    pub time_s: f64,
    /// The pose (joint angles, degrees) it sweeps around: the pose when Animate began.
    pub base_deg: Vec<f64>,
    pub pacer: AnimPacer,
}

impl ViewState {
    pub fn new(links: usize) -> ViewState {
        ViewState {
            joint_deg: default_pose_deg(links),
            canvas: CanvasView::default(),
            selection: Selection::None,
            hovered: None,
            dragging: None,
            animation: Animation::default(),
            sweep_joint: 1,
            show_help: false,
            show_about: false,
            add_spring: None,
            editor_rect: None,
            canvas_active: false,
            keep_balanced: false,
        }
    }

    /// Keeps the pose and the selection valid for a linkage of `links` links.
    pub fn fit_to_linkage(&mut self, links: usize, springs: usize) {
        let joints = links.saturating_sub(1);
        let defaults = default_pose_deg(links);
        self.joint_deg.truncate(joints);
        while self.joint_deg.len() < joints {
            self.joint_deg.push(defaults[self.joint_deg.len()]);
        }
        self.sweep_joint = self.sweep_joint.clamp(1, joints.max(1));
        let valid = match self.selection {
            Selection::None => true,
            Selection::Link(u) | Selection::Com(u) => u >= 2 && u <= links,
            Selection::Spring(j) | Selection::Attachment(j, _) => j >= 1 && j <= springs,
        };
        if !valid {
            self.selection = Selection::None;
        }
    }

    pub fn joint_rad(&self) -> Vec<f64> {
        self.joint_deg.iter().map(|d| d.to_radians()).collect()
    }
}

/// A readable starting pose: the first link 30° below horizontal, each next one bent 60° up.
pub fn default_pose_deg(links: usize) -> Vec<f64> {
    (1..links).map(|i| if i == 1 { -30.0 } else { 60.0 }).collect()
}

#[cfg(test)]
mod pacer_tests {
    use super::AnimPacer;
    use std::time::Duration;

    #[test]
    fn cheap_frames_run_at_30_fps_and_slow_ones_within_the_cpu_share() {
        let mut p = AnimPacer::default();
        let ms = |v: u64| Some(Duration::from_millis(v));
        // The first frame measures nothing.
        assert_eq!(p.next_delay_s(ms(1000)), AnimPacer::FRAME_S);
        // A frame that cost 3 ms of CPU: 30 fps.
        assert_eq!(p.next_delay_s(ms(1003)), AnimPacer::FRAME_S);
        // A frame that cost 0.1 CPU-s (lavapipe on two cores): 0.2 s apart, half a core.
        assert!((p.next_delay_s(ms(1103)) - 0.2).abs() < 1e-12);
        // Seconds of CPU: the wait is capped.
        assert_eq!(p.next_delay_s(ms(5103)), AnimPacer::MAX_DELAY_S);
        // No clock: 30 fps.
        assert_eq!(p.next_delay_s(None), AnimPacer::FRAME_S);
        p.reset();
        assert_eq!(p.next_delay_s(ms(9000)), AnimPacer::FRAME_S);
    }
}
