//! Rubber-band springs: a tensile record, its cycles, hyperelastic fits of a branch, cycle
//! softening, stress relaxation (or creep) in hold segments, and the zero-free-length view.
//!
//! Stretch λ = L/L0; force F = n_strands · A0 · P(λ) with P the uniaxial nominal stress of an
//! incompressible hyperelastic model. Fit errors are relative, (model − data)/data.

use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result};
use crate::fit::{Residuals, least_squares};
use crate::import::{Quantity, Table};

/// The band as tested: unloaded length, cross-section and strands (a looped band is two).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BandGeometry {
    pub length0_m: f64,
    pub area_m2: f64,
    pub strands: u32,
}

impl BandGeometry {
    /// The unloaded length lies between 0.1 mm and 1 km, the cross-section between 10⁻¹² m² and
    /// 1 m², the strands between 1 and 10 000.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: &str, v: f64, range: &str| {
            CoreError::Fit(format!("{what} must be a positive finite number ({range}), got {}", crate::limits::show(v)))
        };
        if !(self.length0_m.is_finite() && (1e-4..=1e3).contains(&self.length0_m)) {
            return Err(bad("the unloaded length", self.length0_m, "0.1 mm to 1 km, in m"));
        }
        if !crate::limits::Kind::Area.holds(self.area_m2) {
            return Err(bad("the cross-section", self.area_m2, "1e-12 to 1 m²"));
        }
        if !(1..=10_000).contains(&self.strands) {
            return Err(CoreError::Fit(format!("the number of strands must be 1 to 10000, got {}", self.strands)));
        }
        Ok(())
    }
}

/// A tensile test: time, band length and force, SI.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TensileRecord {
    pub time_s: Vec<f64>,
    /// Band length L (m): L0 + ΔL for extension columns.
    pub length_m: Vec<f64>,
    pub force_n: Vec<f64>,
}

/// Which columns hold time, extension (or length or strain) and force: names or 0-based indices.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ColumnChoice {
    pub time: Option<String>,
    pub extension: Option<String>,
    pub force: Option<String>,
}

impl ColumnChoice {
    /// `time,extension,force` as names or indices.
    pub fn parse(spec: &str) -> Result<ColumnChoice> {
        let parts: Vec<&str> = spec.split(',').map(str::trim).collect();
        if parts.len() != 3 || parts.iter().any(|p| p.is_empty()) {
            return Err(CoreError::Import(format!(
                "columns `{spec}`: expected time,extension,force (names or indices)"
            )));
        }
        Ok(ColumnChoice {
            time: Some(parts[0].to_string()),
            extension: Some(parts[1].to_string()),
            force: Some(parts[2].to_string()),
        })
    }
}

impl TensileRecord {
    /// The record from an imported table, recognising columns by unit and name unless chosen.
    pub fn from_table(t: &Table, choice: &ColumnChoice, length0_m: f64) -> Result<TensileRecord> {
        let pick = |sel: &Option<String>, qs: &[Quantity], what: &str| -> Result<usize> {
            match sel {
                Some(s) => t.column(s),
                None => qs.iter().find_map(|q| t.find(*q)).ok_or_else(|| {
                    CoreError::Import(format!(
                        "{}no {what} column recognised among the columns {}; choose it by name or index (--columns time,extension,force)",
                        t.origin(),
                        t.describe_columns()
                    ))
                }),
            }
        };
        let ti = pick(&choice.time, &[Quantity::Time], "time")?;
        let xi = pick(&choice.extension, &[Quantity::Extension, Quantity::Length, Quantity::Strain], "extension")?;
        let fi = pick(&choice.force, &[Quantity::Force], "force")?;
        if ti == xi || xi == fi || ti == fi {
            return Err(CoreError::Import(format!(
                "{}time, extension and force must be three different columns (columns {})",
                t.origin(),
                t.describe_columns()
            )));
        }
        let x = &t.columns[xi];
        let length_m = match x.quantity {
            Quantity::Length => x.values.clone(),
            Quantity::Strain => x.values.iter().map(|e| length0_m * (1.0 + e)).collect(),
            _ => x.values.iter().map(|d| length0_m + d).collect(),
        };
        // A row with an empty cell in one of the three columns is incomplete: left out.
        let mut rec = TensileRecord::default();
        let time = &t.columns[ti].values;
        let force = &t.columns[fi].values;
        for r in 0..time.len() {
            if time[r].is_finite() && length_m[r].is_finite() && force[r].is_finite() {
                rec.time_s.push(time[r]);
                rec.length_m.push(length_m[r]);
                rec.force_n.push(force[r]);
            }
        }
        if rec.time_s.len() < 3 {
            return Err(CoreError::Import(format!(
                "{}only {} complete data rows (of {}) in the columns {}, {} and {}: too few for a tensile record",
                t.origin(),
                rec.time_s.len(),
                time.len(),
                t.columns[ti].name,
                x.name,
                t.columns[fi].name
            )));
        }
        Ok(rec)
    }

    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    pub fn stretch(&self, length0_m: f64) -> Vec<f64> {
        self.length_m.iter().map(|l| l / length0_m).collect()
    }
}

