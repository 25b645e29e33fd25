//! Many objects at once: a grasp search, or the whole planning pipeline, over a batch of 2-D
//! and 3-D objects, in parallel across objects (rayon), each object's failure in its own slot.
//!
//! [`map_many`] is the engine: it runs a function on every item on one pool (the batch's
//! `threads`, or rayon's global pool), collects the answers in item order, turns a panic on one
//! item into that item's [`GraspError::Internal`] and stops handing out items once the batch's
//! [`Control`] is cancelled (the items not started report [`GraspError::Cancelled`]). Each
//! object's own search runs nested on the same pool (rayon's work stealing balances one large
//! object against many small ones), so the batch never starts more threads than its pool has.
//! [`find_grasps_many`] searches every object ([`find_one`]); [`plan_grasps_many`] plans every
//! object ([`plan_one`]: the search, then the gripper checks, certificates and ranking of
//! [`plan_object`] / [`plan_object_3d`]).
//!
//! The solvers and the planners are deterministic for any thread count, hence so is every
//! slot: a batch gives each object the result [`find_grasps`] / [`find_grasps_3d`] (or the
//! plan [`plan_object`] / [`plan_object_3d`]) give it alone, except the `threads` a result
//! reports. Memory: the inputs and the answers; at most one object per worker is in flight,
//! and a plan keeps only the [`PlanSummary`](crate::planning::PlanSummary) of its context (the
//! tessellation it was checked against is dropped as soon as the object is planned).

use std::panic::{catch_unwind, AssertUnwindSafe};

use rayon::prelude::*;

use crate::error::{GraspError, Result};
use crate::geometry::{PlanarObject, SphericalProduct, Superquadric};
use crate::planar::{find_grasps, FindOptions, GraspResult};
use crate::planning::{plan_object, plan_object_3d, Gripper, Plan2, Plan3, RankOptions};
use crate::spatial::{find_grasps_3d, FindOptions3, GraspResult3};
use crate::util::control::{Control, Run};
use crate::util::threads::{check_threads, with_threads};

/// The most items one batch call takes (their answers are all held until the call returns).
pub const MAX_OBJECTS: usize = 10_000_000;

/// One object of a batch.
#[derive(Debug, Clone)]
pub enum Object {
    /// A planar object (a closed curve or open pieces).
    Planar(PlanarObject),
    /// A spherical product.
    SphericalProduct(SphericalProduct),
    /// A superquadric.
    Superquadric(Superquadric),
}

/// One object's answer.
#[derive(Debug, Clone, PartialEq)]
pub enum Answer {
    /// Of a planar object.
    Planar(GraspResult),
    /// Of a 3-D object.
    Spatial(GraspResult3),
}

/// Options of [`find_grasps_many`]: the same search for every object of its dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchOptions {
    /// The 2-D search (its `threads` and `control` are ignored: the batch's apply).
    pub planar: FindOptions,
    /// The 3-D search (likewise).
    pub spatial: FindOptions3,
    /// Worker threads of the whole batch; `None`: rayon's global pool.
    pub threads: Option<usize>,
    /// Cancellation of the whole batch and its progress (objects done of objects).
    pub control: Control,
}

impl BatchOptions {
    /// Friction `mu` in both dimensions, defaults elsewhere.
    pub fn new(mu: f64) -> Self {
        Self {
            planar: FindOptions::new(mu),
            spatial: FindOptions3::new(mu),
            threads: None,
            control: Control::default(),
        }
    }

    /// One object's 2-D search: the batch's options on the current pool, under `control`.
    fn planar_for(&self, control: &Control) -> FindOptions {
        FindOptions {
            threads: None,
            control: control.clone(),
            ..self.planar.clone()
        }
    }

    /// One object's 3-D search, likewise.
    fn spatial_for(&self, control: &Control) -> FindOptions3 {
        FindOptions3 {
            threads: None,
            control: control.clone(),
            ..self.spatial.clone()
        }
    }
}

/// One object's plan ([`plan_grasps_many`]).
#[derive(Debug, Clone, PartialEq)]
pub enum PlanAnswer {
    /// Of a planar object.
    Planar(Plan2),
    /// Of a 3-D object.
    Spatial(Plan3),
}

/// Options of [`plan_grasps_many`]: the searches of [`BatchOptions`] (its `threads` and
/// `control` are the batch's), one gripper, and the ranking of each dimension (the margin's
/// torque reference is a point of the object's space, so 2-D and 3-D objects rank with their
/// own options; the keys and filters are usually the same).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanBatchOptions {
    /// The searches, the batch's pool and its control.
    pub search: BatchOptions,
    /// The gripper, the same for every object.
    pub gripper: Gripper,
    /// Ranking of the planar objects' grasps.
    pub planar_rank: RankOptions<2>,
    /// Ranking of the 3-D objects' grasps.
    pub spatial_rank: RankOptions<3>,
}

impl PlanBatchOptions {
    /// Friction `mu`, the gripper, default searches and ranking (by margin, feasible first).
    pub fn new(mu: f64, gripper: Gripper) -> Self {
        Self {
            search: BatchOptions::new(mu),
            gripper,
            planar_rank: RankOptions::default(),
            spatial_rank: RankOptions::default(),
        }
    }
}

