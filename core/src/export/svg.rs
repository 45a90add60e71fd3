//! The drawing sheet as SVG at 1:1: the `viewBox` in millimetres and `width`/`height` in `mm`, so
//! that a printer or a drawing tool keeps the scale. World y points up; SVG's points down, so
//! every y is written negated. One `<g id="…">` per layer (links, joints, centres, springs,
//! physical-springs, attachments, limbs, labels, scale-bar, table, title-block) so a drawing
//! tool can hide them. Every attachment is a circle with `data-label`, its centre the point.
//!
//! Written with the `svg` crate (a small, well-kept writer: elements, attributes and escaping).

use svg::Document;
use svg::node::element::{Circle, Group, Line, Path, Rectangle, Text, Title};

use super::{Attachment, Sheet, bounds};

/// Millimetres with 4 decimals (0.1 µm): enough for any reading back to 0.01 mm.
pub(crate) fn n(x: f64) -> String {
    let s = format!("{:.4}", x + 0.0);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";
const TEXT_MM: f64 = 3.0;

fn line(a: [f64; 2], b: [f64; 2]) -> Line {
    Line::new().set("x1", n(a[0])).set("y1", n(-a[1])).set("x2", n(b[0])).set("y2", n(-b[1]))
}

fn text(at: [f64; 2], s: &str, size: f64) -> Text {
    Text::new(s).set("x", n(at[0])).set("y", n(at[1])).set("font-size", n(size)).set("font-family", FONT)
}

/// A capsule's outline (world mm) as an SVG path (y negated).
fn capsule_path(a: [f64; 2], b: [f64; 2], r: f64) -> String {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l = (dx * dx + dy * dy).sqrt();
    if l < 1e-9 {
        return format!(
            "M {} {} a {r} {r} 0 1 0 {} 0 a {r} {r} 0 1 0 {} 0 Z",
            n(a[0] - r),
            n(-a[1]),
            n(2.0 * r),
            n(-2.0 * r),
            r = n(r)
        );
    }
    let (nx, ny) = (-dy / l * r, dx / l * r);
    let p = |x: f64, y: f64| format!("{} {}", n(x), n(-y));
    format!(
        "M {} L {} A {r} {r} 0 0 1 {} L {} A {r} {r} 0 0 1 {} Z",
        p(a[0] + nx, a[1] + ny),
        p(b[0] + nx, b[1] + ny),
        p(b[0] - nx, b[1] - ny),
        p(a[0] - nx, a[1] - ny),
        p(a[0] + nx, a[1] + ny),
        r = n(r)
    )
}

fn attachment(a: &Attachment) -> Circle {
    Circle::new()
        .set("class", "attachment")
        .set("data-label", a.label.clone())
        .set("data-body", a.body.clone())
        .set("cx", n(a.world_mm[0]))
        .set("cy", n(-a.world_mm[1]))
        .set("r", "1.2")
        // The hover text at the drawing's precision (0.1 mm), as its coordinate table.
        .add(Title::new(format!(
            "{} on {}: ({}, {}) mm",
            a.label,
            a.body,
            crate::units::Unit::DrawingLength.number(a.local_mm[0] * 1e-3),
            crate::units::Unit::DrawingLength.number(a.local_mm[1] * 1e-3)
        )))
}

/// The paper and the scale a drawing is laid out on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    /// `ISO A4` or `ISO A3`, landscape.
    pub paper: &'static str,
    pub width_mm: f64,
    pub height_mm: f64,
    /// The scale's denominator: 1 for 1:1, 5 for 1:5.
    pub scale: f64,
    /// Where the model's origin lands on the paper (paper mm, y down).
    pub origin_mm: [f64; 2],
    /// The attachment table's rows' height (paper mm).
    pub row_mm: f64,
}

