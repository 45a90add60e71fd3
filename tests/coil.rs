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
