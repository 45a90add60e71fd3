//! Subdivision schemes: the physical springs act exactly as the virtual one (force and moment on
//! both bodies) for random parameters and random rigid motions; composed trees too.

#![allow(clippy::unwrap_used, clippy::panic)]

use poise_core::subdivide::{Body, Element, Scheme, build, clearance, segment_distance, verify};
use proptest::prelude::*;

fn top(p: [f64; 3], q: [f64; 3], k: f64) -> Element {
    Element { p, q, k, p_body: Body::Fixed, q_body: Body::Moving }
}

fn scheme(kind: usize, ratio: f64, offset: f64, ring: usize) -> Scheme {
    match kind {
        0 => Scheme::V { ratio, offset },
        1 => Scheme::Serial { ratio },
        2 => Scheme::X { ratio, offset },
        3 => Scheme::ParallelV { ratio, offset },
        4 => Scheme::Hollow { ring, radius: offset.abs() },
        _ => Scheme::Parallel { ratio, offset },
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn every_exact_scheme_is_equivalent(kind in 0usize..5, ratio in 0.05f64..0.95, offset in 0.01f64..0.2, ring in 2usize..12,
        px in -0.5f64..0.5, py in -0.5f64..0.5, qx in -0.5f64..0.5, qy in -0.5f64..0.5, qz in -0.3f64..0.3, k in 10.0f64..2000.0, seed in any::<u64>()) {
        let t = build(top([px, py, 0.0], [qx + 1.0, qy, qz], k), &[scheme(kind, ratio, offset, ring)]).unwrap();
        let c = verify(&t, 40, seed).unwrap();
        prop_assert!(c.max_force_error < 1e-9 && c.max_moment_error < 1e-9, "{:?}", c);
        prop_assert!(c.exact_when.starts_with("always"));
        let total: f64 = t.leaves().iter().filter(|e| e.p_body == Body::Fixed || e.q_body == Body::Moving).map(|e| e.k).sum();
        prop_assert!(total > 0.0);
    }

    #[test]
    fn parallel_is_exact_only_without_rotation(ratio in 0.05f64..0.95, offset in 0.02f64..0.2, seed in any::<u64>()) {
        let t = build(top([0.0, 0.0, 0.0], [0.4, 0.1, 0.0], 300.0), &[Scheme::Parallel { ratio, offset }]).unwrap();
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
        Scheme::X { ratio: 0.4, offset: 0.05 },
        Scheme::V { ratio: 0.3, offset: 0.03 },
        Scheme::Hollow { ring: 6, radius: 0.02 },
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
        Scheme::V { ratio: 0.0, offset: 0.1 },
        Scheme::V { ratio: 0.5, offset: 0.0 },
        Scheme::Serial { ratio: 1.0 },
        Scheme::Hollow { ring: 1, radius: 0.1 },
        Scheme::Hollow { ring: 4, radius: -1.0 },
        Scheme::X { ratio: f64::NAN, offset: 0.1 },
    ] {
        assert!(build(s.clone(), &[bad]).is_err(), "{bad:?}");
    }
    assert!(build(top([f64::NAN, 0.0, 0.0], [1.0, 0.0, 0.0], 1.0), &[]).is_err());
}

#[test]
fn clearance_of_a_ring_around_a_limb() {
    // A hollow ring of radius 30 mm around a limb of radius 20 mm along the working line clears it
    // near the ring; the springs converge on P, so they come closer there.
    let t = build(top([0.0, 0.0, 0.0], [0.3, 0.0, 0.0], 100.0), &[Scheme::Hollow { ring: 8, radius: 0.03 }]).unwrap();
    let c = clearance(&t, ([0.25, 0.0, 0.0], [0.3, 0.0, 0.0]), 0.02);
    assert!(c > 0.0 && c < 0.01, "{c}");
    assert!(clearance(&t, ([0.0, 0.0, 0.0], [0.3, 0.0, 0.0]), 0.02) < 0.0, "the cone meets the axis at P");
    assert!((segment_distance([0.0; 3], [1.0, 0.0, 0.0], [0.5, 1.0, 0.0], [0.5, 2.0, 0.0]) - 1.0).abs() < 1e-12);
}
