#![allow(dead_code)]
use antipodal::planar::PlanarObject;
use nalgebra::Vector2;

/// The paper's Example 1 (REFERENCE-NOTES §4), listed clockwise.
pub fn example1_points() -> Vec<Vector2<f64>> {
    [
        (-0.3845, 0.3564),
        (0.0444, 0.9921),
        (0.2051, 0.4734),
        (0.9340, 0.1131),
        (0.2584, -0.3308),
        (-0.1699, -1.1929),
        (-0.1800, -0.2975),
        (-0.9086, -0.0149),
    ]
    .iter()
    .map(|&(x, y)| Vector2::new(x, y))
    .collect()
}

pub fn example1() -> PlanarObject {
    PlanarObject::closed(example1_points()).unwrap()
}

pub fn ellipse(n: usize, a: f64, b: f64) -> Vec<Vector2<f64>> {
    (0..n)
        .map(|k| {
            let th = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            Vector2::new(a * th.cos(), b * th.sin())
        })
        .collect()
}

/// A star-shaped random curve with `n` control points (deterministic in `seed`).
pub fn star(n: usize, seed: u64) -> Vec<Vector2<f64>> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / ((1u64 << 53) as f64)
    };
    (0..n)
        .map(|k| {
            let th = 2.0 * std::f64::consts::PI * (k as f64 + 0.3 * (next() - 0.5)) / n as f64;
            let r = 1.0 + 0.6 * (next() - 0.5);
            Vector2::new(r * th.cos(), r * th.sin())
        })
        .collect()
}
