//! Test-rig measurements of an arm support: import in both conventions, comparison with the
//! ideal lines (deviation, RMS and maximum per set and per elevation region, hysteresis between
//! downward and upward runs, repeatability), and the predicted line of a prototype whose springs
//! are real bands.
//!
//! Angles are in degrees here, as the rig and its tables give them: φ1 elbow flexion, φ2 the
//! orientation of the flexion plane (0° type A, a second force at the wrist for type B), φ3 the
//! elevation of the upper arm (0° hanging down, 90° horizontal), φ4 the orientation of the
//! elevation plane.

use serde::{Deserialize, Serialize};

use crate::arm::design::ArmParam;
use crate::arm::design::{ArmDesign, Rig};
use crate::bands::material::{Material, SpringBands};
use crate::error::{CoreError, Result};
use crate::io::import::{Field, Quantity, Table, UnitAssumed};

/// One rig reading.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RigPoint {
    pub phi1_deg: f64,
    pub phi2_deg: f64,
    pub phi3_deg: f64,
    pub phi4_deg: f64,
    /// `A` (one force at the elbow) or `B` (forces at the elbow and the wrist).
    pub kind: char,
    /// `D1`, `U1`, `D2`, `U2`: down or up, repetition 1 or 2.
    pub sequence: String,
    pub f_elbow_n: f64,
    /// The wrist force (type B).
    pub f_wrist_n: Option<f64>,
}

/// Which convention a rig table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Convention {
    /// The paper's states: φ1…φ4, type, sequence, force at elbow, force at wrist.
    PaperStates,
    /// The rig's raw tables: plane P1/P2, elbow angle α, x, y, e, w, D1/U1/D2/U2.
    RawTable,
}

impl Convention {
    /// The convention in words (`the rig's raw table`).
    pub fn words(self) -> &'static str {
        match self {
            Convention::PaperStates => "the paper's states table",
            Convention::RawTable => "the rig's raw table",
        }
    }
}

const PHI: [Field; 4] = [
    Field { what: "φ1", names: &["phi1", "φ1"] },
    Field { what: "φ2", names: &["phi2", "φ2"] },
    Field { what: "φ3", names: &["phi3", "φ3"] },
    Field { what: "φ4", names: &["phi4", "φ4"] },
];
const TYPE: Field = Field { what: "type", names: &["type"] };
const SEQUENCE: Field = Field { what: "sequence", names: &["sequence", "seq"] };
const ELBOW: Field =
    Field { what: "elbow force", names: &["f_elbow", "elbow", "force at elbow", "elbow force", "f elbow"] };
const WRIST: Field =
    Field { what: "wrist force", names: &["f_wrist", "wrist", "force at wrist", "wrist force", "f wrist"] };
const PLANE: Field = Field { what: "plane", names: &["plane"] };
const ALPHA: Field = Field { what: "elbow angle α", names: &["alpha", "α", "elbow angle"] };
const X: Field = Field { what: "x", names: &["x"] };
const Y: Field = Field { what: "y", names: &["y"] };
const E: Field = Field { what: "e", names: &["e"] };
const W: Field = Field { what: "w", names: &["w"] };
const RUN: Field = Field { what: "run label", names: &["run", "sequence", "seq", "label"] };

/// A rig table read: its convention, its readings, and the units taken for columns whose
/// header gives none.
#[derive(Debug, Clone, PartialEq)]
pub struct RigReading {
    pub convention: Convention,
    pub points: Vec<RigPoint>,
    pub units_assumed: Vec<UnitAssumed>,
}

/// The largest force a rig reading of an arm support may have: its spring scales read 0 to 25 N
/// (an arm weighs about 20 N); a reading beyond is in another unit.
pub const RIG_MAX_FORCE_N: f64 = 100.0;

/// The column of field `f` (`None` where it is optional and absent), checked for its unit:
/// angles in degrees, forces in a unit of force; a column without a unit is taken in the rig's
/// units (degrees; newtons, which its spring scales read) and said so in `assumed`. A column of
/// labels (a type, a run, a plane) has no unit.
fn rig_column(
    t: &Table,
    f: &Field,
    force: bool,
    required: bool,
    assumed: &mut Vec<UnitAssumed>,
) -> Result<Option<usize>> {
    column_of(t, f, force, required, false, assumed)
}

