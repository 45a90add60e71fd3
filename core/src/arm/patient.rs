//! The arm of a given person, from anthropometric tables, and the adjustment that balances it on
//! an arm-support frame (issue 26).
//!
//! Segment masses and centres of mass are de Leva's (1996), "Adjustments to Zatsiorsky–Seluyanov's
//! segment inertia parameters", J. Biomech. 29(9) 1223–1230, Table 4: the mass as a fraction of
//! body mass, the centre of mass as a fraction of the segment's length from its proximal joint
//! (the hand's from the wrist joint centre to the third metacarpale), and the segments' mean
//! lengths in the table's reference subjects. The table is for healthy young adults; boys and men
//! with Duchenne muscular dystrophy carry fat where muscle was, which a body-composition factor
//! on the table's masses stands in for, and measured masses override.
//!
//! The arm support's m1 and s1 come from the upper arm, m2 and s2 from forearm and hand together
//! (the hand in line with the forearm), L from the upper arm's length; the device's own cuffs and
//! links ride on the segments and join their masses and centres of mass.

use serde::{Deserialize, Serialize};

use crate::arm::design::{ArmDesign, ArmEquation, ArmParam};
use crate::error::{CoreError, Result};

/// A person's sex, for the table's columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sex {
    Male,
    Female,
}

impl Sex {
    pub fn name(self) -> &'static str {
        match self {
            Sex::Male => "male",
            Sex::Female => "female",
        }
    }
}

impl std::str::FromStr for Sex {
    type Err = CoreError;
    fn from_str(s: &str) -> Result<Sex> {
        match s.trim().to_lowercase().as_str() {
            // English, and the words German, French, Spanish and Dutch clinics write.
            "male" | "m" | "man" | "boy" | "männlich" | "maennlich" | "mann" | "junge" | "masculin" | "h" | "homme"
            | "masculino" | "hombre" | "man." | "jongen" => Ok(Sex::Male),
            "female" | "f" | "woman" | "girl" | "weiblich" | "w" | "frau" | "mädchen" | "féminin" | "feminin"
            | "femme" | "femenino" | "mujer" | "vrouw" | "v" | "meisje" => Ok(Sex::Female),
            other => Err(CoreError::Patient(format!(
                "sex `{other}`: expected male or female (m or f; männlich/weiblich, m/w also read)"
            ))),
        }
    }
}

/// One of the three arm segments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Segment {
    /// Shoulder to elbow joint centre.
    UpperArm,
    /// Elbow to wrist joint centre.
    Forearm,
    /// Wrist joint centre to the third metacarpale.
    Hand,
}

impl Segment {
    pub const ALL: [Segment; 3] = [Segment::UpperArm, Segment::Forearm, Segment::Hand];

    pub fn name(self) -> &'static str {
        match self {
            Segment::UpperArm => "upper_arm",
            Segment::Forearm => "forearm",
            Segment::Hand => "hand",
        }
    }

    fn index(self) -> usize {
        self as usize
    }

    /// The lengths this segment has in people, from a newborn's to the tallest adults' (m): an
    /// upper arm of 80 to 500 mm, a forearm of 60 to 450 mm, a hand of 30 to 250 mm (de Leva's
    /// adult means are 282, 269 and 86 mm for men; a newborn's upper arm is about 90 mm). A length
    /// outside is a wrong unit or a typing error.
    pub fn length_range_m(self) -> [f64; 2] {
        match self {
            Segment::UpperArm => [0.08, 0.5],
            Segment::Forearm => [0.06, 0.45],
            Segment::Hand => [0.03, 0.25],
        }
    }
}

/// A measured segment mass lies within this factor of the table's share of the body mass, either
/// way (the mass factor's range): beyond it, the mass is not this person's segment.
pub const SEGMENT_MASS_FACTOR: [f64; 2] = [0.2, 3.0];

/// A segment's row of de Leva's Table 4.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TableRow {
    /// The segment's mass as a fraction of body mass.
    pub mass_fraction: f64,
    /// Its centre of mass from the proximal joint, as a fraction of its length.
    pub com_fraction: f64,
    /// Its mean length in the table's reference subjects (m).
    pub length_m: f64,
}

