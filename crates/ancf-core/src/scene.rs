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
//!
//! A dynamic run adds `[dynamics]` (`t_end`, `dt`, `rho_inf`, `output_every`, `integrator`,
//! `tolerance`, `max_iterations`), `[[probe]]`s, optionally `[constraints]`, rigid bodies
//! (`[[body]]`: name, mass, inertia about the centre, position, orientation, velocities,
//! `carries_mesh`) and `[[joint]]`s (revolute / spherical / fixed, to the ground, the mesh or a
//! body, with a `drive` on revolute joints to the ground). See `scenes/pendulum_*.toml`.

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
    /// Rigid bodies (natural coordinates, see [`crate::multibody`]); with any, the run solves
    /// the augmented system (Eq. 17).
    #[serde(default)]
    pub body: Vec<BodySpec>,
    /// Joints between bodies, the ground and the mesh.
    #[serde(default)]
    pub joint: Vec<JointSpec>,
    #[serde(default)]
    pub probe: Vec<ProbeSpec>,
}

/// A rigid body; its local origin is its centre of mass.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Referenced by joints and probes ("ground" and "mesh" are reserved).
    pub name: String,
    pub mass: f64,
    /// About the centre of mass in body axes: principal moments `[I1, I2, I3]` or a 3x3 tensor.
    /// Default: a solid box of `size`.
    #[serde(default)]
    pub inertia: Option<InertiaSpec>,
    /// Box edge lengths along the body axes, centred on the centre of mass: drawn in the VTU
    /// output (`bodies.pvd`) and the default inertia.
    #[serde(default)]
    pub size: Option<[f64; 3]>,
    /// Centre of mass at t = 0 (world).
    pub position: [f64; 3],
    /// Body-to-world rotation matrix at t = 0, by rows (default: identity).
    #[serde(default)]
    pub orientation: Option<[[f64; 3]; 3]>,
    /// Initial velocity of the centre of mass. Default: zero, or the rotation about the joint
    /// for a body driven by a revolute joint's drive.
    #[serde(default)]
    pub velocity: Option<[f64; 3]>,
    /// Initial angular velocity (world). Default: zero, or `phi'(0) axis` for a body driven
    /// by a revolute joint's drive. (The run projects the initial velocities on the joints'
    /// velocity constraints, so inconsistent ones are corrected, at least kinetic energy.)
    #[serde(default)]
    pub angular_velocity: Option<[f64; 3]>,
    /// The mesh starts with this body's rigid velocity field (a consistent start for a bar
    /// carried by the body).
    #[serde(default)]
    pub carries_mesh: bool,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(untagged)]
pub enum InertiaSpec {
    Principal([f64; 3]),
    Tensor([[f64; 3]; 3]),
}

/// A joint. `kind`: "revolute" (a point and an axis, to the ground or another body; may carry
/// a `drive`), "spherical" (a point, to the mesh (default), the ground or another body),
/// "fixed" (to the ground (default) or another body). Points and axes are world quantities at
/// t = 0.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    pub kind: String,
    pub body: String,
    /// "ground", "mesh" or a body name.
    #[serde(default)]
    pub to: Option<String>,
    #[serde(default)]
    pub point: Option<[f64; 3]>,
    #[serde(default)]
    pub axis: Option<[f64; 3]>,
    /// Spherical joint to the mesh: the element holding the point (default: located).
    #[serde(default)]
    pub element: Option<usize>,
    /// Driving constraint on the joint angle phi(t) (revolute joints to the ground).
    #[serde(default)]
    pub drive: Option<DriveSpec>,
}

/// A joint angle phi(t) (rad), phi(0) = 0.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum DriveSpec {
    /// phi = rate t
    Rate(f64),
    /// phi = sum_k c_k t^k
    Polynomial(Vec<f64>),
    /// phi = offset + amplitude sin(omega t + phase)
    Harmonic {
        amplitude: f64,
        omega: f64,
        #[serde(default)]
        phase: f64,
        #[serde(default)]
        offset: f64,
    },
    /// piecewise linear through (t_k, v_k)
    Table { t: Vec<f64>, v: Vec<f64> },
}