/// [`rig_column`] for a column of labels.
fn rig_labels(t: &Table, f: &Field, required: bool) -> Result<Option<usize>> {
    column_of(t, f, false, required, true, &mut Vec::new())
}

fn column_of(
    t: &Table,
    f: &Field,
    force: bool,
    required: bool,
    label: bool,
    assumed: &mut Vec<UnitAssumed>,
) -> Result<Option<usize>> {
    let Some(i) = t.field(f, None)? else {
        return if required {
            Err(CoreError::Import(format!(
                "{}rig table: no {} column (looked for {})",
                t.origin(),
                f.what,
                f.names.join(", ")
            )))
        } else {
            Ok(None)
        };
    };
    let c = &t.columns[i];
    if label {
        return Ok(Some(i));
    }
    match (&c.unit, force) {
        (None, _) if c.unit_written.is_some() || c.quantity == Quantity::Text => {
            let q = if force { Quantity::Force } else { Quantity::Other };
            t.check_unit(i, f.what, q)?;
        }
        (None, true) => assumed.push(UnitAssumed {
            column: c.name.clone(),
            unit: "N".into(),
            why: "the rig's forces are read in newtons (its spring scales read 0 to 25 N)".into(),
        }),
        (None, false) => assumed.push(UnitAssumed {
            column: c.name.clone(),
            unit: "deg".into(),
            why: "the rig's angles are read in degrees".into(),
        }),
        (Some(_), true) => t.check_unit(i, f.what, Quantity::Force)?,
        (Some(u), false) if u.symbol.to_lowercase().starts_with("deg") || u.symbol == "°" => {}
        (Some(u), false) => {
            return Err(CoreError::Import(format!(
                "{}rig table: the {} column \"{}\" is in {}: the rig's angles are read in degrees (deg)",
                t.origin(),
                f.what,
                c.name,
                u.symbol
            )));
        }
    }
    Ok(Some(i))
}

/// Cell `r` of column `c` as a number, or an error naming the file, the line and the column.
fn rig_number(t: &Table, c: usize, r: usize, what: &str) -> Result<f64> {
    let at = || format!("{}rig table line {}, column `{}`", t.origin(), t.line_of(r), t.columns[c].name);
    match t.columns[c].number(r) {
        Ok(Some(v)) => Ok(v),
        Ok(None) => {
            Err(CoreError::Import(format!("{}: the cell is empty (a row cut short?) where {what} belongs", at())))
        }
        Err(why) => Err(CoreError::Import(format!("{}: {why} where {what} belongs", at()))),
    }
}

fn rig_label(t: &Table, c: usize, r: usize) -> String {
    t.columns[c].label(r).map_or(String::new(), |s| s.trim().to_string())
}

/// The run of row `r` (`D1`, `U2`, …), upper case; an empty cell names the line and the column.
fn rig_run(t: &Table, c: usize, r: usize) -> Result<String> {
    let run = rig_label(t, c, r).to_uppercase();
    if run.is_empty() {
        return Err(CoreError::Import(format!(
            "{}rig table line {}, column `{}`: the cell is empty (a row cut short?) where the run (D1, U1, D2 or U2) belongs",
            t.origin(),
            t.line_of(r),
            t.columns[c].name
        )));
    }
    Ok(run)
}

/// Reads rig points from an imported table in either convention (recognised by its column names).
pub fn rig_points(t: &Table) -> Result<(Convention, Vec<RigPoint>)> {
    rig_reading(t).map(|r| (r.convention, r.points))
}

