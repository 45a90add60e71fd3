//! Tolerance analysis: how a built design scatters from the workshop's tolerances and the bands'
//! scatter. Monte Carlo (seeded, parallel over samples, deterministic) and a worst case (the
//! corners of the largest first-order contributors), over the workspace: the residual joint
//! torques and the vertical force error at a point (the force a hand there would have to add to
//! hold the pose), as P50 / P95 / max over the samples of each sample's largest value over the
//! workspace; and a first-order sensitivity ranking, each tolerance's share of the variance of
//! the force error summed over the workspace.
//!
//! The derivatives are central differences. The residual torques are polynomials of degree at
//! most two in each stiffness, mass, attachment and centre-of-mass coordinate (and the force
//! error is linear in the torques), so for those the central difference is exact up to
//! rounding; link lengths also move the lever arms (a rational dependence), where it is
//! accurate to O(h²) with h a millionth of the parameter's scale.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use crate::bands::material::Material;
use crate::error::{CoreError, Result};
use crate::linkage::energy::PoseGeometry;
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::math::rng::Rng;
use crate::robust::Scenario;
use crate::robust::kernel::{BandLaw, Bulk, Kept, LinkPoint, PoseTable, TrigLaw, WireLaw};

/// Most samples, and samples times poses, of one analysis (it stays within seconds).
pub const MAX_SAMPLES: usize = 50_000;
pub const MAX_SAMPLE_POSES: usize = 30_000_000;

/// The most samples a workspace of `poses` poses allows: the sample count's own bound and the
/// sample-poses'.
pub fn max_samples(poses: usize) -> usize {
    MAX_SAMPLES.min(MAX_SAMPLE_POSES / poses.max(1))
}

/// How far a parameter may be off: ± an absolute amount (SI) or ± a fraction of its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spread {
    Absolute(f64),
    Relative(f64),
}

/// One parameter's tolerance: for a uniform distribution the half-width, for a normal one σ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    pub param: Param,
    pub spread: Spread,
}

impl Tolerance {
    /// The spread in the parameter's units at its nominal value.
    pub fn width(&self, nominal: f64) -> f64 {
        match self.spread {
            Spread::Absolute(a) => a,
            Spread::Relative(r) => r * nominal.abs(),
        }
    }
}

/// A steel spring's quantity that a stock spring or its mounting scatters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SteelQuantity {
    /// F_i, the initial tension (±10–20 % is typical of stock springs).
    InitialTension,
    /// The pulley's radius.
    PulleyRadius,
}

/// A tolerance on a steel spring of the scenario (`fi1`, `r1`): the design's `k` of a spring so
/// realised scatters its steel springs' rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteelTolerance {
    /// The design's spring (1-based) realised as a steel spring.
    pub spring: usize,
    pub quantity: SteelQuantity,
    pub spread: Spread,
}

impl SteelTolerance {
    /// `fi1`, `r1`.
    pub fn name(&self) -> String {
        match self.quantity {
            SteelQuantity::InitialTension => format!("fi{}", self.spring),
            SteelQuantity::PulleyRadius => format!("r{}", self.spring),
        }
    }

    /// Its nominal value on `coil` (SI).
    pub fn nominal(&self, coil: &crate::coil::fit::SpringCoil) -> f64 {
        match self.quantity {
            SteelQuantity::InitialTension => coil.coil.initial_tension_n,
            SteelQuantity::PulleyRadius => coil.pulley.radius_m,
        }
    }

    /// The name parsed (`fi2`, `r1`), or `None` where it is not a steel spring's.
    pub fn parse_name(name: &str) -> Option<(usize, SteelQuantity)> {
        let (q, rest) = if let Some(r) = name.strip_prefix("fi") {
            (SteelQuantity::InitialTension, r)
        } else if let Some(r) = name.strip_prefix('r') {
            (SteelQuantity::PulleyRadius, r)
        } else {
            return None;
        };
        let j: usize = rest.parse().ok().filter(|j| *j >= 1)?;
        Some((j, q))
    }
}

/// Whether the steel tolerances suit `sc`: each on a spring realised as a steel spring, named
/// once, a relative one above 0 and at most 100 %, an absolute one positive.
pub fn check_steel_tolerances(sc: &Scenario, steel: &[SteelTolerance]) -> Result<()> {
    for (i, t) in steel.iter().enumerate() {
        let name = t.name();
        let bad = |why: String| Err(CoreError::Tolerance(format!("{name}: {why}")));
        let springs = sc.design.linkage().springs().len();
        if t.spring > springs {
            return bad(format!("spring {} does not exist (the design has {springs})", t.spring));
        }
        if !sc.spring_coils.iter().any(|c| c.spring == t.spring) {
            let realised: Vec<String> = sc.spring_coils.iter().map(|c| c.spring.to_string()).collect();
            if sc.subdivisions.iter().any(|s| s.spring == t.spring && s.steel.is_some()) {
                return bad(format!(
                    "spring {} is subdivided into steel physical springs, which the tolerance analysis takes as \
                     ideal springs (scatter its k{}): their initial tensions' scatter is not modelled (each would \
                     pull k |PQ| plus its F_i error); fi and r tolerances are for a spring realised as one steel \
                     spring",
                    t.spring, t.spring
                ));
            }
            return bad(if realised.is_empty() {
                "the design has no steel spring (realise a spring as one first)".into()
            } else {
                format!("spring {} is not a steel spring (the steel springs: {})", t.spring, realised.join(", "))
            });
        }
        match t.spread {
            Spread::Relative(r) if !(r.is_finite() && r > 0.0 && r <= 1.0) => {
                return bad("a relative tolerance is above 0 and at most 100 %".into());
            }
            Spread::Absolute(a) if !(a.is_finite() && a > 0.0) => return bad("a tolerance is a positive number".into()),
            Spread::Absolute(a) => {
                let kind = match t.quantity {
                    SteelQuantity::InitialTension => crate::limits::Kind::Force,
                    SteelQuantity::PulleyRadius => crate::limits::Kind::Length,
                };
                crate::limits::check_magnitude(&format!("{name}'s tolerance"), a, kind)?;
            }
            Spread::Relative(_) => {}
        }
        if steel[..i].iter().any(|u| u.spring == t.spring && u.quantity == t.quantity) {
            return bad("its tolerance is given twice".into());
        }
    }
    Ok(())
}

