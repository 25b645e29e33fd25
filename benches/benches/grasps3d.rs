//! Criterion benchmarks of the 3-D solvers: a non-convex spherical product of the
//! paper's Example-2 size (m = 4, n = 8) and the ellipsoid (3, 2, 1) by multistart, and the
//! spherical product by the certified subdivision, on 1 and 2 threads; the 1-thread time of each
//! case is the baseline its 2-thread time is compared with, and the multistart the baseline of
//! the certified mode. `grasps3d_fitted`: a spherical product fitted to a real can (m = 6,
//! n = 8, 89 critical pairs, a nearly circular section), certified against the multistart in the
//! same run, on 2 threads.
//! `certified3d_scaling`: the certified mode against the multistart on the smooth irregular
//! spherical products `wavy_product(m, n)` of `antipodal_benches` for (m, n) = (7, 12), (11, 20)
//! and (19, 30), on 1 and 2 threads. `certified3d_pruning`: the certified mode's pruning stage
//! on `wavy_product` (19, 30) and (39, 60) and `smooth_product` (40, 64), 1 thread: the patch
//! enclosures, and the pair search by the dual-tree traversal against testing every patch pair
//! (its baseline, the same pairs kept).
//! Superquadrics (the ellipsoid and a fitted one with exponents
//! (0.98, 0.36)): the certified mode (symmetry reduction) against the multistart, on 2 threads.
use std::hint::black_box;

use antipodal::geometry::SphericalProduct;
use antipodal::geometry::Superquadric;
use antipodal::spatial::{
    find_grasps_3d, patch_enclosures, pruned_patch_pairs, FindOptions3, Method,
};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

fn waist() -> SphericalProduct {
    antipodal::geometry::examples::waist_object().unwrap()
}

use antipodal_benches::{fitted_can, smooth_product, wavy_product};

