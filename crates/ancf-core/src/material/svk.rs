//! St. Venant-Kirchhoff: `W = lambda/2 (tr E)^2 + mu E:E`, `S = lambda tr(E) I + 2 mu E`,
//! `E = (F^T F - I) / 2`. The law Chrono's `ChElementHexaANCF_3843` uses; not stable in strong
//! compression (use [`super::NeoHookean`] there).

use super::{LawParams, Material, MaterialKind, NeoHookean, Tangent9, TangentTerms};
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

kelvin_voigt_solid!(
    /// St. Venant-Kirchhoff solid.
    SaintVenantKirchhoff
);

use crate::kinematics::green_lagrange as green;

impl Material for SaintVenantKirchhoff {
    registered_law!(SaintVenantKirchhoff);
    kelvin_voigt_methods!();
    #[inline]
    fn energy_density(&self, f: &Matrix3<f64>) -> f64 {
        let e = green(f);
        let tr = e.trace();
        0.5 * self.lambda * tr * tr + self.mu * e.component_mul(&e).sum()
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
}
