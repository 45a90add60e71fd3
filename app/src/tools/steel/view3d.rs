//! 3D view of the steel springs at the current pose: each coil as a helix of its wire from its
//! anchor to its moving end, the pulley at A as a disc, the wire over it to B, the virtual spring
//! dashed, and the linkage's links and joints (in the linkage's plane, z = 0), through the same
//! orbit camera as the Subdivision tab's 3D view (wgpu where installed, flat shapes otherwise).

use egui::{Align2, Color32, FontId, Sense, Shape, Stroke};

use crate::document::Document;
use crate::gpu3d::{Camera, Mesh, Orbit, View3dCallback, rgba};
use crate::live::LiveAnalysis;
use crate::panels::{OUT_OF_RANGE, STEEL};

/// Most coils drawn per spring (a long spring of many fine coils is drawn with fewer, coarser
/// ones: the helix's look, not its count).
const MAX_LOOPS: usize = 60;
const SEGMENTS_PER_LOOP: usize = 10;

/// One polyline of the scene with its colour and tube radius (m).
#[derive(Debug, Clone)]
struct Line {
    points: Vec<[f64; 3]>,
    color: Color32,
    radius_m: f64,
    dashed: bool,
}

/// The scene: polylines (links, wires, coils, the virtual springs), discs (pulleys: centre,
/// radius) and balls (joints, anchors).
#[derive(Debug, Clone, Default)]
struct Scene {
    lines: Vec<Line>,
    discs: Vec<([f64; 3], f64, Color32)>,
    balls: Vec<([f64; 3], f64, Color32)>,
}

fn p3(p: [f64; 2]) -> [f64; 3] {
    [p[0], p[1], 0.0]
}

impl Scene {
    fn of(doc: &Document, live: &LiveAnalysis, ink: Color32) -> Scene {
        let mut s = Scene::default();
        let g = &live.geometry;
        let link = ink.gamma_multiply(0.55);
        let mut chain: Vec<[f64; 3]> = g.joints.iter().map(|j| p3(*j)).collect();
        chain.push(p3(g.tip));
        s.lines.push(Line { points: chain, color: link, radius_m: 0.005, dashed: false });
        for j in &g.joints {
            s.balls.push((p3(*j), 0.008, link));
        }
        for shape in &live.steel.shapes {
            let Some(coil) = doc.spring_coil(shape.spring) else { continue };
            let in_range = live.steel.checks.iter().find(|c| c.spring == shape.spring).is_some_and(|c| c.in_range());
            let color = if in_range { STEEL } else { OUT_OF_RANGE };
            if let Some((a, b)) = g.springs.get(shape.spring - 1) {
                s.lines.push(Line {
                    points: vec![p3(*a), p3(*b)],
                    color: ink.gamma_multiply(0.4),
                    radius_m: 0.0008,
                    dashed: true,
                });
            }
            s.discs.push((p3(shape.pulley_centre_m), shape.pulley_radius_m.max(0.003), color));
            s.lines.push(Line {
                points: shape.wire_m.iter().map(|p| p3(*p)).collect(),
                color: ink,
                radius_m: 0.0006,
                dashed: false,
            });
            s.balls.push((p3(shape.anchor_m), 0.004, color));
            s.lines.push(Line { points: helix(shape, coil), color, radius_m: wire_radius(coil), dashed: false });
        }
        s
    }

    /// Every line at least `min_m` thick in radius, so that a fine wire stays in sight.
    fn thicken(&mut self, min_m: f64) {
        for l in &mut self.lines {
            l.radius_m = l.radius_m.max(min_m);
        }
    }

    fn points(&self) -> Vec<[f64; 3]> {
        self.lines.iter().flat_map(|l| l.points.iter().copied()).chain(self.discs.iter().map(|d| d.0)).collect()
    }

    fn mesh(&self) -> Mesh {
        let mut m = Mesh::default();
        for l in &self.lines {
            for w in l.points.windows(2) {
                if l.dashed {
                    m.dashed(w[0], w[1], l.radius_m, rgba(l.color), 12);
                } else {
                    m.tube(w[0], w[1], l.radius_m, rgba(l.color), 8);
                }
            }
        }
        for (c, r, color) in &self.discs {
            // A disc 6 mm thick across the linkage's plane.
            m.tube([c[0], c[1], -0.003], [c[0], c[1], 0.003], *r, rgba(*color), 32);
        }
        for (c, r, color) in &self.balls {
            m.sphere(*c, *r, rgba(*color), 8, 12);
        }
        m
    }

