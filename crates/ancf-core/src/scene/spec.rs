//! The scene file's fields (serde structs): what a user writes, before anything is built.
//! Every kind (element, material, probe, joint, drive, integrator) is an enum, so a misspelled
//! kind is a parse error that shows the field's line and the accepted values; unknown fields
//! are errors too (`deny_unknown_fields`). Range checks happen in [`super::build`].

use crate::constraint::TimeFunction;
use crate::error::{AncfError, Result};
/// The scene's `[material]`: the tagged enum of the laws' parameter structs, registered
/// with the laws ([`crate::material`]).
pub use crate::material::MaterialSpec;
use crate::ElementKind;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
pub mod parts;
pub use parts::{PartSpec, PartView, TieKindSpec, TieSpec};

/// An ancf scene file (TOML, or the same fields as JSON): a mesh, a material, supports, loads,
/// solver settings, rigid bodies and joints, probes and output. A scene with `[dynamics]` is a
/// dynamic run, without it a static one.
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The box mesh (a scene of one part; a scene of several lists `[[part]]` instead).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshSpec>,
    /// The constitutive law and its constants (with `[mesh]`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<MaterialSpec>,
    /// The parts of a model of several, each a box mesh with its material and element
    /// technology, their coordinates side by side in this order (instead of `[mesh]` and
    /// `[material]`). Clamps, tractions and gravity act on every part; nodal loads number the
    /// nodes part after part.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub part: Vec<PartSpec>,
    /// Ties between parts (eliminated in preprocessing like every linear condition).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tie: Vec<TieSpec>,
    /// Supports: every coordinate of the nodes on a plane is held.
    #[serde(default)]
    pub clamp: Vec<PlaneSpec>,
    /// Gravity, surface tractions and nodal forces.
    #[serde(default)]
    pub loads: LoadSpec,
    /// The static solve's settings (a scene without `[dynamics]`).
    #[serde(default, rename = "static")]
    pub statics: StaticSpec,
    /// What a run writes besides the probes.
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
    /// Conditions between the elements of the mesh.
    #[serde(default)]
    pub constraints: ConstraintSpec,
    /// Rigid bodies (natural coordinates, see [`crate::multibody`]); with any, the run solves
    /// the augmented system (Eq. 17).
    #[serde(default)]
    pub body: Vec<BodySpec>,
    /// Joints between bodies, the ground and the mesh.
    #[serde(default)]
    pub joint: Vec<JointSpec>,
    /// Quantities a dynamic run writes every `output_every` steps (columns of probes.csv).
    #[serde(default)]
    pub probe: Vec<ProbeSpec>,
    /// A moving tank of slip walls.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub container: Option<ContainerSpec>,
}

/// A box tank: each wall is a moving slip plane on the mesh nodes lying on it.
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ContainerSpec {
    /// Edge lengths `[a, b, c]` (m).
    #[schemars(extend("x-unit" = "m", "items" = {"type": "number", "exclusiveMinimum": 0}))]
    pub size: [f64; 3],
    /// The corner with the smallest coordinates (default: the mesh's origin).
    #[serde(default)]
    #[schemars(extend("x-unit" = "m"))]
    pub origin: Option<[f64; 3]>,
    /// Which walls exist: "x-", "x+", "y-", "y+", "bottom", "lid" (default: the open tank,
    /// the four side walls and the bottom).
    #[serde(default = "default_walls")]
    #[schemars(extend("items" = {"type": "string", "enum": ["x-", "x+", "y-", "y+", "bottom", "lid"]}, "uniqueItems" = true))]
    pub walls: Vec<String>,
    /// The container's displacement per axis `x_c(t)` (m; default: at rest).
    #[serde(default)]
    pub motion: MotionSpec,
    /// The part the container holds (a scene of several parts: required).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub part: Option<String>,
    /// The rigid body that carries the container (a `[[body]]` name): the walls move with it,
    /// `(r - x_b) . (R n_b) = d` at the wall nodes (bilinear rows, Eq. 17), and the fluid's wall
    /// forces act on the body. Without it the walls follow `motion`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub body: Option<String>,
}

