//! `ancf.TimeFunction`: scalar functions of time (constant, harmonic, polynomial, table) for
//! the right-hand sides of constraints, and the conversion of "a number or a TimeFunction".

use ancf_core::TimeFunction;
use pyo3::prelude::*;

use crate::convert::{all_finite, args, finite};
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
    Ok(TimeFunction::Constant(finite(py, v, name)?))
}

#[pymethods]
impl PyTimeFunction {
    /// The constant `value`.
    #[staticmethod]
    fn constant(
        py: Python<'_>,
        #[pyo3(from_py_with = args::float::value)] value: f64,
    ) -> PyResult<Self> {
        Ok(Self {
            inner: TimeFunction::Constant(finite(py, value, "value")?),
        })
    }
    /// `offset + amplitude sin(omega t + phase)`
    #[staticmethod]
    #[pyo3(signature = (amplitude, omega, phase = 0.0, offset = 0.0))]
    fn harmonic(
        py: Python<'_>,
        #[pyo3(from_py_with = args::float::amplitude)] amplitude: f64,
        #[pyo3(from_py_with = args::float::omega)] omega: f64,
        #[pyo3(from_py_with = args::float::phase)] phase: f64,
        #[pyo3(from_py_with = args::float::offset)] offset: f64,
    ) -> PyResult<Self> {
        Ok(Self {
            inner: TimeFunction::Harmonic {
                offset: finite(py, offset, "offset")?,
                amplitude: finite(py, amplitude, "amplitude")?,
                omega: finite(py, omega, "omega")?,
                phase: finite(py, phase, "phase")?,
            },
        })
    }
    /// `sum_k c[k] t^k` with coefficients c (n,).
    #[staticmethod]
    fn polynomial(
        py: Python<'_>,
        #[pyo3(from_py_with = args::floats::coefficients)] coefficients: Vec<f64>,
    ) -> PyResult<Self> {
        all_finite(py, &coefficients, &[coefficients.len()], "coefficients")?;
        Ok(Self {
            inner: TimeFunction::Polynomial(coefficients),
        })
    }
    /// Piecewise linear through the points (t[i], v[i]); t (n,) strictly increasing, v (n,).
    #[staticmethod]
    fn table(
        py: Python<'_>,
        #[pyo3(from_py_with = args::floats::t)] t: Vec<f64>,
        #[pyo3(from_py_with = args::floats::v)] v: Vec<f64>,
    ) -> PyResult<Self> {
        all_finite(py, &t, &[t.len()], "t")?;
        all_finite(py, &v, &[v.len()], "v")?;
        let f = TimeFunction::Table { t, v };
        f.validate().py(py)?;
        Ok(Self { inner: f })
    }
    /// (value, first derivative, second derivative) at time t.
    fn __call__(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = args::float::t)] t: f64,
    ) -> PyResult<(f64, f64, f64)> {
        let v = self.inner.eval(finite(py, t, "t")?);
        Ok((v[0], v[1], v[2]))
    }
}
