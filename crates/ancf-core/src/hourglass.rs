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
//! ## The stiffening control (issue 21, `hourglass = "stiffening"`)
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
//!
//! ## The corner barrier (`hourglass = "barrier"`, the default)
//! The quartic term acts at every amplitude: on the sloshing cube the coarse mesh's elements
//! carry hourglass content wherever the slosh is strong (J_min ~ 0.77 at 2 s), where `eps_0 =
//! 0.1` already makes the control about 10x stiffer than the linear one, which costs accuracy
//! (the 6^3 / 12^3 ladder: 66 / 20 % against 48 / 15 % with the linear law). And an amplitude
//! measured on the reference shape does not see what folds an element: a corner inverts at a
//! small mode amplitude once the element is flattened by the (isochoric, affine) flow; a
//! threshold on `|r_q|` (linear below eps_t = 0.25, steep above) let the 12^3 slosh fold the
//! free-surface corner element at t = 4.6 s, from J_min = 0.50 to -0.45 in 0.1 s.
//!
//! The barrier keeps the linear control and adds a term in the **current** corner Jacobians
//! `J_c = det F(xi_c)` (the trilinear map's `F = dx/dX` at the 8 corners, `F = sum_a x_a (x)
//! grad_X N_a(xi_c)`): zero while every corner of an element is above the onset `J_t`, so the
//! flow runs exactly as with the linear control, and growing without bound as a corner goes
//! to zero, so no accepted state has an inverted corner:
//!
//! `W_e = kappa V_e / 8 sum_c beta(J_c)`,  `beta(J) = u^3 / (J J_t^2)` for `u = J_t - J > 0`,
//! else 0,
//!
//! `beta' = -u^2 (2 J + J_t) / (J_t^2 J^2)`, `beta'' = 6 u / (J_t^2 J) + 2 u^2 (2 J + J_t) /
//! (J_t^2 J^3)` (C2 at the onset; `beta'' > 0` on `0 < J < J_t`), with `kappa = 10 G_hg` (the
//! same modulus scale as the control) and `J_t = 1 - eps_t`, `eps_t = hourglass_amplitude`
//! (default 0.5). With `f_j` the columns of F, `dJ/dF = [f_2 x f_3, f_3 x f_1, f_1 x f_2]`
//! (the cofactor, no inverse), `dJ_c/dx_a = cof(F) g_a` (`g_a = grad_X N_a(xi_c)`) and
//! `d2J_c/dx_a dx_b = -[F (g_a x g_b)]_x` (the cross-product matrix), so
//!
//! `f_a = kappa V_e / 8 sum_c beta' cof(F) g_a`,
//! `K_ab = kappa V_e / 8 sum_c (beta'' (cof(F) g_a)(cof(F) g_b)^T - beta' [F (g_a x g_b)]_x)`.
//!
//! At `J_c <= 0` the energy and the forces are NaN: the Newton iteration rejects the step and
//! the step-size control retries a smaller one, which the barrier's growing force keeps on the
//! untangled side.

use crate::constraint::curvature::shape_derivatives_x;
use crate::element::ElementKind;
use crate::error::{AncfError, Result};
use crate::material::HourglassControl;
use crate::mesh::Mesh;
use crate::sparse::BlockPattern;
use nalgebra::{Matrix3, Vector3};

/// The corner barrier's modulus `kappa` relative to the control's `G_hg`.
pub const BARRIER_FACTOR: f64 = 10.0;

/// The corner-Jacobian barrier of [`HourglassControl::Barrier`] (see the module docs).
#[derive(Debug, Clone)]
struct Barrier {
    /// The onset `J_t`.
    onset: f64,
    /// `kappa V_e / 8` per element.
    weights: Vec<f64>,
    /// `grad_X N_a(xi_c)` per element, corner c and node a.
    grads: Vec<[[Vector3<f64>; 8]; 8]>,
}

/// `(beta, beta', beta'')` at `j` for the onset `jt` (NaN at `j <= 0`).
fn beta(j: f64, jt: f64) -> (f64, f64, f64) {
    if j >= jt {
        return (0.0, 0.0, 0.0);
    }
    if j <= 0.0 {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let u = jt - j;
    let a = jt * jt;
    (
        u * u * u / (j * a),
        -u * u * (2.0 * j + jt) / (a * j * j),
        6.0 * u / (a * j) + 2.0 * u * u * (2.0 * j + jt) / (a * j * j * j),
    )
}

/// The cross-product matrix `[w]_x` (`[w]_x v = w x v`).
fn cross_matrix(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w[2], w[1], w[2], 0.0, -w[0], -w[1], w[0], 0.0)
}