fn default_walls() -> Vec<String> {
    ["x-", "x+", "y-", "y+", "bottom"]
        .iter()
        .map(|w| w.to_string())
        .collect()
}

/// A time function per axis (m); a missing axis does not move.
#[derive(Debug, Clone, Default, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    /// Displacement along x (m) as a function of time.
    #[serde(default)]
    #[schemars(extend("x-unit" = "m"))]
    pub x: Option<DriveSpec>,
    /// Displacement along y (m) as a function of time.
    #[serde(default)]
    #[schemars(extend("x-unit" = "m"))]
    pub y: Option<DriveSpec>,
    /// Displacement along z (m) as a function of time.
    #[serde(default)]
    #[schemars(extend("x-unit" = "m"))]
    pub z: Option<DriveSpec>,
}

impl MotionSpec {
    /// The three axes' functions (a missing axis is the constant 0).
    pub fn functions(&self) -> [TimeFunction; 3] {
        let f = |d: &Option<DriveSpec>| {
            d.as_ref()
                .map_or(TimeFunction::Constant(0.0), DriveSpec::to_function)
        };
        [f(&self.x), f(&self.y), f(&self.z)]
    }
}

/// A rigid body; its local origin is its centre of mass.
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Referenced by joints and probes ("ground" and "mesh" are reserved).
    pub name: String,
    /// Mass (kg).
    #[schemars(extend("x-unit" = "kg", "exclusiveMinimum" = 0))]
    pub mass: f64,
    /// About the centre of mass in body axes (kg m^2): principal moments `[I1, I2, I3]` or a 3x3
    /// tensor. Default: a solid box of `size`.
    #[serde(default)]
    #[schemars(extend("x-unit" = "kg m^2"))]
    pub inertia: Option<InertiaSpec>,
    /// Box edge lengths along the body axes, centred on the centre of mass: drawn in the VTU
    /// output (`bodies.pvd`) and the default inertia (m).
    #[serde(default)]
    #[schemars(extend("x-unit" = "m"))]
    pub size: Option<[f64; 3]>,
    /// Centre of mass at t = 0 (world, m).
    #[schemars(extend("x-unit" = "m"))]
    pub position: [f64; 3],
    /// Body-to-world rotation matrix at t = 0, by rows (default: identity).
    #[serde(default)]
    pub orientation: Option<[[f64; 3]; 3]>,
    /// Initial velocity of the centre of mass (m/s). Default: zero, or the rotation about the
    /// joint for a body driven by a revolute joint's drive.
    #[serde(default)]
    #[schemars(extend("x-unit" = "m/s"))]
    pub velocity: Option<[f64; 3]>,
    /// Initial angular velocity (world, rad/s). Default: zero, or `phi'(0) axis` for a body driven
    /// by a revolute joint's drive. (The run projects the initial velocities on the joints'
    /// velocity constraints, so inconsistent ones are corrected, at least kinetic energy.)
    #[serde(default)]
    #[schemars(extend("x-unit" = "rad/s"))]
    pub angular_velocity: Option<[f64; 3]>,
    /// The mesh starts with this body's rigid velocity field (a consistent start for a bar
    /// carried by the body).
    #[serde(default)]
    pub carries_mesh: bool,
    /// A prescribed translation `x_b(t) = position + d(t)` per axis (m; a missing axis stays
    /// put) with the orientation held: linear rheonomic rows on the body's coordinates,
    /// eliminated like a prescribed container's walls. The body then takes no joint to the
    /// ground; a container it carries (`[container] body`) moves with it, and the fluid starts
    /// with the velocity `d'(0)`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionSpec>,
}

