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
        Self { load_steps: 1, max_iterations: 25, tolerance: 1e-10 }
    }
}

#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    #[serde(default)]
    pub probes: Vec<[f64; 3]>,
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
        AncfError::Input(m) | AncfError::Mesh(m) | AncfError::Material(m) | AncfError::Scene(m) => m,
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

    /// The mesh, model and static problem of the scene.
    pub fn build(&self) -> Result<(Arc<Model>, StaticProblem, StaticOptions)> {
        let kind = ElementKind::from_name(&self.mesh.element).ok_or_else(|| {
            AncfError::Scene(format!(
                "mesh.element: unknown kind {:?}; known: {}",
                self.mesh.element,
                ElementKind::known_names()
            ))
        })?;
        let mesh = Mesh::box_mesh(self.mesh.size, self.mesh.cells, kind, self.mesh.origin).map_err(|e| field("mesh", e))?;
        let m = &self.material;
        let material: Arc<dyn Material> = match m.model {
            MaterialKind::SaintVenantKirchhoff => Arc::new(
                SaintVenantKirchhoff::new(m.young_modulus, m.poisson_ratio, m.density).map_err(|e| field("material", e))?,
            ),
            MaterialKind::NeoHookean => {
                Arc::new(NeoHookean::new(m.young_modulus, m.poisson_ratio, m.density).map_err(|e| field("material", e))?)
            }
        };
        let mesh = Arc::new(mesh);
        let model = match self.mesh.quadrature {
            Some(n) => rule_for(kind, n).and_then(|r| Model::with_rule(mesh.clone(), material, r)),
            None => Model::new(mesh.clone(), material),
        }
        .map_err(|e| field("mesh.quadrature", e))?;
        let mut fixed = Vec::new();
        for (i, c) in self.clamp.iter().enumerate() {
            let nodes = nodes_on_plane(&mesh, c.axis, c.value).map_err(|e| field(&format!("clamp[{i}]"), e))?;
            fixed.extend(model.node_dofs(&nodes)?);
        }
        fixed.sort_unstable();
        fixed.dedup();
        let mut forces = vec![0.0; mesh.n_dofs()];
        for (i, t) in self.loads.traction.iter().enumerate() {
            let tr = t.traction;
            let f = traction_forces(&mesh, t.axis, t.value, &|_| tr).map_err(|e| field(&format!("loads.traction[{i}]"), e))?;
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
            mesh.locate(*p).map_err(|e| field(&format!("output.probes[{i}]"), e))?;
        }
        if self.statics.load_steps == 0 {
            return Err(AncfError::Scene("static.load_steps: must be at least 1".into()));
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
        let probes = self.output.probes.iter().map(|p| probe(*p)).collect::<Result<Vec<_>>>()?;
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
}
