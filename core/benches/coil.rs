//! Criterion benchmark for issue 25: sizing a steel spring over all standard wire diameters
//! (target: < 5 ms), for the reference arm support's k1 = 320 N/m over an |AB| of 60–300 mm (a
//! range chosen for the benchmark), each diameter at 201 indices from 4 to 12.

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

criterion_group!(benches, sizing);
criterion_main!(benches);
