//! `poise export`, `poise bom`, `poise report`: the workshop's drawings (an SVG sheet at a stated
//! standard scale, a DXF at 1:1, the rigid parts one per 1:1 sheet), the band cut list, and the self-contained HTML design report.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;
use poise_core::export::{self, bom::Bom};
use serde::Serialize;

use super::common::{DesignOut, ModelArgs, Report, print_report};

/// Joint angles (rad) from `--pose` (degrees).
#[derive(Debug, Clone)]
pub struct Pose(Vec<f64>);

/// `--pose 0,90`: joint angles in degrees, one per joint.
fn parse_pose(s: &str) -> Result<Pose, String> {
    s.split(',')
        .map(|x| {
            let v: f64 = x.trim().parse().map_err(|_| format!("`{}` is not an angle in degrees", x.trim()))?;
            if v.is_finite() && v.abs() <= 3600.0 {
                Ok(v.to_radians())
            } else {
                Err(format!("`{}`: an angle within ±3600°", x.trim()))
            }
        })
        .collect::<Result<Vec<f64>, String>>()
        .map(Pose)
}

#[derive(Debug, Args)]
pub struct ExportArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Write the drawing as SVG: an ISO A4/A3 landscape sheet at the largest standard scale that
    /// fits (stated in its title block), with dimensions and a ruled coordinate table.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Write the drawing as DXF (R12, mm).
    #[arg(long)]
    dxf: Option<PathBuf>,
    /// Also write each rigid part of the subdivisions as a DXF sheet of its own into DIR.
    #[arg(long)]
    parts: Option<PathBuf>,
    /// Joint angles φ1,φ2,… in degrees (default: the workspace's reference pose).
    #[arg(long, value_parser = parse_pose, allow_negative_numbers = true)]
    pose: Option<Pose>,
    #[command(flatten)]
    built: super::common::AsBuiltArg,
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
pub struct ExportOutput {
    written: Vec<String>,
    pose_deg: Vec<f64>,
    springs: usize,
    physical_springs: usize,
    /// Springs realised as steel springs behind wires and pulleys (drawn with them).
    steel_springs: usize,
    parts: usize,
    /// The balanced design drawn.
    #[serde(flatten)]
    design: DesignOut,
}

impl Report for ExportOutput {
    const WHAT: &'static str = "export";
    fn text(&self) {
        let pose: Vec<String> = self.pose_deg.iter().map(|a| format!("{a:.1}")).collect();
        say!(
            "Drawing at joint angles {} deg: {} springs, {} physical springs, {} steel springs, {} parts",
            pose.join(", "),
            self.springs,
            self.physical_springs,
            self.steel_springs,
            self.parts
        );
        self.design.say_solved();
        for w in &self.written {
            say!("  wrote {w}");
        }
    }
}

/// The file a path writes to, for comparing two outputs: a link's target, its folder resolved.
fn landing(p: &Path) -> PathBuf {
    let t = poise_core::io::fs::write_target(p).unwrap_or_else(|_| p.to_path_buf());
    let t = std::path::absolute(&t).unwrap_or(t);
    match (t.parent().and_then(|d| d.canonicalize().ok()), t.file_name()) {
        (Some(d), Some(f)) => d.join(f),
        _ => t,
    }
}

fn write(path: &Path, text: &str) -> Result<()> {
    poise_core::io::fs::atomic_write(path, text.as_bytes()).with_context(|| format!("writing {}", path.display()))
}

/// A file name for a part: `part-1-floating-2.dxf`.
fn part_file(p: &export::Part, i: usize) -> String {
    let body: String = p.body.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '-' }).collect();
    format!("part-{}-{}-{}.dxf", i + 1, p.spring, body)
}

