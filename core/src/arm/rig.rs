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
use crate::io::import::{Quantity, Table};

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

fn col(t: &Table, names: &[&str]) -> Option<usize> {
    t.columns.iter().position(|c| {
        let n = c.name.trim().to_lowercase();
        names.iter().any(|k| {
            n == *k
                || n.starts_with(&format!("{k} "))
                || n.starts_with(&format!("{k}("))
                || n.starts_with(&format!("{k} ["))
        })
    })
}

fn need(t: &Table, names: &[&str], what: &str) -> Result<usize> {
    col(t, names)
        .ok_or_else(|| CoreError::Import(format!("rig table: no {what} column (looked for {})", names.join(", "))))
}

fn text_or_number(t: &Table, c: usize, r: usize) -> String {
    let col = &t.columns[c];
    match col.text.get(r) {
        Some(t) if col.quantity == Quantity::Text => t.trim().to_string(),
        _ => format!("{}", col.values[r]),
    }
}

/// Reads rig points from an imported table in either convention (recognised by its column names).
pub fn rig_points(t: &Table) -> Result<(Convention, Vec<RigPoint>)> {
    let num = |c: usize, r: usize| t.columns[c].values[r];
    let mut out = Vec::new();
    if col(t, &["phi1", "φ1"]).is_some() {
        let (p1, p2, p3, p4) = (
            need(t, &["phi1", "φ1"], "φ1")?,
            need(t, &["phi2", "φ2"], "φ2")?,
            need(t, &["phi3", "φ3"], "φ3")?,
            need(t, &["phi4", "φ4"], "φ4")?,
        );
        let (ty, seq) = (need(t, &["type"], "type")?, need(t, &["sequence", "seq"], "sequence")?);
        let (fe, fw) = (
            need(t, &["f_elbow", "elbow", "force at elbow"], "elbow force")?,
            col(t, &["f_wrist", "wrist", "force at wrist"]),
        );
        for r in 0..t.rows() {
            let kind = text_or_number(t, ty, r).chars().next().unwrap_or('A').to_ascii_uppercase();
            let w = fw.map(|c| num(c, r)).filter(|v| v.is_finite());
            out.push(RigPoint {
                phi1_deg: num(p1, r),
                phi2_deg: num(p2, r),
                phi3_deg: num(p3, r),
                phi4_deg: num(p4, r),
                kind,
                sequence: text_or_number(t, seq, r).to_uppercase(),
                f_elbow_n: num(fe, r),
                f_wrist_n: if kind == 'B' { w } else { None },
            });
        }
        return check(t, Convention::PaperStates, out, [Some(p1), Some(p2), Some(p3), Some(p4), Some(fe)]);
    }
    if col(t, &["plane"]).is_some() {
        let plane = need(t, &["plane"], "plane")?;
        let alpha = need(t, &["alpha", "α", "elbow angle"], "elbow angle α")?;
        let (x, y) = (need(t, &["x"], "x")?, need(t, &["y"], "y")?);
        let (e, w) = (need(t, &["e"], "e")?, col(t, &["w"]));
        let seq = need(t, &["run", "sequence", "seq", "label"], "run label")?;
        for r in 0..t.rows() {
            let p = text_or_number(t, plane, r).to_uppercase();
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
            let wv = w.map(|c| num(c, r)).filter(|v| v.is_finite() && *v != 0.0);
            out.push(RigPoint {
                phi1_deg: 180.0 - num(alpha, r),
                phi2_deg: num(x, r),
                phi3_deg: 90.0 - num(y, r),
                phi4_deg: phi4,
                kind: if wv.is_some() { 'B' } else { 'A' },
                sequence: text_or_number(t, seq, r).to_uppercase(),
                f_elbow_n: num(e, r),
                f_wrist_n: wv,
            });
        }
        return check(t, Convention::RawTable, out, [Some(alpha), Some(x), Some(y), None, Some(e)]);
    }
    Err(CoreError::Import(
        "not a rig table: expected the paper's states (phi1…phi4, type, sequence, elbow, wrist) or the rig's raw table (plane, alpha, x, y, e, w, run)".into(),
    ))
}

/// Every reading has its angles and force, a type and a run label; a message names the file,
/// the line and the column. `numeric`: the columns φ1, φ2, φ3, φ4 and the elbow force are read
/// from (`None`: derived from a label, as a raw table's φ4 from its plane).
fn check(
    t: &Table,
    c: Convention,
    pts: Vec<RigPoint>,
    numeric: [Option<usize>; 5],
) -> Result<(Convention, Vec<RigPoint>)> {
    let at = |i: usize, col: usize| {
        format!("{}rig table line {}, column `{}`", t.origin(), t.line_of(i), t.columns[col].name)
    };
    // A column of labels where numbers belong fails on its first row already.
    if let Some(&col) = numeric.iter().flatten().find(|&&col| t.columns[col].quantity == Quantity::Text) {
        return Err(CoreError::Import(format!(
            "{}: `{}` is text where an angle or force belongs",
            at(0, col),
            t.columns[col].text.first().map_or("", |s| s.as_str())
        )));
    }
    for (i, p) in pts.iter().enumerate() {
        if let Some(&col) = numeric.iter().flatten().find(|&&col| !t.columns[col].values[i].is_finite()) {
            return Err(CoreError::Import(format!(
                "{}: the cell is empty (a row cut short?) where an angle or force belongs",
                at(i, col)
            )));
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
    Ok((c, pts))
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