/// Whether the tolerances suit `design`: at least one, each on one of its parameters, named
/// once, an absolute one positive and of a plausible magnitude, a relative one above 0 and at
/// most 100 %.
pub fn check_tolerances(design: &Design, tolerances: &[Tolerance]) -> Result<()> {
    if tolerances.is_empty() {
        return Err(CoreError::Tolerance("name at least one tolerance (e.g. ax1 ± 1 mm, k1 ± 5 %)".into()));
    }
    for (i, t) in tolerances.iter().enumerate() {
        let param = t.param;
        design.linkage().require_var(param)?;
        let bad = |why: &str| Err(CoreError::Tolerance(format!("{param}: {why}")));
        match t.spread {
            Spread::Relative(r) => {
                if !(r.is_finite() && r > 0.0 && r <= 1.0) {
                    return bad("a relative tolerance is above 0 and at most 100 %");
                }
            }
            Spread::Absolute(a) => {
                if !(a.is_finite() && a > 0.0) {
                    return bad("a tolerance is a positive number");
                }
                crate::limits::check_magnitude(&param.to_string(), a, param.dimension().into())?;
            }
        }
        if tolerances[..i].iter().any(|u| u.param == param) {
            return bad("its tolerance is given twice");
        }
    }
    Ok(())
}

/// What a drawn value of `p` cannot be: what cannot be built ([`crate::balanced::unbuildable`]),
/// or a link of no or negative length.
fn unphysical(p: Param, v: f64) -> Option<&'static str> {
    crate::balanced::unbuildable(p, v).or(match p {
        Param::L(_) if v <= 0.0 => Some("a link of no or negative length"),
        _ => None,
    })
}

/// Uniform within ± the tolerance, or normal with σ the tolerance truncated at ±3σ (the worst
/// case's corners, which the checks keep physical: no draw leaves the buildable range).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Distribution {
    Uniform,
    Normal,
}

impl Distribution {
    /// In words, as a report says it.
    pub fn words(self) -> &'static str {
        match self {
            Distribution::Uniform => "uniform draws",
            Distribution::Normal => "normal draws truncated at 3σ",
        }
    }

    fn draw(self, rng: &mut Rng) -> f64 {
        match self {
            Distribution::Uniform => rng.range(-1.0, 1.0),
            // Truncated at the worst case's 3σ (redrawn beyond it), which the checks keep physical.
            Distribution::Normal => loop {
                let z = rng.normal();
                if z.abs() <= 3.0 {
                    break z;
                }
            },
        }
    }

    /// The standard deviation of a draw times the tolerance.
    fn sigma(self) -> f64 {
        match self {
            Distribution::Uniform => 1.0 / 3f64.sqrt(),
            // A unit normal truncated at ±3: √(1 − 6φ(3)/(2Φ(3) − 1)).
            Distribution::Normal => 0.986_578_392_558_108_6,
        }
    }

    /// The extreme used for a worst-case corner (normal: 3σ).
    fn extreme(self) -> f64 {
        match self {
            Distribution::Uniform => 1.0,
            Distribution::Normal => 3.0,
        }
    }
}

/// A point on a link: link `link`'s coordinates (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Point {
    pub link: usize,
    pub local_m: [f64; 2],
}

