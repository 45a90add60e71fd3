//! `poise patient` and `poise cohort`: an arm-support frame fitted to a person from de Leva's
//! anthropometric table, and a table of people checked against one frame (issue 26).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use poise_core::Project;
use poise_core::arm::cohort::{Cohort, CohortReport, check};
use poise_core::arm::design::{ArmDesign, ArmParam};
use poise_core::arm::patient::{AdjustPair, FittedTo, Patient, PatientReport, Segment, Sex, fit, travel};
use poise_core::units::Unit;
use serde::Serialize;

use super::common::{Report, TableArgs, check_report, print_report, units_hint, write_out};

/// `male` or `female` (`m`, `f`).
fn sex(s: &str) -> Result<Sex, String> {
    s.parse().map_err(|e: poise_core::CoreError| e.to_string())
}

/// `d,b` or `d,c`.
fn adjust_pair(s: &str) -> Result<AdjustPair, String> {
    let params: Vec<ArmParam> =
        s.split(',').map(|n| n.trim().parse::<ArmParam>()).collect::<Result<_, _>>().map_err(|e| e.to_string())?;
    AdjustPair::from_params(&params).map_err(|e| e.to_string())
}

/// `NAME=LO:HI` (SI, m).
fn travel_range(s: &str) -> Result<(String, [f64; 2]), String> {
    let bad = || format!("`{s}` is not NAME=LO:HI in metres (e.g. d=0.01:0.05)");
    let (name, r) = s.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = r.split_once(':').ok_or_else(bad)?;
    let num = |x: &str| x.trim().parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(bad);
    Ok((name.trim().to_string(), [num(lo)?, num(hi)?]))
}

/// An arm-support project (a file or a bundled example): its frame, its lower arm's length and
/// the device's parts.
fn frame_of(path: &Path) -> Result<(Project, ArmDesign, f64)> {
    let p = if path.exists() {
        Project::load(path)?
    } else {
        match poise_core::examples::example(&path.display().to_string()) {
            Ok(p) => p,
            Err(_) => Project::load(path)?,
        }
    };
    let spec = p.arm.as_ref().ok_or_else(|| {
        anyhow!(
            "{} is not an arm-support project (no \"arm\" section): a patient is fitted to an arm support",
            path.display()
        )
    })?;
    let arm = spec.design()?;
    let l3 = p.design()?.get(poise_core::Param::L(3));
    Ok((p, arm, l3))
}

/// The frame's stored travel, then what `--travel` gives: each adjustment once, and only for
/// the adjustments made.
fn given_travel(
    project: &Project,
    travel: &[(String, [f64; 2])],
    adjust: AdjustPair,
) -> Result<BTreeMap<String, [f64; 2]>> {
    let mut given: BTreeMap<String, [f64; 2]> = project.arm.as_ref().map(|a| a.travel.clone()).unwrap_or_default();
    let mut seen = Vec::new();
    for (name, range) in travel {
        if seen.contains(name) {
            bail!("--travel: the travel of `{name}` is given twice; give each adjustment's travel once");
        }
        if !adjust.names().contains(&name.as_str()) {
            bail!(
                "--travel: `{name}` is not adjusted here (the adjustments are {}): give the travel of those, or \
                 adjust `{name}` with --adjust",
                adjust.names().join(", ")
            );
        }
        seen.push(name.clone());
        given.insert(name.clone(), *range);
    }
    Ok(given)
}

