//! Subdivisions of a design's springs, as a project stores them, and their check over the joint
//! workspace: each physical spring in its bodies' coordinates and in the world at a pose, its band
//! count and length range, the clearance against the limb (capsules on the links), and the
//! equivalence with the virtual spring at every pose of the workspace.
//!
//! A spring's tree is built at the workspace's reference pose: the virtual spring from A (on link
//! `from`, the tree's fixed body) to B (on link `to`, the moving body). Every other pose moves the
//! two links rigidly and puts the floating knots and links in their equilibrium.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::bands::material::Material;
use crate::coil::Wire;
use crate::error::{CoreError, Result};
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::linkage::pose::Workspace;
use crate::subdivision::scheme::{
    Body, Check, EXACT_TOL, Element, EndMotion, Node, Plan, bodies, build_plan, capsule_clearance, floating_centres,
    part_kind, pose_leaves, reach, verify, worse, wrench_errors_between,
};

/// A limb segment as a capsule fixed to a link: its axis from `from_m` to `to_m` in the link's
/// coordinates (x along the link, y normal to it in the plane, z out of the plane) and its radius.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limb {
    pub name: String,
    pub link: usize,
    pub from_m: [f64; 3],
    pub to_m: [f64; 3],
    pub radius_m: f64,
}

/// A subdivided spring of the design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubdivisionSpec {
    /// The spring (1-based) of the linkage.
    pub spring: usize,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub name: String,
    /// How it is subdivided (`null`: kept as one spring).
    #[serde(default)]
    pub plan: Option<Plan>,
    /// The band material its physical springs are made of (a material of the project).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// Or the wire material (`music-wire`, or one of the project's `wires`) of the steel springs
    /// its physical springs are made of, each behind a wire over a pulley at its P (issue 25).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steel: Option<String>,
    /// Added to every physical spring's length to get its band length (hooks, cables; a steel
    /// physical spring's wire takes up its length instead).
    #[serde(default)]
    pub mount_offset_m: f64,
}

/// The world pose of every link (link 1 the identity) at a pose.
pub fn link_isometries(design: &Design, pose: &[f64]) -> Vec<Isometry3<f64>> {
    let n = design.linkage().links();
    let mut out = vec![Isometry3::identity()];
    let mut origin = [0.0, 0.0];
    for u in 2..=n {
        let th = pose.get(u - 2).copied().unwrap_or(0.0);
        out.push(Isometry3::from_parts(
            Translation3::new(origin[0], origin[1], 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), th),
        ));
        let l = design.get(Param::L(u));
        origin = [origin[0] + l * th.cos(), origin[1] + l * th.sin()];
    }
    out
}

/// How the two links a tree joins have moved from the reference pose (`iso_ref`, from
/// [`link_isometries`]) to `pose`, and every link's world pose there.
fn end_motion(
    design: &Design,
    (from, to): (usize, usize),
    iso_ref: &[Isometry3<f64>],
    pose: &[f64],
) -> (EndMotion, Vec<Isometry3<f64>>) {
    let iso = link_isometries(design, pose);
    let motion = EndMotion {
        fixed: iso[from - 1] * iso_ref[from - 1].inverse(),
        moving: iso[to - 1] * iso_ref[to - 1].inverse(),
    };
    (motion, iso)
}

/// What a subdivision's physical springs may be made of: a project's band materials and its
/// own wire materials (beside the bundled wires).
#[derive(Debug, Clone, Copy, Default)]
pub struct Stock<'a> {
    pub materials: &'a [Material],
    pub wires: &'a [Wire],
}

impl<'a> Stock<'a> {
    /// Band materials only (the bundled wires for steel).
    pub fn bands(materials: &'a [Material]) -> Stock<'a> {
        Stock { materials, wires: &[] }
    }
}

/// A physical spring of a subdivision.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeafReport {
    pub k_n_per_m: f64,
    pub p_body: String,
    pub q_body: String,
    /// Attachment points in their bodies' coordinates (a floating body's from its centre).
    pub p_local_m: [f64; 3],
    pub q_local_m: [f64; 3],
    /// Attachment points in the world at the pose asked for.
    pub p_world_m: [f64; 3],
    pub q_world_m: [f64; 3],
    /// Length over the workspace.
    pub length_range_m: [f64; 2],
    /// Its bands, with a band material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bands: Option<LeafBands>,
    /// Its steel spring, with a wire material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steel: Option<LeafSteel>,
    /// Smallest clearance to any limb over the workspace (m; negative: it cuts through).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_clearance_m: Option<f64>,
}

