//! `poise spring`: steel extension springs made zero-free-length by a wire and pulley (issue 25).
//! `size` lists candidate springs for a rate over an |AB| range.

use anyhow::{Result, bail};
use clap::{Args, Subcommand};
use poise_core::coil::{Candidate, MIN_ACTIVE_COILS, Rank, SizeRequest, Wire, size};
use serde::Serialize;

use super::common::{Report, print_report};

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

impl SpringArgs {
    pub fn run(&self) -> Result<i32> {
        match &self.command {
            SpringCommand::Size(a) => a.run(),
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
            rank: match self.rank.as_str() {
                "mass" => Rank::Mass,
                "length" => Rank::Length,
                other => bail!("--rank {other}: mass or length"),
            },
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
