//! `ancf._ancf.Model` (wrapped by `ancf.Model`): a mesh with a material; mass matrix, forces,
//! tangent, static equilibrium (Newton with load steps) and generalized-alpha dynamics.
//!
//! Solver settings left `None` take the core's defaults (`StaticOptions::default()`,
//! `DynamicOptions::default()`): the one place they are stated.

use ancf_core::dynamics::{DynamicOptions, DynamicSummary, StepInfo};
use ancf_core::loads::traction_forces;
use ancf_core::probe::Probe;
use ancf_core::quadrature::rule_for;
use ancf_core::{Constraints, Model, StaticOptions, StaticProblem, StaticSolution};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

use crate::constraints::{reference_values, PyConstraints};
use crate::convert::*;
use crate::error::{self, input_error, named, IntoPy};
use crate::material::material_from;
use crate::mesh::PyMesh;

/// A mesh with a material (`ancf.Model` wraps it and returns scipy matrices).
#[pyclass(name = "Model", module = "ancf._ancf", frozen)]
pub struct PyModel {
    inner: Arc<Model>,
}

type Csc<'py> = (
    Bound<'py, PyArray1<f64>>,
    Vec<usize>,
    Vec<usize>,
    (usize, usize),
);

fn csc<'py>(py: Python<'py>, m: &ancf_core::CscMatrix) -> Csc<'py> {
    (
        to_array1(py, m.values.clone()),
        m.row_idx.clone(),
        m.col_ptr.clone(),
        (m.nrows, m.ncols),
    )
}

/// The series a dynamic run records per output step (columns of `Model.simulate`'s dict).
#[derive(Default)]
struct Series {
    columns: Vec<[f64; 7]>,
    probes: Vec<f64>,
}

const SERIES_NAMES: [&str; 7] = [
    "t",
    "kinetic",
    "strain",
    "external_work",
    "violation",
    "newton",
    "dissipated",
];

impl Series {
    fn push(&mut self, info: &StepInfo) {
        self.columns.push([
            info.t,
            info.kinetic,
            info.strain,
            info.external_work,
            info.constraint_violation,
            info.newton_iterations as f64,
            info.dissipated,
        ]);
    }

    /// The series as a dict of numpy arrays; `probes` is (steps, n_probes, 3).
    fn to_dict<'py>(&self, py: Python<'py>, n_probes: usize) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for (k, name) in SERIES_NAMES.iter().enumerate() {
            let col: Vec<f64> = self.columns.iter().map(|r| r[k]).collect();
            out.set_item(name, to_array1(py, col))?;
        }
        let shape = (self.columns.len(), n_probes, 3);
        out.set_item("probes", to_array3(py, self.probes.clone(), shape))?;
        Ok(out)
    }
}

/// The summary of a run into `out`, or on failure the error carrying `out` (the series computed
/// so far) as `err.partial`.
fn finish_run<'py>(
    py: Python<'py>,
    out: Bound<'py, PyDict>,
    result: ancf_core::Result<DynamicSummary>,
) -> PyResult<Bound<'py, PyDict>> {
    match result {
        Ok(sum) => {
            out.set_item("steps", sum.steps)?;
            out.set_item("rejected_steps", sum.rejected_steps)?;
            out.set_item("newton_iterations", sum.newton_iterations)?;
            out.set_item("factorizations", sum.factorizations)?;
            out.set_item("wall_time", sum.wall_time)?;
            Ok(out)
        }
        Err(e) => {
            let err = error::to_py(py, e);
            err.value(py).setattr("partial", out)?;
            Err(err)
        }
    }
}

/// How a static solution was reached, into `info`.
fn static_info(sol: &StaticSolution, info: &Bound<'_, PyDict>) -> PyResult<()> {
    info.set_item("iterations", sol.iterations)?;
    info.set_item("iterations_per_step", sol.iterations_per_step.clone())?;
    info.set_item("residual", sol.residual)?;
    info.set_item("residual_scale", sol.residual_scale)?;
    info.set_item("wall_time", sol.wall_time)?;
    info.set_item("n_free", sol.n_free)?;
    Ok(())
}

