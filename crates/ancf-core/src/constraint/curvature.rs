//! Position, gradient and curvature rows with respect to the structure coordinates X
//! (Eqs. 9-13).
//!
//! With `r = sum_a e_a N_a(xi)` and the reference map `X(xi) = sum_a e_o,a N_a(xi)`,
//! `J_o = dX/dxi`, the X-derivatives of each (effective) shape function are
//! ```text
//! dN/dX   = J_o^-T dN/dxi
//! d2N/dX2 = J_o^-T ( d2N/dxi2 - sum_k (dN/dX_k) d2X_k/dxi2 ) J_o^-1
//! ```
//! (the second term is the paper's `(J_o^-1)_xk` contribution, Eq. 5, zero for straight
//! geometry). So `r_XiXj = sum_a e_a d2N_a/dXi dXj`: linear in e with constant coefficients, the
//! Jacobian rows of Eq. 13. Every quantity here is such a row: a coefficient per shape function,
//! the same for the three spatial components.

use crate::element::d2_index;
use crate::error::Result;
use crate::mesh::Mesh;
use nalgebra::{Matrix3, Vector3};

/// Coefficients of the shape functions of one element at one point for one quantity:
/// `quantity = sum_a coef[a] e_a` (each a 3-vector equation).
#[derive(Debug, Clone)]
pub struct QuantityRow {
    /// The element whose shape functions the coefficients belong to.
    pub element: usize,
    /// One coefficient per effective shape function of the element (length `n_funcs`), the same for
    /// the three spatial components.
    pub coef: Vec<f64>,
}

/// Values, X-gradients and X-Hessians of the effective shape functions at a point.
pub type ShapeDerivativesX = (Vec<f64>, Vec<Vector3<f64>>, Vec<Matrix3<f64>>);

/// X-gradients and X-Hessians of all effective shape functions of element `e` at `xi`.
pub fn shape_derivatives_x(mesh: &Mesh, e: usize, xi: [f64; 3]) -> Result<ShapeDerivativesX> {
    let sh = mesh.effective_shape(e, xi, true);
    let eo = mesh.reference_state();
    let jo = mesh.parameter_gradient(e, &sh, eo);
    let joi = crate::kinematics::reference_inverse(&jo, || format!("element {e} at xi = {xi:?}"))?;
    // Hessians of the reference map components: hx[k] = d2X_k/dxi2
    let mut hx = [Matrix3::zeros(); 3];
    for a in 0..sh.nf {
        let d = mesh.dof(e, a, 0);
        let h = voigt(&sh.d2[a]);
        for k in 0..3 {
            hx[k] += h * eo[d + k];
        }
    }
    let mut n = Vec::with_capacity(sh.nf);
    let mut g = Vec::with_capacity(sh.nf);
    let mut hh = Vec::with_capacity(sh.nf);
    for a in 0..sh.nf {
        let gx = joi.transpose() * Vector3::from(sh.d1[a]);
        let mut h = voigt(&sh.d2[a]);
        for k in 0..3 {
            h -= hx[k] * gx[k];
        }
        n.push(sh.n[a]);
        g.push(gx);
        hh.push(joi.transpose() * h * joi);
    }
    Ok((n, g, hh))
}

fn voigt(v: &[f64; 6]) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| v[d2_index(i, j)])
}

/// The row of the position `r` at `xi`.
pub fn position_row(mesh: &Mesh, e: usize, xi: [f64; 3]) -> Result<QuantityRow> {
    let (n, _, _) = shape_derivatives_x(mesh, e, xi)?;
    Ok(QuantityRow {
        element: e,
        coef: n,
    })
}

/// The row of the directional gradient `r_X beta` at `xi` (beta = unit vector j for r_Xj).
pub fn gradient_row(
    mesh: &Mesh,
    e: usize,
    xi: [f64; 3],
    beta: Vector3<f64>,
) -> Result<QuantityRow> {
    let (_, g, _) = shape_derivatives_x(mesh, e, xi)?;
    Ok(QuantityRow {
        element: e,
        coef: g.iter().map(|ga| ga.dot(&beta)).collect(),
    })
}

/// The row of the directional curvature `u^T (d2r/dX2) v` at `xi` (u, v = unit vectors i, j for
/// r_XiXj).
pub fn curvature_row(
    mesh: &Mesh,
    e: usize,
    xi: [f64; 3],
    u: Vector3<f64>,
    v: Vector3<f64>,
) -> Result<QuantityRow> {
    let (_, _, h) = shape_derivatives_x(mesh, e, xi)?;
    Ok(QuantityRow {
        element: e,
        coef: h.iter().map(|ha| u.dot(&(ha * v))).collect(),
    })
}

/// All nine curvature vectors `r_XiXj` of a state at `xi`: `out[i][j]` (a 3-vector).
pub fn curvature(
    mesh: &Mesh,
    e: usize,
    xi: [f64; 3],
    state: &[f64],
) -> Result<[[Vector3<f64>; 3]; 3]> {
    mesh.check_element(e)?;
    mesh.check_state("e", state)?;
    let (_, _, h) = shape_derivatives_x(mesh, e, xi)?;
    let mut out = [[Vector3::zeros(); 3]; 3];
    for (a, ha) in h.iter().enumerate() {
        let d = mesh.dof(e, a, 0);
        let ea = Vector3::new(state[d], state[d + 1], state[d + 2]);
        for i in 0..3 {
            for j in 0..3 {
                out[i][j] += ea * ha[(i, j)];
            }
        }
    }
    Ok(out)
}
