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
//!
//! ## The stiffening control (issue 21, the default)
//! With `r_q = sum_a g_qa u_a` (a 3-vector: `g_q = gamma_q / |gamma_q|`, the component sums
//! above gathered) the linear energy is `1/2 G_hg h_e sum_q |r_q|^2`. It is objective already:
//! `sum_a g_qa X_a = 0`, so `r_q = sum_a g_qa x_a`, and a rigid motion `x -> R x + c` of any
//! state maps `r_q -> R r_q` (energy unchanged, forces rotated with the body); the co-rotational
//! variant (`R^T x - X`, R from the centre F) gives the same `|r_q|`, and on a mesh of
//! parallelepipeds `gamma_q = h_q`, so `r_q = h_q . x` is the current shape's own hourglass
//! content (a current-configuration measure with no memory of X). What tangles the 12^3
//! slosh is not a frame effect but a mode whose destabilizing stiffness, `p |d^2 V / dx^2|`,
//! outgrows the constant control: on one element `G_crit / p = 0.17` for a cube, 0.35 for an
//! element of aspect 3 (compression), 0.33 / 0.41 under tension. The stiffening law adds a
//! quartic term,
//!
//! `W_e = 1/2 G_hg h_e sum_q (|r_q|^2 + c_e |r_q|^4)`,  `c_e = 1 / (4 h_e^2 eps_0^2)`,
//!
//! with `eps_q = |r_q| / (sqrt(2) h_e)` the mode's amplitude (one mode `x_i += d h_q` on a cube
//! of side L: `eps = 2 d / L = 1 - J` at the worst corner): the stiffness along `r_q` is
//! `G_hg h_e (1 + 3 (eps / eps_0)^2)`, unchanged for small modes (the sloshing field is
//! nearly affine per element, `eps ~ 1e-3`), 76 times the linear at `eps = 0.5` (`eps_0 = 0.1`),
//! so a mode saturates long before it folds an element. Forces and tangent are the exact
//! gradient and Hessian:
//!
//! `f_a = g_qa G_hg h_e (1 + 2 c_e |r_q|^2) r_q`,
//! `K_ab = g_qa g_qb G_hg h_e ((1 + 2 c_e |r_q|^2) I + 4 c_e r_q r_q^T)`.

use crate::constraint::curvature::shape_derivatives_x;
use crate::element::ElementKind;
use crate::error::{AncfError, Result};
use crate::material::HourglassControl;
use crate::mesh::Mesh;
use crate::sparse::{BlockPattern, CscMatrix};

/// The hourglass control of one hex8 mesh: per element the four unit vectors
/// `gamma_q / |gamma_q|`, the modulus `G_hg h_e` and the quartic coefficient `c_e`.
#[derive(Debug, Clone)]
pub struct Hourglass {
    gammas: Vec<[[f64; 8]; 4]>,
    /// `(G_hg h_e, c_e)` per element (`c_e = 0` for the linear law).
    coefficients: Vec<(f64, f64)>,
    /// `h_e = V_e^(1/3)` per element.
    sizes: Vec<f64>,
}

/// `r_q` (per mode, a 3-vector) of an element's displacement `u` (per component and node).
fn modes(g: &[[f64; 8]; 4], u: &[[f64; 8]; 3]) -> [[f64; 3]; 4] {
    std::array::from_fn(|q| std::array::from_fn(|i| (0..8).map(|a| g[q][a] * u[i][a]).sum()))
}

impl Hourglass {
    /// The hourglass control of modulus `modulus` (Pa, > 0) and law `control` on a hex8 mesh;
    /// an error naming `hourglass_modulus` for any other element kind. `volume(e)`: the
    /// reference volume of element e (the model's geometry cache).
    pub fn build(
        mesh: &Mesh,
        modulus: f64,
        control: HourglassControl,
        volume: impl Fn(usize) -> f64,
    ) -> Result<Self> {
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
        let mut coefficients = Vec::with_capacity(mesh.n_elements());
        let mut sizes = Vec::with_capacity(mesh.n_elements());
        for e in 0..mesh.n_elements() {
            let (_, b, _) = shape_derivatives_x(mesh, e, [0.5; 3])?;
            let x = mesh.gather::<8>(e, x0);
            let h_e = volume(e).cbrt();
            let mut g = [[0.0; 8]; 4];
            for (gq, h) in g.iter_mut().zip(&base) {
                let hx: [f64; 3] = std::array::from_fn(|j| (0..8).map(|a| h[a] * x[j][a]).sum());
                for a in 0..8 {
                    gq[a] = h[a] - (0..3).map(|j| hx[j] * b[a][j]).sum::<f64>();
                }
                let norm = gq.iter().map(|v| v * v).sum::<f64>().sqrt();
                for v in gq.iter_mut() {
                    *v /= norm;
                }
            }
            gammas.push(g);
            let c = match control {
                HourglassControl::Linear => 0.0,
                HourglassControl::Stiffening { amplitude } => {
                    1.0 / (4.0 * h_e * h_e * amplitude * amplitude)
                }
            };
            coefficients.push((modulus * h_e, c));
            sizes.push(h_e);
        }
        Ok(Self {
            gammas,
            coefficients,
            sizes,
        })
    }

