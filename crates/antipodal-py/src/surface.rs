//! Bindings of the 3-D core: `SphericalProduct`, `Superquadric`, `find_grasps_3d`, `trust_3d`.
use antipodal::geometry::SphericalProduct;
use antipodal::geometry::Superquadric;
use antipodal::geometry::{Pole, Surface};
use antipodal::grasp::TrustOptions;
use antipodal::numeric::SubdivisionOptions;
use antipodal::spatial::{self, FindOptions3, Method};
use antipodal::GraspError;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::control::{controlled, detach, time_limit as time_limit_of};
use crate::convert::{arr, params, points2, result_dict, rows, to_dict};
use crate::to_py_err;

fn pairs(u: &Bound<'_, PyAny>, v: &Bound<'_, PyAny>) -> PyResult<Vec<(f64, f64)>> {
    let (a, b) = (params(u)?, params(v)?);
    if a.len() != b.len() {
        return Err(to_py_err(format!(
            "the two parameter arrays must have the same length, got {} and {}",
            a.len(),
            b.len()
        )));
    }
    if let Some(x) = a.iter().chain(&b).find(|x| !x.is_finite()) {
        return Err(to_py_err(format!("parameters must be finite, got {x}")));
    }
    Ok(a.into_iter().zip(b).collect())
}

/// A spherical-product B-spline surface (see `_native.pyi`).
#[pyclass(module = "antipodal._native", name = "SphericalProduct", frozen)]
pub struct PySphericalProduct {
    pub(crate) surf: SphericalProduct,
}

#[pymethods]
impl PySphericalProduct {
    #[new]
    fn new(
        py: Python<'_>,
        profile: &Bound<'_, PyAny>,
        section: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (p, s) = (points2(profile, "profile")?, points2(section, "section")?);
        let surf = detach(py, || SphericalProduct::new(p, s))?.map_err(to_py_err)?;
        Ok(Self { surf })
    }

    #[staticmethod]
    fn capped(
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        section: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let (p, s) = (points2(points, "points")?, points2(section, "section")?);
        let surf = detach(py, || SphericalProduct::capped(p, s))?.map_err(to_py_err)?;
        Ok(Self { surf })
    }

    #[getter]
    fn profile<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self.surf.profile().control_points())
    }

    #[getter]
    fn section<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self.surf.section().control_points())
    }

    #[getter]
    fn m(&self) -> usize {
        self.surf.m()
    }

    #[getter]
    fn n(&self) -> usize {
        self.surf.n()
    }

    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        u: &Bound<'_, PyAny>,
        v: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let m = self.surf.m() as f64;
        let uv = pairs(u, v)?;
        if let Some((u, _)) = uv.iter().find(|(u, _)| !(0.0..=m).contains(u)) {
            return Err(to_py_err(GraspError::ParameterOutOfRange {
                value: *u,
                lo: 0.0,
                hi: m,
            }));
        }
        let pts: Vec<_> = uv.iter().map(|&(u, v)| self.surf.eval(u, v)).collect();
        Ok(rows(py, &pts))
    }

    fn normal<'py>(
        &self,
        py: Python<'py>,
        u: &Bound<'_, PyAny>,
        v: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let pts: Vec<_> = pairs(u, v)?
            .iter()
            .map(|&(u, v)| self.surf.normal_at(u, v))
            .collect();
        Ok(rows(py, &pts))
    }

    fn __repr__(&self) -> String {
        format!("SphericalProduct(m={}, n={})", self.surf.m(), self.surf.n())
    }
}

/// A superquadric ellipsoid (see `_native.pyi`).
#[pyclass(module = "antipodal._native", name = "Superquadric", frozen)]
pub struct PySuperquadric {
    pub(crate) surf: Superquadric,
}

#[pymethods]
impl PySuperquadric {
    #[new]
    fn new(radii: (f64, f64, f64), exponents: (f64, f64)) -> PyResult<Self> {
        let surf = Superquadric::new([radii.0, radii.1, radii.2], [exponents.0, exponents.1])
            .map_err(to_py_err)?;
        Ok(Self { surf })
    }

    #[getter]
    fn radii(&self) -> (f64, f64, f64) {
        let r = self.surf.radii();
        (r[0], r[1], r[2])
    }

    #[getter]
    fn exponents(&self) -> (f64, f64) {
        let e = self.surf.exponents();
        (e[0], e[1])
    }

    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        eta: &Bound<'_, PyAny>,
        omega: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let pts: Vec<_> = pairs(eta, omega)?
            .iter()
            .map(|&(e, w)| self.surf.eval(e, w))
            .collect();
        Ok(rows(py, &pts))
    }

    fn normal<'py>(
        &self,
        py: Python<'py>,
        eta: &Bound<'_, PyAny>,
        omega: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let pts: Vec<_> = pairs(eta, omega)?
            .iter()
            .map(|&(e, w)| self.surf.normal_at_point(&self.surf.eval(e, w)))
            .collect();
        Ok(rows(py, &pts))
    }

    fn __repr__(&self) -> String {
        let (r, e) = (self.surf.radii(), self.surf.exponents());
        format!(
            "Superquadric(radii=({}, {}, {}), exponents=({}, {}))",
            r[0], r[1], r[2], e[0], e[1]
        )
    }
}

