//! The locking-free volumetric option of the Newtonian fluid (issue 10 item 2): an element-level
//! discontinuous pressure, condensed (perturbed-Lagrangian mixed u/p form).
//!
//! ## Formulation
//! Per element a pressure space `P = span{phi_i}`: P0 = {1} (mean dilatation),
//! P1 = {1, X - Xc, Y - Yc, Z - Zc} (reference coordinates relative to the element's volume
//! centroid: translation-invariant, so one basis per deduplicated geometry; the default
//! `"mixed"`), or the complete quadratics / cubics P2 / P3 (10 / 20 functions). The basis is stored
//! orthonormal in the element's `L2(dV)` inner product (`phi = L^-1 N_p`, `L L^T = M_p =
//! int N_p N_p^T dV`), so `M_p^-1` disappears from every formula below. The perturbed Lagrangian
//! `int p (J - 1) - p^2 / (2k) dV` with p in P, the pressure eliminated element by element, gives
//! the volumetric energy
//! ```text
//! W = k/2 int (Pi (J - 1))^2 dV = k/2 |g|^2,    g_i = int phi_i (J - 1) dV
//! ```
//! (Pi the L2 projection onto P), whose gradient and Hessian are
//! ```text
//! Q = int ptil dJ/de dV,                   ptil(X) = k phi(X) . g   (fluid pressure p = -ptil)
//! K = int ptil d2J/de2 dV + k G^T G,       G_i = int phi_i cof(F) : dF/de dV
//! ```
//! with `dJ/dF = cof F = J F^-T` and `d2J/dF_ij dF_kl = J (H_ij H_kl - H_il H_kj)`, `H = F^-T`:
//! the penalty's `k (J - 1)` at each point is replaced by its projection `ptil`, and the
//! penalty's rank-one-per-point `k J^2 H (x) H` by the rank-`n_p` element term `k G^T G`. That is
//! what removes the locking: the penalty constrains `J = 1` at each of the 64 points of a brick,
//! the mixed form only `n_p` (1 or 4) moments of it per element. Symmetric, element-local. The
//! viscous (deviatoric, rate) stress stays pointwise as in the penalty model; the damping matrix
//! (`dQ/de'`) does not involve the pressure and is the penalty model's.
//!
//! ## Stabilization
//! Measured (examples/locking_study.rs): the bare mixed form (every P0 ... P3 space) leaves the
//! hydrostatic state of the open tank unstable: the pressure's geometric term `int ptil d2J`
//! acts on the part of `J - 1` outside the pressure space, which nothing else controls (2^3
//! bricks, P1: 64 modes with omega^2 < 0, down to -123 s^-2). So the part outside is penalized
//! pointwise with a modulus `k_s` far below k (`pressure_stabilization`, capped at k):
//! ```text
//! W = (k - k_s)/2 |g|^2 + k_s/2 int (J - 1)^2 dV,   ptil = (k - k_s) phi . g + k_s (J - 1)
//! K += int k_s J^2 H (x) H dV                      (the penalty's rank-one term at k_s)
//! ```
//! i.e. the penalty at `k_s` plus the mixed form at `k - k_s`: the locking stays at the level of
//! the penalty at `k_s` whatever k, while k enforces the volume. `k_s = k` is the penalty.
//! Measured with the default k_s = 1e6 and P1 (4^3 / 6^3 bricks, free sloshing): omega_1 within
//! +0.48..0.50% / +0.07..0.09% of potential flow for k = 1e6 ... 1e9, where the plain penalty
//! wanders between -1.9% and +2.8%; a few weakly unstable modes remain (omega^2 >= -0.064 s^-2,
//! ~ -6e4 / k_s), against -12 s^-2 for P0 at the same k_s (so P1 is the default).
//!
//! A homogeneous deformation (J constant) is projected exactly (constants lie in P), so there the
//! mixed energy equals the penalty's; P1 represents the hydrostatic pressure `rho g (h - X3)`
//! exactly.
//!
//! The kernels follow [`crate::kernel`]: F at every point first (vectorized), then the
//! projection (a pass over the points for J), then the stresses; the tangent reuses the general
//! (all blocks) kernel with per-point coefficients and adds the dense rank-`n_p` update.

