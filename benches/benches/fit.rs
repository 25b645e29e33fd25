//! Criterion benchmarks of the curve fit: a 2 000-point contour (samples of a random star with
//! a little pseudo-noise) fitted to 1 % of its bounding-box diagonal, ordered and shuffled.
use std::hint::black_box;

use antipodal::fit::{fit_closed_curve, CurveFitOptions};
use antipodal::geometry::examples;
use antipodal::PlanarObject;
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector2;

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
}

criterion_group!(benches, bench);
criterion_main!(benches);