/// The options of a 3-D search from the keyword arguments of the bindings.
#[allow(clippy::too_many_arguments)]
pub(crate) fn options3(
    mu: f64,
    kappa: f64,
    gamma: f64,
    threads: Option<usize>,
    seed: u64,
    starts_per_pair: usize,
    method: &str,
    max_boxes: Option<usize>,
    time_limit: Option<f64>,
) -> PyResult<FindOptions3> {
    let method = match method {
        "multistart" => Method::Multistart,
        "certified" => Method::Certified,
        "auto" => Method::Auto,
        other => {
            return Err(to_py_err(GraspError::InvalidOption {
                name: "method",
                reason: format!("must be 'auto', 'multistart' or 'certified', got {other:?}"),
            }))
        }
    };
    let defaults = FindOptions3::new(mu);
    Ok(FindOptions3 {
        kappa,
        gamma,
        threads,
        seed,
        starts_per_pair,
        method,
        subdivision: SubdivisionOptions {
            max_boxes: max_boxes.unwrap_or(defaults.subdivision.max_boxes),
            ..defaults.subdivision
        },
        time_limit: time_limit_of(time_limit)?,
        ..defaults
    })
}

/// Every critical pair of E on a 3-D object (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (obj, mu, kappa = 1.0, gamma = 0.1, threads = None, seed = 0, starts_per_pair = 4, method = "auto", max_boxes = None, time_limit = None, progress = None))]
#[allow(clippy::too_many_arguments)]
pub fn find_grasps_3d<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    mu: f64,
    kappa: f64,
    gamma: f64,
    threads: Option<usize>,
    seed: u64,
    starts_per_pair: usize,
    method: &str,
    max_boxes: Option<usize>,
    time_limit: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = options3(
        mu,
        kappa,
        gamma,
        threads,
        seed,
        starts_per_pair,
        method,
        max_boxes,
        time_limit,
    )?;
    let t0 = std::time::Instant::now();
    macro_rules! run {
        ($surf:expr) => {{
            let surf = $surf;
            controlled(py, progress.as_ref(), |ctl| {
                let opts = FindOptions3 {
                    control: ctl.clone(),
                    ..opts.clone()
                };
                spatial::find_grasps_3d(surf, &opts)
            })?
        }};
    }
    let res = if let Ok(s) = obj.cast::<PySphericalProduct>() {
        run!(&s.get().surf)
    } else if let Ok(s) = obj.cast::<PySuperquadric>() {
        run!(&s.get().surf)
    } else {
        return Err(to_py_err(GraspError::InvalidObject(
            "find_grasps_3d needs a SphericalProduct or a Superquadric".into(),
        )));
    }
    .map_err(to_py_err)?;
    result_dict(py, &res, t0.elapsed().as_secs_f64())
}

/// TRUST on a 3-D object (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (obj, kappa = 1.0, maximize = true, seed = 0, max_tunnels = 200, mu = 0.3, gamma = 0.1, time_limit = None))]
#[allow(clippy::too_many_arguments)]
pub fn trust_3d<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    kappa: f64,
    maximize: bool,
    seed: u64,
    max_tunnels: usize,
    mu: f64,
    gamma: f64,
    time_limit: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let o = TrustOptions {
        kappa,
        maximize,
        mu,
        gamma,
        seed,
        max_tunnels,
        time_limit: time_limit_of(time_limit)?,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let r = if let Ok(s) = obj.cast::<PySphericalProduct>() {
        let surf = s.get().surf.clone();
        controlled(py, None, |c| spatial::trust_3d_controlled(&surf, &o, c))?
    } else if let Ok(s) = obj.cast::<PySuperquadric>() {
        let surf = s.get().surf.clone();
        controlled(py, None, |c| spatial::trust_3d_controlled(&surf, &o, c))?
    } else {
        return Err(to_py_err(GraspError::InvalidObject(
            "trust_3d needs a SphericalProduct or a Superquadric".into(),
        )));
    }
    .map_err(to_py_err)?;
    let d = to_dict(py, &r)?;
    d.set_item("elapsed_s", t0.elapsed().as_secs_f64())?;
    Ok(d)
}

/// The pole points of a spherical product or superquadric: `(north, south)`.
#[pyfunction]
pub fn poles(obj: &Bound<'_, PyAny>) -> PyResult<([f64; 3], [f64; 3])> {
    fn of<S: Surface>(s: &S) -> ([f64; 3], [f64; 3]) {
        let p = |q: Pole| arr(&s.jet(&s.pole_loc(q)).x);
        (p(Pole::North), p(Pole::South))
    }
    if let Ok(s) = obj.cast::<PySphericalProduct>() {
        Ok(of(&s.get().surf))
    } else if let Ok(s) = obj.cast::<PySuperquadric>() {
        Ok(of(&s.get().surf))
    } else {
        Err(to_py_err(
            "poles needs a SphericalProduct or a Superquadric",
        ))
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySphericalProduct>()?;
    m.add_class::<PySuperquadric>()?;
    m.add_function(wrap_pyfunction!(find_grasps_3d, m)?)?;
    m.add_function(wrap_pyfunction!(poles, m)?)?;
    m.add_function(wrap_pyfunction!(trust_3d, m)?)?;
    Ok(())
}
