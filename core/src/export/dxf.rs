//! The drawing sheet as DXF R12 (AC1009) in millimetres, one layer per kind: LINKS, JOINTS,
//! CENTRES, SPRINGS (a subdivided one on VIRTUAL_SPRINGS), PHYSICAL_SPRINGS, STEEL_SPRINGS and WIRES
//! (a steel spring's body and anchor; its wire and pulley), ATTACHMENTS (a
//! circle around every attachment point), LIMBS, TEXT, and for the subdivisions' rigid parts
//! PARTS (closed outlines) and HOLES. The parts lie in a row under the drawing; [`part_to_dxf`]
//! puts one on a sheet of its own.
//!
//! R12 because laser-cutter and CNC software commonly read nothing newer, and the drawing needs
//! nothing newer (lines, circles, arcs, text, closed polylines with bulges). It is written here,
//! group by group, as the R12 reference defines it: no subclass markers (group 100) and no
//! handles, which R12 does not have and strict readers refuse (ezdxf's default reader; LibreCAD
//! then prints a 12 × 9 mm page); the header's extents and limits are the drawing's. Text
//! outside ASCII is written as `\U+XXXX`, which AutoCAD, ezdxf and LibreCAD decode. The tests
//! read every file back with three independent readers (the `dxf` crate, ezdxf, LibreCAD).

use std::fmt::Write;

use super::{Outline, Part, Sheet, bounds};
use crate::error::Result;

/// The layers, with their AutoCAD colour indices.
pub const LAYERS: [(&str, u8); 14] = [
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
    ("STEEL_SPRINGS", 4),
    ("WIRES", 3),
];

/// ISO 216 A sheets, smallest first (mm, portrait).
pub const ISO_SHEETS_MM: [(&str, f64, f64); 5] =
    [("A4", 210.0, 297.0), ("A3", 297.0, 420.0), ("A2", 420.0, 594.0), ("A1", 594.0, 841.0), ("A0", 841.0, 1189.0)];

/// The paper (width, height in mm) for a drawing of `size_mm` at 1:1: the smallest ISO A sheet,
/// portrait or landscape, that holds it with 10 mm all round; larger than A0, the drawing's own
/// size with that margin.
pub fn paper_mm(size_mm: [f64; 2]) -> (f64, f64) {
    let need = [size_mm[0].max(0.0) + 20.0, size_mm[1].max(0.0) + 20.0];
    for (_, a, b) in ISO_SHEETS_MM {
        for (w, h) in [(b, a), (a, b)] {
            if w >= need[0] && h >= need[1] {
                return (w, h);
            }
        }
    }
    (need[0], need[1])
}

/// A coordinate as DXF writes it: enough digits for 1e-9 mm, no `-0`.
fn num(v: f64) -> String {
    let v = if v == 0.0 || !v.is_finite() { 0.0 } else { v };
    let s = format!("{v:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".to_string() } else { s.to_string() }
}

/// A text value for R12: one line, ASCII, anything else as `\U+XXXX`.
fn r12_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\n' | '\r' | '\t' => out.push(' '),
            c if c.is_ascii_control() => {}
            c if c.is_ascii() => out.push(c),
            c if (c as u32) <= 0xFFFF => {
                let _ = write!(out, "\\U+{:04X}", c as u32);
            }
            // Beyond the basic plane R12 has no escape: a replacement mark.
            _ => out.push('?'),
        }
    }
    out
}

/// The entities being written and the drawing's extent.
struct Out {
    entities: String,
    lo: [f64; 2],
    hi: [f64; 2],
    /// Where the next part goes (its left edge) and the row's top.
    at: [f64; 2],
}

impl Out {
    fn new() -> Out {
        Out { entities: String::new(), lo: [f64::INFINITY; 2], hi: [f64::NEG_INFINITY; 2], at: [0.0, 0.0] }
    }

    fn extend(&mut self, c: [f64; 2], r: f64) {
        if c[0].is_finite() && c[1].is_finite() {
            self.lo = [self.lo[0].min(c[0] - r), self.lo[1].min(c[1] - r)];
            self.hi = [self.hi[0].max(c[0] + r), self.hi[1].max(c[1] + r)];
        }
    }

    /// Group code and value, each on its own line.
    fn group(&mut self, code: u16, value: &str) {
        let _ = write!(self.entities, "{code:>3}\n{value}\n");
    }

    fn point(&mut self, base: u16, a: [f64; 2]) {
        self.group(base, &num(a[0]));
        self.group(base + 10, &num(a[1]));
        self.group(base + 20, "0");
    }

    fn start(&mut self, kind: &str, layer: &str) {
        self.group(0, kind);
        self.group(8, layer);
    }