impl Point {
    /// Whether the point is on a moving link of `design`, at a plausible distance; the reason
    /// where not (each analysis says it in its own error).
    pub fn check(&self, design: &Design) -> std::result::Result<(), String> {
        let n = design.linkage().links();
        if !(2..=n).contains(&self.link) {
            return Err(format!("the point on link {}: it must be on a moving link, 2 to {n}", self.link));
        }
        for v in self.local_m {
            crate::limits::check_magnitude("the point", v, crate::limits::Kind::Length).map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

/// The last link's distal end.
pub fn hand(design: &Design) -> Point {
    let n = design.linkage().links();
    Point { link: n, local_m: [design.get(Param::L(n)), 0.0] }
}

#[derive(Debug, Clone)]
pub struct ToleranceOptions {
    pub samples: usize,
    pub seed: u64,
    pub distribution: Distribution,
    pub point: Option<Point>,
    /// Include the band materials' scatter (their fits' standard errors) where springs are banded.
    pub band_scatter: bool,
    /// Largest first-order contributors whose corners the worst case searches (2^n corners).
    pub corners: usize,
    /// Tolerances on the scenario's steel springs (F_i, the pulley's radius).
    pub steel: Vec<SteelTolerance>,
    pub progress: Option<Arc<AtomicUsize>>,
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Default for ToleranceOptions {
    fn default() -> Self {
        ToleranceOptions {
            samples: 2000,
            seed: 1,
            distribution: Distribution::Uniform,
            point: None,
            band_scatter: true,
            corners: 8,
            steel: Vec::new(),
            progress: None,
            cancel: None,
        }
    }
}

/// P50, P95 and the largest value over the samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    pub p50: f64,
    pub p95: f64,
    pub max: f64,
}

impl Stats {
    /// Of the values (sorted in place).
    pub fn of(values: &mut [f64]) -> Stats {
        values.sort_by(f64::total_cmp);
        Stats { p50: quantile(values, 0.5), p95: quantile(values, 0.95), max: values.last().copied().unwrap_or(0.0) }
    }
}

/// The `q` quantile of sorted values (linear between order statistics).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let pos = q * (sorted.len() - 1) as f64;
    let (i, f) = (pos.floor() as usize, pos.fract());
    let next = sorted.get(i + 1).copied().unwrap_or(sorted[i]);
    sorted[i] + f * (next - sorted[i])
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointStats {
    pub joint: usize,
    pub p50: f64,
    pub p95: f64,
    pub max: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Share {
    /// A parameter, or `bands:MATERIAL` for a material's scatter.
    pub param: String,
    pub share: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstCase {
    /// The largest vertical force error over the workspace at the worst corner found (N).
    pub point_force_error_n: f64,
    /// The parameters at that corner (the others nominal).
    pub parameters: BTreeMap<String, f64>,
    pub corners: usize,
    /// Whether the band materials' scatter is left out of the corners while the Monte Carlo and
    /// the sensitivity have it: their fits' parameters are correlated, so that each at its own
    /// extreme is no material that was measured.
    pub band_scatter_left_out: bool,
}

/// The force error along one joint's range (the other joints at the reference pose, or near it
/// where the force error is undefined all along the line there).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fan {
    pub joint: usize,
    /// The joint angles the other joints are held at (rad; this joint's entry is the reference's).
    pub reference_rad: Vec<f64>,
    /// Whether another joint was moved off the reference pose: at the reference the point's
    /// force error is undefined at every angle of this joint (the arm straight or folded).
    pub reference_moved: bool,
    pub angle_rad: Vec<f64>,
    /// NaN (written `null`) at angles where the force error is undefined.
    #[serde(serialize_with = "crate::finite::nans_as_null")]
    pub p50: Vec<f64>,
    #[serde(serialize_with = "crate::finite::nans_as_null")]
    pub p95: Vec<f64>,
    #[serde(serialize_with = "crate::finite::nans_as_null")]
    pub max: Vec<f64>,
    /// The nominal design's error there.
    #[serde(serialize_with = "crate::finite::nans_as_null")]
    pub nominal: Vec<f64>,
}

impl Fan {
    /// The other joints as this fan holds them: (joint, 1-based; angle, rad).
    pub fn held(&self) -> Vec<(usize, f64)> {
        self.reference_rad.iter().enumerate().filter(|(k, _)| k + 1 != self.joint).map(|(k, a)| (k + 1, *a)).collect()
    }
}

/// What the analysis found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceReport {
    pub samples: usize,
    pub poses: usize,
    pub distribution: Distribution,
    pub point: Point,
    /// Per joint: the largest |residual torque| over the workspace, across the samples (N·m).
    pub joint_torque_nm: Vec<JointStats>,
    /// The largest |vertical force error| at the point over the workspace, across the samples (N).
    pub point_force_error_n: Stats,
    /// The nominal design's largest force error (N; zero for an ideal balanced design).
    pub nominal_point_force_error_n: f64,
    /// Where the nominal design is not balanced (one as built, with no unknowns to re-solve),
    /// its verdict: every figure is about a design that is off balance before any tolerance.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nominal_not_balanced: Option<String>,
    /// Poses of the workspace where the force error is undefined and left out of every force
    /// figure: the point's Jacobian has a condition number above 20 (the arm within about 3° of
    /// straight or folded), where it cannot resist a force along the arm.
    pub point_force_excluded_poses: usize,
    /// Banded springs the workspace stretches beyond what their law was fitted to (spring,
    /// bands, stretch reached, stretch fitted): the figures rest on an extrapolated law there.
    pub band_extrapolation: Vec<String>,
    /// The tolerances that act on nothing over this workspace: at either extreme of its draws no
    /// joint torque moves by 1 nN·m and the force error by 1 nN at any pose (a banded spring's
    /// stiffness `k`: its force is its bands' law, whose scatter is the `bands:` share). They are
    /// left out of the worst case's corners.
    pub inert_tolerances: Vec<String>,
    /// First-order shares of the variance of the force error, largest first (they sum to 1).
    pub sensitivity: Vec<Share>,
    pub worst_case: WorstCase,
    pub fans: Vec<Fan>,
    pub seconds: f64,
}

/// A perturbation: parameter values and, per material (the scenario's order), its fit
/// parameters' offsets in standard errors (`None`: as fitted).
#[derive(Debug, Clone, Default)]
struct Sample {
    values: Vec<(Param, f64)>,
    materials: Vec<Option<Vec<f64>>>,
    /// The steel tolerances' values (the options' order).
    steel: Vec<f64>,
}

struct Evaluator<'a> {
    sc: &'a Scenario,
    point: Point,
    steel: &'a [SteelTolerance],
}

impl Evaluator<'_> {
    /// The design with its banded springs' laws, each material's fit parameters moved by `z`
    /// standard errors (per material in the scenario's order; `None` or missing: as fitted), and
    /// its steel springs' laws with the steel tolerances at `steel` (empty: nominal); a steel
    /// spring's rate scales with its spring's k in `design`.
    fn law(&self, design: &Design, z: &[Option<Vec<f64>>], steel: &[f64]) -> TrigLaw {
        let mut bands: Vec<Option<BandLaw>> = vec![None; design.linkage().springs().len()];
        for sb in &self.sc.spring_bands {
            let Some(mi) = self.sc.materials.iter().position(|m| m.name == sb.material) else { continue };
            let m = &self.sc.materials[mi];
            if let Some(slot) = bands.get_mut(sb.spring.wrapping_sub(1)) {
                *slot = BandLaw::of(m, sb.bands, sb.mount_offset_m).map(|mut law| {
                    if let (Some(Some(z)), Some(c)) = (z.get(mi), m.result.as_ref()) {
                        for ((p, se), zi) in law.parameters.iter_mut().zip(&c.fit.std_errors).zip(z) {
                            if se.is_finite() {
                                *p += zi * se;
                            }
                        }
                    }
                    law
                });
            }
        }
        let wires: Vec<WireLaw> = self
            .sc
            .spring_coils
            .iter()
            .map(|c| {
                let mut w = c.wire_law();
                let (k0, k) = (self.sc.design.get(Param::K(c.spring)), design.get(Param::K(c.spring)));
                if k0 != 0.0 && k != k0 {
                    w.rate_n_per_m *= k / k0;
                }
                // The wire stays cut for the spring as specified: a built spring's other F_i
                // and k shift its tension (see [`WireLaw`]).
                for (t, v) in self.steel.iter().zip(steel).filter(|(t, _)| t.spring == c.spring) {
                    match t.quantity {
                        SteelQuantity::InitialTension => w.tension_at_open_n = c.parallel as f64 * v,
                        SteelQuantity::PulleyRadius => w.pulley.radius_m = *v,
                    }
                }
                w
            })
            .collect();
        TrigLaw::with_laws(design, bands, &wires)
    }

    /// Per pose of `table`: (τ per joint, vertical force error at the point), into `each`.
    /// The force error is `None` where it is undefined (see [`point_force`]). `levers` are the
    /// point's lever arms over `table`, used where `law` has their link lengths.
    fn over(
        &self,
        law: &TrigLaw,
        table: &PoseTable,
        levers: Option<&Levers>,
        mut each: impl FnMut(&[f64], Option<f64>),
    ) {
        let mut out = Swept::default();
        self.sweep(law, table, levers, &mut out);
        let mut tau = vec![0.0; out.tau.len()];
        for p in 0..table.len() {
            for (t, col) in tau.iter_mut().zip(&out.tau) {
                *t = col[p];
            }
            each(&tau, out.fy[p].is_finite().then_some(out.fy[p]));
        }
    }

    /// Every pose of `table` at once, into `out`: τ per joint and pose, and the vertical force
    /// error (NaN where it is undefined, see [`point_force`]).
    fn sweep(&self, law: &TrigLaw, table: &PoseTable, levers: Option<&Levers>, out: &mut Swept) {
        match levers {
            Some(l) => law.torques_all_kept(table, &l.kept, &mut out.bulk, &mut out.tau),
            None => law.torques_all(table, &mut out.bulk, &mut out.tau),
        }
        out.fy.clear();
        match levers.filter(|l| l.lengths == law.lengths() && l.len() == table.len()) {
            Some(l) => l.vertical_forces(&out.tau, &mut out.fy),
            None => {
                let point = LinkPoint { link: self.point.link, local_m: self.point.local_m };
                let (mut joints, mut tau) = (Vec::new(), vec![0.0; out.tau.len()]);
                for p in 0..table.len() {
                    for (t, col) in tau.iter_mut().zip(&out.tau) {
                        *t = col[p];
                    }
                    let at = law.point_and_joints(table, p, point, &mut joints);
                    let f = Lever::of(&joints, at, self.point.link, tau.len()).force(&tau);
                    out.fy.push(f.map_or(f64::NAN, |f| f[1]));
                }
            }
        }
    }

    /// The point's lever arms at every pose of `table` for `law`'s link lengths.
    fn levers(&self, law: &TrigLaw, table: &PoseTable) -> Levers {
        let point = LinkPoint { link: self.point.link, local_m: self.point.local_m };
        let mut joints = Vec::new();
        let mut out = Levers {
            lengths: law.lengths().to_vec(),
            gains: vec![Vec::with_capacity(table.len()); law.joints()],
            defined: Vec::with_capacity(table.len()),
            kept: law.keep(table),
        };
        let mut tau = vec![0.0; law.joints()];
        for p in 0..table.len() {
            let at = law.point_and_joints(table, p, point, &mut joints);
            let l = Lever::of(&joints, at, self.point.link, law.joints());
            // F_y is linear in the torques: its gain on τ_i is F_y at the unit torque about i.
            for (i, g) in out.gains.iter_mut().enumerate() {
                tau.fill(0.0);
                tau[i] = 1.0;
                g.push(l.force(&tau).map_or(0.0, |f| f[1]));
            }
            out.defined.push(l.defined);
        }
        out
    }
}

/// The point's lever arms over a pose table, for one set of link lengths: the vertical force
/// error is linear in the joint torques, F_y = Σ_i g_i τ_i, with gains g_i per pose from the
/// lever arms (see [`Lever::force`]). With them, the nominal design's banded springs'
/// stretches over the table, for the samples that leave a spring where it is.
struct Levers {
    lengths: Vec<f64>,
    /// `gains[i][p]`: ∂F_y/∂τ_i at pose p (0 where undefined).
    gains: Vec<Vec<f64>>,
    /// Per pose: whether the force is defined there.
    defined: Vec<bool>,
    kept: Kept,
}

/// What [`Evaluator::sweep`] finds, with its buffers.
#[derive(Debug, Default)]
struct Swept {
    /// τ_i at pose p: `tau[i][p]`.
    tau: Vec<Vec<f64>>,
    /// The vertical force error per pose (NaN where undefined).
    fy: Vec<f64>,
    bulk: Bulk,
}

impl Swept {
    /// Per joint, the largest |τ| over the poses.
    fn max_torques(&self) -> Vec<f64> {
        self.tau.iter().map(|col| max_abs(col)).collect()
    }

