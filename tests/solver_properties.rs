//! Solver and derivation properties: random designs solved then verified by the independent
//! energy check, chains of 3 and more moving links, the invariances the method predicts, the
//! diagnosis of under- and over-determined systems, and the derivation against the geometry.

#![allow(clippy::unwrap_used, clippy::panic)]

use poise_core::math::rng::Rng;
use poise_core::{Design, DesignEquations, Linkage, Param, SolveMethod, SolveOptions, SolveStatus};
use proptest::prelude::*;

fn paper_layout() -> Linkage {
    Linkage::from_pairs(None, &[(1, 3), (2, 3)]).unwrap()
}

fn set(d: &mut Design, pairs: &[(&str, f64)]) {
    for (n, v) in pairs {
        d.set_named(n, *v).unwrap();
    }
}

fn params(d: &Design, names: &[&str]) -> Vec<Param> {
    names.iter().map(|n| d.linkage().parse_param(n).unwrap()).collect()
}

fn value(r: &poise_core::SolveReport, p: Param) -> f64 {
    r.design.get(p)
}

fn complete_design(links: usize, rng: &mut Rng) -> Design {
    poise_core::linkage::synth::complete_design(links, rng).unwrap()
}

fn all_b(d: &Design) -> Vec<Param> {
    poise_core::linkage::synth::distal_attachments(d.linkage())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    /// Random designs of the paper's layout, solved for the paper's six unknowns, verified.
    #[test]
    fn random_paper_layout_designs_solve_and_verify(
        ay1 in 0.03f64..0.2, k2 in 100.0f64..1500.0, m2 in 0.3f64..5.0, m3 in 0.3f64..5.0,
        l2 in 0.15f64..0.5, sx2 in 0.02f64..0.3, sy2 in -0.1f64..0.1, sx3 in 0.02f64..0.3, sy3 in -0.1f64..0.1,
        ax2 in 0.02f64..0.3, ay2 in -0.12f64..0.12,
    ) {
        let mut d = Design::new(paper_layout());
        set(&mut d, &[("ay1", ay1), ("k2", k2), ("m2", m2), ("m3", m3), ("L2", l2), ("sx2", sx2),
            ("sy2", sy2), ("sx3", sx3), ("sy3", sy3), ("ax2", ax2), ("ay2", ay2)]);
        let r = d.solve(&params(&d, &["ax1", "bx1", "by1", "bx2", "by2", "k1"]), &SolveOptions::default()).unwrap();
        prop_assert_eq!(r.status, SolveStatus::Solved, "{:?}", r.diagnosis());
        // Independent re-check of the answer from scratch.
        let e = r.design.energy_check_with(300, 99);
        prop_assert!(e.balanced && e.energy_spread <= 1e-9 * e.energy_scale, "{:?}", e);
        // k1 from the closed form of K[1,2]b.
        let k1 = (m2 * 9.81 * sx2 + m3 * 9.81 * l2) / (ay1 * l2);
        prop_assert!((value(&r, Param::K(1)) - k1).abs() <= 1e-9 * k1);
    }

    /// Rotating spring 2's attachments about joint J2 together keeps a balanced design balanced.
    #[test]
    fn rotating_spring2_about_j2_keeps_balance(alpha in -3.1f64..3.1, case in 1usize..=4) {
        let p = poise_core::io::examples::example(&format!("paper1-ex2-case{case}")).unwrap();
        let d = p.design().unwrap();
        let r = d.solve(&p.unknowns().unwrap(), &SolveOptions::default()).unwrap();
        prop_assert!(r.is_solved());
        let mut d = r.design.clone();
        let (c, s) = (alpha.cos(), alpha.sin());
        let l2 = d.get(Param::L(2));
        let (ax, ay) = (d.get(Param::Ax(2)) - l2, d.get(Param::Ay(2)));
        let (bx, by) = (d.get(Param::Bx(2)), d.get(Param::By(2)));
        d.set(Param::Ax(2), l2 + c * ax - s * ay).unwrap();
        d.set(Param::Ay(2), s * ax + c * ay).unwrap();
        d.set(Param::Bx(2), c * bx - s * by).unwrap();
        d.set(Param::By(2), s * bx + c * by).unwrap();
        let e = d.energy_check();
        prop_assert!(e.balanced, "{:?}", e);
        let eqs = DesignEquations::derive(d.linkage());
        for res in eqs.residuals(d.values()) {
            prop_assert!(res.abs() < 1e-9);
        }
    }

    /// Scaling a spring's stiffness by s and its distal attachment by 1/s keeps a one-block
    /// spring's contribution, so balance.
    #[test]
    fn stiffness_attachment_scaling_keeps_balance(sc in 0.2f64..5.0) {
        let p = poise_core::io::examples::example("paper1-ex2-case4").unwrap();
        let r = p.design().unwrap().solve(&p.unknowns().unwrap(), &SolveOptions::default()).unwrap();
        let mut d = r.design.clone();
        d.set(Param::K(2), d.get(Param::K(2)) * sc).unwrap();
        d.set(Param::Bx(2), d.get(Param::Bx(2)) / sc).unwrap();
        d.set(Param::By(2), d.get(Param::By(2)) / sc).unwrap();
        prop_assert!(d.energy_check().balanced);
    }

    /// The design equations are the pose-dependent part of the energy from the geometry:
    /// U(θ) − Σ_{a<b} [K[a,b]a cos(θb − θa) + K[a,b]b sin(θb − θa)] is the same in every pose,
    /// for random layouts and random (unbalanced) values.
    #[test]
    fn equations_are_the_energys_pose_dependence(seed in any::<u64>(), links in 2usize..8, nspr in 1usize..10) {
        let mut rng = Rng::new(seed);
        let l = poise_core::linkage::synth::random_layout(links, nspr, &mut rng).unwrap();
        let mut d = Design::new(l.clone());
        for p in l.params() {
            if p != Param::G {
                d.set(p, rng.range(-1.0, 1.0)).unwrap();
            }
        }
        let eqs = DesignEquations::derive(&l);
        prop_assert_eq!(eqs.len(), links * (links - 1));
        let r = eqs.residuals(d.values());
        let mut first = None;
        for _ in 0..20 {
            let pose: Vec<f64> = (2..=links).map(|_| rng.range(-3.2, 3.2)).collect();
            let th = |u: usize| if u == 1 { 0.0 } else { pose[u - 2] };
            let mut k_part = 0.0;
            for (i, e) in eqs.equations().iter().enumerate() {
                let (a, b) = e.block;
                let dth = th(b) - th(a);
                k_part += r[i] * match e.entry { poise_core::Entry::A => dth.cos(), poise_core::Entry::B => dth.sin() };
            }
            let diff = d.pose_energy(&pose).total_j() - k_part;
            let f = *first.get_or_insert(diff);
            prop_assert!((diff - f).abs() < 1e-9, "{diff} vs {f}");
        }
    }
}

