//! The payload range: for each payload at a point (the hand by default), the adjustment that
//! re-balances the design, whether it stays within its travel, and the payloads covered.
//!
//! A payload m_p at point P of link u makes that link's mass m + m_p with its centre of mass at
//! (m·s + m_p·P)/(m + m_p). Where the project is an arm support, the arm's own adjustments are
//! re-solved from its two design equations: d (the upper arm) with b or c (the lower arm);
//! otherwise the parameters named are re-solved from the design equations. Every answer is
//! verified by the independent energy check.

use std::collections::BTreeMap;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use crate::arm::design::{ArmDesign, ArmParam};
use crate::balanced::Balanced;
use crate::error::{CoreError, Result};
use crate::linkage::model::Design;
use crate::linkage::param::Param;
use crate::linkage::solve::{SolveOptions, SolveStatus};
use crate::robust::tolerance::Point;

/// Most payloads of one range (each is a solve).
pub const MAX_PAYLOADS: usize = 500;

/// Parameter values by name.
type Values = BTreeMap<String, f64>;

/// What is adjusted.
#[derive(Debug, Clone, PartialEq)]
pub enum Adjust {
    /// The arm support's own parameters (d, b, c: one or two of them).
    Arm(Vec<ArmParam>),
    /// Parameters of the linkage, re-solved.
    Params(Vec<Param>),
}

/// One payload's answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PayloadPoint {
    pub mass_kg: f64,
    /// The adjusted parameters' values (SI), and their change from the design's.
    pub adjustment: BTreeMap<String, f64>,
    pub change: BTreeMap<String, f64>,
    pub within_travel: bool,
    /// Re-balanced and verified by the energy check.
    pub balanced: bool,
    /// Why not, where not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PayloadReport {
    /// `covered` when some payload of the range is balanced within travel, else `not_covered`.
    pub status: &'static str,
    pub point: Point,
    pub adjust: Vec<String>,
    /// Each adjustment's travel (SI): as given, or from the design (see `travel_from`).
    pub travel: BTreeMap<String, [f64; 2]>,
    /// Where each travel comes from: `given`, or the design's rule in words.
    pub travel_from: BTreeMap<String, String>,
    pub points: Vec<PayloadPoint>,
    /// The longest run of consecutive payloads that are balanced within travel (`null`: none).
    pub covered_kg: Option<[f64; 2]>,
    /// Per adjustment: the longest run of consecutive payloads that are balanced with it within
    /// its own travel (`null`: none).
    pub covered_by: BTreeMap<String, Option<[f64; 2]>>,
}

/// The longest run of consecutive points that pass, as the first and last payload.
fn longest_run(points: &[PayloadPoint], pass: impl Fn(&PayloadPoint) -> bool) -> Option<[f64; 2]> {
    let mut best: Option<(usize, usize)> = None;
    let mut start = None;
    for (i, p) in points.iter().enumerate() {
        if pass(p) {
            let s = *start.get_or_insert(i);
            if best.is_none_or(|(a, b)| i - s > b - a) {
                best = Some((s, i));
            }
        } else {
            start = None;
        }
    }
    best.map(|(a, b)| [points[a].mass_kg, points[b].mass_kg])
}

/// A range of payloads: from, to, step (kg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassRange {
    pub from_kg: f64,
    pub to_kg: f64,
    pub step_kg: f64,
}