/// A monotone part of the record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentKind {
    Loading,
    Unloading,
    /// Extension held (stress relaxation).
    Hold,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Segment {
    pub kind: SegmentKind,
    /// Sample range `start..end`.
    pub start: usize,
    pub end: usize,
    /// 1-based cycle number.
    pub cycle: usize,
}

/// Splits the record into loading, unloading and hold segments and numbers the cycles (a cycle
/// starts with each loading segment). Robust to noise (smoothing and a dead band) and to holds.
pub fn segment(rec: &TensileRecord) -> Vec<Segment> {
    let n = rec.len();
    if n < 3 {
        return Vec::new();
    }
    let x = &rec.length_m;
    let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let range = (hi - lo).max(1e-12);
    // Moving average over ~0.5 % of the record (at least 5 samples).
    let w = (n / 200).max(5);
    let mut prefix = vec![0.0; n + 1];
    for i in 0..n {
        prefix[i + 1] = prefix[i] + x[i];
    }
    let smooth: Vec<f64> = (0..n)
        .map(|i| {
            let a = i.saturating_sub(w / 2);
            let b = (i + w / 2 + 1).min(n);
            (prefix[b] - prefix[a]) / (b - a) as f64
        })
        .collect();
    // State per sample from the change over a window: up, down or held.
    let dead = 2e-4 * range;
    let state: Vec<i8> = (0..n)
        .map(|i| {
            let a = i.saturating_sub(w);
            let b = (i + w).min(n - 1);
            let d = smooth[b] - smooth[a];
            if d > dead {
                1
            } else if d < -dead {
                -1
            } else {
                0
            }
        })
        .collect();
    // Runs, with short runs merged into their neighbours.
    let mut runs: Vec<(i8, usize, usize)> = Vec::new();
    for (i, &s) in state.iter().enumerate() {
        match runs.last_mut() {
            Some(r) if r.0 == s => r.2 = i + 1,
            _ => runs.push((s, i, i + 1)),
        }
    }
    let min_len = (2 * w).max(5);
    let mut merged: Vec<(i8, usize, usize)> = Vec::new();
    for r in runs {
        if r.2 - r.1 < min_len
            && let Some(last) = merged.last_mut()
        {
            last.2 = r.2;
            continue;
        }
        match merged.last_mut() {
            Some(last) if last.0 == r.0 => last.2 = r.2,
            _ => merged.push(r),
        }
    }
    // The windowed state lags turning points by up to a window: move each boundary between a
    // rise and a fall to the extremum of the raw signal nearby.
    for k in 1..merged.len() {
        let (prev, next) = (merged[k - 1].0, merged[k].0);
        let b = merged[k].1;
        let lo_i = merged[k - 1].1.max(b.saturating_sub(3 * w));
        let hi_i = merged[k].2.min(b + 3 * w);
        let pick = match (prev, next) {
            (1, -1) | (1, 0) => (lo_i..hi_i).max_by(|i, j| x[*i].total_cmp(&x[*j])),
            (-1, 1) | (-1, 0) => (lo_i..hi_i).min_by(|i, j| x[*i].total_cmp(&x[*j])),
            _ => None,
        };
        // The extremum itself starts the next branch (it belongs to both).
        if let Some(m) = pick {
            let m = m.max(merged[k - 1].1 + 1).min(merged[k].2.saturating_sub(1));
            merged[k - 1].2 = m;
            merged[k].1 = m;
        }
    }
    // Holds need a real duration; shorter flat parts join their neighbour.
    let mut segs = Vec::new();
    let mut cycle = 0;
    for (s, a, b) in merged {
        let kind = match s {
            1 => SegmentKind::Loading,
            -1 => SegmentKind::Unloading,
            _ => {
                let dur = rec.time_s[b - 1] - rec.time_s[a];
                if dur < 1.0 {
                    continue;
                }
                SegmentKind::Hold
            }
        };
        if kind == SegmentKind::Loading {
            cycle += 1;
        }
        segs.push(Segment { kind, start: a, end: b, cycle: cycle.max(1) });
    }
    segs
}

/// A hyperelastic model of the uniaxial nominal stress P(λ).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Model {
    NeoHookean,
    MooneyRivlin,
    /// Three terms C10, C20, C30.
    Yeoh,
    Gent,
    Ogden1,
    Ogden2,
    Ogden3,
}

impl Model {
    pub const ALL: [Model; 7] =
        [Model::NeoHookean, Model::MooneyRivlin, Model::Yeoh, Model::Gent, Model::Ogden1, Model::Ogden2, Model::Ogden3];

