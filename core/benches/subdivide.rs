//! Criterion benchmarks for the subdivision issue (no target named; figures in the README):
//! - the reference arm support's two subdivided springs checked over their 625-pose workspace
//!   (floating links in equilibrium at every pose, lengths, clearance, equivalence);
//! - the equivalence check of a composed tree (X of V of hollow rings, 48 springs, 200 motions).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use poise_core::subdivision::scheme::{Body, Element, Scheme, build, verify};
use poise_core::subdivision::spec::analyse;

fn workspace(c: &mut Criterion) {
    let p = poise_core::io::examples::example("arm-support").expect("bundled");
    let d = p.design().expect("valid");
    let ws = p.workspace.clone().expect("a workspace");
    let mut g = c.benchmark_group("subdivision_workspace");
    for spec in &p.subdivisions {
        g.bench_function(format!("arm_spring_{}", spec.spring), |b| {
            b.iter(|| analyse(&d, black_box(spec), &p.limbs, &ws, p.stock(), None).expect("analyses"))
        });
    }
    g.finish();
}

fn composed(c: &mut Criterion) {
    let top = Element { p: [0.0; 3], q: [0.3, 0.2, 0.1], k: 500.0, p_body: Body::Fixed, q_body: Body::Moving };
    let levels = [
        Scheme::X { ratio: 0.4, offset: 0.05, far_offset: None, plane_rad: 0.0 },
        Scheme::V { ratio: 0.3, offset: 0.03, plane_rad: 0.0 },
        Scheme::Hollow { ring: 6, radius: 0.02, p_radius: 0.0 },
    ];
    let tree = build(top, &levels).expect("builds");
    c.bench_function("verify_x_v_hollow_48_springs_200_motions", |b| {
        b.iter(|| verify(black_box(&tree), 200, 7).expect("verifies"))
    });
}

criterion_group!(benches, workspace, composed);
criterion_main!(benches);
