//! `poise solve`, `equations`, `energy` and `examples`: a linkage's design equations, solving
//! them for chosen unknowns, and the independent energy check.

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use poise_core::io::examples;
use poise_core::linkage::solve::residual_check;
use poise_core::{DesignEquations, Param, SolveMethod, SolveOptions};
use serde::Serialize;

use poise_core::units::Unit;

use super::common::{ModelArgs, Report, check_report, fmt_num, named, parse_assignments, print_report, write_out};

#[derive(Debug, Args)]
pub struct SolveArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Parameters to solve for, e.g. `ax1,bx1,by1,bx2,by2,k1` (default: the project's unknowns).
    #[arg(long, value_delimiter = ',')]
    unknowns: Vec<String>,
    /// Starting values for unknowns, `NAME=VALUE,...`.
    #[arg(long)]
    guess: Vec<String>,
    /// Write the solved project: the unknowns replaced by their solved values and no longer
    /// listed as unknowns (later commands verify it as stored), everything else as it was;
    /// written atomically, and only when the solve is solved and verified.
    #[arg(long)]
    out: Option<PathBuf>,
    #[arg(long)]
    json: bool,
}

/// What `poise solve` reports.
#[derive(Debug, Serialize)]
pub struct SolveOutput {
    status: &'static str,
    solution: BTreeMap<String, f64>,
    parameters: BTreeMap<String, f64>,
    max_residual: f64,
    max_relative_residual: f64,
    energy_spread: f64,
    energy_scale: f64,
    max_joint_torque: f64,
    poses: usize,
    rank: usize,
    equations: usize,
    total_equations: usize,
    unknowns: Vec<String>,
    dropped: Vec<String>,
    dependent: Vec<String>,
    free: Vec<String>,
    inconsistent: Vec<String>,
    warnings: Vec<String>,
    method: SolveMethod,
    starts: usize,
    iterations: usize,
    diagnosis: Vec<String>,
    /// The one verdict (balanced, realisable), as every command reports it.
    verification: poise_core::Verification,
    /// Under-determined: the directions that keep balance to first order.
    #[serde(skip_serializing_if = "Option::is_none")]
    family: Option<poise_core::linkage::solve::Family>,
    /// For the text: where the model came from, and the solution in order with units.
    /// The project written by `--out`, with the solved values in place of its unknowns.
    #[serde(skip_serializing_if = "Option::is_none")]
    written: Option<String>,
    #[serde(skip)]
    source: String,
    #[serde(skip)]
    solution_in_order: Vec<(Param, f64)>,
}

impl Report for SolveOutput {
    const WHAT: &'static str = "solve";
    fn text(&self) {
        say!("Poise solve — {}", self.source);
        say!("{}", self.diagnosis[0]);
        say!();
        for (p, v) in &self.solution_in_order {
            say!("  {:<6} = {:>14}", p.to_string(), Unit::of_param(*p).show(*v));
        }
        say!();
        say!("  equations      {} of {} (rank {})", self.equations, self.total_equations, self.rank);
        say!("  max residual   {}", Unit::Torque.residual(self.max_residual));
        say!(
            "  energy check   spread {} of scale {} over {} poses; max joint torque {}",
            Unit::Energy.residual(self.energy_spread),
            Unit::Energy.show(self.energy_scale),
            self.poses,
            Unit::Torque.residual(self.max_joint_torque)
        );
        for line in &self.diagnosis[1..] {
            say!("  {line}");
        }
        if let Some(f) = &self.family {
            say!("  balanced family: {} direction(s) that keep balance to first order", f.dimension);
            for t in &f.tangent {
                let parts: Vec<String> =
                    t.iter().filter(|(_, c)| c.abs() > 1e-9).map(|(p, c)| format!("{c:+.4} {p}")).collect();
                say!("    {}", parts.join(" "));
            }
        }
        if let Some(w) = &self.written {
            if self.unknowns.is_empty() {
                say!("wrote {w}");
            } else {
                let (they, verb) = if self.unknowns.len() == 1 { ("it", "holds") } else { ("they", "hold") };
                say!(
                    "wrote {w}: {} {verb} the solved value{} there, and {they} {} no longer unknown{}",
                    self.unknowns.join(", "),
                    if self.unknowns.len() == 1 { "" } else { "s" },
                    if self.unknowns.len() == 1 { "is" } else { "are" },
                    if self.unknowns.len() == 1 { "" } else { "s" },
                );
            }
        }
    }
}

