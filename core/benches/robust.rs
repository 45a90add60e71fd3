//! Criterion benchmarks for issue 14's numbers, on the reference arm support with both springs
//! made of bands of VHB 4910 fitted from the real export:
//! - one optimiser candidate: the followers (k1, ay2, bx2) re-solved and verified, then the
//!   stretch and clearance sweep over the searched workspace grid (target: < 2 ms);
//! - 2 000 Monte Carlo samples over the 625-pose workspace (target: < 2 s on 2 cores).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use poise_core::Param;
use poise_core::bands::material::{FitSettings, Material};
use poise_core::bands::record::BandGeometry;
use poise_core::robust::{CANDIDATE_ENERGY_POSES, Scenario, metrics::evaluate, size_bands, tolerance};

use poise_testdata as shared_data;

fn banded_arm() -> Scenario {
    let project = poise_core::examples::example("arm-support").expect("bundled");
    let path = shared_data::shared_data("vhb4910/loading-unloading_rate0.01_stretch3.0.csv");
    let geometry = BandGeometry { length0_m: 0.08, area_m2: 1e-5, strands: 1 };
    let m = Material::from_export("vhb4910", &path, geometry, FitSettings::default()).expect("fits");
    let sc = Scenario::from_balanced(&poise_core::Balanced::from_project(&project).expect("balanced")).expect("valid");
    let bands = (1..=2).map(|j| size_bands(&sc.design, &sc.workspace, j, &m, 0.05).expect("sized")).collect();
    sc.with_bands(vec![m], bands)
}

/// Issue 24: the tolerance analysis of Example 2, case 1 (solved), k1 ±10 % and ax1 ±0.5 mm
/// uniform, 2 000 samples over its 25 × 25 full-turn grid; with the sensitivity, worst case and
/// fans it always computes (the numpy peer in `tests/peers/` does the Monte Carlo alone).
fn tolerance_example2(c: &mut Criterion) {
    let project = poise_core::examples::example("paper1-ex2-case1").expect("bundled");
    let sc = Scenario::from_balanced(&poise_core::Balanced::from_project(&project).expect("balanced")).expect("valid");
    let d = &sc.design;
    use tolerance::Spread::{Absolute, Relative};
    let tols = vec![
        tolerance::Tolerance { param: Param::K(1), spread: Relative(0.10) },
        tolerance::Tolerance { param: d.linkage().parse_param("ax1").expect("valid"), spread: Absolute(0.0005) },
    ];
    let mut g = c.benchmark_group("robust");
    g.sample_size(20).measurement_time(Duration::from_secs(6));
    g.bench_function("tolerance_2000x625/paper1-ex2-case1", |b| {
        b.iter(|| {
            let r = tolerance::tolerance(&sc, &tols, &tolerance::ToleranceOptions::default()).expect("runs");
            assert_eq!(r.samples * r.poses, 2000 * 625);
            r
        })
    });
    g.finish();
}

fn robust(c: &mut Criterion) {
    let sc = banded_arm();
    let d = sc.design.clone();
    let followers = ["k1", "ay2", "bx2"].iter().map(|n| d.linkage().parse_param(n).expect("valid")).collect();
    let sc = sc.with_followers(followers).expect("valid");
    let search = sc.workspace_with_steps(6);
    let mut g = c.benchmark_group("robust");
    let mut i = 0usize;
    g.bench_function("optimise_candidate/arm-support", |b| {
        b.iter(|| {
            i = (i + 1) % 16;
            let mut cand = d.clone();
            cand.set(Param::Ay(1), 0.08 + 0.002 * i as f64).expect("valid");
            let solved = sc.balanced(black_box(&cand), CANDIDATE_ENERGY_POSES, 4).expect("solves");
            evaluate(&sc, &solved, &search).expect("evaluates")
        })
    });
    // The optimiser's re-check of a candidate on the project's own 25 × 25 grid: the metrics
    // alone (issue 24: on the workspace kernel).
    g.bench_function("metrics_625/arm-support-banded", |b| {
        b.iter(|| evaluate(&sc, black_box(&d), &sc.workspace).expect("evaluates"))
    });
    let tol = |n: &str, spread| tolerance::Tolerance { param: d.linkage().parse_param(n).expect("valid"), spread };
    use tolerance::Spread::{Absolute, Relative};
    let tols = vec![
        tol("ax1", Absolute(0.001)),
        tol("bx1", Absolute(0.001)),
        tol("k1", Relative(0.05)),
        tol("m3", Relative(0.10)),
    ];
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("monte_carlo_2000x625/arm-support", |b| {
        b.iter(|| {
            let r = tolerance::tolerance(&sc, &tols, &tolerance::ToleranceOptions::default()).expect("runs");
            assert_eq!(r.samples * r.poses, 2000 * 625);
            r
        })
    });
    g.finish();
}

