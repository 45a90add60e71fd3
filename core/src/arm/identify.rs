//! From the rig back to the design: the parameters of the built prototype identified from its
//! rig readings by least squares, with standard errors, 95 % intervals and correlations; a
//! friction force per measurement set (down runs read low, up runs high) so that friction does
//! not bias the rest; which parameters the readings cannot tell apart (the Jacobian's rank and
//! condition, and the combinations they do determine); and the adjustment that re-balances the
//! prototype as built.
//!
//! The model is the statics behind the rig's lines: the springs' torques about the shoulder and
//! the elbow of the arm-as-linkage (ideal zero-free-length springs) turned into the rig forces,
//! less the rig structure's weight. The unknowns are scaled by their starting values, so the
//! Jacobian's columns are (locally) derivatives with respect to the logarithms: a null direction
//! (1, −1) of k and d means the readings see k·d only.

use std::collections::BTreeMap;

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::arm::design::{ArmDesign, ArmParam, Rig};
use crate::arm::rig::{RigPoint, forces_from_torques, linkage_pose};
use crate::bands::material::{Material, SpringBands};
use crate::coil::pulley::WireLaw;
use crate::error::{CoreError, Result};
use crate::linkage::model::Design;
use crate::linkage::param::Param;

/// What may be identified: an arm parameter, the rig structure's mass (`ms`) or centre (`ss`),
/// how far a spring's world attachment moves with the elevation (`shift_top`, `shift_bottom`:
/// its effective height is the nominal plus a·(π/2 − φ3), a in m/rad — a knot that rides up a
/// cylinder as the spring turns), and for a spring made of bands a scale on the band law
/// (`band_scale_top`, `band_scale_bottom`: the bands pull that many times their characterised
/// force) and its mount offset (`mount_offset_top`, `mount_offset_bottom`, m: the band's length is
/// the spring's plus the offset).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Arm(ArmParam),
    RigMass,
    RigCentre,
    /// Spring 1 (top) or 2 (bottom).
    Shift(usize),
    BandScale(usize),
    MountOffset(usize),
    /// A steel spring's initial tension F_i (each spring of its group, N; `initial_tension_top`)
    /// and rate k (`coil_rate_top`, N/m), as built, behind the wire cut for its specification.
    InitialTension(usize),
    CoilRate(usize),
    /// A spring parameter of the arm-as-linkage itself (`ax1`, `ay2`, `bx1`, `by2`, `k1`, …): one
    /// attachment or one spring's stiffness apart from the arm's parameterisation.
    Linkage(Param),
}

/// A spring of the arm made of rubber bands, as the identification models it: tension =
/// scale · bands · F_band(length + mount offset), with the material's fitted law.
#[derive(Debug, Clone)]
pub struct BandedSpring {
    /// 1 (top) or 2 (bottom).
    pub spring: usize,
    pub bands: u32,
    pub mount_offset_m: f64,
    pub material: Material,
}

impl BandedSpring {
    /// The project's banded springs with their materials; an error names a missing or unfitted
    /// material.
    pub fn from_project(materials: &[Material], bands: &[SpringBands]) -> Result<Vec<BandedSpring>> {
        bands
            .iter()
            .map(|sb| {
                let m = materials
                    .iter()
                    .find(|m| m.name == sb.material)
                    .ok_or_else(|| CoreError::Fit(format!("no material named `{}`", sb.material)))?;
                if m.result.is_none() {
                    return Err(CoreError::Fit(format!("material `{}` is not fitted", m.name)));
                }
                if !(1..=2).contains(&sb.spring) {
                    return Err(CoreError::Arm(format!("the arm has springs 1 and 2, not {}", sb.spring)));
                }
                Ok(BandedSpring {
                    spring: sb.spring,
                    bands: sb.bands,
                    mount_offset_m: sb.mount_offset_m,
                    material: m.clone(),
                })
            })
            .collect()
    }
}

/// The prototype as the model sees it: the arm, the rig, the attachments' shifts (m/rad) and,
/// per spring, the band law's scale and the mount offset (m; used where the spring is banded).
#[derive(Debug, Clone)]
struct Built {
    arm: ArmDesign,
    rig: Rig,
    shift: [f64; 2],
    band_scale: [f64; 2],
    mount_offset_m: [f64; 2],
    /// Linkage parameters set apart from the arm's (targets of [`Target::Linkage`]).
    linkage: Vec<(Param, f64)>,
    /// The steel springs as built: each one's law and how many pull side by side.
    wires: Vec<(WireLaw, f64)>,
}

impl Built {
    /// Spring `j`'s steel spring as built.
    fn wire(&self, j: usize) -> Result<&(WireLaw, f64)> {
        self.wires.iter().find(|(w, _)| w.spring == j).ok_or_else(|| not_steel(j))
    }

    fn wire_mut(&mut self, j: usize) -> Result<&mut (WireLaw, f64)> {
        self.wires.iter_mut().find(|(w, _)| w.spring == j).ok_or_else(|| not_steel(j))
    }

    /// The arm-as-linkage with the linkage parameters set apart.
    fn linkage(&self) -> Result<Design> {
        let (mut d, _) = self.arm.as_linkage()?;
        for (p, v) in &self.linkage {
            d.set(*p, *v)?;
        }
        Ok(d)
    }
}

fn not_steel(j: usize) -> CoreError {
    CoreError::Arm(format!("the {} spring is not a steel spring in the project", spring_name(j)))
}

/// An identified parameter shown as a person reads it, by its name: lengths in millimetres
/// (the shifts per radian), masses in kilograms, stiffnesses and rates in N/m, initial tensions in
/// newtons, α in degrees, the band scales as ratios (`×1.020`).
pub fn show_value(name: &str, v: f64) -> String {
    use crate::units::Unit;
    match name {
        "d" | "b" | "c" | "L" | "s1" | "s2" | "ss" | "mount_offset_top" | "mount_offset_bottom" => Unit::Length.show(v),
        "shift_top" | "shift_bottom" => format!("{}/rad", Unit::Length.show(v)),
        "band_scale_top" | "band_scale_bottom" => format!("×{}", Unit::Ratio.number(v)),
        "initial_tension_top" | "initial_tension_bottom" => Unit::Force.show(v),
        "m1" | "m2" | "ms" => Unit::Mass.show(v),
        "alpha" => Unit::Angle.show(v),
        "f" => Unit::Ratio.number(v),
        n if n.starts_with('k') || n.starts_with("coil_rate") => Unit::Stiffness.show(v),
        n if n.starts_with('a') || n.starts_with('b') => Unit::Length.show(v),
        _ => Unit::Plain.show(v),
    }
}

