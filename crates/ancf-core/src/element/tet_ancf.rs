//! `TetAncf`: the four-node ANCF tetrahedron (48 DOF), Eqs. A.10-A.13, and its
//! quadratic-precision variant `TetAncfQp`.
//!
//! Reference domain: the unit tetrahedron in the parameters `p = (L2, L3, L4)`, volume coordinates
//! of nodes 2-4 (`L1 = 1 - L2 - L3 - L4`). The paper's `(xi, eta, zeta, chi) = (L1, L2, L3, L4)`.
//! Node k (0-based) sits at `L_k = 1`.
//!
//! ## Nodal gradient order (derived from Eq. A.13; the printed A.10 is garbled)
//! Per node four functions: slot 0 multiplies the position; slot j = 1, 2, 3 multiplies the
//! derivative along the edge from node k to node `(k + j) mod 4`:
//! node 1: (eta, zeta, chi), node 2: (zeta, chi, xi), node 3: (chi, xi, eta), node 4: (xi, eta, zeta)
//! -- each node's functions are node 1's with the volume coordinates relabelled cyclically
//! (s5..s8 from s1..s4 by xi -> eta -> zeta -> chi -> xi). The edge derivative is the Cartesian
//! gradient applied to the edge vector, `dr/ds_(k->a) = r_X (X_a - X_k)`, which is the per-node map
//! `T_k = [X_(k+1) - X_k, X_(k+2) - X_k, X_(k+3) - X_k]` of [`crate::element`]. The nodal
//! interpolation test proves this order.
//!
//! ## Functions (roles x0 = own coordinate, xj = coordinate of the edge's far node, xo the others)
//! - position: `x0^3 + 3 x0^2 (x1 + x2 + x3) + 2 x0 (x1 x2 + x1 x3 + x2 x3)` (both variants);
//! - gradient j: `x0^2 xj + c x0 xj (xo1 + xo2)`, with `c = -1/3` in the paper (A.13) and `c = 1/2`
//!   for quadratic precision.
//!
//! Both are cubic Bezier tetrahedra whose four face control points are fixed by the nodal data.
//! In Bezier form the face point of face (1,2,3) is `V/3 + c_f D` with V the sum of the face's
//! vertices and D the sum of its six edge derivatives; the paper's element has `c_f = -1/18`, the
//! "quadratic precision" rule (face point = 1/4 of its six edge points - 1/6 of its vertices) has
//! `c_f = +1/12`. For an affine field D = 0, so both reproduce linear fields; for a quadratic
//! field D != 0 and only `c_f = 1/12` gives the exact face point: **the paper's element
//! reproduces exactly the affine fields, the variant every quadratic field** (tested).

use super::{Domain, Element, ElementInfo, ElementKind, Face, D1, D2};
use crate::quadrature::{keast_degree6, QuadratureRule};

/// Which face-point rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TetVariant {
    /// Eq. A.13 as in the paper (linear precision).
    Paper,
    /// Face points by the quadratic-precision rule.
    QuadraticPrecision,
}

/// The 48-DOF ANCF tetrahedron.
#[derive(Debug, Clone, Copy)]
pub struct TetAncf {
    /// Which face-point rule defines the shape functions (Eq. A.13 or its quadratic-precision
    /// variant).
    pub variant: TetVariant,
}

pub(crate) const TET_NODES: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
];

/// The faces, each opposite the node it leaves out; their corners are the nodes' parameters.
pub(crate) static TET_FACES: [Face; 4] = [
    Face::triangle(&[1, 2, 3], &TET_NODES),
    Face::triangle(&[0, 2, 3], &TET_NODES),
    Face::triangle(&[0, 1, 3], &TET_NODES),
    Face::triangle(&[0, 1, 2], &TET_NODES),
];

/// Volume coordinates of the parameters.
#[inline]
pub(crate) fn volume_coords(p: [f64; 3]) -> [f64; 4] {
    [1.0 - p[0] - p[1] - p[2], p[0], p[1], p[2]]
}

/// Convert a gradient (4) and Hessian (4x4) in volume coordinates to parameter derivatives.
#[inline]
pub(crate) fn to_params(
    g: &[f64; 4],
    h: &[[f64; 4]; 4],
    d1: &mut [f64; 3],
    d2: Option<&mut [f64; 6]>,
) {
    for p in 0..3 {
        d1[p] = g[p + 1] - g[0];
    }
    if let Some(d2) = d2 {
        for (v, &(p, q)) in super::D2_PAIRS.iter().enumerate() {
            d2[v] = h[p + 1][q + 1] - h[p + 1][0] - h[0][q + 1] + h[0][0];
        }
    }
}

