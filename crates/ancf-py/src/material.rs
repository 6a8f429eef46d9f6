//! `ancf.Material(model, **params)`: any registered law by its scene name, its keyword
//! arguments the scene's `[material]` fields (the same parser, so a new law needs no binding);
//! `ancf.SaintVenantKirchhoff` and `ancf.NeoHookean`: the hyperelastic solids (with optional
//! Kelvin-Voigt damping), and `ancf.NewtonianFluid`: their stress at a deformation gradient and
//! its rate, and the energy density.

use ancf_core::material::MaterialSpec;
use ancf_core::{Material, NeoHookean, NewtonianFluid, SaintVenantKirchhoff};
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyInt, PyString};
use std::sync::Arc;

use crate::convert::{args, from_matrix3, matrix3};
use crate::error::{input_error, IntoPy};

macro_rules! material_class {
    ($py:ident, $name:literal, $core:ty, $variant:ident) => {
        #[doc = concat!("`ancf.", $name, "(young_modulus, poisson_ratio, density, damping=0.0)`; `damping` is the Kelvin-Voigt retardation time (s); an `ancf.Material`")]
        #[pyclass(name = $name, module = "ancf._ancf", frozen, extends = PyMaterial)]
        pub struct $py {
            pub inner: Arc<$core>,
        }
        #[pymethods]
        impl $py {
            #[new]
            #[pyo3(signature = (young_modulus, poisson_ratio, density, damping = 0.0))]
            fn new(
                py: Python<'_>,
                #[pyo3(from_py_with = args::float::young_modulus)]
                young_modulus: f64,
                #[pyo3(from_py_with = args::float::poisson_ratio)]
                poisson_ratio: f64,
                #[pyo3(from_py_with = args::float::density)]
                density: f64,
                #[pyo3(from_py_with = args::float::damping)]
                damping: f64,
            ) -> PyResult<PyClassInitializer<Self>> {
                // the core checks the constants (MaterialError naming each, NaN included)
                let law = Arc::new(
                    <$core>::new(young_modulus, poisson_ratio, density)
                        .and_then(|m| m.with_damping(damping))
                        .py(py)?,
                );
                let spec = MaterialSpec::$variant(ancf_core::material::ElasticParams {
                    young_modulus,
                    poisson_ratio,
                    density,
                    damping,
                });
                let base = PyMaterial {
                    spec,
                    inner: law.clone(),
                };
                Ok(PyClassInitializer::from(base).add_subclass(Self { inner: law }))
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
            fn __repr__(&self) -> String {
                format!(
                    "{}(young_modulus={}, poisson_ratio={}, density={})",
                    $name, self.inner.young_modulus, self.inner.poisson_ratio, self.inner.density
                )
            }
        }
    };
}

/// `ancf.Material(model, **params)`: the law `model` names (`"neo_hookean"`, ...) with the
/// scene's `[material]` fields as keyword arguments (a None argument is left unset). The base
/// of the named law classes (`ancf.NeoHookean`, ...), whose stress and energy methods are these.
#[pyclass(name = "Material", module = "ancf._ancf", frozen, subclass)]
pub struct PyMaterial {
    /// The spec as the scene parser read it.
    pub spec: MaterialSpec,
    /// The law built from it.
    pub inner: Arc<dyn Material>,
}

/// A keyword argument as the scene's TOML value (the error names the argument).
fn param_value(py: Python<'_>, name: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        if let Ok(n) = v.extract::<i64>() {
            return Ok(toml::Value::Integer(n));
        }
        // past i64: a float when it is one, else refused by name
        return match v.extract::<f64>() {
            Ok(x) if x.is_finite() => Ok(toml::Value::Float(x)),
            _ => Err(input_error(
                py,
                format!(
                    "{name} must be a finite number, got an integer of {} bits",
                    { v.call_method0("bit_length")?.extract::<u64>()? }
                ),
            )),
        };
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    // floats, numpy scalars and other numbers: finite only
    if let Ok(x) = v.extract::<f64>() {
        if !x.is_finite() {
            return Err(input_error(
                py,
                format!("{name} must be a finite number, got {x}"),
            ));
        }
        return Ok(toml::Value::Float(x));
    }
    let ty = v.get_type().name()?;
    Err(input_error(
        py,
        format!("{name} must be a number or a string, got {ty}"),
    ))
}

