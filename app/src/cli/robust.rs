//! `poise optimise`, `poise tolerance` and `poise payload`: designs that survive reality.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use poise_core::Param;
use poise_core::robust::{Scenario, optimise, payload, tolerance};
use serde::Serialize;

use super::common::{DesignOut, ModelArgs, Report, print_report};
use super::parse;
use poise_core::Balanced;

/// The scenario of a project, its followers the project's unknowns or `--follow`.
/// `ideal`: the analysis takes steel springs as ideal ones (said on stderr).
fn scenario(model: &ModelArgs, follow: &Option<Vec<String>>, ideal: bool) -> Result<(Balanced, Scenario, String)> {
    let (b, source) = model.load_balanced()?;
    if ideal && let Some(n) = super::common::ideal_note(&b.project().spring_coils, "this analysis") {
        warn!("poise: note: {n}");
    }
    let mut sc = Scenario::from_balanced(&b).with_context(|| format!("the scenario of {source}"))?;
    if let Some(names) = follow {
        let ps: Vec<Param> =
            names.iter().map(|n| sc.design.linkage().parse_param(n).context("--follow")).collect::<Result<_>>()?;
        sc = sc.with_followers(ps)?;
    }
    Ok((b, sc, source))
}

#[derive(Debug, Args)]
pub struct OptimiseArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The design variables, e.g. `ay1,bx1`.
    #[arg(long, value_delimiter = ',', required = true, value_parser = parse::param)]
    vary: Vec<Param>,
    /// Each variable's bounds (SI), e.g. `ay1=0.05:0.15,bx1=0.01:0.05`.
    #[arg(long, value_delimiter = ',', value_parser = parse::bounds)]
    bounds: Vec<(Param, [f64; 2])>,
    /// The objective, or a weighted sum: stretch-margin, clearance, peak-force, bands, torque,
    /// and for steel springs utilisation and steel-mass (each sized anew for the candidate), e.g.
    /// `stretch-margin=1,torque=0.2`; default: stretch-margin where the project has banded
    /// springs, else peak-force.
    #[arg(long, value_delimiter = ',', value_parser = parse::term)]
    objective: Option<Vec<optimise::Term>>,
    /// A constraint (repeatable): `stretch=LO:HI`, `clearance=METRES`, `k>0`, `k>=MIN`,
    /// `PARAM=LO:HI`, and `zfl` (every steel spring's wire extension in its zero-free-length range).
    #[arg(long, value_parser = parse::constraint)]
    constraint: Vec<optimise::Constraint>,
    /// The parameters re-solved for every candidate (default: the project's unknowns).
    #[arg(long, value_delimiter = ',')]
    follow: Option<Vec<String>>,
    /// Starts of the search (the current design, then seeded random points).
    #[arg(long, default_value_t = 8)]
    starts: usize,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Candidate evaluations per start.
    #[arg(long, default_value_t = 300)]
    evaluations: usize,
    /// Write the optimised design as a project (not when infeasible).
    #[arg(long)]
    out: Option<PathBuf>,
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
struct OptimiseOutput {
    #[serde(flatten)]
    report: optimise::OptimiseReport,
    /// The answer (the starting design when infeasible): every parameter (its verification is
    /// the report's).
    parameters: std::collections::BTreeMap<String, f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    written: Option<String>,
}

impl Report for OptimiseOutput {
    const WHAT: &'static str = "optimise";
    fn text(&self) {
        let r = &self.report;
        use poise_core::units::Unit;
        let unit = r.objective.unit;
        let fmt = |v: Option<f64>| v.map_or("undefined".to_string(), |v| unit.show(v));
        say!("Optimise {}: {:?}", r.objective.name, r.status);
        say!("  objective {} -> {}", fmt(r.objective.before), fmt(r.objective.after));
        for c in &r.constraints {
            // A value is a number in the constraint's unit, or words ("> 0").
            let shown = |v: &serde_json::Value| match v.as_f64() {
                Some(x) => c.unit.show(x),
                None => v.as_str().map_or_else(|| v.to_string(), str::to_string),
            };
            say!(
                "  {} = {} (limit {}): {}",
                c.name,
                shown(&c.value),
                shown(&c.limit),
                if c.met { "met" } else { "NOT met" }
            );
        }
        if let Some(s) = &r.infeasible {
            say!(
                "  no candidate met {}: its best margin {}",
                s.constraint,
                poise_core::limits::show_rounded(s.best_value, 4)
            );
        }
        for (p, v) in &r.changed {
            let shown =
                p.parse::<poise_core::Param>().map_or_else(|_| Unit::Plain.show(*v), |q| Unit::of_param(q).show(*v));
            say!("  {p} = {shown}");
        }
        if let Some(s) = r.after.stretch_range {
            say!("  band stretch {:.3}..{:.3}", s[0], s[1]);
        }
        say!(
            "  {} (energy spread {}), {} evaluations in {:.2} s, {} poses searched, {} checked",
            r.verification.words(),
            poise_core::units::Unit::Energy.residual(r.verification.energy_spread),
            r.evaluations,
            r.seconds,
            r.search_poses,
            r.check_poses
        );
        for n in &r.notes {
            say!("  {n}");
        }
        if let Some(w) = &self.written {
            say!("  written to {w}");
        }
    }
}

