//! `poise spring`: steel extension springs made zero-free-length by a wire and pulley (issue 25).
//! `size` lists candidate springs for a rate over an |AB| range; `fit` realises a spring of a
//! project (sized or from a catalogue) with its wire-and-pulley layout, the pulley's torque
//! error and the balance by the coil law.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use poise_core::coil::catalogue::{Catalogue, MAX_PARALLEL};
use poise_core::coil::fit::{Fit, RealisedCheck, Source, fit, realised_check};
use poise_core::coil::pulley::{Pulley, Wrap};
use poise_core::coil::{Candidate, MIN_ACTIVE_COILS, Rank, SizeRequest, Wire, size};
use poise_core::units::Unit;
use serde::Serialize;

use super::common::{ModelArgs, Report, print_report};

#[derive(Debug, Args)]
pub struct SpringArgs {
    #[command(subcommand)]
    command: SpringCommand,
}

#[derive(Debug, Subcommand)]
enum SpringCommand {
    /// Candidate helical extension springs for a rate over an |AB| range, lightest first: per
    /// standard wire diameter the lightest index with at least 3 active coils, every stress
    /// allowable at the longest |AB|, and a preferred initial tension small enough that the
    /// spring behind its wire is zero-free-length from the shortest.
    #[command(allow_negative_numbers = true)]
    Size(SizeArgs),
    /// Realise spring J of a project as a steel spring behind a wire and pulley: sized (or the
    /// closest of a catalogue, several in parallel where one is too weak) for its rate and the
    /// workspace's |AB| range; its layout, its zero-free-length range against the workspace, the
    /// pulley's torque error (exact geometry) and the design's balance by the coil law.
    #[command(allow_negative_numbers = true)]
    Fit(FitArgs),
}

#[derive(Debug, Args)]
pub struct FitArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// The spring to realise (1-based, as `poise equations` numbers them).
    #[arg(long)]
    spring: usize,
    /// A catalogue of stock springs (CSV with part, k, F_i, L_f, L_max or F_max, d, D or OD), or
    /// `sample` for the bundled one; without it the spring is sized over standard wires.
    #[arg(long)]
    catalogue: Option<String>,
    /// The units of the catalogue's columns its header gives none.
    #[command(flatten)]
    table: super::common::TableArgs,
    /// The pulley's radius at A (m).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pulley_radius: f64,
    /// The capstan friction coefficient of the wire on the pulley (0: a free pulley).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    friction: f64,
    /// The spring's axis from the pulley towards its anchor, in A's link (degrees; default: a
    /// quarter turn from B's mean direction, across AB, so the wire turns about 90°).
    #[arg(long, allow_negative_numbers = true)]
    axis_deg: Option<f64>,
    /// The wire: music-wire, hard-drawn or stainless-302 (sizing, and catalogue rows that name none).
    #[arg(long, default_value = "music-wire")]
    material: String,
    /// The spring index range when sizing, LO:HI.
    #[arg(long, default_value = "4:12", value_parser = super::parse::span)]
    index: [f64; 2],
    /// The largest utilisation at the longest |AB|.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    max_utilisation: f64,
    /// Among equal candidates: `mass` or `length` first.
    #[arg(long, default_value = "mass", value_parser = ["mass", "length"])]
    rank: String,
    /// The most catalogue springs in parallel (1 to 6).
    #[arg(long, default_value_t = 4)]
    max_parallel: u32,
    /// Write the project with the spring so realised (replacing its bands or subdivision, if it
    /// had any: a steel spring realises the spring whole).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the result as JSON.
    #[arg(long)]
    json: bool,
}

/// What `spring fit` writes.
#[derive(Debug, Serialize)]
struct FitOut {
    source: String,
    #[serde(flatten)]
    fit: Fit,
    /// The design with this spring (and the project's other steel springs) realised, by the
    /// energy check with the coil law over the workspace.
    balance: RealisedCheck,
    /// Where the realised project was written.
    written: Option<String>,
    /// What realised the spring before (`bands`, `subdivision`, `steel spring`), which the
    /// written project no longer has: a steel spring realises the spring whole.
    replaced: Vec<&'static str>,
    /// The catalogue's rows left out, with their reason (the first 100), and how many in all.
    left_out: Vec<poise_core::coil::catalogue::LeftOut>,
    left_out_count: usize,
}

