//! Issue 25: the reference arm support realised with steel springs behind wires and pulleys,
//! both springs, by sizing and by the sample catalogue, checked by the energy check with the coil
//! law over its workspace.
#![allow(clippy::unwrap_used, clippy::panic)]

use poise_core::Param;
use poise_core::coil::catalogue::Catalogue;
use poise_core::coil::fit::{Source, SpringCoil, fit, realised_check};
use poise_core::coil::{Rank, Wire};

fn arm() -> (poise_core::linkage::model::Design, Vec<Vec<f64>>) {
    let p = poise_core::examples::example("arm-support").unwrap();
    let d = poise_core::Balanced::from_project(&p).unwrap().design().clone();
    (d, p.workspace.unwrap().poses(2))
}

fn music_wire() -> Wire {
    Wire::find("music-wire", &[]).unwrap()
}

fn sizing() -> Source {
    Source::Size { wire: music_wire(), index_range: [4.0, 12.0], max_utilisation: 1.0, rank: Rank::Mass }
}

fn catalogue() -> Source {
    Source::Catalogue {
        catalogue: Catalogue::sample().unwrap(),
        max_parallel: 4,
        max_utilisation: 1.0,
        rank: Rank::Mass,
        wire: music_wire(),
    }
}

fn realise(d: &poise_core::linkage::model::Design, poses: &[Vec<f64>], src: &Source, r: f64) -> Vec<SpringCoil> {
    (1..=2)
        .map(|j| {
            let f = fit(d, poses, j, src, None, r).unwrap();
            assert!(f.in_range, "spring {j}: {f:?}");
            // The range holds the wire's extensions s − δ over the workspace (|AB| itself at r = 0).
            let ext = [f.pulley.path_range_m[0] - f.pulley.offset_m, f.pulley.path_range_m[1] - f.pulley.offset_m];
            assert!(f.zfl_range_m[0] <= ext[0] && ext[1] <= f.zfl_range_m[1], "{:?} vs {ext:?}", f.zfl_range_m);
            if r == 0.0 {
                assert!((ext[0] - f.ab_range_m[0]).abs() < 1e-12 && (ext[1] - f.ab_range_m[1]).abs() < 1e-12);
            }
            f.realised
        })
        .collect()
}

#[test]
fn sized_steel_springs_balance_the_arm_support_by_the_coil_law() {
    let (d, poses) = arm();
    let coils = realise(&d, &poses, &sizing(), 0.0);
    for (c, j) in coils.iter().zip(1..) {
        // Sized to the rate.
        assert!((c.rate_n_per_m() - d.get(Param::K(j))).abs() < 1e-9 * d.get(Param::K(j)));
    }
    let check = realised_check(&d, &coils, &poses).unwrap();
    assert!(check.balanced, "{check:?}");
    assert!(check.out_of_range_poses.iter().all(|(_, n)| *n == 0));
    assert!(check.joint_torque_nm.iter().all(|t| *t < 1e-9), "{check:?}");
    // With 10 mm pulleys the residual is the pulleys' error, no more.
    let coils = realise(&d, &poses, &sizing(), 0.01);
    let check = realised_check(&d, &coils, &poses).unwrap();
    assert!(!check.balanced);
    let errors: Vec<Vec<f64>> =
        (1..=2).map(|j| fit(&d, &poses, j, &sizing(), None, 0.01).unwrap().pulley.torque_error_nm).collect();
    for (i, t) in check.joint_torque_nm.iter().enumerate() {
        assert!(*t <= errors[0][i] + errors[1][i] + 1e-9, "joint {}: {t} vs {errors:?}", i + 1);
        assert!(*t > 0.0);
    }
}