use crate::error::{AncfError, Result};
use crate::geometry::ElementGeometry;
use crate::geometry::GeometryCache;
use crate::kernel::{
    accumulate_stresses, all_gradients, general_tangent_body, point_matrix, tangent_body, Stresses,
    Workspace,
};
use crate::material::{NewtonianFluid, PressureSpace, Tangent9, TangentTerms};
use crate::mesh::Mesh;
use multiversion::multiversion;
use nalgebra::{DMatrix, Matrix3};

/// Largest pressure space (P3).
pub const MAX_NP: usize = 20;

/// The exponents of the monomials of total degree <= d (the raw basis, in X - Xc).
fn monomials(d: usize) -> Vec<[usize; 3]> {
    let mut out = Vec::new();
    for total in 0..=d {
        for a in (0..=total).rev() {
            for b in (0..=total - a).rev() {
                out.push([a, b, total - a - b]);
            }
        }
    }
    out
}

/// The orthonormal pressure basis of one element geometry at its quadrature points.
#[derive(Debug, Clone)]
pub struct PressureBasis {
    /// Dimension of the pressure space (1, 4, 10 or 20).
    pub np: usize,
    /// `phi[q * np + i]`: basis function i at point q, `sum_q wdet_q phi_qi phi_qj = d_ij`.
    pub phi: Vec<f64>,
    /// The raw monomials' exponents, the element's volume centroid and size (the raw basis is
    /// `prod_d ((X_d - Xc_d) / size)^mono[i][d]`), and the Cholesky factor L of their Gram
    /// matrix (`phi = L^-1 raw`): what [`PressureBasis::at_reference_point`] needs.
    mono: Vec<[usize; 3]>,
    xc: [f64; 3],
    size: f64,
    l: DMatrix<f64>,
}

impl PressureBasis {
    #[inline]
    fn at(&self, q: usize) -> &[f64] {
        &self.phi[q * self.np..(q + 1) * self.np]
    }

    /// The basis functions at the reference position `x` of the element this basis was built
    /// on, translated by `shift` (the deduplicated geometries share a basis: another element
    /// of the same geometry evaluates at `x - its centroid + this one's`, see
    /// [`Model::point_pressure`](crate::Model::point_pressure)).
    pub(crate) fn at_reference_point(&self, x: [f64; 3]) -> Vec<f64> {
        let raw = nalgebra::DVector::from_fn(self.np, |i, _| {
            (0..3)
                .map(|d| ((x[d] - self.xc[d]) / self.size).powi(self.mono[i][d] as i32))
                .product::<f64>()
        });
        self.l
            .solve_lower_triangular(&raw)
            .map(|y| y.as_slice().to_vec())
            .unwrap_or_else(|| vec![f64::NAN; self.np])
    }

    /// The volume centroid of the element the basis was built on.
    pub(crate) fn centroid(&self) -> [f64; 3] {
        self.xc
    }
}

/// The reference positions of the quadrature points of element `e` (geometry `geo`),
/// `X_q = sum_a N_a(q) X_a`.
pub(crate) fn reference_points(mesh: &Mesh, geo: &ElementGeometry, e: usize) -> Vec<[f64; 3]> {
    let (e_o, nf) = (mesh.reference_state(), geo.nf);
    (0..geo.nq)
        .map(|q| {
            std::array::from_fn(|i| {
                (0..nf)
                    .map(|a| geo.n[q * nf + a] * e_o[mesh.dof(e, a, i)])
                    .sum()
            })
        })
        .collect()
}

/// The volume centroid of an element from its quadrature points' reference positions `xq`.
pub(crate) fn centroid(geo: &ElementGeometry, xq: &[[f64; 3]]) -> [f64; 3] {
    std::array::from_fn(|i| (0..geo.nq).map(|q| geo.wdet[q] * xq[q][i]).sum::<f64>() / geo.volume)
}

