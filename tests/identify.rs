//! From the rig back to the design (issue 15): identification on readings generated here from
//! the model with known deviations, friction, noise and the scales' resolution.

#![allow(clippy::unwrap_used, clippy::panic)]

use poise_core::arm::design::{ArmDesign, ArmParam, Rig};
use poise_core::arm::identify::{IdentifyOptions, Target, identify};
use poise_core::arm::rig::{RigPoint, rig_points, supplied_forces};

fn reference() -> (ArmDesign, Rig) {
    let p = poise_core::examples::example("arm-support").unwrap();
    let spec = p.arm.unwrap();
    (spec.design().unwrap(), spec.rig.unwrap())
}

fn asset(name: &str) -> Vec<RigPoint> {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets").join(name);
    let t = poise_core::io::import::import_file(&path, &Default::default()).unwrap();
    rig_points(&t).unwrap().1
}

fn targets(names: &[&str]) -> Vec<Target> {
    names.iter().map(|n| Target::parse(n).unwrap()).collect()
}

/// Splitmix64 and Box–Muller: the test's own noise.
struct Noise(u64);

impl Noise {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (((z ^ (z >> 31)) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        (-2.0 * self.unit().ln()).sqrt() * (2.0 * std::f64::consts::PI * self.unit()).cos()
    }
}

/// The readings of `truth` at the protocol's poses: friction (low down, high up), Gaussian
/// noise σ = 0.25 N, then the scales' 0.5 N resolution.
fn readings(truth: &ArmDesign, rig: &Rig, protocol: &[RigPoint], friction_n: f64, seed: u64) -> Vec<RigPoint> {
    let mut noise = Noise(seed);
    protocol
        .iter()
        .map(|p| {
            let (fa, fb1, fb2) = supplied_forces(truth, rig, p.phi1_deg, p.phi3_deg, &[], &[]).unwrap();
            let dir = if p.sequence.starts_with('U') { 1.0 } else { -1.0 };
            let mut read = |f: f64| ((f + dir * friction_n + 0.25 * noise.normal()) / 0.5).round() * 0.5;
            let mut q = p.clone();
            if p.kind == 'A' {
                q.f_elbow_n = read(fa);
            } else {
                q.f_elbow_n = read(fb1);
                q.f_wrist_n = p.f_wrist_n.map(|_| read(fb2));
            }
            q
        })
        .collect()
}

/// The bundled sample tables (generated from the reference design with ±0.4 N friction, noise and
/// the 0.5 N resolution, no parameter deviations): d and k identify to the design's within their
/// intervals, the friction to 0.4 N; both conventions give the same answer.
#[test]
fn the_sample_tables_identify_to_the_design_they_were_generated_from_in_both_conventions() {
    let (arm, rig) = reference();
    let opts = IdentifyOptions { friction: true };
    let raw = identify(&arm, &rig, &asset("rig-sample-raw.csv"), &targets(&["d", "k"]), &opts).unwrap();
    let paper = identify(&arm, &rig, &asset("rig-sample-paper-states.csv"), &targets(&["d", "k"]), &opts).unwrap();
    for n in ["d", "k"] {
        let (a, b) = (raw.parameters[n].value.unwrap(), paper.parameters[n].value.unwrap());
        assert!((a - b).abs() <= 1e-9 * a.abs(), "{n}: {a} vs {b}");
        let ci = raw.parameters[n].ci95.unwrap();
        let truth = if n == "d" { arm.get(ArmParam::D) } else { arm.get(ArmParam::K) };
        assert!(ci[0] <= truth && truth <= ci[1], "{n}: {truth} outside {ci:?}");
    }
    assert_eq!(raw.rank, 2 + raw.friction_n.as_ref().unwrap().len());
    assert!(raw.confounded.is_empty());
    for f in raw.friction_n.as_ref().unwrap() {
        assert!((f.value - 0.4).abs() < 4.0 * f.std_error + 0.05, "friction {} ± {}", f.value, f.std_error);
    }
    assert!(raw.rms_after_n < raw.rms_before_n);
    println!(
        "sample tables: d {:?}, k {:?}, rms {} -> {}",
        raw.parameters["d"], raw.parameters["k"], raw.rms_before_n, raw.rms_after_n
    );
}

/// A prototype built with d 4 mm high and k 3 % low: over 20 seeded repetitions the identified
/// values lie within their 95 % intervals at least 90 % of the time, and the adjustment that
/// re-balances it is Δd ≈ −4 mm (with k as built).
#[test]
fn identified_values_lie_within_their_intervals_and_the_adjustment_rebalances() {
    let (arm, rig) = reference();
    let protocol = asset("rig-sample-raw.csv");
    let mut truth = arm.clone();
    truth.set(ArmParam::D, arm.get(ArmParam::D) + 0.004).unwrap();
    truth.set(ArmParam::K, arm.get(ArmParam::K) * 0.97).unwrap();
    let opts = IdentifyOptions { friction: true };
    let (mut hits, mut events) = (0, 0);
    for seed in 1..=20u64 {
        let pts = readings(&truth, &rig, &protocol, 0.4, seed);
        let r = identify(&arm, &rig, &pts, &targets(&["d", "k"]), &opts).unwrap();
        for (n, t) in [("d", truth.get(ArmParam::D)), ("k", truth.get(ArmParam::K))] {
            let ci = r.parameters[n].ci95.unwrap();
            events += 1;
            hits += usize::from(ci[0] <= t && t <= ci[1]);
        }
        if seed == 1 {
            // The built prototype needs k·d back: with k 3 % low, d must rise again by ≈ 3 %
            // of the lift less the 4 mm it is high.
            let need_d = arm.get(ArmParam::K) * arm.get(ArmParam::D) / truth.get(ArmParam::K);
            let expect_mm = (need_d - truth.get(ArmParam::D)) * 1e3;
            let got = r.adjustment.d_mm.unwrap();
            assert!((got - expect_mm).abs() < 1.0, "Δd {got} mm vs {expect_mm} mm");
            assert!(r.rms_after_n < 0.5, "{}", r.rms_after_n);
        }
    }
    assert!(hits * 10 >= events * 9, "{hits} of {events} intervals hold the truth");
}

/// b and c enter the rig forces only as b·c: fitted together they are reported as confounded,
/// with their combination, and neither separate value is given; a parameter the readings do not
/// depend on at all (m1 here) is not reported as known either.
#[test]
fn confounded_parameters_are_named_and_their_combination_fitted() {
    let (arm, rig) = reference();
    let protocol = asset("rig-sample-raw.csv");
    let mut truth = arm.clone();
    truth.set(ArmParam::B, arm.get(ArmParam::B) * 1.05).unwrap();
    let pts = readings(&truth, &rig, &protocol, 0.0, 7);
    let r = identify(&arm, &rig, &pts, &targets(&["b", "c"]), &IdentifyOptions::default()).unwrap();
    assert_eq!(r.rank, 1);
    assert_eq!(r.confounded, vec![vec!["b".to_string(), "c".to_string()]]);
    assert!(r.parameters["b"].value.is_none() && r.parameters["c"].value.is_none());
    let combo = &r.combinations[0];
    assert_eq!(combo.expr, "b*c");
    let bc = truth.get(ArmParam::B) * truth.get(ArmParam::C);
    assert!((combo.value - bc).abs() < 0.02 * bc, "{} vs {bc}", combo.value);
    let r = identify(&arm, &rig, &pts, &targets(&["b", "m1"]), &IdentifyOptions::default()).unwrap();
    assert_eq!(r.confounded, vec![vec!["m1".to_string()]]);
    assert!(r.parameters["b"].value.is_some());
    assert!(r.parameters["m1"].value.is_none());
    assert!(identify(&arm, &rig, &pts, &[], &IdentifyOptions::default()).is_err());
    assert!(Target::parse("alpha").is_err());
}

/// The thesis's knot: the top spring's world attachment rides higher at small elevations (here
/// 8 mm per radian from the horizontal). With the orientation option the shift is identified
/// within its interval, with d and k; without it, the fit is worse.
#[test]
fn an_attachment_that_moves_with_the_elevation_is_identified() {
    use poise_core::Param;
    use poise_core::arm::rig::{forces_from_torques, linkage_pose};
    let (arm, rig) = reference();
    let protocol = asset("rig-sample-raw.csv");
    let a_true = 0.008;
    let (nominal, _) = arm.as_linkage().unwrap();
    let mut noise = Noise(11);
    let pts: Vec<RigPoint> = protocol
        .iter()
        .map(|p| {
            let force = |phi3: f64| {
                let mut d = nominal.clone();
                let y = nominal.get(Param::Ay(1)) + a_true * (std::f64::consts::FRAC_PI_2 - phi3.to_radians());
                d.set(Param::Ay(1), y).unwrap();
                let t = d
                    .spring_torques_with(&linkage_pose(p.phi1_deg, phi3), |j, l| Ok::<f64, ()>(d.get(Param::K(j)) * l))
                    .unwrap();
                forces_from_torques(&arm, &rig, p.phi1_deg, phi3, t[0], t[1])
            };
            let f = if (p.phi1_deg + p.phi3_deg).to_radians().sin().abs() < 1e-9 {
                let (a, b) = (force(p.phi3_deg - 0.05), force(p.phi3_deg + 0.05));
                ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0, (a.2 + b.2) / 2.0)
            } else {
                force(p.phi3_deg)
            };
            let dir = if p.sequence.starts_with('U') { 1.0 } else { -1.0 };
            let mut read = |x: f64| ((x + dir * 0.4 + 0.25 * noise.normal()) / 0.5).round() * 0.5;
            let mut q = p.clone();
            if p.kind == 'A' {
                q.f_elbow_n = read(f.0);
            } else {
                q.f_elbow_n = read(f.1);
                q.f_wrist_n = p.f_wrist_n.map(|_| read(f.2));
            }
            q
        })
        .collect();
    let opts = IdentifyOptions { friction: true };
    let with = identify(&arm, &rig, &pts, &targets(&["d", "k", "shift_top"]), &opts).unwrap();
    let e = &with.parameters["shift_top"];
    let ci = e.ci95.unwrap();
    assert!(ci[0] <= a_true && a_true <= ci[1], "shift {:?} vs {a_true}", e);
    let without = identify(&arm, &rig, &pts, &targets(&["d", "k"]), &opts).unwrap();
    assert!(with.rms_after_n < without.rms_after_n, "{} vs {}", with.rms_after_n, without.rms_after_n);
}