impl Barrier {
    /// `F` at corner `c` of element `e` from its nodal positions `x` (per component and node).
    fn corner_f(&self, e: usize, c: usize, x: &[[f64; 8]; 3]) -> Matrix3<f64> {
        let g = &self.grads[e][c];
        Matrix3::from_fn(|i, j| (0..8).map(|a| x[i][a] * g[a][j]).sum())
    }

    /// The cofactor `dJ/dF` by the columns' cross products.
    fn cofactor(f: &Matrix3<f64>) -> Matrix3<f64> {
        let (f1, f2, f3) = (f.column(0), f.column(1), f.column(2));
        Matrix3::from_columns(&[f2.cross(&f3), f3.cross(&f1), f1.cross(&f2)])
    }

    /// Calls `each(c, J_c, F_c)` for the corners of element `e` below the onset.
    fn active(
        &self,
        mesh: &Mesh,
        e: usize,
        state: &[f64],
        mut each: impl FnMut(usize, f64, &Matrix3<f64>),
    ) {
        let x = mesh.gather::<8>(e, state);
        for c in 0..8 {
            let f = self.corner_f(e, c, &x);
            let j = f.determinant();
            if !(j >= self.onset) {
                each(c, j, &f);
            }
        }
    }
}

/// The hourglass control of one hex8 mesh: per element the four unit vectors
/// `gamma_q / |gamma_q|`, the modulus `G_hg h_e` and the quartic coefficient `c_e`.
#[derive(Debug, Clone)]
pub struct Hourglass {
    gammas: Vec<[[f64; 8]; 4]>,
    /// `(G_hg h_e, c_e)` per element (`c_e = 0` for the linear law).
    coefficients: Vec<(f64, f64)>,
    /// `h_e = V_e^(1/3)` per element.
    sizes: Vec<f64>,
    /// The corner barrier ([`HourglassControl::Barrier`] only).
    barrier: Option<Barrier>,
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
        let mut barrier = match control {
            HourglassControl::Barrier { amplitude } => Some(Barrier {
                onset: 1.0 - amplitude,
                weights: Vec::with_capacity(mesh.n_elements()),
                grads: Vec::with_capacity(mesh.n_elements()),
            }),
            _ => None,
        };
        for e in 0..mesh.n_elements() {
            if let Some(bar) = barrier.as_mut() {
                bar.weights.push(BARRIER_FACTOR * modulus * volume(e) / 8.0);
                let mut grads = [[Vector3::zeros(); 8]; 8];
                for (c, gc) in grads.iter_mut().enumerate() {
                    let (_, b, _) = shape_derivatives_x(mesh, e, el.node_param(c))?;
                    gc.copy_from_slice(&b[..8]);
                }
                bar.grads.push(grads);
            }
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
                HourglassControl::Linear | HourglassControl::Barrier { .. } => 0.0,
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
            barrier,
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
        if let Some(bar) = &self.barrier {
            for e in 0..self.gammas.len() {
                bar.active(mesh, e, state, |c, j, f| {
                    let s = bar.weights[e] * beta(j, bar.onset).1;
                    let cof = Barrier::cofactor(f);
                    for a in 0..8 {
                        let d = cof * bar.grads[e][c][a];
                        for i in 0..3 {
                            out[mesh.dof(e, a, i)] += s * d[i];
                        }
                    }
                });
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
        if let Some(bar) = &self.barrier {
            for e in 0..self.gammas.len() {
                bar.active(mesh, e, state, |_, j, _| {
                    w += bar.weights[e] * beta(j, bar.onset).0;
                });
            }
        }
        w
    }

    /// `values += scale * K_hg(e)`, `values` those of a matrix in the part's pattern (the Hessian
    /// of the energy at `state`).
    pub fn add_stiffness(
        &self,
        mesh: &Mesh,
        state: &[f64],
        pattern: &BlockPattern,
        scale: f64,
        values: &mut [f64],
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
                            values[pattern.pos(col, rank, i)] += scale * kab;
                        }
                    }
                }
            }
            if let Some(bar) = &self.barrier {
                bar.active(mesh, e, state, |c, j, f| {
                    let (_, d1, d2) = beta(j, bar.onset);
                    let w = scale * bar.weights[e];
                    let cof = Barrier::cofactor(f);
                    let g = &bar.grads[e][c];
                    let dj: [Vector3<f64>; 8] = std::array::from_fn(|a| cof * g[a]);
                    for b in 0..8 {
                        for a in 0..8 {
                            let rank = ranks[a * npe + b];
                            let h = cross_matrix(&(f * g[a].cross(&g[b])));
                            let kab = (dj[a] * dj[b].transpose()) * (w * d2) - h * (w * d1);
                            for k in 0..3 {
                                let col = nodes[b] * dpn + k;
                                for i in 0..3 {
                                    values[pattern.pos(col, rank, i)] += kab[(i, k)];
                                }
                            }
                        }
                    }
                });
            }
        }
    }
}
