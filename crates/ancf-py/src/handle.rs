//! The compiled model's handle: the class `ancf._ancf.Model` (its methods in model.rs) and the
//! conversion of a model argument, which the constraint builder's part calls also take.

use ancf_core::Model;
use pyo3::prelude::*;
use std::sync::Arc;

/// A mesh with a material (`ancf.Model` wraps it and returns scipy matrices).
#[pyclass(name = "Model", module = "ancf._ancf", frozen)]
pub struct PyModel {
    pub(crate) inner: Arc<Model>,
}

/// `obj` as a compiled model: an `ancf._ancf.Model` or an `ancf.Model` (its `_inner`); a
/// `TypeError` naming `what` otherwise.
pub(crate) fn model_of(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Arc<Model>> {
    let found = match obj.cast::<PyModel>() {
        Ok(m) => Some(m.get().inner.clone()),
        Err(_) => obj
            .getattr("_inner")
            .ok()
            .and_then(|i| i.cast::<PyModel>().ok().map(|m| m.get().inner.clone())),
    };
    found.ok_or_else(|| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "{what} must be an ancf.Model, got {}",
            obj.get_type()
                .name()
                .map_or_else(|_| "?".into(), |n| n.to_string())
        ))
    })
}
