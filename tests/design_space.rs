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

/// Example 2, case 4, solved for its unknowns (ax1, B1, B2, k1).
fn example2_solved() -> Design {
    let d = poise_core::examples::example("paper1-ex2-case4").unwrap().design().unwrap();
    let unknowns: Vec<Param> = ["ax1", "bx1", "by1", "bx2", "by2", "k1"].iter().map(|n| n.parse().unwrap()).collect();
    d.solve(&unknowns, &SolveOptions::default()).unwrap().design
}

/// Example 2: A1 with k1 (and the springs' other attachments) following lies on the ray through J1 at the paper's angle (eq. 18d/20),
/// where k1 > 0; B1 with k1 and A1 following is a single point (eq. 19).
#[test]
fn loci_of_a1_and_b1_in_example_2() {
    use poise_core::linkage::locus::{LocusKind, LocusPoint, locus};
    let d = example2_solved();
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
    // The benchmarked curve: 0.3 m each way in 1.5 mm steps, every position on the ray and
    // balanced by the full energy check.
    let long = poise_core::linkage::locus::locus_with_step(&d, LocusPoint::A(1), &follow, 0.3, 0.0015).unwrap();
    println!("benchmarked curve: {} points, {:?}", long.points.len(), long.notes);
    assert!(long.points.len() >= 200, "{:?}", long.notes);
    for p in long.points.iter().step_by(10) {
        assert!((p[0] * dir[1] - p[1] * dir[0]).abs() < 1e-7, "{p:?} off the ray");
        let mut at = d.clone();
        at.set(Param::Ax(1), p[0]).unwrap();
        at.set(Param::Ay(1), p[1]).unwrap();
        let r = at.solve(&follow, &SolveOptions::default()).unwrap();
        assert_eq!(r.status, SolveStatus::Solved, "at {p:?}");
        assert_balanced(&r.design, "a position of the curve");
    }
    assert!(long.notes.iter().any(|n| n.contains("k1")), "the J1 end is where k1 changes sign: {:?}", long.notes);
    let b1 = locus(&d, LocusPoint::B(1), &[Param::K(1), Param::Ax(1)], 0.05).unwrap();
    assert_eq!(b1.kind, LocusKind::Point);
    assert_eq!(b1.dimension, 0);
}

/// Loci from wherever the point stands (issue 21 §2): from the stored, unsolved example (k1 = 0,
/// B1 at the origin) A1's locus is still the paper's ray and B1's the eq. 19 point; the start is
/// moved onto the set first and the locus says where from and where to.
#[test]
fn loci_from_the_stored_example_project_the_start_onto_the_set() {
    use poise_core::linkage::locus::{LocusKind, LocusPoint, locus};
    let stored = poise_core::examples::example("paper1-ex2-case4").unwrap().design().unwrap();
    let solved = example2_solved();
    let (m2, m3, l2, sx2, sy2) = (2.0, 2.0, 0.3, 0.1, -0.1);
    let dir = [m2 * sy2, m2 * sx2 + m3 * l2];
    let follow = [Param::K(1), Param::Bx(1), Param::By(1), Param::Bx(2), Param::By(2)];
    let a1 = locus(&stored, LocusPoint::A(1), &follow, 0.05).unwrap();
    assert_eq!(a1.kind, LocusKind::Curve, "{:?}", a1.notes);
    let moved = a1.moved_to_m.expect("A1 at the origin with k1 = 0 is off the set");
    assert_eq!(a1.given_m, [0.0, 0.1]);
    assert!((moved[0] * dir[1] - moved[1] * dir[0]).abs() < 1e-7, "moved to {moved:?}, off the ray");
    assert!(a1.notes.iter().any(|n| n.contains("off the locus")), "{:?}", a1.notes);
    for p in &a1.points {
        assert!((p[0] * dir[1] - p[1] * dir[0]).abs() < 1e-7, "{p:?} off the ray");
    }
    // B1 with k1, ax1, B2 following: one point, eq. 19's, whatever the start.
    let follow = [Param::K(1), Param::Ax(1), Param::Bx(2), Param::By(2)];
    let b1 = locus(&stored, LocusPoint::B(1), &follow, 0.05).unwrap();
    assert_eq!(b1.kind, LocusKind::Point, "{:?}", b1.notes);
    let want = [solved.get(Param::Bx(1)), solved.get(Param::By(1))];
    let got = b1.points[0];
    assert!((got[0] - want[0]).abs() < 1e-9 && (got[1] - want[1]).abs() < 1e-9, "{got:?} vs eq. 19's {want:?}");
    assert!(b1.moved_to_m.is_some());
}

