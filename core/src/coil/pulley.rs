//! The wire and pulley that make a steel spring act as a zero-free-length spring between its
//! attachments A and B, and what a pulley of radius r > 0 changes, computed exactly.
//!
//! The layout (in the frame of A's link): the spring lies along a line of direction `axis`
//! from the pulley towards its anchor; its wire runs along that line, tangent to the pulley
//! (centre A, radius r), wraps it in the `wrap` sense and leaves tangentially to B. The wire's
//! path from where it meets the pulley to B has the length s = r φ + √(|AB|² − r²), φ the angle
//! it wraps; the wire's length is chosen so that the spring's length is L = L₀* + s − δ, so its
//! tension is T = k (s − δ) while the spring is open (s − δ ≥ F_i/k; below, the coils close and
//! the wire slackens, T = 0). With r = 0 and δ = 0 that is exactly T = k |AB| along AB. With
//! r > 0 the force on B acts along the wire's last straight run (unit vector t from its contact
//! point to B), not along AB: B's link feels −T t at B (the moment about every joint between the
//! two links is (B − J) × (−T t)); about the joints proximal to A's link the wire's forces are
//! internal and cancel. The offset δ (the wire's length) is chosen to make the joint-torque error
//! smallest in least squares over the workspace (the error is affine in δ). It may be negative
//! or larger than the wrap: it trades the tension against the force line's offset.
//!
//! A pulley with friction (a capstan coefficient μ) passes T e^(±μφ) to B, the sign by the
//! direction of motion: both are reported, as the band the rig would show going up and down.

use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result};
use crate::linkage::energy::PoseGeometry;
use crate::linkage::model::Design;
use crate::linkage::param::Param;

/// The sense in which the wire wraps the pulley (seen with the link's y axis a quarter turn
/// anticlockwise from its x axis).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Wrap {
    Anticlockwise,
    Clockwise,
}

/// The largest pulley radius taken (m).
pub const MAX_RADIUS_M: f64 = 1.0;

impl Wrap {
    pub(crate) fn sign(self) -> f64 {
        match self {
            Wrap::Anticlockwise => 1.0,
            Wrap::Clockwise => -1.0,
        }
    }
}

/// A pulley at a spring's attachment A, in the frame of A's link.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pulley {
    pub radius_m: f64,
    /// The direction from the pulley along the spring towards its anchor (rad, in A's link).
    pub axis_rad: f64,
    pub wrap: Wrap,
    /// The capstan friction coefficient μ of wire on pulley (0: a free pulley).
    #[serde(default)]
    pub friction: f64,
}

/// The wire's path from where it meets the pulley to B, in A's link frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WirePath {
    /// s = r φ + √(|AB|² − r²).
    pub length_m: f64,
    /// φ, in [0, 2π).
    pub wrap_rad: f64,
    /// Where the wire leaves the pulley, relative to A.
    pub contact_m: [f64; 2],
    /// The unit vector from the contact point to B.
    pub direction: [f64; 2],
}

impl Pulley {
    /// Checks that the radius is finite and not negative and the friction in [0, 1].
    pub fn validate(&self) -> Result<()> {
        if !(self.radius_m.is_finite() && self.radius_m >= 0.0) {
            return Err(CoreError::Coil(format!("the pulley radius must be 0 or more, got {} m", self.radius_m)));
        }
        if self.radius_m > MAX_RADIUS_M {
            return Err(CoreError::Coil(format!(
                "the pulley radius {} m is above {MAX_RADIUS_M} m: no spring's pulley is that large (the radius is in metres)",
                self.radius_m
            )));
        }
        if !(self.axis_rad.is_finite() && self.axis_rad.abs() <= 4.0 * std::f64::consts::PI) {
            return Err(CoreError::Coil(format!(
                "the spring's axis angle must be a number within ±720°, got {}°",
                self.axis_rad.to_degrees()
            )));
        }
        if !(self.friction.is_finite() && (0.0..=1.0).contains(&self.friction)) {
            return Err(CoreError::Coil(format!("the pulley friction must be 0 to 1, got {}", self.friction)));
        }
        Ok(())
    }

    /// The unit vector along the spring from the pulley towards the anchor.
    pub fn axis(&self) -> [f64; 2] {
        [self.axis_rad.cos(), self.axis_rad.sin()]
    }