impl OptimiseArgs {
    pub fn run(&self) -> Result<i32> {
        let (b, sc, _) = scenario(&self.model, &self.follow, false)?;
        if !sc.spring_coils.is_empty() {
            warn!(
                "poise: note: the followers balance the design's ideal springs; the steel springs count by their own law \
                 in torque, peak-force, utilisation, steel-mass and zfl (a k that moves no longer matches a steel spring \
                 fitted before)"
            );
        }
        let d = &sc.design;
        let bounds = &self.bounds;
        for (i, (p, b)) in bounds.iter().enumerate() {
            poise_core::robust::check_bounds(d, *p, *b).context("--bounds")?;
            if bounds[..i].iter().any(|(q, _)| q == p) {
                bail!("--bounds: {p} is given twice");
            }
        }
        let vars = self
            .vary
            .iter()
            .map(|&p| {
                d.linkage().require_var(p).context("--vary")?;
                let b = bounds.iter().find(|(q, _)| *q == p).map(|(_, b)| *b);
                let Some(bounds) = b else { bail!("--vary {p}: give its bounds, e.g. --bounds {p}=LO:HI") };
                Ok(optimise::Variable { param: p, bounds })
            })
            .collect::<Result<Vec<_>>>()?;
        if let Some((p, _)) = bounds.iter().find(|(p, _)| !vars.iter().any(|v| v.param == *p)) {
            bail!("--bounds {p}: {p} is not varied (add it to --vary)");
        }
        let default = if sc.spring_bands.is_empty() {
            optimise::Objective::PeakForce
        } else {
            optimise::Objective::StretchMargin
        };
        let terms = self.objective.clone().unwrap_or_else(|| vec![optimise::Term { objective: default, weight: 1.0 }]);
        if let Some(t) = terms.iter().enumerate().find(|(i, t)| terms[..*i].iter().any(|u| u.objective == t.objective))
        {
            bail!("--objective: {} is given twice", t.1.objective.name());
        }
        let constraints = self.constraint.clone();
        for (i, c) in constraints.iter().enumerate() {
            c.check(d).context("--constraint")?;
            if constraints[..i].iter().any(|o| o.name() == c.name()) {
                bail!("--constraint: {} is limited twice", c.name());
            }
        }
        let opts = optimise::OptimiseOptions {
            starts: self.starts,
            seed: self.seed,
            max_evaluations: self.evaluations,
            ..Default::default()
        };
        let report = optimise::optimise(&sc, &vars, &terms, &constraints, &opts)?;
        let feasible = report.status != optimise::OptimiseStatus::Infeasible;
        let answer = b.with_design(&report.design).context("the optimised design")?;
        // A steel spring fitted to a k the optimisation moved no longer realises it: a sized one
        // is sized again for the written design (its wire, pulley and axis kept); a stock one is
        // kept, and said.
        let moved: Vec<usize> = answer
            .project()
            .spring_coils
            .iter()
            .map(|c| c.spring)
            .filter(|j| b.design().get(Param::K(*j)) != answer.design().get(Param::K(*j)))
            .collect();
        let mut coils = answer.project().spring_coils.clone();
        let poses = sc.workspace.poses(answer.design().linkage().links() - 1);
        for c in coils.iter_mut().filter(|c| moved.contains(&c.spring)) {
            let (j, k) = (c.spring, answer.design().get(Param::K(c.spring)));
            if c.coil.part.is_some() || self.out.is_none() {
                warn!(
                    "poise: note: spring {j}'s steel spring has a rate of {:.2} N/m, the optimised k{j} is {k:.2} N/m: \
                     fit it again (poise spring fit … --spring {j})",
                    c.rate_n_per_m()
                );
                continue;
            }
            match refit_sized(answer.design(), &poses, c, &sc.wires) {
                Ok(new) => {
                    let (d, dm, n) = (new.coil.wire_d_m, new.coil.mean_d_m, new.coil.active_coils);
                    warn!(
                        "poise: note: spring {j}'s steel spring sized again for k{j} = {k:.2} N/m: d {:.2} mm, D {:.2} mm, \
                         {:.1} coils",
                        d.unwrap_or(0.0) * 1e3,
                        dm.unwrap_or(0.0) * 1e3,
                        n.unwrap_or(0.0)
                    );
                    *c = new;
                }
                Err(e) => warn!("poise: note: spring {j}'s steel spring could not be sized again ({e}): fit it again"),
            }
        }
        let parameters = DesignOut::of(&answer).parameters;
        let mut out = OptimiseOutput { report, parameters, written: None };
        super::common::check_report(&out)?;
        let failed = (!feasible).then_some("no candidate meets every constraint (the best one found is reported)");
        out.written = super::common::write_out(self.out.as_deref(), failed, |path| {
            let mut project = answer.project().clone();
            project.set_design(answer.design(), &sc.followers);
            project.spring_coils = coils;
            Ok(project.save(path)?)
        })?;
        print_report(&out, self.json)?;
        Ok(if feasible { 0 } else { 1 })
    }
}

