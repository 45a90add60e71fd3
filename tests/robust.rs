//! Designs that survive reality (issue 14): optimisation within the balanced family, tolerance
//! analysis and the payload range, each checked independently here.

#![allow(clippy::unwrap_used, clippy::panic)]

use crate::support;
use support::shared_data;

use poise_core::bands::material::{FitSettings, Material, SpringBands};
use poise_core::bands::record::BandGeometry;
use poise_core::robust::Scenario;
use poise_core::subdivision::spec::Stock;
use poise_core::{Design, Param};

/// The reference arm support with both springs made of bands of VHB 4910 fitted from the real
/// export (L0 = 80 mm, 10 mm²): each spring's band count matches its stiffness, and a cable puts
/// its shortest band length 5 % into the zero-free-length range.
fn banded_arm() -> Scenario {
    let project = poise_core::examples::example("arm-support").unwrap();
    let path = shared_data::shared_data("vhb4910/loading-unloading_rate0.01_stretch3.0.csv");
    let geometry = BandGeometry { length0_m: 0.08, area_m2: 1e-5, strands: 1 };
    let m = Material::from_export("vhb4910", &path, geometry, FitSettings::default()).unwrap();
    let sc = Scenario::from_balanced(&poise_core::Balanced::from_project(&project).unwrap()).unwrap();
    let bands: Vec<SpringBands> =
        (1..=2).map(|j| poise_core::robust::size_bands(&sc.design, &sc.workspace, j, &m, 0.05).unwrap()).collect();
    sc.with_bands(vec![m], bands)
}

fn params(d: &Design, names: &[&str]) -> Vec<Param> {
    names.iter().map(|n| d.linkage().parse_param(n).unwrap()).collect()
}

/// The banded arm with k1, A2's height and B2 re-solved: the family the optimiser searches.
fn arm_family() -> Scenario {
    let sc = banded_arm();
    let d = sc.design.clone();
    sc.with_followers(params(&d, &["k1", "ay2", "bx2"])).unwrap()
}

fn arm_vars() -> Vec<poise_core::robust::optimise::Variable> {
    use poise_core::robust::optimise::Variable;
    vec![
        Variable { param: Param::Ay(1), bounds: [0.06, 0.14] },
        Variable { param: Param::Bx(1), bounds: [0.015, 0.045] },
    ]
}

fn assert_balanced(d: &Design, what: &str) {
    let eqs = poise_core::DesignEquations::derive(d.linkage());
    let (_, rel, ok) = poise_core::linkage::solve::residual_check(&eqs, d.values(), 1e-9);
    assert!(ok, "{what}: design equations not met (relative residual {rel:e})");
    let e = d.energy_check();
    assert!(e.balanced, "{what}: energy spread {} of {}", e.energy_spread, e.energy_scale);
}

/// Tolerances as the method writes them: absolute (SI) or relative (a fraction).
fn tols_of(d: &Design, items: &[(&str, f64, bool)]) -> Vec<poise_core::robust::tolerance::Tolerance> {
    use poise_core::robust::tolerance::{Spread, Tolerance, check_tolerances};
    let t: Vec<Tolerance> = items
        .iter()
        .map(|(n, v, rel)| Tolerance {
            param: d.linkage().parse_param(n).unwrap(),
            spread: if *rel { Spread::Relative(*v) } else { Spread::Absolute(*v) },
        })
        .collect();
    check_tolerances(d, &t).unwrap();
    t
}

fn term(o: poise_core::robust::optimise::Objective) -> Vec<poise_core::robust::optimise::Term> {
    vec![poise_core::robust::optimise::Term { objective: o, weight: 1.0 }]
}

/// The optimised arm support is balanced by the independent energy check, meets every
/// constraint when checked here on the project's full workspace grid by the full subdivision
/// analysis (not the optimiser's sweep), and is at least as good as the start.