    pub fn name(self) -> &'static str {
        match self {
            Model::NeoHookean => "neo-hookean",
            Model::MooneyRivlin => "mooney-rivlin",
            Model::Yeoh => "yeoh",
            Model::Gent => "gent",
            Model::Ogden1 => "ogden1",
            Model::Ogden2 => "ogden2",
            Model::Ogden3 => "ogden3",
        }
    }

    pub fn parse(s: &str) -> Result<Model> {
        Model::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| {
            let names: Vec<&str> = Model::ALL.iter().map(|m| m.name()).collect();
            CoreError::Fit(format!("unknown model `{s}` (expected one of {})", names.join(", ")))
        })
    }

    /// Parameter names (SI: Pa for moduli).
    pub fn param_names(self) -> Vec<&'static str> {
        match self {
            Model::NeoHookean => vec!["mu"],
            Model::MooneyRivlin => vec!["C10", "C01"],
            Model::Yeoh => vec!["C10", "C20", "C30"],
            Model::Gent => vec!["mu", "Jm"],
            Model::Ogden1 => vec!["mu1", "alpha1"],
            Model::Ogden2 => vec!["mu1", "alpha1", "mu2", "alpha2"],
            Model::Ogden3 => vec!["mu1", "alpha1", "mu2", "alpha2", "mu3", "alpha3"],
        }
    }

    fn ogden_terms(self) -> usize {
        match self {
            Model::Ogden1 => 1,
            Model::Ogden2 => 2,
            Model::Ogden3 => 3,
            _ => 0,
        }
    }

    /// P(λ) and ∂P/∂params. Ogden: W = Σ μ_p/α_p (λ1^α_p + λ2^α_p + λ3^α_p − 3), so
    /// P = Σ μ_p (λ^(α_p−1) − λ^(−α_p/2−1)) and the initial shear modulus is Σ μ_p α_p / 2.
    pub fn stress(self, p: &[f64], lambda: f64, ln_lambda: f64, grad: &mut [f64]) -> f64 {
        let l2 = lambda * lambda;
        let geo = lambda - 1.0 / l2; // λ − λ⁻²
        let i1m3 = l2 + 2.0 / lambda - 3.0;
        match self {
            Model::NeoHookean => {
                grad[0] = geo;
                p[0] * geo
            }
            Model::MooneyRivlin => {
                grad[0] = 2.0 * geo;
                grad[1] = 2.0 * geo / lambda;
                2.0 * (p[0] + p[1] / lambda) * geo
            }
            Model::Yeoh => {
                grad[0] = 2.0 * geo;
                grad[1] = 2.0 * geo * 2.0 * i1m3;
                grad[2] = 2.0 * geo * 3.0 * i1m3 * i1m3;
                grad[0] * p[0] + grad[1] * p[1] + grad[2] * p[2]
            }
            Model::Gent => {
                let d = p[1] - i1m3;
                let f = p[1] / d;
                grad[0] = f * geo;
                grad[1] = p[0] * geo * (-i1m3 / (d * d));
                p[0] * f * geo
            }
            _ => {
                let mut s = 0.0;
                for k in 0..self.ogden_terms() {
                    let (mu, al) = (p[2 * k], p[2 * k + 1]);
                    // λ^(α−1) and λ^(−α/2−1) from one exponential.
                    let e = (al * ln_lambda).exp();
                    let a = e / lambda;
                    let b = 1.0 / (lambda * e.sqrt());
                    grad[2 * k] = a - b;
                    grad[2 * k + 1] = mu * ln_lambda * (a + 0.5 * b);
                    s += mu * (a - b);
                }
                s
            }
        }
    }

    /// Box bounds `(lo, hi)` of the parameters for data up to `max_i1m3` = I1 − 3.
    fn bounds(self, max_i1m3: f64) -> (Vec<f64>, Vec<f64>) {
        const M: f64 = 1e10;
        match self {
            // Jm above the largest I1 − 3 reached (the upper bound follows far stretches).
            Model::Gent => {
                let jm_lo = max_i1m3 * 1.0001 + 1e-9;
                (vec![0.0, jm_lo], vec![M, (1e6f64).max(jm_lo * 1e3)])
            }
            Model::NeoHookean => (vec![-M], vec![M]),
            Model::MooneyRivlin => (vec![-M, -M], vec![M, M]),
            Model::Yeoh => (vec![-M, -M, -M], vec![M, M, M]),
            _ => {
                let k = self.ogden_terms();
                let lo = (0..k).flat_map(|_| [-M, -30.0]).collect();
                let hi = (0..k).flat_map(|_| [M, 30.0]).collect();
                (lo, hi)
            }
        }
    }
}

/// Points to fit: stretch, ln stretch, force, and the relative weight 1/F.
struct BranchFit<'a> {
    model: Model,
    lambda: &'a [f64],
    ln_lambda: &'a [f64],
    force: &'a [f64],
    /// n_strands · A0.
    scale_m2: f64,
}

impl Residuals for BranchFit<'_> {
    fn len(&self) -> usize {
        self.lambda.len()
    }
    fn params(&self) -> usize {
        self.model.param_names().len()
    }
    fn residual(&self, x: &[f64], i: usize, grad: &mut [f64]) -> f64 {
        let p = self.model.stress(x, self.lambda[i], self.ln_lambda[i], grad);
        let w = self.scale_m2 / self.force[i];
        for g in grad.iter_mut() {
            *g *= w;
        }
        p * w - 1.0
    }
}