impl MassRange {
    /// The payloads: 0 ≤ from ≤ to ≤ 10 000 kg, step > 0, at most [`MAX_PAYLOADS`] of them.
    pub fn masses(&self) -> Result<Vec<f64>> {
        let MassRange { from_kg: a, to_kg: b, step_kg: s } = *self;
        if !(a.is_finite() && b.is_finite() && s.is_finite() && a >= 0.0 && b >= a && s > 0.0 && b <= 1e4) {
            return Err(CoreError::Payload(format!(
                "the range {a} to {b} kg in steps of {s} kg: 0 ≤ from ≤ to ≤ 10 000 kg and step > 0"
            )));
        }
        // The count by a relative tolerance, so that 1.9:2:0.05 keeps its end (0.1/0.05 is
        // 1.999…98 in floating point); the last payload is the end exactly.
        let n = ((b - a) / s * (1.0 + 1e-9) + 1e-9).floor() as usize + 1;
        if n > MAX_PAYLOADS {
            return Err(CoreError::Payload(format!(
                "the range {a} to {b} kg in steps of {s} kg: {n} payloads, at most {MAX_PAYLOADS}"
            )));
        }
        Ok((0..n).map(|i| (a + s * i as f64).min(b)).collect())
    }
}

/// The unit an adjustment of a [`PayloadReport`] (by its name in `adjust`) is shown in: a
/// linkage parameter's own (N/m for a k, kg for a mass), a length for the arm support's d, b, c.
pub fn adjustment_unit(name: &str) -> crate::units::Unit {
    name.parse::<Param>().map_or(crate::units::Unit::Length, crate::units::Unit::of_param)
}

/// One adjusted parameter: the arm support's own (d, b, c) or one of the linkage's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Adjuster {
    Arm(ArmParam),
    Param(Param),
}

impl Adjuster {
    pub fn name(self) -> String {
        match self {
            Adjuster::Arm(p) => p.name().to_string(),
            Adjuster::Param(p) => p.to_string(),
        }
    }
}

impl Adjust {
    /// The parameters it adjusts, one by one.
    pub fn adjusters(&self) -> Vec<Adjuster> {
        match self {
            Adjust::Arm(ps) => ps.iter().map(|p| Adjuster::Arm(*p)).collect(),
            Adjust::Params(ps) => ps.iter().map(|p| Adjuster::Param(*p)).collect(),
        }
    }
}

/// The travel an adjustment has on this design, and the rule in words; `None` where the design
/// sets no bound (a mass, a length, a stiffness: k > 0 is checked apart).
///
/// The arm support's by [`ArmDesign::travel`]. A linkage's attachment coordinate stays within its link's length (the world's: the reach,
/// the sum of the moving links' lengths).
fn default_travel(design: &Design, arm: Option<&ArmDesign>, adjust: &Adjust, name: &str) -> Option<([f64; 2], String)> {
    let show = |v: f64| format!("{:.1} mm", v * 1e3);
    match adjust {
        Adjust::Arm(_) => arm?.travel(name.parse().ok()?, design.get(Param::L(3))),
        Adjust::Params(_) => {
            let p: Param = name.parse().ok()?;
            let linkage = design.linkage();
            let on_link = |u: usize| -> (f64, String) {
                if u >= 2 {
                    let l = design.get(Param::L(u));
                    (l.abs(), format!("within link {u}'s length, {}", show(l.abs())))
                } else {
                    let reach: f64 = (2..=linkage.links()).map(|v| design.get(Param::L(v)).abs()).sum();
                    (reach, format!("within the linkage's reach from the world's origin, {}", show(reach)))
                }
            };
            let spring = |j: usize| linkage.springs().get(j.wrapping_sub(1)).copied();
            let (r, rule) = match p {
                Param::Ax(j) | Param::Ay(j) => on_link(spring(j)?.from),
                Param::Bx(j) | Param::By(j) => on_link(spring(j)?.to),
                _ => return None,
            };
            (r > 0.0).then(|| ([-r, r], rule))
        }
    }
}

/// Link `u`'s mass and centre of mass with `mass_kg` added at `local_m`.
fn with_payload(m: f64, s: [f64; 2], mass_kg: f64, local_m: [f64; 2]) -> (f64, [f64; 2]) {
    let total = m + mass_kg;
    if total <= 0.0 {
        return (total, s);
    }
    (total, [(m * s[0] + mass_kg * local_m[0]) / total, (m * s[1] + mass_kg * local_m[1]) / total])
}