/// How many bands make a physical spring, and whether they stay in their linear range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LeafBands {
    pub bands: u32,
    /// bands · k_band / k: how well the bands match the spring's stiffness.
    pub stiffness_ratio: f64,
    pub band_length_range_m: [f64; 2],
    pub zfls_range_m: [f64; 2],
    pub within_zfls_range: bool,
}

/// A physical spring made of a steel spring behind a wire through an eyelet at one end (P, or Q
/// where P is on a floating part): the lightest one sized for its stiffness over its length
/// range, and where its anchor and wire go.
///
/// With the wire's length chosen so, the spring's length is |PQ| + L₀* and its tension k |PQ|:
/// the physical spring acts as the zero-free-length spring the check asks for while |PQ| stays
/// in [F_i/k, F_max/k], which sizing makes sure of. The pulley is taken small against |PQ| (an
/// eyelet or a small sheave): a subdivision's physical springs leave their ends in any
/// direction, so a sheave of finite radius has no one plane to turn in.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeafSteel {
    pub material: String,
    /// The sized spring; `None` where no standard wire gives one (said in the warnings).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spring: Option<LeafCoil>,
    /// Its |PQ| over the workspace stays in its zero-free-length range, within the allowables.
    pub within_zfl_range: bool,
}

/// A sized steel spring of a physical spring (SI): the sizing's candidate (the fields
/// `poise spring size` lists), its zero-free-length range and where it goes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeafCoil {
    #[serde(flatten)]
    pub sized: crate::coil::Candidate,
    /// [F_i/k, F_max/k]: the |PQ| it is zero-free-length over.
    pub zfl_range_m: [f64; 2],
    /// The spring's length inside its hooks over the workspace (|PQ| + L₀*).
    pub spring_length_range_m: [f64; 2],
    /// Its anchor on P's body this far from P, in a direction the maker picks clear of the parts
    /// (the spring's longest length plus the wire's clearance,
    /// [`crate::coil::fit::WIRE_CLEARANCE_M`]), and the wire from the spring's end through P to Q
    /// (the same length in every pose).
    pub anchor_distance_m: f64,
    pub wire_length_m: f64,
    /// Where it is anchored; `None` where both ends are on floating parts.
    pub anchor: Option<LeafAnchor>,
}

/// A rigid part: the attachment points one body carries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartReport {
    pub body: String,
    /// fixed, moving or floating.
    pub kind: String,
    /// The link of the design the body is (0 for a floating one).
    pub link: usize,
    /// point, link, ring or plate.
    pub shape: String,
    pub points_local_m: Vec<[f64; 3]>,
}

/// The clearance against one limb over the workspace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClearanceReport {
    pub limb: String,
    /// Smallest distance between a physical spring and the limb's surface (m).
    pub min_clearance_m: f64,
    /// The spring (index into the leaves) and the joint angles (rad) where it is smallest.
    pub leaf: usize,
    pub joints_rad: Vec<f64>,
    /// Poses of the sweep where some spring cuts through the limb.
    pub poses_cutting: usize,
    pub poses: usize,
}

/// Everything about one subdivided spring.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SubdivisionReport {
    pub spring: usize,
    pub name: String,
    /// The virtual spring at the reference pose (world).
    pub virtual_spring: Element,
    pub tree: Node,
    pub leaves: Vec<LeafReport>,
    pub parts: Vec<PartReport>,
    /// The equivalence under random rigid motions of the two links.
    pub check: Check,
    /// The equivalence at every pose of the workspace sweep.
    pub workspace_max_force_error: f64,
    pub workspace_max_moment_error: f64,
    /// An independent check by energy: the physical springs' energy minus the virtual spring's
    /// is the same in every pose of the sweep when the two act alike (J, max − min), and the
    /// scale it is judged against (the largest virtual-spring energy, J).
    pub energy_offset_spread_j: f64,
    pub energy_scale_j: f64,
    pub clearance: Vec<ClearanceReport>,
    pub poses: usize,
    /// Problems in words: cuts through a limb, bands out of range, a condition broken.
    pub warnings: Vec<String>,
}

impl SubdivisionReport {
    /// Exact over the whole workspace: the physical springs' force and moment equal the
    /// virtual spring's at every pose checked (relative errors within the exactness bound).
    pub fn exact_over_workspace(&self) -> bool {
        self.workspace_max_force_error <= EXACT_TOL && self.workspace_max_moment_error <= EXACT_TOL
    }

    /// The physical springs' energy stays the virtual spring's plus a constant over the
    /// workspace (its spread within the exactness bound of the energy's scale).
    pub fn energy_acts_as_one(&self) -> bool {
        self.energy_offset_spread_j <= EXACT_TOL * self.energy_scale_j.max(1e-300)
    }
}

