//! Thin pyo3 bindings: the native module `antipodal._native`. No logic lives here: every function
//! converts its arguments, calls the Rust crates with the GIL released, and converts the result.
use pyo3::prelude::*;

mod batch;
mod control;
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

// A solver that failed on valid input (the conic solver of a certificate did not converge, or an
// internal error: a panic caught at the boundary). A `RuntimeError`, deliberately not an
// `AntipodalError`: the input was fine, correcting it is not the remedy.
pyo3::create_exception!(
    antipodal._native,
    SolverError,
    pyo3::exceptions::PyRuntimeError
);

/// Converts a Rust error into the Python exception of its class: a solver failure
/// (`GraspError::SolverFailed`) into `SolverError`, everything else into an `AntipodalError`
/// carrying its message.
pub(crate) fn to_py_err<E: std::fmt::Display + 'static>(e: E) -> PyErr {
    let any: &dyn std::any::Any = &e;
    if let Some(antipodal::GraspError::SolverFailed(_) | antipodal::GraspError::Internal(_)) =
        any.downcast_ref()
    {
        return SolverError::new_err(e.to_string());
    }
    AntipodalError::new_err(e.to_string())
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("AntipodalError", m.py().get_type::<AntipodalError>())?;
    m.add("SolverError", m.py().get_type::<SolverError>())?;
    m.add_function(wrap_pyfunction!(control::_panic_for_tests, m)?)?;
    curve::register(m)?;
    batch::register(m)?;
    tactile::register(m)?;
    surface::register(m)?;
    feasibility::register(m)?;
    feasibility3d::register(m)?;
    fit::register(m)?;
    Ok(())
}
