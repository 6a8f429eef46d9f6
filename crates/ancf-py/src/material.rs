//! `ancf.SaintVenantKirchhoff` and `ancf.NeoHookean`: the hyperelastic solids (with optional
//! Kelvin-Voigt damping), their stress and energy density at a deformation gradient.

use ancf_core::{Material, NeoHookean, SaintVenantKirchhoff};
use numpy::PyArray2;
use pyo3::prelude::*;
use std::sync::Arc;

use crate::convert::{from_matrix3, matrix3};
use crate::error::{input_error, IntoPy};

macro_rules! material_class {
    ($py:ident, $name:literal, $core:ty) => {
        #[doc = concat!("`ancf.", $name, "(young_modulus, poisson_ratio, density, damping=0.0)`; `damping` is the Kelvin-Voigt retardation time (s)")]
        #[pyclass(name = $name, module = "ancf._ancf", frozen)]
        pub struct $py {
            pub inner: Arc<$core>,
        }
        #[pymethods]
        impl $py {
            #[new]
            #[pyo3(signature = (young_modulus, poisson_ratio, density, damping = 0.0))]
            fn new(
                py: Python<'_>,
                young_modulus: f64,
                poisson_ratio: f64,
                density: f64,
                damping: f64,
            ) -> PyResult<Self> {
                // the core checks the constants (MaterialError naming each, NaN included)
                Ok(Self {
                    inner: Arc::new(
                        <$core>::new(young_modulus, poisson_ratio, density)
                            .and_then(|m| m.with_damping(damping))
                            .py(py)?,
                    ),
                })
            }
            /// Kelvin-Voigt retardation time (s).
            #[getter]
            fn damping(&self) -> f64 {
                self.inner.damping
            }
            /// Young's modulus (Pa).
            #[getter]
            fn young_modulus(&self) -> f64 {
                self.inner.young_modulus
            }
            /// Poisson's ratio.
            #[getter]
            fn poisson_ratio(&self) -> f64 {
                self.inner.poisson_ratio
            }
            /// Density (kg/m^3).
            #[getter]
            fn density(&self) -> f64 {
                self.inner.density
            }
            /// Second Piola-Kirchhoff stress (3, 3) at deformation gradient F (3, 3).
            #[allow(non_snake_case)]
            #[pyo3(signature = (F))]
            fn second_pk<'py>(
                &self,
                py: Python<'py>,
                F: &Bound<'py, PyAny>,
            ) -> PyResult<Bound<'py, PyArray2<f64>>> {
                let f = matrix3(py, F, "F")?;
                let s = self.inner.second_pk(&f, &nalgebra::Matrix3::zeros());
                Ok(from_matrix3(py, &s))
            }
            /// Strain energy density W(F) (J/m^3) at deformation gradient F (3, 3).
            #[allow(non_snake_case)]
            #[pyo3(signature = (F))]
            fn energy_density(&self, py: Python<'_>, F: &Bound<'_, PyAny>) -> PyResult<f64> {
                Ok(self.inner.energy_density(&matrix3(py, F, "F")?))
            }
            fn __repr__(&self) -> String {
                format!(
                    "{}(young_modulus={}, poisson_ratio={}, density={})",
                    $name, self.inner.young_modulus, self.inner.poisson_ratio, self.inner.density
                )
            }
        }
    };
}

material_class!(PySvk, "SaintVenantKirchhoff", SaintVenantKirchhoff);
material_class!(PyNeoHookean, "NeoHookean", NeoHookean);

/// The core material behind a Python material object.
pub fn material_from(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Arc<dyn Material>> {
    if let Ok(m) = obj.cast::<PySvk>() {
        return Ok(m.get().inner.clone());
    }
    if let Ok(m) = obj.cast::<PyNeoHookean>() {
        return Ok(m.get().inner.clone());
    }
    Err(input_error(
        py,
        "material must be ancf.SaintVenantKirchhoff or ancf.NeoHookean".into(),
    ))
}
