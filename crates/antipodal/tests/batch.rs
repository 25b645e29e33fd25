//! Batches of 2-D and 3-D objects: `plan_grasps_many` and `find_grasps_many` keep the objects'
//! order, put each object's failure in its own slot, give every object what it gets alone
//! (`plan_object` / `plan_object_3d`, `find_grasps` / `find_grasps_3d`) and the same answers
//! on 1, 2 and 4 threads; cancellation and time limits reach every object's search.
mod common;

use std::time::Duration;

use antipodal::batch::{
    find_grasps_many, plan_grasps_many, Answer, BatchOptions, Object, PlanAnswer, PlanBatchOptions,
};
use antipodal::geometry::examples::waist_object;
use antipodal::planar::FindOptions;
use antipodal::planning::{plan_object, plan_object_3d, Gripper, RankOptions};
use antipodal::spatial::FindOptions3;
use antipodal::{Control, GraspError, PlanarObject, Stop, Superquadric};
use common::{example1, star};

const MU: f64 = 0.3;

/// Example 1, two random stars (one shrunk a million times: its size is outside the range
/// the fixed torque scale allows), an ellipsoid, a superquadric and the waisted product.
fn objects() -> Vec<Object> {
    let tiny: Vec<_> = star(10, 4).iter().map(|p| p * 1e-7).collect();
    vec![
        Object::Planar(example1()),
        Object::Superquadric(Superquadric::new([1.5, 1.0, 0.7], [1.0, 1.0]).unwrap()),
        Object::Planar(PlanarObject::closed(star(12, 1)).unwrap()),
        Object::Planar(PlanarObject::closed(tiny).unwrap()),
        Object::SphericalProduct(waist_object().unwrap()),
        Object::Superquadric(Superquadric::new([1.2, 0.9, 0.6], [0.7, 1.3]).unwrap()),
    ]
}

/// The slot of `objects()` that fails: a torque scale of 1 is a million times its size.
const TINY: usize = 3;

/// A round-tipped gripper; its tolerated penetration of 0.01 keeps the tessellations coarse.
fn gripper() -> Gripper {
    Gripper {
        tolerance: Some(0.01),
        ..Gripper::round(0.0, 4.0, 0.05, 0.2)
    }
}

/// Asserts that `a` and `b` have the same debug form (every number to the last digit; unlike
/// `==`, a NaN stability equals a NaN), showing where they first differ otherwise.
fn assert_same<T: std::fmt::Debug>(a: &T, b: &T, what: &str) {
    let (x, y) = (format!("{a:?}"), format!("{b:?}"));
    if x != y {
        let at = x.bytes().zip(y.bytes()).take_while(|(p, q)| p == q).count();
        let lo = at.saturating_sub(300);
        panic!(
            "{what} differ at byte {at}:\n  {}\nvs\n  {}",
            &x[lo..(at + 200).min(x.len())],
            &y[lo..(at + 200).min(y.len())]
        );
    }
}

fn options(threads: Option<usize>) -> PlanBatchOptions {
    let mut o = PlanBatchOptions::new(MU, gripper());
    o.search.threads = threads;
    o.planar_rank = RankOptions::by("margin,-width").unwrap();
    o.planar_rank.torque_scale = Some(1.0);
    o.spatial_rank.torque_scale = Some(1.0);
    o
}

/// A plan with the thread count its result reports set to 0 (the one field allowed to differ).
fn without_threads(mut a: PlanAnswer) -> PlanAnswer {
    match &mut a {
        PlanAnswer::Planar(p) => p.result.threads = 0,
        PlanAnswer::Spatial(p) => p.result.threads = 0,
    }
    a
}

/// What planning `obj` alone gives, with the batch's options.
fn alone(obj: &Object, o: &PlanBatchOptions) -> antipodal::Result<PlanAnswer> {
    let (planar, spatial) = (FindOptions::new(MU), FindOptions3::new(MU));
    match obj {
        Object::Planar(p) => {
            plan_object(p, &planar, &o.gripper, &o.planar_rank).map(PlanAnswer::Planar)
        }
        Object::SphericalProduct(s) => {
            plan_object_3d(s, &spatial, &o.gripper, &o.spatial_rank).map(PlanAnswer::Spatial)
        }
        Object::Superquadric(s) => {
            plan_object_3d(s, &spatial, &o.gripper, &o.spatial_rank).map(PlanAnswer::Spatial)
        }
    }
}

#[test]
fn a_planned_batch_equals_planning_one_by_one_in_order_with_failures_in_their_slots() {
    let objs = objects();
    let o = options(Some(2));
    let many = plan_grasps_many(&objs, &o).unwrap();
    assert_eq!(many.len(), objs.len());
    for (k, (obj, slot)) in objs.iter().zip(many).enumerate() {
        let single = alone(obj, &o);
        if k == TINY {
            assert!(
                matches!(
                    &slot,
                    Err(GraspError::InvalidOption {
                        name: "torque_scale",
                        ..
                    })
                ),
                "{slot:?}"
            );
            assert_same(&slot, &single, "the failed slot");
            continue;
        }
        let (slot, single) = (
            without_threads(slot.unwrap()),
            without_threads(single.unwrap()),
        );
        // the dimension of the answer is the object's
        assert_eq!(
            matches!(slot, PlanAnswer::Planar(_)),
            matches!(obj, Object::Planar(_)),
            "slot {k}"
        );
        let grasps = match &slot {
            PlanAnswer::Planar(p) => p.grasps.len(),
            PlanAnswer::Spatial(p) => p.grasps.len(),
        };
        assert!(grasps > 0, "slot {k} planned nothing");
        assert_same(&slot, &single, &format!("slot {k}"));
    }
}

