//! Compressible two-parameter Mooney-Rivlin solid:
//! ```text
//! W = c10 (I1bar - 3) + c01 (I2bar - 3) + kappa/2 (J - 1)^2,  I1bar = J^-2/3 I1, I2bar = J^-4/3 I2
//! S = 2 c10 a (I - I1/3 C^-1) + 2 c01 b (I1 I - C - 2/3 I2 C^-1) + kappa (J - 1) J C^-1
//! ```
//! (`a = J^-2/3`, `b = J^-4/3`, `I1 = tr C`, `I2 = (I1^2 - tr C^2) / 2`). At small strain it is
//! Hookean with the shear modulus `mu = 2 (c10 + c01)` and the bulk modulus `kappa`
//! (`E = 9 kappa mu / (3 kappa + mu)`). Requires `J > 0` (NaN stress, infinite energy
//! otherwise, which the solvers catch).
//!
//! ## Tangent
//! Not of the structured form (material/mod.rs: its push-forward mixes `F` and `F^-T`), so the
//! law gives the full `dP/dF` ([`Material::has_structured_tangent`] = false; symmetric, so the
//! solvers keep Cholesky): with the material elasticity tensor `CC = 2 dS/dC`,
//! ```text
//! dP_ij/dF_kl = d_ik S_lj + sum_{m,p} F_im F_kp CC_mjpl
//! CC = 4 c10 a [-1/3 (I (x) Ci + Ci (x) I) + I1/9 Ci (x) Ci + I1/3 Ci (.) Ci]
//!    + 4 c01 b [I (x) I - II - 2/3 ((I1 I - C) (x) Ci + Ci (x) (I1 I - C)) + 4/9 I2 Ci (x) Ci
//!               + 2/3 I2 Ci (.) Ci]
//!    + kappa [(2J - 1) J Ci (x) Ci - 2 J (J - 1) Ci (.) Ci]
//! ```
//! (`Ci = C^-1`, `(A (x) B)_abcd = A_ab B_cd`, `(Ci (.) Ci)_abcd = (Ci_ac Ci_bd + Ci_ad Ci_bc)/2`
//! = `-dCi/dC`, `II` the symmetric identity), from `dJ/dC = J/2 Ci`, `dI1/dC = I`,
//! `dI2/dC = I1 I - C`.

use super::{LawParams, Material, MaterialKind, Tangent9, TangentTerms};
use crate::error::{AncfError, Result};
use nalgebra::Matrix3;
use std::sync::Arc;

/// The parameters of the Mooney-Rivlin solid (`mooney_rivlin`): the scene's `[material]` fields
/// and the Python keyword arguments.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MooneyRivlinParams {
    /// `c10` (Pa), the weight of `I1bar - 3`; `c10 + c01 > 0` (half the shear modulus).
    #[schemars(extend("x-unit" = "Pa", "minimum" = 0))]
    pub c10: f64,
    /// `c01` (Pa), the weight of `I2bar - 3`.
    #[schemars(extend("x-unit" = "Pa", "minimum" = 0))]
    pub c01: f64,
    /// Bulk modulus kappa (Pa) of the volumetric energy `kappa/2 (J - 1)^2`.
    #[schemars(extend("x-unit" = "Pa", "exclusiveMinimum" = 0))]
    pub bulk_modulus: f64,
    /// Mass density rho in the reference configuration (kg/m^3).
    #[schemars(extend("x-unit" = "kg/m^3", "exclusiveMinimum" = 0))]
    pub density: f64,
}

impl LawParams for MooneyRivlinParams {
    fn build(&self, _kind: MaterialKind) -> Result<Arc<dyn Material>> {
        let p = self;
        Ok(Arc::new(MooneyRivlin::new(
            p.c10,
            p.c01,
            p.bulk_modulus,
            p.density,
        )?))
    }
    fn density(&self) -> f64 {
        self.density
    }
}

/// Compressible two-parameter Mooney-Rivlin solid (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MooneyRivlin {
    /// `c10` (Pa).
    pub c10: f64,
    /// `c01` (Pa).
    pub c01: f64,
    /// Bulk modulus kappa (Pa).
    pub bulk_modulus: f64,
    /// Mass density in the reference configuration (kg/m^3).
    pub density: f64,
}

impl MooneyRivlin {
    /// Checks `c10, c01 >= 0` with `c10 + c01 > 0`, `kappa > 0`, `rho > 0` (all finite; the
    /// error names the parameter).
    pub fn new(c10: f64, c01: f64, bulk_modulus: f64, density: f64) -> Result<Self> {
        let check = super::params::check_param;
        check("c10", c10, false)?;
        check("c01", c01, false)?;
        check("bulk_modulus", bulk_modulus, true)?;
        check("density", density, true)?;
        if !(c10 + c01 > 0.0) {
            return Err(AncfError::Material(format!(
                "c10 + c01 (half the shear modulus) must be positive, got c10 = {c10}, c01 = {c01}"
            )));
        }
        Ok(Self {
            c10,
            c01,
            bulk_modulus,
            density,
        })
    }

    /// The small-strain shear modulus `mu = 2 (c10 + c01)`.
    pub fn shear_modulus(&self) -> f64 {
        2.0 * (self.c10 + self.c01)
    }