#[test]
fn an_optimised_design_is_balanced_and_meets_every_constraint_on_the_fine_grid() {
    use poise_core::robust::optimise::*;
    let sc = arm_family();
    let terms = term(Objective::StretchMargin);
    let cons = vec![Constraint::Stiffness { min_n_per_m: 0.0, strict: true }, Constraint::Clearance(0.0)];
    let r = optimise(&sc, &arm_vars(), &terms, &cons, &OptimiseOptions::default()).unwrap();
    assert!(matches!(r.status, OptimiseStatus::Optimal | OptimiseStatus::Feasible), "{:?} {:?}", r.status, r.notes);
    assert!(r.verification.balanced);
    assert_balanced(&r.design, "the optimised design");
    assert!(r.check_poses >= 16 * r.search_poses, "{} vs {}", r.check_poses, r.search_poses);
    for c in &r.constraints {
        assert!(c.met, "{c:?}");
    }
    // Independently: every stiffness positive, and the full subdivision analysis over the
    // project's workspace finds no physical spring inside a limb.
    for j in 1..=2 {
        assert!(r.design.get(Param::K(j)) > 0.0);
    }
    let project = poise_core::examples::example("arm-support").unwrap();
    let ws = project.workspace.clone().unwrap();
    for spec in &project.subdivisions {
        let rep = poise_core::subdivision::spec::analyse(&r.design, spec, &project.limbs, &ws, Stock::default(), None)
            .unwrap();
        for c in &rep.clearance {
            assert!(c.min_clearance_m >= 0.0, "{}: {} m", c.limb, c.min_clearance_m);
        }
    }
    let (before, after) = (r.objective.before.unwrap(), r.objective.after.unwrap());
    assert!(after >= before, "{before} -> {after}");
    assert!((after - r.after.stretch_margin.unwrap()).abs() < 1e-12);
    // The varied parameters within their bounds; the same answer for the same seed.
    for v in arm_vars() {
        let x = r.changed[&v.param.to_string()];
        assert!(x >= v.bounds[0] && x <= v.bounds[1], "{} = {x}", v.param);
    }
    let again = optimise(&sc, &arm_vars(), &terms, &cons, &OptimiseOptions::default()).unwrap();
    assert_eq!(again.changed, r.changed, "deterministic for a seed");
}

/// Wide bounds where most candidates' followers do not solve (k1 and B2 have no real solution
/// for much of the box): the answer is still a solved, balanced design whose followers solve
/// again from elsewhere to the same values.
#[test]
fn the_optimiser_never_returns_a_candidate_whose_followers_did_not_solve() {
    use poise_core::robust::optimise::*;
    let sc = arm_family();
    let vars = vec![
        Variable { param: Param::Ay(1), bounds: [-0.2, 0.2] },
        Variable { param: Param::Bx(1), bounds: [-0.1, 0.1] },
    ];
    let terms = term(Objective::Torque);
    let cons = vec![Constraint::Stiffness { min_n_per_m: 0.0, strict: true }];
    let opts = OptimiseOptions { starts: 4, max_evaluations: 120, ..Default::default() };
    let r = optimise(&sc, &vars, &terms, &cons, &opts).unwrap();
    assert_ne!(r.status, OptimiseStatus::Infeasible, "{:?}", r.notes);
    assert_balanced(&r.design, "the answer");
    let mut shifted = r.design.clone();
    for f in &sc.followers {
        shifted.set(*f, r.design.get(*f) * 1.1).unwrap();
    }
    let again = sc.balanced(&shifted, 512, 40).expect("its followers solve");
    for f in &sc.followers {
        let (a, b) = (again.get(*f), r.design.get(*f));
        assert!((a - b).abs() <= 1e-6 * b.abs().max(1e-3), "{f}: {a} vs {b}");
    }
}

/// A stretch window the bands cannot keep over this workspace: infeasible, naming the stretch
/// and the best margin reached (short of zero).
#[test]
fn an_infeasible_search_names_the_constraint_and_its_best_value() {
    use poise_core::robust::optimise::*;
    let sc = arm_family();
    let d = sc.design.clone();
    let terms = term(Objective::Bands);
    let cons = vec![Constraint::Stretch([1.32, 2.3]), Constraint::Stiffness { min_n_per_m: 0.0, strict: true }];
    let opts = OptimiseOptions { starts: 3, max_evaluations: 80, ..Default::default() };
    let r = optimise(&sc, &arm_vars(), &terms, &cons, &opts).unwrap();
    assert_eq!(r.status, OptimiseStatus::Infeasible);
    let s = r.infeasible.unwrap();
    assert_eq!(s.constraint, "stretch");
    assert!(s.best_value < 0.0 && s.best_value > -10.0, "{}", s.best_value);
    // Refusals by name.
    assert!(Objective::from_name("speed").unwrap_err().to_string().contains("stretch-margin"));
    assert!(Constraint::Stretch([3.0, 2.0]).check(&d).is_err());
    let e = optimise(&sc, &[Variable { param: Param::K(1), bounds: [1.0, 2.0] }], &terms, &[], &opts).unwrap_err();
    assert!(e.to_string().contains("k1 is a follower"), "{e}");
}