/// The arm's spring `j` in words: 1 is the top spring, 2 the bottom one.
pub fn spring_name(j: usize) -> &'static str {
    if j == 1 { "top" } else { "bottom" }
}

impl Target {
    pub fn parse(s: &str) -> Result<Target> {
        match s.trim() {
            "ms" => Ok(Target::RigMass),
            "ss" => Ok(Target::RigCentre),
            "shift_top" => Ok(Target::Shift(1)),
            "shift_bottom" => Ok(Target::Shift(2)),
            "band_scale_top" => Ok(Target::BandScale(1)),
            "band_scale_bottom" => Ok(Target::BandScale(2)),
            "mount_offset_top" => Ok(Target::MountOffset(1)),
            "mount_offset_bottom" => Ok(Target::MountOffset(2)),
            "initial_tension_top" => Ok(Target::InitialTension(1)),
            "initial_tension_bottom" => Ok(Target::InitialTension(2)),
            "coil_rate_top" => Ok(Target::CoilRate(1)),
            "coil_rate_bottom" => Ok(Target::CoilRate(2)),
            n if n.parse::<ArmParam>().is_err() && n.parse::<Param>().is_ok() => {
                let p: Param = n.parse()?;
                match p {
                    Param::Ax(j) | Param::Ay(j) | Param::Bx(j) | Param::By(j) | Param::K(j) if (1..=2).contains(&j) => {
                        Ok(Target::Linkage(p))
                    }
                    _ => Err(CoreError::Arm(format!(
                        "`{n}`: of the arm-as-linkage, the springs' ax, ay, bx, by and k (1 top, 2 bottom) may be fitted; the rest by their arm names (d, b, c, f, k, L, s1, s2, m1, m2)"
                    ))),
                }
            }
            n => {
                let p: ArmParam = n.parse().map_err(|_| {
                    CoreError::Arm(format!(
                        "`{n}` cannot be identified: expected one of the arm's d, b, c, f, k, L, s1, s2, m1, m2, the \
                         rig's ms, ss, the arm-as-linkage springs' ax1, ay1, bx1, by1, k1 (and 2), shift_top|bottom, \
                         band_scale_top|bottom, mount_offset_top|bottom, initial_tension_top|bottom or \
                         coil_rate_top|bottom"
                    ))
                })?;
                if matches!(p, ArmParam::G | ArmParam::Alpha) {
                    return Err(CoreError::Arm(format!(
                        "`{n}` is not identified from the rig (fix it in the project)"
                    )));
                }
                Ok(Target::Arm(p))
            }
        }
    }

    pub fn name(self) -> String {
        match self {
            Target::Arm(p) => p.name().to_string(),
            Target::RigMass => "ms".into(),
            Target::RigCentre => "ss".into(),
            Target::Shift(j) => format!("shift_{}", spring_name(j)),
            Target::BandScale(j) => format!("band_scale_{}", spring_name(j)),
            Target::MountOffset(j) => format!("mount_offset_{}", spring_name(j)),
            Target::InitialTension(j) => format!("initial_tension_{}", spring_name(j)),
            Target::CoilRate(j) => format!("coil_rate_{}", spring_name(j)),
            Target::Linkage(p) => p.to_string(),
        }
    }

    /// Whether a project file has a field for it (the arm's parameters, the rig and the mount
    /// offsets do; a band-law scale, an attachment's shift or a linkage parameter set apart from
    /// the arm's do not).
    pub fn is_project_field(self) -> bool {
        !matches!(self, Target::Shift(_) | Target::BandScale(_) | Target::Linkage(_))
    }

    fn get(self, b: &Built) -> Result<f64> {
        Ok(match self {
            Target::Arm(p) => b.arm.get(p),
            Target::RigMass => b.rig.ms_kg,
            Target::RigCentre => b.rig.ss_m,
            Target::Shift(j) => b.shift[j - 1],
            Target::BandScale(j) => b.band_scale[j - 1],
            Target::MountOffset(j) => b.mount_offset_m[j - 1],
            Target::InitialTension(j) => b.wire(j)?.0.tension_at_open_n / b.wire(j)?.1,
            Target::CoilRate(j) => b.wire(j)?.0.rate_n_per_m / b.wire(j)?.1,
            Target::Linkage(p) => match b.linkage.iter().find(|(q, _)| *q == p) {
                Some((_, v)) => *v,
                None => b.linkage()?.get(p),
            },
        })
    }

    fn set(self, b: &mut Built, v: f64) -> Result<()> {
        match self {
            Target::Arm(p) => b.arm.set(p, v)?,
            Target::RigMass => b.rig.ms_kg = v,
            Target::RigCentre => b.rig.ss_m = v,
            Target::Shift(j) => b.shift[j - 1] = v,
            Target::BandScale(j) => b.band_scale[j - 1] = v,
            Target::MountOffset(j) => b.mount_offset_m[j - 1] = v,
            Target::InitialTension(j) => {
                let (law, n) = b.wire_mut(j)?;
                law.tension_at_open_n = *n * v;
            }
            Target::CoilRate(j) => {
                let (law, n) = b.wire_mut(j)?;
                law.rate_n_per_m = *n * v;
            }
            Target::Linkage(p) => match b.linkage.iter_mut().find(|(q, _)| *q == p) {
                Some(e) => e.1 = v,
                None => b.linkage.push((p, v)),
            },
        }
        Ok(())
    }
}

#[derive(Debug, Clone, Default)]
pub struct IdentifyOptions {
    /// Fit a friction force per measurement set.
    pub friction: bool,
    /// The springs made of bands (the model then uses their law, as the predicted line does;
    /// see [`BandedSpring::from_project`]). Empty: ideal zero-free-length springs.
    pub bands: Vec<BandedSpring>,
    /// The springs realised as steel springs behind wires and pulleys (the model then uses the
    /// wire's pull, as the predicted line does).
    pub coils: Vec<crate::coil::fit::SpringCoil>,
}