const SHEETS: [(&str, f64, f64); 2] = [("ISO A4", 297.0, 210.0), ("ISO A3", 420.0, 297.0)];
/// Preferred scales (ISO 5455): 1:1, 1:2, 1:5, 1:10, …
const SCALES: [f64; 8] = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0];
/// The frame's margins (ISO 5457: 20 mm on the left for filing, 10 mm elsewhere).
const FRAME: [f64; 4] = [20.0, 10.0, 10.0, 10.0];
/// Room for dimensions around the drawing (paper mm).
const DIM_ROOM: f64 = 16.0;
const TABLE_W: f64 = 132.0;
const TITLE_W: f64 = 120.0;
const TITLE_H: f64 = 30.0;
const TABLE_COLS: [f64; 7] = [0.0, 16.0, 44.0, 62.0, 80.0, 98.0, 116.0];

/// The smallest standard sheet (A4, else A3, landscape) and largest standard scale that hold the
/// drawing with its dimensions above the table and the title block.
pub fn layout(sheet: &Sheet) -> Layout {
    let b = bounds(sheet);
    let rows = sheet.springs.len() * 2 + sheet.physical.len() * 2;
    let (mw, mh) = (b[2] - b[0], b[3] - b[1]);
    let pick = |(paper, w, h): (&'static str, f64, f64), k: f64, row_mm: f64| -> Option<Layout> {
        let band = (row_mm * (rows as f64 + 1.0) + 2.0).max(TITLE_H);
        let area =
            [FRAME[0] + DIM_ROOM, FRAME[1] + DIM_ROOM, w - FRAME[2] - DIM_ROOM, h - FRAME[3] - band - 4.0 - DIM_ROOM];
        let fits = mw / k <= area[2] - area[0]
            && mh / k <= area[3] - area[1]
            && TABLE_W + TITLE_W + 6.0 <= w - FRAME[0] - FRAME[2];
        // Centred in the drawing area (model y up, paper y down).
        let centre = [(area[0] + area[2]) / 2.0, (area[1] + area[3]) / 2.0];
        let origin = [centre[0] - (b[0] + b[2]) / 2.0 / k, centre[1] + (b[1] + b[3]) / 2.0 / k];
        fits.then_some(Layout { paper, width_mm: w, height_mm: h, scale: k, origin_mm: origin, row_mm })
    };
    for k in SCALES {
        for sheet_size in SHEETS {
            if let Some(l) = pick(sheet_size, k, 3.6) {
                return l;
            }
        }
    }
    // A very tall table: A3 at the largest scale, rows as tight as they can be read.
    let (paper, w, h) = SHEETS[1];
    let row = ((h - FRAME[1] - FRAME[3] - 60.0) / (rows as f64 + 1.0)).clamp(2.0, 3.6);
    pick(SHEETS[1], SCALES[SCALES.len() - 1], row).unwrap_or(Layout {
        paper,
        width_mm: w,
        height_mm: h,
        scale: SCALES[SCALES.len() - 1],
        origin_mm: [w / 2.0, h / 2.0],
        row_mm: row,
    })
}

/// Labels placed clear of each other, of the drawn segments and of the joint circles (in the
/// drawing's coordinates: model mm, y down).
struct Placer {
    boxes: Vec<[f64; 4]>,
    segments: Vec<([f64; 2], [f64; 2], f64)>,
}

impl Placer {
    fn avoid_segment(&mut self, a: [f64; 2], b: [f64; 2], half_width: f64) {
        self.segments.push(([a[0], -a[1]], [b[0], -b[1]], half_width));
    }

    fn cost(&self, r: [f64; 4]) -> f64 {
        let overlap: f64 = self
            .boxes
            .iter()
            .map(|o| ((r[2].min(o[2]) - r[0].max(o[0])).max(0.0)) * ((r[3].min(o[3]) - r[1].max(o[1])).max(0.0)))
            .sum();
        let hits = self
            .segments
            .iter()
            .filter(|(a, b, w)| {
                let g = [r[0] - w, r[1] - w, r[2] + w, r[3] + w];
                (0..=20).any(|i| {
                    let t = i as f64 / 20.0;
                    let p = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
                    p[0] >= g[0] && p[0] <= g[2] && p[1] >= g[1] && p[1] <= g[3]
                })
            })
            .count();
        overlap + 1e3 * hits as f64
    }

