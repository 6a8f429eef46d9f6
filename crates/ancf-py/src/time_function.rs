//! `ancf.TimeFunction`: scalar functions of time (constant, harmonic, polynomial, table) for
//! the right-hand sides of constraints, and the conversion of "a number or a TimeFunction".

use ancf_core::TimeFunction;
use pyo3::prelude::*;

use crate::error::{input_error, IntoPy};

/// A scalar function of time for constraint right-hand sides.
#[pyclass(name = "TimeFunction", module = "ancf._ancf", frozen)]
pub struct PyTimeFunction {
    pub inner: TimeFunction,
}

/// `obj` as a time function: an `ancf.TimeFunction` or a number (a constant); `name` names the
/// argument in the error.
pub fn time_function_from(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<TimeFunction> {
    if let Ok(tf) = obj.cast::<PyTimeFunction>() {
        return Ok(tf.get().inner.clone());
    }
    let v = obj.extract::<f64>().map_err(|_| {
        input_error(
            py,
            format!("{name} must be a number or an ancf.TimeFunction"),
        )
    })?;
    Ok(TimeFunction::Constant(v))
}

#[pymethods]
impl PyTimeFunction {
    #[staticmethod]
    fn constant(value: f64) -> Self {
        Self {
            inner: TimeFunction::Constant(value),
        }
    }
    /// `offset + amplitude sin(omega t + phase)`
    #[staticmethod]
    #[pyo3(signature = (amplitude, omega, phase = 0.0, offset = 0.0))]
    fn harmonic(amplitude: f64, omega: f64, phase: f64, offset: f64) -> Self {
        Self {
            inner: TimeFunction::Harmonic {
                offset,
                amplitude,
                omega,
                phase,
            },
        }
    }
    /// `sum_k c[k] t^k`
    #[staticmethod]
    fn polynomial(coefficients: Vec<f64>) -> Self {
        Self {
            inner: TimeFunction::Polynomial(coefficients),
        }
    }
    /// Piecewise linear through (t, v).
    #[staticmethod]
    fn table(py: Python<'_>, t: Vec<f64>, v: Vec<f64>) -> PyResult<Self> {
        let f = TimeFunction::Table { t, v };
        f.validate().py(py)?;
        Ok(Self { inner: f })
    }
    /// (value, first derivative, second derivative) at t.
    fn __call__(&self, t: f64) -> (f64, f64, f64) {
        let v = self.inner.eval(t);
        (v[0], v[1], v[2])
    }
}