impl ExportArgs {
    pub fn run(&self) -> Result<i32> {
        if self.svg.is_none() && self.dxf.is_none() && self.parts.is_none() {
            bail!("name what to write: --svg OUT.svg, --dxf OUT.dxf and/or --parts DIR");
        }
        if let (Some(s), Some(d)) = (&self.svg, &self.dxf)
            && landing(s) == landing(d)
        {
            bail!("--svg and --dxf name the same file ({}): give each output its own path", s.display());
        }
        // Every output checked before anything is written: a refusal leaves no partial output.
        for (flag, p) in [("--svg", &self.svg), ("--dxf", &self.dxf)] {
            if let Some(p) = p {
                poise_core::io::fs::write_target(p).with_context(|| flag.to_string())?;
            }
        }
        if let Some(dir) = &self.parts
            && dir.exists()
            && !dir.is_dir()
        {
            bail!("--parts {}: is a file, not a folder to write the parts' sheets into", dir.display());
        }
        let (b, _) = self.model.load_built(self.built.as_built)?;
        if !b.project().spring_coils.is_empty() {
            warn!(
                "poise: note: the drawing shows each steel spring with its pulley (centred at A) and wire at the drawn \
                 pose; the anchor's position and the wire's length are on the cut list (`poise bom`)"
            );
        }
        let sheet = export::sheet(&b, self.pose.as_ref().map(|p| p.0.as_slice()), &export::today())?;
        let mut written = Vec::new();
        if let Some(p) = &self.svg {
            write(p, &export::svg::to_svg(&sheet))?;
            written.push(p.display().to_string());
        }
        if let Some(p) = &self.dxf {
            write(p, &export::dxf::to_dxf(&sheet)?)?;
            written.push(p.display().to_string());
        }
        if let Some(dir) = &self.parts {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
            for (i, part) in sheet.parts.iter().enumerate() {
                let path = dir.join(part_file(part, i));
                write(&path, &export::dxf::part_to_dxf(part, &sheet.title)?)?;
                written.push(path.display().to_string());
            }
        }
        print_report(
            &ExportOutput {
                written,
                pose_deg: sheet.pose_deg.clone(),
                springs: sheet.springs.len(),
                physical_springs: sheet.physical.len(),
                steel_springs: sheet.steel.len(),
                parts: sheet.parts.len(),
                design: DesignOut::of(&b),
            },
            self.json,
        )?;
        Ok(0)
    }
}

#[derive(Debug, Args)]
pub struct BomArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Print the cut list as CSV (one row per physical spring).
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    #[command(flatten)]
    built: super::common::AsBuiltArg,
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
pub struct BomOutput {
    #[serde(flatten)]
    bom: Bom,
    /// The balanced design the cut list is of.
    #[serde(flatten)]
    design: DesignOut,
}

