//! Scene files (TOML or JSON): a mesh, a material, supports, loads, solver settings and probes.
//! In three parts: [`spec`] (the fields as written), [`build`] (the one path from a spec to a
//! run: model, constraints, bodies, reduction, initial state, probes, options) and this module
//! (parse, run, report).
//! Unknown or misspelled fields are errors that name the field (serde `deny_unknown_fields`);
//! values out of range are errors that name the field too (`material.poisson_ratio: ...`).
//!
//! ```toml
//! [mesh]
//! element = "brick"            # "brick", "hex8", "ancf_tet", "ancf_tet_qp" or "tet4"
//! size = [1.0, 0.1, 0.1]        # box edge lengths (m)
//! cells = [16, 1, 1]
//! origin = [0.0, 0.0, 0.0]      # optional
//! quadrature = 4                # optional: Gauss points per direction
//!
//! [material]
//! model = "saint_venant_kirchhoff"   # or "neo_hookean"
//! young_modulus = 1.0e7
//! poisson_ratio = 0.3
//! density = 1000.0
//!
//! [[clamp]]                     # all coordinates of the nodes on the plane X[axis] = value
//! axis = 0
//! value = 0.0
//!
//! [loads]
//! gravity = [0.0, 0.0, -9.81]   # optional
//! [[loads.traction]]            # uniform traction (N/m^2) on the faces in a plane
//! axis = 0
//! value = 1.0
//! traction = [0.0, 0.0, -1.0e3]
//! [[loads.nodal]]               # force (N) on a node's position
//! node = 3
//! force = [0.0, 0.0, -1.0]
//!
//! [static]
//! load_steps = 4
//! max_iterations = 25
//! tolerance = 1e-10
//!
//! [output]
//! probes = [[1.0, 0.05, 0.05]]  # reference points whose displacement is reported
//! ```
//!
//! A dynamic run adds `[dynamics]` (`t_end`, `dt`, `rho_inf`, `output_every`, `integrator`,
//! `tolerance`, `max_iterations`), `[[probe]]`s, optionally `[constraints]`, rigid bodies
//! (`[[body]]`: name, mass, inertia about the centre, position, orientation, velocities,
//! `carries_mesh`) and `[[joint]]`s (revolute / spherical / fixed, to the ground, the mesh or a
//! body, with a `drive` on revolute joints to the ground). See `scenes/pendulum_*.toml`.
//!
//! A fluid: `[material] model = "newtonian_fluid"` with `density`, `viscosity`, `bulk_modulus`
//! and optionally `bulk_viscosity` (no `young_modulus` / `poisson_ratio` / `damping`), usually
//! in a tank:
//!
//! ```toml
//! [container]
//! size = [1.0, 1.0, 1.0]        # a, b, c (m)
//! origin = [0.0, 0.0, 0.0]      # optional: default the mesh's origin
//! walls = ["x-", "x+", "y-", "y+", "bottom"]   # the default (open top); "lid" closes it
//! motion = { x = { harmonic = { amplitude = 0.3, omega = 3.0 } } }   # x_c(t) per axis
//! ```
//!
//! Each wall is a moving slip plane on the mesh nodes lying on it; the rows gain the columns
//! `wall_<name>_fx, _fy, _fz` (N, the force on the wall by the fluid, see [`walls`]) and
//! `wall_work` (J, the work the moving walls did on the fluid since t = 0: the energy balance
//! is `kinetic + strain_energy - external_work + dissipated - wall_work = const`).
//! Probe kinds for fluids: `mass_centre` (no point; 6 columns, position and velocity of the
//! mass centre) and `pressure` (at a point; `_J, _p`, the penalty pressure `-k (J - 1)`).

pub mod build;
pub mod canonical;
pub mod check;
pub mod locate;
mod observer;
pub mod problem;
pub mod schema;
pub mod spec;
pub mod validate;
pub mod walls;

pub use check::CheckReport;
pub use spec::*;