    /// The text's baseline start near `anchor` (model mm, y up) for text `size` high (model
    /// units), the first clear of the candidates, else the least covered.
    fn place(&mut self, anchor: [f64; 2], s: &str, size: f64) -> [f64; 2] {
        let w = 0.6 * size * s.chars().count() as f64;
        let (ax, ay) = (anchor[0], -anchor[1]);
        let mut best: Option<(f64, [f64; 4])> = None;
        'search: for reach in [1.0, 2.2, 3.6, 5.5] {
            let d = size * reach;
            for (dx, dy) in
                [(1.0, -1.0), (1.0, 1.0), (-1.0, -1.0), (-1.0, 1.0), (0.0, -1.4), (0.0, 1.4), (1.4, 0.0), (-1.4, 0.0)]
            {
                let x0 = if dx > 0.0 {
                    ax + d * dx
                } else if dx < 0.0 {
                    ax + d * dx - w
                } else {
                    ax - w / 2.0
                };
                let y1 = if dy > 0.0 {
                    ay + d * dy + size
                } else if dy < 0.0 {
                    ay + d * dy
                } else {
                    ay + size / 2.0
                };
                let r = [x0, y1 - size, x0 + w, y1];
                let c = self.cost(r);
                if best.is_none_or(|(b, _)| c < b) {
                    best = Some((c, r));
                }
                if c == 0.0 {
                    break 'search;
                }
            }
        }
        let r = best.map_or([ax, ay - size, ax + w, ay], |(_, r)| r);
        self.boxes.push(r);
        [r[0], r[3] - 0.15 * size]
    }
}

/// A dimension between `a` and `b` (model mm, y up), its line `offset` to the left of a→b,
/// with extension lines, arrowheads and its text; `k` the scale's denominator.
fn dimension(g: Group, placer: &mut Placer, a: [f64; 2], b: [f64; 2], offset: f64, label: &str, k: f64) -> Group {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = (dx * dx + dy * dy).sqrt();
    if len < 0.5 {
        return g;
    }
    let (t, nrm) = ([dx / len, dy / len], [-dy / len, dx / len]);
    let at = |p: [f64; 2], o: f64| [p[0] + nrm[0] * o, p[1] + nrm[1] * o];
    let (pa, pb) = (at(a, offset), at(b, offset));
    let gap = offset.signum() * 1.0 * k;
    let mut g = g
        .add(line(at(a, gap), at(a, offset + offset.signum() * 1.5 * k)))
        .add(line(at(b, gap), at(b, offset + offset.signum() * 1.5 * k)))
        .add(line(pa, pb));
    let head = |tip: [f64; 2], dir: f64| {
        let (l, w) = (2.2 * k, 0.7 * k);
        let back = [tip[0] - t[0] * l * dir, tip[1] - t[1] * l * dir];
        let p = |q: [f64; 2]| format!("{},{}", n(q[0]), n(-q[1]));
        Path::new().set(
            "d",
            format!(
                "M {} L {} L {} Z",
                p(tip),
                p([back[0] + nrm[0] * w, back[1] + nrm[1] * w]),
                p([back[0] - nrm[0] * w, back[1] - nrm[1] * w])
            ),
        )
    };
    g = g.add(head(pa, -1.0).set("fill", "#333")).add(head(pb, 1.0).set("fill", "#333"));
    placer.avoid_segment(pa, pb, 0.3 * k);
    let mid = [(pa[0] + pb[0]) / 2.0, (pa[1] + pb[1]) / 2.0];
    let size = 2.5 * k;
    let pos = placer.place(mid, label, size);
    g.add(text(pos, label, size).set("stroke", "none").set("fill", "#333").set("class", "dimension"))
}