/// The project as `solve --out` writes it: the design solved, its unknowns no longer unknowns.
fn solved_project(mut p: poise_core::Project, design: &poise_core::Design, path: &std::path::Path) -> Result<()> {
    p.set_design(design, &[]);
    // Checked as a load would check it, before it is written.
    poise_core::Project::from_json_str(&p.to_json_string()).context("the solved project")?;
    Ok(p.save(path)?)
}

impl SolveArgs {
    /// A project that names no unknowns: nothing to solve, so its stored design is verified
    /// (status `verified`, or `not_balanced`), reported under the same keys as a solve.
    fn verify_as_stored(&self, m: super::common::Model, p: poise_core::Project) -> Result<i32> {
        let v = poise_core::Verification::of(&m.design);
        if !v.is_success() {
            // An arm support is re-balanced by its own parameters (d, b, c, k, …), not the
            // linkage's it is drawn as.
            if p.arm.is_some() {
                anyhow::bail!(
                    "no unknowns, and the design as given is {}: this is an arm-support project, re-balanced by its \
                     arm's parameters: `poise arm FILE --solve d,b` (one for each of its two equations; or c, k, m1, \
                     m2), or `poise identify RIG FILE \
                     --fit d,k --out FILE` from rig readings",
                    v.words()
                );
            }
            anyhow::bail!(
                "no unknowns: name the parameters to solve for with --unknowns (e.g. --unknowns k1,bx1); the design as given is {}",
                v.words()
            );
        }
        let eqs = DesignEquations::derive(m.design.linkage());
        let status = "verified";
        let diagnosis = vec![format!(
            "{status}: no unknowns to solve for, so the design as stored was checked: {} (largest residual {}, energy spread {} over {} poses)",
            v.words(),
            Unit::Torque.residual(v.max_residual),
            Unit::Energy.residual(v.energy_spread),
            v.poses
        )];
        let mut out = SolveOutput {
            status,
            solution: BTreeMap::new(),
            parameters: named(m.design.named_values()),
            max_residual: v.max_residual,
            max_relative_residual: v.max_relative_residual,
            energy_spread: v.energy_spread,
            energy_scale: v.energy_scale,
            max_joint_torque: v.max_joint_torque,
            poses: v.poses,
            rank: 0,
            equations: 0,
            total_equations: eqs.len(),
            unknowns: Vec::new(),
            dropped: Vec::new(),
            dependent: Vec::new(),
            free: Vec::new(),
            inconsistent: Vec::new(),
            warnings: poise_core::linkage::solve::physical_warnings(&m.design),
            method: SolveMethod::None,
            starts: 0,
            iterations: 0,
            diagnosis: diagnosis.clone(),
            verification: v.clone(),
            family: None,
            written: None,
            source: m.source,
            solution_in_order: Vec::new(),
        };
        check_report(&out)?;
        out.written = write_out(self.out.as_deref(), None, |path| solved_project(p, &m.design, path))?;
        print_report(&out, self.json)?;
        Ok(0)
    }