impl Report for FitOut {
    const WHAT: &'static str = "spring fit";
    fn text(&self) {
        let f = &self.fit;
        let c = &f.realised.coil;
        say!(
            "Spring {} of {}: k{} = {:.2} N/m, |AB| {:.1}–{:.1} mm over the workspace.",
            f.spring,
            self.source,
            f.spring,
            f.k_n_per_m,
            f.ab_range_m[0] * 1e3,
            f.ab_range_m[1] * 1e3
        );
        let what = match &c.part {
            Some(p) => format!("{} × {p}", f.realised.parallel),
            None => format!(
                "sized: d = {:.2} mm, D = {:.2} mm, {:.1} active coils",
                c.wire_d_m.unwrap_or(f64::NAN) * 1e3,
                c.mean_d_m.unwrap_or(f64::NAN) * 1e3,
                c.active_coils.unwrap_or(f64::NAN)
            ),
        };
        say!(
            "  {what} ({}): rate {:.2} N/m ({:+.2} %), F_i {:.2} N, L_f {:.1} mm, F_max {:.1} N, use {:.0} %{}",
            c.material,
            f.rate_n_per_m,
            100.0 * f.rate_error,
            c.initial_tension_n,
            c.free_length_m * 1e3,
            c.max_load_n,
            100.0 * f.utilisation,
            f.mass_kg.map_or(String::new(), |m| format!(", {:.1} g", m * 1e3))
        );
        let ext = [f.pulley.path_range_m[0] - f.pulley.offset_m, f.pulley.path_range_m[1] - f.pulley.offset_m];
        say!(
            "  Zero-free-length for a wire extension s − δ of {:.1}–{:.1} mm; the workspace asks {:.1}–{:.1} mm: {}",
            f.zfl_range_m[0] * 1e3,
            f.zfl_range_m[1] * 1e3,
            ext[0] * 1e3,
            ext[1] * 1e3,
            if f.in_range { "inside" } else { "outside" }
        );
        let l = &f.layout;
        say!(
            "  Layout on link {}: pulley r = {:.1} mm at ({:.1}, {:.1}) mm, anchor at ({:.1}, {:.1}) mm, wire {:.1} mm, spring {:.1}–{:.1} mm long",
            l.link,
            f.pulley.radius_m * 1e3,
            l.pulley_centre_m[0] * 1e3,
            l.pulley_centre_m[1] * 1e3,
            l.anchor_m[0] * 1e3,
            l.anchor_m[1] * 1e3,
            l.wire_length_m * 1e3,
            l.spring_length_range_m[0] * 1e3,
            l.spring_length_range_m[1] * 1e3
        );
        let list = |v: &[f64]| v.iter().map(|e| Unit::Torque.residual(*e)).collect::<Vec<_>>().join(", ");
        say!(
            "  Pulley error over {} poses: |Δτ| ≤ [{}] (wrap {:.0}–{:.0}°; the wire is {:.2} mm {} than one \
             making the tension k·s: the offset with the least torque error)",
            f.pulley.poses,
            list(&f.pulley.torque_error_nm),
            f.pulley.wrap_range_rad[0].to_degrees(),
            f.pulley.wrap_range_rad[1].to_degrees(),
            f.pulley.offset_m.abs() * 1e3,
            if f.pulley.offset_m >= 0.0 { "shorter" } else { "longer" }
        );
        if f.realised.pulley.friction > 0.0 {
            say!(
                "  With the pulley's friction μ = {}: |Δτ| ≤ [{}], moving either way",
                f.realised.pulley.friction,
                list(&f.pulley.torque_error_with_friction_nm)
            );
        }
        if f.pulley.slack_poses > 0 || f.pulley.overloaded_poses > 0 {
            say!(
                "  The spring is closed (its wire slack) at {} poses and past its largest load at {} poses",
                f.pulley.slack_poses,
                f.pulley.overloaded_poses
            );
        }
        if self.left_out_count > 0 {
            let first: Vec<String> =
                self.left_out.iter().take(3).map(|l| format!("line {}: {}", l.line, l.reason)).collect();
            say!(
                "  The catalogue left out {} rows ({}{})",
                self.left_out_count,
                first.join("; "),
                if self.left_out_count > 3 { "; …" } else { "" }
            );
        }
        let b = &self.balance;
        let t: Vec<String> = b.joint_torque_nm.iter().map(|e| Unit::Torque.residual(*e)).collect();
        say!(
            "  Realised design: energy spread {} of {} ({}), residual torque ≤ [{}]",
            Unit::Energy.residual(b.energy_spread_j),
            Unit::Energy.show(b.energy_scale_j),
            if b.balanced { "balanced" } else { "not balanced" },
            t.join(", ")
        );
        if let Some(w) = &self.written {
            let replaced = if self.replaced.is_empty() {
                String::new()
            } else {
                format!(" (the spring's {} replaced by the steel spring)", self.replaced.join(" and "))
            };
            say!("Wrote {w}{replaced}.");
        }
    }
}

