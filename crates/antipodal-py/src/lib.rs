//! Thin pyo3 bindings: the native module `antipodal._native`. No logic lives here: every function
//! converts its arguments, calls the Rust crates with the GIL released, and converts the result.
use pyo3::prelude::*;

mod convert;
mod curve;
mod feasibility;
mod feasibility3d;
mod fit;
mod surface;
mod tactile;

// Base class of every error raised by the native module; a subclass of `ValueError`. Its module is
// the importable `antipodal._native`, so that the errors pickle (batches, Dask workers).
pyo3::create_exception!(
    antipodal._native,
    AntipodalError,
    pyo3::exceptions::PyValueError
);

/// Converts any Rust error into an `AntipodalError` carrying its message.
pub(crate) fn to_py_err<E: std::fmt::Display>(e: E) -> PyErr {
    AntipodalError::new_err(e.to_string())
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("AntipodalError", m.py().get_type::<AntipodalError>())?;
    curve::register(m)?;
    tactile::register(m)?;
    surface::register(m)?;
    feasibility::register(m)?;
    feasibility3d::register(m)?;
    fit::register(m)?;
    Ok(())
}