    pub fn run(&self) -> Result<i32> {
        let (m, p) = self.model.load_with_project()?;
        if let Some(n) = super::common::ideal_note(&p.spring_coils, "the solve") {
            warn!("poise: note: {n}");
        }
        let linkage = m.design.linkage();
        let unknowns: Vec<Param> = if self.unknowns.is_empty() {
            m.unknowns.clone()
        } else {
            self.unknowns.iter().map(|n| linkage.parse_param(n).context("--unknowns")).collect::<Result<_>>()?
        };
        if unknowns.is_empty() {
            return self.verify_as_stored(m, p);
        }
        let mut opts = SolveOptions::default();
        for (name, v) in parse_assignments(&self.guess, "--guess")? {
            opts.guess.push((linkage.parse_param(&name).context("--guess")?, v));
        }
        let r = m.design.solve(&unknowns, &opts)?;
        let verification = poise_core::Verification::of_solve(&r);
        let mut diagnosis = poise_core::balanced::diagnosis(&r);
        // The command line's way of doing what the diagnosis asks.
        match r.status {
            poise_core::SolveStatus::Underdetermined => diagnosis.push(
                "on the command line: give a free unknown a value with --set NAME=VALUE, or drop it from --unknowns"
                    .into(),
            ),
            poise_core::SolveStatus::NotConverged => {
                diagnosis.push("on the command line: start the solve near an answer with --guess NAME=VALUE".into())
            }
            poise_core::SolveStatus::Inconsistent => diagnosis.push(
                "on the command line: free another parameter with --unknowns, or change a known value with --set NAME=VALUE".into(),
            ),
            _ => {}
        }
        let family = (r.status == poise_core::SolveStatus::Underdetermined).then(|| {
            let eqs = DesignEquations::derive(r.design.linkage());
            poise_core::linkage::solve::family(&eqs, &r.design, &unknowns, &r.free)
        });
        let mut out = SolveOutput {
            status: r.status.as_str(),
            solution: named(r.solution.iter().copied()),
            parameters: named(r.design.named_values()),
            max_residual: r.max_residual,
            max_relative_residual: r.max_relative_residual,
            energy_spread: r.energy.energy_spread,
            energy_scale: r.energy.energy_scale,
            max_joint_torque: r.energy.max_joint_torque,
            poses: r.energy.poses,
            rank: r.rank,
            equations: r.equations,
            total_equations: r.total_equations,
            unknowns: r.unknowns.iter().map(|p| p.to_string()).collect(),
            dropped: r.dropped.clone(),
            dependent: r.dependent.clone(),
            free: r.free.iter().map(|p| p.to_string()).collect(),
            inconsistent: r.inconsistent.clone(),
            warnings: r.warnings.clone(),
            method: r.method,
            starts: r.starts,
            iterations: r.iterations,
            diagnosis: diagnosis.clone(),
            verification: verification.clone(),
            family,
            written: None,
            source: m.source,
            solution_in_order: r.solution.clone(),
        };
        check_report(&out)?;
        let solved = r.is_solved() && verification.is_success();
        let failed =
            (!solved).then(|| format!("the solve is {} and the design {}", r.status.as_str(), verification.words()));
        out.written = write_out(self.out.as_deref(), failed.as_deref(), |path| solved_project(p, &r.design, path))?;
        print_report(&out, self.json)?;
        if solved {
            Ok(0)
        } else {
            for line in &diagnosis {
                warn!("poise: {line}");
            }
            Ok(1)
        }
    }
}

#[derive(Debug, Args)]
pub struct EquationsArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[arg(long)]
    json: bool,
}

/// What `poise equations` reports.
#[derive(Debug, Serialize)]
pub struct EquationsOutput {
    /// The equations in machine form.
    equations: Vec<String>,
    names: Vec<String>,
    residuals: Vec<f64>,
    links: usize,
    springs: Vec<String>,
    /// Every parameter of the design (SI) and its verification, as given.
    parameters: BTreeMap<String, f64>,
    verification: poise_core::Verification,
    /// Whether the residuals are of the values the project's unknowns solve to.
    solved_design: bool,
    /// What differs from the solved design, when it does.
    note: Option<String>,
    #[serde(skip)]
    source: String,
    /// The equations in human form.
    #[serde(skip)]
    human: Vec<String>,
}

impl Report for EquationsOutput {
    const WHAT: &'static str = "equations";
    fn text(&self) {
        say!(
            "Design equations of {} ({} links, springs {}): each = 0",
            self.source,
            self.links,
            self.springs.join(",")
        );
        let width = self.human.iter().map(|t| t.chars().count()).max().unwrap_or(0);
        for (i, name) in self.names.iter().enumerate() {
            let name = format!("{name}:");
            say!("  {name:<10} {:<width$}   residual {:>14}", self.human[i], Unit::Torque.residual(self.residuals[i]));
        }
        if let Some(n) = &self.note {
            say!("note: {n}");
        }
    }
}