    /// `(J, C, C^-1, I1, I2)` when `J > 0`.
    fn invariants(f: &Matrix3<f64>) -> Option<Invariants> {
        let j = f.determinant();
        let c = f.transpose() * f;
        let ci = c.try_inverse().filter(|_| j > 0.0)?;
        let i1 = c.trace();
        let i2 = 0.5 * (i1 * i1 - (c * c).trace());
        Some((j, c, ci, i1, i2))
    }
}

/// `(J, C, C^-1, I1, I2)` of a deformation gradient.
type Invariants = (f64, Matrix3<f64>, Matrix3<f64>, f64, f64);

impl Material for MooneyRivlin {
    registered_law!(MooneyRivlin);
    #[inline]
    fn energy_density(&self, f: &Matrix3<f64>) -> f64 {
        let Some((j, _, _, i1, i2)) = Self::invariants(f) else {
            return f64::INFINITY;
        };
        let (a, b) = (j.powf(-2.0 / 3.0), j.powf(-4.0 / 3.0));
        self.c10 * (a * i1 - 3.0)
            + self.c01 * (b * i2 - 3.0)
            + 0.5 * self.bulk_modulus * (j - 1.0) * (j - 1.0)
    }
    fn second_pk(&self, f: &Matrix3<f64>, _f_dot: &Matrix3<f64>) -> Matrix3<f64> {
        let Some((j, c, ci, i1, i2)) = Self::invariants(f) else {
            return Matrix3::repeat(f64::NAN);
        };
        let (a, b) = (j.powf(-2.0 / 3.0), j.powf(-4.0 / 3.0));
        let id = Matrix3::identity();
        (id - ci * (i1 / 3.0)) * (2.0 * self.c10 * a)
            + (id * i1 - c - ci * (2.0 / 3.0 * i2)) * (2.0 * self.c01 * b)
            + ci * (self.bulk_modulus * (j - 1.0) * j)
    }
    /// Not of the structured form ([`Material::has_structured_tangent`] is false): NaN terms,
    /// so that a kernel using them by mistake reports a non-finite element.
    fn tangent_terms(&self, _f: &Matrix3<f64>, _f_dot: &Matrix3<f64>) -> TangentTerms {
        TangentTerms {
            c1: f64::NAN,
            ..TangentTerms::zero()
        }
    }
    fn has_structured_tangent(&self) -> bool {
        false
    }
    fn stiffness_tangent(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Tangent9 {
        let Some((j, c, ci, i1, i2)) = Self::invariants(f) else {
            return Tangent9::repeat(f64::NAN);
        };
        let (a, b) = (j.powf(-2.0 / 3.0), j.powf(-4.0 / 3.0));
        let s = self.second_pk(f, f_dot);
        let id = Matrix3::<f64>::identity();
        let g = id * i1 - c;
        let (w1, w2, k) = (4.0 * self.c10 * a, 4.0 * self.c01 * b, self.bulk_modulus);
        let d = |p: usize, q: usize| if p == q { 1.0 } else { 0.0 };
        // CC_pqrs, 81 entries
        let mut cc = [0.0; 81];
        for (n, v) in cc.iter_mut().enumerate() {
            let (p, q, r, t) = (n / 27, (n / 9) % 3, (n / 3) % 3, n % 3);
            let cixci = ci[(p, q)] * ci[(r, t)];
            let cidci = 0.5 * (ci[(p, r)] * ci[(q, t)] + ci[(p, t)] * ci[(q, r)]);
            let sym_id = 0.5 * (d(p, r) * d(q, t) + d(p, t) * d(q, r));
            *v = w1
                * (-(d(p, q) * ci[(r, t)] + ci[(p, q)] * d(r, t)) / 3.0
                    + i1 / 9.0 * cixci
                    + i1 / 3.0 * cidci)
                + w2 * (d(p, q) * d(r, t)
                    - sym_id
                    - 2.0 / 3.0 * (g[(p, q)] * ci[(r, t)] + ci[(p, q)] * g[(r, t)])
                    + 4.0 / 9.0 * i2 * cixci
                    + 2.0 / 3.0 * i2 * cidci)
                + k * ((2.0 * j - 1.0) * j * cixci - 2.0 * j * (j - 1.0) * cidci);
        }
        Tangent9::from_fn(|row, col| {
            let (i, jj, kk, l) = (row / 3, row % 3, col / 3, col % 3);
            let mut v = d(i, kk) * s[(l, jj)];
            for m in 0..3 {
                for p in 0..3 {
                    v += f[(i, m)] * f[(kk, p)] * cc[27 * m + 9 * jj + 3 * p + l];
                }
            }
            v
        })
    }
    fn elastic_constants(&self) -> Option<(f64, f64)> {
        let (k, mu) = (self.bulk_modulus, self.shear_modulus());
        Some((
            9.0 * k * mu / (3.0 * k + mu),
            (3.0 * k - 2.0 * mu) / (2.0 * (3.0 * k + mu)),
        ))
    }
    fn bulk_modulus(&self) -> Option<f64> {
        Some(self.bulk_modulus)
    }
}
