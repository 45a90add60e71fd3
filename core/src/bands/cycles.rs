//! What a band does over its cycles: softening from cycle to cycle, and stress relaxation (or
//! creep) in hold segments as a Prony series.

use serde::{Deserialize, Serialize};

use crate::bands::record::Segment;
use crate::bands::record::SegmentKind;
use crate::math::lsq::{Residuals, least_squares};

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

impl Softening {
    /// The fitted law at cycle `n` (1-based, real for a smooth curve): F_∞ (1 + A·e^{−(n−1)/n_c}).
    pub fn force_at_cycle_n(&self, n: f64) -> f64 {
        self.f_inf_n * (1.0 + self.a * (-(n - 1.0) / self.n_c).exp())
    }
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
        let c = crate::math::lsq::linear_least_squares(&a, &y)?;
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
pub(crate) fn force_hold(time_s: &[f64], force: &[f64]) -> Option<(usize, usize)> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_softening_law_starts_at_one_plus_a_and_settles_at_f_inf() {
        let s = Softening {
            reference_stretch: 2.0,
            force_per_cycle_n: vec![],
            f_inf_n: 10.0,
            a: 0.2,
            n_c: 1.5,
            steady_state_factor: 1.0,
            cycles_to_steady: 1,
            curve_ratio_per_cycle: vec![],
            curve_a: f64::NAN,
            curve_n_c: f64::NAN,
        };
        assert!((s.force_at_cycle_n(1.0) - 12.0).abs() < 1e-12);
        assert!((s.force_at_cycle_n(2.5) - 10.0 * (1.0 + 0.2 * (-1.0f64).exp())).abs() < 1e-12);
        assert!((s.force_at_cycle_n(1e3) - 10.0).abs() < 1e-12);
    }
}