/// A sized steel spring `c` sized again for `design` over `poses`: the same wire, pulley and axis.
fn refit_sized(
    design: &poise_core::Design,
    poses: &[Vec<f64>],
    c: &poise_core::coil::fit::SpringCoil,
    wires: &[poise_core::coil::Wire],
) -> Result<poise_core::coil::fit::SpringCoil> {
    use poise_core::coil::fit::{Source, fit};
    let wire = poise_core::coil::Wire::find(&c.coil.material, wires)?;
    let source =
        Source::Size { wire, index_range: [4.0, 12.0], max_utilisation: 1.0, rank: poise_core::coil::Rank::Mass };
    Ok(fit(design, poses, c.spring, &source, Some(c.pulley), c.pulley.radius_m)?.realised)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Dist {
    Uniform,
    Normal,
}

#[derive(Debug, Args)]
pub struct ToleranceArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Tolerances: absolute (SI) or relative (%), e.g. `ax1=0.001,bx1=0.001,k1=5%,m3=10%`; a
    /// steel spring's initial tension `fi1=15%` and pulley radius `r1=0.0005` (its rate: `k1`).
    #[arg(long, required = true, value_delimiter = ',', value_parser = parse::any_tolerance)]
    tol: Vec<parse::AnyTolerance>,
    /// Uniform within ± each tolerance, or normal with σ the tolerance.
    #[arg(long, value_enum, default_value_t = Dist::Uniform)]
    dist: Dist,
    #[arg(long, default_value_t = 2000)]
    samples: usize,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The point whose vertical force error is reported: `LINK:X,Y` in the link's
    /// coordinates (m); the last link's distal end by default.
    #[arg(long, value_parser = parse::link_point, allow_negative_numbers = true)]
    point: Option<tolerance::Point>,
    /// Leave out the band materials' scatter (their fits' standard errors).
    #[arg(long)]
    no_band_scatter: bool,
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
struct ToleranceOutput {
    #[serde(flatten)]
    report: tolerance::ToleranceReport,
    /// The balanced design analysed.
    #[serde(flatten)]
    design: DesignOut,
}

impl Report for ToleranceOutput {
    const WHAT: &'static str = "tolerance";
    fn text(&self) {
        let r = &self.report;
        say!(
            "Tolerance: {} samples ({}) over {} poses; point on link {} at {}",
            r.samples,
            r.distribution.words(),
            r.poses,
            r.point.link,
            poise_core::units::point_mm(r.point.local_m[0], r.point.local_m[1])
        );
        if let Some(w) = &r.nominal_not_balanced {
            say!("  the design analysed is {w}: every figure is about a design off balance before any tolerance");
        }
        use poise_core::units::Unit;
        for j in &r.joint_torque_nm {
            let t = |v: f64| Unit::Torque.show(v);
            say!("  J{} residual torque: P50 {}  P95 {}  max {}", j.joint, t(j.p50), t(j.p95), t(j.max));
        }
        let f = &r.point_force_error_n;
        say!(
            "  vertical force error: P50 {}  P95 {}  max {} (nominal {})",
            Unit::Force.show(f.p50),
            Unit::Force.show(f.p95),
            Unit::Force.show(f.max),
            Unit::Force.error(r.nominal_point_force_error_n)
        );
        if r.point_force_excluded_poses > 0 {
            say!(
                "  ({} of {} poses left out of the force error: the arm within about 3° of straight or folded)",
                r.point_force_excluded_poses,
                r.poses
            );
        }
        for w in &r.band_extrapolation {
            say!("  warning: the band law is extrapolated: {w}");
        }
        for p in &r.inert_tolerances {
            say!(
                "  note: the {p} tolerance acts on nothing over this workspace (a banded spring's k: its force is its \
                 bands' law, whose scatter is the bands: share); the worst case leaves it out"
            );
        }
        for f in r.fans.iter().filter(|f| f.reference_moved) {
            let held: Vec<String> = f.held().iter().map(|(k, a)| format!("J{k} at {:.0}°", a.to_degrees())).collect();
            say!(
                "  note: J{}'s fan holds {}: at the reference pose the force error is undefined all along it \
                 (the arm straight or folded)",
                f.joint,
                held.join(", ")
            );
        }
        let scatter = if r.worst_case.band_scatter_left_out {
            format!(
                "; the bands' scatter is not among them: with it the Monte Carlo's max is {}",
                Unit::Force.show(f.max)
            )
        } else {
            String::new()
        };
        say!(
            "  worst case ({} corners{scatter}): {}",
            r.worst_case.corners,
            Unit::Force.show(r.worst_case.point_force_error_n)
        );
        say!("  sensitivity (share of the variance):");
        for s in &r.sensitivity {
            if s.share == 0.0 {
                say!("    {:<12}   none (moves no force)", s.param);
            } else {
                say!("    {:<12} {:6.2} %", s.param, 100.0 * s.share);
            }
        }
    }
}

impl ToleranceArgs {
    pub fn run(&self) -> Result<i32> {
        // Steel springs are taken by their own law here: no note.
        let (b, sc, _) = scenario(&self.model, &None, false)?;
        let (mut tols, mut steel) = (Vec::new(), Vec::new());
        for t in &self.tol {
            match t {
                parse::AnyTolerance::Param(t) => tols.push(*t),
                parse::AnyTolerance::Steel(t) => steel.push(*t),
            }
        }
        tolerance::check_request(&sc, &tols, &steel).context("--tol")?;
        let point = self.point;
        if let Some(p) = point {
            p.check(&sc.design).map_err(anyhow::Error::msg).context("--point")?;
        }
        let opts = tolerance::ToleranceOptions {
            samples: self.samples,
            seed: self.seed,
            distribution: match self.dist {
                Dist::Uniform => tolerance::Distribution::Uniform,
                Dist::Normal => tolerance::Distribution::Normal,
            },
            point,
            band_scatter: !self.no_band_scatter,
            steel,
            ..Default::default()
        };
        let report = tolerance::tolerance(&sc, &tols, &opts)?;
        print_report(&ToleranceOutput { report, design: DesignOut::of(&b) }, self.json)?;
        Ok(0)
    }
}

#[derive(Debug, Args)]
pub struct PayloadArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The payloads: `FROM:TO:STEP` (kg).
    #[arg(long, required = true, value_parser = parse::mass_range)]
    mass: payload::MassRange,
    /// Where the payload sits: `LINK:X,Y` (m, the link's coordinates); the hand (the last
    /// link's distal end) by default.
    #[arg(long, value_parser = parse::link_point, allow_negative_numbers = true)]
    at: Option<tolerance::Point>,
    /// What re-balances each payload: the arm support's `d`, `b`, `c` (one or two, e.g. `d,b`),
    /// or linkage parameters to re-solve (default: `d,b` for an arm support, else the project's
    /// unknowns).
    #[arg(long, value_delimiter = ',', value_parser = parse::adjuster)]
    adjust: Option<Vec<payload::Adjuster>>,
    /// Each adjustment's travel (SI), e.g. `d=0:0.08`.
    #[arg(long, value_delimiter = ',', value_parser = parse::travel, allow_negative_numbers = true)]
    travel: Vec<(payload::Adjuster, [f64; 2])>,
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Serialize)]
struct PayloadOutput {
    #[serde(flatten)]
    report: payload::PayloadReport,
    /// The balanced design re-balanced for each payload.
    #[serde(flatten)]
    design: DesignOut,
}