fn p3(a: [f64; 3]) -> Point3<f64> {
    Point3::new(a[0], a[1], a[2])
}

fn a3(p: Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

/// A limb's axis in the world at the link isometries `iso`.
fn limb_axis(limb: &Limb, iso: &[Isometry3<f64>]) -> ([f64; 3], [f64; 3]) {
    let m = iso[limb.link - 1];
    (a3(m * p3(limb.from_m)), a3(m * p3(limb.to_m)))
}

/// The workspace and limbs checked, the tree at the reference pose, its two links, and the
/// links' isometries there: what every sweep of a subdivided spring starts from.
fn prepare(
    design: &Design,
    spec: &SubdivisionSpec,
    limbs: &[Limb],
    workspace: &Workspace,
) -> Result<(Node, usize, usize, Vec<Isometry3<f64>>)> {
    let links = design.linkage().links();
    let joints = links - 1;
    workspace.validate(joints)?;
    for l in limbs {
        validate_limb(l, links)?;
    }
    let (tree, from, to) = tree_of(design, spec, workspace)?;
    let iso_ref = link_isometries(design, &workspace.reference_pose(joints));
    Ok((tree, from, to, iso_ref))
}

/// What a search needs of a subdivided spring over the workspace, and no more: each physical
/// spring's stiffness, length range and smallest clearance to any limb (∞ without limbs).
#[derive(Debug, Clone, PartialEq)]
pub struct LeafSweep {
    pub k_n_per_m: Vec<f64>,
    pub length_range_m: Vec<[f64; 2]>,
    pub min_clearance_m: Vec<f64>,
}

/// The physical springs of `spec` swept over `workspace` ([`analyse`] without the equivalence,
/// energy and wrench checks: for an optimiser's candidates).
pub fn leaf_sweep(design: &Design, spec: &SubdivisionSpec, limbs: &[Limb], workspace: &Workspace) -> Result<LeafSweep> {
    let (tree, from, to, iso_ref) = prepare(design, spec, limbs, workspace)?;
    let joints = design.linkage().links() - 1;
    let leaves = tree.leaves();
    let mut ranges = vec![[f64::INFINITY, f64::NEG_INFINITY]; leaves.len()];
    let mut clear = vec![f64::INFINITY; leaves.len()];
    for pose in workspace.poses(joints) {
        let (motion, iso) = end_motion(design, (from, to), &iso_ref, &pose);
        let posed = pose_leaves(&leaves, &motion)?;
        for (i, (p, q, ..)) in posed.iter().enumerate() {
            let l = (q - p).norm();
            ranges[i] = [ranges[i][0].min(l), ranges[i][1].max(l)];
            for limb in limbs {
                let (a, b) = limb_axis(limb, &iso);
                clear[i] = clear[i].min(capsule_clearance([p.x, p.y, p.z], [q.x, q.y, q.z], a, b, limb.radius_m));
            }
        }
    }
    Ok(LeafSweep { k_n_per_m: leaves.iter().map(|e| e.k).collect(), length_range_m: ranges, min_clearance_m: clear })
}

/// The virtual spring and the tree of `spec` at the reference pose.
pub fn tree_of(design: &Design, spec: &SubdivisionSpec, workspace: &Workspace) -> Result<(Node, usize, usize)> {
    let springs = design.linkage().springs();
    let pair = springs.get(spec.spring.wrapping_sub(1)).ok_or_else(|| {
        CoreError::Subdivision(format!("spring {}: the model has springs 1..{}", spec.spring, springs.len()))
    })?;
    let joints = design.linkage().links() - 1;
    let reference = workspace.reference_pose(joints);
    let g = design.geometry(&reference);
    let (a, b) = g.springs[spec.spring - 1];
    let top = Element {
        p: [a[0], a[1], 0.0],
        q: [b[0], b[1], 0.0],
        k: design.get(Param::K(spec.spring)),
        p_body: Body::Fixed,
        q_body: Body::Moving,
    };
    let tree = match &spec.plan {
        Some(plan) => build_plan(top, plan)?,
        None => crate::subdivision::scheme::build(top, &[])?,
    };
    Ok((tree, pair.from, pair.to))
}

/// Checks one subdivided spring over the workspace; leaf positions in the world at `pose`
/// (absolute link angles; the reference pose when `None`).
pub fn analyse(
    design: &Design,
    spec: &SubdivisionSpec,
    limbs: &[Limb],
    workspace: &Workspace,
    stock: Stock<'_>,
    pose: Option<&[f64]>,
) -> Result<SubdivisionReport> {
    analyse_with_progress(design, spec, limbs, workspace, stock, pose, &|_, _| true)
}

/// [`analyse`], calling `progress(done, total)` every 64 poses of the sweep; it returns `false`
/// to cancel (the result is then an error saying so).
pub fn analyse_with_progress(
    design: &Design,
    spec: &SubdivisionSpec,
    limbs: &[Limb],
    workspace: &Workspace,
    stock: Stock<'_>,
    pose: Option<&[f64]>,
    progress: &dyn Fn(usize, usize) -> bool,
) -> Result<SubdivisionReport> {
    let (tree, from, to, iso_ref) = prepare(design, spec, limbs, workspace)?;
    let joints = design.linkage().links() - 1;
    let leaves = tree.leaves();
    let reference = workspace.reference_pose(joints);
    let sweep = workspace.poses(joints);
    let swept = sweep_workspace(design, &tree, (from, to), &iso_ref, limbs, &sweep, progress)?;
    let here = pose.map_or_else(|| reference.clone(), <[f64]>::to_vec);
    let (motion, _) = end_motion(design, (from, to), &iso_ref, &here);
    let posed = pose_leaves(&leaves, &motion)?;
    let centres = floating_centres(&leaves);
    let local = |b: Body, x: [f64; 3]| -> [f64; 3] {
        match b {
            Body::Fixed => a3(iso_ref[from - 1].inverse() * p3(x)),
            Body::Moving => a3(iso_ref[to - 1].inverse() * p3(x)),
            Body::Knot(i) => {
                let c = centres.iter().find(|(j, _)| *j == i).map_or([0.0; 3], |(_, c)| *c);
                [x[0] - c[0], x[1] - c[1], x[2] - c[2]]
            }
        }
    };
    let zfls = band_range(spec, stock.materials)?;
    let wire = spec.steel.as_deref().map(|n| Wire::find(n, stock.wires)).transpose()?;
    let mut warnings = Vec::new();
    let leaves_out: Vec<LeafReport> = leaves
        .iter()
        .zip(&posed)
        .enumerate()
        .map(|(i, (e, (p, q, ..)))| LeafReport {
            k_n_per_m: e.k,
            p_body: body_label(e.p_body, from, to),
            q_body: body_label(e.q_body, from, to),
            p_local_m: local(e.p_body, e.p),
            q_local_m: local(e.q_body, e.q),
            p_world_m: [p.x, p.y, p.z],
            q_world_m: [q.x, q.y, q.z],
            length_range_m: swept.ranges[i],
            bands: zfls
                .as_ref()
                .map(|z| leaf_bands((spec.spring, i), e.k, swept.ranges[i], spec.mount_offset_m, z, &mut warnings)),
            steel: wire.as_ref().map(|w| {
                let label = format!("{}.{}", spec.spring, i + 1);
                let link_length = |u: usize| design.get(crate::linkage::param::Param::L(u)).abs();
                leaf_steel((&label, from, to), e, swept.ranges[i], w, &local, &link_length, &mut warnings)
            }),
            min_clearance_m: (!limbs.is_empty()).then_some(swept.leaf_clear[i]),
        })
        .collect();
    clearance_warnings(spec.spring, &swept.clear, &mut warnings);
    let check = verify(&tree, 200, 0x5ab)?;
    let (wfe, wme) = (swept.force_error, swept.moment_error);
    // The random motions are 3D where the tree is: a scheme exact only without relative turns
    // may still be exact for the linkage's planar motion (a parallel pair stacked out of the
    // plane); what the workspace shows decides the warning.
    if wfe > EXACT_TOL || wme > EXACT_TOL {
        warnings.push(format!(
            "not exact over the workspace (relative force error {}, moment error {}): exact only when {}",
            crate::units::Unit::Plain.residual(wfe),
            crate::units::Unit::Plain.residual(wme),
            check.exact_when
        ));
    }
    let spread = swept.energy_offset[1] - swept.energy_offset[0];
    let energy_offset_spread_j = if spread.is_finite() { spread.max(0.0) } else { f64::INFINITY };
    if energy_offset_spread_j > EXACT_TOL * swept.energy_scale.max(1e-300) {
        warnings.push(format!(
            "over the workspace the physical springs' energy departs from the virtual spring's by up to {}: they do not act as one",
            crate::units::Unit::Energy.residual(energy_offset_spread_j)
        ));
    }
    let parts = bodies(&tree)
        .into_iter()
        .map(|(b, pts)| PartReport {
            body: body_label(b, from, to),
            kind: b.kind().into(),
            link: match b {
                Body::Fixed => from,
                Body::Moving => to,
                Body::Knot(_) => 0,
            },
            shape: part_kind(&pts).into(),
            points_local_m: pts.iter().map(|x| local(b, *x)).collect(),
        })
        .collect();
    Ok(SubdivisionReport {
        spring: spec.spring,
        name: spec.name.clone(),
        virtual_spring: tree.spring.clone(),
        leaves: leaves_out,
        tree: tree.clone(),
        parts,
        check,
        workspace_max_force_error: wfe,
        workspace_max_moment_error: wme,
        energy_offset_spread_j,
        energy_scale_j: swept.energy_scale,
        clearance: swept.clear,
        poses: sweep.len(),
        warnings,
    })
}

/// What the physical springs do over the workspace's poses.
struct Swept {
    /// Per physical spring: its shortest and longest length (m).
    ranges: Vec<[f64; 2]>,
    /// Per physical spring: its least clearance to any limb (m).
    leaf_clear: Vec<f64>,
    /// Per limb: its least clearance, where, and how many poses cut it.
    clear: Vec<ClearanceReport>,
    /// The worst force and moment errors against the virtual spring.
    force_error: f64,
    moment_error: f64,
    /// The least and greatest energy of the physical springs less the virtual one's (J).
    energy_offset: [f64; 2],
    /// The virtual spring's largest energy (J): the scale the offset is judged against.
    energy_scale: f64,
}

/// Sweeps the tree's physical springs over the workspace `sweep` (asking `progress` every 64
/// poses whether to go on).
fn sweep_workspace(
    design: &Design,
    tree: &Node,
    ends: (usize, usize),
    iso_ref: &[Isometry3<f64>],
    limbs: &[Limb],
    sweep: &[Vec<f64>],
    progress: &dyn Fn(usize, usize) -> bool,
) -> Result<Swept> {
    let leaves = tree.leaves();
    let top = &tree.spring;
    let size = reach(top, &leaves);
    let mut out = Swept {
        ranges: vec![[f64::INFINITY, f64::NEG_INFINITY]; leaves.len()],
        leaf_clear: vec![f64::INFINITY; leaves.len()],
        clear: limbs
            .iter()
            .map(|l| ClearanceReport {
                limb: l.name.clone(),
                min_clearance_m: f64::INFINITY,
                leaf: 0,
                joints_rad: Vec::new(),
                poses_cutting: 0,
                poses: sweep.len(),
            })
            .collect(),
        force_error: 0.0,
        moment_error: 0.0,
        energy_offset: [f64::INFINITY, f64::NEG_INFINITY],
        energy_scale: 0.0,
    };
    let energy = |s: &[crate::subdivision::scheme::PosedSpring]| {
        s.iter().map(|(p, q, k, ..)| 0.5 * k * (q - p).norm_squared()).sum::<f64>()
    };
    for (n, pose) in sweep.iter().enumerate() {
        if n % 64 == 0 && !progress(n, sweep.len()) {
            return Err(CoreError::Subdivision("the workspace sweep was cancelled".into()));
        }
        let (motion, iso) = end_motion(design, ends, iso_ref, pose);
        let posed = pose_leaves(&leaves, &motion)?;
        let virt = pose_leaves(&[top], &motion)?;
        let (fe, me) = wrench_errors_between(top, &virt, &posed, size);
        out.force_error = worse(out.force_error, fe);
        out.moment_error = worse(out.moment_error, me);
        let virt_j = energy(&virt);
        let offset = energy(&posed) - virt_j;
        out.energy_offset = [out.energy_offset[0].min(offset), out.energy_offset[1].max(offset)];
        out.energy_scale = out.energy_scale.max(virt_j.abs());
        for (i, (p, q, ..)) in posed.iter().enumerate() {
            let l = (q - p).norm();
            out.ranges[i] = [out.ranges[i][0].min(l), out.ranges[i][1].max(l)];
        }
        for (limb, c) in limbs.iter().zip(out.clear.iter_mut()) {
            let (a, b) = limb_axis(limb, &iso);
            let mut cut = false;
            for (i, (p, q, ..)) in posed.iter().enumerate() {
                let d = capsule_clearance([p.x, p.y, p.z], [q.x, q.y, q.z], a, b, limb.radius_m);
                cut |= d < 0.0;
                out.leaf_clear[i] = out.leaf_clear[i].min(d);
                if d < c.min_clearance_m {
                    c.min_clearance_m = d;
                    c.leaf = i;
                    c.joints_rad = crate::linkage::pose::joint_angles(pose);
                }
            }
            c.poses_cutting += usize::from(cut);
        }
    }
    Ok(out)
}

/// The zero-free-length range of the subdivision's band material, if it is made of one.
fn band_range(spec: &SubdivisionSpec, materials: &[Material]) -> Result<Option<crate::bands::zfls::ZflsView>> {
    let Some(name) = &spec.material else { return Ok(None) };
    let m = materials
        .iter()
        .find(|m| &m.name == name)
        .ok_or_else(|| CoreError::Subdivision(format!("no material named `{name}`")))?;
    let c = m.result.as_ref().ok_or_else(|| CoreError::Subdivision(format!("material `{}` is not fitted", m.name)))?;
    let z = c
        .zfls
        .clone()
        .ok_or_else(|| CoreError::Subdivision(format!("material `{}` has no zero-free-length range", m.name)))?;
    Ok(Some(z))
}

/// Physical spring `i` (0-based) of spring `j`'s subdivision (stiffness `k`, lengths `range_m`)
/// made of bands of `z`: how many, and whether they stay in their range; what does not is said
/// in `warnings`.
fn leaf_bands(
    (j, i): (usize, usize),
    k: f64,
    range_m: [f64; 2],
    mount_offset_m: f64,
    z: &crate::bands::zfls::ZflsView,
    warnings: &mut Vec<String>,
) -> LeafBands {
    let n = (k / z.zfls_k).round().max(1.0).min(u32::MAX as f64) as u32;
    let band = [range_m[0] + mount_offset_m, range_m[1] + mount_offset_m];
    let within = band[0] >= z.range[0] && band[1] <= z.range[1];
    let ratio = n as f64 * z.zfls_k / k;
    if !within {
        warnings.push(format!(
            "physical spring {j}.{}: band length {:.1}–{:.1} mm leaves the band's linear range {:.1}–{:.1} mm",
            i + 1,
            band[0] * 1e3,
            band[1] * 1e3,
            z.range[0] * 1e3,
            z.range[1] * 1e3
        ));
    }
    if (ratio - 1.0).abs() > 0.1 {
        warnings.push(format!(
            "physical spring {j}.{}: {n} band(s) give {:.0} % of its stiffness {:.1} N/m",
            i + 1,
            ratio * 100.0,
            k
        ));
    }
    LeafBands {
        bands: n,
        stiffness_ratio: ratio,
        band_length_range_m: band,
        zfls_range_m: z.range,
        within_zfls_range: within,
    }
}

/// Where a physical spring's steel spring and eyelet go, on one of the links it joins.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeafAnchor {
    /// `P` or `Q`: the end whose body carries the eyelet and the spring (a link of the design;
    /// a floating part carries no spring body).
    pub end: &'static str,
    pub body: String,
    /// That body's link of the design.
    pub link: usize,
    /// The anchor lies on the link (0 ≤ x ≤ its length; always on the world's frame): the
    /// spring's body fits along it.
    pub on_link: bool,
    /// The spring's fixed end in that body's coordinates, [`LeafCoil::anchor_distance_m`] from
    /// the eyelet: on a moving link along the link's axis towards its joint (away from it when
    /// the eyelet is behind the joint); on the world's frame on the line from the other end
    /// through the eyelet at the reference pose (the wire runs straight through it there).
    pub anchor_local_m: [f64; 3],
}