/// The sheet as an SVG document (a string): an ISO sheet, landscape, with its frame, the drawing
/// at a standard scale (written in the title block when it is not 1:1) with its dimensions, the
/// ruled table of every attachment (to 0.1 mm) and the title block. The drawing's elements keep
/// the model's millimetres inside a group scaled to the paper.
pub fn to_svg(sheet: &Sheet) -> String {
    let lay = layout(sheet);
    let k = lay.scale;
    let rows: Vec<&Attachment> = sheet.springs.iter().chain(&sheet.physical).flat_map(|s| [&s.p, &s.q]).collect();
    let mut placer = Placer { boxes: Vec::new(), segments: Vec::new() };
    let parts = geometry(sheet, k, &rows, &mut placer);
    // The scale bar's place (drawn below), kept clear of every label.
    let b = bounds(sheet);
    let sb = [b[0], -b[1] + 9.0 * k];
    let bar_text = format!("100 mm (1:{})", n(k));
    placer.boxes.push([
        sb[0],
        sb[1] - 2.0 * k,
        sb[0] + 100.0 + 2.0 * k + 0.6 * 2.5 * k * bar_text.len() as f64,
        sb[1] + k,
    ]);
    let dims = dimensions(sheet, k, &mut placer);
    let labels = labels(sheet, k, &mut placer);
    let scale = scale_bar(sb, k);
    let mut drawing = Group::new()
        .set("id", "drawing")
        .set("transform", format!("translate({} {}) scale({})", n(lay.origin_mm[0]), n(lay.origin_mm[1]), n(1.0 / k)));
    for g in parts.into_iter().chain([dims, labels, scale]) {
        drawing = drawing.add(g);
    }
    page(&lay).add(drawing).add(coordinate_table(&rows, &lay)).add(title_block(sheet, &lay)).to_string()
}

/// The sheet: white, with its frame.
fn page(lay: &Layout) -> Document {
    let (width, height) = (lay.width_mm, lay.height_mm);
    let k = lay.scale;
    Document::new()
        .set("xmlns", "http://www.w3.org/2000/svg")
        .set("viewBox", format!("0 0 {} {}", n(width), n(height)))
        .set("width", format!("{}mm", n(width)))
        .set("height", format!("{}mm", n(height)))
        .set("data-paper", format!("{} landscape", lay.paper))
        .set("data-scale", format!("1:{}", n(k)))
        .add(
            Rectangle::new()
                .set("x", 0)
                .set("y", 0)
                .set("width", n(width))
                .set("height", n(height))
                .set("fill", "white"),
        )
        .add(
            Rectangle::new()
                .set("id", "frame")
                .set("x", n(FRAME[0]))
                .set("y", n(FRAME[1]))
                .set("width", n(width - FRAME[0] - FRAME[2]))
                .set("height", n(height - FRAME[1] - FRAME[3]))
                .set("fill", "none")
                .set("stroke", "#222")
                .set("stroke-width", "0.7"),
        )
}

/// A group stroked in colour `c`, `w` model millimetres wide (at scale `k`), unfilled.
fn stroke(g: Group, c: &str, w: f64, k: f64) -> Group {
    g.set("stroke", c).set("stroke-width", n(w * k)).set("fill", "none")
}

