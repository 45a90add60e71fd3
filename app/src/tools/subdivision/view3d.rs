//! 3D view: a subdivided spring's physical springs, rigid parts and virtual spring (dashed)
//! around the limb capsules at the current pose, seen through an orbit camera (drag to turn,
//! wheel to zoom, double-click to reset). With wgpu (the window and the headless renderer) the
//! scene is a shaded mesh drawn with a depth buffer ([`crate::gpu3d`]); without it, flat shapes
//! sorted back to front through egui's painter.

use egui::{Align2, Color32, FontId, Pos2, Sense, Shape, Stroke, Vec2};

use super::live::{SceneLeaf, SubScene};
use super::{Orbit, SubdivisionTool};
use crate::gpu3d::{Mesh, View3dCallback};
use crate::panels::{SELECT, SPRING, capsule, leaf_flag};
use nalgebra::Vector3;

impl SubdivisionTool {
    /// The shown spring's physical springs in 3D (`gpu`: the wgpu renderer is installed).
    pub fn view3d_ui(&mut self, ui: &mut egui::Ui, gpu: bool) {
        let scene = self.live.scene(self.view.spring);
        View3dPanel { scene, camera: &mut self.view.camera, gpu }.ui(ui);
    }
}

#[derive(Debug)]
pub struct View3dPanel<'a> {
    pub scene: Option<&'a SubScene>,
    pub camera: &'a mut Orbit,
    /// Draw through the wgpu mesh renderer (installed in this renderer).
    pub gpu: bool,
}

/// The orbit camera fitted to a scene in a rectangle: world y up, turned about it (yaw), then
/// tilted (pitch); orthographic.
struct Camera {
    centre: [f64; 3],
    px_per_m: f64,
    /// Half the depth range (m).
    depth_m: f64,
    yaw: (f64, f64),
    pitch: (f64, f64),
    rect: egui::Rect,
}

impl Camera {
    fn fit(scene: &SubScene, orbit: &Orbit, rect: egui::Rect) -> Camera {
        // Fit on the springs (the limb may reach out of view).
        let mut pts: Vec<[f64; 3]> = vec![scene.virtual_spring.0, scene.virtual_spring.1];
        for l in &scene.leaves {
            pts.push(l.p);
            pts.push(l.q);
        }
        let centre: [f64; 3] = (pts.iter().map(|p| Vector3::from(*p)).sum::<Vector3<f64>>() / pts.len() as f64).into();
        let dist = |p: &[f64; 3]| (Vector3::from(*p) - Vector3::from(centre)).norm();
        let size = pts.iter().map(dist).fold(0.05f64, f64::max);
        let reach =
            scene.limbs.iter().flat_map(|l| [dist(&l.a) + l.radius_m, dist(&l.b) + l.radius_m]).fold(size, f64::max);
        Camera {
            centre,
            px_per_m: orbit.zoom * 0.42 * rect.width().min(rect.height()) as f64 / size,
            depth_m: 1.2 * reach,
            yaw: (orbit.yaw_rad.cos(), orbit.yaw_rad.sin()),
            pitch: (orbit.pitch_rad.cos(), orbit.pitch_rad.sin()),
            rect,
        }
    }

    /// The view axes: rows taking world offsets to (right, up, towards the viewer).
    fn rows(&self) -> [[f64; 3]; 3] {
        let ((cy, sy), (cp, sp)) = (self.yaw, self.pitch);
        [[cy, 0.0, sy], [sp * sy, cp, -sp * cy], [-cp * sy, sp, cp * cy]]
    }

    /// Screen point and depth (larger is nearer).
    fn project(&self, p: [f64; 3]) -> (Pos2, f64) {
        let d = [p[0] - self.centre[0], p[1] - self.centre[1], p[2] - self.centre[2]];
        let r = self.rows();
        let v = |k: usize| r[k][0] * d[0] + r[k][1] * d[1] + r[k][2] * d[2];
        (self.rect.center() + Vec2::new((v(0) * self.px_per_m) as f32, -(v(1) * self.px_per_m) as f32), v(2))
    }

