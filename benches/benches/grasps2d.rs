//! Criterion benchmarks of the 2-D certified enumeration: the paper's Example 1 and
//! random star-shaped curves of 8–64 segments, on 1 thread and on all threads; the multistart
//! and TRUST alternatives on Example 1 as baselines measured in the same run. The growth groups:
//! rippled circles of 128–2 048 segments (critical points growing linearly) and a smooth
//! five-lobed star of 2 048 segments, with the pair pruning and, as the same-run baseline,
//! without it (up to 512 segments: beyond, one unpruned solve takes seconds); rough random
//! stars with 10³–10⁵ critical points, whose throughput is in critical points per second.
use std::hint::black_box;

use antipodal::geometry::examples;
use antipodal::geometry::PlanarObject;
use antipodal::planar::{find_grasps, FindOptions};
use antipodal::planar::{multistart, MultistartOptions};
use antipodal::planar::{trust, TrustOptions};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

fn example1() -> PlanarObject {
    PlanarObject::closed(examples::paper_example1()).unwrap()
}

fn star(n: usize, seed: u64) -> PlanarObject {
    PlanarObject::closed(examples::random_star(n, seed)).unwrap()
}

fn bench(c: &mut Criterion) {
    let all = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let mut g = c.benchmark_group("example1");
    let obj = example1();
    for threads in [1, all] {
        let o = FindOptions {
            threads: Some(threads),
            ..FindOptions::new(0.3)
        };
        g.bench_with_input(BenchmarkId::new("certified", threads), &o, |b, o| {
            b.iter(|| black_box(find_grasps(&obj, o).unwrap()))
        });
    }
    let o1 = FindOptions {
        threads: Some(1),
        ..FindOptions::new(0.3)
    };
    g.bench_function("multistart_36_per_pair/1", |b| {
        b.iter(|| black_box(multistart(&obj, &o1, &MultistartOptions::default()).unwrap()))
    });
    g.bench_function("trust_max/1", |b| {
        b.iter(|| black_box(trust(&obj, &TrustOptions::default()).unwrap()))
    });
    g.finish();

    let mut g = c.benchmark_group("random_star");
    g.sample_size(20);
    for n in [8usize, 16, 32, 64] {
        let obj = star(n, 7);
        for threads in [1, all] {
            let o = FindOptions {
                threads: Some(threads),
                ..FindOptions::new(0.3)
            };
            g.bench_with_input(BenchmarkId::new(format!("{n}seg"), threads), &o, |b, o| {
                b.iter(|| black_box(find_grasps(&obj, o).unwrap()))
            });
        }
    }
    g.finish();
}

fn opts(threads: usize, prune: bool) -> FindOptions {
    FindOptions {
        threads: Some(threads),
        prune_pairs: prune,
        ..FindOptions::new(0.3)
    }
}

fn growth(c: &mut Criterion) {
    let mut g = c.benchmark_group("growth_ripple");
    g.sample_size(10);
    for n in [128usize, 256, 512, 1024, 2048] {
        let obj = PlanarObject::closed(examples::ripple_star(n)).unwrap();
        for threads in [1, 2] {
            let o = opts(threads, true);
            g.bench_with_input(
                BenchmarkId::new("pruned", format!("{n}/{threads}")),
                &o,
                |b, o| b.iter(|| black_box(find_grasps(&obj, o).unwrap())),
            );
        }
        if n <= 512 {
            let o = opts(1, false);
            g.bench_with_input(
                BenchmarkId::new("all_pairs", format!("{n}/1")),
                &o,
                |b, o| b.iter(|| black_box(find_grasps(&obj, o).unwrap())),
            );
        }
        let pts = examples::ripple_star(n);
        g.bench_with_input(BenchmarkId::new("build", n), &pts, |b, p| {
            b.iter(|| black_box(PlanarObject::closed(p.clone()).unwrap()))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("star5_2048");
    g.sample_size(10);
    let obj = PlanarObject::closed(examples::lobed_star(2048, 5, 0.3)).unwrap();
    for threads in [1, 2] {
        let o = opts(threads, true);
        g.bench_with_input(BenchmarkId::new("pruned", threads), &o, |b, o| {
            b.iter(|| black_box(find_grasps(&obj, o).unwrap()))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("growth_rough");
    g.sample_size(10);
    for n in [72usize, 230, 720] {
        let obj = star(n, 7);
        let points = find_grasps(&obj, &opts(1, true))
            .unwrap()
            .critical_points
            .len();
        g.throughput(Throughput::Elements(points as u64));
        g.bench_with_input(BenchmarkId::new("pruned", format!("{n}/1")), &n, |b, _| {
            b.iter(|| black_box(find_grasps(&obj, &opts(1, true)).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench, growth);
criterion_main!(benches);