/// The pressure bases of every geometry of `geometry` (indexed like `geometry.geoms`).
pub fn pressure_bases(
    mesh: &Mesh,
    geometry: &GeometryCache,
    space: PressureSpace,
) -> Result<Vec<PressureBasis>> {
    let mut first = vec![usize::MAX; geometry.geoms.len()];
    for (e, &id) in geometry.of_element.iter().enumerate() {
        if first[id as usize] == usize::MAX {
            first[id as usize] = e;
        }
    }
    geometry
        .geoms
        .iter()
        .zip(&first)
        .map(|(geo, &e)| {
            let nq = geo.nq;
            let xq = reference_points(mesh, geo, e);
            let xc = centroid(geo, &xq);
            let mono = monomials(space.degree());
            let np = mono.len();
            // scaled by the element size so the Gram matrix stays well conditioned
            let size = geo.volume.cbrt();
            let raw = |q: usize, i: usize| {
                (0..3)
                    .map(|d| ((xq[q][d] - xc[d]) / size).powi(mono[i][d] as i32))
                    .product::<f64>()
            };
            let gram = DMatrix::from_fn(np, np, |i, j| {
                (0..nq).map(|q| geo.wdet[q] * raw(q, i) * raw(q, j)).sum()
            });
            let chol = gram.cholesky().ok_or_else(|| {
                AncfError::mesh(format!(
                    "element {e}: the pressure space's Gram matrix is singular (degenerate element or quadrature rule)"
                ))
            })?;
            let l = chol.l();
            let mut phi = vec![0.0; nq * np];
            for q in 0..nq {
                let rhs = nalgebra::DVector::from_fn(np, |i, _| raw(q, i));
                let y = l.solve_lower_triangular(&rhs).ok_or_else(|| {
                    AncfError::mesh(format!("element {e}: singular pressure basis"))
                })?;
                phi[q * np..(q + 1) * np].copy_from_slice(y.as_slice());
            }
            Ok(PressureBasis {
                np,
                phi,
                mono,
                xc,
                size,
                l: l.clone_owned(),
            })
        })
        .collect()
}

/// `g = int phi (J - 1) dV` from the deformation gradients in `ws.f`, and `ws.pt[q] = ptil_q =
/// k phi_q . g`. None when J <= 0 somewhere (inverted element).
#[inline(always)]
fn project(
    geo: &ElementGeometry,
    basis: &PressureBasis,
    moduli: (f64, f64),
    ws: &mut Workspace,
) -> Option<Projection> {
    let (nq, nqp, np) = (geo.nq, geo.nq_pad, basis.np);
    let (km, ks) = moduli;
    if ws.pt.len() < nq {
        ws.pt.resize(nq, 0.0);
    }
    let mut g = [0.0; MAX_NP];
    let mut pointwise = 0.0;
    for q in 0..nq {
        let j = point_matrix(&ws.f, nqp, q).determinant();
        if !(j > 0.0) {
            return None;
        }
        let c = geo.wdet[q] * (j - 1.0);
        pointwise += c * (j - 1.0);
        for (gi, phi) in g.iter_mut().zip(basis.at(q)) {
            *gi += c * phi;
        }
        ws.pt[q] = ks * (j - 1.0);
    }
    for q in 0..nq {
        let phi = basis.at(q);
        ws.pt[q] += km * (0..np).map(|i| phi[i] * g[i]).sum::<f64>();
    }
    let energy = 0.5 * km * g[..np].iter().map(|v| v * v).sum::<f64>() + 0.5 * ks * pointwise;
    Some(Projection { energy })
}

/// What the projection pass returns besides the per-point pressures.
struct Projection {
    /// The element's volumetric energy.
    energy: f64,
}

/// What reading the mixed form's pressure at one material point of one element takes:
/// `p = -((k - k_s) phi(X) . g + k_s (J - 1))` with `g_i = sum_q wdet_q phi_qi (J_q - 1)` over
/// the element's quadrature points. The scene's pressure probe holds one under
/// `incompressibility = "mixed"`, so it reads the law's pressure, not the pointwise `-k (J - 1)`
/// (which, at a large k, is the locking noise the mixed form removes).
#[derive(Debug, Clone, PartialEq)]
pub struct MixedPointPressure {
    /// The element parameters of the quadrature points, and `w_q det J_o` there.
    points: Vec<[f64; 3]>,
    wdet: Vec<f64>,
    /// The orthonormal basis at the points (`nq * np`) and at the probe point (`np`).
    phi: Vec<f64>,
    phi_x: Vec<f64>,
    /// `k - k_s` and `k_s`.
    km: f64,
    ks: f64,
}