impl EquationsArgs {
    pub fn run(&self) -> Result<i32> {
        let m = self.model.load()?;
        let eqs = DesignEquations::derive(m.design.linkage());
        let (solved_design, note) = poise_core::balanced::as_given(&m.design, &m.unknowns);
        let out = EquationsOutput {
            parameters: named(m.design.named_values()),
            verification: poise_core::Verification::of(&m.design),
            solved_design,
            note,
            equations: (0..eqs.len()).map(|i| eqs.format_machine(i)).collect(),
            names: eqs.equations().iter().map(|e| e.name()).collect(),
            residuals: eqs.residuals(m.design.values()),
            links: m.design.linkage().links(),
            springs: m.design.linkage().springs().iter().map(|s| format!("{}-{}", s.from, s.to)).collect(),
            source: m.source,
            human: (0..eqs.len()).map(|i| eqs.format_human(i)).collect(),
        };
        print_report(&out, self.json)?;
        Ok(0)
    }
}

#[derive(Debug, Args)]
pub struct EnergyArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[arg(long)]
    json: bool,
}

/// What `poise energy` reports.
#[derive(Debug, Serialize)]
pub struct EnergyOutput {
    energy_spread: f64,
    energy_scale: f64,
    max_joint_torque: f64,
    joint_torques: Vec<f64>,
    poses: usize,
    balanced: bool,
    max_residual: f64,
    /// Every parameter of the design checked (SI).
    parameters: BTreeMap<String, f64>,
    verification: poise_core::Verification,
    /// Whether the values checked are the ones the project's unknowns solve to.
    solved_design: bool,
    /// What differs from the solved design, when it does.
    note: Option<String>,
    /// Where the project realises springs as steel springs behind wires and pulleys: the same
    /// design by the energy check with the coil law over its workspace (the check above is of
    /// the ideal springs).
    steel_springs: Option<poise_core::coil::fit::RealisedCheck>,
    #[serde(skip)]
    source: String,
}

impl Report for EnergyOutput {
    const WHAT: &'static str = "energy";
    fn text(&self) {
        say!("Energy check of {} over {} random poses", self.source, self.poses);
        say!(
            "  energy spread     {} (scale {})",
            Unit::Energy.residual(self.energy_spread),
            Unit::Energy.show(self.energy_scale)
        );
        say!("  max joint torque  {}", Unit::Torque.residual(self.max_joint_torque));
        for (i, t) in self.joint_torques.iter().enumerate() {
            say!("    joint J{}        {}", i + 1, Unit::Torque.residual(*t));
        }
        say!("  max residual      {}", Unit::Torque.residual(self.max_residual));
        say!("  {}", self.verification.words());
        if let Some(n) = &self.note {
            say!("  note: {n}");
        }
        if let Some(c) = &self.steel_springs {
            let springs: Vec<String> = c.out_of_range_poses.iter().map(|(j, _)| j.to_string()).collect();
            let t = c.joint_torque_nm.iter().copied().fold(0.0, f64::max);
            say!(
                "  with {} {} realised as {} behind wires and pulleys (the coil law, over the workspace): energy spread \
                 {} of {}, residual torque up to {}: {}",
                if springs.len() == 1 { "spring" } else { "springs" },
                springs.join(", "),
                if springs.len() == 1 { "a steel spring" } else { "steel springs" },
                Unit::Energy.residual(c.energy_spread_j),
                Unit::Energy.show(c.energy_scale_j),
                Unit::Torque.residual(t),
                if c.balanced { "balanced" } else { "not balanced" }
            );
            for (j, n) in c.out_of_range_poses.iter().filter(|(_, n)| *n > 0) {
                say!("    spring {j} leaves its zero-free-length range at {n} poses");
            }
        }
    }
}

