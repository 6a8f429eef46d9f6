//! Compressible Neo-Hookean: `W = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2`,
//! `S = mu (I - C^-1) + lambda ln J C^-1` (Bonet and Wood). Reduces to linear elasticity with
//! the same (E, nu) for small strain; robust at large strain. Requires `J = det F > 0`:
//! at `J <= 0` the energy is infinite and the stress is reported as NaN, which the solvers catch.

use super::{lame, Material, MaterialKind, Tangent9, TangentTerms};
use crate::error::Result;
use nalgebra::Matrix3;

/// Compressible Neo-Hookean solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NeoHookean {
    /// Young's modulus E (Pa). Read-only in effect: the Lame constants are derived from it by
    /// [`NeoHookean::new`].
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

impl NeoHookean {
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

impl Material for NeoHookean {
    fn law(&self) -> super::Law<'_> {
        super::Law::NeoHookean(self)
    }
    fn kind(&self) -> MaterialKind {
        MaterialKind::NeoHookean
    }
    fn density(&self) -> f64 {
        self.density
    }
    fn energy_density(&self, f: &Matrix3<f64>) -> f64 {
        let j = f.determinant();
        if j <= 0.0 {
            return f64::INFINITY;
        }
        let i1 = f.component_mul(f).sum();
        let lj = j.ln();
        0.5 * self.mu * (i1 - 3.0) - self.mu * lj + 0.5 * self.lambda * lj * lj
    }
    fn elastic_pk(&self, f: &Matrix3<f64>) -> Matrix3<f64> {
        let c = f.transpose() * f;
        let j = f.determinant();
        match c.try_inverse() {
            Some(ci) if j > 0.0 => {
                Matrix3::identity() * self.mu + ci * (self.lambda * j.ln() - self.mu)
            }
            _ => Matrix3::repeat(f64::NAN),
        }
    }
    fn second_pk(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Matrix3<f64> {
        let s = self.elastic_pk(f);
        if self.damping > 0.0 {
            s + super::kelvin_voigt_stress(self.damping, self.lambda, self.mu, f, f_dot)
        } else {
            s
        }
    }
    fn tangent_terms(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> TangentTerms {
        let j = f.determinant();
        let (finv_t, ci) = match f.try_inverse() {
            Some(fi) if j > 0.0 => (fi.transpose(), fi * fi.transpose()),
            _ => (Matrix3::repeat(f64::NAN), Matrix3::repeat(f64::NAN)),
        };
        let c2 = self.mu - self.lambda * j.ln();
        TangentTerms {
            c1: self.lambda,
            c2,
            l: finv_t,
            ab: None,
            sg: self.second_pk(f, f_dot) + ci * c2,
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