pub use crate::checkpoint::Checkpoint;
use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use crate::model::Model;
use crate::output::probe::Probe;
use crate::statics::{StaticOptions, StaticProblem, StaticSolution};
use build::field;
use observer::{mesh_report, MeshReport};
use serde::Serialize;
use std::sync::Arc;

/// What [`Scene::run_dynamic`] hands the rows to: `(step, t, values, full state)`.
pub type Observer<'a> = dyn FnMut(usize, f64, &[f64], &[f64]) -> Result<()> + 'a;

/// One output row of a dynamic run as [`Scene::run_dynamic_rows`] hands it out: the step, the
/// time, the probe values, the full state and velocity (the mesh's coordinates, then 12
/// natural coordinates per body) and the model (for the fields of a VTU frame).
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    /// The accepted step's number (0 at t = 0).
    pub step: usize,
    /// Time (s).
    pub t: f64,
    /// The row's values, in the order of [`Scene::probe_columns`].
    pub values: &'a [f64],
    /// The full state: the mesh's coordinates, then 12 natural coordinates per body.
    pub e: &'a [f64],
    /// Its time derivative.
    pub v: &'a [f64],
    /// The model the state belongs to.
    pub model: &'a Model,
}

/// What [`Scene::run_dynamic_rows`] hands the rows to.
pub type RowObserver<'a> = dyn FnMut(&Row<'_>) -> Result<()> + 'a;

/// The columns after the probe values on every row of a dynamic run (the step's recorded
/// values, [`crate::dynamics::StepInfo::recorded`]).
pub use crate::integrator::TRAILING_COLUMNS;

/// Checkpoints of a scene run ([`Scene::run_dynamic_checkpointed`], see
/// [`crate::checkpoint`]).
pub struct CheckpointPlan<'a> {
    /// A checkpoint every this many accepted steps (0: only when the run stops early); the
    /// scene's `output.checkpoint_every` is the usual value.
    pub every: usize,
    /// Continue this checkpoint (its scene must be this scene).
    pub resume: Option<&'a Checkpoint>,
    /// Receives each checkpoint, without its `scene_name` and output state (the writer of the
    /// run's files adds them, `RunFiles::output_state` (output/run_files.rs)).
    pub save: &'a mut dyn FnMut(Checkpoint) -> Result<()>,
}

/// A dynamic run's report as JSON.
pub fn report_json(rep: &DynamicReport) -> Result<String> {
    serde_json::to_string(rep).map_err(|e| AncfError::Scene(e.to_string()))
}

/// What a dynamic run reports.
#[derive(Debug, Clone, Serialize)]
pub struct DynamicReport {
    /// The element kind's scene name (`"brick"`, `"hex8"`, `"ancf_tet"`, ...; the parts' kinds
    /// joined by `+` in a model of several kinds).
    pub element: String,
    /// Coordinates of the mesh (of every part).
    pub n_dofs: usize,
    /// Number of rigid bodies (12 natural coordinates each, after the mesh's).
    pub n_bodies: usize,
    /// Unknowns the integrator solved for, after the linear constraints were eliminated.
    pub n_reduced: usize,
    /// Scalar linear constraint rows given to the elimination (kept and redundant).
    pub constraint_rows: usize,
    /// Rows dropped as redundant (dependent with a consistent right-hand side).
    pub redundant_constraints: usize,
    /// Accepted time steps.
    pub steps: usize,
    /// Steps rejected and retried with a smaller step.
    pub rejected_steps: usize,
    /// Newton iterations over the run.
    pub newton_iterations: usize,
    /// Numeric factorizations of the iteration matrix (preconditioner updates for Krylov).
    pub factorizations: usize,
    /// "direct" or "iterative", and the Krylov iterations over the run.
    pub linear_solver: &'static str,
    /// Krylov iterations over the run (0 with the direct solver).
    pub linear_iterations: usize,
    /// Wall-clock time of the integration (s).
    pub wall_time_s: f64,
    /// The time of the last accepted step: `dynamics.t_end` exactly for a finished run.
    pub t_final: f64,
    /// The smallest step the step rejection reached (`dynamics.dt` when none was rejected).
    pub smallest_step: f64,
    /// Largest constraint violation over the accepted states (see
    /// [`crate::integrator::StepInfo::constraint_violation`]).
    pub max_constraint_violation: f64,
    /// Kinetic energy at the last state (J).
    pub final_kinetic: f64,
    /// Strain energy at the last state (J).
    pub final_strain: f64,
    /// Where the wall time went (residual, assembly, factorization, solve, constraints, output).
    pub time_split_s: crate::integrator::Timings,
    /// Peak resident memory of the process at the end of the run (bytes; Linux only).
    pub peak_memory_bytes: Option<u64>,
    /// What the user should know ([`crate::integrator::run_warnings`]): dt > t_end, more
    /// rejected than accepted steps, a step halved below dt / 8.
    pub warnings: Vec<String>,
}

