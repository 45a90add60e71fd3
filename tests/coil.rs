//! Issue 25: the reference arm support realised with steel springs behind wires and pulleys,
//! both springs, by sizing and by the sample catalogue, checked by the energy check with the coil
//! law over its workspace.
#![allow(clippy::unwrap_used, clippy::panic)]

use poise_core::Param;
use poise_core::coil::catalogue::Catalogue;
use poise_core::coil::fit::{Source, SpringCoil, fit, realised_check};
use poise_core::coil::{Rank, Wire};

use crate::support;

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
        extra_wires: Vec::new(),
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

/// A subdivided spring's physical springs realised as steel springs behind wires through their
/// P: each sized for its stiffness over its length range, and, with the coil law at every pose
/// of the workspace, pulling k |PQ|; their energy by the coil law minus the virtual spring's is
/// the same in every pose (the energy check of the subdivision with the coil law).
#[test]
fn a_subdivision_of_steel_springs_acts_as_its_virtual_spring() {
    use poise_core::subdivision::spec::{analyse, posed_springs, tree_of};
    let mut p = poise_core::examples::example("arm-support").unwrap();
    p.subdivisions[0].steel = Some("music-wire".into());
    let back = poise_core::Project::from_json_str(&p.to_json_string()).unwrap();
    assert_eq!(back.subdivisions, p.subdivisions);
    let b = poise_core::Balanced::from_project(&p).unwrap();
    let d = b.design();
    let ws = p.workspace.clone().unwrap();
    let r = analyse(d, &p.subdivisions[0], &p.limbs, &ws, p.stock(), None).unwrap();
    let g = music_wire().shear_modulus_pa;
    let coils: Vec<_> = r
        .leaves
        .iter()
        .map(|l| {
            let s = l.steel.as_ref().unwrap();
            assert_eq!(s.material, "music-wire");
            let c = s.spring.clone().unwrap();
            // The rate from the wire (Shigley eq. 10-9, with the hooks' share in N_a), the leaf's.
            let k = g * c.sized.wire_d_m.powi(4) / (8.0 * c.sized.mean_d_m.powi(3) * c.sized.active_coils);
            assert!((k / l.k_n_per_m - 1.0).abs() < 1e-9, "{k} vs {}", l.k_n_per_m);
            assert!((c.sized.k_n_per_m / l.k_n_per_m - 1.0).abs() < 1e-9);
            assert!((4.0..=12.0).contains(&c.sized.index) && c.sized.utilisation <= 1.0 + 1e-12);
            assert!(c.zfl_range_m[0] <= l.length_range_m[0] && l.length_range_m[1] <= c.zfl_range_m[1] * (1.0 + 1e-12));
            assert!(s.within_zfl_range);
            assert!(
                (c.sized.zero_force_length_m - (c.sized.free_length_m - c.sized.initial_tension_n / c.sized.k_n_per_m))
                    .abs()
                    < 1e-12
            );
            assert!(c.anchor_distance_m > c.spring_length_range_m[1]);
            // The eyelet on the end that is a link (P first), the anchor that far from it in its
            // body, on the line from the other end at the reference pose.
            let a = c.anchor.as_ref().unwrap();
            let p_floats = l.p_body.starts_with("floating");
            assert_eq!(a.end, if p_floats { "Q" } else { "P" });
            let (eyelet, body) = if p_floats { (l.q_local_m, &l.q_body) } else { (l.p_local_m, &l.p_body) };
            assert_eq!(&a.body, body);
            let d = ((a.anchor_local_m[0] - eyelet[0]).powi(2)
                + (a.anchor_local_m[1] - eyelet[1]).powi(2)
                + (a.anchor_local_m[2] - eyelet[2]).powi(2))
            .sqrt();
            assert!((d - c.anchor_distance_m).abs() < 1e-9, "{d} vs {}", c.anchor_distance_m);
            // On the world's frame it fits; along the 254 mm lower arm a 0.3 m spring does not,
            // and the check says so.
            assert_eq!(a.on_link, a.link == 1);
            assert_eq!(s.buildable(), a.link == 1);
            if a.link != 1 {
                assert_eq!(s.fault(), Some("too long for its link"));
            }
            c
        })
        .collect();
    assert!(r.warnings.iter().all(|w| w.contains("does not fit along the link")), "{:?}", r.warnings);
    let (tree, from, to) = tree_of(d, &p.subdivisions[0], &ws).unwrap();
    let mut offsets = Vec::new();
    for pose in ws.poses(2) {
        let posed = posed_springs(d, &tree, from, to, &ws, &pose).unwrap();
        let mut e_coil = 0.0;
        for ((pp, q, k), c) in posed.leaves.iter().zip(&coils) {
            let pq = ((q[0] - pp[0]).powi(2) + (q[1] - pp[1]).powi(2) + (q[2] - pp[2]).powi(2)).sqrt();
            // Behind its wire the spring is |PQ| + L₀* long: F = F_i + k (L − L_f) = k |PQ|.
            let len = pq + c.sized.zero_force_length_m;
            let f = c.sized.initial_tension_n + c.sized.k_n_per_m * (len - c.sized.free_length_m);
            assert!((f - k * pq).abs() < 1e-9 * k * pq, "{f} vs {}", k * pq);
            e_coil += c.sized.initial_tension_n * (len - c.sized.free_length_m)
                + 0.5 * c.sized.k_n_per_m * (len - c.sized.free_length_m).powi(2);
        }
        let (vp, vq) = posed.virtual_spring;
        let v2 = (vq[0] - vp[0]).powi(2) + (vq[1] - vp[1]).powi(2) + (vq[2] - vp[2]).powi(2);
        offsets.push(e_coil - 0.5 * d.get(Param::K(1)) * v2);
    }
    let spread = offsets.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - offsets.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(spread < 1e-9 * r.energy_scale_j, "energy offset spread {spread} J");
    // The cut list and the report carry them.
    let bom = poise_core::export::bom::bom(&b).unwrap();
    let steel: Vec<_> = bom.springs.iter().filter(|s| s.spring == 1).collect();
    assert_eq!(steel.len(), r.leaves.len());
    assert!(steel.iter().all(|s| s.steel.as_ref().is_some_and(|st| s.in_range == Some(st.buildable()))));
    let inputs = poise_core::export::report::ReportInputs { date: "2026-12-18".into(), ..Default::default() };
    let html = poise_core::export::report::report(&b, &inputs).unwrap();
    assert!(html.contains("steel physical spring"));
}