/// The mean body mass of de Leva's (Zatsiorsky's) reference subjects (kg): 100 men, 15 women.
pub fn reference_body_mass_kg(sex: Sex) -> f64 {
    match sex {
        Sex::Male => 73.0,
        Sex::Female => 61.99,
    }
}

/// De Leva (1996), Table 4: upper arm, forearm and hand (the hand's length and centre of mass to
/// the third metacarpale).
pub fn de_leva(sex: Sex, segment: Segment) -> TableRow {
    let row = |m: f64, c: f64, l_mm: f64| TableRow {
        mass_fraction: m / 100.0,
        com_fraction: c / 100.0,
        length_m: l_mm * 1e-3,
    };
    match (sex, segment) {
        (Sex::Male, Segment::UpperArm) => row(2.71, 57.72, 281.7),
        (Sex::Male, Segment::Forearm) => row(1.62, 45.74, 268.9),
        (Sex::Male, Segment::Hand) => row(0.61, 79.00, 86.2),
        (Sex::Female, Segment::UpperArm) => row(2.55, 57.54, 275.1),
        (Sex::Female, Segment::Forearm) => row(1.38, 45.59, 264.3),
        (Sex::Female, Segment::Hand) => row(0.56, 74.74, 78.0),
    }
}

fn one() -> f64 {
    1.0
}

/// A person as a clinic measures them: sex, body mass, the segments' lengths that were measured,
/// masses that were (they override the table), and a body-composition factor on the table's
/// masses (1 for the table's healthy adults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Patient {
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub id: String,
    pub sex: Sex,
    pub body_mass_kg: f64,
    /// Lengths measured (m): upper arm, forearm, hand; `None` where the table estimates it.
    #[serde(default)]
    pub lengths_m: [Option<f64>; 3],
    /// Masses measured (kg), the same order; `None` where the table gives it.
    #[serde(default)]
    pub masses_kg: [Option<f64>; 3],
    #[serde(default = "one")]
    pub mass_factor: f64,
}

impl Patient {
    /// A person of `sex` and `body_mass_kg` with nothing else measured.
    pub fn new(sex: Sex, body_mass_kg: f64) -> Patient {
        Patient { id: String::new(), sex, body_mass_kg, lengths_m: [None; 3], masses_kg: [None; 3], mass_factor: 1.0 }
    }

    /// Plausible numbers: a body mass of 5 to 300 kg, segment lengths within
    /// [`Segment::length_range_m`], measured masses within [`SEGMENT_MASS_FACTOR`] of the table's
    /// share of the body mass (so the arm never outweighs the person), a factor of 0.2 to 3.
    pub fn validate(&self) -> Result<()> {
        let who = if self.id.is_empty() { String::new() } else { format!("patient `{}`: ", self.id) };
        let bad = |m: String| Err(CoreError::Patient(format!("{who}{m}")));
        let m = self.body_mass_kg;
        if !(m.is_finite() && (5.0..=300.0).contains(&m)) {
            return bad(format!("body mass {} kg: expected 5 to 300 kg", crate::limits::show(m)));
        }
        for s in Segment::ALL {
            let [lo, hi] = s.length_range_m();
            if let Some(l) = self.lengths_m[s.index()]
                && !(l.is_finite() && (lo..=hi).contains(&l))
            {
                return bad(format!(
                    "{} length {} mm is not a person's: expected {} to {} mm (a length in another unit?)",
                    s.name(),
                    crate::limits::show_rounded(l * 1e3, 6),
                    lo * 1e3,
                    hi * 1e3
                ));
            }
            let share = de_leva(self.sex, s).mass_fraction * m;
            let [f_lo, f_hi] = SEGMENT_MASS_FACTOR;
            if let Some(x) = self.masses_kg[s.index()]
                && !(x.is_finite() && (f_lo * share..=f_hi * share).contains(&x))
            {
                let kg = |v: f64| crate::limits::show_rounded(v, 3);
                return bad(format!(
                    "{} mass {} kg is not the segment of a {} kg person: de Leva's table gives {} kg, and a measured \
                     mass lies within {f_lo} to {f_hi} times that ({} to {} kg)",
                    s.name(),
                    kg(x),
                    kg(m),
                    kg(share),
                    kg(f_lo * share),
                    kg(f_hi * share)
                ));
            }
        }
        let f = self.mass_factor;
        if !(f.is_finite() && (0.2..=3.0).contains(&f)) {
            return bad(format!(
                "mass factor {}: expected 0.2 to 3 (1 for the table's healthy adults)",
                crate::limits::show(f)
            ));
        }
        Ok(())
    }
}