/// A dynamic run that did not finish: the error that ended it, and the report of the run up
/// to there (None when it failed before its first step: the scene did not build).
#[derive(Debug, Clone)]
pub struct FailedRun {
    /// What ended the run.
    pub error: AncfError,
    /// The report of the run up to there (None: it failed before its first step).
    pub report: Option<DynamicReport>,
}

/// Displacement of a probe point.
#[derive(Debug, Clone, Serialize)]
pub struct ProbeResult {
    /// The reference point asked for (m).
    pub point: [f64; 3],
    /// The element it was located in (the first holding it).
    pub element: usize,
    /// Its position at equilibrium (m).
    pub position: [f64; 3],
    /// Position minus reference position (m).
    pub displacement: [f64; 3],
}

/// What a static run reports.
#[derive(Debug, Clone, Serialize)]
pub struct StaticReport {
    /// The element kind's scene name.
    pub element: String,
    /// Number of mesh nodes.
    pub n_nodes: usize,
    /// Number of elements.
    pub n_elements: usize,
    /// Coordinates of the mesh (of every part).
    pub n_dofs: usize,
    /// Unknowns solved for (coordinates left free by the clamps and constraints).
    pub n_free: usize,
    /// Load increments of the Newton driver.
    pub load_steps: usize,
    /// Newton iterations summed over the load steps.
    pub newton_iterations: usize,
    /// Newton iterations of each load step.
    pub iterations_per_step: Vec<usize>,
    /// Final residual norm.
    pub residual: f64,
    /// Wall-clock time of the elimination and the Newton solve (s).
    pub wall_time_s: f64,
    /// Displacement (m) of the point at the centre of the box's `X1 = max` face (`origin + (a, b/2,
    /// c/2)`), the cantilever's tip.
    pub tip_displacement: [f64; 3],
    /// The `[output] probes` points, in their order.
    pub probes: Vec<ProbeResult>,
}

/// The element kind of a model (`brick3843`), or its parts' kinds joined by `+` in the parts'
/// order, each once (`brick3843+hex8`).
pub fn element_names(model: &Model) -> String {
    let mut names: Vec<&str> = Vec::new();
    for p in model.parts() {
        let n = p.mesh().kind().name();
        if !names.contains(&n) {
            names.push(n);
        }
    }
    names.join("+")
}

impl Scene {
    /// Parse a scene from TOML text.
    /// Every number is checked finite ([`Scene::validate`]).
    pub fn from_toml(text: &str) -> Result<Self> {
        Self::from_toml_named(text, "<toml>")
    }

    /// [`Scene::from_toml`] with errors citing `file` (`dynamics.dt must be positive and
    /// finite, got 0 (scene.toml:14)`, then the line and a caret).
    pub fn from_toml_named(text: &str, file: &str) -> Result<Self> {
        let s = locate::parse_toml(text, file)?;
        s.validate().map_err(|e| locate::locate(e, text, file))?;
        Ok(s)
    }

