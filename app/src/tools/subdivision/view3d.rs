//! 3D view: a subdivided spring's physical springs, rigid parts and virtual spring (dashed)
//! around the limb capsules at the current pose, seen through an orbit camera (drag to turn,
//! wheel to zoom, double-click to reset). With wgpu (the window and the headless renderer) the
//! scene is a shaded mesh drawn with a depth buffer ([`crate::gpu3d`]); without it, flat shapes
//! sorted back to front through egui's painter.

use egui::{Align2, Color32, FontId, Pos2, Sense, Shape, Stroke};

use super::live::{SceneLeaf, SubScene};
use super::{Orbit, SubdivisionTool};
use crate::gpu3d::{Camera, Mesh, View3dCallback, rgba};
use crate::panels::{SELECT, SPRING, capsule, leaf_flag};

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

/// The camera fitted to a subdivided spring's scene: on its springs (the limb may reach out of
/// view), its depth taking the limbs in.
fn camera(scene: &SubScene, orbit: &Orbit, rect: egui::Rect) -> Camera {
    let mut pts: Vec<[f64; 3]> = vec![scene.virtual_spring.0, scene.virtual_spring.1];
    for l in &scene.leaves {
        pts.push(l.p);
        pts.push(l.q);
    }
    let extra: Vec<([f64; 3], f64)> = scene.limbs.iter().flat_map(|l| [(l.a, l.radius_m), (l.b, l.radius_m)]).collect();
    Camera::fit(&pts, &extra, orbit, rect)
}

/// The colour of a physical spring: red where it cuts the limb, purple where it leaves its
/// bands' or steel spring's range, yellow when selected.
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
        self.camera.follow(ui, &response);
        let painter = ui.painter_at(rect);
        let vis = ui.visuals();
        painter.rect_filled(rect, 0.0, vis.extreme_bg_color);
        let ink = vis.text_color();
        let small = FontId::proportional(11.0);
        let Some(scene) = self.scene else {
            painter.text(rect.center(), Align2::CENTER_CENTER, "no subdivided spring", small, ink);
            return;
        };
        let cam = camera(scene, self.camera, rect);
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
        Orbit::decorate(&painter, &cam, rect, ink);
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
