//! The independent energy check: potential energy computed straight from the geometry
//! (½k|B−A|² per spring + m·g·y per centre of mass) at many random poses, with no use of K_t.
//!
//! A balanced design has the same energy in every pose, so the spread (max − min) over the
//! poses is zero up to rounding. The residual joint torques are computed from the forces
//! (moments about each joint of everything distal to it), again without K_t.

use serde::{Deserialize, Serialize};

use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::math::rng::Rng;

/// Default number of random poses for the energy check.
pub const DEFAULT_POSES: usize = 512;

/// A spread below `ENERGY_REL_TOL · energy_scale` (plus a femtojoule floor) counts as balanced.
pub const ENERGY_REL_TOL: f64 = 1e-9;
pub const ENERGY_ABS_TOL_J: f64 = 1e-15;

/// A pose: the absolute angle (rad) of every moving link 2..n, measured from global x.
pub type Pose = [f64];

/// World coordinates of one pose's points.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PoseGeometry {
    /// Joints J1..J(n−1) (J1 is the origin); `joints[i-1]` is J_i, the distal joint of link i
    /// (for i ≥ 2) and the proximal joint of link i+1.
    pub joints: Vec<[f64; 2]>,
    /// Tip of the last link (its distal end).
    pub tip: [f64; 2],
    /// Centre of mass of each moving link 2..n (index u−2).
    pub centres: Vec<[f64; 2]>,
    /// Attachment points (A on the proximal link, B on the distal link) of each spring.
    pub springs: Vec<([f64; 2], [f64; 2])>,
    /// Every link's frame, link 1 (the world) first: `frames[u - 1]` is link u's.
    pub frames: Vec<Frame>,
}

/// A link's frame at a pose: the origin (its proximal joint; the world's origin for link 1) and
/// the unit axis along the link. A point (x, y) of the link's coordinates is at
/// origin + x·axis + y·R·axis, R the quarter turn. The one place frames and world points are
/// computed: the energy check, the drawing, the editor and the tolerance analysis use it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Frame {
    pub origin: [f64; 2],
    pub axis: [f64; 2],
}

impl Frame {
    pub const WORLD: Frame = Frame { origin: [0.0, 0.0], axis: [1.0, 0.0] };

    /// The frame at `origin` turned by `angle_rad`.
    pub fn at(origin: [f64; 2], angle_rad: f64) -> Frame {
        Frame { origin, axis: [angle_rad.cos(), angle_rad.sin()] }
    }

    /// A point of the link's coordinates in the world.
    pub fn to_world(&self, local: [f64; 2]) -> [f64; 2] {
        let (o, e) = (self.origin, self.axis);
        [o[0] + local[0] * e[0] - local[1] * e[1], o[1] + local[0] * e[1] + local[1] * e[0]]
    }

    /// A world point in the link's coordinates.
    pub fn to_local(&self, world: [f64; 2]) -> [f64; 2] {
        let (o, e) = (self.origin, self.axis);
        let d = [world[0] - o[0], world[1] - o[1]];
        [d[0] * e[0] + d[1] * e[1], -d[0] * e[1] + d[1] * e[0]]
    }
}

/// Energies of one pose.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PoseEnergy {
    pub spring_j: f64,
    pub gravity_j: f64,
}

impl PoseEnergy {
    pub fn total_j(&self) -> f64 {
        self.spring_j + self.gravity_j
    }
}

/// Result of the energy check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnergyReport {
    /// max − min of the total potential energy over the poses (J).
    pub energy_spread: f64,
    /// The size of the energy terms: the largest over the poses of Σ|spring energy| +
    /// Σ|m g y| (J). The spread is judged against it.
    pub energy_scale: f64,
    /// Largest residual joint torque over poses and joints (N·m).
    pub max_joint_torque: f64,
    /// Largest residual torque per joint J1..J(n−1) (N·m).
    pub joint_torques: Vec<f64>,
    /// Number of poses checked.
    pub poses: usize,
    /// Whether the spread is within tolerance.
    pub balanced: bool,
}

impl Design {
    /// Forward kinematics: joints, centres of mass and spring attachments in world coordinates.
    /// `pose` holds the absolute angle of links 2..n.
    pub fn geometry(&self, pose: &Pose) -> PoseGeometry {
        let mut geo = PoseGeometry::default();
        self.geometry_into(pose, &mut geo);
        geo
    }