/// [`rig_points`] with the units taken for columns whose header gives none.
pub fn rig_reading(t: &Table) -> Result<RigReading> {
    let mut assumed = Vec::new();
    let mut out = Vec::new();
    if PHI[0].find(t).is_some() {
        let mut phi = [0usize; 4];
        for k in 0..4 {
            phi[k] = rig_column(t, &PHI[k], false, true, &mut assumed)?.unwrap_or(0);
        }
        let ty = rig_labels(t, &TYPE, true)?.unwrap_or(0);
        let seq = rig_labels(t, &SEQUENCE, true)?.unwrap_or(0);
        let fe = rig_column(t, &ELBOW, true, true, &mut assumed)?.unwrap_or(0);
        let fw = rig_column(t, &WRIST, true, false, &mut assumed)?;
        for r in 0..t.rows() {
            let kind = rig_label(t, ty, r).chars().next().unwrap_or('A').to_ascii_uppercase();
            let w = match fw {
                Some(c) if kind == 'B' => Some(rig_number(t, c, r, "the wrist force")?),
                _ => None,
            };
            out.push(RigPoint {
                phi1_deg: rig_number(t, phi[0], r, "an angle")?,
                phi2_deg: rig_number(t, phi[1], r, "an angle")?,
                phi3_deg: rig_number(t, phi[2], r, "an angle")?,
                phi4_deg: rig_number(t, phi[3], r, "an angle")?,
                kind,
                sequence: rig_run(t, seq, r)?,
                f_elbow_n: rig_number(t, fe, r, "a force")?,
                f_wrist_n: w,
            });
        }
        let pts = check(t, out, [Some(phi[0]), Some(phi[1]), Some(phi[2]), Some(phi[3]), Some(fe)])?;
        return Ok(RigReading { convention: Convention::PaperStates, points: pts, units_assumed: assumed });
    }
    if PLANE.find(t).is_some() {
        let plane = rig_labels(t, &PLANE, true)?.unwrap_or(0);
        let alpha = rig_column(t, &ALPHA, false, true, &mut assumed)?.unwrap_or(0);
        let x = rig_column(t, &X, false, true, &mut assumed)?.unwrap_or(0);
        let y = rig_column(t, &Y, false, true, &mut assumed)?.unwrap_or(0);
        let e = rig_column(t, &E, true, true, &mut assumed)?.unwrap_or(0);
        let w = rig_column(t, &W, true, false, &mut assumed)?;
        let seq = rig_labels(t, &RUN, true)?.unwrap_or(0);
        for r in 0..t.rows() {
            let p = rig_label(t, plane, r).to_uppercase();
            let phi4 = match p.as_str() {
                "P1" => 90.0,
                "P2" => 45.0,
                other => {
                    return Err(CoreError::Import(format!(
                        "{}rig table line {}, column `{}`: plane `{other}` is not P1 or P2",
                        t.origin(),
                        t.line_of(r),
                        t.columns[plane].name
                    )));
                }
            };
            let wv = match w {
                Some(c) => t.columns[c]
                    .number(r)
                    .map_err(|why| {
                        CoreError::Import(format!(
                            "{}rig table line {}, column `{}`: {why} where a force belongs",
                            t.origin(),
                            t.line_of(r),
                            t.columns[c].name
                        ))
                    })?
                    .filter(|v| *v != 0.0),
                None => None,
            };
            out.push(RigPoint {
                phi1_deg: 180.0 - rig_number(t, alpha, r, "an angle")?,
                phi2_deg: rig_number(t, x, r, "an angle")?,
                phi3_deg: 90.0 - rig_number(t, y, r, "an angle")?,
                phi4_deg: phi4,
                kind: if wv.is_some() { 'B' } else { 'A' },
                sequence: rig_run(t, seq, r)?,
                f_elbow_n: rig_number(t, e, r, "a force")?,
                f_wrist_n: wv,
            });
        }
        let pts = check(t, out, [Some(alpha), Some(x), Some(y), None, Some(e)])?;
        return Ok(RigReading { convention: Convention::RawTable, points: pts, units_assumed: assumed });
    }
    Err(CoreError::ChooseColumns {
        table: "rig table",
        detail: "not a rig table: expected the paper's states (phi1…phi4, type, sequence, elbow, wrist) or the rig's raw table (plane, alpha, x, y, e, w, run)".into(),
    })
}