    /// World to clip (column-major) for the wgpu renderer: x and y as [`Camera::project`], depth
    /// 0 (near) to 1 (far).
    fn view_proj(&self) -> [[f32; 4]; 4] {
        let r = self.rows();
        let sx = self.px_per_m / (0.5 * self.rect.width() as f64);
        let sy = self.px_per_m / (0.5 * self.rect.height() as f64);
        let sz = -0.5 / self.depth_m;
        let rows = [
            [r[0][0] * sx, r[0][1] * sx, r[0][2] * sx],
            [r[1][0] * sy, r[1][1] * sy, r[1][2] * sy],
            [r[2][0] * sz, r[2][1] * sz, r[2][2] * sz],
        ];
        let t = |k: usize, off: f64| {
            off - (rows[k][0] * self.centre[0] + rows[k][1] * self.centre[1] + rows[k][2] * self.centre[2])
        };
        let c = |v: f64| v as f32;
        [
            [c(rows[0][0]), c(rows[1][0]), c(rows[2][0]), 0.0],
            [c(rows[0][1]), c(rows[1][1]), c(rows[2][1]), 0.0],
            [c(rows[0][2]), c(rows[1][2]), c(rows[2][2]), 0.0],
            [c(t(0, 0.0)), c(t(1, 0.0)), c(t(2, 0.5)), 1.0],
        ]
    }

    /// Direction towards the light (world): from over the viewer's right shoulder.
    fn light(&self) -> [f32; 3] {
        let r = self.rows();
        let v = [0.4, 0.6, 1.0];
        let w = |k: usize| (r[0][k] * v[0] + r[1][k] * v[1] + r[2][k] * v[2]) as f32;
        [w(0), w(1), w(2)]
    }
}

fn rgba(c: Color32) -> [f32; 4] {
    let [r, g, b, a] = c.to_srgba_unmultiplied();
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, a as f32 / 255.0]
}

/// The colour of a physical spring: red where it cuts the limb, purple where its bands leave
/// their range, yellow when selected.
fn leaf_color(l: &SceneLeaf) -> Color32 {
    leaf_flag(l).unwrap_or(if l.selected { SELECT } else { SPRING })
}

/// The scene as a mesh: springs as tubes (thicker for stiffer), rigid parts, the virtual spring
/// dashed, then the limb translucent.
pub fn scene_mesh(scene: &SubScene, ink: Color32) -> Mesh {
    let mut m = Mesh::default();
    let kmax = scene.leaves.iter().map(|l| l.k.abs()).fold(1e-300, f64::max);
    for l in &scene.leaves {
        let c = rgba(leaf_color(l));
        let r = 0.0012 + 0.0022 * (l.k.abs() / kmax).sqrt();
        m.tube(l.p, l.q, r, c, 10);
        m.sphere(l.p, r * 1.6, c, 6, 10);
        m.sphere(l.q, r * 1.6, c, 6, 10);
    }
    let grey = rgba(Color32::from_gray(120));
    for part in &scene.parts {
        for w in part.windows(2) {
            m.tube(w[0], w[1], 0.003, grey, 10);
        }
        if part.len() > 2
            && let (Some(a), Some(b)) = (part.last(), part.first())
        {
            m.tube(*a, *b, 0.003, grey, 10);
        }
    }
    m.dashed(scene.virtual_spring.0, scene.virtual_spring.1, 0.0012, rgba(ink.gamma_multiply(0.8)), 14);
    m.begin_translucent();
    for l in &scene.limbs {
        m.capsule(l.a, l.b, l.radius_m, [0.88, 0.69, 0.57, 0.45]);
    }
    m
}

/// What one flat item of the painter fallback is.
enum Item {
    Limb { a: Pos2, b: Pos2, radius_px: f32, name: String },
    Part(Vec<Pos2>),
    Leaf { a: Pos2, b: Pos2, color: Color32, width: f32 },
    Virtual { a: Pos2, b: Pos2 },
}

