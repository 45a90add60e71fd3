//! Criterion benchmarks for issue 16's outputs: the drawing (sheet, SVG, DXF) and the cut list
//! of the reference arm support (two subdivided springs, their workspace checks included), its
//! whole report, and a 20-link chain with 38 springs (drawing and report).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use poise_core::export;
use poise_core::{Balanced, Design, Linkage, Project};

fn chain() -> Project {
    let pairs: Vec<(usize, usize)> = (1..20).flat_map(|u| [(u, u + 1), (1, u + 1)]).collect();
    let linkage = Linkage::from_pairs(Some(20), &pairs).expect("a chain");
    let mut d = Design::new(linkage);
    // Every spring buildable (k > 0): the chain's joints coincide, so it balances as it is.
    for j in 1..=d.linkage().springs().len() {
        d.set(poise_core::Param::K(j), 100.0).expect("a stiffness");
    }
    Project::from_design("20-link chain", &d, &[])
}

fn bench(c: &mut Criterion) {
    let arm =
        Balanced::from_project(&poise_core::examples::example("arm-support").expect("bundled")).expect("balanced");
    let big = Balanced::from_project(&chain()).expect("balanced");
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