impl EnergyArgs {
    pub fn run(&self) -> Result<i32> {
        let (m, project) = self.model.load_with_project()?;
        let e = m.design.energy_check();
        let eqs = DesignEquations::derive(m.design.linkage());
        let (max_residual, _, _) = residual_check(&eqs, m.design.values(), SolveOptions::default().residual_rel_tol);
        let (solved_design, note) = poise_core::balanced::as_given(&m.design, &m.unknowns);
        let steel_springs = if project.spring_coils.is_empty() {
            None
        } else {
            let poses = project.workspace.clone().unwrap_or_default().poses(m.design.linkage().links() - 1);
            Some(poise_core::coil::fit::realised_check(&m.design, &project.spring_coils, &poses)?)
        };
        let out = EnergyOutput {
            steel_springs,
            parameters: named(m.design.named_values()),
            verification: poise_core::Verification::of(&m.design),
            solved_design,
            note,
            energy_spread: e.energy_spread,
            energy_scale: e.energy_scale,
            max_joint_torque: e.max_joint_torque,
            joint_torques: e.joint_torques,
            poses: e.poses,
            balanced: e.balanced,
            max_residual,
            source: m.source,
        };
        print_report(&out, self.json)?;
        Ok(0)
    }
}

#[derive(Debug, Args)]
pub struct ExamplesArgs {
    #[arg(long)]
    json: bool,
}

/// One bundled example.
#[derive(Debug, Serialize)]
pub struct ExampleEntry {
    name: String,
    title: String,
}

/// What `poise examples` reports.
#[derive(Debug, Serialize)]
pub struct ExamplesOutput {
    examples: Vec<ExampleEntry>,
}

impl Report for ExamplesOutput {
    const WHAT: &'static str = "examples";
    fn text(&self) {
        for e in &self.examples {
            say!("{:<20} {}", e.name, e.title);
        }
    }
}

impl ExamplesArgs {
    pub fn run(&self) -> Result<i32> {
        let examples = examples::example_names()
            .into_iter()
            .map(|n| Ok(ExampleEntry { name: n.to_string(), title: examples::example(n)?.name }))
            .collect::<Result<_>>()?;
        print_report(&ExamplesOutput { examples }, self.json)?;
        Ok(0)
    }
}

#[derive(Debug, Args)]
pub struct RelationsArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The unknowns to eliminate, e.g. `ax1,bx1,by1,bx2,by2,k1`; every other parameter stays a
    /// symbol unless given a number with --set.
    #[arg(long, value_delimiter = ',', required = true)]
    unknowns: Vec<String>,
    #[arg(long)]
    json: bool,
}

/// What `poise relations` reports: the core's relations, and where the model came from.
#[derive(Debug, Serialize)]
pub struct RelationsOutput {
    #[serde(flatten)]
    relations: poise_core::linkage::relations::Relations,
    #[serde(skip)]
    source: String,
}

impl Report for RelationsOutput {
    const WHAT: &'static str = "relations";
    fn text(&self) {
        use poise_core::linkage::relations::RelationStatus;
        let r = &self.relations;
        let status = match r.status {
            RelationStatus::ClosedForm => "closed form for every unknown",
            RelationStatus::Partial => "closed form for some unknowns; the rest is not linear (numeric answers only)",
            RelationStatus::None => "no closed form by elimination (numeric answers only)",
        };
        say!("Relations of {}: {status}", self.source);
        for b in &r.blocks {
            say!(
                "  {} from {}{}",
                b.unknowns.join(", "),
                b.equations.join(", "),
                if b.linear { "" } else { " (not linear)" }
            );
        }
        say!();
        for rel in &r.relations {
            say!("  {}", rel.text);
        }
        if !r.conditions.is_empty() {
            say!();
            say!("where {}", r.conditions.join(", "));
        }
        if !r.remaining_text.is_empty() {
            say!();
            say!("conditions on the other parameters:");
            for c in &r.remaining_text {
                say!("  {c}");
            }
        }
        if !r.free.is_empty() {
            say!("free (no equation holds them): {}", r.free.join(", "));
        }
    }
}

