//! Criterion benchmarks for the band issue's numbers:
//! - import of a 1 000 000-row export (target: < 1 s);
//! - an Ogden-3 fit of 100 000 points (target: < 200 ms).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use poise_core::bands::{
    hyperelastic::{Model, fit_hyperelastic},
    record::BandGeometry,
};
use poise_core::io::import::{ImportOptions, import_reader};

/// A tester-style export: blank line, names, units, quoted numbers, CRLF.
fn export(rows: usize) -> Vec<u8> {
    let mut s = String::with_capacity(rows * 32);
    s.push_str("\r\nTime,Extension,Force\r\n(s),(mm),(N)\r\n");
    for i in 0..rows {
        let t = i as f64 * 0.02;
        let x = 160.0 * (1.0 - (t / 2000.0 - 1.0).abs());
        s.push_str(&format!("\"{t:.4}\",\"{x:.4}\",\"{:.4}\"\r\n", 0.01 * x + 0.0001 * (i % 7) as f64));
    }
    s.into_bytes()
}

fn import(c: &mut Criterion) {
    let bytes = export(1_000_000);
    let mut g = c.benchmark_group("import");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("1M_rows", |b| {
        b.iter(|| {
            let t = import_reader(black_box(&bytes[..]), &ImportOptions::default()).expect("imports");
            assert_eq!(t.rows(), 1_000_000);
            t
        })
    });
    g.finish();
}

fn ogden3(c: &mut Criterion) {
    let geo = BandGeometry { length0_m: 0.088, area_m2: 26e-6, strands: 1 };
    let truth = [1.0e5, 1.3, 5.0e3, 5.0, -1.0e4, -2.0];
    let mut rng = poise_core::math::rng::Rng::new(5);
    let mut g0 = vec![0.0; 6];
    let lambda: Vec<f64> = (0..100_000).map(|i| 1.1 + 2.4 * i as f64 / 99_999.0).collect();
    let force: Vec<f64> = lambda
        .iter()
        .map(|l| geo.area_m2 * Model::Ogden3.stress(&truth, *l, l.ln(), &mut g0) * (1.0 + 0.002 * rng.normal()))
        .collect();
    let mut g = c.benchmark_group("fit");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("ogden3_100k_points", |b| {
        b.iter(|| {
            let f = fit_hyperelastic(Model::Ogden3, black_box(&lambda), black_box(&force), &geo).expect("fits");
            assert!(f.rms_rel_error < 0.003);
            f
        })
    });
    g.finish();
}

criterion_group!(benches, import, ogden3);
criterion_main!(benches);
