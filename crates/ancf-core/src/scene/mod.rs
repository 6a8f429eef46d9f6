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
pub mod check;
pub mod spec;
pub mod validate;
pub mod walls;

pub use check::CheckReport;
pub use spec::*;

use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use crate::model::Model;
use crate::output::probe::Probe;
use crate::statics::{StaticOptions, StaticProblem, StaticSolution};
use build::{field, DynamicRun};
use serde::Serialize;
use std::sync::Arc;

/// What [`Scene::run_dynamic`] hands the rows to: `(step, t, values, full state)`.
pub type Observer<'a> = dyn FnMut(usize, f64, &[f64], &[f64]) -> Result<()> + 'a;

/// The columns after the probe values on every row of a dynamic run.
pub const TRAILING_COLUMNS: [&str; 6] = [
    "kinetic",
    "strain_energy",
    "external_work",
    "dissipated",
    "violation",
    "newton",
];

/// A dynamic run's report as JSON.
pub fn report_json(rep: &DynamicReport) -> Result<String> {
    serde_json::to_string(rep).map_err(|e| AncfError::Scene(e.to_string()))
}

/// What a dynamic run reports.
#[derive(Debug, Clone, Serialize)]
pub struct DynamicReport {
    pub element: String,
    pub n_dofs: usize,
    pub n_bodies: usize,
    pub n_reduced: usize,
    pub constraint_rows: usize,
    pub redundant_constraints: usize,
    pub steps: usize,
    pub rejected_steps: usize,
    pub newton_iterations: usize,
    pub factorizations: usize,
    /// "direct" or "iterative", and the Krylov iterations over the run.
    pub linear_solver: &'static str,
    pub linear_iterations: usize,
    pub wall_time_s: f64,
    pub t_final: f64,
    pub max_constraint_violation: f64,
    pub final_kinetic: f64,
    pub final_strain: f64,
    /// Where the wall time went (residual, assembly, factorization, solve, constraints, output).
    pub time_split_s: crate::integrator::Timings,
    /// Peak resident memory of the process at the end of the run (bytes; Linux only).
    pub peak_memory_bytes: Option<u64>,
}

/// Displacement of a probe point.
#[derive(Debug, Clone, Serialize)]
pub struct ProbeResult {
    pub point: [f64; 3],
    pub element: usize,
    pub position: [f64; 3],
    pub displacement: [f64; 3],
}

/// What a static run reports.
#[derive(Debug, Clone, Serialize)]
pub struct StaticReport {
    pub element: String,
    pub n_nodes: usize,
    pub n_elements: usize,
    pub n_dofs: usize,
    pub n_free: usize,
    pub load_steps: usize,
    pub newton_iterations: usize,
    pub iterations_per_step: Vec<usize>,
    pub residual: f64,
    pub wall_time_s: f64,
    pub tip_displacement: [f64; 3],
    pub probes: Vec<ProbeResult>,
}

impl Scene {
    /// Parse a scene from TOML text.
    /// Every number is checked finite ([`Scene::validate`]).
    pub fn from_toml(text: &str) -> Result<Self> {
        let s: Scene = toml::from_str(text)
            .map_err(|e| AncfError::Scene(validate::clean_message(&e.to_string())))?;
        s.validate()?;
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
        Self::from_toml(&text).map_err(|e| match e {
            AncfError::Scene(m) => AncfError::Scene(format!("{}: {m}", path.display())),
            other => other,
        })
    }

    /// Build everything a run builds (model, supports, conditions, bodies, joints, reduction,
    /// probes) without integrating, and report the sizes ([`check::check`]).
    pub fn check(&self) -> Result<CheckReport> {
        check::check(self)
    }