/// Chains of 2 to 5 moving links, every link pair joined by a spring: solving for every
/// distal attachment is linear and exact.
#[test]
fn chains_of_three_and_more_moving_links_solve_linearly() {
    let mut rng = Rng::new(11);
    for links in 3..=6 {
        for _ in 0..5 {
            let d = complete_design(links, &mut rng);
            let r = d.solve(&all_b(&d), &SolveOptions::default()).unwrap();
            assert_eq!(r.status, SolveStatus::Solved, "{links} links: {:?}", r.diagnosis());
            assert_eq!(r.method, SolveMethod::Linear);
            assert_eq!(r.rank, links * (links - 1));
            assert!(r.energy.energy_spread <= 1e-9 * r.energy.energy_scale);
            assert!(r.energy.max_joint_torque < 1e-9);
        }
    }
}

/// The same chains with stiffnesses and normal offsets as unknowns: a nonlinear system,
/// solved by Levenberg–Marquardt and verified.
#[test]
fn chains_solve_nonlinearly_for_stiffnesses() {
    let mut rng = Rng::new(12);
    for links in 3..=5 {
        let d = complete_design(links, &mut rng);
        let balanced = d.solve(&all_b(&d), &SolveOptions::default()).unwrap();
        assert!(balanced.is_solved());
        let nspr = d.linkage().springs().len();
        let unknowns: Vec<Param> = (1..=nspr).flat_map(|j| [Param::K(j), Param::By(j)]).collect();
        // Start 10 % away from the balanced design.
        let mut start = balanced.design.clone();
        for &p in &unknowns {
            start.set(p, start.get(p) * rng.range(0.9, 1.1)).unwrap();
        }
        let r = start.solve(&unknowns, &SolveOptions::default()).unwrap();
        assert_eq!(r.status, SolveStatus::Solved, "{links} links: {:?}", r.diagnosis());
        assert_eq!(r.method, SolveMethod::LevenbergMarquardt);
        assert!(r.energy.balanced);
    }
}

