//! The linkage editor: the design drawn to scale (grid, scale bar, world, links, joints, centres of
//! mass, springs as zig-zags, gravity), posed by dragging links and designed by dragging points.

use egui::{Align2, Color32, CursorIcon, FontId, Pos2, Rect, Sense, Shape, Stroke, Vec2};
use poise_core::Param;
use poise_core::linkage::locus::{LocusKind, LocusPoint};

use crate::action::Action;
use crate::document::Document;
use crate::live::LiveAnalysis;
use crate::panels::{BAD, LOCUS, OUT_OF_RANGE, SELECT, SPRING, STEEL, capsule, leaf_flag};
use crate::prefs::Preferences;
use crate::view::{End, Handle, Selection, ViewState};
use poise_core::linkage::energy::Frame;
use poise_core::units::nice_step;

#[derive(Debug)]
pub struct EditorPanel<'a> {
    pub doc: &'a Document,
    pub live: &'a LiveAnalysis,
    pub view: &'a mut ViewState,
    pub prefs: &'a Preferences,
    /// Subdivided springs at the current pose: drawn as their physical springs.
    pub subdivisions: &'a [crate::scene::SubScene],
    /// The selected point's locus (in the coordinates of the link given) to draw.
    pub locus: Option<(&'a poise_core::linkage::locus::Locus, usize)>,
    pub actions: &'a mut Vec<Action>,
}

/// A point in world coordinates (m).
type World = [f64; 2];

/// World positions of everything the editor draws and grabs, at the current pose.
struct Scene {
    /// Per moving link u (index u − 2): proximal point, distal point, unit axis.
    links: Vec<(World, World, World)>,
    coms: Vec<[f64; 2]>,
    /// Per spring: A, B, foot of A and of B on their link axes.
    springs: Vec<(World, World, World, World)>,
    /// Steel springs' anchors and pulley centres.
    steel: Vec<World>,
}

/// The link axes carried on to attachments whose foot lies beyond their link (behind the joint,
/// past the end): (from the joint or end, to the foot), as drawn, so it is seen on that link.
fn bracket_extensions(scene: &Scene, d: &poise_core::Design) -> Vec<(World, World)> {
    let mut out = Vec::new();
    for (i, sp) in scene.springs.iter().enumerate() {
        let Some(pair) = d.linkage().springs().get(i) else { continue };
        for (link, foot) in [(pair.from, sp.2), (pair.to, sp.3)] {
            let Some(l) = scene.links.get(link.wrapping_sub(2)) else { continue };
            let (p0, p1) = (l.0, l.1);
            let ab = [p1[0] - p0[0], p1[1] - p0[1]];
            let len2 = ab[0] * ab[0] + ab[1] * ab[1];
            if len2 <= 0.0 {
                continue;
            }
            let t = ((foot[0] - p0[0]) * ab[0] + (foot[1] - p0[1]) * ab[1]) / len2;
            if t < 0.0 {
                out.push((p0, foot));
            } else if t > 1.0 {
                out.push((p1, foot));
            }
        }
    }
    out
}

fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

fn scale(a: [f64; 2], s: f64) -> [f64; 2] {
    [a[0] * s, a[1] * s]
}

impl Scene {
    fn build(doc: &Document, live: &LiveAnalysis) -> Scene {
        let d = doc.design();
        let g = &live.geometry;
        let n = d.linkage().links();
        let mut links = Vec::new();
        for u in 2..=n {
            let f = g.frames.get(u - 1).copied().unwrap_or(Frame::WORLD);
            let p1 = if u < n { g.joints.get(u - 1).copied().unwrap_or(f.origin) } else { g.tip };
            links.push((f.origin, p1, f.axis));
        }
        let frame = |u: usize| g.frames.get(u - 1).copied().unwrap_or(Frame::WORLD);
        let springs = d
            .linkage()
            .springs()
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let j = i + 1;
                let (a, b) = g.springs.get(i).copied().unwrap_or(([0.0; 2], [0.0; 2]));
                // The feet of the attachments' brackets: their x on the link's axis.
                (
                    a,
                    b,
                    frame(s.from).to_world([d.get(Param::Ax(j)), 0.0]),
                    frame(s.to).to_world([d.get(Param::Bx(j)), 0.0]),
                )
            })
            .collect();
        // Steel springs' anchors and pulleys, so that fitting the view keeps them in sight.
        let steel = live.steel.shapes.iter().flat_map(|x| [x.anchor_m, x.pulley_centre_m]).collect();
        Scene { links, coms: g.centres.clone(), springs, steel }
    }

    /// Link u's frame (link 1: the world).
    fn frame(&self, u: usize) -> Frame {
        if u < 2 { Frame::WORLD } else { Frame { origin: self.links[u - 2].0, axis: self.links[u - 2].2 } }
    }

    /// World point to link u's local coordinates.
    fn to_local(&self, u: usize, p: [f64; 2]) -> [f64; 2] {
        self.frame(u).to_local(p)
    }

    fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let mut lo = [0.0f64, 0.0];
        let mut hi = [0.0f64, 0.0];
        let mut take = |p: [f64; 2]| {
            lo = [lo[0].min(p[0]), lo[1].min(p[1])];
            hi = [hi[0].max(p[0]), hi[1].max(p[1])];
        };
        for l in &self.links {
            take(l.0);
            take(l.1);
        }
        for c in &self.coms {
            take(*c);
        }
        for s in &self.springs {
            take(s.0);
            take(s.1);
        }
        for p in &self.steel {
            take(*p);
        }
        (lo, hi)
    }
}

fn dist_to_segment(p: Pos2, a: Pos2, b: Pos2) -> f32 {
    let ab = b - a;
    let t = if ab.length_sq() > 0.0 { ((p - a).dot(ab) / ab.length_sq()).clamp(0.0, 1.0) } else { 0.0 };
    (a + ab * t).distance(p)
}

fn zigzag(a: Pos2, b: Pos2, amp: f32) -> Vec<Pos2> {
    let d = b - a;
    let len = d.length();
    if len < 8.0 {
        return vec![a, b];
    }
    let dir = d / len;
    let nrm = Vec2::new(-dir.y, dir.x);
    let lead = (len * 0.12).min(14.0);
    let coils = 12;
    let mut pts = vec![a, a + dir * lead];
    let body = len - 2.0 * lead;
    for i in 1..coils {
        let t = lead + body * i as f32 / coils as f32;
        let side = if i % 2 == 0 { -1.0 } else { 1.0 };
        pts.push(a + dir * t + nrm * amp * side);
    }
    pts.push(b - dir * lead);
    pts.push(b);
    pts
}

