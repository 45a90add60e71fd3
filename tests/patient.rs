//! Issue 26: a patient's arm from de Leva's table, against hand calculations for both sexes,
//! with and without measured masses and with the device's own parts; the adjustment against
//! solving the arm's design equations; a cohort against a patient-by-patient check.
#![allow(clippy::unwrap_used, clippy::panic)]

use std::collections::BTreeMap;

use poise_core::arm::cohort::{Cohort, check};
use poise_core::arm::design::{ArmDesign, ArmParam};
use poise_core::arm::patient::{
    AdjustPair, ArmSegment, DeviceMass, Patient, Sex, adjust, arm_of, fit, segments, travel,
};

fn frame() -> (ArmDesign, f64) {
    let p = poise_core::examples::example("arm-support").unwrap();
    let arm = p.arm.as_ref().unwrap().design().unwrap();
    let l3 = p.design().unwrap().get(poise_core::Param::L(3));
    (arm, l3)
}

fn close(a: f64, b: f64) {
    assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
}

/// A man of 70 kg with all three lengths measured: the table's fractions by hand (de Leva 1996,
/// Table 4: upper arm 2.71 % / 57.72 %, forearm 1.62 % / 45.74 %, hand 0.61 % / 79.00 %).
#[test]
fn a_measured_man_by_hand() {
    let mut p = Patient::new(Sex::Male, 70.0);
    p.lengths_m = [Some(0.30), Some(0.26), Some(0.09)];
    let s = segments(&p).unwrap();
    close(s.upper_arm.mass_kg, 0.0271 * 70.0);
    close(s.upper_arm.com_m, 0.5772 * 0.30);
    close(s.forearm.mass_kg, 0.0162 * 70.0);
    close(s.forearm.com_m, 0.4574 * 0.26);
    close(s.hand.mass_kg, 0.0061 * 70.0);
    close(s.hand.com_m, 0.79 * 0.09);
    assert!(!s.upper_arm.estimated && !s.hand.estimated && !s.hand.mass_measured);
    let a = arm_of(&s, &[]);
    close(a.m1, 1.897);
    close(a.s1, 0.17316);
    close(a.l, 0.30);
    let (mf, mh) = (0.0162 * 70.0, 0.0061 * 70.0);
    close(a.m2, mf + mh);
    close(a.s2, (mf * 0.4574 * 0.26 + mh * (0.26 + 0.79 * 0.09)) / (mf + mh));
}

/// A woman of 55 kg, only her forearm measured and her upper arm's mass: the other lengths in
/// the table's proportions (F: upper arm 275.1 mm, forearm 264.3 mm, hand 78.0 mm); a mass
/// factor on the table's masses only; the device's cuffs join the segments they ride on.
#[test]
fn a_woman_with_estimates_measured_masses_and_the_device() {
    let mut p = Patient::new(Sex::Female, 55.0);
    p.lengths_m = [None, Some(0.25), None];
    p.masses_kg = [Some(1.2), None, None];
    p.mass_factor = 1.1;
    let s = segments(&p).unwrap();
    let scale = 0.25 / 0.2643;
    close(s.upper_arm.length_m, 0.2751 * scale);
    close(s.hand.length_m, 0.078 * scale);
    assert!(s.upper_arm.estimated && !s.forearm.estimated && s.hand.estimated);
    close(s.upper_arm.mass_kg, 1.2);
    assert!(s.upper_arm.mass_measured);
    close(s.forearm.mass_kg, 0.0138 * 55.0 * 1.1);
    close(s.hand.mass_kg, 0.0056 * 55.0 * 1.1);
    close(s.upper_arm.com_m, 0.5754 * 0.2751 * scale);
    close(s.hand.com_m, 0.7474 * 0.078 * scale);
    let device = [
        DeviceMass { name: "upper cuff".into(), segment: ArmSegment::UpperArm, mass_kg: 0.2, position_m: 0.15 },
        DeviceMass { name: "forearm cuff".into(), segment: ArmSegment::LowerArm, mass_kg: 0.3, position_m: 0.12 },
    ];
    let bare = arm_of(&s, &[]);
    let a = arm_of(&s, &device);
    close(a.m1, bare.m1 + 0.2);
    close(a.s1, (bare.m1 * bare.s1 + 0.2 * 0.15) / (bare.m1 + 0.2));
    close(a.m2, bare.m2 + 0.3);
    close(a.s2, (bare.m2 * bare.s2 + 0.3 * 0.12) / (bare.m2 + 0.3));
    // Nothing measured: lengths by geometric similarity to the table's 61.99 kg women.
    let s = segments(&Patient::new(Sex::Female, 30.0)).unwrap();
    close(s.forearm.length_m, 0.2643 * (30.0f64 / 61.99).cbrt());
}

