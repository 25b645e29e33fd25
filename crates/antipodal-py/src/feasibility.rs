//! Bindings of the feasibility layer: `plan_grasps_2d`, `certify_2d`, `certify_soft_3d`,
//! `margin_2d`, `margin_soft_3d`. Conversions only; the GIL is released during every solve.
use antipodal::planar::{CriticalPoint, FindOptions};
use antipodal::planning::{self, Contact2, Contact3};
use antipodal::planning::{
    plan_object, Approach, Fingertip, Gripper, Plan, PlannedGrasp, RankOptions,
};
use antipodal::{CriticalPoint3, GraspError};
use nalgebra::{SVector, Vector2, Vector3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde::Serialize;

use crate::control::{controlled, detach, time_limit as time_limit_of};
use crate::convert::{arr, result_dict, to_dict, to_py};
use crate::curve::{object_from_pieces, PyBSplineCurve};
use crate::to_py_err;

/// The Python `Gripper`, as the dict of its `native_kwargs()`, extracted once (missing keys
/// take the defaults of `Gripper`); [`GripperSpec::gripper`] builds the core's gripper.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct GripperSpec {
    min_opening: f64,
    #[pyo3(default = f64::INFINITY)]
    max_opening: f64,
    #[pyo3(default = "round".to_string())]
    tip: String,
    #[pyo3(default = 0.01)]
    radius: f64,
    #[pyo3(default = 0.02)]
    width: f64,
    #[pyo3(default = 0.01)]
    thickness: f64,
    #[pyo3(default)]
    finger_length: f64,
    #[pyo3(default)]
    body_width: Option<f64>,
    #[pyo3(default)]
    approach: Option<Vec<f64>>,
    #[pyo3(default)]
    cone_half_angle: Option<f64>,
    #[pyo3(default)]
    tolerance: Option<f64>,
}

impl GripperSpec {
    /// The core's gripper (checked by the core).
    pub(crate) fn gripper(self) -> PyResult<Gripper> {
        let tip = match self.tip.as_str() {
            "round" => Fingertip::Round {
                radius: self.radius,
            },
            "box" => Fingertip::Box {
                width: self.width,
                thickness: self.thickness,
            },
            other => {
                return Err(to_py_err(GraspError::InvalidGripper(format!(
                    "unknown fingertip {other:?}: use 'round' or 'box'"
                ))))
            }
        };
        let approach = match (self.approach, self.cone_half_angle) {
            (None, None) => Approach::Normal,
            (Some(a), None) => Approach::Direction(a),
            (Some(axis), Some(half_angle)) => Approach::Cone { axis, half_angle },
            (None, Some(_)) => {
                return Err(to_py_err(GraspError::InvalidGripper(
                    "an approach cone needs an axis (approach=...)".into(),
                )))
            }
        };
        let g = Gripper {
            min_opening: self.min_opening,
            max_opening: self.max_opening,
            tip,
            finger_length: self.finger_length,
            body_width: self.body_width,
            approach,
            tolerance: self.tolerance,
        };
        g.validate().map_err(to_py_err)?;
        Ok(g)
    }
}

/// The ranking options of a planner call: the keys, `feasible_first`, and the margin's torque
/// scale and reference (`D` = 2 or 3 coordinates).
pub(crate) fn rank_options<const D: usize>(
    rank: &str,
    feasible_first: bool,
    torque_scale: Option<f64>,
    origin: Option<[f64; D]>,
) -> PyResult<RankOptions<D>> {
    let mut opts = RankOptions::by(rank).map_err(to_py_err)?;
    opts.feasible_first = feasible_first;
    opts.torque_scale = torque_scale;
    opts.origin = origin.map(SVector::from);
    Ok(opts)
}

/// A critical point's two contacts (points and outward normals), where the fingers go.
pub(crate) trait Contacts<const D: usize> {
    /// `(points, normals)`.
    fn contacts(&self) -> ([SVector<f64, D>; 2], [SVector<f64, D>; 2]);
}

impl Contacts<2> for CriticalPoint {
    fn contacts(&self) -> ([Vector2<f64>; 2], [Vector2<f64>; 2]) {
        (self.points, self.normals)
    }
}

impl Contacts<3> for CriticalPoint3 {
    fn contacts(&self) -> ([Vector3<f64>; 2], [Vector3<f64>; 2]) {
        (self.points, self.normals)
    }
}

/// The dict of `plan_grasps_2d` / `plan_grasps_3d` (and of each slot of `plan_grasps_many`):
/// the search result, each plan (its serde form with the placed fingers, from the critical
/// point's contacts), the context's summary, and the elapsed time.
pub(crate) fn plan_dict<'py, R, C, const D: usize>(
    py: Python<'py>,
    plan: &Plan<R, C, D>,
    grip: &Gripper,
    elapsed: f64,
) -> PyResult<Bound<'py, PyDict>>
where
    R: Serialize,
    C: Contacts<D>,
    PlannedGrasp<C>: Serialize,
{
    let list = PyList::empty(py);
    for g in &plan.grasps {
        let d = to_dict(py, g)?;
        let (points, normals) = g.critical.contacts();
        let fingers = [0, 1]
            .map(|k| grip.place(&points[k], &normals[k]))
            .into_iter()
            .collect::<antipodal::Result<Vec<_>>>()
            .map_err(to_py_err)?;
        d.set_item("fingers", to_py(py, &fingers)?)?;
        list.append(d)?;
    }
    let n = &plan.summary;
    let d = PyDict::new(py);
    d.set_item("result", result_dict(py, &plan.result, elapsed)?)?;
    d.set_item("planned", list)?;
    d.set_item("tolerance", n.tolerance)?;
    d.set_item("error_bound", n.error_bound)?;
    if let Some(t) = n.triangles {
        d.set_item("triangles", t)?;
    }
    d.set_item("torque_scale", n.torque_scale)?;
    d.set_item("origin", arr(&n.origin))?;
    d.set_item("elapsed_s", elapsed)?;
    Ok(d)
}

