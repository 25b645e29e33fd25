//! Bindings of the 3-D planner: `plan_grasps_3d` (find, fingers, interference, soft-finger
//! certificate and margin, ranking) on a spherical product or superquadric. Conversions only;
//! the GIL is released during the solve.
use antipodal::planning::plan_object_3d;
use antipodal::spatial::FindOptions3;
use antipodal::{Control, GraspError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::control::{controlled, time_limit as time_limit_of};
use crate::feasibility::{plan_dict, rank_options, GripperSpec};
use crate::surface::{PySphericalProduct, PySuperquadric};
use crate::to_py_err;

/// Plans every critical pair of a 3-D object (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (obj, mu, *, gripper, gamma = 0.1, kappa = 1.0, threads = None, seed = 0,
    starts_per_pair = 4, rank = "margin", torque_scale = None, origin = None,
    feasible_first = true, time_limit = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn plan_grasps_3d<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    mu: f64,
    gripper: GripperSpec,
    gamma: f64,
    kappa: f64,
    threads: Option<usize>,
    seed: u64,
    starts_per_pair: usize,
    rank: &str,
    torque_scale: Option<f64>,
    origin: Option<[f64; 3]>,
    feasible_first: bool,
    time_limit: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let grip = gripper.gripper()?;
    let opts = rank_options(rank, feasible_first, torque_scale, origin)?;
    let find = FindOptions3 {
        kappa,
        gamma,
        threads,
        seed,
        starts_per_pair,
        time_limit: time_limit_of(time_limit)?,
        ..FindOptions3::new(mu)
    };
    let t0 = std::time::Instant::now();
    let find = |ctl: &Control| FindOptions3 {
        control: ctl.clone(),
        ..find.clone()
    };
    let plan = if let Ok(s) = obj.cast::<PySphericalProduct>() {
        let s = s.get().surf.clone();
        controlled(py, progress.as_ref(), |ctl| {
            plan_object_3d(&s, &find(ctl), &grip, &opts)
        })?
    } else if let Ok(s) = obj.cast::<PySuperquadric>() {
        let s = s.get().surf.clone();
        controlled(py, progress.as_ref(), |ctl| {
            plan_object_3d(&s, &find(ctl), &grip, &opts)
        })?
    } else {
        return Err(to_py_err(GraspError::InvalidObject(
            "plan_grasps_3d needs a SphericalProduct or a Superquadric".into(),
        )));
    }
    .map_err(to_py_err)?;
    plan_dict(py, &plan, &grip, t0.elapsed().as_secs_f64())
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan_grasps_3d, m)?)?;
    Ok(())
}