#[pymethods]
impl PyMaterial {
    #[new]
    #[pyo3(signature = (model, **params))]
    fn new(
        py: Python<'_>,
        model: &Bound<'_, PyAny>,
        params: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut table = toml::Table::new();
        table.insert("model".into(), param_value(py, "model", model)?);
        for (k, v) in params.into_iter().flat_map(|d| d.iter()) {
            let k: String = k.extract()?;
            if !v.is_none() {
                let value = param_value(py, &k, &v)?;
                table.insert(k, value);
            }
        }
        let spec = MaterialSpec::from_value(toml::Value::Table(table), "")
            .map_err(|m| input_error(py, m))?;
        let inner = spec.build().py(py)?;
        Ok(Self { spec, inner })
    }
    /// The law's scene name (`"neo_hookean"`).
    #[getter]
    fn model(&self) -> &'static str {
        self.spec.kind().name()
    }
    /// The parameters as the scene would write them (defaults filled in, no `model`).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.spec.to_table() {
            match v {
                toml::Value::Float(x) => d.set_item(k, x)?,
                toml::Value::Integer(n) => d.set_item(k, n)?,
                toml::Value::Boolean(b) => d.set_item(k, b)?,
                toml::Value::String(s) if k != "model" => d.set_item(k, s)?,
                _ => {}
            }
        }
        Ok(d)
    }
    /// Mass density (kg/m^3).
    #[getter]
    fn density(&self) -> f64 {
        self.inner.density()
    }
    /// Second Piola-Kirchhoff stress (3, 3) at deformation gradient F (3, 3) and its rate
    /// F_dot (3, 3; default zero: the elastic stress).
    #[allow(non_snake_case)]
    #[pyo3(signature = (F, F_dot = None))]
    fn second_pk<'py>(
        &self,
        py: Python<'py>,
        F: &Bound<'py, PyAny>,
        F_dot: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        second_pk(py, self.inner.as_ref(), F, F_dot)
    }
    /// Strain energy density W(F) (J/m^3) at deformation gradient F (3, 3).
    #[allow(non_snake_case)]
    #[pyo3(signature = (F))]
    fn energy_density(&self, py: Python<'_>, F: &Bound<'_, PyAny>) -> PyResult<f64> {
        Ok(self.inner.energy_density(&matrix3(py, F, "F")?))
    }
    /// The pressure `-tr(sigma) / 3` (Pa) of the elastic stress at F (3, 3).
    #[allow(non_snake_case)]
    #[pyo3(signature = (F))]
    fn pressure(&self, py: Python<'_>, F: &Bound<'_, PyAny>) -> PyResult<f64> {
        Ok(self.inner.pressure(&matrix3(py, F, "F")?))
    }
    fn __repr__(&self) -> String {
        let args: Vec<String> = self
            .spec
            .to_table()
            .into_iter()
            .filter(|(k, _)| k != "model")
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        format!("Material({:?}, {})", self.model(), args.join(", "))
    }
}

/// `S(F, F_dot)` of any law, with the shape checks naming the argument.
fn second_pk<'py>(
    py: Python<'py>,
    mat: &dyn Material,
    f: &Bound<'py, PyAny>,
    f_dot: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let f = matrix3(py, f, "F")?;
    let fd = match f_dot {
        Some(v) => matrix3(py, v, "F_dot")?,
        None => nalgebra::Matrix3::zeros(),
    };
    Ok(from_matrix3(py, &mat.second_pk(&f, &fd)))
}