impl BodySpec {
    /// Initial rotation (body to world); checked to be a rotation when the bodies are built.
    pub fn rotation(&self) -> Matrix3<f64> {
        match self.orientation {
            Some(r) => Matrix3::from_fn(|i, j| r[i][j]),
            None => Matrix3::identity(),
        }
    }

    /// A world point at t = 0 in the body's local coordinates.
    pub fn to_local(&self, x: [f64; 3]) -> [f64; 3] {
        let d = Vector3::from(x) - Vector3::from(self.position);
        (self.rotation().transpose() * d).into()
    }
}

/// Index of the body called `name`, or an error listing the bodies.
pub fn body_index(bodies: &[BodySpec], name: &str) -> Result<usize> {
    bodies.iter().position(|b| b.name == name).ok_or_else(|| {
        AncfError::Scene(format!(
            "no body called {name:?} (bodies: {})",
            bodies
                .iter()
                .map(|b| format!("{:?}", b.name))
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })
}

/// Principal moments `[I1, I2, I3]` or a 3x3 tensor (kg m^2).
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum InertiaSpec {
    /// Principal moments `[I1, I2, I3]` about the body axes (a diagonal tensor).
    Principal([f64; 3]),
    /// The full symmetric 3x3 tensor, by rows.
    Tensor([[f64; 3]; 3]),
}

/// What a joint holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// A point and an axis, to the ground or another body; may carry a `drive`.
    Revolute,
    /// A point, to the mesh (default), the ground or another body.
    Spherical,
    /// All six motions, to the ground (default), another body or a mesh point (`to = "mesh"`).
    Fixed,
}

impl JointKind {
    /// The name in scene files.
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Spherical => "spherical",
            JointKind::Fixed => "fixed",
        }
    }
}

/// A joint. Points and axes are world quantities at t = 0.
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// What the joint holds.
    pub kind: JointKind,
    /// The body (a `[[body]]` name) the joint attaches.
    pub body: String,
    /// "ground", "mesh" (or a part's name) or a body name. A fixed joint to the mesh welds the
    /// body to the material point `point`: its position and axes follow the mesh's position and
    /// gradients there (elements with gradient coordinates only).
    #[serde(default)]
    pub to: Option<String>,
    /// The joint's point (world, m, at t = 0; default: the body's centre of mass).
    #[serde(default)]
    #[schemars(extend("x-unit" = "m"))]
    pub point: Option<[f64; 3]>,
    /// A revolute joint's axis direction (world; required there).
    #[serde(default)]
    pub axis: Option<[f64; 3]>,
    /// Spherical or fixed joint to the mesh: the element holding the point (default: located).
    #[serde(default)]
    pub element: Option<usize>,
    /// Driving constraint on the joint angle phi(t) (rad; revolute joints to the ground).
    #[serde(default)]
    #[schemars(extend("x-unit" = "rad"))]
    pub drive: Option<DriveSpec>,
}

/// A function of time: a joint angle phi(t) (rad), phi(0) = 0, or a container displacement
/// (m). Exactly one of `rate`, `polynomial`, `harmonic`, `table`.
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum DriveSpec {
    /// phi = rate t
    Rate(f64),
    /// phi = sum_k c_k t^k
    Polynomial(Vec<f64>),
    /// phi = offset + amplitude sin(omega t + phase)
    Harmonic {
        /// The amplitude (rad, or m for a container).
        amplitude: f64,
        /// The angular frequency (rad/s).
        #[schemars(extend("x-unit" = "rad/s"))]
        omega: f64,
        /// The phase (rad).
        #[serde(default)]
        #[schemars(extend("x-unit" = "rad"))]
        phase: f64,
        /// The offset (rad, or m for a container).
        #[serde(default)]
        offset: f64,
    },
    /// piecewise linear through (t_k, v_k)
    Table {
        /// The times t_k (s), increasing.
        #[schemars(extend("x-unit" = "s"))]
        t: Vec<f64>,
        /// The values v_k (rad, or m for a container).
        v: Vec<f64>,
    },
}