/// A physical spring no standard wire can make is said so, and flagged out of range; bands and
/// steel at once, an unknown wire and a project wire with a bundled name are refused on load; a
/// project's own wire is found.
#[test]
fn steel_physical_springs_that_cannot_be_made_and_bad_wires() {
    use poise_core::subdivision::spec::analyse;
    let mut p = poise_core::examples::example("arm-support").unwrap();
    let d = poise_core::Balanced::from_project(&p).unwrap().design().clone();
    let ws = p.workspace.clone().unwrap();
    let mut spec = p.subdivisions[0].clone();
    spec.steel = Some("hard-drawn".into());
    let mut d2 = d.clone();
    d2.set(Param::K(1), 5.0e6).unwrap();
    let r = analyse(&d2, &spec, &p.limbs, &ws, p.stock(), None).unwrap();
    for l in &r.leaves {
        let s = l.steel.as_ref().unwrap();
        assert!(s.spring.is_none() && !s.within_zfl_range);
    }
    assert!(r.warnings.iter().any(|w| w.starts_with("physical spring 1.1: no hard-drawn spring")), "{:?}", r.warnings);

    let load = |p: &poise_core::Project| poise_core::Project::from_json_str(&p.to_json_string());
    let mut both = p.clone();
    both.subdivisions[0].steel = Some("music-wire".into());
    both.subdivisions[0].material = Some("band A".into());
    both.materials.push(support::band_records::band_a());
    let e = load(&both).unwrap_err().to_string();
    assert!(e.contains("keep one"), "{e}");
    let mut unknown = p.clone();
    unknown.subdivisions[0].steel = Some("unobtainium".into());
    let e = load(&unknown).unwrap_err().to_string();
    assert!(e.contains("unobtainium") && e.contains("music-wire"), "{e}");

    let mut own = music_wire();
    own.name = "shop-wire".into();
    own.a_mpa_mm_m = 2000.0;
    let mut taken = p.clone();
    taken.wires.push(music_wire());
    assert!(load(&taken).unwrap_err().to_string().contains("taken"));
    taken.wires[0].name = "Music-Wire".into();
    assert!(load(&taken).unwrap_err().to_string().contains("taken"), "names are told apart without case");
    let mut absurd = p.clone();
    absurd.wires.push(poise_core::coil::Wire { a_mpa_mm_m: 1e300, ..own.clone() });
    assert!(load(&absurd).unwrap_err().to_string().contains("its A must lie"));
    let mut bad = p.clone();
    bad.wires.push(poise_core::coil::Wire { body: 1.5, ..own.clone() });
    assert!(load(&bad).unwrap_err().to_string().contains("allowable"));
    p.wires.push(own);
    p.subdivisions[0].steel = Some("shop-wire".into());
    let back = load(&p).unwrap();
    let r = analyse(&d, &back.subdivisions[0], &back.limbs, &ws, back.stock(), None).unwrap();
    assert!(r.leaves.iter().all(|l| l.steel.as_ref().is_some_and(|s| s.material == "shop-wire" && s.within_zfl_range)));
    assert!(r.leaves.iter().any(|l| l.steel.as_ref().is_some_and(|s| s.buildable())));
}

