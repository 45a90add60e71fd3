//! What the canvas, the inspector, the cross-section and the 3D view draw of a subdivided
//! spring at the current pose, as plain data: every physical spring, rigid part, virtual spring
//! and limb in the world. The subdivision tool computes it; panels draw it without naming the
//! tool.

use nalgebra::Vector3;

/// A physical spring at the current pose.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneLeaf {
    pub p: [f64; 3],
    pub q: [f64; 3],
    pub k: f64,
    /// Clearance to the nearest limb at this pose (m), with limbs.
    pub clearance_now_m: Option<f64>,
    /// Cuts through a limb somewhere in the workspace (from the report).
    pub cuts_in_workspace: bool,
    /// Its smallest clearance to any limb over the workspace (m, negative where it cuts).
    pub min_clearance_ws_m: Option<f64>,
    /// The limb nearest to it at this pose, and which of its ends lie inside that limb (an end
    /// inside a limb cuts it in every pose: the attachment must move).
    pub nearest_limb: Option<String>,
    pub ends_inside: [bool; 2],
    /// Its bands leave their linear range somewhere in the workspace, or no steel spring keeps it
    /// zero-free-length there (from the report).
    pub out_of_range: bool,
    /// Under the node selected in the outline.
    pub selected: bool,
}

/// A limb capsule at the current pose.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneLimb {
    pub name: String,
    pub a: [f64; 3],
    pub b: [f64; 3],
    pub radius_m: f64,
}

/// One subdivided spring at the current pose.
#[derive(Debug, Clone, PartialEq)]
pub struct SubScene {
    pub spring: usize,
    /// The links the virtual spring joins (the tree's fixed and moving bodies).
    pub from: usize,
    pub to: usize,
    /// The tree at the reference pose (for the outline).
    pub tree: poise_core::subdivision::scheme::Node,
    pub virtual_spring: ([f64; 3], [f64; 3]),
    pub virtual_k: f64,
    pub leaves: Vec<SceneLeaf>,
    /// Its physical springs are steel springs (not bands or ideal springs).
    pub steel: bool,
    /// The attachment points each rigid part carries (two or more), in order around the part.
    pub parts: Vec<Vec<[f64; 3]>>,
    pub limbs: Vec<SceneLimb>,
}

/// A dot of the cross-section: where a physical spring crosses the plane normal to the working
/// line, in the plane's coordinates (m), with its stiffness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionDot {
    pub u_m: f64,
    pub v_m: f64,
    pub k: f64,
    pub flagged: bool,
    pub selected: bool,
}

/// Where the plane cuts a limb: an ellipse with centre (u, v), its minor semi-axis the limb's
/// radius and its major semi-axis r/|cos θ| along (major_u, major_v) (θ between the limb's axis
/// and the working line; capped at 6 r where they are nearly perpendicular).
#[derive(Debug, Clone, PartialEq)]
pub struct SectionLimb {
    pub name: String,
    pub u_m: f64,
    pub v_m: f64,
    pub radius_m: f64,
    pub major_m: f64,
    pub major_dir: [f64; 2],
}

/// The cross-section at a fraction of the working line.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    pub fraction: f64,
    pub dots: Vec<SectionDot>,
    /// Limbs the plane cuts: an ellipse (a cylinder cut at a slant) by name.
    pub limbs: Vec<SectionLimb>,
    pub virtual_k: f64,
    /// The sum of the stiffnesses crossing the plane (for a single spring, the virtual one's).
    pub crossing_k: f64,
}

pub(crate) type V3 = Vector3<f64>;

/// `x` scaled to length 1 (the x axis for the zero vector).
pub(crate) fn unit(x: V3) -> V3 {
    x.try_normalize(0.0).unwrap_or_else(V3::x)
}

/// The mean of some points (the origin for none).
pub(crate) fn centroid(pts: &[[f64; 3]]) -> V3 {
    pts.iter().map(|p| V3::from(*p)).sum::<V3>() / pts.len().max(1) as f64
}

/// Where the segment [a, b] crosses the plane through `o` normal to `d` (None: it does not).
fn crossing(a: [f64; 3], b: [f64; 3], o: V3, d: V3) -> Option<V3> {
    let (a, b) = (V3::from(a), V3::from(b));
    let (sa, sb) = ((a - o).dot(&d), (b - o).dot(&d));
    if (sa <= 0.0 && sb >= 0.0) || (sa >= 0.0 && sb <= 0.0) {
        Some(a.lerp(&b, if sa == sb { 0.0 } else { sa / (sa - sb) }))
    } else {
        None
    }
}

impl SubScene {
    /// The plane normal to the working line at `fraction` of it: origin and in-plane axes (u in
    /// the linkage's plane, v out of it).
    pub fn section_frame(&self, fraction: f64) -> ([f64; 3], [f64; 3], [f64; 3], [f64; 3]) {
        let (o, d, u, v) = self.section_axes(fraction);
        (o.into(), d.into(), u.into(), v.into())
    }

    fn section_axes(&self, fraction: f64) -> (V3, V3, V3, V3) {
        let (p, q) = (V3::from(self.virtual_spring.0), V3::from(self.virtual_spring.1));
        let d = unit(q - p);
        let o = p.lerp(&q, fraction);
        let mut u = V3::new(-d.y, d.x, 0.0);
        if u.norm_squared() < 1e-18 {
            u = V3::x();
        }
        let u = unit(u);
        (o, d, u, unit(d.cross(&u)))
    }

    /// The cross-section at `fraction` of the working line.
    pub fn section(&self, fraction: f64) -> Section {
        let (o, d, u, v) = self.section_axes(fraction);
        let mut out = Section { fraction, virtual_k: self.virtual_k, ..Section::default() };
        for l in &self.leaves {
            if let Some(x) = crossing(l.p, l.q, o, d) {
                let r = x - o;
                out.dots.push(SectionDot {
                    u_m: r.dot(&u),
                    v_m: r.dot(&v),
                    k: l.k,
                    flagged: l.cuts_in_workspace || l.out_of_range,
                    selected: l.selected,
                });
                out.crossing_k += l.k;
            }
        }
        for limb in &self.limbs {
            if let Some(x) = crossing(limb.a, limb.b, o, d) {
                let r = x - o;
                let axis = unit(V3::from(limb.b) - V3::from(limb.a));
                let c = axis.dot(&d).abs();
                let along = [axis.dot(&u), axis.dot(&v)];
                let n = (along[0] * along[0] + along[1] * along[1]).sqrt();
                out.limbs.push(SectionLimb {
                    name: limb.name.clone(),
                    u_m: r.dot(&u),
                    v_m: r.dot(&v),
                    radius_m: limb.radius_m,
                    major_m: limb.radius_m / c.max(1.0 / 6.0),
                    major_dir: if n > 1e-12 { [along[0] / n, along[1] / n] } else { [1.0, 0.0] },
                });
            }
        }
        out
    }
}