/// One identified parameter. `value`, `std_error` and `ci95` are `null` for a parameter the
/// readings cannot tell apart from others (see `confounded`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    pub value: Option<f64>,
    pub change: Option<f64>,
    pub std_error: Option<f64>,
    pub ci95: Option<[f64; 2]>,
    /// The value the fit ended at (not identified alone where confounded).
    pub fitted: f64,
    pub start: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Friction {
    /// Index of the set (in the order of the comparison).
    pub set: usize,
    pub value: f64,
    pub std_error: f64,
}

/// A combination of confounded parameters that the readings do determine: Π p_i^{e_i}.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Combination {
    pub params: Vec<String>,
    pub exponents: Vec<f64>,
    /// `k*d`, `b*c^-1`, …
    pub expr: String,
    pub value: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SetFit {
    pub set: usize,
    pub phi1_deg: f64,
    pub phi2_deg: f64,
    pub phi4_deg: f64,
    pub kind: char,
    pub readings: usize,
    pub rms_before_n: f64,
    pub max_before_n: f64,
    pub rms_after_n: f64,
    pub max_after_n: f64,
    /// φ3 ≤ 70° and φ3 ≥ 90° (the regions of the rig comparison).
    pub low: FitStats,
    pub high: FitStats,
}

/// RMS and max |residual| before and after identification over some forces (N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct FitStats {
    pub readings: usize,
    pub rms_before_n: f64,
    pub max_before_n: f64,
    pub rms_after_n: f64,
    pub max_after_n: f64,
}

impl FitStats {
    fn of(pairs: impl Iterator<Item = (f64, f64)>) -> FitStats {
        let (mut n, mut sb, mut sa, mut mb, mut ma) = (0usize, 0.0, 0.0, 0.0f64, 0.0f64);
        for (b, a) in pairs {
            n += 1;
            sb += b * b;
            sa += a * a;
            mb = mb.max(b.abs());
            ma = ma.max(a.abs());
        }
        let rms = |s: f64| if n == 0 { 0.0 } else { (s / n as f64).sqrt() };
        FitStats { readings: n, rms_before_n: rms(sb), max_before_n: mb, rms_after_n: rms(sa), max_after_n: ma }
    }
}

/// The regions of the rig comparison: φ3 ≤ 70° and φ3 ≥ 90°.
fn is_low(phi3_deg: f64) -> bool {
    phi3_deg <= 70.0
}

fn is_high(phi3_deg: f64) -> bool {
    phi3_deg >= 90.0
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Regions {
    pub low: FitStats,
    pub high: FitStats,
}

/// One reading's residual before and after, for plots.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Residual {
    pub set: usize,
    pub phi3_deg: f64,
    pub sequence: String,
    /// `elbow` or `wrist`.
    pub site: &'static str,
    pub measured_n: f64,
    pub before_n: f64,
    pub after_n: f64,
    /// The identified model's force there (friction included), and without friction.
    pub fitted_n: f64,
    pub model_n: f64,
}

/// The adjustment that re-balances the prototype as built (mm; `null` where that equation has
/// no solution for it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Readjust {
    pub d_mm: Option<f64>,
    pub b_mm: Option<f64>,
    pub c_mm: Option<f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct Identified {
    /// Each identified parameter's estimate (`estimates` in JSON: `parameters` is always a
    /// design's full parameter set).
    #[serde(rename = "estimates")]
    pub parameters: BTreeMap<String, Estimate>,
    pub friction_n: Option<Vec<Friction>>,
    /// The rank and condition number of the scaled Jacobian (parameters and frictions).
    pub rank: usize,
    pub condition: f64,
    /// The scaled Jacobian's singular values, largest first.
    pub singular_values: Vec<f64>,
    pub confounded: Vec<Vec<String>>,
    pub combinations: Vec<Combination>,
    /// Correlations of the identified parameters, in the order of `correlation_params`.
    pub correlation_params: Vec<String>,
    pub correlation: Vec<Vec<f64>>,
    pub rms_before_n: f64,
    pub rms_after_n: f64,
    pub sets: Vec<SetFit>,
    /// Over every set: φ3 ≤ 70° and φ3 ≥ 90°.
    pub regions: Regions,
    pub residuals: Vec<Residual>,
    /// Δd re-balances the upper arm; Δb or Δc the lower arm (either one).
    pub adjustment: Readjust,
    /// Where springs are banded: the top and bottom springs' effective stiffness (N/m, the slope
    /// of the least-squares line through the bands' forces at the lengths the rig visited), with
    /// which the adjustment is computed; a steel spring's is its group's rate as built; `null`
    /// for ideal springs.
    pub effective_k_n_per_m: Option<[f64; 2]>,
    /// What the adjustment cannot do (springs that no longer cancel along the lower arm) or rests
    /// on (the fit's split of confounded parameters).
    pub adjustment_note: Option<String>,
    /// Banded springs the rig's poses stretch beyond what their law was fitted to (spring, bands,
    /// stretch reached, stretch fitted): the model rests on an extrapolated law there.
    pub band_extrapolation: Vec<String>,
    pub readings: usize,
    pub iterations: usize,
    /// The identified design and rig.
    #[serde(skip)]
    pub arm: ArmDesign,
    #[serde(skip)]
    pub rig: Rig,
}

/// One force a reading gives: its set, its direction (−1 down, +1 up), site and pose.
struct Obs {
    set: usize,
    dir: f64,
    kind: char,
    wrist: bool,
    phi1: f64,
    phi3: f64,
    measured: f64,
}

/// A measurement set: φ1, φ2, φ4 (degrees) and the type.
type SetKey = (f64, f64, f64, char);

fn observations(points: &[RigPoint]) -> (Vec<Obs>, Vec<SetKey>) {
    let mut sets: Vec<SetKey> = Vec::new();
    let mut obs = Vec::new();
    for p in points {
        let key = (p.phi1_deg, p.phi2_deg, p.phi4_deg, p.kind);
        let set = sets.iter().position(|s| *s == key).unwrap_or_else(|| {
            sets.push(key);
            sets.len() - 1
        });
        let dir = if p.sequence.starts_with('U') { 1.0 } else { -1.0 };
        let mut push = |wrist: bool, measured: f64| {
            obs.push(Obs { set, dir, kind: p.kind, wrist, phi1: p.phi1_deg, phi3: p.phi3_deg, measured });
        };
        if p.kind == 'A' {
            push(false, p.f_elbow_n);
        } else {
            push(false, p.f_elbow_n);
            if let Some(w) = p.f_wrist_n {
                push(true, w);
            }
        }
    }
    (obs, sets)
}