/// Keep-balanced dragging (the tracker behind Alt-drag): a target on the locus is reached, one
/// off it is projected onto it, a drag across J1 stops where k1 would reach zero; every step is
/// balanced by the full independent energy check.
#[test]
fn keep_balanced_steps_follow_the_locus_and_stop_where_k1_would_vanish() {
    use poise_core::linkage::locus::LocusPoint;
    use poise_core::linkage::track::{Stop, Tracker};
    let d = example2_solved();
    let follow = [Param::K(1), Param::Bx(1), Param::By(1), Param::Bx(2), Param::By(2)];
    let t = Tracker::new(&d, LocusPoint::A(1), &follow).unwrap();
    let (m2, m3, l2, sx2, sy2): (f64, f64, f64, f64, f64) = (2.0, 2.0, 0.3, 0.1, -0.1);
    let dir = [m2 * sy2, m2 * sx2 + m3 * l2];
    let n = (dir[0] * dir[0] + dir[1] * dir[1]).sqrt();
    let u = [dir[0] / n, dir[1] / n];
    let a1 = [d.get(Param::Ax(1)), d.get(Param::Ay(1))];
    let r0 = a1[0] * u[0] + a1[1] * u[1];
    // Along the ray: reached exactly; k1 ∝ 1/|A1|.
    let on = [u[0] * r0 * 1.5, u[1] * r0 * 1.5];
    let s = t.step(&d, on).unwrap();
    assert!(s.reached);
    assert_balanced(&s.design, "on the ray");
    assert!((s.design.get(Param::K(1)) * 1.5 - d.get(Param::K(1))).abs() < 1e-6 * d.get(Param::K(1)));
    // 10 mm off the ray: the nearest point of the ray.
    let off = [on[0] - 0.01 * u[1], on[1] + 0.01 * u[0]];
    let s = t.step(&d, off).unwrap();
    assert!(!s.reached);
    let p = s.position_m;
    assert!((p[0] * u[1] - p[1] * u[0]).abs() < 1e-7, "{p:?} off the ray");
    assert!(((p[0] - on[0]).powi(2) + (p[1] - on[1]).powi(2)).sqrt() < 1e-4, "{p:?} is not the nearest");
    assert_balanced(&s.design, "projected");
    // A drag in small steps towards and past J1: it stops before k1 changes sign.
    let mut cur = d.clone();
    let mut stopped = None;
    for i in 1..=40 {
        let r = r0 * (1.0 - i as f64 / 20.0);
        match t.step(&cur, [u[0] * r, u[1] * r]) {
            Ok(s) => cur = s.design,
            Err(e) => {
                stopped = Some(e);
                break;
            }
        }
    }
    assert!(cur.get(Param::K(1)) > 0.0);
    assert_balanced(&cur, "before the stop");
    assert!(matches!(stopped, Some(Stop::StiffnessSign(Param::K(1))) | Some(Stop::NoBalance)), "{stopped:?}");
}