impl DriveSpec {
    /// The function of time this drive describes.
    pub fn to_function(&self) -> TimeFunction {
        use TimeFunction as F;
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

/// The time integrator of a dynamic run.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    /// Implicit generalized-alpha (the default).
    #[default]
    GeneralizedAlpha,
    /// Explicit central differences, for comparison: conditionally stable, no rigid bodies.
    CentralDifference,
}

/// A dynamic run: the time span, the step and the integrator's settings.
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DynamicSpec {
    /// The end time (s); the run starts at t = 0.
    #[schemars(extend("x-unit" = "s", "exclusiveMinimum" = 0))]
    pub t_end: f64,
    /// The time step (s).
    #[schemars(extend("x-unit" = "s", "exclusiveMinimum" = 0))]
    pub dt: f64,
    /// The generalized-alpha integrator's spectral radius at infinite frequency, in [0, 1]
    /// (1: no numerical damping; default 0.8).
    #[serde(default = "rho_default")]
    #[schemars(range(min = 0.0, max = 1.0))]
    pub rho_inf: f64,
    /// Write the probes every this many steps (default 1).
    #[serde(default = "one")]
    #[schemars(range(min = 1))]
    pub output_every: usize,
    /// "generalized_alpha" (default) or "central_difference".
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// Newton tolerance on the correction of q, relative to 1 + max|q|, in (0, 1) (default
    /// 1e-10).
    #[serde(default = "tol")]
    #[schemars(extend("exclusiveMinimum" = 0, "exclusiveMaximum" = 1))]
    pub tolerance: f64,
    /// Newton iterations per step before the step is rejected (default 12; 3x with the
    /// Jacobian reuse).
    #[serde(default = "dyn_max_it")]
    #[schemars(range(min = 1))]
    pub max_iterations: usize,
    /// The iteration matrix's solver: "auto" (default: direct below 30000 unknowns, Krylov
    /// above; 5000 when the matrix is not reused), "direct" or "iterative".
    #[serde(default)]
    pub linear_solver: crate::linsolve::LinearSolverKind,
    /// Factorize the symmetric part of a non-symmetric iteration matrix (a viscous fluid's) by
    /// Cholesky instead of the full matrix by LU (default true; Newton converges to the same
    /// tolerance, see `DynamicOptions::symmetric_iteration_matrix`).
    #[serde(default = "yes")]
    pub symmetric_iteration_matrix: bool,
}

fn dyn_max_it() -> usize {
    12
}

fn rho_default() -> f64 {
    0.8
}

/// A prescribed rotation of the mesh's joint points about an axis (no rigid body is solved).
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DriverSpec {
    /// Revolute axis direction.
    pub axis: [f64; 3],
    /// A point on the axis (m).
    #[schemars(extend("x-unit" = "m"))]
    pub point: [f64; 3],
    /// phi(t) = rate t (rad/s).
    #[schemars(extend("x-unit" = "rad/s"))]
    pub rate: f64,
    /// Reference points of the spherical joints (material points of the mesh, m).
    #[schemars(extend("x-unit" = "m"))]
    pub joints: Vec<[f64; 3]>,
    /// Start the mesh with the body's rigid rotation (default true): consistent initial velocity.
    #[serde(default = "yes")]
    pub initial_rotation: bool,
}

fn yes() -> bool {
    true
}

/// Conditions between the mesh's elements.
#[derive(Debug, Clone, Default, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConstraintSpec {
    /// Curvature continuity on every shared face (the paper's Eqs. 9-13; default false).
    #[serde(default)]
    pub curvature_on_interfaces: bool,
}