impl Report for PayloadOutput {
    const WHAT: &'static str = "payload";
    fn text(&self) {
        let r = &self.report;
        use poise_core::units::Unit;
        let unit = payload::adjustment_unit;
        say!(
            "Payload at link {} {}, adjusting {}",
            r.point.link,
            poise_core::units::point_mm(r.point.local_m[0], r.point.local_m[1]),
            r.adjust.join(", ")
        );
        for p in &r.points {
            let adj: Vec<String> = p.adjustment.iter().map(|(n, v)| format!("{n} = {}", unit(n).show(*v))).collect();
            let state = match (p.balanced, p.within_travel) {
                (true, true) => "balanced",
                (true, false) => "balanced, beyond its travel",
                _ => "not re-balanced",
            };
            say!(
                "  {:7.3} kg: {} ({state}){}",
                p.mass_kg,
                adj.join(", "),
                p.note.as_ref().map_or(String::new(), |n| format!(": {n}"))
            );
        }
        for (n, t) in &r.travel {
            say!(
                "  travel of {n}: {} ({})",
                unit(n).range(t[0], t[1]),
                r.travel_from.get(n).map_or("given", String::as_str)
            );
        }
        match r.covered_kg {
            Some([a, b]) => say!("  covers {}", Unit::Mass.range(a, b)),
            None => say!("  covers no payload"),
        }
    }
}