    /// [`Design::geometry`] into an existing value (no allocation once it has grown).
    pub fn geometry_into(&self, pose: &Pose, geo: &mut PoseGeometry) {
        let n = self.linkage().links();
        geo.joints.clear();
        geo.centres.clear();
        geo.springs.clear();
        geo.frames.clear();
        geo.joints.push([0.0, 0.0]);
        geo.frames.push(Frame::WORLD);
        let mut j = [0.0, 0.0];
        for u in 2..=n {
            let frame = Frame::at(j, pose[u - 2]);
            geo.frames.push(frame);
            geo.centres.push(frame.to_world([self.get(Param::Sx(u)), self.get(Param::Sy(u))]));
            j = frame.to_world([self.get(Param::L(u)), 0.0]);
            if u < n {
                geo.joints.push(j);
            }
        }
        geo.tip = j;
        for (i, s) in self.linkage().springs().iter().enumerate() {
            let sp = i + 1;
            let a = geo.frames[s.from - 1].to_world([self.get(Param::Ax(sp)), self.get(Param::Ay(sp))]);
            let b = geo.frames[s.to - 1].to_world([self.get(Param::Bx(sp)), self.get(Param::By(sp))]);
            geo.springs.push((a, b));
        }
    }

    /// Spring and gravity potential energy at a pose (J), from the geometry alone.
    pub fn pose_energy(&self, pose: &Pose) -> PoseEnergy {
        let geo = self.geometry(pose);
        self.energy_of(&geo).0
    }

    /// Energy and the energy scale (Σ of absolute terms) of a computed geometry.
    fn energy_of(&self, geo: &PoseGeometry) -> (PoseEnergy, f64) {
        let g = self.get(Param::G);
        let mut e = PoseEnergy::default();
        let mut scale = 0.0;
        for (i, (a, b)) in geo.springs.iter().enumerate() {
            let k = self.get(Param::K(i + 1));
            let d2 = (b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2);
            let es = 0.5 * k * d2;
            e.spring_j += es;
            scale += es.abs();
        }
        for (i, c) in geo.centres.iter().enumerate() {
            let eg = self.get(Param::M(i + 2)) * g * c[1];
            e.gravity_j += eg;
            scale += eg.abs();
        }
        (e, scale)
    }

    /// Residual joint torques at a pose (N·m): the net moment about joint J_i of the gravity
    /// and spring forces acting on links i+1..n. Zero in every pose for a balanced design.
    pub fn joint_torques(&self, pose: &Pose) -> Vec<f64> {
        let geo = self.geometry(pose);
        self.torques_of(&geo)
    }

    /// τ_i = Σ (r − J_i) × F over the forces on links i+1..n = Σ r × F − J_i × Σ F, so each
    /// force enters through running sums over the joints it acts across: O(links + springs).
    fn torques_of(&self, geo: &PoseGeometry) -> Vec<f64> {
        let mut scratch = (Vec::new(), Vec::new());
        let mut out = Vec::new();
        self.torques_into(geo, &mut scratch, &mut out);
        out
    }

    fn torques_into(&self, geo: &PoseGeometry, scratch: &mut (Vec<f64>, Vec<[f64; 2]>), out: &mut Vec<f64>) {
        // Ideal zero-free-length springs: the tension is k·L (the force −k(B − A) on B).
        let ideal = |j: usize, _l: f64, a: [f64; 2], b: [f64; 2]| {
            let k = self.get(Param::K(j));
            Ok::<_, std::convert::Infallible>([-k * (b[0] - a[0]), -k * (b[1] - a[1])])
        };
        let Ok(()) = self.moments_into(geo, true, ideal, scratch, out);
    }

    /// The springs' torques about every joint at a pose (N·m) with each spring's tension given
    /// by `tension(j, length_m)` (a band's law, say) instead of k·L; no gravity.
    pub fn spring_torques_with<E>(
        &self,
        pose: &Pose,
        tension: impl Fn(usize, f64) -> Result<f64, E>,
    ) -> Result<Vec<f64>, E> {
        let geo = self.geometry(pose);
        let force = |j: usize, l: f64, a: [f64; 2], b: [f64; 2]| -> Result<[f64; 2], E> {
            let t = tension(j, l)?;
            Ok(if l > 0.0 { [-t * (b[0] - a[0]) / l, -t * (b[1] - a[1]) / l] } else { [0.0, 0.0] })
        };
        let mut out = Vec::new();
        self.moments_into(&geo, false, force, &mut (Vec::new(), Vec::new()), &mut out)?;
        Ok(out)
    }