/// What a probe reports (see [`crate::output::probe::Probe`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ProbeKind {
    /// Position of a material point (3 columns `_x, _y, _z`).
    Position,
    /// Velocity of a material point (3 columns `_vx, _vy, _vz`).
    Velocity,
    /// Jump of the deformation gradient across two elements, F_a - F_b row-major (9 columns).
    GradientJump,
    /// Green-Lagrange normal strains E_11, E_22, E_33 at a material point (3 columns).
    Strain,
    /// Position of a point attached to a rigid body (3 columns).
    Body,
    /// Position and velocity of the mesh's mass centre, exact from the consistent mass
    /// (6 columns `_x, _y, _z, _vx, _vy, _vz`; no `point`).
    MassCentre,
    /// Volume ratio J = det F and penalty pressure p = -k (J - 1) of a fluid at a material
    /// point (2 columns `_J, _p`; `newtonian_fluid` only).
    Pressure,
}

impl ProbeKind {
    /// The name in scene files.
    pub fn name(self) -> &'static str {
        match self {
            ProbeKind::Position => "position",
            ProbeKind::Velocity => "velocity",
            ProbeKind::GradientJump => "gradient_jump",
            ProbeKind::Strain => "strain",
            ProbeKind::Body => "body",
            ProbeKind::MassCentre => "mass_centre",
            ProbeKind::Pressure => "pressure",
        }
    }

    /// Output column names of a probe of this kind called `name`.
    pub fn columns(self, name: &str) -> Vec<String> {
        let comps: &[&str] = match self {
            ProbeKind::Velocity => &["vx", "vy", "vz"],
            ProbeKind::Position | ProbeKind::Body => &["x", "y", "z"],
            ProbeKind::Strain => &["E11", "E22", "E33"],
            ProbeKind::MassCentre => &["x", "y", "z", "vx", "vy", "vz"],
            ProbeKind::Pressure => &["J", "p"],
            ProbeKind::GradientJump => {
                return (1..=3)
                    .flat_map(|i| (1..=3).map(move |j| format!("{name}_dF{i}{j}")))
                    .collect()
            }
        };
        comps.iter().map(|c| format!("{name}_{c}")).collect()
    }
}

/// A probe: a quantity written as columns of probes.csv (named `<name>_<component>`).
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    /// The probe's name: its columns are `<name>_<component>`.
    pub name: String,
    /// What the probe reports.
    pub kind: ProbeKind,
    /// Material point (reference configuration, m); for "body" probes a world point at t = 0
    /// attached to the body (default: its centre of mass).
    #[serde(default)]
    #[schemars(extend("x-unit" = "m"))]
    pub point: Option<[f64; 3]>,
    /// The two elements of a gradient jump (default: the two sharing the face through `point`,
    /// located on the mesh, so the probe means the same on every mesh of a ladder).
    #[serde(default)]
    pub elements: Option<[usize; 2]>,
    /// Gradient jump: a direction across the interface through `point` (default: found from the
    /// point, which must then lie on exactly one interface).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f64; 3]>,
    /// The body of a "body" probe (position of a body point, 3 columns).
    #[serde(default)]
    pub body: Option<String>,
    /// The part the probe's point is located in (a scene of several parts; default: the first
    /// part holding the point); a `mass_centre` probe that names a part reads that part's mass
    /// centre (default: the whole model's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub part: Option<String>,
}

