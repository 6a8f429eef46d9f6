//! Newtonian fluid with a penalty on the volume change (docs/design.md §3; the paper's Section 5.3):
//! ```text
//! sigma = -p I + 2 mu D + lambda_v tr(D) I,   D = sym(F' F^-1),   p = -k (J - 1)
//! S = J F^-1 sigma F^-T,                      W = k/2 (J - 1)^2  (per reference volume)
//! ```
//! `mu` the shear viscosity, `lambda_v` the bulk (second) viscosity, `k` the bulk modulus of the
//! penalty. A rigid motion (`F' = W F`, W skew) has `D = 0`: no viscous stress, no dissipation;
//! the dissipation density is `J (2 mu D:D + lambda_v tr(D)^2)` per reference volume.
//!
//! ## Tangents
//! With `H = F^-T`, `L = F' F^-1`, `tau = 2 mu D + lambda_v tr(D) I` and `P = F S = J sigma H`
//! (so `P_ij = -p J H_ij + J tau_im H_mj`), the first Piola-Kirchhoff stress has, at fixed F',
//! ```text
//! dP_ij/dF_kl = k (2J - 1) J H_ij H_kl - k (J - 1) J H_il H_kj                (pressure)
//!             + J H_kl (tau H)_ij - J (tau H)_il H_kj                          (J and F^-T)
//!             - J mu (L_ik (H^T H)_lj + H_il (L^T H)_kj) - J lambda_v (L^T H)_kl H_ij   (L(F))
//! ```
//! (`dJ = J H : dF`, `dH = -H dF^T H`, `dL = -L dF F^-1`), which is not symmetric in (ij, kl)
//! when F' != 0: [`Material::stiffness_tangent`] returns it and [`Material::has_symmetric_tangent`]
//! is false, so the model assembles it with the general kernel and the integrator uses LU. The
//! damping tangent is linear in nothing but F:
//! ```text
//! dP_ij/dF'_kl = J mu (d_ik (H^T H)_lj + H_il H_kj) + J lambda_v H_kl H_ij
//! ```
//! symmetric, and of the structured form (material/mod.rs) with `L = F^-T`, `c1 = J lambda_v`,
//! `c2 = J mu`, `Sg = J mu C^-1`. The structured stiffness terms hold the pressure part only
//! (`c1 = k (2J - 1) J`, `c2 = -k (J - 1) J`, `L = F^-T`): exact at F' = 0.
//!
//! At `J <= 0` (an inverted element) the energy is infinite and the stress NaN, which the solvers
//! catch (as for the Neo-Hookean solid).

use super::{LawParams, Material, MaterialKind, Tangent9, TangentTerms};
use crate::error::{AncfError, Result};
use nalgebra::Matrix3;
use std::sync::Arc;

/// The parameters of the Newtonian fluid (`newtonian_fluid`) with its element technology (the
/// volumetric treatment, the hex8 hourglass control): the scene's `[material]` fields and the
/// Python keyword arguments.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FluidParams {
    /// Mass density rho in the reference configuration (kg/m^3).
    #[schemars(extend("x-unit" = "kg/m^3", "exclusiveMinimum" = 0))]
    pub density: f64,
    /// Dynamic viscosity mu (Pa s).
    #[schemars(extend("x-unit" = "Pa s", "minimum" = 0))]
    pub viscosity: f64,
    /// Penalty bulk modulus k (Pa), `p = -k (J - 1)`.
    #[schemars(extend("x-unit" = "Pa", "exclusiveMinimum" = 0))]
    pub bulk_modulus: f64,
    /// Bulk viscosity lambda_v (Pa s), default 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "Pa s", "minimum" = 0))]
    pub bulk_viscosity: Option<f64>,
    /// `"penalty"` (default, the paper's pointwise `k (J - 1)`) or the locking-free element
    /// pressure `"mixed"` (linear; also `"mixed_constant"`, `"mixed_quadratic"`,
    /// `"mixed_cubic"`), see kernel_mixed.rs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("enum" = crate::scene::schema::INCOMPRESSIBILITY))]
    pub incompressibility: Option<String>,
    /// Mixed form only: the pointwise stabilization modulus k_s (Pa), default 1e6.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "Pa", "minimum" = 0))]
    pub pressure_stabilization: Option<f64>,
    /// Hex8 meshes only: the hourglass-control modulus G_hg (Pa, default 0 = none; 0.2 rho g h
    /// for a hex8 fluid under gravity with `incompressibility = "mixed_constant"`), see
    /// hourglass.rs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("x-unit" = "Pa", "minimum" = 0))]
    pub hourglass_modulus: Option<f64>,
    /// Hex8 meshes only, with `hourglass_modulus` > 0: the hourglass control's law,
    /// `"barrier"` (default: the Flanagan-Belytschko energy plus a barrier in the current
    /// corner Jacobians that acts only below the ratio 1 - `hourglass_amplitude` and grows
    /// without bound as a corner goes to zero, so no element is folded and the flow above the
    /// onset runs as with the linear control), `"stiffening"` (a quartic term that stiffens
    /// large modes at every amplitude) or `"linear"` (the constant stiffness alone, the earlier
    /// control), see hourglass.rs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("enum" = ["barrier", "stiffening", "linear"]))]
    pub hourglass: Option<String>,
    /// `hourglass = "barrier"` or `"stiffening"` only: for the barrier eps_t in (0, 1), the
    /// barrier acting below the corner Jacobian ratio 1 - eps_t (default 0.5); for the
    /// stiffening law the mode amplitude eps_0 (1 - the corner Jacobian ratio of one mode) at
    /// which the control is 4x its linear stiffness (default 0.1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub hourglass_amplitude: Option<f64>,
}

