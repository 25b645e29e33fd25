//! Criterion benchmarks of the workspace live in `benches/benches/`; this library holds the
//! objects they share.
use antipodal::geometry::SphericalProduct;
use nalgebra::Vector2;

/// A smooth, irregular spherical product with `m` profile and `n` section segments, for the
/// scaling benchmarks of the certified 3-D mode: a pole-capped profile through `m − 1` points of
/// a wavy ellipse (radii modulated by `0.8 + 0.2 sin(2.1 k)`) and a section through `n` points of
/// an elliptic three-lobed star (semi-axes 1 and 0.75, radius `1 + 0.12 cos 3θ + 0.05 sin 5θ`),
/// neither symmetric about any axis.
pub fn wavy_product(m: usize, n: usize) -> SphericalProduct {
    let mut prof = vec![Vector2::new(0.0, 1.0)];
    for k in 1..m {
        let z = 1.0 - 2.0 * k as f64 / m as f64;
        let r = (1.0 - z * z).sqrt() * (0.8 + 0.2 * (2.1 * k as f64).sin()) + 0.05;
        prof.push(Vector2::new(r, 0.9 * z));
    }
    prof.push(Vector2::new(0.0, -1.0));
    let sec = (0..n)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let r = 1.0 + 0.12 * (3.0 * t + 0.4).cos() + 0.05 * (5.0 * t).sin();
            Vector2::new(r * t.cos(), 0.75 * r * t.sin())
        })
        .collect();
    SphericalProduct::capped(prof, sec).expect("a valid spherical product")
}

/// A smooth spherical product with `m` profile and `n` section segments whose normals turn
/// slowly across a patch (unlike [`wavy_product`]'s): a pole-capped profile through `m − 1`
/// points of the half-ellipse with semi-axes (1, 0.9) and a section through `n` points of the
/// ellipse with semi-axes (1, 0.75) (the bulk pruning of the certified mode's pair search,
/// `certified3d_pruning`).
pub fn smooth_product(m: usize, n: usize) -> SphericalProduct {
    let mut prof = vec![Vector2::new(0.0, 1.0)];
    for k in 1..m {
        let a = std::f64::consts::PI * k as f64 / m as f64;
        prof.push(Vector2::new(a.sin(), 0.9 * a.cos()));
    }
    prof.push(Vector2::new(0.0, -1.0));
    let sec = (0..n)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * (k as f64 + 0.3) / n as f64;
            Vector2::new(t.cos(), 0.75 * t.sin())
        })
        .collect();
    SphericalProduct::capped(prof, sec).expect("a valid spherical product")
}