/// Canvas labels laid out so that they neither overlap each other nor leave the canvas: each
/// tries its preferred offset from its anchor, then the mirrored ones and farther ones, and is
/// drawn at the end, above the drawing. The rects placed are kept in egui's memory under
/// [`LABEL_RECTS`] (the tests read them).
struct Labels {
    bounds: Rect,
    placed: Vec<Rect>,
    /// Each label's text, and whether it is an overlay that keeps its place (drawn on a plate).
    texts: Vec<(String, bool)>,
    /// What is drawn that a label must not cover: links, springs, brackets, joints, points.
    obstacles: Vec<Obstacle>,
    queue: Vec<(Pos2, std::sync::Arc<egui::Galley>)>,
}

/// Something drawn on the canvas, as a label sees it: a thick segment (a circle is a segment of
/// no length), in screen points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    pub a: Pos2,
    pub b: Pos2,
    /// Half the stroke's width, or the circle's radius.
    pub radius: f32,
}

impl Obstacle {
    pub fn segment(a: Pos2, b: Pos2, radius: f32) -> Obstacle {
        Obstacle { a, b, radius }
    }

    pub fn circle(c: Pos2, radius: f32) -> Obstacle {
        Obstacle { a: c, b: c, radius }
    }

    /// How much of it lies under `r`: the length of its axis inside `r` grown by its radius
    /// (clipped exactly, Liang–Barsky), plus one for touching, weighted by the radius; 0 when the
    /// label keeps clear of it. Constant time, so placing labels stays cheap in every frame.
    pub fn covered_by(&self, r: Rect) -> f32 {
        let g = r.expand(self.radius);
        let d = self.b - self.a;
        let (mut t0, mut t1) = (0.0f32, 1.0f32);
        for (p, q) in [
            (-d.x, self.a.x - g.min.x),
            (d.x, g.max.x - self.a.x),
            (-d.y, self.a.y - g.min.y),
            (d.y, g.max.y - self.a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return 0.0;
                }
            } else {
                let t = q / p;
                if p < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
                if t0 > t1 {
                    return 0.0;
                }
            }
        }
        (1.0 + (t1 - t0) * d.length()) * (2.0 + self.radius)
    }
}

/// Where the editor's placed label rects are kept (egui temporary memory).
pub const LABEL_RECTS: &str = "editor_label_rects";
/// The labels' texts, in the order of [`LABEL_RECTS`].
pub const LABEL_TEXTS: &str = "editor_label_texts";
/// What the labels had to keep clear of ([`Obstacle`]s).
pub const LABEL_OBSTACLES: &str = "editor_label_obstacles";

fn flip(a: egui::Align) -> egui::Align {
    match a {
        egui::Align::Min => egui::Align::Max,
        egui::Align::Max => egui::Align::Min,
        egui::Align::Center => egui::Align::Center,
    }
}

impl Labels {
    fn new(bounds: Rect) -> Labels {
        Labels {
            bounds: bounds.shrink(2.0),
            placed: Vec::new(),
            texts: Vec::new(),
            obstacles: Vec::new(),
            queue: Vec::new(),
        }
    }

    fn avoid(&mut self, o: Obstacle) {
        self.obstacles.push(o);
    }

    /// A label that keeps its place (overlays: the hint, the scale bar); others avoid it.
    fn fixed(&mut self, painter: &egui::Painter, pos: Pos2, align: Align2, text: String, font: FontId, color: Color32) {
        // Wrapped at the canvas's width, so a long hint on a narrow canvas is never cut.
        let width = self.bounds.width() - 8.0;
        self.fixed_wrapped(painter, pos, align, text, font, color, width);
    }

    /// [`Self::fixed`] wrapped at `width`; its height.
    #[allow(clippy::too_many_arguments)]
    fn fixed_wrapped(
        &mut self,
        painter: &egui::Painter,
        pos: Pos2,
        align: Align2,
        text: String,
        font: FontId,
        color: Color32,
        width: f32,
    ) -> f32 {
        let g = painter.layout(text.clone(), font, color, width.min(self.bounds.width() - 8.0).max(40.0));
        let r = self.inside(align.anchor_size(pos, g.size()));
        self.placed.push(r);
        self.texts.push((text, true));
        self.queue.push((r.min, g));
        r.height()
    }

    /// Moves a rect inside the canvas.
    fn inside(&self, r: Rect) -> Rect {
        let b = self.bounds;
        let dx = if r.left() < b.left() { b.left() - r.left() } else { (b.right() - r.right()).min(0.0) };
        let dy = if r.top() < b.top() { b.top() - r.top() } else { (b.bottom() - r.bottom()).min(0.0) };
        r.translate(Vec2::new(dx, dy))
    }

    /// A label near `anchor`: at `offset` with `align` if that place is clear of the other
    /// labels and of what is drawn, else the first clear one of the mirrored, turned and farther
    /// places, else where it covers least.
    #[allow(clippy::too_many_arguments)]
    fn place(
        &mut self,
        painter: &egui::Painter,
        anchor: Pos2,
        offset: Vec2,
        align: Align2,
        text: String,
        font: FontId,
        color: Color32,
    ) {
        let g = painter.layout_no_wrap(text.clone(), font, color);
        let size = g.size();
        let flip_x = Align2([flip(align.x()), align.y()]);
        let flip_y = Align2([align.x(), flip(align.y())]);
        let flip_xy = Align2([flip(align.x()), flip(align.y())]);
        let len = offset.length().max(8.0);
        let side = |c: f32| {
            if c > 0.3 {
                egui::Align::Min
            } else if c < -0.3 {
                egui::Align::Max
            } else {
                egui::Align::Center
            }
        };
        let around: Vec<(Vec2, Align2)> = (0..16)
            .map(|k| {
                let dir = Vec2::angled(std::f32::consts::TAU * (k as f32 + 0.5) / 16.0);
                (dir, Align2([side(dir.x), side(dir.y)]))
            })
            .collect();
        let mut candidates = Vec::with_capacity(120);
        for scale in [1.0, 1.8, 2.8, 4.0, 5.5] {
            let o = offset * scale;
            candidates.push((o, align));
            candidates.push((Vec2::new(-o.x, o.y), flip_x));
            candidates.push((Vec2::new(o.x, -o.y), flip_y));
            candidates.push((-o, flip_xy));
            // Straight above, below, left and right of the anchor.
            let l = len * scale;
            candidates.push((Vec2::new(0.0, -l), Align2::CENTER_BOTTOM));
            candidates.push((Vec2::new(0.0, l), Align2::CENTER_TOP));
            candidates.push((Vec2::new(l, 0.0), Align2::LEFT_CENTER));
            candidates.push((Vec2::new(-l, 0.0), Align2::RIGHT_CENTER));
            // And every 22.5° between, the label's near side towards the anchor.
            for (dir, a) in &around {
                candidates.push((*dir * l, *a));
            }
        }
        let cost = |r: &Rect| -> f32 {
            let labels: f32 = self
                .placed
                .iter()
                .map(|p| r.expand(3.0).intersect(*p))
                .filter(|i| i.is_positive())
                .map(|i| i.area())
                .sum();
            labels + self.obstacles.iter().map(|o| o.covered_by(*r)).sum::<f32>()
        };
        let mut best: Option<(f32, Rect)> = None;
        for (o, a) in candidates {
            let r = self.inside(a.anchor_size(anchor + o, size));
            let c = cost(&r);
            if c == 0.0 {
                best = Some((0.0, r));
                break;
            }
            if best.is_none_or(|(b, _)| c < b) {
                best = Some((c, r));
            }
        }
        if let Some((_, r)) = best {
            self.placed.push(r);
            self.texts.push((text, false));
            self.queue.push((r.min, g));
        }
    }