/// What the drawing shows, in drawing order: limbs, links, ground, springs, physical springs,
/// joints, centres, attachments; each kept clear of the labels placed after.
fn geometry(sheet: &Sheet, k: f64, rows: &[&Attachment], placer: &mut Placer) -> Vec<Group> {
    let mut limbs =
        stroke(Group::new().set("id", "limbs"), "#c9a27e", 0.3, k).set("fill", "#f3e3d3").set("fill-opacity", "0.6");
    for c in &sheet.limbs {
        limbs = limbs
            .add(Path::new().set("d", capsule_path(c.from_mm, c.to_mm, c.radius_mm)).add(Title::new(c.name.clone())));
    }
    let mut links = stroke(Group::new().set("id", "links"), "#1f3d99", 0.7, k).set("stroke-linecap", "round");
    for l in &sheet.links {
        links = links.add(line(l.from_mm, l.to_mm).set("data-link", l.link));
        placer.avoid_segment(l.from_mm, l.to_mm, 0.6 * k);
    }
    // The fixed world: a hatched ground under J1.
    let mut ground = stroke(Group::new().set("id", "ground"), "#333", 0.25, k);
    let gk = |x: f64, y: f64| [x * k, y * k];
    ground = ground.add(line(gk(-4.0, -1.5), gk(4.0, -1.5)));
    for i in 0..5 {
        let x = -4.0 + 2.0 * i as f64;
        ground = ground.add(line(gk(x, -1.5), gk(x - 1.5, -3.0)));
    }
    placer.avoid_segment(gk(-4.0, -2.2), gk(4.0, -2.2), 1.0 * k);
    let mut joints =
        Group::new().set("id", "joints").set("stroke", "#1f3d99").set("stroke-width", n(0.3 * k)).set("fill", "white");
    for j in &sheet.joints {
        joints = joints.add(
            Circle::new()
                .set("cx", n(j.at_mm[0]))
                .set("cy", n(-j.at_mm[1]))
                .set("r", n(1.5 * k))
                .set("data-label", j.label.clone()),
        );
        placer.avoid_segment(j.at_mm, j.at_mm, 1.8 * k);
    }
    let mut centres =
        Group::new().set("id", "centres").set("stroke", "#222").set("stroke-width", n(0.2 * k)).set("fill", "none");
    for c in &sheet.centres {
        let (x, y, r) = (c.at_mm[0], c.at_mm[1], 1.3 * k);
        centres = centres
            .add(Circle::new().set("cx", n(x)).set("cy", n(-y)).set("r", n(r)).set("data-label", c.label.clone()))
            .add(line([x - r, y], [x + r, y]))
            .add(line([x, y - r], [x, y + r]));
        placer.avoid_segment(c.at_mm, c.at_mm, 1.6 * k);
    }
    let mut springs = stroke(Group::new().set("id", "springs"), "#d9822b", 0.4, k);
    for s in &sheet.springs {
        let (a, b) = ([s.p.world_mm[0], s.p.world_mm[1]], [s.q.world_mm[0], s.q.world_mm[1]]);
        let l = line(a, b).set("data-spring", s.label.clone());
        springs = springs.add(if s.subdivided {
            l.set("stroke-dasharray", format!("{} {}", n(2.0 * k), n(1.0 * k))).set("stroke-opacity", "0.6")
        } else {
            l
        });
        placer.avoid_segment(a, b, 0.4 * k);
    }
    // Brown, not red: red is what the workbench marks an unmet equation with.
    let mut physical = stroke(Group::new().set("id", "physical-springs"), "#8c564b", 0.3, k);
    for s in &sheet.physical {
        let (a, b) = ([s.p.world_mm[0], s.p.world_mm[1]], [s.q.world_mm[0], s.q.world_mm[1]]);
        physical = physical.add(line(a, b).set("data-spring", s.label.clone()));
        placer.avoid_segment(a, b, 0.3 * k);
    }
    // Steel springs behind wires: the pulley, the wire over it, the spring's body and its anchor.
    let mut steel = stroke(Group::new().set("id", "steel-springs"), "#2c6e9b", 0.3, k);
    for s in &sheet.steel {
        let (c, r) = (s.pulley_centre_mm, s.pulley_radius_mm.max(0.5 * k));
        steel = steel.add(
            Circle::new()
                .set("cx", n(c[0]))
                .set("cy", n(-c[1]))
                .set("r", n(r))
                .set("fill", "none")
                .set("data-spring", s.spring.to_string()),
        );
        for w in s.wire_mm.windows(2) {
            steel = steel.add(line(w[0], w[1]));
        }
        steel = steel
            .add(line(s.anchor_mm, s.spring_end_mm).set("stroke-width", n(1.2 * k)).set("data-label", s.label.clone()));
        steel = steel.add(line([s.anchor_mm[0] - k, s.anchor_mm[1]], [s.anchor_mm[0] + k, s.anchor_mm[1]]));
        placer.avoid_segment(s.anchor_mm, s.spring_end_mm, 1.2 * k);
    }
    let mut atts = Group::new().set("id", "attachments").set("fill", "#d9822b").set("stroke", "none");
    for a in rows {
        atts = atts.add(attachment(a).set("r", n(0.7 * k)));
        placer.avoid_segment([a.world_mm[0], a.world_mm[1]], [a.world_mm[0], a.world_mm[1]], 0.9 * k);
    }
    let mut groups = vec![limbs, links, ground, springs, physical];
    // Only a drawing with steel springs has their group (the others stay as they were).
    if !sheet.steel.is_empty() {
        groups.push(steel);
    }
    groups.extend([joints, centres, atts]);
    groups
}

