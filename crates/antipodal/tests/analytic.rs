mod common;

use antipodal::geometry::PlanarObject;
use antipodal::grasp::GraspSense;
use antipodal::planar::{find_grasps, FindOptions, GraspResult};
use antipodal::GraspError;
use antipodal::Kind;
use nalgebra::{Rotation2, Vector2};

fn solve(points: Vec<Vector2<f64>>) -> GraspResult {
    find_grasps(
        &PlanarObject::closed(points).unwrap(),
        &FindOptions::new(0.3),
    )
    .unwrap()
}

#[test]
fn ellipse_has_two_pairs_max_long_saddle_short() {
    for n in [8, 16] {
        let res = solve(common::ellipse(n, 2.0, 1.0));
        assert_eq!(
            res.critical_points.len(),
            2,
            "n = {n}: {:?}",
            res.critical_points
        );
        assert!(res.certified);
        assert_eq!(res.morse_sum, 0);
        let max = res
            .critical_points
            .iter()
            .find(|c| c.kind == Kind::Max)
            .unwrap();
        let sad = res
            .critical_points
            .iter()
            .find(|c| c.kind == Kind::Saddle)
            .unwrap();
        // long axis along x, short along y
        assert!(max.points[0].y.abs() < 1e-9 && max.points[1].y.abs() < 1e-9);
        assert!(sad.points[0].x.abs() < 1e-9 && sad.points[1].x.abs() < 1e-9);
        assert!(max.width > sad.width);
        assert!(res
            .critical_points
            .iter()
            .all(|c| c.grasp == Some(GraspSense::Squeezing)));
        assert!(max.min_friction < 1e-6);
    }
}