/// Progress (payloads done) and a cancel flag, for a UI.
#[derive(Debug, Clone, Default)]
pub struct Hooks {
    pub progress: Option<Arc<AtomicUsize>>,
    pub cancel: Option<Arc<AtomicBool>>,
}

/// The names of the adjustments `adjust` makes (`d`, `b`; `ay1`), checked against the design,
/// the arm and the payload's point, and the travels given checked against them.
fn adjusted_names(
    design: &crate::Design,
    arm: Option<&ArmDesign>,
    point: &Point,
    adjust: &Adjust,
    travel: &BTreeMap<Adjuster, [f64; 2]>,
) -> Result<Vec<String>> {
    let names: Vec<String> = match adjust {
        Adjust::Arm(ps) => {
            if arm.is_none() {
                return Err(CoreError::Payload(
                    "d, b and c are the arm support's: this project has no arm section".into(),
                ));
            }
            if ps.is_empty() || ps.len() > 2 || ps.iter().any(|p| !matches!(p, ArmParam::D | ArmParam::B | ArmParam::C))
            {
                return Err(CoreError::Payload("adjust one or two of the arm's d, b and c".into()));
            }
            if point.link != 3 {
                return Err(CoreError::Payload("an arm support's payload is on the lower arm (link 3)".into()));
            }
            ps.iter().map(|p| p.name().to_string()).collect()
        }
        Adjust::Params(ps) => {
            if ps.is_empty() {
                return Err(CoreError::Payload("name the parameters to adjust".into()));
            }
            for p in ps {
                design.linkage().require_var(*p)?;
            }
            ps.iter().map(|p| p.to_string()).collect()
        }
    };
    let adjusted = adjust.adjusters();
    for (t, r) in travel {
        if !adjusted.contains(t) {
            return Err(CoreError::Payload(format!(
                "travel for {}, which is not adjusted ({})",
                t.name(),
                names.join(", ")
            )));
        }
        if !(r[0].is_finite() && r[1].is_finite() && r[0] <= r[1] && r[0].abs() <= 1e3 && r[1].abs() <= 1e3) {
            return Err(CoreError::Payload(format!(
                "travel of {} from {} to {}: finite LO ≤ HI within ±1000",
                t.name(),
                r[0],
                r[1]
            )));
        }
    }
    Ok(names)
}

