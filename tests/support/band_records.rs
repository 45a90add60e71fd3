//! Band records for the tests: the geometry the real exports are read with, and synthetic
//! records made from a known model.

#![allow(dead_code)]

use poise_core::bands::material::{FitSettings, Material};
use poise_core::bands::{
    hyperelastic::Model,
    record::{BandGeometry, TensileRecord},
};

pub const L0: f64 = 0.080;

/// The source gives no cross-section; 1 mm² makes the moduli per mm² of section.
pub const GEO: BandGeometry = BandGeometry { length0_m: L0, area_m2: 1e-6, strands: 1 };

/// A cyclic record from a known model: `cycles` load–unload cycles to `lmax`, softening
/// F_n = F(1 + A e^{−(n−1)/n_c}) on every branch, unloading at 80 % (hysteresis), and relative
/// Gaussian noise.
pub fn synthetic(
    model: Model,
    params: &[f64],
    cycles: usize,
    lmax: f64,
    soft: (f64, f64),
    noise: f64,
    seed: u64,
) -> TensileRecord {
    let mut rng = poise_core::math::rng::Rng::new(seed);
    let scale = GEO.strands as f64 * GEO.area_m2;
    let mut rec = TensileRecord::default();
    let per = 800;
    let mut t = 0.0;
    let mut g = vec![0.0; params.len()];
    for n in 0..cycles {
        let factor = 1.0 + soft.0 * (-(n as f64) / soft.1).exp();
        for k in 0..2 * per {
            let up = k < per;
            let s = if up { k as f64 / per as f64 } else { 2.0 - k as f64 / per as f64 };
            let l = 1.0 + (lmax - 1.0) * s;
            let f = scale * model.stress(params, l, l.ln(), &mut g) * factor * if up { 1.0 } else { 0.8 };
            rec.time_s.push(t);
            rec.length_m.push(L0 * l);
            rec.force_n.push(f * (1.0 + noise * rng.normal()));
            t += 0.05;
        }
    }
    rec
}

/// "band A": a neo-Hookean band (μ = 2 MPa per mm² of section) pulled once to 4 L0, not yet
/// fitted; ideal (F = k_zfls·L within 5 %) only from about 1.5 L0.
pub fn band_a() -> Material {
    Material {
        name: "band A".into(),
        source: "synthetic".into(),
        geometry: GEO,
        record: synthetic(Model::NeoHookean, &[2.0e6], 1, 4.0, (0.0, 1.0), 0.0, 1),
        settings: FitSettings { model: Model::NeoHookean, cycle: Some(1), ..Default::default() },
        result: None,
    }
}
