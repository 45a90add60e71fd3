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
const ROW_MM: f64 = 4.5;
const MARGIN_MM: f64 = 20.0;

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
        .add(Title::new(format!("{} on {}: ({}, {}) mm", a.label, a.body, n(a.local_mm[0]), n(a.local_mm[1]))))
}

/// The sheet as an SVG document (a string).
pub fn to_svg(sheet: &Sheet) -> String {
    let b = bounds(sheet);
    let (x0, x1) = (b[0] - MARGIN_MM, b[2] + MARGIN_MM);
    let (top, geo_bottom) = (-b[3] - MARGIN_MM, -b[1] + MARGIN_MM);
    let rows: Vec<&Attachment> = sheet.springs.iter().chain(&sheet.physical).flat_map(|s| [&s.p, &s.q]).collect();
    let table_w = 190.0;
    let width = (x1 - x0).max(table_w + 10.0);
    let table_top = geo_bottom + 8.0;
    let table_h = ROW_MM * (rows.len() as f64 + 1.5);
    let title_top = table_top + table_h + 6.0;
    let title_h = 26.0;
    let height = title_top + title_h + 6.0 - top;
    let mut doc = Document::new()
        .set("xmlns", "http://www.w3.org/2000/svg")
        .set("viewBox", format!("{} {} {} {}", n(x0), n(top), n(width), n(height)))
        .set("width", format!("{}mm", n(width)))
        .set("height", format!("{}mm", n(height)))
        .add(
            Rectangle::new()
                .set("x", n(x0))
                .set("y", n(top))
                .set("width", n(width))
                .set("height", n(height))
                .set("fill", "white"),
        );
    let stroke = |g: Group, c: &str, w: f64| g.set("stroke", c).set("stroke-width", n(w)).set("fill", "none");
    let mut limbs =
        stroke(Group::new().set("id", "limbs"), "#c9a27e", 0.5).set("fill", "#f3e3d3").set("fill-opacity", "0.6");
    for c in &sheet.limbs {
        limbs = limbs
            .add(Path::new().set("d", capsule_path(c.from_mm, c.to_mm, c.radius_mm)).add(Title::new(c.name.clone())));
    }
    let mut links = stroke(Group::new().set("id", "links"), "#1f3d99", 3.0).set("stroke-linecap", "round");
    for l in &sheet.links {
        links = links.add(line(l.from_mm, l.to_mm).set("data-link", l.link));
    }
    // The fixed world: a hatched ground under J1.
    let mut ground = stroke(Group::new().set("id", "ground"), "#333", 0.4);
    ground = ground.add(line([-8.0, -3.0], [8.0, -3.0]));
    for i in 0..5 {
        let x = -8.0 + 4.0 * i as f64;
        ground = ground.add(line([x, -3.0], [x - 3.0, -6.0]));
    }
    let mut joints =
        Group::new().set("id", "joints").set("stroke", "#1f3d99").set("stroke-width", "0.6").set("fill", "white");
    for j in &sheet.joints {
        joints = joints.add(
            Circle::new()
                .set("cx", n(j.at_mm[0]))
                .set("cy", n(-j.at_mm[1]))
                .set("r", "3")
                .set("data-label", j.label.clone()),
        );
    }
    let mut centres =
        Group::new().set("id", "centres").set("stroke", "#222").set("stroke-width", "0.4").set("fill", "none");
    for c in &sheet.centres {
        let (x, y) = (c.at_mm[0], c.at_mm[1]);
        centres = centres
            .add(Circle::new().set("cx", n(x)).set("cy", n(-y)).set("r", "2.5").set("data-label", c.label.clone()))
            .add(line([x - 2.5, y], [x + 2.5, y]))
            .add(line([x, y - 2.5], [x, y + 2.5]));
    }
    let mut springs = stroke(Group::new().set("id", "springs"), "#d9822b", 0.8);
    for s in &sheet.springs {
        let l = line([s.p.world_mm[0], s.p.world_mm[1]], [s.q.world_mm[0], s.q.world_mm[1]])
            .set("data-spring", s.label.clone());
        springs =
            springs.add(if s.subdivided { l.set("stroke-dasharray", "4 2").set("stroke-opacity", "0.6") } else { l });
    }
    let mut physical = stroke(Group::new().set("id", "physical-springs"), "#b3261e", 0.6);
    for s in &sheet.physical {
        physical = physical.add(
            line([s.p.world_mm[0], s.p.world_mm[1]], [s.q.world_mm[0], s.q.world_mm[1]])
                .set("data-spring", s.label.clone()),
        );
    }
    let mut atts = Group::new().set("id", "attachments").set("fill", "#d9822b").set("stroke", "none");
    let mut labels = Group::new().set("id", "labels").set("fill", "#222");
    for a in &rows {
        atts = atts.add(attachment(a));
    }
    for (w, l) in &super::point_labels(sheet) {
        labels = labels.add(text([w[0] + 2.0, -w[1] - 1.5], l, 2.5));
    }
    for m in sheet.joints.iter().chain(&sheet.centres) {
        labels = labels.add(text([m.at_mm[0] + 3.5, -m.at_mm[1] + 4.0], &m.label, 2.5));
    }
    // Scale bar: 100 mm with 10 mm ticks, under the drawing.
    let sb = [x0 + 10.0, geo_bottom - 6.0];
    let mut scale = stroke(Group::new().set("id", "scale-bar"), "#222", 0.4);
    scale =
        scale.add(Line::new().set("x1", n(sb[0])).set("y1", n(sb[1])).set("x2", n(sb[0] + 100.0)).set("y2", n(sb[1])));
    for i in 0..=10 {
        let x = sb[0] + 10.0 * i as f64;
        let h = if i % 5 == 0 { 2.5 } else { 1.2 };
        scale = scale.add(Line::new().set("x1", n(x)).set("y1", n(sb[1])).set("x2", n(x)).set("y2", n(sb[1] - h)));
    }
    scale = scale.add(text([sb[0] + 102.0, sb[1]], "100 mm (1:1)", TEXT_MM).set("stroke", "none").set("fill", "#222"));
    // The attachments' coordinates.
    let cols = [0.0, 22.0, 50.0, 80.0, 110.0, 140.0, 165.0];
    let mut table = Group::new().set("id", "table").set("fill", "#222");
    let tx = x0 + 5.0;
    for (c, h) in cols.iter().zip(["point", "body", "x (mm)", "y (mm)", "local x", "local y", "local z"]) {
        table = table.add(text([tx + c, table_top + ROW_MM], h, TEXT_MM).set("font-weight", "bold"));
    }
    for (i, a) in rows.iter().enumerate() {
        let y = table_top + ROW_MM * (i as f64 + 2.0);
        let cells = [
            a.label.clone(),
            a.body.clone(),
            n(a.world_mm[0]),
            n(a.world_mm[1]),
            n(a.local_mm[0]),
            n(a.local_mm[1]),
            n(a.local_mm[2]),
        ];
        let mut row = Group::new().set("class", "row").set("data-label", a.label.clone());
        for (c, v) in cols.iter().zip(cells) {
            row = row.add(text([tx + c, y], &v, TEXT_MM));
        }
        table = table.add(row);
    }
    // Title block, bottom right.
    let tw = 95.0;
    let (bx, by) = (x0 + width - tw - 5.0, title_top);
    let pose: Vec<String> = sheet.pose_deg.iter().map(|a| format!("{a:.1}")).collect();
    let title = Group::new()
        .set("id", "title-block")
        .add(
            Rectangle::new()
                .set("x", n(bx))
                .set("y", n(by))
                .set("width", n(tw))
                .set("height", n(title_h))
                .set("fill", "none")
                .set("stroke", "#222")
                .set("stroke-width", "0.5"),
        )
        .add(text([bx + 3.0, by + 6.0], &sheet.title, 4.0).set("font-weight", "bold"))
        .add(text([bx + 3.0, by + 12.0], &format!("pose: joint angles {} deg", pose.join(", ")), TEXT_MM))
        .add(text([bx + 3.0, by + 17.0], &format!("scale 1:1, mm; {}", sheet.date), TEXT_MM))
        .add(text([bx + 3.0, by + 22.0], &format!("Poise {}", sheet.version), TEXT_MM));
    doc = doc
        .add(limbs)
        .add(links)
        .add(ground)
        .add(springs)
        .add(physical)
        .add(joints)
        .add(centres)
        .add(atts)
        .add(labels)
        .add(scale)
        .add(table)
        .add(title);
    doc.to_string()
}
