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
use antipodal_benches::fit_inputs::{contour, diagonal, product_cloud, superquadric_cloud};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector2;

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
