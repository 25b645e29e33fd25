#![allow(dead_code, unused_imports)]
use antipodal::geometry::PlanarObject;

pub use antipodal::geometry::examples::{
    ellipse, paper_example1 as example1_points, random_star as star,
};

pub fn example1() -> PlanarObject {
    PlanarObject::closed(example1_points()).unwrap()
}

/// The control points and `closed` flag of a `bspline_curve` JSON fixture under `tests/fixtures`.
pub fn fixture_curve(name: &str) -> (Vec<nalgebra::Vector2<f64>>, bool) {
    let path = format!("{}/tests/fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let pts = v["control_points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| nalgebra::Vector2::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect();
    (pts, v["closed"].as_bool().unwrap_or(true))
}

/// A stadium: two straight parallel sides (collinear control points) joined by round caps.
pub fn stadium() -> Vec<nalgebra::Vector2<f64>> {
    let mut p = Vec::new();
    for x in [-2.0, -1.0, 0.0, 1.0, 2.0] {
        p.push(nalgebra::Vector2::new(x, -1.0));
    }
    p.push(nalgebra::Vector2::new(3.0, -0.5));
    p.push(nalgebra::Vector2::new(3.0, 0.5));
    for x in [2.0, 1.0, 0.0, -1.0, -2.0] {
        p.push(nalgebra::Vector2::new(x, 1.0));
    }
    p.push(nalgebra::Vector2::new(-3.0, 0.5));
    p.push(nalgebra::Vector2::new(-3.0, -0.5));
    p
}

/// Solves `obj` with the pair pruning on and off, checks that both give the same answer (the
/// same critical points with the same classification, the same families and certificate) and
/// that pruning only saved work, and returns the pruned result.
pub fn solve_both(
    obj: &PlanarObject,
    opts: &antipodal::planar::FindOptions,
) -> antipodal::planar::GraspResult {
    use antipodal::planar::{find_grasps, FindOptions};
    let pruned = find_grasps(obj, opts).unwrap();
    let full = find_grasps(
        obj,
        &FindOptions {
            prune_pairs: false,
            ..opts.clone()
        },
    )
    .unwrap();
    assert_same_answer(obj, &pruned, &full);
    assert_eq!(full.proof.pairs_pruned, 0);
    assert!(pruned.proof.boxes_examined <= full.proof.boxes_examined);
    pruned
}

/// The two results hold the same critical points (contact points within `1e-8` of the scale,
/// same pieces, index, kind, sense, force closure, certification, filters), the same families
/// (pieces, Morse terms, ends within `1e-6`) and the same certificate.
pub fn assert_same_answer(
    obj: &PlanarObject,
    a: &antipodal::planar::GraspResult,
    b: &antipodal::planar::GraspResult,
) {
    let tol = 1e-8 * obj.scale();
    assert_eq!(a.critical_points.len(), b.critical_points.len());
    for (x, y) in a.critical_points.iter().zip(&b.critical_points) {
        assert_eq!(x.pieces, y.pieces);
        for k in 0..2 {
            assert!((x.points[k] - y.points[k]).norm() < tol, "{x:?}\n{y:?}");
        }
        assert_eq!(
            (
                x.index,
                x.kind,
                x.grasp,
                x.force_closure,
                x.certified,
                x.excluded
            ),
            (
                y.index,
                y.kind,
                y.grasp,
                y.force_closure,
                y.certified,
                y.excluded
            ),
        );
    }
    assert_eq!(a.families.len(), b.families.len());
    for (x, y) in a.families.iter().zip(&b.families) {
        assert_eq!((x.pieces, x.morse_term), (y.pieces, y.morse_term));
        for k in 0..2 {
            assert!((x.start_points[k] - y.start_points[k]).norm() < 1e-6 * obj.scale());
            assert!((x.end_points[k] - y.end_points[k]).norm() < 1e-6 * obj.scale());
        }
    }
    assert_eq!(
        (
            a.certified,
            a.morse_sum,
            a.morse_sum_families,
            a.unresolved_boxes
        ),
        (
            b.certified,
            b.morse_sum,
            b.morse_sum_families,
            b.unresolved_boxes
        )
    );
    assert_eq!((a.global_max, a.global_min), (b.global_max, b.global_min));
}
