//! How the bindings run native work: with the GIL released, never letting a panic cross into
//! Python, and (for long calls) under the caller's control.
//!
//! - [`detach`]: `py.detach(f)` with any panic of `f` turned into a [`SolverError`] (an internal
//!   failure, not the caller's fault) instead of pyo3's `PanicException`, which derives from
//!   `BaseException` and escapes `except Exception`.
//! - [`controlled`]: for the long calls (2-D and 3-D searches, planning, the tactile Monte
//!   Carlo). The work runs on a worker thread with the GIL released while the calling thread
//!   wakes every [`POLL`]: it takes the GIL, checks for signals (`py.check_signals()`: Ctrl-C
//!   sets the call's cancellation flag, waits for the workers to stop at their next box, start
//!   or scenario, and raises `KeyboardInterrupt`) and reports progress to an optional Python
//!   callable `progress(done, total)` (an exception it raises cancels the call the same way).
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::time::Duration;

use antipodal::Control;
use pyo3::prelude::*;

use crate::{to_py_err, SolverError};

/// How often the calling thread looks for Ctrl-C and reports progress.
pub(crate) const POLL: Duration = Duration::from_millis(50);

/// The error of a caught panic: a [`SolverError`] carrying the panic's message.
fn panic_err(payload: Box<dyn std::any::Any + Send>) -> PyErr {
    let msg = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into());
    SolverError::new_err(format!(
        "internal error in the native module (a bug: please report it with the input that \
         caused it): {msg}"
    ))
}

/// `py.detach(f)`, a panic of `f` raised as [`SolverError`].
pub(crate) fn detach<T: Send>(py: Python<'_>, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| catch_unwind(AssertUnwindSafe(f)))
        .map_err(panic_err)
}

/// Runs `f(control)` with the GIL released under the caller's control (see the module notes):
/// Ctrl-C or an exception of `progress` cancels the control, waits for `f` to return and raises
/// that exception; a panic of `f` is a [`SolverError`]; `progress(done, total)` is called about
/// every [`POLL`] while the counters move, and once at the end.
pub(crate) fn controlled<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    f: impl FnOnce(&Control) -> T + Send,
) -> PyResult<T> {
    let control = Control::new();
    let callback = progress.map(|p| p.clone().unbind());
    let ctl = &control;
    let cb = callback.as_ref();
    let (out, pending) = py.detach(move || {
        std::thread::scope(|s| {
            let (tx, rx) = channel();
            s.spawn(move || {
                let _ = tx.send(catch_unwind(AssertUnwindSafe(|| f(ctl))));
            });
            let mut pending: Option<PyErr> = None;
            let mut last = (u64::MAX, u64::MAX);
            loop {
                match rx.recv_timeout(POLL) {
                    Ok(out) => return (out, pending),
                    Err(RecvTimeoutError::Disconnected) => {
                        let lost: Box<dyn std::any::Any + Send> =
                            Box::new("the worker thread ended without an answer");
                        return (Err(lost), pending);
                    }
                    Err(RecvTimeoutError::Timeout) if pending.is_none() => {
                        pending = Python::attach(|py| {
                            py.check_signals()?;
                            report(py, cb, ctl, &mut last)
                        })
                        .err();
                        if pending.is_some() {
                            ctl.cancel();
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                }
            }
        })
    });
    if let Some(e) = pending {
        return Err(e);
    }
    let out = out.map_err(panic_err)?;
    report(py, cb, &control, &mut (u64::MAX, u64::MAX))?;
    Ok(out)
}

/// Calls `progress(done, total)` when the counters moved since `last`.
fn report(
    py: Python<'_>,
    progress: Option<&Py<PyAny>>,
    control: &Control,
    last: &mut (u64, u64),
) -> PyResult<()> {
    let Some(cb) = progress else { return Ok(()) };
    let now = control.progress();
    if now != *last {
        *last = now;
        cb.call1(py, now)?;
    }
    Ok(())
}

/// A `time_limit` in seconds as a duration: `None`, or finite and > 0.
pub(crate) fn time_limit(seconds: Option<f64>) -> PyResult<Option<Duration>> {
    let Some(t) = seconds else { return Ok(None) };
    if !(t.is_finite() && t > 0.0) {
        return Err(to_py_err(format!(
            "time_limit must be a finite number of seconds > 0, got {t}"
        )));
    }
    Duration::try_from_secs_f64(t)
        .map(Some)
        .map_err(|e| to_py_err(format!("time_limit: {e}")))
}

/// A test hook: panics inside native work run by [`detach`] (`_native._panic_for_tests`), so
/// that the tests see what a panic becomes.
#[pyfunction]
pub(crate) fn _panic_for_tests(
    py: Python<'_>,
    message: String,
    controlled_call: bool,
) -> PyResult<()> {
    if controlled_call {
        controlled(py, None, |_| -> () { panic!("{message}") })
    } else {
        detach(py, || -> () { panic!("{message}") })
    }
}
