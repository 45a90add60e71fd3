//! Reproduction of the method's paper: Example 2 (springs 1-3 and 2-3), its four balanced
//! cases, derived, solved and verified by Poise. The paper's values are the expected answers.

#![allow(clippy::unwrap_used, clippy::panic)]

use poise_core::io::examples;
use poise_core::{DesignEquations, Linkage, Param, SolveMethod, SolveOptions, SolveStatus};

/// (case, ax2, ay2, sy2) → (ax1, bx1, by1, bx2, by2, k1), as printed in the paper (4 digits).
const CASES: [(u32, [f64; 3], [f64; 6]); 4] = [
    (1, [0.15, 0.0, 0.0], [0.0, 0.1125, 0.0, -0.0981, 0.0, 261.6]),
    (2, [0.18, -0.09, 0.0], [0.0, 0.1125, 0.0, -0.0785, -0.0589, 261.6]),
    (3, [0.15, 0.0, -0.1], [-0.025, 0.1059, 0.0265, -0.0923, -0.0231, 261.6]),
    (4, [0.18, -0.09, -0.1], [-0.025, 0.1059, 0.0265, -0.06, -0.0739, 261.6]),
];

const UNKNOWNS: [&str; 6] = ["ax1", "bx1", "by1", "bx2", "by2", "k1"];

fn design_for(case: &(u32, [f64; 3], [f64; 6])) -> poise_core::Design {
    let l = Linkage::from_pairs(None, &[(1, 3), (2, 3)]).unwrap();
    let mut d = poise_core::Design::new(l);
    for (n, v) in
        [("ay1", 0.1), ("k2", 600.0), ("m2", 2.0), ("m3", 2.0), ("L2", 0.3), ("sx2", 0.1), ("sx3", 0.15), ("sy3", 0.0)]
    {
        d.set_named(n, v).unwrap();
    }
    let [ax2, ay2, sy2] = case.1;
    d.set_named("ax2", ax2).unwrap();
    d.set_named("ay2", ay2).unwrap();
    d.set_named("sy2", sy2).unwrap();
    d
}

fn unknowns(d: &poise_core::Design) -> Vec<Param> {
    UNKNOWNS.iter().map(|n| d.linkage().parse_param(n).unwrap()).collect()
}

/// The paper rounds to 4 significant digits (or 4 decimals for small values).
fn assert_paper(name: &str, got: f64, paper: f64) {
    let tol = if paper.abs() >= 1.0 { 0.05 } else { 0.6e-4 };
    assert!((got - paper).abs() <= tol, "{name}: got {got}, paper {paper}");
}

#[test]
fn the_four_cases_solve_to_the_papers_values() {
    for case in &CASES {
        let d = design_for(case);
        let r = d.solve(&unknowns(&d), &SolveOptions::default()).unwrap();
        assert_eq!(r.status, SolveStatus::Solved, "case {}: {:?}", case.0, r.diagnosis());
        assert_eq!(r.method, SolveMethod::LevenbergMarquardt);
        assert_eq!(r.rank, 6);
        for ((p, v), paper) in r.solution.iter().zip(case.2) {
            assert_paper(&format!("case {} {p}", case.0), *v, paper);
        }
        // Verified twice: equations and the energy from the geometry.
        assert!(r.max_residual < 1e-10, "case {} residual {}", case.0, r.max_residual);
        assert!(r.energy.energy_spread < 1e-10, "case {} spread {}", case.0, r.energy.energy_spread);
        assert!(r.energy.max_joint_torque < 1e-10);
        assert!(r.energy.poses >= 200);
        assert!(r.warnings.is_empty());
    }
}

#[test]
fn k1_is_exactly_the_closed_form() {
    // From K[1,2]b: k1 = (m2 g sx2 + m3 g L2) / (ay1 L2).
    let d = design_for(&CASES[0]);
    let r = d.solve(&unknowns(&d), &SolveOptions::default()).unwrap();
    let k1 = r.solution.iter().find(|s| s.0 == Param::K(1)).unwrap().1;
    let exact = (2.0 * 9.81 * 0.1 + 2.0 * 9.81 * 0.3) / (0.1 * 0.3);
    assert!((k1 - exact).abs() < 1e-9 * exact, "{k1} vs {exact}");
}

#[test]
fn the_six_equations_match_the_paper() {
    let l = Linkage::from_pairs(None, &[(1, 3), (2, 3)]).unwrap();
    let eqs = DesignEquations::derive(&l);
    assert_eq!(eqs.len(), 6);
    // The paper's equations as closures over named values.
    type F = fn(&dyn Fn(&str) -> f64) -> f64;
    let paper: [F; 6] = [
        |v| -v("k1") * v("ax1") * v("L2") + v("m2") * v("g") * v("sy2"),
        |v| -v("k1") * v("ay1") * v("L2") + v("m2") * v("g") * v("sx2") + v("m3") * v("g") * v("L2"),
        |v| -v("k1") * (v("ax1") * v("bx1") + v("ay1") * v("by1")) + v("m3") * v("g") * v("sy3"),
        |v| v("k1") * (v("ax1") * v("by1") - v("ay1") * v("bx1")) + v("m3") * v("g") * v("sx3"),
        |v| v("k1") * v("bx1") * v("L2") - v("k2") * (v("ay2") * v("by2") - v("bx2") * (v("L2") - v("ax2"))),
        |v| -v("k1") * v("by1") * v("L2") - v("k2") * (v("ay2") * v("bx2") + v("by2") * (v("L2") - v("ax2"))),
    ];
    let names = eqs.var_names().to_vec();
    let mut rng = poise_core::math::rng::Rng::new(7);
    for _ in 0..50 {
        let x: Vec<f64> = names.iter().map(|_| rng.range(-3.0, 3.0)).collect();
        let v = |n: &str| x[names.iter().position(|m| m == n).unwrap()];
        for (i, f) in paper.iter().enumerate() {
            let got = eqs.equations()[i].poly.eval(&x);
            let want = f(&v);
            assert!((got - want).abs() <= 1e-12 * (1.0 + want.abs()), "equation {i}: {got} vs {want}");
        }
    }
    // And exactly as printed in machine form.
    assert_eq!(eqs.format_machine(0), "-k1*ax1*L2 + m2*g*sy2");
}

#[test]
fn the_bundled_examples_are_these_cases() {
    for case in &CASES {
        let p = examples::example(&format!("paper1-ex2-case{}", case.0)).unwrap();
        let d = p.design().unwrap();
        let u = p.unknowns().unwrap();
        let r = d.solve(&u, &SolveOptions::default()).unwrap();
        assert!(r.is_solved(), "{:?}", r.diagnosis());
        for ((_, v), paper) in r.solution.iter().zip(case.2) {
            assert_paper("example", *v, paper);
        }
    }
}