/// Optimise weighs a subdivision's steel physical springs as the subdivision check sizes them:
/// one figure per physical spring, its mass the check's; the zero-free-length constraint holds
/// them, and refuses a design where one cannot be made.
#[test]
fn optimise_sees_a_subdivisions_steel_physical_springs() {
    use poise_core::robust::metrics::evaluate;
    use poise_core::robust::optimise::{Constraint, Objective, OptimiseOptions, Term, Variable, optimise};
    let mut p = poise_core::examples::example("arm-support").unwrap();
    p.subdivisions[0].steel = Some("music-wire".into());
    let b = poise_core::Balanced::from_project(&p).unwrap();
    let sc = poise_core::robust::Scenario::from_balanced(&b).unwrap();
    assert!(poise_core::robust::optimise::Offers::of(&p).steel_springs);
    let m = evaluate(&sc, &sc.design, &sc.workspace).unwrap();
    let r = poise_core::subdivision::spec::analyse(
        &sc.design,
        &p.subdivisions[0],
        &p.limbs,
        &sc.workspace,
        p.stock(),
        None,
    )
    .unwrap();
    assert_eq!(m.steel.len(), r.leaves.len());
    assert_eq!(m.steel_unmade, 0);
    let mass: f64 = r.leaves.iter().map(|l| l.steel.as_ref().unwrap().spring.as_ref().unwrap().sized.mass_kg).sum();
    assert!((Objective::SteelMass.value(&m).unwrap() - mass).abs() < 1e-12);
    for (f, l) in m.steel.iter().zip(&r.leaves) {
        assert_eq!(f.extension_m, l.length_range_m);
        assert!(f.margin >= 0.0 && f.leaf.is_some());
    }
    let vars = [Variable { param: Param::Ay(1), bounds: [0.06, 0.14] }];
    let opts = OptimiseOptions { starts: 2, ..Default::default() };
    let o = optimise(
        &sc,
        &vars,
        &[Term { objective: Objective::SteelMass, weight: 1.0 }],
        &[Constraint::SteelRange],
        &opts,
    )
    .unwrap();
    assert!(o.objective.after.unwrap() <= o.objective.before.unwrap() + 1e-12);
    assert!(o.after.steel_margin.unwrap() >= 0.0 && o.after.steel_unmade == 0);
    // A stiffness no wire can give over these lengths: nothing to make, the constraint broken.
    let mut stiff = sc.design.clone();
    stiff.set(Param::K(1), 5.0e6).unwrap();
    let m = evaluate(&sc, &stiff, &sc.workspace).unwrap();
    assert!(m.steel_unmade > 0 && Objective::SteelMass.value(&m).is_none());
}

/// A German supplier's table (`Teil;Federrate (N/mm);Vorspannkraft (N);…`, decimal commas) reads
/// as the sample catalogue does: the same springs, the same rates.
#[test]
fn a_german_catalogue_reads_as_the_sample_one() {
    use poise_core::coil::catalogue::Catalogue;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let sample = Catalogue::from_file(&root.join("assets/springs/sample-catalogue.csv"), &[]).unwrap();
    let src = std::fs::read_to_string(root.join("assets/springs/sample-catalogue.csv")).unwrap();
    let mut lines = src.lines().filter(|l| !l.starts_with('#'));
    let header = lines
        .next()
        .unwrap()
        .replace("part", "Teil")
        .replace("k (N/mm)", "Federrate (N/mm)")
        .replace("F_i (N)", "Vorspannkraft (N)");
    let rows: Vec<String> = lines.map(|l| l.replace(',', ";").replace('.', ",")).collect();
    let dir = std::env::temp_dir().join(format!("poise-coil-de-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("federn.csv");
    std::fs::write(&p, format!("{}\n{}\n", header.replace(',', ";"), rows.join("\n"))).unwrap();
    let german = Catalogue::from_file(&p, &[]).unwrap();
    assert_eq!(german.springs.len(), sample.springs.len(), "{:?}", german.left_out);
    for (a, b) in german.springs.iter().zip(&sample.springs) {
        assert_eq!(a.part, b.part);
        assert!((a.rate_n_per_m - b.rate_n_per_m).abs() < 1e-9 * b.rate_n_per_m);
    }
    std::fs::remove_dir_all(&dir).ok();
}
