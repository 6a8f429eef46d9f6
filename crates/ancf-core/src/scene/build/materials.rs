//! The constitutive law of a scene's `[material]`: the fields each family takes, the hex8
//! fluid's defaults and the fluid's volumetric settings (part of [`super`], the one build path).

use super::super::spec::{MaterialSpec, Scene};
use super::field;
use crate::error::{AncfError, Result};
use crate::material::{
    Incompressibility, Material, MaterialKind, NeoHookean, NewtonianFluid, SaintVenantKirchhoff,
};
use crate::terms::TermChoices;
use std::sync::Arc;

pub(super) fn material(m: &MaterialSpec) -> Result<Arc<dyn Material>> {
    let fluid = m.model == MaterialKind::NewtonianFluid;
    // A field of the other family is a mistake (a solid with a viscosity, a fluid with a
    // Young's modulus): name it instead of ignoring it.
    let foreign: [(&str, bool); 10] = [
        ("young_modulus", fluid && m.young_modulus.is_some()),
        ("poisson_ratio", fluid && m.poisson_ratio.is_some()),
        ("viscosity", !fluid && m.viscosity.is_some()),
        ("bulk_modulus", !fluid && m.bulk_modulus.is_some()),
        ("bulk_viscosity", !fluid && m.bulk_viscosity.is_some()),
        ("incompressibility", !fluid && m.incompressibility.is_some()),
        (
            "pressure_stabilization",
            !fluid && m.pressure_stabilization.is_some(),
        ),
        ("hourglass_modulus", !fluid && m.hourglass_modulus.is_some()),
        ("hourglass", !fluid && m.hourglass.is_some()),
        (
            "hourglass_amplitude",
            !fluid && m.hourglass_amplitude.is_some(),
        ),
    ];
    if let Some((name, _)) = foreign.iter().find(|(_, bad)| *bad) {
        return Err(AncfError::Scene(format!(
            "material.{name} is not a parameter of model {:?}",
            model_name(m.model)
        )));
    }
    let required = |name: &str, v: Option<f64>| {
        v.ok_or_else(|| {
            AncfError::Scene(format!(
                "material.{name} is required for model {:?}",
                model_name(m.model)
            ))
        })
    };
    let law: Arc<dyn Material> = match m.model {
        // not a scene model (serde skips it): a spec cannot name it
        MaterialKind::MooneyRivlin => {
            return Err(AncfError::Scene(
                "material.model = \"mooney_rivlin\" is not a scene model yet".into(),
            ))
        }
        MaterialKind::SaintVenantKirchhoff => Arc::new(
            SaintVenantKirchhoff::new(
                required("young_modulus", m.young_modulus)?,
                required("poisson_ratio", m.poisson_ratio)?,
                m.density,
            )
            .and_then(|l| l.with_damping(m.damping))
            .map_err(|e| field("material", e))?,
        ),
        MaterialKind::NeoHookean => Arc::new(
            NeoHookean::new(
                required("young_modulus", m.young_modulus)?,
                required("poisson_ratio", m.poisson_ratio)?,
                m.density,
            )
            .and_then(|l| l.with_damping(m.damping))
            .map_err(|e| field("material", e))?,
        ),
        MaterialKind::NewtonianFluid => {
            if m.damping != 0.0 {
                return Err(AncfError::Scene(
                    "material.damping is not a parameter of model \"newtonian_fluid\" (its \
                     viscosity is `viscosity` and `bulk_viscosity`)"
                        .into(),
                ));
            }
            Arc::new(
                NewtonianFluid::new(
                    m.density,
                    required("viscosity", m.viscosity)?,
                    required("bulk_modulus", m.bulk_modulus)?,
                    m.bulk_viscosity.unwrap_or(0.0),
                )
                .map_err(|e| field("material", e))
                .and_then(|f| fluid_volumetric(f, m))?,
            )
        }
    };
    Ok(law)
}

