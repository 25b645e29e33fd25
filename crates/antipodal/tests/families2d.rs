//! Families of critical chords between parallel straight edges: proved, listed, and counted in
//! the Morse identity with their terms, so that boxes, books and cans seen from the side are
//! certified.

mod common;

use antipodal::geometry::PlanarObject;
use antipodal::grasp::GraspSense;
use antipodal::planar::{FindOptions, GraspResult};
use antipodal::Kind;
use nalgebra::Vector2;

/// A box `[−a, a] × [−b, b]` with rounded corners: the control polygon is the rectangle with
/// `k` equally spaced points per side (corners included once), so each side has `k − 2`
/// straight segments.
fn rounded_box(a: f64, b: f64, k: usize) -> Vec<Vector2<f64>> {
    let corners = [
        Vector2::new(-a, -b),
        Vector2::new(a, -b),
        Vector2::new(a, b),
        Vector2::new(-a, b),
    ];
    let mut p = Vec::new();
    for s in 0..4 {
        let (p0, p1) = (corners[s], corners[(s + 1) % 4]);
        for m in 0..k {
            p.push(p0 + (p1 - p0) * (m as f64 / k as f64));
        }
    }
    p
}

/// The answer (checked to be the same with and without the pair pruning).
fn solve(points: Vec<Vector2<f64>>) -> GraspResult {
    let obj = PlanarObject::closed(points).unwrap();
    common::solve_both(&obj, &FindOptions::new(0.3))
}

/// The certificate with families: every family proved with its term, the identity holding
/// with the terms, every isolated point certified and non-degenerate.
fn assert_certified_with_families(res: &GraspResult, families: usize) {
    assert_eq!(res.families.len(), families, "{:#?}", res.families);
    for f in &res.families {
        assert_eq!(f.morse_term, Some(-1), "{}", f.proof);
        assert!(f.proof.contains("parallel straight edges"), "{}", f.proof);
        assert!(!f.closed_loop);
        assert!((f.width_max - f.width_min).abs() < 1e-9);
        assert_eq!(f.grasp, Some(GraspSense::Squeezing));
    }
    assert_eq!(res.morse_sum_families, -(families as i64));
    assert_eq!(res.morse_sum + res.morse_sum_families, 0);
    assert_eq!(res.unresolved_boxes, 0);
    assert!(res
        .critical_points
        .iter()
        .all(|c| c.certified && c.kind != Kind::Degenerate));
    assert!(res.certified);
}

#[test]
fn a_square_is_certified_with_its_two_families() {
    let res = solve(rounded_box(1.0, 1.0, 4));
    assert_certified_with_families(&res, 2);
    let mut widths: Vec<f64> = res.families.iter().map(|f| f.width_min).collect();
    widths.sort_by(f64::total_cmp);
    assert!((widths[0] - 2.0).abs() < 1e-12 && (widths[1] - 2.0).abs() < 1e-12);
    // the two diagonals are the maxima
    let maxima: Vec<_> = res
        .critical_points
        .iter()
        .filter(|c| c.kind == Kind::Max)
        .collect();
    assert_eq!(maxima.len(), 2, "{:#?}", res.critical_points);
}

#[test]
fn a_rectangle_is_certified_with_its_two_families() {
    let res = solve(rounded_box(2.0, 1.0, 4));
    assert_certified_with_families(&res, 2);
    let mut widths: Vec<f64> = res.families.iter().map(|f| f.width_min).collect();
    widths.sort_by(f64::total_cmp);
    assert!((widths[0] - 2.0).abs() < 1e-12 && (widths[1] - 4.0).abs() < 1e-12);
    // each family covers the overlap of its two straight edges
    for f in &res.families {
        assert!(f.length > 0.5, "{f:?}");
        for [p, q] in [f.start_points, f.end_points] {
            let d = p - q;
            assert!(d.x.abs() < 1e-9 || d.y.abs() < 1e-9, "{d:?}");
        }
    }
}

#[test]
fn a_stadium_is_certified_with_its_family() {
    let res = solve(common::stadium());
    assert_certified_with_families(&res, 1);
    let f = &res.families[0];
    assert!((f.width_min - 2.0).abs() < 1e-12);
    let xs = [f.start_points[0].x, f.end_points[0].x];
    assert!((xs[0] - xs[1]).abs() > 1.0, "{xs:?}");
    // the long axis (cap to cap) is the maximum
    assert!(res
        .critical_points
        .iter()
        .any(|c| c.kind == Kind::Max && (c.width - 6.0).abs() < 0.5));
}

#[test]
fn almost_straight_edges_are_not_taken_for_a_proved_family() {
    // one control point of the bottom edge off its line by 1e-13: no exact collinearity, so no
    // proof; the near-family is traced but has no term, and the result is not certified
    let mut p = common::stadium();
    p[2].y += 1e-13;
    let res = solve(p);
    assert!(!res.families.is_empty());
    assert!(
        res.families.iter().all(|f| f.morse_term.is_none()),
        "{:#?}",
        res.families
    );
    assert!(res.families.iter().all(|f| f.proof.contains("not proved")));
    assert_eq!(res.morse_sum_families, 0);
    assert!(!res.certified);
}
