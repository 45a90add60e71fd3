//! 3D view: a subdivided spring's physical springs, rigid parts and virtual spring (dashed)
//! around the limb capsules at the current pose, seen through an orbit camera (drag to turn,
//! wheel to zoom, double-click to reset). Everything is sorted back to front and drawn by
//! egui's painter, which the wgpu renderer puts on screen.

use egui::{Align2, Color32, FontId, Pos2, Sense, Shape, Stroke, Vec2};

use crate::panels::BAD;
use crate::panels::subdivision::Orbit;
use crate::sublive::SubScene;

#[derive(Debug)]
pub struct View3dPanel<'a> {
    pub scene: Option<&'a SubScene>,
    pub camera: &'a mut Orbit,
}

/// What one item of the view is.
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
        // Fit on the springs (the limb may reach out of view).
        let mut pts: Vec<[f64; 3]> = vec![scene.virtual_spring.0, scene.virtual_spring.1];
        for l in &scene.leaves {
            pts.push(l.p);
            pts.push(l.q);
        }
        let n = pts.len() as f64;
        let centre = pts.iter().fold([0.0; 3], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n, a[2] + p[2] / n]);
        let size = pts
            .iter()
            .map(|p| ((p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2) + (p[2] - centre[2]).powi(2)).sqrt())
            .fold(0.05f64, f64::max);
        let px_per_m = self.camera.zoom * 0.42 * rect.width().min(rect.height()) as f64 / size;
        let (cy, sy) = (self.camera.yaw_rad.cos(), self.camera.yaw_rad.sin());
        let (cp, sp) = (self.camera.pitch_rad.cos(), self.camera.pitch_rad.sin());
        // World y is up; the camera turns about it (yaw), then tilts (pitch). Returns the screen
        // point and the depth (larger is nearer).
        let project = |p: [f64; 3]| -> (Pos2, f64) {
            let (x, y, z) = (p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]);
            let (x1, z1) = (cy * x + sy * z, -sy * x + cy * z);
            let (y2, z2) = (cp * y - sp * z1, sp * y + cp * z1);
            (rect.center() + Vec2::new((x1 * px_per_m) as f32, -(y2 * px_per_m) as f32), z2)
        };
        let mut items: Vec<(f64, Item)> = Vec::new();
        for l in &scene.limbs {
            let (a, da) = project(l.a);
            let (b, db) = project(l.b);
            let item = Item::Limb { a, b, radius_px: (l.radius_m * px_per_m) as f32, name: l.name.clone() };
            items.push((0.5 * (da + db), item));
        }
        for part in &scene.parts {
            let proj: Vec<(Pos2, f64)> = part.iter().map(|p| project(*p)).collect();
            let depth = proj.iter().map(|p| p.1).sum::<f64>() / proj.len().max(1) as f64;
            items.push((depth, Item::Part(proj.into_iter().map(|p| p.0).collect())));
        }
        let spring = Color32::from_rgb(230, 140, 30);
        let kmax = scene.leaves.iter().map(|l| l.k.abs()).fold(1e-300, f64::max);
        for l in &scene.leaves {
            let (a, da) = project(l.p);
            let (b, db) = project(l.q);
            let color = if l.clearance_now_m.is_some_and(|c| c < 0.0) || l.cuts_in_workspace {
                BAD
            } else if l.out_of_band_range {
                Color32::from_rgb(150, 60, 200)
            } else if l.selected {
                Color32::from_rgb(250, 200, 0)
            } else {
                spring
            };
            let width = 1.0 + 2.5 * (l.k.abs() / kmax).sqrt() as f32;
            items.push((0.5 * (da + db), Item::Leaf { a, b, color, width }));
        }
        let (va, da) = project(scene.virtual_spring.0);
        let (vb, db) = project(scene.virtual_spring.1);
        items.push((0.5 * (da + db) + 1e-6, Item::Virtual { a: va, b: vb }));
        items.sort_by(|x, y| x.0.total_cmp(&y.0));
        let skin = Color32::from_rgba_unmultiplied(225, 175, 145, 110);
        for (_, item) in items {
            match item {
                Item::Limb { a, b, radius_px, name } => {
                    painter.line_segment([a, b], Stroke::new(2.0 * radius_px, skin));
                    painter.circle_filled(a, radius_px, skin);
                    painter.circle_filled(b, radius_px, skin);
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
        // Axes: x (along the world), y (up), z (out of the linkage's plane).
        let o = rect.left_bottom() + Vec2::new(34.0, -30.0);
        for (axis, name, color) in [
            ([1.0, 0.0, 0.0], "x", Color32::from_rgb(200, 60, 60)),
            ([0.0, 1.0, 0.0], "y", Color32::from_rgb(60, 160, 60)),
            ([0.0, 0.0, 1.0], "z", Color32::from_rgb(60, 90, 210)),
        ] {
            let (a, _) = project(centre);
            let (b, _) = project([centre[0] + axis[0], centre[1] + axis[1], centre[2] + axis[2]]);
            let d = (b - a).normalized() * 20.0;
            painter.arrow(o, d, Stroke::new(1.5, color));
            painter.text(o + d * 1.2, Align2::CENTER_CENTER, name, small.clone(), color);
        }
        painter.text(
            rect.left_top() + Vec2::new(6.0, 4.0),
            Align2::LEFT_TOP,
            "drag to turn · wheel to zoom · double-click to reset",
            small,
            ink.gamma_multiply(0.7),
        );
    }
}
