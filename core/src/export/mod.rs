//! To the workshop and the report: the design at a pose as a 1:1 drawing sheet (a plain data
//! struct, [`Sheet`], computed first), written as SVG ([`svg`]) and DXF ([`dxf`]); the band cut
//! list ([`bom`]); a small SVG plot writer ([`plot`]) and the self-contained HTML design report
//! ([`report`]).
//!
//! The sheet is in millimetres (it is the workshop's edge); the rest of the core is SI.

pub mod bom;
pub mod dxf;
pub mod plot;
pub mod report;
pub mod svg;

use nalgebra::{DMatrix, Vector3};
use serde::Serialize;

use crate::balanced::Built;
use crate::error::{CoreError, Result};
use crate::io::project::Project;
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::linkage::pose::pose_from_joint_angles;
use crate::subdivision::spec::{SubdivisionReport, analyse, limb_axes};

/// A point of the drawing with its name (`J1`, `S2`, …).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mark {
    pub label: String,
    pub at_mm: [f64; 2],
}

/// A spring's attachment: its label (`A1`, `B1`, `1.2P`, …), the body that carries it, where it
/// is in the world at the drawn pose and in its body's own coordinates (x along the link, y
/// normal to it, z out of the plane; a floating part's from its centre).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Attachment {
    pub label: String,
    pub body: String,
    pub world_mm: [f64; 3],
    pub local_mm: [f64; 3],
}

/// A spring of the drawing: one of the design (`1`, `2`, …; `subdivided` when physical springs
/// replace it, then drawn dashed) or a physical spring of a subdivision (`1.1`, `1.2`, …).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpringLine {
    pub label: String,
    pub p: Attachment,
    pub q: Attachment,
    pub k_n_per_m: f64,
    pub subdivided: bool,
}

/// A link from its proximal joint to its distal joint (or its tip).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkLine {
    pub link: usize,
    pub from_mm: [f64; 2],
    pub to_mm: [f64; 2],
}

/// A limb capsule seen from the front: its axis and radius.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Capsule {
    pub name: String,
    pub from_mm: [f64; 2],
    pub to_mm: [f64; 2],
    pub radius_mm: f64,
}

/// The outline a rigid part is cut to, in the part's own plane (mm).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Outline {
    /// A disc (a washer for one hole) or a ring (with an inner cut-out, `inner_mm` > 0).
    Ring { centre_mm: [f64; 2], outer_mm: f64, inner_mm: f64 },
    /// A bar with round ends around two holes.
    Slot { a_mm: [f64; 2], b_mm: [f64; 2], radius_mm: f64 },
    /// A plate: a closed convex polygon `PART_MARGIN_MM` clear of every hole's centre.
    Polygon { points_mm: Vec<[f64; 2]> },
}

/// A rigid part to be cut: the attachment holes of one body of a subdivision, laid flat in the
/// plane of its holes (their two principal directions).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Part {
    /// The spring of the design it belongs to.
    pub spring: usize,
    pub body: String,
    /// fixed, moving or floating.
    pub kind: String,
    /// point, link, ring or plate.
    pub shape: String,
    pub holes_mm: Vec<[f64; 2]>,
    pub hole_diameter_mm: f64,
    pub outline: Outline,
}

/// Everything a drawing sheet shows, in mm at 1:1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sheet {
    pub title: String,
    pub date: String,
    pub version: String,
    /// Joint angles φ1, φ2, … of the drawn pose (degrees).
    pub pose_deg: Vec<f64>,
    pub links: Vec<LinkLine>,
    pub joints: Vec<Mark>,
    pub centres: Vec<Mark>,
    pub springs: Vec<SpringLine>,
    pub physical: Vec<SpringLine>,
    pub limbs: Vec<Capsule>,
    pub parts: Vec<Part>,
    /// The springs realised as steel springs behind a wire and pulley, at the drawn pose.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub steel: Vec<SteelDrawing>,
    /// Where the design drawn is not balanced (drawn as built), its verdict: the title block
    /// says it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub warning: Option<String>,
}

/// A steel spring behind its wire and pulley at the drawn pose (mm, world): the pulley, the
/// spring's body from its anchor to its moving end, and the wire from that end over the pulley
/// to B.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteelDrawing {
    pub spring: usize,
    pub label: String,
    pub pulley_centre_mm: [f64; 2],
    pub pulley_radius_mm: f64,
    pub anchor_mm: [f64; 2],
    pub spring_end_mm: [f64; 2],
    /// The wire: the spring's end, where it meets the pulley, its wrap (every 10° at most),
    /// where it leaves, and B.
    pub wire_mm: Vec<[f64; 2]>,
}