/// Issue 15: identifying 4 parameters (d, k, s2 and the rig's m_s: d and m_s are confounded, a
/// constant offset of the elbow force each, which the identification must find) from the 240 rows
/// of the sample rig table (360 forces) (target: < 20 ms); and d, k with a friction force per
/// set (14 unknowns).
fn identify(c: &mut Criterion) {
    use poise_core::arm::identify::{IdentifyOptions, Target, identify};
    let p = poise_core::examples::example("arm-support").expect("bundled");
    let spec = p.arm.expect("an arm");
    let (arm, rig) = (spec.design().expect("valid"), spec.rig.expect("a rig"));
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets/rig-sample-raw.csv");
    let table = poise_core::io::import::import_file(&path, &Default::default()).expect("imports");
    let (_, points) = poise_core::arm::rig::rig_points(&table).expect("rig points");
    assert_eq!(points.len(), 240);
    let targets: Vec<Target> = ["d", "k", "s2", "ms"].iter().map(|n| Target::parse(n).expect("valid")).collect();
    c.bench_function("identify/4_params_240_readings", |b| {
        b.iter(|| identify(black_box(&arm), &rig, &points, &targets, &IdentifyOptions::default()).expect("identifies"))
    });
    let two: Vec<Target> = ["d", "k"].iter().map(|n| Target::parse(n).expect("valid")).collect();
    c.bench_function("identify/d_k_and_12_frictions_240_readings", |b| {
        b.iter(|| {
            identify(black_box(&arm), &rig, &points, &two, &IdentifyOptions { friction: true, ..Default::default() })
                .expect("identifies")
        })
    });
}

/// Issue 24: the workspace kernel alone, the residual torques of the banded arm support at its
/// 625 poses (both springs through the Ogden-3 law; with spring 2's stretches kept, as a Monte
/// Carlo sample that moves spring 1 only has them), and of its zero-free-length design.
fn kernel(c: &mut Criterion) {
    use poise_core::robust::kernel::{BandLaw, Bulk, PoseTable, TrigLaw};
    let sc = banded_arm();
    let joints = sc.design.linkage().links() - 1;
    let table = PoseTable::new(&sc.workspace.poses(joints), joints);
    let laws: Vec<Option<BandLaw>> =
        sc.spring_bands.iter().map(|b| BandLaw::of(&sc.materials[0], b.bands, b.mount_offset_m)).collect();
    let banded = TrigLaw::new(&sc.design, &laws);
    let zfl = TrigLaw::new(&sc.design, &[]);
    let (mut bulk, mut tau) = (Bulk::default(), Vec::new());
    let mut g = c.benchmark_group("kernel");
    g.bench_function("torques_625/arm-support-banded", |b| {
        b.iter(|| {
            banded.torques_all(black_box(&table), &mut bulk, &mut tau);
            tau[0][7]
        })
    });
    // As the Monte Carlo has it when a sample moves spring 1 only: spring 2's stretches kept.
    let kept = banded.keep(&table);
    let mut d = sc.design.clone();
    let ax1 = d.linkage().parse_param("ax1").expect("valid");
    d.set(ax1, d.get(ax1) + 0.001).expect("settable");
    let moved = TrigLaw::new(&d, &laws);
    assert_eq!(moved.kept_springs(&table, &kept), vec![2]);
    g.bench_function("torques_625/arm-support-banded-spring2-kept", |b| {
        b.iter(|| {
            moved.torques_all_kept(black_box(&table), &kept, &mut bulk, &mut tau);
            tau[0][7]
        })
    });
    g.bench_function("torques_625/arm-support-zfl", |b| {
        b.iter(|| {
            zfl.torques_all(black_box(&table), &mut bulk, &mut tau);
            tau[0][7]
        })
    });
    g.finish();
}

criterion_group!(benches, tolerance_example2, robust, identify, kernel);
criterion_main!(benches);