/// A box `size` divided into `cells` (or a tensor grid `grid`), meshed with one element kind,
/// without the cells inside the `voids`.
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
#[schemars(extend("anyOf" = [{"required": ["size", "cells"]}, {"required": ["grid"]}]))]
pub struct MeshSpec {
    /// The element kind: a canonical name or an alias, written back as the canonical name
    /// (the names of `ElementKind::from_name`).
    #[serde(with = "element_kind")]
    #[schemars(schema_with = "super::schema::element_kind")]
    pub element: ElementKind,
    /// The box's edge lengths (m; required unless `grid` is given, which sets them).
    #[serde(default)]
    #[schemars(extend("x-unit" = "m", "items" = {"type": "number", "exclusiveMinimum": 0}))]
    pub size: [f64; 3],
    /// Cells per direction (at least 1 each; a tetrahedral kind splits each cell into
    /// `tets_per_cell` tetrahedra; required unless `grid` is given, which sets them).
    #[serde(default)]
    #[schemars(inner(range(min = 1)))]
    pub cells: [usize; 3],
    /// The node planes per direction instead of a uniform division (m, strictly increasing, at
    /// least two each), e.g. `[[-0.1, 0.0, 0.5, 1.0, 1.1], [-0.1, 0.0, 1.0, 1.1], [-0.1, 0.0,
    /// 1.0]]`: thin walls next to large cells. Sets `size`, `cells` and `origin` (written back).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "m"))]
    pub grid: Option<[Vec<f64>; 3]>,
    /// Boxes cut out of the mesh: the cells whose centre lies inside one are left out (a
    /// tank's interior, a sleeve's bore), with the nodes no kept cell uses.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub voids: Vec<VoidSpec>,
    /// The box's corner with the smallest coordinates (m; default the origin).
    #[serde(default)]
    #[schemars(extend("x-unit" = "m"))]
    pub origin: [f64; 3],
    /// Quadrature: Gauss points per direction on hexahedra (1 to 64), the Keast rule's
    /// degree on tetrahedra (2 or 6). Default: the element's own rule.
    #[serde(default)]
    #[schemars(range(min = 1, max = 64))]
    pub quadrature: Option<usize>,
    /// Tetrahedra per cell for tetrahedral kinds (5 or 6).
    #[serde(default = "five")]
    #[schemars(extend("enum" = [5, 6]))]
    pub tets_per_cell: usize,
}

/// A box cut out of a mesh (`mesh.voids`).
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VoidSpec {
    /// The box's corner with the smallest coordinates (m).
    #[schemars(extend("x-unit" = "m"))]
    pub min: [f64; 3],
    /// The box's corner with the largest coordinates (m).
    #[schemars(extend("x-unit" = "m"))]
    pub max: [f64; 3],
}

impl MeshSpec {
    /// `size`, `cells` and `origin` from `grid` when one is given and they were left out (a
    /// parsed scene has them: the build, the checks and the container's defaults read them).
    pub fn resolve_grid(&mut self) {
        let Some(g) = &self.grid else { return };
        if g.iter().any(|l| l.len() < 2) {
            return; // the validation names it
        }
        if self.cells == [0; 3] {
            self.cells = std::array::from_fn(|d| g[d].len() - 1);
        }
        if self.size == [0.0; 3] {
            self.size = std::array::from_fn(|d| g[d][g[d].len() - 1] - g[d][0]);
        }
        if self.origin == [0.0; 3] {
            self.origin = std::array::from_fn(|d| g[d][0]);
        }
    }

    /// The voids as `(min, max)` corners.
    pub fn void_boxes(&self) -> Vec<([f64; 3], [f64; 3])> {
        self.voids.iter().map(|v| (v.min, v.max)).collect()
    }
}

