//! Curves with sharp but regular turns next to knots: accepted as simple, their critical points
//! certified (regressions of the knot window, which once needed a global lower bound of |p'|).

mod common;

use antipodal::geometry::PlanarObject;
use antipodal::planar::{find_grasps, FindOptions};
use antipodal::GraspError;
use nalgebra::Vector2;

#[test]
fn fitted_silhouette_with_a_sharp_turn_is_simple_and_certified() {
    let (pts, closed) = common::fixture_curve("regressions/silhouette_sharp_turn.json");
    assert!(closed);
    let obj = PlanarObject::closed(pts).expect("a simple regular curve is accepted");
    let res = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
    assert!(res.families.is_empty(), "{:?}", res.families);
    assert_eq!(res.unresolved_boxes, 0);
    assert_eq!(res.morse_sum, 0);
    assert!(res.certified);
}

#[test]
fn star5_with_a_sharp_turn_is_simple_and_certified() {
    let (pts, _) = common::fixture_curve("regressions/star5_sharp_turn.json");
    let obj = PlanarObject::closed(pts.clone()).expect("a simple regular curve is accepted");
    let res = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
    assert!(res.families.is_empty(), "{:?}", res.families);
    assert!(res.certified);
    // the same points as an open curve (P + P[:3]) trace the same closed boundary
    let mut open = pts.clone();
    open.extend_from_slice(&pts[..3]);
    let obj = PlanarObject::open_pieces(vec![open]).expect("one open piece closing on itself");
    let res = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
    assert!(res.families.is_empty(), "{:?}", res.families);
    assert_eq!(res.unresolved_boxes, 0);
    assert!(res.certified);
}

/// A star of `n` control points with radii alternating `r0` and `r1`.
fn alternating_star(n: usize, r0: f64, r1: f64) -> Vec<Vector2<f64>> {
    (0..n)
        .map(|k| {
            let th = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let r = if k % 2 == 0 { r0 } else { r1 };
            Vector2::new(r * th.cos(), r * th.sin())
        })
        .collect()
}

#[test]
fn a_180_point_star_with_alternating_radii_is_certified() {
    let obj = PlanarObject::closed(alternating_star(180, 1.0, 1.5)).unwrap();
    let res = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
    assert!(res.families.is_empty(), "{:?}", res.families.len());
    assert_eq!(res.unresolved_boxes, 0);
    assert_eq!(res.morse_sum, 0);
    assert!(res.certified);
}

/// A genuine self-intersection is still an error, and the error names two different parameters
/// at which the curve is at the reported point.
fn assert_names_a_crossing(e: &GraspError, curve: &antipodal::BSplineCurve<2>) {
    let GraspError::SelfIntersecting { u1, u2, x, y } = *e else {
        panic!("expected a self-intersection, got {e}");
    };
    assert!(curve.param_distance(u1, u2) > 1e-3, "{e}");
    let p = Vector2::new(x, y);
    let tol = 1e-6 * curve.scale();
    assert!((curve.eval(u1) - p).norm() < tol, "{e}");
    assert!((curve.eval(u2) - p).norm() < tol, "{e}");
}

#[test]
fn an_open_curve_that_crosses_itself_is_rejected() {
    // an open "alpha": the curve comes back across its own first arc
    let alpha = vec![
        Vector2::new(-2.0, -1.0),
        Vector2::new(0.0, 0.0),
        Vector2::new(2.0, 1.5),
        Vector2::new(1.0, 3.0),
        Vector2::new(-1.0, 1.5),
        Vector2::new(0.0, 0.0),
        Vector2::new(2.0, -1.0),
    ];
    let curve = antipodal::BSplineCurve::new(alpha.clone(), false).unwrap();
    let e = PlanarObject::open_pieces(vec![alpha]).unwrap_err();
    assert_names_a_crossing(&e, &curve);
    assert!(e.to_string().contains("intersects itself"), "{e}");
}

#[test]
fn open_pieces_that_cross_each_other_are_rejected_with_both_pieces() {
    let e = common::ellipse(16, 2.0, 1.0);
    let top: Vec<_> = (0..11).map(|k| e[k % 16]).collect();
    // the bottom arc, shifted up so that it cuts through the top one
    let bottom: Vec<_> = (8..19)
        .map(|k| e[k % 16] + Vector2::new(0.0, 1.2))
        .collect();
    let err = PlanarObject::open_pieces(vec![top.clone(), bottom.clone()]).unwrap_err();
    let GraspError::PiecesIntersect {
        piece1,
        u1,
        piece2,
        u2,
        x,
        y,
    } = err
    else {
        panic!("expected pieces meeting, got {err}");
    };
    assert_eq!((piece1, piece2), (1, 0));
    let a = antipodal::BSplineCurve::new(bottom, false).unwrap();
    let b = antipodal::BSplineCurve::new(top, false).unwrap();
    let p = Vector2::new(x, y);
    assert!((a.eval(u1) - p).norm() < 1e-9 && (b.eval(u2) - p).norm() < 1e-9);
    assert!(err.to_string().contains("piece 1"), "{err}");
}