impl LawParams for FluidParams {
    fn build(&self, _kind: MaterialKind) -> Result<Arc<dyn Material>> {
        let f = NewtonianFluid::new(
            self.density,
            self.viscosity,
            self.bulk_modulus,
            self.bulk_viscosity.unwrap_or(0.0),
        )?;
        Ok(Arc::new(self.volumetric(f)?))
    }
    fn density(&self) -> f64 {
        self.density
    }
    /// The hex8 fluid's defaults (`mixed_constant`, `pressure_stabilization` 0,
    /// `hourglass_modulus` `0.2 rho |g| h`), the one core function
    /// [`crate::terms::TermChoices::with_defaults`]. (An `incompressibility` that does not
    /// parse is left for [`LawParams::build`] to refuse by its field.)
    fn fill_defaults(&mut self, element: crate::ElementKind, gravity: f64, height: f64) {
        let given = self.incompressibility.as_deref().map(|name| {
            // not "penalty": the other fields' defaults apply (the name is refused later)
            Incompressibility::parse(name)
                .unwrap_or(Incompressibility::Mixed(PressureSpace::Linear))
        });
        let filled = crate::terms::TermChoices {
            incompressibility: given,
            pressure_stabilization: self.pressure_stabilization,
            hourglass_modulus: self.hourglass_modulus,
        }
        .with_defaults(
            element,
            MaterialKind::NewtonianFluid,
            self.density,
            gravity,
            height,
        );
        if self.incompressibility.is_none() {
            self.incompressibility = filled.incompressibility.map(|i| i.name().to_string());
        }
        self.pressure_stabilization = filled.pressure_stabilization;
        self.hourglass_modulus = filled.hourglass_modulus;
    }
    fn check_element(&self, element: crate::ElementKind) -> Result<()> {
        if self.hourglass_modulus.is_some_and(|g| g > 0.0) && element != crate::ElementKind::Hex8 {
            return Err(AncfError::Scene(format!(
                "hourglass_modulus is for element \"hex8\" only, the mesh is {:?} (its \
                 full quadrature has no hourglass modes)",
                element.name()
            )));
        }
        let penalty = self
            .incompressibility
            .as_deref()
            .is_none_or(|i| i == "penalty");
        if penalty && self.pressure_stabilization.is_some() {
            return Err(AncfError::Scene(
                "pressure_stabilization is not used by incompressibility = \"penalty\" \
                 (it stabilizes the mixed forms' element pressure)"
                    .into(),
            ));
        }
        Ok(())
    }
    fn static_refusal(&self, _why: &str) -> Option<(&'static str, String)> {
        Some((
            "model",
            "= \"newtonian_fluid\" needs a dynamic run ([dynamics]): a fluid has no \
             static shear stiffness, its static problem is singular"
                .into(),
        ))
    }
}