/// `mesh.element` through [`ElementKind::from_name`], the one list of accepted names (with
/// its aliases), rather than a second list in serde attributes.
mod element_kind {
    use crate::ElementKind;
    use serde::{de::Error, Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(k: &ElementKind, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(k.name())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<ElementKind, D::Error> {
        let name = String::deserialize(d)?;
        ElementKind::from_name(&name).ok_or_else(|| {
            D::Error::custom(format!(
                "must be one of {}, got {name:?}",
                ElementKind::known_names()
            ))
        })
    }
}

fn five() -> usize {
    5
}

/// The nodes on the plane `X[axis] = value` (reference configuration).
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlaneSpec {
    /// The plane's normal axis: 0 (X1), 1 (X2) or 2 (X3).
    #[schemars(range(max = 2))]
    pub axis: usize,
    /// The plane's coordinate `X[axis]` (m).
    #[schemars(extend("x-unit" = "m"))]
    pub value: f64,
    /// Leave the gradient along the plane's normal (`r_X<axis+1>`) free: the clamp holds the
    /// positions and the in-plane gradients only, so it does not pin the strain normal to the
    /// plane (the axial strain at a bar's root). ANCF elements only (default false: every
    /// coordinate held).
    #[serde(default, skip_serializing_if = "is_false")]
    pub free_normal_gradient: bool,
    /// A clamp that moves: its nodes' positions follow `X + d(t)` (the gradients stay held;
    /// the parts start moving with `d'(0)`, at rest relative to the first moving clamp),
    /// e.g. `{ x = { harmonic = { amplitude = 0.01, omega = 6.0 } } }`, a base shaken along
    /// X1 (default: held still).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionSpec>,
}

fn is_false(b: &bool) -> bool {
    !*b
}

/// The loads.
#[derive(Debug, Clone, Default, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// The gravitational acceleration (m/s^2; default none), e.g. `[0.0, 0.0, -9.81]`.
    #[serde(default)]
    #[schemars(extend("x-unit" = "m/s^2"))]
    pub gravity: Option<[f64; 3]>,
    /// Uniform tractions on the mesh's boundary faces in a plane.
    #[serde(default)]
    pub traction: Vec<TractionSpec>,
    /// Forces on the position coordinates of single nodes.
    #[serde(default)]
    pub nodal: Vec<NodalSpec>,
    /// The tractions' and nodal forces' history in a dynamic run: they are multiplied by
    /// `scale(t)` (default: constant 1; gravity is not scaled), e.g. a short pulse that starts a
    /// free decay: `scale = { table = { t = [0.0, 0.05, 0.1], v = [0.0, 1.0, 0.0] } }`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "1"))]
    pub scale: Option<DriveSpec>,
}

/// A uniform traction on the boundary faces in the plane `X[axis] = value` (reference
/// configuration).
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TractionSpec {
    /// The plane's normal axis: 0 (X1), 1 (X2) or 2 (X3).
    #[schemars(range(max = 2))]
    pub axis: usize,
    /// The plane's coordinate `X[axis]` (m).
    #[schemars(extend("x-unit" = "m"))]
    pub value: f64,
    /// The traction vector, force per reference area (Pa = N/m^2).
    #[schemars(extend("x-unit" = "Pa"))]
    pub traction: [f64; 3],
}

/// A force on one node's position.
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct NodalSpec {
    /// The node's index in the box mesh.
    pub node: usize,
    /// The force (N).
    #[schemars(extend("x-unit" = "N"))]
    pub force: [f64; 3],
}

/// The static solve: Newton in load steps.
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StaticSpec {
    /// The load is applied in this many equal increments (default 1).
    #[serde(default = "one")]
    #[schemars(range(min = 1))]
    pub load_steps: usize,
    /// Newton iterations per load step (default 25).
    #[serde(default = "max_it")]
    pub max_iterations: usize,
    /// Newton tolerance on the residual, relative (default 1e-10).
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
            load_steps: one(),
            max_iterations: max_it(),
            tolerance: tol(),
        }
    }
}

/// What a run writes.
#[derive(Debug, Clone, Default, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Reference points whose displacement a static run reports (m).
    #[serde(default)]
    #[schemars(extend("x-unit" = "m"))]
    pub probes: Vec<[f64; 3]>,
    /// Write a VTU frame every this many steps (dynamic runs; 0 = never). Static runs always
    /// write the deformed state.
    #[serde(default)]
    pub vtu_every: usize,
    /// Subdivisions per direction of each brick in the VTU output (default 4).
    #[serde(default = "four")]
    pub vtu_subdivisions: usize,
    /// Write the run's state to `checkpoint.bin` in the output folder every this many
    /// accepted steps (dynamic runs; 0 = only when the run stops early: a failure, SIGINT /
    /// SIGTERM, `--stop-after-steps`, `--max-wall-time`). `ancf run --resume DIR` continues
    /// it, bitwise identical to the uninterrupted run.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub checkpoint_every: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

fn four() -> usize {
    4
}
