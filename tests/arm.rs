//! The arm support: its two design equations against the general solver, the rotation α,
//! the adjustment rules and the rig's ideal lines against hand-computed values.

#![allow(clippy::unwrap_used, clippy::panic)]

use poise_core::arm::design::{ArmDesign, ArmParam, Rig};
use poise_core::math::rng::Rng;
use poise_core::{DesignEquations, Param, SolveOptions, SolveStatus};

fn random_arm(rng: &mut Rng) -> ArmDesign {
    let mut a = ArmDesign::default();
    for (n, lo, hi) in [
        ("f", 0.2, 0.8),
        ("b", 0.04, 0.12),
        ("c", 0.08, 0.2),
        ("d", 0.02, 0.08),
        ("k", 200.0, 900.0),
        ("L", 0.25, 0.35),
        ("s1", 0.1, 0.3),
        ("s2", 0.08, 0.2),
    ] {
        a.set(n.parse().unwrap(), rng.range(lo, hi)).unwrap();
    }
    a
}

#[test]
fn design_equations_agree_with_the_general_solver() {
    let mut rng = Rng::new(21);
    for _ in 0..50 {
        let mut a = random_arm(&mut rng);
        a.solve(&[ArmParam::M1, ArmParam::M2]).unwrap();
        let (d, note) = a.as_linkage().unwrap();
        assert!(note.is_none());
        let e = d.energy_check();
        assert!(e.balanced, "{e:?}");
        let eqs = DesignEquations::derive(d.linkage());
        assert!(eqs.residuals(d.values()).iter().all(|r| r.abs() < 1e-9));
        // The general solver finds the same masses from the linkage's own equations.
        let mut start = d.clone();
        start.set(Param::M(2), 0.0).unwrap();
        start.set(Param::M(3), 0.0).unwrap();
        let r = start.solve(&[Param::M(2), Param::M(3)], &SolveOptions::default()).unwrap();
        assert_eq!(r.status, SolveStatus::Solved, "{:?}", r.diagnosis());
        assert!((r.design.get(Param::M(2)) - a.get(ArmParam::M1)).abs() < 1e-9);
        assert!((r.design.get(Param::M(3)) - a.get(ArmParam::M2)).abs() < 1e-9);
    }
}

#[test]
fn rotating_the_attachments_keeps_planar_balance() {
    let mut rng = Rng::new(22);
    for _ in 0..20 {
        let mut a = random_arm(&mut rng);
        a.solve(&[ArmParam::M1, ArmParam::M2]).unwrap();
        a.set(ArmParam::Alpha, rng.range(-1.5, 1.5)).unwrap();
        let (d, note) = a.as_linkage().unwrap();
        assert!(note.unwrap().contains("out of the plane"));
        assert!(d.energy_check().balanced);
    }
}

#[test]
fn unbalanced_arms_show_in_both_views() {
    let mut a = random_arm(&mut Rng::new(23));
    a.solve(&[ArmParam::M1, ArmParam::M2]).unwrap();
    a.set(ArmParam::M2, a.get(ArmParam::M2) * 1.2).unwrap();
    let e = a.balance_error();
    assert!(e.upper < 0.0 && e.lower < 0.0, "a heavier lower arm is lifted too little: {e:?}");
    assert!(!a.as_linkage().unwrap().0.energy_check().balanced);
}

