//! Bindings of the 2-D core: `BSplineCurve`, `find_grasps_2d`, `trust_2d`.
use antipodal::geometry::{Curve2, PlanarObject};
use antipodal::planar::{self, Excluded, FindOptions};
use antipodal::planar::{multistart, MultistartOptions};
use antipodal::planar::{region_map, Region};
use antipodal::planar::{trust_controlled, TrustOptions};
use antipodal::GraspError;
use nalgebra::Vector2;
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::control::{controlled, detach, time_limit as time_limit_of};
use crate::convert::{params, points2, result_dict, rows, to_dict, to_py};
use crate::to_py_err;

/// A uniform cubic B-spline curve in the plane (see `_native.pyi`).
#[pyclass(module = "antipodal._native", name = "BSplineCurve", frozen)]
pub struct PyBSplineCurve {
    pub(crate) obj: PlanarObject,
}

impl PyBSplineCurve {
    fn curve(&self) -> &Curve2 {
        self.obj.piece(0)
    }

    fn check_param(&self, u: f64) -> PyResult<f64> {
        let (lo, hi) = self.curve().domain();
        if !u.is_finite() || (!self.curve().is_closed() && !(lo..=hi).contains(&u)) {
            return Err(to_py_err(GraspError::ParameterOutOfRange {
                value: u,
                lo,
                hi,
            }));
        }
        Ok(u)
    }

    fn map<F: Fn(f64) -> Vector2<f64>>(
        &self,
        py: Python<'_>,
        u: &Bound<'_, PyAny>,
        f: F,
    ) -> PyResult<Py<PyArray2<f64>>> {
        let us = params(u)?;
        let pts = us
            .iter()
            .map(|&u| self.check_param(u).map(&f))
            .collect::<PyResult<Vec<_>>>()?;
        Ok(rows(py, &pts).unbind())
    }
}

#[pymethods]
impl PyBSplineCurve {
    #[new]
    #[pyo3(signature = (control_points, closed = true))]
    fn new(py: Python<'_>, control_points: &Bound<'_, PyAny>, closed: bool) -> PyResult<Self> {
        let pts = points2(control_points, "control points")?;
        let obj = detach(py, || {
            if closed {
                PlanarObject::closed(pts)
            } else {
                Curve2::new(pts, false).and_then(open_object)
            }
        })?
        .map_err(to_py_err)?;
        Ok(Self { obj })
    }

