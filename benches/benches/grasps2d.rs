//! Criterion benchmarks of the 2-D certified enumeration: the paper's Example 1 and
//! random star-shaped curves of 8–64 segments, on 1 thread and on all threads; the multistart
//! and TRUST alternatives on Example 1 as baselines measured in the same run.
use std::hint::black_box;

use antipodal::geometry::examples;
use antipodal::geometry::PlanarObject;
use antipodal::planar::{find_grasps, FindOptions};
use antipodal::planar::{multistart, MultistartOptions};
use antipodal::planar::{trust, TrustOptions};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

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

criterion_group!(benches, bench);
criterion_main!(benches);