/// The arm support: A1 of the top spring with the springs' stiffnesses and distal attachments
/// following lies on ax1 = 0 (as sy2 = ax2 = 0 in K[1,2]a); a drag step is projected there.
#[test]
fn keep_balanced_arm_support_a1_stays_on_its_line() {
    use poise_core::linkage::locus::LocusPoint;
    use poise_core::linkage::track::Tracker;
    let d = poise_core::examples::example("arm-support").unwrap().design().unwrap();
    let follow: Vec<Param> = ["k1", "k2", "bx1", "by1", "bx2", "by2"].iter().map(|n| n.parse().unwrap()).collect();
    let t = Tracker::new(&d, LocusPoint::A(1), &follow).unwrap();
    let mut cur = d.clone();
    for i in 1..=10 {
        let target = [0.004, 0.09 + 0.002 * i as f64];
        let s = t.step(&cur, target).unwrap();
        assert!(!s.reached);
        assert!(s.position_m[0].abs() < 1e-9, "{:?}", s.position_m);
        assert!((s.position_m[1] - target[1]).abs() < 1e-6, "{:?}", s.position_m);
        cur = s.design;
    }
    assert_balanced(&cur, "after ten steps");
    assert!(Tracker::new(&d, LocusPoint::A(1), &[Param::Ax(1)]).is_err());
    assert!(Tracker::new(&d, LocusPoint::A(1), &[]).is_err());
}

/// A keep-balanced drag of the arm support's A1 down onto J1 (k1, B1 and k2 following): k1
/// grows as 1/ay1; the drag never leaves an unbalanced or out-of-range design behind, whatever
/// the pointer does.
#[test]
fn keep_balanced_drag_onto_a_pole_never_leaves_an_unbalanced_design() {
    use poise_core::linkage::locus::LocusPoint;
    use poise_core::linkage::track::Tracker;
    let d = poise_core::examples::example("arm-support").unwrap().design().unwrap();
    let follow: Vec<Param> = ["k1", "bx1", "by1", "k2"].iter().map(|n| n.parse().unwrap()).collect();
    let t = Tracker::new(&d, LocusPoint::A(1), &follow).unwrap();
    let mut cur = d.clone();
    let mut stops = 0;
    for ay in [0.08, 0.05, 0.01, 1e-3, 1e-5, 1e-7, 1e-9, 1e-12, 0.0, -1e-9, -0.01] {
        match t.step(&cur, [0.0, ay]) {
            Ok(s) => {
                cur = s.design;
                assert_balanced(&cur, &format!("at ay1 = {ay}"));
                assert!(cur.get(Param::K(1)) > 0.0 && cur.get(Param::K(1)) <= 1e9);
            }
            Err(_) => stops += 1,
        }
    }
    assert!(stops >= 2, "the pole and the far side stop the drag");
}

/// The same drag bounded by its start (what the workbench does): it stops before k1 grows past
/// a hundred times its starting value, and says so.
#[test]
fn a_bounded_keep_balanced_drag_stops_before_the_pole() {
    use poise_core::linkage::locus::LocusPoint;
    use poise_core::linkage::track::{Stop, Tracker};
    let d = poise_core::examples::example("arm-support").unwrap().design().unwrap();
    let follow: Vec<Param> = ["k1", "bx1", "by1", "k2"].iter().map(|n| n.parse().unwrap()).collect();
    let t = Tracker::new(&d, LocusPoint::A(1), &follow).unwrap();
    let mut cur = d.clone();
    let mut last = None;
    for i in 1..=100 {
        match t.step_bounded(&cur, [0.0, 0.09 * (1.0 - i as f64 / 100.0)], &d) {
            Ok(s) => cur = s.design,
            Err(e) => {
                last = Some(e);
                break;
            }
        }
    }
    assert_eq!(last, Some(Stop::StiffnessGrowth(Param::K(1))));
    assert!(last.unwrap().to_string().contains("k1 would grow past 100 times"));
    assert!(cur.get(Param::K(1)) <= 100.0 * d.get(Param::K(1)));
    assert_balanced(&cur, "where the drag stopped");
}