impl MixedPointPressure {
    /// For the point with reference position `x` of an element whose quadrature points are
    /// `points` (weights `wdet`) and reference volume centroid `centroid`, with the pressure
    /// basis of its geometry.
    pub(crate) fn new(
        basis: &PressureBasis,
        points: &[[f64; 3]],
        wdet: &[f64],
        centroid: [f64; 3],
        x: [f64; 3],
        fluid: &NewtonianFluid,
    ) -> Self {
        // the basis was built on another element of the same geometry: shift by the centroids
        let xc = basis.centroid();
        let phi_x = basis.at_reference_point(std::array::from_fn(|d| x[d] - centroid[d] + xc[d]));
        let (km, ks) = moduli(fluid);
        Self {
            points: points.to_vec(),
            wdet: wdet.to_vec(),
            phi: basis.phi.clone(),
            phi_x,
            km,
            ks,
        }
    }

    /// The pressure at the state `e` (mesh coordinates), with `j = det F` at the point.
    pub fn pressure(&self, mesh: &Mesh, element: usize, e: &[f64], j: f64) -> Result<f64> {
        let np = self.phi_x.len();
        let mut g = [0.0; MAX_NP];
        for (q, (&xi, &w)) in self.points.iter().zip(&self.wdet).enumerate() {
            let jq = mesh.evaluate(element, xi, e)?.1.determinant();
            for (gi, phi) in g.iter_mut().zip(&self.phi[q * np..(q + 1) * np]) {
                *gi += w * (jq - 1.0) * phi;
            }
        }
        let projected: f64 = self.phi_x.iter().zip(&g).map(|(a, b)| a * b).sum();
        Ok(-(self.km * projected + self.ks * (j - 1.0)))
    }
}

/// `(k - k_s, k_s)`: the moduli of the projected and of the pointwise parts (module docs,
/// "Stabilization").
#[inline]
fn moduli(fluid: &NewtonianFluid) -> (f64, f64) {
    let ks = fluid.pressure_stabilization.min(fluid.bulk_modulus);
    (fluid.bulk_modulus - ks, ks)
}

/// Internal force of one element of a mixed fluid (`out[i][a]`): the viscous stress pointwise
/// plus `ptil cof F`. NaN when an element is inverted (the model reports it).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_forces_mixed<const NF: usize>(
    geo: &ElementGeometry,
    basis: &PressureBasis,
    x: &[[f64; NF]; 3],
    v: Option<&[[f64; NF]; 3]>,
    fluid: &NewtonianFluid,
    ws: &mut Workspace,
    out: &mut [[f64; NF]; 3],
) {
    let (nq, nqp) = (geo.nq, geo.nq_pad);
    ws.fit(NF, nq, nqp);
    all_gradients(geo, x, &mut ws.f);
    if project(geo, basis, moduli(fluid), ws).is_none() {
        *out = [[f64::NAN; NF]; 3];
        return;
    }
    if let Some(v) = v {
        all_gradients(geo, v, &mut ws.fd);
    }
    // ptil cof F + the viscous stress at all points at once (kernel/fluid.rs)
    let m = fluid.moduli();
    let fd = v.map(|_| &ws.fd[..]);
    crate::kernel::fluid::first_pk(&ws.f, fd, nqp, m, Some(&ws.pt[..nq]), &mut ws.p);
    accumulate_stresses(geo, &Stresses::Points(&ws.p, nqp), out);
}

