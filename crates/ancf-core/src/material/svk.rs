//! St. Venant-Kirchhoff: `W = lambda/2 (tr E)^2 + mu E:E`, `S = lambda tr(E) I + 2 mu E`,
//! `E = (F^T F - I) / 2`. The law Chrono's `ChElementHexaANCF_3843` uses; not stable in strong
//! compression (use [`super::NeoHookean`] there).

use super::{lame, LawParams, Material, MaterialKind, NeoHookean, Tangent9, TangentTerms};
use crate::error::Result;
use nalgebra::Matrix3;
use std::sync::Arc;

/// The parameters of the elastic solids (`saint_venant_kirchhoff`, `neo_hookean`): the scene's
/// `[material]` fields and the Python keyword arguments.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ElasticParams {
    /// Young's modulus E (Pa).
    #[schemars(extend("x-unit" = "Pa", "exclusiveMinimum" = 0))]
    pub young_modulus: f64,
    /// Poisson's ratio nu, in (-1, 0.5).
    #[schemars(extend("exclusiveMinimum" = -1, "exclusiveMaximum" = 0.5))]
    pub poisson_ratio: f64,
    /// Mass density rho in the reference configuration (kg/m^3).
    #[schemars(extend("x-unit" = "kg/m^3", "exclusiveMinimum" = 0))]
    pub density: f64,
    /// Kelvin-Voigt retardation time (s): viscous stress `damping (lambda tr(E') I + 2 mu E')`,
    /// modal damping ratio `damping omega / 2`. Default 0 (none).
    #[serde(default)]
    #[schemars(extend("x-unit" = "s", "minimum" = 0))]
    pub damping: f64,
}

impl LawParams for ElasticParams {
    fn build(&self, kind: MaterialKind) -> Result<Arc<dyn Material>> {
        let (e, nu, rho) = (self.young_modulus, self.poisson_ratio, self.density);
        Ok(match kind {
            MaterialKind::NeoHookean => {
                Arc::new(NeoHookean::new(e, nu, rho)?.with_damping(self.damping)?)
            }
            _ => Arc::new(SaintVenantKirchhoff::new(e, nu, rho)?.with_damping(self.damping)?),
        })
    }
    fn density(&self) -> f64 {
        self.density
    }
    fn static_refusal(&self, why: &str) -> Option<(&'static str, String)> {
        (self.damping != 0.0).then(|| {
            (
                "damping",
                format!("{why}: Kelvin-Voigt damping acts on strain rates"),
            )
        })
    }
}

/// St. Venant-Kirchhoff solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaintVenantKirchhoff {
    /// Young's modulus E (Pa). Read-only in effect: the Lame constants are derived from it by
    /// [`SaintVenantKirchhoff::new`].
    pub young_modulus: f64,
    /// Poisson's ratio nu, in (-1, 0.5).
    pub poisson_ratio: f64,
    /// Mass density in the reference configuration (kg/m^3).
    pub density: f64,
    /// Kelvin-Voigt retardation time (s), 0 without damping (see
    /// [`super::kelvin_voigt_stress`]).
    pub damping: f64,
    lambda: f64,
    mu: f64,
}

impl SaintVenantKirchhoff {
    /// Checks E > 0, -1 < nu < 0.5, rho > 0.
    pub fn new(young_modulus: f64, poisson_ratio: f64, density: f64) -> Result<Self> {
        let (lambda, mu) = lame(young_modulus, poisson_ratio, density)?;
        Ok(Self {
            young_modulus,
            poisson_ratio,
            density,
            damping: 0.0,
            lambda,
            mu,
        })
    }

    /// The same law with Kelvin-Voigt damping of retardation time `alpha` (s).
    pub fn with_damping(mut self, alpha: f64) -> Result<Self> {
        self.damping = super::check_damping(alpha)?;
        Ok(self)
    }
}

use crate::kinematics::green_lagrange as green;

impl Material for SaintVenantKirchhoff {
    fn law(&self) -> super::Law<'_> {
        super::Law::SaintVenantKirchhoff(self)
    }
    fn kind(&self) -> MaterialKind {
        MaterialKind::SaintVenantKirchhoff
    }
    fn density(&self) -> f64 {
        self.density
    }
    fn energy_density(&self, f: &Matrix3<f64>) -> f64 {
        let e = green(f);
        let tr = e.trace();
        0.5 * self.lambda * tr * tr + self.mu * e.component_mul(&e).sum()
    }
    #[inline]
    fn second_pk(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Matrix3<f64> {
        let s = self.elastic_pk(f);
        if self.damping > 0.0 {
            s + super::kelvin_voigt_stress(self.damping, self.lambda, self.mu, f, f_dot)
        } else {
            s
        }
    }
    #[inline]
    fn elastic_pk(&self, f: &Matrix3<f64>) -> Matrix3<f64> {
        // S = lambda tr(E) I + 2 mu E with E = (C - I)/2, written out on the 6 independent
        // entries of C (this runs at every quadrature point).
        let c = f.tr_mul(f);
        let tr = 0.5 * (c[(0, 0)] + c[(1, 1)] + c[(2, 2)] - 3.0);
        let (l, m) = (self.lambda * tr, self.mu);
        let s00 = l + m * (c[(0, 0)] - 1.0);
        let s11 = l + m * (c[(1, 1)] - 1.0);
        let s22 = l + m * (c[(2, 2)] - 1.0);
        let (s01, s02, s12) = (m * c[(0, 1)], m * c[(0, 2)], m * c[(1, 2)]);
        Matrix3::new(s00, s01, s02, s01, s11, s12, s02, s12, s22)
    }
    fn tangent_terms(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> TangentTerms {
        TangentTerms {
            c1: self.lambda,
            c2: self.mu,
            l: *f,
            ab: Some((Matrix3::identity() * self.mu, f * f.transpose())),
            sg: self.second_pk(f, f_dot),
        }
    }
    fn damping_terms(&self, f: &Matrix3<f64>, _f_dot: &Matrix3<f64>) -> Option<TangentTerms> {
        (self.damping > 0.0)
            .then(|| super::kelvin_voigt_terms(self.damping, self.lambda, self.mu, f))
    }
    fn is_rate_dependent(&self) -> bool {
        self.damping > 0.0
    }
    fn has_symmetric_tangent(&self) -> bool {
        // damped: the consistent stiffness holds `F dS_v/dF` (not symmetric at F' != 0)
        self.damping == 0.0
    }
    fn symmetric_tangent_at_rest(&self) -> bool {
        true
    }
    fn stiffness_tangent(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Tangent9 {
        let t = self.tangent_terms(f, f_dot);
        super::with_kelvin_voigt(t, (self.damping, self.lambda, self.mu), f, f_dot)
    }
    fn elastic_constants(&self) -> Option<(f64, f64)> {
        Some((self.young_modulus, self.poisson_ratio))
    }
}