    fn finish(self, ui: &egui::Ui, painter: &egui::Painter) {
        // Overlays keep their places over whatever is drawn there: a plate keeps them legible.
        let plate = ui.visuals().extreme_bg_color.gamma_multiply(0.85);
        for (r, (_, fixed)) in self.placed.iter().zip(&self.texts) {
            if *fixed {
                painter.rect_filled(r.expand(1.5), 2.0, plate);
            }
        }
        for (pos, g) in self.queue {
            painter.galley(pos, g, Color32::PLACEHOLDER);
        }
        ui.ctx().data_mut(|d| {
            d.insert_temp(egui::Id::unique(LABEL_RECTS), self.placed);
            d.insert_temp(egui::Id::unique(LABEL_TEXTS), self.texts);
            d.insert_temp(egui::Id::unique(LABEL_OBSTACLES), self.obstacles);
        });
    }
}

impl EditorPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "Linkage editor"));
        self.view.editor_rect = Some(rect);
        if response.clicked() || response.drag_started() {
            // The canvas takes the keys: its single-letter shortcuts (A, B, F) act until a click
            // elsewhere. (Not egui's focus: that would hold every drag's undo step open.)
            self.view.canvas_active = true;
        }
        let scene = Scene::build(self.doc, self.live);
        // While animating, the view holds every pose the sweep can reach, so the arm never
        // leaves the canvas, unless F asked for the pose (`fit_pose`). Computed only when the
        // view is checked or fitted, not every frame.
        let animate = self.view.animation.on && !self.view.canvas.fit_pose;
        let (design, base) = (self.doc.design(), &self.view.animation.base_deg);
        let bounds = || if animate { sweep_bounds(design, base) } else { scene.bounds() };
        let canvas = &mut self.view.canvas;
        let size = [rect.width(), rect.height()];
        // A resized canvas re-fits; so does a solve that moved the linkage out of view.
        if canvas.last_size.is_some_and(|s| s != size) {
            canvas.fit_pending = true;
        }
        canvas.last_size = Some(size);
        if canvas.fit_if_outside {
            canvas.fit_if_outside = false;
            let (lo, hi) = bounds();
            let inside = |p: [f64; 2]| rect.shrink(8.0).contains(canvas.to_screen(rect, p));
            if !(inside(lo) && inside(hi) && inside([lo[0], hi[1]]) && inside([hi[0], lo[1]])) {
                canvas.fit_pending = true;
            }
        }
        if canvas.fit_pending && rect.width() > 10.0 && rect.height() > 10.0 {
            let (lo, hi) = bounds();
            canvas.fit(rect, lo, hi);
        }
        self.handle_input(ui, rect, &response, &scene);
        self.draw(ui, rect, &scene);
    }

    /// The handle under screen point `p`: points first, then link bodies, then spring bodies.
    fn hit_test(&self, rect: Rect, scene: &Scene, p: Pos2) -> Option<Handle> {
        let c = &self.view.canvas;
        let s = |w: [f64; 2]| c.to_screen(rect, w);
        let nearest = |cands: Vec<(f32, f32, Handle)>| {
            cands.into_iter().filter(|c| c.0 <= c.1).min_by(|a, b| a.0.total_cmp(&b.0)).map(|c| c.2)
        };
        let mut points = Vec::new();
        for (i, sp) in scene.springs.iter().enumerate() {
            points.push((s(sp.0).distance(p), 9.0, Handle::Attachment(i + 1, End::A)));
            points.push((s(sp.1).distance(p), 9.0, Handle::Attachment(i + 1, End::B)));
        }
        for (i, com) in scene.coms.iter().enumerate() {
            points.push((s(*com).distance(p), 10.0, Handle::Com(i + 2)));
        }
        for (i, l) in scene.links.iter().enumerate() {
            points.push((s(l.1).distance(p), 9.0, Handle::LinkEnd(i + 2)));
        }
        let bodies = scene
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (dist_to_segment(p, s(l.0), s(l.1)), 7.0, Handle::LinkBody(i + 2)));
        let springs = scene
            .springs
            .iter()
            .enumerate()
            .map(|(i, sp)| (dist_to_segment(p, s(sp.0), s(sp.1)), 6.0, Handle::Spring(i + 1)));
        nearest(points).or_else(|| nearest(bodies.collect())).or_else(|| nearest(springs.collect()))
    }

    fn keep_hint(&self) -> &'static str {
        if self.view.keep_balanced { "kept balanced (B turns off)" } else { "Alt-drag keeps it balanced" }
    }

    fn snap(&self, local: [f64; 2], snapping: bool) -> [f64; 2] {
        if !snapping {
            return local;
        }
        let step = (self.prefs.snap_step_mm / 1000.0).max(1e-6);
        let axis_tol = 8.0 / self.view.canvas.px_per_m;
        let y = if local[1].abs() < axis_tol { 0.0 } else { (local[1] / step).round() * step };
        [(local[0] / step).round() * step, y]
    }

    fn handle_input(&mut self, ui: &egui::Ui, rect: Rect, response: &egui::Response, scene: &Scene) {
        let pointer = response.hover_pos();
        if self.view.dragging.is_none() {
            self.view.hovered = pointer.and_then(|p| self.hit_test(rect, scene, p));
        }
        if let (Some(p), true) = (pointer, response.hovered()) {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = zoom as f64 * (scroll as f64 / 200.0).exp();
            if (factor - 1.0).abs() > 1e-6 {
                self.view.canvas.zoom(rect, p, factor);
            }
        }
        let (shift, alt, space) = ui.input(|i| (i.modifiers.shift, i.modifiers.alt, i.key_down(egui::Key::Space)));
        if response.drag_started() {
            let pan = response.dragged_by(egui::PointerButton::Middle) || space;
            // Grab what was under the pointer when the button went down, not where it is now.
            let origin = ui.input(|i| i.pointer.press_origin()).or(pointer);
            let grabbed = origin.and_then(|p| self.hit_test(rect, scene, p));
            self.view.dragging = Some(if pan { Handle::Background } else { grabbed.unwrap_or(Handle::Background) });
        }
        if response.dragged()
            && let (Some(h), Some(p)) = (self.view.dragging, response.interact_pointer_pos())
        {
            let w = self.view.canvas.to_world(rect, p);
            let linkage = self.doc.design().linkage();
            match h {
                Handle::Background | Handle::Spring(_) => self.view.canvas.pan(response.drag_delta()),
                Handle::Attachment(..) | Handle::Com(_) => {
                    let (point, link) = match h {
                        Handle::Attachment(j, End::A) => (LocusPoint::A(j), linkage.springs()[j - 1].from),
                        Handle::Attachment(j, End::B) => (LocusPoint::B(j), linkage.springs()[j - 1].to),
                        Handle::Com(u) => (LocusPoint::S(u), u),
                        _ => unreachable!("matched above"),
                    };
                    let l = self.snap(scene.to_local(link, w), shift);
                    if self.view.keep_balanced || alt {
                        self.actions.push(Action::DragBalanced(point, l));
                    } else {
                        let [px, py] = point.params();
                        self.actions.push(Action::Preview(px, l[0]));
                        self.actions.push(Action::Preview(py, l[1]));
                    }
                }
                Handle::LinkEnd(u) => {
                    let l = self.snap(scene.to_local(u, w), shift);
                    self.actions.push(Action::Preview(Param::L(u), l[0].max(0.001)));
                }
                Handle::LinkBody(u) => {
                    let o = scene.frame(u).origin;
                    let theta = (w[1] - o[1]).atan2(w[0] - o[0]);
                    let prev = if u > 2 { self.live.pose_rad.get(u - 3).copied().unwrap_or(0.0) } else { 0.0 };
                    let mut deg = (theta - prev).to_degrees();
                    if shift {
                        deg = (deg / 5.0).round() * 5.0;
                    }
                    deg = (deg + 180.0).rem_euclid(360.0) - 180.0;
                    self.actions.push(Action::SetJoint(u - 1, deg));
                }
            }
        }
        if response.drag_stopped() {
            self.view.dragging = None;
        }
        if response.clicked() {
            let sel = match self.view.hovered {
                Some(Handle::Attachment(j, e)) => Selection::Attachment(j, e),
                Some(Handle::Com(u)) => Selection::Com(u),
                Some(Handle::LinkEnd(u) | Handle::LinkBody(u)) => Selection::Link(u),
                Some(Handle::Spring(j)) => Selection::Spring(j),
                _ => Selection::None,
            };
            self.actions.push(Action::Select(sel));
        }
        let icon = match self.view.dragging.or(self.view.hovered) {
            Some(Handle::Background) => CursorIcon::Grabbing,
            Some(Handle::LinkBody(_)) => CursorIcon::Alias,
            Some(Handle::Spring(_)) => CursorIcon::PointingHand,
            Some(_) => CursorIcon::Grab,
            None => CursorIcon::Default,
        };
        if response.hovered() || self.view.dragging.is_some() {
            ui.ctx().set_cursor_icon(icon);
        }
    }

    /// Draws the canvas, phase by phase, back to front; the labels are placed as the phases go
    /// and painted last, clear of everything drawn.
    fn draw(&self, ui: &egui::Ui, rect: Rect, scene: &Scene) {
        let pen = Pen::new(ui, rect);
        pen.painter.rect_filled(rect, 0.0, pen.bg);
        let extensions = bracket_extensions(scene, self.doc.design());
        let (mut labels, marks) = self.obstacles(&pen, scene, &extensions);
        self.grid(&pen);
        self.world(&pen);
        self.point_labels(&pen, scene, &mut labels);
        self.legend(&pen, &mut labels);
        self.limbs(&pen);
        self.springs(&pen, scene, &extensions, &mut labels);
        self.links(&pen, scene, &mut labels);
        self.coms(&pen, scene);
        self.locus(&pen, scene, &mut labels);
        self.attachments(&pen, scene);
        self.gravity_and_scale(&pen, &marks);
        labels.finish(ui, &pen.painter);
    }

    /// Hovered or dragged.
    fn is_hot(&self, h: Handle) -> bool {
        self.view.hovered == Some(h) || self.view.dragging == Some(h)
    }

    /// Link `u` is in an unmet equation.
    fn unbalanced_link(&self, u: usize) -> bool {
        self.live.summary.as_ref().is_some_and(|s| s.unbalanced_links.get(u - 1).copied().unwrap_or(false))
    }

    /// Spring `j` is in an unmet equation.
    fn unbalanced_spring(&self, j: usize) -> bool {
        self.live.summary.as_ref().is_some_and(|s| s.unbalanced_springs.get(j - 1).copied().unwrap_or(false))
    }

    /// The labels' placer, told what the drawing will cover, with the fixed texts (the hint, g,
    /// the scale bar's length) placed; where the gravity arrow and the scale bar go.
    fn obstacles(&self, pen: &Pen, scene: &Scene, extensions: &[(World, World)]) -> (Labels, Marks) {
        let painter = &pen.painter;
        let rect = pen.rect;
        let c = &self.view.canvas;
        let s = |w: [f64; 2]| self.view.canvas.to_screen(pen.rect, w);
        let ink = pen.ink;
        let small = pen.small.clone();
        let d = self.doc.design();
        // The overlays' texts keep their places; every other label avoids them, and avoids what
        // is drawn: links, springs and their brackets, joints, centres of mass, attachments.
        let mut labels = Labels::new(rect);
        for l in &scene.links {
            labels.avoid(Obstacle::segment(s(l.0), s(l.1), 5.0));
            labels.avoid(Obstacle::circle(s(l.0), 7.0));
            labels.avoid(Obstacle::circle(s(l.1), 6.0));
        }
        for sp in &scene.springs {
            labels.avoid(Obstacle::segment(s(sp.0), s(sp.1), 7.0));
            labels.avoid(Obstacle::segment(s(sp.2), s(sp.0), 1.5));
            labels.avoid(Obstacle::segment(s(sp.3), s(sp.1), 1.5));
            labels.avoid(Obstacle::circle(s(sp.0), 6.0));
            labels.avoid(Obstacle::circle(s(sp.1), 6.0));
        }
        for com in &scene.coms {
            labels.avoid(Obstacle::circle(s(*com), 8.0));
        }
        for leaf in self.subdivisions.iter().flat_map(|x| &x.leaves) {
            labels.avoid(Obstacle::segment(s([leaf.p[0], leaf.p[1]]), s([leaf.q[0], leaf.q[1]]), 2.5));
        }
        for part in self.subdivisions.iter().flat_map(|x| &x.parts) {
            for w in part.windows(2) {
                labels.avoid(Obstacle::segment(s([w[0][0], w[0][1]]), s([w[1][0], w[1][1]]), 2.5));
            }
        }
        for (from, foot) in extensions {
            labels.avoid(Obstacle::segment(s(*from), s(*foot), 1.5));
        }
        // Steel springs: the pulley (its rim as a ring of short segments), the wire, the coil.
        for shape in &self.live.steel.shapes {
            let centre = s(shape.pulley_centre_m);
            let r_px = ((shape.pulley_radius_m * c.px_per_m) as f32).max(2.0);
            let rim: Vec<Pos2> =
                (0..=12).map(|k| centre + Vec2::angled(std::f32::consts::TAU * k as f32 / 12.0) * r_px).collect();
            for w in rim.windows(2) {
                labels.avoid(Obstacle::segment(w[0], w[1], 1.5));
            }
            for w in shape.wire_m.windows(2) {
                labels.avoid(Obstacle::segment(s(w[0]), s(w[1]), 1.0));
            }
            labels.avoid(Obstacle::segment(s(shape.anchor_m), s(shape.spring_end_m), 6.0));
        }
        labels.avoid(Obstacle::circle(s([0.0, 0.0]) + Vec2::new(0.0, 10.0), 18.0));
        // The world's x-axis, drawn across the canvas.
        let axis_y = s([0.0, 0.0]).y;
        labels.avoid(Obstacle::segment(Pos2::new(rect.left(), axis_y), Pos2::new(rect.right(), axis_y), 1.0));
        let hint = match self.view.dragging.or(self.view.hovered) {
            Some(Handle::Attachment(j, End::A)) => {
                format!("A{j}: drag to move (ax{j}, ay{j}); Shift snaps; {keep}", keep = self.keep_hint())
            }
            Some(Handle::Attachment(j, End::B)) => {
                format!("B{j}: drag to move (bx{j}, by{j}); Shift snaps; {keep}", keep = self.keep_hint())
            }
            Some(Handle::Com(u)) => {
                format!("centre of mass of link {u}: drag to move (sx{u}, sy{u}); {keep}", keep = self.keep_hint())
            }
            Some(Handle::LinkEnd(u)) => format!("end of link {u}: drag to change L{u}"),
            Some(Handle::LinkBody(u)) => format!("link {u}: drag to rotate it about its joint (pose only)"),
            Some(Handle::Spring(j)) => format!("spring {j}: click to select"),
            _ => "drag links to pose · drag points to design · Shift snaps · wheel zooms · F fits".to_string(),
        };
        let hint_pos = rect.left_top() + Vec2::new(10.0, 8.0);
        labels.fixed(painter, hint_pos, Align2::LEFT_TOP, hint, small.clone(), ink.gamma_multiply(0.8));
        let g0 = rect.right_top() + Vec2::new(-40.0, 18.0);
        let g_text = format!("g = {}", poise_core::units::Unit::Acceleration.show(d.get(Param::G)));
        labels.fixed(painter, g0 + Vec2::new(-8.0, 18.0), Align2::RIGHT_CENTER, g_text, small.clone(), ink);
        let bar_m = nice_step(110.0 / c.px_per_m);
        let bar_px = (bar_m * c.px_per_m) as f32;
        let b0 = rect.left_bottom() + Vec2::new(16.0, -18.0);
        let bar_text = if bar_m >= 1.0 { format!("{bar_m} m") } else { format!("{} mm", (bar_m * 1000.0).round()) };
        labels.fixed(painter, b0 + Vec2::new(bar_px / 2.0, -6.0), Align2::CENTER_BOTTOM, bar_text, small.clone(), ink);
        labels.avoid(Obstacle::segment(g0, g0 + Vec2::new(0.0, 40.0), 5.0));
        labels.avoid(Obstacle::segment(b0, b0 + Vec2::new(bar_px, 0.0), 5.0));

        (labels, Marks { g0, b0, bar_px })
    }

    /// The grid, where shown.
    fn grid(&self, pen: &Pen) {
        let painter = &pen.painter;
        let rect = pen.rect;
        let c = &self.view.canvas;
        let s = |w: [f64; 2]| self.view.canvas.to_screen(pen.rect, w);
        let faint = pen.faint;
        // Grid.
        if self.prefs.show_grid {
            let step = nice_step(30.0 / c.px_per_m);
            let lo = c.to_world(rect, rect.left_bottom());
            let hi = c.to_world(rect, rect.right_top());
            let mut x = (lo[0] / step).floor() * step;
            while x <= hi[0] {
                let sx = s([x, 0.0]).x;
                painter
                    .line_segment([Pos2::new(sx, rect.top()), Pos2::new(sx, rect.bottom())], Stroke::new(1.0, faint));
                x += step;
            }
            let mut y = (lo[1] / step).floor() * step;
            while y <= hi[1] {
                let sy = s([0.0, y]).y;
                painter
                    .line_segment([Pos2::new(rect.left(), sy), Pos2::new(rect.right(), sy)], Stroke::new(1.0, faint));
                y += step;
            }
        }
    }

    /// The fixed world: its x-axis and a hatched ground at J1.
    fn world(&self, pen: &Pen) {
        let painter = &pen.painter;
        let rect = pen.rect;
        let s = |w: [f64; 2]| self.view.canvas.to_screen(pen.rect, w);
        let ink = pen.ink;
        // The fixed world: its x-axis and a hatched ground at J1.
        let o = s([0.0, 0.0]);
        painter.line_segment(
            [Pos2::new(rect.left(), o.y), Pos2::new(rect.right(), o.y)],
            Stroke::new(1.0, ink.gamma_multiply(0.35)),
        );
        let base = Rect::from_center_size(o + Vec2::new(0.0, 14.0), Vec2::new(36.0, 4.0));
        painter.line_segment([o, base.left_top()], Stroke::new(1.5, ink));
        painter.line_segment([o, base.right_top()], Stroke::new(1.5, ink));
        painter.line_segment([base.left_top(), base.right_top()], Stroke::new(2.0, ink));
        for k in 0..6 {
            let x = base.left() + 6.0 * k as f32 + 3.0;
            painter
                .line_segment([Pos2::new(x, base.top()), Pos2::new(x - 6.0, base.top() + 7.0)], Stroke::new(1.0, ink));
        }
    }

    /// The points' labels, placed first so that they stay by their points.
    fn point_labels(&self, pen: &Pen, scene: &Scene, labels: &mut Labels) {
        let painter = &pen.painter;
        let s = |w: [f64; 2]| self.view.canvas.to_screen(pen.rect, w);
        let ink = pen.ink;
        let font = pen.font.clone();
        let small = pen.small.clone();
        let d = self.doc.design();
        // The points' labels first: they stay by their points; what describes a spring or a
        // link then takes the room that is left.
        for (i, sp) in scene.springs.iter().enumerate() {
            let j = i + 1;
            for (w, label) in [(sp.0, format!("A{j}")), (sp.1, format!("B{j}"))] {
                labels.place(painter, s(w), Vec2::new(7.0, -7.0), Align2::LEFT_BOTTOM, label, font.clone(), ink);
            }
        }
        for (i, com) in scene.coms.iter().enumerate() {
            let u = i + 2;
            let text = format!("m{u} = {}", poise_core::units::Unit::Mass.show(d.get(Param::M(u))));
            labels.place(painter, s(*com), Vec2::new(-11.0, 9.0), Align2::RIGHT_TOP, text, small.clone(), ink);
        }
        labels.place(
            painter,
            s([0.0, 0.0]),
            Vec2::new(-8.0, 26.0),
            Align2::RIGHT_TOP,
            "link 1 (world)".into(),
            small.clone(),
            ink.gamma_multiply(0.7),
        );
    }

    /// A legend for what the colours mark, while something is marked (bottom right).
    fn legend(&self, pen: &Pen, labels: &mut Labels) {
        let painter = &pen.painter;
        let rect = pen.rect;
        let small = pen.small.clone();
        let summary = self.live.summary.as_ref();
        let any_unmet = summary.is_some_and(|s| s.unbalanced_springs.iter().chain(&s.unbalanced_links).any(|b| *b));
        let any_band = self.live.bands.checks.iter().any(|c| !c.within_zfls_range)
            || self.subdivisions.iter().filter(|x| !x.steel).flat_map(|x| &x.leaves).any(|l| l.out_of_range);
        let any_cut = self.subdivisions.iter().flat_map(|x| &x.leaves).any(crate::panels::leaf_cuts);
        let any_steel = self.live.steel.checks.iter().any(|c| !c.in_range())
            || self.subdivisions.iter().filter(|x| x.steel).flat_map(|x| &x.leaves).any(|l| l.out_of_range);
        let mut corner = rect.right_bottom() + Vec2::new(-10.0, -8.0);
        for (on, text, color) in [
            (any_band, "purple: bands out of range", OUT_OF_RANGE),
            (
                any_steel,
                "purple: a steel spring out of range or not buildable (the inspector or the Subdivision tab says why)",
                OUT_OF_RANGE,
            ),
            (any_unmet, "red: in an unmet equation (select it: the inspector says which)", BAD),
            (any_cut, "magenta dots: a physical spring cuts the limb (see the inspector)", crate::panels::CUTS_LIMB),
        ] {
            if on {
                // Wrapped at half the canvas, so it stays clear of the scale bar on the left.
                let h = labels.fixed_wrapped(
                    painter,
                    corner,
                    Align2::RIGHT_BOTTOM,
                    text.to_string(),
                    small.clone(),
                    color,
                    rect.width() * 0.5,
                );
                corner.y -= h + 3.0;
            }
        }
    }

    /// The limb (capsules seen from the side), under everything.
    fn limbs(&self, pen: &Pen) {
        let painter = &pen.painter;
        let c = &self.view.canvas;
        let s = |w: [f64; 2]| self.view.canvas.to_screen(pen.rect, w);
        let dark = pen.dark;
        // The limb (capsules seen from the side) under everything.
        if let Some(sub) = self.subdivisions.first() {
            let skin = Color32::from_rgba_unmultiplied(225, 175, 145, if dark { 60 } else { 90 });
            for l in &sub.limbs {
                capsule(painter, s([l.a[0], l.a[1]]), s([l.b[0], l.b[1]]), (l.radius_m * c.px_per_m) as f32, skin);
            }
        }
    }

    /// The springs (under the links) with their brackets, subdivisions, steel springs and bands.
    fn springs(&self, pen: &Pen, scene: &Scene, extensions: &[(World, World)], labels: &mut Labels) {
        let painter = &pen.painter;
        let c = &self.view.canvas;
        let s = |w: [f64; 2]| self.view.canvas.to_screen(pen.rect, w);
        let ink = pen.ink;
        let spring_color = SPRING;
        let select = SELECT;
        let small = pen.small.clone();
        // Springs (under the links) with their rigid brackets to the link axes; an attachment
        // whose foot lies beyond its link has the link's axis carried on to it.
        for (from, foot) in extensions {
            painter.line_segment([s(*from), s(*foot)], Stroke::new(2.0, ink.gamma_multiply(0.6)));
        }
        for (i, sp) in scene.springs.iter().enumerate() {
            let j = i + 1;
            let (a, b) = (s(sp.0), s(sp.1));
            painter.line_segment([s(sp.2), a], Stroke::new(2.0, ink.gamma_multiply(0.6)));
            painter.line_segment([s(sp.3), b], Stroke::new(2.0, ink.gamma_multiply(0.6)));
            let selected = self.view.selection.spring() == Some(j);
            let color = if self.unbalanced_spring(j) { BAD } else { spring_color };
            if selected || self.is_hot(Handle::Spring(j)) {
                painter.add(Shape::line(zigzag(a, b, 6.0), Stroke::new(6.0, select.gamma_multiply(0.6))));
            }
            if let Some(sub) = self.subdivisions.iter().find(|x| x.spring == j) {
                // A subdivided spring: the virtual spring dashed, its physical springs and rigid
                // parts (projected on the linkage's plane), flagged where they cut the limb or
                // leave their bands' range.
                painter.add(Shape::dashed_line(&[a, b], Stroke::new(1.5, color), 7.0, 4.0));
                for part in &sub.parts {
                    let pts: Vec<Pos2> = part.iter().map(|p| s([p[0], p[1]])).collect();
                    painter.add(Shape::line(pts, Stroke::new(4.0, ink.gamma_multiply(0.5))));
                }
                for leaf in &sub.leaves {
                    let (p, q) = (s([leaf.p[0], leaf.p[1]]), s([leaf.q[0], leaf.q[1]]));
                    let lc = leaf_flag(leaf).unwrap_or(color);
                    if leaf.selected {
                        painter.line_segment([p, q], Stroke::new(5.0, select.gamma_multiply(0.6)));
                    }
                    if crate::panels::leaf_cuts(leaf) {
                        // Its own style: dotted and thicker, so it reads apart from an unmet equation.
                        painter.add(Shape::dotted_line(&[p, q], lc, 5.0, 1.8));
                    } else {
                        painter.line_segment([p, q], Stroke::new(1.5, lc));
                    }
                    painter.circle_filled(p, 2.5, lc);
                    painter.circle_filled(q, 2.5, lc);
                }
                let cutting = sub.leaves.iter().filter(|l| crate::panels::leaf_cuts(l)).count();
                let out = sub.leaves.iter().filter(|l| l.out_of_range).count();
                let mid = a + (b - a) * 0.5;
                let (text, tc) = if cutting > 0 {
                    (format!("{} springs, {cutting} cut the limb", sub.leaves.len()), crate::panels::CUTS_LIMB)
                } else if out > 0 {
                    let what = if sub.steel { "out of their steel springs' range" } else { "out of band range" };
                    (format!("{} springs, {out} {what}", sub.leaves.len()), OUT_OF_RANGE)
                } else {
                    (format!("{} springs", sub.leaves.len()), color)
                };
                labels.place(painter, mid, Vec2::new(8.0, 8.0), Align2::LEFT_TOP, text, small.clone(), tc);
            } else if let Some(shape) = self.live.steel.shapes.iter().find(|x| x.spring == j) {
                // A steel spring behind its wire and pulley: the virtual spring dashed, the pulley
                // at A, the wire over it to B and the coil body from its anchor.
                let in_range = self.live.steel.checks.iter().find(|c| c.spring == j).is_some_and(|c| c.in_range());
                let sc = if in_range { STEEL } else { OUT_OF_RANGE };
                painter.add(Shape::dashed_line(&[a, b], Stroke::new(1.5, color), 7.0, 4.0));
                let r_px = (shape.pulley_radius_m * c.px_per_m) as f32;
                painter.circle_stroke(s(shape.pulley_centre_m), r_px.max(2.0), Stroke::new(2.0, sc));
                let wire: Vec<Pos2> = shape.wire_m.iter().map(|p| s(*p)).collect();
                painter.add(Shape::line(wire, Stroke::new(1.2, ink)));
                let (anchor, end) = (s(shape.anchor_m), s(shape.spring_end_m));
                painter.add(Shape::line(zigzag(anchor, end, 5.0), Stroke::new(2.5, sc)));
                painter.rect_filled(Rect::from_center_size(anchor, Vec2::splat(7.0)), 1.0, sc);
                let text = format!("steel {j}: {}", if in_range { "in range" } else { "out of range" });
                labels.place(painter, end, Vec2::new(8.0, 6.0), Align2::LEFT_TOP, text, small.clone(), sc);
            } else {
                painter.add(Shape::line(zigzag(a, b, 6.0), Stroke::new(2.0, color)));
            }
            let mid = a + (b - a) * 0.5;
            labels.place(
                painter,
                mid,
                Vec2::new(8.0, -8.0),
                Align2::LEFT_BOTTOM,
                format!("k{j}"),
                small.clone(),
                color,
            );
            // A spring made of bands that leave their zero-free-length range somewhere in the workspace.
            if let Some(c) = self.live.bands.checks.iter().find(|c| c.spring == j) {
                let band_color = if c.within_zfls_range { Color32::from_rgb(40, 160, 70) } else { OUT_OF_RANGE };
                painter.add(Shape::dashed_line(&[a, b], Stroke::new(3.0, band_color.gamma_multiply(0.7)), 6.0, 4.0));
                let text = if c.within_zfls_range {
                    format!("bands {j}: in range")
                } else {
                    format!("bands {j}: out of range")
                };
                labels.place(painter, mid, Vec2::new(8.0, 6.0), Align2::LEFT_TOP, text, small.clone(), band_color);
            }
        }
    }

    /// The links, their joints and ends, with their numbers.
    fn links(&self, pen: &Pen, scene: &Scene, labels: &mut Labels) {
        let painter = &pen.painter;
        let s = |w: [f64; 2]| self.view.canvas.to_screen(pen.rect, w);
        let ink = pen.ink;
        let link_color = pen.link_color;
        let select = SELECT;
        let font = pen.font.clone();
        let bg = pen.bg;
        // Links, joints and link ends.
        for (i, l) in scene.links.iter().enumerate() {
            let u = i + 2;
            let (p0, p1) = (s(l.0), s(l.1));
            let selected = self.view.selection == Selection::Link(u);
            if selected || self.is_hot(Handle::LinkBody(u)) {
                painter.line_segment([p0, p1], Stroke::new(14.0, select.gamma_multiply(0.5)));
            }
            if self.unbalanced_link(u) {
                painter.line_segment([p0, p1], Stroke::new(12.0, BAD.gamma_multiply(0.45)));
            }
            painter.line_segment([p0, p1], Stroke::new(8.0, link_color));
            let mid = p0 + (p1 - p0) * 0.5;
            let nrm = (p1 - p0).normalized().rot90();
            labels.place(painter, mid, nrm * 14.0, Align2::CENTER_CENTER, format!("{u}"), font.clone(), link_color);
            let end_hot = self.is_hot(Handle::LinkEnd(u));
            painter.circle(p1, if end_hot { 6.0 } else { 4.5 }, bg, Stroke::new(2.0, ink));
        }
        for j in &scene.links {
            painter.circle(s(j.0), 6.0, bg, Stroke::new(2.0, ink));
        }
    }

    /// The centres of mass: the quartered circle.
    fn coms(&self, pen: &Pen, scene: &Scene) {
        let painter = &pen.painter;
        let s = |w: [f64; 2]| self.view.canvas.to_screen(pen.rect, w);
        let dark = pen.dark;
        let ink = pen.ink;
        let select = SELECT;
        // Centres of mass: the quartered circle, with the mass.
        for (i, com) in scene.coms.iter().enumerate() {
            let u = i + 2;
            let p = s(*com);
            let r = if self.is_hot(Handle::Com(u)) { 9.0 } else { 7.0 };
            if self.view.selection == Selection::Com(u) {
                painter.circle_filled(p, r + 4.0, select.gamma_multiply(0.6));
            }
            // The quartered centre-of-mass symbol, paper and ink swapped in the dark theme.
            let paper = if dark { Color32::from_gray(30) } else { Color32::WHITE };
            painter.circle(p, r, paper, Stroke::new(1.5, ink));
            for q in [0.0f32, std::f32::consts::PI] {
                let pts: Vec<Pos2> = std::iter::once(p)
                    .chain((0..=8).map(|k| {
                        let a = q + std::f32::consts::FRAC_PI_2 * k as f32 / 8.0;
                        p + Vec2::new(a.cos(), -a.sin()) * r
                    }))
                    .collect();
                painter.add(Shape::convex_polygon(pts, ink, Stroke::NONE));
            }
        }
    }

    /// The selected point's locus: where it may be while balance holds.
    fn locus(&self, pen: &Pen, scene: &Scene, labels: &mut Labels) {
        let painter = &pen.painter;
        let rect = pen.rect;
        let s = |w: [f64; 2]| self.view.canvas.to_screen(pen.rect, w);
        let small = pen.small.clone();
        // The selected point's locus: where it may be while balance holds.
        if let Some((locus, link)) = self.locus {
            let Frame { origin: o, axis: e } = scene.frame(link);
            let world = |p: &[f64; 2]| s(add(o, add(scale(e, p[0]), scale([-e[1], e[0]], p[1]))));
            let color = LOCUS;
            match locus.kind {
                LocusKind::Point => {
                    if let Some(p) = locus.points.first() {
                        painter.circle_stroke(world(p), 12.0, Stroke::new(2.0, color));
                    }
                }
                LocusKind::Curve => {
                    let pts: Vec<Pos2> = locus.points.iter().map(world).collect();
                    painter.add(Shape::dashed_line(&pts, Stroke::new(2.5, color), 8.0, 5.0));
                }
                LocusKind::Region => {
                    let fill = color.gamma_multiply(0.25);
                    for p in &locus.points {
                        painter.circle_filled(world(p), 3.0, fill);
                    }
                    for p in locus.boundary.iter().flatten() {
                        painter.circle_filled(world(p), 2.0, color);
                    }
                }
            }
            if locus.kind == LocusKind::Curve {
                for w in locus.points.windows(2) {
                    labels.avoid(Obstacle::segment(world(&w[0]), world(&w[1]), 2.0));
                }
            }
            // Labelled in the middle of its part in view.
            let seen: Vec<Pos2> = locus.points.iter().map(world).filter(|p| rect.shrink(20.0).contains(*p)).collect();
            if let Some(p) = seen.get(seen.len() / 2) {
                let text = format!("locus of {}", locus.point);
                labels.place(painter, *p, Vec2::new(8.0, 8.0), Align2::LEFT_TOP, text, small.clone(), color);
            }
        }
    }

    /// The attachment points, over everything else.
    fn attachments(&self, pen: &Pen, scene: &Scene) {
        let painter = &pen.painter;
        let s = |w: [f64; 2]| self.view.canvas.to_screen(pen.rect, w);
        let ink = pen.ink;
        let spring_color = SPRING;
        let select = SELECT;
        // Attachment points with their labels.
        for (i, sp) in scene.springs.iter().enumerate() {
            let j = i + 1;
            for (end, w) in [(End::A, sp.0), (End::B, sp.1)] {
                let p = s(w);
                let h = Handle::Attachment(j, end);
                if self.view.selection == Selection::Attachment(j, end) {
                    painter.circle_filled(p, 9.0, select.gamma_multiply(0.7));
                }
                painter.circle(p, if self.is_hot(h) { 6.0 } else { 4.5 }, spring_color, Stroke::new(1.5, ink));
            }
        }
    }

    /// The gravity arrow (top right) and the scale bar (bottom left).
    fn gravity_and_scale(&self, pen: &Pen, m: &Marks) {
        let painter = &pen.painter;
        let ink = pen.ink;
        // Gravity arrow (top right) and scale bar (bottom left).
        let g1 = m.g0 + Vec2::new(0.0, 40.0);
        painter.arrow(m.g0, g1 - m.g0, Stroke::new(2.0, ink));
        let b1 = m.b0 + Vec2::new(m.bar_px, 0.0);
        painter.line_segment([m.b0, b1], Stroke::new(3.0, ink));
        painter.line_segment([m.b0 + Vec2::new(0.0, -5.0), m.b0 + Vec2::new(0.0, 5.0)], Stroke::new(1.5, ink));
        painter.line_segment([b1 + Vec2::new(0.0, -5.0), b1 + Vec2::new(0.0, 5.0)], Stroke::new(1.5, ink));
    }
}

