//! `poise fit-band`: a rubber band characterised from a tensile-test export.

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use poise_core::bands::characterise::{BandFitOptions, CycleChoice, characterise};
use poise_core::bands::cycles::Prony;
use poise_core::bands::hyperelastic::Model;
use poise_core::bands::record::{BandGeometry, ColumnChoice, TensileRecord};
use poise_core::limits;
use poise_core::units::Unit;
use serde::Serialize;

use super::common::{Names, Report, TableArgs, print_report, say_units_assumed, units_hint};

/// The hyperelastic models by the core's names.
const MODELS: Names<Model> = Names::new(&Model::ALL, |m| m.name(), Model::parse);

/// `--cycle`: a cycle number from 1, or `steady` (the last loading branch).
fn parse_cycle(s: &str) -> Result<CycleChoice, String> {
    match s {
        "steady" => Ok(CycleChoice::Steady),
        n => n
            .parse()
            .ok()
            .filter(|c: &usize| *c >= 1)
            .map(CycleChoice::Cycle)
            .ok_or_else(|| "a cycle number from 1, or `steady`".to_string()),
    }
}

#[derive(Debug, Args)]
pub struct FitBandArgs {
    /// The tensile-test export (CSV as the tester wrote it).
    data: PathBuf,
    /// Unloaded band length L0 (m).
    #[arg(long, allow_negative_numbers = true)]
    length0: f64,
    /// Cross-section A0 of one strand (m²).
    #[arg(long, allow_negative_numbers = true)]
    area: f64,
    /// Strands (a looped band is 2).
    #[arg(long, default_value_t = 1)]
    strands: u32,
    /// The hyperelastic model.
    #[arg(long, default_value = "ogden3", value_parser = MODELS)]
    model: Model,
    /// Columns time,extension,force by name or 0-based index (default: recognised by unit and name).
    #[arg(long)]
    columns: Option<String>,
    /// The loading branch to fit: a cycle number or `steady` (the last).
    #[arg(long, default_value = "steady", value_parser = parse_cycle)]
    cycle: CycleChoice,
    /// Fit only points with at least this stretch.
    #[arg(long, default_value_t = 1.1, allow_negative_numbers = true)]
    min_stretch: f64,
    /// Relative tolerance of the zero-free-length range.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    tol: f64,
    #[command(flatten)]
    table: TableArgs,
    #[arg(long)]
    json: bool,
}

/// Softening from cycle to cycle, as `fit-band` writes it.
#[derive(Debug, Serialize)]
pub struct SofteningOut {
    steady_state_factor: f64,
    cycles_to_steady: usize,
    #[serde(rename = "A")]
    a: f64,
    n_c: f64,
    #[serde(rename = "F_inf")]
    f_inf: f64,
    reference_stretch: f64,
    force_per_cycle: Vec<f64>,
    curve_ratio_per_cycle: Vec<f64>,
    /// Unknown (null) when the curves cannot give it.
    #[serde(rename = "curve_A")]
    curve_a: Option<f64>,
    curve_n_c: Option<f64>,
}

/// The zero-free-length view, as `fit-band` writes it.
#[derive(Debug, Serialize)]
pub struct ZflsOut {
    k: f64,
    free_length: f64,
    range: [f64; 2],
    zfls_k: f64,
    tol: f64,
}