/// The steel springs of `project` at the computed geometry `geo` (its layout over the
/// workspace, then this pose's wire), in millimetres.
fn steel_drawings(
    project: &Project,
    design: &Design,
    geo: &crate::linkage::energy::PoseGeometry,
) -> Result<Vec<SteelDrawing>> {
    let ws = project.workspace.clone().unwrap_or_default();
    let poses = ws.poses(design.linkage().links() - 1);
    let mut out = Vec::new();
    for c in &project.spring_coils {
        let (_, layout, _) = crate::coil::fit::placed(design, c, &poses)?;
        let shape = crate::coil::fit::shape(design, c, &layout, geo)?;
        out.push(SteelDrawing {
            spring: c.spring,
            label: shape.label,
            pulley_centre_mm: mm2(shape.pulley_centre_m),
            pulley_radius_mm: shape.pulley_radius_m * 1e3,
            anchor_mm: mm2(shape.anchor_m),
            spring_end_mm: mm2(shape.spring_end_m),
            wire_mm: shape.wire_m.into_iter().map(mm2).collect(),
        });
    }
    Ok(out)
}

/// The subdivisions' steel physical springs at the absolute pose `pose` (mm, world, drawn in
/// the plane): the eyelet at the end that anchors it, the spring's body from its anchor towards
/// the eyelet, and the wire from the spring's end through the eyelet to the other end.
fn leaf_steel_drawings(design: &Design, reports: &[SubdivisionReport], pose: &[f64]) -> Vec<SteelDrawing> {
    let iso = crate::subdivision::spec::link_isometries(design, pose);
    let mut out = Vec::new();
    for r in reports {
        for (i, l) in r.leaves.iter().enumerate() {
            let Some((c, a)) =
                l.steel.as_ref().and_then(|s| s.spring.as_ref()).and_then(|c| Some((c, c.anchor.as_ref()?)))
            else {
                continue;
            };
            let Some(m) = iso.get(a.link.wrapping_sub(1)) else { continue };
            let (eyelet, other) = if a.end == "P" { (l.p_world_m, l.q_world_m) } else { (l.q_world_m, l.p_world_m) };
            let v = |x: [f64; 3]| nalgebra::Vector3::new(x[0], x[1], x[2]);
            let anchor = m * nalgebra::Point3::new(a.anchor_local_m[0], a.anchor_local_m[1], a.anchor_local_m[2]);
            let (anchor, eyelet, other) = (anchor.coords, v(eyelet), v(other));
            let length = (other - eyelet).norm() + c.sized.zero_force_length_m;
            let end = anchor + (eyelet - anchor).normalize() * length;
            let xy = |p: nalgebra::Vector3<f64>| [p.x * 1e3, p.y * 1e3];
            out.push(SteelDrawing {
                spring: r.spring,
                label: format!("{}.{} steel", r.spring, i + 1),
                pulley_centre_mm: xy(eyelet),
                pulley_radius_mm: 0.0,
                anchor_mm: xy(anchor),
                spring_end_mm: xy(end),
                wire_mm: vec![xy(end), xy(eyelet), xy(other)],
            });
        }
    }
    out
}

/// Holes' diameter on the parts (mm): an M4 clearance hole.
pub const HOLE_DIAMETER_MM: f64 = 4.5;
/// Material left around a hole's centre on a part (mm).
pub const PART_MARGIN_MM: f64 = 8.0;

/// Text escaped for XML and HTML (element text and attribute values).
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn mm2(p: [f64; 2]) -> [f64; 2] {
    [p[0] * 1e3, p[1] * 1e3]
}

fn mm3(p: [f64; 3]) -> [f64; 3] {
    [p[0] * 1e3, p[1] * 1e3, p[2] * 1e3]
}

