//! Flanagan-Belytschko hourglass stiffness for the hex8 fluid (issue 10 item 4).
//!
//! With one volumetric value per element (`incompressibility = "mixed_constant"`, Q1/P0 mean
//! dilatation, the "selective 1-point volumetric integration" of a fluid, which has no deviatoric
//! stiffness) the trilinear brick is free of volumetric locking, but the hydrostatic state is
//! unstable: the pressure prestress acts on the freed hourglass / vortical modes, and nothing
//! resists them (tests/hex8_fluid.rs: 45 modes with omega^2 < 0 on 4^3, 175 on 6^3, down to
//! -297 s^-2). The cure is the classical hourglass control of the conventional fluid brick
//! (LS-DYNA's fluid elements): per element and per spatial component the energy
//!
//! `W_e = 1/2 G_hg h_e sum_q (gamma_q . u_i)^2 / |gamma_q|^2`,  `u = x - X`, `h_e = V_e^(1/3)`,
//!
//! `gamma_q = h_q - (h_q . X_b) B_b` (Flanagan & Belytschko 1981), with the four hourglass base
//! vectors `h_q` (products of the nodes' +-1 parameter signs: xi eta, eta zeta, zeta xi,
//! xi eta zeta) and `B_b = dN_b/dX` at the element centre. `gamma_q` is orthogonal to the
//! constant and every linear nodal field (`sum_b B_b = 0`, `sum_b X_b B_b^T = I`), so `W_e`
//! vanishes for every affine motion (rigid motion, the patch test's homogeneous deformation)
//! and resists only the hourglass patterns. It is quadratic in the positions: the force is
//! `G_hg h_e sum_q gamma_q (gamma_q . u_i) / |gamma_q|^2`, the stiffness the constant
//! `G_hg h_e sum_q gamma_q gamma_q^T / |gamma_q|^2` on each component (symmetric, exactly the
//! Hessian of W_e).
//!
//! `G_hg` (Pa, `NewtonianFluid::hourglass_modulus`) is a modulus: the destabilizing
//! geometric stiffness of a mode is of order `p h_e` with the pressure `p <= rho g h` (the
//! bottom's), so `G_hg` is measured relative to `rho g h`: 0.2 rho g h (1962 Pa for the 1 m
//! water tank) removes every unstable mode of the 4^3 and 6^3 columns, 0.1 leaves two weak ones
//! (tests/hex8_fluid.rs, tests/hex8_hourglass.rs).

use crate::constraint::curvature::shape_derivatives_x;
use crate::element::ElementKind;
use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use crate::sparse::{BlockPattern, CscMatrix};

/// The hourglass control of one hex8 mesh: per element the four scaled vectors
/// `sqrt(G_hg h_e) gamma_q / |gamma_q|`.
#[derive(Debug, Clone)]
pub struct Hourglass {
    gammas: Vec<[[f64; 8]; 4]>,
}

impl Hourglass {
    /// The hourglass stiffness of modulus `modulus` (Pa, > 0) on a hex8 mesh; an error naming
    /// `hourglass_modulus` for any other element kind. `volume(e)`: the reference volume of
    /// element e (the model's geometry cache).
    pub fn build(mesh: &Mesh, modulus: f64, volume: impl Fn(usize) -> f64) -> Result<Self> {
        if mesh.kind() != ElementKind::Hex8 {
            return Err(AncfError::input(format!(
                "hourglass_modulus: hourglass control exists for the hex8 element only, the mesh \
                 is {:?} (whose full quadrature has no hourglass modes)",
                mesh.kind().name()
            )));
        }
        let el = mesh.element();
        let sign: Vec<[f64; 3]> = (0..8)
            .map(|a| el.node_param(a).map(|t| 2.0 * t - 1.0))
            .collect();
        let base: [[f64; 8]; 4] = [
            std::array::from_fn(|a| sign[a][0] * sign[a][1]),
            std::array::from_fn(|a| sign[a][1] * sign[a][2]),
            std::array::from_fn(|a| sign[a][2] * sign[a][0]),
            std::array::from_fn(|a| sign[a][0] * sign[a][1] * sign[a][2]),
        ];
        let x0 = mesh.reference_state();
        let mut gammas = Vec::with_capacity(mesh.n_elements());
        for e in 0..mesh.n_elements() {
            let (_, b, _) = shape_derivatives_x(mesh, e, [0.5; 3])?;
            let x = mesh.gather::<8>(e, x0);
            let scale = (modulus * volume(e).cbrt()).sqrt();
            let mut g = [[0.0; 8]; 4];
            for (gq, h) in g.iter_mut().zip(&base) {
                let hx: [f64; 3] = std::array::from_fn(|j| (0..8).map(|a| h[a] * x[j][a]).sum());
                for a in 0..8 {
                    gq[a] = h[a] - (0..3).map(|j| hx[j] * b[a][j]).sum::<f64>();
                }
                let norm = gq.iter().map(|v| v * v).sum::<f64>().sqrt();
                for v in gq.iter_mut() {
                    *v *= scale / norm;
                }
            }
            gammas.push(g);
        }
        Ok(Self { gammas })
    }

    /// The displacement `x - X` of element `e`, per component and node.
    fn displacement(mesh: &Mesh, e: usize, state: &[f64]) -> [[f64; 8]; 3] {
        let x = mesh.gather::<8>(e, state);
        let x0 = mesh.gather::<8>(e, mesh.reference_state());
        std::array::from_fn(|i| std::array::from_fn(|a| x[i][a] - x0[i][a]))
    }

    /// `out += dW/de` (global, `n_dofs`).
    pub fn add_forces(&self, mesh: &Mesh, state: &[f64], out: &mut [f64]) {
        for (e, g) in self.gammas.iter().enumerate() {
            let u = Self::displacement(mesh, e, state);
            for gq in g {
                for (i, ui) in u.iter().enumerate() {
                    let s: f64 = gq.iter().zip(ui).map(|(a, b)| a * b).sum();
                    for a in 0..8 {
                        out[mesh.dof(e, a, i)] += s * gq[a];
                    }
                }
            }
        }
    }

    /// The hourglass energy `sum_e W_e`.
    pub fn energy(&self, mesh: &Mesh, state: &[f64]) -> f64 {
        let mut w = 0.0;
        for (e, g) in self.gammas.iter().enumerate() {
            let u = Self::displacement(mesh, e, state);
            for gq in g {
                for ui in &u {
                    let s: f64 = gq.iter().zip(ui).map(|(a, b)| a * b).sum();
                    w += 0.5 * s * s;
                }
            }
        }
        w
    }

    /// `out += scale * K_hg` in the model's pattern (`K_hg` is constant).
    pub fn add_stiffness(
        &self,
        mesh: &Mesh,
        pattern: &BlockPattern,
        scale: f64,
        out: &mut CscMatrix,
    ) {
        let npe = 8;
        let dpn = mesh.dofs_per_node();
        for (e, g) in self.gammas.iter().enumerate() {
            let nodes = mesh.element_nodes(e);
            let ranks = &pattern.ranks[e * npe * npe..(e + 1) * npe * npe];
            for b in 0..8 {
                for a in 0..8 {
                    let kab: f64 = g.iter().map(|gq| gq[a] * gq[b]).sum();
                    let rank = ranks[a * npe + b];
                    for k in 0..3 {
                        out.values[pattern.pos(nodes[b] * dpn + k, rank, 0) + k] += scale * kab;
                    }
                }
            }
        }
    }
}