/// A fitted hyperelastic branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HyperelasticFit {
    pub model: Model,
    pub names: Vec<String>,
    pub parameters: Vec<f64>,
    /// NaN (written `null`) where the parameters are not identifiable (JᵀJ singular).
    #[serde(serialize_with = "crate::finite::nans_as_null", deserialize_with = "crate::finite::nulls_as_nan")]
    pub std_errors: Vec<f64>,
    pub rms_rel_error: f64,
    pub max_rel_error: f64,
    /// dP/dλ > 0 over the fitted range (Drucker stability in uniaxial tension).
    pub stable: bool,
    /// The stretch range fitted.
    pub stretch_range: [f64; 2],
    pub points: usize,
    pub iterations: usize,
}

impl HyperelasticFit {
    /// The fitted force (N) at stretch λ for a band of `scale_m2` = n_strands · A0.
    pub fn force(&self, lambda: f64, scale_m2: f64) -> f64 {
        let mut g = vec![0.0; self.parameters.len()];
        scale_m2 * self.model.stress(&self.parameters, lambda, lambda.ln(), &mut g)
    }
}

impl HyperelasticFit {
    /// `samples` points (λ, F) of the fitted curve over `[lo, hi]`.
    pub fn curve(&self, lo: f64, hi: f64, samples: usize, scale_m2: f64) -> Vec<[f64; 2]> {
        let n = samples.max(2);
        (0..n)
            .map(|i| {
                let l = lo + (hi - lo) * i as f64 / (n - 1) as f64;
                [l, self.force(l, scale_m2)]
            })
            .collect()
    }

    /// Relative errors (model − data)/data at the points `(λ, F)`.
    pub fn relative_errors(&self, lambda: &[f64], force: &[f64], scale_m2: f64) -> Vec<f64> {
        lambda.iter().zip(force).map(|(l, f)| (self.force(*l, scale_m2) - f) / f).collect()
    }
}

/// Linear least squares for the moduli at fixed exponents: the starting point of a fit.
fn linear_moduli(model: Model, alphas: &[f64], lambda: &[f64], ln_l: &[f64], force: &[f64], scale: f64) -> Vec<f64> {
    let k = alphas.len();
    let mut params: Vec<f64> = (0..k).flat_map(|i| [1.0, alphas[i]]).collect();
    let m = lambda.len();
    let mut a = nalgebra::DMatrix::zeros(m, k);
    let mut g = vec![0.0; 2 * k];
    for i in 0..m {
        model.stress(&params, lambda[i], ln_l[i], &mut g);
        for j in 0..k {
            a[(i, j)] = g[2 * j] * scale / force[i];
        }
    }
    let y = nalgebra::DVector::from_element(m, 1.0);
    if let Some(mu) = crate::fit::linear_least_squares(&a, &y) {
        for j in 0..k {
            params[2 * j] = mu[j];
        }
    }
    params
}

