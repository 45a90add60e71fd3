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

/// The symbols' values of a design, by variable, with the unknowns' values too (for evaluating a
/// relation at the design).
fn values_of(d: &poise_core::Design) -> Vec<f64> {
    d.values().to_vec()
}

/// Eq. 19: with unknowns {ax1, bx1, by1, bx2, by2, k1} and every other parameter a symbol, B1 is
/// a function of the link parameters alone, with the paper's denominator, exactly.
#[test]
fn relations_give_eq_19_for_b1() {
    use poise_core::linkage::relations::{RelationStatus, relations};
    let d = design_for(&CASES[3]);
    let eqs = DesignEquations::derive(d.linkage());
    let r = relations(&eqs, &unknowns(&d), &[]).unwrap();
    assert_eq!(r.status, RelationStatus::ClosedForm, "{:?}", r.blocks);
    assert_eq!(r.relations.len(), 6);
    // Blocks: k1, then ax1, then B1 from K[1,3], B2 from K[2,3].
    assert_eq!(r.blocks[0].unknowns, ["k1"]);
    assert_eq!(r.blocks[0].equations, ["K[1,2]b"]);
    assert_eq!(r.blocks[1].unknowns, ["ax1"]);
    let link_only = ["L2", "m2", "m3", "sx2", "sy2", "sx3", "sy3"];
    let by_name = |n: &str| r.relations.iter().find(|x| x.unknown == n).unwrap();
    for n in ["bx1", "by1"] {
        let rel = by_name(n);
        assert!(rel.depends_on.iter().all(|s| link_only.contains(&s.as_str())), "{n}: {:?}", rel.depends_on);
    }
    // The paper's formulas, at the case's values and at arbitrary ones.
    let eq19 = |v: &dyn Fn(&str) -> f64| {
        let (l2, m2, m3, sx2, sy2, sx3, sy3) = (v("L2"), v("m2"), v("m3"), v("sx2"), v("sy2"), v("sx3"), v("sy3"));
        let den = (l2 * m3 + m2 * sx2).powi(2) + m2 * m2 * sy2 * sy2;
        (
            (l2 * l2 * m3 * m3 * sx3 + l2 * m2 * m3 * (sx2 * sx3 + sy2 * sy3)) / den,
            (l2 * l2 * m3 * m3 * sy3 + l2 * m2 * m3 * (sx2 * sy3 - sx3 * sy2)) / den,
            den,
        )
    };
    let names = eqs.var_names().to_vec();
    let mut rng = poise_core::math::rng::Rng::new(19);
    for trial in 0..20 {
        let mut x = values_of(&d);
        if trial > 0 {
            for v in &mut x {
                *v = rng.range(0.05, 2.0);
            }
        }
        let get = |n: &str| x[names.iter().position(|m| m == n).unwrap()];
        let (bx1, by1, den) = eq19(&get);
        let (gx, gy) = (by_name("bx1").value_at(&x).unwrap(), by_name("by1").value_at(&x).unwrap());
        assert!((gx - bx1).abs() < 1e-12 * (1.0 + bx1.abs()), "bx1 {gx} vs {bx1}");
        assert!((gy - by1).abs() < 1e-12 * (1.0 + by1.abs()), "by1 {gy} vs {by1}");
        // Reduced: the denominator is the paper's, up to a constant factor.
        let ratio = by_name("bx1").value.den.eval(&x).unwrap() / den;
        let ratio0 = {
            let x0 = values_of(&d);
            let g0 = |n: &str| x0[names.iter().position(|m| m == n).unwrap()];
            by_name("bx1").value.den.eval(&x0).unwrap() / eq19(&g0).2
        };
        assert!(
            (ratio - ratio0).abs() < 1e-9 * ratio0.abs(),
            "denominator not the paper's: {}",
            by_name("bx1").denominator
        );
    }
    // Each relation at the case's symbols is what the solver finds.
    let solved = d.solve(&unknowns(&d), &SolveOptions::default()).unwrap();
    let x = values_of(&d);
    for (p, v) in &solved.solution {
        let rel = by_name(&p.to_string());
        assert!(
            (rel.value_at(&x).unwrap() - v).abs() < 1e-9 * (1.0 + v.abs()),
            "{p}: {} vs {v}",
            rel.value_at(&x).unwrap()
        );
    }
    assert!(r.remaining.is_empty(), "{:?}", r.remaining);
}

/// Eq. 20: with unknowns {ax1, ay1}, A1 lies on the ray through J1, inversely proportional to k1;
/// K[1,3] and K[2,3] become conditions on the other parameters.
#[test]
fn relations_give_eq_20_for_a1_and_the_rest_as_conditions() {
    use poise_core::linkage::relations::{RelationStatus, relations};
    let d = design_for(&CASES[3]);
    let eqs = DesignEquations::derive(d.linkage());
    let r = relations(&eqs, &[Param::Ax(1), Param::Ay(1)], &[]).unwrap();
    assert_eq!(r.status, RelationStatus::ClosedForm);
    let names = eqs.var_names().to_vec();
    let mut rng = poise_core::math::rng::Rng::new(20);
    for _ in 0..20 {
        let x: Vec<f64> = (0..names.len()).map(|_| rng.range(0.05, 2.0)).collect();
        let v = |n: &str| x[names.iter().position(|m| m == n).unwrap()];
        let ax1 = v("m2") * v("g") * v("sy2") / v("L2") / v("k1");
        let ay1 = (v("m2") * v("g") * v("sx2") + v("m3") * v("g") * v("L2")) / v("L2") / v("k1");
        let got = |n: &str| r.relations.iter().find(|x| x.unknown == n).unwrap().value_at(&x).unwrap();
        assert!((got("ax1") - ax1).abs() < 1e-12 * (1.0 + ax1.abs()));
        assert!((got("ay1") - ay1).abs() < 1e-12 * (1.0 + ay1.abs()));
    }
    // |A1| ∝ 1/k1: k1 is in the denominator, alone.
    let ax1 = r.relations.iter().find(|x| x.unknown == "ax1").unwrap();
    assert!(ax1.denominator.contains("k1"), "{}", ax1.expr);
    assert_eq!(r.remaining.len(), 4, "K[1,3] and K[2,3] are conditions: {:?}", r.remaining);
    assert!(r.conditions.iter().any(|c| c.contains("k1")), "{:?}", r.conditions);
    // Set values are exact: g = 9.81 is 981/100.
    let set = relations(&eqs, &[Param::Ax(1), Param::Ay(1)], &[(Param::G, 9.81)]).unwrap();
    let ax1 = set.relations.iter().find(|x| x.unknown == "ax1").unwrap();
    assert!(!ax1.depends_on.contains(&"g".to_string()) && ax1.expr.contains("981"), "{}", ax1.expr);
}
