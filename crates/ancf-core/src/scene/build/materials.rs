//! The constitutive law of a scene's `[material]` with the element technology's defaults (part
//! of [`super`], the one build path). The laws' fields, their checks and their defaults are the
//! parameter structs' ([`crate::material::LawParams`]): nothing here names a law.

use super::super::spec::{PartView, Scene};
use super::field;
use crate::error::Result;
use crate::material::Material;
use std::sync::Arc;

/// The scene's law on its mesh's elements ([`crate::material::MaterialSpec::build_for`]: the hex8 fluid's
/// `mixed_constant`, `pressure_stabilization` 0 and `hourglass_modulus` `0.2 rho |g| h`, h the
/// container's height, else the mesh's), checked; errors name `material.<field>` (with the
/// part's prefix, `part[1] (core).material.<field>`).
pub(crate) fn material(s: &Scene, part: &PartView<'_>) -> Result<Arc<dyn Material>> {
    let g = s
        .loads
        .gravity
        .map_or(0.0, |g| (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt());
    let h = s
        .container
        .as_ref()
        .map_or(part.mesh.size[2], |c| c.size[2]);
    part.material
        .build_for(part.mesh.element, g, h)
        .map_err(|e| field(&format!("{}material", part.prefix), e))
}

/// The hex8 fluid's default hourglass modulus in units of `rho |g| h` (a scene's hex8 fluid
/// under gravity gets it unless it sets `hourglass_modulus`, see [`crate::material::MaterialSpec::build_for`]).
pub const HEX8_HOURGLASS: f64 = crate::terms::HEX8_HOURGLASS;