/// Dimensions: each link's length beside it, and each design attachment's position from its
/// link's joint (along the link and across it; from J1 for the fixed world's).
fn dimensions(sheet: &Sheet, k: f64, placer: &mut Placer) -> Group {
    let mut dims = stroke(Group::new().set("id", "dimensions"), "#333", 0.18, k);
    for l in &sheet.links {
        let len = (l.to_mm[0] - l.from_mm[0]).hypot(l.to_mm[1] - l.from_mm[1]);
        dims = dimension(
            dims,
            placer,
            l.from_mm,
            l.to_mm,
            6.0 * k,
            &format!("L{} {}", l.link, crate::units::fixed(len, 1)),
            k,
        );
    }
    let mut on_link: std::collections::BTreeMap<String, usize> = Default::default();
    for s in &sheet.springs {
        for a in [&s.p, &s.q] {
            let nth = on_link.entry(a.body.clone()).or_default();
            let stagger = (4.0 + 4.5 * *nth as f64) * k;
            *nth += 1;
            let link: Option<usize> = a.body.strip_prefix("link ").and_then(|u| u.parse().ok());
            let (joint, axis) = match link.and_then(|u| sheet.links.iter().find(|l| l.link == u)) {
                Some(l) => {
                    let (dx, dy) = (l.to_mm[0] - l.from_mm[0], l.to_mm[1] - l.from_mm[1]);
                    let len = dx.hypot(dy).max(1e-9);
                    (l.from_mm, [dx / len, dy / len])
                }
                // The fixed world (link 1): from J1 along x.
                _ => ([0.0, 0.0], [1.0, 0.0]),
            };
            let [x, y] = [a.local_mm[0], a.local_mm[1]];
            let foot = [joint[0] + axis[0] * x, joint[1] + axis[1] * x];
            let w = [a.world_mm[0], a.world_mm[1]];
            dims = dimension(
                dims,
                placer,
                joint,
                foot,
                -stagger,
                &format!("{} x {}", a.label, crate::units::fixed(x, 1)),
                k,
            );
            if y.abs() >= 0.5 {
                dims = dimension(
                    dims,
                    placer,
                    foot,
                    w,
                    if y > 0.0 { -2.0 * k } else { 2.0 * k },
                    &format!("{} y {}", a.label, crate::units::fixed(y, 1)),
                    k,
                );
            }
        }
    }
    dims
}

/// The points' and the joints' and centres' labels, placed clear of the drawing and each other.
fn labels(sheet: &Sheet, k: f64, placer: &mut Placer) -> Group {
    let mut labels = Group::new().set("id", "labels").set("fill", "#222");
    let size = 2.5 * k;
    for (w, l) in &super::point_labels(sheet) {
        let at = placer.place(*w, l, size);
        labels = labels.add(text(at, l, size));
    }
    for m in sheet.joints.iter().chain(&sheet.centres) {
        let at = placer.place(m.at_mm, &m.label, size);
        labels = labels.add(text(at, &m.label, size));
    }
    labels
}

/// Scale bar: 100 mm of the model with 10 mm ticks, under the drawing.
fn scale_bar(sb: [f64; 2], k: f64) -> Group {
    let mut scale = stroke(Group::new().set("id", "scale-bar"), "#222", 0.25, k);
    scale =
        scale.add(Line::new().set("x1", n(sb[0])).set("y1", n(sb[1])).set("x2", n(sb[0] + 100.0)).set("y2", n(sb[1])));
    for i in 0..=10 {
        let x = sb[0] + 10.0 * i as f64;
        let h = if i % 5 == 0 { 1.5 * k } else { 0.8 * k };
        scale = scale.add(Line::new().set("x1", n(x)).set("y1", n(sb[1])).set("x2", n(x)).set("y2", n(sb[1] - h)));
    }
    scale = scale.add(
        text([sb[0] + 100.0 + 2.0 * k, sb[1]], &format!("100 mm (1:{})", n(k)), 2.5 * k)
            .set("stroke", "none")
            .set("fill", "#222"),
    );
    scale
}

