//! Properties of the public entry points over arbitrary input, and invariances of the answer.
//!
//! - **No panic, a clear answer**: arbitrary coordinates (NaN, infinities, `±1e300`, tiny,
//!   ordinary) and options (`mu`, `kappa` of any sign or kind) to the curve, object, surface and
//!   search constructors give an error or a result, never a panic, and a result is internally
//!   consistent (a certified result satisfies the Morse identity; every reported number is
//!   finite).
//! - **Invariance** of the set of critical points (kinds, senses, widths) under a rigid motion,
//!   a scaling, a cyclic relabelling of the control points and a reversal of the orientation, in
//!   2-D and in 3-D (spherical products: scaling, rotation about the axis, relabelling and
//!   reversal of the section).
//! - **Determinism** across 1, 2 and 4 threads, in 2-D and 3-D.
//!
//! `PROPTEST_CASES` sets the number of cases (the fuzz script raises it for its time budget).

use std::time::Duration;

use antipodal::geometry::examples::{random_product, random_star, waist_object};
use antipodal::geometry::{Curve2, SphericalProduct, Superquadric, MAX_COORDINATE};
use antipodal::spatial::{find_grasps_3d, FindOptions3, GraspResult3, Method};
use antipodal::{find_grasps, FindOptions, GraspError, GraspResult, Kind, PlanarObject};
use nalgebra::{Rotation2, Vector2};
use proptest::prelude::*;

/// `PROPTEST_CASES` if set, else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Every kind of float a caller can pass.
fn any_float() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -3.0..3.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(1e-300),
        1 => Just(0.0),
        1 => -1e80..1e80f64,
    ]
}

fn points(max: usize) -> impl Strategy<Value = Vec<Vector2<f64>>> {
    prop::collection::vec((any_float(), any_float()), 0..max)
        .prop_map(|v| v.into_iter().map(|(x, y)| Vector2::new(x, y)).collect())
}

/// A bounded search: the time limit keeps a pathological draw from stalling the run (it then
/// ends incomplete, which the checks accept).
fn bounded(mu: f64, kappa: f64) -> FindOptions {
    FindOptions {
        kappa,
        time_limit: Some(Duration::from_secs(5)),
        ..FindOptions::new(mu)
    }
}

fn check_2d(r: &GraspResult) {
    if r.certified {
        assert_eq!(r.morse_sum + r.morse_sum_families, 0);
        assert_eq!(r.unresolved_boxes, 0);
    }
    for c in &r.critical_points {
        assert!(c.params.iter().all(|u| u.is_finite()), "{c:?}");
        assert!(c.width.is_finite() && c.energy.is_finite(), "{c:?}");
    }
}