    /// The largest |force error| over the poses where it is defined.
    fn max_force(&self) -> f64 {
        max_abs(&self.fy)
    }
}

impl Levers {
    fn len(&self) -> usize {
        self.defined.len()
    }

    /// The vertical force at every pose against the torques `tau[i][p]`, into `fy` (NaN where
    /// undefined), as [`Lever::force`] pose by pose.
    fn vertical_forces(&self, tau: &[Vec<f64>], fy: &mut Vec<f64>) {
        fy.clear();
        fy.resize(self.len(), 0.0);
        for (g, t) in self.gains.iter().zip(tau) {
            for ((f, g), t) in fy.iter_mut().zip(g).zip(t) {
                *f += g * t;
            }
        }
        for (f, d) in fy.iter_mut().zip(&self.defined) {
            if !d {
                *f = f64::NAN;
            }
        }
    }
}

/// The largest |x| of `xs`, NaN skipped (in four lanes, so that it vectorises).
fn max_abs(xs: &[f64]) -> f64 {
    let mut m = [0.0f64; 4];
    let chunks = xs.chunks_exact(4);
    let rest = chunks.remainder();
    for c in chunks {
        for (m, x) in m.iter_mut().zip(c) {
            // A NaN compares false and is skipped.
            *m = if x.abs() > *m { x.abs() } else { *m };
        }
    }
    let mut out = m.iter().fold(0.0f64, |a, &b| a.max(b));
    for x in rest {
        out = if x.abs() > out { x.abs() } else { out };
    }
    out
}

/// The point's lever arm about each joint proximal to it at one pose, and its normal matrix:
/// what the force at the point needs besides the torques.
#[derive(Debug, Clone)]
struct Lever {
    /// Per joint proximal to the point: a_i = (−r_y, r_x), r from the joint to the point.
    rows: Vec<[f64; 2]>,
    aa: f64,
    ab: f64,
    bb: f64,
    det: f64,
    /// Two rows or more: the Jacobian is conditioned well enough (see [`point_force`]).
    defined: bool,
}

impl Lever {
    fn of(joints: &[[f64; 2]], p: [f64; 2], u: usize, joints_in_tau: usize) -> Lever {
        let (mut aa, mut ab, mut bb) = (0.0, 0.0, 0.0);
        let mut rows = Vec::with_capacity(u - 1);
        for j in joints.iter().take((u - 1).min(joints_in_tau)) {
            let r = [p[0] - j[0], p[1] - j[1]];
            let a = [-r[1], r[0]];
            aa += a[0] * a[0];
            ab += a[0] * a[1];
            bb += a[1] * a[1];
            rows.push(a);
        }
        let det = aa * bb - ab * ab;
        let defined = if rows.len() >= 2 {
            // The normal matrix's eigenvalues are the Jacobian's squared singular values.
            let (tr, disc) = (aa + bb, ((aa - bb).powi(2) + 4.0 * ab * ab).sqrt());
            let (lmax, lmin) = (0.5 * (tr + disc), 0.5 * (tr - disc));
            let r = POINT_FORCE_MIN_SINGULAR_RATIO;
            lmax > 0.0 && lmin >= r * r * lmax && det > 0.0
        } else {
            rows.first().is_some_and(|a| a[0] * a[0] + a[1] * a[1] > 0.0)
        };
        Lever { rows, aa, ab, bb, det, defined }
    }

