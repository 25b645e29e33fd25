//! Conversions between numpy / Python values and the core's nalgebra types, shared by every
//! binding module.
use antipodal::GraspError;
use nalgebra::{SVector, Vector2};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::to_py_err;

/// An `(n, 2)` float array as planar points; `name` names the argument in the error.
pub(crate) fn points2(points: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Vector2<f64>>> {
    let arr: numpy::PyReadonlyArrayDyn<'_, f64> = points
        .extract()
        .map_err(|_| to_py_err(format!("{name} must be an (n, 2) array of floats")))?;
    let shape = arr.shape().to_vec();
    if shape.len() != 2 {
        return Err(to_py_err(format!(
            "{name} must have shape (n, 2), got {shape:?}"
        )));
    }
    if shape[1] != 2 {
        return Err(to_py_err(GraspError::WrongDimension {
            expected: 2,
            got: shape[1],
        }));
    }
    let a = arr.as_array();
    Ok((0..shape[0])
        .map(|i| Vector2::new(a[[i, 0]], a[[i, 1]]))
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

/// The keys every critical point's dict has, 2-D (`D = 2`) or 3-D; each module adds its own.
pub(crate) struct PointKeys<'a, const D: usize> {
    pub params: &'a [f64],
    pub points: &'a [SVector<f64, D>; 2],
    pub normals: &'a [SVector<f64, D>; 2],
    pub energy: f64,
    pub width: f64,
    pub index: usize,
    pub kind: &'static str,
    pub grasp: Option<&'static str>,
    pub min_friction: f64,
    pub force_closure: bool,
    pub certified: bool,
    pub excluded: bool,
    pub residual: f64,
}

impl<const D: usize> PointKeys<'_, D> {
    /// A new dict holding these keys.
    pub(crate) fn dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("params", self.params.to_vec())?;
        d.set_item("points", self.points.iter().map(arr).collect::<Vec<_>>())?;
        d.set_item("normals", self.normals.iter().map(arr).collect::<Vec<_>>())?;
        d.set_item("energy", self.energy)?;
        d.set_item("width", self.width)?;
        d.set_item("index", self.index)?;
        d.set_item("kind", self.kind)?;
        d.set_item("grasp", self.grasp)?;
        d.set_item("min_friction", self.min_friction)?;
        d.set_item("force_closure", self.force_closure)?;
        d.set_item("certified", self.certified)?;
        d.set_item("excluded", self.excluded)?;
        d.set_item("residual", self.residual)?;
        Ok(d)
    }
}

/// The keys every result dict has, 2-D or 3-D; each module adds its own.
pub(crate) struct ResultKeys {
    pub certified: bool,
    pub morse_sum: i64,
    pub morse_expected: Option<i64>,
    pub global_max: Option<usize>,
    pub global_min: Option<usize>,
    pub elapsed: f64,
    pub threads: usize,
}

impl ResultKeys {
    /// A new dict holding these keys and the lists of critical points and families.
    pub(crate) fn dict<'py>(
        &self,
        py: Python<'py>,
        points: Bound<'py, PyList>,
        families: Bound<'py, PyList>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("certified", self.certified)?;
        d.set_item("morse_sum", self.morse_sum)?;
        d.set_item("morse_expected", self.morse_expected)?;
        d.set_item("critical_points", points)?;
        d.set_item("families", families)?;
        d.set_item("global_max", self.global_max)?;
        d.set_item("global_min", self.global_min)?;
        d.set_item("elapsed_s", self.elapsed)?;
        d.set_item("threads", self.threads)?;
        Ok(d)
    }
}