/// What `poise fit-band` reports.
#[derive(Debug, Serialize)]
pub struct FitBandOutput {
    model: &'static str,
    parameters: BTreeMap<String, f64>,
    /// Null for a parameter the data cannot identify.
    std_errors: BTreeMap<String, Option<f64>>,
    /// Whether the record determines each parameter (its standard error no larger than its
    /// value).
    determined: BTreeMap<String, bool>,
    /// The parameters "not determined by this record", each with those it is correlated with
    /// (|r| ≥ 0.9).
    not_determined: Vec<poise_core::bands::hyperelastic::Undetermined>,
    /// The fit's Akaike criterion n·ln(RMS²) + 2p.
    aic: f64,
    /// Where a parameter is not determined: the simpler model that fits as well, and the rule.
    suggestion: Option<poise_core::bands::characterise::ModelSuggestion>,
    rms_rel_error: f64,
    max_rel_error: f64,
    stable: bool,
    stretch_range: [f64; 2],
    points: usize,
    cycles: usize,
    softening: Option<SofteningOut>,
    zfls: Option<ZflsOut>,
    /// Null when the record has no hold.
    relaxation: Option<Vec<Prony>>,
    /// The first lines of the table left out (no row, or a row without a time, an extension
    /// and a force), by line.
    rows_skipped: Vec<usize>,
    rows_skipped_count: usize,
    /// Why each of `rows_skipped` was left out.
    left_out: Vec<poise_core::io::import::LeftOut>,
    rows: usize,
    /// The units taken where the header gives none, and why.
    units_assumed: Vec<poise_core::io::import::UnitAssumed>,
    #[serde(skip)]
    source: String,
    /// Parameter names, values and standard errors in the model's order.
    #[serde(skip)]
    in_order: Vec<(String, f64, f64)>,
}