/// The message of a caught panic.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// `f(item, control)` on every item, in parallel on the batch's pool, answers in item order (see
/// the module notes). `f` gets a control sharing the batch's cancellation flag (not its
/// counters, which count items). An error of the whole call only for bad batch options.
pub fn map_many<T: Sync, R: Send>(
    items: &[T],
    threads: Option<usize>,
    control: &Control,
    f: impl Fn(&T, &Control) -> Result<R> + Sync,
) -> Result<Vec<Result<R>>> {
    if items.len() > MAX_OBJECTS {
        return Err(GraspError::InvalidOption {
            name: "objects",
            reason: format!(
                "at most {MAX_OBJECTS} objects per batch call, got {}: split the batch",
                items.len()
            ),
        });
    }
    let run = Run::new(control, None, items.len() as u64);
    let child = control.cancel_only();
    let (out, _) = with_threads(threads, || {
        items
            .par_iter()
            .map(|item| {
                if run.should_stop() {
                    return Err(GraspError::Cancelled);
                }
                let r = catch_unwind(AssertUnwindSafe(|| f(item, &child))).unwrap_or_else(|p| {
                    Err(GraspError::Internal(format!(
                        "the search panicked: {}",
                        panic_message(p.as_ref())
                    )))
                });
                run.control().advance(1);
                r
            })
            .collect::<Vec<_>>()
    })?;
    Ok(out)
}

/// [`find_grasps`] or [`find_grasps_3d`] on every object, in parallel (see the module notes):
/// one answer or error per object, in order. An error of the whole call only for bad batch
/// options (`threads`, too many objects).
pub fn find_grasps_many(objects: &[Object], o: &BatchOptions) -> Result<Vec<Result<Answer>>> {
    check_threads(o.threads)?;
    map_many(objects, o.threads, &o.control, |obj, ctl| {
        find_one(obj, o, ctl)
    })
}

/// One object's search with a batch's options, on the current pool, cancelled through
/// `control` (the options' own `threads` and controls are not used).
pub fn find_one(obj: &Object, o: &BatchOptions, control: &Control) -> Result<Answer> {
    match obj {
        Object::Planar(p) => find_grasps(p, &o.planar_for(control)).map(Answer::Planar),
        Object::SphericalProduct(s) => {
            find_grasps_3d(s, &o.spatial_for(control)).map(Answer::Spatial)
        }
        Object::Superquadric(s) => find_grasps_3d(s, &o.spatial_for(control)).map(Answer::Spatial),
    }
}

/// [`plan_object`] or [`plan_object_3d`] on every object, in parallel (see the module notes):
/// one plan or error per object, in order. Each object's search has the batch's time limit (a
/// search cut short is planned as it is, and says so); cancelling the batch's control stops
/// the searches in flight (their slots are [`GraspError::Cancelled`]) and starts no other. An
/// error of the whole call only for bad batch options (`threads`, too many objects, the
/// gripper).
pub fn plan_grasps_many(
    objects: &[Object],
    o: &PlanBatchOptions,
) -> Result<Vec<Result<PlanAnswer>>> {
    check_threads(o.search.threads)?;
    o.gripper.validate()?;
    map_many(objects, o.search.threads, &o.search.control, |obj, ctl| {
        plan_one(obj, o, ctl)
    })
}

/// One object's plan with a batch's options, on the current pool, cancelled through
/// `control` (the options' own `threads` and controls are not used).
pub fn plan_one(obj: &Object, o: &PlanBatchOptions, control: &Control) -> Result<PlanAnswer> {
    let (g, s) = (&o.gripper, &o.search);
    match obj {
        Object::Planar(p) => {
            plan_object(p, &s.planar_for(control), g, &o.planar_rank).map(PlanAnswer::Planar)
        }
        Object::SphericalProduct(x) => {
            plan_object_3d(x, &s.spatial_for(control), g, &o.spatial_rank).map(PlanAnswer::Spatial)
        }
        Object::Superquadric(x) => {
            plan_object_3d(x, &s.spatial_for(control), g, &o.spatial_rank).map(PlanAnswer::Spatial)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::examples::paper_example1;

    #[test]
    fn slots_keep_their_order_and_their_own_failures() {
        let items = [1, 2, 3, 4, 5, 6];
        let out = map_many(&items, Some(2), &Control::default(), |&x, _| {
            if x == 3 {
                panic!("three");
            }
            if x == 5 {
                return Err(GraspError::InvalidObject("five".into()));
            }
            Ok(10 * x)
        })
        .unwrap();
        assert_eq!(out[0], Ok(10));
        assert!(matches!(&out[2], Err(GraspError::Internal(m)) if m.contains("three")));
        assert!(matches!(&out[4], Err(GraspError::InvalidObject(_))));
        assert_eq!(out[5], Ok(60));
    }

    #[test]
    fn a_cancelled_batch_starts_nothing() {
        let c = Control::new();
        c.cancel();
        let out = map_many(&[1, 2], None, &c, |&x, _| Ok(x)).unwrap();
        assert!(out.iter().all(|r| r == &Err(GraspError::Cancelled)));
    }

    #[test]
    fn a_batch_gives_each_object_its_own_result() {
        let obj = PlanarObject::closed(paper_example1()).unwrap();
        let alone = find_grasps(&obj, &FindOptions::new(0.3)).unwrap();
        let objects = vec![Object::Planar(obj.clone()); 3];
        let c = Control::new();
        let o = BatchOptions {
            threads: Some(2),
            control: c.clone(),
            ..BatchOptions::new(0.3)
        };
        for r in find_grasps_many(&objects, &o).unwrap() {
            let Ok(Answer::Planar(r)) = r else {
                panic!("{r:?}")
            };
            assert_eq!(r.critical_points, alone.critical_points);
            assert_eq!(r.certified, alone.certified);
        }
        assert_eq!(c.progress(), (3, 3));
    }
}