#[test]
fn adjustments_rebalance_a_heavier_arm() {
    let mut a = random_arm(&mut Rng::new(24));
    a.solve(&[ArmParam::M1, ArmParam::M2]).unwrap();
    let (m1, m2) = (a.get(ArmParam::M1) * 1.3, a.get(ArmParam::M2) * 1.1);
    let adj = a.adjustments_for_masses(m1, m2);
    // Apply the d and b changes to the heavier arm: balanced again.
    let mut b = a.clone();
    b.set(ArmParam::M1, m1).unwrap();
    b.set(ArmParam::M2, m2).unwrap();
    b.set(ArmParam::D, a.get(ArmParam::D) + adj.delta_d_mm / 1000.0).unwrap();
    b.set(ArmParam::B, a.get(ArmParam::B) + adj.delta_b_mm / 1000.0).unwrap();
    let e = b.balance_error();
    assert!(e.upper.abs() < 1e-12 && e.lower.abs() < 1e-12, "{e:?}");
    // Or the c change instead of b.
    let mut c = b.clone();
    c.set(ArmParam::B, a.get(ArmParam::B)).unwrap();
    c.set(ArmParam::C, a.get(ArmParam::C) + adj.delta_c_mm / 1000.0).unwrap();
    assert!(c.balance_error().lower.abs() < 1e-12);
    // From lift errors: ΔF = 1 N at the elbow means d up by 1/k metres.
    let adj = a.adjustments(1.0, 0.0);
    assert!((adj.delta_d_mm - 1000.0 / a.get(ArmParam::K)).abs() < 1e-9);
}

#[test]
fn ideal_lines_match_hand_computed_values() {
    let mut a = ArmDesign::default();
    for (n, v) in [("m1", 1.0), ("m2", 1.0), ("L", 0.3), ("s2", 0.15)] {
        a.set(n.parse().unwrap(), v).unwrap();
    }
    let rig = Rig { ms_kg: 0.6, ss_m: 0.2 };
    // F_el = 9.81 − 0.6·9.81·0.2/0.3 = 5.886 N; F_wr = 9.81 N.
    let p = a.ideal(&rig, 90.0, 90.0);
    assert!((p.f_b1 - 5.886).abs() < 1e-12 && (p.f_b2 - 9.81).abs() < 1e-12);
    // φ1 = 90°, φ3 = 90°: sin(180°) = 0, so F_A = F_el + F_wr = 15.696 N.
    assert!((p.f_a - 15.696).abs() < 1e-9, "{}", p.f_a);
    // φ1 = 90°, φ3 = 30°: F_A = 5.886 + 9.81 (0.3·0.5 + 0.15·sin 120°)/(0.3·0.5) = 24.193… N.
    let p = a.ideal(&rig, 90.0, 30.0);
    let want = 5.886 + 9.81 * (0.15 + 0.15 * 120f64.to_radians().sin()) / 0.15;
    assert!((p.f_a - want).abs() < 1e-9 && (want - 24.1917).abs() < 1e-3, "{} {want}", p.f_a);
}

#[test]
fn the_bundled_arm_support_is_balanced() {
    let p = poise_core::io::examples::example("arm-support").unwrap();
    let d = p.design().unwrap();
    assert!(d.energy_check().balanced);
    let arm = p.arm.as_ref().unwrap().design().unwrap();
    let e = arm.balance_error();
    assert!(e.upper.abs() < 1e-9 && e.lower.abs() < 1e-9);
    let (lin, _) = arm.as_linkage().unwrap();
    for prm in
        [Param::K(1), Param::K(2), Param::Ay(1), Param::Ay(2), Param::Bx(1), Param::Bx(2), Param::M(2), Param::M(3)]
    {
        assert!((lin.get(prm) - d.get(prm)).abs() < 1e-12, "{prm}");
    }
    assert_eq!(p.arm.as_ref().unwrap().rig, Some(Rig { ms_kg: 0.8, ss_m: 0.23 }));
}

/// L3, which the arm-support project sets only for the drawing, is no arm parameter: editing it
/// leaves the linkage following the arm (issue 37 §4); an attachment moved does not.
#[test]
fn the_drawn_lower_arm_length_is_not_an_arm_parameter() {
    let p = poise_core::io::examples::example("arm-support").unwrap();
    let arm = p.arm.as_ref().unwrap().design().unwrap();
    let mut d = p.design().unwrap();
    assert!(arm.linkage_deviation(&d).unwrap().is_empty());
    d.set(Param::L(3), 0.4).unwrap();
    assert!(arm.linkage_deviation(&d).unwrap().is_empty(), "L3 is drawing-only");
    assert!(d.energy_check().balanced, "and moves no balance");
    d.set(Param::Ay(1), 0.1).unwrap();
    assert_eq!(arm.linkage_deviation(&d).unwrap(), vec!["ay1".to_string()]);
}