fn signature(res: &GraspResult) -> Vec<(Kind, i64, i64)> {
    let mut v: Vec<(Kind, i64, i64)> = res
        .critical_points
        .iter()
        .map(|c| {
            (
                c.kind,
                (c.width * 1e6).round() as i64,
                (c.energy * 1e6).round() as i64,
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn invariant_under_listing_order_rigid_motion_scaling_and_relabelling() {
    let base = common::example1_points();
    let r0 = solve(base.clone());
    let sig = signature(&r0);
    // counter-clockwise listing
    let mut rev = base.clone();
    rev.reverse();
    assert_eq!(signature(&solve(rev)), sig);
    // rotated and translated
    let rot = Rotation2::new(0.7);
    let moved: Vec<_> = base
        .iter()
        .map(|p| rot * p + Vector2::new(3.0, -2.0))
        .collect();
    assert_eq!(signature(&solve(moved)), sig);
    // scaled by 2: widths double, energies quadruple
    let big: Vec<_> = base.iter().map(|p| p * 2.0).collect();
    let rb = solve(big);
    assert_eq!(rb.critical_points.len(), r0.critical_points.len());
    for (a, b) in r0.critical_points.iter().zip(&rb.critical_points) {
        assert!((2.0 * a.width - b.width).abs() < 1e-9);
        assert_eq!(a.kind, b.kind);
    }
    // cyclic relabelling by 3: parameters shift by −3 (mod 8)
    let mut rel = base.clone();
    rel.rotate_left(3);
    let rr = solve(rel);
    assert_eq!(signature(&rr), sig);
    for c in &r0.critical_points {
        let shifted = [
            (c.params[0] - 3.0).rem_euclid(8.0),
            (c.params[1] - 3.0).rem_euclid(8.0),
        ];
        let hit = rr.critical_points.iter().any(|d| {
            let a = [d.params[0], d.params[1]];
            let close = |x: f64, y: f64| ((x - y + 4.0).rem_euclid(8.0) - 4.0).abs() < 1e-9;
            (close(a[0], shifted[0]) && close(a[1], shifted[1]))
                || (close(a[0], shifted[1]) && close(a[1], shifted[0]))
        });
        assert!(hit, "{:?} not found after relabelling", c.params);
    }
}

#[test]
fn stadium_gives_a_family_not_points() {
    let res = solve(common::stadium());
    // the family is proved (exactly straight parallel sides) and counted with its term
    assert!(res.certified);
    assert_eq!(res.families[0].morse_term, Some(-1));
    assert!(!res.families.is_empty(), "{res:?}");
    let f = &res.families[0];
    // vertical chords between y = -1 and y = 1: width 2, for x over the straight overlap
    assert!((f.width_min - 2.0).abs() < 1e-6 && (f.width_max - 2.0).abs() < 1e-6);
    assert!(f.length > 1.0);
    assert_eq!(f.grasp, Some(GraspSense::Squeezing));
    let xs = [f.start_points[0].x, f.end_points[0].x];
    assert!((xs[0] - xs[1]).abs() > 1.0, "{xs:?}");
    // the arc is reported once, and no isolated point sits on it
    assert_eq!(res.families.len(), 1, "{:?}", res.families);
    assert!(res
        .critical_points
        .iter()
        .all(|c| !((c.width - 2.0).abs() < 1e-6 && c.points[0].x.abs() < 1.0)));
    assert!(res.critical_points.len() < 20);
}

#[test]
fn every_error_variant_is_reachable() {
    let obj = common::example1();
    let bad = |o: FindOptions| find_grasps(&obj, &o).unwrap_err();
    assert_eq!(bad(FindOptions::new(0.0)), GraspError::InvalidFriction(0.0));
    assert!(matches!(
        bad(FindOptions::new(f64::NAN)),
        GraspError::InvalidFriction(_)
    ));
    assert_eq!(
        bad(FindOptions {
            kappa: -1.0,
            ..FindOptions::new(0.3)
        }),
        GraspError::InvalidKappa(-1.0)
    );
    assert!(matches!(
        bad(FindOptions {
            threads: Some(0),
            ..FindOptions::new(0.3)
        }),
        GraspError::InvalidOption {
            name: "threads",
            ..
        }
    ));
    assert!(matches!(
        bad(FindOptions {
            min_width: Some(2.0),
            max_width: Some(1.0),
            ..FindOptions::new(0.3)
        }),
        GraspError::InvalidOption { .. }
    ));
    assert!(matches!(
        bad(FindOptions {
            excluded: vec![antipodal::planar::Excluded {
                piece: 3,
                lo: 0.0,
                hi: 1.0
            }],
            ..FindOptions::new(0.3)
        }),
        GraspError::InvalidOption {
            name: "excluded",
            ..
        }
    ));
    assert!(matches!(
        PlanarObject::closed(vec![Vector2::new(0.0, f64::INFINITY); 5]),
        Err(GraspError::NonFinite { .. })
    ));
}

#[test]
fn filters_and_selection() {
    let obj = common::example1();
    let all = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
    let gmax = all.critical_points[all.global_max.unwrap()].clone();
    let gmin = all.critical_points[all.global_min.unwrap()].clone();
    assert_eq!(gmax.kind, Kind::Max);
    assert!(gmin.energy <= all.grasps().map(|c| c.energy).fold(f64::INFINITY, f64::min));
    // a gripper that cannot open to the global max's width
    let o = FindOptions {
        max_width: Some(gmax.width - 1e-3),
        ..FindOptions::new(0.3)
    };
    let r = find_grasps(&obj, &o).unwrap();
    let m = &r.critical_points[r.global_max.unwrap()];
    assert!(m.width < gmax.width);
    assert_eq!(r.critical_points.len(), 8);
    assert!(r.critical_points.iter().any(|c| c.excluded));
    // excluding the parameter interval around one contact removes that grasp from the selection
    let u = gmax.params[1];
    let o = FindOptions {
        excluded: vec![antipodal::planar::Excluded {
            piece: 0,
            lo: (u - 0.05).max(0.0),
            hi: u + 0.05,
        }],
        ..FindOptions::new(0.3)
    };
    let r = find_grasps(&obj, &o).unwrap();
    assert!(r.critical_points[r.global_max.unwrap()].energy < gmax.energy);
}

#[test]
fn same_result_with_one_and_two_threads() {
    let obj = PlanarObject::closed(common::star(24, 5)).unwrap();
    let a = find_grasps(
        &obj,
        &FindOptions {
            threads: Some(1),
            ..FindOptions::new(0.3)
        },
    )
    .unwrap();
    let b = find_grasps(
        &obj,
        &FindOptions {
            threads: Some(2),
            ..FindOptions::new(0.3)
        },
    )
    .unwrap();
    assert_eq!(a.critical_points, b.critical_points);
    assert_eq!(a.certified, b.certified);
}

#[test]
fn open_pieces_of_an_occluded_object() {
    // the ellipse seen as two open arcs (top and bottom halves with overlap of control points)
    let e = common::ellipse(16, 2.0, 1.0);
    let top: Vec<_> = (0..11).map(|k| e[k % 16]).collect();
    let bottom: Vec<_> = (8..19).map(|k| e[k % 16]).collect();
    let obj = PlanarObject::open_pieces(vec![top, bottom]).unwrap();
    let res = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
    assert_eq!(res.morse_expected, None);
    // the short-axis saddle and the long-axis max appear between pieces or inside one
    assert!(res
        .critical_points
        .iter()
        .any(|c| c.kind == Kind::Saddle && c.points[0].x.abs() < 1e-9));
    for c in &res.critical_points {
        assert!(c.residual < 1e-12);
    }
}

mod random_curves {
    use super::*;
    use antipodal::planar::{multistart, MultistartOptions};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

        /// On random star-shaped curves of 6–40 segments: every reported point is a critical point
        /// with the chord along both normals, the Morse sum is 0, and a dense multistart Newton
        /// finds nothing the certified set lacks.
        #[test]
        fn certified_set_is_complete(n in 6usize..40, seed in 0u64..1_000_000) {
            let pts = common::star(n, seed);
            let Ok(obj) = PlanarObject::closed(pts) else { return Ok(()); };
            let opts = FindOptions::new(0.3);
            let res = find_grasps(&obj, &opts).unwrap();
            let scale = obj.scale();
            for c in &res.critical_points {
                prop_assert!(c.residual <= 1e-9 * scale * scale, "residual {}", c.residual);
                let d = (c.points[0] - c.points[1]) / c.width;
                prop_assert!((c.normals[0].dot(&d).abs() - 1.0).abs() < 1e-7);
                prop_assert!((c.normals[1].dot(&d).abs() - 1.0).abs() < 1e-7);
            }
            prop_assert!(res.families.is_empty());
            prop_assert_eq!(res.morse_sum, 0);
            prop_assert!(res.certified);
            let ms = multistart(&obj, &opts, &MultistartOptions { starts_per_pair: 25, seed, max_iter: 40 }).unwrap();
            for m in &ms {
                let found = res.critical_points.iter().any(|c| {
                    obj.piece(0).param_distance(c.params[0], m.params[0]) < 1e-6
                        && obj.piece(0).param_distance(c.params[1], m.params[1]) < 1e-6
                });
                prop_assert!(found, "multistart found {:?} missing from the certified set", m.params);
            }
        }
    }
}

/// Near-circles: every critical point sits exactly on a segment corner or a half-knot, where four
/// segment-pair cells meet and the Hessian is nearly singular (a circle's diameters form a family).
/// Regression test for roots on cell edges (clipping tolerance, polishing accuracy, duplicates
/// across the seam written in both finger orders).
#[test]
fn near_circles_are_certified_with_every_diameter() {
    for n in [8usize, 16, 32, 64, 100] {
        let res = solve(common::ellipse(n, 1.0, 1.0));
        assert_eq!(res.critical_points.len(), n, "n = {n}");
        assert!(
            res.certified,
            "n = {n}: {} unresolved",
            res.unresolved_boxes
        );
        assert_eq!(res.morse_sum, 0);
        let maxima = res
            .critical_points
            .iter()
            .filter(|c| c.kind == Kind::Max)
            .count();
        assert_eq!(maxima, n / 2);
        for c in &res.critical_points {
            let d = c.params[0] - c.params[1];
            assert!((d - n as f64 / 2.0).abs() < 1e-6, "{:?}", c.params);
        }
    }
}

#[test]
fn pieces_meeting_end_to_end_give_no_zero_width_point() {
    // the 16-point ellipse cut into two open arcs of 8 segments that share their end points
    let e = common::ellipse(16, 2.0, 1.0);
    let arc = |start: usize| (0..11).map(|k| e[(start + k) % 16]).collect::<Vec<_>>();
    let obj = PlanarObject::open_pieces(vec![arc(4), arc(12)]).unwrap();
    let res = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
    assert!(
        res.critical_points.iter().all(|c| c.width > 1e-6),
        "{:?}",
        res.critical_points
    );
    assert_eq!(res.critical_points.len(), 2, "{:?}", res.critical_points);
}