/// A spring's tension at length `l`: k·l for an ideal spring, the scaled band law for a banded one.
fn tension(b: &Built, k: f64, bands: &[BandedSpring], j: usize, l: f64) -> Result<f64> {
    match bands.iter().find(|s| s.spring == j) {
        Some(s) => {
            let f = s
                .material
                .band_force(l + b.mount_offset_m[j - 1])
                .ok_or_else(|| CoreError::Fit(format!("material `{}` is not fitted", s.material.name)))?;
            Ok(b.band_scale[j - 1] * s.bands as f64 * f)
        }
        None => Ok(k * l),
    }
}

/// The model's forces (without friction) at every observation; `lengths`, where given, records
/// each spring's length at every pose visited.
fn model(
    b: &Built,
    bands: &[BandedSpring],
    obs: &[Obs],
    out: &mut Vec<f64>,
    lengths: Option<&std::cell::RefCell<Vec<(usize, f64)>>>,
) -> Result<()> {
    let (arm, rig) = (&b.arm, &b.rig);
    let nominal = b.linkage()?;
    out.clear();
    let shifted = b.shift.iter().any(|a| *a != 0.0);
    let at = |phi1: f64, phi3: f64| {
        let mut design = std::borrow::Cow::Borrowed(&nominal);
        if shifted {
            let d = design.to_mut();
            for (j, a) in b.shift.iter().enumerate() {
                let y = nominal.get(Param::Ay(j + 1)) + a * (std::f64::consts::FRAC_PI_2 - phi3.to_radians());
                let _ = d.set(Param::Ay(j + 1), y);
            }
        }
        let pose = linkage_pose(phi1, phi3);
        let mut t = design.spring_torques_with(&pose, |j, l| {
            if b.wires.iter().any(|(w, _)| w.spring == j) {
                return Ok(0.0);
            }
            if let Some(r) = lengths {
                r.borrow_mut().push((j, l));
            }
            tension(b, design.get(Param::K(j)), bands, j, l)
        })?;
        if !b.wires.is_empty() {
            let geo = design.geometry(&pose);
            crate::coil::pulley::add_wire_torques(&design, b.wires.iter().map(|(w, _)| w), &geo, &mut t)?;
        }
        Ok::<_, CoreError>(forces_from_torques(arm, rig, phi1, phi3, t[0], t[1]))
    };
    for o in obs {
        // With the lower arm vertical the wrist force is 0/0: its limit from both sides, as
        // the rig's lines take it, LIMIT_DEG either side (far enough that the two tiny torques'
        // rounding does not swamp the derivatives; the symmetric mean is off by O(δ²) ≈ 1e-6).
        let (fa, fb1, fb2) = if (o.phi1 + o.phi3).to_radians().sin().abs() < 1e-9 {
            let (a, b) = (at(o.phi1, o.phi3 - LIMIT_DEG)?, at(o.phi1, o.phi3 + LIMIT_DEG)?);
            ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0, (a.2 + b.2) / 2.0)
        } else {
            at(o.phi1, o.phi3)?
        };
        out.push(if o.wrist {
            fb2
        } else if o.kind == 'A' {
            fa
        } else {
            fb1
        });
    }
    Ok(())
}

struct Problem<'a> {
    arm: &'a ArmDesign,
    rig: &'a Rig,
    bands: &'a [BandedSpring],
    coils: &'a [crate::coil::fit::SpringCoil],
    targets: &'a [Target],
    scale: Vec<f64>,
    obs: Vec<Obs>,
    sets: usize,
    friction: bool,
}