    #[getter]
    fn control_points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self.curve().control_points())
    }

    #[getter]
    fn closed(&self) -> bool {
        self.curve().is_closed()
    }

    #[getter]
    fn n_segments(&self) -> usize {
        self.curve().n_segments()
    }

    #[getter]
    fn domain(&self) -> (f64, f64) {
        self.curve().domain()
    }

    #[getter]
    fn signed_area(&self) -> f64 {
        if self.curve().is_closed() {
            self.obj.signed_area()
        } else {
            0.0
        }
    }

    #[getter]
    fn orientation(&self) -> i32 {
        if self.curve().is_closed() {
            self.obj.orientation() as i32
        } else {
            0
        }
    }

    fn evaluate(&self, py: Python<'_>, u: &Bound<'_, PyAny>) -> PyResult<Py<PyArray2<f64>>> {
        self.map(py, u, |u| self.curve().eval(u))
    }

    #[pyo3(signature = (u, order = 1))]
    fn derivative(
        &self,
        py: Python<'_>,
        u: &Bound<'_, PyAny>,
        order: u32,
    ) -> PyResult<Py<PyArray2<f64>>> {
        match order {
            1 => self.map(py, u, |u| self.curve().d1(u)),
            2 => self.map(py, u, |u| self.curve().d2(u)),
            3 => self.map(py, u, |u| self.curve().d3(u)),
            _ => Err(to_py_err(format!(
                "derivative order must be 1, 2 or 3, got {order}"
            ))),
        }
    }

    fn normal(&self, py: Python<'_>, u: &Bound<'_, PyAny>) -> PyResult<Py<PyArray2<f64>>> {
        self.map(py, u, |u| self.obj.normal(0, u))
    }

    #[pyo3(signature = (u1, u2, kappa = 1.0))]
    fn energy<'py>(
        &self,
        py: Python<'py>,
        u1: &Bound<'_, PyAny>,
        u2: &Bound<'_, PyAny>,
        kappa: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        antipodal::error::check_kappa(kappa).map_err(to_py_err)?;
        let a = params(u1)?;
        let b = params(u2)?;
        if a.len() != b.len() {
            return Err(to_py_err(format!(
                "u1 and u2 must have the same length, got {} and {}",
                a.len(),
                b.len()
            )));
        }
        let mut out = Vec::with_capacity(a.len());
        for (&x, &y) in a.iter().zip(&b) {
            out.push(planar::energy_at(
                &self.obj,
                0,
                self.check_param(x)?,
                0,
                self.check_param(y)?,
                kappa,
            ));
        }
        Ok(Array1::from(out).into_pyarray(py))
    }

    #[pyo3(signature = (u1, u2, kappa = 1.0))]
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        u1: f64,
        u2: f64,
        kappa: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        antipodal::error::check_kappa(kappa).map_err(to_py_err)?;
        let g = planar::gradient_at(
            &self.obj,
            0,
            self.check_param(u1)?,
            0,
            self.check_param(u2)?,
            kappa,
        );
        Ok(Array1::from(vec![g.x, g.y]).into_pyarray(py))
    }

    #[pyo3(signature = (u1, u2, kappa = 1.0))]
    fn hessian<'py>(
        &self,
        py: Python<'py>,
        u1: f64,
        u2: f64,
        kappa: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        antipodal::error::check_kappa(kappa).map_err(to_py_err)?;
        let h = planar::hessian_at(
            &self.obj,
            0,
            self.check_param(u1)?,
            0,
            self.check_param(u2)?,
            kappa,
        );
        let a = Array2::from_shape_fn((2, 2), |(i, j)| h[(i, j)]);
        Ok(a.into_pyarray(py))
    }

    fn force_closure(&self, u1: f64, u2: f64, mu: f64) -> PyResult<Option<&'static str>> {
        let r = self
            .obj
            .force_closure(0, self.check_param(u1)?, 0, self.check_param(u2)?, mu)
            .map_err(to_py_err)?;
        Ok(r.map(|s| s.as_str()))
    }

    fn min_friction(&self, u1: f64, u2: f64) -> PyResult<(f64, Option<&'static str>)> {
        let (m, s) = self
            .obj
            .min_friction(0, self.check_param(u1)?, 0, self.check_param(u2)?);
        Ok((m, s.map(|s| s.as_str())))
    }

    #[pyo3(signature = (mu, depth = 7))]
    fn region_boxes<'py>(
        &self,
        py: Python<'py>,
        mu: f64,
        depth: u32,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let boxes = detach(py, || region_map(&self.obj, mu, depth))?.map_err(to_py_err)?;
        let state = |r: Region| match r {
            Region::Inside => 1.0,
            Region::Outside => 0.0,
            Region::Straddling => 0.5,
        };
        let mut a = Array2::<f64>::zeros((boxes.len(), 6));
        for (k, b) in boxes.iter().enumerate() {
            a[[k, 0]] = b.u1.0;
            a[[k, 1]] = b.u1.1;
            a[[k, 2]] = b.u2.0;
            a[[k, 3]] = b.u2.1;
            a[[k, 4]] = state(b.squeezing);
            a[[k, 5]] = state(b.expanding);
        }
        Ok(a.into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "BSplineCurve(n_control_points={}, closed={}, n_segments={})",
            self.curve().control_points().len(),
            self.curve().is_closed(),
            self.curve().n_segments()
        )
    }
}

/// An open curve on its own: one piece of an object (orientation from its closing chord).
fn open_object(c: Curve2) -> antipodal::Result<PlanarObject> {
    PlanarObject::from_pieces(vec![c])
}