/// The attachments' coordinates: a ruled table at the foot, left, to 0.1 mm.
fn coordinate_table(rows: &[&Attachment], lay: &Layout) -> Group {
    let height = lay.height_mm;
    let row_h = lay.row_mm;
    let table_h = row_h * (rows.len() as f64 + 1.0);
    let (tx, ty) = (FRAME[0] + 2.0, height - FRAME[3] - 2.0 - table_h);
    let ts = (row_h * 0.7).min(2.5);
    let mut table = Group::new().set("id", "table").set("fill", "#222");
    let rule = |g: Group, a: [f64; 2], b: [f64; 2]| {
        g.add(
            Line::new()
                .set("x1", n(a[0]))
                .set("y1", n(a[1]))
                .set("x2", n(b[0]))
                .set("y2", n(b[1]))
                .set("stroke", "#444")
                .set("stroke-width", "0.2"),
        )
    };
    for i in 0..=rows.len() + 1 {
        let y = ty + row_h * i as f64;
        table = rule(table, [tx, y], [tx + TABLE_W, y]);
    }
    for c in TABLE_COLS.iter().chain(std::iter::once(&TABLE_W)) {
        table = rule(table, [tx + c, ty], [tx + c, ty + table_h]);
    }
    for (c, h) in TABLE_COLS.iter().zip(["point", "body", "x (mm)", "y (mm)", "local x", "local y", "local z"]) {
        table = table.add(text([tx + c + 1.0, ty + row_h - 0.9], h, ts).set("font-weight", "bold"));
    }
    let d1 = |v: f64| crate::units::fixed(v, 1);
    for (i, a) in rows.iter().enumerate() {
        let y = ty + row_h * (i as f64 + 2.0) - 0.9;
        // A floating body's name is per subdivision: say whose (floating 1 of spring 2).
        let spring = a.label.split('.').next().filter(|_| a.label.contains('.'));
        let body = match spring {
            Some(j) if a.body.starts_with("floating") => format!("{} of k{j}", a.body),
            _ => a.body.clone(),
        };
        let cells = [
            a.label.clone(),
            body,
            d1(a.world_mm[0]),
            d1(a.world_mm[1]),
            d1(a.local_mm[0]),
            d1(a.local_mm[1]),
            d1(a.local_mm[2]),
        ];
        let mut row = Group::new().set("class", "row").set("data-label", a.label.clone());
        for (c, v) in TABLE_COLS.iter().zip(cells) {
            row = row.add(text([tx + c + 1.0, y], &v, ts));
        }
        table = table.add(row);
    }
    table
}

/// Title block, bottom right inside the frame.
fn title_block(sheet: &Sheet, lay: &Layout) -> Group {
    let (width, height, k) = (lay.width_mm, lay.height_mm, lay.scale);
    let (bx, by) = (width - FRAME[2] - TITLE_W, height - FRAME[3] - TITLE_H);
    let pose: Vec<String> = sheet.pose_deg.iter().map(|a| format!("{a:.1}")).collect();
    let scale_text = if k == 1.0 {
        "scale 1:1".to_string()
    } else {
        format!("scale 1:{} (not 1:1: measure with the scale bar)", n(k))
    };
    let group = Group::new()
        .set("id", "title-block")
        .add(
            Rectangle::new()
                .set("x", n(bx))
                .set("y", n(by))
                .set("width", n(TITLE_W))
                .set("height", n(TITLE_H))
                .set("fill", "none")
                .set("stroke", "#222")
                .set("stroke-width", "0.5"),
        )
        .add(text([bx + 3.0, by + 6.0], &sheet.title, 4.0).set("font-weight", "bold"))
        .add(text([bx + 3.0, by + 12.0], &format!("pose: joint angles {} deg", pose.join(", ")), TEXT_MM))
        .add(text([bx + 3.0, by + 17.0], &format!("{scale_text}; millimetres"), TEXT_MM))
        .add(text([bx + 3.0, by + 22.0], &format!("{} landscape; {}", lay.paper, sheet.date), TEXT_MM))
        .add(text([bx + 3.0, by + 27.0], &format!("Poise {}", sheet.version), TEXT_MM));
    // A design drawn as built that is not balanced says so above the title block.
    match &sheet.warning {
        Some(w) => group.add(
            text([bx + TITLE_W - 3.0, by - 3.0], &format!("AS BUILT: {w}"), TEXT_MM)
                .set("text-anchor", "end")
                .set("fill", "#b00"),
        ),
        None => group,
    }
}
