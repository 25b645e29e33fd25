//! Bindings of the 3-D planner: `plan_grasps_3d` (find, fingers, interference, soft-finger
//! certificate and margin, ranking) on a spherical product or superquadric. Conversions only;
//! the GIL is released during the solve.
use antipodal::planning::Blocker;
use antipodal::planning::Gripper;
use antipodal::planning::RankOptions;
use antipodal::planning::{plan_result_3d, PlannedGrasp};
use antipodal::spatial::{find_grasps_3d, FindOptions3};
use antipodal::CriticalPoint3;
use antipodal::GraspError;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::arr;
use crate::feasibility::gripper;
use crate::surface::{result_dict, PySphericalProduct, PySuperquadric};
use crate::to_py_err;

crate::feasibility::planned_dict_fn!(planned_dict, PlannedGrasp<CriticalPoint3>);

/// Plans every critical pair of a 3-D object (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (obj, mu, *, gamma = 0.1, kappa = 1.0, threads = None, seed = 0,
    starts_per_pair = 4, rank = "margin", min_opening = 0.0, max_opening = f64::INFINITY,
    tip = "round", radius = 0.01, width = 0.02, thickness = 0.01, finger_length = 0.0,
    body_width = None, approach = None, cone_half_angle = None, tolerance = None,
    torque_scale = None, origin = None, feasible_first = true))]
#[allow(clippy::too_many_arguments)]
pub fn plan_grasps_3d<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    mu: f64,
    gamma: f64,
    kappa: f64,
    threads: Option<usize>,
    seed: u64,
    starts_per_pair: usize,
    rank: &str,
    min_opening: f64,
    max_opening: f64,
    tip: &str,
    radius: f64,
    width: f64,
    thickness: f64,
    finger_length: f64,
    body_width: Option<f64>,
    approach: Option<Vec<f64>>,
    cone_half_angle: Option<f64>,
    tolerance: Option<f64>,
    torque_scale: Option<f64>,
    origin: Option<[f64; 3]>,
    feasible_first: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let grip = gripper(
        min_opening,
        max_opening,
        tip,
        radius,
        width,
        thickness,
        finger_length,
        body_width,
        approach,
        cone_half_angle,
        tolerance,
    )?;
    let mut opts = RankOptions::by(rank).map_err(to_py_err)?;
    opts.feasible_first = feasible_first;
    opts.torque_scale = torque_scale;
    opts.origin = origin.map(|o| Vector3::new(o[0], o[1], o[2]));
    let find = FindOptions3 {
        kappa,
        gamma,
        threads,
        seed,
        starts_per_pair,
        ..FindOptions3::new(mu)
    };
    let t0 = std::time::Instant::now();
    macro_rules! run {
        ($surf:expr) => {{
            let surf = $surf;
            py.detach(|| -> antipodal::Result<_> {
                let res = find_grasps_3d(&surf, &find)?;
                let (planned, ctx) = plan_result_3d(&surf, &res, mu, gamma, &grip, &opts, threads)?;
                Ok((res, planned, ctx))
            })
        }};
    }
    let (res, planned, ctx) = if let Ok(s) = obj.cast::<PySphericalProduct>() {
        run!(s.get().surf.clone())
    } else if let Ok(s) = obj.cast::<PySuperquadric>() {
        run!(s.get().surf.clone())
    } else {
        return Err(to_py_err(GraspError::InvalidObject(
            "plan_grasps_3d needs a SphericalProduct or a Superquadric".into(),
        )));
    }
    .map_err(to_py_err)?;
    let elapsed = t0.elapsed().as_secs_f64();
    let d = PyDict::new(py);
    d.set_item("result", result_dict(py, &res, elapsed)?)?;
    let list = PyList::empty(py);
    for g in &planned {
        list.append(planned_dict(py, g, &grip)?)?;
    }
    d.set_item("planned", list)?;
    d.set_item("tolerance", ctx.tolerance)?;
    d.set_item("error_bound", ctx.error_bound)?;
    d.set_item("triangles", ctx.triangles)?;
    d.set_item("torque_scale", ctx.torque_scale)?;
    d.set_item("origin", arr(&ctx.origin))?;
    d.set_item("elapsed_s", elapsed)?;
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan_grasps_3d, m)?)?;
    Ok(())
}
