//! `ancf._ancf.Model` (wrapped by `ancf.Model`): a mesh with a material, or several parts
//! (`Model.from_parts`); mass matrix, forces, tangent, static equilibrium (Newton with load
//! steps) and generalized-alpha dynamics. A model of several parts takes global node numbers
//! (`clamped_nodes`, `nodal_forces`), locates each probe in the first part holding it, and
//! writes one VTU file per part; what only a part has (its quadrature) is asked of the part.
//!
//! Solver settings left `None` take the core's defaults (`StaticOptions::default()`,
//! `DynamicOptions::default()`): the one place they are stated.

use ancf_core::dynamics::{DynamicOptions, LinearSolverKind};
use ancf_core::loads::traction_forces;
use ancf_core::probe::Probe;
use ancf_core::scene::problem::Problem;
use ancf_core::{Constraints, Model, StaticOptions, StaticProblem, StaticSolution};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

use crate::constraints::{reference_values, PyConstraints};
use crate::convert::*;
use crate::error::{input_error, named, IntoPy};
use crate::handle::PyModel;
use crate::mesh::PyMesh;
use crate::model_run::{cancellable_static, finish_run, static_info, step_info, Series};
use crate::part::{part_index, PyPart};
use crate::run::Watch;

/// The most Newton iterations per step and load steps a run takes (a larger value is a typo).
const MAX_ITERATIONS: usize = 100_000;
const MAX_LOAD_STEPS: usize = 1_000_000;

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

/// `{node: (fx, fy, fz)}` as (node, force) pairs (the core checks the nodes and values).
fn nodal_forces_from(
    py: Python<'_>,
    d: Option<&Bound<'_, PyDict>>,
    n_nodes: usize,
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
            let k = index(py, node, "nodal_forces: node")?;
            if k >= n_nodes {
                return Err(input_error(
                    py,
                    format!("nodal_forces: node {k} does not exist (the mesh has {n_nodes} nodes)"),
                ));
            }
            Ok((k, vec3(py, &v, &name)?))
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
        let model = &self.inner;
        let mut all = match constraints {
            Some(c) => self.own(py, c)?.snapshot(),
            None if model.n_parts() == 1 => Constraints::new(model.mesh().clone()),
            None => Constraints::for_model(model, 0),
        };
        if model.n_parts() == 1 {
            all.fix_nodes(clamped)
                .map_err(|e| named("clamped_nodes", e))
                .py(py)?;
            return Ok(all);
        }
        // global node numbers: each part's clamps on its builder, in the parts' order
        let mut by_part: Vec<Vec<usize>> = vec![Vec::new(); model.n_parts()];
        for &node in clamped {
            let (p, i) = model
                .locate_node(node)
                .map_err(|e| named("clamped_nodes", e))
                .py(py)?;
            by_part[p].push(i);
        }
        for (p, nodes) in by_part.iter().enumerate() {
            if nodes.is_empty() {
                continue;
            }
            let mut c = Constraints::for_model(model, p);
            c.fix_nodes(nodes)
                .map_err(|e| {
                    named(
                        &format!("clamped_nodes: part {:?}", model.part(p).name()),
                        e,
                    )
                })
                .py(py)?;
            all.absorb(c).py(py)?;
        }
        Ok(all)
    }

    /// An error naming `what` unless the model has one part.
    fn one_part(&self, py: Python<'_>, what: &str) -> PyResult<()> {
        match self.inner.n_parts() {
            1 => Ok(()),
            n => Err(input_error(
                py,
                format!("{what}: the model has {n} parts; ask the part (Part.{what})"),
            )),
        }
    }

    /// `c`, if it was built on this model's mesh.
    fn own<'a>(
        &self,
        py: Python<'_>,
        c: &'a Bound<'_, PyConstraints>,
    ) -> PyResult<&'a PyConstraints> {
        let c = c.get();
        let n_full = c.n_full();
        match &c.model {
            Some(m) if !Arc::ptr_eq(m, &self.inner) => Err(input_error(
                py,
                "constraints: they were built for another model (Constraints.for_model)".into(),
            )),
            Some(_) => Ok(c),
            None if self.inner.n_parts() > 1 => Err(input_error(
                py,
                format!(
                    "constraints: built on a mesh (Constraints(mesh)), but the model has {} \
                     parts; build them with Constraints.for_model(model, part)",
                    self.inner.n_parts()
                ),
            )),
            None if !Arc::ptr_eq(&c.mesh, self.inner.mesh()) && n_full != self.inner.n_dofs() => {
                Err(input_error(
                    py,
                    "the constraints belong to another mesh".into(),
                ))
            }
            None => Ok(c),
        }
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
        let values = reference_values(self.inner.reference_state(), fixed_dofs);
        all.fix_dofs(fixed_dofs, &values)
            .map_err(|e| named("fixed_dofs", e))
            .py(py)?;
        let red = all.reduce().py(py)?;
        info.set_item("n_reduced", red.n_reduced)?;
        info.set_item("rank", red.rank)?;
        info.set_item("redundant", red.redundant.len())?;
        let (model, problem) = (self.inner.clone(), problem.clone());
        cancellable_static(py, opts.clone(), move |opts| {
            model.solve_static_reduced(&problem, &red, &opts)
        })
    }
}

