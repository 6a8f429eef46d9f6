//! `Tet4`: the conventional linear tetrahedron (12 DOF, positions only), Eqs. A.1-A.4.
//! Shape functions are the volume coordinates `N_k = L_k` (Eq. A.3 in closed form); same reference
//! domain and node order as [`super::TetAncf`]. F is constant in each element.

use super::tet_ancf::{to_params, volume_coords};
use super::{Domain, Element, ElementInfo, ElementKind, D1, D2};
use crate::quadrature::{keast_degree2, QuadratureRule};

/// The linear tetrahedron.
#[derive(Debug, Clone, Copy, Default)]
pub struct Tet4;

static INFO: ElementInfo =
    ElementInfo::on(Domain::Tetrahedron, ElementKind::Tet4, "tet4", &["Tet4"], 1);

impl Element for Tet4 {
    fn info(&self) -> &'static ElementInfo {
        &INFO
    }
    fn eval(&self, xi: [f64; 3], n: &mut [f64], d1: &mut [D1], mut d2: Option<&mut [D2]>) {
        let l = volume_coords(xi);
        for k in 0..4 {
            n[k] = l[k];
            let mut g = [0.0; 4];
            g[k] = 1.0;
            to_params(
                &g,
                &[[0.0; 4]; 4],
                &mut d1[k],
                d2.as_deref_mut().map(|d| &mut d[k]),
            );
        }
    }
    /// Degree 2: exact for the mass matrix; F is constant so forces are exact with any rule.
    fn default_rule(&self) -> QuadratureRule {
        keast_degree2()
    }
}