impl DriveSpec {
    pub fn to_function(&self) -> crate::constraint::TimeFunction {
        use crate::constraint::TimeFunction as F;
        match self {
            DriveSpec::Rate(r) => F::Polynomial(vec![0.0, *r]),
            DriveSpec::Polynomial(c) => F::Polynomial(c.clone()),
            DriveSpec::Harmonic {
                amplitude,
                omega,
                phase,
                offset,
            } => F::Harmonic {
                offset: *offset,
                amplitude: *amplitude,
                omega: *omega,
                phase: *phase,
            },
            DriveSpec::Table { t, v } => F::Table {
                t: t.clone(),
                v: v.clone(),
            },
        }
    }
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
    /// "generalized_alpha" (implicit, default) or "central_difference" (explicit, for
    /// comparison: conditionally stable, no rigid bodies).
    #[serde(default = "generalized_alpha")]
    pub integrator: String,
    /// Newton tolerance on the correction of q, relative to 1 + max|q| (default 1e-10).
    #[serde(default = "tol")]
    pub tolerance: f64,
    /// Newton iterations per step before the step is rejected (default 12; 3x with the
    /// Jacobian reuse).
    #[serde(default = "dyn_max_it")]
    pub max_iterations: usize,
}

fn generalized_alpha() -> String {
    "generalized_alpha".into()
}
fn dyn_max_it() -> usize {
    12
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
    /// "strain" (Green-Lagrange normal strain E_11, E_22, E_33), "body" (3 columns).
    pub kind: String,
    /// Material point (reference configuration); for "body" probes a world point at t = 0
    /// attached to the body (default: its centre of mass).
    #[serde(default)]
    pub point: Option<[f64; 3]>,
    /// The two elements of a gradient jump.
    #[serde(default)]
    pub elements: Option<[usize; 2]>,
    /// The body of a "body" probe (position of a body point, 3 columns).
    #[serde(default)]
    pub body: Option<String>,
}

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
    /// Kelvin-Voigt retardation time (s): viscous stress `damping (lambda tr(E') I + 2 mu E')`,
    /// modal damping ratio `damping omega / 2`. Default 0 (none).
    #[serde(default)]
    pub damping: f64,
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

    /// Parse a scene from JSON text (the same fields as the TOML file; what the Python
    /// `Scene.from_dict` sends).
    pub fn from_json(text: &str) -> Result<Self> {
        serde_json::from_str(text).map_err(|e| AncfError::Scene(e.to_string()))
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
                    .and_then(|l| l.with_damping(m.damping))
                    .map_err(|e| field("material", e))?,
            ),
            MaterialKind::NeoHookean => Arc::new(
                NeoHookean::new(m.young_modulus, m.poisson_ratio, m.density)
                    .and_then(|l| l.with_damping(m.damping))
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
            tolerance: self.statics.tolerance,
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
            let corner = |s: [f64; 3]| -> [f64; 3] {
                std::array::from_fn(|i| {
                    e[o + i] + (0..3).map(|k| s[k] * e[o + 3 + 3 * k + i]).sum::<f64>()
                })
            };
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

    /// Index of the body called `name`.
    fn body_index(&self, name: &str) -> Result<usize> {
        self.body
            .iter()
            .position(|b| b.name == name)
            .ok_or_else(|| {
                AncfError::Scene(format!(
                    "no body called {name:?} (bodies: {})",
                    self.body
                        .iter()
                        .map(|b| format!("{:?}", b.name))
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })
    }

    /// Initial rotation of body b (validated in `build_bodies`).
    fn orientation(&self, b: usize) -> nalgebra::Matrix3<f64> {
        match self.body[b].orientation {
            Some(r) => nalgebra::Matrix3::from_fn(|i, j| r[i][j]),
            None => nalgebra::Matrix3::identity(),
        }
    }

    /// A world point at t = 0 in body b's local coordinates.
    fn to_local(&self, b: usize, x: [f64; 3]) -> [f64; 3] {
        let d = nalgebra::Vector3::from(x) - nalgebra::Vector3::from(self.body[b].position);
        (self.orientation(b).transpose() * d).into()
    }

    /// Initial velocity of the centre of mass and angular velocity of body b: given, or the
    /// rotation at phi'(0) about the axis of its driven revolute joint, or zero.
    fn body_motion(&self, b: usize) -> Result<([f64; 3], [f64; 3])> {
        use nalgebra::Vector3;
        let spec = &self.body[b];
        let mut v = spec.velocity;
        let mut w = spec.angular_velocity;
        for j in &self.joint {
            if let (Some(d), Some(axis), Some(x)) = (&j.drive, j.axis, j.point) {
                let a = Vector3::from(axis);
                if self.body_index(&j.body)? == b && a.norm() > 0.0 {
                    let om = a.normalize() * d.to_function().eval(0.0)[1];
                    let om = Vector3::from(*w.get_or_insert(om.into()));
                    let r = Vector3::from(spec.position) - Vector3::from(x);
                    v.get_or_insert(om.cross(&r).into());
                }
            }
        }
        Ok((v.unwrap_or([0.0; 3]), w.unwrap_or([0.0; 3])))
    }

    /// The rigid bodies and joints: the system, the joints' linear rows (full coordinates) and
    /// the bodies' initial velocities (12 per body). None without bodies.
    #[allow(clippy::type_complexity)]
    fn build_bodies<'m>(
        &self,
        model: &'m Model,
    ) -> Result<
        Option<(
            crate::multibody::MultibodySystem<'m>,
            Vec<crate::constraint::ConstraintRow>,
            Vec<f64>,
        )>,
    > {
        use crate::multibody::{Driver, MultibodySystem, RigidBody};
        use nalgebra::{Matrix3, Vector3};
        if self.body.is_empty() {
            if !self.joint.is_empty() {
                return Err(AncfError::Scene(
                    "joint: joints need at least one [[body]]".into(),
                ));
            }
            return Ok(None);
        }
        let mut bodies = Vec::new();
        for (k, b) in self.body.iter().enumerate() {
            let name = format!("body[{k}] ({})", b.name);
            if b.name == "ground" || b.name == "mesh" {
                return Err(AncfError::Scene(format!(
                    "{name}.name: \"ground\" and \"mesh\" are reserved"
                )));
            }
            if self.body[..k].iter().any(|o| o.name == b.name) {
                return Err(AncfError::Scene(format!(
                    "{name}.name: two bodies have this name"
                )));
            }
            if let Some(sz) = b.size {
                if !sz.iter().all(|x| x.is_finite() && *x > 0.0) {
                    return Err(AncfError::Scene(format!(
                        "{name}.size: box edge lengths must be positive, got {sz:?}"
                    )));
                }
            }
            let inertia = match (&b.inertia, b.size) {
                (Some(InertiaSpec::Principal(d)), _) => Matrix3::from_diagonal(&Vector3::from(*d)),
                (Some(InertiaSpec::Tensor(t)), _) => Matrix3::from_fn(|i, j| t[i][j]),
                (None, Some([a, bb, c])) => Matrix3::from_diagonal(&Vector3::new(
                    b.mass / 12.0 * (bb * bb + c * c),
                    b.mass / 12.0 * (a * a + c * c),
                    b.mass / 12.0 * (a * a + bb * bb),
                )),
                (None, None) => {
                    return Err(AncfError::Scene(format!(
                        "{name}.inertia: give the inertia or the box size"
                    )))
                }
            };
            if (inertia - inertia.transpose()).norm() > 1e-12 * inertia.norm() {
                return Err(AncfError::Scene(format!(
                    "{name}.inertia: the tensor must be symmetric"
                )));
            }
            let r = self.orientation(k);
            if (r.transpose() * r - Matrix3::identity()).norm() > 1e-10 || r.determinant() <= 0.0 {
                return Err(AncfError::Scene(format!(
                    "{name}.orientation: not a rotation matrix (orthonormal rows, determinant 1)"
                )));
            }
            // about the centre of mass = the local origin
            let body = RigidBody {
                mass: b.mass,
                com: [0.0; 3],
                inertia,
                position: b.position,
                orientation: r,
            };
            body.mass_block().map_err(|e| field(&name, e))?;
            bodies.push(body);
            if self.body[..k].iter().any(|o| o.carries_mesh) && b.carries_mesh {
                return Err(AncfError::Scene(format!(
                    "{name}.carries_mesh: only one body can carry the mesh"
                )));
            }
        }
        let mut sys = MultibodySystem::new(model, bodies)?;
        let mesh = model.mesh();
        let mut rows = Vec::new();
        for (k, j) in self.joint.iter().enumerate() {
            let name = format!("joint[{k}] ({} {})", j.kind, j.body);
            let ctx = |e: AncfError| field(&name, e);
            if !matches!(j.kind.as_str(), "revolute" | "spherical" | "fixed") {
                return Err(AncfError::Scene(format!(
                    "{name}.kind: unknown joint kind {:?}; known: \"revolute\", \"spherical\", \"fixed\"",
                    j.kind
                )));
            }
            let a = self
                .body_index(&j.body)
                .map_err(|e| field(&format!("{name}.body"), e))?;
            let default_to = if j.kind == "spherical" {
                "mesh"
            } else {
                "ground"
            };
            let to = j.to.as_deref().unwrap_or(default_to);
            let other = match to {
                "ground" | "mesh" => None,
                b => Some(
                    self.body_index(b)
                        .map_err(|e| field(&format!("{name}.to"), e))?,
                ),
            };
            let point = || {
                j.point.ok_or_else(|| {
                    AncfError::Scene(format!("{name}.point: required for a {} joint", j.kind))
                })
            };
            let axis = || {
                j.axis.ok_or_else(|| {
                    AncfError::Scene(format!("{name}.axis: required for a revolute joint"))
                })
            };
            if j.drive.is_some() && (j.kind != "revolute" || to != "ground") {
                return Err(AncfError::Scene(format!(
                    "{name}.drive: drives are supported on revolute joints to the ground"
                )));
            }
            if j.element.is_some() && !(j.kind == "spherical" && to == "mesh") {
                return Err(AncfError::Scene(format!(
                    "{name}.element: only spherical joints to the mesh take an element"
                )));
            }
            match (j.kind.as_str(), to) {
                ("revolute", "mesh") | ("fixed", "mesh") => {
                    return Err(AncfError::Scene(format!(
                        "{name}.to: a {} joint connects a body to the ground or another body; join bodies to the mesh with spherical joints",
                        j.kind
                    )))
                }
                ("revolute", _) => {
                    let (x, ax) = (point()?, axis()?);
                    let s_a = self.to_local(a, x);
                    let ax_a: [f64; 3] = (self.orientation(a).transpose() * Vector3::from(ax)).into();
                    match other {
                        None => {
                            rows.extend(sys.revolute_ground(a, s_a, ax_a, x, ax).map_err(ctx)?);
                            if let Some(d) = &j.drive {
                                let axn = Vector3::from(ax).normalize();
                                let helper = if axn[0].abs() < 0.9 { Vector3::x() } else { Vector3::y() };
                                let n = axn.cross(&helper).normalize();
                                sys.add_driver(Driver {
                                    body: a,
                                    vector: (self.orientation(a).transpose() * n).into(),
                                    axis: ax,
                                    phi: d.to_function(),
                                })
                                .map_err(|e| field(&format!("{name}.drive"), e))?;
                            }
                        }
                        Some(b) => {
                            let s_b = self.to_local(b, x);
                            let ax_b: [f64; 3] = (self.orientation(b).transpose() * Vector3::from(ax)).into();
                            rows.extend(sys.add_revolute(a, s_a, ax_a, b, s_b, ax_b).map_err(ctx)?);
                        }
                    }
                }
                ("spherical", _) => {
                    let x = point()?;
                    let s_a = self.to_local(a, x);
                    match (to, other) {
                        ("mesh", _) => {
                            let el = match j.element {
                                Some(el) => el,
                                None => mesh.locate(x).map_err(|e| field(&format!("{name}.point"), e))?.0,
                            };
                            rows.extend(sys.spherical(a, s_a, el, x).map_err(ctx)?);
                        }
                        (_, None) => rows.extend(sys.spherical_bodies(a, s_a, None, x).map_err(ctx)?),
                        (_, Some(b)) => {
                            let s_b = self.to_local(b, x);
                            rows.extend(sys.spherical_bodies(a, s_a, Some((b, s_b)), x).map_err(ctx)?);
                        }
                    }
                }
                ("fixed", _) => match other {
                    None => rows.extend(sys.fix_body(a).map_err(ctx)?),
                    Some(b) => rows.extend(sys.weld(a, b).map_err(ctx)?),
                },
                _ => unreachable!("kind checked above"),
            }
        }
        let mut v = Vec::new();
        let mut w = Vec::new();
        for k in 0..self.body.len() {
            let (vk, wk) = self.body_motion(k)?;
            v.push(vk);
            w.push(wk);
        }
        let vb = sys.body_velocities(&v, &w)?;
        Ok(Some((sys, rows, vb)))
    }

    /// How many of [`Scene::probe_columns`] are probe values (the rest: energies, violation,
    /// Newton iterations).
    pub fn n_probe_values(&self) -> usize {
        self.probe_columns().len() - TRAILING_COLUMNS.len()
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
                "position" | "body" => ["x", "y", "z"]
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
        out.extend(TRAILING_COLUMNS.map(String::from));
        out
    }

    /// Build and run the dynamic problem. `observe(step, t, values, e)` receives the probe values
    /// and the full state (the mesh's coordinates, then 12 natural coordinates per body) every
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
        let explicit = match dy.integrator.as_str() {
            "generalized_alpha" => false,
            "central_difference" => true,
            other => {
                return Err(AncfError::Scene(format!(
                    "dynamics.integrator: unknown integrator {other:?}; known: \"generalized_alpha\", \"central_difference\""
                )))
            }
        };
        if !(dy.tolerance > 0.0 && dy.tolerance < 1.0) {
            return Err(AncfError::Scene(format!(
                "dynamics.tolerance must lie in (0, 1), got {}",
                dy.tolerance
            )));
        }
        if dy.max_iterations == 0 {
            return Err(AncfError::Scene(
                "dynamics.max_iterations must be at least 1".into(),
            ));
        }
        if explicit && !self.body.is_empty() {
            return Err(AncfError::Scene(
                "dynamics.integrator: central_difference does not handle rigid bodies (the augmented system); use generalized_alpha".into(),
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
        let nm = mesh.n_dofs();
        let sys = self.build_bodies(&model)?;
        let red = match &sys {
            None => c.reduce()?,
            Some((sys, rows, _)) => {
                let mut all = c.rows().to_vec();
                all.extend(rows.iter().cloned());
                crate::reduce::Reduction::new(sys.n_full(), &all, 1e-10)?
            }
        };
        let (e0, v0) = match &sys {
            None => (eo.clone(), v0),
            Some((sys, _, vb)) => {
                let mut v = v0;
                if let Some(k) = self.body.iter().position(|b| b.carries_mesh) {
                    let (vc, w) = self.body_motion(k)?;
                    v = crate::constraint::rigid_motion_velocity(
                        &mesh,
                        vc,
                        self.body[k].position,
                        w,
                    );
                }
                v.extend_from_slice(vb);
                (sys.initial_state(), v)
            }
        };
        // probes: located once
        enum Probe {
            Mesh(String, (usize, [f64; 3]), Option<(usize, [f64; 3])>),
            Body(usize, [f64; 3]),
        }
        let mut probes = Vec::new();
        for (k, p) in self.probe.iter().enumerate() {
            let name = format!("probe[{k}] ({})", p.name);
            let point = || {
                p.point.ok_or_else(|| {
                    AncfError::Scene(format!("{name}.point: required for a {:?} probe", p.kind))
                })
            };
            match p.kind.as_str() {
                "position" | "velocity" | "strain" => probes.push(Probe::Mesh(p.kind.clone(), mesh.locate(point()?).map_err(|e| field(&name, e))?, None)),
                "gradient_jump" => {
                    let [ea, eb] = p.elements.ok_or_else(|| AncfError::Scene(format!("{name}: a gradient_jump needs elements = [a, b]")))?;
                    let xa = mesh.locate_in(ea, point()?).map_err(|e| field(&name, e))?;
                    let xb = mesh.locate_in(eb, point()?).map_err(|e| field(&name, e))?;
                    probes.push(Probe::Mesh(p.kind.clone(), (ea, xa), Some((eb, xb))));
                }
                "body" => {
                    let bname = p.body.as_deref().ok_or_else(|| AncfError::Scene(format!("{name}.body: required for a body probe")))?;
                    let b = self.body_index(bname).map_err(|e| field(&format!("{name}.body"), e))?;
                    let s = match p.point {
                        Some(x) => self.to_local(b, x),
                        None => [0.0; 3],
                    };
                    probes.push(Probe::Body(b, s));
                }
                other => {
                    return Err(AncfError::Scene(format!(
                        "{name}.kind: unknown probe kind {other:?}; known: \"position\", \"velocity\", \"gradient_jump\", \"strain\", \"body\""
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
            tolerance: dy.tolerance,
            max_iterations: dy.max_iterations,
            ..Default::default()
        };
        let mut step = 0usize;
        let mut max_violation: f64 = 0.0;
        let mut last = (0.0, 0.0);
        let mut values = Vec::new();
        let mut record = |info: &crate::dynamics::StepInfo, e: &[f64], ev: &[f64]| -> Result<()> {
            max_violation = max_violation.max(info.constraint_violation);
            last = (info.kinetic, info.strain);
            if step % dy.output_every == 0 || info.t >= dy.t_end * (1.0 - 1e-12) {
                values.clear();
                let em = &e[..nm];
                for p in &probes {
                    let (kind, (ea, xa), b) = match p {
                        Probe::Body(b, s) => {
                            let o = nm + 12 * b;
                            for i in 0..3 {
                                values.push(
                                    e[o + i]
                                        + (0..3).map(|k| s[k] * e[o + 3 + 3 * k + i]).sum::<f64>(),
                                );
                            }
                            continue;
                        }
                        Probe::Mesh(kind, a, b) => (kind, a, b),
                    };
                    let (r, f) = mesh.evaluate(*ea, *xa, em)?;
                    match kind.as_str() {
                        "position" => values.extend_from_slice(r.as_slice()),
                        "velocity" => {
                            let sh = mesh.effective_shape(*ea, *xa, false);
                            values.extend_from_slice(
                                mesh.interpolate(*ea, &sh, &ev[..nm]).as_slice(),
                            );
                        }
                        "strain" => {
                            let c = f.transpose() * f;
                            values.extend((0..3).map(|i| 0.5 * (c[(i, i)] - 1.0)));
                        }
                        _ => {
                            let (eb, xb) = b.expect("jump has two elements");
                            let (_, fb) = mesh.evaluate(eb, xb, em)?;
                            let d = f - fb;
                            values.extend((0..3).flat_map(|i| (0..3).map(move |j| d[(i, j)])));
                        }
                    }
                }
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
            step += 1;
            Ok(())
        };
        let sum = match &sys {
            None if explicit => model.simulate_explicit(&red, &e0, &v0, &opts, &mut record)?,
            None => model.simulate(&red, &e0, &v0, &opts, &mut record)?,
            Some((sys, _, _)) => sys.simulate(&red, &e0, &v0, &opts, &mut record)?,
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
            wall_time_s: sum.wall_time,
            t_final: sum.t_final,
            max_constraint_violation: max_violation,
            final_kinetic: last.0,
            final_strain: last.1,
        })
    }
}