/// `ancf.NewtonianFluid(density, viscosity, bulk_modulus, bulk_viscosity=0.0,
/// incompressibility=None, pressure_stabilization=None, hourglass_modulus=None,
/// hourglass="barrier", hourglass_amplitude=None)`: Cauchy stress
/// `-p I + 2 mu D + lambda_v tr(D) I`, `D = sym(F_dot F^-1)`, penalty pressure `p = -k (J - 1)`.
/// The element technology left None takes the mesh's defaults in `ancf.Model(mesh, fluid)`
/// (the scene's, `ancf_core::terms::TermChoices::with_defaults`: a hex8 mesh gets
/// `mixed_constant`, stabilization 0 and the hourglass modulus 0.2 rho |g| h); the fluid alone
/// reads as the penalty without hourglass control.
#[pyclass(name = "NewtonianFluid", module = "ancf._ancf", frozen, extends = PyMaterial)]
pub struct PyNewtonianFluid {
    pub inner: Arc<NewtonianFluid>,
    /// The technology settings given (None where left out), for the model's defaults.
    pub given: ancf_core::terms::TermChoices,
}

impl PyNewtonianFluid {
    /// The fluid with the element technology's defaults for `element` (gravity magnitude
    /// `gravity`, fluid height `height`, see `TermChoices::with_defaults`): the settings given
    /// are kept, the others filled as the scene build fills them.
    pub fn for_mesh(
        &self,
        element: ancf_core::ElementKind,
        gravity: f64,
        height: f64,
    ) -> ancf_core::Result<NewtonianFluid> {
        let f = *self.inner;
        let filled = self.given.with_defaults(
            element,
            ancf_core::MaterialKind::NewtonianFluid,
            f.density,
            gravity,
            height,
        );
        let mut out = f.with_incompressibility(filled.incompressibility.unwrap_or_default());
        if let Some(ks) = filled.pressure_stabilization {
            out = out.with_pressure_stabilization(ks)?;
        }
        if let Some(g) = filled.hourglass_modulus {
            out = out.with_hourglass_modulus(g)?;
        }
        Ok(out)
    }
}