#[test]
fn a_planned_batch_is_the_same_on_1_2_and_4_threads() {
    let objs = objects();
    let runs: Vec<Vec<_>> = [1, 2, 4]
        .iter()
        .map(|&t| {
            plan_grasps_many(&objs, &options(Some(t)))
                .unwrap()
                .into_iter()
                .map(|r| r.map(without_threads))
                .collect()
        })
        .collect();
    assert_same(&runs[0], &runs[1], "1 and 2 threads");
    assert_same(&runs[0], &runs[2], "1 and 4 threads");
    // the rayon global pool too
    let global: Vec<_> = plan_grasps_many(&objs, &options(None))
        .unwrap()
        .into_iter()
        .map(|r| r.map(without_threads))
        .collect();
    assert_same(&runs[0], &global, "1 thread and the global pool");
}

#[test]
fn a_planned_batch_reports_progress_by_object_and_checks_its_options_first() {
    let objs = objects();
    let c = Control::new();
    let mut o = options(Some(2));
    o.search.control = c.clone();
    plan_grasps_many(&objs, &o).unwrap();
    assert_eq!(c.progress(), (objs.len() as u64, objs.len() as u64));

    let mut bad = options(Some(2));
    bad.gripper.max_opening = -1.0;
    assert!(matches!(
        plan_grasps_many(&objs, &bad),
        Err(GraspError::InvalidGripper(_))
    ));
    assert!(matches!(
        plan_grasps_many(&objs, &options(Some(0))),
        Err(GraspError::InvalidOption {
            name: "threads",
            ..
        })
    ));
    // an option every object refuses fails in every slot, not the call
    let mut bad = options(Some(2));
    bad.search.planar.mu = -1.0;
    bad.search.spatial.mu = -1.0;
    let out = plan_grasps_many(&objs, &bad).unwrap();
    assert!(out.iter().all(|r| r.is_err()), "{out:?}");
    assert!(plan_grasps_many(&[], &options(None)).unwrap().is_empty());
}

#[test]
fn a_cancelled_planned_batch_plans_nothing() {
    let c = Control::new();
    c.cancel();
    let mut o = options(Some(2));
    o.search.control = c;
    let out = plan_grasps_many(&objects(), &o).unwrap();
    assert!(
        out.iter().all(|r| r == &Err(GraspError::Cancelled)),
        "{out:?}"
    );
}

#[test]
fn a_time_limit_reaches_every_planned_search_and_the_plan_says_so() {
    // a certified search of the waisted product takes far longer than a microsecond
    let objs = vec![
        Object::SphericalProduct(waist_object().unwrap()),
        Object::Planar(PlanarObject::closed(star(64, 3)).unwrap()),
    ];
    let mut o = options(Some(2));
    o.search.spatial.method = antipodal::Method::Certified;
    o.search.spatial.time_limit = Some(Duration::from_micros(1));
    o.search.planar.time_limit = Some(Duration::from_micros(1));
    let out = plan_grasps_many(&objs, &o).unwrap();
    for slot in out {
        let (certified, stopped) = match slot.unwrap() {
            PlanAnswer::Planar(p) => (p.result.certified, p.result.proof.stopped),
            PlanAnswer::Spatial(p) => (p.result.certified, p.result.proof.stopped),
        };
        assert!(!certified);
        assert_eq!(stopped, Some(Stop::TimeLimit));
    }
}

#[test]
fn a_searched_batch_equals_searching_one_by_one_on_any_thread_count() {
    let objs = objects();
    let runs: Vec<Vec<_>> = [1, 2, 4]
        .iter()
        .map(|&t| {
            let o = BatchOptions {
                threads: Some(t),
                ..BatchOptions::new(MU)
            };
            find_grasps_many(&objs, &o)
                .unwrap()
                .into_iter()
                .map(|r| match r.unwrap() {
                    Answer::Planar(mut p) => {
                        p.threads = 0;
                        Answer::Planar(p)
                    }
                    Answer::Spatial(mut p) => {
                        p.threads = 0;
                        Answer::Spatial(p)
                    }
                })
                .collect()
        })
        .collect();
    assert_eq!(runs[0], runs[1]);
    assert_eq!(runs[0], runs[2]);
    // and each slot is the object's own search
    for (obj, slot) in objs.iter().zip(&runs[0]) {
        match (obj, slot) {
            (Object::Planar(p), Answer::Planar(r)) => {
                let mut single = antipodal::find_grasps(p, &FindOptions::new(MU)).unwrap();
                single.threads = 0;
                assert_eq!(&single, r);
            }
            (Object::Superquadric(s), Answer::Spatial(r)) => {
                let mut single = antipodal::find_grasps_3d(s, &FindOptions3::new(MU)).unwrap();
                single.threads = 0;
                assert_eq!(&single, r);
            }
            (Object::SphericalProduct(s), Answer::Spatial(r)) => {
                let mut single = antipodal::find_grasps_3d(s, &FindOptions3::new(MU)).unwrap();
                single.threads = 0;
                assert_eq!(&single, r);
            }
            _ => panic!("an answer of the wrong dimension"),
        }
    }
}