/// The planar object made of the given curves: one closed curve, or several open pieces.
pub(crate) fn object_from_pieces(pieces: &[PyRef<'_, PyBSplineCurve>]) -> PyResult<PlanarObject> {
    match pieces.len() {
        0 => Err(to_py_err(GraspError::InvalidObject(
            "no curve given".into(),
        ))),
        1 => Ok(pieces[0].obj.clone()),
        _ => {
            let curves: Vec<Curve2> = pieces.iter().map(|p| p.obj.piece(0).clone()).collect();
            if curves.iter().any(|c| c.is_closed()) {
                return Err(to_py_err(GraspError::InvalidObject(
                    "several pieces must all be open curves".into(),
                )));
            }
            PlanarObject::from_pieces(curves).map_err(to_py_err)
        }
    }
}

/// Critical points by multistart Newton, uncertified (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (pieces, mu, kappa = 1.0, starts_per_pair = 36, seed = 0, threads = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn multistart_2d<'py>(
    py: Python<'py>,
    pieces: Vec<PyRef<'py, PyBSplineCurve>>,
    mu: f64,
    kappa: f64,
    starts_per_pair: usize,
    seed: u64,
    threads: Option<usize>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyList>> {
    let obj = object_from_pieces(&pieces)?;
    let find = FindOptions {
        kappa,
        threads,
        ..FindOptions::new(mu)
    };
    let o = MultistartOptions {
        starts_per_pair,
        seed,
        ..Default::default()
    };
    let pts = controlled(py, progress.as_ref(), |ctl| {
        let find = FindOptions {
            control: ctl.clone(),
            ..find.clone()
        };
        multistart(&obj, &find, &o)
    })?
    .map_err(to_py_err)?;
    Ok(to_py(py, &pts)?.cast_into::<PyList>()?)
}

/// Every critical point of E (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (pieces, mu, kappa = 1.0, threads = None, min_width = None, max_width = None, excluded = None, time_limit = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn find_grasps_2d<'py>(
    py: Python<'py>,
    pieces: Vec<PyRef<'py, PyBSplineCurve>>,
    mu: f64,
    kappa: f64,
    threads: Option<usize>,
    min_width: Option<f64>,
    max_width: Option<f64>,
    excluded: Option<Vec<(usize, f64, f64)>>,
    time_limit: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let obj = object_from_pieces(&pieces)?;
    let opts = FindOptions {
        mu,
        kappa,
        threads,
        min_width,
        max_width,
        excluded: excluded
            .unwrap_or_default()
            .into_iter()
            .map(|(piece, lo, hi)| Excluded { piece, lo, hi })
            .collect(),
        time_limit: time_limit_of(time_limit)?,
        ..FindOptions::new(mu)
    };
    let t0 = std::time::Instant::now();
    let res = controlled(py, progress.as_ref(), |ctl| {
        let opts = FindOptions {
            control: ctl.clone(),
            ..opts.clone()
        };
        planar::find_grasps(&obj, &opts)
    })?
    .map_err(to_py_err)?;
    result_dict(py, &res, t0.elapsed().as_secs_f64())
}

/// The paper's TRUST optimiser (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (curve, kappa = 1.0, maximize = true, seed = 0, max_tunnels = 200, mu = 0.3, time_limit = None))]
#[allow(clippy::too_many_arguments)]
pub fn trust_2d<'py>(
    py: Python<'py>,
    curve: PyRef<'py, PyBSplineCurve>,
    kappa: f64,
    maximize: bool,
    seed: u64,
    max_tunnels: usize,
    mu: f64,
    time_limit: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let o = TrustOptions {
        kappa,
        maximize,
        mu,
        seed,
        max_tunnels,
        time_limit: time_limit_of(time_limit)?,
        ..Default::default()
    };
    let obj = curve.obj.clone();
    let t0 = std::time::Instant::now();
    let r = controlled(py, None, |c| trust_controlled(&obj, &o, c))?.map_err(to_py_err)?;
    let d = to_dict(py, &r)?;
    d.set_item("elapsed_s", t0.elapsed().as_secs_f64())?;
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyBSplineCurve>()?;
    m.add_function(wrap_pyfunction!(find_grasps_2d, m)?)?;
    m.add_function(wrap_pyfunction!(trust_2d, m)?)?;
    m.add_function(wrap_pyfunction!(multistart_2d, m)?)?;
    Ok(())
}