impl RelationsArgs {
    pub fn run(&self) -> Result<i32> {
        let m = self.model.load()?;
        let linkage = m.design.linkage();
        let unknowns: Vec<Param> =
            self.unknowns.iter().map(|n| linkage.parse_param(n).context("--unknowns")).collect::<Result<_>>()?;
        let set: Vec<(Param, f64)> = parse_assignments(&self.model.set, "--set")?
            .into_iter()
            .map(|(n, v)| Ok((linkage.parse_param(&n).context("--set")?, v)))
            .collect::<Result<_>>()?;
        let eqs = DesignEquations::derive(linkage);
        let relations = poise_core::linkage::relations::relations(&eqs, &unknowns, &set)?;
        print_report(&RelationsOutput { relations, source: m.source }, self.json)?;
        Ok(0)
    }
}

#[derive(Debug, Args)]
pub struct GrowArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The spring to replace: from the fixed world to the last link's distal joint.
    #[arg(long)]
    spring: usize,
    /// Spring J's share of the stiffness (the new spring takes the rest).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    split: f64,
    /// Write the grown design as a project file.
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    #[arg(long)]
    json: bool,
}

/// What `poise grow` reports: the new design and its verification.
#[derive(Debug, Serialize)]
pub struct GrowOutput {
    links: usize,
    springs: Vec<String>,
    #[serde(flatten)]
    design: super::common::DesignOut,
    #[serde(skip_serializing_if = "Option::is_none")]
    written: Option<String>,
}

impl Report for GrowOutput {
    const WHAT: &'static str = "grow";
    fn text(&self) {
        let c = &self.design.verification;
        say!("Grown to {} links, springs {}", self.links, self.springs.join(", "));
        for (p, v) in &self.design.parameters {
            let shown = p.parse::<poise_core::Param>().map_or_else(|_| fmt_num(*v), |q| Unit::of_param(q).show(*v));
            say!("  {p:<6} = {:>14}", shown);
        }
        say!(
            "  max residual {}; energy spread {} of {}; max joint torque {}: {}",
            Unit::Torque.residual(c.max_residual),
            Unit::Energy.residual(c.energy_spread),
            Unit::Energy.show(c.energy_scale),
            Unit::Torque.residual(c.max_joint_torque),
            c.words()
        );
        if let Some(w) = &self.written {
            say!("wrote {w}");
        }
    }
}

impl GrowArgs {
    pub fn run(&self) -> Result<i32> {
        // --set may name the new link's L, m, sx, sy (link n + 1, not in the model yet).
        let assignments = parse_assignments(&self.model.set, "--set")?;
        let links = self.model.load_unset()?.design.linkage().links();
        let u = links + 1;
        let is_new = |name: &str| matches!(name.parse::<Param>(), Ok(Param::L(i) | Param::M(i) | Param::Sx(i) | Param::Sy(i)) if i == u);
        let (new, old): (Vec<_>, Vec<_>) = assignments.into_iter().partition(|(n, _)| is_new(n));
        // Grown from the balanced design: the project's unknowns solved and verified first.
        let (b, source) = self.model.load_balanced_set(&old)?;
        let design = b.design();
        let last = u - 1;
        let mut link = poise_core::linkage::grow::NewLink {
            length_m: design.get(Param::L(last)),
            mass_kg: design.get(Param::M(last)),
            com_m: [design.get(Param::L(last)) / 2.0, 0.0],
        };
        for (name, v) in &new {
            poise_core::limits::check(name, *v, poise_core::limits::Kind::Length)?;
            match name.parse::<Param>() {
                Ok(Param::L(_)) => link.length_m = *v,
                Ok(Param::M(_)) => link.mass_kg = *v,
                Ok(Param::Sx(_)) => link.com_m[0] = *v,
                Ok(Param::Sy(_)) => link.com_m[1] = *v,
                _ => {}
            }
        }
        let d = poise_core::linkage::grow::grow(design, self.spring, link, self.split).map_err(|e| {
            // The spring's end is where the solve put it: set it, as the core asks, only once it
            // is no longer an unknown.
            let end = [Param::Bx(self.spring), Param::By(self.spring)];
            let solved: Vec<String> = end.iter().filter(|p| b.unknowns().contains(p)).map(|p| p.to_string()).collect();
            if solved.is_empty() {
                anyhow::Error::new(e)
            } else {
                anyhow::anyhow!(
                    "{e} — but {} {} of {source}, which the solve puts there: take {} out of the \
                     project's unknowns to set {} (and check with `poise solve` that the rest still balances)",
                    solved.join(" and "),
                    if solved.len() == 1 { "is an unknown" } else { "are unknowns" },
                    if solved.len() == 1 { "it" } else { "them" },
                    if solved.len() == 1 { "it" } else { "them" },
                )
            }
        })?;
        let mut grown = super::common::DesignOut::given(&d);
        grown.solved = super::common::DesignOut::of(&b).solved;
        let mut out = GrowOutput {
            links: d.linkage().links(),
            springs: d.linkage().springs().iter().map(|s| format!("{}-{}", s.from, s.to)).collect(),
            design: grown,
            written: None,
        };
        check_report(&out)?;
        let v = &out.design.verification;
        let failed = (!v.is_success()).then(|| format!("the grown design is {}", v.words()));
        out.written = write_out(self.out.as_deref(), failed.as_deref(), |path| {
            let name = format!("{source} grown from spring {}", self.spring);
            Ok(poise_core::Project::from_design(&name, &d, &[]).save(path)?)
        })?;
        print_report(&out, self.json)?;
        Ok(if out.design.verification.is_success() { 0 } else { 1 })
    }
}

