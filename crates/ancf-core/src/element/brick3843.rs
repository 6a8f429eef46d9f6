//! `Brick3843`: the fully parameterized 8-node ANCF solid element (96 DOF), Eq. A.8.
//!
//! Reference domain: the unit cube `xi = (xi, eta, zeta)` in [0, 1]^3 (`xi_j = x_j / size_j`).
//! Node numbering (Chrono's `ChElementHexaANCF_3843` order):
//! ```text
//!        7 ---------- 6          node  (xi, eta, zeta)
//!       /|           /|           0    (0, 0, 0)    4    (0, 0, 1)
//!      4 ---------- 5 |           1    (1, 0, 0)    5    (1, 0, 1)
//!      | |          | |           2    (1, 1, 0)    6    (1, 1, 1)
//!      | 3 ---------|-2           3    (0, 1, 0)    7    (0, 1, 1)
//!      |/           |/         zeta
//!      0 ---------- 1           | eta
//!                               |/__ xi
//! ```
//! Per node four functions, slot 0 for the position and slots 1..=3 for the parameter gradients
//! `dr/dxi`, `dr/deta`, `dr/dzeta`; element DOF order `[r^k, r_xi^k, r_eta^k, r_zeta^k]`, k = 0..8.
//!
//! With `l(t; 0) = 1 - t`, `l(t; 1) = t` (linear) and `h(t; 0) = t (1 - t)^2`,
//! `h(t; 1) = t^2 (t - 1)` (cubic Hermite slope functions):
//! - position: `s^{k,1} = l_xi l_eta l_zeta (1 + sum_d (t_d - t_dk)(1 - 2 t_d))`;
//! - gradient in direction d: `h_d(t_d) * prod_{e != d} l_e(t_e)`.
//!
//! This is Eq. A.8 with its misprint corrected (docs/design.md §2): the printed `xi^{xi_k + 1}` in
//! `s^{k,3}`, `s^{k,4}` and the eta factor of `s^{k,4}` must be the linear factors, otherwise the
//! nodal interpolation fails. The size factors a, b, c of Eq. A.8 live in the node maps `T_k`
//! (see [`crate::element`]). The 32 functions span the monomials of Eq. A.6 (a complete cubic plus
//! 12 higher terms), so any cubic field is reproduced exactly.

use super::{Domain, Element, ElementInfo, ElementKind, Face, D1, D2};
use crate::quadrature::{gauss_cube, QuadratureRule};

/// The 96-DOF ANCF solid element.
#[derive(Debug, Clone, Copy, Default)]
pub struct Brick3843;

pub(super) const NODES: [[f64; 3]; 8] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [1.0, 0.0, 1.0],
    [1.0, 1.0, 1.0],
    [0.0, 1.0, 1.0],
];

pub(super) static FACES: [Face; 6] = [
    Face::quad(&[0, 3, 7, 4], 0, 0.0),
    Face::quad(&[1, 2, 6, 5], 0, 1.0),
    Face::quad(&[0, 1, 5, 4], 1, 0.0),
    Face::quad(&[3, 2, 6, 7], 1, 1.0),
    Face::quad(&[0, 1, 2, 3], 2, 0.0),
    Face::quad(&[4, 5, 6, 7], 2, 1.0),
];

/// (value, first, second derivative) of the linear factor.
#[inline(always)]
fn lin(t: f64, tk: f64) -> [f64; 3] {
    if tk == 0.0 {
        [1.0 - t, -1.0, 0.0]
    } else {
        [t, 1.0, 0.0]
    }
}

/// (value, first, second derivative) of the Hermite slope factor.
#[inline(always)]
fn herm(t: f64, tk: f64) -> [f64; 3] {
    if tk == 0.0 {
        [
            t * (1.0 - t) * (1.0 - t),
            1.0 - 4.0 * t + 3.0 * t * t,
            -4.0 + 6.0 * t,
        ]
    } else {
        [t * t * (t - 1.0), 3.0 * t * t - 2.0 * t, 6.0 * t - 2.0]
    }
}

/// Value, gradient and Voigt Hessian of a product of three 1D factors.
#[inline(always)]
fn product(f: [[f64; 3]; 3]) -> (f64, [f64; 3], [f64; 6]) {
    let v = f[0][0] * f[1][0] * f[2][0];
    let g = [
        f[0][1] * f[1][0] * f[2][0],
        f[0][0] * f[1][1] * f[2][0],
        f[0][0] * f[1][0] * f[2][1],
    ];
    let h = [
        f[0][2] * f[1][0] * f[2][0],
        f[0][0] * f[1][2] * f[2][0],
        f[0][0] * f[1][0] * f[2][2],
        f[0][0] * f[1][1] * f[2][1],
        f[0][1] * f[1][0] * f[2][1],
        f[0][1] * f[1][1] * f[2][0],
    ];
    (v, g, h)
}

static INFO: ElementInfo = ElementInfo::on(
    Domain::Cube,
    ElementKind::Brick3843,
    "brick",
    &["brick3843", "Brick3843"],
    4,
);

impl Element for Brick3843 {
    fn info(&self) -> &'static ElementInfo {
        &INFO
    }

    fn eval(&self, xi: [f64; 3], n: &mut [f64], d1: &mut [D1], mut d2: Option<&mut [D2]>) {
        debug_assert!(n.len() >= 32 && d1.len() >= 32);
        for (k, nk) in NODES.iter().enumerate() {
            let l = [lin(xi[0], nk[0]), lin(xi[1], nk[1]), lin(xi[2], nk[2])];
            // Position function: P * Q with P = prod l, Q = 1 + sum q_d, q_d = (t - tk)(1 - 2t).
            let (p, pg, ph) = product(l);
            let mut q = 1.0;
            let mut qg = [0.0; 3];
            for d in 0..3 {
                let t = xi[d];
                q += (t - nk[d]) * (1.0 - 2.0 * t);
                qg[d] = (1.0 - 2.0 * t) - 2.0 * (t - nk[d]);
            }
            let a = 4 * k;
            n[a] = p * q;
            for j in 0..3 {
                d1[a][j] = pg[j] * q + p * qg[j];
            }
            if let Some(d2) = d2.as_deref_mut() {
                for (v, &(i, j)) in super::D2_PAIRS.iter().enumerate() {
                    // q_d'' = -4 on the diagonal; P is multilinear so P_ii = 0.
                    let qh = if i == j { -4.0 } else { 0.0 };
                    d2[a][v] = ph[v] * q + pg[i] * qg[j] + pg[j] * qg[i] + p * qh;
                }
            }
            for d in 0..3 {
                let mut f = l;
                f[d] = herm(xi[d], nk[d]);
                let (v, g, h) = product(f);
                n[a + 1 + d] = v;
                d1[a + 1 + d] = g;
                if let Some(d2) = d2.as_deref_mut() {
                    d2[a + 1 + d] = h;
                }
            }
        }
    }

    fn default_rule(&self) -> QuadratureRule {
        gauss_cube([4, 4, 4]).expect("4-point Gauss rule exists")
    }
}
