//! Continuum kinematics at a point: the deformation gradient of Eq. 3 and the strain measures
//! the materials, probes and outputs use. One place, so every layer means the same thing.
//!
//! With `J_e = dr/dxi` and `J_o = dX/dxi` the element parameter gradients of the current and the
//! reference position (`S_x e` and `S_x e_o`):
//! ```text
//! F = J_e J_o^-1                         (Eq. 3; columns r_X1, r_X2, r_X3)
//! E = (F^T F - I) / 2                    Green-Lagrange strain
//! E' = sym(F^T F')                       its rate (Kelvin-Voigt damping)
//! D = sym(F' F^-1)                       rate of deformation (the Newtonian fluid)
//! ```
//! A shape function's X-gradient is `J_o^-T dN/dxi`, which is why the reference inverse is
//! shared by the kernels' geometry cache, the curvature vectors (Eqs. 5-11) and point evaluation.

use crate::error::{AncfError, Result};
use nalgebra::Matrix3;

/// `J_o^-1`, an error naming `what` (element and point) when the reference map is singular.
pub fn reference_inverse(jo: &Matrix3<f64>, what: impl FnOnce() -> String) -> Result<Matrix3<f64>> {
    jo.try_inverse()
        .ok_or_else(|| AncfError::mesh(format!("{}: reference Jacobian J_o is singular", what())))
}

/// Eq. 3: `F = J_e J_o^-1`.
#[inline]
pub fn deformation_gradient(je: &Matrix3<f64>, jo_inv: &Matrix3<f64>) -> Matrix3<f64> {
    je * jo_inv
}

/// Green-Lagrange strain `E = (F^T F - I) / 2`.
#[inline]
pub fn green_lagrange(f: &Matrix3<f64>) -> Matrix3<f64> {
    0.5 * (f.transpose() * f - Matrix3::identity())
}

/// Rate of the Green-Lagrange strain `E' = sym(F^T F')`.
#[inline]
pub fn green_lagrange_rate(f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Matrix3<f64> {
    let g = f.tr_mul(f_dot);
    0.5 * (g + g.transpose())
}

/// Rate of deformation `D = sym(F' F^-1)` (None when F is singular).
#[inline]
pub fn rate_of_deformation(f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let l = f_dot * f.try_inverse()?;
    Some(0.5 * (l + l.transpose()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// For a rigid rotation rate `F' = W F` (W skew) D vanishes and so does E'; for a uniform
    /// stretch rate `F = diag(s)`, `F' = diag(s')`: `D = diag(s'/s)`, `E' = diag(s s')`.
    #[test]
    fn rates_of_rigid_rotation_and_stretch() {
        let f = Matrix3::new(1.1, 0.2, 0.0, -0.1, 0.9, 0.3, 0.05, 0.0, 1.2);
        let w = Matrix3::new(0.0, -0.3, 0.2, 0.3, 0.0, -0.1, -0.2, 0.1, 0.0);
        let fd = w * f;
        assert!(rate_of_deformation(&f, &fd).unwrap().norm() < 1e-15);
        // E' = sym(F^T W F) = 0 for skew W
        assert!(green_lagrange_rate(&f, &fd).norm() < 1e-15);
        let s = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.2, 0.8, 1.0));
        let sd = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.6, -0.4, 0.0));
        let d = rate_of_deformation(&s, &sd).unwrap();
        assert!(
            (d - Matrix3::from_diagonal(&nalgebra::Vector3::new(0.5, -0.5, 0.0))).norm() < 1e-15
        );
        let ed = green_lagrange_rate(&s, &sd);
        assert!(
            (ed - Matrix3::from_diagonal(&nalgebra::Vector3::new(0.72, -0.32, 0.0))).norm() < 1e-15
        );
        assert!((green_lagrange(&s)[(0, 0)] - 0.5 * (1.44 - 1.0)).abs() < 1e-15);
        assert!(reference_inverse(&Matrix3::zeros(), || "element 3".into()).is_err());
    }
}