#[test]
fn catalogue_springs_balance_the_arm_support_once_it_is_re_solved_for_their_rates() {
    let (d, poses) = arm();
    let first = realise(&d, &poses, &catalogue(), 0.0);
    // Stock rates are not the design's: the check says it is off balance.
    assert!(!realised_check(&d, &first, &poses).unwrap().balanced);
    // The design re-solved with the stock rates (ay1, ay2, bx1 follow), then realised again:
    // the same parts, now at their rate, and balanced.
    let mut stock = d.clone();
    for c in &first {
        stock.set(Param::K(c.spring), c.rate_n_per_m()).unwrap();
    }
    let unknowns: Vec<Param> = ["ay1", "ay2", "bx1"].iter().map(|n| stock.linkage().parse_param(n).unwrap()).collect();
    let solved = stock.solve(&unknowns, &Default::default()).unwrap();
    assert!(solved.is_solved(), "{:?}", solved.status);
    let again = realise(&solved.design, &poses, &catalogue(), 0.0);
    for (a, b) in first.iter().zip(&again) {
        assert_eq!(a.coil.part, b.coil.part);
        assert_eq!(a.parallel, b.parallel);
    }
    let check = realised_check(&solved.design, &again, &poses).unwrap();
    assert!(check.balanced, "{check:?}");
    assert!(check.out_of_range_poses.iter().all(|(_, n)| *n == 0), "{check:?}");
}

/// The vertical force at the hand (link 3's distal end) that holds a pose of the arm support
/// against residual torques τ: (P − J_i) × F = −τ_i for its two joints, solved exactly.
fn hand_force_y(joints: &[[f64; 2]], hand: [f64; 2], tau: &[f64]) -> f64 {
    let r: Vec<[f64; 2]> = joints.iter().take(2).map(|j| [hand[0] - j[0], hand[1] - j[1]]).collect();
    // Rows a_i = (−r_y, r_x): a_i · F = −τ_i.
    let (a, b) = ([-r[0][1], r[0][0]], [-r[1][1], r[1][0]]);
    let det = a[0] * b[1] - a[1] * b[0];
    (a[0] * -tau[1] - b[0] * -tau[0]) / det
}

/// The tolerance analysis takes a steel spring by its own law: at the worst case of one
/// tolerance on spring 1's initial tension (±15 %, its two corners) the force error at the hand
/// is what an independent evaluation finds from the wires' geometry with the built spring's
/// tension F_i′ + k (L − L_f) behind a wire cut for the specified one. The nominal design, sized
/// to its rates, is balanced (no force error).
#[test]
fn tolerance_takes_steel_springs_by_their_own_law() {
    use poise_core::robust::tolerance::{Spread, SteelQuantity, SteelTolerance, ToleranceOptions, tolerance};
    let p = poise_core::examples::example("arm-support").unwrap();
    let b = poise_core::Balanced::from_project(&p).unwrap();
    let (d, poses) = arm();
    let coils = realise(&d, &poses, &sizing(), 0.0);
    let sc = poise_core::robust::Scenario::from_balanced(&b).unwrap().with_coils(coils.clone());
    let steel =
        vec![SteelTolerance { spring: 1, quantity: SteelQuantity::InitialTension, spread: Spread::Relative(0.15) }];
    let opts = ToleranceOptions { samples: 200, steel, band_scatter: false, ..Default::default() };
    let r = tolerance(&sc, &[], &opts).unwrap();
    assert!(r.nominal_point_force_error_n < 1e-9, "nominal {}", r.nominal_point_force_error_n);
    assert_eq!(r.point_force_excluded_poses, 0);
    assert_eq!(r.worst_case.corners, 2);
    assert_eq!(r.sensitivity[0].param, "fi1");
    // The independent evaluation at both corners.
    let fi = coils[0].coil.initial_tension_n;
    let mut worst = 0.0f64;
    for fi_built in [0.85 * fi, 1.15 * fi] {
        let mut geo = poise_core::PoseGeometry::default();
        let (mut scratch, mut tau) = ((Vec::new(), Vec::new()), Vec::new());
        for pose in &poses {
            d.geometry_into(pose, &mut geo);
            d.joint_torques_at_with(&geo, |_, _| 0.0, &mut scratch, &mut tau);
            for c in &coils {
                let w = poise_core::coil::pulley::wire_at(&d, c.spring, &c.wire_spring(), &geo).unwrap();
                // The spring's length behind the wire, and the built spring's pull.
                let length = c.coil.zero_force_length_m() + w.extension_m;
                let built = if c.spring == 1 { fi_built } else { c.coil.initial_tension_n };
                let pull = c.parallel as f64 * (built + c.coil.rate_n_per_m * (length - c.coil.free_length_m));
                assert!(length >= c.coil.free_length_m, "the coils stay open over the workspace");
                for (t, wt) in tau.iter_mut().zip(&w.torques_nm) {
                    *t += wt * pull / w.tension_n;
                }
            }
            let hand = geo.frames[2].to_world([d.get(Param::L(3)), 0.0]);
            worst = worst.max(hand_force_y(&geo.joints, hand, &tau).abs());
        }
    }
    assert!(worst > 0.1, "an initial tension 15 % off moves the hand's force: {worst} N");
    assert!(
        (r.worst_case.point_force_error_n - worst).abs() < 1e-6 * worst,
        "worst case {} N against the independent {worst} N",
        r.worst_case.point_force_error_n
    );
}