/// A segment of the person: its mass, centre of mass from its proximal joint, length, and which
/// of them the table gave.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SegmentValues {
    pub mass_kg: f64,
    pub com_m: f64,
    pub length_m: f64,
    /// Its length was estimated (not measured).
    pub estimated: bool,
    /// Its mass was measured (not the table's).
    pub mass_measured: bool,
    /// The table's row used.
    pub table: TableRow,
}

/// The person's three segments.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Segments {
    pub upper_arm: SegmentValues,
    pub forearm: SegmentValues,
    pub hand: SegmentValues,
}

impl Segments {
    pub fn get(&self, s: Segment) -> &SegmentValues {
        match s {
            Segment::UpperArm => &self.upper_arm,
            Segment::Forearm => &self.forearm,
            Segment::Hand => &self.hand,
        }
    }
}

/// How the lengths not measured were estimated, in words (`None`: all were measured).
fn length_rule(p: &Patient) -> Option<&'static str> {
    let measured = p.lengths_m.iter().filter(|l| l.is_some()).count();
    match measured {
        3 => None,
        0 => Some(
            "lengths estimated from the table's mean lengths scaled by (body mass / the table's mean body mass)^(1/3), \
             geometric similarity: measure them for a child or a person of unusual build",
        ),
        _ => Some("lengths not measured estimated in the table's proportions to the measured ones"),
    }
}

/// The person's segments by de Leva's table: masses (measured, or the table's fraction of body
/// mass times the factor), lengths (measured, or estimated: see [`length_rule`]) and centres of
/// mass (the table's fraction of the length).
pub fn segments(p: &Patient) -> Result<Segments> {
    p.validate()?;
    let rows = Segment::ALL.map(|s| de_leva(p.sex, s));
    let measured: Vec<(f64, f64)> =
        Segment::ALL.iter().filter_map(|s| p.lengths_m[s.index()].map(|l| (l, rows[s.index()].length_m))).collect();
    // One scale for the segments not measured: the mean ratio of the measured ones to the
    // table's, or geometric similarity by body mass.
    let scale = if measured.is_empty() {
        (p.body_mass_kg / reference_body_mass_kg(p.sex)).cbrt()
    } else {
        measured.iter().map(|(l, t)| l / t).sum::<f64>() / measured.len() as f64
    };
    let seg = |s: Segment| {
        let row = rows[s.index()];
        let (length_m, estimated) = match p.lengths_m[s.index()] {
            Some(l) => (l, false),
            None => (row.length_m * scale, true),
        };
        let (mass_kg, mass_measured) = match p.masses_kg[s.index()] {
            Some(m) => (m, true),
            None => (row.mass_fraction * p.body_mass_kg * p.mass_factor, false),
        };
        SegmentValues { mass_kg, com_m: row.com_fraction * length_m, length_m, estimated, mass_measured, table: row }
    };
    Ok(Segments { upper_arm: seg(Segment::UpperArm), forearm: seg(Segment::Forearm), hand: seg(Segment::Hand) })
}

/// Which arm segment a part of the device rides on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ArmSegment {
    /// With the upper arm (m1, s1).
    UpperArm,
    /// With the forearm and hand (m2, s2).
    LowerArm,
}

/// A part of the device that moves with an arm segment (a cuff, a link): its mass and where its
/// centre of mass is, from the segment's proximal joint along it (m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeviceMass {
    pub name: String,
    pub segment: ArmSegment,
    pub mass_kg: f64,
    pub position_m: f64,
}