/// A small deterministic generator for the brute-force reference (not the core's).
struct SplitMix(u64);

impl SplitMix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The Monte Carlo P95 of the hand's vertical force error agrees with a brute force computed
/// here (its own generator, the torques from `Design::joint_torques`, the 2×2 lever system
/// solved by Cramer's rule) within sampling error; the sensitivity shares sum to 1; a designed
/// dominant tolerance ranks first.
#[test]
fn monte_carlo_agrees_with_a_brute_force_reference_and_sensitivity_ranks_the_dominant_tolerance() {
    use poise_core::robust::tolerance::*;
    let project = poise_core::examples::example("arm-support").unwrap();
    let sc = Scenario::from_balanced(&poise_core::Balanced::from_project(&project).unwrap()).unwrap();
    let d = sc.design.clone();
    let tols = tols_of(&d, &[("ax1", 0.001, false), ("bx1", 0.001, false), ("k1", 0.05, true), ("m3", 0.10, true)]);
    let r = tolerance(&sc, &tols, &ToleranceOptions::default()).unwrap();
    assert_eq!(r.samples, 2000);
    assert_eq!(r.poses, 625);
    assert!(r.nominal_point_force_error_n < 1e-9, "the ideal design holds itself");
    let sum: f64 = r.sensitivity.iter().map(|s| s.share).sum();
    assert!((sum - 1.0).abs() < 1e-12, "{sum}");

    let poses = sc.workspace.poses(2);
    let mut rng = SplitMix(42);
    let mut errs = Vec::new();
    for _ in 0..4000 {
        let mut s = d.clone();
        let mut u = |w: f64| (2.0 * rng.unit() - 1.0) * w;
        s.set(Param::Ax(1), d.get(Param::Ax(1)) + u(0.001)).unwrap();
        s.set(Param::Bx(1), d.get(Param::Bx(1)) + u(0.001)).unwrap();
        s.set(Param::K(1), d.get(Param::K(1)) * (1.0 + u(0.05))).unwrap();
        s.set(Param::M(3), d.get(Param::M(3)) * (1.0 + u(0.10))).unwrap();
        let mut worst = 0.0f64;
        for pose in &poses {
            let tau = s.joint_torques(pose);
            let g = s.geometry(pose);
            let p = g.tip;
            let (r1, r2) =
                ([p[0] - g.joints[0][0], p[1] - g.joints[0][1]], [p[0] - g.joints[1][0], p[1] - g.joints[1][1]]);
            // (−r_y, r_x)·F = −τ for both joints.
            let (a, b, c, e) = (-r1[1], r1[0], -r2[1], r2[0]);
            let det = a * e - b * c;
            let fy = (a * -tau[1] - c * -tau[0]) / det;
            worst = worst.max(fy.abs());
        }
        errs.push(worst);
    }
    errs.sort_by(f64::total_cmp);
    // Within sampling error: the brute force's order statistics three standard deviations
    // either side of its P95, widened for the Monte Carlo's own 2000 samples.
    let n = errs.len() as f64;
    let k = 0.95 * (n - 1.0);
    let band = 3.0 * (n * 0.95 * 0.05 * (1.0 + n / 2000.0)).sqrt();
    let (lo, hi) = (errs[(k - band).floor() as usize], errs[(k + band).ceil() as usize]);
    let p95 = r.point_force_error_n.p95;
    assert!(p95 >= lo && p95 <= hi, "Monte Carlo P95 {p95} N outside the brute force's {lo}..{hi} N");
    assert!(r.point_force_error_n.max <= r.worst_case.point_force_error_n * 1.0001, "the corners bound the samples");

    // A designed case: 20 % on k1 against a hundredth of a millimetre on ax1.
    let tols = tols_of(&d, &[("ax1", 0.00001, false), ("k1", 0.20, true)]);
    let r = tolerance(&sc, &tols, &ToleranceOptions { samples: 200, ..Default::default() }).unwrap();
    assert_eq!(r.sensitivity[0].param, "k1");
    assert!(r.sensitivity[0].share > 0.99, "{:?}", r.sensitivity);
    assert!(check_tolerances(&d, &[Tolerance { param: Param::K(1), spread: Spread::Relative(1.5) }]).is_err());
    assert!("q9".parse::<Param>().is_err());
}

