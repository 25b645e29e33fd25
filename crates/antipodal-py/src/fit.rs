//! Bindings of the fits: `fit_curve_2d`, `fit_open_curves_2d`, `contour_from_mask`,
//! `fit_superquadric_3d`, `fit_spherical_product_3d`; and `tessellate` (any object as a polygon
//! or mesh with its proven error bound).
use antipodal::fit::{
    self, CurveFit, CurveFitOptions, ProductFitOptions, SuperquadricFitOptions, SurfaceFit,
    Symmetry,
};
use antipodal::geometry::Tessellate;
use antipodal::PlanarObject;
use nalgebra::Vector3;
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::control::detach;
use crate::convert::{arr, points2, points_d, rows};
use crate::curve::PyBSplineCurve;
use crate::surface::{PySphericalProduct, PySuperquadric};
use crate::to_py_err;

fn options(
    segments: Option<usize>,
    tol: Option<f64>,
    smooth: f64,
    ordered: Option<bool>,
) -> CurveFitOptions {
    CurveFitOptions {
        segments,
        tol,
        smooth,
        ordered,
    }
}

fn fit_dict<'py>(py: Python<'py>, f: CurveFit) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let r = f.pose.rotation;
    d.set_item("rotation", [[r[(0, 0)], r[(0, 1)]], [r[(1, 0)], r[(1, 1)]]])?;
    d.set_item("translation", [f.pose.translation.x, f.pose.translation.y])?;
    d.set_item("hausdorff", f.errors.hausdorff)?;
    d.set_item("rms", f.errors.rms)?;
    d.set_item("chamfer", f.errors.chamfer)?;
    d.set_item("diagonal", f.errors.diagonal)?;
    d.set_item("segments", f.segments)?;
    d.set_item("smooth", f.smooth)?;
    d.set_item("reordered", f.reordered)?;
    let curves = f
        .object
        .pieces()
        .iter()
        .map(|c| {
            // each piece is already validated as part of the fitted object
            let obj = if c.is_closed() {
                f.object.clone()
            } else {
                PlanarObject::from_pieces(vec![c.clone()]).map_err(to_py_err)?
            };
            Py::new(py, PyBSplineCurve { obj })
        })
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("curves", curves)?;
    Ok(d)
}

/// A closed B-spline fitted to planar samples (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (points, segments = None, tol = None, smooth = 0.0, ordered = None))]
pub fn fit_curve_2d<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    segments: Option<usize>,
    tol: Option<f64>,
    smooth: f64,
    ordered: Option<bool>,
) -> PyResult<Bound<'py, PyDict>> {
    let pts = points2(points, "points")?;
    let opts = options(segments, tol, smooth, ordered);
    let f = detach(py, || fit::fit_closed_curve(&pts, &opts))?.map_err(to_py_err)?;
    fit_dict(py, f)
}

/// Open B-splines fitted to the arcs of one occluded contour (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (arcs, segments = None, tol = None, smooth = 0.0))]
pub fn fit_open_curves_2d<'py>(
    py: Python<'py>,
    arcs: Vec<Bound<'py, PyAny>>,
    segments: Option<usize>,
    tol: Option<f64>,
    smooth: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let pieces = arcs
        .iter()
        .enumerate()
        .map(|(k, a)| points2(a, &format!("arc {k}")))
        .collect::<PyResult<Vec<_>>>()?;
    let opts = options(segments, tol, smooth, None);
    let f = detach(py, || fit::fit_open_pieces(&pieces, &opts))?.map_err(to_py_err)?;
    fit_dict(py, f)
}

/// The outer contour of a mask by marching squares (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (mask, pixel_size = 1.0))]
pub fn contour_from_mask<'py>(
    py: Python<'py>,
    mask: PyReadonlyArray2<'py, f64>,
    pixel_size: f64,
) -> PyResult<(Bound<'py, numpy::PyArray2<f64>>, usize)> {
    let shape = mask.shape().to_vec();
    let values: Vec<f64> = mask.as_array().iter().copied().collect();
    let c = detach(py, || {
        fit::contour_from_mask(&values, shape[0], shape[1], pixel_size)
    })?
    .map_err(to_py_err)?;
    Ok((rows(py, &c.points), c.loops))
}