impl DeviceMass {
    pub fn validate(&self) -> Result<()> {
        if !(self.mass_kg.is_finite() && self.mass_kg >= 0.0 && self.mass_kg <= 100.0) {
            return Err(CoreError::Patient(format!(
                "device part `{}`: mass {} kg: expected 0 to 100 kg",
                self.name, self.mass_kg
            )));
        }
        if !(self.position_m.is_finite() && self.position_m.abs() <= 2.0) {
            return Err(CoreError::Patient(format!(
                "device part `{}`: position {} m: expected within ±2 m of the joint",
                self.name, self.position_m
            )));
        }
        Ok(())
    }
}

/// The arm support's arm parameters of a person (SI): what the design equations take.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PatientArm {
    pub m1: f64,
    pub m2: f64,
    pub s1: f64,
    pub s2: f64,
    #[serde(rename = "L")]
    pub l: f64,
}

/// The arm parameters of `segs` with the device's parts `device` added to the segments they ride
/// on: m1, s1 from the upper arm; m2, s2 from forearm and hand in line (the hand's centre of mass
/// the forearm's length plus its own from the elbow); L the upper arm's length.
pub fn arm_of(segs: &Segments, device: &[DeviceMass]) -> PatientArm {
    let (u, f, h) = (&segs.upper_arm, &segs.forearm, &segs.hand);
    let mut upper = (u.mass_kg, u.mass_kg * u.com_m);
    let mut lower = (f.mass_kg + h.mass_kg, f.mass_kg * f.com_m + h.mass_kg * (f.length_m + h.com_m));
    for d in device {
        let s = match d.segment {
            ArmSegment::UpperArm => &mut upper,
            ArmSegment::LowerArm => &mut lower,
        };
        s.0 += d.mass_kg;
        s.1 += d.mass_kg * d.position_m;
    }
    PatientArm { m1: upper.0, m2: lower.0, s1: upper.1 / upper.0, s2: lower.1 / lower.0, l: u.length_m }
}

/// The two adjustments: d for the upper arm, and b or c for the lower arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AdjustPair {
    pub lower: ArmParam,
}

impl AdjustPair {
    /// `d` and `b`, or `d` and `c`, in either order.
    pub fn from_params(params: &[ArmParam]) -> Result<AdjustPair> {
        match params {
            [ArmParam::D, x] | [x, ArmParam::D] if matches!(x, ArmParam::B | ArmParam::C) => {
                Ok(AdjustPair { lower: *x })
            }
            _ => Err(CoreError::Patient(
                "the adjustments are d (the upper arm) and b or c (the lower arm): `d,b` or `d,c`".into(),
            )),
        }
    }

    pub fn names(self) -> [&'static str; 2] {
        ["d", self.lower.name()]
    }

    pub fn params(self) -> [ArmParam; 2] {
        [ArmParam::D, self.lower]
    }
}

impl Default for AdjustPair {
    fn default() -> Self {
        AdjustPair { lower: ArmParam::B }
    }
}

/// One person on a frame: the arm parameters, the adjustment that balances them, and whether it
/// lies within each adjustment's travel (or why not).
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    pub arm: PatientArm,
    /// The frame with the person's arm and the adjustment: balanced by the design equations.
    pub design: ArmDesign,
    /// d and b (or c), SI.
    pub adjustment: [f64; 2],
    pub within_travel: bool,
    /// Which limit it passes, in words (empty when within travel).
    pub reasons: Vec<String>,
}