/// Physical spring `label` (the tree's element `e`, lengths `range_m`) made of a steel spring of
/// `wire`: the lightest sized over the standard wires (index 4 to 12, within the allowables at
/// the longest length), anchored on the end that is a link (P first); what does not work is said
/// in `warnings`. `local` turns a world point at the reference pose into a body's coordinates.
fn leaf_steel(
    (label, from, to): (&str, usize, usize),
    e: &Element,
    range_m: [f64; 2],
    wire: &Wire,
    local: &dyn Fn(Body, [f64; 3]) -> [f64; 3],
    link_length: &dyn Fn(usize) -> f64,
    warnings: &mut Vec<String>,
) -> LeafSteel {
    let req = crate::coil::SizeRequest::lightest(e.k, range_m, wire.clone());
    let sized = crate::coil::size(&req);
    let on_link = |b: Body| !matches!(b, Body::Knot(_));
    let end = if on_link(e.p_body) {
        Some(("P", e.p_body, e.p, e.q))
    } else if on_link(e.q_body) {
        Some(("Q", e.q_body, e.q, e.p))
    } else {
        None
    };
    let spring = sized.as_ref().ok().and_then(|c| c.first()).map(|c| {
        let reach = c.zero_force_length_m + range_m[1];
        let anchor_distance_m = reach + crate::coil::fit::WIRE_CLEARANCE_M;
        let anchor = end.map(|(end, body, at, other)| {
            let link = if body == Body::Fixed { from } else { to };
            let eyelet = local(body, at);
            let (anchor_local_m, on_link) = if link >= 2 {
                // Along its link, towards the link's joint or away from it, whichever keeps the
                // anchor on the link (towards the joint where both do, or neither): where an arm
                // support's tube carries its springs.
                let l = link_length(link);
                let fits = |x: f64| (-1e-9..=l + 1e-9).contains(&x);
                let (back, ahead) = (eyelet[0] - anchor_distance_m, eyelet[0] + anchor_distance_m);
                let x = if fits(back) || !fits(ahead) { back } else { ahead };
                ([x, eyelet[1], eyelet[2]], fits(x))
            } else {
                // On the world's frame: straight on from the other end through the eyelet.
                let d = [at[0] - other[0], at[1] - other[1], at[2] - other[2]];
                let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt().max(1e-300);
                (local(body, [0, 1, 2].map(|i| at[i] + d[i] / n * anchor_distance_m)), true)
            };
            LeafAnchor { end, body: body_label(body, from, to), link, anchor_local_m, on_link }
        });
        LeafCoil {
            zfl_range_m: c.coil.zfl_range_m(),
            spring_length_range_m: [c.zero_force_length_m + range_m[0], reach],
            anchor_distance_m,
            wire_length_m: range_m[1] + crate::coil::fit::WIRE_CLEARANCE_M,
            anchor,
            sized: c.clone(),
        }
    });
    match (&spring, &sized) {
        (None, Err(err)) => warnings.push(format!("physical spring {label}: no steel spring: {err}")),
        (None, Ok(_)) => warnings.push(format!(
            "physical spring {label}: no {} spring of index 4 to 12 gives {:.1} N/m over {:.1}–{:.1} mm within its allowables",
            wire.name,
            e.k,
            range_m[0] * 1e3,
            range_m[1] * 1e3
        )),
        (Some(_), _) if end.is_none() => warnings.push(format!(
            "physical spring {label}: both its ends are on floating parts, which cannot carry a steel spring's body: \
             subdivide so that one end is on a link"
        )),
        (Some(c), _) => {
            if let Some(a) = c.anchor.as_ref().filter(|a| !a.on_link) {
                warnings.push(format!(
                    "physical spring {label}: its steel spring is {:.0} mm long at most and its anchor would lie at x = \
                     {:.0} mm, off link {} ({:.0} mm long): it does not fit along the link",
                    c.spring_length_range_m[1] * 1e3,
                    a.anchor_local_m[0] * 1e3,
                    a.link,
                    link_length(a.link) * 1e3
                ));
            }
        }
    }
    let within_zfl_range = spring.as_ref().is_some_and(|c| {
        c.zfl_range_m[0] <= range_m[0] * (1.0 + 1e-12) && range_m[1] <= c.zfl_range_m[1] * (1.0 + 1e-12)
    });
    LeafSteel { material: wire.name.clone(), spring, within_zfl_range }
}