impl FluidParams {
    /// The fluid's `incompressibility`, `pressure_stabilization` and `hourglass*` fields.
    fn volumetric(&self, f: NewtonianFluid) -> Result<NewtonianFluid> {
        let mut f = f;
        if let Some(name) = &self.incompressibility {
            let inc = Incompressibility::parse(name)
                .map_err(|e| crate::error::field("incompressibility", e))?;
            f = f.with_incompressibility(inc);
        }
        if let Some(ks) = self.pressure_stabilization {
            f = f.with_pressure_stabilization(ks)?;
        }
        if let Some(g) = self.hourglass_modulus {
            f = f.with_hourglass_modulus(g)?;
        }
        if self.hourglass.is_some() || self.hourglass_amplitude.is_some() {
            if !(f.hourglass_modulus > 0.0) {
                let (name, value) = match (&self.hourglass, self.hourglass_amplitude) {
                    (Some(h), _) => ("hourglass", format!("{h:?}")),
                    (None, a) => ("hourglass_amplitude", format!("{}", a.unwrap_or(0.0))),
                };
                return Err(AncfError::Scene(format!(
                    "material.{name} must be unset without hourglass control (material.\
                     hourglass_modulus > 0 on a hex8 mesh), got {value}"
                )));
            }
            let name = self.hourglass.as_deref().unwrap_or("barrier");
            let control = HourglassControl::parse(name, self.hourglass_amplitude)?;
            f = f.with_hourglass_control(control)?;
        }
        self.unused_volumetric_fields(&f)?;
        Ok(f)
    }

    /// Refuses the volumetric settings that would have no effect (issue 21 point 1, found by
    /// the field walk of tests/scene_fields.rs): `pressure_stabilization` under the pointwise
    /// penalty, and a mixed form whose stabilization modulus reaches the bulk modulus. The
    /// mixed form penalizes the projected part of `J - 1` with `k - k_s` and the rest with
    /// `k_s`, `k_s` capped at `k` (kernel_mixed.rs), so at `k_s >= k` the pressure space drops
    /// out and the run is the penalty's, whatever `incompressibility` names.
    fn unused_volumetric_fields(&self, f: &NewtonianFluid) -> Result<()> {
        match f.incompressibility {
            Incompressibility::Penalty if self.pressure_stabilization.is_some() => {
                Err(AncfError::input(
                    "material.pressure_stabilization is used by the mixed forms only, but \
                     material.incompressibility is \"penalty\" (set incompressibility = \
                     \"mixed\" or remove pressure_stabilization)",
                ))
            }
            Incompressibility::Mixed(_) if f.pressure_stabilization >= f.bulk_modulus => {
                let given = if self.pressure_stabilization.is_some() {
                    ""
                } else {
                    " (its default)"
                };
                Err(AncfError::input(format!(
                    "material.incompressibility = \"{}\" has no effect: \
                     material.pressure_stabilization = {:e} Pa{given} is not below \
                     material.bulk_modulus = {:e} Pa, so the pressure space drops out and the \
                     run is the penalty's; use incompressibility = \"penalty\" or a \
                     pressure_stabilization below the bulk modulus",
                    f.incompressibility.name(),
                    f.pressure_stabilization,
                    f.bulk_modulus
                )))
            }
            _ => Ok(()),
        }
    }
}

/// The pressure space of the mixed (u/p) volumetric treatment: per element, discontinuous.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PressureSpace {
    /// P0 = {1}: one pressure per element (mean dilatation).
    Constant,
    /// P1 = {1, X - Xc, Y - Yc, Z - Zc}: linear in the reference coordinates (Xc the element's
    /// volume centroid), so a hydrostatic pressure is represented exactly.
    Linear,
    /// P2: the complete quadratics in `X - Xc` (10 functions).
    Quadratic,
    /// P3: the complete cubics in `X - Xc` (20 functions).
    Cubic,
}

impl PressureSpace {
    /// Polynomial degree of the space.
    pub fn degree(&self) -> usize {
        match self {
            Self::Constant => 0,
            Self::Linear => 1,
            Self::Quadratic => 2,
            Self::Cubic => 3,
        }
    }
}