/// Every reading has plausible angles and force, a type and a run label; a message names the
/// file, the line and the column. `numeric`: the columns φ1, φ2, φ3, φ4 and the elbow force are
/// read from (`None`: derived from a label, as a raw table's φ4 from its plane).
fn check(t: &Table, pts: Vec<RigPoint>, numeric: [Option<usize>; 5]) -> Result<Vec<RigPoint>> {
    let at = |i: usize, col: usize| {
        format!("{}rig table line {}, column `{}`", t.origin(), t.line_of(i), t.columns[col].name)
    };
    for (i, p) in pts.iter().enumerate() {
        for (v, col) in [(Some(p.f_elbow_n), numeric[4]), (p.f_wrist_n, None)] {
            if let Some(v) = v
                && v.abs() > RIG_MAX_FORCE_N
            {
                let at = col.map_or(format!("{}rig table line {}", t.origin(), t.line_of(i)), |c| at(i, c));
                return Err(CoreError::Import(format!(
                    "{at}: a force of {} N is beyond what the rig's scales read for an arm support ({RIG_MAX_FORCE_N} N \
                     at most; its scales read 0 to 25 N): a force in another unit?",
                    crate::limits::show_rounded(v, 6)
                )));
            }
        }
        let values = [p.phi1_deg, p.phi2_deg, p.phi3_deg, p.phi4_deg, p.f_elbow_n];
        for (k, (col, v)) in numeric.iter().zip(values).enumerate() {
            let kind = if k == 4 { crate::limits::Kind::Force } else { crate::limits::Kind::AngleDeg };
            if let Some(&col) = col.as_ref()
                && !kind.holds(v)
            {
                return Err(CoreError::Import(format!(
                    "{}: {} is not a plausible {}",
                    at(i, col),
                    crate::limits::show(v),
                    kind.range().3
                )));
            }
        }
        if !matches!(p.kind, 'A' | 'B') {
            return Err(CoreError::Import(format!(
                "{}rig table line {}: type `{}` is not A or B",
                t.origin(),
                t.line_of(i),
                p.kind
            )));
        }
        let s = p.sequence.as_bytes();
        if !(s.len() == 2 && (s[0] == b'D' || s[0] == b'U') && s[1].is_ascii_digit()) {
            return Err(CoreError::Import(format!(
                "{}rig table line {}: run `{}` is not D1, U1, D2 or U2",
                t.origin(),
                t.line_of(i),
                p.sequence
            )));
        }
        if let Some(w) = p.f_wrist_n.filter(|w| !crate::limits::Kind::Force.holds(*w)) {
            return Err(CoreError::Import(format!(
                "{}rig table line {}: wrist force {} N is not plausible",
                t.origin(),
                t.line_of(i),
                crate::limits::show(w)
            )));
        }
    }
    if pts.is_empty() {
        return Err(CoreError::Import(format!("{}the rig table has no readings", t.origin())));
    }
    Ok(pts)
}

/// The force a compared reading stands for: at the elbow, or at the wrist (type B).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Site {
    Elbow,
    Wrist,
}

/// One compared force.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Compared {
    pub phi3_deg: f64,
    pub sequence: String,
    pub site: Site,
    pub measured_n: f64,
    pub ideal_n: f64,
    /// With the springs' real laws (where the project has bands or steel springs).
    pub predicted_n: Option<f64>,
    pub deviation_n: f64,
}

/// RMS and maximum |deviation| (N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Stats {
    pub rms: f64,
    pub max: f64,
    pub n: usize,
}

fn stats<'a>(it: impl Iterator<Item = &'a Compared>) -> Stats {
    let d: Vec<f64> = it.map(|c| c.deviation_n).collect();
    if d.is_empty() {
        return Stats::default();
    }
    Stats {
        rms: (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt(),
        max: d.iter().map(|x| x.abs()).fold(0.0, f64::max),
        n: d.len(),
    }
}

/// A measurement set: fixed φ1, φ2, φ4 and type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SetComparison {
    pub phi1_deg: f64,
    pub phi2_deg: f64,
    pub phi4_deg: f64,
    pub kind: char,
    pub points: Vec<Compared>,
    pub all: Stats,
    /// φ3 ≤ 70°.
    pub low: Stats,
    /// φ3 ≥ 90°.
    pub high: Stats,
    /// Mean (up − down)/2 over the same φ3, repetition and site: the friction estimate (N).
    pub hysteresis_n: Option<f64>,
    /// RMS difference between the two repetitions at the same φ3, direction and site (N).
    pub repeatability_n: Option<f64>,
}

/// How the arm's springs are made, for the line the rig should read: ideal, bands of fitted
/// materials, or steel springs behind wires and pulleys.
#[derive(Debug, Clone, Copy, Default)]
pub struct SpringLaws<'a> {
    pub materials: &'a [Material],
    pub bands: &'a [SpringBands],
    pub coils: &'a [crate::coil::fit::SpringCoil],
}

