//! The serde form of the result types (feature `serde`): the records the Python package reads
//! and the JSON schema describes (checked against the schema by the Python tests).
#![cfg(feature = "serde")]
mod common;

use antipodal::geometry::examples::waist_object;
use antipodal::planar::{find_grasps, FindOptions};
use antipodal::planning::{plan_grasps, Gripper, RankOptions};
use antipodal::spatial::{find_grasps_3d, FindOptions3};
use antipodal::Superquadric;
use serde_json::Value;

fn keys(v: &Value) -> Vec<&str> {
    let mut k: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    k.sort_unstable();
    k
}

#[test]
fn a_planar_result_serialises_to_the_python_record() {
    let res = find_grasps(&common::example1(), &FindOptions::new(0.3)).unwrap();
    let v = serde_json::to_value(&res).unwrap();
    assert_eq!(
        keys(&v),
        [
            "boxes_examined",
            "certified",
            "critical_points",
            "families",
            "global_max",
            "global_min",
            "morse_consistent",
            "morse_expected",
            "morse_sum",
            "morse_sum_families",
            "proof",
            "threads",
            "unresolved_boxes"
        ]
    );
    let c = &v["critical_points"][0];
    let p = &res.critical_points[0];
    assert_eq!(c["kind"], p.kind.as_str());
    assert_eq!(
        c["grasp"],
        p.grasp.map_or(Value::Null, |g| g.as_str().into())
    );
    assert_eq!(c["points"][1][0], p.points[1].x);
    assert_eq!(c["hessian"][0][1], p.hessian[(0, 1)]);
    assert_eq!(c["hessian"][1][0], p.hessian[(1, 0)]);
    assert_eq!(v["morse_expected"], 0);
}

#[test]
fn arcs_and_plans_serialise_flat() {
    let stadium = antipodal::PlanarObject::closed(
        [
            (-2.0, -1.0),
            (-1.0, -1.0),
            (0.0, -1.0),
            (1.0, -1.0),
            (2.0, -1.0),
            (2.9, -0.7),
            (3.3, 0.0),
            (2.9, 0.7),
            (2.0, 1.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (-1.0, 1.0),
            (-2.0, 1.0),
            (-2.9, 0.7),
            (-3.3, 0.0),
            (-2.9, -0.7),
        ]
        .iter()
        .map(|&(x, y)| nalgebra::Vector2::new(x, y))
        .collect(),
    )
    .unwrap();
    let res = find_grasps(&stadium, &FindOptions::new(0.3)).unwrap();
    assert!(!res.families.is_empty());
    let f = &serde_json::to_value(&res).unwrap()["families"][0];
    assert_eq!(f["kind"], "arc");
    assert_eq!(f["start"]["params"][0], res.families[0].start[0]);
    assert_eq!(f["end"]["points"][1][1], res.families[0].end_points[1].y);
    let g = Gripper::round(0.0, 10.0, 0.05, 0.5);
    let plans = plan_grasps(
        &common::example1(),
        &FindOptions::new(0.3),
        &g,
        &RankOptions::default(),
    )
    .unwrap();
    let p = serde_json::to_value(&plans[0]).unwrap();
    assert_eq!(p["index"], plans[0].index);
    assert_eq!(p["collision_free"], plans[0].interference.collision_free);
    assert_eq!(
        p["certificate"]["force_closure"],
        plans[0].certificate.force_closure
    );
    assert!(p.get("critical").is_none() && p.get("interference").is_none());
}

#[test]
fn spatial_results_serialise_to_the_python_record() {
    let o = FindOptions3 {
        method: antipodal::spatial::Method::Multistart,
        ..FindOptions3::new(0.3)
    };
    let res = find_grasps_3d(&waist_object().unwrap(), &o).unwrap();
    let v = serde_json::to_value(&res).unwrap();
    assert_eq!(v["method"], "multistart");
    assert_eq!(v["subsets"][0]["subset"], "D21");
    let c = &v["critical_points"][0];
    assert_eq!(
        keys(c),
        [
            "certified",
            "energy",
            "excluded",
            "force_closure",
            "grasp",
            "index",
            "index_method",
            "kind",
            "local_degree",
            "min_friction",
            "normals",
            "params",
            "points",
            "residual",
            "subset",
            "width"
        ]
    );
    assert_eq!(c["params"][2], res.critical_points[0].params[2]);
    let sphere = Superquadric::new([1.0, 1.0, 1.0], [1.0, 1.0]).unwrap();
    let s = find_grasps_3d(&sphere, &FindOptions3::new(0.3)).unwrap();
    let f = &serde_json::to_value(&s).unwrap()["families"][0];
    assert_eq!(f["kind"], "degenerate_set");
    assert_eq!(f["samples"][0]["params"].as_array().unwrap().len(), 4);
}