fn check_3d(r: &GraspResult3) {
    if r.certified {
        assert_eq!(r.morse_sum, 1);
    }
    for c in &r.critical_points {
        assert!(c.params.iter().all(|u| u.is_finite()), "{c:?}");
        assert!(c.width.is_finite(), "{c:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(48), ..ProptestConfig::default() })]

    #[test]
    fn closed_curves_from_any_numbers(pts in points(10), mu in any_float(), kappa in any_float()) {
        if let Ok(obj) = PlanarObject::closed(pts) {
            if let Ok(r) = find_grasps(&obj, &bounded(mu, kappa)) {
                prop_assert!(mu > 0.0 && kappa > 0.0);
                check_2d(&r);
            }
        }
    }

    #[test]
    fn open_pieces_from_any_numbers(a in points(7), b in points(7), mu in any_float()) {
        let pieces: Vec<Curve2> = [a, b]
            .into_iter()
            .filter_map(|p| Curve2::new(p, false).ok())
            .collect();
        if let Ok(obj) = PlanarObject::from_pieces(pieces) {
            if let Ok(r) = find_grasps(&obj, &bounded(mu, 1.0)) {
                check_2d(&r);
            }
        }
    }

    #[test]
    fn surfaces_from_any_numbers(
        profile in points(7),
        section in points(8),
        radii in (any_float(), any_float(), any_float()),
        exponents in (any_float(), any_float()),
        mu in any_float(),
        gamma in any_float(),
    ) {
        let o = |method| FindOptions3 {
            gamma,
            method,
            time_limit: Some(Duration::from_secs(5)),
            ..FindOptions3::new(mu)
        };
        if let Ok(sp) = SphericalProduct::new(profile, section) {
            for m in [Method::Multistart, Method::Certified] {
                if let Ok(r) = find_grasps_3d(&sp, &o(m)) {
                    check_3d(&r);
                }
            }
        }
        if let Ok(sq) = Superquadric::new([radii.0, radii.1, radii.2], [exponents.0, exponents.1]) {
            for m in [Method::Multistart, Method::Certified] {
                if let Ok(r) = find_grasps_3d(&sq, &o(m)) {
                    check_3d(&r);
                }
            }
        }
    }
}

/// What must not change under a motion of the object: per point its kind, sense, force
/// closure and width (divided by the scale `s`, to `digits` decimals), as a sorted list.
fn signature(
    points: impl Iterator<Item = (Kind, Option<antipodal::GraspSense>, bool, f64)>,
    s: f64,
    digits: i32,
) -> Vec<(Kind, String, bool, i64)> {
    let mut v: Vec<_> = points
        .map(|(kind, grasp, fc, width)| {
            let w = (width / s * 10f64.powi(digits)).round() as i64;
            (kind, format!("{grasp:?}"), fc, w)
        })
        .collect();
    v.sort();
    v
}

fn signature_2d(r: &GraspResult, s: f64) -> Vec<(Kind, String, bool, i64)> {
    let pts = r.critical_points.iter();
    signature(
        pts.map(|c| (c.kind, c.grasp, c.force_closure, c.width)),
        s,
        6,
    )
}

fn solve_2d(pts: Vec<Vector2<f64>>) -> GraspResult {
    find_grasps(&PlanarObject::closed(pts).unwrap(), &FindOptions::new(0.4)).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn planar_grasps_are_invariant(
        n in 6usize..14,
        seed in 0u64..1000,
        angle in -3.0..3.0f64,
        shift in (-5.0..5.0f64, -5.0..5.0f64),
        scale in prop_oneof![Just(1e-3), Just(0.37), Just(42.0), Just(1e6)],
        k in 1usize..5,
    ) {
        let pts = random_star(n, seed);
        let base = solve_2d(pts.clone());
        prop_assume!(base.certified);
        let sig = signature_2d(&base, 1.0);
        let rot = Rotation2::new(angle);
        let t = Vector2::new(shift.0, shift.1);
        let moved = solve_2d(pts.iter().map(|p| rot * p + t).collect());
        prop_assert!(moved.certified);
        prop_assert_eq!(signature_2d(&moved, 1.0), sig.clone());
        let scaled = solve_2d(pts.iter().map(|p| p * scale).collect());
        prop_assert!(scaled.certified);
        prop_assert_eq!(signature_2d(&scaled, scale), sig.clone());
        let mut relabelled = pts.clone();
        relabelled.rotate_left(k % n);
        let relabelled = solve_2d(relabelled);
        prop_assert!(relabelled.certified);
        prop_assert_eq!(signature_2d(&relabelled, 1.0), sig.clone());
        let mut reversed = pts;
        reversed.reverse();
        let reversed = solve_2d(reversed);
        prop_assert!(reversed.certified);
        prop_assert_eq!(signature_2d(&reversed, 1.0), sig);
    }
}

fn signature_3d(r: &GraspResult3, s: f64) -> Vec<(Kind, String, bool, i64)> {
    let pts = r.critical_points.iter();
    signature(
        pts.map(|c| (c.kind, c.grasp, c.force_closure, c.width)),
        s,
        5,
    )
}

fn certified(sp: &SphericalProduct) -> GraspResult3 {
    let o = FindOptions3 {
        method: Method::Certified,
        ..FindOptions3::new(0.5)
    };
    find_grasps_3d(sp, &o).unwrap()
}

#[test]
fn spatial_grasps_are_invariant() {
    for sp in [waist_object().unwrap(), random_product(5).unwrap()] {
        let base = certified(&sp);
        assert!(base.certified);
        let sig = signature_3d(&base, 1.0);
        let (prof, sec) = (sp.profile().control_points(), sp.section().control_points());
        let make = |p: Vec<Vector2<f64>>, s: Vec<Vector2<f64>>| {
            certified(&SphericalProduct::new(p, s).unwrap())
        };
        // scaling the profile scales the surface
        let scaled = make(prof.iter().map(|p| p * 3.5).collect(), sec.to_vec());
        assert!(scaled.certified);
        assert_eq!(signature_3d(&scaled, 3.5), sig);
        // rotating the section rotates the surface about its axis
        let rot = Rotation2::new(0.7);
        let rotated = make(prof.to_vec(), sec.iter().map(|p| rot * p).collect());
        assert!(rotated.certified);
        assert_eq!(signature_3d(&rotated, 1.0), sig);
        // relabelling and reversing the section: the same surface, parametrised otherwise
        let mut shifted = sec.to_vec();
        shifted.rotate_left(3);
        let shifted = make(prof.to_vec(), shifted);
        assert!(shifted.certified);
        assert_eq!(signature_3d(&shifted, 1.0), sig);
        let mut reversed = sec.to_vec();
        reversed.reverse();
        let reversed = make(prof.to_vec(), reversed);
        assert!(reversed.certified);
        assert_eq!(signature_3d(&reversed, 1.0), sig);
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let obj = PlanarObject::closed(random_star(24, 11)).unwrap();
    let sp = waist_object().unwrap();
    let run2 = |t| {
        let mut r = find_grasps(
            &obj,
            &FindOptions {
                threads: Some(t),
                ..FindOptions::new(0.3)
            },
        )
        .unwrap();
        r.threads = 0;
        r
    };
    let run3 = |t, method| {
        let o = FindOptions3 {
            threads: Some(t),
            method,
            ..FindOptions3::new(0.5)
        };
        let mut r = find_grasps_3d(&sp, &o).unwrap();
        r.threads = 0;
        r
    };
    let one = run2(1);
    assert!(one.certified);
    for t in [2, 4] {
        assert_eq!(run2(t), one, "2-D, {t} threads");
    }
    for m in [Method::Certified, Method::Multistart] {
        let one = run3(1, m);
        for t in [2, 4] {
            assert_eq!(run3(t, m), one, "3-D {m:?}, {t} threads");
        }
    }
}

#[test]
fn huge_coordinates_are_a_clear_error_and_large_ones_work() {
    let pts = random_star(10, 2);
    let err = PlanarObject::closed(pts.iter().map(|p| p * 1e300).collect()).unwrap_err();
    assert!(
        matches!(err, GraspError::CoordinateTooLarge { .. }),
        "{err}"
    );
    assert!(err.to_string().contains("rescale"), "{err}");
    let base = solve_2d(pts.clone());
    for s in [1e-30, 1e50, MAX_COORDINATE / 2.0] {
        let r = solve_2d(pts.iter().map(|p| p * s).collect());
        assert!(r.certified, "scale {s:e}");
        assert_eq!(signature_2d(&r, s), signature_2d(&base, 1.0), "scale {s:e}");
    }
    let err = Superquadric::new([1e300, 1.0, 1.0], [1.0, 1.0]).unwrap_err();
    assert!(matches!(err, GraspError::InvalidRadius { .. }), "{err}");
    // found by the fuzzing: exponents of 1e-300 passed the (0, 2) check and gave infinite points
    let err = Superquadric::new([0.527, 0.839, 2.682], [1e-300, 1e-300]).unwrap_err();
    assert!(matches!(err, GraspError::InvalidExponent { .. }), "{err}");
    let err = SphericalProduct::new(
        vec![
            Vector2::new(0.0, 1e300),
            Vector2::new(1.0, 0.5),
            Vector2::new(1.0, -0.5),
            Vector2::new(0.0, -1.0),
        ],
        antipodal::geometry::examples::ellipse(6, 1.0, 0.7),
    )
    .unwrap_err();
    assert!(err.to_string().contains("rescale"), "{err}");
}
