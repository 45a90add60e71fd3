//! Hyperelastic models of a band's uniaxial nominal stress P(λ) and their fit to a branch.
//!
//! Stretch λ = L/L0; force F = n_strands · A0 · P(λ) with P the uniaxial nominal stress of an
//! incompressible hyperelastic model. Fit errors are relative, (model − data)/data.

use serde::{Deserialize, Serialize};

use crate::bands::record::BandGeometry;
use crate::error::{CoreError, Result};
use crate::math::lanes;
use crate::math::lsq::{Residuals, least_squares};

/// The largest stretch a band fit accepts: no rubber band stretches a hundredfold.
pub const MAX_STRETCH: f64 = 100.0;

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

    /// A fitted parameter with its standard error as a person reads it, in one unit and at the
    /// error's precision: a modulus (μ, C) in pascals with an SI prefix (`-11.29 ± 0.24 kPa`),
    /// an exponent (α) or a limit (Jm) as a plain number (`4.191 ± 0.042`).
    pub fn show_estimate(name: &str, v: f64, se: f64) -> String {
        let symbol = if name.starts_with("alpha") || name == "Jm" { "" } else { "Pa" };
        crate::units::estimate(v, se, symbol)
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
                    let (a, b) = ogden_powers(al, lambda, ln_lambda);
                    grad[2 * k] = a - b;
                    grad[2 * k + 1] = mu * ln_lambda * (a + 0.5 * b);
                    s += mu * (a - b);
                }
                s
            }
        }
    }

    /// P(λ) alone, as [`Model::stress`] computes it (to the last bit), without the gradient: the
    /// band law over a workspace evaluates it millions of times.
    pub fn stress_value(self, p: &[f64], lambda: f64, ln_lambda: f64) -> f64 {
        let l2 = lambda * lambda;
        let geo = lambda - 1.0 / l2; // λ − λ⁻²
        let i1m3 = l2 + 2.0 / lambda - 3.0;
        match self {
            Model::NeoHookean => p[0] * geo,
            Model::MooneyRivlin => 2.0 * (p[0] + p[1] / lambda) * geo,
            Model::Yeoh => {
                (2.0 * geo) * p[0] + (2.0 * geo * 2.0 * i1m3) * p[1] + (2.0 * geo * 3.0 * i1m3 * i1m3) * p[2]
            }
            Model::Gent => {
                let d = p[1] - i1m3;
                p[0] * (p[1] / d) * geo
            }
            _ => {
                let mut s = 0.0;
                for k in 0..self.ogden_terms() {
                    let (mu, al) = (p[2 * k], p[2 * k + 1]);
                    let (a, b) = ogden_powers(al, lambda, ln_lambda);
                    s += mu * (a - b);
                }
                s
            }
        }
    }

    /// P(λ) at every stretch of `lambda`, into `out`, for the workspace kernel's sweeps: the
    /// formulas of [`Model::stress_value`] in plain arithmetic ([`crate::math::lanes`]), so that
    /// the loop vectorises in the caller (inlined, it takes the caller's target features). They
    /// agree with `stress_value` to about 1e-15 of the terms' size (a unit test holds 1e-13).
    #[inline(always)]
    pub fn stress_many(self, p: &[f64], lambda: &[f64], out: &mut [f64]) {
        if self.ogden_terms() == 0 {
            return self.stress_many_ln(p, lambda, &[], out);
        }
        // The Ogden laws take ln λ: computed here a chunk at a time.
        let mut ln = [0.0; CHUNK];
        for (lambda, out) in lambda.chunks(CHUNK).zip(out.chunks_mut(CHUNK)) {
            let ln = &mut ln[..lambda.len()];
            ln_many(lambda, ln);
            self.stress_many_ln(p, lambda, ln, out);
        }
    }

    /// Whether [`Model::stress_many_ln`] reads ln λ (the Ogden laws).
    pub fn uses_ln(self) -> bool {
        self.ogden_terms() > 0
    }

    /// [`Model::stress_many`] with ln λ given (`ln_lambda[i]` = [`ln_many`] of `lambda[i]`; read
    /// only where [`Model::uses_ln`]): a sweep whose stretches repeat keeps their logarithms.
    #[inline(always)]
    pub fn stress_many_ln(self, p: &[f64], lambda: &[f64], ln_lambda: &[f64], out: &mut [f64]) {
        // Named functions, not closures: `inline(always)` reaches them (a closure may stay a
        // call, compiled without the caller's vector features).
        #[inline(always)]
        fn geo(l: f64) -> f64 {
            l - 1.0 / (l * l)
        }
        #[inline(always)]
        fn i1m3(l: f64) -> f64 {
            l * l + 2.0 / l - 3.0
        }
        #[inline(always)]
        fn ogden<const K: usize>(p: &[f64], lambda: &[f64], ln: &[f64], out: &mut [f64]) {
            // Σ_k μ_k (λ^(α_k−1) − λ^(−α_k/2−1)) = Σ_k μ_k (x_k³ − 1) / (x_k λ) with
            // x_k = λ^(α_k/2): one exponential per term, and the terms over one denominator
            // Π x_k · λ, so one division (|α| ≤ 30 and λ ≤ 100 keep every product in range).
            let mut den = [0.0; CHUNK];
            let mu: [f64; K] = std::array::from_fn(|k| p[2 * k]);
            let half: [f64; K] = std::array::from_fn(|k| 0.5 * p[2 * k + 1]);
            for ((lambda, ln), out) in lambda.chunks(CHUNK).zip(ln.chunks(CHUNK)).zip(out.chunks_mut(CHUNK)) {
                let n = lambda.len();
                out.fill(0.0);
                den[..n].fill(1.0);
                for ((num, d), &t) in out.iter_mut().zip(den[..n].iter_mut()).zip(ln) {
                    // The terms' exponentials are independent: one pass has them all in flight.
                    let x: [f64; K] = std::array::from_fn(|k| lanes::exp(half[k] * t));
                    for k in 0..K {
                        // num/d + μ (x³ − 1)/x = (num x + μ (x³ − 1) d) / (d x)
                        *num = *num * x[k] + mu[k] * (x[k] * x[k] * x[k] - 1.0) * *d;
                        *d *= x[k];
                    }
                }
                for ((o, d), &l) in out.iter_mut().zip(&den[..n]).zip(lambda) {
                    *o /= d * l;
                }
            }
        }
        let pairs = out.iter_mut().zip(lambda);
        match self {
            Model::NeoHookean => pairs.for_each(|(o, &l)| *o = p[0] * geo(l)),
            Model::MooneyRivlin => pairs.for_each(|(o, &l)| *o = 2.0 * (p[0] + p[1] / l) * geo(l)),
            Model::Yeoh => pairs.for_each(|(o, &l)| {
                let i = i1m3(l);
                *o = 2.0 * geo(l) * (p[0] + i * (2.0 * p[1] + 3.0 * p[2] * i));
            }),
            Model::Gent => pairs.for_each(|(o, &l)| *o = p[0] * (p[1] / (p[1] - i1m3(l))) * geo(l)),
            Model::Ogden1 => ogden::<1>(p, lambda, ln_lambda, out),
            Model::Ogden2 => ogden::<2>(p, lambda, ln_lambda, out),
            Model::Ogden3 => ogden::<3>(p, lambda, ln_lambda, out),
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

/// Stretches per pass of [`Model::stress_many`]: a chunk's buffers stay in registers and the
/// first-level cache.
const CHUNK: usize = 64;

/// ln λ at every stretch of `lambda`, into `out` ([`lanes::ln`], vectorised in the caller).
#[inline(always)]
pub fn ln_many(lambda: &[f64], out: &mut [f64]) {
    for (t, &l) in out.iter_mut().zip(lambda) {
        *t = lanes::ln(l);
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
    /// The parameters' correlations (empty where they cannot be had: JᵀJ singular, or a file
    /// written before they were kept).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub correlations: Vec<Vec<f64>>,
}

/// A parameter the record does not determine: its standard error exceeds its value (or none
/// can be computed), with the parameters it is most correlated with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Undetermined {
    pub parameter: String,
    /// |correlation| ≥ [`STRONG_CORRELATION`] with this one.
    pub correlated_with: Vec<String>,
}

/// The correlation above which two parameters are named as trading off against each other.
pub const STRONG_CORRELATION: f64 = 0.9;

impl HyperelasticFit {
    /// Per parameter: whether the record determines it (a finite standard error no larger than
    /// the value's magnitude).
    pub fn determined(&self) -> Vec<bool> {
        self.parameters.iter().zip(&self.std_errors).map(|(v, se)| se.is_finite() && *se <= v.abs()).collect()
    }

    /// The parameters this record does not determine, each with those it is correlated with.
    pub fn undetermined(&self) -> Vec<Undetermined> {
        self.determined()
            .iter()
            .enumerate()
            .filter(|(_, ok)| !**ok)
            .map(|(i, _)| Undetermined {
                parameter: self.names[i].clone(),
                correlated_with: self
                    .correlations
                    .get(i)
                    .map(|row| {
                        row.iter()
                            .enumerate()
                            .filter(|(j, c)| *j != i && c.abs() >= STRONG_CORRELATION)
                            .map(|(j, _)| self.names[j].clone())
                            .collect()
                    })
                    .unwrap_or_default(),
            })
            .collect()
    }

    /// Akaike's information criterion of the fit on its relative residuals:
    /// n·ln(SSR/n) + 2p, SSR/n = RMS² (lower is better; 2 units per parameter is the price).
    pub fn aic(&self) -> f64 {
        let n = self.points.max(1) as f64;
        let ms = (self.rms_rel_error * self.rms_rel_error).max(1e-300);
        n * ms.ln() + 2.0 * self.parameters.len() as f64
    }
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
    if let Some(mu) = crate::math::lsq::linear_least_squares(&a, &y) {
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
    let mut best: Option<crate::math::lsq::LsResult> = None;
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
             ({} points, stretch {}, force {}–{}, cross-section {} × {} strands)",
            model.name(),
            lambda.len(),
            crate::units::Unit::Ratio.range(
                lambda.iter().copied().fold(f64::INFINITY, f64::min),
                lambda.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            ),
            crate::units::prefixed(fmin, "N", 3),
            crate::units::prefixed(fmax, "N", 3),
            crate::units::Unit::Area.show(geometry.area_m2),
            geometry.strands
        ))
    })?;
    if stride > 1 {
        // From the subsample's optimum a few steps settle the full problem.
        r = least_squares(&prob, &r.x, &lo, &hi, 10);
    }
    if !(r.ssr.is_finite() && r.x.iter().all(|v| v.is_finite())) {
        return Err(CoreError::Fit(format!(
            "the {} fit did not reach a finite answer on these data (forces up to {} on {}): \
             check the units of the columns and the band geometry",
            model.name(),
            crate::units::prefixed(force.iter().copied().fold(0.0, f64::max), "N", 3),
            crate::units::Unit::Area.show(scale)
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
        correlations: r.correlations,
    })
}

/// λ^(α−1) and λ^(−α/2−1), an Ogden term's two powers, from one exponential.
fn ogden_powers(alpha: f64, lambda: f64, ln_lambda: f64) -> (f64, f64) {
    let e = (alpha * ln_lambda).exp();
    (e / lambda, 1.0 / (lambda * e.sqrt()))
}
