//! Criterion benchmark for issue 25: sizing a steel spring over all standard wire diameters
//! (target: < 5 ms), for the reference arm support's k1 = 320 N/m over an |AB| of 60–300 mm (a
//! range chosen for the benchmark), each diameter at 201 indices from 4 to 12; and a catalogue
//! of 10 000 stock springs (the sample's 208 rows repeated with their rate and lengths scaled,
//! as a CSV text) imported and searched for the arm support's k1 over its workspace's |AB| of
//! 231–356 mm (target: < 50 ms), and the search alone.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use poise_core::coil::{Rank, SizeRequest, Wire, size};

fn sizing(c: &mut Criterion) {
    let req = SizeRequest {
        k_n_per_m: 320.0,
        ab_range_m: [0.06, 0.30],
        wire: Wire::find("music-wire", &[]).expect("bundled"),
        index_range: [4.0, 12.0],
        max_utilisation: 1.0,
        rank: Rank::Mass,
    };
    c.bench_function("coil/size_all_standard_wires", |b| b.iter(|| size(black_box(&req)).expect("sizes")));
}

/// The sample catalogue grown to `rows` rows: each repeat of its rows scaled a little, so the
/// rows differ (part numbers too).
fn big_catalogue(rows: usize) -> String {
    let sample = poise_core::coil::catalogue::SAMPLE;
    let mut lines = sample.lines().filter(|l| !l.starts_with('#'));
    let header = lines.next().expect("a header");
    let body: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let mut out = format!("{header}\n");
    for i in 0..rows {
        let r = &body[i % body.len()];
        let f = 1.0 + 0.01 * (i / body.len()) as f64;
        let num = |j: usize| r[j].parse::<f64>().expect("a number");
        out.push_str(&format!(
            "{}-{i},{:.4},{:.2},{:.1},{:.1},{:.1},{},{},{}\n",
            r[0],
            num(1) * f,
            num(2),
            num(3) * f,
            num(4) * f,
            num(5),
            r[6],
            r[7],
            r[8]
        ));
    }
    out
}

fn catalogue(c: &mut Criterion) {
    use poise_core::coil::catalogue::{Catalogue, StockRequest, search};
    let text = big_catalogue(10_000);
    let req = StockRequest {
        k_n_per_m: 320.0,
        ab_range_m: [0.231, 0.356],
        max_parallel: 4,
        max_utilisation: 1.0,
        rank: Rank::Mass,
        wire: Wire::find("music-wire", &[]).expect("bundled"),
        extra_wires: Vec::new(),
    };
    let cat = Catalogue::from_reader(text.as_bytes(), "bench", &[]).expect("reads");
    assert_eq!(cat.springs.len(), 10_000);
    assert!(!search(&cat, &req).expect("searches").is_empty());
    c.bench_function("coil/catalogue_10000_import_and_search", |b| {
        b.iter(|| {
            let cat = Catalogue::from_reader(black_box(text.as_bytes()), "bench", &[]).expect("reads");
            search(&cat, &req).expect("searches").len()
        })
    });
    c.bench_function("coil/catalogue_10000_search", |b| {
        b.iter(|| search(black_box(&cat), &req).expect("searches").len())
    });
}

criterion_group!(benches, sizing, catalogue);
criterion_main!(benches);