impl<'a> SpringLaws<'a> {
    /// Every spring ideal (the ideal lines).
    pub fn ideal() -> SpringLaws<'static> {
        SpringLaws::default()
    }

    /// A project's springs as it makes them.
    pub fn of(p: &'a crate::io::project::Project) -> SpringLaws<'a> {
        SpringLaws { materials: &p.materials, bands: &p.spring_bands, coils: &p.spring_coils }
    }

    /// Whether any spring is made of something (a predicted line differs from the ideal).
    pub fn any_real(&self) -> bool {
        !self.bands.is_empty() || !self.coils.is_empty()
    }
}

/// Spring torques (N·m) about the shoulder and the elbow of the arm-as-linkage at a rig pose,
/// from each spring's tension: ideal ZFLS k·L, the bands' law where the spring is banded, or the
/// wire's pull along its path from the pulley where it is a steel spring.
fn spring_torques(arm: &ArmDesign, phi1_deg: f64, phi3_deg: f64, laws: &SpringLaws) -> Result<(f64, f64)> {
    let (design, _) = arm.as_linkage()?;
    let (materials, bands, coils) = (laws.materials, laws.bands, laws.coils);
    let pose = linkage_pose(phi1_deg, phi3_deg);
    let mut t = design.spring_torques_with(&pose, |j, l| {
        if coils.iter().any(|c| c.spring == j) {
            return Ok(0.0);
        }
        match bands.iter().find(|s| s.spring == j) {
            Some(sb) => {
                let m = materials
                    .iter()
                    .find(|m| m.name == sb.material)
                    .ok_or_else(|| CoreError::Fit(format!("no material named `{}`", sb.material)))?;
                Ok(sb.bands as f64
                    * m.band_force(l + sb.mount_offset_m)
                        .ok_or_else(|| CoreError::Fit(format!("material `{}` is not fitted", m.name)))?)
            }
            None => Ok(design.get(crate::linkage::param::Param::K(j)) * l),
        }
    })?;
    if !coils.is_empty() {
        let geo = design.geometry(&pose);
        let laws: Vec<_> = coils.iter().map(|c| c.wire_law()).collect();
        crate::coil::pulley::add_wire_torques(&design, &laws, &geo, &mut t)?;
    }
    Ok((t[0], t[1]))
}

