//! `Hex8`: the conventional 8-node trilinear (Lagrangian) brick, 24 DOF, positions only.
//!
//! This is the element the paper's Fig. 26 compares its ANCF sloshing cube with (LS-DYNA's
//! 8-node brick). Reference domain and node order are those of [`super::Brick3843`] (the unit
//! cube `[0, 1]^3`, Chrono's order), so box meshes, faces, VTU cells and the container walls are
//! shared with the ANCF brick. One function per node (slot 0, the position):
//! `N_k = l(xi; xi_k) l(eta; eta_k) l(zeta; zeta_k)` with `l(t; 0) = 1 - t`, `l(t; 1) = t`.
//! The functions span `{1, xi, eta, zeta, xi eta, eta zeta, zeta xi, xi eta zeta}`, so every
//! affine field (a homogeneous deformation) is reproduced exactly; bending needs the missing
//! quadratic modes, which is why the fully integrated element locks in thin bending (shear
//! locking, see `tests/hex8.rs`).
//!
//! Default rule: 2 x 2 x 2 Gauss points ("full" integration). It is exact for the mass matrix
//! (degree 2 per direction) and for the stiffness of a parallelepiped at small strain, and it
//! leaves no zero-energy (hourglass) mode besides the six rigid-body modes; a reduced 1-point
//! rule would leave 12 hourglass modes per element. With no gradient coordinates, gradient and
//! curvature continuity are refused by name and a slip wall holds only the normal position.

use super::brick3843::NODES;
use super::{Domain, Element, ElementInfo, ElementKind, D1, D2};
use crate::quadrature::{gauss_cube, QuadratureRule};

/// The 24-DOF trilinear brick.
#[derive(Debug, Clone, Copy, Default)]
pub struct Hex8;

/// (value, derivative) of the linear factor `l(t; tk)`.
#[inline(always)]
fn lin(t: f64, tk: f64) -> [f64; 2] {
    if tk == 0.0 {
        [1.0 - t, -1.0]
    } else {
        [t, 1.0]
    }
}

static INFO: ElementInfo = ElementInfo::on(Domain::Cube, ElementKind::Hex8, "hex8", &["Hex8"], 1);

impl Element for Hex8 {
    fn info(&self) -> &'static ElementInfo {
        &INFO
    }

    fn eval(&self, xi: [f64; 3], n: &mut [f64], d1: &mut [D1], mut d2: Option<&mut [D2]>) {
        debug_assert!(n.len() >= 8 && d1.len() >= 8);
        for (k, nk) in NODES.iter().enumerate() {
            let [a, b, c] = [lin(xi[0], nk[0]), lin(xi[1], nk[1]), lin(xi[2], nk[2])];
            n[k] = a[0] * b[0] * c[0];
            d1[k] = [a[1] * b[0] * c[0], a[0] * b[1] * c[0], a[0] * b[0] * c[1]];
            if let Some(d2) = d2.as_deref_mut() {
                // multilinear: no pure second derivatives; Voigt order 00, 11, 22, 12, 02, 01
                d2[k] = [
                    0.0,
                    0.0,
                    0.0,
                    a[0] * b[1] * c[1],
                    a[1] * b[0] * c[1],
                    a[1] * b[1] * c[0],
                ];
            }
        }
    }

    /// 2^3 Gauss: exact for the mass matrix, no hourglass modes (full integration).
    fn default_rule(&self) -> QuadratureRule {
        gauss_cube([2, 2, 2]).expect("2-point Gauss rule exists")
    }
}