/// A number that may be unknown (NaN) as JSON's null.
fn known(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl Report for FitBandOutput {
    const WHAT: &'static str = "fit-band";
    fn text(&self) {
        say!("Poise fit-band — {} ({} rows, {} left out)", self.source, self.rows, self.rows_skipped_count);
        if let Some(first) = self.left_out.first() {
            say!("  first left out: line {}: {}", first.line, first.reason);
        }
        say_units_assumed(&self.units_assumed);
        say!(
            "{} on {} points, stretch {}: RMS relative error {}, max {}{}",
            self.model,
            self.points,
            Unit::Ratio.range(self.stretch_range[0], self.stretch_range[1]),
            Unit::Percent.residual(self.rms_rel_error),
            Unit::Percent.residual(self.max_rel_error),
            if self.stable { "" } else { "  WARNING: not stable (dP/dλ ≤ 0) over the fitted range" }
        );
        for (n, v, se) in &self.in_order {
            let flag =
                if self.determined.get(n).copied().unwrap_or(true) { "" } else { "  not determined by this record" };
            let show = poise_core::bands::hyperelastic::Model::show_estimate;
            say!("  {n:<7} = {:>22}{flag}", show(n, *v, *se));
        }
        for u in &self.not_determined {
            if !u.correlated_with.is_empty() {
                say!("  {} trades off against {}", u.parameter, u.correlated_with.join(", "));
            }
        }
        if let Some(s) = &self.suggestion {
            say!(
                "{}: {} ({} parameters, RMS {}, AIC {:.1} against {:.1}) — {}",
                if s.fits_as_well { "suggestion, it fits as well" } else { "no simpler model fits as well; the best" },
                s.model.name(),
                s.parameters,
                Unit::Percent.residual(s.rms_rel_error),
                s.aic,
                s.fitted_aic,
                s.rule
            );
        }
        say!("cycles: {}", self.cycles);
        if let Some(s) = &self.softening {
            say!(
                "softening: F_n = {} (1 + {:.4} e^(-(n-1)/{:.3})); steady-state factor {:.4}, within 1 % from cycle {}",
                Unit::Force.show(s.f_inf),
                s.a,
                s.n_c,
                s.steady_state_factor,
                s.cycles_to_steady
            );
        }
        if let Some(z) = &self.zfls {
            say!(
                "zero-free-length view: best line k = {}, free length {}; F = {} · L within {} for L = {}",
                Unit::Stiffness.show(z.k),
                Unit::Length.show(z.free_length),
                Unit::Stiffness.show(z.zfls_k),
                Unit::Percent.show(z.tol),
                Unit::Length.range(z.range[0], z.range[1])
            );
        }
        let list = |v: &[f64]| v.iter().map(|x| poise_core::units::plain(*x, 4)).collect::<Vec<_>>().join(", ");
        for p in self.relaxation.iter().flatten() {
            // Stress relaxation holds a force, creep a length: y∞ and the amplitudes are in it.
            let unit = if p.quantity == "force" { Unit::Force } else { Unit::Length };
            let amplitudes: Vec<String> = p.amplitudes.iter().map(|a| unit.number(*a)).collect();
            say!(
                "{} hold at t = {} for {}: y∞ = {}, τ = [{}] s, amplitudes [{}] {}",
                p.quantity,
                Unit::Time.show(p.start_time_s),
                Unit::Time.show(p.duration_s),
                unit.show(p.y_inf),
                list(&p.time_constants_s),
                amplitudes.join(", "),
                unit.symbol()
            );
        }
    }
}

impl FitBandArgs {
    pub fn run(&self) -> Result<i32> {
        let positive = |name: &str, v: f64| -> Result<()> {
            if !(v.is_finite() && v > 0.0) {
                bail!("{name} must be a positive finite number, got {}", limits::show(v));
            }
            Ok(())
        };
        positive("--length0", self.length0)?;
        positive("--area", self.area)?;
        positive("--min-stretch", self.min_stretch)?;
        if !(self.tol.is_finite() && self.tol > 0.0 && self.tol < 1.0) {
            bail!("--tol must be between 0 and 1, got {}", self.tol);
        }
        let choice = match &self.columns {
            Some(c) => super::parse::column_choice(c).map_err(anyhow::Error::msg)?,
            None => ColumnChoice::default(),
        };
        let table = self.table.import(&self.data)?;
        let geometry = BandGeometry { length0_m: self.length0, area_m2: self.area, strands: self.strands };
        // A band someone can hold, before the record is read against it (80 for 80 mm is
        // refused with the metres it meant).
        geometry.validate().context("--length0, --area, --strands")?;
        let read = TensileRecord::read(&table, &choice, self.length0).map_err(units_hint)?;
        let rec = &read.record;
        let options =
            BandFitOptions { model: self.model, cycle: self.cycle, min_stretch: self.min_stretch, tol: self.tol };
        let c = characterise(rec, &geometry, &options)?;
        let fit = &c.fit;
        let out = FitBandOutput {
            model: fit.model.name(),
            parameters: fit.names.iter().cloned().zip(fit.parameters.iter().copied()).collect(),
            std_errors: fit.names.iter().cloned().zip(fit.std_errors.iter().map(|v| known(*v))).collect(),
            determined: fit.names.iter().cloned().zip(fit.determined()).collect(),
            not_determined: fit.undetermined(),
            aic: fit.aic(),
            suggestion: c.suggestion.clone(),
            rms_rel_error: fit.rms_rel_error,
            max_rel_error: fit.max_rel_error,
            stable: fit.stable,
            stretch_range: fit.stretch_range,
            points: fit.points,
            cycles: c.cycles,
            softening: c.softening.as_ref().map(|s| SofteningOut {
                steady_state_factor: s.steady_state_factor,
                cycles_to_steady: s.cycles_to_steady,
                a: s.a,
                n_c: s.n_c,
                f_inf: s.f_inf_n,
                reference_stretch: s.reference_stretch,
                force_per_cycle: s.force_per_cycle_n.clone(),
                curve_ratio_per_cycle: s.curve_ratio_per_cycle.clone(),
                curve_a: known(s.curve_a),
                curve_n_c: known(s.curve_n_c),
            }),
            zfls: c.zfls.as_ref().map(|z| ZflsOut {
                k: z.k,
                free_length: z.free_length,
                range: z.range,
                zfls_k: z.zfls_k,
                tol: z.tol,
            }),
            relaxation: (!c.relaxation.is_empty()).then(|| c.relaxation.clone()),
            rows_skipped: read.left_out.iter().map(|l| l.line).collect(),
            rows_skipped_count: read.left_out_count,
            left_out: read.left_out.clone(),
            rows: table.rows(),
            units_assumed: read.units_assumed.clone(),
            source: self.data.display().to_string(),
            in_order: fit
                .names
                .iter()
                .zip(fit.parameters.iter().zip(&fit.std_errors))
                .map(|(n, (v, se))| (n.clone(), *v, *se))
                .collect(),
        };
        print_report(&out, self.json)?;
        Ok(0)
    }
}