    /// The force at the point that holds the pose against the torques `tau`: least squares of
    /// (P − J_i) × F = −τ_i (minimum norm where one joint); `None` where undefined.
    fn force(&self, tau: &[f64]) -> Option<[f64; 2]> {
        if !self.defined {
            return None;
        }
        if self.rows.len() >= 2 {
            let (mut ra, mut rb) = (0.0, 0.0);
            for (a, t) in self.rows.iter().zip(tau) {
                let b = -t;
                ra += a[0] * b;
                rb += a[1] * b;
            }
            let (aa, ab, bb, det) = (self.aa, self.ab, self.bb, self.det);
            Some([(bb * ra - ab * rb) / det, (aa * rb - ab * ra) / det])
        } else {
            let (a, b) = (self.rows[0], -tau[0]);
            let n2 = a[0] * a[0] + a[1] * a[1];
            Some([a[0] * b / n2, a[1] * b / n2])
        }
    }
}

/// The smallest ratio of the point's Jacobian's singular values (σ_min/σ_max) at which the
/// force error is defined: beyond a condition number of 20 (an arm within about 3° of straight
/// or folded) the point cannot resist a force along the arm and the least-squares force grows
/// without bound (1e16 N at a straight arm), so such poses are excluded and counted.
pub const POINT_FORCE_MIN_SINGULAR_RATIO: f64 = 0.05;

/// Whether the point force is defined at a pose (the geometry's conditioning only).
fn point_force_defined(geo: &PoseGeometry, pose: &[f64], point: Point) -> bool {
    let tau = vec![0.0; pose.len()];
    point_force(geo, pose, &tau, point).is_some()
}

/// The force at `point` that holds the pose against residual torques `tau`: (P − J_i) × F = −τ_i
/// over the joints proximal to the point's link, least squares (minimum norm where one joint).
/// `None` where the point's Jacobian is ill-conditioned (σ_min/σ_max below
/// [`POINT_FORCE_MIN_SINGULAR_RATIO`]) or the point sits on its only joint.
fn point_force(geo: &PoseGeometry, pose: &[f64], tau: &[f64], point: Point) -> Option<[f64; 2]> {
    let u = point.link;
    let p = crate::linkage::energy::Frame::at(geo.joints[u - 2], pose[u - 2]).to_world(point.local_m);
    Lever::of(&geo.joints, p, u, tau.len()).force(tau)
}

/// Runs the analysis.
/// What every phase of the analysis shares: the scenario, the tolerances with their nominal
/// values and widths, the banded materials that scatter, the workspace's poses.
struct Run<'a> {
    sc: &'a Scenario,
    ev: Evaluator<'a>,
    tols: &'a [Tolerance],
    opts: &'a ToleranceOptions,
    banded: Vec<&'a Material>,
    nominal_values: Vec<f64>,
    widths: Vec<f64>,
    /// The steel tolerances' nominal values and widths (the options' order).
    steel_nominal: Vec<f64>,
    steel_widths: Vec<f64>,
    poses: Vec<Vec<f64>>,
    /// The poses' sines and cosines, for every design evaluated.
    table: PoseTable,
    /// The point's lever arms over `table` at the nominal link lengths.
    levers: Levers,
    joints: usize,
}

/// The Monte Carlo's statistics.
struct MonteCarlo {
    samples: usize,
    joint_torque_nm: Vec<JointStats>,
    point_force_error_n: Stats,
    /// Per fan line, per sample of the fans (the first samples): |F_y| at each of its poses.
    fan_rows: Vec<Vec<Vec<f64>>>,
}

/// One joint swept over its range, the others at the reference pose: the line the fans follow.
struct FanLine {
    angles: Vec<f64>,
    table: PoseTable,
    levers: Levers,
    /// The joint angles the line holds the other joints at, and whether one is off the reference.
    reference_rad: Vec<f64>,
    reference_moved: bool,
}

