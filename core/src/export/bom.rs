//! The band cut list: per physical spring its material, band count (the unrounded count and the
//! stiffness the rounded one gives), the band's unloaded length, its mount length at the
//! reference pose (the pre-stretch), its stretch range over the workspace and whether it stays
//! in the band's zero-free-length range, and its two attachments in their bodies' coordinates;
//! and the rigid parts to be cut.
//!
//! A subdivided spring's physical springs come from the subdivision check itself
//! ([`crate::subdivision::spec::analyse`]), so the list and the check cannot disagree; a spring
//! made of bands as a whole from the band check ([`crate::bands::material::check_bands_in`]);
//! an ideal spring is listed with its stiffness and attachments only; a steel spring behind a
//! wire and pulley with what to buy or wind, the wire to cut and where its pulley and anchor go
//! ([`crate::coil::fit::placed`]); a subdivision's steel physical spring with the spring sized
//! for it, its anchor distance and its wire ([`crate::subdivision::spec::LeafSteel`]).

use serde::Serialize;

use crate::balanced::Built;
use crate::bands::material::check_bands_in;
use crate::error::Result;
use crate::io::project::Project;
use crate::linkage::param::Param;
use crate::subdivision::spec::SubdivisionReport;

/// One physical spring of the cut list (SI: m, N/m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BomSpring {
    /// The spring of the design.
    pub spring: usize,
    /// Its physical spring (1-based; 1 for a spring not subdivided).
    pub leaf: usize,
    pub material: Option<String>,
    /// Bands in parallel (rounded), the unrounded count k / k_band, and the stiffness the
    /// rounded count gives (N/m).
    pub bands: Option<u32>,
    pub bands_exact: Option<f64>,
    pub bands_k_n_per_m: Option<f64>,
    /// The stiffness the spring must have (N/m).
    pub k_n_per_m: f64,
    /// The band's unloaded length (the tested length L0).
    pub unloaded_length_m: Option<f64>,
    /// The band's length when mounted at the reference pose: the spring's length there plus the
    /// mount offset (without bands, the spring's length).
    pub mount_length_m: f64,
    /// The spring's length over the workspace.
    pub length_range_m: [f64; 2],
    /// The band's stretch λ = length / unloaded length over the workspace.
    pub stretch_range: Option<[f64; 2]>,
    /// The band's length stays in its zero-free-length range over the workspace.
    pub in_range: Option<bool>,
    pub p_body: String,
    pub p_local_m: [f64; 3],
    pub q_body: String,
    pub q_local_m: [f64; 3],
    /// A subdivision's physical spring made of a steel spring behind a wire through P: the
    /// spring sized for it, its anchor and its wire (`in_range` is then its own).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steel: Option<crate::subdivision::spec::LeafSteel>,
}

/// A rigid part to be cut.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BomPart {
    pub spring: usize,
    pub body: String,
    pub kind: String,
    pub shape: String,
    pub holes: usize,
}