    fn line(&mut self, layer: &str, a: [f64; 2], b: [f64; 2]) {
        self.start("LINE", layer);
        self.point(10, a);
        self.point(11, b);
        self.extend(a, 0.0);
        self.extend(b, 0.0);
    }

    fn circle(&mut self, layer: &str, c: [f64; 2], r: f64) {
        self.start("CIRCLE", layer);
        self.point(10, c);
        self.group(40, &num(r));
        self.extend(c, r);
    }

    /// An arc around `c` from `from_deg` to `to_deg`, counter-clockwise.
    fn arc(&mut self, layer: &str, c: [f64; 2], r: f64, from_deg: f64, to_deg: f64) {
        self.start("ARC", layer);
        self.point(10, c);
        self.group(40, &num(r));
        self.group(50, &num(from_deg.rem_euclid(360.0)));
        self.group(51, &num(to_deg.rem_euclid(360.0)));
        self.extend(c, r);
    }

    fn text(&mut self, at: [f64; 2], s: &str, h: f64) {
        self.start("TEXT", "TEXT");
        self.point(10, at);
        self.group(40, &num(h));
        self.group(1, &r12_text(s));
        self.group(7, "STANDARD");
        // The text's extent, generously: 0.8 of the height per character (LibreCAD's default
        // font draws about 0.72).
        self.extend(at, 0.0);
        self.extend([at[0] + 0.8 * h * s.chars().count() as f64, at[1] + h], 0.0);
    }

    /// A closed polyline; `bulges[i]` bends the segment from vertex i to i + 1.
    fn closed(&mut self, layer: &str, pts: &[[f64; 2]], bulges: &[f64]) {
        self.start("POLYLINE", layer);
        self.group(66, "1");
        self.point(10, [0.0, 0.0]);
        self.group(70, "1");
        for (i, q) in pts.iter().enumerate() {
            self.start("VERTEX", layer);
            self.point(10, *q);
            let b = bulges.get(i).copied().unwrap_or(0.0);
            if b != 0.0 {
                self.group(42, &num(b));
            }
            // A bulge of ±1 is a half-circle: its extent reaches half the chord beyond it.
            let next = pts[(i + 1) % pts.len()];
            let r = if b != 0.0 { 0.5 * (next[0] - q[0]).hypot(next[1] - q[1]) } else { 0.0 };
            self.extend(*q, r);
        }
        self.start("SEQEND", layer);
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
        self.arc(layer, b, r, ang - 90.0, ang + 90.0);
        self.arc(layer, a, r, ang + 90.0, ang + 270.0);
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
        self.text(
            [o[0] + lo[0], o[1] + lo[1] - 10.5],
            &format!("{} × ⌀{} mm through", part.holes_mm.len(), crate::units::fixed(part.hole_diameter_mm, 1)),
            2.5,
        );
    }

