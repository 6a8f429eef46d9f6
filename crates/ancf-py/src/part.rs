//! `ancf._ancf.Part` (wrapped by `ancf.Part`): a mesh with its material and element technology,
//! one part of a model of several (`Model.from_parts`), and the one conversion of
//! `(mesh, material, quadrature, gravity, height)` to a core [`Part`] that `ancf.Model(mesh,
//! material, ...)` also uses.

use ancf_core::quadrature::rule_for;
use ancf_core::{Model, Part};
use pyo3::prelude::*;
use pyo3::types::PyString;
use std::sync::Arc;

use crate::convert::*;
use crate::error::{input_error, IntoPy};
use crate::material::material_from;
use crate::mesh::PyMesh;

/// The core part of a mesh with a material (`quadrature`: Gauss points per direction or the
/// tetrahedral degree, None the element's rule). The element technology a material leaves unset
/// takes the mesh's defaults as a scene's does, sized by the run's `gravity` (3,) (None: none)
/// and the fluid's `height` (None: the mesh's extent in z).
pub(crate) fn part_from(
    py: Python<'_>,
    mesh: &Bound<'_, PyMesh>,
    material: &Bound<'_, PyAny>,
    quadrature: Option<i64>,
    gravity: Option<&Bound<'_, PyAny>>,
    height: Option<f64>,
) -> PyResult<Part> {
    let quadrature = opt_int_in(py, quadrature, "quadrature", 1, 64)?;
    let mesh = mesh.get().inner.clone();
    let g = gravity.map(|g| vec3(py, g, "gravity")).transpose()?;
    // the element technology's defaults (the scene's): gravity magnitude and fluid height
    let sizes = || -> PyResult<(f64, f64)> {
        let g = g.map_or(0.0, |g| (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt());
        let h = match height {
            Some(h) if h.is_finite() && h > 0.0 => h,
            Some(h) => {
                return Err(input_error(
                    py,
                    format!("height must be positive and finite, got {h}"),
                ))
            }
            None => {
                let z = mesh.nodes().iter().map(|x| x[2]);
                z.clone().fold(f64::MIN, f64::max) - z.fold(f64::MAX, f64::min)
            }
        };
        Ok((g, h))
    };
    // a NewtonianFluid keeps its Python defaults (TermChoices); any other ancf.Material fills
    // the technology its spec leaves unset as the scene does
    let mat = if let Ok(fl) = material.cast::<crate::material::PyNewtonianFluid>() {
        let (g, h) = sizes()?;
        let f = fl.get().for_mesh(mesh.kind(), g, h).py(py)?;
        Arc::new(f) as Arc<dyn ancf_core::Material>
    } else if let Ok(m) = material.cast::<crate::material::PyMaterial>() {
        let (g, h) = sizes()?;
        m.get().spec.build_for(mesh.kind(), g, h).py(py)?
    } else {
        material_from(py, material)?
    };
    let kind = mesh.kind();
    match quadrature {
        None => Part::new(mesh, mat),
        Some(n) => rule_for(kind, n).and_then(|rule| Part::with_rule(mesh, mat, rule)),
    }
    .py(py)
}

/// The index of the part `part` (a name or an index) of `model`; `what` names the argument.
pub(crate) fn part_index(
    py: Python<'_>,
    model: &Model,
    part: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<usize> {
    let names = || {
        model
            .parts()
            .iter()
            .map(|p| format!("{:?}", p.name()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Ok(s) = part.cast::<PyString>() {
        let name = s.to_cow()?;
        return model.part_index(&name).ok_or_else(|| {
            input_error(
                py,
                format!(
                    "{what}: the model has no part named {name:?} (its parts: {})",
                    names()
                ),
            )
        });
    }
    let i = int_arg(part, what)?;
    match usize::try_from(i) {
        Ok(p) if p < model.n_parts() => Ok(p),
        _ => Err(input_error(
            py,
            format!(
                "{what}: part {i} does not exist (the model has {} parts: {})",
                model.n_parts(),
                names()
            ),
        )),
    }
}

/// A mesh with a material and element technology, named: one part of a model
/// (`Model.from_parts`).
#[pyclass(name = "Part", module = "ancf._ancf", frozen)]
pub struct PyPart {
    pub(crate) inner: Part,
}

impl PyPart {
    /// A fresh core part equal to this one (a model takes its parts by value).
    pub(crate) fn rebuilt(&self, py: Python<'_>) -> PyResult<Part> {
        let p = &self.inner;
        Part::with_terms(
            p.mesh().clone(),
            p.material().clone(),
            p.rule().clone(),
            *p.terms(),
        )
        .map(|q| q.named(p.name()))
        .py(py)
    }
}

#[pymethods]
impl PyPart {
    /// A part: `mesh` with `material` (as `Model(mesh, material, ...)` takes them), named
    /// `name` (models of several parts need distinct names).
    #[new]
    #[pyo3(signature = (mesh, material, *, name, quadrature = None, gravity = None, height = None))]
    fn new(
        py: Python<'_>,
        mesh: &Bound<'_, PyMesh>,
        material: &Bound<'_, PyAny>,
        name: String,
        #[pyo3(from_py_with = args::opt_int::quadrature)] quadrature: Option<i64>,
        gravity: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = args::opt_float::height)] height: Option<f64>,
    ) -> PyResult<Self> {
        let part = part_from(py, mesh, material, quadrature, gravity, height)?;
        Ok(Self {
            inner: part.named(name),
        })
    }
    /// The part's name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }
    /// The part's mesh.
    #[getter]
    fn mesh(&self) -> PyMesh {
        PyMesh {
            inner: self.inner.mesh().clone(),
        }
    }
    /// Number of nodal coordinates of the part.
    #[getter]
    fn n_dofs(&self) -> usize {
        self.inner.n_dofs()
    }
    /// Quadrature points per element.
    #[getter]
    fn n_quadrature_points(&self) -> usize {
        self.inner.rule().len()
    }
    fn __repr__(&self) -> String {
        format!(
            "Part(name={:?}, kind={:?}, n_dofs={})",
            self.inner.name(),
            self.inner.mesh().kind().name(),
            self.inner.n_dofs()
        )
    }
}
