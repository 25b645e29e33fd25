//! Bindings of the batch: `find_grasps_many` over 2-D and 3-D objects (see `_native.pyi`).
use antipodal::batch::{self, Answer, BatchOptions, Object};
use antipodal::planar::FindOptions;
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::control::{controlled, time_limit as time_limit_of};
use crate::curve::{object_from_pieces, PyBSplineCurve};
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
    // items that are not objects fail in their own slot, like any other object
    let converted: Vec<PyResult<Object>> = objects.iter().map(object_of).collect();
    let valid: Vec<Object> = converted
        .iter()
        .filter_map(|r| r.as_ref().ok().cloned())
        .collect();
    let answers = controlled(py, progress.as_ref(), |ctl| {
        let opts = BatchOptions {
            control: ctl.clone(),
            ..opts.clone()
        };
        batch::map_many(&valid, opts.threads, &opts.control, |obj, ctl| {
            let t0 = std::time::Instant::now();
            let r = batch::find_one(obj, &opts, ctl)?;
            Ok((r, t0.elapsed().as_secs_f64()))
        })
    })?
    .map_err(to_py_err)?;
    let out = PyList::empty(py);
    let mut answers = answers.into_iter();
    for c in converted {
        let slot = match c {
            Err(e) => e.into_value(py).into_bound(py).into_any(),
            Ok(_) => match answers.next().expect("one answer per valid object") {
                Err(e) => to_py_err(e).into_value(py).into_bound(py).into_any(),
                Ok((Answer::Planar(r), secs)) => {
                    crate::curve::result_dict(py, &r, secs)?.into_any()
                }
                Ok((Answer::Spatial(r), secs)) => {
                    crate::surface::result_dict(py, &r, secs)?.into_any()
                }
            },
        };
        out.append(slot)?;
    }
    Ok(out)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(find_grasps_many, m)?)?;
    Ok(())
}
