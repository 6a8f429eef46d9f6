//! Compressible Neo-Hookean: `W = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2`,
//! `S = mu (I - C^-1) + lambda ln J C^-1` (Bonet and Wood). Reduces to linear elasticity with
//! the same (E, nu) for small strain; robust at large strain. Requires `J = det F > 0`:
//! at `J <= 0` the energy is infinite and the stress is reported as NaN, which the solvers catch.

use super::{Material, Tangent9, TangentTerms};
use crate::error::Result;
use nalgebra::Matrix3;

kelvin_voigt_solid!(
    /// Compressible Neo-Hookean solid.
    NeoHookean
);

impl Material for NeoHookean {
    registered_law!(NeoHookean);
    kelvin_voigt_methods!();
    #[inline]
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
}