#[derive(Debug, Args)]
pub struct LocusArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The point: A1, B2 (a spring's attachments) or S3 (a centre of mass).
    #[arg(long)]
    point: String,
    /// The parameters re-solved at each position, e.g. `k1,bx1,by1`.
    #[arg(long, value_delimiter = ',', required = true)]
    follow: Vec<String>,
    /// How far from its position the point is followed (m).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    radius: f64,
    /// The step along a curve (m); a hundredth of the radius unless given.
    #[arg(long, allow_negative_numbers = true)]
    step: Option<f64>,
    #[arg(long)]
    json: bool,
}

/// What `poise locus` reports: the core's locus.
#[derive(Debug, Serialize)]
pub struct LocusOutput {
    #[serde(flatten)]
    locus: poise_core::linkage::locus::Locus,
    /// The design the locus starts from: the balanced design where the project's unknowns
    /// solve, else the design as given.
    #[serde(flatten)]
    design: super::common::DesignOut,
}

impl Report for LocusOutput {
    const WHAT: &'static str = "locus";
    fn text(&self) {
        let l = &self.locus;
        say!(
            "Locus of {} ({}, {}): {:?}, dimension {}, {} positions",
            l.point,
            l.params[0],
            l.params[1],
            l.kind,
            l.dimension,
            l.points.len()
        );
        if let (Some(a), Some(b)) = (l.points.first(), l.points.last()) {
            say!("  from ({:.4}, {:.4}) m to ({:.4}, {:.4}) m", a[0], a[1], b[0], b[1]);
        }
        for n in &l.notes {
            say!("  {n}");
        }
    }
}

impl LocusArgs {
    pub fn run(&self) -> Result<i32> {
        let m = self.model.load()?;
        let point: poise_core::linkage::locus::LocusPoint = self.point.parse().context("--point")?;
        let follow: Vec<Param> =
            self.follow.iter().map(|n| m.design.linkage().parse_param(n).context("--follow")).collect::<Result<_>>()?;
        let step = self.step.unwrap_or(self.radius / 100.0);
        // From the balanced design where the project's unknowns solve; else from the design as
        // given, which the locus projects onto the set itself.
        let (start, design, note) = match self.model.load_balanced() {
            Ok((b, _)) => (b.design().clone(), super::common::DesignOut::of(&b), None),
            Err(e) => (
                m.design.clone(),
                super::common::DesignOut::given(&m.design),
                Some(format!("started from the design as given ({e:#})")),
            ),
        };
        let mut locus = poise_core::linkage::locus::locus_with_step(&start, point, &follow, self.radius, step)?;
        locus.notes.extend(note);
        print_report(&LocusOutput { locus, design }, self.json)?;
        Ok(0)
    }
}