/// Fits `model` to the points `(λ, F)` with relative-error weighting.
pub fn fit_hyperelastic(
    model: Model,
    lambda: &[f64],
    force: &[f64],
    geometry: &BandGeometry,
) -> Result<HyperelasticFit> {
    geometry.validate()?;
    let np = model.param_names().len();
    if lambda.len() < np + 2 {
        return Err(CoreError::Fit(format!(
            "{} usable points to fit the {} parameters of {}: need at least {} (a point needs a stretch of at \
             least the minimum stretch and a positive force)",
            lambda.len(),
            np,
            model.name(),
            np + 2
        )));
    }
    if lambda.len() != force.len() {
        return Err(CoreError::Fit(format!("{} stretches but {} forces", lambda.len(), force.len())));
    }
    if let Some(i) = (0..lambda.len()).find(|&i| {
        !(lambda[i].is_finite()
            && lambda[i] > 0.0
            && lambda[i] <= MAX_STRETCH
            && force[i].is_finite()
            && force[i] > 0.0)
    }) {
        return Err(CoreError::Fit(format!(
            "point {}: stretch {} and force {} N cannot be fitted (a stretch of 0 to {MAX_STRETCH} and a positive force)",
            i + 1,
            lambda[i],
            force[i]
        )));
    }
    let scale = geometry.strands as f64 * geometry.area_m2;
    let ln_l: Vec<f64> = lambda.iter().map(|l| l.ln()).collect();
    let max_i1m3 = lambda.iter().map(|l| l * l + 2.0 / l - 3.0).fold(0.0, f64::max);
    let (lo, hi) = model.bounds(max_i1m3);
    let prob = BranchFit { model, lambda, ln_lambda: &ln_l, force, scale_m2: scale };
    // A modulus scale from the data: F / (A (λ − λ⁻²)) at the largest stretch.
    let imax = (0..lambda.len()).max_by(|a, b| lambda[*a].total_cmp(&lambda[*b])).unwrap_or(0);
    let l = lambda[imax];
    let mu0 = (force[imax] / (scale * (l - 1.0 / (l * l)))).abs().max(1.0);
    let starts: Vec<Vec<f64>> = match model {
        Model::NeoHookean => vec![vec![mu0]],
        Model::MooneyRivlin => vec![vec![mu0 / 2.0, 0.0], vec![mu0 / 4.0, mu0 / 4.0]],
        Model::Yeoh => vec![vec![mu0 / 2.0, 0.0, 0.0]],
        Model::Gent => vec![vec![mu0, (max_i1m3 * 2.0).max(1.0)], vec![mu0, (max_i1m3 * 10.0).max(5.0)]],
        Model::Ogden1 => {
            [2.0, 1.0, 4.0, -2.0].iter().map(|a| linear_moduli(model, &[*a], lambda, &ln_l, force, scale)).collect()
        }
        Model::Ogden2 => [[1.5, 4.0], [2.0, -2.0], [1.0, 6.0], [3.0, -1.0]]
            .iter()
            .map(|a| linear_moduli(model, a, lambda, &ln_l, force, scale))
            .collect(),
        Model::Ogden3 => [[1.3, 5.0, -2.0], [1.0, 3.0, -1.0], [2.0, 8.0, -3.0], [0.5, 2.5, 6.0]]
            .iter()
            .map(|a| linear_moduli(model, a, lambda, &ln_l, force, scale))
            .collect(),
    };
    // Large branches: find the minimum on an even subsample (~1000 points) from every start,
    // then polish the best on all points.
    let stride = lambda.len().div_ceil(1000);
    let (sl, sll, sf): (Vec<f64>, Vec<f64>, Vec<f64>) = if stride > 1 {
        let pick = |v: &[f64]| v.iter().step_by(stride).copied().collect::<Vec<f64>>();
        (pick(lambda), pick(&ln_l), pick(force))
    } else {
        (Vec::new(), Vec::new(), Vec::new())
    };
    let sub = BranchFit { model, lambda: &sl, ln_lambda: &sll, force: &sf, scale_m2: scale };
    let search: &dyn Residuals = if stride > 1 { &sub } else { &prob };
    let mut best: Option<crate::fit::LsResult> = None;
    for s in starts {
        let r = least_squares(search, &s, &lo, &hi, 300);
        if r.ssr.is_finite() && best.as_ref().is_none_or(|b| r.ssr < b.ssr) {
            best = Some(r);
        }
    }
    let mut r = best.ok_or_else(|| {
        let (fmin, fmax) = force.iter().fold((f64::INFINITY, 0.0f64), |(a, b), f| (a.min(*f), b.max(*f)));
        CoreError::Fit(format!(
            "the {} fit failed from every starting point: the cost was not finite at any of them \
             ({} points, stretch {:.4}–{:.4}, force {fmin:.3e}–{fmax:.3e} N, cross-section {:e} m² × {} strands)",
            model.name(),
            lambda.len(),
            lambda.iter().copied().fold(f64::INFINITY, f64::min),
            lambda.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            geometry.area_m2,
            geometry.strands
        ))
    })?;
    if stride > 1 {
        // From the subsample's optimum a few steps settle the full problem.
        r = least_squares(&prob, &r.x, &lo, &hi, 10);
    }
    if !(r.ssr.is_finite() && r.x.iter().all(|v| v.is_finite())) {
        return Err(CoreError::Fit(format!(
            "the {} fit did not reach a finite answer on these data (forces up to {:.3e} N on {:e} m²): \
             check the units of the columns and the band geometry",
            model.name(),
            force.iter().copied().fold(0.0, f64::max),
            scale
        )));
    }
    let mut g = vec![0.0; np];
    let rel: Vec<f64> = (0..lambda.len()).map(|i| prob.residual(&r.x, i, &mut g)).collect();
    let rms = (rel.iter().map(|e| e * e).sum::<f64>() / rel.len() as f64).sqrt();
    let max = rel.iter().map(|e| e.abs()).fold(0.0, f64::max);
    let (lmin, lmax) = lambda.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let stable = (0..=200).all(|k| {
        let l = lmin + (lmax - lmin) * k as f64 / 200.0;
        let h = 1e-5 * l;
        let p1 = model.stress(&r.x, l + h, (l + h).ln(), &mut g);
        let p0 = model.stress(&r.x, l - h, (l - h).ln(), &mut g);
        p1 > p0
    });
    Ok(HyperelasticFit {
        model,
        names: model.param_names().iter().map(|s| s.to_string()).collect(),
        parameters: r.x,
        std_errors: r.std_errors,
        rms_rel_error: rms,
        max_rel_error: max,
        stable,
        stretch_range: [lmin, lmax],
        points: lambda.len(),
        iterations: r.iterations,
    })
}

/// Cycle softening: F_n = F_∞ (1 + A·e^{−(n−1)/n_c}) at a reference stretch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Softening {
    pub reference_stretch: f64,
    /// Force at the reference stretch per cycle (N).
    pub force_per_cycle_n: Vec<f64>,
    pub f_inf_n: f64,
    pub a: f64,
    pub n_c: f64,
    /// F_∞ / F_1.
    pub steady_state_factor: f64,
    /// First cycle within 1 % of the steady state.
    pub cycles_to_steady: usize,
    /// The whole loading curve per cycle: its mean ratio to the last cycle's curve over the
    /// stretch range all cycles share.
    pub curve_ratio_per_cycle: Vec<f64>,
    /// The same law fitted to the whole-curve ratios (NaN, written `null`, where the cycles share
    /// no stretch range).
    #[serde(serialize_with = "crate::finite::nan_as_null", deserialize_with = "crate::finite::null_as_nan")]
    pub curve_a: f64,
    #[serde(serialize_with = "crate::finite::nan_as_null", deserialize_with = "crate::finite::null_as_nan")]
    pub curve_n_c: f64,
}