    /// The scene's mesh (cheap: no model, geometry cache or sparsity pattern).
    pub fn build_mesh(&self) -> Result<Mesh> {
        build::mesh(self)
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
        let red = parts.constraints.reduce().map_err(|e| field("clamp", e))?;
        let model = parts.model;
        let opts = parts.static_options;
        let mut sol = model.solve_static_reduced(&parts.problem, &red, &opts)?;
        sol.wall_time = t0.elapsed().as_secs_f64();
        let mesh = model.mesh();
        let probe = |p: [f64; 3]| -> Result<ProbeResult> {
            let pr = Probe::at_point(mesh, p)?;
            let (mut r, mut r0) = (Vec::with_capacity(3), Vec::with_capacity(3));
            pr.evaluate(mesh, &sol.e, &[], &mut r)?;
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
        let o = self.mesh.origin;
        let s = self.mesh.size;
        let tip = probe([o[0] + s[0], o[1] + 0.5 * s[1], o[2] + 0.5 * s[2]])?;
        let probes = self
            .output
            .probes
            .iter()
            .map(|p| probe(*p))
            .collect::<Result<Vec<_>>>()?;
        let report = StaticReport {
            element: mesh.kind().name().to_string(),
            n_nodes: mesh.n_nodes(),
            n_elements: mesh.n_elements(),
            n_dofs: mesh.n_dofs(),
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
        build::dynamics(self)?;
        let parts = build::parts(self)?;
        let run = build::dynamic_run(self, &parts)?;
        let model = &parts.model;
        let mesh = model.mesh();
        let DynamicRun {
            system,
            reduction: red,
            e0,
            v0,
            probes,
            options: opts,
            integrator,
            output_every,
        } = run;
        let t_end = opts.t_end;
        let mut step = 0usize;
        let mut max_violation: f64 = 0.0;
        let mut last = (0.0, 0.0);
        let mut values = Vec::new();
        let mut walls =
            walls::WallForces::new(model, &parts.walls, opts.gravity, opts.forces.as_deref())
                .with_reduction(&red);
        if system.is_none() {
            // no multipliers: the walls' accelerations from the equations of motion
            walls = walls.with_equations_of_motion(model, &red)?;
        }
        let mut record = |info: &crate::dynamics::StepInfo, e: &[f64], ev: &[f64]| -> Result<()> {
            max_violation = max_violation.max(info.constraint_violation);
            last = (info.kinetic, info.strain);
            let stopped = stop();
            walls.step(model, info.t, e, ev)?;
            if stopped || step.is_multiple_of(output_every) || info.t >= t_end * (1.0 - 1e-12) {
                values.clear();
                for p in &probes {
                    p.evaluate(mesh, e, ev, &mut values)?;
                }
                walls.evaluate(model, &mut values)?;
                values.extend_from_slice(&[
                    info.kinetic,
                    info.strain,
                    info.external_work,
                    info.dissipated,
                    info.constraint_violation,
                    info.newton_iterations as f64,
                ]);
                observe(step, info.t, &values, e)?;
            }
            if stopped {
                return Err(AncfError::Interrupted(format!(
                    "stopped at t = {:.6} (step {step}) on request",
                    info.t
                )));
            }
            step += 1;
            Ok(())
        };
        let sum = match &system {
            None if integrator == IntegratorKind::CentralDifference => {
                model.simulate_explicit(&red, &e0, &v0, &opts, &mut record)?
            }
            None => model.simulate(&red, &e0, &v0, &opts, &mut record)?,
            Some(sys) => sys.simulate(&red, &e0, &v0, &opts, &mut record)?,
        };
        Ok(DynamicReport {
            element: mesh.kind().name().to_string(),
            n_dofs: mesh.n_dofs(),
            n_bodies: self.body.len(),
            n_reduced: red.n_reduced,
            constraint_rows: red.rank + red.redundant.len(),
            redundant_constraints: red.redundant.len(),
            steps: sum.steps,
            rejected_steps: sum.rejected_steps,
            newton_iterations: sum.newton_iterations,
            factorizations: sum.factorizations,
            linear_solver: sum.linear_solver,
            linear_iterations: sum.linear_iterations,
            wall_time_s: sum.wall_time,
            t_final: sum.t_final,
            max_constraint_violation: max_violation,
            final_kinetic: last.0,
            final_strain: last.1,
            time_split_s: sum.timings,
            peak_memory_bytes: sum.peak_memory,
        })
    }
}
