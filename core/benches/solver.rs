//! Criterion benchmarks for the numbers the core issue names:
//! - the paper's four cases, derive + solve + verify (target: < 200 µs each);
//! - deriving a 20-link chain with 40 springs (target: < 50 ms);
//! - growth of derive and solve time with the number of links (5, 10, 20, 40);
//! - long world-sprung chains, derive + solve + verify at 8, 16, 32 and 64 links.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use poise_core::io::examples;
use poise_core::linkage::synth;
use poise_core::math::rng::Rng;
use poise_core::{DesignEquations, SolveOptions};

fn paper_cases(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper1_ex2");
    for case in 1..=4 {
        let p = examples::example(&format!("paper1-ex2-case{case}")).expect("bundled example");
        let design = p.design().expect("valid");
        let unknowns = p.unknowns().expect("valid");
        let opts = SolveOptions::default();
        g.bench_function(BenchmarkId::new("derive_solve_verify", case), |b| {
            b.iter(|| {
                let r = black_box(&design).solve(black_box(&unknowns), &opts).expect("solves");
                assert!(r.is_solved());
                r
            })
        });
    }
    g.finish();
}

/// 20 links, 40 springs between random link pairs (spanning up to 19 joints).
fn chain_20_40(c: &mut Criterion) {
    let l = synth::random_layout(20, 40, &mut Rng::new(3)).expect("valid layout");
    c.bench_function("derive_20_links_40_springs", |b| b.iter(|| DesignEquations::derive(black_box(&l))));
}

fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("scaling_complete_layout");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    for links in [5usize, 10, 20, 40] {
        let d = synth::complete_design(links, &mut Rng::new(links as u64)).expect("valid design");
        let unknowns = synth::distal_attachments(d.linkage());
        g.bench_function(BenchmarkId::new("derive", links), |b| {
            b.iter(|| DesignEquations::derive(black_box(d.linkage())))
        });
        let eqs = DesignEquations::derive(d.linkage());
        let opts = SolveOptions::default();
        g.bench_function(BenchmarkId::new("solve_verify", links), |b| {
            b.iter(|| {
                let r = poise_core::linkage::solve::solve(&eqs, black_box(&d), &unknowns, &opts).expect("solves");
                assert!(r.is_solved(), "{:?}", r.diagnosis());
                r
            })
        });
    }
    g.finish();
}

/// Long serial chains held by world springs (issue 10): derive + solve + verify, as `poise solve`
/// does it, at 8, 16, 32 and 64 links (targets, whole process: 32 links < 50 ms, 64 < 300 ms).
fn long_chains(c: &mut Criterion) {
    let mut g = c.benchmark_group("long_chain");
    g.sample_size(10).measurement_time(Duration::from_secs(4));
    for links in [8usize, 16, 32, 64] {
        let (d, unknowns) = synth::world_spring_chain(links, &mut Rng::new(links as u64)).expect("valid chain");
        let opts = SolveOptions::default();
        g.bench_function(BenchmarkId::new("derive_solve_verify", links), |b| {
            b.iter(|| black_box(&d).solve(black_box(&unknowns), &opts).expect("solves"))
        });
    }
    g.finish();
}

criterion_group!(benches, paper_cases, chain_20_40, scaling, long_chains);
criterion_main!(benches);