    /// Where the wire from the spring meets the pulley, relative to A: on the side that makes it
    /// wrap in the pulley's sense.
    pub fn entry_m(&self) -> [f64; 2] {
        let (e, s) = (self.axis(), self.wrap.sign());
        [-s * self.radius_m * e[1], s * self.radius_m * e[0]]
    }

    /// The path to a point `b` relative to A (in A's link frame), or `None` where there is none:
    /// `b` on or inside the pulley.
    pub fn path(&self, b: [f64; 2]) -> Option<WirePath> {
        let r = self.radius_m;
        let rho = b[0].hypot(b[1]);
        if rho.is_nan() || rho <= r {
            return None;
        }
        if r == 0.0 {
            let direction = [b[0] / rho, b[1] / rho];
            // With no radius the wire turns about A by the angle between its run in (along −axis)
            // and its run out.
            let e = self.axis();
            let turn = (-(e[0] * direction[0] + e[1] * direction[1])).clamp(-1.0, 1.0).acos();
            return Some(WirePath { length_m: rho, wrap_rad: turn, contact_m: [0.0, 0.0], direction });
        }
        let sg = self.wrap.sign();
        let entry = self.entry_m();
        let beta_in = entry[1].atan2(entry[0]);
        let beta_c = b[1].atan2(b[0]) - sg * (r / rho).acos();
        let wrap = (sg * (beta_c - beta_in)).rem_euclid(std::f64::consts::TAU);
        let (sn, cs) = beta_c.sin_cos();
        let contact_m = [r * cs, r * sn];
        let direction = [-sg * sn, sg * cs];
        Some(WirePath { length_m: r * wrap + (rho * rho - r * r).sqrt(), wrap_rad: wrap, contact_m, direction })
    }
}

/// The wraps trusted: a wire that barely touches its pulley, or wraps it by more than seven
/// eighths of a turn, may leave it (the path would be another: beyond none the wire would bend
/// outwards, which a pulley cannot hold, and near a whole turn it crosses its own run).
pub const WRAP_RANGE_RAD: [f64; 2] = [0.05, 1.75 * std::f64::consts::PI];

/// The pulley for spring `spring` (1-based) whose wire turns a quarter turn at the workspace's
/// mean direction of B from A: the spring lies across AB (not along it, where it would run
/// through B's link), and the wrap stays away from none and a whole turn as the linkage moves.
pub fn default_pulley(design: &Design, spring: usize, poses: &[Vec<f64>], radius_m: f64) -> Result<Pulley> {
    let (mut sx, mut sy) = (0.0, 0.0);
    each_pose(design, spring, poses, |_, rel, _| {
        let n = rel[0].hypot(rel[1]);
        if n > 0.0 {
            sx += rel[0] / n;
            sy += rel[1] / n;
        }
    })?;
    let mean = if sx == 0.0 && sy == 0.0 { 0.0 } else { sy.atan2(sx) };
    // The wire runs in along −axis and wraps anticlockwise: with the axis a quarter turn
    // anticlockwise from B's direction it turns a quarter turn to leave towards B. Its mirror (a
    // quarter turn clockwise, wrapping clockwise) does the same on the other side of AB: of the
    // two, the one whose body keeps further from the linkage's joints, links and other
    // attachments over the workspace.
    let half = std::f64::consts::FRAC_PI_2;
    let candidates = [(mean + half, Wrap::Anticlockwise), (mean - half, Wrap::Clockwise)];
    let clear: Vec<f64> =
        candidates.iter().map(|(axis, _)| body_clearance(design, spring, poses, *axis)).collect::<Result<_>>()?;
    let (axis_rad, wrap) = if clear[1] > clear[0] + 1e-9 { candidates[1] } else { candidates[0] };
    Ok(Pulley { radius_m, axis_rad, wrap, friction: 0.0 })
}

