//! The one place where library errors and panics become Python exceptions.
//!
//! The exception classes live in `softlub/_errors.py` (so that
//! `ParameterError` can be both a `SoftlubError` and a `ValueError`); this
//! module instantiates them with the library's message and fields.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Build an exception of class `name` from `softlub._errors` with message
/// `msg` and keyword attributes `attrs`.
fn raise(py: Python<'_>, name: &str, msg: String, attrs: &[(&str, Py<PyAny>)]) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py.import("softlub._errors")?.getattr(name)?;
        let kw = PyDict::new(py);
        for (k, v) in attrs {
            kw.set_item(*k, v.bind(py))?;
        }
        let exc = cls.call((msg.clone(),), Some(&kw))?;
        Ok(PyErr::from_value(exc))
    };
    build().unwrap_or_else(|e| e)
}

fn obj<'py, T: IntoPyObject<'py>>(py: Python<'py>, v: T) -> Py<PyAny> {
    pyo3::IntoPyObjectExt::into_py_any(v, py).unwrap_or_else(|_| py.None())
}

/// The Python exception for a library error.
///
/// `InvalidParameter` becomes `ParameterError(ValueError)` with `.field`,
/// `.value`, `.allowed`; bad or missing input `InputError(ValueError)`;
/// integrator and Newton failures `SolverError(RuntimeError)`.
pub fn to_py(py: Python<'_>, e: &softlub::Error) -> PyErr {
    use softlub::Error as E;
    let msg = e.to_string();
    match e {
        E::InvalidParameter {
            field,
            value,
            allowed,
        } => raise(
            py,
            "ParameterError",
            msg,
            &[
                ("field", obj(py, *field)),
                ("value", obj(py, *value)),
                ("allowed", obj(py, *allowed)),
            ],
        ),
        E::Missing { field, .. } | E::UnknownChoice { field, .. } => {
            raise(py, "InputError", msg, &[("field", obj(py, *field))])
        }
        E::Parse { key, .. } if !key.is_empty() => {
            raise(py, "InputError", msg, &[("field", obj(py, key.as_str()))])
        }
        E::Parse { .. } | E::Inconsistent(_) | E::Setup(_) => raise(py, "InputError", msg, &[]),
        E::Io { path, .. } | E::Busy { path, .. } => {
            raise(py, "FileError", msg, &[("path", obj(py, path.as_str()))])
        }
        E::Store(_) => raise(py, "FileError", msg, &[]),
        E::StepSizeTooSmall { t, .. } | E::TooManySteps { t, .. } | E::SolverFailed { t, .. } => {
            raise(py, "SolverError", msg, &[("t", obj(py, *t))])
        }
        E::NoConvergence { .. } => raise(py, "SolverError", msg, &[]),
        _ => raise(py, "SoftlubError", msg, &[]),
    }
}

/// An `InputError` with a message (bad keyword value, bad argument).
pub fn input(py: Python<'_>, msg: impl Into<String>) -> PyErr {
    raise(py, "InputError", msg.into(), &[])
}

/// A Python `TypeError` (unknown keyword, wrong type of a keyword value).
pub fn type_error(msg: impl Into<String>) -> PyErr {
    pyo3::exceptions::PyTypeError::new_err(msg.into())
}

/// Text of a panic payload.
fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".to_string()
    }
}

/// Run `f` without the GIL (other Python threads run meanwhile), turning a
/// library error into its exception and a panic into `InternalError`.
pub fn detached<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> softlub::Result<T> + Send,
) -> PyResult<T> {
    let r = py.detach(|| catch_unwind(AssertUnwindSafe(f)));
    settle(py, r)
}

/// Run `f` (holding the GIL), mapping errors and panics as [`detached`] does.
pub fn guarded<T>(py: Python<'_>, f: impl FnOnce() -> softlub::Result<T>) -> PyResult<T> {
    let r = catch_unwind(AssertUnwindSafe(f));
    settle(py, r)
}

/// As [`guarded`], for input read from the file `path` (when given): a
/// parse error's message starts with the path, as on the command line.
pub fn guarded_in<T>(
    py: Python<'_>,
    path: Option<&str>,
    f: impl FnOnce() -> softlub::Result<T>,
) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Err(e @ softlub::Error::Parse { .. })) if path.is_some() => {
            let key = e.field().unwrap_or_default().to_string();
            let msg = format!("{}: {e}", path.unwrap_or_default());
            let field = if key.is_empty() {
                py.None()
            } else {
                obj(py, key)
            };
            Err(raise(py, "InputError", msg, &[("field", field)]))
        }
        r => settle(py, r),
    }
}

fn settle<T>(py: Python<'_>, r: std::thread::Result<softlub::Result<T>>) -> PyResult<T> {
    match r {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(to_py(py, &e)),
        Err(p) => Err(internal(py, &panic_text(p.as_ref()))),
    }
}

/// `InternalError`: a bug in softlub (a caught panic), never a Python abort.
pub fn internal(py: Python<'_>, what: &str) -> PyErr {
    let e = raise(
        py,
        "InternalError",
        format!("internal error in softlub (please report): {what}"),
        &[],
    );
    if e.is_instance_of::<pyo3::exceptions::PyException>(py) {
        e
    } else {
        PyRuntimeError::new_err(format!("internal error in softlub: {what}"))
    }
}
