//! The drawing sheet as DXF (R12, which LibreCAD, FreeCAD and QCAD read) in millimetres, one
//! layer per kind: LINKS, JOINTS, CENTRES, SPRINGS (a subdivided one on VIRTUAL_SPRINGS),
//! PHYSICAL_SPRINGS, ATTACHMENTS (a circle around every attachment point), LIMBS, TEXT, and
//! for the subdivisions' rigid parts PARTS (closed outlines) and HOLES. The parts lie in a row
//! under the drawing; [`part_to_dxf`] puts one on a sheet of its own.
//!
//! Written with the `dxf` crate (ixmilia's reader and writer: typed entities, every version
//! from R10 on), which the tests also read the files back with.

use dxf::entities::{Arc, Circle, Entity, EntityType, Line, Polyline, Text, Vertex};
use dxf::enums::AcadVersion;
use dxf::tables::Layer;
use dxf::{Color, Drawing, Point};

use super::{Outline, Part, Sheet, bounds};
use crate::error::{CoreError, Result};

/// The layers, with their AutoCAD colour indices.
pub const LAYERS: [(&str, u8); 12] = [
    ("LINKS", 5),
    ("JOINTS", 5),
    ("CENTRES", 7),
    ("SPRINGS", 30),
    ("VIRTUAL_SPRINGS", 8),
    ("PHYSICAL_SPRINGS", 1),
    ("ATTACHMENTS", 30),
    ("LIMBS", 42),
    ("TEXT", 7),
    ("PARTS", 7),
    ("HOLES", 1),
    ("GROUND", 8),
];

struct Out {
    d: Drawing,
    /// Where the next part goes (its left edge) and the row's top.
    at: [f64; 2],
}

impl Out {
    fn new() -> Out {
        let mut d = Drawing::new();
        d.header.version = AcadVersion::R12;
        // Millimetres (INSUNITS 4).
        d.header.default_drawing_units = dxf::enums::Units::Millimeters;
        for (name, c) in LAYERS {
            d.add_layer(Layer { name: name.into(), color: Color::from_index(c), ..Default::default() });
        }
        Out { d, at: [0.0, 0.0] }
    }

    fn add(&mut self, layer: &str, e: EntityType) {
        let mut ent = Entity::new(e);
        ent.common.layer = layer.into();
        self.d.add_entity(ent);
    }

    fn line(&mut self, layer: &str, a: [f64; 2], b: [f64; 2]) {
        self.add(layer, EntityType::Line(Line::new(p(a), p(b))));
    }

    fn circle(&mut self, layer: &str, c: [f64; 2], r: f64) {
        self.add(layer, EntityType::Circle(Circle::new(p(c), r)));
    }

    fn text(&mut self, at: [f64; 2], s: &str, h: f64) {
        let t = Text {
            location: p(at),
            text_height: h,
            value: s.to_string(),
            text_style_name: "STANDARD".into(),
            ..Default::default()
        };
        self.add("TEXT", EntityType::Text(t));
    }

    /// A closed polyline; `bulges[i]` bends the segment from vertex i to i + 1.
    fn closed(&mut self, layer: &str, pts: &[[f64; 2]], bulges: &[f64]) {
        let mut pl = Polyline::default();
        pl.set_is_closed(true);
        for (i, q) in pts.iter().enumerate() {
            let mut v = Vertex::new(p(*q));
            v.bulge = bulges.get(i).copied().unwrap_or(0.0);
            pl.add_vertex(&mut self.d, v);
        }
        self.add(layer, EntityType::Polyline(pl));
    }

    /// A capsule: two lines and two arcs.
    fn capsule(&mut self, layer: &str, a: [f64; 2], b: [f64; 2], r: f64) {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l = (dx * dx + dy * dy).sqrt();
        if l < 1e-9 {
            self.circle(layer, a, r);
            return;
        }
        let (nx, ny) = (-dy / l * r, dx / l * r);
        self.line(layer, [a[0] + nx, a[1] + ny], [b[0] + nx, b[1] + ny]);
        self.line(layer, [a[0] - nx, a[1] - ny], [b[0] - nx, b[1] - ny]);
        let ang = dy.atan2(dx).to_degrees();
        // Around b from −90° to +90° of the axis; around a the other half.
        self.add(layer, EntityType::Arc(Arc::new(p(b), r, ang - 90.0, ang + 90.0)));
        self.add(layer, EntityType::Arc(Arc::new(p(a), r, ang + 90.0, ang + 270.0)));
    }

    /// A part's outline and holes, its plane's origin at `o`.
    fn part(&mut self, part: &Part, o: [f64; 2], label: &str) {
        let at = |q: [f64; 2]| [q[0] + o[0], q[1] + o[1]];
        match &part.outline {
            Outline::Ring { centre_mm, outer_mm, inner_mm } => {
                self.circle("PARTS", at(*centre_mm), *outer_mm);
                if *inner_mm > 0.0 {
                    self.circle("PARTS", at(*centre_mm), *inner_mm);
                }
            }
            Outline::Slot { a_mm, b_mm, radius_mm } => {
                let (a, b, r) = (at(*a_mm), at(*b_mm), *radius_mm);
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let l = (dx * dx + dy * dy).sqrt().max(1e-9);
                let (nx, ny) = (-dy / l * r, dx / l * r);
                // Left side forward, round b, right side back, round a (clockwise half-turns).
                let pts =
                    [[a[0] + nx, a[1] + ny], [b[0] + nx, b[1] + ny], [b[0] - nx, b[1] - ny], [a[0] - nx, a[1] - ny]];
                self.closed("PARTS", &pts, &[0.0, -1.0, 0.0, -1.0]);
            }
            Outline::Polygon { points_mm } => {
                let pts: Vec<[f64; 2]> = points_mm.iter().map(|q| at(*q)).collect();
                self.closed("PARTS", &pts, &[]);
            }
        }
        for h in &part.holes_mm {
            self.circle("HOLES", at(*h), part.hole_diameter_mm / 2.0);
        }
        let (lo, _) = part_extent(part);
        self.text([o[0] + lo[0], o[1] + lo[1] - 6.0], label, 3.0);
    }

