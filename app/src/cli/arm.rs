//! `poise arm`, `ideal` and `compare`: the reference arm support's two design equations, its
//! test rig's ideal lines, and measurements compared with them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use poise_core::Project;
use poise_core::arm::design::{Adjustment, ArmDesign, ArmEquation, ArmParam, Rig};
use poise_core::arm::rig::{Convention, SetComparison};
use poise_core::io::examples;
use poise_core::limits::{self, Kind};
use poise_core::units::Unit;
use serde::Serialize;

use super::common::{
    DesignOut, Names, Report, TableArgs, parse_assignments, parse_pair, print_report, say_units_assumed, units_hint,
};

/// The two design equations by name (`upper`, `lower`).
const EQUATIONS: Names<ArmEquation> = Names::new(&ArmEquation::ALL, |e| e.name(), str::parse);

/// The arm parameters by name (`f`, `k`, `b`, …), the core's ([`ArmParam::name`]).
const ARM_PARAMS: Names<ArmParam> = Names::new(&ArmParam::ALL, |p| p.name(), str::parse);

/// The arm design and rig from a project and `--set`.
fn load_arm(project: Option<&Path>, set: &[String]) -> Result<(ArmDesign, Option<Rig>)> {
    let (mut arm, rig) = match project {
        Some(p) => {
            let proj = Project::load(p)?;
            let spec = proj
                .arm
                .ok_or_else(|| anyhow!("{} is not an arm-support project (no \"arm\" section)", p.display()))?;
            (spec.design()?, spec.rig)
        }
        None => (ArmDesign::default(), None),
    };
    for (n, v) in parse_assignments(set, "--set")? {
        arm.set_input(n.parse().context("--set")?, v).context("--set")?;
    }
    Ok((arm, rig))
}

#[derive(Debug, Args)]
pub struct ArmArgs {
    /// An arm-support project (its `arm` parameters), instead of or under --set.
    project: Option<PathBuf>,
    /// Arm parameters `f=…,b=…,c=…,d=…,k=…,L=…,s1=…,s2=…[,m1=…,m2=…,alpha=…]` (SI, rad).
    #[arg(long)]
    set: Vec<String>,
    /// One or two parameters to solve for, e.g. `m1,m2` (f, k, b, c, d, L, s1, s2, m1, m2, g).
    #[arg(long, value_delimiter = ',', value_parser = ARM_PARAMS)]
    solve: Vec<ArmParam>,
    /// With one unknown: the equation to solve (needed for k, m2 and g, which appear in both).
    #[arg(long, value_parser = EQUATIONS)]
    equation: Option<ArmEquation>,
    /// Also build the design as a general linkage and verify it with the core solver and the
    /// energy check.
    #[arg(long)]
    as_linkage: bool,
    /// Observed lift errors UPPER,LOWER (N; at the elbow and at the lower arm's centre of
    /// mass; positive when the support lifts too little): how to adjust d, b or c.
    #[arg(long, allow_negative_numbers = true, value_parser = parse_pair)]
    lift_error: Option<[f64; 2]>,
    /// Estimated masses M1,M2 (kg) of an arm: how to adjust d, b or c.
    #[arg(long, value_parser = parse_pair)]
    masses: Option<[f64; 2]>,
    #[arg(long)]
    json: bool,
}

/// The balance errors of the two design equations (N·m).
#[derive(Debug, Serialize)]
pub struct BalanceOut {
    upper: f64,
    lower: f64,
}