/// Adjusts `frame` for `arm`: its arm parameters set, d solved from the upper-arm equation and b
/// or c from the lower-arm one (as `poise arm --solve` solves them), each checked against its
/// `travel` ([lo, hi], SI).
pub fn adjust(frame: &ArmDesign, arm: &PatientArm, pair: AdjustPair, travel: &[[f64; 2]; 2]) -> Result<Fitted> {
    let mut d = frame.clone();
    for (p, v) in [
        (ArmParam::M1, arm.m1),
        (ArmParam::M2, arm.m2),
        (ArmParam::S1, arm.s1),
        (ArmParam::S2, arm.s2),
        (ArmParam::L, arm.l),
    ] {
        d.set_input(p, v)?;
    }
    let why = |e: CoreError| CoreError::Patient(format!("no adjustment balances this arm: {e}"));
    d.solve_equation(ArmEquation::Upper, ArmParam::D).map_err(why)?;
    d.solve_equation(ArmEquation::Lower, pair.lower).map_err(why)?;
    let adjustment = [d.get(ArmParam::D), d.get(pair.lower)];
    let mut reasons = Vec::new();
    for ((name, v), [lo, hi]) in pair.names().iter().zip(adjustment).zip(travel) {
        let show = |x: f64| crate::units::Unit::Length.show(x);
        if !within_travel(v, [*lo, *hi]) {
            let (side, end) = if v < *lo { ("below", *lo) } else { ("above", *hi) };
            reasons.push(format!("{name} = {} is {side} its travel's {}", show(v), show(end)));
        }
    }
    Ok(Fitted { arm: *arm, design: d, adjustment, within_travel: reasons.is_empty(), reasons })
}

/// Whether an adjustment `v` (m) lies within its travel `[lo, hi]` (to round-off): the one
/// rule the fit, the cohort and their plots colour by.
pub fn within_travel(v: f64, [lo, hi]: [f64; 2]) -> bool {
    v >= lo - 1e-12 && v <= hi + 1e-12
}

/// What the output says of the table and the estimates for `p`.
pub fn notes(p: &Patient) -> Vec<String> {
    let mut out = vec![format!(
        "segment masses and centres of mass from de Leva (1996), Table 4 ({}): the table is for healthy young adults; \
         in Duchenne muscular dystrophy fat replaces muscle, so measure masses or set a mass factor (here {})",
        p.sex.name(),
        p.mass_factor
    )];
    if let Some(rule) = length_rule(p) {
        let which: Vec<&str> =
            Segment::ALL.iter().filter(|s| p.lengths_m[s.index()].is_none()).map(|s| s.name()).collect();
        out.push(format!("{} ({})", rule, which.join(", ")));
    }
    let measured: Vec<&str> =
        Segment::ALL.iter().filter(|s| p.masses_kg[s.index()].is_some()).map(|s| s.name()).collect();
    if !measured.is_empty() {
        out.push(format!("measured masses used for {}", measured.join(", ")));
    }
    out.push("the hand is taken in line with the forearm (the wrist straight)".into());
    out
}

/// Each adjustment's travel on `frame` (its lower arm `lower_arm_length_m` long): `given` where
/// given (by name, SI), else the frame's rule ([`ArmDesign::travel`]); with where each came from.
pub fn travel(
    frame: &ArmDesign,
    lower_arm_length_m: f64,
    pair: AdjustPair,
    given: &std::collections::BTreeMap<String, [f64; 2]>,
) -> Result<([[f64; 2]; 2], [String; 2])> {
    for (n, r) in given {
        if !["d", "b", "c"].contains(&n.as_str()) {
            return Err(CoreError::Patient(format!(
                "travel for `{n}`, which is not adjusted (the adjustments: {})",
                pair.names().join(", ")
            )));
        }
        if !(r[0].is_finite() && r[1].is_finite() && r[0] <= r[1] && r[0].abs() <= 10.0 && r[1].abs() <= 10.0) {
            return Err(CoreError::Patient(format!(
                "travel of {n} from {} to {} m: finite LO ≤ HI within ±10 m",
                r[0], r[1]
            )));
        }
    }
    let one = |p: ArmParam| -> Result<([f64; 2], String)> {
        match given.get(p.name()) {
            Some(r) => Ok((*r, "the frame's, given".into())),
            None => frame
                .travel(p, lower_arm_length_m)
                .ok_or_else(|| CoreError::Patient(format!("{p} has no travel on this frame: give it"))),
        }
    };
    let [ra, rb] = [one(pair.params()[0])?, one(pair.params()[1])?];
    for (p, (r, rule)) in pair.params().into_iter().zip([&ra, &rb]) {
        if r[0] > r[1] {
            let mm = |v: f64| format!("{} mm", crate::limits::show_rounded(v * 1e3, 4));
            return Err(CoreError::Patient(format!(
                "no travel of {p} exists on this frame: {rule} needs {} ≤ {p} ≤ {}, which no {p} meets (the frame has \
                 c = {}, d = {}, f = {}, L = {}); shorten c, or give the adjustment's travel",
                mm(r[0]),
                mm(r[1]),
                mm(frame.get(ArmParam::C)),
                mm(frame.get(ArmParam::D)),
                crate::limits::show_rounded(frame.get(ArmParam::F), 4),
                mm(frame.get(ArmParam::L)),
            )));
        }
    }
    Ok(([ra.0, rb.0], [ra.1, rb.1]))
}