/// How the volume change is penalized (see [`crate::kernel_mixed`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Incompressibility {
    /// The paper's model: `p = -k (J - 1)` at every quadrature point.
    #[default]
    Penalty,
    /// The element-level perturbed-Lagrangian mixed form: `p = -k Pi(J - 1)`, Pi the L2
    /// projection onto the element's pressure space, condensed element by element.
    Mixed(PressureSpace),
}

impl Incompressibility {
    /// Parse the scene / Python names: `"penalty"`, `"mixed"` (= linear pressure),
    /// `"mixed_constant"`, `"mixed_linear"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "penalty" => Ok(Self::Penalty),
            "mixed" | "mixed_linear" => Ok(Self::Mixed(PressureSpace::Linear)),
            "mixed_constant" => Ok(Self::Mixed(PressureSpace::Constant)),
            "mixed_quadratic" => Ok(Self::Mixed(PressureSpace::Quadratic)),
            "mixed_cubic" => Ok(Self::Mixed(PressureSpace::Cubic)),
            other => Err(AncfError::Material(format!(
                "incompressibility must be \"penalty\", \"mixed\", \"mixed_constant\", \"mixed_linear\", \"mixed_quadratic\" or \"mixed_cubic\", got {other:?}"
            ))),
        }
    }

    /// The name [`Incompressibility::parse`] reads back.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Penalty => "penalty",
            Self::Mixed(PressureSpace::Linear) => "mixed",
            Self::Mixed(PressureSpace::Constant) => "mixed_constant",
            Self::Mixed(PressureSpace::Quadratic) => "mixed_quadratic",
            Self::Mixed(PressureSpace::Cubic) => "mixed_cubic",
        }
    }
}

/// The hex8 fluid's hourglass control law (see [`crate::hourglass`]), used when
/// [`NewtonianFluid::hourglass_modulus`] is > 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HourglassControl {
    /// The Flanagan-Belytschko quadratic energy `1/2 G_hg h_e |r_q|^2`: a constant stiffness
    /// (scene `"linear"`, the control before issue 21).
    Linear,
    /// The quadratic energy plus a quartic one that stiffens large hourglass modes (scene
    /// `"stiffening"`, the default): along a mode of amplitude `eps` (= 1 - the corner
    /// Jacobian ratio of that mode alone) the stiffness is `1 + 3 (eps / amplitude)^2` times
    /// the linear one, so small modes (the accuracy) see the linear control and no element
    /// can be folded inside out by a mode that the pressure or the flow drives.
    Stiffening {
        /// `eps_0` (dimensionless, > 0): the amplitude at which the stiffness is 4x the linear.
        amplitude: f64,
    },
    /// The linear control plus a barrier in the current corner Jacobians (scene `"barrier"`,
    /// the default, see [`crate::hourglass`]): zero while every corner Jacobian ratio of an
    /// element is above `1 - amplitude` (the flow runs exactly as with the linear control),
    /// unbounded as a corner goes to zero (no accepted state has an inverted corner).
    Barrier {
        /// `eps_t` (dimensionless, in (0, 1)): the barrier acts below the corner Jacobian ratio
        /// `1 - eps_t`.
        amplitude: f64,
    },
}

/// The default `eps_t` of [`HourglassControl::Barrier`] (the onset J = 0.5: the 2 s ladder of
/// scripts/hex8_ladder.py keeps every corner above 0.65, so the barrier does not act there).
pub const DEFAULT_BARRIER_AMPLITUDE: f64 = 0.5;

/// The default `eps_0` of [`HourglassControl::Stiffening`] (chosen on the sloshing cube,
/// scripts/hex8_ladder.py).
pub const DEFAULT_HOURGLASS_AMPLITUDE: f64 = 0.1;

impl Default for HourglassControl {
    fn default() -> Self {
        Self::Barrier {
            amplitude: DEFAULT_BARRIER_AMPLITUDE,
        }
    }
}

