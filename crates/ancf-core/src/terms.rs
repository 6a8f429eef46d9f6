//! Element technology: the terms a model's domain adds to its material law (docs/design.md §3,
//! issue 19 point 2).
//!
//! A [`crate::Model`] is the sum of domain terms over its elements, as a finite element form is
//! a sum of integrators: the material law (stress, its tangents, energy, dissipation: the
//! [`Material`] trait), the volumetric treatment ([`DomainTerms::incompressibility`]: the law's
//! own pointwise penalty, or the element-level mixed form of [`crate::kernel_mixed`]) and the
//! hex8 hourglass control ([`DomainTerms::hourglass`], [`crate::hourglass`]). The law does not
//! know the technology; the model holds both.
//!
//! The terms are configured on the model ([`crate::Model::with_terms`]); [`crate::Model::new`]
//! takes the ones the material's parameters name ([`DomainTerms::of`]: the public
//! spelling `NewtonianFluid(..., incompressibility=..., hourglass_modulus=...)` and the scene's
//! `[material]` fields). The defaults per element kind and material live in one place,
//! [`TermChoices::with_defaults`], which the scene build and the Python `Model(mesh, material)`
//! both call.

use crate::element::ElementKind;
use crate::material::{HourglassControl, Incompressibility, Material, MaterialKind};

/// The hex8 fluid's default hourglass modulus in units of `rho |g| h` (see
/// [`TermChoices::with_defaults`]).
pub const HEX8_HOURGLASS: f64 = 0.2;

/// The hourglass control term of a hex8 domain: the Flanagan-Belytschko stiffness of modulus
/// `G_hg` with its law (see [`crate::hourglass`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HourglassTerm {
    /// `G_hg` (Pa, > 0).
    pub modulus: f64,
    /// The control's law (linear, stiffening, barrier).
    pub control: HourglassControl,
}

/// The element technology of a model's domain: the volumetric treatment and the hourglass
/// control (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DomainTerms {
    /// The law's pointwise volumetric stress (`Penalty`, the default) or the element-level
    /// mixed form (which needs a law with a pressure split: the Newtonian fluid).
    pub incompressibility: Incompressibility,
    /// The mixed form's pointwise stabilization modulus `k_s` (Pa; used only by `Mixed`).
    pub pressure_stabilization: f64,
    /// The hex8 hourglass control, None without.
    pub hourglass: Option<HourglassTerm>,
}

/// The technology settings a front end was given, `None` where it was left unset (the scene's
/// missing `[material]` fields, the Python arguments left out): what
/// [`TermChoices::with_defaults`] fills.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TermChoices {
    /// The volumetric treatment.
    pub incompressibility: Option<Incompressibility>,
    /// The mixed form's stabilization modulus `k_s` (Pa).
    pub pressure_stabilization: Option<f64>,
    /// The hourglass modulus `G_hg` (Pa).
    pub hourglass_modulus: Option<f64>,
}

impl TermChoices {
    /// The defaults per element kind and material, the one place they live (measured,
    /// tests/hex8_fluid.rs and tests/hex8_hourglass.rs). For a hex8 fluid: the fully integrated
    /// penalty locks the trilinear brick completely (no divergence-free mode), so an unset
    /// `incompressibility` is `mixed_constant` (Q1/P0, one volumetric value per element, the
    /// conventional selective 1-point volumetric integration), an unset
    /// `pressure_stabilization` is 0 (the pointwise penalty would re-lock it), and an unset
    /// `hourglass_modulus` is `0.2 rho |g| h` ([`HEX8_HOURGLASS`]; `gravity` the magnitude of
    /// the run's gravity, 0 without, which has no prestress; `height` the fluid's height: the
    /// scene's container height, else the mesh's), the smallest tried that removes every
    /// unstable mode of the hydrostatic state; nothing is filled when `penalty` is asked for
    /// (the full rule has no hourglass modes). Every other element kind and material: the
    /// choices unchanged.
    pub fn with_defaults(
        mut self,
        element: ElementKind,
        material: MaterialKind,
        density: f64,
        gravity: f64,
        height: f64,
    ) -> Self {
        if element != ElementKind::Hex8 || material != MaterialKind::NewtonianFluid {
            return self;
        }
        let inc = *self
            .incompressibility
            .get_or_insert(Incompressibility::Mixed(
                crate::material::PressureSpace::Constant,
            ));
        if inc == Incompressibility::Penalty {
            return self;
        }
        self.pressure_stabilization.get_or_insert(0.0);
        self.hourglass_modulus
            .get_or_insert(HEX8_HOURGLASS * density * gravity * height);
        self
    }
}

impl DomainTerms {
    /// The terms a material's parameters name: the fluid's `incompressibility`,
    /// `pressure_stabilization`, `hourglass_modulus` and `hourglass` (the public spelling
    /// `NewtonianFluid(..., incompressibility=..., hourglass_modulus=...)`); none for the
    /// other laws (the pointwise law, no hourglass control).
    pub fn of(material: &dyn Material) -> Self {
        match material.law() {
            crate::material::Law::NewtonianFluid(fl) => DomainTerms {
                incompressibility: fl.incompressibility,
                pressure_stabilization: fl.pressure_stabilization,
                hourglass: (fl.hourglass_modulus > 0.0).then_some(HourglassTerm {
                    modulus: fl.hourglass_modulus,
                    control: fl.hourglass_control,
                }),
            },
            _ => DomainTerms::default(),
        }
    }
}
