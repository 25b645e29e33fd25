//! Bindings of the `tactile` crate (exposed to Python through `antipodal.tactile`).
use pyo3::prelude::*;

pub(crate) fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