/// The spec with the element technology's defaults filled in: the one core function,
/// [`TermChoices::with_defaults`] (the hex8 fluid's `mixed_constant`, `pressure_stabilization`
/// 0 and `hourglass_modulus` `0.2 rho |g| h`, h the container's height, else the mesh's),
/// which the Python `Model(mesh, material)` calls too. Every other mesh and material: the spec
/// unchanged. (An `incompressibility` that does not parse is left for [`material`] to refuse by
/// its field.)
pub(super) fn hex8_fluid_defaults(s: &Scene) -> MaterialSpec {
    let mut m = s.material.clone();
    let given = match m.incompressibility.as_deref() {
        None => None,
        Some(name) => match Incompressibility::parse(name) {
            Ok(inc) => Some(inc),
            // not "penalty": the other fields' defaults apply (the name is refused later)
            Err(_) => Some(Incompressibility::Mixed(
                crate::material::PressureSpace::Linear,
            )),
        },
    };
    let g = s
        .loads
        .gravity
        .map_or(0.0, |g| (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt());
    let h = s.container.as_ref().map_or(s.mesh.size[2], |c| c.size[2]);
    let filled = TermChoices {
        incompressibility: given,
        pressure_stabilization: m.pressure_stabilization,
        hourglass_modulus: m.hourglass_modulus,
    }
    .with_defaults(s.mesh.element, m.model, m.density, g, h);
    if m.incompressibility.is_none() {
        m.incompressibility = filled.incompressibility.map(|i| i.name().to_string());
    }
    m.pressure_stabilization = filled.pressure_stabilization;
    m.hourglass_modulus = filled.hourglass_modulus;
    m
}

/// The hex8 fluid's default hourglass modulus in units of `rho |g| h` (a scene's hex8 fluid
/// under gravity gets it unless it sets `hourglass_modulus`, see `hex8_fluid_defaults`).
pub const HEX8_HOURGLASS: f64 = crate::terms::HEX8_HOURGLASS;

/// The fluid's `incompressibility`, `pressure_stabilization` and `hourglass_modulus` fields.
fn fluid_volumetric(f: NewtonianFluid, m: &MaterialSpec) -> Result<NewtonianFluid> {
    let mut f = f;
    if let Some(name) = &m.incompressibility {
        let inc = crate::material::Incompressibility::parse(name)
            .map_err(|e| field("material.incompressibility", e))?;
        f = f.with_incompressibility(inc);
    }
    if let Some(ks) = m.pressure_stabilization {
        f = f
            .with_pressure_stabilization(ks)
            .map_err(|e| field("material", e))?;
    }
    if let Some(g) = m.hourglass_modulus {
        f = f
            .with_hourglass_modulus(g)
            .map_err(|e| field("material", e))?;
    }
    if m.hourglass.is_some() || m.hourglass_amplitude.is_some() {
        if !(f.hourglass_modulus > 0.0) {
            let (name, value) = match (&m.hourglass, m.hourglass_amplitude) {
                (Some(h), _) => ("hourglass", format!("{h:?}")),
                (None, a) => ("hourglass_amplitude", format!("{}", a.unwrap_or(0.0))),
            };
            return Err(AncfError::Scene(format!(
                "material.{name} must be unset without hourglass control (material.\
                 hourglass_modulus > 0 on a hex8 mesh), got {value}"
            )));
        }
        let name = m.hourglass.as_deref().unwrap_or("barrier");
        let control = crate::material::HourglassControl::parse(name, m.hourglass_amplitude)
            .map_err(|e| field("material", e))?;
        f = f
            .with_hourglass_control(control)
            .map_err(|e| field("material", e))?;
    }
    unused_volumetric_fields(&f, m)?;
    Ok(f)
}

/// Refuses the volumetric settings that would have no effect (issue 21 point 1, found by the
/// field walk of tests/scene_fields.rs): `pressure_stabilization` under the pointwise penalty,
/// and a mixed form whose stabilization modulus reaches the bulk modulus. The mixed form
/// penalizes the projected part of `J - 1` with `k - k_s` and the rest with `k_s`, `k_s`
/// capped at `k` (kernel_mixed.rs), so at `k_s >= k` the pressure space drops out and the run
/// is the penalty's, whatever `incompressibility` names.
fn unused_volumetric_fields(f: &NewtonianFluid, m: &MaterialSpec) -> Result<()> {
    use crate::material::Incompressibility;
    match f.incompressibility {
        Incompressibility::Penalty if m.pressure_stabilization.is_some() => Err(AncfError::input(
            "scene: material.pressure_stabilization is used by the mixed forms only, but \
                 material.incompressibility is \"penalty\" (set incompressibility = \"mixed\" \
                 or remove pressure_stabilization)",
        )),
        Incompressibility::Mixed(_) if f.pressure_stabilization >= f.bulk_modulus => {
            let given = if m.pressure_stabilization.is_some() {
                ""
            } else {
                " (its default)"
            };
            Err(AncfError::input(format!(
                "scene: material.incompressibility = \"{}\" has no effect: \
                 material.pressure_stabilization = {:e} Pa{given} is not below \
                 material.bulk_modulus = {:e} Pa, so the pressure space drops out and the run is \
                 the penalty's; use incompressibility = \"penalty\" or a pressure_stabilization \
                 below the bulk modulus",
                f.incompressibility.name(),
                f.pressure_stabilization,
                f.bulk_modulus
            )))
        }
        _ => Ok(()),
    }
}

/// The scene name of a material model.
fn model_name(k: MaterialKind) -> &'static str {
    match k {
        MaterialKind::SaintVenantKirchhoff => "saint_venant_kirchhoff",
        MaterialKind::NeoHookean => "neo_hookean",
        MaterialKind::NewtonianFluid => "newtonian_fluid",
        MaterialKind::MooneyRivlin => "mooney_rivlin",
    }
}