/// The arm support's payload range: each adjustment (d for the upper arm, b for the lower)
/// re-balances, checked here by the arm's own design equations and the energy check of its
/// linkage; travel limits decide what is covered. A general linkage re-solves named parameters.
#[test]
fn payload_adjustments_rebalance_and_respect_travel() {
    use poise_core::arm::design::ArmParam;
    use poise_core::robust::payload::*;
    use poise_core::robust::tolerance::hand;
    let project = poise_core::examples::example("arm-support").unwrap();
    let d = project.design().unwrap();
    let arm = project.arm.as_ref().unwrap().design().unwrap();
    let masses = MassRange { from_kg: 0.0, to_kg: 2.0, step_kg: 0.25 }.masses().unwrap();
    assert_eq!(masses.len(), 9);
    let travel = std::collections::BTreeMap::from([(Adjuster::Arm(ArmParam::D), [0.0, 0.08])]);
    let at = hand(&d);
    let b = poise_core::Balanced::from_project(&project).unwrap();
    let r =
        payload(&b, Some(&arm), at, &masses, &Adjust::Arm(vec![ArmParam::D, ArmParam::B]), &travel, &Hooks::default())
            .unwrap();
    for p in &r.points {
        assert!(p.balanced, "{p:?}");
        let mut a = arm.clone();
        let (m2, s2) = (arm.get(ArmParam::M2), arm.get(ArmParam::S2));
        a.set(ArmParam::M2, m2 + p.mass_kg).unwrap();
        a.set(ArmParam::S2, (m2 * s2 + p.mass_kg * at.local_m[0]) / (m2 + p.mass_kg)).unwrap();
        a.set(ArmParam::D, p.adjustment["d"]).unwrap();
        a.set(ArmParam::B, p.adjustment["b"]).unwrap();
        let e = a.balance_error();
        assert!(e.upper.abs() < 1e-9 && e.lower.abs() < 1e-9, "{e:?}");
        assert!(a.as_linkage().unwrap().0.energy_check().balanced);
        let d_ok = (0.0..=0.08).contains(&p.adjustment["d"]);
        let b_ok = (0.0..=0.254 * 1.5).contains(&p.adjustment["b"]);
        assert_eq!(p.within_travel, d_ok && b_ok, "{p:?}");
    }
    // d grows with the payload: 2 kg needs more than 80 mm.
    assert!(!r.points.last().unwrap().within_travel);
    assert_eq!(r.covered_kg, Some([0.0, 1.75]));
    assert_eq!(r.covered_by["d"], Some([0.0, 1.75]));
    // b's travel is the design's: both lower-arm attachments on the 254 mm lower arm, so
    // b ≤ 254 mm / max(f, 1 − f) = 381 mm, which 2 kg (b = 391.5 mm) exceeds.
    assert_eq!(r.travel_from["b"], "both lower-arm attachments within the lower arm's 254.00 mm");
    assert_eq!(r.covered_by["b"], Some([0.0, 1.75]), "b within the design's travel");
    let none = Hooks::default();
    assert!(payload(&b, None, at, &masses, &Adjust::Arm(vec![ArmParam::D]), &travel, &none).is_err(), "d needs an arm");

    // Example 2 with its unknowns re-solved for a payload at link 3's end.
    let ex = poise_core::examples::example("paper1-ex2-case4").unwrap();
    let unknowns = ex.unknowns().unwrap();
    let b = poise_core::Balanced::from_project(&ex).unwrap();
    let d = b.design().clone();
    let r = payload(
        &b,
        None,
        hand(&d),
        &MassRange { from_kg: 0.0, to_kg: 1.0, step_kg: 0.5 }.masses().unwrap(),
        &Adjust::Params(unknowns),
        &std::collections::BTreeMap::from([(Adjuster::Param(Param::K(1)), [0.0, 400.0])]),
        &Hooks::default(),
    )
    .unwrap();
    for p in &r.points {
        assert!(p.balanced, "{p:?}");
        let mut s = d.clone();
        let (m, sx, sy) = (d.get(Param::M(3)), d.get(Param::Sx(3)), d.get(Param::Sy(3)));
        let l = d.get(Param::L(3));
        s.set(Param::M(3), m + p.mass_kg).unwrap();
        s.set(Param::Sx(3), (m * sx + p.mass_kg * l) / (m + p.mass_kg)).unwrap();
        s.set(Param::Sy(3), m * sy / (m + p.mass_kg)).unwrap();
        for (n, v) in &p.adjustment {
            s.set_named(n, *v).unwrap();
        }
        assert_balanced(&s, &format!("payload {} kg", p.mass_kg));
        assert_eq!(p.within_travel, p.adjustment["k1"] <= 400.0);
    }
}