fn bench_fitted(c: &mut Criterion) {
    let sp = fitted_can();
    let mut g = c.benchmark_group("grasps3d_fitted");
    g.sample_size(10);
    let o = FindOptions3 {
        threads: Some(2),
        method: Method::Multistart,
        ..FindOptions3::new(0.3)
    };
    let oc = FindOptions3 {
        method: Method::Certified,
        ..o.clone()
    };
    // the certified timing counts only when the result is proved complete
    assert!(find_grasps_3d(&sp, &oc).unwrap().certified);
    g.bench_with_input(BenchmarkId::new("can_m6_n8_multistart", 2), &o, |b, o| {
        b.iter(|| black_box(find_grasps_3d(&sp, o).unwrap()))
    });
    g.bench_with_input(BenchmarkId::new("can_m6_n8_certified", 2), &oc, |b, o| {
        b.iter(|| black_box(find_grasps_3d(&sp, o).unwrap()))
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    let sp = waist();
    let ell = Superquadric::new([3.0, 2.0, 1.0], [1.0, 1.0]).unwrap();
    let mut g = c.benchmark_group("grasps3d");
    g.sample_size(10);
    for threads in [1usize, 2] {
        let o = FindOptions3 {
            threads: Some(threads),
            method: Method::Multistart,
            ..FindOptions3::new(0.3)
        };
        // the result must satisfy the Morse identity for the timing to count
        assert!(find_grasps_3d(&sp, &o).unwrap().morse_consistent);
        assert!(find_grasps_3d(&ell, &o).unwrap().morse_consistent);
        g.bench_with_input(BenchmarkId::new("waist_m4_n8", threads), &o, |b, o| {
            b.iter(|| black_box(find_grasps_3d(&sp, o).unwrap()))
        });
        g.bench_with_input(BenchmarkId::new("ellipsoid_3_2_1", threads), &o, |b, o| {
            b.iter(|| black_box(find_grasps_3d(&ell, o).unwrap()))
        });
        let oc = FindOptions3 {
            method: Method::Certified,
            ..o.clone()
        };
        // the certified timing counts only when the result is proved complete
        assert!(find_grasps_3d(&sp, &oc).unwrap().certified);
        g.bench_with_input(
            BenchmarkId::new("waist_m4_n8_certified", threads),
            &oc,
            |b, o| b.iter(|| black_box(find_grasps_3d(&sp, o).unwrap())),
        );
    }
    g.finish();
}

fn bench_superquadric(c: &mut Criterion) {
    let fitted = Superquadric::new(
        [0.7995154387005298, 0.6084327947074692, 0.49897802071484854],
        [0.9797472585287955, 0.3587451647185188],
    )
    .unwrap();
    let ell = Superquadric::new([3.0, 2.0, 1.0], [1.0, 1.0]).unwrap();
    let mut g = c.benchmark_group("superquadric3d");
    g.sample_size(10);
    for (name, q) in [("ellipsoid_3_2_1", &ell), ("fitted_098_036", &fitted)] {
        for method in [Method::Multistart, Method::Certified] {
            let o = FindOptions3 {
                threads: Some(2),
                method,
                ..FindOptions3::new(0.3)
            };
            // both must be complete (the certified one proved) for the timing to count
            let r = find_grasps_3d(q, &o).unwrap();
            assert!(if method == Method::Certified {
                r.certified
            } else {
                r.morse_consistent
            });
            g.bench_with_input(BenchmarkId::new(name, method.as_str()), &o, |b, o| {
                b.iter(|| black_box(find_grasps_3d(q, o).unwrap()))
            });
        }
    }
    g.finish();
}

fn bench_scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("certified3d_scaling");
    g.sample_size(10);
    for (m, n) in [(7, 12), (11, 20), (19, 30)] {
        let sp = wavy_product(m, n);
        for threads in [1usize, 2] {
            let o = FindOptions3 {
                threads: Some(threads),
                method: Method::Multistart,
                ..FindOptions3::new(0.3)
            };
            let oc = FindOptions3 {
                method: Method::Certified,
                ..o.clone()
            };
            // the certified timing counts only when the result is proved complete
            assert!(find_grasps_3d(&sp, &oc).unwrap().certified);
            let name = format!("wavy_m{m}_n{n}");
            g.bench_with_input(
                BenchmarkId::new(format!("{name}_multistart"), threads),
                &o,
                |b, o| b.iter(|| black_box(find_grasps_3d(&sp, o).unwrap())),
            );
            g.bench_with_input(
                BenchmarkId::new(format!("{name}_certified"), threads),
                &oc,
                |b, o| b.iter(|| black_box(find_grasps_3d(&sp, o).unwrap())),
            );
        }
    }
    g.finish();
}

/// The pruning stage of the certified mode alone (patch enclosures and the patch pairs left):
/// the dual-tree traversal against testing every pair, which keeps the same pairs.
fn bench_pruning(c: &mut Criterion) {
    let mut g = c.benchmark_group("certified3d_pruning");
    g.sample_size(10);
    let wavy = [(19, 30), (39, 60)].map(|(m, n)| (format!("wavy_m{m}_n{n}"), wavy_product(m, n)));
    let smooth = [(40, 64)].map(|(m, n)| (format!("smooth_m{m}_n{n}"), smooth_product(m, n)));
    for (name, sp) in wavy.into_iter().chain(smooth) {
        let enc = patch_enclosures(&sp, Some(1)).unwrap();
        // both keep the same pairs (the unit tests compare the pairs themselves)
        let (tree, all) = (
            pruned_patch_pairs(&sp, &enc, true, Some(1)).unwrap(),
            pruned_patch_pairs(&sp, &enc, false, Some(1)).unwrap(),
        );
        assert_eq!((tree.0, tree.1), (all.0, all.1));
        g.bench_function(BenchmarkId::new(format!("{name}_enclosures"), 1), |b| {
            b.iter(|| black_box(patch_enclosures(&sp, Some(1)).unwrap()))
        });
        for (search, tree) in [("dual_tree", true), ("all_pairs", false)] {
            g.bench_with_input(
                BenchmarkId::new(format!("{name}_{search}"), 1),
                &tree,
                |b, &tree| {
                    b.iter(|| black_box(pruned_patch_pairs(&sp, &enc, tree, Some(1)).unwrap()))
                },
            );
        }
    }
    g.finish();
}

criterion_group!(
    benches,
    bench,
    bench_fitted,
    bench_scaling,
    bench_superquadric,
    bench_pruning
);
criterion_main!(benches);