/// The payload range of `design` (with `arm` for an arm support), each payload re-balanced on
/// its own (in parallel).
pub fn payload(
    balanced: &Balanced,
    arm: Option<&ArmDesign>,
    point: Point,
    masses: &[f64],
    adjust: &Adjust,
    travel: &BTreeMap<Adjuster, [f64; 2]>,
    hooks: &Hooks,
) -> Result<PayloadReport> {
    let design = balanced.design();
    point.check(design).map_err(CoreError::Payload)?;
    if masses.is_empty() {
        return Err(CoreError::Payload("name the payloads (from, to and step in kg)".into()));
    }
    let names = adjusted_names(design, arm, &point, adjust, travel)?;
    let travel: BTreeMap<String, [f64; 2]> = travel.iter().map(|(a, r)| (a.name(), *r)).collect();
    // Each adjustment's travel: as given, else what the design allows.
    let mut travel_from: BTreeMap<String, String> = BTreeMap::new();
    let mut travel = travel;
    for n in &names {
        if travel.contains_key(n) {
            travel_from.insert(n.clone(), "given".into());
        } else if let Some((range, rule)) = default_travel(design, arm, adjust, n) {
            travel.insert(n.clone(), range);
            travel_from.insert(n.clone(), rule);
        }
    }
    let travel = &travel;
    let u = point.link;
    let (m0, s0) = (design.get(Param::M(u)), [design.get(Param::Sx(u)), design.get(Param::Sy(u))]);
    let one = |mass: f64| -> Result<PayloadPoint> {
        let (m, s) = with_payload(m0, s0, mass, point.local_m);
        let outcome: std::result::Result<(Values, Values), String> = match adjust {
            Adjust::Arm(ps) => {
                let base = arm.ok_or_else(|| CoreError::Payload("no arm".into()))?;
                let mut a = base.clone();
                let set = a.set(ArmParam::M2, m).and_then(|_| a.set(ArmParam::S2, s[0]));
                match set.and_then(|_| a.solve(ps)) {
                    Ok(()) => match a.as_linkage() {
                        Ok((d, _)) if d.energy_check().balanced => Ok((
                            ps.iter().map(|p| (p.name().to_string(), a.get(*p))).collect(),
                            ps.iter().map(|p| (p.name().to_string(), a.get(*p) - base.get(*p))).collect(),
                        )),
                        Ok(_) => Err("the energy check of the adjusted arm disagrees".to_string()),
                        Err(e) => Err(e.to_string()),
                    },
                    Err(e) => Err(e.to_string()),
                }
            }
            Adjust::Params(ps) => {
                let mut d = design.clone();
                let set = d
                    .set(Param::M(u), m)
                    .and_then(|_| d.set(Param::Sx(u), s[0]))
                    .and_then(|_| d.set(Param::Sy(u), s[1]));
                match set.and_then(|_| d.solve(ps, &SolveOptions::default())) {
                    Ok(r) if r.status == SolveStatus::Solved => Ok((
                        ps.iter().map(|p| (p.to_string(), r.design.get(*p))).collect(),
                        ps.iter().map(|p| (p.to_string(), r.design.get(*p) - design.get(*p))).collect(),
                    )),
                    Ok(r) => Err(format!("not re-balanced: {}", r.diagnosis().join("; "))),
                    Err(e) => Err(e.to_string()),
                }
            }
        };
        if let Some(p) = &hooks.progress {
            p.fetch_add(1, Ordering::Relaxed);
        }
        Ok(match outcome {
            Ok((adjustment, change)) => {
                // Beyond its travel, or a stiffness that cannot be built: not covered, and why.
                let mut why = Vec::new();
                for (n, v) in &adjustment {
                    if let Some(r) = travel.get(n)
                        && !(*v >= r[0] && *v <= r[1])
                    {
                        let rule = travel_from.get(n).map_or(String::new(), |t| format!(" ({t})"));
                        let unit = adjustment_unit(n);
                        why.push(format!("{n} = {} beyond its travel {}{rule}", unit.show(*v), unit.range(r[0], r[1])));
                    }
                    if n.starts_with('k') && n[1..].parse::<usize>().is_ok() && *v <= 0.0 {
                        why.push(format!("{n} = {} N/m: a spring needs k > 0", crate::limits::show_rounded(*v, 5)));
                    }
                }
                let within = why.is_empty();
                let note = (!within).then(|| why.join("; "));
                PayloadPoint { mass_kg: mass, adjustment, change, within_travel: within, balanced: true, note }
            }
            Err(why) => PayloadPoint {
                mass_kg: mass,
                adjustment: BTreeMap::new(),
                change: BTreeMap::new(),
                within_travel: false,
                balanced: false,
                note: Some(why),
            },
        })
    };
    let points: Vec<PayloadPoint> = masses
        .par_iter()
        .map(|&m| {
            if hooks.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed)) {
                return Err(CoreError::Payload("cancelled".into()));
            }
            one(m)
        })
        .collect::<Result<_>>()?;
    let covered_by = names
        .iter()
        .map(|n| {
            let within = |p: &PayloadPoint| {
                p.balanced
                    && p.adjustment.get(n).is_some_and(|v| travel.get(n).is_none_or(|r| *v >= r[0] && *v <= r[1]))
            };
            (n.clone(), longest_run(&points, within))
        })
        .collect();
    let covered_kg = longest_run(&points, |p| p.balanced && p.within_travel);
    Ok(PayloadReport {
        status: if covered_kg.is_some() { "covered" } else { "not_covered" },
        point,
        adjust: names,
        travel: travel.clone(),
        travel_from,
        covered_kg,
        covered_by,
        points,
    })
}