impl TetAncf {
    fn c(&self) -> f64 {
        match self.variant {
            TetVariant::Paper => -1.0 / 3.0,
            TetVariant::QuadraticPrecision => 0.5,
        }
    }
}

static INFO: [ElementInfo; 2] = [
    ElementInfo::on(
        Domain::Tetrahedron,
        ElementKind::TetAncf,
        "ancf_tet",
        &["TetAncf"],
        4,
    ),
    ElementInfo::on(
        Domain::Tetrahedron,
        ElementKind::TetAncfQp,
        "ancf_tet_qp",
        &["TetAncfQp"],
        4,
    ),
];

impl Element for TetAncf {
    fn info(&self) -> &'static ElementInfo {
        match self.variant {
            TetVariant::Paper => &INFO[0],
            TetVariant::QuadraticPrecision => &INFO[1],
        }
    }
    fn eval(&self, xi: [f64; 3], n: &mut [f64], d1: &mut [D1], mut d2: Option<&mut [D2]>) {
        let l = volume_coords(xi);
        let c = self.c();
        for k in 0..4 {
            let idx = |r: usize| (k + r) % 4;
            let x: [f64; 4] = std::array::from_fn(|r| l[idx(r)]);
            // Position: P = x0^3 + 3 x0^2 S + 2 x0 Q, S = x1 + x2 + x3, Q = x1x2 + x1x3 + x2x3.
            let s = x[1] + x[2] + x[3];
            let q = x[1] * x[2] + x[1] * x[3] + x[2] * x[3];
            let mut g = [0.0; 4];
            let mut h = [[0.0; 4]; 4];
            // role derivatives, then scattered to volume-coordinate indices
            let mut gr = [0.0; 4];
            let mut hr = [[0.0; 4]; 4];
            gr[0] = 3.0 * x[0] * x[0] + 6.0 * x[0] * s + 2.0 * q;
            hr[0][0] = 6.0 * x[0] + 6.0 * s;
            for j in 1..4 {
                gr[j] = 3.0 * x[0] * x[0] + 2.0 * x[0] * (s - x[j]);
                hr[0][j] = 6.0 * x[0] + 2.0 * (s - x[j]);
                hr[j][0] = hr[0][j];
                for m in 1..4 {
                    if m != j {
                        hr[j][m] = 2.0 * x[0];
                    }
                }
            }
            for r in 0..4 {
                g[idx(r)] = gr[r];
                for t in 0..4 {
                    h[idx(r)][idx(t)] = hr[r][t];
                }
            }
            let a = 4 * k;
            n[a] = x[0] * x[0] * x[0] + 3.0 * x[0] * x[0] * s + 2.0 * x[0] * q;
            to_params(&g, &h, &mut d1[a], d2.as_deref_mut().map(|d| &mut d[a]));
            // Gradient functions G_j = x0^2 xj + c x0 xj T, T = sum of the two other coordinates.
            for j in 1..4 {
                let t = s - x[j];
                let mut gr = [0.0; 4];
                let mut hr = [[0.0; 4]; 4];
                gr[0] = 2.0 * x[0] * x[j] + c * x[j] * t;
                gr[j] = x[0] * x[0] + c * x[0] * t;
                hr[0][0] = 2.0 * x[j];
                hr[0][j] = 2.0 * x[0] + c * t;
                hr[j][0] = hr[0][j];
                for o in 1..4 {
                    if o != j {
                        gr[o] = c * x[0] * x[j];
                        hr[0][o] = c * x[j];
                        hr[o][0] = hr[0][o];
                        hr[j][o] = c * x[0];
                        hr[o][j] = hr[j][o];
                    }
                }
                let mut g = [0.0; 4];
                let mut h = [[0.0; 4]; 4];
                for r in 0..4 {
                    g[idx(r)] = gr[r];
                    for u in 0..4 {
                        h[idx(r)][idx(u)] = hr[r][u];
                    }
                }
                n[a + j] = x[0] * x[0] * x[j] + c * x[0] * x[j] * t;
                to_params(
                    &g,
                    &h,
                    &mut d1[a + j],
                    d2.as_deref_mut().map(|d| &mut d[a + j]),
                );
            }
        }
    }
    fn default_rule(&self) -> QuadratureRule {
        keast_degree6()
    }
}
