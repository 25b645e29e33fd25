//! Bindings of the batch: `find_grasps_many` and `plan_grasps_many` over 2-D and 3-D objects
//! (see `_native.pyi`). Both convert the items, run the core's batch engine with the GIL
//! released under the call's control, and build one slot per item.
use antipodal::batch::{self, Answer, BatchOptions, Object, PlanAnswer, PlanBatchOptions};
use antipodal::planar::FindOptions;
use antipodal::{Control, GraspError};
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::control::{controlled, time_limit as time_limit_of};
use crate::convert::result_dict;
use crate::curve::{object_from_pieces, PyBSplineCurve};
use crate::feasibility::{plan_dict, rank_options, GripperSpec};
use crate::surface::{options3, PySphericalProduct, PySuperquadric};
use crate::to_py_err;

/// A batch item as a core object: a curve, a list of open pieces, or a surface.
fn object_of(item: &Bound<'_, PyAny>) -> PyResult<Object> {
    if let Ok(s) = item.cast::<PySphericalProduct>() {
        return Ok(Object::SphericalProduct(s.get().surf.clone()));
    }
    if let Ok(s) = item.cast::<PySuperquadric>() {
        return Ok(Object::Superquadric(s.get().surf.clone()));
    }
    if let Ok(c) = item.extract::<PyRef<'_, PyBSplineCurve>>() {
        return object_from_pieces(&[c]).map(Object::Planar);
    }
    if let Ok(pieces) = item.extract::<Vec<PyRef<'_, PyBSplineCurve>>>() {
        return object_from_pieces(&pieces).map(Object::Planar);
    }
    Err(to_py_err(format!(
        "a batch item must be a BSplineCurve, a list of open ones, a SphericalProduct or a \
         Superquadric, got {}",
        item.get_type().name()?
    )))
}

/// `one(object, control)` on every item, in parallel across items ([`batch::map_many`] on
/// `threads` workers, the GIL released, Ctrl-C and `progress` by object), then one slot per
/// item in order: `slot(answer, seconds)`, or the exception of an item that is not an object or
/// whose `one` failed. Each answer is dropped as soon as its slot is built.
fn run_batch<'py, A: Send>(
    py: Python<'py>,
    objects: &[Bound<'py, PyAny>],
    threads: Option<usize>,
    progress: Option<&Bound<'py, PyAny>>,
    one: impl Fn(&Object, &Control) -> antipodal::Result<A> + Sync,
    slot: impl Fn(A, f64) -> PyResult<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    // items that are not objects fail in their own slot, like any other object
    let mut unusable: Vec<Option<PyErr>> = Vec::with_capacity(objects.len());
    let mut valid: Vec<Object> = Vec::with_capacity(objects.len());
    for item in objects {
        match object_of(item) {
            Ok(o) => {
                valid.push(o);
                unusable.push(None);
            }
            Err(e) => unusable.push(Some(e)),
        }
    }
    let answers = controlled(py, progress, |ctl| {
        batch::map_many(&valid, threads, ctl, |obj, ctl| {
            let t0 = std::time::Instant::now();
            let a = one(obj, ctl)?;
            Ok((a, t0.elapsed().as_secs_f64()))
        })
    })?
    .map_err(to_py_err)?;
    drop(valid);
    let out = PyList::empty(py);
    let mut answers = answers.into_iter();
    for bad in unusable {
        let item = match bad {
            Some(e) => e.into_value(py).into_bound(py).into_any(),
            None => match answers.next().expect("one answer per valid object") {
                Err(e) => to_py_err(e).into_value(py).into_bound(py).into_any(),
                Ok((a, secs)) => slot(a, secs)?,
            },
        };
        out.append(item)?;
    }
    Ok(out)
}

/// Every object's critical points, in parallel across objects (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (objects, mu, kappa = 1.0, gamma = 0.1, method = "auto", seed = 0,
    starts_per_pair = 4, max_boxes = None, min_width = None, max_width = None, time_limit = None,
    threads = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn find_grasps_many<'py>(
    py: Python<'py>,
    objects: Vec<Bound<'py, PyAny>>,
    mu: f64,
    kappa: f64,
    gamma: f64,
    method: &str,
    seed: u64,
    starts_per_pair: usize,
    max_boxes: Option<usize>,
    min_width: Option<f64>,
    max_width: Option<f64>,
    time_limit: Option<f64>,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let opts = BatchOptions {
        planar: FindOptions {
            kappa,
            min_width,
            max_width,
            time_limit: time_limit_of(time_limit)?,
            ..FindOptions::new(mu)
        },
        spatial: options3(
            mu,
            kappa,
            gamma,
            None,
            seed,
            starts_per_pair,
            method,
            max_boxes,
            time_limit,
        )?,
        threads,
        ..BatchOptions::new(mu)
    };
    run_batch(
        py,
        &objects,
        threads,
        progress.as_ref(),
        |obj, ctl| batch::find_one(obj, &opts, ctl),
        |a, secs| match a {
            Answer::Planar(r) => Ok(result_dict(py, &r, secs)?.into_any()),
            Answer::Spatial(r) => Ok(result_dict(py, &r, secs)?.into_any()),
        },
    )
}

/// Every object planned (search, fingers, certificates, ranking), in parallel across objects
/// (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (objects, mu, *, gripper, kappa = 1.0, gamma = 0.1, rank = "margin",
    torque_scale = None, origin = None, feasible_first = true, time_limit = None, threads = None,
    progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn plan_grasps_many<'py>(
    py: Python<'py>,
    objects: Vec<Bound<'py, PyAny>>,
    mu: f64,
    gripper: GripperSpec,
    kappa: f64,
    gamma: f64,
    rank: &str,
    torque_scale: Option<f64>,
    origin: Option<Vec<f64>>,
    feasible_first: bool,
    time_limit: Option<f64>,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let (origin2, origin3) = match origin.as_deref() {
        None => (None, None),
        Some(&[x, y]) => (Some([x, y]), None),
        Some(&[x, y, z]) => (None, Some([x, y, z])),
        Some(o) => {
            return Err(to_py_err(GraspError::InvalidOption {
                name: "origin",
                reason: format!("must be a 2-D or 3-D point, got {} coordinates", o.len()),
            }))
        }
    };
    let grip = gripper.gripper()?;
    let opts = PlanBatchOptions {
        search: BatchOptions {
            planar: FindOptions {
                kappa,
                time_limit: time_limit_of(time_limit)?,
                ..FindOptions::new(mu)
            },
            // what plan_grasps_3d searches with: the default method, seed and starts
            spatial: options3(mu, kappa, gamma, None, 0, 4, "auto", None, time_limit)?,
            threads,
            ..BatchOptions::new(mu)
        },
        planar_rank: rank_options(rank, feasible_first, torque_scale, origin2)?,
        spatial_rank: rank_options(rank, feasible_first, torque_scale, origin3)?,
        ..PlanBatchOptions::new(mu, grip.clone())
    };
    run_batch(
        py,
        &objects,
        threads,
        progress.as_ref(),
        |obj, ctl| batch::plan_one(obj, &opts, ctl),
        |a, secs| match a {
            PlanAnswer::Planar(p) => Ok(plan_dict(py, &p, &grip, secs)?.into_any()),
            PlanAnswer::Spatial(p) => Ok(plan_dict(py, &p, &grip, secs)?.into_any()),
        },
    )
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(find_grasps_many, m)?)?;
    m.add_function(wrap_pyfunction!(plan_grasps_many, m)?)?;
    Ok(())
}