impl Run<'_> {
    /// Sample `i` into `s` (its vectors reused): each its own stream (deterministic whatever the
    /// threads).
    fn draw_into(&self, i: usize, s: &mut Sample) {
        let mut rng =
            Rng::new(self.opts.seed.wrapping_mul(0xa076_1d64_78bd_642f) ^ (i as u64).wrapping_mul(0x9e37_79b9));
        s.values.clear();
        s.values.extend(
            self.tols
                .iter()
                .zip(&self.nominal_values)
                .zip(&self.widths)
                .map(|((t, v), w)| (t.param, v + w * self.opts.distribution.draw(&mut rng))),
        );
        s.materials.resize(self.sc.materials.len(), None);
        for (m, z) in self.sc.materials.iter().zip(s.materials.iter_mut()) {
            if self.banded.iter().any(|b| b.name == m.name) {
                let k = m.result.as_ref().map_or(0, |c| c.fit.parameters.len());
                let z = z.get_or_insert_with(Vec::new);
                z.clear();
                z.extend((0..k).map(|_| rng.normal()));
            } else {
                *z = None;
            }
        }
        // Drawn last, so that a run without them draws what it always drew.
        s.steel.clear();
        s.steel.extend(
            self.steel_nominal
                .iter()
                .zip(&self.steel_widths)
                .map(|(v, w)| v + w * self.opts.distribution.draw(&mut rng)),
        );
    }

    /// The Monte Carlo: every sample over every pose, the joints' torques and the point's force.
    fn monte_carlo(&self, lines: &[FanLine]) -> Result<MonteCarlo> {
        let cancelled = || self.opts.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed));
        let fan_samples = self.fan_samples();
        type Row = (Vec<f64>, f64, Vec<Vec<f64>>);
        let per_sample: Vec<Option<Row>> = (0..self.opts.samples)
            .into_par_iter()
            // Each worker's buffers serve all its samples (the results do not depend on which).
            .map_init(
                || (Swept::default(), Sample::default(), self.sc.design.clone()),
                |(swept, s, d), i| {
                    if cancelled() {
                        return None;
                    }
                    self.draw_into(i, s);
                    d.clone_from(&self.sc.design);
                    for (p, v) in &s.values {
                        // The draws stay within the range checked physical (normal ones truncated
                        // at 3σ); a sample outside it would be left out, not evaluated.
                        if unphysical(*p, *v).is_some() {
                            return None;
                        }
                        d.set(*p, *v).ok()?;
                    }
                    // No negative initial tension or pulley radius either.
                    if s.steel.iter().any(|v| *v < 0.0) {
                        return None;
                    }
                    let law = self.ev.law(d, &s.materials, &s.steel);
                    self.ev.sweep(&law, &self.table, Some(&self.levers), swept);
                    let (tmax, fmax) = (swept.max_torques(), swept.max_force());
                    // The fans' samples are the first ones: their lines with the same law.
                    let fans = if i < fan_samples {
                        lines
                            .iter()
                            .map(|line| {
                                // The worker's buffers again (the sample's own sweep is read).
                                self.ev.sweep(&law, &line.table, Some(&line.levers), swept);
                                swept.fy.iter().map(|f| if f.is_finite() { f.abs() } else { f64::NAN }).collect()
                            })
                            .collect()
                    } else {
                        Vec::new()
                    };
                    if let Some(p) = &self.opts.progress {
                        p.fetch_add(1, Ordering::Relaxed);
                    }
                    Some((tmax, fmax, fans))
                },
            )
            .collect();
        if cancelled() {
            return Err(CoreError::Tolerance("cancelled".into()));
        }
        let mut done: Vec<Row> = per_sample.into_iter().flatten().collect();
        let mut fan_rows = vec![Vec::new(); lines.len()];
        for d in done.iter_mut().filter(|d| !d.2.is_empty()) {
            for (rows, row) in fan_rows.iter_mut().zip(std::mem::take(&mut d.2)) {
                rows.push(row);
            }
        }
        if done.is_empty() {
            return Err(CoreError::Tolerance(
                "no sample could be evaluated (a tolerance takes a value out of range)".into(),
            ));
        }
        let joint_torque_nm = (0..self.joints)
            .map(|j| {
                let mut v: Vec<f64> = done.iter().map(|d| d.0[j]).collect();
                let s = Stats::of(&mut v);
                JointStats { joint: j + 1, p50: s.p50, p95: s.p95, max: s.max }
            })
            .collect();
        let mut f: Vec<f64> = done.iter().map(|d| d.1).collect();
        let point_force_error_n = Stats::of(&mut f);
        Ok(MonteCarlo { samples: done.len(), joint_torque_nm, point_force_error_n, fan_rows })
    }

    /// First-order sensitivity: each tolerance's (and banded material's) share of the force
    /// error's variance, and the variances themselves (tolerances first, in order).
    fn sensitivity(&self) -> Result<(Vec<Share>, Vec<f64>)> {
        // First-order sensitivity: Σ over poses of (∂F_y/∂p · σ)² per tolerance (and per material).
        let fy_at = |d: &Design, z: &[Option<Vec<f64>>], steel: &[f64]| -> Vec<f64> {
            let law = self.ev.law(d, z, steel);
            let mut out = Vec::with_capacity(self.table.len());
            self.ev.over(&law, &self.table, Some(&self.levers), |_, fy| out.push(fy.unwrap_or(0.0)));
            out
        };
        let sigma = self.opts.distribution.sigma();
        let mut contributions: Vec<(String, f64, Vec<f64>)> = Vec::new();
        for (t, (v, w)) in self.tols.iter().zip(self.nominal_values.iter().zip(&self.widths)) {
            let h = 1e-6 * v.abs().max(w.abs()).max(1e-9);
            let (mut up, mut dn) = (self.sc.design.clone(), self.sc.design.clone());
            up.set(t.param, v + h)?;
            dn.set(t.param, v - h)?;
            let (fu, fd) = (fy_at(&up, &[], &[]), fy_at(&dn, &[], &[]));
            let slope: Vec<f64> = fu.iter().zip(&fd).map(|(a, b)| (a - b) / (2.0 * h)).collect();
            let var: f64 = slope.iter().map(|s| (s * w * sigma).powi(2)).sum();
            contributions.push((t.param.to_string(), var, slope));
        }
        for (i, t) in self.opts.steel.iter().enumerate() {
            let (v, w) = (self.steel_nominal[i], self.steel_widths[i]);
            let h = 1e-6 * v.abs().max(w.abs()).max(1e-9);
            let moved = |d: f64| -> Vec<f64> {
                let mut x = self.steel_nominal.clone();
                x[i] += d;
                x
            };
            let (fu, fd) = (fy_at(&self.sc.design, &[], &moved(h)), fy_at(&self.sc.design, &[], &moved(-h)));
            let var: f64 = fu.iter().zip(&fd).map(|(a, b)| ((a - b) / (2.0 * h) * w * sigma).powi(2)).sum();
            contributions.push((t.name(), var, Vec::new()));
        }
        for m in &self.banded {
            let Some(c) = m.result.as_ref() else { continue };
            let mut var = 0.0;
            for (k, se) in c.fit.std_errors.iter().enumerate() {
                if !se.is_finite() {
                    continue;
                }
                // The materials with this one's parameter k moved by ±δ standard errors.
                let moved = |delta: f64| -> Vec<Option<Vec<f64>>> {
                    let mut z = vec![0.0; c.fit.parameters.len()];
                    z[k] = delta;
                    self.sc.materials.iter().map(|x| (x.name == m.name).then(|| z.clone())).collect()
                };
                let (up, dn) = (moved(1e-3), moved(-1e-3));
                let (fu, fd) = (fy_at(&self.sc.design, &up, &[]), fy_at(&self.sc.design, &dn, &[]));
                // Per standard error: (f(+δ) − f(−δ)) / 2δ with δ = 10⁻³ standard errors.
                var += fu.iter().zip(&fd).map(|(a, b)| ((a - b) / 2e-3).powi(2)).sum::<f64>();
            }
            contributions.push((format!("bands:{}", m.name), var, Vec::new()));
        }
        let total: f64 = contributions.iter().map(|c| c.1).sum();
        let mut sensitivity: Vec<Share> = contributions
            .iter()
            .map(|c| Share {
                param: c.0.clone(),
                // No variance at all (no tolerance moves the force): nothing to share.
                share: if total > 0.0 { c.1 / total } else { 0.0 },
            })
            .collect();
        sensitivity.sort_by(|a, b| b.share.total_cmp(&a.share).then(a.param.cmp(&b.param)));
        Ok((sensitivity, contributions.iter().map(|c| c.1).collect()))
    }

    /// Parameter tolerance `i` at its extreme on the side of `sign` (± 1): a worst-case corner's value.
    fn extreme_value(&self, i: usize, sign: f64) -> f64 {
        self.nominal_values[i] + sign * self.opts.distribution.extreme() * self.widths[i]
    }

    /// Per parameter tolerance: whether it acts on nothing (see
    /// [`ToleranceReport::inert_tolerances`]), from the sweeps at its two extremes.
    fn inert(&self, nominal_law: &TrigLaw) -> Vec<bool> {
        let (mut base, mut moved) = (Swept::default(), Swept::default());
        self.ev.sweep(nominal_law, &self.table, Some(&self.levers), &mut base);
        let close =
            |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-9 || x.is_nan() && y.is_nan());
        let mut d = self.sc.design.clone();
        self.tols
            .iter()
            .enumerate()
            .map(|(i, t)| {
                [-1.0, 1.0].iter().all(|sign| {
                    d.clone_from(&self.sc.design);
                    let v = self.extreme_value(i, *sign);
                    if d.set(t.param, v).is_err() {
                        return false;
                    }
                    self.ev.sweep(&self.ev.law(&d, &[], &[]), &self.table, Some(&self.levers), &mut moved);
                    close(&moved.fy, &base.fy) && moved.tau.iter().zip(&base.tau).all(|(a, b)| close(a, b))
                })
            })
            .collect()
    }

    /// The worst case over the corners of the largest parameter contributors (`variances` by
    /// tolerance), the others nominal.
    fn worst_case(&self, variances: &[f64], inert: &[bool], nominal_err: f64) -> WorstCase {
        // Worst case: the corners of the largest parameter contributors, the others nominal.
        // The parameters' tolerances first, then the steel ones (as `variances` lists them).
        let n_params = self.tols.len();
        // A tolerance that acts on nothing spends no corner.
        let mut ranked: Vec<usize> =
            (0..n_params + self.opts.steel.len()).filter(|i| !inert.get(*i).copied().unwrap_or(false)).collect();
        ranked.sort_by(|a, b| variances[*b].total_cmp(&variances[*a]));
        let k = ranked.len().min(self.opts.corners.clamp(1, 12));
        let top = &ranked[..k];
        let corner_results: Vec<(f64, Vec<(String, f64)>)> = (0..(1usize << k))
            .into_par_iter()
            .filter_map(|mask| {
                let mut d = self.sc.design.clone();
                let mut steel = self.steel_nominal.clone();
                let mut set = Vec::new();
                for (b, &i) in top.iter().enumerate() {
                    let sign = if mask >> b & 1 == 1 { 1.0 } else { -1.0 };
                    if i < n_params {
                        let v = self.extreme_value(i, sign);
                        d.set(self.tols[i].param, v).ok()?;
                        set.push((self.tols[i].param.to_string(), v));
                    } else {
                        let s = i - n_params;
                        let v = self.steel_nominal[s] + sign * self.opts.distribution.extreme() * self.steel_widths[s];
                        steel[s] = v;
                        set.push((self.opts.steel[s].name(), v));
                    }
                }
                let law = self.ev.law(&d, &[], &steel);
                let mut fmax = 0.0f64;
                self.ev.over(&law, &self.table, Some(&self.levers), |_, fy| fmax = fmax.max(fy.map_or(0.0, f64::abs)));
                Some((fmax, set))
            })
            .collect();
        let worst = corner_results.iter().max_by(|a, b| a.0.total_cmp(&b.0));
        WorstCase {
            point_force_error_n: worst.map_or(nominal_err, |w| w.0),
            parameters: worst.map(|w| w.1.iter().map(|(p, v)| (p.clone(), *v)).collect()).unwrap_or_default(),
            corners: corner_results.len(),
            band_scatter_left_out: !self.banded.is_empty(),
        }
    }

    /// The samples the fans draw (the first ones of the Monte Carlo).
    fn fan_samples(&self) -> usize {
        self.opts.samples.min(400)
    }

    /// The fans' lines: each joint swept over its range, the others at the reference pose; where
    /// the force error is undefined all along that line (the arm straight or folded at the
    /// reference, as with J2 = 0), one other joint moves to the nearest angle of its grid where the
    /// line has the most defined poses (see [`Fan::reference_rad`]).
    fn fan_lines(&self, nominal_law: &TrigLaw) -> Vec<FanLine> {
        let reference = crate::linkage::pose::joint_angles(&self.sc.workspace.reference_pose(self.joints));
        let steps = self.sc.workspace.steps.clamp(2, 200);
        let grid = |j: usize| -> Vec<f64> {
            let r = self.sc.workspace.range(j);
            (0..steps).map(|i| r[0] + (r[1] - r[0]) * i as f64 / (steps - 1) as f64).collect()
        };
        let line_at = |j: usize, held: &[f64]| -> FanLine {
            let angles = grid(j);
            let line: Vec<Vec<f64>> = angles
                .iter()
                .map(|a| {
                    let mut rel = held.to_vec();
                    rel[j] = *a;
                    crate::linkage::pose::pose_from_joint_angles(&rel)
                })
                .collect();
            let table = PoseTable::new(&line, self.joints);
            let levers = self.ev.levers(nominal_law, &table);
            FanLine { angles, table, levers, reference_rad: held.to_vec(), reference_moved: false }
        };
        let defined = |l: &FanLine| l.levers.defined.iter().filter(|d| **d).count();
        (0..self.joints)
            .map(|j| {
                let mut best = line_at(j, &reference);
                if defined(&best) > 0 {
                    return best;
                }
                // Nearest first: the first line found with every pose defined ends the search.
                let mut held: Vec<(f64, usize, f64)> = (0..self.joints)
                    .filter(|k| *k != j)
                    .flat_map(|k| {
                        let r = reference[k];
                        grid(k).into_iter().map(move |a| ((a - r).abs(), k, a))
                    })
                    .filter(|(d, _, _)| *d > 0.0)
                    .collect();
                held.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                for (_, k, a) in held {
                    let mut rel = reference.clone();
                    rel[k] = a;
                    let line = line_at(j, &rel);
                    if defined(&line) > defined(&best) {
                        best = FanLine { reference_moved: true, ..line };
                        if defined(&best) == best.angles.len() {
                            break;
                        }
                    }
                }
                best
            })
            .collect()
    }

    /// Fans: per line, the spread of |F_y| over the fans' samples (`rows`, from the Monte
    /// Carlo) at each pose, and the nominal design's.
    fn fans(&self, nominal_law: &TrigLaw, lines: Vec<FanLine>, rows: Vec<Vec<Vec<f64>>>) -> Vec<Fan> {
        let mut fans = Vec::new();
        for (j, (FanLine { angles, table: line, levers: line_levers, reference_rad, reference_moved }, rows)) in
            lines.into_iter().zip(rows).enumerate()
        {
            let mut fan = Fan {
                joint: j + 1,
                reference_moved,
                reference_rad,
                angle_rad: angles,
                p50: Vec::new(),
                p95: Vec::new(),
                max: Vec::new(),
                nominal: Vec::new(),
            };
            self.ev
                .over(nominal_law, &line, Some(&line_levers), |_, fy| fan.nominal.push(fy.map_or(f64::NAN, f64::abs)));
            for a in 0..line.len() {
                // Where the force error is undefined (the arm straight or folded), the fan has no
                // value: null in JSON, a gap in the plot.
                let mut col: Vec<f64> = rows.iter().map(|r| r[a]).filter(|x| x.is_finite()).collect();
                if col.is_empty() || !fan.nominal[a].is_finite() {
                    fan.p50.push(f64::NAN);
                    fan.p95.push(f64::NAN);
                    fan.max.push(f64::NAN);
                    continue;
                }
                let s = Stats::of(&mut col);
                fan.p50.push(s.p50);
                fan.p95.push(s.p95);
                fan.max.push(s.max);
            }
            fans.push(fan);
        }
        fans
    }
}