#[test]
fn underdetermined_names_the_free_unknown() {
    let p = poise_core::io::examples::example("paper1-ex2-case4").unwrap();
    let d = p.design().unwrap();
    let r = d.solve(&params(&d, &["ax1", "bx1", "by1", "bx2", "by2", "k1", "k2"]), &SolveOptions::default()).unwrap();
    assert_eq!(r.status, SolveStatus::Underdetermined, "{:?}", r.diagnosis());
    assert_eq!(r.rank, 6);
    assert_eq!(r.free.len(), 1);
    // The answer found is still one balanced design.
    assert!(r.energy.balanced);
    assert!(r.diagnosis()[0].contains("left free"));
}

#[test]
fn parallel_twin_springs_leave_one_stiffness_free() {
    // Springs 2 and 3 are identical 2-3 springs: only k2 + k3 matters.
    let l = Linkage::from_pairs(None, &[(1, 3), (2, 3), (2, 3)]).unwrap();
    let mut d = Design::new(l);
    let p = poise_core::io::examples::example("paper1-ex2-case4").unwrap();
    let base = p.design().unwrap().solve(&p.unknowns().unwrap(), &SolveOptions::default()).unwrap().design;
    for (prm, v) in base.named_values() {
        d.set(prm, v).unwrap();
    }
    for (n, v) in [
        ("ax3", base.get(Param::Ax(2))),
        ("ay3", base.get(Param::Ay(2))),
        ("bx3", base.get(Param::Bx(2))),
        ("by3", base.get(Param::By(2))),
    ] {
        d.set_named(n, v).unwrap();
    }
    let r = d.solve(&params(&d, &["k2", "k3"]), &SolveOptions::default()).unwrap();
    assert_eq!(r.method, SolveMethod::Linear);
    assert_eq!(r.status, SolveStatus::Underdetermined, "{:?}", r.diagnosis());
    assert_eq!(r.free, vec![Param::K(3)]);
    assert_eq!(r.rank, 1);
    // K[2,3]a and K[2,3]b both involve only k2 + k3 (by1 ≠ 0 in case 4, so neither vanishes).
    assert_eq!(r.dependent, vec!["K[2,3]b".to_string()], "{:?} {:?}", r.dropped, r.diagnosis());
    assert!((value(&r, Param::K(2)) + value(&r, Param::K(3)) - 600.0).abs() < 1e-9);
}

#[test]
fn overdetermined_names_the_inconsistent_equations() {
    let p = poise_core::io::examples::example("paper1-ex2-case1").unwrap();
    let d = p.design().unwrap(); // ax1 = bx1 = ... = 0, not balanced
    // Only spring 2's attachment unknown: K[1,2]b has no unknown left and is not met.
    let r = d.solve(&params(&d, &["bx2", "by2"]), &SolveOptions::default()).unwrap();
    assert_eq!(r.status, SolveStatus::Inconsistent);
    assert!(r.inconsistent.contains(&"K[1,2]b".to_string()), "{:?}", r.inconsistent);
    assert!(r.dropped.contains(&"K[1,2]a".to_string()), "{:?}", r.dropped);

    // A linear system where a later equation contradicts an earlier one.
    let mut d2 = d.clone();
    set(&mut d2, &[("bx1", 0.2)]);
    let r = d2.solve(&params(&d2, &["k1"]), &SolveOptions::default()).unwrap();
    assert_eq!(r.method, SolveMethod::Linear);
    assert_eq!(r.status, SolveStatus::Inconsistent);
    assert!(!r.inconsistent.contains(&"K[1,2]b".to_string()), "first equation defines k1: {:?}", r.inconsistent);
    assert!(r.inconsistent.contains(&"K[1,3]b".to_string()), "{:?}", r.inconsistent);

    // Nonlinear and over-determined: five unknowns for six independent equations (case 2 needs
    // by2 ≠ 0, here held at 0).
    let d = poise_core::io::examples::example("paper1-ex2-case2").unwrap().design().unwrap();
    let r = d.solve(&params(&d, &["ax1", "bx1", "by1", "bx2", "k1"]), &SolveOptions::default()).unwrap();
    assert_eq!(r.status, SolveStatus::Inconsistent, "{:?}", r.diagnosis());
    assert_eq!(r.inconsistent.len(), 1);
}

