//! Many objects at once: a grasp search over a batch of 2-D and 3-D objects, in parallel across
//! objects (rayon), each object's failure in its own slot.
//!
//! [`map_many`] is the engine: it runs a function on every item on one pool (the batch's
//! `threads`, or rayon's global pool), collects the answers in item order, turns a panic on one
//! item into that item's [`GraspError::Internal`] and stops handing out items once the batch's
//! [`Control`] is cancelled (the items not started report [`GraspError::Cancelled`]). Each
//! object's own search runs nested on the same pool (rayon's work stealing balances one large
//! object against many small ones), so the batch never starts more threads than its pool has.
//! The solvers are deterministic for any thread count, hence so is every slot: a batch gives
//! each object the result [`find_grasps`] / [`find_grasps_3d`] give it alone (except the
//! `threads` it reports). Memory: the inputs and the answers; at most one search per worker is
//! in flight.

use std::panic::{catch_unwind, AssertUnwindSafe};

use rayon::prelude::*;

use crate::error::{GraspError, Result};
use crate::geometry::{PlanarObject, SphericalProduct, Superquadric};
use crate::planar::{find_grasps, FindOptions, GraspResult};
use crate::spatial::{find_grasps_3d, FindOptions3, GraspResult3};
use crate::util::control::{Control, Run};
use crate::util::threads::with_threads;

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
/// one answer or error per object, in order.
pub fn find_grasps_many(objects: &[Object], o: &BatchOptions) -> Result<Vec<Result<Answer>>> {
    crate::util::threads::check_threads(o.threads)?;
    map_many(objects, o.threads, &o.control, |obj, ctl| {
        find_one(obj, o, ctl)
    })
}

/// One object's search with a batch's options, on the current pool, cancelled through
/// `control` (the options' own `threads` and controls are not used).
pub fn find_one(obj: &Object, o: &BatchOptions, control: &Control) -> Result<Answer> {
    let planar = || FindOptions {
        threads: None,
        control: control.clone(),
        ..o.planar.clone()
    };
    let spatial = || FindOptions3 {
        threads: None,
        control: control.clone(),
        ..o.spatial.clone()
    };
    match obj {
        Object::Planar(p) => find_grasps(p, &planar()).map(Answer::Planar),
        Object::SphericalProduct(s) => find_grasps_3d(s, &spatial()).map(Answer::Spatial),
        Object::Superquadric(s) => find_grasps_3d(s, &spatial()).map(Answer::Spatial),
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