/// Whether the parameters' tolerances and the steel ones suit `sc`: at least one of either, each
/// as [`check_tolerances`] and [`check_steel_tolerances`] ask.
pub fn check_request(sc: &Scenario, tols: &[Tolerance], steel: &[SteelTolerance]) -> Result<()> {
    if !tols.is_empty() || steel.is_empty() {
        check_tolerances(&sc.design, tols)?;
    }
    check_steel_tolerances(sc, steel)
}

pub fn tolerance(sc: &Scenario, tols: &[Tolerance], opts: &ToleranceOptions) -> Result<ToleranceReport> {
    let started = std::time::Instant::now();
    let design = &sc.design;
    check_request(sc, tols, &opts.steel)?;
    if opts.samples == 0 {
        return Err(CoreError::Tolerance("samples must be at least 1".into()));
    }
    let point = opts.point.unwrap_or_else(|| hand(design));
    point.check(design).map_err(CoreError::Tolerance)?;
    let joints = design.linkage().links() - 1;
    // Where the workspace takes a band beyond the stretch its law was fitted to, the torques
    // there rest on an extrapolated law: said in the report, by spring and stretch.
    let band_extrapolation = if sc.spring_bands.is_empty() {
        Vec::new()
    } else {
        let checks = crate::bands::material::check_bands_in(design, &sc.materials, &sc.spring_bands, &sc.workspace)?;
        crate::bands::material::extrapolations(&checks)
    };
    let poses = sc.workspace.poses(joints);
    let most = max_samples(poses.len());
    if opts.samples > most {
        return Err(CoreError::Tolerance(format!(
            "samples must be 1 to {most} over this workspace's {} poses, got {} (at most {MAX_SAMPLES} samples \
             and {MAX_SAMPLE_POSES} sample-poses; a coarser workspace allows more)",
            poses.len(),
            opts.samples
        )));
    }
    let ev = Evaluator { sc, point, steel: &opts.steel };
    let point_force_excluded_poses = {
        let mut geo = PoseGeometry::default();
        poses
            .iter()
            .filter(|pose| {
                design.geometry_into(pose, &mut geo);
                !point_force_defined(&geo, pose, point)
            })
            .count()
    };
    // The banded materials, and how many fit parameters each scatters.
    let banded: Vec<&Material> = if opts.band_scatter {
        let mut v: Vec<&Material> = Vec::new();
        for sb in &sc.spring_bands {
            if let Some(m) = sc.materials.iter().find(|m| m.name == sb.material)
                && m.result.is_some()
                && !v.iter().any(|x| x.name == m.name)
            {
                v.push(m);
            }
        }
        v
    } else {
        Vec::new()
    };
    if point_force_excluded_poses == poses.len() {
        return Err(CoreError::Tolerance(format!(
            "the force at link {}'s point ({:.1}, {:.1}) mm is undefined at every pose of the workspace: the point \
             cannot resist a force there (it sits on a joint's axis, or the joints before it line up with it); \
             choose another point",
            point.link,
            point.local_m[0] * 1e3,
            point.local_m[1] * 1e3
        )));
    }
    let dist = opts.distribution;
    let nominal_values: Vec<f64> = tols.iter().map(|t| design.get(t.param)).collect();
    let widths: Vec<f64> = tols.iter().zip(&nominal_values).map(|(t, v)| t.width(*v)).collect();
    for ((t, v), w) in tols.iter().zip(&nominal_values).zip(&widths) {
        if *w == 0.0 {
            return Err(CoreError::Tolerance(format!(
                "{}: a relative tolerance of a value of 0 is 0; give it in SI units (e.g. {}=0.001)",
                t.param, t.param
            )));
        }
        // The draws (uniform: ± the tolerance; normal: the worst case's 3σ) stay physical.
        // (A reach within rounding of 0 is 0: 0.3 − 3 × 0.1 is no negative mass.)
        let reach = Some(v - dist.extreme() * w).filter(|r| r.abs() > 1e-12 * v.abs()).unwrap_or(0.0);
        if let Some(what) = unphysical(t.param, reach) {
            let (unit, show) = (t.param.dimension().unit(), |x: f64| crate::limits::show_rounded(x, 4));
            let how = if dist == Distribution::Normal { " (3σ of a normal draw)" } else { "" };
            return Err(CoreError::Tolerance(format!(
                "{} = {} {unit} with a tolerance of {} {unit}: the draws reach {} {unit}{how}, {what}; narrow the \
                 tolerance below {} {unit} ({} % of the value)",
                t.param,
                show(*v),
                show(*w),
                show(reach),
                show(v.abs() / dist.extreme()),
                show(100.0 / dist.extreme()),
            )));
        }
    }

    let (steel_nominal, steel_widths) = steel_spreads(sc, &opts.steel, dist)?;

    // The nominal design.
    let table = PoseTable::new(&poses, joints);
    let nominal_law = ev.law(design, &[], &[]);
    let levers = ev.levers(&nominal_law, &table);
    let mut nominal_err = 0.0f64;
    ev.over(&nominal_law, &table, Some(&levers), |_, fy| nominal_err = nominal_err.max(fy.map_or(0.0, f64::abs)));

    let run = Run {
        sc,
        ev,
        tols,
        opts,
        banded,
        nominal_values,
        widths,
        steel_nominal,
        steel_widths,
        poses,
        table,
        levers,
        joints,
    };
    let lines = run.fan_lines(&nominal_law);
    let spread = run.monte_carlo(&lines)?;
    let (sensitivity, variances) = run.sensitivity()?;
    let inert = run.inert(&nominal_law);
    let worst_case = run.worst_case(&variances, &inert, nominal_err);
    let inert_tolerances = run.tols.iter().zip(&inert).filter(|(_, i)| **i).map(|(t, _)| t.param.to_string()).collect();
    let MonteCarlo { samples, joint_torque_nm, point_force_error_n, fan_rows } = spread;
    let fans = run.fans(&nominal_law, lines, fan_rows);
    let poses = run.poses.len();
    let report = ToleranceReport {
        samples,
        poses,
        distribution: dist,
        point,
        joint_torque_nm,
        point_force_error_n,
        nominal_point_force_error_n: nominal_err,
        nominal_not_balanced: if sc.followers.is_empty() {
            crate::balanced::Verification::of(&sc.design).warning()
        } else {
            None
        },
        point_force_excluded_poses,
        band_extrapolation,
        inert_tolerances,
        sensitivity,
        worst_case,
        fans,
        seconds: started.elapsed().as_secs_f64(),
    };
    Ok(report)
}