/// Relations on the new project's pendulum (issue 21 §2): K[1,2]a gives k1 only as 0/0 there
/// (its coefficient holds ax1 = 0), so the elimination takes k1 from K[1,2]b, whose formula
/// is defined and equals the solved k1; with every choice degenerate the answer says which.
#[test]
fn relations_avoid_a_block_that_is_degenerate_at_the_design() {
    use poise_core::linkage::relations::{relations, relations_at};
    let mut d = Design::new(Linkage::from_pairs(None, &[(1, 2)]).unwrap());
    for (n, v) in [("L2", 0.3), ("m2", 1.0), ("sx2", 0.15), ("ay1", 0.1), ("bx1", 0.15), ("k1", 98.1)] {
        d.set_named(n, v).unwrap();
    }
    let eqs = DesignEquations::derive(d.linkage());
    let k1 = [Param::K(1)];
    let plain = relations(&eqs, &k1, &[]).unwrap();
    let at = relations_at(&eqs, &k1, &[], Some(d.values())).unwrap();
    assert!(at.degenerate_at_design.is_empty(), "{:?}", at.degenerate_at_design);
    let r = &at.relations[0];
    assert_eq!(r.unknown, "k1");
    // The formula is defined at the design and gives the balancing stiffness.
    let solved = d.solve(&k1, &SolveOptions::default()).unwrap().design.get(Param::K(1));
    assert!((solved - 98.1).abs() < 1e-9);
    let block = &at.blocks[0];
    assert_ne!(block.equations, vec!["K[1,2]a".to_string()], "{:?} (plain: {:?})", at.blocks, plain.blocks);
    // With ay1 = 0 as well, both blocks read 0/0 at the design: said, by name.
    d.set_named("ay1", 0.0).unwrap();
    let both = relations_at(&eqs, &k1, &[], Some(d.values())).unwrap();
    assert_eq!(both.degenerate_at_design.len(), 1, "{both:?}");
    assert!(both.degenerate_at_design[0].contains("vanishes at the design"), "{:?}", both.degenerate_at_design);
}

/// A region locus: the arm support's lower-arm centre of mass S3 with both springs' stiffness
/// and distal attachments following is free in two directions. Its positions lie within the
/// radius, each is balanced with the followers re-solved, and its edge is among them.
#[test]
fn a_region_locus_is_balanced_within_its_radius_and_its_edge_is_on_it() {
    use poise_core::linkage::locus::{LocusKind, LocusPoint, locus};
    let b = poise_core::Balanced::from_project(&poise_core::examples::example("arm-support").unwrap()).unwrap();
    let d = b.design();
    let followers: Vec<Param> =
        ["k1", "k2", "bx1", "bx2", "by1", "by2"].iter().map(|n| d.linkage().parse_param(n).unwrap()).collect();
    let radius = 0.05;
    let l = locus(d, LocusPoint::S(3), &followers, radius).unwrap();
    assert_eq!(l.kind, LocusKind::Region);
    assert_eq!(l.dimension, 2);
    let (s0, edge) = (l.given_m, l.boundary.clone().unwrap());
    assert!(l.points.len() > 100 && !edge.is_empty(), "{} points, {} on the edge", l.points.len(), edge.len());
    assert!(l.points.iter().all(|p| ((p[0] - s0[0]).powi(2) + (p[1] - s0[1]).powi(2)).sqrt() <= radius + 1e-12));
    assert!(edge.iter().all(|e| l.points.iter().any(|p| (p[0] - e[0]).abs() < 1e-12 && (p[1] - e[1]).abs() < 1e-12)));
    // A few positions re-solved on their own: a balanced design exists there (six followers for
    // fewer independent equations: a family, of which the solver shows one, energy-checked).
    for p in l.points.iter().step_by(l.points.len() / 5) {
        let mut moved = d.clone();
        moved.set(Param::Sx(3), p[0]).unwrap();
        moved.set(Param::Sy(3), p[1]).unwrap();
        let r = moved.solve(&followers, &SolveOptions::default()).unwrap();
        let balanced = r.is_solved() || (r.status == SolveStatus::Underdetermined && r.energy.balanced);
        assert!(balanced, "S3 at {p:?}: {:?}", r.status);
    }
}
