//! Criterion benchmarks of the fits: a 2 000-point contour (samples of a random star with a
//! little pseudo-noise) fitted to 1 % of its bounding-box diagonal, ordered and shuffled; a
//! superquadric fitted to 2 000 noisy points of a posed superquadric (with and without 10 %
//! outliers); a spherical product fitted to 2 000 points of a posed one.
use std::hint::black_box;
use std::time::Duration;

use antipodal::fit::{
    fit_closed_curve, fit_spherical_product, fit_superquadric, CurveFitOptions, ProductFitOptions,
    SuperquadricFitOptions,
};
use antipodal::geometry::examples;
use antipodal::{PlanarObject, Superquadric};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Rotation3, Vector2, Vector3};

/// A deterministic pseudo-random number in [−0.5, 0.5).
fn jitter(k: f64) -> f64 {
    ((k * 12.9898).sin() * 43758.5453).rem_euclid(1.0) - 0.5
}

fn posed(p: Vector3<f64>) -> Vector3<f64> {
    Rotation3::from_euler_angles(0.4, -0.9, 2.1) * p + Vector3::new(3.0, -1.0, 0.5)
}

/// `n` points of a superquadric (Barr's parameters jittered), moved 0.5 % of its size along the
/// normal, posed; the last `outliers` of them replaced by uniform points in its box.
fn superquadric_cloud(n: usize, outliers: usize) -> Vec<Vector3<f64>> {
    let sq = Superquadric::new([2.0, 1.2, 0.8], [0.5, 1.4]).unwrap();
    (0..n)
        .map(|k| {
            let kf = k as f64;
            if k >= n - outliers {
                return posed(Vector3::new(jitter(kf), jitter(kf + 0.3), jitter(kf + 0.7)) * 5.0);
            }
            let eta = std::f64::consts::PI * jitter(kf + 0.1);
            let omega = 2.0 * std::f64::consts::PI * jitter(kf + 0.2);
            let x = sq.eval(eta, omega);
            posed(x + sq.normal_at_point(&x) * (0.02 * jitter(kf + 0.5)))
        })
        .collect()
}

fn product_cloud(n: usize) -> Vec<Vector3<f64>> {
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

fn contour(n: usize) -> Vec<Vector2<f64>> {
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

fn diagonal(p: &[Vector2<f64>]) -> f64 {
    let lo = p
        .iter()
        .fold(Vector2::repeat(f64::INFINITY), |a, q| a.inf(q));
    let hi = p
        .iter()
        .fold(Vector2::repeat(f64::NEG_INFINITY), |a, q| a.sup(q));
    (hi - lo).norm()
}

fn bench(c: &mut Criterion) {
    let pts = contour(2000);
    let opts = CurveFitOptions {
        tol: Some(0.01 * diagonal(&pts)),
        ..Default::default()
    };
    let fit = fit_closed_curve(&pts, &opts).unwrap();
    eprintln!(
        "2000-point contour: {} segments, hausdorff {:.3e} ({:.3} % of the diagonal)",
        fit.segments[0],
        fit.errors.hausdorff,
        100.0 * fit.errors.hausdorff / fit.errors.diagonal
    );
    let mut g = c.benchmark_group("fit_curve");
    g.bench_function("2000_points_1pct/ordered", |b| {
        b.iter(|| black_box(fit_closed_curve(&pts, &opts).unwrap()))
    });
    let shuffled: Vec<Vector2<f64>> = (0..pts.len()).map(|k| pts[(k * 1543) % 2000]).collect();
    g.bench_function("2000_points_1pct/shuffled", |b| {
        b.iter(|| black_box(fit_closed_curve(&shuffled, &opts).unwrap()))
    });
    g.finish();

    let mut g = c.benchmark_group("fit_surface");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    for (name, outliers) in [
        ("superquadric_2000", 0),
        ("superquadric_2000_outliers", 200),
    ] {
        let cloud = superquadric_cloud(2000, outliers);
        let fit = fit_superquadric(&cloud, &SuperquadricFitOptions::default()).unwrap();
        eprintln!(
            "{name}: chamfer {:.3e} ({:.3} % of the diagonal), exponents {:?}",
            fit.errors.chamfer,
            100.0 * fit.errors.chamfer / fit.errors.diagonal,
            fit.object.exponents()
        );
        g.bench_function(name, |b| {
            b.iter(|| {
                black_box(fit_superquadric(&cloud, &SuperquadricFitOptions::default()).unwrap())
            })
        });
    }
    let cloud = product_cloud(2000);
    let fit = fit_spherical_product(&cloud, &ProductFitOptions::default()).unwrap();
    eprintln!(
        "spherical_product_2000: chamfer {:.3e} ({:.3} % of the diagonal)",
        fit.errors.chamfer,
        100.0 * fit.errors.chamfer / fit.errors.diagonal
    );
    g.bench_function("spherical_product_2000", |b| {
        b.iter(|| black_box(fit_spherical_product(&cloud, &ProductFitOptions::default()).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