impl View3dPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "3D view"));
        if response.dragged() {
            let d = response.drag_delta();
            self.camera.yaw_rad += 0.01 * d.x as f64;
            self.camera.pitch_rad = (self.camera.pitch_rad + 0.01 * d.y as f64).clamp(-1.5, 1.5);
        }
        if response.double_clicked() {
            *self.camera = Orbit::default();
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.camera.zoom = (self.camera.zoom * (1.0 + 0.002 * scroll as f64)).clamp(0.05, 50.0);
            }
        }
        let painter = ui.painter_at(rect);
        let vis = ui.visuals();
        painter.rect_filled(rect, 0.0, vis.extreme_bg_color);
        let ink = vis.text_color();
        let small = FontId::proportional(11.0);
        let Some(scene) = self.scene else {
            painter.text(rect.center(), Align2::CENTER_CENTER, "no subdivided spring", small, ink);
            return;
        };
        let cam = Camera::fit(scene, self.camera, rect);
        if self.gpu {
            let ppp = ui.ctx().pixels_per_point();
            let callback = View3dCallback {
                mesh: std::sync::Arc::new(scene_mesh(scene, ink)),
                view_proj: cam.view_proj(),
                light: cam.light(),
                size_px: [(rect.width() * ppp).round() as u32, (rect.height() * ppp).round() as u32],
                background: rgba(vis.extreme_bg_color),
            };
            painter.add(eframe::egui_wgpu::Callback::new_paint_callback(rect, callback));
            for l in &scene.limbs {
                let (a, _) = cam.project(l.a);
                let (b, _) = cam.project(l.b);
                painter.text(a + (b - a) * 0.5, Align2::CENTER_CENTER, &l.name, small.clone(), ink.gamma_multiply(0.8));
            }
        } else {
            flat(&painter, scene, &cam, ink, &small);
        }
        // Axes: x (along the world), y (up), z (out of the linkage's plane).
        let o = rect.left_bottom() + Vec2::new(34.0, -30.0);
        for (axis, name, color) in [
            ([1.0, 0.0, 0.0], "x", Color32::from_rgb(200, 60, 60)),
            ([0.0, 1.0, 0.0], "y", Color32::from_rgb(60, 160, 60)),
            ([0.0, 0.0, 1.0], "z", Color32::from_rgb(60, 90, 210)),
        ] {
            let c = cam.centre;
            let (a, _) = cam.project(c);
            let (b, _) = cam.project((Vector3::from(c) + Vector3::from(axis)).into());
            let d = (b - a).normalized() * 20.0;
            painter.arrow(o, d, Stroke::new(1.5, color));
            painter.text(o + d * 1.2, Align2::CENTER_CENTER, name, small.clone(), color);
        }
        // Wrapped to the view's width: a narrow view keeps the whole hint.
        let hint = painter.layout(
            "drag to turn · wheel to zoom · double-click to reset".to_string(),
            small,
            ink.gamma_multiply(0.7),
            (rect.width() - 12.0).max(40.0),
        );
        painter.galley(rect.left_top() + Vec2::new(6.0, 4.0), hint, ink);
    }
}

/// The scene as flat shapes sorted back to front (where there is no wgpu).
fn flat(painter: &egui::Painter, scene: &SubScene, cam: &Camera, ink: Color32, small: &FontId) {
    let px_per_m = cam.px_per_m;
    let mut items: Vec<(f64, Item)> = Vec::new();
    for l in &scene.limbs {
        let (a, da) = cam.project(l.a);
        let (b, db) = cam.project(l.b);
        let item = Item::Limb { a, b, radius_px: (l.radius_m * px_per_m) as f32, name: l.name.clone() };
        items.push((0.5 * (da + db), item));
    }
    for part in &scene.parts {
        let proj: Vec<(Pos2, f64)> = part.iter().map(|p| cam.project(*p)).collect();
        let depth = proj.iter().map(|p| p.1).sum::<f64>() / proj.len().max(1) as f64;
        items.push((depth, Item::Part(proj.into_iter().map(|p| p.0).collect())));
    }
    let kmax = scene.leaves.iter().map(|l| l.k.abs()).fold(1e-300, f64::max);
    for l in &scene.leaves {
        let (a, da) = cam.project(l.p);
        let (b, db) = cam.project(l.q);
        let width = 1.0 + 2.5 * (l.k.abs() / kmax).sqrt() as f32;
        items.push((0.5 * (da + db), Item::Leaf { a, b, color: leaf_color(l), width }));
    }
    let (va, da) = cam.project(scene.virtual_spring.0);
    let (vb, db) = cam.project(scene.virtual_spring.1);
    items.push((0.5 * (da + db) + 1e-6, Item::Virtual { a: va, b: vb }));
    items.sort_by(|x, y| x.0.total_cmp(&y.0));
    let skin = Color32::from_rgba_unmultiplied(225, 175, 145, 110);
    for (_, item) in items {
        match item {
            Item::Limb { a, b, radius_px, name } => {
                capsule(painter, a, b, radius_px, skin);
                painter.line_segment([a, b], Stroke::new(1.0, ink.gamma_multiply(0.3)));
                let mid = a + (b - a) * 0.5;
                painter.text(mid, Align2::CENTER_CENTER, name, small.clone(), ink.gamma_multiply(0.7));
            }
            Item::Part(p) => {
                let stroke = Stroke::new(4.0, ink.gamma_multiply(0.55));
                if p.len() > 2 {
                    painter.add(Shape::closed_line(p, stroke));
                } else {
                    painter.add(Shape::line(p, stroke));
                }
            }
            Item::Leaf { a, b, color, width } => {
                painter.line_segment([a, b], Stroke::new(width, color));
                painter.circle_filled(a, 2.5, color);
                painter.circle_filled(b, 2.5, color);
            }
            Item::Virtual { a, b } => {
                painter.add(Shape::dashed_line(&[a, b], Stroke::new(1.5, ink.gamma_multiply(0.8)), 6.0, 4.0));
            }
        }
    }
}