/// What re-balances each payload: the named arm parameters (`d`, `b`, `c`) or linkage
/// parameters (not both); by default `d,b` for an arm support, else the project's unknowns.
pub fn adjust_of(
    b: &poise_core::Balanced,
    arm: Option<&poise_core::arm::design::ArmDesign>,
    names: Option<&[payload::Adjuster]>,
) -> Result<payload::Adjust> {
    use payload::Adjuster;
    use poise_core::arm::design::ArmParam;
    Ok(match (names, arm) {
        (None, Some(_)) => payload::Adjust::Arm(vec![ArmParam::D, ArmParam::B]),
        (None, None) => payload::Adjust::Params(b.project().unknowns()?),
        (Some(names), _) => {
            let arm: Vec<ArmParam> =
                names.iter().filter_map(|a| if let Adjuster::Arm(p) = a { Some(*p) } else { None }).collect();
            let params: Vec<Param> =
                names.iter().filter_map(|a| if let Adjuster::Param(p) = a { Some(*p) } else { None }).collect();
            match (arm.is_empty(), params.is_empty()) {
                (false, true) => payload::Adjust::Arm(arm),
                (true, _) => {
                    for p in &params {
                        b.design().linkage().require_var(*p).context("--adjust")?;
                    }
                    payload::Adjust::Params(params)
                }
                (false, false) => bail!("--adjust: the arm support's d, b, c or linkage parameters, not both"),
            }
        }
    })
}

impl PayloadArgs {
    pub fn run(&self) -> Result<i32> {
        let (b, source) = self.model.load_balanced()?;
        if let Some(n) = super::common::ideal_note(&b.project().spring_coils, "this analysis") {
            warn!("poise: note: {n}");
        }
        let project = b.project();
        let design = b.design().clone();
        let arm =
            project.arm.as_ref().map(|a| a.design()).transpose().with_context(|| format!("the arm of {source}"))?;
        let masses = self.mass.masses().context("--mass")?;
        let at = self.at.unwrap_or_else(|| tolerance::hand(&design));
        at.check(&design).map_err(anyhow::Error::msg).context("--at")?;
        let adjust = adjust_of(&b, arm.as_ref(), self.adjust.as_deref())?;
        let mut travel = std::collections::BTreeMap::new();
        let adjusted = adjust.adjusters();
        for (a, r) in &self.travel {
            if !adjusted.contains(a) {
                let names: Vec<String> = adjusted.iter().map(|a| a.name()).collect();
                bail!("--travel: {} is not adjusted ({}); name it in --adjust", a.name(), names.join(", "));
            }
            if travel.insert(*a, *r).is_some() {
                bail!("--travel: {} is given twice", a.name());
            }
        }
        let report = payload::payload(&b, arm.as_ref(), at, &masses, &adjust, &travel, &Default::default())?;
        let covered = report.covered_kg.is_some();
        print_report(&PayloadOutput { report, design: DesignOut::of(&b) }, self.json)?;
        // Nothing in the range covered: a verdict, not an error (as optimise when infeasible).
        Ok(if covered { 0 } else { 1 })
    }
}