impl HourglassControl {
    /// Parse the scene / Python names `"barrier"` (with `amplitude`, default
    /// [`DEFAULT_BARRIER_AMPLITUDE`], < 1), `"stiffening"` (default
    /// [`DEFAULT_HOURGLASS_AMPLITUDE`]) and `"linear"` (which takes no amplitude).
    pub fn parse(name: &str, amplitude: Option<f64>) -> Result<Self> {
        match (name, amplitude) {
            ("linear", None) => Ok(Self::Linear),
            ("linear", Some(a)) => Err(AncfError::Material(format!(
                "hourglass_amplitude must be unset for hourglass = \"linear\" (it belongs to \"barrier\" and \"stiffening\"), got {a}"
            ))),
            ("stiffening", a) => Ok(Self::Stiffening {
                amplitude: check(
                    "hourglass_amplitude",
                    a.unwrap_or(DEFAULT_HOURGLASS_AMPLITUDE),
                    true,
                )?,
            }),
            ("barrier", a) => {
                let amplitude = check(
                    "hourglass_amplitude",
                    a.unwrap_or(DEFAULT_BARRIER_AMPLITUDE),
                    true,
                )?;
                if amplitude >= 1.0 {
                    return Err(AncfError::Material(format!(
                        "hourglass_amplitude must be < 1 for hourglass = \"barrier\" (the \
                         barrier acts below the corner Jacobian ratio 1 - hourglass_amplitude), \
                         got {amplitude}"
                    )));
                }
                Ok(Self::Barrier { amplitude })
            }
            (other, _) => Err(AncfError::Material(format!(
                "hourglass must be \"barrier\", \"stiffening\" or \"linear\", got {other:?}"
            ))),
        }
    }

    /// The name [`HourglassControl::parse`] reads back.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Linear => "linear",
            Self::Stiffening { .. } => "stiffening",
            Self::Barrier { .. } => "barrier",
        }
    }

    /// The amplitude parameter (the barrier's `eps_t`, the stiffening law's `eps_0`), `None`
    /// for the linear law.
    pub fn amplitude(&self) -> Option<f64> {
        match *self {
            Self::Linear => None,
            Self::Stiffening { amplitude } | Self::Barrier { amplitude } => Some(amplitude),
        }
    }
}

/// The default `k_s` of the mixed form (Pa), chosen in the locking study
/// (examples/locking_study.rs): 1e6 is the bulk modulus at which the plain penalty still gives
/// the right sloshing frequency; below it (k_s = 0, 1e4, 1e5) the hydrostatic state of the
/// 1 m tank has unstable modes with omega^2 down to -1e2 s^-2, at 1e6 only a few with
/// omega^2 ~ -0.06 s^-2 (k = 1e8, P1).
pub const DEFAULT_PRESSURE_STABILIZATION: f64 = 1.0e6;

/// Newtonian fluid with a bulk penalty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonianFluid {
    /// Mass density in the reference configuration (kg/m^3).
    pub density: f64,
    /// Shear viscosity mu (Pa s).
    pub viscosity: f64,
    /// Penalty bulk modulus k (Pa): `p = -k (J - 1)`.
    pub bulk_modulus: f64,
    /// Bulk viscosity lambda_v (Pa s), the coefficient of `tr(D) I`.
    pub bulk_viscosity: f64,
    /// Pointwise penalty (default) or the element-level mixed form. The point law below
    /// ([`Material`]) is always the penalty's; the model replaces `k (J - 1)` by its element
    /// projection when this is `Mixed`.
    pub incompressibility: Incompressibility,
    /// The mixed form's pointwise stabilization modulus `k_s` (Pa; used only by `Mixed`, capped
    /// at k): the part of `J - 1` outside the pressure space is penalized with `k_s` instead of
    /// nothing (see [`crate::kernel_mixed`], "Stabilization").
    pub pressure_stabilization: f64,
    /// Hourglass-control modulus `G_hg` (Pa, default 0 = none), hex8 meshes only: the
    /// Flanagan-Belytschko stiffness `G_hg h_e sum_q gamma_q gamma_q^T / |gamma_q|^2` per element
    /// and component (see [`crate::hourglass`]); about 0.2 rho g h stabilizes the hex8 fluid
    /// with `mixed_constant`.
    pub hourglass_modulus: f64,
    /// The hourglass control's law (default [`HourglassControl::Stiffening`]).
    pub hourglass_control: HourglassControl,
}

use super::params::check_param as check;