impl Report for BomOutput {
    const WHAT: &'static str = "bom";
    fn text(&self) {
        let b = &self.bom;
        say!(
            "Cut list: {} physical springs, {} part{}",
            b.springs.len(),
            b.parts.len(),
            if b.parts.len() == 1 { "" } else { "s" }
        );
        self.design.say_solved();
        for s in &b.springs {
            let steel = b.steel.iter().find(|t| t.spring == s.spring);
            let bands = match (&s.material, s.bands, steel) {
                (_, _, Some(t)) => format!("steel, {} x {}", t.parallel, t.part.as_deref().unwrap_or("sized spring")),
                _ if s.steel.is_some() => "steel (below)".into(),
                (Some(m), Some(n), _) => format!("{n} x {m}"),
                (Some(m), None, _) => m.clone(),
                _ => "ideal".into(),
            };
            let stretch = s.stretch_range.map_or(String::new(), |r| format!(", stretch {:.2}-{:.2}", r[0], r[1]));
            let range = match s.in_range {
                Some(true) => ", in range",
                Some(false) => ", OUT OF RANGE",
                None => "",
            };
            // A steel spring's row: its group's own rate, and |AB| (its length is on its line below).
            let (k, mounted) = match steel {
                Some(t) => (t.rate_each_n_per_m * t.parallel as f64, "|AB|"),
                None if s.steel.is_some() => (s.k_n_per_m, "|PQ|"),
                None => (s.k_n_per_m, "mounted"),
            };
            say!(
                "  {}.{}: {bands}, k {}, {mounted} {}{stretch}{range}; P on {} {} mm, Q on {} {} mm",
                s.spring,
                s.leaf,
                poise_core::units::Unit::Stiffness.show(k),
                poise_core::units::Unit::Length.show(s.mount_length_m),
                s.p_body,
                mm3(s.p_local_m),
                s.q_body,
                mm3(s.q_local_m)
            );
        }
        use poise_core::units::Unit;
        for t in &b.steel {
            let wound = match (t.wire_d_m, t.mean_d_m, t.active_coils) {
                (Some(d), Some(dm), Some(n)) => {
                    format!(", d {} D {} {n:.1} active coils", Unit::Length.show(d), Unit::Length.show(dm))
                }
                _ => String::new(),
            };
            say!(
                "  steel spring {}: {} x {} ({}{wound}), {} each, F_i {}, L_f {}, F_max {}; wire {}, pulley r {} at {} on link {}, anchor {}, spring {}-{} long{}",
                t.spring,
                t.parallel,
                t.part.as_deref().unwrap_or("sized spring"),
                t.material,
                Unit::Stiffness.show(t.rate_each_n_per_m),
                Unit::Force.show(t.initial_tension_n),
                Unit::Length.show(t.free_length_m),
                Unit::Force.show(t.max_load_n),
                Unit::Length.show(t.wire_length_m),
                Unit::Length.show(t.pulley_radius_m),
                mm3([t.pulley_centre_m[0], t.pulley_centre_m[1], 0.0]),
                t.link,
                mm3([t.anchor_m[0], t.anchor_m[1], 0.0]),
                Unit::Length.show(t.spring_length_range_m[0]),
                Unit::Length.show(t.spring_length_range_m[1]),
                if t.in_range { ", in range" } else { ", OUT OF RANGE" }
            );
        }
        for s in &b.springs {
            let Some(st) = &s.steel else { continue };
            match &st.spring {
                Some(c) => say!(
                    "  steel {}.{}: {} sized spring, d {} D {} {:.1} active coils, k {}, F_i {}, L_f {}, ZFL {}-{}, utilisation {:.2}, {}; {}, wire {}, spring {}-{} long{}",
                    s.spring,
                    s.leaf,
                    st.material,
                    Unit::Length.show(c.sized.wire_d_m),
                    Unit::Length.show(c.sized.mean_d_m),
                    c.sized.active_coils,
                    Unit::Stiffness.show(c.sized.k_n_per_m),
                    Unit::Force.show(c.sized.initial_tension_n),
                    Unit::Length.show(c.sized.free_length_m),
                    Unit::Length.show(c.zfl_range_m[0]),
                    Unit::Length.show(c.zfl_range_m[1]),
                    c.sized.utilisation,
                    Unit::Mass.show(c.sized.mass_kg),
                    match &c.anchor {
                        Some(a) => format!(
                            "eyelet at {} on {}, anchor {} from it at {} mm",
                            a.end,
                            a.body,
                            Unit::Length.show(c.anchor_distance_m),
                            mm3(a.anchor_local_m)
                        ),
                        None => "no link to anchor on".into(),
                    },
                    Unit::Length.show(c.wire_length_m),
                    Unit::Length.show(c.spring_length_range_m[0]),
                    Unit::Length.show(c.spring_length_range_m[1]),
                    st.fault().map_or(", buildable".to_string(), |f| format!(", {}", f.to_uppercase()))
                ),
                None => say!("  steel {}.{}: no {} spring fits (see `poise subdivide`)", s.spring, s.leaf, st.material),
            }
        }
        for p in &b.parts {
            let holes = if p.holes == 1 { "1 hole".to_string() } else { format!("{} holes", p.holes) };
            say!("  part: spring {}, {} ({}, {}), {holes}", p.spring, p.body, p.kind, p.shape);
        }
    }
}

/// A point in mm to 0.01 mm, `(x, y, z)`, with no "-0".
fn mm3(p: [f64; 3]) -> String {
    let one = |x: f64| poise_core::units::Unit::Length.number(x);
    format!("({}, {}, {})", one(p[0]), one(p[1]), one(p[2]))
}