impl FitArgs {
    fn run(&self) -> Result<i32> {
        let (b, source) = self.model.load_balanced()?;
        let project = b.project();
        let design = b.design();
        let ws = project.workspace.clone().unwrap_or_default();
        let poses = ws.poses(design.linkage().links() - 1);
        let wire = Wire::find(&self.material, &project.wires)?;
        let rank = rank_of(&self.rank)?;
        if !(1..=MAX_PARALLEL).contains(&self.max_parallel) {
            bail!("--max-parallel {}: 1 to {MAX_PARALLEL}", self.max_parallel);
        }
        let src = match self.catalogue.as_deref() {
            None => Source::Size { wire, index_range: self.index, max_utilisation: self.max_utilisation, rank },
            Some(c) => {
                let catalogue = if c == "sample" {
                    Catalogue::sample()?
                } else {
                    let t = self.table.import(std::path::Path::new(c)).with_context(|| format!("--catalogue {c}"))?;
                    Catalogue::from_table(&t, &project.wires)
                        .map_err(super::common::units_hint)
                        .with_context(|| format!("--catalogue {c}"))?
                };
                Source::Catalogue {
                    catalogue,
                    max_parallel: self.max_parallel,
                    max_utilisation: self.max_utilisation,
                    rank,
                    wire,
                    extra_wires: project.wires.clone(),
                }
            }
        };
        let pulley = match self.axis_deg {
            Some(a) if !a.is_finite() => bail!("--axis-deg must be a number"),
            Some(a) => Pulley {
                radius_m: self.pulley_radius,
                axis_rad: a.to_radians(),
                wrap: Wrap::Anticlockwise,
                friction: self.friction,
            },
            None => Pulley {
                friction: self.friction,
                ..poise_core::coil::pulley::default_pulley(design, self.spring, &poses, self.pulley_radius)?
            },
        };
        let f = fit(design, &poses, self.spring, &src, Some(pulley), self.pulley_radius)?;
        let mut coils: Vec<_> = project.spring_coils.iter().filter(|c| c.spring != self.spring).cloned().collect();
        coils.push(f.realised.clone());
        coils.sort_by_key(|c| c.spring);
        let balance = realised_check(design, &coils, &poses)?;
        let mut replaced = Vec::new();
        if project.spring_bands.iter().any(|sb| sb.spring == self.spring) {
            replaced.push("bands");
        }
        if project.subdivisions.iter().any(|d| d.spring == self.spring) {
            replaced.push("subdivision");
        }
        if project.spring_coils.iter().any(|c| c.spring == self.spring) {
            replaced.push("steel spring");
        }
        let (left_out, left_out_count) = match &src {
            Source::Catalogue { catalogue, .. } => (catalogue.left_out.clone(), catalogue.left_out_count),
            Source::Size { .. } => (Vec::new(), 0),
        };
        let mut out = FitOut { source, fit: f, balance, written: None, replaced, left_out, left_out_count };
        super::common::check_report(&out)?;
        // The coil law's balance is reported with the fit (the steel law's imbalance is the
        // realisation's, to be judged by the engineer), not a failure of the command.
        out.written = super::common::write_out(self.out.as_deref(), None, |path| {
            let mut p = project.clone();
            p.set_design(design, b.unknowns());
            p.spring_bands.retain(|sb| sb.spring != self.spring);
            p.subdivisions.retain(|d| d.spring != self.spring);
            p.spring_coils = coils;
            // Checked as a load would check it, before it is written.
            poise_core::Project::from_json_str(&p.to_json_string()).context("the realised project")?;
            Ok(p.save(path)?)
        })?;
        if out.written.is_none() {
            out.replaced.clear();
        }
        print_report(&out, self.json)?;
        Ok(0)
    }
}

#[derive(Debug, Args)]
pub struct SizeArgs {
    /// The rate the spring must have (N/m).
    #[arg(long = "k", allow_negative_numbers = true)]
    k: f64,
    /// The range of |AB| (attachment to attachment) over the workspace, LO:HI (m).
    #[arg(long, value_parser = super::parse::span)]
    length: [f64; 2],
    /// The wire: music-wire, hard-drawn or stainless-302.
    #[arg(long, default_value = "music-wire")]
    material: String,
    /// The spring index range C = D/d, LO:HI (4 to 12 is the usual; within 2 to 30).
    #[arg(long, default_value = "4:12", value_parser = super::parse::span)]
    index: [f64; 2],
    /// The largest utilisation of the allowable stresses at the longest |AB| (0.8 keeps a 25 %
    /// margin).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    max_utilisation: f64,
    /// Order: `mass` (lightest first) or `length` (shortest free length first).
    #[arg(long, default_value = "mass", value_parser = ["mass", "length"])]
    rank: String,
    /// Write the candidates as JSON.
    #[arg(long)]
    json: bool,
}