    /// The residual joint torques at a computed geometry (N·m; gravity included) with each
    /// spring's tension given by `tension(j, length_m)`, into `out` (reusing `scratch`): the
    /// real law's balance where springs are bands.
    pub fn joint_torques_at_with(
        &self,
        geo: &PoseGeometry,
        tension: impl Fn(usize, f64) -> f64,
        scratch: &mut (Vec<f64>, Vec<[f64; 2]>),
        out: &mut Vec<f64>,
    ) {
        let force = |j: usize, l: f64, a: [f64; 2], b: [f64; 2]| -> Result<[f64; 2], std::convert::Infallible> {
            let t = tension(j, l);
            Ok(if l > 0.0 { [-t * (b[0] - a[0]) / l, -t * (b[1] - a[1]) / l] } else { [0.0, 0.0] })
        };
        let Ok(()) = self.moments_into(geo, true, force, scratch, out);
    }

    /// τ_i about every joint of the weights (with `gravity`) and of the spring forces
    /// `spring_force(j, length, A, B)` on B.
    fn moments_into<E>(
        &self,
        geo: &PoseGeometry,
        gravity: bool,
        spring_force: impl Fn(usize, f64, [f64; 2], [f64; 2]) -> Result<[f64; 2], E>,
        scratch: &mut (Vec<f64>, Vec<[f64; 2]>),
        out: &mut Vec<f64>,
    ) -> Result<(), E> {
        let n = self.linkage().links();
        let g = self.get(Param::G);
        let cross = |r: [f64; 2], f: [f64; 2]| r[0] * f[1] - r[1] * f[0];
        // Difference arrays over joints 1..n−1 (index i−1, one extra slot): moment and force.
        let (dm, df) = scratch;
        dm.clear();
        dm.resize(n, 0.0);
        df.clear();
        df.resize(n, [0.0, 0.0]);
        let mut add = |lo: usize, hi: usize, r: [f64; 2], f: [f64; 2]| {
            // The force acts across joints lo..hi−1 (1-based).
            let m = cross(r, f);
            dm[lo - 1] += m;
            dm[hi - 1] -= m;
            df[lo - 1] = [df[lo - 1][0] + f[0], df[lo - 1][1] + f[1]];
            df[hi - 1] = [df[hi - 1][0] - f[0], df[hi - 1][1] - f[1]];
        };
        // The weight of link u acts across every joint proximal to it: J1..J(u−1).
        if gravity {
            for u in 2..=n {
                add(1, u, geo.centres[u - 2], [0.0, -self.get(Param::M(u)) * g]);
            }
        }
        // A spring pulls its distal attachment B back towards A across joints from..to−1.
        for (j, (s, (a, b))) in self.linkage().springs().iter().zip(&geo.springs).enumerate() {
            let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            add(s.from, s.to, *b, spring_force(j + 1, l, *a, *b)?);
        }
        let (mut m, mut f) = (0.0, [0.0, 0.0]);
        out.clear();
        out.extend((1..n).map(|i| {
            m += dm[i - 1];
            f = [f[0] + df[i - 1][0], f[1] + df[i - 1][1]];
            m - cross(geo.joints[i - 1], f)
        }));
        Ok(())
    }

    /// The independent energy check at `poses` random poses (deterministic seed).
    pub fn energy_check_with(&self, poses: usize, seed: u64) -> EnergyReport {
        let n = self.linkage().links();
        let mut rng = Rng::new(seed);
        let mut pose = vec![0.0; n - 1];
        let (mut lo, mut hi, mut scale) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
        let mut torques = vec![0.0f64; n - 1];
        let mut geo = PoseGeometry::default();
        let mut scratch = (Vec::new(), Vec::new());
        let mut at_pose = Vec::new();
        for _ in 0..poses.max(1) {
            for th in pose.iter_mut() {
                *th = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
            }
            self.geometry_into(&pose, &mut geo);
            let (e, s) = self.energy_of(&geo);
            lo = lo.min(e.total_j());
            hi = hi.max(e.total_j());
            scale = scale.max(s);
            self.torques_into(&geo, &mut scratch, &mut at_pose);
            for (t, ti) in torques.iter_mut().zip(&at_pose) {
                *t = t.max(ti.abs());
            }
        }
        let spread = hi - lo;
        let max_t = torques.iter().copied().fold(0.0, f64::max);
        EnergyReport {
            energy_spread: spread,
            energy_scale: scale,
            max_joint_torque: max_t,
            joint_torques: torques,
            poses: poses.max(1),
            balanced: spread.is_finite() && spread <= ENERGY_REL_TOL * scale + ENERGY_ABS_TOL_J,
        }
    }

    /// The independent energy check at [`DEFAULT_POSES`] random poses.
    pub fn energy_check(&self) -> EnergyReport {
        self.energy_check_with(DEFAULT_POSES, 0x005e_edb4_1ace)
    }
}