impl BomArgs {
    pub fn run(&self) -> Result<i32> {
        let (b, _) = self.model.load_built(self.built.as_built)?;
        let bom = export::bom::bom(&b)?;
        if self.csv {
            poise_core::finite::check(&bom, "bom")?;
            say_raw!("{}", export::bom::to_csv(&bom));
        } else {
            print_report(&BomOutput { bom, design: DesignOut::of(&b) }, self.json)?;
        }
        Ok(0)
    }
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The HTML file to write.
    #[arg(long)]
    out: PathBuf,
    /// Rig readings to compare with the ideal lines (a section of the report).
    #[arg(long)]
    rig: Option<PathBuf>,
    /// The units of the rig table's columns its header gives none (as `compare --units`).
    #[command(flatten)]
    table: super::common::TableArgs,
    /// With --rig: identify these parameters from the readings (with friction), as `identify`.
    #[arg(long, value_delimiter = ',', requires = "rig")]
    identify: Vec<String>,
    /// Tolerances to analyse, as `tolerance --tol` (e.g. `ax1=0.001,k1=5%`).
    #[arg(long, value_delimiter = ',', value_parser = super::parse::tolerance)]
    tolerances: Option<Vec<poise_core::robust::tolerance::Tolerance>>,
    /// The payload range to report, as `payload --mass` (`FROM:TO:STEP`, kg), at the hand,
    /// re-balanced by `payload`'s default adjustment.
    #[arg(long, value_parser = super::parse::mass_range)]
    payload: Option<poise_core::robust::payload::MassRange>,
    /// Joint angles φ1,φ2,… in degrees for the drawing (default: the reference pose).
    #[arg(long, value_parser = parse_pose, allow_negative_numbers = true)]
    pose: Option<Pose>,
    #[command(flatten)]
    built: super::common::AsBuiltArg,
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
pub struct ReportOutput {
    written: String,
    bytes: usize,
    sections: Vec<String>,
    /// The balanced design reported on.
    #[serde(flatten)]
    design: DesignOut,
}

impl Report for ReportOutput {
    const WHAT: &'static str = "report";
    fn text(&self) {
        say!("Wrote {} ({} bytes): {}", self.written, self.bytes, self.sections.join(", "));
        self.design.say_solved();
    }
}

impl ReportArgs {
    pub fn run(&self) -> Result<i32> {
        // As built, the design is analysed only where it is the balanced one (stored balanced,
        // no unknowns): the tolerance and payload sections are of the balanced design.
        let (b, balanced) = if self.built.as_built {
            let (b, _) = self.model.load_built(true)?;
            let same = b.is_balanced() && b.project().unknowns().is_ok_and(|u| u.is_empty());
            let balanced = if same { Some(poise_core::Balanced::from_project(b.project())?) } else { None };
            (b, balanced)
        } else {
            let (balanced, _) = self.model.load_balanced().map_err(super::common::as_built_hint)?;
            ((*balanced).clone(), Some(balanced))
        };
        if balanced.is_none() && (self.tolerances.is_some() || self.payload.is_some()) {
            bail!(
                "--tolerances and --payload analyse the balanced design, and the design as built is {}: leave them \
                 out with --as-built, or leave out --as-built",
                b.verification().words()
            );
        }
        let project = b.project().clone();
        let mut inputs = export::report::ReportInputs {
            date: export::today(),
            pose_rad: self.pose.as_ref().map(|p| p.0.clone()),
            ..Default::default()
        };
        let rig_sets;
        let identified;
        let rig_name;
        if let Some(path) = &self.rig {
            let input = super::arm::rig_input_from(project.clone(), "the project", path, &[], &self.table)?;
            rig_sets = poise_core::arm::rig::compare(
                &input.arm,
                &input.rig,
                &input.points,
                &poise_core::arm::rig::SpringLaws::of(&project),
            )?;
            rig_name = path.display().to_string();
            inputs.rig = Some((rig_name.as_str(), rig_sets.as_slice()));
            if !self.identify.is_empty() {
                use poise_core::arm::identify::{BandedSpring, IdentifyOptions, Target, identify};
                let targets: Vec<Target> =
                    self.identify.iter().map(|n| Target::parse(n).context("--identify")).collect::<Result<_>>()?;
                let bands = BandedSpring::from_project(&project.materials, &project.spring_bands)?;
                identified = identify(
                    &input.arm,
                    &input.rig,
                    &input.points,
                    &targets,
                    &IdentifyOptions { friction: true, bands, coils: project.spring_coils.clone() },
                )?;
                inputs.identified = Some(&identified);
            }
        }
        let tolerance;
        if let (Some(tols), Some(b)) = (&self.tolerances, &balanced) {
            let sc = poise_core::robust::Scenario::from_balanced(b)?;
            poise_core::robust::tolerance::check_tolerances(&sc.design, tols).context("--tolerances")?;
            tolerance = poise_core::robust::tolerance::tolerance(&sc, tols, &Default::default())?;
            inputs.tolerance = Some(&tolerance);
        }
        let payload;
        if let (Some(mass), Some(b)) = (&self.payload, &balanced) {
            use poise_core::robust::{payload as pl, tolerance as tl};
            let masses = mass.masses().context("--payload")?;
            let arm = project.arm.as_ref().map(|a| a.design()).transpose().context("the project's arm")?;
            let adjust = super::robust::adjust_of(b, arm.as_ref(), None)?;
            payload = pl::payload(
                b,
                arm.as_ref(),
                tl::hand(b.design()),
                &masses,
                &adjust,
                &Default::default(),
                &Default::default(),
            )?;
            inputs.payload = Some(&payload);
        }
        let html = export::report::report(&b, &inputs)?;
        write(&self.out, &html)?;
        let sections = export::report::SECTIONS
            .iter()
            .filter(|s| html.contains(&format!("<h2>{s}</h2>")))
            .map(|s| s.to_string())
            .collect();
        print_report(
            &ReportOutput {
                written: self.out.display().to_string(),
                bytes: html.len(),
                sections,
                design: DesignOut::of(&b),
            },
            self.json,
        )?;
        Ok(0)
    }
}