/// `--rank`: mass or length.
fn rank_of(name: &str) -> Result<Rank> {
    Ok(match name {
        "mass" => Rank::Mass,
        "length" => Rank::Length,
        other => bail!("--rank {other}: mass or length"),
    })
}

impl SpringArgs {
    pub fn run(&self) -> Result<i32> {
        match &self.command {
            SpringCommand::Size(a) => a.run(),
            SpringCommand::Fit(a) => a.run(),
        }
    }
}

/// What `spring size` writes: the request and the candidates.
#[derive(Debug, Serialize)]
struct SizeOut {
    material: String,
    material_label: String,
    k_n_per_m: f64,
    length_m: [f64; 2],
    index: [f64; 2],
    max_utilisation: f64,
    rank: Rank,
    candidates: Vec<Candidate>,
}

impl Report for SizeOut {
    const WHAT: &'static str = "spring size";
    fn text(&self) {
        say!(
            "{} candidates of {} for k = {:.1} N/m over |AB| = {:.1}–{:.1} mm (index {}–{}), {}:",
            self.candidates.len(),
            self.material_label,
            self.k_n_per_m,
            self.length_m[0] * 1e3,
            self.length_m[1] * 1e3,
            self.index[0],
            self.index[1],
            if self.rank == Rank::Length { "shortest first" } else { "lightest first" }
        );
        say!(
            "  {:>6} {:>6} {:>5} {:>6} {:>6} {:>13} {:>7} {:>7} {:>7} {:>5} {:<12} {:>7}",
            "d mm",
            "D mm",
            "C",
            "Na",
            "Fi N",
            "Fi range N",
            "Lf mm",
            "L0* mm",
            "Lmax mm",
            "use",
            "limit",
            "mass g"
        );
        for c in &self.candidates {
            let limit = serde_json::to_value(c.limit).ok().and_then(|v| v.as_str().map(str::to_string));
            say!(
                "  {:>6.2} {:>6.2} {:>5.2} {:>6.1} {:>6.2} {:>6.2}–{:<6.2} {:>7.1} {:>7.1} {:>7.1} {:>4.0}% {:<12} {:>7.1}",
                c.wire_d_m * 1e3,
                c.mean_d_m * 1e3,
                c.index,
                c.active_coils,
                c.initial_tension_n,
                c.initial_tension_range_n[0],
                c.initial_tension_range_n[1],
                c.free_length_m * 1e3,
                c.zero_force_length_m * 1e3,
                c.max_length_m * 1e3,
                100.0 * c.utilisation,
                limit.unwrap_or_default(),
                c.mass_kg * 1e3
            );
        }
        say!(
            "Behind a wire of length |AB| + L0*, each acts as k |AB| from F_i/k to its largest load (Shigley, ch. 10)."
        );
    }
}

impl SizeArgs {
    fn run(&self) -> Result<i32> {
        let wire = Wire::find(&self.material, &[])?;
        let req = SizeRequest {
            k_n_per_m: self.k,
            ab_range_m: self.length,
            wire: wire.clone(),
            index_range: self.index,
            max_utilisation: self.max_utilisation,
            rank: rank_of(&self.rank)?,
        };
        let candidates = size(&req)?;
        if candidates.is_empty() {
            bail!(
                "no standard wire of {} gives a spring of {} N/m over |AB| = {}–{} m: none has an index in {}–{} with at \
                 least {MIN_ACTIVE_COILS} active coils, every stress allowable at |AB| = {} m and a preferred initial \
                 tension of at most k·|AB|_min = {:.3} N (widen --index, shorten the range, or try another --material)",
                wire.label,
                self.k,
                self.length[0],
                self.length[1],
                self.index[0],
                self.index[1],
                self.length[1],
                self.k * self.length[0]
            );
        }
        let out = SizeOut {
            material: wire.name.clone(),
            material_label: wire.label.clone(),
            k_n_per_m: self.k,
            length_m: self.length,
            index: self.index,
            max_utilisation: req.max_utilisation,
            rank: req.rank,
            candidates,
        };
        print_report(&out, self.json)?;
        Ok(0)
    }
}