/// Tangent stiffness `dQ/de` (at fixed e') of one element of a mixed fluid, every block, plane
/// layout `planes[((3 i + k) * NF + a) * NF + b]` (as [`crate::kernel::element_tangent_general`]).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_tangent_mixed<const NF: usize>(
    geo: &ElementGeometry,
    basis: &PressureBasis,
    x: &[[f64; NF]; 3],
    v: Option<&[[f64; NF]; 3]>,
    fluid: &NewtonianFluid,
    ws: &mut Workspace,
    planes: &mut [f64],
) {
    let (k, ks) = moduli(fluid);
    if !pressure_rows::<NF>(geo, basis, x, (k, ks), ws) {
        planes[..9 * NF * NF].fill(f64::NAN);
        return;
    }
    // the pointwise part: viscous stiffness + ptil d2J/dF2 (the buffer of ptil moves out of
    // the workspace for the duration, so the general body can borrow the workspace)
    let pt = std::mem::take(&mut ws.pt);
    let tangent_at = |q: usize, f: &Matrix3<f64>, fd: &Matrix3<f64>| {
        let mut t = second_derivative_of_j(f, pt[q], ks);
        if v.is_some() {
            t += fluid.viscous_stiffness_tangent(f, fd);
        }
        t
    };
    if NF.is_multiple_of(8) {
        general_tangent_body::<NF, 8>(geo, x, v, tangent_at, ws, planes);
    } else {
        general_tangent_body::<NF, 4>(geo, x, v, tangent_at, ws, planes);
    }
    ws.pt = pt;
    add_projected::<NF>(basis.np, k, ws, planes);
}

/// [`element_tangent_mixed`] at rest (`F' = 0`: no viscous stiffness), which is symmetric:
/// the structured kernel (blocks a <= b, the SIMD planes) with the point terms of `ptil
/// d2J/dF2 + k_s dJ/dF (x) dJ/dF`, `c1 = ptil J + k_s J^2`, `c2 = -ptil J`, `L = F^-T`, plus `k
/// G^T G`. Same layout; the blocks b < a are not all filled (a symmetric scatter mirrors them).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_tangent_mixed_at_rest<const NF: usize>(
    geo: &ElementGeometry,
    basis: &PressureBasis,
    x: &[[f64; NF]; 3],
    fluid: &NewtonianFluid,
    ws: &mut Workspace,
    planes: &mut [f64],
) {
    let (k, ks) = moduli(fluid);
    if !pressure_rows::<NF>(geo, basis, x, (k, ks), ws) {
        planes[..9 * NF * NF].fill(f64::NAN);
        return;
    }
    let pt = std::mem::take(&mut ws.pt);
    let terms = |q: usize, f: &Matrix3<f64>, _: &Matrix3<f64>| {
        let j = f.determinant();
        let h = f
            .try_inverse()
            .map_or(Matrix3::repeat(f64::NAN), |fi| fi.transpose());
        TangentTerms {
            c1: pt[q] * j + ks * j * j,
            c2: -pt[q] * j,
            l: h,
            ab: None,
            sg: Matrix3::zeros(),
        }
    };
    tangent_body::<NF>(
        geo,
        x,
        None,
        terms,
        crate::kernel::simd::level(),
        ws,
        planes,
    );
    ws.pt = pt;
    add_projected::<NF>(basis.np, k, ws, planes);
}

/// F at the points into `ws.f`, the projected pressures `ws.pt` and the rows `G_i[m][a] =
/// sum_q wdet phi_qi (cof F_q g_a)_m` into `ws.gr[(i * 3 + m) * NF + a]`; false for an inverted
/// element.
#[inline(always)]
fn pressure_rows<const NF: usize>(
    geo: &ElementGeometry,
    basis: &PressureBasis,
    x: &[[f64; NF]; 3],
    moduli: (f64, f64),
    ws: &mut Workspace,
) -> bool {
    let (nq, nqp, np) = (geo.nq, geo.nq_pad, basis.np);
    ws.fit(NF, nq, nqp);
    all_gradients(geo, x, &mut ws.f);
    if project(geo, basis, moduli, ws).is_none() {
        return false;
    }
    if ws.gr.len() < 3 * MAX_NP * NF {
        ws.gr.resize(3 * MAX_NP * NF, 0.0);
    }
    let gr = &mut ws.gr[..3 * np * NF];
    gr.fill(0.0);
    for q in 0..nq {
        let cof = cofactor(&point_matrix(&ws.f, nqp, q));
        let g: [&[f64]; 3] = [0, 1, 2].map(|j| &geo.g[(q * 3 + j) * NF..][..NF]);
        let phi = basis.at(q);
        for m in 0..3 {
            let (c0, c1, c2) = (cof[(m, 0)], cof[(m, 1)], cof[(m, 2)]);
            for i in 0..np {
                let w = geo.wdet[q] * phi[i];
                let row = &mut gr[(i * 3 + m) * NF..][..NF];
                for a in 0..NF {
                    row[a] += w * (c0 * g[0][a] + c1 * g[1][a] + c2 * g[2][a]);
                }
            }
        }
    }
    true
}