impl LeafSteel {
    /// It can be built: sized, zero-free-length over its lengths, and anchored on a link.
    pub fn buildable(&self) -> bool {
        self.within_zfl_range && self.spring.as_ref().is_some_and(|c| c.anchor.as_ref().is_some_and(|a| a.on_link))
    }

    /// Why it cannot be built, in a few words (`None` where it can).
    pub fn fault(&self) -> Option<&'static str> {
        match &self.spring {
            None => Some("no steel spring fits"),
            Some(c) => match &c.anchor {
                None => Some("no link to anchor on (both ends float)"),
                Some(a) if !a.on_link => Some("too long for its link"),
                Some(_) if !self.within_zfl_range => Some("out of its zero-free-length range"),
                Some(_) => None,
            },
        }
    }
}

/// A warning for each limb a physical spring cuts through.
fn clearance_warnings(j: usize, clear: &[ClearanceReport], warnings: &mut Vec<String>) {
    for c in clear {
        if c.min_clearance_m < 0.0 {
            let at: Vec<String> =
                c.joints_rad.iter().enumerate().map(|(j, a)| format!("J{} {:.0}°", j + 1, a.to_degrees())).collect();
            warnings.push(format!(
                "physical spring {j}.{} cuts through the {} by {:.1} mm (at {}); {} of {} poses cut it",
                c.leaf + 1,
                c.limb,
                -c.min_clearance_m * 1e3,
                at.join(", "),
                c.poses_cutting,
                c.poses
            ));
        }
    }
}

