//! A whole band characterisation from a record: the branch chosen, the fit, softening,
//! relaxation and the ZFLS view, with the points a fit may use.

use serde::{Deserialize, Serialize};

use crate::bands::cycles::Prony;
use crate::bands::cycles::Softening;
use crate::bands::cycles::fit_prony;
use crate::bands::cycles::force_hold;
use crate::bands::cycles::softening;
use crate::bands::hyperelastic::HyperelasticFit;
use crate::bands::hyperelastic::MAX_STRETCH;
use crate::bands::hyperelastic::Model;
use crate::bands::hyperelastic::fit_hyperelastic;
use crate::bands::record::BandGeometry;
use crate::bands::record::Segment;
use crate::bands::record::SegmentKind;
use crate::bands::record::TensileRecord;
use crate::bands::record::segment;
use crate::bands::zfls::ZflsView;
use crate::bands::zfls::zfls_view;
use crate::error::{CoreError, Result};

/// Which branch to fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CycleChoice {
    /// The loading branch of cycle n (1-based).
    Cycle(usize),
    /// The last loading branch (the steady state after softening).
    Steady,
}

/// Options of [`characterise`].
#[derive(Debug, Clone, PartialEq)]
pub struct BandFitOptions {
    pub model: Model,
    pub cycle: CycleChoice,
    pub min_stretch: f64,
    pub tol: f64,
}

impl Default for BandFitOptions {
    fn default() -> Self {
        BandFitOptions { model: Model::Ogden3, cycle: CycleChoice::Steady, min_stretch: 1.1, tol: 0.05 }
    }
}

/// Everything `poise fit-band` reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandCharacterisation {
    pub geometry: BandGeometry,
    pub segments: Vec<Segment>,
    pub cycles: usize,
    pub fit: HyperelasticFit,
    pub softening: Option<Softening>,
    pub zfls: Option<ZflsView>,
    pub relaxation: Vec<Prony>,
    /// Where the fit leaves a parameter undetermined: the model with fewer parameters that fits
    /// this record best by Akaike's criterion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub suggestion: Option<ModelSuggestion>,
}

/// A simpler model for a record that does not determine every parameter of the one fitted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelSuggestion {
    pub model: Model,
    pub parameters: usize,
    pub aic: f64,
    /// The fitted model's AIC, for comparison.
    pub fitted_aic: f64,
    pub rms_rel_error: f64,
    /// Its AIC is at most 2 above the fitted model's: it fits this record as well, with fewer
    /// parameters (Burnham & Anderson's rule of thumb for "substantial support").
    pub fits_as_well: bool,
    /// The rule, in words.
    pub rule: String,
}

/// Among the models with fewer parameters than `fit`'s, the one with the lowest AIC on the same
/// points, when some parameter of `fit` is undetermined and that model's every parameter is
/// determined; `None` otherwise.
fn suggest_simpler(
    fit: &HyperelasticFit,
    lambda: &[f64],
    force: &[f64],
    geometry: &BandGeometry,
) -> Option<ModelSuggestion> {
    if fit.undetermined().is_empty() {
        return None;
    }
    let np = fit.parameters.len();
    let best = Model::ALL
        .iter()
        .filter(|m| m.param_names().len() < np)
        .filter_map(|m| fit_hyperelastic(*m, lambda, force, geometry).ok())
        .filter(|f| f.undetermined().is_empty() && f.stable)
        .min_by(|a, b| a.aic().total_cmp(&b.aic()))?;
    Some(ModelSuggestion {
        model: best.model,
        parameters: best.parameters.len(),
        aic: best.aic(),
        fitted_aic: fit.aic(),
        rms_rel_error: best.rms_rel_error,
        fits_as_well: best.aic() <= fit.aic() + 2.0,
        rule: "of the models with fewer parameters, each determined by the record and stable, the lowest Akaike \
               criterion n·ln(RMS²) + 2p on the same points; it fits as well when that is at most 2 above the fitted model's"
            .into(),
    })
}

