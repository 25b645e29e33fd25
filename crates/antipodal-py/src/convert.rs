//! Conversions between numpy / Python values and the core's nalgebra types, shared by every
//! binding module.
use antipodal::GraspError;
use nalgebra::{SVector, Vector2};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;

use crate::to_py_err;

/// An `(n, 2)` float array as planar points; `name` names the argument in the error.
pub(crate) fn points2(points: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Vector2<f64>>> {
    points_d::<2>(points, name)
}

/// An `(n, D)` float array as points; `name` names the argument in the error.
pub(crate) fn points_d<const D: usize>(
    points: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<Vec<SVector<f64, D>>> {
    let arr: numpy::PyReadonlyArrayDyn<'_, f64> = points
        .extract()
        .map_err(|_| to_py_err(format!("{name} must be an (n, {D}) array of floats")))?;
    let shape = arr.shape().to_vec();
    if shape.len() != 2 {
        return Err(to_py_err(format!(
            "{name} must have shape (n, {D}), got {shape:?}"
        )));
    }
    if shape[1] != D {
        return Err(to_py_err(GraspError::WrongDimension {
            expected: D,
            got: shape[1],
        }));
    }
    let a = arr.as_array();
    Ok((0..shape[0])
        .map(|i| SVector::from_fn(|c, _| a[[i, c]]))
        .collect())
}

/// A float or a 1-D float array as a list of parameters.
pub(crate) fn params(u: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    if let Ok(x) = u.extract::<f64>() {
        return Ok(vec![x]);
    }
    let arr: PyReadonlyArray1<'_, f64> = u
        .extract()
        .map_err(|_| to_py_err("parameters must be a float or a 1-D array of floats"))?;
    Ok(arr.as_array().to_vec())
}

/// Vectors as the rows of a `(k, D)` numpy array.
pub(crate) fn rows<'py, const D: usize>(
    py: Python<'py>,
    rows: &[SVector<f64, D>],
) -> Bound<'py, PyArray2<f64>> {
    let mut a = Array2::<f64>::zeros((rows.len(), D));
    for (i, r) in rows.iter().enumerate() {
        for c in 0..D {
            a[[i, c]] = r[c];
        }
    }
    a.into_pyarray(py)
}

/// A vector as a plain array (a Python list once converted).
pub(crate) fn arr<const D: usize>(v: &SVector<f64, D>) -> [f64; D] {
    std::array::from_fn(|c| v[c])
}

/// Any core result as Python data, through its serde form (pythonize): structs become dicts,
/// sequences lists, `None` None; the one path from Rust results to Python.
pub(crate) fn to_py<'py, T: Serialize + ?Sized>(
    py: Python<'py>,
    v: &T,
) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, v).map_err(to_py_err)
}

/// A core result that serializes to a map, as a dict (to which a binding may add its timing).
pub(crate) fn to_dict<'py, T: Serialize + ?Sized>(
    py: Python<'py>,
    v: &T,
) -> PyResult<Bound<'py, PyDict>> {
    Ok(to_py(py, v)?.cast_into::<PyDict>()?)
}

/// A search result (2-D or 3-D) as a dict, its serde form, with the elapsed time (`elapsed_s`).
pub(crate) fn result_dict<'py, T: Serialize + ?Sized>(
    py: Python<'py>,
    r: &T,
    elapsed: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let d = to_dict(py, r)?;
    d.set_item("elapsed_s", elapsed)?;
    Ok(d)
}
