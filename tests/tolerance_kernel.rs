//! Issue 24: the tolerance analysis on the trigonometric workspace kernel gives what the
//! geometric evaluation gave, to 1e-9 relative, on every bundled project and the banded arm
//! support; and a seeded run is the same whatever the threads. `tests/data/tolerance_reference.json`
//! holds the reports of the implementation before the kernel (first written by the commit that
//! introduced this test, before the kernel), every field compared. A report that gains a field
//! or changes a value regenerates it, for review as a diff:
//! `POISE_WRITE_REFERENCE=1 cargo test -p poise-core --test core_suite tolerance_kernel::the_kernel`
//! (numbers that still agree keep the file's digits, so the diff shows only what changed).

#![allow(clippy::unwrap_used, clippy::panic)]

use crate::support;
use support::shared_data;

use poise_core::bands::material::{FitSettings, Material, SpringBands};
use poise_core::bands::record::BandGeometry;
use poise_core::robust::Scenario;
use poise_core::robust::tolerance::{Spread, Tolerance, ToleranceOptions, tolerance};

fn scenario(name: &str) -> Scenario {
    let project = poise_core::examples::example(name).unwrap();
    Scenario::from_balanced(&poise_core::Balanced::from_project(&project).unwrap()).unwrap()
}

/// The reference arm support with both springs made of bands of VHB 4910 fitted from the real
/// export, as the robustness benchmarks have it.
fn banded_arm() -> Scenario {
    let path = shared_data::shared_data("vhb4910/loading-unloading_rate0.01_stretch3.0.csv");
    let geometry = BandGeometry { length0_m: 0.08, area_m2: 1e-5, strands: 1 };
    let m = Material::from_export("vhb4910", &path, geometry, FitSettings::default()).unwrap();
    let sc = scenario("arm-support");
    let bands: Vec<SpringBands> =
        (1..=2).map(|j| poise_core::robust::size_bands(&sc.design, &sc.workspace, j, &m, 0.05).unwrap()).collect();
    sc.with_bands(vec![m], bands)
}

fn tols(sc: &Scenario, spec: &[(&str, Spread)]) -> Vec<Tolerance> {
    spec.iter().map(|(n, s)| Tolerance { param: sc.design.linkage().parse_param(n).unwrap(), spread: *s }).collect()
}

/// A case: its name, its scenario and its tolerances.
type Case = (String, Scenario, Vec<(&'static str, Spread)>);

/// Every case: its name and its report as JSON (without the time it took).
fn reports() -> Vec<(String, serde_json::Value)> {
    use Spread::{Absolute, Relative};
    let mut cases: Vec<Case> = Vec::new();
    for name in ["paper1-ex2-case1", "paper1-ex2-case2", "paper1-ex2-case3", "paper1-ex2-case4"] {
        cases.push((name.into(), scenario(name), vec![("k1", Relative(0.10)), ("ax1", Absolute(0.0005))]));
    }
    let arm = vec![("ax1", Absolute(0.001)), ("bx1", Absolute(0.001)), ("k1", Relative(0.05)), ("m3", Relative(0.10))];
    cases.push(("arm-support".into(), scenario("arm-support"), arm.clone()));
    cases.push(("arm-support-banded".into(), banded_arm(), arm));
    cases
        .into_iter()
        .map(|(name, sc, spec)| {
            let opts = ToleranceOptions { samples: 300, seed: 7, ..Default::default() };
            let r = tolerance(&sc, &tols(&sc, &spec), &opts).unwrap();
            let mut v = serde_json::to_value(&r).unwrap();
            v.as_object_mut().unwrap().remove("seconds");
            (name, v)
        })
        .collect()
}

/// Whether two reports agree: the same shape and text, every number within 1e-9 relative (an
/// absolute floor of 1e-12 for the near-zero residuals of a balanced design). A sensitivity share
/// is a fraction of the whole (the shares sum to 1) made of central differences, whose smallest
/// members carry the rounding of the differences amplified by 1/h = 10⁶: shares agree to 1e-9
/// of the whole.
fn agree(a: &serde_json::Value, b: &serde_json::Value, at: &str) -> Result<(), String> {
    use serde_json::Value::*;
    match (a, b) {
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let scale = if at.ends_with(".share") { 1.0 } else { x.abs().max(y.abs()) };
            if (x - y).abs() <= 1e-9 * scale + 1e-12 { Ok(()) } else { Err(format!("{at}: {x} vs {y}")) }
        }
        (Array(x), Array(y)) if x.len() == y.len() => {
            x.iter().zip(y).enumerate().try_for_each(|(i, (p, q))| agree(p, q, &format!("{at}[{i}]")))
        }
        (Object(x), Object(y)) if x.len() == y.len() => x.iter().try_for_each(|(k, p)| {
            y.get(k).ok_or_else(|| format!("{at}.{k} missing")).and_then(|q| agree(p, q, &format!("{at}.{k}")))
        }),
        _ if a == b => Ok(()),
        _ => Err(format!("{at}: {a} vs {b}")),
    }
}

#[test]
fn the_kernel_gives_what_the_geometry_gave() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/tolerance_reference.json");
    let now = reports();
    let reference: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    if std::env::var_os("POISE_WRITE_REFERENCE").is_some() {
        // Regenerated for a review of its diff: a number that agrees with the file's keeps the
        // file's digits, so the diff shows only what changed (a field, a value beyond 1e-9).
        let map: serde_json::Map<String, serde_json::Value> = now
            .into_iter()
            .map(|(name, r)| (name.clone(), keep_agreeing(&reference[name.as_str()], r, &name)))
            .collect();
        std::fs::write(&path, serde_json::to_string_pretty(&map).unwrap() + "\n").unwrap();
        return;
    }
    let cases = reference.as_object().unwrap();
    assert_eq!(cases.len(), now.len(), "the reference's cases are the test's");
    for (name, r) in now {
        agree(&reference[name.as_str()], &r, &name).unwrap();
    }
}