/// The joint angles (rad) a drawing uses: `joint_angles_rad` where given (one per joint), else
/// the workspace's reference pose.
pub fn drawing_pose(project: &Project, design: &Design, joint_angles_rad: Option<&[f64]>) -> Result<Vec<f64>> {
    let joints = design.linkage().links() - 1;
    match joint_angles_rad {
        Some(a) if a.len() != joints => {
            Err(CoreError::Export(format!("a pose of {} angles for a linkage with {joints} joints", a.len())))
        }
        Some(a) if a.iter().any(|x| !(x.is_finite() && x.abs() <= 100.0)) => {
            Err(CoreError::Export("the pose must be finite angles within ±100 rad".into()))
        }
        Some(a) => Ok(a.to_vec()),
        None => {
            let ws = project.workspace.clone().unwrap_or_default();
            Ok((0..joints).map(|i| ws.reference_pose_rad.get(i).copied().unwrap_or(0.0)).collect())
        }
    }
}

/// The subdivision reports of a project at the absolute pose `pose` (each physical spring in
/// the world there), in the order of its subdivisions.
///
/// A subdivided spring that names no material of its own but is made of bands as a whole keeps
/// those bands: its physical springs are sized in that material (each its own band count).
pub fn subdivision_reports(project: &Project, design: &Design, pose: &[f64]) -> Result<Vec<SubdivisionReport>> {
    let ws = project.workspace.clone().unwrap_or_default();
    project
        .subdivisions
        .iter()
        .map(|s| {
            let banded = project.spring_bands.iter().find(|b| b.spring == s.spring);
            let spec = match (&s.material, banded) {
                (None, Some(b)) => {
                    let mut with = s.clone();
                    with.material = Some(b.material.clone());
                    std::borrow::Cow::Owned(with)
                }
                _ => std::borrow::Cow::Borrowed(s),
            };
            analyse(design, &spec, &project.limbs, &ws, project.stock(), Some(pose))
        })
        .collect()
}

/// The drawing sheet of `project` at joint angles `joint_angles_rad` (the workspace's reference
/// pose when `None`), dated `date`.
/// A design that is not balanced (drawn as built) says so in its title block.
pub fn sheet(built: &Built, joint_angles_rad: Option<&[f64]>, date: &str) -> Result<Sheet> {
    let (project, design) = (built.project(), built.design());
    let phi = drawing_pose(project, design, joint_angles_rad)?;
    let pose = pose_from_joint_angles(&phi);
    let reports = subdivision_reports(project, design, &pose)?;
    let mut sheet = sheet_with(project, design, &phi, &reports, date)?;
    sheet.warning = built.warning();
    Ok(sheet)
}

/// [`sheet`] from a design, its joint angles and its subdivision reports at that pose.
pub fn sheet_with(
    project: &Project,
    design: &Design,
    joint_angles_rad: &[f64],
    reports: &[SubdivisionReport],
    date: &str,
) -> Result<Sheet> {
    let pose = pose_from_joint_angles(joint_angles_rad);
    let geo = design.geometry(&pose);
    let n = design.linkage().links();
    let mut ends = geo.joints.clone();
    ends.push(geo.tip);
    let links = (2..=n).map(|u| LinkLine { link: u, from_mm: mm2(ends[u - 2]), to_mm: mm2(ends[u - 1]) }).collect();
    let joints =
        geo.joints.iter().enumerate().map(|(i, j)| Mark { label: format!("J{}", i + 1), at_mm: mm2(*j) }).collect();
    let centres =
        geo.centres.iter().enumerate().map(|(i, c)| Mark { label: format!("S{}", i + 2), at_mm: mm2(*c) }).collect();
    let subdivided = |j: usize| reports.iter().any(|r| r.spring == j);
    let springs = design
        .linkage()
        .springs()
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let j = i + 1;
            let (a, b) = geo.springs[i];
            let at = |label: String, link: usize, w: [f64; 2], x: Param, y: Param| Attachment {
                label,
                body: format!("link {link}"),
                world_mm: [w[0] * 1e3, w[1] * 1e3, 0.0],
                local_mm: [design.get(x) * 1e3, design.get(y) * 1e3, 0.0],
            };
            SpringLine {
                label: j.to_string(),
                p: at(format!("A{j}"), s.from, a, Param::Ax(j), Param::Ay(j)),
                q: at(format!("B{j}"), s.to, b, Param::Bx(j), Param::By(j)),
                k_n_per_m: design.get(Param::K(j)),
                subdivided: subdivided(j),
            }
        })
        .collect();
    let mut physical = Vec::new();
    for r in reports {
        for (i, l) in r.leaves.iter().enumerate() {
            let label = format!("{}.{}", r.spring, i + 1);
            physical.push(SpringLine {
                label: label.clone(),
                p: Attachment {
                    label: format!("{label}P"),
                    body: l.p_body.clone(),
                    world_mm: mm3(l.p_world_m),
                    local_mm: mm3(l.p_local_m),
                },
                q: Attachment {
                    label: format!("{label}Q"),
                    body: l.q_body.clone(),
                    world_mm: mm3(l.q_world_m),
                    local_mm: mm3(l.q_local_m),
                },
                k_n_per_m: l.k_n_per_m,
                subdivided: false,
            });
        }
    }
    let limbs = limb_axes(design, &project.limbs, &pose)
        .into_iter()
        .zip(&project.limbs)
        .map(|((a, b, r), l)| Capsule {
            name: l.name.clone(),
            from_mm: [a[0] * 1e3, a[1] * 1e3],
            to_mm: [b[0] * 1e3, b[1] * 1e3],
            radius_mm: r * 1e3,
        })
        .collect();
    let sheet = Sheet {
        title: if project.name.is_empty() { "Poise design".into() } else { project.name.clone() },
        date: date.to_string(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        pose_deg: joint_angles_rad.iter().map(|a| a.to_degrees()).collect(),
        links,
        joints,
        centres,
        springs,
        physical,
        limbs,
        parts: parts_of(reports),
        steel: steel_drawings(project, design, &geo)?
            .into_iter()
            .chain(leaf_steel_drawings(design, reports, &pose))
            .collect(),
        warning: None,
    };
    crate::finite::check(&sheet, "drawing")?;
    Ok(sheet)
}

