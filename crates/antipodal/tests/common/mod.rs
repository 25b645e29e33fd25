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