fn surface_fit_dict<'py, O>(
    py: Python<'py>,
    f: &SurfaceFit<O>,
    object: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let r = f.pose.rotation;
    let rot: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)]));
    d.set_item("rotation", rot)?;
    d.set_item("translation", arr(&f.pose.translation))?;
    d.set_item("hausdorff", f.errors.hausdorff)?;
    d.set_item("rms", f.errors.rms)?;
    d.set_item("chamfer", f.errors.chamfer)?;
    d.set_item("diagonal", f.errors.diagonal)?;
    d.set_item("coverage", f.coverage)?;
    d.set_item("inliers", f.inliers.clone())?;
    d.set_item("warnings", f.warnings.clone())?;
    d.set_item("object", object)?;
    Ok(d)
}

/// A superquadric with its pose fitted to a 3-D cloud (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (points, outlier_ratio = 0.1, symmetry = "off"))]
pub fn fit_superquadric_3d<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    outlier_ratio: f64,
    symmetry: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let symmetry = match symmetry {
        "off" => Symmetry::Off,
        "on" => Symmetry::On,
        "auto" => Symmetry::Auto,
        other => {
            return Err(to_py_err(format!(
                "symmetry must be 'off', 'on' or 'auto', got {other:?}"
            )))
        }
    };
    let pts = points_d::<3>(points, "points")?;
    let opts = SuperquadricFitOptions {
        outlier_ratio,
        symmetry,
    };
    let f = py
        .detach(|| fit::fit_superquadric(&pts, &opts))
        .map_err(to_py_err)?;
    let obj = Py::new(
        py,
        PySuperquadric {
            surf: f.object.clone(),
        },
    )?;
    surface_fit_dict(py, &f, obj.into_bound(py).into_any())
}

/// A spherical product with its pose fitted to a 3-D cloud (see `_native.pyi`).
#[pyfunction]
#[pyo3(signature = (points, m = 6, n = 8, axis = None))]
pub fn fit_spherical_product_3d<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    m: usize,
    n: usize,
    axis: Option<(f64, f64, f64)>,
) -> PyResult<Bound<'py, PyDict>> {
    let pts = points_d::<3>(points, "points")?;
    let opts = ProductFitOptions {
        m,
        n,
        axis: axis.map(|(x, y, z)| Vector3::new(x, y, z)),
    };
    let f = py
        .detach(|| fit::fit_spherical_product(&pts, &opts))
        .map_err(to_py_err)?;
    let obj = Py::new(
        py,
        PySphericalProduct {
            surf: f.object.clone(),
        },
    )?;
    surface_fit_dict(py, &f, obj.into_bound(py).into_any())
}

/// Any object as a polygon (planar) or a triangle mesh (surfaces) within `tol` of it, with the
/// proven bound (see `_native.pyi`).
#[pyfunction]
pub fn tessellate<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let mesh = if let Ok(s) = obj.cast::<PySphericalProduct>() {
        let s = s.get().surf.clone();
        Some(py.detach(|| s.tessellate(tol)).map_err(to_py_err)?)
    } else if let Ok(s) = obj.cast::<PySuperquadric>() {
        let s = s.get().surf.clone();
        Some(py.detach(|| s.tessellate(tol)).map_err(to_py_err)?)
    } else {
        None
    };
    if let Some(m) = mesh {
        d.set_item("vertices", rows(py, &m.vertices))?;
        d.set_item("triangles", m.triangles.clone())?;
        d.set_item("error_bound", m.error_bound)?;
        return Ok(d);
    }
    let c = obj.cast::<PyBSplineCurve>().map_err(|_| {
        to_py_err("tessellate: expected a BSplineCurve, SphericalProduct or Superquadric")
    })?;
    let o = c.get().obj.clone();
    let poly = py.detach(|| o.tessellate(tol)).map_err(to_py_err)?;
    d.set_item("vertices", rows(py, &poly.vertices))?;
    d.set_item("error_bound", poly.error_bound)?;
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(fit_superquadric_3d, m)?)?;
    m.add_function(wrap_pyfunction!(fit_spherical_product_3d, m)?)?;
    m.add_function(wrap_pyfunction!(tessellate, m)?)?;
    m.add_function(wrap_pyfunction!(fit_curve_2d, m)?)?;
    m.add_function(wrap_pyfunction!(fit_open_curves_2d, m)?)?;
    m.add_function(wrap_pyfunction!(contour_from_mask, m)?)?;
    Ok(())
}