struct SofteningFit<'a> {
    f: &'a [f64],
}

impl Residuals for SofteningFit<'_> {
    fn len(&self) -> usize {
        self.f.len()
    }
    fn params(&self) -> usize {
        3
    }
    fn residual(&self, x: &[f64], i: usize, g: &mut [f64]) -> f64 {
        let e = (-(i as f64) / x[2]).exp();
        let model = x[0] * (1.0 + x[1] * e);
        g[0] = (1.0 + x[1] * e) / self.f[i];
        g[1] = x[0] * e / self.f[i];
        g[2] = x[0] * x[1] * e * (i as f64) / (x[2] * x[2]) / self.f[i];
        model / self.f[i] - 1.0
    }
}

/// Linear interpolation of the force at stretch `at` on a monotone branch.
fn force_at(lambda: &[f64], force: &[f64], at: f64) -> Option<f64> {
    let mut idx: Vec<usize> = (0..lambda.len()).collect();
    idx.sort_by(|a, b| lambda[*a].total_cmp(&lambda[*b]));
    let pos = idx.iter().position(|&i| lambda[i] >= at)?;
    if pos == 0 {
        return (lambda[idx[0]] == at).then(|| force[idx[0]]);
    }
    let (i0, i1) = (idx[pos - 1], idx[pos]);
    let t = (at - lambda[i0]) / (lambda[i1] - lambda[i0]).max(1e-300);
    Some(force[i0] + t * (force[i1] - force[i0]))
}

/// Softening from the loading branches of the cycles, at the largest stretch all of them reach
/// (times 0.9). `None` with fewer than three cycles.
pub fn softening(lambda: &[f64], force: &[f64], segs: &[Segment]) -> Option<Softening> {
    let loads: Vec<&Segment> = segs.iter().filter(|s| s.kind == SegmentKind::Loading).collect();
    if loads.len() < 3 {
        return None;
    }
    let reach = loads
        .iter()
        .map(|s| lambda[s.start..s.end].iter().copied().fold(f64::NEG_INFINITY, f64::max))
        .fold(f64::INFINITY, f64::min);
    let base = loads
        .iter()
        .map(|s| lambda[s.start..s.end].iter().copied().fold(f64::INFINITY, f64::min))
        .fold(f64::NEG_INFINITY, f64::max);
    let at = base + 0.9 * (reach - base);
    let f: Vec<f64> =
        loads.iter().filter_map(|s| force_at(&lambda[s.start..s.end], &force[s.start..s.end], at)).collect();
    if f.len() < 3 || f.iter().any(|v| *v <= 0.0) {
        return None;
    }
    let last = *f.last()?;
    let prob = SofteningFit { f: &f };
    let r =
        least_squares(&prob, &[last, f[0] / last - 1.0, 1.0], &[0.0, -0.99, 0.05], &[f64::INFINITY, 100.0, 1e4], 300);
    let (f_inf, a, n_c) = (r.x[0], r.x[1], r.x[2]);
    // The whole curve: mean ratio of each cycle's loading curve to the last one's.
    let last = loads[loads.len() - 1];
    let ratios: Vec<f64> = loads
        .iter()
        .filter_map(|s| {
            let (l, f) = (&lambda[s.start..s.end], &force[s.start..s.end]);
            let (ll, lf) = (&lambda[last.start..last.end], &force[last.start..last.end]);
            let vals: Vec<f64> = (0..50)
                .filter_map(|k| {
                    let at = base + (reach - base) * (0.1 + 0.9 * k as f64 / 49.0);
                    let (a, b) = (force_at(l, f, at)?, force_at(ll, lf, at)?);
                    (b > 0.0).then(|| a / b)
                })
                .collect();
            (!vals.is_empty()).then(|| vals.iter().sum::<f64>() / vals.len() as f64)
        })
        .collect();
    let (curve_a, curve_n_c) = if ratios.len() == loads.len() {
        let rr = least_squares(
            &SofteningFit { f: &ratios },
            &[1.0, ratios[0] - 1.0, 1.0],
            &[0.0, -0.99, 0.05],
            &[f64::INFINITY, 100.0, 1e4],
            300,
        );
        (rr.x[1], rr.x[2])
    } else {
        (f64::NAN, f64::NAN)
    };
    let cycles_to_steady =
        if a.abs() <= 0.01 { 1 } else { (1.0 + n_c * (a.abs() / 0.01).ln()).ceil().max(1.0) as usize };
    Some(Softening {
        reference_stretch: at,
        force_per_cycle_n: f,
        f_inf_n: f_inf,
        a,
        n_c,
        steady_state_factor: 1.0 / (1.0 + a),
        cycles_to_steady,
        curve_ratio_per_cycle: ratios,
        curve_a,
        curve_n_c,
    })
}

/// A Prony series fitted to a hold: y(t) = y_∞ + Σ y_i e^{−t/τ_i}, t from the start of the hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Prony {
    /// `force` for stress relaxation at constant extension, `length` for creep at constant force.
    pub quantity: String,
    pub start_time_s: f64,
    pub duration_s: f64,
    pub y_inf: f64,
    pub amplitudes: Vec<f64>,
    pub time_constants_s: Vec<f64>,
    pub rms_error: f64,
    pub points: usize,
}