/// Every physical spring and the virtual one in the world at a pose.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PosedSubdivision {
    /// (P, Q, k) of each physical spring.
    pub leaves: Vec<([f64; 3], [f64; 3], f64)>,
    pub virtual_spring: ([f64; 3], [f64; 3]),
}

/// The world positions of every physical spring and of the virtual one at a pose (for drawing).
pub fn posed_springs(
    design: &Design,
    tree: &Node,
    from: usize,
    to: usize,
    workspace: &Workspace,
    pose: &[f64],
) -> Result<PosedSubdivision> {
    let joints = design.linkage().links() - 1;
    let iso_ref = link_isometries(design, &workspace.reference_pose(joints));
    let (motion, _) = end_motion(design, (from, to), &iso_ref, pose);
    let leaves = tree.leaves();
    let posed = pose_leaves(&leaves, &motion)?;
    let virt = pose_leaves(&[&tree.spring], &motion)?;
    let v = |x: Vector3<f64>| [x.x, x.y, x.z];
    Ok(PosedSubdivision {
        leaves: posed.iter().map(|(p, q, k, ..)| (v(*p), v(*q), *k)).collect(),
        virtual_spring: (v(virt[0].0), v(virt[0].1)),
    })
}

/// The world axis of each limb at a pose.
pub fn limb_axes(design: &Design, limbs: &[Limb], pose: &[f64]) -> Vec<([f64; 3], [f64; 3], f64)> {
    let iso = link_isometries(design, pose);
    limbs
        .iter()
        .filter_map(|l| {
            let m = iso.get(l.link.wrapping_sub(1))?;
            Some((a3(m * p3(l.from_m)), a3(m * p3(l.to_m)), l.radius_m))
        })
        .collect()
}