/// The points of a branch that a relative-error fit can use: stretch ≥ `min_stretch` and at most
/// [`MAX_STRETCH`], force above a millionth of the branch's largest. Too few is an error that says
/// which filter removed the points.
fn branch_points(
    rec: &TensileRecord,
    lambda: &[f64],
    seg: Segment,
    min_stretch: f64,
    length0_m: f64,
) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let range = seg.start..seg.end;
    let fmax = rec.force_n[range.clone()].iter().copied().filter(|f| f.is_finite()).fold(0.0, f64::max);
    let floor = 1e-6 * fmax;
    let (mut fl, mut ff, mut len) = (Vec::new(), Vec::new(), Vec::new());
    let (mut low, mut high, mut weak) = (0usize, 0usize, 0usize);
    for i in range {
        let (l, f) = (lambda[i], rec.force_n[i]);
        // NaN falls to the first rule (the records hold finite numbers; this is the safe side).
        if l.is_nan() || l < min_stretch {
            low += 1;
        } else if l > MAX_STRETCH {
            high += 1;
        } else if f.is_nan() || f <= floor {
            weak += 1;
        } else {
            fl.push(l);
            ff.push(f);
            len.push(rec.length_m[i]);
        }
    }
    if fl.len() < 3 {
        return Err(CoreError::Fit(format!(
            "only {} of the {} points of loading branch {} can be fitted: {low} below the minimum stretch {min_stretch} \
             (the branch reaches λ = {:.4} with L0 = {} m), {high} beyond λ = {MAX_STRETCH}, \
             {weak} with a force at or below {} (zero or negative)",
            fl.len(),
            seg.end - seg.start,
            seg.cycle,
            lambda[seg.start..seg.end].iter().copied().filter(|l| l.is_finite()).fold(f64::NEG_INFINITY, f64::max),
            length0_m,
            crate::units::prefixed(floor, "N", 3),
        )));
    }
    Ok((fl, ff, len))
}

/// Segments the record, fits the chosen loading branch, and characterises softening,
/// relaxation and the zero-free-length range.
pub fn characterise(
    rec: &TensileRecord,
    geometry: &BandGeometry,
    opts: &BandFitOptions,
) -> Result<BandCharacterisation> {
    geometry.validate()?;
    let segs = segment(rec);
    let lambda = rec.stretch(geometry.length0_m);
    let loads: Vec<&Segment> = segs.iter().filter(|s| s.kind == SegmentKind::Loading).collect();
    if loads.is_empty() {
        return Err(CoreError::Fit("no loading branch found in the record (the extension never rises)".into()));
    }
    let seg = match opts.cycle {
        CycleChoice::Steady => *loads[loads.len() - 1],
        CycleChoice::Cycle(n) => **loads.get(n.wrapping_sub(1)).ok_or_else(|| {
            CoreError::Fit(format!(
                "cycle {n} does not exist (the record has {})",
                crate::units::count(loads.len(), "cycle", "cycles")
            ))
        })?,
    };
    let (fl, ff, len) = branch_points(rec, &lambda, seg, opts.min_stretch, geometry.length0_m)?;
    let fit = fit_hyperelastic(opts.model, &fl, &ff, geometry)?;
    let suggestion = suggest_simpler(&fit, &fl, &ff, geometry);
    let mut relaxation: Vec<Prony> = segs
        .iter()
        .filter(|s| s.kind == SegmentKind::Hold && s.end - s.start >= 10)
        .filter_map(|s| fit_prony(&rec.time_s[s.start..s.end], &rec.force_n[s.start..s.end], "force"))
        .collect();
    // Creep: a part of a loading segment where the force is held (within 1 %) for 10 s or more
    // while the band keeps lengthening; a Prony series in length is a Kelvin chain.
    for s in segs.iter().filter(|s| s.kind == SegmentKind::Loading) {
        if let Some((a, b)) = force_hold(&rec.time_s[s.start..s.end], &rec.force_n[s.start..s.end])
            && let Some(p) =
                fit_prony(&rec.time_s[s.start + a..s.start + b], &rec.length_m[s.start + a..s.start + b], "length")
        {
            relaxation.push(p);
        }
    }
    Ok(BandCharacterisation {
        geometry: *geometry,
        cycles: loads.len(),
        softening: softening(&lambda, &rec.force_n, &segs),
        zfls: zfls_view(&len, &ff, opts.tol),
        relaxation,
        fit,
        segments: segs,
        suggestion,
    })
}