/// The rigid parts to cut of the subdivisions in `reports` (they do not depend on the pose):
/// holes on a link (one, or a row) need no part; rings, plates and floating parts do.
pub fn parts_of(reports: &[SubdivisionReport]) -> Vec<Part> {
    let mut parts = Vec::new();
    for r in reports {
        for p in &r.parts {
            if p.kind != "floating" && (p.shape == "point" || p.shape == "link") {
                continue;
            }
            let holes = flatten(&p.points_local_m);
            let outline = outline(&p.shape, &holes);
            parts.push(Part {
                spring: r.spring,
                body: p.body.clone(),
                kind: p.kind.clone(),
                shape: p.shape.clone(),
                holes_mm: holes,
                hole_diameter_mm: HOLE_DIAMETER_MM,
                outline,
            });
        }
    }
    parts
}

/// A part's holes (m, 3D in its body's coordinates) laid flat in mm: coordinates along the
/// holes' two principal directions about their centroid (exact for holes in one plane).
fn flatten(points_m: &[[f64; 3]]) -> Vec<[f64; 2]> {
    let n = points_m.len();
    if n == 0 {
        return Vec::new();
    }
    let c: Vector3<f64> = points_m.iter().map(|p| Vector3::new(p[0], p[1], p[2])).sum::<Vector3<f64>>() / n as f64;
    let m = DMatrix::from_fn(3, n, |r, k| points_m[k][r] - c[r]);
    let svd = m.clone().svd(true, false);
    let Some(u) = svd.u else { return points_m.iter().map(|p| [p[0] * 1e3, p[1] * 1e3]).collect() };
    // Principal directions, largest spread first (nalgebra does not sort them).
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|a, b| svd.singular_values[*b].total_cmp(&svd.singular_values[*a]));
    let col = |k: usize| Vector3::new(u[(0, k)], u[(1, k)], u[(2, k)]);
    let e1 = col(order[0]);
    let e2 = if order.len() > 1 { col(order[1]) } else { Vector3::zeros() };
    points_m
        .iter()
        .map(|p| {
            let d = Vector3::new(p[0], p[1], p[2]) - c;
            let (x, y) = (d.dot(&e1) * 1e3, d.dot(&e2) * 1e3);
            // −0 is 0 on the sheet.
            [x + 0.0, y + 0.0]
        })
        .collect()
}