#[pymethods]
impl PyNewtonianFluid {
    #[new]
    #[pyo3(signature = (density, viscosity, bulk_modulus, bulk_viscosity = 0.0, incompressibility = None, pressure_stabilization = None, hourglass_modulus = None, hourglass = "barrier", hourglass_amplitude = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = args::float::density)] density: f64,
        #[pyo3(from_py_with = args::float::viscosity)] viscosity: f64,
        #[pyo3(from_py_with = args::float::bulk_modulus)] bulk_modulus: f64,
        #[pyo3(from_py_with = args::float::bulk_viscosity)] bulk_viscosity: f64,
        incompressibility: Option<&str>,
        #[pyo3(from_py_with = args::opt_float::pressure_stabilization)]
        pressure_stabilization: Option<f64>,
        #[pyo3(from_py_with = args::opt_float::hourglass_modulus)] hourglass_modulus: Option<f64>,
        hourglass: &str,
        #[pyo3(from_py_with = args::opt_float::hourglass_amplitude)] hourglass_amplitude: Option<
            f64,
        >,
    ) -> PyResult<PyClassInitializer<Self>> {
        let inc = incompressibility
            .map(ancf_core::Incompressibility::parse)
            .transpose()
            .py(py)?;
        let mut fluid = NewtonianFluid::new(density, viscosity, bulk_modulus, bulk_viscosity)
            .py(py)?
            .with_incompressibility(inc.unwrap_or_default());
        if let Some(ks) = pressure_stabilization {
            fluid = fluid.with_pressure_stabilization(ks).py(py)?;
        }
        let control =
            ancf_core::material::HourglassControl::parse(hourglass, hourglass_amplitude).py(py)?;
        let fluid = fluid
            .with_hourglass_modulus(hourglass_modulus.unwrap_or(0.0))
            .py(py)?
            .with_hourglass_control(control)
            .py(py)?;
        // the spec of what was given (the control's law only with a modulus: alone it acts
        // nowhere, as the Python default "barrier" says)
        let with_control = hourglass_modulus.is_some();
        let spec = MaterialSpec::NewtonianFluid(ancf_core::material::FluidParams {
            density,
            viscosity,
            bulk_modulus,
            bulk_viscosity: Some(bulk_viscosity),
            incompressibility: incompressibility.map(String::from),
            pressure_stabilization,
            hourglass_modulus,
            hourglass: with_control.then(|| hourglass.to_string()),
            hourglass_amplitude: hourglass_amplitude.filter(|_| with_control),
        });
        let inner = Arc::new(fluid);
        let base = PyMaterial {
            spec,
            inner: inner.clone(),
        };
        let given = ancf_core::terms::TermChoices {
            incompressibility: inc,
            pressure_stabilization,
            hourglass_modulus,
        };
        Ok(PyClassInitializer::from(base).add_subclass(Self { inner, given }))
    }
    /// `"penalty"` (pointwise `k (J - 1)`) or the element pressure `"mixed"` (linear; also
    /// `"mixed_constant"`, `"mixed_quadratic"`, `"mixed_cubic"`).
    #[getter]
    fn incompressibility(&self) -> &'static str {
        self.inner.incompressibility.name()
    }
    /// The mixed form's pointwise stabilization modulus k_s (Pa).
    #[getter]
    fn pressure_stabilization(&self) -> f64 {
        self.inner.pressure_stabilization
    }
    /// The hex8 hourglass-control modulus G_hg (Pa; 0 = none).
    #[getter]
    fn hourglass_modulus(&self) -> f64 {
        self.inner.hourglass_modulus
    }
    /// The hourglass control's law: `"barrier"` (default), `"stiffening"` or `"linear"`.
    #[getter]
    fn hourglass(&self) -> &'static str {
        self.inner.hourglass_control.name()
    }
    /// The barrier's eps_t or the stiffening law's eps_0 (None for the linear law).
    #[getter]
    fn hourglass_amplitude(&self) -> Option<f64> {
        self.inner.hourglass_control.amplitude()
    }
    /// Dynamic viscosity mu (Pa s).
    #[getter]
    fn viscosity(&self) -> f64 {
        self.inner.viscosity
    }
    /// Penalty bulk modulus k (Pa).
    #[getter]
    fn bulk_modulus(&self) -> f64 {
        self.inner.bulk_modulus
    }
    /// Bulk viscosity lambda_v (Pa s).
    #[getter]
    fn bulk_viscosity(&self) -> f64 {
        self.inner.bulk_viscosity
    }
    fn __repr__(&self) -> String {
        let m = &self.inner;
        format!(
            "NewtonianFluid(density={}, viscosity={}, bulk_modulus={}, bulk_viscosity={}, incompressibility={:?})",
            m.density,
            m.viscosity,
            m.bulk_modulus,
            m.bulk_viscosity,
            m.incompressibility.name()
        )
    }
}

material_class!(
    PySvk,
    "SaintVenantKirchhoff",
    SaintVenantKirchhoff,
    SaintVenantKirchhoff
);
material_class!(PyNeoHookean, "NeoHookean", NeoHookean, NeoHookean);

/// The core material behind a Python material object (an `ancf.Material`, the named law
/// classes included).
pub fn material_from(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Arc<dyn Material>> {
    match obj.cast::<PyMaterial>() {
        Ok(m) => Ok(m.get().inner.clone()),
        Err(_) => Err(input_error(
            py,
            "material must be ancf.Material, ancf.SaintVenantKirchhoff, ancf.NeoHookean or \
             ancf.NewtonianFluid"
                .into(),
        )),
    }
}