#[pymethods]
impl PyModel {
    /// A mesh with a material; `quadrature`: Gauss points per direction (bricks, 1..=64) or
    /// the degree (tetrahedra: 2 or 6); None takes the element's rule. The element technology
    /// a `NewtonianFluid` leaves unset takes the mesh's defaults, as a scene's does
    /// (`ancf_core::terms::TermChoices::with_defaults`: on a hex8 mesh `mixed_constant`,
    /// stabilization 0, hourglass modulus `0.2 rho |g| h`): `gravity` (3,) is the run's
    /// gravity that sizes it (None: none, modulus 0, as a scene without gravity), `height` the
    /// fluid's height h (None: the mesh's extent in z, as a scene without a container).
    #[new]
    #[pyo3(signature = (mesh, material, quadrature = None, gravity = None, height = None))]
    fn new(
        py: Python<'_>,
        mesh: &Bound<'_, PyMesh>,
        material: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = args::opt_int::quadrature)] quadrature: Option<i64>,
        gravity: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = args::opt_float::height)] height: Option<f64>,
    ) -> PyResult<Self> {
        let part = crate::part::part_from(py, mesh, material, quadrature, gravity, height)?;
        let model = Model::from_parts(vec![part]).py(py)?;
        Ok(Self {
            inner: Arc::new(model),
        })
    }
    /// A model of the given parts (`ancf.Part`s, distinct names), their coordinates side by
    /// side in this order (part 0's first); its nodes are numbered likewise.
    #[staticmethod]
    fn from_parts(py: Python<'_>, parts: Vec<Bound<'_, PyAny>>) -> PyResult<Self> {
        let parts = parts
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let p = part_of(p).map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err(format!(
                        "parts[{i}] must be an ancf.Part, got {}",
                        p.get_type()
                            .name()
                            .map_or_else(|_| "?".into(), |n| n.to_string())
                    ))
                })?;
                p.get().rebuilt(py)
            })
            .collect::<PyResult<Vec<_>>>()?;
        let model = Model::from_parts(parts)
            .map_err(|e| named("parts", e))
            .py(py)?;
        Ok(Self {
            inner: Arc::new(model),
        })
    }
    /// The parts' names, in the order of their coordinates.
    #[getter]
    fn parts(&self) -> Vec<String> {
        self.inner
            .parts()
            .iter()
            .map(|p| p.name().to_string())
            .collect()
    }
    /// Number of parts.
    #[getter]
    fn n_parts(&self) -> usize {
        self.inner.n_parts()
    }
    /// The global coordinates of part `part` (a name or an index) as (start, stop).
    fn part_dofs(&self, py: Python<'_>, part: &Bound<'_, PyAny>) -> PyResult<(usize, usize)> {
        let p = part_index(py, &self.inner, part, "part")?;
        let r = self.inner.part_dofs(p);
        Ok((r.start, r.end))
    }
    /// The global nodes of part `part` (a name or an index) as (start, stop): its node `i` is
    /// the model's node `start + i`.
    fn part_nodes(&self, py: Python<'_>, part: &Bound<'_, PyAny>) -> PyResult<(usize, usize)> {
        let p = part_index(py, &self.inner, part, "part")?;
        let start = self.inner.node_offset(p);
        Ok((start, start + self.inner.part(p).mesh().n_nodes()))
    }
    /// The mesh of part `part` (a name or an index).
    fn part_mesh(&self, py: Python<'_>, part: &Bound<'_, PyAny>) -> PyResult<PyMesh> {
        let p = part_index(py, &self.inner, part, "part")?;
        Ok(PyMesh {
            inner: self.inner.part(p).mesh().clone(),
        })
    }
    /// A probe of any scene kind (`position`, `velocity`, `strain`, `gradient_jump`,
    /// `mass_centre`, `pressure`) at the reference point `point` of part `part` (a name or an
    /// index; default the first part holding the point), read at the states `e` ((n,) or
    /// (k, n)): a (k, n_values) array, the columns of the scene's probe (`x y z`, `vx vy vz`,
    /// `E11 E22 E33`, `dF11 .. dF33`, `x y z vx vy vz`, `J p`). `velocity` (same shape as
    /// `e`) for the velocity kinds; `elements` / `direction` choose a gradient jump's pair.
    #[pyo3(signature = (e, kind = "position", point = None, part = None, velocity = None, elements = None, direction = None))]
    #[allow(clippy::too_many_arguments)]
    fn probe<'py>(
        &self,
        py: Python<'py>,
        e: &Bound<'py, PyAny>,
        kind: &str,
        point: Option<&Bound<'py, PyAny>>,
        part: Option<&Bound<'py, PyAny>>,
        velocity: Option<&Bound<'py, PyAny>>,
        elements: Option<(i64, i64)>,
        direction: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let args = crate::probe::ProbeArgs {
            kind,
            point,
            part,
            elements,
            direction,
        };
        crate::probe::probe(py, &self.inner, e, velocity, args)
    }
    /// Number of nodes of all parts.
    #[getter]
    fn n_nodes(&self) -> usize {
        self.inner.n_nodes()
    }
    /// Number of nodal coordinates.
    #[getter]
    fn n_dofs(&self) -> usize {
        self.inner.n_dofs()
    }
    /// Reference volume.
    #[getter]
    fn volume(&self) -> f64 {
        self.inner.volume()
    }
    /// Quadrature points per element.
    #[getter]
    fn n_quadrature_points(&self, py: Python<'_>) -> PyResult<usize> {
        self.one_part(py, "n_quadrature_points")?;
        Ok(self.inner.rule().len())
    }
    /// The constant mass matrix (n_dofs, n_dofs) as CSC parts (data, indices, indptr, shape).
    fn mass_matrix_csc<'py>(&self, py: Python<'py>) -> Csc<'py> {
        let m = py.detach(|| self.inner.mass_matrix().clone());
        csc(py, &m)
    }
    /// The tangent stiffness at e (n_dofs,) as CSC parts (data, indices, indptr, shape).
    fn tangent_stiffness_csc<'py>(
        &self,
        py: Python<'py>,
        e: &Bound<'py, PyAny>,
    ) -> PyResult<Csc<'py>> {
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        let k = py.detach(|| self.inner.tangent_stiffness(&e)).py(py)?;
        Ok(csc(py, &k))
    }
    /// Generalized gravity forces (n_dofs,) for the acceleration g (3,).
    fn gravity_forces<'py>(
        &self,
        py: Python<'py>,
        g: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let g = vec3(py, g, "g")?;
        Ok(to_array1(py, self.inner.gravity_forces(g)))
    }
    /// Internal elastic forces (n_dofs,) at e (n_dofs,).
    fn internal_forces<'py>(
        &self,
        py: Python<'py>,
        e: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        let f = py.detach(|| self.inner.internal_forces(&e)).py(py)?;
        Ok(to_array1(py, f))
    }
    /// Write state e (n_dofs,) and velocity (n_dofs,) to a ParaView .vtu file: displacement,
    /// velocity, green_lagrange_strain, and for a fluid pressure, J and D (the rate of
    /// deformation, 9 components row-major; with a velocity).
    #[pyo3(signature = (path, e, velocity = None, subdivisions = 4))]
    fn write_vtu(
        &self,
        py: Python<'_>,
        path: std::path::PathBuf,
        e: &Bound<'_, PyAny>,
        velocity: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = args::int::subdivisions)] subdivisions: i64,
    ) -> PyResult<()> {
        let n = self.inner.n_dofs();
        let subdivisions = int_in(
            py,
            subdivisions,
            "subdivisions",
            1,
            crate::mesh::MAX_SUBDIVISIONS,
        )?;
        let e = vector(py, e, "e", n)?;
        let v = velocity.map(|v| vector(py, v, "velocity", n)).transpose()?;
        let model = &self.inner;
        if model.n_parts() == 1 {
            return py
                .detach(|| {
                    ancf_core::vtk::write_model_vtu(&path, model, &e, v.as_deref(), subdivisions)
                })
                .py(py);
        }
        // one file per part, `<stem>.<part>.vtu` beside `path`
        for (p, part) in model.parts().iter().enumerate() {
            let file = part_file(&path, part.name());
            let r = model.part_dofs(p);
            let vp = v.as_ref().map(|v| &v[r.clone()]);
            py.detach(|| {
                ancf_core::vtk::write_part_vtu(&file, part, &e[r.clone()], vp, subdivisions)
            })
            .map_err(|err| named(&format!("part {:?}", part.name()), err))
            .py(py)?;
        }
        Ok(())
    }
    /// Strain energy at e (n_dofs,).
    fn strain_energy(&self, py: Python<'_>, e: &Bound<'_, PyAny>) -> PyResult<f64> {
        let e = vector(py, e, "e", self.inner.n_dofs())?;
        py.detach(|| self.inner.strain_energy(&e)).py(py)
    }
    /// Consistent forces (n_dofs,) of a uniform traction (3,) on the faces in the plane
    /// X[axis] = value (axis 0, 1 or 2).
    fn traction_forces<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::int::axis)] axis: i64,
        #[pyo3(from_py_with = args::float::value)] value: f64,
        traction: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let axis = int_in(py, axis, "axis", 0, 2)?;
        let value = finite(py, value, "value")?;
        let t = vec3(py, traction, "traction")?;
        let model = &self.inner;
        if model.n_parts() == 1 {
            let f = traction_forces(model.mesh(), axis, value, &|_| t).py(py)?;
            return Ok(to_array1(py, f));
        }
        // every part with faces on the plane
        let mut f = vec![0.0; model.n_dofs()];
        let mut found = false;
        for (p, part) in model.parts().iter().enumerate() {
            if let Ok(fp) = traction_forces(part.mesh(), axis, value, &|_| t) {
                f[model.part_dofs(p)].copy_from_slice(&fp);
                found = true;
            }
        }
        if !found {
            return Err(input_error(
                py,
                format!(
                    "no element face of any part lies on the plane X{} = {value}",
                    axis + 1
                ),
            ));
        }
        Ok(to_array1(py, f))
    }

    /// Generalized-alpha dynamics in the reduced coordinates of `constraints` (plus clamps).
    /// Returns a dict of numpy arrays: t (n,), kinetic, strain_energy (alias strain),
    /// external_work, dissipated, violation, newton (n,), probes (n, n_probes, 3) positions of
    /// the probe points, state and velocity (n_dofs,) at the end, states (k, n_dofs) at
    /// states_t (k,) every `states_every` steps (if given), and the run summary (steps,
    /// rejected_steps, newton_iterations, factorizations, wall_time, t_final, n_reduced,
    /// smallest_step, warnings, status) both at the top level and as `summary` (a run that
    /// ended early: the counters up to there). `callback(step_info)` is called after every step (step_info: t, step, newton, kinetic, strain_energy, external_work,
    /// dissipated, violation, state, velocity); a true return value stops the run (status
    /// "stopped"). Ctrl-C raises `ancf.RunInterrupted` with the result so far as `.partial`.
    /// Settings left None take `DynamicOptions::default()`.
    #[pyo3(
        signature = (t_end, dt, clamped_nodes = Vec::new(), constraints = None, initial_state = None, initial_velocity = None, gravity = None, rho_inf = None, probes = None, forces = None, max_iterations = None, tolerance = None, callback = None, states_every = None, linear_solver = None, bodies = None, joints = None),
        text_signature = "(self, /, t_end, dt, clamped_nodes=(), constraints=None, initial_state=None, initial_velocity=None, gravity=None, rho_inf=None, probes=None, forces=None, max_iterations=None, tolerance=None, callback=None, states_every=None, linear_solver=None, bodies=None, joints=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::float::t_end)] t_end: f64,
        #[pyo3(from_py_with = args::float::dt)] dt: f64,
        #[pyo3(from_py_with = args::ints::clamped_nodes)] clamped_nodes: Vec<i64>,
        constraints: Option<&Bound<'py, PyConstraints>>,
        initial_state: Option<&Bound<'py, PyAny>>,
        initial_velocity: Option<&Bound<'py, PyAny>>,
        gravity: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = args::opt_float::rho_inf)] rho_inf: Option<f64>,
        probes: Option<&Bound<'py, PyAny>>,
        forces: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = args::opt_int::max_iterations)] max_iterations: Option<i64>,
        #[pyo3(from_py_with = args::opt_float::tolerance)] tolerance: Option<f64>,
        callback: Option<Py<PyAny>>,
        #[pyo3(from_py_with = args::opt_int::states_every)] states_every: Option<i64>,
        linear_solver: Option<&str>,
        bodies: Option<Vec<crate::bodies::BodyArg>>,
        joints: Option<Vec<crate::bodies::JointArg>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        crate::run::inline_rayon();
        let model = self.inner.clone();
        let n = model.n_dofs();
        let clamped = indices(py, &clamped_nodes, "clamped_nodes: clamped node")?;
        let cons = self.with_clamps(py, constraints, &clamped)?;
        let (bodies, joints) = (bodies.unwrap_or_default(), joints.unwrap_or_default());
        if bodies.is_empty() && !joints.is_empty() {
            return Err(input_error(py, "joints: joints need bodies".into()));
        }
        // with bodies: the joints' rows after the constraints', one elimination of all
        let (system, red) = if bodies.is_empty() {
            (None, cons.reduce().py(py)?)
        } else {
            let (sys, rows) = crate::bodies::system(py, &model, &bodies, &joints)?;
            let mut all = cons.rows().to_vec();
            all.extend(rows);
            let red = ancf_core::Reduction::new(sys.n_full(), &all, 1e-10).py(py)?;
            (Some(sys), red)
        };
        let mut e0 = match initial_state {
            Some(e) => vector(py, e, "initial_state", n)?,
            None => model.reference_state().to_vec(),
        };
        let mut v0 = match initial_velocity {
            Some(v) => vector(py, v, "initial_velocity", n)?,
            None => vec![0.0; n],
        };
        if let Some(sys) = &system {
            // the bodies at their given poses, at rest
            e0.extend_from_slice(&sys.initial_state()[n..]);
            v0.resize(sys.n_full(), 0.0);
        }
        let points = match probes {
            Some(p) => points(py, p, "probes")?,
            None => Vec::new(),
        };
        // each probe in its part (the first holding its point)
        let located = points
            .iter()
            .enumerate()
            .map(|(k, &x)| {
                Probe::at_point_in_model(&model, x).map_err(|e| {
                    let name = if model.n_parts() == 1 {
                        "probes".to_string()
                    } else {
                        format!("probes[{k}]")
                    };
                    named(&name, e)
                })
            })
            .collect::<ancf_core::Result<Vec<_>>>()
            .py(py)?;
        let defaults = DynamicOptions::default();
        let opts = DynamicOptions {
            dt: finite(py, dt, "dt")?,
            t_end: finite(py, t_end, "t_end")?,
            rho_inf: opt_finite(py, rho_inf, "rho_inf")?.unwrap_or(defaults.rho_inf),
            max_iterations: opt_int_in(py, max_iterations, "max_iterations", 1, MAX_ITERATIONS)?
                .unwrap_or(defaults.max_iterations),
            tolerance: opt_finite(py, tolerance, "tolerance")?.unwrap_or(defaults.tolerance),
            gravity: gravity.map(|g| vec3(py, g, "gravity")).transpose()?,
            forces: forces.map(|f| vector(py, f, "forces", n)).transpose()?,
            linear_solver: linear_solver
                .map(LinearSolverKind::from_name)
                .transpose()
                .py(py)?
                .unwrap_or_default(),
            ..defaults
        };
        let mut series = Series::keeping(
            opt_int_in(py, states_every, "states_every", 1, usize::MAX)?.unwrap_or(0),
        );
        let n_probes = located.len();
        let watch = Watch::new(callback);
        // the run every front end shares (ancf_core::scene::problem): its rows are the probes'
        // positions, then the recorded values (TRAILING_COLUMNS)
        let mut problem = Problem::flexible(&model, red, e0, v0, located, opts);
        problem.run.system = system;
        let outcome = py.detach(|| {
            problem.run(
                &mut |row| {
                    series.push(row, 3 * n_probes);
                    if watch.has_callback() {
                        watch.step(|py| step_info(py, row, 3 * n_probes))
                    } else {
                        watch.step(|py| Ok(PyDict::new(py)))
                    }
                },
                &mut |_| false,
                None,
                ("", ""),
            )
        });
        let result = outcome.py(py)?.result;
        let (opts, red) = (&problem.run.options, &problem.run.reduction);
        let out = series.to_dict(py, n_probes)?;
        out.set_item("n_reduced", red.n_reduced)?;
        finish_run(py, out, opts, result, watch)
    }

    /// Static equilibrium; settings left None take `StaticOptions::default()`. Returns the state
    /// and a dict (iterations, residual, ...; with constraints also n_reduced, rank, redundant).
    #[pyo3(signature = (clamped_nodes, nodal_forces = None, gravity = None, load_steps = None, forces = None, fixed_dofs = None, max_iterations = None, tolerance = None, constraints = None))]
    #[allow(clippy::too_many_arguments)]
    fn solve_static<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = args::ints::clamped_nodes)] clamped_nodes: Vec<i64>,
        nodal_forces: Option<&Bound<'py, PyDict>>,
        gravity: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = args::opt_int::load_steps)] load_steps: Option<i64>,
        forces: Option<&Bound<'py, PyAny>>,
        #[pyo3(from_py_with = args::opt_ints::fixed_dofs)] fixed_dofs: Option<Vec<i64>>,
        #[pyo3(from_py_with = args::opt_int::max_iterations)] max_iterations: Option<i64>,
        #[pyo3(from_py_with = args::opt_float::tolerance)] tolerance: Option<f64>,
        constraints: Option<&Bound<'py, PyConstraints>>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyDict>)> {
        let n = self.inner.n_dofs();
        let clamped = indices(py, &clamped_nodes, "clamped_nodes: clamped node")?;
        let fixed_dofs = indices(py, &fixed_dofs.unwrap_or_default(), "fixed_dofs: DOF")?;
        // (with constraints the elimination names them: `fixed_dofs: DOF ...`)
        if let Some(d) = fixed_dofs
            .iter()
            .find(|&&d| d >= n && constraints.is_none())
        {
            return Err(input_error(
                py,
                format!("fixed_dofs: fixed DOF {d} does not exist (the model has {n} DOF)"),
            ));
        }
        if clamped.is_empty() && fixed_dofs.is_empty() && constraints.is_none() {
            return Err(input_error(
                py,
                "clamped_nodes: the model has no supports (no clamped nodes, fixed DOFs or constraints), so its rigid-body motion is free and the static problem is singular; clamp nodes or fix DOFs".into(),
            ));
        }
        let mut problem = StaticProblem {
            fixed_dofs: Vec::new(),
            nodal_forces: nodal_forces_from(py, nodal_forces, self.inner.n_nodes())?,
            forces: forces.map(|f| vector(py, f, "forces", n)).transpose()?,
            gravity: gravity.map(|g| vec3(py, g, "gravity")).transpose()?,
        };
        let defaults = StaticOptions::default();
        if let Some(t) = tolerance.filter(|&t| t.is_finite() && t <= 0.0) {
            return Err(input_error(
                py,
                format!("tolerance must be positive, got {t}"),
            ));
        }
        let opts = StaticOptions {
            load_steps: opt_int_in(py, load_steps, "load_steps", 1, MAX_LOAD_STEPS)?
                .unwrap_or(defaults.load_steps),
            max_iterations: opt_int_in(py, max_iterations, "max_iterations", 1, MAX_ITERATIONS)?
                .unwrap_or(defaults.max_iterations),
            tolerance: opt_finite(py, tolerance, "tolerance")?.unwrap_or(defaults.tolerance),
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
                let model = self.inner.clone();
                cancellable_static(py, opts, move |opts| model.solve_static(&problem, &opts))?
            }
            Some(c) => {
                self.solve_constrained(py, &problem, &opts, c, &clamped, &fixed_dofs, &info)?
            }
        };
        static_info(&sol, &info)?;
        Ok((to_array1(py, sol.e), info))
    }
}

/// `obj` as a compiled part: an `ancf._ancf.Part` or an `ancf.Part` (its `_inner`).
pub(crate) fn part_of<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyPart>> {
    if let Ok(p) = obj.cast::<PyPart>() {
        return Ok(p.clone());
    }
    Ok(obj.getattr("_inner")?.cast_into::<PyPart>()?)
}

/// The file of part `name` of a model's VTU frame `path`: `<stem>.<name>.vtu` beside it.
fn part_file(path: &std::path::Path, name: &str) -> std::path::PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(|| std::ffi::OsString::from("model"), |s| s.to_os_string());
    let mut file = stem;
    file.push(format!(".{name}.vtu"));
    path.with_file_name(file)
}