/// `planes += k G^T G` (the rows of [`pressure_rows`]).
#[inline(always)]
fn add_projected<const NF: usize>(np: usize, k: f64, ws: &Workspace, planes: &mut [f64]) {
    let gr = &ws.gr[..3 * np * NF];
    for m in 0..3 {
        for n in 0..3 {
            for a in 0..NF {
                let plane = &mut planes[((3 * m + n) * NF + a) * NF..][..NF];
                for i in 0..np {
                    let ga = k * gr[(i * 3 + m) * NF + a];
                    let gb = &gr[(i * 3 + n) * NF..][..NF];
                    for b in 0..NF {
                        plane[b] += ga * gb[b];
                    }
                }
            }
        }
    }
}

/// Volumetric (stored) energy of one element of a mixed fluid, `k/2 |g|^2` (+inf when an
/// element is inverted). The viscous stress stores no energy. (Multiversioned like the other
/// kernels: `all_gradients` uses `mul_add`, a library call without the FMA target feature.)
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_energy_mixed<const NF: usize>(
    geo: &ElementGeometry,
    basis: &PressureBasis,
    x: &[[f64; NF]; 3],
    fluid: &NewtonianFluid,
    ws: &mut Workspace,
) -> f64 {
    ws.fit(NF, geo.nq, geo.nq_pad);
    all_gradients(geo, x, &mut ws.f);
    match project(geo, basis, moduli(fluid), ws) {
        Some(p) => p.energy,
        None => f64::INFINITY,
    }
}

/// The fluid pressure `p = -ptil` at the element's quadrature points (NaN if inverted).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_pressures_mixed<const NF: usize>(
    geo: &ElementGeometry,
    basis: &PressureBasis,
    x: &[[f64; NF]; 3],
    fluid: &NewtonianFluid,
    ws: &mut Workspace,
    out: &mut [f64],
) {
    ws.fit(NF, geo.nq, geo.nq_pad);
    all_gradients(geo, x, &mut ws.f);
    match project(geo, basis, moduli(fluid), ws) {
        Some(_) => {
            for q in 0..geo.nq {
                out[q] = -ws.pt[q];
            }
        }
        None => out[..geo.nq].fill(f64::NAN),
    }
}

/// `cof F = J F^-T` (no inverse needed: the adjugate transposed).
#[inline(always)]
fn cofactor(f: &Matrix3<f64>) -> Matrix3<f64> {
    let c0 = f.column(1).cross(&f.column(2));
    let c1 = f.column(2).cross(&f.column(0));
    let c2 = f.column(0).cross(&f.column(1));
    // (cof F)_ij = dJ/dF_ij: row i of cof is the i-th components of the three cross products
    Matrix3::from_columns(&[c0, c1, c2])
}

/// `p d2J/dF_ij dF_kl + ks dJ/dF_ij dJ/dF_kl = p J (H_ij H_kl - H_il H_kj) + ks J^2 H_ij H_kl`,
/// `H = F^-T`, rows `3 i + j`, columns `3 k + l`.
#[inline(always)]
fn second_derivative_of_j(f: &Matrix3<f64>, p: f64, ks: f64) -> Tangent9 {
    let j = f.determinant();
    let h = match f.try_inverse() {
        Some(fi) => fi.transpose(),
        None => return Tangent9::repeat(f64::NAN),
    };
    let (c, cs) = (p * j, ks * j * j);
    Tangent9::from_fn(|r, s| {
        let (i, jj, kk, l) = (r / 3, r % 3, s / 3, s % 3);
        (c + cs) * h[(i, jj)] * h[(kk, l)] - c * h[(i, l)] * h[(kk, jj)]
    })
}
