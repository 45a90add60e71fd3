//! Subdivision schemes: the physical springs act exactly as the virtual one (force and moment on
//! both bodies) for random parameters and random rigid motions; composed trees too.

#![allow(clippy::unwrap_used, clippy::panic)]

use poise_core::linkage::pose::{joint_angles, pose_from_joint_angles as absolute_pose};
use poise_core::subdivision::scheme::{
    Body, Element, Plan, Scheme, bodies, build, build_plan, clearance, part_kind, segment_distance, verify,
};
use poise_core::subdivision::spec::{Stock, analyse, limb_axes, posed_springs, tree_of};

use crate::support;
use proptest::prelude::*;
use support::band_records;

fn top(p: [f64; 3], q: [f64; 3], k: f64) -> Element {
    Element { p, q, k, p_body: Body::Fixed, q_body: Body::Moving }
}

fn scheme(kind: usize, ratio: f64, offset: f64, ring: usize, plane_rad: f64) -> Scheme {
    match kind {
        0 => Scheme::V { ratio, offset, plane_rad },
        1 => Scheme::Serial { ratio },
        2 => Scheme::X { ratio, offset, far_offset: None, plane_rad },
        3 => Scheme::ParallelV { ratio, offset, plane_rad },
        4 => Scheme::Hollow { ring, radius: offset.abs(), p_radius: 0.0 },
        _ => Scheme::Parallel { ratio, offset, plane_rad },
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn every_exact_scheme_is_equivalent(kind in 0usize..5, ratio in 0.05f64..0.95, offset in 0.01f64..0.2, ring in 2usize..12, plane in -3.0f64..3.0,
        px in -0.5f64..0.5, py in -0.5f64..0.5, qx in -0.5f64..0.5, qy in -0.5f64..0.5, qz in -0.3f64..0.3, k in 10.0f64..2000.0, seed in any::<u64>()) {
        let t = build(top([px, py, 0.0], [qx + 1.0, qy, qz], k), &[scheme(kind, ratio, offset, ring, plane)]).unwrap();
        let c = verify(&t, 40, seed).unwrap();
        prop_assert!(c.max_force_error < 1e-9 && c.max_moment_error < 1e-9, "{:?}", c);
        prop_assert!(c.exact_when.starts_with("always"));
        let total: f64 = t.leaves().iter().filter(|e| e.p_body == Body::Fixed || e.q_body == Body::Moving).map(|e| e.k).sum();
        prop_assert!(total > 0.0);
    }

    #[test]
    fn parallel_is_exact_only_without_rotation(ratio in 0.05f64..0.95, offset in 0.02f64..0.2, seed in any::<u64>()) {
        let t = build(top([0.0, 0.0, 0.0], [0.4, 0.1, 0.0], 300.0), &[Scheme::Parallel { ratio, offset, plane_rad: 0.0 }]).unwrap();
        let c = verify(&t, 40, seed).unwrap();
        prop_assert!(c.max_force_error < 1e-9, "the force is always exact: {:?}", c);
        prop_assert!(c.max_force_error_translation_only < 1e-9 && c.max_moment_error_translation_only < 1e-9);
        prop_assert!(c.max_moment_error > 1e-6, "a relative rotation adds a moment: {:?}", c);
        prop_assert!(c.exact_when.contains("parallel"));
    }
}

#[test]
fn a_composed_tree_stays_equivalent() {
    // An X-shape of V-shapes of hollow rings, in 3D.
    let levels = [
        Scheme::X { ratio: 0.4, offset: 0.05, far_offset: None, plane_rad: 0.0 },
        Scheme::V { ratio: 0.3, offset: 0.03, plane_rad: 0.0 },
        Scheme::Hollow { ring: 6, radius: 0.02, p_radius: 0.0 },
    ];
    let t = build(top([0.0, 0.0, 0.0], [0.3, 0.2, 0.1], 500.0), &levels).unwrap();
    assert_eq!(t.leaves().len(), 4 * 2 * 6);
    let c = verify(&t, 100, 7).unwrap();
    assert!(c.max_force_error < 1e-9 && c.max_moment_error < 1e-9, "{c:?}");
    // Serial in serial: two knots chained.
    let t = build(
        top([0.0, 0.0, 0.0], [0.3, 0.0, 0.0], 100.0),
        &[Scheme::Serial { ratio: 0.3 }, Scheme::Serial { ratio: 0.6 }],
    )
    .unwrap();
    assert!(t.leaves().iter().any(|e| matches!((e.p_body, e.q_body), (Body::Knot(_), Body::Knot(_)))));
    let c = verify(&t, 50, 8).unwrap();
    assert!(c.max_force_error < 1e-9 && c.max_moment_error < 1e-9, "{c:?}");
}

#[test]
fn serial_stiffnesses_and_knot() {
    let t = build(top([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 100.0), &[Scheme::Serial { ratio: 0.25 }]).unwrap();
    let l = t.leaves();
    assert!((l[0].k - 400.0).abs() < 1e-9 && (l[1].k - 100.0 / 0.75).abs() < 1e-9);
    assert_eq!(l[0].q, [0.25, 0.0, 0.0]);
    // k1 k2 / (k1 + k2) = k
    assert!((l[0].k * l[1].k / (l[0].k + l[1].k) - 100.0).abs() < 1e-9);
}

#[test]
fn bad_parameters_are_refused() {
    let s = top([0.0; 3], [1.0, 0.0, 0.0], 100.0);
    for bad in [
        Scheme::V { ratio: 0.0, offset: 0.1, plane_rad: 0.0 },
        Scheme::V { ratio: 0.5, offset: 0.0, plane_rad: 0.0 },
        Scheme::Serial { ratio: 1.0 },
        Scheme::Hollow { ring: 1, radius: 0.1, p_radius: 0.0 },
        Scheme::Hollow { ring: 4, radius: -1.0, p_radius: 0.0 },
        Scheme::X { ratio: f64::NAN, offset: 0.1, far_offset: None, plane_rad: 0.0 },
    ] {
        assert!(build(s.clone(), &[bad]).is_err(), "{bad:?}");
    }
    assert!(build(top([f64::NAN, 0.0, 0.0], [1.0, 0.0, 0.0], 1.0), &[]).is_err());
    // Numbers that overflow are refused, not reported as exact.
    let e = build(top([0.0; 3], [1e300, 0.0, 0.0], 1e308), &[Scheme::Serial { ratio: 0.5 }]).unwrap_err();
    assert!(e.to_string().contains("range of numbers"), "{e}");
    // Trees that would not fit are refused before they are made.
    let ring = Scheme::Hollow { ring: 1000, radius: 0.01, p_radius: 0.0 };
    let e = build(s.clone(), &[ring, ring, ring, ring]).unwrap_err().to_string();
    assert!(e.contains("physical springs is too many"), "{e}");
    let serial = Scheme::Serial { ratio: 0.5 };
    let e = build(s, &[serial; 8]).unwrap_err().to_string();
    assert!(e.contains("floating knots"), "{e}");
}

#[test]
fn clearance_of_a_ring_around_a_limb() {
    // A hollow ring of radius 30 mm around a limb of radius 20 mm along the working line clears it
    // near the ring; the springs converge on P, so they come closer there.
    let t =
        build(top([0.0, 0.0, 0.0], [0.3, 0.0, 0.0], 100.0), &[Scheme::Hollow { ring: 8, radius: 0.03, p_radius: 0.0 }])
            .unwrap();
    let c = clearance(&t, ([0.25, 0.0, 0.0], [0.3, 0.0, 0.0]), 0.02);
    assert!(c > 0.0 && c < 0.01, "{c}");
    assert!(clearance(&t, ([0.0, 0.0, 0.0], [0.3, 0.0, 0.0]), 0.02) < 0.0, "the cone meets the axis at P");
    assert!((segment_distance([0.0; 3], [1.0, 0.0, 0.0], [0.5, 1.0, 0.0], [0.5, 2.0, 0.0]) - 1.0).abs() < 1e-12);
}

fn v(ratio: f64, offset: f64, plane_rad: f64) -> Scheme {
    Scheme::V { ratio, offset, plane_rad }
}

fn parallel(ratio: f64, offset: f64, plane_rad: f64) -> Scheme {
    Scheme::Parallel { ratio, offset, plane_rad }
}

fn serial_v_parallel(h: f64, a: f64, w: f64, plane_rad: f64) -> Plan {
    Plan {
        split: Scheme::Serial { ratio: h },
        children: vec![Some(Plan::new(v(a, w, plane_rad))), Some(Plan::new(parallel(a, w, plane_rad)))],
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    /// A parallel pair from a floating link is exact for every motion: the link turns to stay
    /// parallel to the other body (the serial V + parallel scheme).
    #[test]
    fn serial_v_parallel_is_exact_through_its_floating_link(h in 0.1f64..0.9, a in 0.1f64..0.9, w in 0.02f64..0.2,
        plane in -3.0f64..3.0, qx in 0.2f64..0.6, qy in -0.3f64..0.3, seed in any::<u64>()) {
        let t = build_plan(top([0.0, 0.0, 0.0], [qx, qy, 0.0], 400.0), &serial_v_parallel(h, a, w, plane)).unwrap();
        assert_eq!(t.leaves().len(), 4);
        let c = verify(&t, 40, seed).unwrap();
        prop_assert!(c.exact(), "{:?}", c);
        prop_assert!(c.exact_when.starts_with("always"));
        // The floating link carries two points: a link, not a knot.
        let floating: Vec<_> = bodies(&t).into_iter().filter(|(b, _)| matches!(b, Body::Knot(_))).collect();
        prop_assert_eq!(floating.len(), 1);
        prop_assert_eq!(part_kind(&floating[0].1), "link");
    }

    /// Plans survive the project file and rebuild the same tree.
    #[test]
    fn plans_round_trip(kind in 0usize..6, ratio in 0.05f64..0.95, offset in 0.01f64..0.2, ring in 2usize..8, plane in -3.0f64..3.0) {
        let mut plan = Plan::new(scheme(kind, ratio, offset, ring, plane));
        plan.set_child(1, Some(serial_v_parallel(0.3, 0.4, 0.05, plane)));
        let json = serde_json::to_string(&plan).unwrap();
        let back: Plan = serde_json::from_str(&json).unwrap();
        prop_assert_eq!(&back, &plan);
        let t = build_plan(top([0.0; 3], [0.5, 0.1, 0.0], 100.0), &plan).unwrap();
        prop_assert_eq!(t.plan().unwrap(), plan.clone());
        prop_assert!(verify(&t, 20, 3).unwrap().max_force_error < 1e-9);
    }
}

#[test]
fn levels_and_plans_agree_and_bad_plans_are_refused() {
    let levels = [Scheme::X { ratio: 0.4, offset: 0.05, far_offset: None, plane_rad: 0.0 }, v(0.3, 0.03, 1.0)];
    let s = top([0.0, 0.0, 0.0], [0.3, 0.2, 0.1], 500.0);
    assert_eq!(build(s.clone(), &levels).unwrap(), build_plan(s.clone(), &Plan::levels(&levels).unwrap()).unwrap());
    let mut plan = Plan::new(v(0.5, 0.1, 0.0));
    plan.children = vec![None, None, None];
    let e = build_plan(s.clone(), &plan).unwrap_err().to_string();
    assert!(e.contains("makes 2 springs") && e.contains("lists 3"), "{e}");
    assert!(build(top([0.0; 3], [1.0, 0.0, 0.0], -5.0), &[]).unwrap_err().to_string().contains("positive stiffness"));
    // Setting and clearing children.
    let mut p = Plan::new(Scheme::Serial { ratio: 0.5 });
    p.set_child(0, Some(Plan::new(v(0.5, 0.1, 0.0))));
    assert_eq!(p.children.len(), 2);
    assert!(p.at(&[0]).is_some() && p.at(&[1]).is_none());
    p.set_child(0, None);
    assert!(p.children.is_empty());
    // An X whose far end stays one spring: three springs, still exact.
    let x = Scheme::X { ratio: 0.3, offset: 0.2, far_offset: Some(0.0), plane_rad: std::f64::consts::FRAC_PI_2 };
    let t = build(s, &[x]).unwrap();
    assert_eq!(t.leaves().len(), 3);
    assert!(verify(&t, 50, 1).unwrap().exact());
}

#[test]
fn plane_angle_turns_the_offsets_about_the_working_line() {
    let s = top([0.0; 3], [0.4, 0.0, 0.0], 100.0);
    let t = build(s.clone(), &[v(0.5, 0.2, std::f64::consts::FRAC_PI_2)]).unwrap();
    let l = t.leaves();
    // In the plane of the linkage the offset is along y; turned by 90° it is along z.
    assert!((l[0].q[2] + 0.1).abs() < 1e-12 && (l[1].q[2] - 0.1).abs() < 1e-12 && l[0].q[1].abs() < 1e-12);
    let t0 = build(s, &[v(0.5, 0.2, 0.0)]).unwrap();
    assert!((t0.leaves()[1].q[1] - 0.1).abs() < 1e-12 && t0.leaves()[1].q[2] == 0.0);
}

/// The reference arm support's two subdivided springs, as its project stores them.
#[test]
fn reference_arm_support_subdivisions_are_exact_and_clear_the_arm() {
    let p = poise_core::io::examples::example("arm-support").unwrap();
    let d = p.design().unwrap();
    let ws = p.workspace.clone().unwrap();
    assert_eq!(p.subdivisions.len(), 2);
    let reports: Vec<_> =
        p.subdivisions.iter().map(|s| analyse(&d, s, &p.limbs, &ws, p.stock(), None).unwrap()).collect();
    for r in &reports {
        assert!(r.check.exact(), "{:?}", r.check);
        assert!(r.workspace_max_force_error < 1e-9 && r.workspace_max_moment_error < 1e-9, "{r:?}");
        assert_eq!(r.poses, 625);
        assert_eq!(r.clearance.len(), 2);
        for c in &r.clearance {
            assert!(c.min_clearance_m > 0.0 && c.poses_cutting == 0, "{} {c:?}", r.name);
        }
        assert!(r.warnings.is_empty(), "{:?}", r.warnings);
        // Independently, by energy: physical minus virtual is the same in every pose.
        assert!(r.energy_scale_j > 1.0 && r.energy_offset_spread_j <= 1e-12 * r.energy_scale_j, "{r:?}");
        // The leaves' stiffnesses add up per end as the virtual spring's (1/k = Σ 1/k_series).
        let k = d.get(poise_core::Param::K(r.spring));
        let at_fixed: f64 = r.leaves.iter().filter(|l| l.p_body == "link 1").map(|l| l.k_n_per_m).sum();
        let at_moving: f64 = r.leaves.iter().filter(|l| l.q_body == "link 3").map(|l| l.k_n_per_m).sum();
        assert!((1.0 / at_fixed + 1.0 / at_moving - 1.0 / k).abs() < 1e-12 / k, "{at_fixed} {at_moving} {k}");
    }
    // Top: a floating link beside the upper arm, the V from the world's point, the parallel pair
    // to two points either side of the lower arm.
    let top = &reports[0];
    assert_eq!(top.leaves.len(), 4);
    let floating = top.parts.iter().find(|p| p.kind == "floating").unwrap();
    assert_eq!(floating.shape, "link");
    let moving = top.parts.iter().find(|p| p.link == 3).unwrap();
    assert_eq!(moving.points_local_m.len(), 2);
    for q in &moving.points_local_m {
        assert!((q[2].abs() - 0.06).abs() < 1e-12, "{q:?}");
    }
    // Bottom: the fixed attachment split to the chest and behind the shoulder (±100 mm out of the
    // plane), the knot of the X between them and the lower arm.
    let bottom = &reports[1];
    let fixed = bottom.parts.iter().find(|p| p.link == 1).unwrap();
    let mut z: Vec<f64> = fixed.points_local_m.iter().map(|p| p[2]).collect();
    z.sort_by(f64::total_cmp);
    assert!((z[0] + 0.1).abs() < 1e-12 && (z[1] - 0.1).abs() < 1e-12, "{z:?}");
    assert!(fixed.points_local_m.iter().all(|p| (p[1] + 0.06).abs() < 1e-12));
    assert_eq!(bottom.parts.iter().find(|p| p.kind == "floating").unwrap().shape, "point");
    // A parallel pair straight between the world and the lower arm, in the plane, is not exact
    // when they turn: the force check, the energy check and the warnings say so.
    let mut par = p.subdivisions[0].clone();
    par.plan = Some(Plan::new(parallel(0.5, 0.12, 0.0)));
    let r = analyse(&d, &par, &p.limbs, &ws, p.stock(), None).unwrap();
    assert!(r.check.exact_when.contains("parallel") && r.workspace_max_moment_error > 1e-6);
    assert!(r.energy_offset_spread_j > 1e-6 * r.energy_scale_j, "{r:?}");
    assert!(r.warnings.iter().any(|w| w.contains("energy")) && r.warnings.iter().any(|w| w.contains("parallel")));
    // Stacked out of the plane, the same pair is exact for the planar linkage (a turn about z
    // leaves the z offsets alone), though not under a general 3D turn.
    par.plan = Some(Plan::new(parallel(0.5, 0.12, std::f64::consts::FRAC_PI_2)));
    let r = analyse(&d, &par, &p.limbs, &ws, p.stock(), None).unwrap();
    assert!(r.check.exact_when.contains("parallel"));
    assert!(r.workspace_max_force_error < 1e-9 && r.workspace_max_moment_error < 1e-9);
    assert!(r.energy_offset_spread_j <= 1e-12 * r.energy_scale_j);
    assert!(!r.warnings.iter().any(|w| w.contains("exact")), "{:?}", r.warnings);
    // Without the subdivision the same springs cut through the arm.
    for s in &p.subdivisions {
        let mut plain = s.clone();
        plain.plan = None;
        let r = analyse(&d, &plain, &p.limbs, &ws, p.stock(), None).unwrap();
        assert!(r.clearance.iter().any(|c| c.min_clearance_m < 0.0), "{:?}", r.clearance);
        assert!(!r.warnings.is_empty());
    }
}

/// Clearance and lengths against an independent computation at a few poses.
#[test]
fn workspace_sweep_matches_direct_geometry() {
    let p = poise_core::io::examples::example("arm-support").unwrap();
    let d = p.design().unwrap();
    let ws = p.workspace.clone().unwrap();
    let spec = &p.subdivisions[1];
    let r = analyse(&d, spec, &p.limbs, &ws, Stock::default(), None).unwrap();
    let (tree, from, to) = tree_of(&d, spec, &ws).unwrap();
    assert_eq!((from, to), (1, 3));
    for joints in [[-0.5, 0.8], [0.2, 2.0], [0.52, 0.79]] {
        let pose = absolute_pose(&joints);
        let posed = posed_springs(&d, &tree, from, to, &ws, &pose).unwrap();
        // The virtual spring follows the design's own attachment points.
        let (a, b) = d.geometry(&pose).springs[1];
        assert!((posed.virtual_spring.0[0] - a[0]).abs() < 1e-12 && (posed.virtual_spring.1[1] - b[1]).abs() < 1e-12);
        // The X's knot sits where the series springs balance: on the virtual line at h = 0.2.
        let knot = posed.leaves[0].1;
        for i in 0..2 {
            let x = a[i] + 0.2 * (b[i] - a[i]);
            assert!((knot[i] - x).abs() < 1e-9, "{knot:?} vs {x}");
        }
        for (i, (pp, qq, _)) in posed.leaves.iter().enumerate() {
            let l = ((qq[0] - pp[0]).powi(2) + (qq[1] - pp[1]).powi(2) + (qq[2] - pp[2]).powi(2)).sqrt();
            let range = r.leaves[i].length_range_m;
            assert!(l >= range[0] - 1e-3 && l <= range[1] + 1e-3, "{l} {range:?}");
        }
        let axes = limb_axes(&d, &p.limbs, &pose);
        for (c, (a0, a1, rad)) in r.clearance.iter().zip(axes) {
            let here = posed
                .leaves
                .iter()
                .map(|(pp, qq, _)| segment_distance(*pp, *qq, a0, a1) - rad)
                .fold(f64::INFINITY, f64::min);
            assert!(here >= c.min_clearance_m - 1e-3, "{here} < {}", c.min_clearance_m);
        }
    }
    // A sweep stays bounded however many joints: a grid while it fits, random poses beyond.
    let wide = poise_core::linkage::pose::Workspace { steps: 25, ..Default::default() };
    assert_eq!(wide.poses(1).len(), 25);
    assert_eq!(wide.poses(2).len(), 625);
    assert_eq!(wide.poses(3).len(), 16usize.pow(3));
    for joints in [12, 40] {
        let poses = wide.poses(joints);
        assert_eq!(poses.len(), poise_core::linkage::pose::MAX_SWEEP_POSES);
        assert!(poses.iter().all(|p| p.len() == joints && p.iter().all(|a| a.is_finite())));
    }
    // Workspace angles: relative joints ↔ absolute links.
    assert_eq!(joint_angles(&absolute_pose(&[0.25, 0.5])), vec![0.25, 0.5]);
}

/// Band counts per physical spring from a band material's zero-free-length stiffness.
#[test]
fn band_counts_per_physical_spring() {
    let mut m = band_records::band_a();
    let z = m.refit().unwrap().zfls.clone().unwrap();
    let mut p = poise_core::io::examples::example("arm-support").unwrap();
    p.materials.push(m);
    p.subdivisions[0].material = Some("band A".into());
    p.subdivisions[0].mount_offset_m = 0.02;
    let back = poise_core::Project::from_json_str(&p.to_json_string()).unwrap();
    assert_eq!(back.subdivisions, p.subdivisions);
    let d = p.design().unwrap();
    let r = analyse(&d, &p.subdivisions[0], &p.limbs, p.workspace.as_ref().unwrap(), p.stock(), None).unwrap();
    for l in &r.leaves {
        let b = l.bands.as_ref().unwrap();
        assert_eq!(b.bands, (l.k_n_per_m / z.zfls_k).round().max(1.0) as u32);
        assert!((b.stiffness_ratio - b.bands as f64 * z.zfls_k / l.k_n_per_m).abs() < 1e-12);
        assert!((b.band_length_range_m[0] - l.length_range_m[0] - 0.02).abs() < 1e-12);
        assert_eq!(
            b.within_zfls_range,
            b.band_length_range_m[0] >= z.range[0] && b.band_length_range_m[1] <= z.range[1]
        );
        if !b.within_zfls_range {
            assert!(r.warnings.iter().any(|w| w.contains("linear range")));
        }
    }
    // Bad references in a project are refused, naming the problem.
    let mut bad = p.clone();
    bad.subdivisions[0].material = Some("nope".into());
    assert!(poise_core::Project::from_json_str(&bad.to_json_string()).unwrap_err().to_string().contains("nope"));
    let mut bad = p.clone();
    bad.subdivisions[1].spring = 1;
    assert!(poise_core::Project::from_json_str(&bad.to_json_string()).unwrap_err().to_string().contains("twice"));
    let mut bad = p.clone();
    bad.limbs[0].link = 7;
    assert!(poise_core::Project::from_json_str(&bad.to_json_string()).unwrap_err().to_string().contains("upper arm"));
    let mut bad = p;
    bad.workspace.as_mut().unwrap().joint_ranges_rad.pop();
    assert!(
        poise_core::Project::from_json_str(&bad.to_json_string()).unwrap_err().to_string().contains("joint ranges")
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    /// Any scheme on either half of a serial split stays exact: the floating knot or link takes
    /// its equilibrium, turning where a parallel pair makes it. Only a parallel pair on both
    /// halves fixes the link's turn twice, and then the tree is exact only without rotation.
    #[test]
    fn any_scheme_on_either_half_of_a_serial_split(a in 0usize..6, b in 0usize..6, h in 0.2f64..0.8, ratio in 0.1f64..0.9,
        offset in 0.02f64..0.1, plane in -3.0f64..3.0, seed in any::<u64>()) {
        let plan = Plan {
            split: Scheme::Serial { ratio: h },
            children: vec![Some(Plan::new(scheme(a, ratio, offset, 5, plane))), Some(Plan::new(scheme(b, ratio, offset, 4, plane)))],
        };
        let t = build_plan(top([0.0, 0.1, 0.0], [0.4, -0.1, 0.0], 300.0), &plan).unwrap();
        let c = verify(&t, 30, seed).unwrap();
        prop_assert!(c.max_force_error_translation_only < 1e-9 && c.max_moment_error_translation_only < 1e-9, "{:?}", c);
        if a == 5 && b == 5 {
            prop_assert!(c.exact_when.contains("parallel"), "{:?}", c);
        } else {
            prop_assert!(c.exact(), "{a} {b} {:?}", c);
        }
    }
}

/// A hollow ring on a cylinder (rings at both ends): the force is exact, the moment only while
/// the bodies do not turn; from a floating link (after a serial split) it is exact again.
#[test]
fn hollow_cylinder_is_exact_without_rotation_or_from_a_floating_link() {
    let cyl = Scheme::Hollow { ring: 8, radius: 0.04, p_radius: 0.04 };
    let s = top([0.0, 0.0, 0.0], [0.35, 0.1, 0.0], 250.0);
    let t = build(s.clone(), &[cyl]).unwrap();
    let l = t.leaves();
    // Every spring parallel to the working line, 40 mm from it.
    for e in &l {
        let d = [e.q[0] - e.p[0], e.q[1] - e.p[1], e.q[2] - e.p[2]];
        assert!((d[0] - 0.35).abs() < 1e-12 && (d[1] - 0.1).abs() < 1e-12 && d[2].abs() < 1e-12);
    }
    let c = verify(&t, 60, 4).unwrap();
    assert!(c.max_force_error < 1e-9 && c.max_moment_error > 1e-6, "{c:?}");
    assert!(c.max_moment_error_translation_only < 1e-9 && c.exact_when.contains("parallel"));
    let plan = Plan { split: Scheme::Serial { ratio: 0.5 }, children: vec![None, Some(Plan::new(cyl))] };
    let c = verify(&build_plan(s, &plan).unwrap(), 60, 5).unwrap();
    assert!(c.exact(), "{c:?}");
}