#[test]
fn negative_stiffness_is_an_answer_with_a_warning() {
    let p = poise_core::io::examples::example("paper1-ex2-case1").unwrap();
    let mut d = p.design().unwrap();
    set(&mut d, &[("ay1", -0.1)]);
    let r = d.solve(&p.unknowns().unwrap(), &SolveOptions::default()).unwrap();
    assert_eq!(r.status, SolveStatus::Solved);
    assert!((value(&r, Param::K(1)) + 261.6).abs() < 1e-9);
    assert_eq!(r.warnings.len(), 1);
    assert!(r.warnings[0].contains("negative stiffness"), "{:?}", r.warnings);
}

#[test]
fn derivatives_are_exact() {
    let eqs = DesignEquations::derive(&paper_layout());
    let mut rng = Rng::new(5);
    let x: Vec<f64> = eqs.var_names().iter().map(|_| rng.range(-2.0, 2.0)).collect();
    for e in eqs.equations() {
        for v in 0..x.len() {
            let d = e.poly.derivative(v).eval(&x);
            let h = 1e-6;
            let mut xp = x.clone();
            xp[v] += h;
            let mut xm = x.clone();
            xm[v] -= h;
            let fd = (e.poly.eval(&xp) - e.poly.eval(&xm)) / (2.0 * h);
            assert!((d - fd).abs() < 1e-6, "{} d/d{}: {d} vs {fd}", e.name(), eqs.var_names()[v]);
        }
    }
}

#[test]
fn joint_torques_are_minus_the_energy_gradient() {
    let p = poise_core::io::examples::example("paper1-ex2-case2").unwrap();
    let d = p.design().unwrap(); // unbalanced as stored
    let pose = [0.4, -1.1];
    let t = d.joint_torques(&pose);
    let h = 1e-6;
    // Joint J1 rotates links 2 and 3 together; J2 rotates link 3.
    let grads = [
        (d.pose_energy(&[pose[0] + h, pose[1] + h]).total_j() - d.pose_energy(&[pose[0] - h, pose[1] - h]).total_j())
            / (2.0 * h),
        (d.pose_energy(&[pose[0], pose[1] + h]).total_j() - d.pose_energy(&[pose[0], pose[1] - h]).total_j())
            / (2.0 * h),
    ];
    for i in 0..2 {
        assert!((t[i] + grads[i]).abs() < 1e-6, "J{}: torque {} vs −dU {}", i + 1, t[i], -grads[i]);
    }
    assert!(t[0].abs() > 1.0, "the unbalanced design has a real torque");
    // The springs' part alone, from their tensions k·L, is minus the springs' energy gradient;
    // a tension law twice as strong doubles it.
    let spring_u = |q: [f64; 2]| d.pose_energy(&q).spring_j;
    let ts = d.spring_torques_with(&pose, |j, l| Ok::<_, ()>(d.get(poise_core::Param::K(j)) * l)).unwrap();
    let sg = [
        (spring_u([pose[0] + h, pose[1] + h]) - spring_u([pose[0] - h, pose[1] - h])) / (2.0 * h),
        (spring_u([pose[0], pose[1] + h]) - spring_u([pose[0], pose[1] - h])) / (2.0 * h),
    ];
    let t2 = d.spring_torques_with(&pose, |j, l| Ok::<_, ()>(2.0 * d.get(poise_core::Param::K(j)) * l)).unwrap();
    for i in 0..2 {
        assert!((ts[i] + sg[i]).abs() < 1e-6, "J{}: {} vs {}", i + 1, ts[i], -sg[i]);
        assert!((t2[i] - 2.0 * ts[i]).abs() < 1e-9 * (1.0 + ts[i].abs()));
    }
}

#[test]
fn twenty_link_chain_derives() {
    let mut rng = Rng::new(3);
    let l = poise_core::linkage::synth::random_layout(20, 40, &mut rng).unwrap();
    assert_eq!(l.springs().len(), 40);
    let eqs = DesignEquations::derive(&l);
    assert_eq!(eqs.len(), 380);
    assert!(eqs.equations().iter().all(|e| e.poly.degree() <= 3));
}