/// The rig's predicted line with steel springs: sized to the rates with no pulley radius it is
/// the ideal line; with 10 mm pulleys it is what the wires' energy ½ k (s − δ)² gives, its torques
/// differentiated numerically over the joint angles and turned into the rig's forces.
#[test]
fn the_rig_line_of_steel_springs_is_their_energys() {
    use poise_core::arm::rig::{SpringLaws, forces_from_torques, linkage_pose, supplied_forces};
    let p = poise_core::examples::example("arm-support").unwrap();
    let spec = p.arm.clone().unwrap();
    let (d, poses) = arm();
    let (arm, rig) = (spec.design().unwrap(), spec.rig.unwrap());
    for r in [0.0, 0.01] {
        let coils = realise(&d, &poses, &sizing(), r);
        let laws = SpringLaws { coils: &coils, ..SpringLaws::ideal() };
        let (linkage, _) = arm.as_linkage().unwrap();
        for (phi1, phi3) in [(60.0, 30.0), (90.0, 70.0), (120.0, 110.0), (45.0, 150.0)] {
            let got = supplied_forces(&arm, &rig, phi1, phi3, &laws).unwrap();
            let ideal = supplied_forces(&arm, &rig, phi1, phi3, &SpringLaws::ideal()).unwrap();
            let th = linkage_pose(phi1, phi3);
            let joints = [th[0], th[1] - th[0]];
            // The wires' energy at joint angles q (their coils stay open over the workspace).
            let energy = |q: [f64; 2]| -> f64 {
                let geo = linkage.geometry(&poise_core::linkage::pose::pose_from_joint_angles(&q));
                coils
                    .iter()
                    .map(|c| {
                        let w = poise_core::coil::pulley::wire_at(&linkage, c.spring, &c.wire_spring(), &geo).unwrap();
                        0.5 * c.rate_n_per_m() * w.extension_m.powi(2)
                    })
                    .sum()
            };
            let h = 1e-6;
            let tau: Vec<f64> = (0..2)
                .map(|i| {
                    let (mut up, mut dn) = (joints, joints);
                    up[i] += h;
                    dn[i] -= h;
                    -(energy(up) - energy(dn)) / (2.0 * h)
                })
                .collect();
            let want = forces_from_torques(&arm, &rig, phi1, phi3, tau[0], tau[1]);
            for (g, w) in [(got.0, want.0), (got.1, want.1), (got.2, want.2)] {
                assert!((g - w).abs() < 1e-5 * w.abs().max(1.0), "r = {r}, φ1 {phi1}, φ3 {phi3}: {got:?} vs {want:?}");
            }
            if r == 0.0 {
                for (g, i) in [(got.0, ideal.0), (got.1, ideal.1), (got.2, ideal.2)] {
                    assert!((g - i).abs() < 1e-9 * i.abs().max(1.0), "r = 0: {got:?} vs the ideal {ideal:?}");
                }
            } else {
                assert!((got.0 - ideal.0).abs() > 1e-3, "a 10 mm pulley moves the line: {got:?} vs {ideal:?}");
            }
        }
    }
}