#[derive(Debug, Args)]
pub struct PatientArgs {
    /// An arm-support project (or a bundled example's name, e.g. `arm-support`).
    project: PathBuf,
    /// `male` or `female` (`m`, `f`): the table's column.
    #[arg(long, value_parser = sex)]
    sex: Sex,
    /// Body mass (kg).
    #[arg(long, allow_negative_numbers = true)]
    body_mass: f64,
    /// Upper-arm length, shoulder to elbow joint centre (m); estimated from the table if absent.
    #[arg(long)]
    upper_arm: Option<f64>,
    /// Forearm length, elbow to wrist joint centre (m).
    #[arg(long)]
    forearm: Option<f64>,
    /// Hand length, wrist joint centre to the third metacarpale (m).
    #[arg(long)]
    hand: Option<f64>,
    /// Measured segment masses (kg), overriding the table's.
    #[arg(long)]
    upper_arm_mass: Option<f64>,
    #[arg(long)]
    forearm_mass: Option<f64>,
    #[arg(long)]
    hand_mass: Option<f64>,
    /// A factor on the table's segment masses (body composition; 1 for healthy adults).
    #[arg(long, default_value_t = 1.0)]
    mass_factor: f64,
    /// The adjustments: d (the upper arm) with b or c (the lower arm).
    #[arg(long, default_value = "d,b", value_parser = adjust_pair)]
    adjust: AdjustPair,
    /// Each adjustment's travel, e.g. `d=0.01:0.05,b=0:0.1` (m; default: the frame's own).
    #[arg(long, value_delimiter = ',', value_parser = travel_range, allow_negative_numbers = true)]
    travel: Vec<(String, [f64; 2])>,
    /// Write the project fitted to this person.
    #[arg(long)]
    out: Option<PathBuf>,
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
struct PatientOutput {
    #[serde(flatten)]
    report: PatientReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    written: Option<String>,
}

impl Report for PatientOutput {
    const WHAT: &'static str = "patient";
    fn text(&self) {
        let r = &self.report;
        let p = &r.patient;
        say!("Patient: {}, {} body mass", p.sex.name(), Unit::Mass.show(p.body_mass_kg));
        for s in Segment::ALL {
            let v = r.segments.get(s);
            say!(
                "  {:<9} length {}{}, mass {}{}, centre of mass {} from its proximal joint",
                s.name(),
                Unit::Length.show(v.length_m),
                if v.estimated { " (estimated)" } else { "" },
                Unit::Mass.show(v.mass_kg),
                if v.mass_measured { " (measured)" } else { "" },
                Unit::Length.show(v.com_m)
            );
        }
        let a = &r.arm;
        say!(
            "arm: m1 {}, s1 {}, m2 {}, s2 {}, L {}",
            Unit::Mass.show(a.m1),
            Unit::Length.show(a.s1),
            Unit::Mass.show(a.m2),
            Unit::Length.show(a.s2),
            Unit::Length.show(a.l)
        );
        for (n, v) in &r.adjustment {
            let [lo, hi] = r.travel[n];
            say!(
                "adjust {n} = {} (travel {} to {}, {})",
                Unit::Length.show(*v),
                Unit::Length.show(lo),
                Unit::Length.show(hi),
                r.travel_from[n]
            );
        }
        say!(
            "{}; {} by the energy check (spread {} of {})",
            if r.within_travel {
                "within travel".to_string()
            } else {
                format!("NOT within travel: {}", r.reasons.join("; "))
            },
            if r.balanced { "balanced" } else { "NOT balanced" },
            poise_core::units::Unit::Energy.residual(r.energy_spread_j),
            poise_core::units::Unit::Energy.show(r.energy_scale_j)
        );
        for n in &r.notes {
            say!("note: {n}");
        }
        if let Some(w) = &self.written {
            say!("wrote {w}");
        }
    }
}

impl PatientArgs {
    pub fn run(&self) -> Result<i32> {
        let (mut project, arm, l3) = frame_of(&self.project)?;
        let patient = Patient {
            id: String::new(),
            sex: self.sex,
            body_mass_kg: self.body_mass,
            lengths_m: [self.upper_arm, self.forearm, self.hand],
            masses_kg: [self.upper_arm_mass, self.forearm_mass, self.hand_mass],
            mass_factor: self.mass_factor,
        };
        let given = given_travel(&project, &self.travel, self.adjust)?;
        let device = project.arm.as_ref().map(|a| a.device.clone()).unwrap_or_default();
        let report = fit(&arm, l3, &device, &patient, self.adjust, &given)?;
        let failed = if !report.within_travel {
            Some(format!(
                "the adjustment is beyond the frame's travel ({}); if the frame allows more, give it with --travel",
                report.reasons.join("; ")
            ))
        } else if !report.balanced {
            Some("the adjusted frame is not balanced by the energy check".to_string())
        } else {
            None
        };
        // A person the frame does not fit is refused with --out (the contract: exit 2, nothing
        // written); without it, the report says so.
        if let (Some(path), Some(why)) = (&self.out, &failed) {
            bail!("nothing written to {}: {why}", path.display());
        }
        let mut out = PatientOutput { report, written: None };
        check_report(&out)?;
        let report = &out.report;
        out.written = write_out(self.out.as_deref(), failed.as_deref(), |path| {
            let fitted = &report.design;
            let (design, _) = fitted.as_linkage()?;
            let unknowns = project.unknowns()?;
            project.set_design(&design, &unknowns);
            if let Some(a) = project.arm.as_mut() {
                a.parameters = fitted.by_name();
                a.patient = Some(FittedTo {
                    patient: patient.clone(),
                    adjust: self.adjust.names().iter().map(|n| n.to_string()).collect(),
                });
                // The travel checked against stays the frame's: fitting moves L and the
                // lower arm's drawn length, from which the frame's rule would take it.
                a.travel.extend(report.travel.clone());
            }
            // Bands and steel springs were sized for the frame's old springs: kept, and
            // checked by the analyses as they are.
            project.save(path).with_context(|| format!("writing {}", path.display()))
        })?;
        print_report(&out, self.json)?;
        Ok(0)
    }
}

#[derive(Debug, Args)]
pub struct CohortArgs {
    /// An arm-support project (or a bundled example's name).
    project: PathBuf,
    /// The patients: a CSV with `id, sex, body mass (kg)` and optionally `upper arm (mm)`,
    /// `forearm (mm)`, `hand (mm)`, `upper arm mass (kg)`, `forearm mass (kg)`, `hand mass (kg)`,
    /// `mass factor`.
    #[arg(long)]
    patients: PathBuf,
    #[arg(long, default_value = "d,b", value_parser = adjust_pair)]
    adjust: AdjustPair,
    /// Each adjustment's travel, e.g. `d=0.01:0.05,b=0:0.1` (m; default: the frame's own).
    #[arg(long, value_delimiter = ',', value_parser = travel_range, allow_negative_numbers = true)]
    travel: Vec<(String, [f64; 2])>,
    #[command(flatten)]
    table: TableArgs,
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
struct CohortOutput {
    #[serde(flatten)]
    report: CohortReport,
    travel_from: BTreeMap<String, String>,
}

impl Report for CohortOutput {
    const WHAT: &'static str = "cohort";
    fn text(&self) {
        let r = &self.report;
        super::common::say_units_assumed(&r.units_assumed);
        say!(
            "Cohort: {} of {} patients covered ({}){}",
            r.covered,
            r.patients,
            Unit::Percent.show(r.share_covered),
            if r.left_out_count > 0 { format!("; {} rows left out", r.left_out_count) } else { String::new() }
        );
        for (n, range) in &r.needed {
            let [lo, hi] = r.travel[n];
            let need = range
                .map_or("none".to_string(), |[a, b]| format!("{} to {}", Unit::Length.show(a), Unit::Length.show(b)));
            say!(
                "  {n}: needed {need}; travel {} to {} ({})",
                Unit::Length.show(lo),
                Unit::Length.show(hi),
                self.travel_from[n]
            );
        }
        let names: Vec<&String> = r.needed.keys().collect();
        say!(
            "  {:<12} {:>9} {:>10} {:>10}  covered  reason",
            "id",
            "mass (kg)",
            format!("{} (mm)", names[0]),
            format!("{} (mm)", names.get(1).map_or("", |s| s.as_str()))
        );
        for row in &r.rows {
            let v = |n: &str| row.adjustment.get(n).map_or("-".to_string(), |x| Unit::Length.number(*x));
            say!(
                "  {:<12} {:>9} {:>10} {:>10}  {:<7}  {}",
                row.id,
                Unit::Mass.number(row.body_mass_kg),
                v(names[0]),
                names.get(1).map_or("-".to_string(), |n| v(n)),
                if row.covered { "yes" } else { "NO" },
                row.reason.as_deref().unwrap_or("")
            );
        }
        for l in &r.left_out {
            say!("  left out: line {}: {}", l.line, l.reason);
        }
        for n in &r.notes {
            say!("  note: {n}");
        }
    }
}

impl CohortArgs {
    pub fn run(&self) -> Result<i32> {
        let (project, arm, l3) = frame_of(&self.project)?;
        let table = self.table.import(&self.patients)?;
        let cohort = Cohort::from_table(&table).map_err(units_hint)?;
        let given = given_travel(&project, &self.travel, self.adjust)?;
        let (tr, from) = travel(&arm, l3, self.adjust, &given)?;
        let device = project.arm.as_ref().map_or(&[][..], |a| &a.device[..]);
        let report = check(&arm, device, &cohort, self.adjust, &tr)?;
        if report.patients == 0 {
            bail!("{}: no patients", self.patients.display());
        }
        let travel_from = self.adjust.names().iter().map(|n| n.to_string()).zip(from).collect();
        print_report(&CohortOutput { report, travel_from }, self.json)?;
        Ok(0)
    }
}
