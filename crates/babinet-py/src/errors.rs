//! Engine errors → Python exceptions, and the guard that keeps panics from crossing the FFI.

use babinet::Error;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

pyo3::create_exception!(
    _babinet,
    SceneError,
    pyo3::exceptions::PyValueError,
    "A malformed scene or mesh file; the message starts with `file:line:column in element`. \
     Attributes: file, line, column, element (line/column 0 when unknown)."
);

/// Converts an engine error: located parse errors → `SceneError` (with `file`, `line`, `column`,
/// `element` attributes), I/O → `OSError` (`FileNotFoundError` for missing files), invalid values
/// → `ValueError`.
pub fn to_py(py: Python<'_>, e: Error) -> PyErr {
    let message = e.to_string();
    match e {
        Error::Parse { location, .. } => {
            let err = SceneError::new_err(message);
            let value = err.value(py);
            let file = location.file.display().to_string();
            // Attribute assignment on a fresh exception instance cannot fail in practice; a
            // failure would only lose the extra attributes, never the error itself.
            let _ = value.setattr("file", file);
            let _ = value.setattr("line", location.line);
            let _ = value.setattr("column", location.column);
            let _ = value.setattr("element", location.element);
            err
        }
        Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(message)
        }
        Error::Io { .. } => PyOSError::new_err(message),
        Error::Invalid { .. } => PyValueError::new_err(message),
    }
}

/// Message of a caught panic payload.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// Runs engine code, catching a panic (an engine bug) as `Err(message)`; usable without the GIL.
pub fn catch<T>(f: impl FnOnce() -> babinet::Result<T>) -> Result<babinet::Result<T>, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|p| panic_message(p.as_ref()))
}

/// Converts the outcome of [`catch`]: engine errors to their Python exceptions, a panic to
/// `RuntimeError`, so nothing unwinds into the interpreter.
pub fn convert<T>(py: Python<'_>, r: Result<babinet::Result<T>, String>) -> PyResult<T> {
    match r {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(to_py(py, e)),
        Err(m) => Err(PyRuntimeError::new_err(format!(
            "internal error in the babinet engine: {m}"
        ))),
    }
}

/// [`catch`] then [`convert`], with the GIL held.
pub fn guarded<T>(py: Python<'_>, f: impl FnOnce() -> babinet::Result<T>) -> PyResult<T> {
    convert(py, catch(f))
}