impl NewtonianFluid {
    /// Checks density > 0, viscosity >= 0, bulk_modulus > 0, bulk_viscosity >= 0 (all finite).
    pub fn new(
        density: f64,
        viscosity: f64,
        bulk_modulus: f64,
        bulk_viscosity: f64,
    ) -> Result<Self> {
        Ok(Self {
            density: check("density", density, true)?,
            viscosity: check("viscosity", viscosity, false)?,
            bulk_modulus: check("bulk_modulus", bulk_modulus, true)?,
            bulk_viscosity: check("bulk_viscosity", bulk_viscosity, false)?,
            incompressibility: Incompressibility::Penalty,
            pressure_stabilization: DEFAULT_PRESSURE_STABILIZATION,
            hourglass_modulus: 0.0,
            hourglass_control: HourglassControl::default(),
        })
    }

    /// The same fluid with another volumetric treatment.
    pub fn with_incompressibility(mut self, incompressibility: Incompressibility) -> Self {
        self.incompressibility = incompressibility;
        self
    }

    /// The same fluid with another mixed-form stabilization modulus `k_s` (Pa, finite, >= 0).
    pub fn with_pressure_stabilization(mut self, ks: f64) -> Result<Self> {
        self.pressure_stabilization = check("pressure_stabilization", ks, false)?;
        Ok(self)
    }

    /// The same fluid with an hourglass-control modulus `G_hg` (Pa, finite, >= 0; hex8 only).
    pub fn with_hourglass_modulus(mut self, modulus: f64) -> Result<Self> {
        self.hourglass_modulus = check("hourglass_modulus", modulus, false)?;
        Ok(self)
    }

    /// The same fluid with another hourglass control law (a `Stiffening` amplitude must be
    /// positive and finite).
    pub fn with_hourglass_control(mut self, control: HourglassControl) -> Result<Self> {
        // the amplitude's range (> 0, finite; < 1 for the barrier): the one parser's checks
        HourglassControl::parse(control.name(), control.amplitude())?;
        self.hourglass_control = control;
        Ok(self)
    }