/// The steel tolerances' nominal values and widths, each checked to keep its draws physical (no
/// negative initial tension or radius, and a width that is not 0).
fn steel_spreads(sc: &Scenario, steel: &[SteelTolerance], dist: Distribution) -> Result<(Vec<f64>, Vec<f64>)> {
    let (mut nominal, mut widths) = (Vec::new(), Vec::new());
    for t in steel {
        let Some(c) = sc.spring_coils.iter().find(|c| c.spring == t.spring) else { continue };
        let v = t.nominal(c);
        let w = match t.spread {
            Spread::Absolute(a) => a,
            Spread::Relative(r) => r * v.abs(),
        };
        let name = t.name();
        if w == 0.0 {
            return Err(CoreError::Tolerance(format!(
                "{name}: a relative tolerance of a value of 0 is 0; give it in SI units (e.g. {name}=0.0005)"
            )));
        }
        let (unit, scale) = match t.quantity {
            SteelQuantity::InitialTension => ("N", 1.0),
            SteelQuantity::PulleyRadius => ("mm", 1e3),
        };
        if t.quantity == SteelQuantity::PulleyRadius && v == 0.0 {
            return Err(CoreError::Tolerance(format!(
                "{name}: spring {}'s pulley is a pin (r = 0), whose radius cannot scatter; give it a pulley \
                 of a radius first",
                t.spring
            )));
        }
        let reach = v - dist.extreme() * w;
        if reach < 0.0 {
            let how = if dist == Distribution::Normal { " (3σ of a normal draw)" } else { "" };
            return Err(CoreError::Tolerance(format!(
                "{name} = {:.3} {unit} with a tolerance of {:.3} {unit}: the draws reach {:.3} {unit}{how}, below 0; \
                 narrow the tolerance below {:.3} {unit}",
                v * scale,
                w * scale,
                reach * scale,
                v * scale / dist.extreme()
            )));
        }
        nominal.push(v);
        widths.push(w);
    }
    Ok((nominal, widths))
}