/// The outline a part of `shape` with `holes` (mm, flat) is cut to.
fn outline(shape: &str, holes: &[[f64; 2]]) -> Outline {
    let m = PART_MARGIN_MM;
    let n = holes.len().max(1) as f64;
    let c = [holes.iter().map(|h| h[0]).sum::<f64>() / n, holes.iter().map(|h| h[1]).sum::<f64>() / n];
    let dist = |h: &[f64; 2]| ((h[0] - c[0]).powi(2) + (h[1] - c[1]).powi(2)).sqrt();
    match shape {
        "ring" => {
            let r = holes.iter().map(dist).sum::<f64>() / n;
            Outline::Ring { centre_mm: c, outer_mm: r + m, inner_mm: if r > 2.0 * m { r - m } else { 0.0 } }
        }
        "link" if holes.len() >= 2 => {
            // The two holes farthest apart.
            let (mut a, mut b, mut best) = (holes[0], holes[0], -1.0);
            for p in holes {
                for q in holes {
                    let d = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
                    if d > best {
                        (a, b, best) = (*p, *q, d);
                    }
                }
            }
            Outline::Slot { a_mm: a, b_mm: b, radius_mm: m }
        }
        "plate" if holes.len() >= 3 => Outline::Polygon { points_mm: offset_hull(holes, m) },
        _ => Outline::Ring { centre_mm: c, outer_mm: m, inner_mm: 0.0 },
    }
}

/// The convex hull of `pts`, counter-clockwise, each edge moved `m` outward (mitred corners).
fn offset_hull(pts: &[[f64; 2]], m: f64) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = pts.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut hull: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for q in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], *q) <= 0.0 {
                hull.pop();
            }
            hull.push(*q);
        }
        hull.pop();
    }
    let k = hull.len();
    if k < 3 {
        return hull;
    }
    // Offset lines: each edge's outward normal (the hull is counter-clockwise).
    let normal = |a: [f64; 2], b: [f64; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l = (dx * dx + dy * dy).sqrt().max(1e-300);
        [dy / l, -dx / l]
    };
    (0..k)
        .map(|i| {
            let (prev, cur, next) = (hull[(i + k - 1) % k], hull[i], hull[(i + 1) % k]);
            let (n1, n2) = (normal(prev, cur), normal(cur, next));
            // The mitre: along n1 + n2, long enough to be m from both edges.
            let s = [n1[0] + n2[0], n1[1] + n2[1]];
            let dot = s[0] * n1[0] + s[1] * n1[1];
            let t = if dot > 1e-9 { m / dot } else { m };
            [cur[0] + s[0] * t, cur[1] + s[1] * t]
        })
        .collect()
}

/// Today's date (UTC) as YYYY-MM-DD, for title blocks.
pub fn today() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    let days = (secs / 86_400) as i64;
    // Howard Hinnant's civil-from-days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

/// The attachments' labels where they are drawn (front view, mm): points that coincide there
/// (a V out of the plane) share one label, `A1, 1.1P, 1.2P`.
pub fn point_labels(sheet: &Sheet) -> Vec<([f64; 2], String)> {
    let mut shown: Vec<([f64; 2], String)> = Vec::new();
    for a in sheet.springs.iter().chain(&sheet.physical).flat_map(|s| [&s.p, &s.q]) {
        let w = [a.world_mm[0], a.world_mm[1]];
        match shown.iter_mut().find(|(p, _)| (p[0] - w[0]).hypot(p[1] - w[1]) < 0.5) {
            Some((_, l)) => {
                l.push_str(", ");
                l.push_str(&a.label);
            }
            None => shown.push((w, a.label.clone())),
        }
    }
    shown
}

/// The bounds (min x, min y, max x, max y; mm) of everything drawn.
pub fn bounds(sheet: &Sheet) -> [f64; 4] {
    let mut b = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
    let mut add = |p: [f64; 2], r: f64| {
        b[0] = b[0].min(p[0] - r);
        b[1] = b[1].min(p[1] - r);
        b[2] = b[2].max(p[0] + r);
        b[3] = b[3].max(p[1] + r);
    };
    for l in &sheet.links {
        add(l.from_mm, 0.0);
        add(l.to_mm, 0.0);
    }
    for s in sheet.springs.iter().chain(&sheet.physical) {
        add([s.p.world_mm[0], s.p.world_mm[1]], 0.0);
        add([s.q.world_mm[0], s.q.world_mm[1]], 0.0);
    }
    for c in &sheet.limbs {
        add(c.from_mm, c.radius_mm);
        add(c.to_mm, c.radius_mm);
    }
    for s in &sheet.steel {
        add(s.pulley_centre_mm, s.pulley_radius_mm);
        add(s.anchor_mm, 0.0);
        s.wire_mm.iter().for_each(|p| add(*p, 0.0));
    }
    add([0.0, 0.0], 0.0);
    b
}
