//! `ancf check`: a scene built as its run builds it (model, supports, loads, the `[driver]` and
//! curvature conditions, bodies, joints, the reduction, the located probes, the solver options),
//! without integrating or solving, and what it holds. A scene `check` accepts has got past
//! every test a run makes before its first step.

use super::build::{self, field};
use super::Scene;
use crate::error::Result;
use serde::Serialize;

/// What a built scene holds.
#[derive(Debug, Clone, Serialize)]
pub struct CheckReport {
    /// "dynamic" (with `[dynamics]`) or "static".
    pub kind: String,
    /// The element kind's scene name.
    pub element: String,
    /// Number of elements.
    pub n_elements: usize,
    /// Number of mesh nodes.
    pub n_nodes: usize,
    /// Coordinates of the mesh (as `summary.json`'s `n_dofs`).
    pub n_dofs: usize,
    /// All coordinates: the mesh's, then 12 per body.
    pub n_coordinates: usize,
    /// Coordinates left after eliminating the linear constraints (supports, prescribed
    /// motions, curvature conditions, the joints' linear rows).
    pub n_reduced: usize,
    /// Linear constraint rows and their rank (rows - rank are redundant).
    pub constraint_rows: usize,
    /// Rank of the linear constraint rows (the rows kept by the elimination).
    pub constraint_rank: usize,
    /// Number of mesh nodes held by the `[[clamp]]` planes.
    pub clamped_nodes: usize,
    /// `name (mass kg)` per body.
    pub bodies: Vec<String>,
    /// `kind body - to` per joint.
    pub joints: Vec<String>,
    /// `name kind: columns` per probe (dynamic runs) or the static `output.probes` points.
    pub probes: Vec<String>,
    /// `name: element, elements, DOF, material` per part (a scene of `[[part]]`s; empty for
    /// one `[mesh]`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub parts: Vec<String>,
    /// Rows the `[[tie]]`s added (before the elimination drops the redundant ones).
    #[serde(skip_serializing_if = "is_zero")]
    pub tie_rows: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// Build `s` as [`Scene::run_static`] / [`Scene::run_dynamic`] would, and report it.
pub fn check(s: &Scene) -> Result<CheckReport> {
    let parts = build::parts(s)?;
    let model = parts.model.clone();
    let mut tie_rows = 0;
    if !s.tie.is_empty() {
        let mut c = crate::constraint::Constraints::for_model(&model, 0);
        build::ties(s, &model, &mut c)?;
        tie_rows = c.len();
    }
    let part_lines = if model.n_parts() > 1 {
        model
            .parts()
            .iter()
            .zip(&s.part)
            .map(|(p, spec)| {
                format!(
                    "{}: {}, {} elements, {} DOF, {}",
                    p.name(),
                    p.mesh().kind().name(),
                    p.mesh().n_elements(),
                    p.n_dofs(),
                    spec.material.kind().name()
                )
            })
            .collect()
    } else {
        Vec::new()
    };
    let bodies = s
        .body
        .iter()
        .map(|b| format!("{} ({} kg)", b.name, b.mass))
        .collect();
    let joints = s
        .joint
        .iter()
        .map(|j| {
            let to = j.to.clone().unwrap_or_else(|| {
                match j.kind {
                    super::JointKind::Spherical => "mesh",
                    _ => "ground",
                }
                .into()
            });
            let drive = if j.drive.is_some() { ", driven" } else { "" };
            format!("{} {} - {to}{drive}", j.kind.name(), j.body)
        })
        .collect();
    let (kind, red, probes) = if s.dynamics.is_some() {
        let run = build::dynamic_run(s, &parts)?;
        let probes = s
            .probe
            .iter()
            .zip(&run.probes)
            .map(|(spec, p)| {
                let at = match p {
                    crate::output::probe::Probe::GradientJump { a, b } => {
                        format!(" between elements {} and {}", a.0, b.0)
                    }
                    crate::output::probe::Probe::Position { element, .. }
                    | crate::output::probe::Probe::Velocity { element, .. }
                    | crate::output::probe::Probe::Strain { element, .. }
                    | crate::output::probe::Probe::Pressure { element, .. } => {
                        format!(" in element {element}")
                    }
                    crate::output::probe::Probe::Body { .. }
                    | crate::output::probe::Probe::MassCentre { .. } => String::new(),
                };
                format!("{} {}{at}", spec.name, spec.kind.name())
            })
            .collect();
        ("dynamic", run.reduction, probes)
    } else {
        let red = build::static_constraints(s, &parts)?
            .reduce()
            .map_err(|e| field("clamp", e))?;
        let probes = s
            .output
            .probes
            .iter()
            .map(|p| format!("displacement at {p:?}"))
            .collect();
        ("static", red, probes)
    };
    Ok(CheckReport {
        kind: kind.into(),
        element: super::element_names(&model),
        n_elements: model.parts().iter().map(|p| p.mesh().n_elements()).sum(),
        n_nodes: model.n_nodes(),
        n_dofs: model.n_dofs(),
        n_coordinates: red.n_full,
        n_reduced: red.n_reduced,
        constraint_rows: red.rank + red.redundant.len(),
        constraint_rank: red.rank,
        clamped_nodes: parts.clamped.len(),
        bodies,
        joints,
        probes,
        parts: part_lines,
        tie_rows,
    })
}