/// The optimiser's clearance (its lean sweep) equals the full subdivision analysis's.
#[test]
fn the_candidate_sweep_agrees_with_the_full_subdivision_analysis() {
    let sc = banded_arm();
    let m = poise_core::robust::metrics::evaluate(&sc, &sc.design, &sc.workspace).unwrap();
    let mut full = f64::INFINITY;
    for spec in &sc.subdivisions {
        let rep =
            poise_core::subdivision::spec::analyse(&sc.design, spec, &sc.limbs, &sc.workspace, Stock::default(), None)
                .unwrap();
        for c in &rep.clearance {
            full = full.min(c.min_clearance_m);
        }
    }
    assert!((m.clearance_m.unwrap() - full).abs() < 1e-12, "{:?} vs {full}", m.clearance_m);
    assert_eq!(m.bands, 61 + 31);
    assert_eq!(m.poses, 625);
}

/// A band law is never used beyond the stretch it was fitted to without saying so (issue 21
/// §3): the band check names the spring and the stretch, and the tolerance analysis says so.
#[test]
fn a_band_law_beyond_its_fitted_stretch_is_named_and_refused_by_tolerance() {
    use poise_core::bands::material::{check_bands_in, extrapolations};
    use poise_core::robust::tolerance::{ToleranceOptions, tolerance};
    let mut sc = banded_arm();
    let checks = check_bands_in(&sc.design, &sc.materials, &sc.spring_bands, &sc.workspace).unwrap();
    // Sized 5 % into the zero-free-length range, spring 1 stays within the stretch its law was
    // fitted to (3.0); spring 2's longest band reaches 3.06, just beyond.
    assert!(!checks[0].extrapolated && checks[1].extrapolated, "{checks:?}");
    let fitted = checks[0].fitted_stretch_max;
    assert!(fitted > 2.9 && checks[0].stretch_range[1] <= fitted);
    let l0 = sc.materials[0].geometry.length0_m;
    // Spring 1's bands stretched to 1.5 times the fitted stretch at their longest.
    sc.spring_bands[0].mount_offset_m += 1.5 * fitted * l0 - checks[0].band_length_range_m[1];
    let checks = check_bands_in(&sc.design, &sc.materials, &sc.spring_bands, &sc.workspace).unwrap();
    assert!(checks[0].extrapolated);
    assert!((checks[0].stretch_range[1] - 1.5 * fitted).abs() < 1e-9);
    let words = extrapolations(&checks);
    assert_eq!(words.len(), 2);
    assert!(
        words[0].starts_with("spring 1 (61 × vhb4910)") && words[0].contains(&format!("{:.2}", 1.5 * fitted)),
        "{words:?}"
    );
    let tols = tols_of(&sc.design, &[("k1", 0.05, true)]);
    let r = tolerance(&sc, &tols, &ToleranceOptions { samples: 20, ..Default::default() }).unwrap();
    assert_eq!(r.band_extrapolation, words, "the tolerance analysis says so");
}