/// Separable least squares: for fixed ln τ the amplitudes are linear.
struct PronyFit<'a> {
    t: &'a [f64],
    y: &'a [f64],
    terms: usize,
}

impl PronyFit<'_> {
    fn amplitudes(&self, ln_tau: &[f64]) -> Option<(Vec<f64>, f64)> {
        let m = self.t.len();
        let a = nalgebra::DMatrix::from_fn(m, self.terms + 1, |i, j| {
            if j == 0 { 1.0 } else { (-self.t[i] / ln_tau[j - 1].exp()).exp() }
        });
        let y = nalgebra::DVector::from_column_slice(self.y);
        let c = crate::fit::linear_least_squares(&a, &y)?;
        let r = &a * &c - y;
        Some((c.iter().copied().collect(), r.norm_squared()))
    }
}

/// One Prony fit: y_∞, (τ_i, y_i) sorted by τ, and the sum of squared residuals.
struct PronyTerms {
    y_inf: f64,
    taus: Vec<f64>,
    amps: Vec<f64>,
    ssr: f64,
}

fn fit_prony_terms(t: &[f64], y: &[f64], terms: usize) -> Option<PronyTerms> {
    let prob = PronyFit { t, y, terms };
    let tmax = t.last().copied().unwrap_or(1.0).max(1e-6);
    let dt = t.get(1).copied().unwrap_or(tmax / 100.0).max(tmax * 1e-5);
    // Start: time constants spread logarithmically over the hold.
    let mut x: Vec<f64> =
        (0..terms).map(|k| dt.ln() + (tmax.ln() - dt.ln()) * (k as f64 + 1.0) / (terms as f64 + 1.0)).collect();
    let cost = |x: &[f64]| prob.amplitudes(x).map_or(f64::INFINITY, |a| a.1);
    let mut c = cost(&x);
    // Gauss–Newton/LM on ln τ with a finite-difference Jacobian of the residual vector is costly;
    // a coordinate search with shrinking steps is robust for ≤ 3 parameters.
    let mut step = 1.0;
    for _ in 0..200 {
        let mut improved = false;
        for k in 0..terms {
            for dir in [1.0, -1.0] {
                let mut trial = x.clone();
                trial[k] += dir * step;
                trial[k] = trial[k].max(dt.ln() - 2.0).min(tmax.ln() + 3.0);
                let ct = cost(&trial);
                if ct < c {
                    x = trial;
                    c = ct;
                    improved = true;
                }
            }
        }
        if !improved {
            step *= 0.5;
            if step < 1e-6 {
                break;
            }
        }
    }
    let (amp, ssr) = prob.amplitudes(&x)?;
    let mut pairs: Vec<(f64, f64)> = x.iter().map(|l| l.exp()).zip(amp[1..].iter().copied()).collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    Some(PronyTerms {
        y_inf: amp[0],
        taus: pairs.iter().map(|p| p.0).collect(),
        amps: pairs.iter().map(|p| p.1).collect(),
        ssr,
    })
}

/// The longest run (at least 10 s and 10 samples) where the force stays within 1 % of its mean.
fn force_hold(time_s: &[f64], force: &[f64]) -> Option<(usize, usize)> {
    let n = force.len();
    let fmax = force.iter().copied().fold(0.0, f64::max);
    if n < 10 || fmax <= 0.0 {
        return None;
    }
    let mut best: Option<(usize, usize)> = None;
    let mut a = 0;
    while a < n {
        let f0 = force[a];
        let mut b = a + 1;
        while b < n && (force[b] - f0).abs() <= 0.01 * f0.abs().max(0.01 * fmax) {
            b += 1;
        }
        if f0 > 0.05 * fmax
            && b - a >= 10
            && time_s[b - 1] - time_s[a] >= 10.0
            && best.is_none_or(|(x, y)| b - a > y - x)
        {
            best = Some((a, b));
        }
        a = b.max(a + 1);
    }
    best
}