/// A body's name in a design: the link it is, or the floating part.
pub fn body_label(b: Body, from: usize, to: usize) -> String {
    match b {
        Body::Fixed => format!("link {from}"),
        Body::Moving => format!("link {to}"),
        Body::Knot(i) => format!("floating {i}"),
    }
}

pub fn validate_limb(l: &Limb, links: usize) -> Result<()> {
    let bad = |m: String| Err(CoreError::Subdivision(format!("limb `{}`: {m}", l.name)));
    if l.link == 0 || l.link > links {
        return bad(format!("link {} is not in the linkage (1..{links})", l.link));
    }
    if !(l.radius_m.is_finite() && l.radius_m > 0.0 && l.radius_m <= 1e3) {
        return bad(format!(
            "radius must be a positive length of at most 1 km, got {}",
            crate::limits::show(l.radius_m)
        ));
    }
    if l.from_m.iter().chain(&l.to_m).any(|v| !crate::limits::Kind::Length.holds(*v)) {
        return bad("its axis needs finite points".into());
    }
    Ok(())
}

/// Subdivisions name existing springs (once each) and materials and build; limbs name existing
/// links; the workspace fits the linkage (what a project is checked for on load and on every
/// edit of these parts).
pub fn validate_subdivisions(
    subdivisions: &[SubdivisionSpec],
    limbs: &[Limb],
    workspace: Option<&Workspace>,
    links: usize,
    springs: usize,
    stock: Stock<'_>,
) -> Result<()> {
    let err = CoreError::Project;
    workspace.cloned().unwrap_or_default().validate(links.saturating_sub(1)).map_err(|e| err(e.to_string()))?;
    for l in limbs {
        validate_limb(l, links).map_err(|e| err(e.to_string()))?;
    }
    for (i, s) in subdivisions.iter().enumerate() {
        if s.spring == 0 || s.spring > springs {
            return Err(err(format!("subdivisions: spring {}: the model has {springs} springs", s.spring)));
        }
        if subdivisions[..i].iter().any(|o| o.spring == s.spring) {
            return Err(err(format!("subdivisions: spring {} is subdivided twice", s.spring)));
        }
        if let Some(m) = &s.material
            && !stock.materials.iter().any(|x| &x.name == m)
        {
            return Err(err(format!("subdivisions: spring {}: no material named `{m}`", s.spring)));
        }
        if let Some(w) = &s.steel {
            if s.material.is_some() {
                return Err(err(format!(
                    "subdivisions: spring {}: its physical springs are made of bands (`material`) or steel \
                     springs (`steel`): keep one",
                    s.spring
                )));
            }
            Wire::find(w, stock.wires).map_err(|e| err(format!("subdivisions: spring {}: {e}", s.spring)))?;
        }
        if !s.mount_offset_m.is_finite() {
            return Err(err(format!("subdivisions: spring {}: the mount offset must be finite", s.spring)));
        }
        if let Some(p) = &s.plan {
            // Built on a unit spring: the plan's own checks, its size and its numbers.
            let top = Element { p: [0.0; 3], q: [1.0, 0.0, 0.0], k: 1.0, p_body: Body::Fixed, q_body: Body::Moving };
            build_plan(top, p).map_err(|e| err(format!("subdivisions: spring {}: {e}", s.spring)))?;
        }
    }
    Ok(())
}