/// The adjustment equals solving the arm's two design equations for d and b with the patient's
/// values (what `poise arm --solve d,b` does), and the fitted frame is balanced by the energy
/// check; the travel is the frame's, and an adjustment past it says which limit.
#[test]
fn the_adjustment_is_the_design_equations_and_balances() {
    let (arm, l3) = frame();
    let mut p = Patient::new(Sex::Male, 35.0);
    p.lengths_m = [Some(0.25), Some(0.21), Some(0.07)];
    p.mass_factor = 0.9;
    let r = fit(&arm, l3, &[], &p, AdjustPair::default(), &BTreeMap::new()).unwrap();
    let mut by_hand = arm.clone();
    for (q, v) in [
        (ArmParam::M1, r.arm.m1),
        (ArmParam::M2, r.arm.m2),
        (ArmParam::S1, r.arm.s1),
        (ArmParam::S2, r.arm.s2),
        (ArmParam::L, r.arm.l),
    ] {
        by_hand.set(q, v).unwrap();
    }
    by_hand.solve(&[ArmParam::D, ArmParam::B]).unwrap();
    close(r.adjustment["d"], by_hand.get(ArmParam::D));
    close(r.adjustment["b"], by_hand.get(ArmParam::B));
    // Closed forms: d = (m1 g s1 + m2 g L)/(k L), b = m2 g s2 / (k c f (1 − f)).
    let (g, k, c, f) = (arm.get(ArmParam::G), arm.get(ArmParam::K), arm.get(ArmParam::C), arm.get(ArmParam::F));
    close(r.adjustment["d"], (r.arm.m1 * g * r.arm.s1 + r.arm.m2 * g * r.arm.l) / (k * r.arm.l));
    close(r.adjustment["b"], r.arm.m2 * g * r.arm.s2 / (k * c * f * (1.0 - f)));
    assert!(r.balanced, "energy spread {} of {}", r.energy_spread_j, r.energy_scale_j);
    let (tr, _) = travel(&arm, l3, AdjustPair::default(), &BTreeMap::new()).unwrap();
    assert_eq!(r.travel["d"], tr[0]);
    assert_eq!(
        r.within_travel,
        (tr[0][0]..=tr[0][1]).contains(&r.adjustment["d"]) && (tr[1][0]..=tr[1][1]).contains(&r.adjustment["b"])
    );
    // A travel that ends short of the need: not within, and the reason names d.
    let tight: BTreeMap<String, [f64; 2]> = [("d".to_string(), [0.0, 0.5 * r.adjustment["d"]])].into();
    let r2 = fit(&arm, l3, &[], &p, AdjustPair::default(), &tight).unwrap();
    assert!(!r2.within_travel && r2.reasons[0].starts_with("d = ") && r2.reasons[0].contains("above"));
    // d and c instead.
    let pc = AdjustPair::from_params(&[ArmParam::C, ArmParam::D]).unwrap();
    let rc = fit(&arm, l3, &[], &p, pc, &BTreeMap::new()).unwrap();
    close(rc.adjustment["c"], r.arm.m2 * g * r.arm.s2 / (k * arm.get(ArmParam::B) * f * (1.0 - f)));
    assert!(AdjustPair::from_params(&[ArmParam::B, ArmParam::C]).is_err());
    // Bad people are refused by name.
    for bad in
        [Patient::new(Sex::Male, f64::NAN), Patient::new(Sex::Male, 1000.0), Patient { mass_factor: 0.0, ..p.clone() }]
    {
        assert!(fit(&arm, l3, &[], &bad, AdjustPair::default(), &BTreeMap::new()).is_err());
    }
}

