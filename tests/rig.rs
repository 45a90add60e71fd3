//! Rig measurements: both import conventions, the comparison with the ideal lines, and the
//! predicted line of banded springs.

#![allow(clippy::unwrap_used, clippy::panic)]

use poise_core::arm::rig::{Convention, Site, SpringLaws, compare, rig_points, supplied_forces};
use poise_core::io::import::{ImportOptions, import_file, import_reader};

fn asset(name: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../assets").join(name)
}

fn arm() -> (poise_core::arm::design::ArmDesign, poise_core::arm::design::Rig) {
    let p = poise_core::io::examples::example("arm-support").unwrap();
    let a = p.arm.unwrap();
    (a.design().unwrap(), a.rig.unwrap())
}

#[test]
fn both_conventions_give_the_same_comparison() {
    let (arm, rig) = arm();
    let a = import_file(&asset("rig-sample-paper-states.csv"), &ImportOptions::default()).unwrap();
    let b = import_file(&asset("rig-sample-raw.csv"), &ImportOptions::default()).unwrap();
    assert_eq!(a.rows_skipped_count, 0);
    assert_eq!(b.rows_skipped_count, 0);
    let (ca, pa) = rig_points(&a).unwrap();
    let (cb, pb) = rig_points(&b).unwrap();
    assert_eq!((ca, cb), (Convention::PaperStates, Convention::RawTable));
    assert_eq!(pa.len(), 240);
    assert_eq!(pa, pb);
    let sa = compare(&arm, &rig, &pa, &SpringLaws::ideal()).unwrap();
    let sb = compare(&arm, &rig, &pb, &SpringLaws::ideal()).unwrap();
    assert_eq!(sa, sb);
    // 3 flexions × 2 types × 2 elevation planes.
    assert_eq!(sa.len(), 12);
    for s in &sa {
        // The sample was made with ±0.4 N of friction and 0.25 N noise on 0.5 N scales.
        let h = s.hysteresis_n.unwrap();
        assert!((h - 0.4).abs() < 0.25, "hysteresis {h}");
        assert!(s.all.rms < 0.9 && s.all.max <= 1.5, "{:?}", s.all);
        assert!(s.repeatability_n.unwrap() < 0.8);
        assert_eq!(s.low.n + s.high.n, s.all.n);
        let per_point = if s.kind == 'A' { 20 } else { 40 };
        assert_eq!(s.all.n, per_point);
        assert!(s.points.iter().all(|p| p.predicted_n.is_none()));
        if s.kind == 'B' {
            assert!(s.points.iter().any(|p| p.site == Site::Wrist));
        }
    }
}

#[test]
fn ideal_springs_supply_exactly_the_ideal_lines() {
    let (arm, rig) = arm();
    for phi1 in [45.0, 90.0, 120.0] {
        for phi3 in [30.0, 50.0, 70.0, 90.0, 110.0] {
            let (fa, fb1, fb2) = supplied_forces(&arm, &rig, phi1, phi3, &SpringLaws::ideal()).unwrap();
            let i = arm.ideal(&rig, phi1, phi3);
            assert!((fa - i.f_a).abs() < 1e-9, "{phi1} {phi3}: {fa} vs {}", i.f_a);
            assert!(
                (fb1 - i.f_b1).abs() < 1e-9 && (fb2 - i.f_b2).abs() < 1e-9,
                "{phi1} {phi3}: {fb1} {fb2} vs {} {}",
                i.f_b1,
                i.f_b2
            );
        }
    }
}

#[test]
fn banded_springs_give_a_predicted_line() {
    use poise_core::bands::material::{FitSettings, Material, SpringBands};
    use poise_core::bands::{
        hyperelastic::Model,
        record::{BandGeometry, TensileRecord},
    };
    let (arm, rig) = arm();
    // A neo-Hookean band: stiff at small stretch, softer per length when long.
    let geo = BandGeometry { length0_m: 0.05, area_m2: 1e-6, strands: 1 };
    let mut rec = TensileRecord::default();
    let mut g = [0.0];
    for k in 0..400 {
        let l = 1.0 + 3.0 * k as f64 / 399.0;
        rec.time_s.push(k as f64 * 0.1);
        rec.length_m.push(geo.length0_m * l);
        rec.force_n.push(geo.area_m2 * Model::NeoHookean.stress(&[3.0e5], l, l.ln(), &mut g));
    }
    let mut m = Material {
        name: "b".into(),
        source: String::new(),
        geometry: geo,
        record: rec,
        settings: FitSettings { model: Model::NeoHookean, cycle: Some(1), ..Default::default() },
        result: None,
    };
    m.refit().unwrap();
    let bands = [SpringBands { spring: 1, material: "b".into(), bands: 20, mount_offset_m: 0.0 }];
    let pts =
        rig_points(&import_file(&asset("rig-sample-paper-states.csv"), &ImportOptions::default()).unwrap()).unwrap().1;
    let sets =
        compare(&arm, &rig, &pts, &SpringLaws { materials: std::slice::from_ref(&m), bands: &bands, coils: &[] })
            .unwrap();
    let p = &sets[0].points[0];
    let predicted = p.predicted_n.unwrap();
    assert!(predicted.is_finite() && (predicted - p.ideal_n).abs() > 1e-3);
    // The same value from the supplied-force function directly.
    let (fa, _, _) = supplied_forces(
        &arm,
        &rig,
        pts[0].phi1_deg,
        pts[0].phi3_deg,
        &SpringLaws { materials: std::slice::from_ref(&m), bands: &bands, coils: &[] },
    )
    .unwrap();
    assert!((fa - predicted).abs() < 1e-12);
}

#[test]
fn malformed_rig_tables_give_clear_errors() {
    let opts = ImportOptions::default();
    let bad = |text: &str, needle: &str| {
        let t = import_reader(text.as_bytes(), &opts).unwrap();
        let e = rig_points(&t).unwrap_err().to_string();
        assert!(e.contains(needle), "{e}");
    };
    bad("a,b,c\n1,2,3\n4,5,6\n", "not a rig table");
    bad("plane,alpha,x,y,e,w,run\nP3,90,0,0,5,0,D1\n", "P3");
    bad("plane,alpha,x,y,e,w,run\nP1,90,0,0,5,0,X1\n", "X1");
    bad("phi1,phi2,phi3,phi4,type,sequence,elbow\n90,0,30,90,C,D1,5\n", "type `C`");
    bad("phi1,phi2,phi3,phi4,type,sequence\n90,0,30,90,A,D1\n", "elbow");
}