/// Finds every critical point, checks the fingers, certifies and ranks (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (pieces, mu, *, gripper, kappa = 1.0, threads = None, rank = "margin",
    torque_scale = None, origin = None, feasible_first = true, time_limit = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn plan_grasps_2d<'py>(
    py: Python<'py>,
    pieces: Vec<PyRef<'py, PyBSplineCurve>>,
    mu: f64,
    gripper: GripperSpec,
    kappa: f64,
    threads: Option<usize>,
    rank: &str,
    torque_scale: Option<f64>,
    origin: Option<[f64; 2]>,
    feasible_first: bool,
    time_limit: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let obj = object_from_pieces(&pieces)?;
    let grip = gripper.gripper()?;
    let opts = rank_options(rank, feasible_first, torque_scale, origin)?;
    let find = FindOptions {
        kappa,
        threads,
        time_limit: time_limit_of(time_limit)?,
        ..FindOptions::new(mu)
    };
    let t0 = std::time::Instant::now();
    let plan = controlled(py, progress.as_ref(), |ctl| {
        let find = FindOptions {
            control: ctl.clone(),
            ..find.clone()
        };
        plan_object(&obj, &find, &grip, &opts)
    })?
    .map_err(to_py_err)?;
    plan_dict(py, &plan, &grip, t0.elapsed().as_secs_f64())
}

fn contacts2(points: [[f64; 2]; 2], normals: [[f64; 2]; 2]) -> [Contact2; 2] {
    [0, 1].map(|k| Contact2 {
        point: Vector2::from(points[k]),
        normal: Vector2::from(normals[k]),
    })
}

fn contacts3(points: [[f64; 3]; 2], normals: [[f64; 3]; 2]) -> [Contact3; 2] {
    [0, 1].map(|k| Contact3 {
        point: Vector3::from(points[k]),
        normal: Vector3::from(normals[k]),
    })
}

/// Planar force-closure certificate (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (points, normals, mu, torque_scale = 1.0))]
pub fn certify_2d<'py>(
    py: Python<'py>,
    points: [[f64; 2]; 2],
    normals: [[f64; 2]; 2],
    mu: f64,
    torque_scale: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let c = contacts2(points, normals);
    let r = detach(py, || planning::certify_2d(&c, mu, torque_scale))?.map_err(to_py_err)?;
    to_dict(py, &r)
}

/// Soft-finger force-closure certificate (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (points, normals, mu, gamma, torque_scale = 1.0))]
pub fn certify_soft_3d<'py>(
    py: Python<'py>,
    points: [[f64; 3]; 2],
    normals: [[f64; 3]; 2],
    mu: f64,
    gamma: f64,
    torque_scale: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let c = contacts3(points, normals);
    let r = detach(py, || {
        planning::certify_soft_3d(&c, mu, gamma, torque_scale)
    })?
    .map_err(to_py_err)?;
    to_dict(py, &r)
}

/// Exact planar margin (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (points, normals, mu, torque_scale = 1.0, origin = [0.0, 0.0]))]
pub fn margin_2d(
    py: Python<'_>,
    points: [[f64; 2]; 2],
    normals: [[f64; 2]; 2],
    mu: f64,
    torque_scale: f64,
    origin: [f64; 2],
) -> PyResult<f64> {
    let c = contacts2(points, normals);
    detach(py, || {
        planning::margin_2d(&c, mu, torque_scale, &Vector2::from(origin))
    })?
    .map_err(to_py_err)
}

/// Cross-polytope soft-finger margin (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (points, normals, mu, gamma, torque_scale = 1.0, origin = [0.0, 0.0, 0.0]))]
pub fn margin_soft_3d(
    py: Python<'_>,
    points: [[f64; 3]; 2],
    normals: [[f64; 3]; 2],
    mu: f64,
    gamma: f64,
    torque_scale: f64,
    origin: [f64; 3],
) -> PyResult<f64> {
    let c = contacts3(points, normals);
    detach(py, || {
        planning::margin_soft_3d(&c, mu, gamma, torque_scale, &Vector3::from(origin))
    })?
    .map_err(to_py_err)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan_grasps_2d, m)?)?;
    m.add_function(wrap_pyfunction!(certify_2d, m)?)?;
    m.add_function(wrap_pyfunction!(certify_soft_3d, m)?)?;
    m.add_function(wrap_pyfunction!(margin_2d, m)?)?;
    m.add_function(wrap_pyfunction!(margin_soft_3d, m)?)?;
    Ok(())
}