/// 10 000 generated patients: the share covered equals a patient-by-patient check.
#[test]
fn a_cohort_is_each_patient_checked() {
    let (arm, l3) = frame();
    let mut rng = poise_core::math::rng::Rng::new(26);
    let mut csv = String::from("id,sex,body mass (kg),upper arm (mm),forearm (mm),hand (mm),mass factor\n");
    for i in 0..10_000 {
        let sex = if rng.range(0.0, 1.0) < 0.8 { "m" } else { "f" };
        let m = rng.range(15.0, 90.0);
        let scale = (m / 70.0f64).cbrt();
        let ua = if i % 3 == 0 { String::new() } else { format!("{:.1}", 280.0 * scale * rng.range(0.9, 1.1)) };
        csv.push_str(&format!(
            "P{i},{sex},{m:.2},{ua},{:.1},{:.1},{:.2}\n",
            265.0 * scale,
            80.0 * scale,
            rng.range(0.8, 1.3)
        ));
    }
    csv.push_str("bad,x,50,280,260,80,1\n");
    let cohort = Cohort::from_reader(csv.as_bytes(), "generated").unwrap();
    assert_eq!(cohort.patients.len(), 10_000);
    assert_eq!(cohort.left_out.len(), 1);
    assert!(cohort.left_out[0].reason.contains("sex"));
    let pair = AdjustPair::default();
    // A frame's real travel: d from 10 to 50 mm, b up to 100 mm.
    let given: BTreeMap<String, [f64; 2]> = [("d".to_string(), [0.01, 0.05]), ("b".to_string(), [0.0, 0.1])].into();
    let (tr, from) = travel(&arm, l3, pair, &given).unwrap();
    assert!(from.iter().all(|f| f.ends_with("given")), "{from:?}");
    let r = check(&arm, &[], &cohort, pair, &tr).unwrap();
    let mut covered = 0;
    for ((_, p), row) in cohort.patients.iter().zip(&r.rows) {
        let s = segments(p).unwrap();
        let f = adjust(&arm, &arm_of(&s, &[]), pair, &tr).unwrap();
        assert_eq!(row.covered, f.within_travel, "{}", p.id);
        close(row.adjustment["d"], f.adjustment[0]);
        covered += usize::from(f.within_travel);
    }
    assert_eq!(r.covered, covered);
    assert!((r.share_covered - covered as f64 / 10_000.0).abs() < 1e-15);
    assert!(r.covered > 0 && r.covered < 10_000, "a frame fits some, not all: {}", r.covered);
    let [lo, hi] = r.needed["d"].unwrap();
    assert!(r.rows.iter().all(|x| (lo..=hi).contains(&x.adjustment["d"])));
    // A length without a unit is taken in the only unit that puts it in a person's range, and
    // said; where the values leave a doubt (25 and 250), refused by name.
    let c = Cohort::from_reader("id,sex,body mass (kg),forearm\n1,m,40,0.25\n".as_bytes(), "t").unwrap();
    assert_eq!(c.units_assumed.len(), 1);
    assert_eq!((c.units_assumed[0].column.as_str(), c.units_assumed[0].unit.as_str()), ("forearm", "m"));
    assert_eq!(c.patients[0].1.lengths_m[1], Some(0.25));
    let e = Cohort::from_reader("id,sex,body mass (kg),forearm\n1,m,40,25\n2,m,40,250\n".as_bytes(), "t").unwrap_err();
    assert!(e.to_string().contains("forearm") && e.to_string().contains("no unit"), "{e}");
}