/// Fits a Prony series with 1–3 terms to `y(t)` and keeps the term count with the lowest BIC.
pub fn fit_prony(time_s: &[f64], y: &[f64], quantity: &str) -> Option<Prony> {
    // A hold needs its samples in time order and finite numbers.
    if time_s.len() < 10
        || time_s.len() != y.len()
        || y.iter().any(|v| !v.is_finite())
        || time_s.windows(2).any(|w| w[1] < w[0] || !w[1].is_finite())
        || !time_s[0].is_finite()
        || time_s[time_s.len() - 1] <= time_s[0]
    {
        return None;
    }
    let t0 = time_s[0];
    // At most ~3000 points, spaced evenly in log-time so both fast and slow decays count.
    let n = time_s.len();
    let mut idx: Vec<usize> = if n <= 3000 {
        (0..n).collect()
    } else {
        let span = (time_s[n - 1] - t0).max(1e-9);
        let dt = (time_s[1] - t0).max(span * 1e-6);
        let mut v: Vec<usize> = (0..3000)
            .map(|k| {
                let target = t0 + dt * (span / dt).powf(k as f64 / 2999.0);
                time_s.partition_point(|t| *t < target).min(n - 1)
            })
            .collect();
        v.dedup();
        v
    };
    idx.dedup();
    let t: Vec<f64> = idx.iter().map(|&i| time_s[i] - t0).collect();
    let yy: Vec<f64> = idx.iter().map(|&i| y[i]).collect();
    let m = t.len() as f64;
    let mut best: Option<(f64, PronyTerms)> = None;
    for terms in 1..=3 {
        let Some(p) = fit_prony_terms(&t, &yy, terms) else { continue };
        let k = (2 * terms + 1) as f64;
        let bic = m * (p.ssr / m).max(1e-300).ln() + k * m.ln();
        if best.as_ref().is_none_or(|b| bic < b.0) {
            best = Some((bic, p));
        }
    }
    let (_, p) = best?;
    Some(Prony {
        quantity: quantity.to_string(),
        start_time_s: t0,
        duration_s: time_s[n - 1] - t0,
        y_inf: p.y_inf,
        time_constants_s: p.taus,
        amplitudes: p.amps,
        rms_error: (p.ssr / m).sqrt(),
        points: t.len(),
    })
}

/// The zero-free-length view of a branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ZflsView {
    /// Best line F = k (L − L_f) over the fitted points.
    pub k: f64,
    pub free_length: f64,
    /// The longest length range in which |F − k_zfls·L| ≤ tol·F (m).
    pub range: [f64; 2],
    /// The stiffness of that zero-free-length line (N/m).
    pub zfls_k: f64,
    pub tol: f64,
}

/// The best line and the largest range where the band acts as a zero-free-length spring.
pub fn zfls_view(length_m: &[f64], force_n: &[f64], tol: f64) -> Option<ZflsView> {
    let mut pts: Vec<(f64, f64)> =
        length_m.iter().zip(force_n).filter(|(l, f)| **l > 0.0 && **f > 0.0).map(|(l, f)| (*l, *f)).collect();
    if pts.len() < 2 {
        return None;
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = pts.len() as f64;
    let (sl, sf) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (ml, mf) = (sl / n, sf / n);
    let (sxx, sxy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + (p.0 - ml).powi(2), b + (p.0 - ml) * (p.1 - mf)));
    let k = sxy / sxx.max(1e-300);
    let free_length = ml - mf / k;
    // A force that does not grow with length (a constant column) is no spring at all.
    if !(k.is_finite() && k > 0.0 && free_length.is_finite()) {
        return None;
    }
    // Longest window (in L order) with max q / min q ≤ (1 + tol)/(1 − tol), q = F/L.
    let q: Vec<f64> = pts.iter().map(|p| p.1 / p.0).collect();
    let ratio = (1.0 + tol) / (1.0 - tol);
    let (mut maxd, mut mind) = (std::collections::VecDeque::new(), std::collections::VecDeque::new());
    let (mut lo, mut best) = (0usize, (0usize, 0usize));
    for hi in 0..q.len() {
        while maxd.back().is_some_and(|&j: &usize| q[j] <= q[hi]) {
            maxd.pop_back();
        }
        maxd.push_back(hi);
        while mind.back().is_some_and(|&j: &usize| q[j] >= q[hi]) {
            mind.pop_back();
        }
        mind.push_back(hi);
        while q[*maxd.front()?] > ratio * q[*mind.front()?] {
            lo += 1;
            while maxd.front().is_some_and(|&j| j < lo) {
                maxd.pop_front();
            }
            while mind.front().is_some_and(|&j| j < lo) {
                mind.pop_front();
            }
        }
        if pts[hi].0 - pts[lo].0 > pts[best.1].0 - pts[best.0].0 {
            best = (lo, hi);
        }
    }
    let window = &q[best.0..=best.1];
    let (qmin, qmax) = window.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    Some(ZflsView {
        k,
        free_length,
        range: [pts[best.0].0, pts[best.1].0],
        zfls_k: 0.5 * (qmax * (1.0 - tol) + qmin * (1.0 + tol)),
        tol,
    })
}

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
             (--min-stretch; the branch reaches λ = {:.4} with L0 = {} m), {high} beyond λ = {MAX_STRETCH}, \
             {weak} with a force at or below {floor:.3e} N (zero or negative)",
            fl.len(),
            seg.end - seg.start,
            seg.cycle,
            lambda[seg.start..seg.end].iter().copied().filter(|l| l.is_finite()).fold(f64::NEG_INFINITY, f64::max),
            length0_m,
        )));
    }
    Ok((fl, ff, len))
}

/// The largest stretch a band fit accepts: no rubber band stretches a hundredfold.
pub const MAX_STRETCH: f64 = 100.0;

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
            CoreError::Fit(format!("cycle {n} does not exist (the record has {} cycles)", loads.len()))
        })?,
    };
    let (fl, ff, len) = branch_points(rec, &lambda, seg, opts.min_stretch, geometry.length0_m)?;
    let fit = fit_hyperelastic(opts.model, &fl, &ff, geometry)?;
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
    })
}