/// The least distance between a spring's body laid from A along `axis_rad` (in A's link) and
/// what A's link carries that it could hit: the link's joints (their axles) and the other
/// springs' attachments on it (their pulleys and pins). Moving links are left out: they work in
/// planes of their own beside the springs. The body is taken from 30 mm past A (its hook and the
/// pulley) to 1.5 |AB|max, about a stock spring's length at its longest.
fn body_clearance(design: &Design, spring: usize, poses: &[Vec<f64>], axis_rad: f64) -> Result<f64> {
    let mut longest = 0.0f64;
    each_pose(design, spring, poses, |_, rel, _| longest = longest.max(rel[0].hypot(rel[1])))?;
    let (from, _) = spring_links(design, spring)?;
    let e = [axis_rad.cos(), axis_rad.sin()];
    let a = [design.get(Param::Ax(spring)), design.get(Param::Ay(spring))];
    let body = [[a[0] + 0.03 * e[0], a[1] + 0.03 * e[1]], [a[0] + 1.5 * longest * e[0], a[1] + 1.5 * longest * e[1]]];
    // In A's link: its proximal joint at the origin, its distal joint at (L, 0) (link 1, the
    // world: the first joint at the origin).
    let mut fixed = vec![[0.0, 0.0]];
    if from >= 2 {
        fixed.push([design.get(Param::L(from)), 0.0]);
    }
    for (i, s) in design.linkage().springs().iter().enumerate() {
        let j = i + 1;
        if j != spring && s.from == from {
            fixed.push([design.get(Param::Ax(j)), design.get(Param::Ay(j))]);
        }
        if s.to == from {
            fixed.push([design.get(Param::Bx(j)), design.get(Param::By(j))]);
        }
    }
    Ok(fixed.iter().map(|p| segment_distance(body, [*p, *p])).fold(f64::INFINITY, f64::min))
}

/// The least distance between two segments of the plane (0 where they cross).
fn segment_distance(s: [[f64; 2]; 2], t: [[f64; 2]; 2]) -> f64 {
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let (d1, d2) = (cross(t[0], t[1], s[0]), cross(t[0], t[1], s[1]));
    let (d3, d4) = (cross(s[0], s[1], t[0]), cross(s[0], s[1], t[1]));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0;
    }
    let to_segment = |p: [f64; 2], q: [[f64; 2]; 2]| {
        let d = [q[1][0] - q[0][0], q[1][1] - q[0][1]];
        let len2 = d[0] * d[0] + d[1] * d[1];
        let u =
            if len2 > 0.0 { (((p[0] - q[0][0]) * d[0] + (p[1] - q[0][1]) * d[1]) / len2).clamp(0.0, 1.0) } else { 0.0 };
        (p[0] - q[0][0] - u * d[0]).hypot(p[1] - q[0][1] - u * d[1])
    };
    to_segment(s[0], t).min(to_segment(s[1], t)).min(to_segment(t[0], s)).min(to_segment(t[1], s))
}

/// The links spring `spring` (1-based) of `design` joins, (from, to), or why there is none.
pub(crate) fn spring_links(design: &Design, spring: usize) -> Result<(usize, usize)> {
    let s = design.linkage().springs();
    s.get(spring.wrapping_sub(1))
        .map(|s| (s.from, s.to))
        .ok_or_else(|| CoreError::Coil(format!("spring {spring} does not exist (the design has {})", s.len())))
}

/// A world vector in the frame of a link whose x axis is `axis` (rotated by −its angle).
fn to_link(axis: [f64; 2], v: [f64; 2]) -> [f64; 2] {
    [axis[0] * v[0] + axis[1] * v[1], -axis[1] * v[0] + axis[0] * v[1]]
}

/// A link's vector in the world (rotated by its angle).
pub(crate) fn to_world(axis: [f64; 2], v: [f64; 2]) -> [f64; 2] {
    [axis[0] * v[0] - axis[1] * v[1], axis[1] * v[0] + axis[0] * v[1]]
}

/// Calls `f(geometry, B − A in A's link frame, world rotation of A's link)` at every pose.
fn each_pose(
    design: &Design,
    spring: usize,
    poses: &[Vec<f64>],
    mut f: impl FnMut(&PoseGeometry, [f64; 2], [f64; 2]),
) -> Result<()> {
    let (from, _) = spring_links(design, spring)?;
    let mut geo = PoseGeometry::default();
    for pose in poses {
        design.geometry_into(pose, &mut geo);
        let (a, b) = geo.springs[spring - 1];
        let axis = geo.frames[from - 1].axis;
        let d = [b[0] - a[0], b[1] - a[1]];
        // World → link: rotate by −(link angle).
        let rel = to_link(axis, d);
        f(&geo, rel, axis);
    }
    Ok(())
}

