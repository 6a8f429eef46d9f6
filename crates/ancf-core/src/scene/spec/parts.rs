//! The scene's parts (issue 20, docs/design.md §9): the `[[part]]` and `[[tie]]` entries, and
//! the view of a scene's parts the build and the checks walk (the one `[mesh]` and
//! `[material]`, or the `[[part]]` list).

use super::{MeshSpec, Scene};
use crate::error::{AncfError, Result};
use crate::material::MaterialSpec;
use serde::{Deserialize, Serialize};

/// One part of a scene as the build sees it: the one `[mesh]` and `[material]`, or a
/// `[[part]]`; `prefix` is what its fields' paths start with (`""`, or `part[1] (core).`).
#[derive(Debug, Clone)]
pub struct PartView<'a> {
    /// The part's name (empty for the one part of a `[mesh]` scene).
    pub name: &'a str,
    /// The prefix of its fields' paths in errors.
    pub prefix: String,
    /// Its box mesh.
    pub mesh: &'a MeshSpec,
    /// Its material.
    pub material: &'a MaterialSpec,
}

impl Scene {
    /// Every mesh's `size`, `cells` and `origin` from its `grid` ([`MeshSpec::resolve_grid`]);
    /// parsing calls it.
    pub fn resolve_grids(&mut self) {
        for m in self
            .mesh
            .iter_mut()
            .chain(self.part.iter_mut().map(|p| &mut p.mesh))
        {
            m.resolve_grid();
        }
    }

    /// The scene's parts: the one of `[mesh]` and `[material]`, or the `[[part]]` list (an
    /// error naming what is missing, or that both forms were given).
    pub fn part_views(&self) -> Result<Vec<PartView<'_>>> {
        match (&self.mesh, &self.material, self.part.is_empty()) {
            (Some(mesh), Some(material), true) => Ok(vec![PartView {
                name: "",
                prefix: String::new(),
                mesh,
                material,
            }]),
            (None, None, false) => Ok(self
                .part
                .iter()
                .enumerate()
                .map(|(i, p)| PartView {
                    name: &p.name,
                    prefix: format!("part[{i}] ({}).", p.name),
                    mesh: &p.mesh,
                    material: &p.material,
                })
                .collect()),
            (m, _, false) => Err(AncfError::Scene(format!(
                "{} is given with [[part]]: a scene has either one [mesh] and [material] or \
                 [[part]] entries, each with its mesh and material",
                if m.is_some() { "[mesh]" } else { "[material]" }
            ))),
            (None, _, true) => Err(AncfError::Scene(
                "mesh is missing: a scene needs a [mesh] and a [material], or [[part]] entries"
                    .into(),
            )),
            (_, None, true) => Err(AncfError::Scene(
                "material is missing: a scene needs a [mesh] and a [material], or [[part]] \
                 entries"
                    .into(),
            )),
        }
    }

    /// The one `[mesh]` of a scene of one part; for `[[part]]` scenes an error saying that
    /// `what` (a mesh ladder, a cells scan) needs a scene of one mesh.
    pub fn single_mesh(&self, what: &str) -> Result<&MeshSpec> {
        match (&self.mesh, self.part.is_empty()) {
            (Some(m), true) => Ok(m),
            _ => Err(AncfError::Scene(format!(
                "{what} needs a scene of one [mesh]; this one has {} [[part]] entries",
                self.part.len()
            ))),
        }
    }

    /// [`Scene::single_mesh`], to change it.
    pub fn single_mesh_mut(&mut self, what: &str) -> Result<&mut MeshSpec> {
        let n = self.part.len();
        match (&mut self.mesh, n == 0) {
            (Some(m), true) => Ok(m),
            _ => Err(AncfError::Scene(format!(
                "{what} needs a scene of one [mesh]; this one has {n} [[part]] entries"
            ))),
        }
    }

    /// The index of the part named `name` among the `[[part]]` entries.
    pub fn part_index(&self, name: &str) -> Option<usize> {
        self.part.iter().position(|p| p.name == name)
    }
}

/// One part of a scene of several: a box mesh with its material (and the material's element
/// technology: the fluid's volumetric treatment and hourglass control, the mesh's quadrature).
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PartSpec {
    /// The part's name (probes, ties, output files and errors name it).
    pub name: String,
    /// The part's box mesh.
    pub mesh: MeshSpec,
    /// The part's constitutive law and its constants.
    pub material: MaterialSpec,
}

/// What a tie equates at the shared nodes of two parts.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum TieKindSpec {
    /// A material interface: the positions and the gradients along the shared faces (each
    /// side keeps its normal gradient: the strain jumps with the modulus).
    #[default]
    Interface,
    /// Every nodal coordinate (positions and all gradients).
    Full,
    /// The normal components only: a fluid slipping along a wall that deforms (the rigid
    /// limit is the container's slip wall).
    Slip,
}

/// A tie between two parts where they share faces (coincident nodes).
#[derive(Debug, Clone, Deserialize, Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TieSpec {
    /// The names of the two parts.
    pub parts: [String; 2],
    /// What is equated (default `interface`).
    #[serde(default)]
    pub kind: TieKindSpec,
}
