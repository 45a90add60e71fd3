//! Criterion benchmarks for issue 16's outputs: the drawing (sheet, SVG, DXF) and the cut list
//! of the reference arm support (two subdivided springs, their workspace checks included), its
//! whole report, and a 20-link chain with 38 springs (drawing and report).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use poise_core::export;
use poise_core::{Design, Linkage, Project};

fn chain() -> Project {
    let pairs: Vec<(usize, usize)> = (1..20).flat_map(|u| [(u, u + 1), (1, u + 1)]).collect();
    let linkage = Linkage::from_pairs(Some(20), &pairs).expect("a chain");
    Project::from_design("20-link chain", &Design::new(linkage), &[])
}

fn bench(c: &mut Criterion) {
    let arm = poise_core::examples::example("arm-support").expect("bundled");
    let big = chain();
    let mut g = c.benchmark_group("export");
    g.measurement_time(Duration::from_secs(8));
    g.bench_function("arm_support_sheet_svg_dxf", |b| {
        b.iter(|| {
            let s = export::sheet(black_box(&arm), None, "2026-12-15").expect("sheet");
            (export::svg::to_svg(&s).len(), export::dxf::to_dxf(&s).expect("dxf").len())
        })
    });
    g.bench_function("arm_support_cut_list", |b| b.iter(|| export::bom::bom(black_box(&arm)).expect("bom")));
    g.bench_function("arm_support_report", |b| {
        b.iter(|| export::report::report(black_box(&arm), &Default::default()).expect("report").len())
    });
    g.bench_function("chain_20_links_sheet_svg_dxf", |b| {
        b.iter(|| {
            let s = export::sheet(black_box(&big), None, "").expect("sheet");
            (export::svg::to_svg(&s).len(), export::dxf::to_dxf(&s).expect("dxf").len())
        })
    });
    g.sample_size(10);
    g.bench_function("chain_20_links_report", |b| {
        b.iter(|| export::report::report(black_box(&big), &Default::default()).expect("report").len())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