/// `new`, with every number that agrees with `old`'s at the same place `at` (as [`agree`]
/// judges) written as `old` wrote it.
fn keep_agreeing(old: &serde_json::Value, new: serde_json::Value, at: &str) -> serde_json::Value {
    use serde_json::Value::*;
    match (old, new) {
        (Number(_), n @ Number(_)) if agree(old, &n, at).is_ok() => old.clone(),
        (Array(x), Array(y)) if x.len() == y.len() => {
            Array(x.iter().zip(y).enumerate().map(|(i, (a, b))| keep_agreeing(a, b, &format!("{at}[{i}]"))).collect())
        }
        (Object(x), Object(y)) => Object(
            y.into_iter()
                .map(|(k, b)| {
                    let b = match x.get(&k) {
                        Some(a) => keep_agreeing(a, b, &format!("{at}.{k}")),
                        None => b,
                    };
                    (k, b)
                })
                .collect(),
        ),
        (_, n) => n,
    }
}

/// A seeded run is the same on one thread as on the pool.
#[test]
fn a_seeded_run_is_the_same_whatever_the_threads() {
    let sc = banded_arm();
    let t = tols(&sc, &[("k1", Spread::Relative(0.05)), ("ax1", Spread::Absolute(0.001))]);
    let opts = ToleranceOptions { samples: 200, seed: 3, ..Default::default() };
    let pool = tolerance(&sc, &t, &opts).unwrap();
    let one =
        rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| tolerance(&sc, &t, &opts).unwrap());
    let (mut a, mut b) = (serde_json::to_value(&pool).unwrap(), serde_json::to_value(&one).unwrap());
    a.as_object_mut().unwrap().remove("seconds");
    b.as_object_mut().unwrap().remove("seconds");
    assert_eq!(a, b);
}

/// The stretches kept from the nominal design serve the springs a design leaves where they are,
/// to the same bits as evaluating them again, and no other: spring 1 moved (its attachments and
/// law), spring 2 left with its law's parameters moved, the kept stretches of another table
/// ignored.
#[test]
fn kept_stretches_give_the_same_bits() {
    use poise_core::linkage::param::Param;
    use poise_core::robust::kernel::{BandLaw, Bulk, PoseTable, TrigLaw};
    let sc = banded_arm();
    let joints = sc.design.linkage().links() - 1;
    let laws = |scale: f64| -> Vec<Option<BandLaw>> {
        sc.spring_bands
            .iter()
            .map(|b| {
                let mut law = BandLaw::of(&sc.materials[0], b.bands, b.mount_offset_m).unwrap();
                law.parameters.iter_mut().for_each(|p| *p *= scale);
                Some(law)
            })
            .collect()
    };
    let poses = sc.workspace.poses(joints);
    let table = PoseTable::new(&poses, joints);
    let kept = TrigLaw::new(&sc.design, &laws(1.0)).keep(&table);
    let other = PoseTable::new(&poses[..100], joints);
    let kept_other = TrigLaw::new(&sc.design, &laws(1.0)).keep(&other);
    let mut moved = sc.design.clone();
    moved.set(Param::Ax(1), moved.get(Param::Ax(1)) + 0.001).unwrap();
    for (d, scale, served) in
        [(&sc.design, 1.0, vec![1, 2]), (&sc.design, 1.01, vec![1, 2]), (&moved, 1.0, vec![2]), (&moved, 0.99, vec![2])]
    {
        let law = TrigLaw::new(d, &laws(scale));
        assert_eq!(law.kept_springs(&table, &kept), served);
        assert!(law.kept_springs(&table, &kept_other).is_empty());
        let (mut bulk, mut want, mut got, mut ignored) = (Bulk::default(), Vec::new(), Vec::new(), Vec::new());
        law.torques_all(&table, &mut bulk, &mut want);
        law.torques_all_kept(&table, &kept, &mut bulk, &mut got);
        law.torques_all_kept(&table, &kept_other, &mut bulk, &mut ignored);
        for (i, (w, g)) in want.iter().zip(&got).enumerate() {
            for (p, (a, b)) in w.iter().zip(g).enumerate() {
                assert_eq!(a.to_bits(), b.to_bits(), "joint {} pose {p} (scale {scale}): {a} vs {b}", i + 1);
                assert_eq!(a.to_bits(), ignored[i][p].to_bits(), "another table's stretches were used");
            }
        }
    }
}