/// A steel spring (or springs in parallel) behind a wire and pulley, as a spring of the design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WireSpring {
    /// The rate of the group.
    pub rate_n_per_m: f64,
    /// Where it is zero-free-length: s − δ from F_i/k to F_max/k.
    pub zfl_range_m: [f64; 2],
    pub pulley: Pulley,
    /// The offset δ the wire's length gives (`None`: the one with the least torque error).
    pub offset_m: Option<f64>,
}

/// How a steel spring behind a wire and pulley pulls (the kernel, the rig and the identification
/// take it so). The wire is cut for the
/// spring as specified, so that its length is L = L₀* + e (e = s − δ the wire's extension,
/// L₀* = L_f − F_i/k of the specification): the coils open at e = F_i/k, and a spring as built
/// (rate k′, initial tension F_i′) pulls T = F_i′ + k′ (e − F_i/k) beyond, none before (the wire
/// slack). As specified, T = k e: a zero-free-length spring.
#[derive(Debug, Clone, PartialEq)]
pub struct WireLaw {
    /// The design's spring (1-based).
    pub spring: usize,
    /// The group's rate n k′.
    pub rate_n_per_m: f64,
    /// The extension at which the coils open: F_i/k of the specification.
    pub open_at_m: f64,
    /// The group's tension there, n F_i′.
    pub tension_at_open_n: f64,
    pub offset_m: f64,
    pub pulley: Pulley,
}

impl WireLaw {
    /// The wire's tension at extension `e` (0 while the coils are closed).
    #[inline]
    pub fn tension(&self, e: f64) -> f64 {
        if e < self.open_at_m { 0.0 } else { self.tension_at_open_n + self.rate_n_per_m * (e - self.open_at_m) }
    }
}

/// A wire spring at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct WireAt {
    /// s − δ: the spring's extension from its zero-force intercept.
    pub extension_m: f64,
    /// The tension passed to B (0 where the coils are closed).
    pub tension_n: f64,
    /// The wire's path from the pulley to B (in A's link).
    pub path: WirePath,
    /// Its moments about the joints, as [`Design::joint_torques_at_with`] counts them (N·m).
    pub torques_nm: Vec<f64>,
}

/// Spring `spring` (1-based) of `design` made of `ws` (its offset given; `None` is 0) at the
/// computed geometry `geo`. Refused where B is on the pulley.
pub fn wire_at(design: &Design, spring: usize, ws: &WireSpring, geo: &PoseGeometry) -> Result<WireAt> {
    let law = WireLaw {
        spring,
        rate_n_per_m: ws.rate_n_per_m,
        open_at_m: ws.zfl_range_m[0],
        tension_at_open_n: ws.rate_n_per_m * ws.zfl_range_m[0],
        offset_m: ws.offset_m.unwrap_or(0.0),
        pulley: ws.pulley,
    };
    wire_at_law(design, &law, geo)
}

/// [`wire_at`] for a spring that pulls by `law` (a spring as built, its F_i or k off the
/// specification its wire was cut for).
pub fn wire_at_law(design: &Design, law: &WireLaw, geo: &PoseGeometry) -> Result<WireAt> {
    let spring = law.spring;
    let (from, to) = spring_links(design, spring)?;
    let (a, b) = geo.springs[spring - 1];
    let axis = geo.frames[from - 1].axis;
    let d = [b[0] - a[0], b[1] - a[1]];
    let rel = to_link(axis, d);
    let p = law.pulley.path(rel).ok_or_else(|| {
        CoreError::Coil(format!("spring {spring}: B is within the pulley's radius {:.1} mm", law.pulley.radius_m * 1e3))
    })?;
    let t_w = to_world(axis, p.direction);
    let extension_m = p.length_m - law.offset_m;
    let tension_n = law.tension(extension_m);
    let torques_nm = (1..design.linkage().links())
        .map(|i| {
            if from <= i && i < to {
                let r = [b[0] - geo.joints[i - 1][0], b[1] - geo.joints[i - 1][1]];
                -tension_n * (r[0] * t_w[1] - r[1] * t_w[0])
            } else {
                0.0
            }
        })
        .collect();
    Ok(WireAt { extension_m, tension_n, path: p, torques_nm })
}