    /// Flat shapes, farther first (where there is no wgpu).
    fn flat(&self, painter: &egui::Painter, cam: &Camera) {
        let px = cam.px_per_m;
        let mut items: Vec<(f64, Shape)> = Vec::new();
        for l in &self.lines {
            for w in l.points.windows(2) {
                let ((a, da), (b, db)) = (cam.project(w[0]), cam.project(w[1]));
                let stroke = Stroke::new(((2.0 * l.radius_m * px) as f32).max(1.0), l.color);
                items.push((0.5 * (da + db), Shape::line_segment([a, b], stroke)));
            }
        }
        for (c, r, color) in &self.discs {
            let (p, d) = cam.project(*c);
            items.push((d, Shape::circle_stroke(p, ((r * px) as f32).max(2.0), Stroke::new(2.0, *color))));
        }
        for (c, r, color) in &self.balls {
            let (p, d) = cam.project(*c);
            items.push((d, Shape::circle_filled(p, ((r * px) as f32).max(2.0), *color)));
        }
        items.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (_, s) in items {
            painter.add(s);
        }
    }
}

/// The coil's wire radius as drawn (its own where known).
fn wire_radius(c: &poise_core::coil::fit::SpringCoil) -> f64 {
    (0.5 * c.coil.wire_d_m.unwrap_or(0.0016)).max(0.0005)
}

/// The coil's helix from its anchor to its moving end: its mean diameter (its own where known),
/// its coils up to [`MAX_LOOPS`].
fn helix(shape: &poise_core::coil::fit::SteelShape, c: &poise_core::coil::fit::SpringCoil) -> Vec<[f64; 3]> {
    let (a, b) = (shape.anchor_m, shape.spring_end_m);
    let d = [b[0] - a[0], b[1] - a[1]];
    let len = d[0].hypot(d[1]);
    if len.is_nan() || len <= 0.0 {
        return vec![p3(a), p3(b)];
    }
    let e = [d[0] / len, d[1] / len];
    let n = [-e[1], e[0]];
    let radius = 0.5 * c.coil.mean_d_m.unwrap_or(0.016);
    let loops = (c.coil.active_coils.unwrap_or(20.0).round() as usize).clamp(1, MAX_LOOPS);
    let steps = loops * SEGMENTS_PER_LOOP;
    (0..=steps)
        .map(|i| {
            let t = i as f64 / steps as f64;
            let phi = std::f64::consts::TAU * loops as f64 * t;
            let (cs, sn) = (radius * phi.cos(), radius * phi.sin());
            [a[0] + t * d[0] + cs * n[0], a[1] + t * d[1] + cs * n[1], sn]
        })
        .collect()
}

#[derive(Debug)]
pub struct Steel3dPanel<'a> {
    pub doc: &'a Document,
    pub live: &'a LiveAnalysis,
    pub camera: &'a mut Orbit,
    /// Draw through the wgpu mesh renderer (installed in this renderer).
    pub gpu: bool,
}

impl Steel3dPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "Steel springs in 3D"));
        self.camera.follow(ui, &response);
        let painter = ui.painter_at(rect);
        let vis = ui.visuals();
        painter.rect_filled(rect, 0.0, vis.extreme_bg_color);
        let ink = vis.text_color();
        if self.live.steel.shapes.is_empty() {
            let text = "no steel spring laid out at this pose";
            painter.text(rect.center(), Align2::CENTER_CENTER, text, FontId::proportional(11.0), ink);
            return;
        }
        let mut scene = Scene::of(self.doc, self.live, ink);
        let cam = Camera::fit(&scene.points(), &[], self.camera, rect);
        // Half a pixel at least: the wire and the coil stay in sight at any zoom.
        scene.thicken(0.6 / cam.px_per_m.max(1e-9));
        if self.gpu {
            let ppp = ui.ctx().pixels_per_point();
            let callback = View3dCallback {
                mesh: std::sync::Arc::new(scene.mesh()),
                view_proj: cam.view_proj(),
                light: cam.light(),
                size_px: [(rect.width() * ppp).round() as u32, (rect.height() * ppp).round() as u32],
                background: rgba(vis.extreme_bg_color),
            };
            painter.add(eframe::egui_wgpu::Callback::new_paint_callback(rect, callback));
        } else {
            scene.flat(&painter, &cam);
        }
        for shape in &self.live.steel.shapes {
            let (p, _) = cam.project(p3(shape.spring_end_m));
            let label = format!("steel {}", shape.spring);
            painter.text(p + egui::vec2(6.0, 0.0), Align2::LEFT_CENTER, label, FontId::proportional(11.0), ink);
        }
        Orbit::decorate(&painter, &cam, rect, ink);
    }
}
