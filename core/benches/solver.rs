//! Criterion benchmarks for the numbers the core issue names:
//! - the paper's four cases, derive + solve + verify (target: < 200 µs each);
//! - deriving a 20-link chain with 40 springs (target: < 50 ms);
//! - growth of derive and solve time with the number of links (5, 10, 20, 40);
//! - long world-sprung chains, derive + solve + verify at 8, 16, 32 and 64 links;
//! - the design space: closed-form relations of Example 2, growth to 12 links.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use poise_core::io::examples;
use poise_core::linkage::synth;
use poise_core::math::rng::Rng;
use poise_core::{Design, DesignEquations, Param, SolveOptions};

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

/// Issue 13: closed-form relations for Example 2 (target < 5 ms) and growing a balanced linkage
/// from one link to 12 moving links with the building block (target < 50 ms), each step verified
/// by the energy check.
fn design_space(c: &mut Criterion) {
    use poise_core::linkage::grow::{NewLink, grow};
    use poise_core::linkage::locus::LocusPoint;
    use poise_core::linkage::relations::relations;
    use poise_core::linkage::track::Tracker;
    let d = examples::example("paper1-ex2-case4").expect("bundled and valid").design().expect("bundled and valid");
    let eqs = DesignEquations::derive(d.linkage());
    let unknowns: Vec<Param> = ["ax1", "bx1", "by1", "bx2", "by2", "k1"]
        .iter()
        .map(|n| d.linkage().parse_param(n).expect("bundled and valid"))
        .collect();
    let mut g = c.benchmark_group("design_space");
    g.bench_function("relations/paper1-ex2", |b| {
        b.iter(|| relations(black_box(&eqs), &unknowns, &[]).expect("closed form"))
    });
    let mut start = Design::new(poise_core::Linkage::from_pairs(None, &[(1, 2)]).expect("bundled and valid"));
    for (p, v) in
        [(Param::L(2), 0.3), (Param::M(2), 1.0), (Param::Sx(2), 0.15), (Param::K(1), 200.0), (Param::Bx(1), 0.3)]
    {
        start.set(p, v).expect("bundled and valid");
    }
    let start = start.solve(&[Param::Ax(1), Param::Ay(1)], &SolveOptions::default()).expect("bundled and valid").design;
    g.bench_function("grow_to_12_links_verified", |b| {
        b.iter(|| {
            let mut d = start.clone();
            while d.linkage().links() < 13 {
                d = grow(&d, 1, NewLink { length_m: 0.2, mass_kg: 0.5, com_m: [0.1, 0.01] }, 0.5)
                    .expect("bundled and valid");
                assert!(d.energy_check().balanced);
            }
            d
        })
    });
    // The locus of A1 in Example 2 (k1 and the springs' other attachments following): a curve
    // traced by continuation, every position solved and verified.
    let mut solved = d.clone();
    solved = solved.solve(&unknowns, &SolveOptions::default()).expect("solves").design;
    let follow = [Param::K(1), Param::Bx(1), Param::By(1), Param::Bx(2), Param::By(2)];
    g.bench_function("locus_curve/paper1-ex2-A1", |b| {
        b.iter(|| {
            let l = poise_core::linkage::locus::locus_with_step(&solved, LocusPoint::A(1), &follow, 0.3, 0.0015)
                .expect("a curve");
            assert!(l.points.len() >= 200, "{} points: {:?}", l.points.len(), l.notes);
            l
        })
    });
    // One keep-balanced drag step of the arm support: A1 moved by a millimetre-sized frame step
    // along its locus with the springs' other parameters following, warm-started from the last
    // frame's design, verified (equations and the energy check).
    let arm = examples::example("arm-support").expect("bundled").design().expect("bundled and valid");
    let follow: Vec<Param> = ["k1", "k2", "bx1", "by1", "bx2", "by2"]
        .iter()
        .map(|n| arm.linkage().parse_param(n).expect("bundled and valid"))
        .collect();
    let tracker = Tracker::new(&arm, LocusPoint::A(1), &follow).expect("valid followers");
    let a1 = [arm.get(Param::Ax(1)), arm.get(Param::Ay(1))];
    let mut frame = 0usize;
    g.bench_function("keep_balanced_step/arm-support-A1", |b| {
        b.iter(|| {
            frame = (frame + 1) % 20;
            // Off the locus in x (the pointer is never exactly on it): the step projects.
            let target = [a1[0] + 0.001, a1[1] + 0.0005 * frame as f64];
            let s = tracker.step(black_box(&arm), target).expect("balanced");
            assert!(s.position_m[1].is_finite());
            s
        })
    });
    g.finish();
}

criterion_group!(benches, paper_cases, chain_20_40, scaling, long_chains, design_space);
criterion_main!(benches);
