//! Built-in objects: the paper's Example 1 and simple analytic shapes, for examples, tests and
//! benchmarks.

use nalgebra::Vector2;

use crate::error::Result;
use crate::geometry::spherical_product::SphericalProduct;
use crate::util::rng::Rng;

/// Control points of the paper's Example 1 (an 8-segment closed B-spline, listed clockwise),
/// reconstructed from its Table I (docs/example1.md).
pub fn paper_example1() -> Vec<Vector2<f64>> {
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

/// `n` control points evenly spaced in angle on the ellipse with semi-axes `a` (x) and `b` (y),
/// counter-clockwise from the +x axis.
pub fn ellipse(n: usize, a: f64, b: f64) -> Vec<Vector2<f64>> {
    (0..n)
        .map(|k| {
            let th = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            Vector2::new(a * th.cos(), b * th.sin())
        })
        .collect()
}

/// A random star-shaped closed control polygon with `n` points: angles jittered by ±0.15 of a
/// step, radii in [0.7, 1.3]; deterministic in `seed`.
pub fn random_star(n: usize, seed: u64) -> Vec<Vector2<f64>> {
    let mut rng = Rng::new(seed);
    let mut next = || rng.uniform();
    (0..n)
        .map(|k| {
            let th = 2.0 * std::f64::consts::PI * (k as f64 + 0.3 * (next() - 0.5)) / n as f64;
            let r = 1.0 + 0.6 * (next() - 0.5);
            Vector2::new(r * th.cos(), r * th.sin())
        })
        .collect()
}

/// `n` control points on the star `r(θ) = 1 + amp cos(lobes θ)`, evenly spaced in angle,
/// counter-clockwise: a smooth curve whatever `n` (the star of the growth benchmarks).
pub fn lobed_star(n: usize, lobes: usize, amp: f64) -> Vec<Vector2<f64>> {
    (0..n)
        .map(|k| {
            let th = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let r = 1.0 + amp * (lobes as f64 * th).cos();
            Vector2::new(r * th.cos(), r * th.sin())
        })
        .collect()
}

/// The rippled circle of the growth benchmarks: [`lobed_star`] with `n / 8` lobes (at least 2)
/// of amplitude `3 / lobes²`, so that the ripples keep their shape (curvature `≈ 3`, with
/// inflections) as `n` grows and the number of critical points grows linearly with `n`.
pub fn ripple_star(n: usize) -> Vec<Vector2<f64>> {
    let lobes = (n / 8).max(2);
    lobed_star(n, lobes, 3.0 / (lobes * lobes) as f64)
}

/// A seeded irregular spherical product: 2–5 interior profile points with jittered radii and
/// heights, a 5–10 point section with jittered radii and angles (not symmetric about any
/// axis); `None` when the draw is not a valid surface.
pub fn random_product(seed: u64) -> Option<SphericalProduct> {
    let mut rng = Rng::new(seed);
    let mut rnd = || rng.uniform();
    let interior = 2 + (rnd() * 4.0) as usize;
    let mut prof = vec![Vector2::new(0.0, 1.0 + 0.3 * rnd())];
    for k in 0..interior {
        let z = 1.0 - 2.0 * (k as f64 + 0.5 + 0.3 * (rnd() - 0.5)) / interior as f64;
        prof.push(Vector2::new(0.2 + 1.2 * rnd(), 0.9 * z));
    }
    prof.push(Vector2::new(0.0, -1.0 - 0.3 * rnd()));
    let n = 5 + (rnd() * 6.0) as usize;
    let a = 0.6 + 0.5 * rnd();
    let sec = (0..n)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * (k as f64 + 0.3 * (rnd() - 0.5)) / n as f64;
            let r = 1.0 + 0.7 * (rnd() - 0.5);
            Vector2::new(r * t.cos(), a * r * t.sin())
        })
        .collect();
    SphericalProduct::capped(prof, sec).ok()
}

/// The waisted spherical product of the 3-D tests and benchmarks (the size of the paper's
/// Example 2: m = 4 profile segments, n = 8 section segments): a pole-capped profile through
/// (0.7, 0.8), (0.35, 0), (0.7, −0.8) and an elliptic section with semi-axes 1 and 0.7.
pub fn waist_object() -> Result<SphericalProduct> {
    let profile = vec![
        Vector2::new(0.0, 1.0),
        Vector2::new(0.7, 0.8),
        Vector2::new(0.35, 0.0),
        Vector2::new(0.7, -0.8),
        Vector2::new(0.0, -1.0),
    ];
    SphericalProduct::capped(profile, ellipse(8, 1.0, 0.7))
}

/// A pear-shaped spherical product (wide below, narrow above; m = 5, n = 8) whose section
/// alternates radii 1.2 and 0.9: the object of the fit round trips and benchmarks.
pub fn pear() -> Result<SphericalProduct> {
    let profile = vec![
        Vector2::new(0.0, 1.6),
        Vector2::new(0.6, 1.4),
        Vector2::new(0.9, 0.6),
        Vector2::new(1.3, -0.3),
        Vector2::new(1.1, -1.1),
        Vector2::new(0.0, -1.3),
    ];
    let section = (0..8)
        .map(|j| {
            let t = std::f64::consts::FRAC_PI_4 * j as f64;
            let r = if j % 2 == 0 { 1.2 } else { 0.9 };
            Vector2::new(r * t.cos(), r * t.sin())
        })
        .collect();
    SphericalProduct::capped(profile, section)
}
