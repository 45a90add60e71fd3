//! The design space (issue 13): the building block grows balanced linkages, and an
//! under-determined solve reports its balanced family.

#![allow(clippy::unwrap_used, clippy::panic)]

use poise_core::linkage::grow::{NewLink, grow};
use poise_core::{Design, DesignEquations, Linkage, Param, SolveOptions, SolveStatus};

/// One moving link balanced by one spring from the world to its distal joint.
fn one_balanced_link() -> Design {
    let mut d = Design::new(Linkage::from_pairs(None, &[(1, 2)]).unwrap());
    for (p, v) in
        [(Param::L(2), 0.3), (Param::M(2), 1.0), (Param::Sx(2), 0.15), (Param::K(1), 200.0), (Param::Bx(1), 0.3)]
    {
        d.set(p, v).unwrap();
    }
    let r = d.solve(&[Param::Ax(1), Param::Ay(1)], &SolveOptions::default()).unwrap();
    assert_eq!(r.status, SolveStatus::Solved);
    r.design
}

fn assert_balanced(d: &Design, what: &str) {
    let eqs = DesignEquations::derive(d.linkage());
    let res = eqs.residuals(d.values());
    let scale: f64 = d.values().iter().map(|v| v.abs()).fold(1.0, f64::max);
    assert!(res.iter().all(|r| r.abs() < 1e-9 * scale * scale), "{what}: residuals {res:?}");
    let e = d.energy_check();
    assert!(e.balanced, "{what}: energy spread {} of {}", e.energy_spread, e.energy_scale);
}

#[test]
fn grown_five_times_from_one_link_stays_balanced_with_n_springs_for_n_links() {
    let mut d = one_balanced_link();
    assert_balanced(&d, "start");
    let links = [
        (0.25, 0.8, [0.1, 0.02]),
        (0.2, 0.5, [0.08, -0.01]),
        (0.3, 1.2, [0.15, 0.0]),
        (0.15, 0.3, [0.05, 0.03]),
        (0.22, 0.6, [0.1, 0.0]),
    ];
    for (step, (l, m, s)) in links.into_iter().enumerate() {
        d = grow(&d, 1, NewLink { length_m: l, mass_kg: m, com_m: s }, 0.5).unwrap();
        let moving = d.linkage().links() - 1;
        assert_eq!(moving, step + 2);
        assert_eq!(d.linkage().springs().len(), moving, "n moving links balanced by n springs");
        assert_balanced(&d, &format!("growth {}", step + 1));
        if step == 0 {
            // Example 1's topology: two bi-articular springs from the world to link 3.
            let pairs: Vec<(usize, usize)> = d.linkage().springs().iter().map(|s| (s.from, s.to)).collect();
            assert_eq!(pairs, [(1, 3), (1, 3)]);
        }
    }
    assert_eq!(d.linkage().links(), 7);
}

#[test]
fn a_spring_that_does_not_qualify_is_refused_by_name() {
    let d = one_balanced_link();
    let link = NewLink { length_m: 0.2, mass_kg: 0.5, com_m: [0.1, 0.0] };
    let mut off = d.clone();
    off.set(Param::Bx(1), 0.2).unwrap();
    let e = grow(&off, 1, link, 0.5).unwrap_err().to_string();
    assert!(e.contains("spring 1") && e.contains("distal joint"), "{e}");
    let e = grow(&d, 2, link, 0.5).unwrap_err().to_string();
    assert!(e.contains("springs 1..1"), "{e}");
    let e = grow(&d, 1, link, 1.5).unwrap_err().to_string();
    assert!(e.contains("split"), "{e}");
    // A spring between moving links.
    let two = grow(&d, 1, link, 0.5).unwrap();
    let between = two.add_spring(2, 3).unwrap();
    let e = grow(&between, 3, link, 0.5).unwrap_err().to_string();
    assert!(e.contains("starts on link 2"), "{e}");
}