/// `{node: (fx, fy, fz)}` as (node, force) pairs (the core checks the nodes and values).
fn nodal_forces_from(
    py: Python<'_>,
    d: Option<&Bound<'_, PyDict>>,
) -> PyResult<Vec<(usize, [f64; 3])>> {
    let Some(d) = d else {
        return Ok(Vec::new());
    };
    d.iter()
        .map(|(k, v)| {
            let node: i64 = k.extract().map_err(|_| {
                input_error(py, format!("nodal_forces key {k} is not a node index"))
            })?;
            let name = format!("nodal_forces[{node}]");
            Ok((
                index(py, node, "nodal force on node")?,
                vec3(py, &v, &name)?,
            ))
        })
        .collect()
}

impl PyModel {
    /// The constraints of a run: a copy of `constraints` (or none) plus the clamped nodes
    /// (all their coordinates at the reference values) as rows of the same elimination.
    fn with_clamps(
        &self,
        py: Python<'_>,
        constraints: Option<&Bound<'_, PyConstraints>>,
        clamped: &[usize],
    ) -> PyResult<Constraints> {
        let mesh = self.inner.mesh();
        let mut all = match constraints {
            Some(c) => self.own(py, c)?.snapshot(),
            None => Constraints::new(mesh.clone()),
        };
        all.fix_nodes(clamped)
            .map_err(|e| named("clamped_nodes", e))
            .py(py)?;
        Ok(all)
    }

    /// `c`, if it was built on this model's mesh.
    fn own<'a>(
        &self,
        py: Python<'_>,
        c: &'a Bound<'_, PyConstraints>,
    ) -> PyResult<&'a PyConstraints> {
        let c = c.get();
        if !Arc::ptr_eq(&c.mesh, self.inner.mesh()) && c.mesh.n_dofs() != self.inner.n_dofs() {
            return Err(input_error(
                py,
                "the constraints belong to another mesh".into(),
            ));
        }
        Ok(c)
    }

    /// Solve in the reduced coordinates of `constraints` with the supports (clamped nodes,
    /// then fixed DOFs at their reference values) as rows of the same elimination.
    #[allow(clippy::too_many_arguments)]
    fn solve_constrained(
        &self,
        py: Python<'_>,
        problem: &StaticProblem,
        opts: &StaticOptions,
        constraints: &Bound<'_, PyConstraints>,
        clamped: &[usize],
        fixed_dofs: &[usize],
        info: &Bound<'_, PyDict>,
    ) -> PyResult<StaticSolution> {
        let mut all = self.with_clamps(py, Some(constraints), clamped)?;
        let values = reference_values(self.inner.mesh(), fixed_dofs);
        all.fix_dofs(fixed_dofs, &values)
            .map_err(|e| named("fixed_dofs", e))
            .py(py)?;
        let red = all.reduce().py(py)?;
        info.set_item("n_reduced", red.n_reduced)?;
        info.set_item("rank", red.rank)?;
        info.set_item("redundant", red.redundant.len())?;
        py.detach(|| self.inner.solve_static_reduced(problem, &red, opts))
            .py(py)
    }
}