/// The spherical product of a fixture file (`{"profile": [[x, z], ..], "section": [[x, y], ..]}`).
pub fn spherical_product_from_json(text: &str) -> SphericalProduct {
    let v: serde_json::Value = serde_json::from_str(text).expect("JSON");
    let pts = |key: &str| -> Vec<Vector2<f64>> {
        v[key]
            .as_array()
            .expect("an array of points")
            .iter()
            .map(|p| Vector2::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect()
    };
    SphericalProduct::new(pts("profile"), pts("section")).expect("a valid spherical product")
}

/// The fitted can of the regression tests (m = 6, n = 8, 89 critical pairs, a nearly circular
/// section; crates/antipodal/tests/fixtures/regressions).
pub fn fitted_can() -> SphericalProduct {
    spherical_product_from_json(include_str!(
        "../../crates/antipodal/tests/fixtures/regressions/fitted_can_spherical_product.json"
    ))
}

/// A batch of `n` objects like the Python batch benchmark's (`benches/batch_compare.py`): three
/// in four random star-shaped closed curves of 8–23 control points
/// ([`antipodal::geometry::examples::random_star`]), one in four a superquadric with radii in
/// 0.5–3 and exponents in 0.3–1.7, all drawn from `seed`.
pub fn batch_objects(n: usize, seed: u64) -> Vec<antipodal::batch::Object> {
    use antipodal::batch::Object;
    use antipodal::geometry::{examples::random_star, PlanarObject, Superquadric};
    use rand_chacha::rand_core::{Rng as _, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut unit = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    (0..n)
        .map(|k| {
            if k % 4 == 3 {
                let radii = [0.5 + 2.5 * unit(), 0.5 + 2.5 * unit(), 0.5 + 2.5 * unit()];
                let exponents = [0.3 + 1.4 * unit(), 0.3 + 1.4 * unit()];
                Object::Superquadric(Superquadric::new(radii, exponents).expect("a superquadric"))
            } else {
                let points = 8 + (16.0 * unit()) as usize;
                let star = random_star(points, seed.wrapping_add(k as u64));
                Object::Planar(PlanarObject::closed(star).expect("a star-shaped curve"))
            }
        })
        .collect()
}

/// The inputs of the fit benchmarks (`benches/fit.rs` and the `fit_profile` binary): a
/// 2 000-point contour, superquadric and spherical-product clouds.
pub mod fit_inputs {
    use antipodal::geometry::examples;
    use antipodal::{PlanarObject, Superquadric};
    use nalgebra::{Rotation3, Vector2, Vector3};

    /// A deterministic pseudo-random number in [−0.5, 0.5).
    pub fn jitter(k: f64) -> f64 {
        ((k * 12.9898).sin() * 43758.5453).rem_euclid(1.0) - 0.5
    }

    /// The benchmarks' pose.
    pub fn posed(p: Vector3<f64>) -> Vector3<f64> {
        Rotation3::from_euler_angles(0.4, -0.9, 2.1) * p + Vector3::new(3.0, -1.0, 0.5)
    }

    /// `n` points of a superquadric (Barr's parameters jittered), moved 0.5 % of its size along the
    /// normal, posed; the last `outliers` of them replaced by uniform points in its box.
    pub fn superquadric_cloud(n: usize, outliers: usize) -> Vec<Vector3<f64>> {
        let sq = Superquadric::new([2.0, 1.2, 0.8], [0.5, 1.4]).unwrap();
        (0..n)
            .map(|k| {
                let kf = k as f64;
                if k >= n - outliers {
                    return posed(
                        Vector3::new(jitter(kf), jitter(kf + 0.3), jitter(kf + 0.7)) * 5.0,
                    );
                }
                let eta = std::f64::consts::PI * jitter(kf + 0.1);
                let omega = 2.0 * std::f64::consts::PI * jitter(kf + 0.2);
                let x = sq.eval(eta, omega);
                posed(x + sq.normal_at_point(&x) * (0.02 * jitter(kf + 0.5)))
            })
            .collect()
    }

    /// `n` points of the pear spherical product, moved up to 1 % along the normal, posed.
    pub fn product_cloud(n: usize) -> Vec<Vector3<f64>> {
        let s = examples::pear().unwrap();
        (0..n)
            .map(|k| {
                let kf = k as f64;
                let u = s.m() as f64 * (jitter(kf + 0.1) + 0.5);
                let v = s.n() as f64 * (jitter(kf + 0.2) + 0.5);
                let x = s.eval(u, v);
                posed(x + s.normal_at(u, v) * (0.02 * jitter(kf + 0.5)))
            })
            .collect()
    }

    /// `n` samples of a random 12-point star with a pseudo-noise of ±0.001 along the normal.
    pub fn contour(n: usize) -> Vec<Vector2<f64>> {
        let obj = PlanarObject::closed(examples::random_star(12, 3)).unwrap();
        let c = obj.piece(0);
        let (_, hi) = c.domain();
        (0..n)
            .map(|k| {
                let u = hi * k as f64 / n as f64;
                let z = ((k as f64 * 12.9898).sin() * 43758.5453).fract() - 0.5;
                let d = c.d1(u).normalize();
                c.eval(u) + Vector2::new(d.y, -d.x) * (0.002 * z)
            })
            .collect()
    }

    /// The bounding-box diagonal of planar points.
    pub fn diagonal(p: &[Vector2<f64>]) -> f64 {
        let lo = p
            .iter()
            .fold(Vector2::repeat(f64::INFINITY), |a, q| a.inf(q));
        let hi = p
            .iter()
            .fold(Vector2::repeat(f64::NEG_INFINITY), |a, q| a.sup(q));
        (hi - lo).norm()
    }
}
