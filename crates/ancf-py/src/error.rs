//! Core errors -> the Python exceptions of `ancf.errors` (defined in Python so they can derive
//! from both `ancf.AncfError` and the matching builtin, e.g. `InputError(AncfError, ValueError)`).

use ancf_core::AncfError;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

fn raise(py: Python<'_>, class: &str, msg: String) -> PyErr {
    let made = py
        .import("ancf.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|c| c.call1((msg.clone(),)));
    match made {
        Ok(exc) => PyErr::from_value(exc),
        Err(_) => PyRuntimeError::new_err(msg),
    }
}

/// A Python exception for a core error.
pub fn to_py(py: Python<'_>, e: AncfError) -> PyErr {
    let msg = e.to_string();
    let class = match e {
        AncfError::Input(_) => "InputError",
        AncfError::Mesh(_) => "MeshError",
        AncfError::Material(_) => "MaterialError",
        AncfError::Scene(_) => "SceneError",
        AncfError::Convergence(_) => "ConvergenceError",
        AncfError::Linear(_) => "LinearSolverError",
        AncfError::Interrupted(_) => "RunInterrupted",
    };
    raise(py, class, msg)
}

/// An `InputError` raised by the conversion layer.
pub fn input_error(py: Python<'_>, msg: String) -> PyErr {
    raise(py, "InputError", format!("invalid input: {msg}"))
}

/// `Result<T, AncfError>` -> `PyResult<T>`.
pub trait IntoPy<T> {
    fn py(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> IntoPy<T> for Result<T, AncfError> {
    fn py(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| to_py(py, e))
    }
}

/// A core input error about the argument `arg`, with the argument named in the message
/// (`clamped_nodes: node 99 does not exist ...`); other errors pass through.
pub fn named(arg: &str, e: AncfError) -> AncfError {
    match e {
        AncfError::Input(m) => AncfError::Input(format!("{arg}: {m}")),
        other => other,
    }
}