/// Adds the moments of every wire of `laws` at the pose of `geo` to `tau` (per joint, as
/// [`wire_at`] counts them): what the springs realised as steel springs contribute beside the
/// ideal ones and the bands.
pub fn add_wire_torques<'a>(
    design: &Design,
    laws: impl IntoIterator<Item = &'a WireLaw>,
    geo: &PoseGeometry,
    tau: &mut [f64],
) -> Result<()> {
    for law in laws {
        let w = wire_at_law(design, law, geo)?;
        for (t, wt) in tau.iter_mut().zip(&w.torques_nm) {
            *t += wt;
        }
    }
    Ok(())
}

/// The pulley's effect on one spring over the workspace.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PulleyReport {
    pub spring: usize,
    pub radius_m: f64,
    /// δ, the least-squares one (or the coil's own): the wire is shorter by this than the one that
    /// would make T = k s.
    pub offset_m: f64,
    /// Per joint, the largest |τ_pulley − τ_ideal| over the workspace (N·m).
    pub torque_error_nm: Vec<f64>,
    /// The same with the pulley's friction, in either direction of motion (N·m).
    pub torque_error_with_friction_nm: Vec<f64>,
    /// The ideal spring's largest joint torque, for scale (N·m).
    pub ideal_torque_nm: f64,
    /// The wrap over the workspace (rad).
    pub wrap_range_rad: [f64; 2],
    /// |AB| and the wire's path length s over the workspace.
    pub ab_range_m: [f64; 2],
    pub path_range_m: [f64; 2],
    /// Poses where the spring is closed (s − δ below F_i/k: the wire is slack) or overloaded.
    pub slack_poses: usize,
    pub overloaded_poses: usize,
    pub poses: usize,
}

/// How far B's direction from A (in A's link) turns over `poses`: a full turn less the widest
/// gap between the directions met (rad).
fn direction_sweep(design: &Design, spring: usize, poses: &[Vec<f64>]) -> Result<f64> {
    let mut angles = Vec::with_capacity(poses.len());
    each_pose(design, spring, poses, |_, rel, _| angles.push(rel[1].atan2(rel[0])))?;
    angles.sort_by(f64::total_cmp);
    let gap = angles
        .windows(2)
        .map(|w| w[1] - w[0])
        .chain(angles.first().zip(angles.last()).map(|(a, b)| a + std::f64::consts::TAU - b))
        .fold(0.0, f64::max);
    Ok(std::f64::consts::TAU - gap)
}

