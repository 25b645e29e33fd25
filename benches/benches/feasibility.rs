//! Criterion benchmarks of the feasibility layer: clarabel certificates per second
//! (2-D point contacts, 3-D soft fingers) against the core's chord-in-cones test, interference
//! checks against a brute-force point-to-edge loop, and the full pipeline (find, check, certify,
//! rank) on the paper's Example 1 against the search alone — every baseline in the same run.
//! The 3-D half: interference checks on the tessellated m = 4, n = 8 waist surface against the
//! signed distance of the tip centres alone, its tessellation, and the 3-D pipeline (find,
//! check, certify, rank) against the 3-D multistart alone.
use std::hint::black_box;

use antipodal::geometry::examples::paper_example1;
use antipodal::geometry::PlanarObject;
use antipodal::geometry::SphericalProduct;
use antipodal::geometry::Superquadric;
use antipodal::geometry::Tessellate;
use antipodal::grasp::force_closure;
use antipodal::planar::{find_grasps, FindOptions};
use antipodal::planning::Gripper;
use antipodal::planning::{
    certify_2d, certify_soft_3d, margin_2d, margin_soft_3d, Contact2, Contact3,
};
use antipodal::planning::{check_grasp_2d, check_grasp_3d, Obstacle2};
use antipodal::planning::{contacts_of, plan_grasps_3d, PlanContext3};
use antipodal::planning::{plan_grasps, RankOptions};
use antipodal::spatial::{find_grasps_3d, FindOptions3};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::{Vector2, Vector3};
use rand_chacha::rand_core::{Rng as _, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn example1() -> PlanarObject {
    PlanarObject::closed(paper_example1()).unwrap()
}

/// Seeded uniform numbers in `[0, 1)` (ChaCha8, the generator of the crates).
struct Uniform(ChaCha8Rng);
impl Uniform {
    fn seeded(seed: u64) -> Self {
        Self(ChaCha8Rng::seed_from_u64(seed))
    }
    fn next(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

const N: usize = 256;

fn configs_2d(obj: &PlanarObject) -> Vec<[Contact2; 2]> {
    let mut r = Uniform::seeded(7);
    let hi = obj.piece(0).domain().1;
    (0..N)
        .map(|_| {
            let (u1, u2) = (r.next() * hi, r.next() * hi);
            [u1, u2].map(|u| Contact2 {
                point: obj.piece(0).eval(u),
                normal: obj.normal(0, u),
            })
        })
        .collect()
}

fn configs_3d() -> Vec<[Contact3; 2]> {
    let mut r = Uniform::seeded(11);
    let mut v = || Vector3::new(r.next() - 0.5, r.next() - 0.5, r.next() - 0.5);
    (0..N)
        .map(|_| {
            let (x1, x2) = (v(), v() + Vector3::new(0.0, 0.0, 1.0));
            let d = (x1 - x2).normalize();
            let n1 = (d + v() * 0.8).normalize();
            let n2 = (-d + v() * 0.8).normalize();
            [
                Contact3 {
                    point: x1,
                    normal: n1,
                },
                Contact3 {
                    point: x2,
                    normal: n2,
                },
            ]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let obj = example1();
    let l = obj.scale();
    let mu = 0.3;
    let c2 = configs_2d(&obj);
    let c3 = configs_3d();

    let mut g = c.benchmark_group("certificates");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("chord_test_2d_baseline", |b| {
        b.iter(|| {
            c2.iter()
                .filter(|c| {
                    force_closure(&c[0].point, &c[1].point, &c[0].normal, &c[1].normal, mu)
                        .is_some()
                })
                .count()
        })
    });
    g.bench_function("socp_2d", |b| {
        b.iter(|| {
            c2.iter()
                .filter(|c| certify_2d(black_box(c), mu, l).unwrap().force_closure)
                .count()
        })
    });
    g.bench_function("margin_2d_exact", |b| {
        b.iter(|| {
            c2.iter()
                .map(|c| margin_2d(black_box(c), mu, l, &Vector2::zeros()).unwrap())
                .sum::<f64>()
        })
    });
    g.bench_function("chord_test_3d_baseline", |b| {
        b.iter(|| {
            c3.iter()
                .filter(|c| {
                    force_closure(&c[0].point, &c[1].point, &c[0].normal, &c[1].normal, mu)
                        .is_some()
                })
                .count()
        })
    });
    g.bench_function("socp_soft_3d", |b| {
        b.iter(|| {
            c3.iter()
                .filter(|c| {
                    certify_soft_3d(black_box(c), mu, 0.05, 1.0)
                        .unwrap()
                        .force_closure
                })
                .count()
        })
    });
    g.finish();

    // interference at every critical point of Example 1
    let res = find_grasps(&obj, &FindOptions::new(mu)).unwrap();
    let grasps: Vec<[Contact2; 2]> = res
        .critical_points
        .iter()
        .map(|c| {
            [0, 1].map(|k| Contact2 {
                point: c.points[k],
                normal: c.normals[k],
            })
        })
        .collect();
    let gripper = Gripper::round(0.0, 10.0, 0.02, 0.3);
    let tol = gripper.tolerance_for(l);
    let poly = obj.tessellate(0.25 * tol).unwrap();
    let obs = Obstacle2::new(&poly).unwrap();
    let mut g = c.benchmark_group("interference");
    g.throughput(Throughput::Elements(grasps.len() as u64));
    g.bench_function("parry_check_2d", |b| {
        b.iter(|| {
            grasps
                .iter()
                .filter(|c| {
                    check_grasp_2d(&obs, black_box(c), &gripper, tol)
                        .unwrap()
                        .collision_free
                })
                .count()
        })
    });
    // baseline: the distance of both tip centres to every polygon edge, by a plain loop
    let v = &poly.vertices;
    g.bench_function("brute_force_tip_distance_baseline", |b| {
        b.iter(|| {
            grasps
                .iter()
                .map(|c| {
                    c.iter()
                        .map(|k| {
                            let q = k.point + k.normal * 0.02;
                            (0..v.len())
                                .map(|i| {
                                    let (a, e) = (v[i], v[(i + 1) % v.len()]);
                                    let ab = e - a;
                                    let t = ((q - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
                                    (q - a - ab * t).norm()
                                })
                                .fold(f64::INFINITY, f64::min)
                        })
                        .fold(f64::INFINITY, f64::min)
                })
                .sum::<f64>()
        })
    });
    g.bench_function("tessellate_example1", |b| {
        b.iter(|| {
            obj.tessellate(black_box(0.25 * tol))
                .unwrap()
                .vertices
                .len()
        })
    });
    g.finish();

    let mut g = c.benchmark_group("pipeline_example1");
    let one = FindOptions {
        threads: Some(1),
        ..FindOptions::new(mu)
    };
    g.bench_function("find_grasps_baseline_1_thread", |b| {
        b.iter(|| {
            find_grasps(black_box(&obj), &one)
                .unwrap()
                .critical_points
                .len()
        })
    });
    g.bench_function("plan_grasps_1_thread", |b| {
        b.iter(|| {
            plan_grasps(black_box(&obj), &one, &gripper, &RankOptions::default())
                .unwrap()
                .len()
        })
    });
    g.finish();
}

fn waist() -> SphericalProduct {
    antipodal::geometry::examples::waist_object().unwrap()
}

fn bench3d(c: &mut Criterion) {
    let s = waist();
    let one = FindOptions3 {
        threads: Some(1),
        ..FindOptions3::new(0.3)
    };
    let res = find_grasps_3d(&s, &one).unwrap();
    let gripper = Gripper::round(0.0, 1.5, 0.05, 0.2);
    let ctx = PlanContext3::new(&s, &gripper, &RankOptions::default()).unwrap();
    let grasps: Vec<[Contact3; 2]> = res.critical_points.iter().map(contacts_of).collect();
    let mut g = c.benchmark_group("interference_3d_waist");
    g.throughput(Throughput::Elements(grasps.len() as u64));
    g.bench_function("parry_check_3d", |b| {
        b.iter(|| {
            grasps
                .iter()
                .filter(|c| {
                    check_grasp_3d(&ctx.obstacle, black_box(c), &gripper, ctx.tolerance)
                        .unwrap()
                        .collision_free
                })
                .count()
        })
    });
    // baseline: the signed distance of the two tip centres to the mesh only
    g.bench_function("tip_centre_signed_distance_baseline", |b| {
        b.iter(|| {
            grasps
                .iter()
                .map(|c| {
                    c.iter()
                        .map(|k| ctx.obstacle.signed_distance(&(k.point + k.normal * 0.05)))
                        .fold(f64::INFINITY, f64::min)
                })
                .sum::<f64>()
        })
    });
    g.bench_function("margin_soft_3d", |b| {
        b.iter(|| {
            grasps
                .iter()
                .map(|c| margin_soft_3d(black_box(c), 0.3, 0.1, 1.0, &Vector3::zeros()).unwrap())
                .sum::<f64>()
        })
    });
    g.finish();
    let mut g = c.benchmark_group("tessellation_3d");
    g.sample_size(10);
    let tol = 0.25 * ctx.tolerance;
    g.bench_function("tessellate_waist", |b| {
        b.iter(|| s.tessellate(black_box(tol)).unwrap().triangles.len())
    });
    let q = Superquadric::new([3.0, 2.0, 1.0], [0.5, 1.5]).unwrap();
    g.bench_function("tessellate_superquadric_3_2_1", |b| {
        b.iter(|| q.tessellate(black_box(2.5e-3)).unwrap().triangles.len())
    });
    g.finish();
    let mut g = c.benchmark_group("pipeline_waist");
    g.sample_size(10);
    g.bench_function("find_grasps_3d_baseline_1_thread", |b| {
        b.iter(|| {
            find_grasps_3d(black_box(&s), &one)
                .unwrap()
                .critical_points
                .len()
        })
    });
    g.bench_function("plan_grasps_3d_1_thread", |b| {
        b.iter(|| {
            plan_grasps_3d(black_box(&s), &one, &gripper, &RankOptions::default())
                .unwrap()
                .len()
        })
    });
    g.finish();
}

criterion_group!(benches, bench, bench3d);
criterion_main!(benches);