    /// The whole file: header (version, units, extents and limits), the tables R12 readers
    /// expect (line type, layers, text style), the entities.
    fn finish(self) -> Result<String> {
        let (lo, hi) = if self.lo[0].is_finite() { (self.lo, self.hi) } else { ([0.0; 2], [0.0; 2]) };
        let mut h = Out::new();
        let g = |h: &mut Out, code: u16, v: &str| h.group(code, v);
        g(&mut h, 0, "SECTION");
        g(&mut h, 2, "HEADER");
        g(&mut h, 9, "$ACADVER");
        g(&mut h, 1, "AC1009");
        g(&mut h, 9, "$DWGCODEPAGE");
        g(&mut h, 3, "ANSI_1252");
        g(&mut h, 9, "$INSBASE");
        h.point(10, [0.0, 0.0]);
        g(&mut h, 9, "$EXTMIN");
        h.point(10, lo);
        g(&mut h, 9, "$EXTMAX");
        h.point(10, hi);
        g(&mut h, 9, "$LIMMIN");
        g(&mut h, 10, &num(lo[0]));
        g(&mut h, 20, &num(lo[1]));
        g(&mut h, 9, "$LIMMAX");
        g(&mut h, 10, &num(hi[0]));
        g(&mut h, 20, &num(hi[1]));
        // The paper: the smallest ISO sheet that holds the drawing at 1:1 with a 10 mm margin,
        // centred on it (what LibreCAD and other readers print on).
        let (w, hgt) = paper_mm([hi[0] - lo[0], hi[1] - lo[1]]);
        let c = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
        // The paper's corner is the drawing's point (c − paper/2): the insertion base puts the
        // drawing's origin that far in on the paper.
        g(&mut h, 9, "$PINSBASE");
        h.point(10, [0.5 * w - c[0], 0.5 * hgt - c[1]]);
        g(&mut h, 9, "$PLIMMIN");
        g(&mut h, 10, &num(c[0] - 0.5 * w));
        g(&mut h, 20, &num(c[1] - 0.5 * hgt));
        g(&mut h, 9, "$PLIMMAX");
        g(&mut h, 10, &num(c[0] + 0.5 * w));
        g(&mut h, 20, &num(c[1] + 0.5 * hgt));
        // Millimetres: metric measurement and drawing units.
        g(&mut h, 9, "$MEASUREMENT");
        g(&mut h, 70, "1");
        g(&mut h, 9, "$INSUNITS");
        g(&mut h, 70, "4");
        g(&mut h, 9, "$TEXTSTYLE");
        g(&mut h, 7, "STANDARD");
        g(&mut h, 9, "$CLAYER");
        g(&mut h, 8, "0");
        g(&mut h, 0, "ENDSEC");
        g(&mut h, 0, "SECTION");
        g(&mut h, 2, "TABLES");
        g(&mut h, 0, "TABLE");
        g(&mut h, 2, "LTYPE");
        g(&mut h, 70, "1");
        g(&mut h, 0, "LTYPE");
        g(&mut h, 2, "CONTINUOUS");
        g(&mut h, 70, "0");
        g(&mut h, 3, "Solid line");
        g(&mut h, 72, "65");
        g(&mut h, 73, "0");
        g(&mut h, 40, "0");
        g(&mut h, 0, "ENDTAB");
        g(&mut h, 0, "TABLE");
        g(&mut h, 2, "LAYER");
        g(&mut h, 70, &(LAYERS.len() + 1).to_string());
        for (name, colour) in std::iter::once(("0", 7u8)).chain(LAYERS) {
            g(&mut h, 0, "LAYER");
            g(&mut h, 2, name);
            g(&mut h, 70, "0");
            g(&mut h, 62, &colour.to_string());
            g(&mut h, 6, "CONTINUOUS");
        }
        g(&mut h, 0, "ENDTAB");
        g(&mut h, 0, "TABLE");
        g(&mut h, 2, "STYLE");
        g(&mut h, 70, "1");
        g(&mut h, 0, "STYLE");
        g(&mut h, 2, "STANDARD");
        g(&mut h, 70, "0");
        g(&mut h, 40, "0");
        g(&mut h, 41, "1");
        g(&mut h, 50, "0");
        g(&mut h, 71, "0");
        g(&mut h, 42, "2.5");
        g(&mut h, 3, "txt");
        g(&mut h, 4, "");
        g(&mut h, 0, "ENDTAB");
        g(&mut h, 0, "ENDSEC");
        g(&mut h, 0, "SECTION");
        g(&mut h, 2, "BLOCKS");
        g(&mut h, 0, "ENDSEC");
        g(&mut h, 0, "SECTION");
        g(&mut h, 2, "ENTITIES");
        let mut out = h.entities;
        out.push_str(&self.entities);
        out.push_str("  0\nENDSEC\n  0\nEOF\n");
        Ok(out)
    }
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
    for s in &sheet.steel {
        if s.pulley_radius_mm > 0.0 {
            o.circle("WIRES", s.pulley_centre_mm, s.pulley_radius_mm);
        }
        for w in s.wire_mm.windows(2) {
            o.line("WIRES", w[0], w[1]);
        }
        o.line("STEEL_SPRINGS", s.anchor_mm, s.spring_end_mm);
        o.circle("STEEL_SPRINGS", s.anchor_mm, 1.2);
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
    if let Some(w) = &sheet.warning {
        o.text([b[0], ty - 12.0], &format!("AS BUILT: {w}"), 3.0);
    }
    o.finish()
}

/// One part on a sheet of its own (its plane's coordinates, mm).
pub fn part_to_dxf(part: &Part, title: &str) -> Result<String> {
    let mut o = Out::new();
    o.part(part, [0.0, 0.0], &format!("{title}: {}", part_label(part)));
    let (lo, _) = part_extent(part);
    o.text(
        [lo[0], lo[1] - 15.0],
        &format!("{}; scale 1:1, millimetres; cut the outline, drill the holes", part.kind),
        2.5,
    );
    o.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn r12_text_is_one_ascii_line() {
        assert_eq!(r12_text("φ1 = 90°\nnext"), "\\U+03C61 = 90\\U+00B0 next");
        assert_eq!(r12_text("手臂"), "\\U+624B\\U+81C2");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(1.5), "1.5");
        assert_eq!(num(-1e-12), "0");
    }

    #[test]
    fn the_paper_is_the_smallest_iso_sheet_that_holds_the_drawing() {
        assert_eq!(paper_mm([100.0, 50.0]), (297.0, 210.0));
        assert_eq!(paper_mm([377.0, 417.0]), (420.0, 594.0));
        assert_eq!(paper_mm([626.0, 250.0]), (841.0, 594.0));
        assert_eq!(paper_mm([2000.0, 100.0]), (2020.0, 120.0));
    }
}