    /// Check what needs no mesh: every number finite, sizes positive, cells at least 1 (the
    /// error names the field, e.g. `body[0] (holder).velocity[1]`). Parsing and building call it.
    pub fn validate(&self) -> Result<()> {
        validate::validate(self)
    }

    /// Parse a scene from JSON text (the same fields as the TOML file; what the Python
    /// `Scene.from_dict` sends).
    /// Errors name the field's path (`material.density: ...`).
    pub fn from_json(text: &str) -> Result<Self> {
        let s = validate::from_json(text)?;
        s.validate()?;
        Ok(s)
    }

    /// The scene as JSON (round-trips through [`Scene::from_json`]).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self).map_err(|e| AncfError::Scene(e.to_string()))
    }

    /// Read and parse a scene file.
    pub fn from_file(path: &std::path::Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| AncfError::Scene(format!("cannot read {}: {e}", path.display())))?;
        Self::from_toml_named(&text, &path.display().to_string())
    }

    /// Build everything a run builds (model, supports, conditions, bodies, joints, reduction,
    /// probes) without integrating, and report the sizes ([`check::check`]).
    pub fn check(&self) -> Result<CheckReport> {
        check::check(self)
    }

    /// The scene on the mesh of `cells`, as a study's mesh ladder takes it (`ancf sweep` and
    /// `ancf scan --cells`, Python's `work_precision`, the Dask sweep): on another mesh the
    /// probes' element indices name other elements, so they are dropped and each gradient jump
    /// is found from its point (and direction) on the new mesh. The same cells: a plain copy.
    pub fn on_cells(&self, cells: [usize; 3]) -> Scene {
        let mut sc = self.clone();
        // (a scene of [[part]]s has no one mesh ladder: the studies refuse it, see
        // Scene::single_mesh)
        if let Some(m) = sc.mesh.as_mut().filter(|m| m.cells != cells) {
            m.cells = cells;
            for p in &mut sc.probe {
                p.elements = None;
            }
        }
        sc
    }

    /// The scene's mesh (cheap: no model, geometry cache or sparsity pattern); for a scene of
    /// `[[part]]`s the first part's ([`Scene::build_meshes`]).
    pub fn build_mesh(&self) -> Result<Mesh> {
        build::mesh(self)
    }

    /// The parts' names and meshes, in the parts' order (one, unnamed, for a `[mesh]` scene).
    pub fn build_meshes(&self) -> Result<Vec<(String, Mesh)>> {
        let names = self
            .part_views()?
            .iter()
            .map(|v| v.name.to_string())
            .collect::<Vec<_>>();
        Ok(names.into_iter().zip(build::part_meshes(self)?).collect())
    }

    /// The model, the static problem and its options. The problem's `fixed_dofs` lists the
    /// clamped coordinates (what [`Model::solve_static`] holds, as constraint rows); the scene's
    /// own runs take the supports as rows of [`build::Parts::constraints`].
    pub fn build(&self) -> Result<(Arc<Model>, StaticProblem, StaticOptions)> {
        let parts = build::parts(self)?;
        let mut problem = parts.problem;
        problem.fixed_dofs = parts.model.node_dofs(&parts.clamped)?;
        Ok((parts.model, problem, parts.static_options))
    }

    /// Build and solve the static problem (the supports and the loads of [`build::parts`], the
    /// reduced Newton of [`Model::solve_static_reduced`]).
    pub fn run_static(&self) -> Result<(StaticReport, StaticSolution, Arc<Model>)> {
        let parts = build::parts(self)?;
        // the solver's time, as Model::solve_static reports it: elimination and Newton
        let t0 = std::time::Instant::now();
        let red = build::static_constraints(self, &parts)?
            .reduce()
            .map_err(|e| field("clamp", e))?;
        let model = parts.model;
        let opts = parts.static_options;
        let mut sol = model.solve_static_reduced(&parts.problem, &red, &opts)?;
        sol.wall_time = t0.elapsed().as_secs_f64();
        let probe = |p: [f64; 3]| -> Result<ProbeResult> {
            // the first part holding the point (the one mesh of a [mesh] scene)
            let part = (0..model.n_parts())
                .find(|&q| model.part(q).mesh().locate(p).is_ok())
                .unwrap_or(0);
            let mesh = model.part(part).mesh();
            let pr = Probe::at_point(mesh, p)?;
            let (mut r, mut r0) = (Vec::with_capacity(3), Vec::with_capacity(3));
            pr.evaluate(mesh, &sol.e[model.part_dofs(part)], &[], &mut r)?;
            pr.evaluate(mesh, mesh.reference_state(), &[], &mut r0)?;
            let Probe::Position { element, .. } = pr else {
                unreachable!("at_point gives a position probe")
            };
            Ok(ProbeResult {
                point: p,
                element,
                position: [r[0], r[1], r[2]],
                displacement: [r[0] - r0[0], r[1] - r0[1], r[2] - r0[2]],
            })
        };
        // the end of the parts' bounding box (the one mesh's box)
        let views = self.part_views()?;
        let (mut o, mut hi) = (views[0].mesh.origin, [f64::MIN; 3]);
        for v in &views {
            for d in 0..3 {
                o[d] = o[d].min(v.mesh.origin[d]);
                hi[d] = hi[d].max(v.mesh.origin[d] + v.mesh.size[d]);
            }
        }
        let s: [f64; 3] = std::array::from_fn(|d| hi[d] - o[d]);
        let tip = probe([o[0] + s[0], o[1] + 0.5 * s[1], o[2] + 0.5 * s[2]])?;
        let probes = self
            .output
            .probes
            .iter()
            .map(|p| probe(*p))
            .collect::<Result<Vec<_>>>()?;
        let report = StaticReport {
            element: element_names(&model),
            n_nodes: model.n_nodes(),
            n_elements: model.parts().iter().map(|p| p.mesh().n_elements()).sum(),
            n_dofs: model.n_dofs(),
            n_free: sol.n_free,
            load_steps: opts.load_steps,
            newton_iterations: sol.iterations,
            iterations_per_step: sol.iterations_per_step.clone(),
            residual: sol.residual,
            wall_time_s: sol.wall_time,
            tip_displacement: tip.displacement,
            probes,
        };
        Ok((report, sol, model))
    }

    /// The boxes of the bodies that have a `size`, at the full state `e` (mesh coordinates, then
    /// 12 per body): (body index, 8 corners in the brick node order).
    pub fn body_boxes(&self, n_mesh: usize, e: &[f64]) -> Vec<(usize, [[f64; 3]; 8])> {
        let mut out = Vec::new();
        for (b, spec) in self.body.iter().enumerate() {
            let (Some(sz), o) = (spec.size, n_mesh + 12 * b) else {
                continue;
            };
            if e.len() < o + 12 {
                continue;
            }
            let corner = |s: [f64; 3]| crate::output::probe::body_point(&e[o..o + 12], s);
            let h = sz.map(|x| 0.5 * x);
            let signs = [
                [-1.0, -1.0, -1.0],
                [1.0, -1.0, -1.0],
                [1.0, 1.0, -1.0],
                [-1.0, 1.0, -1.0],
                [-1.0, -1.0, 1.0],
                [1.0, -1.0, 1.0],
                [1.0, 1.0, 1.0],
                [-1.0, 1.0, 1.0],
            ];
            out.push((
                b,
                signs.map(|sg| corner([sg[0] * h[0], sg[1] * h[1], sg[2] * h[2]])),
            ));
        }
        out
    }

    /// How many of [`Scene::probe_columns`] are probe values (the rest: energies, violation,
    /// Newton iterations).
    pub fn n_probe_values(&self) -> usize {
        self.probe_columns().len() - TRAILING_COLUMNS.len()
    }

    /// The columns of `probes.csv` (`t` first, then [`Scene::probe_columns`]) with their units:
    /// s, m, m/s, Pa, N, J, or "1" for dimensionless values (strains, gradient jumps, J, the
    /// Newton count); the constraint violation mixes position rows (m) and gradient rows (1).
    pub fn csv_columns(&self) -> Vec<(String, &'static str)> {
        let mut units: Vec<&'static str> = vec!["s"];
        for p in &self.probe {
            units.extend_from_slice(match p.kind {
                ProbeKind::Velocity => &["m/s"; 3][..],
                ProbeKind::Position | ProbeKind::Body => &["m"; 3][..],
                ProbeKind::Strain => &["1"; 3][..],
                ProbeKind::MassCentre => &["m", "m", "m", "m/s", "m/s", "m/s"][..],
                ProbeKind::Pressure => &["1", "Pa"][..],
                ProbeKind::GradientJump => &["1"; 9][..],
            });
        }
        if let Some(c) = &self.container {
            units.extend(std::iter::repeat_n("N", 3 * c.walls.len()));
            units.push("J");
        }
        units.extend_from_slice(&["J", "J", "J", "J", "m or 1", "1"]);
        std::iter::once("t".to_string())
            .chain(self.probe_columns())
            .zip(units)
            .collect()
    }

    /// Names of the probe columns, in output order.
    pub fn probe_columns(&self) -> Vec<String> {
        let mut out: Vec<String> = self
            .probe
            .iter()
            .flat_map(|p| p.kind.columns(&p.name))
            .collect();
        // then the container's wall forces (N, on the wall by the fluid; see [`walls`])
        if let Some(c) = &self.container {
            for w in &c.walls {
                out.extend(["fx", "fy", "fz"].map(|k| format!("wall_{w}_{k}")));
            }
            // the work of the moving walls since t = 0 (J, see [`walls`])
            out.push("wall_work".into());
        }
        // every row ends with the energies, the constraint violation and the Newton iterations
        out.extend(TRAILING_COLUMNS.map(String::from));
        out
    }

    /// Build and run the dynamic problem. `observe(step, t, values, e)` receives the probe values
    /// and the full state (the mesh's coordinates, then 12 natural coordinates per body) every
    /// `output_every` steps (and at t = 0 and t_end); an error in the run is returned after the
    /// values computed so far were handed out.
    pub fn run_dynamic(&self, observe: &mut Observer<'_>) -> Result<DynamicReport> {
        self.run_dynamic_until(observe, &mut || false)
    }

    /// [`Scene::run_dynamic`] that asks `stop()` after every accepted step: when it says true,
    /// that step's row goes to `observe` (whatever `output_every` says) and the run ends with
    /// [`AncfError::Interrupted`] naming the time reached. The CLI stops on SIGINT / SIGTERM so.
    pub fn run_dynamic_until(
        &self,
        observe: &mut Observer<'_>,
        stop: &mut dyn FnMut() -> bool,
    ) -> Result<DynamicReport> {
        self.run_dynamic_counted(&mut |r| observe(r.step, r.t, r.values, r.e), stop)
            .map_err(|f| f.error)
    }

    /// [`Scene::run_dynamic_until`] handing out [`Row`]s: the velocity and the model as well
    /// (what `RunFiles::row_with` (output/run_files.rs) writes the
    /// VTU frames' velocity, pressure, `J` and `D` from).
    pub fn run_dynamic_rows(
        &self,
        observe: &mut RowObserver<'_>,
        stop: &mut dyn FnMut() -> bool,
    ) -> Result<DynamicReport> {
        self.run_dynamic_counted(observe, stop).map_err(|f| f.error)
    }

    /// [`Scene::run_dynamic_rows`] that, when the run ends early (a failure midway, a stop),
    /// also hands back the report up to there: the same counters as a finished run (steps,
    /// rejections, Newton iterations, factorizations, wall time and its split, DOF, t_final).
    pub fn run_dynamic_counted(
        &self,
        observe: &mut RowObserver<'_>,
        stop: &mut dyn FnMut() -> bool,
    ) -> std::result::Result<DynamicReport, Box<FailedRun>> {
        self.run_dynamic_checkpointed(observe, &mut |_| stop(), None)
    }

    /// [`Scene::run_dynamic_counted`] with checkpoints (`plan`, see [`CheckpointPlan`]): from
    /// a checkpoint's state when `plan.resume` is given (refused if the scene changed, naming
    /// the fields), handing a [`Checkpoint`] to `plan.save` every `plan.every` accepted steps
    /// and when the run stops early (a stop request, a failed step). `stop(step)` is asked
    /// after every accepted step with the step's number. At a stop, the stop's own row (of a
    /// step that is not an output step) goes to `observe` after the checkpoint was saved, so
    /// the checkpoint's output state holds only the rows an uninterrupted run writes.
    pub fn run_dynamic_checkpointed(
        &self,
        observe: &mut RowObserver<'_>,
        stop: &mut dyn FnMut(usize) -> bool,
        plan: Option<CheckpointPlan<'_>>,
    ) -> std::result::Result<DynamicReport, Box<FailedRun>> {
        let unbuilt = |error| {
            Box::new(FailedRun {
                error,
                report: None,
            })
        };
        let resume = plan.as_ref().and_then(|p| p.resume);
        let (scene_json, scene_hash) = match &plan {
            Some(_) => canonical::checkpoint_identity(self).map_err(unbuilt)?,
            None => (String::new(), String::new()),
        };
        if let Some(ck) = resume {
            ck.check_scene(self).map_err(unbuilt)?;
        }
        build::dynamics(self).map_err(unbuilt)?;
        let parts = build::parts(self).map_err(unbuilt)?;
        let run = build::dynamic_run(self, &parts).map_err(unbuilt)?;
        let problem = problem::Problem {
            model: &parts.model,
            walls: &parts.walls,
            run,
        };
        let out = problem
            .run(observe, stop, plan, (&scene_json, &scene_hash))
            .map_err(unbuilt)?;
        let (model, red, opts) = (problem.model, &problem.run.reduction, &problem.run.options);
        let report = |sum: &crate::dynamics::DynamicSummary| {
            self.dynamic_report(mesh_report(model, red), opts, sum, &out)
        };
        match &out.result {
            Ok(sum) => Ok(report(sum)),
            Err(u) => Err(Box::new(FailedRun {
                report: Some(report(&u.summary)),
                error: u.error.clone(),
            })),
        }
    }

    /// The report of a dynamic run: the sizes, the integrator's counters `sum`, what the
    /// observer carried (the largest violation, the last energies) and the warnings.
    fn dynamic_report(
        &self,
        sizes: MeshReport,
        opts: &crate::dynamics::DynamicOptions,
        sum: &crate::dynamics::DynamicSummary,
        out: &problem::Outcome,
    ) -> DynamicReport {
        DynamicReport {
            element: sizes.element,
            n_dofs: sizes.n_dofs,
            n_bodies: self.body.len(),
            n_reduced: sizes.n_reduced,
            constraint_rows: sizes.constraint_rows,
            redundant_constraints: sizes.redundant_constraints,
            steps: sum.steps,
            rejected_steps: sum.rejected_steps,
            newton_iterations: sum.newton_iterations,
            factorizations: sum.factorizations,
            linear_solver: sum.linear_solver,
            linear_iterations: sum.linear_iterations,
            wall_time_s: sum.wall_time,
            t_final: sum.t_final,
            smallest_step: sum.smallest_step,
            max_constraint_violation: out.max_violation,
            final_kinetic: out.last_energies.0,
            final_strain: out.last_energies.1,
            time_split_s: sum.timings,
            peak_memory_bytes: sum.peak_memory,
            warnings: crate::integrator::run_warnings(opts, sum),
        }
    }
}