    fn finish(self) -> Result<String> {
        let mut buf = Vec::new();
        self.d.save(&mut buf).map_err(|e| CoreError::Export(format!("DXF: {e}")))?;
        String::from_utf8(buf).map_err(|e| CoreError::Export(format!("DXF: {e}")))
    }
}

fn p(a: [f64; 2]) -> Point {
    Point::new(a[0] + 0.0, a[1] + 0.0, 0.0)
}

/// A part's extent in its plane (mm): lower-left and upper-right corners.
pub fn part_extent(part: &Part) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    let mut add = |q: [f64; 2], r: f64| {
        lo = [lo[0].min(q[0] - r), lo[1].min(q[1] - r)];
        hi = [hi[0].max(q[0] + r), hi[1].max(q[1] + r)];
    };
    for h in &part.holes_mm {
        add(*h, super::PART_MARGIN_MM);
    }
    match &part.outline {
        Outline::Ring { centre_mm, outer_mm, .. } => add(*centre_mm, *outer_mm),
        Outline::Slot { a_mm, b_mm, radius_mm } => {
            add(*a_mm, *radius_mm);
            add(*b_mm, *radius_mm);
        }
        Outline::Polygon { points_mm } => points_mm.iter().for_each(|q| add(*q, 0.0)),
    }
    if !lo[0].is_finite() {
        return ([0.0; 2], [0.0; 2]);
    }
    (lo, hi)
}

/// The part's name on its sheet.
pub fn part_label(part: &Part) -> String {
    format!("spring {}, {} ({}, {} holes)", part.spring, part.body, part.shape, part.holes_mm.len())
}

/// The sheet as a DXF document (a string).
pub fn to_dxf(sheet: &Sheet) -> Result<String> {
    let mut o = Out::new();
    for l in &sheet.links {
        o.line("LINKS", l.from_mm, l.to_mm);
    }
    o.line("GROUND", [-8.0, -3.0], [8.0, -3.0]);
    for j in &sheet.joints {
        o.circle("JOINTS", j.at_mm, 3.0);
        o.text([j.at_mm[0] + 3.5, j.at_mm[1] - 4.0], &j.label, 2.5);
    }
    for c in &sheet.centres {
        let (x, y) = (c.at_mm[0], c.at_mm[1]);
        o.circle("CENTRES", c.at_mm, 2.5);
        o.line("CENTRES", [x - 2.5, y], [x + 2.5, y]);
        o.line("CENTRES", [x, y - 2.5], [x, y + 2.5]);
        o.text([x + 3.5, y - 4.0], &c.label, 2.5);
    }
    for s in &sheet.springs {
        let layer = if s.subdivided { "VIRTUAL_SPRINGS" } else { "SPRINGS" };
        o.line(layer, [s.p.world_mm[0], s.p.world_mm[1]], [s.q.world_mm[0], s.q.world_mm[1]]);
    }
    for s in &sheet.physical {
        o.line("PHYSICAL_SPRINGS", [s.p.world_mm[0], s.p.world_mm[1]], [s.q.world_mm[0], s.q.world_mm[1]]);
    }
    for a in sheet.springs.iter().chain(&sheet.physical).flat_map(|s| [&s.p, &s.q]) {
        o.circle("ATTACHMENTS", [a.world_mm[0], a.world_mm[1]], 1.2);
    }
    for (w, l) in &super::point_labels(sheet) {
        o.text([w[0] + 2.0, w[1] + 1.5], l, 2.5);
    }
    for c in &sheet.limbs {
        o.capsule("LIMBS", c.from_mm, c.to_mm, c.radius_mm);
    }
    // The parts in a row under the drawing, 15 mm apart.
    let b = bounds(sheet);
    o.at = [b[0], b[1] - 30.0];
    for part in &sheet.parts {
        let (lo, hi) = part_extent(part);
        let origin = [o.at[0] - lo[0], o.at[1] - hi[1]];
        o.part(part, origin, &part_label(part));
        o.at[0] += hi[0] - lo[0] + 15.0;
    }
    let pose: Vec<String> = sheet.pose_deg.iter().map(|a| format!("{a:.1}")).collect();
    let ty = b[1]
        - 30.0
        - sheet
            .parts
            .iter()
            .map(|p| {
                let (lo, hi) = part_extent(p);
                hi[1] - lo[1]
            })
            .fold(0.0, f64::max)
        - 20.0;
    o.text([b[0], ty], &sheet.title, 4.0);
    o.text(
        [b[0], ty - 6.0],
        &format!("pose: joint angles {} deg; scale 1:1, mm; {}; Poise {}", pose.join(", "), sheet.date, sheet.version),
        3.0,
    );
    o.finish()
}

/// One part on a sheet of its own (its plane's coordinates, mm).
pub fn part_to_dxf(part: &Part, title: &str) -> Result<String> {
    let mut o = Out::new();
    o.part(part, [0.0, 0.0], &format!("{title}: {}", part_label(part)));
    o.finish()
}
