//! Criterion benchmark for issue 26: a cohort of 10 000 generated patients (sex, body mass,
//! measured upper arm and forearm, hand estimated, a mass factor) checked against the bundled
//! arm support's frame (target: < 1 s): from the CSV text, and the check alone.

use std::collections::BTreeMap;
use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use poise_core::arm::cohort::{Cohort, check};
use poise_core::arm::patient::{AdjustPair, travel};

/// `n` patients as a CSV, deterministic.
fn table(n: usize) -> String {
    let mut rng = poise_core::math::rng::Rng::new(26);
    let mut csv = String::from("id,sex,body mass (kg),upper arm (mm),forearm (mm),mass factor\n");
    for i in 0..n {
        let m = rng.range(15.0, 90.0);
        let s = (m / 70.0f64).cbrt();
        let sex = if rng.range(0.0, 1.0) < 0.8 { "m" } else { "f" };
        csv.push_str(&format!(
            "P{i},{sex},{m:.2},{:.1},{:.1},{:.2}\n",
            281.7 * s * rng.range(0.9, 1.1),
            268.9 * s * rng.range(0.9, 1.1),
            rng.range(0.8, 1.3)
        ));
    }
    csv
}

fn cohort(c: &mut Criterion) {
    let p = poise_core::examples::example("arm-support").expect("bundled");
    let arm = p.arm.as_ref().expect("an arm support").design().expect("its arm");
    let l3 = p.design().expect("its design").get(poise_core::Param::L(3));
    let pair = AdjustPair::default();
    let given: BTreeMap<String, [f64; 2]> = [("d".to_string(), [0.01, 0.05]), ("b".to_string(), [0.0, 0.1])].into();
    let (tr, _) = travel(&arm, l3, pair, &given).expect("travel");
    let text = table(10_000);
    c.bench_function("cohort/10000_from_csv", |b| {
        b.iter(|| {
            let cohort = Cohort::from_reader(black_box(text.as_bytes()), "bench").expect("reads");
            check(&arm, &[], &cohort, pair, &tr).expect("checks")
        })
    });
    let cohort = Cohort::from_reader(text.as_bytes(), "bench").expect("reads");
    c.bench_function("cohort/10000_check", |b| {
        b.iter(|| check(&arm, &[], black_box(&cohort), pair, &tr).expect("checks"))
    });
}

criterion_group!(benches, cohort);
criterion_main!(benches);
