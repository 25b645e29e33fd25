//! Criterion benchmarks of the batch API: `find_grasps_many` (rayon across objects, each
//! object's search nested on the same pool) against its same-run baseline, a loop over
//! `find_grasps` (each object on all threads in turn), on 64 mixed objects (random stars and
//! superquadrics, [`antipodal_benches::batch_objects`]); the growth of both with the batch
//! size (16, 64, 256 objects), in objects per second; and `plan_grasps_many` against a loop over
//! `plan_object` / `plan_object_3d` on 64 objects. Both loops go through the batch's own
//! per-object functions (`find_one`, `plan_one`) on the global pool: the same searches, one
//! object at a time.
use std::hint::black_box;

use antipodal::batch::{
    find_grasps_many, find_one, plan_grasps_many, plan_one, BatchOptions, Object, PlanBatchOptions,
};
use antipodal::planning::Gripper;
use antipodal::Control;
use antipodal_benches::batch_objects;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

const MU: f64 = 0.3;

/// The baselines: `f` on every object in turn, one object at a time on the global pool (so
/// each object's own search runs on all threads); the number of objects solved.
fn one_by_one<R>(
    objects: &[Object],
    f: impl Fn(&Object, &Control) -> antipodal::Result<R>,
) -> usize {
    let ctl = Control::default();
    objects.iter().filter_map(|obj| f(obj, &ctl).ok()).count()
}

fn bench(c: &mut Criterion) {
    let find = BatchOptions::new(MU);
    let mut g = c.benchmark_group("batch");
    g.sample_size(10);
    for n in [16usize, 64, 256] {
        let objects = batch_objects(n, 11);
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::new("find_loop", n), &objects, |b, objs| {
            b.iter(|| black_box(one_by_one(objs, |x, c| find_one(x, &find, c))))
        });
        g.bench_with_input(
            BenchmarkId::new("find_grasps_many", n),
            &objects,
            |b, objs| b.iter(|| black_box(find_grasps_many(objs, &find).unwrap())),
        );
    }
    let objects = batch_objects(64, 11);
    let o = PlanBatchOptions::new(MU, Gripper::round(0.0, 10.0, 0.02, 0.2));
    g.throughput(Throughput::Elements(64));
    g.bench_function("plan_loop/64", |b| {
        b.iter(|| black_box(one_by_one(&objects, |x, c| plan_one(x, &o, c))))
    });
    g.bench_function("plan_grasps_many/64", |b| {
        b.iter(|| black_box(plan_grasps_many(&objects, &o).unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