#[pymethods]
impl PyModel {
    #[new]
    #[pyo3(signature = (mesh, material, quadrature = None))]
    fn new(
        py: Python<'_>,
        mesh: &Bound<'_, PyMesh>,
        material: &Bound<'_, PyAny>,
        quadrature: Option<usize>,
    ) -> PyResult<Self> {
        let mesh = mesh.get().inner.clone();
        let mat = material_from(py, material)?;
        let kind = mesh.kind();
        let model = match quadrature {
            None => Model::new(mesh, mat),
            Some(n) => rule_for(kind, n).and_then(|rule| Model::with_rule(mesh, mat, rule)),
        }
        .py(py)?;
        Ok(Self {
            inner: Arc::new(model),
        })
    }
    #[getter]
    fn n_dofs(&self) -> usize {
        self.inner.n_dofs()
    }
    #[getter]
    fn volume(&self) -> f64 {
        self.inner.volume()
    }
    #[getter]
    fn n_quadrature_points(&self) -> usize {
        self.inner.rule().len()
    }
    fn mass_matrix_csc<'py>(&self, py: Python<'py>) -> Csc<'py> {
        let m = py.detach(|| self.inner.mass_matrix().clone());
        csc(py, &m)
    }
    fn tangent_stiffness_csc<'py>(
        &self,
        py: Python<'py>,
        e: &Bound<'py, PyAny>,
    ) -> PyResult<Csc<'py>> {
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        let k = py.detach(|| self.inner.tangent_stiffness(&e)).py(py)?;
        Ok(csc(py, &k))
    }
    fn gravity_forces<'py>(
        &self,
        py: Python<'py>,
        g: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let g = vec3(py, g, "g")?;
        Ok(to_array1(py, self.inner.gravity_forces(g)))
    }
    fn internal_forces<'py>(
        &self,
        py: Python<'py>,
        e: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        let f = py.detach(|| self.inner.internal_forces(&e)).py(py)?;
        Ok(to_array1(py, f))
    }
    fn strain_energy(&self, py: Python<'_>, e: &Bound<'_, PyAny>) -> PyResult<f64> {
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        py.detach(|| self.inner.strain_energy(&e)).py(py)
    }
    fn traction_forces<'py>(
        &self,
        py: Python<'py>,
        axis: usize,
        value: f64,
        traction: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let t = vec3(py, traction, "traction")?;
        let f = traction_forces(self.inner.mesh(), axis, value, &|_| t).py(py)?;
        Ok(to_array1(py, f))
    }

    /// Generalized-alpha dynamics in the reduced coordinates of `constraints` (plus clamps).
    /// Returns a dict of numpy arrays: t (n,), kinetic, strain, external_work, dissipated, violation,
    /// newton (n,), probes (n, n_probes, 3) positions of the probe points, and the run summary.
    /// Settings left None take `DynamicOptions::default()`.
    #[pyo3(signature = (t_end, dt, clamped_nodes = Vec::new(), constraints = None, initial_state = None, initial_velocity = None, gravity = None, rho_inf = None, probes = None, forces = None, max_iterations = None, tolerance = None))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        t_end: f64,
        dt: f64,
        clamped_nodes: Vec<i64>,
        constraints: Option<&Bound<'py, PyConstraints>>,
        initial_state: Option<&Bound<'py, PyAny>>,
        initial_velocity: Option<&Bound<'py, PyAny>>,
        gravity: Option<&Bound<'py, PyAny>>,
        rho_inf: Option<f64>,
        probes: Option<&Bound<'py, PyAny>>,
        forces: Option<&Bound<'py, PyAny>>,
        max_iterations: Option<usize>,
        tolerance: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mesh = self.inner.mesh().clone();
        let n = mesh.n_dofs();
        let clamped = indices(py, &clamped_nodes, "clamped node")?;
        let red = self
            .with_clamps(py, constraints, &clamped)?
            .reduce()
            .py(py)?;
        let e0 = match initial_state {
            Some(e) => vector(py, e, "initial_state", n)?,
            None => mesh.reference_state().to_vec(),
        };
        let v0 = match initial_velocity {
            Some(v) => vector(py, v, "initial_velocity", n)?,
            None => vec![0.0; n],
        };
        let points = match probes {
            Some(p) => points(py, p, "probes")?,
            None => Vec::new(),
        };
        let located: Vec<Probe> = points
            .iter()
            .map(|&x| Probe::at_point(&mesh, x))
            .collect::<ancf_core::Result<_>>()
            .map_err(|e| named("probes", e))
            .py(py)?;
        let defaults = DynamicOptions::default();
        let opts = DynamicOptions {
            dt,
            t_end,
            rho_inf: rho_inf.unwrap_or(defaults.rho_inf),
            max_iterations: max_iterations.unwrap_or(defaults.max_iterations),
            tolerance: tolerance.unwrap_or(defaults.tolerance),
            gravity: gravity.map(|g| vec3(py, g, "gravity")).transpose()?,
            forces: forces.map(|f| vector(py, f, "forces", n)).transpose()?,
            ..defaults
        };
        let mut series = Series::default();
        let result = py.detach(|| {
            self.inner
                .simulate(&red, &e0, &v0, &opts, &mut |info, e, ev| {
                    series.push(info);
                    for p in &located {
                        p.evaluate(&mesh, e, ev, &mut series.probes)?;
                    }
                    Ok(())
                })
        });
        let out = series.to_dict(py, located.len())?;
        out.set_item("n_reduced", red.n_reduced)?;
        finish_run(py, out, result)
    }

    /// Static equilibrium; settings left None take `StaticOptions::default()`. Returns the state
    /// and a dict (iterations, residual, ...; with constraints also n_reduced, rank, redundant).
    #[pyo3(signature = (clamped_nodes, nodal_forces = None, gravity = None, load_steps = None, forces = None, fixed_dofs = None, max_iterations = None, tolerance = None, constraints = None))]
    #[allow(clippy::too_many_arguments)]
    fn solve_static<'py>(
        &self,
        py: Python<'py>,
        clamped_nodes: Vec<i64>,
        nodal_forces: Option<&Bound<'py, PyDict>>,
        gravity: Option<&Bound<'py, PyAny>>,
        load_steps: Option<i64>,
        forces: Option<&Bound<'py, PyAny>>,
        fixed_dofs: Option<Vec<i64>>,
        max_iterations: Option<usize>,
        tolerance: Option<f64>,
        constraints: Option<&Bound<'py, PyConstraints>>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyDict>)> {
        let n = self.inner.n_dofs();
        let clamped = indices(py, &clamped_nodes, "clamped node")?;
        let fixed_dofs = indices(py, &fixed_dofs.unwrap_or_default(), "fixed DOF")?;
        let mut problem = StaticProblem {
            fixed_dofs: Vec::new(),
            nodal_forces: nodal_forces_from(py, nodal_forces)?,
            forces: forces.map(|f| vector(py, f, "forces", n)).transpose()?,
            gravity: gravity.map(|g| vec3(py, g, "gravity")).transpose()?,
        };
        let defaults = StaticOptions::default();
        let load_steps = match load_steps {
            // zero is the core's to reject, with the same message
            Some(s) => usize::try_from(s)
                .map_err(|_| input_error(py, format!("load_steps must be at least 1, got {s}")))?,
            None => defaults.load_steps,
        };
        let opts = StaticOptions {
            load_steps,
            max_iterations: max_iterations.unwrap_or(defaults.max_iterations),
            tolerance: tolerance.unwrap_or(defaults.tolerance),
            ..defaults
        };
        let info = PyDict::new(py);
        let sol = match constraints {
            None => {
                // the supports as the problem's fixed DOFs (the core checks both lists)
                problem.fixed_dofs = self
                    .inner
                    .node_dofs(&clamped)
                    .map_err(|e| named("clamped_nodes", e))
                    .py(py)?;
                problem.fixed_dofs.extend(fixed_dofs);
                py.detach(|| self.inner.solve_static(&problem, &opts))
                    .py(py)?
            }
            Some(c) => {
                self.solve_constrained(py, &problem, &opts, c, &clamped, &fixed_dofs, &info)?
            }
        };
        static_info(&sol, &info)?;
        Ok((to_array1(py, sol.e), info))
    }
}
