//! Bindings of the feasibility layer: `plan_grasps_2d`, `certify_2d`, `certify_soft_3d`,
//! `margin_2d`, `margin_soft_3d`. Conversions only; the GIL is released during every solve.
use antipodal::planar::{self, FindOptions};
use antipodal::planning::Blocker;
use antipodal::planning::{Approach, FingerPose, Fingertip, Gripper};

use antipodal::planning::{self, Certificate, Contact2, Contact3};
use antipodal::planning::{plan_result, PlannedGrasp, RankOptions};
use antipodal::GraspError;
use nalgebra::{Vector2, Vector3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::arr;
use crate::curve::{object_from_pieces, result_dict, PyBSplineCurve};
use crate::to_py_err;

/// A gripper from keyword values (checked by the core).
#[allow(clippy::too_many_arguments)]
pub(crate) fn gripper(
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
) -> PyResult<Gripper> {
    let tip = match tip {
        "round" => Fingertip::Round { radius },
        "box" => Fingertip::Box { width, thickness },
        other => {
            return Err(to_py_err(GraspError::InvalidGripper(format!(
                "unknown fingertip {other:?}: use 'round' or 'box'"
            ))))
        }
    };
    let approach = match (approach, cone_half_angle) {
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
        min_opening,
        max_opening,
        tip,
        finger_length,
        body_width,
        approach,
        tolerance,
    };
    g.validate().map_err(to_py_err)?;
    Ok(g)
}

/// A finger's placement as a dict (2-D or 3-D).
pub(crate) fn finger_dict<'py, const D: usize>(
    py: Python<'py>,
    f: &FingerPose<D>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("contact", arr(&f.contact))?;
    d.set_item("normal", arr(&f.normal))?;
    d.set_item("tip_center", arr(&f.tip_center))?;
    d.set_item("axis", arr(&f.axis))?;
    d.set_item("body_start", arr(&f.body_start))?;
    d.set_item("body_length", f.body_length)?;
    d.set_item("body_width", f.body_width)?;
    Ok(d)
}

pub(crate) fn cert_dict<'py>(py: Python<'py>, c: &Certificate) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("force_closure", c.force_closure)?;
    d.set_item("slack", c.slack)?;
    d.set_item("rank_sigma", c.rank_sigma)?;
    d.set_item("iterations", c.iterations)?;
    d.set_item("witness", c.witness.clone())?;
    Ok(d)
}

/// Defines `fn $name(py, g: &$planned, grip) -> dict` for a planned grasp type (2-D `PlannedGrasp`
/// or 3-D `PlannedGrasp3`: the same fields over critical points of either dimension).
macro_rules! planned_dict_fn {
    ($name:ident, $planned:ty) => {
        fn $name<'py>(
            py: Python<'py>,
            g: &$planned,
            grip: &Gripper,
        ) -> PyResult<Bound<'py, PyDict>> {
            let d = PyDict::new(py);
            let i = &g.interference;
            d.set_item("index", g.index)?;
            d.set_item("feasible", g.feasible)?;
            d.set_item("opening_ok", g.opening_ok)?;
            d.set_item("collision_free", i.collision_free)?;
            d.set_item("clearance", i.clearance)?;
            d.set_item(
                "tip_clearance",
                i.fingers.iter().map(|f| f.tip).collect::<Vec<_>>(),
            )?;
            d.set_item(
                "body_clearance",
                i.fingers.iter().map(|f| f.body).collect::<Vec<_>>(),
            )?;
            d.set_item("finger_gap", i.finger_gap)?;
            d.set_item(
                "blocked_by",
                i.blocked_by
                    .iter()
                    .map(Blocker::describe)
                    .collect::<Vec<_>>(),
            )?;
            d.set_item("margin", g.margin)?;
            d.set_item(
                "certificate",
                $crate::feasibility::cert_dict(py, &g.certificate)?,
            )?;
            d.set_item("stability", g.stability)?;
            d.set_item("stable", g.stable)?;
            let fingers = PyList::empty(py);
            for k in 0..2 {
                let f = grip
                    .place(&g.critical.points[k], &g.critical.normals[k])
                    .map_err($crate::to_py_err)?;
                fingers.append($crate::feasibility::finger_dict(py, &f)?)?;
            }
            d.set_item("fingers", fingers)?;
            Ok(d)
        }
    };
}
pub(crate) use planned_dict_fn;

planned_dict_fn!(planned_dict, PlannedGrasp);

/// Finds every critical point, checks the fingers, certifies and ranks (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (pieces, mu, *, kappa = 1.0, threads = None, rank = "margin",
    min_opening = 0.0, max_opening = f64::INFINITY, tip = "round", radius = 0.01, width = 0.02,
    thickness = 0.01, finger_length = 0.0, body_width = None, approach = None,
    cone_half_angle = None, tolerance = None, torque_scale = None, origin = None,
    feasible_first = true))]
#[allow(clippy::too_many_arguments)]
pub fn plan_grasps_2d<'py>(
    py: Python<'py>,
    pieces: Vec<PyRef<'py, PyBSplineCurve>>,
    mu: f64,
    kappa: f64,
    threads: Option<usize>,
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
    origin: Option<[f64; 2]>,
    feasible_first: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let obj = object_from_pieces(&pieces)?;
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
    opts.origin = origin.map(|o| Vector2::new(o[0], o[1]));
    let find = FindOptions {
        kappa,
        threads,
        ..FindOptions::new(mu)
    };
    let t0 = std::time::Instant::now();
    let (res, planned, ctx) = py
        .detach(|| -> antipodal::Result<_> {
            let res = planar::find_grasps(&obj, &find)?;
            let planned = plan_result(&obj, &res, mu, &grip, &opts, threads)?;
            let ctx = antipodal::planning::PlanContext::new(&obj, &grip, &opts)?;
            Ok((res, planned, ctx))
        })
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
    d.set_item("error_bound", ctx.obstacle.error_bound())?;
    d.set_item("torque_scale", ctx.torque_scale)?;
    d.set_item("origin", arr(&ctx.origin))?;
    d.set_item("elapsed_s", elapsed)?;
    Ok(d)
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
    let r = py
        .detach(|| planning::certify_2d(&c, mu, torque_scale))
        .map_err(to_py_err)?;
    cert_dict(py, &r)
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
    let r = py
        .detach(|| planning::certify_soft_3d(&c, mu, gamma, torque_scale))
        .map_err(to_py_err)?;
    cert_dict(py, &r)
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
    py.detach(|| planning::margin_2d(&c, mu, torque_scale, &Vector2::from(origin)))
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
    py.detach(|| planning::margin_soft_3d(&c, mu, gamma, torque_scale, &Vector3::from(origin)))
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