/// The rig forces the springs supply at a pose: (type A elbow force, type B elbow, type B wrist).
/// With ideal springs these are the ideal lines.
pub fn supplied_forces(
    arm: &ArmDesign,
    rig: &Rig,
    phi1_deg: f64,
    phi3_deg: f64,
    laws: &SpringLaws,
) -> Result<(f64, f64, f64)> {
    // With the lower arm vertical its weight has no lever about the elbow and the wrist force
    // is 0/0: take the limit from both sides.
    if (phi1_deg + phi3_deg).to_radians().sin().abs() < 1e-9 {
        let a = supplied_forces(arm, rig, phi1_deg, phi3_deg - 1e-3, laws)?;
        let b = supplied_forces(arm, rig, phi1_deg, phi3_deg + 1e-3, laws)?;
        return Ok(((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0, (a.2 + b.2) / 2.0));
    }
    let (ts, te) = spring_torques(arm, phi1_deg, phi3_deg, laws)?;
    Ok(forces_from_torques(arm, rig, phi1_deg, phi3_deg, ts, te))
}

/// The rig forces (type A elbow, type B elbow, type B wrist) from the springs' torques about the
/// shoulder and the elbow at a pose.
pub fn forces_from_torques(
    arm: &ArmDesign,
    rig: &Rig,
    phi1_deg: f64,
    phi3_deg: f64,
    ts: f64,
    te: f64,
) -> (f64, f64, f64) {
    let (l, s2, g) = (arm.get(ArmParam::L), arm.get(ArmParam::S2), arm.get(ArmParam::G));
    let (s3, s13) = (phi3_deg.to_radians().sin(), (phi1_deg + phi3_deg).to_radians().sin());
    let structure = rig.ms_kg * g * rig.ss_m / l;
    let f_a = ts / (l * s3) - structure;
    let f_b2 = te / (s2 * s13);
    let f_b1 = (ts - f_b2 * (l * s3 + s2 * s13)) / (l * s3) - structure;
    (f_a, f_b1, f_b2)
}

/// The rig pose as the arm-as-linkage's absolute link angles (rad).
pub fn linkage_pose(phi1_deg: f64, phi3_deg: f64) -> [f64; 2] {
    let th2 = (phi3_deg - 90.0).to_radians();
    [th2, th2 + phi1_deg.to_radians()]
}

/// Compares rig points with the ideal lines (and the predicted line when springs are bands or
/// steel springs).
pub fn compare(arm: &ArmDesign, rig: &Rig, points: &[RigPoint], laws: &SpringLaws) -> Result<Vec<SetComparison>> {
    let mut sets: Vec<SetComparison> = Vec::new();
    for p in points {
        let key = |s: &SetComparison| {
            s.phi1_deg == p.phi1_deg && s.phi2_deg == p.phi2_deg && s.phi4_deg == p.phi4_deg && s.kind == p.kind
        };
        let idx = match sets.iter().position(key) {
            Some(i) => i,
            None => {
                sets.push(SetComparison {
                    phi1_deg: p.phi1_deg,
                    phi2_deg: p.phi2_deg,
                    phi4_deg: p.phi4_deg,
                    kind: p.kind,
                    points: Vec::new(),
                    all: Stats::default(),
                    low: Stats::default(),
                    high: Stats::default(),
                    hysteresis_n: None,
                    repeatability_n: None,
                });
                sets.len() - 1
            }
        };
        let ideal = arm.ideal(rig, p.phi1_deg, p.phi3_deg);
        if ![ideal.f_a, ideal.f_b1, ideal.f_b2].iter().all(|v| v.is_finite()) {
            return Err(CoreError::Import(format!(
                "the reading at φ1 = {}°, φ3 = {}° ({}, {}) has no ideal line there (the type A force is undefined where sin φ3 = 0, and the design must be finite)",
                p.phi1_deg, p.phi3_deg, p.kind, p.sequence
            )));
        }
        let predicted =
            if laws.any_real() { Some(supplied_forces(arm, rig, p.phi1_deg, p.phi3_deg, laws)?) } else { None };
        let mut push = |site: Site, measured: f64, ideal: f64, predicted: Option<f64>| {
            sets[idx].points.push(Compared {
                phi3_deg: p.phi3_deg,
                sequence: p.sequence.clone(),
                site,
                measured_n: measured,
                ideal_n: ideal,
                predicted_n: predicted,
                deviation_n: measured - ideal,
            });
        };
        if p.kind == 'A' {
            push(Site::Elbow, p.f_elbow_n, ideal.f_a, predicted.map(|x| x.0));
        } else {
            push(Site::Elbow, p.f_elbow_n, ideal.f_b1, predicted.map(|x| x.1));
            if let Some(w) = p.f_wrist_n {
                push(Site::Wrist, w, ideal.f_b2, predicted.map(|x| x.2));
            }
        }
    }
    for s in &mut sets {
        s.all = stats(s.points.iter());
        s.low = stats(s.points.iter().filter(|c| c.phi3_deg <= 70.0));
        s.high = stats(s.points.iter().filter(|c| c.phi3_deg >= 90.0));
        let find = |seq: &str, c: &Compared| {
            s.points
                .iter()
                .find(|o| o.sequence == seq && o.phi3_deg == c.phi3_deg && o.site == c.site)
                .map(|o| o.measured_n)
        };
        let hyst: Vec<f64> = s
            .points
            .iter()
            .filter(|c| c.sequence.starts_with('D'))
            .filter_map(|c| find(&format!("U{}", &c.sequence[1..]), c).map(|u| (u - c.measured_n) / 2.0))
            .collect();
        s.hysteresis_n = (!hyst.is_empty()).then(|| hyst.iter().sum::<f64>() / hyst.len() as f64);
        let rep: Vec<f64> = s
            .points
            .iter()
            .filter(|c| c.sequence.ends_with('1'))
            .filter_map(|c| find(&format!("{}2", &c.sequence[..1]), c).map(|m2| m2 - c.measured_n))
            .collect();
        s.repeatability_n =
            (!rep.is_empty()).then(|| (rep.iter().map(|x| x * x).sum::<f64>() / rep.len() as f64).sqrt());
    }
    Ok(sets)
}