impl Problem<'_> {
    fn unknowns(&self) -> usize {
        self.targets.len() + if self.friction { self.sets } else { 0 }
    }

    /// The prototype at scaled unknowns `u` (u = start / scale: the start).
    fn at(&self, u: &[f64]) -> Result<Built> {
        let mut b = built(self.arm, self.rig, self.bands, self.coils);
        for (i, t) in self.targets.iter().enumerate() {
            t.set(&mut b, u[i] * self.scale[i])?;
        }
        Ok(b)
    }

    /// Residuals measured − (model + direction · friction).
    fn residuals(&self, u: &[f64], out: &mut Vec<f64>) -> Result<()> {
        let b = self.at(u)?;
        let mut m = Vec::with_capacity(self.obs.len());
        model(&b, self.bands, &self.obs, &mut m, None)?;
        out.clear();
        for (o, f) in self.obs.iter().zip(&m) {
            let fr = if self.friction { u[self.targets.len() + o.set] } else { 0.0 };
            out.push(o.measured - (f + o.dir * fr));
        }
        if out.iter().all(|r| r.is_finite()) {
            Ok(())
        } else {
            Err(CoreError::Arm("the model is not finite at these parameters (a reading where sin φ3 = 0?)".into()))
        }
    }

    /// Residuals and the Jacobian of the residuals (central differences).
    fn jacobian(&self, u: &[f64]) -> Result<(DVector<f64>, DMatrix<f64>)> {
        let n = self.unknowns();
        let mut r = Vec::new();
        self.residuals(u, &mut r)?;
        let m = r.len();
        let mut j = DMatrix::zeros(m, n);
        let (mut rp, mut rm) = (Vec::new(), Vec::new());
        // A friction enters linearly: −direction for the readings of its set.
        if self.friction {
            for (i, o) in self.obs.iter().enumerate() {
                j[(i, self.targets.len() + o.set)] = -o.dir;
            }
        }
        for c in 0..self.targets.len() {
            let h = 1e-6;
            let mut up = u.to_vec();
            up[c] += h;
            let mut dn = u.to_vec();
            dn[c] -= h;
            self.residuals(&up, &mut rp)?;
            self.residuals(&dn, &mut rm)?;
            for i in 0..m {
                j[(i, c)] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        Ok((DVector::from_vec(r), j))
    }
}

impl Identified {
    /// Puts the identified mount offsets into the project's banded springs (the fit's values, as
    /// `arm` holds them).
    pub fn write_mount_offsets(&self, bands: &mut [SpringBands]) {
        for sb in bands {
            if let Some(e) = self.parameters.get(&Target::MountOffset(sb.spring).name()) {
                sb.mount_offset_m = e.fitted;
            }
        }
    }

    /// The identified initial tensions and rates written into the steel springs as built: the
    /// spring's numbers become F_i′ and k′, and its wire's offset moves by F_i/k − F_i′/k′, so
    /// that it pulls as identified behind the wire it has (T = F_i′ + k′ (e − F_i/k)).
    pub fn write_steel(&self, coils: &mut [crate::coil::fit::SpringCoil]) {
        for c in coils {
            let get = |t: Target| self.parameters.get(&t.name()).map(|e| e.fitted);
            let (fi, k) = (c.coil.initial_tension_n, c.coil.rate_n_per_m);
            let fi_new = get(Target::InitialTension(c.spring)).unwrap_or(fi);
            let k_new = get(Target::CoilRate(c.spring)).unwrap_or(k);
            if (fi_new, k_new) == (fi, k) || !(k_new > 0.0 && fi_new >= 0.0 && fi_new < c.coil.max_load_n) {
                continue;
            }
            c.offset_m += fi / k - fi_new / k_new;
            // The largest load stays the spring's: its stress limit does not move with F_i.
            c.coil.initial_tension_n = fi_new;
            c.coil.rate_n_per_m = k_new;
        }
    }
}

/// Each spring's effective stiffness (N/m) at the identified prototype: the slope of the
/// least-squares line T ≈ k·l + T0 through its tension (the band law where banded) at the spring
/// lengths of the rig's poses. (T0, a pretension a mount offset brings, is no zero-free-length
/// force: d, b and c do not balance it.)
fn effective_stiffness(b: &Built, bands: &[BandedSpring], obs: &[Obs]) -> Result<[f64; 2]> {
    let rec = std::cell::RefCell::new(Vec::new());
    model(b, bands, obs, &mut Vec::new(), Some(&rec))?;
    let (nominal, _) = b.arm.as_linkage()?;
    let mut ks = [0.0; 2];
    for j in 1..=2 {
        let mut pts = Vec::new();
        for (_, l) in rec.borrow().iter().filter(|(s, _)| *s == j) {
            pts.push((*l, tension(b, nominal.get(Param::K(j)), bands, j, *l)?));
        }
        let n = pts.len() as f64;
        let (ml, mt) = (pts.iter().map(|p| p.0).sum::<f64>() / n, pts.iter().map(|p| p.1).sum::<f64>() / n);
        let (slt, sll) = pts.iter().fold((0.0, 0.0), |(a, c), (l, t)| (a + (l - ml) * (t - mt), c + (l - ml).powi(2)));
        ks[j - 1] = if sll > 1e-12 * ml * ml { slt / sll } else { nominal.get(Param::K(j)) };
    }
    Ok(ks)
}

/// Where the rig's poses take a banded spring's bands beyond the stretch their law was fitted to,
/// at the identified prototype: `spring 1 (61 × vhb4910): band stretch up to 3.06, beyond the
/// 3.00 its law was fitted to`.
fn extrapolation(b: &Built, bands: &[BandedSpring], obs: &[Obs]) -> Result<Vec<String>> {
    let rec = std::cell::RefCell::new(Vec::new());
    model(b, bands, obs, &mut Vec::new(), Some(&rec))?;
    let mut out = Vec::new();
    for s in bands {
        let (Some(c), l0) = (s.material.result.as_ref(), s.material.geometry.length0_m) else { continue };
        let longest = rec.borrow().iter().filter(|(j, _)| *j == s.spring).map(|(_, l)| *l).fold(f64::NAN, f64::max);
        let stretch = (longest + b.mount_offset_m[s.spring - 1]) / l0;
        let fitted = c.fit.stretch_range[1];
        if stretch > fitted * (1.0 + 1e-9) {
            out.push(format!(
                "spring {} ({} × {}): band stretch up to {stretch:.2}, beyond the {fitted:.2} its law was fitted to",
                s.spring, s.bands, s.material.name
            ));
        }
    }
    Ok(out)
}

/// The adjustment that re-balances the arm with the top and bottom springs' stiffnesses `ks`
/// (N/m): the arm's two design equations written per spring (world attachments d + (1 − f)c and
/// d − f·c, lower-arm ones (1 − f)b and −f·b), Σ k_j A_j = (m1·s1 + m2·L)·g/L for Δd and
/// Σ k_j b_j A_j = m2·g·s2 for Δb or Δc. With ks = (f·k, (1 − f)·k) these are the arm's own.
/// The third condition, Σ k_j b_j = 0 (k_top·(1 − f) = k_bottom·f), no d, b or c can meet: the
/// note says when it fails.
pub fn rebalance(arm: &ArmDesign, ks: [f64; 2]) -> (Readjust, Option<String>) {
    rebalance_at(arm, ks, [0.0; 2], [0.0; 2])
}

/// As [`rebalance`], the springs' world attachments `dy` (m) higher and their lower-arm ones
/// `dbx` (m) further along than the arm's parameters put them (linkage parameters identified
/// apart: ay, bx). The attachments' other coordinates are taken as designed.
pub fn rebalance_at(arm: &ArmDesign, ks: [f64; 2], dy: [f64; 2], dbx: [f64; 2]) -> (Readjust, Option<String>) {
    let v = |p| arm.get(p);
    let (d, b, c, f) = (v(ArmParam::D), v(ArmParam::B), v(ArmParam::C), v(ArmParam::F));
    let (m1, m2, s1, s2, l, g) =
        (v(ArmParam::M1), v(ArmParam::M2), v(ArmParam::S1), v(ArmParam::S2), v(ArmParam::L), v(ArmParam::G));
    let [k1, k2] = ks;
    // World attachments' heights and lower-arm attachments' positions along the lower arm.
    let (a1, a2) = (d + (1.0 - f) * c + dy[0], d - f * c + dy[1]);
    let (b1, b2) = ((1.0 - f) * b + dbx[0], -f * b + dbx[1]);
    let mm = |x: f64| (x.is_finite()).then_some(x * 1e3);
    // Σ k_j (a_j + Δd) = (m1·s1 + m2·L)·g/L.
    let dd = ((m1 * s1 + m2 * l) * g / l - k1 * a1 - k2 * a2) / (k1 + k2);
    let lower = m2 * g * s2;
    // Σ k_j b_j(b') a_j = m2·g·s2, b_j linear in b'.
    let b_new = (lower - k1 * dbx[0] * a1 - k2 * dbx[1] * a2) / (k1 * (1.0 - f) * a1 - k2 * f * a2);
    // Σ k_j b_j a_j(c') = m2·g·s2, a_j linear in c'.
    let c_new = (lower - k1 * b1 * (d + dy[0]) - k2 * b2 * (d + dy[1])) / (k1 * b1 * (1.0 - f) - k2 * b2 * f);
    let adj = Readjust { d_mm: mm(dd), b_mm: mm(b_new - b), c_mm: mm(c_new - c) };
    let cross = k1 * b1 + k2 * b2;
    let note = (cross.abs() > 1e-3 * (k1 + k2) * b.abs()).then(|| {
        format!(
            "the springs ({k1:.1} and {k2:.1} N/m, {:.1} and {:.1} mm along the lower arm) no longer cancel along the lower arm (their stiffnesses would need f = {:.3}): d, b or c cannot remove that part of the imbalance",
            b1 * 1e3,
            b2 * 1e3,
            k1 / (k1 + k2)
        )
    });
    (adj, note)
}

/// The prototype as designed: no shifts, the bands at their characterised law and mount offsets.
fn built(arm: &ArmDesign, rig: &Rig, bands: &[BandedSpring], coils: &[crate::coil::fit::SpringCoil]) -> Built {
    let mut b = Built {
        arm: arm.clone(),
        rig: *rig,
        shift: [0.0; 2],
        band_scale: [1.0; 2],
        mount_offset_m: [0.0; 2],
        linkage: Vec::new(),
        wires: coils.iter().map(|c| (c.wire_law(), c.parallel as f64)).collect(),
    };
    for s in bands {
        b.mount_offset_m[s.spring - 1] = s.mount_offset_m;
    }
    b
}

/// Singular values at or below this fraction of the largest count as zero (rank): a direction
/// that moves the readings a millionth as much as the best-determined one is not seen.
const RANK_TOL: f64 = 1e-6;

/// How far either side of a singular pose its limit is taken (degrees).
const LIMIT_DEG: f64 = 0.05;

/// The identification as a least-squares problem in its scaled unknowns.
struct Fit<'a, 'b>(&'a Problem<'b>);

impl crate::math::lsq::System for Fit<'_, '_> {
    fn cols(&self) -> usize {
        self.0.unknowns()
    }

    fn cost(&self, u: &[f64]) -> Option<f64> {
        let mut r = Vec::new();
        self.0.residuals(u, &mut r).ok()?;
        Some(r.iter().map(|x| x * x).sum())
    }

    fn linearise(&self, u: &[f64]) -> Option<crate::math::lsq::Linearisation> {
        let (r, j) = self.0.jacobian(u).ok()?;
        Some(crate::math::lsq::Linearisation::from_jacobian(j, r))
    }
}

/// Whether the request makes sense: something to identify, nothing named twice, banded springs
/// fitted, band parameters only for banded springs, `k` only where a spring is not banded.
fn check_request(targets: &[Target], opts: &IdentifyOptions) -> Result<()> {
    if targets.is_empty() && !opts.friction {
        return Err(CoreError::Arm("name the parameters to identify (of d, b, k, …) or ask for the friction".into()));
    }
    for (i, t) in targets.iter().enumerate() {
        if targets[..i].contains(t) {
            return Err(CoreError::Arm(format!("{} is named twice", t.name())));
        }
    }
    let bands = opts.bands.as_slice();
    for (i, s) in bands.iter().enumerate() {
        if bands[..i].iter().any(|o| o.spring == s.spring) {
            return Err(CoreError::Arm(format!("spring {} is given bands twice", s.spring)));
        }
        if s.material.result.is_none() {
            return Err(CoreError::Fit(format!("material `{}` is not fitted", s.material.name)));
        }
    }
    for (i, c) in opts.coils.iter().enumerate() {
        if !(1..=2).contains(&c.spring) {
            return Err(CoreError::Arm(format!("the arm has springs 1 and 2, not {}", c.spring)));
        }
        if opts.coils[..i].iter().any(|o| o.spring == c.spring) || bands.iter().any(|s| s.spring == c.spring) {
            return Err(CoreError::Arm(format!("the {} spring is given two realisations", spring_name(c.spring))));
        }
        c.validate(2)?;
    }
    let banded = |j: usize| bands.iter().any(|s| s.spring == j);
    let steel = |j: usize| opts.coils.iter().any(|c| c.spring == j);
    for t in targets {
        match *t {
            Target::InitialTension(j) | Target::CoilRate(j) if !steel(j) => {
                return Err(CoreError::Arm(format!(
                    "{}: the {} spring is not a steel spring in the project",
                    t.name(),
                    spring_name(j)
                )));
            }
            Target::Arm(ArmParam::K) if (banded(1) || steel(1)) && (banded(2) || steel(2)) => {
                return Err(CoreError::Arm(
                    "k: both springs are made of bands or steel springs, so k does not enter the model (fit band_scale_… or coil_rate_…)"
                        .into(),
                ));
            }
            Target::BandScale(j) | Target::MountOffset(j) if !banded(j) => {
                return Err(CoreError::Arm(format!(
                    "{}: the {} spring is not made of bands in the project",
                    t.name(),
                    spring_name(j)
                )));
            }
            _ => {}
        }
    }
    Ok(())
}

/// The identified values with their uncertainty, the confounded pairs' combinations the
/// readings do see, the correlations among the identified, and the friction per set.
struct Estimates {
    parameters: BTreeMap<String, Estimate>,
    combinations: Vec<Combination>,
    known: Vec<usize>,
    correlation: Vec<Vec<f64>>,
    friction_n: Option<Vec<Friction>>,
}

impl Estimates {
    /// From the fit `u` (scaled by `scale`) started at `starts`, and the spectrum's null
    /// directions and covariance; `sets` the number of sets where friction was fitted.
    fn of(
        targets: &[Target],
        u: &[f64],
        scale: &[f64],
        starts: &[f64],
        null_dirs: &[Vec<f64>],
        in_null: &[bool],
        confounded: &[Vec<usize>],
        cov: &DMatrix<f64>,
        sets: Option<usize>,
    ) -> Estimates {
        let np = targets.len();
        let mut parameters = BTreeMap::new();
        for (i, t) in targets.iter().enumerate() {
            let fitted = u[i] * scale[i];
            let start = starts[i];
            let se = cov[(i, i)].max(0.0).sqrt() * scale[i].abs();
            let known = !in_null[i];
            parameters.insert(
                t.name(),
                Estimate {
                    value: known.then_some(fitted),
                    change: known.then_some(fitted - start),
                    std_error: known.then_some(se),
                    ci95: known.then_some([fitted - 1.96 * se, fitted + 1.96 * se]),
                    fitted,
                    start,
                },
            );
        }
        let combinations = confounded
            .iter()
            .filter(|g| g.len() == 2)
            .filter_map(|g| {
                let v = null_dirs.iter().find(|v| g.iter().all(|i| v[*i].abs() > 0.05))?;
                // The readings see the direction orthogonal to the null one: exponents (−v2, v1),
                // the first made 1 (the columns are derivatives with respect to the logarithms).
                let (a, b) = (-v[g[1]], v[g[0]]);
                let e = [1.0, b / a];
                let names: Vec<String> = g.iter().map(|i| targets[*i].name()).collect();
                let value = g.iter().zip(e).map(|(i, ei)| (u[*i] * scale[*i]).powf(ei)).product();
                let fmt = |x: f64| if (x - 1.0).abs() < 0.02 { String::new() } else { format!("^{x:.2}") };
                let expr = format!("{}{}*{}{}", names[0], fmt(e[0]), names[1], fmt(e[1]));
                Some(Combination { params: names, exponents: e.to_vec(), expr, value })
            })
            .collect();
        let known: Vec<usize> = (0..np).filter(|i| !in_null[*i]).collect();
        let correlation = known
            .iter()
            .map(|a| {
                known
                    .iter()
                    .map(|b| {
                        let d = (cov[(*a, *a)] * cov[(*b, *b)]).sqrt();
                        if d > 0.0 { cov[(*a, *b)] / d } else { 0.0 }
                    })
                    .collect()
            })
            .collect();
        let friction_n = sets.map(|n_sets| {
            (0..n_sets)
                .map(|s| {
                    let c = np + s;
                    Friction { set: s, value: u[c], std_error: cov[(c, c)].max(0.0).sqrt() }
                })
                .collect()
        });
        Estimates { parameters, combinations, known, correlation, friction_n }
    }
}

/// How the model meets the readings before and after the fit: per set, overall, in the low and
/// high φ3 regions, and reading by reading.
struct FitReport {
    set_fits: Vec<SetFit>,
    overall: FitStats,
    regions: Regions,
    residuals: Vec<Residual>,
}

impl FitReport {
    /// `before` and `after` the residuals per observation; `friction` the fitted friction force
    /// per set, where fitted.
    fn of(obs: &[Obs], sets: &[SetKey], before: &[f64], after: &[f64], friction: Option<&[f64]>) -> FitReport {
        let pairs = |keep: &dyn Fn(&Obs) -> bool| {
            obs.iter()
                .zip(before.iter().zip(after))
                .filter(|(o, _)| keep(o))
                .map(|(_, (b, a))| (*b, *a))
                .collect::<Vec<_>>()
        };
        let set_fits = sets
            .iter()
            .enumerate()
            .map(|(s, key)| {
                let all = FitStats::of(pairs(&|o| o.set == s).into_iter());
                SetFit {
                    set: s,
                    phi1_deg: key.0,
                    phi2_deg: key.1,
                    phi4_deg: key.2,
                    kind: key.3,
                    readings: all.readings,
                    rms_before_n: all.rms_before_n,
                    max_before_n: all.max_before_n,
                    rms_after_n: all.rms_after_n,
                    max_after_n: all.max_after_n,
                    low: FitStats::of(pairs(&|o| o.set == s && is_low(o.phi3)).into_iter()),
                    high: FitStats::of(pairs(&|o| o.set == s && is_high(o.phi3)).into_iter()),
                }
            })
            .collect();
        let overall = FitStats::of(pairs(&|_| true).into_iter());
        let regions = Regions {
            low: FitStats::of(pairs(&|o| is_low(o.phi3)).into_iter()),
            high: FitStats::of(pairs(&|o| is_high(o.phi3)).into_iter()),
        };
        let residuals = obs
            .iter()
            .zip(before.iter().zip(after))
            .map(|(o, (b, a))| Residual {
                set: o.set,
                phi3_deg: o.phi3,
                sequence: if o.dir > 0.0 { "U".into() } else { "D".into() },
                site: if o.wrist { "wrist" } else { "elbow" },
                measured_n: o.measured,
                before_n: *b,
                after_n: *a,
                fitted_n: o.measured - a,
                model_n: o.measured - a - friction.map_or(0.0, |f| o.dir * f[o.set]),
            })
            .collect();
        FitReport { set_fits, overall, regions, residuals }
    }
}

/// What the readings see of the unknowns at the fit: the singular values of the Jacobian, its
/// rank and condition, the null directions and which targets they confound, and the covariance
/// over the identified directions.
struct Spectrum {
    sv: Vec<f64>,
    rank: usize,
    condition: f64,
    null_dirs: Vec<Vec<f64>>,
    in_null: Vec<bool>,
    confounded: Vec<Vec<usize>>,
    cov: DMatrix<f64>,
}

impl Spectrum {
    /// Of the residuals `r` and Jacobian `j` at the fit, the first `np` unknowns the targets.
    fn of(r: &DVector<f64>, j: &DMatrix<f64>, np: usize) -> Result<Spectrum> {
        let (m, n) = (r.len(), j.ncols());
        let svd = j.clone().svd(true, true);
        let sv: Vec<f64> = svd.singular_values.iter().copied().collect();
        let top = sv.iter().fold(0.0f64, |a, b| a.max(*b));
        let rank = sv.iter().filter(|s| **s > RANK_TOL * top).count();
        let low = sv.iter().copied().filter(|s| *s > RANK_TOL * top).fold(f64::INFINITY, f64::min);
        if rank == 0 {
            return Err(CoreError::Arm("the readings depend on none of the parameters named".into()));
        }
        let condition = top / low;
        let vt = svd.v_t.clone().ok_or_else(|| CoreError::Arm("no singular vectors".into()))?;
        // Null directions among the parameters: who is confounded with whom.
        let mut group: Vec<usize> = (0..np).collect();
        fn find(g: &mut [usize], i: usize) -> usize {
            let mut i = i;
            while g[i] != i {
                g[i] = g[g[i]];
                i = g[i];
            }
            i
        }
        let mut null_dirs: Vec<Vec<f64>> = Vec::new();
        for (k, s) in sv.iter().enumerate() {
            if *s <= RANK_TOL * top {
                null_dirs.push(vt.row(k).iter().copied().collect());
            }
        }
        // Columns beyond the rows (never here: readings > unknowns) would be null too.
        let mut in_null = vec![false; np];
        for v in &null_dirs {
            let idx: Vec<usize> = (0..np).filter(|i| v[*i].abs() > 0.05).collect();
            for &i in &idx {
                in_null[i] = true;
            }
            for w in idx.windows(2) {
                let (a, b) = (find(&mut group, w[0]), find(&mut group, w[1]));
                group[a] = b;
            }
        }
        let mut by_root: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for i in (0..np).filter(|i| in_null[*i]) {
            by_root.entry(find(&mut group, i)).or_default().push(i);
        }
        let confounded: Vec<Vec<usize>> = by_root.into_values().collect();
        // Covariance: σ² V Σ⁻² Vᵀ over the identified directions.
        let dof = (m - rank.min(m)).max(1) as f64;
        let sigma2 = r.iter().map(|x| x * x).sum::<f64>() / dof;
        let mut cov = DMatrix::<f64>::zeros(n, n);
        for (k, s) in sv.iter().enumerate() {
            if *s > RANK_TOL * top {
                let v = vt.row(k).transpose();
                cov += &v * v.transpose() * (sigma2 / (s * s));
            }
        }
        Ok(Spectrum { sv, rank, condition, null_dirs, in_null, confounded, cov })
    }
}

/// Identifies `targets` (and friction) from `points` starting at `arm` and `rig`.
pub fn identify(
    arm: &ArmDesign,
    rig: &Rig,
    points: &[RigPoint],
    targets: &[Target],
    opts: &IdentifyOptions,
) -> Result<Identified> {
    check_request(targets, opts)?;
    let bands = opts.bands.as_slice();
    let (obs, sets) = observations(points);
    let start_built = built(arm, rig, bands, &opts.coils);
    let starts: Vec<f64> = targets.iter().map(|t| t.get(&start_built)).collect::<Result<_>>()?;
    let scale: Vec<f64> = starts.iter().map(|v| if *v != 0.0 { *v } else { 1e-3 }).collect();
    let p =
        Problem { arm, rig, bands, coils: &opts.coils, targets, scale, obs, sets: sets.len(), friction: opts.friction };
    let n = p.unknowns();
    if p.obs.len() <= n {
        return Err(CoreError::Arm(format!("{} readings for {n} unknowns: too few", p.obs.len())));
    }
    let u: Vec<f64> = (0..n).map(|i| if i < targets.len() { starts[i] / p.scale[i] } else { 0.0 }).collect();
    let mut r0 = Vec::new();
    p.residuals(&u, &mut r0)?;
    let before = r0.clone();
    // Levenberg–Marquardt with truncated-SVD steps: directions the readings do not see are not
    // moved (the confounded stay at their starting split).
    let lm = crate::math::lsq::LmOptions {
        max_iter: 100,
        step: crate::math::lsq::StepRule::TruncatedSvd { rank_tol: RANK_TOL },
        tries: 12,
        lambda0: 1e-3,
        lambda_down: 0.3,
        lambda_min: 1e-12,
        lambda_up: 10.0,
        ftol: 1e-12,
        xtol: 0.0,
    };
    let fit = crate::math::lsq::levenberg_marquardt(&Fit(&p), &u, None, &lm);
    let (u, iterations) = (fit.x, fit.iterations);
    let (r, j) = p.jacobian(&u)?;
    let m = r.len();
    let np = targets.len();
    let spec = Spectrum::of(&r, &j, np)?;
    let Spectrum { sv, rank, condition, null_dirs, in_null, confounded, cov } = spec;
    let built = p.at(&u)?;
    let (arm_fit, rig_fit) = (built.arm.clone(), built.rig);
    let Estimates { parameters, combinations, known, correlation, friction_n } = Estimates::of(
        targets,
        &u,
        &p.scale,
        &starts,
        &null_dirs,
        &in_null,
        &confounded,
        &cov,
        opts.friction.then_some(p.sets),
    );
    let after: Vec<f64> = r.iter().copied().collect();
    let FitReport { set_fits, overall, regions, residuals } =
        FitReport::of(&p.obs, &sets, &before, &after, opts.friction.then(|| &u[np..]));
    // Re-balance the prototype as built: each design equation, per spring, solved for its
    // adjustment; a banded spring counts with its effective stiffness over the rig's lengths.
    let base = built.linkage()?;
    let (nominal, _) = arm_fit.as_linkage()?;
    let mut ks = if bands.is_empty() {
        [base.get(Param::K(1)), base.get(Param::K(2))]
    } else {
        effective_stiffness(&built, bands, &p.obs)?
    };
    // A steel spring's stiffness is its group's rate as built (behind its wire, a zero-free-length
    // spring of that rate and a constant offset of F_i′ − F_i).
    for (law, _) in &built.wires {
        ks[law.spring - 1] = law.rate_n_per_m;
    }
    let apart = |q: fn(usize) -> Param| [1, 2].map(|j| base.get(q(j)) - nominal.get(q(j)));
    let (adjustment, mut adjustment_note) = rebalance_at(&arm_fit, ks, apart(Param::Ay), apart(Param::Bx));
    if !confounded.is_empty() {
        let names: Vec<String> = confounded.iter().flatten().map(|i| targets[*i].name()).collect();
        let split = format!(
            "{} are not determined apart: the adjustment holds for the fit's split of them, which the readings do not decide (fix some of them and identify again)",
            names.join(", ")
        );
        adjustment_note = Some(match adjustment_note {
            Some(n) => format!("{split}; {n}"),
            None => split,
        });
    }
    let effective_k_n_per_m = (!bands.is_empty() || !built.wires.is_empty()).then_some(ks);
    let band_extrapolation = if bands.is_empty() { Vec::new() } else { extrapolation(&built, bands, &p.obs)? };
    Ok(Identified {
        parameters,
        friction_n,
        rank,
        condition,
        singular_values: {
            let mut v = sv.clone();
            v.sort_by(|a, b| b.total_cmp(a));
            v
        },
        confounded: confounded.iter().map(|g| g.iter().map(|i| targets[*i].name()).collect()).collect(),
        combinations,
        correlation_params: known.iter().map(|i| targets[*i].name()).collect(),
        correlation,
        rms_before_n: overall.rms_before_n,
        rms_after_n: overall.rms_after_n,
        sets: set_fits,
        regions,
        residuals,
        adjustment,
        effective_k_n_per_m,
        adjustment_note,
        band_extrapolation,
        readings: m,
        iterations,
        arm: arm_fit,
        rig: rig_fit,
    })
}