/// How far from the first joint any point of the linkage can get, in any pose: the links'
/// lengths end to end, plus the farthest a centre of mass or an attachment sits from its link's
/// joint.
/// The box that holds the linkage in every pose Animate visits (each joint ±60° about its pose
/// when Animate began, `base_deg`): the joints, the tip, the centres of mass and the springs'
/// ends at the sweep's corners and midpoints, so the view stays as close as the sweep allows.
fn sweep_bounds(d: &poise_core::Design, base_deg: &[f64]) -> ([f64; 2], [f64; 2]) {
    let joints = d.linkage().links().saturating_sub(1);
    let steps: &[f64] = if joints <= 3 { &[-60.0, -30.0, 0.0, 30.0, 60.0] } else { &[-60.0, 0.0, 60.0] };
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut add = |p: [f64; 2]| {
        if p[0].is_finite() && p[1].is_finite() {
            lo = [lo[0].min(p[0]), lo[1].min(p[1])];
            hi = [hi[0].max(p[0]), hi[1].max(p[1])];
        }
    };
    add([0.0, 0.0]);
    let total = steps.len().pow(joints as u32);
    for mut k in 0..total {
        let angles: Vec<f64> = (0..joints)
            .map(|i| {
                let step = steps[k % steps.len()];
                k /= steps.len();
                (base_deg.get(i).copied().unwrap_or(0.0) + step).to_radians()
            })
            .collect();
        let g = d.geometry(&poise_core::linkage::pose::pose_from_joint_angles(&angles));
        g.joints.iter().chain(&g.centres).copied().chain([g.tip]).for_each(&mut add);
        g.springs.iter().for_each(|(a, b)| {
            add(*a);
            add(*b);
        });
    }
    if !(lo[0].is_finite() && hi[0].is_finite()) {
        return ([-0.5, -0.5], [0.5, 0.5]);
    }
    // A margin for the labels and the attachments' brackets.
    let m = 0.05 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(0.05);
    ([lo[0] - m, lo[1] - m], [hi[0] + m, hi[1] + m])
}

/// What every phase of the canvas draws with: the painter, the area and the theme's inks.
struct Pen {
    painter: egui::Painter,
    rect: Rect,
    dark: bool,
    bg: Color32,
    ink: Color32,
    faint: Color32,
    link_color: Color32,
    font: FontId,
    small: FontId,
}

impl Pen {
    fn new(ui: &egui::Ui, rect: Rect) -> Pen {
        let vis = ui.visuals();
        let dark = vis.dark_mode;
        Pen {
            painter: ui.painter_at(rect),
            rect,
            dark,
            bg: vis.extreme_bg_color,
            ink: if dark { Color32::from_gray(220) } else { Color32::from_gray(35) },
            faint: if dark { Color32::from_gray(55) } else { Color32::from_gray(225) },
            link_color: if dark { Color32::from_rgb(120, 160, 220) } else { Color32::from_rgb(45, 85, 150) },
            font: FontId::proportional(13.0),
            small: FontId::proportional(11.0),
        }
    }
}

/// Where the gravity arrow starts and the scale bar lies (their texts are placed first).
struct Marks {
    g0: Pos2,
    b0: Pos2,
    bar_px: f32,
}
