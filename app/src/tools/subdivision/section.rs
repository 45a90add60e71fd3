//! Cross-section view: the plane normal to a subdivided spring's working line, with every
//! physical spring that crosses it as a dot of area proportional to its stiffness (as the
//! method's papers draw them), the virtual spring's dot dashed at the centre, and the limbs the
//! plane cuts.

use egui::{Align2, Color32, FontId, Pos2, Sense, Shape, Stroke, Vec2};

use super::SubdivisionTool;
use super::live::Section;
use crate::panels::{BAD, SELECT, SPRING};
use poise_core::units::{Unit, nice_step};

impl SubdivisionTool {
    /// The cross-section of the shown spring's physical springs.
    pub fn section_ui(&mut self, ui: &mut egui::Ui) {
        let section = self.live.scene(self.view.spring).map(|s| s.section(self.view.section_fraction));
        SectionPanel { section: section.as_ref(), fraction: &mut self.view.section_fraction }.ui(ui);
    }
}

#[derive(Debug)]
pub struct SectionPanel<'a> {
    pub section: Option<&'a Section>,
    /// Where along the working line (0 at P, 1 at Q); the slider changes it.
    pub fraction: &'a mut f64,
}

/// Radius (px) of the virtual spring's dot; a physical spring's dot has area ∝ its stiffness.
const VIRTUAL_DOT_PX: f32 = 16.0;

impl SectionPanel<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let l = ui.label("cross-section at");
            // The slider gives way in a narrow view, so that its value stays in sight (the row
            // wraps before it widens the column).
            ui.spacing_mut().slider_width = (ui.available_width() - 60.0).clamp(30.0, 100.0);
            // In percent, as the caption says it.
            let slider = egui::Slider::new(self.fraction, 0.0..=1.0)
                .custom_formatter(|v, _| Unit::Percent.show(v))
                .custom_parser(|t| t.trim().trim_end_matches('%').trim().parse::<f64>().ok().map(|v| v / 100.0));
            ui.add(slider)
                .labelled_by(l.id)
                .on_hover_text("Where along the working line the plane is taken: 0 at P, 1 at Q");
        });
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::hover());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Canvas, true, "Cross-section"));
        let painter = ui.painter_at(rect);
        let vis = ui.visuals();
        painter.rect_filled(rect, 0.0, vis.extreme_bg_color);
        let ink = vis.text_color();
        let small = FontId::proportional(11.0);
        let Some(sec) = self.section else {
            painter.text(rect.center(), Align2::CENTER_CENTER, "no subdivided spring", small, ink);
            return;
        };
        // The caption at the foot and the scale bar above it first: the drawing takes the room
        // left above them, so no dot, label or axis runs into the caption.
        let note = format!(
            "at {} of PQ: {} springs cross, Σk = {}\nvirtual k = {} (dashed); dot area proportional to k",
            Unit::Percent.show(sec.fraction),
            sec.dots.len(),
            Unit::Stiffness.show(sec.crossing_k),
            Unit::Stiffness.show(sec.virtual_k)
        );
        let caption = painter.layout(note, small.clone(), ink, (rect.width() - 12.0).max(40.0));
        let caption_top = rect.bottom() - 6.0 - caption.size().y;
        painter.galley(egui::pos2(rect.left() + 6.0, caption_top), caption, ink);
        let bar_y = caption_top - 8.0;
        let mut area = rect;
        area.max.y = (bar_y - 18.0).max(rect.top() + 20.0);
        // Scale: everything in view with a margin (room for a dot's label beside it).
        let extent = sec
            .dots
            .iter()
            .map(|d| d.u_m.abs().max(d.v_m.abs()))
            .chain(sec.limbs.iter().map(|l| l.u_m.abs().max(l.v_m.abs()) + l.major_m))
            .fold(0.02f64, f64::max);
        let half = 0.5 * area.width().min(area.height()) - 28.0;
        let px_per_m = (half.max(10.0) as f64) / extent;
        let c = area.center();
        let at = |u: f64, v: f64| c + Vec2::new((u * px_per_m) as f32, -(v * px_per_m) as f32);
        let faint = ink.gamma_multiply(0.3);
        painter.line_segment([Pos2::new(area.left(), c.y), Pos2::new(area.right(), c.y)], Stroke::new(1.0, faint));
        painter.line_segment([Pos2::new(c.x, area.top()), Pos2::new(c.x, area.bottom())], Stroke::new(1.0, faint));
        painter.text(
            Pos2::new(area.right() - 6.0, c.y - 4.0),
            Align2::RIGHT_BOTTOM,
            "in the plane",
            small.clone(),
            faint,
        );
        painter.text(
            Pos2::new(c.x + 4.0, area.top() + 4.0),
            Align2::LEFT_TOP,
            "out of the plane",
            small.clone(),
            faint,
        );
        for l in &sec.limbs {
            let [eu, ev] = l.major_dir;
            let outline: Vec<Pos2> = (0..64)
                .map(|i| {
                    let t = std::f64::consts::TAU * i as f64 / 64.0;
                    let (a, b) = (l.major_m * t.cos(), l.radius_m * t.sin());
                    at(l.u_m + a * eu - b * ev, l.v_m + a * ev + b * eu)
                })
                .collect();
            let below = outline.iter().map(|p| p.y).fold(f32::MIN, f32::max);
            painter.add(Shape::convex_polygon(
                outline,
                Color32::from_rgba_unmultiplied(230, 180, 150, 70),
                Stroke::new(1.5, ink.gamma_multiply(0.6)),
            ));
            let p = at(l.u_m, l.v_m);
            painter.text(
                Pos2::new(p.x, below + 2.0),
                Align2::CENTER_TOP,
                &l.name,
                small.clone(),
                ink.gamma_multiply(0.8),
            );
        }
        // The virtual spring: a dashed circle of the reference area at the centre.
        let k_ref = sec.virtual_k.abs().max(1e-300);
        let ring: Vec<Pos2> = (0..=48)
            .map(|i| {
                let a = std::f32::consts::TAU * i as f32 / 48.0;
                c + Vec2::new(a.cos(), a.sin()) * VIRTUAL_DOT_PX
            })
            .collect();
        painter.add(Shape::dashed_line(&ring, Stroke::new(1.5, ink.gamma_multiply(0.7)), 4.0, 3.0));
        let spring = SPRING;
        for d in &sec.dots {
            let p = at(d.u_m, d.v_m);
            let r = VIRTUAL_DOT_PX * ((d.k.abs() / k_ref).sqrt() as f32).clamp(0.05, 6.0);
            let color = if d.flagged { BAD } else { spring };
            if d.selected {
                painter.circle_filled(p, r + 4.0, SELECT.gamma_multiply(0.6));
            }
            painter.circle(p, r, color.gamma_multiply(0.85), Stroke::new(1.0, ink));
            painter.text(
                p + Vec2::new(r + 3.0, 0.0),
                Align2::LEFT_CENTER,
                Unit::Stiffness.show(d.k),
                small.clone(),
                ink,
            );
        }
        let bar_m = nice_step(60.0 / px_per_m);
        let px = (bar_m * px_per_m) as f32;
        let b0 = egui::pos2(rect.right() - 16.0 - px, bar_y);
        painter.line_segment([b0, b0 + Vec2::new(px, 0.0)], Stroke::new(2.0, ink));
        painter.text(
            b0 + Vec2::new(px / 2.0, -3.0),
            Align2::CENTER_BOTTOM,
            Unit::DrawingLength.show(bar_m),
            small,
            ink,
        );
    }
}
