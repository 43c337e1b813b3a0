//! Errors across the boundary: every core error becomes a Python exception whose message
//! names the field and the value; a planner parameter's is an `mtrrt.ParameterError`
//! carrying them; a Rust panic is an `InternalError`, never bad input.

use mtrrt_core::Error;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::time::{Duration, Instant};

pyo3::create_exception!(
    _core,
    InternalError,
    pyo3::exceptions::PyRuntimeError,
    "A bug in mtrrt's native core (a Rust panic), never bad input: please report it."
);

/// The Python exception of a core error: `mtrrt.errors.ParameterError(message, field,
/// value, planner)` for a planner parameter, else a `ValueError`.
pub fn value_error(e: Error) -> PyErr {
    let message = e.to_string();
    if let Error::Parameter {
        planner,
        field,
        value,
        ..
    } = e
    {
        return Python::with_gil(|py| {
            let made = py
                .import("mtrrt.errors")
                .and_then(|m| m.getattr("ParameterError"))
                .and_then(|cls| cls.call1((message.as_str(), field, value, planner)));
            match made {
                Ok(exc) => PyErr::from_value(exc),
                Err(import_error) => import_error,
            }
        });
    }
    PyValueError::new_err(message)
}

/// An `mtrrt.ProblemError` (a ValueError) with `message`: bad start or goal values.
pub fn problem_error(message: String) -> PyErr {
    Python::with_gil(|py| {
        let made = py
            .import("mtrrt.problem")
            .and_then(|m| m.getattr("ProblemError"))
            .and_then(|cls| cls.call1((message,)));
        match made {
            Ok(exc) => PyErr::from_value(exc),
            Err(import_error) => import_error,
        }
    })
}

/// Runs `f`, turning a Rust panic into `InternalError`: the one place the bindings
/// catch panics, so none reaches Python as a PanicException (or as bad input).
pub fn guarded<T>(what: &str, f: impl FnOnce() -> T) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).map_err(|payload| {
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        InternalError::new_err(format!(
            "internal error in {what}: {msg} (a bug in mtrrt, please report it)"
        ))
    })
}

/// A cancel hook for long native calls without the GIL: every ~50 ms it takes the GIL
/// and checks for signals; a pending KeyboardInterrupt is kept in `interrupt`.
pub fn signal_poller(interrupt: &mut Option<PyErr>) -> impl FnMut() -> bool + '_ {
    let mut last = Instant::now();
    move || {
        if last.elapsed() < Duration::from_millis(50) {
            return false;
        }
        last = Instant::now();
        match Python::with_gil(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                *interrupt = Some(e);
                true
            }
        }
    }
}

/// Runs `f` without the GIL, with a cancel hook tied to Ctrl-C and panics caught: a
/// KeyboardInterrupt raised meanwhile wins over `f`'s own result.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    what: &str,
    f: impl FnOnce(&mut dyn FnMut() -> bool) -> T + Send,
) -> PyResult<T> {
    let mut interrupt: Option<PyErr> = None;
    let out = py.allow_threads(|| {
        let mut cancel = signal_poller(&mut interrupt);
        guarded(what, || f(&mut cancel))
    });
    match interrupt {
        Some(e) => Err(e),
        None => out,
    }
}