/// The optimiser's workspace metrics on the kernel are the geometric evaluation's: every
/// spring's length range to 1e-12 m, the peak spring force and the largest residual joint torque
/// to 1e-9 relative, on every bundled project (balanced and moved off balance) and the banded
/// arm support.
#[test]
fn the_metrics_on_the_kernel_are_the_geometric_ones() {
    use poise_core::linkage::energy::PoseGeometry;
    use poise_core::robust::metrics::evaluate;
    let mut cases: Vec<(String, Scenario)> =
        ["paper1-ex2-case1", "paper1-ex2-case2", "paper1-ex2-case3", "paper1-ex2-case4", "arm-support"]
            .iter()
            .map(|n| (n.to_string(), scenario(n)))
            .collect();
    cases.push(("arm-support-banded".into(), banded_arm()));
    for (name, sc) in cases {
        for shift in [0.0, 0.004] {
            let mut d = sc.design.clone();
            let ay1 = d.linkage().parse_param("ay1").unwrap();
            d.set(ay1, d.get(ay1) + shift).unwrap();
            let got = evaluate(&sc, &d, &sc.workspace).unwrap();
            // The geometric evaluation, pose by pose.
            let tension = |j: usize, l: f64| match sc.spring_bands.iter().find(|b| b.spring == j) {
                Some(sb) => {
                    let m = sc.materials.iter().find(|m| m.name == sb.material).unwrap();
                    sb.bands as f64 * m.band_force(l + sb.mount_offset_m).unwrap()
                }
                None => d.get(poise_core::Param::K(j)) * l,
            };
            let joints = d.linkage().links() - 1;
            let (mut geo, mut scratch, mut tau) = (PoseGeometry::default(), (Vec::new(), Vec::new()), Vec::new());
            let (mut peak, mut torque) = (0.0f64, 0.0f64);
            let mut ranges = vec![[f64::INFINITY, f64::NEG_INFINITY]; d.linkage().springs().len()];
            for pose in sc.workspace.poses(joints) {
                d.geometry_into(&pose, &mut geo);
                for (j, (r, (a, b))) in ranges.iter_mut().zip(&geo.springs).enumerate() {
                    let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
                    r[0] = r[0].min(l);
                    r[1] = r[1].max(l);
                    peak = peak.max(tension(j + 1, l).abs());
                }
                d.joint_torques_at_with(&geo, tension, &mut scratch, &mut tau);
                torque = tau.iter().fold(torque, |t, x| t.max(x.abs()));
            }
            let close = |a: f64, b: f64, what: &str| {
                assert!((a - b).abs() <= 1e-9 * b.abs().max(1e-9), "{name} (+{shift} m): {what} {a} vs {b}");
            };
            close(got.peak_force_n, peak, "peak force");
            // Balanced, the torque is round-off: held to 1e-9 of the peak force's moment.
            let arm_m = d.get(poise_core::Param::L(2));
            assert!(
                (got.max_joint_torque_nm - torque).abs() <= 1e-9 * torque.max(peak * arm_m),
                "{name} (+{shift} m): torque {} vs {torque}",
                got.max_joint_torque_nm
            );
            for s in &got.stretch {
                let j: usize = s.name.trim_start_matches("spring ").parse().unwrap_or(0);
                if let (Some(sb), Some(r)) =
                    (sc.spring_bands.iter().find(|b| b.spring == j), ranges.get(j.wrapping_sub(1)))
                {
                    let l0 = sc.materials.iter().find(|m| m.name == sb.material).unwrap().geometry.length0_m;
                    for (x, l) in s.stretch.iter().zip(r) {
                        assert!((x - (l + sb.mount_offset_m) / l0).abs() < 1e-12, "{name}: stretch of spring {j}");
                    }
                }
            }
        }
    }
}
