//! What the Bands tab and the design report plot of a material, computed once from it: the
//! loading branches per cycle, the fitted curve and its residuals, the softening per cycle, and
//! force against length with the zero-free-length line and its range.

use crate::bands::material::Material;
use crate::bands::record::SegmentKind;

/// What the plots show: computed from the material, then drawn (by the workbench or the report).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct BandPlots {
    /// Loading branches per cycle: (cycle, points (λ, F)).
    pub branches: Vec<(usize, Vec<[f64; 2]>)>,
    pub curve: Vec<[f64; 2]>,
    pub residuals: Vec<[f64; 2]>,
    pub softening: Vec<[f64; 2]>,
    pub softening_fit: Vec<[f64; 2]>,
    /// Force against length, the zero-free-length line and its range.
    pub force_length: Vec<[f64; 2]>,
    pub zfls_line: Vec<[f64; 2]>,
    pub zfls_range: Option<[f64; 2]>,
}

/// At most this many points per plotted series.
const MAX_POINTS: usize = 1500;

/// Every k-th point, so that at most `MAX_POINTS` remain.
pub fn thin<T: Copy>(v: &[T]) -> Vec<T> {
    let step = v.len().div_ceil(MAX_POINTS).max(1);
    v.iter().step_by(step).copied().collect()
}

impl BandPlots {
    pub fn of(m: &Material) -> BandPlots {
        let Some(c) = &m.result else { return BandPlots::default() };
        let l0 = m.geometry.length0_m;
        let scale = m.geometry.strands as f64 * m.geometry.area_m2;
        let rec = &m.record;
        let mut out = BandPlots::default();
        for s in c.segments.iter().filter(|s| s.kind == SegmentKind::Loading) {
            let pts: Vec<[f64; 2]> = (s.start..s.end).map(|i| [rec.length_m[i] / l0, rec.force_n[i]]).collect();
            out.branches.push((s.cycle, thin(&pts)));
        }
        let [lo, hi] = c.fit.stretch_range;
        out.curve = c.fit.curve(lo, hi, 200, scale);
        let fitted: Vec<(f64, f64)> = out
            .branches
            .iter()
            .flat_map(|b| b.1.iter())
            .filter(|p| p[0] >= lo && p[0] <= hi && p[1] > 0.0)
            .map(|p| (p[0], p[1]))
            .collect();
        let (fl, ff): (Vec<f64>, Vec<f64>) = fitted.into_iter().unzip();
        out.residuals = fl.iter().zip(c.fit.relative_errors(&fl, &ff, scale)).map(|(l, e)| [*l, 100.0 * e]).collect();
        if let Some(s) = &c.softening {
            out.softening = s.force_per_cycle_n.iter().enumerate().map(|(i, f)| [(i + 1) as f64, *f]).collect();
            let n = s.force_per_cycle_n.len().max(2) as f64;
            out.softening_fit = (0..=50)
                .map(|k| {
                    let x = 1.0 + (n - 1.0) * k as f64 / 50.0;
                    [x, s.force_at_cycle_n(x)]
                })
                .collect();
        }
        out.force_length = out.branches.iter().flat_map(|b| b.1.iter()).map(|p| [p[0] * l0, p[1]]).collect();
        out.force_length = thin(&out.force_length);
        if let Some(z) = &c.zfls {
            let lmax = out.force_length.iter().map(|p| p[0]).fold(0.0, f64::max);
            out.zfls_line = vec![[0.0, 0.0], [lmax, z.zfls_k * lmax]];
            out.zfls_range = Some(z.range);
        }
        out
    }
}

/// The fitted curve as CSV: stretch, length (m), force (N).
pub fn curve_csv(m: &Material) -> Option<String> {
    let c = m.result.as_ref()?;
    let scale = m.geometry.strands as f64 * m.geometry.area_m2;
    let mut s = String::from("stretch,length_m,force_N\n");
    for p in c.fit.curve(c.fit.stretch_range[0], c.fit.stretch_range[1], 201, scale) {
        s.push_str(&format!("{},{},{}\n", p[0], p[0] * m.geometry.length0_m, p[1]));
    }
    Some(s)
}