    /// The displacement `x - X` of element `e`, per component and node.
    fn displacement(mesh: &Mesh, e: usize, state: &[f64]) -> [[f64; 8]; 3] {
        let x = mesh.gather::<8>(e, state);
        let x0 = mesh.gather::<8>(e, mesh.reference_state());
        std::array::from_fn(|i| std::array::from_fn(|a| x[i][a] - x0[i][a]))
    }

    /// The largest mode amplitude `eps_q = |r_q| / (sqrt(2) h_e)` over the elements and modes,
    /// with its element (a diagnostic: about `1 - J` at the worst corner of a one-mode element).
    pub fn max_amplitude(&self, mesh: &Mesh, state: &[f64]) -> (f64, usize) {
        let mut worst = (0.0, 0);
        for (e, (g, &h_e)) in self.gammas.iter().zip(&self.sizes).enumerate() {
            let r = modes(g, &Self::displacement(mesh, e, state));
            for rq in &r {
                let eps = rq.iter().map(|v| v * v).sum::<f64>().sqrt() / (2f64.sqrt() * h_e);
                if eps > worst.0 {
                    worst = (eps, e);
                }
            }
        }
        worst
    }

    /// `out += dW/de` (global, `n_dofs`).
    pub fn add_forces(&self, mesh: &Mesh, state: &[f64], out: &mut [f64]) {
        for (e, (g, &(gh, c))) in self.gammas.iter().zip(&self.coefficients).enumerate() {
            let r = modes(g, &Self::displacement(mesh, e, state));
            for (gq, rq) in g.iter().zip(&r) {
                let s = gh * (1.0 + 2.0 * c * rq.iter().map(|v| v * v).sum::<f64>());
                for (i, ri) in rq.iter().enumerate() {
                    for a in 0..8 {
                        out[mesh.dof(e, a, i)] += s * ri * gq[a];
                    }
                }
            }
        }
    }

    /// The hourglass energy `sum_e W_e`.
    pub fn energy(&self, mesh: &Mesh, state: &[f64]) -> f64 {
        let mut w = 0.0;
        for (e, (g, &(gh, c))) in self.gammas.iter().zip(&self.coefficients).enumerate() {
            for rq in modes(g, &Self::displacement(mesh, e, state)) {
                let r2: f64 = rq.iter().map(|v| v * v).sum();
                w += 0.5 * gh * (r2 + c * r2 * r2);
            }
        }
        w
    }

    /// `out += scale * K_hg(e)` in the model's pattern (the Hessian of the energy at `state`).
    pub fn add_stiffness(
        &self,
        mesh: &Mesh,
        state: &[f64],
        pattern: &BlockPattern,
        scale: f64,
        out: &mut CscMatrix,
    ) {
        let npe = 8;
        let dpn = mesh.dofs_per_node();
        for (e, (g, &(gh, c))) in self.gammas.iter().zip(&self.coefficients).enumerate() {
            let r = modes(g, &Self::displacement(mesh, e, state));
            // the 3x3 blocks per mode: gh ((1 + 2 c |r|^2) I + 4 c r r^T)
            let blocks: [[[f64; 3]; 3]; 4] = std::array::from_fn(|q| {
                let rq = r[q];
                let d = 1.0 + 2.0 * c * rq.iter().map(|v| v * v).sum::<f64>();
                std::array::from_fn(|i| {
                    std::array::from_fn(|k| {
                        gh * (if i == k { d } else { 0.0 } + 4.0 * c * rq[i] * rq[k])
                    })
                })
            });
            let nodes = mesh.element_nodes(e);
            let ranks = &pattern.ranks[e * npe * npe..(e + 1) * npe * npe];
            for b in 0..8 {
                for a in 0..8 {
                    let rank = ranks[a * npe + b];
                    for k in 0..3 {
                        let col = nodes[b] * dpn + k;
                        for i in 0..3 {
                            if c == 0.0 && i != k {
                                continue;
                            }
                            let kab: f64 =
                                (0..4).map(|q| g[q][a] * g[q][b] * blocks[q][i][k]).sum();
                            out.values[pattern.pos(col, rank, i)] += scale * kab;
                        }
                    }
                }
            }
        }
    }
}
