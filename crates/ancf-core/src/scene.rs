//! Scene files (TOML): a mesh, a material, supports, loads, solver settings and probes.
//! Unknown or misspelled fields are errors that name the field (serde `deny_unknown_fields`);
//! values out of range are errors that name the field too (`material.poisson_ratio: ...`).
//!
//! ```toml
//! [mesh]
//! element = "brick"            # element kind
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

use crate::error::{AncfError, Result};
use crate::loads::{nodes_on_plane, traction_forces};
use crate::material::{Material, MaterialKind, NeoHookean, SaintVenantKirchhoff};
use crate::mesh::Mesh;
use crate::model::Model;
use crate::quadrature::rule_for;
use crate::statics::{StaticOptions, StaticProblem, StaticSolution};
use crate::ElementKind;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A whole scene file.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub mesh: MeshSpec,
    pub material: MaterialSpec,
    #[serde(default)]
    pub clamp: Vec<PlaneSpec>,
    #[serde(default)]
    pub loads: LoadSpec,
    #[serde(default, rename = "static")]
    pub statics: StaticSpec,
    #[serde(default)]
    pub output: OutputSpec,
    /// A dynamic run instead of a static one.
    #[serde(default)]
    pub dynamics: Option<DynamicSpec>,
    /// A rigid body on a revolute joint driven at phi(t) = rate t, holding the mesh through
    /// spherical joints at material points (its motion is prescribed, so the joints are
    /// prescribed motions of those points, eliminated as linear rheonomic constraints).
    #[serde(default)]
    pub driver: Option<DriverSpec>,
    #[serde(default)]
    pub constraints: ConstraintSpec,
    #[serde(default)]
    pub probe: Vec<ProbeSpec>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicSpec {
    pub t_end: f64,
    pub dt: f64,
    #[serde(default = "rho_default")]
    pub rho_inf: f64,
    /// Write the probes every this many steps (default 1).
    #[serde(default = "one")]
    pub output_every: usize,
}

fn rho_default() -> f64 {
    0.8
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DriverSpec {
    /// Revolute axis direction and a point on it.
    pub axis: [f64; 3],
    pub point: [f64; 3],
    /// phi(t) = rate t (rad/s).
    pub rate: f64,
    /// Reference points of the spherical joints (material points of the mesh).
    pub joints: Vec<[f64; 3]>,
    /// Start the mesh with the body's rigid rotation (default true): consistent initial velocity.
    #[serde(default = "yes")]
    pub initial_rotation: bool,
}

fn yes() -> bool {
    true
}

#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintSpec {
    /// Curvature continuity on every shared face.
    #[serde(default)]
    pub curvature_on_interfaces: bool,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    pub name: String,
    /// "position" or "velocity" (3 columns), "gradient_jump" (9 columns: F_a - F_b, row-major),
    /// "strain" (Green-Lagrange normal strain E_11, E_22, E_33).
    pub kind: String,
    pub point: [f64; 3],
    /// The two elements of a gradient jump.
    #[serde(default)]
    pub elements: Option<[usize; 2]>,
}

/// What a dynamic run reports.
#[derive(Debug, Clone, Serialize)]
pub struct DynamicReport {
    pub element: String,
    pub n_dofs: usize,
    pub n_reduced: usize,
    pub constraint_rows: usize,
    pub redundant_constraints: usize,
    pub steps: usize,
    pub rejected_steps: usize,
    pub newton_iterations: usize,
    pub factorizations: usize,
    pub wall_time_s: f64,
    pub t_final: f64,
    pub max_constraint_violation: f64,
    pub final_kinetic: f64,
    pub final_strain: f64,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    pub element: String,
    pub size: [f64; 3],
    pub cells: [usize; 3],
    #[serde(default)]
    pub origin: [f64; 3],
    #[serde(default)]
    pub quadrature: Option<usize>,
    /// Tetrahedra per cell for tetrahedral kinds (5 or 6).
    #[serde(default = "five")]
    pub tets_per_cell: usize,
}