/// The arm as a general linkage, verified.
#[derive(Debug, Serialize)]
pub struct LinkageOut {
    springs: [&'static str; 2],
    #[serde(flatten)]
    design: DesignOut,
    note: Option<String>,
}

/// What `poise arm` reports.
#[derive(Debug, Serialize)]
pub struct ArmOutput {
    solution: BTreeMap<String, f64>,
    parameters: BTreeMap<String, f64>,
    balance_error: BalanceOut,
    #[serde(skip_serializing_if = "Option::is_none")]
    adjustment: Option<Adjustment>,
    #[serde(skip_serializing_if = "Option::is_none")]
    linkage: Option<LinkageOut>,
    /// The unknowns in the order given, for the text.
    #[serde(skip)]
    solved: Vec<(ArmParam, f64)>,
}

impl Report for ArmOutput {
    const WHAT: &'static str = "arm";
    fn text(&self) {
        let e = &self.balance_error;
        say!(
            "Arm support: balance error upper {}, lower {}",
            poise_core::units::Unit::Torque.residual(e.upper),
            poise_core::units::Unit::Torque.residual(e.lower)
        );
        for (u, v) in &self.solved {
            say!("  {u} = {}", u.unit().show(*v));
        }
        if let Some(adj) = &self.adjustment {
            say!(
                "adjust: d by {:+.2} mm; lower arm: b by {:+.2} mm or c by {:+.2} mm",
                adj.delta_d_mm,
                adj.delta_b_mm,
                adj.delta_c_mm
            );
        }
        if let Some(l) = &self.linkage {
            say!(
                "as a linkage (springs 1-3, 1-3): max residual {}, energy spread {}: {}",
                poise_core::units::Unit::Torque.residual(l.design.verification.max_residual),
                poise_core::units::Unit::Energy.residual(l.design.verification.energy_spread),
                l.design.verification.words()
            );
            if let Some(n) = &l.note {
                say!("  note: {n}");
            }
        }
    }
}

impl ArmArgs {
    pub fn run(&self) -> Result<i32> {
        let (mut arm, _) = load_arm(self.project.as_deref(), &self.set)?;
        match (self.equation, self.solve.as_slice()) {
            (Some(eq), [u]) => arm.solve_equation(eq, *u)?,
            (Some(_), _) => bail!("--equation goes with exactly one unknown in --solve"),
            (None, []) => {}
            (None, u) => arm.solve(u)?,
        }
        let e = arm.balance_error();
        let adjustment = match (self.lift_error, self.masses) {
            (Some(_), Some(_)) => bail!("give either --lift-error or --masses, not both"),
            (Some([u, lo]), None) => {
                limits::check("--lift-error", u, Kind::Force)?;
                limits::check("--lift-error", lo, Kind::Force)?;
                Some(arm.adjustments(u, lo))
            }
            (None, Some([m1, m2])) => {
                limits::check("--masses", m1, Kind::Mass)?;
                limits::check("--masses", m2, Kind::Mass)?;
                Some(arm.adjustments_for_masses(m1, m2))
            }
            (None, None) => None,
        };
        let linkage = if self.as_linkage {
            let (design, note) = arm.as_linkage()?;
            Some(LinkageOut { springs: ["1-3", "1-3"], design: DesignOut::given(&design), note })
        } else {
            None
        };
        let solved: Vec<(ArmParam, f64)> = self.solve.iter().map(|u| (*u, arm.get(*u))).collect();
        let out = ArmOutput {
            solution: solved.iter().map(|(u, v)| (u.to_string(), *v)).collect(),
            parameters: arm.by_name(),
            balance_error: BalanceOut { upper: e.upper, lower: e.lower },
            adjustment,
            linkage,
            solved,
        };
        print_report(&out, self.json)?;
        Ok(0)
    }
}

#[derive(Debug, Args)]
pub struct IdealArgs {
    /// An arm-support project.
    project: Option<PathBuf>,
    /// Arm parameters (as for `poise arm`).
    #[arg(long)]
    set: Vec<String>,
    /// Elbow flexion φ1 (degrees).
    #[arg(long, allow_negative_numbers = true)]
    phi1: f64,
    /// Upper-arm elevations φ3 (degrees), comma-separated.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    phi3: Vec<f64>,
    /// Mass of the rig structure (kg).
    #[arg(long)]
    ms: Option<f64>,
    /// Its centre from the shoulder (m).
    #[arg(long)]
    ss: Option<f64>,
    #[arg(long)]
    json: bool,
}

/// One pose's ideal rig forces (N), as `ideal` writes them.
#[derive(Debug, Serialize)]
pub struct IdealPointOut {
    phi1: f64,
    phi3: f64,
    #[serde(rename = "F_A")]
    f_a: f64,
    #[serde(rename = "F_B1")]
    f_b1: f64,
    #[serde(rename = "F_B2")]
    f_b2: f64,
}

/// What `poise ideal` reports.
#[derive(Debug, Serialize)]
pub struct IdealOutput {
    #[serde(rename = "F_el")]
    f_el: f64,
    #[serde(rename = "F_wr")]
    f_wr: f64,
    ms: f64,
    ss: f64,
    points: Vec<IdealPointOut>,
}

impl Report for IdealOutput {
    const WHAT: &'static str = "ideal";
    fn text(&self) {
        say!(
            "Ideal rig forces: F_el = {:.3} N, F_wr = {:.3} N (m_s = {} kg at s_s = {} m)",
            self.f_el,
            self.f_wr,
            self.ms,
            self.ss
        );
        say!("  {:>6} {:>6} {:>9} {:>9} {:>9}", "φ1 °", "φ3 °", "F_A N", "F_B1 N", "F_B2 N");
        for p in &self.points {
            say!("  {:>6.1} {:>6.1} {:>9.3} {:>9.3} {:>9.3}", p.phi1, p.phi3, p.f_a, p.f_b1, p.f_b2);
        }
    }
}

impl IdealArgs {
    pub fn run(&self) -> Result<i32> {
        let (arm, rig) = load_arm(self.project.as_deref(), &self.set)?;
        if self.phi3.is_empty() {
            bail!("--phi3: give at least one elevation (degrees)");
        }
        limits::check("--phi1", self.phi1, Kind::AngleDeg)?;
        for v in &self.phi3 {
            limits::check("--phi3", *v, Kind::AngleDeg)?;
        }
        if let Some(p) = self.phi3.iter().find(|p| p.to_radians().sin().abs() < 1e-9) {
            bail!("--phi3 {p}: the type A line is undefined where sin φ3 = 0");
        }
        let base = rig.unwrap_or(Rig { ms_kg: 0.0, ss_m: 0.0 });
        let rig = Rig { ms_kg: self.ms.unwrap_or(base.ms_kg), ss_m: self.ss.unwrap_or(base.ss_m) };
        limits::check("--ms", rig.ms_kg, Kind::Mass)?;
        limits::check("--ss", rig.ss_m, Kind::Length)?;
        if arm.get(ArmParam::L) == 0.0 {
            bail!("the upper-arm length L is 0: set it (--set L=…) or give an arm-support project");
        }
        let (f_el, f_wr) = arm.rig_forces(&rig);
        let points = self
            .phi3
            .iter()
            .map(|p3| {
                let p = arm.ideal(&rig, self.phi1, *p3);
                IdealPointOut { phi1: p.phi1_deg, phi3: p.phi3_deg, f_a: p.f_a, f_b1: p.f_b1, f_b2: p.f_b2 }
            })
            .collect();
        print_report(&IdealOutput { f_el, f_wr, ms: rig.ms_kg, ss: rig.ss_m, points }, self.json)?;
        Ok(0)
    }
}

/// `KEY=NAME` (a `value_parser` for `--columns`).
fn parse_key_name(kv: &str) -> Result<(String, String), String> {
    kv.split_once('=')
        .map(|(k, n)| (k.trim().to_string(), n.trim().to_string()))
        .ok_or_else(|| format!("`{kv}` is not KEY=NAME"))
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The rig table (the paper's states or the rig's raw table).
    rig: PathBuf,
    /// An arm-support project (default: the bundled reference arm support).
    project: Option<PathBuf>,
    /// Column names to use for the expected ones, `KEY=NAME,…` (keys: phi1 phi2 phi3 phi4 type
    /// sequence elbow wrist, or plane alpha x y e w run).
    #[arg(long, value_delimiter = ',', value_parser = parse_key_name)]
    columns: Vec<(String, String)>,
    #[command(flatten)]
    table: TableArgs,
    #[arg(long)]
    json: bool,
}

/// What `poise compare` reports.
#[derive(Debug, Serialize)]
pub struct CompareOutput {
    convention: Convention,
    rows_skipped: Vec<usize>,
    /// The units taken where the rig table's header gives none, and why.
    units_assumed: Vec<poise_core::io::import::UnitAssumed>,
    sets: Vec<SetComparison>,
    /// The balanced design the readings are compared with.
    #[serde(flatten)]
    design: DesignOut,
    #[serde(skip)]
    source: String,
    #[serde(skip)]
    readings: usize,
}

impl Report for CompareOutput {
    const WHAT: &'static str = "compare";
    fn text(&self) {
        say!("Rig comparison — {} ({}, {} readings)", self.source, self.convention.words(), self.readings);
        say_units_assumed(&self.units_assumed);
        say!(
            "  {:>6} {:>6} {:>6} {:>4}  {:>9} {:>9} {:>11} {:>11} {:>14} {:>17}",
            "φ1 °",
            "φ2 °",
            "φ4 °",
            "type",
            "RMS N",
            "max N",
            "RMS ≤70° N",
            "RMS ≥90° N",
            "hysteresis N",
            "repeatability N"
        );
        let n = |x: f64| Unit::Force.number(x);
        let deg = |d: f64| Unit::Angle.number(d.to_radians());
        for s in &self.sets {
            let opt = |v: Option<f64>| v.map_or("—".to_string(), n);
            say!(
                "  {:>6} {:>6} {:>6} {:>4}  {:>9} {:>9} {:>11} {:>11} {:>14} {:>17}",
                deg(s.phi1_deg),
                deg(s.phi2_deg),
                deg(s.phi4_deg),
                s.kind,
                n(s.all.rms),
                n(s.all.max),
                n(s.low.rms),
                n(s.high.rms),
                opt(s.hysteresis_n),
                opt(s.repeatability_n)
            );
        }
    }
}

/// An arm-support project (the bundled reference by default), its arm and rig, and a rig
/// table's readings with `--columns` applied.
pub(super) struct RigInput {
    pub(super) proj: Project,
    pub(super) design: DesignOut,
    pub(super) arm: poise_core::arm::design::ArmDesign,
    pub(super) rig: Rig,
    pub(super) convention: Convention,
    pub(super) points: Vec<poise_core::arm::rig::RigPoint>,
    pub(super) units_assumed: Vec<poise_core::io::import::UnitAssumed>,
    pub(super) table: poise_core::io::import::Table,
}

fn rig_input(
    rig_path: &std::path::Path,
    project: &Option<PathBuf>,
    columns: &[(String, String)],
    units: &TableArgs,
) -> Result<RigInput> {
    let proj = match project {
        Some(p) => Project::load(p)?,
        None => examples::example("arm-support")?,
    };
    let name = project.as_ref().map_or("the project".into(), |p| p.display().to_string());
    rig_input_from(proj, &name, rig_path, columns, units)
}

/// [`rig_input`] for a project already loaded (`name` says which, in errors).
pub(super) fn rig_input_from(
    proj: Project,
    name: &str,
    rig_path: &std::path::Path,
    columns: &[(String, String)],
    units: &TableArgs,
) -> Result<RigInput> {
    let spec = proj.arm.clone().ok_or_else(|| anyhow!("{name} is not an arm-support project (no \"arm\" section)"))?;
    // The prototype is compared with (and identified against) the balanced design; a project
    // that names no unknowns and is not balanced is an as-built record (`identify --out` writes
    // one): compared as it is, and the output says so.
    let (proj, design) = match poise_core::Balanced::from_project(&proj) {
        Ok(b) => (b.project().clone(), DesignOut::of(&b)),
        Err(e) if proj.linkage.unknowns.is_empty() => {
            let mut d = DesignOut::given(&proj.design()?);
            d.note = Some(format!(
                "the design as stored, an as-built record with no unknowns to solve for, is compared as it is: {e}"
            ));
            (proj, d)
        }
        Err(e) => return Err(anyhow::Error::new(e).context(format!("no balanced design of {name}"))),
    };
    let arm = spec.design()?;
    let rig = spec.rig.unwrap_or(Rig { ms_kg: 0.0, ss_m: 0.0 });
    let mut table = units.import(rig_path)?;
    for (key, name) in columns {
        let i = table.column(name).context("--columns")?;
        table.columns[i].rename(key);
    }
    let reading = poise_core::arm::rig::rig_reading(&table).map_err(units_hint)?;
    Ok(RigInput {
        proj,
        design,
        arm,
        rig,
        convention: reading.convention,
        points: reading.points,
        units_assumed: reading.units_assumed,
        table,
    })
}

impl CompareArgs {
    pub fn run(&self) -> Result<i32> {
        let RigInput { proj, design, arm, rig, convention, points, units_assumed, table } =
            rig_input(&self.rig, &self.project, &self.columns, &self.table)?;
        let sets = poise_core::arm::rig::compare(&arm, &rig, &points, &poise_core::arm::rig::SpringLaws::of(&proj))?;
        let out = CompareOutput {
            convention,
            rows_skipped: table.rows_skipped.clone(),
            units_assumed,
            sets,
            source: self.rig.display().to_string(),
            readings: points.len(),
            design,
        };
        print_report(&out, self.json)?;
        Ok(0)
    }
}

#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// The rig table (the paper's states or the rig's raw table).
    rig: PathBuf,
    /// An arm-support project (default: the bundled reference arm support).
    project: Option<PathBuf>,
    /// The parameters to identify: the arm's d, b, c, f, k, L, s1, s2, m1, m2, the rig's ms, ss,
    /// a spring parameter of the arm-as-linkage apart from the arm's (ax1, ay2, bx1, by2, k1, …;
    /// 1 top, 2 bottom), for banded springs band_scale_top|bottom and mount_offset_top|bottom, and
    /// for steel springs initial_tension_top|bottom (N) and coil_rate_top|bottom (N/m), as built.
    #[arg(long, value_delimiter = ',')]
    fit: Vec<String>,
    /// Fit a friction force per measurement set (down runs read low, up runs high).
    #[arg(long)]
    friction: bool,
    /// Let a spring's world attachment move with the elevation (`top` or `bottom`): its
    /// effective height is the nominal plus a·(π/2 − φ3), a (m/rad) identified with the rest.
    #[arg(long, value_parser = ["top", "bottom"])]
    orientation_shift: Option<String>,
    /// Column names to use for the expected ones, `KEY=NAME,…` (as for `compare`).
    #[arg(long, value_delimiter = ',', value_parser = parse_key_name)]
    columns: Vec<(String, String)>,
    #[command(flatten)]
    table: TableArgs,
    /// Write the identified design as a new project (the original untouched).
    #[arg(long)]
    out: Option<PathBuf>,
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
pub struct IdentifyOutput {
    convention: Convention,
    /// The units taken where the rig table's header gives none, and why.
    units_assumed: Vec<poise_core::io::import::UnitAssumed>,
    #[serde(flatten)]
    identified: poise_core::arm::identify::Identified,
    /// The balanced design identified against.
    #[serde(flatten)]
    design: DesignOut,
    #[serde(skip_serializing_if = "Option::is_none")]
    written: Option<String>,
    /// The identified parameters a project file has no field for (named in the text).
    #[serde(skip)]
    not_written: Vec<String>,
}

impl Report for IdentifyOutput {
    const WHAT: &'static str = "identify";
    fn text(&self) {
        let r = &self.identified;
        say!(
            "Identified from {} readings ({}), rank {} (condition {})",
            r.readings,
            self.convention.words(),
            r.rank,
            Unit::Plain.residual(r.condition)
        );
        for (n, e) in &r.parameters {
            let show = |v: f64| poise_core::arm::identify::show_value(n, v);
            match (e.value, e.std_error, e.ci95) {
                (Some(v), Some(se), Some(ci)) => say!(
                    "  {n:<3} = {} ± {} (95 %: {} to {}; was {})",
                    show(v),
                    show(se),
                    show(ci[0]),
                    show(ci[1]),
                    show(e.start)
                ),
                _ => say!("  {n:<3}: not identified alone (see the combinations)"),
            }
        }
        for c in &r.combinations {
            say!("  {} = {} (the readings see only this)", c.expr, Unit::Plain.show(c.value));
        }
        for g in &r.confounded {
            say!("  confounded: {}", g.join(", "));
        }
        if let Some(f) = &r.friction_n {
            let v: Vec<String> = f.iter().map(|x| Unit::Force.number(x.value)).collect();
            say!("  friction per set (N): {}", v.join(" "));
        }
        say!("  RMS {} -> {}", Unit::Force.show(r.rms_before_n), Unit::Force.show(r.rms_after_n));
        for (what, g) in [("φ3 ≤ 70°", r.regions.low), ("φ3 ≥ 90°", r.regions.high)] {
            if g.readings > 0 {
                say!(
                    "    {what}: RMS {} -> {}, max {} -> {} ({} forces)",
                    Unit::Force.show(g.rms_before_n),
                    Unit::Force.show(g.rms_after_n),
                    Unit::Force.show(g.max_before_n),
                    Unit::Force.show(g.max_after_n),
                    g.readings
                );
            }
        }
        let mm = |v: Option<f64>| v.map_or("none".to_string(), |x| Unit::Length.signed(x * 1e-3));
        say!(
            "  re-balance: d {}, or for the lower arm b {} or c {}",
            mm(r.adjustment.d_mm),
            mm(r.adjustment.b_mm),
            mm(r.adjustment.c_mm)
        );
        if let Some(k) = r.effective_k_n_per_m {
            say!(
                "  the springs' effective stiffness (bands, steel as built): top {}, bottom {}",
                Unit::Stiffness.show(k[0]),
                Unit::Stiffness.show(k[1])
            );
        }
        if let Some(n) = &r.adjustment_note {
            say!("  note: {n}");
        }
        for w in &r.band_extrapolation {
            say!("  warning: the band law is extrapolated: {w}");
        }
        if let Some(w) = &self.written {
            say!("  written to {w}");
            if !self.not_written.is_empty() {
                say!("  ({}: not a field of the arm's project, not written)", self.not_written.join(", "));
            }
        }
    }
}

impl IdentifyArgs {
    pub fn run(&self) -> Result<i32> {
        use poise_core::arm::identify::{BandedSpring, IdentifyOptions, Target, identify};
        let RigInput { mut proj, design, arm, rig, convention, points, units_assumed, .. } =
            rig_input(&self.rig, &self.project, &self.columns, &self.table)?;
        let mut targets: Vec<Target> =
            self.fit.iter().map(|n| Target::parse(n).context("--fit")).collect::<Result<_>>()?;
        match self.orientation_shift.as_deref() {
            Some("top") => targets.push(Target::Shift(1)),
            Some(_) => targets.push(Target::Shift(2)),
            None => {}
        }
        let bands = BandedSpring::from_project(&proj.materials, &proj.spring_bands)?;
        let identified = identify(
            &arm,
            &rig,
            &points,
            &targets,
            &IdentifyOptions { friction: self.friction, bands, coils: proj.spring_coils.clone() },
        )?;
        let mut not_written: Vec<String> = targets.iter().filter(|t| !t.is_project_field()).map(|t| t.name()).collect();
        not_written.sort();
        let mut out = IdentifyOutput { convention, units_assumed, identified, design, written: None, not_written };
        super::common::check_report(&out)?;
        let identified = &out.identified;
        let written = super::common::write_out(self.out.as_deref(), None, |path| {
            let (design, _) = identified.arm.as_linkage()?;
            let unknowns = proj.unknowns()?;
            proj.set_design(&design, &unknowns);
            if let Some(spec) = proj.arm.as_mut() {
                spec.parameters = identified.arm.by_name();
                spec.rig = Some(identified.rig);
            }
            // The identified mount offsets are the project's; what has no field there the
            // text report names.
            identified.write_mount_offsets(&mut proj.spring_bands);
            identified.write_steel(&mut proj.spring_coils);
            proj.name = format!("{} (identified from {})", proj.name, self.rig.display());
            Ok(proj.save(path)?)
        })?;
        out.written = written;
        print_report(&out, self.json)?;
        Ok(0)
    }
}