/// The default pulley lays each spring's body clear of what the frame carries: on the arm
/// support, spring 2's body (from A2 below the shoulder) does not run up through the shoulder's
/// axle and spring 1's pulley, and spring 1's does not run down through them.
#[test]
fn the_default_spring_body_keeps_clear_of_the_frames_axles_and_pulleys() {
    let (d, poses) = arm();
    let a = |j: usize| [d.get(Param::Ax(j)), d.get(Param::Ay(j))];
    for (j, other) in [(1, 2), (2, 1)] {
        let p = poise_core::coil::pulley::default_pulley(&d, j, &poses, 0.0).unwrap();
        let e = p.axis();
        // Distance from a point to the body's ray from A_j.
        let dist = |q: [f64; 2]| {
            let v = [q[0] - a(j)[0], q[1] - a(j)[1]];
            let t = (v[0] * e[0] + v[1] * e[1]).max(0.0);
            (v[0] - t * e[0]).hypot(v[1] - t * e[1])
        };
        assert!(dist([0.0, 0.0]) > 0.02, "spring {j}'s body passes {:.1} mm from the shoulder", dist([0.0, 0.0]) * 1e3);
        assert!(dist(a(other)) > 0.02, "spring {j}'s body passes {:.1} mm from A{other}", dist(a(other)) * 1e3);
    }
}

/// Optimise with steel springs: the steel-mass objective sizes each steel spring anew for every
/// candidate (its mass at the answer is what sizing finds for the answer's k and extensions), the
/// utilisation objective and the zfl constraint read the steel springs bought (their range holds
/// at the answer, by an independent pulley analysis over the whole workspace).
#[test]
fn optimise_weighs_and_keeps_steel_springs_in_range() {
    use poise_core::robust::optimise::{Constraint, Objective, OptimiseOptions, Term, Variable, optimise};
    let p = poise_core::examples::example("arm-support").unwrap();
    let b = poise_core::Balanced::from_project(&p).unwrap();
    let (d, poses) = arm();
    let coils = realise(&d, &poses, &sizing(), 0.0);
    let sc = poise_core::robust::Scenario::from_balanced(&b)
        .unwrap()
        .with_coils(coils.clone())
        .with_followers(vec![Param::K(1), Param::Ay(2), Param::Bx(2)])
        .unwrap();
    let vars = [
        Variable { param: Param::Ay(1), bounds: [0.06, 0.14] },
        Variable { param: Param::Bx(1), bounds: [0.015, 0.045] },
    ];
    let opts = OptimiseOptions { starts: 3, ..Default::default() };
    let mass = optimise(&sc, &vars, &[Term { objective: Objective::SteelMass, weight: 1.0 }], &[], &opts).unwrap();
    let (before, after) = (mass.objective.before.unwrap(), mass.objective.after.unwrap());
    assert!(after < 0.9 * before, "steel mass {before} -> {after} kg");
    let sized: f64 = mass
        .after
        .steel
        .iter()
        .map(|s| {
            let req = poise_core::coil::SizeRequest {
                k_n_per_m: mass.design.get(Param::K(s.spring)),
                ab_range_m: s.extension_m,
                wire: music_wire(),
                index_range: [4.0, 12.0],
                max_utilisation: 1.0,
                rank: Rank::Mass,
            };
            poise_core::coil::size(&req).unwrap()[0].mass_kg
        })
        .sum();
    assert!((sized - after).abs() < 1e-12, "{sized} vs {after}");
    // The bought springs kept in range while their utilisation falls.
    let util = optimise(
        &sc,
        &vars,
        &[Term { objective: Objective::Utilisation, weight: 1.0 }],
        &[Constraint::SteelRange],
        &opts,
    )
    .unwrap();
    let (u0, u1) = (util.objective.before.unwrap(), util.objective.after.unwrap());
    assert!(u1 <= u0, "{:?}", util.objective);
    for c in &coils {
        let r = poise_core::coil::pulley::pulley_error(&util.design, c.spring, &c.wire_spring(), &poses).unwrap();
        let [lo, hi] = c.coil.zfl_range_m();
        let ext = [r.path_range_m[0] - c.offset_m, r.path_range_m[1] - c.offset_m];
        assert!(lo <= ext[0] && ext[1] <= hi, "spring {}: {ext:?} outside [{lo}, {hi}]", c.spring);
        assert!(c.coil.rate_n_per_m * ext[1] / c.coil.max_load_n <= u1 + 1e-9);
    }
}
