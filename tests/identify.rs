//! From the rig back to the design (issue 15): identification on readings generated here from
//! the model with known deviations, friction, noise and the scales' resolution.

#![allow(clippy::unwrap_used, clippy::panic)]

use poise_core::arm::design::{ArmDesign, ArmParam, Rig};
use poise_core::arm::identify::{IdentifyOptions, Target, identify};
use poise_core::arm::rig::{RigPoint, SpringLaws, rig_points, supplied_forces};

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
    read_protocol(protocol, friction_n, seed, |phi1, phi3| {
        supplied_forces(truth, rig, phi1, phi3, &SpringLaws::ideal()).unwrap()
    })
}

/// The readings at the protocol's poses of a prototype whose rig forces (type A elbow, type B
/// elbow, type B wrist) at (φ1, φ3) are `forces`, the 0/0 pose (lower arm vertical) taken as the
/// mean 0.05° either side; friction, noise and resolution as in [`readings`].
fn read_protocol(
    protocol: &[RigPoint],
    friction_n: f64,
    seed: u64,
    forces: impl Fn(f64, f64) -> (f64, f64, f64),
) -> Vec<RigPoint> {
    let mut noise = Noise(seed);
    protocol
        .iter()
        .map(|p| {
            let (fa, fb1, fb2) = if (p.phi1_deg + p.phi3_deg).to_radians().sin().abs() < 1e-9 {
                let (a, b) = (forces(p.phi1_deg, p.phi3_deg - 0.05), forces(p.phi1_deg, p.phi3_deg + 0.05));
                ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0, (a.2 + b.2) / 2.0)
            } else {
                forces(p.phi1_deg, p.phi3_deg)
            };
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
    let opts = IdentifyOptions { friction: true, ..Default::default() };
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
    let opts = IdentifyOptions { friction: true, ..Default::default() };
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
    assert!(r.adjustment_note.as_ref().unwrap().contains("b, c are not determined apart"), "{:?}", r.adjustment_note);
    // d, k and the top world attachment's height: two effects for three parameters.
    let r = identify(&arm, &rig, &pts, &targets(&["d", "k", "ay1"]), &IdentifyOptions::default()).unwrap();
    assert_eq!(r.confounded, vec![vec!["d".to_string(), "k".to_string(), "ay1".to_string()]]);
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
    let pts = read_protocol(&protocol, 0.4, 11, |phi1, phi3| {
        let mut d = nominal.clone();
        let y = nominal.get(Param::Ay(1)) + a_true * (std::f64::consts::FRAC_PI_2 - phi3.to_radians());
        d.set(Param::Ay(1), y).unwrap();
        let t = d.spring_torques_with(&linkage_pose(phi1, phi3), |j, l| Ok::<f64, ()>(d.get(Param::K(j)) * l)).unwrap();
        forces_from_torques(&arm, &rig, phi1, phi3, t[0], t[1])
    });
    let opts = IdentifyOptions { friction: true, ..Default::default() };
    let with = identify(&arm, &rig, &pts, &targets(&["d", "k", "shift_top"]), &opts).unwrap();
    let e = &with.parameters["shift_top"];
    let ci = e.ci95.unwrap();
    assert!(ci[0] <= a_true && a_true <= ci[1], "shift {:?} vs {a_true}", e);
    let without = identify(&arm, &rig, &pts, &targets(&["d", "k"]), &opts).unwrap();
    assert!(with.rms_after_n < without.rms_after_n, "{} vs {}", with.rms_after_n, without.rms_after_n);
}

/// The reference arm with both springs made of VHB 4910 bands (fitted from the real export and
/// sized to the springs, as the Bands tab does).
fn banded_reference()
-> (ArmDesign, Rig, Vec<poise_core::bands::material::SpringBands>, poise_core::bands::material::Material) {
    use poise_core::bands::material::{FitSettings, Material};
    use poise_core::bands::record::BandGeometry;
    let project = poise_core::examples::example("arm-support").unwrap();
    let (arm, rig) = reference();
    let path = shared_data::shared_data("vhb4910/loading-unloading_rate0.01_stretch3.0.csv");
    let geometry = BandGeometry { length0_m: 0.08, area_m2: 1e-5, strands: 1 };
    let m = Material::from_export("vhb4910", &path, geometry, FitSettings::default()).unwrap();
    let (d, _) = arm.as_linkage().unwrap();
    let ws = project.workspace.clone().unwrap();
    let bands = (1..=2).map(|j| poise_core::robust::size_bands(&d, &ws, j, &m, 0.05).unwrap()).collect();
    (arm, rig, bands, m)
}

/// Banded springs: the top spring's bands 6 % weaker than characterised and the bottom band's
/// mount 5 mm longer than the project says. Over 10 seeds the band-law scale and the mount
/// offset lie within their 95 % intervals ≥ 90 % of the time; the model starts from the
/// predicted line (the bands' law), and the adjustment uses the bands' effective stiffness.
#[test]
fn a_band_law_scale_and_a_mount_offset_are_identified_for_banded_springs() {
    use poise_core::arm::identify::BandedSpring;
    use poise_core::arm::rig::{forces_from_torques, linkage_pose};
    let (arm, rig, bands, m) = banded_reference();
    let protocol = asset("rig-sample-raw.csv");
    let (scale_true, offset_true) = (0.94, bands[1].mount_offset_m + 0.005);
    let (nominal, _) = arm.as_linkage().unwrap();
    let truth = |phi1: f64, phi3: f64| {
        let t = nominal
            .spring_torques_with(&linkage_pose(phi1, phi3), |j, l| {
                let (scale, offset) = if j == 1 { (scale_true, bands[0].mount_offset_m) } else { (1.0, offset_true) };
                Ok::<f64, ()>(scale * f64::from(bands[j - 1].bands) * m.band_force(l + offset).unwrap())
            })
            .unwrap();
        forces_from_torques(&arm, &rig, phi1, phi3, t[0], t[1])
    };
    let opts = IdentifyOptions {
        friction: true,
        bands: BandedSpring::from_project(std::slice::from_ref(&m), &bands).unwrap(),
        coils: Vec::new(),
    };
    let names = ["band_scale_top", "mount_offset_bottom"];
    let (mut hits, mut events) = (0, 0);
    for seed in 1..=10u64 {
        let pts = read_protocol(&protocol, 0.4, seed, truth);
        let r = identify(&arm, &rig, &pts, &targets(&names), &opts).unwrap();
        assert!(r.confounded.is_empty(), "{:?}", r.confounded);
        for (n, t) in names.iter().zip([scale_true, offset_true]) {
            let ci = r.parameters[*n].ci95.unwrap();
            events += 1;
            hits += usize::from(ci[0] <= t && t <= ci[1]);
        }
        assert!(r.rms_after_n < r.rms_before_n);
        let k = r.effective_k_n_per_m.unwrap();
        assert!(k.iter().all(|x| x.is_finite() && *x > 0.0), "{k:?}");
        if seed == 1 {
            println!(
                "banded: {:?}, rms {} -> {}, k_eff {k:?}, {:?}",
                r.parameters, r.rms_before_n, r.rms_after_n, r.adjustment
            );
        }
    }
    assert!(hits * 10 >= events * 9, "{hits} of {events} within their 95 % intervals");
    // Readings exactly at the predicted line (no deviation, no noise) fit with nothing to change.
    let exact: Vec<RigPoint> = protocol
        .iter()
        .map(|p| {
            let (fa, fb1, fb2) = supplied_forces(
                &arm,
                &rig,
                p.phi1_deg,
                p.phi3_deg,
                &SpringLaws { materials: std::slice::from_ref(&m), bands: &bands, coils: &[] },
            )
            .unwrap();
            let mut q = p.clone();
            q.f_elbow_n = if p.kind == 'A' { fa } else { fb1 };
            q.f_wrist_n = p.f_wrist_n.map(|_| fb2);
            q
        })
        .collect();
    let r =
        identify(&arm, &rig, &exact, &targets(&names), &IdentifyOptions { friction: false, ..opts.clone() }).unwrap();
    assert!(r.rms_before_n < 1e-6, "the model starts at the predicted line: {}", r.rms_before_n);
    // Where the rig's poses stretch a band beyond its fitted law, identify says so by spring
    // (issue 21 §3): with a mount offset 0.2 m longer, spring 2's bands reach past stretch 3.
    let mut far = bands.clone();
    far[1].mount_offset_m += 0.2;
    let far_opts = IdentifyOptions {
        friction: false,
        bands: BandedSpring::from_project(std::slice::from_ref(&m), &far).unwrap(),
        coils: Vec::new(),
    };
    // (The offset is not identified here, or the fit would move it back.)
    let fr = identify(&arm, &rig, &exact, &targets(&["band_scale_top"]), &far_opts).unwrap();
    assert!(fr.band_extrapolation.iter().any(|w| w.starts_with("spring 2 (")), "{:?}", fr.band_extrapolation);
    // The rig's poses reach further than the workspace the bands were sized over: spring 1's
    // bands already pass the fitted stretch there (3.29 of 3.00), spring 2's only with the offset.
    assert!(r.band_extrapolation.iter().any(|w| w.starts_with("spring 1 (")), "{:?}", r.band_extrapolation);
    assert!(r.band_extrapolation.iter().all(|w| !w.starts_with("spring 2 (")), "{:?}", r.band_extrapolation);
    // A spring without bands has no band law to scale; k does not enter with both banded.
    let plain = IdentifyOptions::default();
    let e = identify(&arm, &rig, &exact, &targets(&["band_scale_top"]), &plain).unwrap_err().to_string();
    assert!(e.contains("band_scale_top") && e.contains("not made of bands"), "{e}");
    let e = identify(&arm, &rig, &exact, &targets(&["k"]), &opts).unwrap_err().to_string();
    assert!(e.contains("both springs are made of bands"), "{e}");
}

/// The per-spring re-balancing rule is the arm's own where the springs split k as f does, and it
/// balances the per-spring equations where they do not.
#[test]
fn the_per_spring_rebalance_agrees_with_the_arm_equations() {
    use poise_core::arm::design::ArmEquation;
    use poise_core::arm::identify::rebalance;
    let (arm, _) = reference();
    let mut built = arm.clone();
    built.set(ArmParam::D, arm.get(ArmParam::D) + 0.006).unwrap();
    built.set(ArmParam::M2, arm.get(ArmParam::M2) * 1.1).unwrap();
    let (f, k) = (built.get(ArmParam::F), built.get(ArmParam::K));
    let (adj, note) = rebalance(&built, [f * k, (1.0 - f) * k]);
    assert!(note.is_none());
    for (eq, p, got) in [
        (ArmEquation::Upper, ArmParam::D, adj.d_mm),
        (ArmEquation::Lower, ArmParam::B, adj.b_mm),
        (ArmEquation::Lower, ArmParam::C, adj.c_mm),
    ] {
        let mut a = built.clone();
        a.solve_equation(eq, p).unwrap();
        let want = (a.get(p) - built.get(p)) * 1e3;
        assert!((got.unwrap() - want).abs() < 1e-6, "{p:?}: {got:?} vs {want}");
    }
    // Unequal split: the adjusted d meets Σ k_j A_j = (m1 s1 + m2 L) g / L exactly.
    let ks = [f * k * 0.9, (1.0 - f) * k];
    let (adj, note) = rebalance(&built, ks);
    assert!(note.unwrap().contains("cannot remove"));
    let v = |p| built.get(p);
    let d = v(ArmParam::D) + adj.d_mm.unwrap() / 1e3;
    let c = v(ArmParam::C);
    let lhs = ks[0] * (d + (1.0 - f) * c) + ks[1] * (d - f * c);
    let rhs = (v(ArmParam::M1) * v(ArmParam::S1) + v(ArmParam::M2) * v(ArmParam::L)) * v(ArmParam::G) / v(ArmParam::L);
    assert!((lhs - rhs).abs() < 1e-9 * rhs.abs(), "{lhs} vs {rhs}");
}

use crate::support;
use support::shared_data;

/// The thesis's case in a linkage parameter: the top spring's world attachment built 6 mm
/// higher than the arm's parameters put it (`ay1`, a parameter of the arm-as-linkage). It is
/// identified within its interval, and the adjustment that re-balances it lowers d by f·6 mm
/// (the top spring carries f of the stiffness); per region the fit improves both.
#[test]
fn a_linkage_parameter_is_identified_and_the_adjustment_follows_it() {
    use poise_core::Param;
    use poise_core::arm::rig::{forces_from_torques, linkage_pose};
    let (arm, rig) = reference();
    let protocol = asset("rig-sample-raw.csv");
    let (mut built, _) = arm.as_linkage().unwrap();
    let dy = 0.006;
    built.set(Param::Ay(1), built.get(Param::Ay(1)) + dy).unwrap();
    let pts = read_protocol(&protocol, 0.4, 5, |phi1, phi3| {
        let t = built
            .spring_torques_with(&linkage_pose(phi1, phi3), |j, l| Ok::<f64, ()>(built.get(Param::K(j)) * l))
            .unwrap();
        forces_from_torques(&arm, &rig, phi1, phi3, t[0], t[1])
    });
    let opts = IdentifyOptions { friction: true, ..Default::default() };
    let r = identify(&arm, &rig, &pts, &targets(&["ay1"]), &opts).unwrap();
    let e = &r.parameters["ay1"];
    let ci = e.ci95.unwrap();
    let truth = built.get(Param::Ay(1));
    assert!(ci[0] <= truth && truth <= ci[1], "ay1 {e:?} vs {truth}");
    let f = arm.get(ArmParam::F);
    let dd = r.adjustment.d_mm.unwrap();
    assert!((dd + f * dy * 1e3).abs() < 0.3, "Δd {dd} mm, expected {}", -f * dy * 1e3);
    for g in [r.regions.low, r.regions.high] {
        assert!(g.readings > 0 && g.rms_after_n < g.rms_before_n, "{g:?}");
    }
    for s in &r.sets {
        assert_eq!(s.low.readings + s.high.readings, s.readings, "the sample protocol has no φ3 between 70° and 90°");
    }
    for bad in ["L2", "ay3", "sx3"] {
        assert!(Target::parse(bad).is_err(), "{bad}");
    }
}

/// A steel spring's initial tension and rate as built are identified from the rig: the readings
/// of a prototype whose top spring pulls F_i′ = 0.85 F_i and k′ = 1.03 k behind the wire cut for
/// its specification (T = F_i′ + k′ (e − F_i/k)), recovered within their intervals; a target on
/// a spring that is not steel is refused by name.
#[test]
fn a_steel_springs_initial_tension_and_rate_are_identified() {
    use poise_core::coil::fit::{Source, fit};
    let (arm, rig) = reference();
    let project = poise_core::examples::example("arm-support").unwrap();
    let (d, _) = arm.as_linkage().unwrap();
    let poses = project.workspace.clone().unwrap().poses(2);
    let source = Source::Size {
        wire: poise_core::coil::Wire::find("music-wire", &[]).unwrap(),
        index_range: [4.0, 12.0],
        max_utilisation: 1.0,
        rank: poise_core::coil::Rank::Mass,
    };
    let spec = fit(&d, &poses, 1, &source, None, 0.01).unwrap().realised;
    // As built: the same pull as a spring of rate k′ behind a wire whose offset is longer by
    // F_i/k − F_i′/k′ (T = k′ (e + F_i/k − F_i′/k′) = F_i′ + k′ (e − F_i/k)).
    let (fi, k) = (spec.coil.initial_tension_n, spec.coil.rate_n_per_m);
    let (fi_true, k_true) = (0.85 * fi, 1.03 * k);
    let mut truth = spec.clone();
    truth.coil.initial_tension_n = fi_true;
    truth.coil.rate_n_per_m = k_true;
    truth.coil.max_load_n *= 2.0;
    truth.offset_m = spec.offset_m + fi / k - fi_true / k_true;
    let laws = SpringLaws { coils: std::slice::from_ref(&truth), ..SpringLaws::ideal() };
    let protocol = asset("rig-sample-raw.csv");
    let pts = read_protocol(&protocol, 0.4, 5, |phi1, phi3| supplied_forces(&arm, &rig, phi1, phi3, &laws).unwrap());
    let opts = IdentifyOptions { friction: true, coils: vec![spec.clone()], ..Default::default() };
    let got = identify(&arm, &rig, &pts, &targets(&["initial_tension_top", "coil_rate_top"]), &opts).unwrap();
    for (name, want) in [("initial_tension_top", fi_true), ("coil_rate_top", k_true)] {
        let e = &got.parameters[name];
        let ci = e.ci95.unwrap();
        assert!(ci[0] <= want && want <= ci[1], "{name}: {e:?} against {want}");
    }
    assert!(got.rms_after_n < 0.5, "rms {} N", got.rms_after_n);
    // The spec's F_i and k are seen as wrong before the fit.
    assert!(got.rms_before_n > 2.0 * got.rms_after_n, "{} vs {}", got.rms_before_n, got.rms_after_n);
    // Written into the project, the steel spring pulls as identified behind the wire it has.
    let mut written = vec![spec.clone()];
    got.write_steel(&mut written);
    assert!((written[0].coil.initial_tension_n - got.parameters["initial_tension_top"].fitted).abs() < 1e-12);
    let as_written = SpringLaws { coils: &written, ..SpringLaws::ideal() };
    for (phi1, phi3) in [(60.0, 30.0), (90.0, 70.0), (120.0, 110.0)] {
        let (w, t) = (
            supplied_forces(&arm, &rig, phi1, phi3, &as_written).unwrap(),
            supplied_forces(&arm, &rig, phi1, phi3, &laws).unwrap(),
        );
        for (a, b) in [(w.0, t.0), (w.1, t.1), (w.2, t.2)] {
            assert!((a - b).abs() < 0.3, "φ1 {phi1} φ3 {phi3}: written {w:?} vs the prototype {t:?}");
        }
    }
    let e = identify(&arm, &rig, &pts, &targets(&["initial_tension_bottom"]), &opts).unwrap_err().to_string();
    assert!(e.contains("initial_tension_bottom: the bottom spring is not a steel spring"), "{e}");
}

/// A name `--fit` cannot take is refused with every kind of name it can (not only the arm's).
#[test]
fn an_unknown_target_lists_every_kind_of_target() {
    let e = poise_core::arm::identify::Target::parse("zz").unwrap_err().to_string();
    for kind in
        ["d, b, c", "ms, ss", "ax1", "band_scale_top", "mount_offset_top", "initial_tension_top", "coil_rate_top"]
    {
        assert!(e.contains(kind), "{e}");
    }
}