    /// The viscous part of S, `J F^-1 tau F^-T`, `tau = 2 mu D + lambda_v tr(D) I` (no
    /// pressure; NaN when J <= 0).
    pub fn viscous_pk(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Matrix3<f64> {
        match Self::inverse(f) {
            Some((j, fi)) => {
                // D from the F^-1 at hand (`rate_of_deformation` would invert F again)
                let l = f_dot * fi;
                let d = 0.5 * (l + l.transpose());
                let tau = d * (2.0 * self.viscosity)
                    + Matrix3::identity() * (self.bulk_viscosity * d.trace());
                fi * tau * fi.transpose() * j
            }
            None => Matrix3::repeat(f64::NAN),
        }
    }

    /// The viscous part of `dP/dF` at fixed F' (the module doc's "J and F^-T" and "L(F)"
    /// lines; zero at F' = 0).
    pub fn viscous_stiffness_tangent(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Tangent9 {
        self.tangent_parts(f, f_dot, false)
    }

    /// `dP/dF`: the pressure part (when `pressure`) plus the viscous part.
    fn tangent_parts(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>, pressure: bool) -> Tangent9 {
        let Some((j, fi)) = Self::inverse(f) else {
            return Tangent9::repeat(f64::NAN);
        };
        let h = fi.transpose();
        let l = f_dot * fi;
        let d = 0.5 * (l + l.transpose());
        let tau =
            d * (2.0 * self.viscosity) + Matrix3::identity() * (self.bulk_viscosity * d.trace());
        let th = tau * h;
        let hth = h.transpose() * h;
        let lth = l.transpose() * h;
        let k = if pressure { self.bulk_modulus } else { 0.0 };
        let (c_hh, c_x) = (k * (2.0 * j - 1.0) * j, -k * (j - 1.0) * j);
        let (jm, jl) = (j * self.viscosity, j * self.bulk_viscosity);
        Tangent9::from_fn(|r, c| {
            let (i, jj) = (r / 3, r % 3);
            let (kk, ll) = (c / 3, c % 3);
            c_hh * h[(i, jj)] * h[(kk, ll)]
                + c_x * h[(i, ll)] * h[(kk, jj)]
                + j * (h[(kk, ll)] * th[(i, jj)] - th[(i, ll)] * h[(kk, jj)])
                - jm * (l[(i, kk)] * hth[(ll, jj)] + h[(i, ll)] * lth[(kk, jj)])
                - jl * lth[(kk, ll)] * h[(i, jj)]
        })
    }

    /// `[mu, lambda_v, k]`, the batched force kernel's moduli
    /// ([`Material::newtonian_moduli`]).
    pub(crate) fn moduli(&self) -> [f64; 3] {
        [self.viscosity, self.bulk_viscosity, self.bulk_modulus]
    }

    /// The penalty pressure `p = -k (J - 1)`.
    pub fn pressure(&self, f: &Matrix3<f64>) -> f64 {
        -self.bulk_modulus * (f.determinant() - 1.0)
    }

    /// Cauchy stress `sigma = -p I + 2 mu D + lambda_v tr(D) I` (NaN when F is singular).
    pub fn cauchy_stress(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Matrix3<f64> {
        match crate::kinematics::rate_of_deformation(f, f_dot) {
            Some(d) => {
                Matrix3::identity() * (-self.pressure(f) + self.bulk_viscosity * d.trace())
                    + d * (2.0 * self.viscosity)
            }
            None => Matrix3::repeat(f64::NAN),
        }
    }

    /// `(J, F^-1)` when `J > 0`.
    fn inverse(f: &Matrix3<f64>) -> Option<(f64, Matrix3<f64>)> {
        let j = f.determinant();
        if j > 0.0 {
            f.try_inverse().map(|fi| (j, fi))
        } else {
            None
        }
    }
}

impl Material for NewtonianFluid {
    registered_law!(NewtonianFluid);
    #[inline]
    fn energy_density(&self, f: &Matrix3<f64>) -> f64 {
        let j = f.determinant();
        if j <= 0.0 {
            return f64::INFINITY;
        }
        0.5 * self.bulk_modulus * (j - 1.0) * (j - 1.0)
    }
    fn elastic_pk(&self, f: &Matrix3<f64>) -> Matrix3<f64> {
        // S = J F^-1 (-p I) F^-T = k (J - 1) J C^-1
        match Self::inverse(f) {
            Some((j, fi)) => fi * fi.transpose() * (self.bulk_modulus * (j - 1.0) * j),
            None => Matrix3::repeat(f64::NAN),
        }
    }
    fn second_pk(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Matrix3<f64> {
        // J F^-1 sigma F^-T with F^-1 and J computed once (sigma as `cauchy_stress` builds it,
        // the same operations on the same F^-1 and J: the same bits; the point's pointwise
        // material work was a sixth of a 6^3 slosh, three inverses of F among it)
        match Self::inverse(f) {
            Some((j, fi)) => {
                let l = f_dot * fi;
                let d = 0.5 * (l + l.transpose());
                let p = -self.bulk_modulus * (j - 1.0);
                let sigma = Matrix3::identity() * (-p + self.bulk_viscosity * d.trace())
                    + d * (2.0 * self.viscosity);
                fi * sigma * fi.transpose() * j
            }
            None => Matrix3::repeat(f64::NAN),
        }
    }
    fn tangent_terms(&self, f: &Matrix3<f64>, _f_dot: &Matrix3<f64>) -> TangentTerms {
        let (j, h) = match Self::inverse(f) {
            Some((j, fi)) => (j, fi.transpose()),
            None => (f64::NAN, Matrix3::repeat(f64::NAN)),
        };
        let k = self.bulk_modulus;
        TangentTerms {
            c1: k * (2.0 * j - 1.0) * j,
            c2: -k * (j - 1.0) * j,
            l: h,
            ab: None,
            sg: Matrix3::zeros(),
        }
    }
    fn damping_terms(&self, f: &Matrix3<f64>, _f_dot: &Matrix3<f64>) -> Option<TangentTerms> {
        if !self.is_rate_dependent() {
            return None;
        }
        let (j, fi) = Self::inverse(f).unwrap_or((f64::NAN, Matrix3::repeat(f64::NAN)));
        Some(TangentTerms {
            c1: j * self.bulk_viscosity,
            c2: j * self.viscosity,
            l: fi.transpose(),
            ab: None,
            sg: fi * fi.transpose() * (j * self.viscosity),
        })
    }
    fn stiffness_tangent(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Tangent9 {
        self.tangent_parts(f, f_dot, true)
    }
    fn has_symmetric_tangent(&self) -> bool {
        // inviscid: hyperelastic, symmetric (and the fast structured kernels apply)
        !self.is_rate_dependent()
    }
    fn symmetric_tangent_at_rest(&self) -> bool {
        // at F' = 0 the tangent is the pressure's, `tangent_terms` whole; the damping tangent
        // `dP/dF'` is `damping_terms` whole (both checked by tests/material_battery.rs)
        true
    }
    fn dissipation_density(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> f64 {
        // P_v : F' = J tau : (F' F^-1) = J tau : D (tau symmetric)
        let j = f.determinant();
        match (j > 0.0, crate::kinematics::rate_of_deformation(f, f_dot)) {
            (true, Some(d)) => {
                let tr = d.trace();
                j * (2.0 * self.viscosity * d.norm_squared() + self.bulk_viscosity * tr * tr)
            }
            _ => f64::NAN,
        }
    }
    fn is_rate_dependent(&self) -> bool {
        self.viscosity > 0.0 || self.bulk_viscosity > 0.0
    }
    fn newtonian_moduli(&self) -> Option<[f64; 3]> {
        Some(self.moduli())
    }
    fn damping_modulus(&self) -> Option<f64> {
        // P_v = J (2 mu D + lambda_v tr(D) I) F^-T, D = sym(F' F^-1): at F = I, 2 mu on the
        // deviatoric rates and 2 mu + 3 lambda_v on the isotropic one
        Some(2.0 * self.viscosity + 3.0 * self.bulk_viscosity.abs())
    }
    fn elastic_constants(&self) -> Option<(f64, f64)> {
        None
    }
    fn bulk_modulus(&self) -> Option<f64> {
        Some(self.bulk_modulus)
    }
    fn pressure(&self, f: &Matrix3<f64>) -> f64 {
        NewtonianFluid::pressure(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `second_pk` (one inverse of F) is bitwise `J F^-1 sigma F^-T` with `cauchy_stress`'s
    /// sigma, and NaN for an inverted F.
    #[test]
    fn second_pk_is_the_pulled_back_cauchy_stress_bitwise() {
        let fluid = NewtonianFluid::new(1000.0, 0.7, 2e6, 0.3).unwrap();
        let f = Matrix3::new(1.1, 0.2, 0.0, -0.1, 0.9, 0.3, 0.05, 0.0, 1.2);
        let fd = Matrix3::new(0.3, -0.2, 0.1, 0.05, -0.4, 0.2, 0.1, 0.3, 0.25);
        let fi = f.try_inverse().unwrap();
        let want = fi * fluid.cauchy_stress(&f, &fd) * fi.transpose() * f.determinant();
        let got = Material::second_pk(&fluid, &f, &fd);
        for (a, b) in got.iter().zip(want.iter()) {
            assert_eq!(a.to_bits(), b.to_bits(), "{got} vs {want}");
        }
        // the viscous part alone: sigma without the pressure
        let d = crate::kinematics::rate_of_deformation(&f, &fd).unwrap();
        let tau = d * (2.0 * fluid.viscosity) + Matrix3::identity() * (0.3 * d.trace());
        let want = fi * tau * fi.transpose() * f.determinant();
        let got = fluid.viscous_pk(&f, &fd);
        for (a, b) in got.iter().zip(want.iter()) {
            assert_eq!(a.to_bits(), b.to_bits(), "{got} vs {want}");
        }
        let inverted = Matrix3::new(-1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert!(Material::second_pk(&fluid, &inverted, &fd)[(0, 0)].is_nan());
    }

    #[test]
    fn parameters_are_checked_by_name() {
        assert!(NewtonianFluid::new(1000.0, 1e-3, 1e6, 0.0).is_ok());
        for (args, name) in [
            ((0.0, 1e-3, 1e6, 0.0), "density"),
            ((1000.0, -1.0, 1e6, 0.0), "viscosity"),
            ((1000.0, 1e-3, 0.0, 0.0), "bulk_modulus"),
            ((1000.0, 1e-3, 1e6, f64::NAN), "bulk_viscosity"),
            ((f64::INFINITY, 1e-3, 1e6, 0.0), "density"),
        ] {
            let err = NewtonianFluid::new(args.0, args.1, args.2, args.3).unwrap_err();
            assert!(err.to_string().contains(name), "{err} should name {name}");
        }
    }
}