/// Issue 24's trial, as an engineer reads the report: a fan undefined all along its line at the
/// reference pose (Example 2's J1 with J2 = 0, the arm straight) is held at the nearest grid angle
/// where it is defined, and says so; normal draws are truncated at the 3σ the checks keep
/// physical, so that every sample is evaluated; a reach within rounding of 0 is 0 (a mass of 0 is
/// buildable, a stiffness of 0 is refused with rounded figures).
#[test]
fn fans_normal_draws_and_reaches_as_an_engineer_reads_them() {
    use poise_core::robust::tolerance::*;
    let project = poise_core::examples::example("paper1-ex2-case1").unwrap();
    let sc = Scenario::from_balanced(&poise_core::Balanced::from_project(&project).unwrap()).unwrap();
    let d = sc.design.clone();
    let opts = ToleranceOptions { samples: 200, ..Default::default() };
    let r = tolerance(&sc, &tols_of(&d, &[("k1", 0.10, true), ("ax1", 0.0005, false)]), &opts).unwrap();
    let (j1, j2) = (&r.fans[0], &r.fans[1]);
    // J2's fan is defined at the reference (J1 = 0): held there.
    assert!(!j2.reference_moved && j2.reference_rad == vec![0.0, 0.0], "{:?}", j2.reference_rad);
    // J1's: the 25-step full-turn grid's nearest J2 to 0 is 15°.
    assert!(j1.reference_moved);
    assert_eq!(j1.reference_rad[0], 0.0);
    assert!((j1.reference_rad[1].abs() - 15f64.to_radians()).abs() < 1e-12, "{:?}", j1.reference_rad);
    let defined = j1.p50.iter().filter(|x| x.is_finite()).count();
    assert_eq!(defined, j1.p50.len(), "J2 at 15° leaves the arm bent at every J1");
    for a in 0..j1.p50.len() {
        assert!(j1.p50[a] <= j1.p95[a] && j1.p95[a] <= j1.max[a] && j1.nominal[a] < 1e-6, "{a}");
    }
    // Where the fan's pose is also one of the workspace's, its spread is within the table's
    // workspace-wide one.
    assert!(j1.max.iter().all(|m| *m <= r.point_force_error_n.max * (1.0 + 1e-12)));

    // k1 ± 33 % (σ): 3σ reaches 1 % of k1, physical. Untruncated, about 4 of 3000 draws would
    // fall below −3σ and leave k1 negative, silently not evaluated.
    let normal = ToleranceOptions { samples: 3000, distribution: Distribution::Normal, ..Default::default() };
    let r = tolerance(&sc, &tols_of(&d, &[("k1", 0.33, true)]), &normal).unwrap();
    assert_eq!(r.samples, 3000);

    // A tolerance of exactly a third of the value, normal: the reach is 0.
    let k1 = d.get(Param::K(1));
    let e = tolerance(&sc, &tols_of(&d, &[("k1", k1 / 3.0, false)]), &normal).unwrap_err().to_string();
    assert!(e.contains("the draws reach 0 N/m (3σ of a normal draw)") && !e.contains("e-"), "{e}");
    assert!(e.contains("narrow the tolerance below"), "{e}");
    let m3 = d.get(Param::M(3));
    let ok = tolerance(&sc, &tols_of(&d, &[("m3", m3 / 3.0, false)]), &ToleranceOptions { samples: 50, ..normal });
    assert!(ok.is_ok(), "a mass drawn down to 0 is buildable: {:?}", ok.err());
}

/// Tolerances whose draws cannot be are refused with the reason: a negative stiffness, mass or
/// link length; a relative tolerance of a value of 0; a point whose force is undefined at every
/// pose; more samples than the workspace allows (the message gives the real bound).
#[test]
fn tolerances_that_cannot_be_are_refused_with_the_reason() {
    use poise_core::robust::tolerance::*;
    let project = poise_core::examples::example("paper1-ex2-case1").unwrap();
    let sc = Scenario::from_balanced(&poise_core::Balanced::from_project(&project).unwrap()).unwrap();
    let d = sc.design.clone();
    let err = |items: &[(&str, f64, bool)], opts: &ToleranceOptions| {
        tolerance(&sc, &tols_of(&d, items), opts).unwrap_err().to_string()
    };
    let opts = ToleranceOptions { samples: 50, ..Default::default() };
    let k1 = d.get(Param::K(1));
    let e = err(&[("k1", 2.0 * k1, false)], &opts);
    assert!(e.contains("negative stiffness") && e.contains("k1"), "{e}");
    let e = err(&[("L2", 2.0 * d.get(Param::L(2)), false)], &opts);
    assert!(e.contains("length"), "{e}");
    // Normal: the worst case's 3σ must stay physical too.
    let normal = ToleranceOptions { distribution: Distribution::Normal, ..opts.clone() };
    let e = err(&[("k1", 0.5, true)], &normal);
    assert!(e.contains("negative stiffness"), "{e}");
    let ax1 = d.linkage().parse_param("ax1").unwrap();
    if d.get(ax1) == 0.0 {
        let e = err(&[("ax1", 0.05, true)], &opts);
        assert!(e.contains("value of 0"), "{e}");
    }
    let on_joint = ToleranceOptions { point: Some(Point { link: 2, local_m: [0.0, 0.0] }), ..opts.clone() };
    let e = err(&[("k1", 0.05, true)], &on_joint);
    assert!(e.contains("undefined at every pose"), "{e}");
    let many = ToleranceOptions { samples: 50_000, ..opts.clone() };
    let e = err(&[("k1", 0.05, true)], &many);
    assert!(e.contains("1 to 48000"), "{e}");
    let ok = tolerance(&sc, &tols_of(&d, &[("k1", 0.05, true)]), &opts).unwrap();
    let sum: f64 = ok.sensitivity.iter().map(|s| s.share).sum();
    assert!((sum - 1.0).abs() < 1e-12, "{sum}");
}