/// Example 2 with k2 also unknown: a one-dimensional family (k2 with B2 ∝ 1/k2), whose tangent
/// keeps the equations at zero to first order.
#[test]
fn an_underdetermined_solve_has_its_balanced_family() {
    let d = poise_core::examples::example("paper1-ex2-case4").unwrap().design().unwrap();
    let unknowns: Vec<Param> =
        ["ax1", "bx1", "by1", "bx2", "by2", "k1", "k2"].iter().map(|n| n.parse().unwrap()).collect();
    let r = d.solve(&unknowns, &SolveOptions::default()).unwrap();
    assert_eq!(r.status, SolveStatus::Underdetermined);
    let eqs = DesignEquations::derive(r.design.linkage());
    let f = poise_core::linkage::solve::family(&eqs, &r.design, &unknowns, &r.free);
    assert_eq!(f.dimension, 1);
    let t = &f.tangent[0];
    assert!(t["k2"] > 0.9, "{t:?}");
    // Along the tangent the residuals grow quadratically (doubling the step quadruples them);
    // along k2 alone, linearly.
    let step = |h: f64, dir: &dyn Fn(&str) -> f64| {
        let mut x = r.design.clone();
        for p in &unknowns {
            x.set(*p, r.design.get(*p) + h * dir(&p.to_string())).unwrap();
        }
        eqs.residuals(x.values()).iter().map(|v| v.abs()).fold(0.0, f64::max)
    };
    let along = |n: &str| t[n];
    let (r1, r2) = (step(10.0, &along), step(20.0, &along));
    assert!(r2 / r1 > 3.5 && r2 / r1 < 4.5, "second order along the family: {r1}, {r2}");
    let k2_only = |n: &str| if n == "k2" { 1.0 } else { 0.0 };
    let (q1, q2) = (step(10.0, &k2_only), step(20.0, &k2_only));
    assert!(q2 / q1 > 1.8 && q2 / q1 < 2.2 && q1 > 10.0 * r1, "first order off it: {q1}, {q2}");
}

/// Example 2: A1 with k1 (and the springs' other attachments) following lies on the ray through J1 at the paper's angle (eq. 18d/20),
/// where k1 > 0; B1 with k1 and A1 following is a single point (eq. 19).
#[test]
fn loci_of_a1_and_b1_in_example_2() {
    use poise_core::linkage::locus::{LocusKind, LocusPoint, locus};
    let d = poise_core::examples::example("paper1-ex2-case4").unwrap();
    let mut d = d.design().unwrap();
    let unknowns: Vec<Param> = ["ax1", "bx1", "by1", "bx2", "by2", "k1"].iter().map(|n| n.parse().unwrap()).collect();
    d = d.solve(&unknowns, &SolveOptions::default()).unwrap().design;
    // k1 and the springs' other attachments follow.
    let follow = [Param::K(1), Param::Bx(1), Param::By(1), Param::Bx(2), Param::By(2)];
    let a1 = locus(&d, LocusPoint::A(1), &follow, 0.05).unwrap();
    assert_eq!(a1.kind, LocusKind::Curve, "{:?}", a1.notes);
    assert!(a1.points.len() > 10, "{:?}", a1.notes);
    let (m2, m3, l2, sx2, sy2) = (2.0, 2.0, 0.3, 0.1, -0.1);
    let dir = [m2 * sy2, m2 * sx2 + m3 * l2];
    for p in &a1.points {
        // On the line through J1 with the paper's direction.
        let cross = p[0] * dir[1] - p[1] * dir[0];
        assert!(cross.abs() < 1e-7, "{p:?} off the ray");
        assert!(p[0] * dir[0] + p[1] * dir[1] > 0.0, "{p:?} on the side where k1 > 0");
    }
    let b1 = locus(&d, LocusPoint::B(1), &[Param::K(1), Param::Ax(1)], 0.05).unwrap();
    assert_eq!(b1.kind, LocusKind::Point);
    assert_eq!(b1.dimension, 0);
}