/// A spring realised as steel springs behind a wire and pulley: what to buy (or wind), the
/// wire to cut and where the pulley and the spring's anchor go (SI, in A's link).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BomSteel {
    pub spring: usize,
    /// The catalogue's part number, or none for a sized spring (wound to `wire_d_m`, `mean_d_m`,
    /// `active_coils`).
    pub part: Option<String>,
    pub material: String,
    pub parallel: u32,
    pub rate_each_n_per_m: f64,
    pub k_n_per_m: f64,
    pub initial_tension_n: f64,
    pub free_length_m: f64,
    pub max_load_n: f64,
    pub wire_d_m: Option<f64>,
    pub mean_d_m: Option<f64>,
    pub active_coils: Option<f64>,
    /// The wire from the spring's end over the pulley to B.
    pub wire_length_m: f64,
    pub pulley_radius_m: f64,
    /// A's link, and the pulley's centre, the spring's anchor and B in their links.
    pub link: usize,
    pub pulley_centre_m: [f64; 2],
    pub anchor_m: [f64; 2],
    pub b_body: String,
    pub b_local_m: [f64; 2],
    /// The spring's length inside its hooks over the workspace.
    pub spring_length_range_m: [f64; 2],
    /// Its extension stays in its zero-free-length range over the workspace.
    pub in_range: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bom {
    pub springs: Vec<BomSpring>,
    pub parts: Vec<BomPart>,
    /// The springs realised as steel springs (listed among `springs` too, as ideal springs).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub steel: Vec<BomSteel>,
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The cut list of `project` from its subdivisions' reports taken at the reference pose
/// (`reports`, from [`super::subdivision_reports`]: the mount lengths are the lengths there).
pub fn bom_with(project: &Project, reports: &[SubdivisionReport]) -> Result<Bom> {
    let design = project.design()?;
    let ws = project.workspace.clone().unwrap_or_default();
    let joints = design.linkage().links() - 1;
    let geo = design.geometry(&ws.reference_pose(joints));
    let checks = check_bands_in(&design, &project.materials, &project.spring_bands, &ws)?;
    // Every spring's length over the workspace (banded or not).
    let ranges = crate::bands::material::spring_length_ranges(&design, &ws.poses(joints));
    let material = |name: &str| project.materials.iter().find(|m| m.name == name);
    let mut springs = Vec::new();
    for (i, s) in design.linkage().springs().iter().enumerate() {
        let j = i + 1;
        if let Some(r) = reports.iter().find(|r| r.spring == j) {
            let spec = project.subdivisions.iter().find(|s| s.spring == j);
            let offset = spec.map_or(0.0, |s| s.mount_offset_m);
            // The subdivision's material, or the bands the spring is made of as a whole (as
            // `subdivision_reports` sized the leaves).
            let mat = spec
                .and_then(|s| s.material.clone())
                .or_else(|| project.spring_bands.iter().find(|b| b.spring == j).map(|b| b.material.clone()));
            let l0 = mat.as_deref().and_then(material).map(|m| m.geometry.length0_m);
            for (k, leaf) in r.leaves.iter().enumerate() {
                let b = leaf.bands.as_ref();
                springs.push(BomSpring {
                    spring: j,
                    leaf: k + 1,
                    material: mat.clone(),
                    bands: b.map(|b| b.bands),
                    bands_exact: b.map(|b| f64::from(b.bands) / b.stiffness_ratio),
                    bands_k_n_per_m: b.map(|b| b.stiffness_ratio * leaf.k_n_per_m),
                    k_n_per_m: leaf.k_n_per_m,
                    unloaded_length_m: l0,
                    mount_length_m: dist(leaf.p_world_m, leaf.q_world_m) + if b.is_some() { offset } else { 0.0 },
                    length_range_m: leaf.length_range_m,
                    stretch_range: b
                        .zip(l0)
                        .map(|(b, l0)| [b.band_length_range_m[0] / l0, b.band_length_range_m[1] / l0]),
                    in_range: b.map(|b| b.within_zfls_range).or(leaf.steel.as_ref().map(|s| s.buildable())),
                    p_body: leaf.p_body.clone(),
                    p_local_m: leaf.p_local_m,
                    q_body: leaf.q_body.clone(),
                    q_local_m: leaf.q_local_m,
                    steel: leaf.steel.clone(),
                });
            }
            continue;
        }
        let (a, bpt) = geo.springs[i];
        let length = ((bpt[0] - a[0]).powi(2) + (bpt[1] - a[1]).powi(2)).sqrt();
        let k = design.get(Param::K(j));
        let sb = project.spring_bands.iter().find(|b| b.spring == j);
        let check = checks.iter().find(|c| c.spring == j);
        let m = sb.and_then(|sb| material(&sb.material));
        let l0 = m.map(|m| m.geometry.length0_m);
        let count = m.and_then(|m| m.bands_for(k));
        let zk = count.map(|c| c.band_k_n_per_m);
        springs.push(BomSpring {
            spring: j,
            leaf: 1,
            material: sb.map(|s| s.material.clone()),
            bands: sb.map(|s| s.bands),
            bands_exact: count.map(|c| c.exact),
            bands_k_n_per_m: sb.zip(zk).map(|(s, z)| f64::from(s.bands) * z),
            k_n_per_m: k,
            unloaded_length_m: l0,
            mount_length_m: length + sb.map_or(0.0, |s| s.mount_offset_m),
            length_range_m: check.map_or_else(
                || if ranges[i][0].is_finite() { ranges[i] } else { [length, length] },
                |c| c.length_range_m,
            ),
            stretch_range: check.zip(l0).map(|(c, l0)| [c.band_length_range_m[0] / l0, c.band_length_range_m[1] / l0]),
            in_range: check.map(|c| c.within_zfls_range),
            p_body: format!("link {}", s.from),
            p_local_m: [design.get(Param::Ax(j)), design.get(Param::Ay(j)), 0.0],
            q_body: format!("link {}", s.to),
            q_local_m: [design.get(Param::Bx(j)), design.get(Param::By(j)), 0.0],
            steel: None,
        });
    }
    let parts = super::parts_of(reports)
        .iter()
        .map(|p| BomPart {
            spring: p.spring,
            body: p.body.clone(),
            kind: p.kind.clone(),
            shape: p.shape.clone(),
            holes: p.holes_mm.len(),
        })
        .collect();
    let poses = ws.poses(joints);
    let mut steel = Vec::new();
    for c in &project.spring_coils {
        let (_, layout, in_range) = crate::coil::fit::placed(&design, c, &poses)?;
        let s = &design.linkage().springs()[c.spring - 1];
        steel.push(BomSteel {
            spring: c.spring,
            part: c.coil.part.clone(),
            material: c.coil.material.clone(),
            parallel: c.parallel,
            rate_each_n_per_m: c.coil.rate_n_per_m,
            k_n_per_m: c.rate_n_per_m(),
            initial_tension_n: c.coil.initial_tension_n,
            free_length_m: c.coil.free_length_m,
            max_load_n: c.coil.max_load_n,
            wire_d_m: c.coil.wire_d_m,
            mean_d_m: c.coil.mean_d_m,
            active_coils: c.coil.active_coils,
            wire_length_m: layout.wire_length_m,
            pulley_radius_m: c.pulley.radius_m,
            link: layout.link,
            pulley_centre_m: layout.pulley_centre_m,
            anchor_m: layout.anchor_m,
            b_body: format!("link {}", s.to),
            b_local_m: [design.get(Param::Bx(c.spring)), design.get(Param::By(c.spring))],
            spring_length_range_m: layout.spring_length_range_m,
            in_range,
        });
    }
    let bom = Bom { springs, parts, steel };
    crate::finite::check(&bom, "cut list")?;
    Ok(bom)
}

/// The cut list of `project` (its subdivisions checked at the reference pose).
pub fn bom(built: &Built) -> Result<Bom> {
    let (project, design) = (built.project(), built.design());
    let phi = super::drawing_pose(project, design, None)?;
    let pose = crate::linkage::pose::pose_from_joint_angles(&phi);
    let reports = super::subdivision_reports(project, design, &pose)?;
    bom_with(project, &reports)
}

/// A CSV cell: quoted where it holds a comma, a quote or a line break.
fn cell(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// The cut list's springs as CSV for the workshop (one header row; the unit in each column's
/// name; one precision per unit, as a person reads it: millimetres to 0.01, N/m to 0.01,
/// stretches to 0.001; empty cells where a spring has no bands, and where it is not a steel
/// spring behind a wire). The JSON keeps full precision in SI.
pub fn to_csv(bom: &Bom) -> String {
    use crate::units::Unit;
    let mut out = String::from(
        "spring,leaf,material,bands,bands_exact,bands_k_n_per_m,k_n_per_m,unloaded_length_mm,mount_length_mm,length_min_mm,length_max_mm,stretch_min,stretch_max,in_range,p_body,p_x_mm,p_y_mm,p_z_mm,q_body,q_x_mm,q_y_mm,q_z_mm,steel_part,steel_parallel,steel_k_each_n_per_m,wire_length_mm,pulley_radius_mm,anchor_x_mm,anchor_y_mm,anchor_z_mm,anchor_body,wire_d_mm,mean_d_mm,active_coils,initial_tension_n,free_length_mm\n",
    );
    let mm = |v: f64| Unit::Length.number(v);
    let o = |x: Option<f64>, u: Unit| x.map_or(String::new(), |v| u.number(v));
    for s in &bom.springs {
        let row = [
            s.spring.to_string(),
            s.leaf.to_string(),
            cell(s.material.as_deref().unwrap_or("")),
            s.bands.map_or(String::new(), |b| b.to_string()),
            s.bands_exact.map_or(String::new(), |v| crate::units::fixed(v, 2)),
            o(s.bands_k_n_per_m, Unit::Stiffness),
            Unit::Stiffness.number(s.k_n_per_m),
            o(s.unloaded_length_m, Unit::Length),
            mm(s.mount_length_m),
            mm(s.length_range_m[0]),
            mm(s.length_range_m[1]),
            o(s.stretch_range.map(|r| r[0]), Unit::Ratio),
            o(s.stretch_range.map(|r| r[1]), Unit::Ratio),
            s.in_range.map_or(String::new(), |b| b.to_string()),
            cell(&s.p_body),
            mm(s.p_local_m[0]),
            mm(s.p_local_m[1]),
            mm(s.p_local_m[2]),
            cell(&s.q_body),
            mm(s.q_local_m[0]),
            mm(s.q_local_m[1]),
            mm(s.q_local_m[2]),
        ];
        // A steel spring's purchase and layout on its row (empty for the others).
        let steel = bom.steel.iter().find(|t| t.spring == s.spring && s.leaf == 1);
        let mut row = row;
        if let Some(t) = steel {
            // Its wire material, and whether it stays zero-free-length behind its wire.
            row[2] = cell(&t.material);
            row[13] = t.in_range.to_string();
        }
        let coil = |d: Option<f64>, dm: Option<f64>, n: Option<f64>, fi: f64, lf: f64| {
            [
                o(d, Unit::Length),
                o(dm, Unit::Length),
                n.map_or(String::new(), |n| crate::units::fixed(n, 2)),
                Unit::Force.number(fi),
                mm(lf),
            ]
        };
        let leaf = s.steel.as_ref().and_then(|st| Some((st, st.spring.as_ref()?)));
        let extra: Vec<String> = match (steel, leaf) {
            (Some(t), _) => [
                cell(t.part.as_deref().unwrap_or("sized")),
                t.parallel.to_string(),
                Unit::Stiffness.number(t.rate_each_n_per_m),
                mm(t.wire_length_m),
                mm(t.pulley_radius_m),
                mm(t.anchor_m[0]),
                mm(t.anchor_m[1]),
                mm(0.0),
                cell(&format!("link {}", t.link)),
            ]
            .into_iter()
            .chain(coil(t.wire_d_m, t.mean_d_m, t.active_coils, t.initial_tension_n, t.free_length_m))
            .collect(),
            // A subdivision's steel physical spring: sized, one, behind an eyelet (r = 0).
            (None, Some((st, c))) => {
                row[2] = cell(&st.material);
                let a = c.anchor.as_ref();
                let at = |i: usize| a.map_or(String::new(), |a| mm(a.anchor_local_m[i]));
                let z = &c.sized;
                [
                    "sized".to_string(),
                    "1".into(),
                    Unit::Stiffness.number(z.k_n_per_m),
                    mm(c.wire_length_m),
                    mm(0.0),
                    at(0),
                    at(1),
                    at(2),
                    a.map_or(String::new(), |a| cell(&a.body)),
                ]
                .into_iter()
                .chain(coil(
                    Some(z.wire_d_m),
                    Some(z.mean_d_m),
                    Some(z.active_coils),
                    z.initial_tension_n,
                    z.free_length_m,
                ))
                .collect()
            }
            (None, None) => vec![String::new(); 14],
        };
        out.push_str(&row.join(","));
        out.push(',');
        out.push_str(&extra.join(","));
        out.push('\n');
    }
    out
}