/// The torque error of `spring` (1-based) of `design` made of `ws` over `poses`: the offset δ
/// that makes it least, and the largest error per joint. Refused where the wire has no path at
/// some pose (B on the pulley) or wraps outside [`WRAP_RANGE_RAD`].
pub fn pulley_error(design: &Design, spring: usize, ws: &WireSpring, poses: &[Vec<f64>]) -> Result<PulleyReport> {
    ws.pulley.validate()?;
    if !(ws.rate_n_per_m.is_finite() && ws.rate_n_per_m > 0.0) {
        return Err(CoreError::Coil(format!("the rate must be a positive number, got {} N/m", ws.rate_n_per_m)));
    }
    let (from, to) = spring_links(design, spring)?;
    let joints = design.linkage().links() - 1;
    let k = ws.rate_n_per_m;
    let cross = |r: [f64; 2], f: [f64; 2]| r[0] * f[1] - r[1] * f[0];
    // Per pose: the path, |AB|, the wrap, the ideal force and the wire's direction, and the moment
    // arms about the joints between the links.
    struct At {
        s: f64,
        ab: f64,
        wrap: f64,
        /// k (B − A) and −k t (world), and B − J_i per joint.
        ideal_f: [f64; 2],
        t_w: [f64; 2],
        arms: Vec<[f64; 2]>,
    }
    let mut at = Vec::with_capacity(poses.len());
    let mut bad: Option<String> = None;
    let (mut ab_lo, mut ab_hi) = (f64::INFINITY, 0.0f64);
    if ws.pulley.radius_m > 0.0 {
        let sweep = direction_sweep(design, spring, poses)?;
        if sweep > WRAP_RANGE_RAD[1] - WRAP_RANGE_RAD[0] {
            return Err(CoreError::Coil(format!(
                "spring {spring}: B turns {:.0}° about A over the workspace, more than a wire over a pulley can follow \
                 ({:.0}° to {:.0}° of wrap): no axis of the spring serves; a narrower workspace, or a pulley of \
                 radius 0 (the ideal)",
                sweep.to_degrees(),
                WRAP_RANGE_RAD[0].to_degrees(),
                WRAP_RANGE_RAD[1].to_degrees()
            )));
        }
    }
    each_pose(design, spring, poses, |geo, rel, axis| {
        if bad.is_some() {
            return;
        }
        let ab = rel[0].hypot(rel[1]);
        ab_lo = ab_lo.min(ab);
        ab_hi = ab_hi.max(ab);
        let Some(p) = ws.pulley.path(rel) else {
            bad = Some(format!(
                "B is {:.1} mm from A, within the pulley's radius {:.1} mm, at a pose",
                ab * 1e3,
                ws.pulley.radius_m * 1e3
            ));
            return;
        };
        if ws.pulley.radius_m > 0.0 && !(WRAP_RANGE_RAD[0]..=WRAP_RANGE_RAD[1]).contains(&p.wrap_rad) {
            bad = Some(format!(
                "the wire wraps the pulley {:.1}° at a pose, outside {:.0}° to {:.0}° (it may leave the pulley \
                 there): turn the spring's axis",
                p.wrap_rad.to_degrees(),
                WRAP_RANGE_RAD[0].to_degrees(),
                WRAP_RANGE_RAD[1].to_degrees()
            ));
            return;
        }
        let (a, b) = geo.springs[spring - 1];
        let t_w = to_world(axis, p.direction);
        let arms = (1..=joints)
            .map(|i| {
                if from <= i && i < to { [b[0] - geo.joints[i - 1][0], b[1] - geo.joints[i - 1][1]] } else { [0.0; 2] }
            })
            .collect();
        at.push(At {
            s: p.length_m,
            ab,
            wrap: p.wrap_rad,
            ideal_f: [-k * (b[0] - a[0]), -k * (b[1] - a[1])],
            t_w,
            arms,
        });
    })?;
    if let Some(why) = bad {
        return Err(CoreError::Coil(format!("spring {spring}: {why}")));
    }
    if at.is_empty() {
        return Err(CoreError::Coil("no pose to evaluate".into()));
    }
    // The wire's offset δ with the least torque error in least squares over the workspace:
    // Δτ_i = (B − J_i) × (−k (s − δ) t + k (B − A)) = a_i + δ b_i is affine in δ.
    let (mut num, mut den) = (0.0, 0.0);
    for p in &at {
        for r in &p.arms {
            let a = cross(*r, [-k * p.s * p.t_w[0] - p.ideal_f[0], -k * p.s * p.t_w[1] - p.ideal_f[1]]);
            let b = cross(*r, [k * p.t_w[0], k * p.t_w[1]]);
            num += a * b;
            den += b * b;
        }
    }
    let mean_wrap = at.iter().map(|p| p.s - p.ab).sum::<f64>() / at.len() as f64;
    let offset_m = ws.offset_m.unwrap_or(if den > 0.0 { -num / den } else { mean_wrap });
    let [zlo, zhi] = ws.zfl_range_m;
    let mu = ws.pulley.friction;
    let mut err = vec![0.0f64; joints];
    let mut err_f = vec![0.0f64; joints];
    let (mut ideal, mut slack, mut over) = (0.0f64, 0, 0);
    let (mut w_lo, mut w_hi, mut s_lo, mut s_hi) = (f64::INFINITY, 0.0f64, f64::INFINITY, 0.0f64);
    for p in &at {
        w_lo = w_lo.min(p.wrap);
        w_hi = w_hi.max(p.wrap);
        s_lo = s_lo.min(p.s);
        s_hi = s_hi.max(p.s);
        let ext = p.s - offset_m;
        let tension = if ext < zlo {
            slack += 1;
            0.0
        } else {
            if ext > zhi {
                over += 1;
            }
            k * ext
        };
        for (i, r) in p.arms.iter().enumerate() {
            let ideal_i = cross(*r, p.ideal_f);
            ideal = ideal.max(ideal_i.abs());
            let real = |t: f64| cross(*r, [-t * p.t_w[0], -t * p.t_w[1]]);
            err[i] = err[i].max((real(tension) - ideal_i).abs());
            let (up, down) = (tension * (mu * p.wrap).exp(), tension * (-mu * p.wrap).exp());
            err_f[i] = err_f[i].max((real(up) - ideal_i).abs()).max((real(down) - ideal_i).abs());
        }
    }
    Ok(PulleyReport {
        spring,
        radius_m: ws.pulley.radius_m,
        offset_m,
        torque_error_nm: err,
        torque_error_with_friction_nm: err_f,
        ideal_torque_nm: ideal,
        wrap_range_rad: [w_lo, w_hi],
        ab_range_m: [ab_lo, ab_hi],
        path_range_m: [s_lo, s_hi],
        slack_poses: slack,
        overloaded_poses: over,
        poses: at.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The path by brute force: the contact point searched along the circle in the wrap's sense
    /// from where the wire meets it (a fine grid, then bisection), the first where the straight
    /// run to B stops cutting into the pulley and leaves along its tangent in the wrap's sense
    /// (a taut wire cannot bend outwards off a pulley); the length the arc plus the run.
    fn brute_length(p: &Pulley, b: [f64; 2]) -> f64 {
        let (r, sg) = (p.radius_m, p.wrap.sign());
        let entry = p.entry_m();
        let beta_in = entry[1].atan2(entry[0]);
        let at = |phi: f64| {
            let beta = beta_in + sg * phi;
            let c = [r * beta.cos(), r * beta.sin()];
            let d = [b[0] - c[0], b[1] - c[1]];
            // Outward part of the run (< 0: it cuts into the pulley), and its part along the
            // wrap's tangent.
            (d[0] * c[0] + d[1] * c[1], sg * (-c[1] * d[0] + c[0] * d[1]), r * phi + d[0].hypot(d[1]))
        };
        let n = 200_000;
        let h = std::f64::consts::TAU / n as f64;
        for i in 0..n {
            let (lo, hi) = (i as f64 * h, (i + 1) as f64 * h);
            let (o0, _, _) = at(lo);
            let (o1, along, _) = at(hi);
            if o0 < 0.0 && o1 >= 0.0 && along > 0.0 {
                let (mut lo, mut hi) = (lo, hi);
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if at(mid).0 < 0.0 { lo = mid } else { hi = mid }
                }
                return at(hi).2;
            }
        }
        f64::NAN
    }

    #[test]
    fn the_path_is_the_shortest_wrap_and_reduces_to_ab_without_a_radius() {
        let mut rng = crate::math::rng::Rng::new(11);
        for _ in 0..40 {
            let p = Pulley {
                radius_m: 0.005 + 0.02 * rng.uniform(),
                axis_rad: rng.range(-3.0, 3.0),
                wrap: if rng.uniform() < 0.5 { Wrap::Anticlockwise } else { Wrap::Clockwise },
                friction: 0.0,
            };
            let b = [rng.range(-0.3, 0.3), rng.range(-0.3, 0.3)];
            let Some(path) = p.path(b) else { continue };
            let brute = brute_length(&p, b);
            assert!((path.length_m - brute).abs() < 1e-9, "{} vs {brute} ({p:?}, {b:?})", path.length_m);
            // The last run is tangent and points at B.
            let c = path.contact_m;
            let d = [b[0] - c[0], b[1] - c[1]];
            let dn = d[0].hypot(d[1]);
            assert!((d[0] / dn - path.direction[0]).abs() < 1e-12 && (d[1] / dn - path.direction[1]).abs() < 1e-12);
            assert!((c[0] * d[0] + c[1] * d[1]).abs() < 1e-12);
        }
        let p0 = Pulley { radius_m: 0.0, axis_rad: 0.3, wrap: Wrap::Anticlockwise, friction: 0.0 };
        let path = p0.path([0.3, 0.4]).unwrap();
        assert!((path.length_m - 0.5).abs() < 1e-15 && (path.direction[0] - 0.6).abs() < 1e-15);
        assert!(p0.path([0.0, 0.0]).is_none());
    }

    /// The pulley spring's joint torques against a brute-force simulation: the energy
    /// ½ k (s − δ)² with s by the brute-force path, differentiated numerically over the joint
    /// angles, on the arm support; and no error without a radius.
    #[test]
    fn the_torque_error_is_the_geometry_by_brute_force() {
        let p = crate::io::examples::example("arm-support").unwrap();
        let d = crate::balanced::Balanced::from_project(&p).unwrap().design().clone();
        let ws = p.workspace.clone().unwrap();
        let poses = ws.poses(2);
        let k = d.get(crate::Param::K(1));
        let pulley = default_pulley(&d, 1, &poses, 0.02).unwrap();
        let spring = WireSpring { rate_n_per_m: k, zfl_range_m: [0.0, 10.0], pulley, offset_m: None };
        let rep = pulley_error(&d, 1, &spring, &poses).unwrap();
        assert_eq!(rep.slack_poses + rep.overloaded_poses, 0);
        // The wrap is about a quarter turn, as the default layout intends.
        let q = std::f64::consts::FRAC_PI_2;
        assert!(rep.wrap_range_rad[0] > q - 0.7 && rep.wrap_range_rad[1] < q + 0.7, "{:?}", rep.wrap_range_rad);
        // Brute force: τ_i = −∂U/∂φ_i, U = ½ k (s − δ)² with s the brute-force path; the error
        // is the difference from the ideal spring's −∂(½ k |AB|²)/∂φ_i. Pose by pose, with the
        // report's δ, against the report of that pose alone.
        let energy = |pose: &[f64], brute: bool| {
            let mut geo = PoseGeometry::default();
            d.geometry_into(pose, &mut geo);
            let (a, b) = geo.springs[0];
            let ab = [b[0] - a[0], b[1] - a[1]];
            let e = if brute { brute_length(&pulley, ab) - rep.offset_m } else { ab[0].hypot(ab[1]) };
            0.5 * k * e * e
        };
        let fixed = WireSpring { offset_m: Some(rep.offset_m), ..spring };
        let mut largest = [0.0f64; 2];
        for pose in poses.iter().step_by(23) {
            let at = pulley_error(&d, 1, &fixed, std::slice::from_ref(pose)).unwrap();
            for j in 0..2 {
                // A pose is the links' absolute angles: joint j turns every link after it.
                let h = 1e-5;
                let (mut up, mut dn) = (pose.clone(), pose.clone());
                up[j..].iter_mut().for_each(|a| *a += h);
                dn[j..].iter_mut().for_each(|a| *a -= h);
                let tau = |brute| -(energy(&up, brute) - energy(&dn, brute)) / (2.0 * h);
                let brute = (tau(true) - tau(false)).abs();
                assert!(
                    (brute - at.torque_error_nm[j]).abs() < 1e-6,
                    "joint {}: {brute} vs {}",
                    j + 1,
                    at.torque_error_nm[j]
                );
                largest[j] = largest[j].max(brute);
            }
        }
        for (l, e) in largest.iter().zip(&rep.torque_error_nm) {
            assert!(*l <= e + 1e-6);
        }
        assert!(rep.torque_error_nm[0] > 1e-4 && rep.torque_error_nm[0] < 0.2 * rep.ideal_torque_nm, "{rep:?}");
        // Without a radius there is no error, and no offset.
        let zero = WireSpring { pulley: Pulley { radius_m: 0.0, ..pulley }, ..spring };
        let rep0 = pulley_error(&d, 1, &zero, &poses).unwrap();
        assert!(rep0.offset_m.abs() < 1e-12 && rep0.torque_error_nm.iter().all(|e| *e < 1e-9), "{rep0:?}");
        // Friction widens it; a pulley around B is refused.
        let rough = WireSpring { pulley: Pulley { friction: 0.1, ..pulley }, ..spring };
        let rep_f = pulley_error(&d, 1, &rough, &poses).unwrap();
        assert!(rep_f.torque_error_with_friction_nm[0] > rep_f.torque_error_nm[0]);
        let huge = WireSpring { pulley: Pulley { radius_m: 0.25, ..pulley }, ..spring };
        assert!(pulley_error(&d, 1, &huge, &poses).unwrap_err().to_string().contains("within the pulley"));
    }
}