/// The fit of one person to a frame, as `poise patient` reports it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PatientReport {
    pub patient: Patient,
    pub segments: Segments,
    pub arm: PatientArm,
    /// d and b (or c) that balance this person, SI.
    pub adjustment: std::collections::BTreeMap<String, f64>,
    /// Each adjustment's travel and where it comes from.
    pub travel: std::collections::BTreeMap<String, [f64; 2]>,
    pub travel_from: std::collections::BTreeMap<String, String>,
    pub within_travel: bool,
    /// Which limit the adjustment passes.
    pub reasons: Vec<String>,
    /// The adjusted frame as a general linkage, by the independent energy check.
    pub balanced: bool,
    pub energy_spread_j: f64,
    pub energy_scale_j: f64,
    pub notes: Vec<String>,
    /// The frame's arm parameters fitted to the person (SI, rad).
    pub parameters: std::collections::BTreeMap<String, f64>,
    /// The same, as the design the project takes.
    #[serde(skip)]
    pub design: ArmDesign,
}

/// `patient` on `frame` (its lower arm `lower_arm_length_m` long) with the device's parts
/// `device`, adjusted by `pair` within `travel` (given by name, else the frame's): the segments,
/// the arm parameters, the adjustment, and the balance of the adjusted frame by the energy check.
pub fn fit(
    frame: &ArmDesign,
    lower_arm_length_m: f64,
    device: &[DeviceMass],
    patient: &Patient,
    pair: AdjustPair,
    given_travel: &std::collections::BTreeMap<String, [f64; 2]>,
) -> Result<PatientReport> {
    for d in device {
        d.validate()?;
    }
    let segs = segments(patient)?;
    let arm = arm_of(&segs, device);
    let (tr, from) = travel(frame, lower_arm_length_m, pair, given_travel)?;
    let fitted = adjust(frame, &arm, pair, &tr)?;
    let (linkage, _) = fitted.design.as_linkage()?;
    let e = linkage.energy_check();
    let names = pair.names();
    let report = PatientReport {
        patient: patient.clone(),
        segments: segs,
        arm,
        adjustment: names.iter().map(|n| n.to_string()).zip(fitted.adjustment).collect(),
        travel: names.iter().map(|n| n.to_string()).zip(tr).collect(),
        travel_from: names.iter().map(|n| n.to_string()).zip(from).collect(),
        within_travel: fitted.within_travel,
        reasons: fitted.reasons,
        balanced: e.balanced,
        energy_spread_j: e.energy_spread,
        energy_scale_j: e.energy_scale,
        notes: notes(patient),
        parameters: fitted.design.by_name(),
        design: fitted.design,
    };
    crate::finite::check(&report, "patient")?;
    Ok(report)
}

/// The person an arm-support project was fitted to, as the project stores it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FittedTo {
    pub patient: Patient,
    /// The adjustments used: `["d", "b"]` or `["d", "c"]`.
    pub adjust: Vec<String>,
}

impl FittedTo {
    pub fn pair(&self) -> Result<AdjustPair> {
        let params: Vec<ArmParam> = self.adjust.iter().map(|n| n.parse()).collect::<Result<_>>()?;
        AdjustPair::from_params(&params)
    }
}