fn five() -> usize {
    5
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub model: MaterialKind,
    pub young_modulus: f64,
    pub poisson_ratio: f64,
    pub density: f64,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneSpec {
    pub axis: usize,
    pub value: f64,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    #[serde(default)]
    pub gravity: Option<[f64; 3]>,
    #[serde(default)]
    pub traction: Vec<TractionSpec>,
    #[serde(default)]
    pub nodal: Vec<NodalSpec>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TractionSpec {
    pub axis: usize,
    pub value: f64,
    pub traction: [f64; 3],
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct NodalSpec {
    pub node: usize,
    pub force: [f64; 3],
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct StaticSpec {
    #[serde(default = "one")]
    pub load_steps: usize,
    #[serde(default = "max_it")]
    pub max_iterations: usize,
    #[serde(default = "tol")]
    pub tolerance: f64,
}

fn one() -> usize {
    1
}
fn max_it() -> usize {
    25
}
fn tol() -> f64 {
    1e-10
}

impl Default for StaticSpec {
    fn default() -> Self {
        Self {
            load_steps: 1,
            max_iterations: 25,
            tolerance: 1e-10,
        }
    }
}

#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    #[serde(default)]
    pub probes: Vec<[f64; 3]>,
    /// Write a VTU frame every this many steps (dynamic runs; 0 = never). Static runs always
    /// write the deformed state.
    #[serde(default)]
    pub vtu_every: usize,
    /// Subdivisions per direction of each brick in the VTU output.
    #[serde(default = "four")]
    pub vtu_subdivisions: usize,
}

fn four() -> usize {
    4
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

fn field(name: &str, e: AncfError) -> AncfError {
    let msg = match e {
        AncfError::Input(m) | AncfError::Mesh(m) | AncfError::Material(m) | AncfError::Scene(m) => {
            m
        }
        other => return other,
    };
    AncfError::Scene(format!("{name}: {msg}"))
}

impl Scene {
    /// Parse a scene from TOML text.
    pub fn from_toml(text: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| AncfError::Scene(e.to_string()))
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

    /// The scene's mesh (cheap: no model, geometry cache or sparsity pattern).
    pub fn build_mesh(&self) -> Result<Mesh> {
        let kind = ElementKind::from_name(&self.mesh.element).ok_or_else(|| {
            AncfError::Scene(format!(
                "mesh.element: unknown kind {:?}; known: {}",
                self.mesh.element,
                ElementKind::known_names()
            ))
        })?;
        Mesh::box_mesh_tets(
            self.mesh.size,
            self.mesh.cells,
            kind,
            self.mesh.origin,
            self.mesh.tets_per_cell,
        )
        .map_err(|e| field("mesh", e))
    }

    /// The mesh, model and static problem of the scene.
    pub fn build(&self) -> Result<(Arc<Model>, StaticProblem, StaticOptions)> {
        let mesh = self.build_mesh()?;
        let kind = mesh.kind();
        let m = &self.material;
        let material: Arc<dyn Material> = match m.model {
            MaterialKind::SaintVenantKirchhoff => Arc::new(
                SaintVenantKirchhoff::new(m.young_modulus, m.poisson_ratio, m.density)
                    .map_err(|e| field("material", e))?,
            ),
            MaterialKind::NeoHookean => Arc::new(
                NeoHookean::new(m.young_modulus, m.poisson_ratio, m.density)
                    .map_err(|e| field("material", e))?,
            ),
        };
        let mesh = Arc::new(mesh);
        let model = match self.mesh.quadrature {
            Some(n) => rule_for(kind, n).and_then(|r| Model::with_rule(mesh.clone(), material, r)),
            None => Model::new(mesh.clone(), material),
        }
        .map_err(|e| field("mesh.quadrature", e))?;
        let mut fixed = Vec::new();
        for (i, c) in self.clamp.iter().enumerate() {
            let nodes = nodes_on_plane(&mesh, c.axis, c.value)
                .map_err(|e| field(&format!("clamp[{i}]"), e))?;
            fixed.extend(model.node_dofs(&nodes)?);
        }
        fixed.sort_unstable();
        fixed.dedup();
        let mut forces = vec![0.0; mesh.n_dofs()];
        for (i, t) in self.loads.traction.iter().enumerate() {
            let tr = t.traction;
            let f = traction_forces(&mesh, t.axis, t.value, &|_| tr)
                .map_err(|e| field(&format!("loads.traction[{i}]"), e))?;
            for (a, b) in forces.iter_mut().zip(f) {
                *a += b;
            }
        }
        for (i, n) in self.loads.nodal.iter().enumerate() {
            if n.node >= mesh.n_nodes() {
                return Err(AncfError::Scene(format!(
                    "loads.nodal[{i}].node: node {} does not exist (the mesh has {} nodes)",
                    n.node,
                    mesh.n_nodes()
                )));
            }
        }
        for (i, p) in self.output.probes.iter().enumerate() {
            mesh.locate(*p)
                .map_err(|e| field(&format!("output.probes[{i}]"), e))?;
        }
        if self.statics.load_steps == 0 {
            return Err(AncfError::Scene(
                "static.load_steps: must be at least 1".into(),
            ));
        }
        let problem = StaticProblem {
            fixed_dofs: fixed,
            nodal_forces: self.loads.nodal.iter().map(|n| (n.node, n.force)).collect(),
            forces: Some(forces),
            gravity: self.loads.gravity,
        };
        let opts = StaticOptions {
            load_steps: self.statics.load_steps,
            max_iterations: self.statics.max_iterations,
            rtol: self.statics.tolerance,
            initial: None,
        };
        Ok((Arc::new(model), problem, opts))
    }

    /// Build and solve the static problem.
    pub fn run_static(&self) -> Result<(StaticReport, StaticSolution, Arc<Model>)> {
        let (model, problem, opts) = self.build()?;
        let sol = model.solve_static(&problem, &opts)?;
        let mesh = model.mesh();
        let probe = |p: [f64; 3]| -> Result<ProbeResult> {
            let (el, xi) = mesh.locate(p)?;
            let (r, _) = mesh.evaluate(el, xi, &sol.e)?;
            let (r0, _) = mesh.evaluate(el, xi, mesh.reference_state())?;
            Ok(ProbeResult {
                point: p,
                element: el,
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

    /// Names of the probe columns, in output order.
    pub fn probe_columns(&self) -> Vec<String> {
        let mut out = Vec::new();
        for p in &self.probe {
            let comps: Vec<String> = match p.kind.as_str() {
                "velocity" => ["vx", "vy", "vz"]
                    .iter()
                    .map(|c| format!("{}_{c}", p.name))
                    .collect(),
                "position" => ["x", "y", "z"]
                    .iter()
                    .map(|c| format!("{}_{c}", p.name))
                    .collect(),
                "gradient_jump" => (1..=3)
                    .flat_map(|i| (1..=3).map(move |j| (i, j)))
                    .map(|(i, j)| format!("{}_dF{i}{j}", p.name))
                    .collect(),
                _ => ["E11", "E22", "E33"]
                    .iter()
                    .map(|c| format!("{}_{c}", p.name))
                    .collect(),
            };
            out.extend(comps);
        }
        // every row ends with the energies, the constraint violation and the Newton iterations
        out.extend(
            [
                "kinetic",
                "strain_energy",
                "external_work",
                "violation",
                "newton",
            ]
            .map(String::from),
        );
        out
    }

    /// Build and run the dynamic problem. `observe(step, t, values, e)` receives the probe values
    /// and the full state every
    /// `output_every` steps (and at t = 0); an error in the run is returned after the values
    /// computed so far were handed out.
    pub fn run_dynamic(
        &self,
        observe: &mut dyn FnMut(usize, f64, &[f64], &[f64]) -> Result<()>,
    ) -> Result<DynamicReport> {
        use crate::dynamics::DynamicOptions;
        let dy = self
            .dynamics
            .as_ref()
            .ok_or_else(|| AncfError::Scene("the scene has no [dynamics] section".into()))?;
        if !(dy.dt > 0.0) || !(dy.t_end > 0.0) {
            return Err(AncfError::Scene(
                "dynamics.dt and dynamics.t_end must be positive".into(),
            ));
        }
        if !(0.0..=1.0).contains(&dy.rho_inf) {
            return Err(AncfError::Scene(format!(
                "dynamics.rho_inf must lie in [0, 1], got {}",
                dy.rho_inf
            )));
        }
        if dy.output_every == 0 {
            return Err(AncfError::Scene(
                "dynamics.output_every must be at least 1".into(),
            ));
        }
        let (model, problem, _) = self.build()?;
        let mesh = model.mesh().clone();
        let mut c = crate::constraint::Constraints::new(mesh.clone());
        let eo = mesh.reference_state().to_vec();
        c.fix_dofs(
            &problem.fixed_dofs,
            &problem
                .fixed_dofs
                .iter()
                .map(|&d| eo[d])
                .collect::<Vec<_>>(),
        )?;
        let mut v0 = vec![0.0; mesh.n_dofs()];
        if let Some(d) = &self.driver {
            let rot = crate::constraint::Rotation {
                axis: d.axis,
                point: d.point,
                rate: d.rate,
            };
            for (k, j) in d.joints.iter().enumerate() {
                c.rotate_point(*j, &rot)
                    .map_err(|e| field(&format!("driver.joints[{k}]"), e))?;
            }
            if d.initial_rotation {
                v0 = rot.rigid_velocity(&mesh).map_err(|e| field("driver", e))?;
            }
        }
        if self.constraints.curvature_on_interfaces {
            c.curvature_continuity_on_interfaces()
                .map_err(|e| field("constraints.curvature_on_interfaces", e))?;
        }
        let red = c.reduce()?;
        // probes: located once
        let mut probes = Vec::new();
        for (k, p) in self.probe.iter().enumerate() {
            let name = format!("probe[{k}] ({})", p.name);
            match p.kind.as_str() {
                "position" | "velocity" | "strain" => probes.push((p.kind.clone(), mesh.locate(p.point).map_err(|e| field(&name, e))?, None)),
                "gradient_jump" => {
                    let [ea, eb] = p.elements.ok_or_else(|| AncfError::Scene(format!("{name}: a gradient_jump needs elements = [a, b]")))?;
                    let xa = mesh.locate_in(ea, p.point).map_err(|e| field(&name, e))?;
                    let xb = mesh.locate_in(eb, p.point).map_err(|e| field(&name, e))?;
                    probes.push((p.kind.clone(), (ea, xa), Some((eb, xb))));
                }
                other => {
                    return Err(AncfError::Scene(format!(
                        "{name}.kind: unknown probe kind {other:?}; known: \"position\", \"velocity\", \"gradient_jump\", \"strain\""
                    )))
                }
            }
        }
        let opts = DynamicOptions {
            dt: dy.dt,
            t_end: dy.t_end,
            rho_inf: dy.rho_inf,
            gravity: problem.gravity,
            forces: problem.forces.clone(),
            ..Default::default()
        };
        let mut step = 0usize;
        let mut max_violation: f64 = 0.0;
        let mut last = (0.0, 0.0);
        let mut values = Vec::new();
        let sum = model.simulate(&red, &eo, &v0, &opts, &mut |info, e, ev| {
            max_violation = max_violation.max(info.constraint_violation);
            last = (info.kinetic, info.strain);
            if step % dy.output_every == 0 || info.t >= dy.t_end * (1.0 - 1e-12) {
                values.clear();
                for (kind, (ea, xa), b) in &probes {
                    let (r, f) = mesh.evaluate(*ea, *xa, e)?;
                    match kind.as_str() {
                        "position" => values.extend_from_slice(r.as_slice()),
                        "velocity" => {
                            let sh = mesh.effective_shape(*ea, *xa, false);
                            values.extend_from_slice(mesh.interpolate(*ea, &sh, ev).as_slice());
                        }
                        "strain" => {
                            let c = f.transpose() * f;
                            values.extend((0..3).map(|i| 0.5 * (c[(i, i)] - 1.0)));
                        }
                        _ => {
                            let (eb, xb) = b.expect("jump has two elements");
                            let (_, fb) = mesh.evaluate(eb, xb, e)?;
                            let d = f - fb;
                            values.extend((0..3).flat_map(|i| (0..3).map(move |j| d[(i, j)])));
                        }
                    }
                }
                values.extend_from_slice(&[
                    info.kinetic,
                    info.strain,
                    info.external_work,
                    info.constraint_violation,
                    info.newton_iterations as f64,
                ]);
                observe(step, info.t, &values, e)?;
            }
            step += 1;
            Ok(())
        })?;
        Ok(DynamicReport {
            element: mesh.kind().name().to_string(),
            n_dofs: mesh.n_dofs(),
            n_reduced: red.n_reduced,
            constraint_rows: c.len(),
            redundant_constraints: red.redundant.len(),
            steps: sum.steps,
            rejected_steps: sum.rejected_steps,
            newton_iterations: sum.newton_iterations,
            factorizations: sum.factorizations,
            wall_time_s: sum.wall_time,
            t_final: sum.t_final,
            max_constraint_violation: max_violation,
            final_kinetic: last.0,
            final_strain: last.1,
        })
    }
}
