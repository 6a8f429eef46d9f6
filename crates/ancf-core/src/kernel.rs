//! Element integrals (internal force, structured tangent, strain energy) with caller-owned
//! workspaces: no allocation inside the kernels.
//!
//! With the nodal vectors `x[i][a]` of an element and the precomputed `g_a` at point q:
//! - `F = sum_a x_a (x) g_a`, computed for 8 points at once (vectorized over points);
//! - internal force `f_a = sum_q w_q det J_o P_q g_a` with `P = F S` (vectorized over a);
//! - tangent, 3x3 block (a, b), see [`crate::material`]:
//!   `K_ab = c1 u_a u_b^T + c2 u_b u_a^T + (g_a.A g_b) B + (g_a.Sg g_b) I`, `u = L g`.
//!
//! ## Where the time goes (96-DOF brick, 4x4x4 points)
//! Forces, per point: F 9 x 32 multiply-adds (vectorized over 8 points), the material law
//! (scalar, ~100 flops for SVK; the Newtonian fluid's vectorized over the points,
//! `kernel/fluid.rs`), P g_a 9 x 32 multiply-adds (vectorized over a).
//! Tangent: the planes `K_ik[a][b]` (i, k spatial) are accumulated for a block of b's at a time
//! with the sum over the quadrature points innermost, in explicit SIMD per CPU (the `simd`
//! submodule: AVX-512, AVX2 + FMA, a portable scalar body; picked at run time, same bits on
//! every one). The c1/c2 planes are accumulated as their diagonal, symmetric sums and
//! antisymmetric differences (the 21-multiply-add form, the submodule's docs): 27 fused
//! operations per (a, b lane, q) where the plain form took 36, about 80 (a, block of 8 b's) pairs
//! x 64 points x 27 = 138k vector operations per element for the upper triangle (a <= b; the
//! lower follows from symmetry). The per-(q, a) scalars are laid out a-major
//! (`sc[(a ROWS + r) nq_pad + q]`) and the b lanes block-major (`g_b`, `u_b` of a block together
//! for every q), so that the loop reads memory in order; with the former q-major layout the
//! same loop ran 2x slower, waiting for L2. The AVX2 body takes blocks of 4 b's in two passes
//! over the points (6 + 4 accumulators): all 10 accumulators at once, or blocks of 8 in two
//! registers each, spill the 16 ymm registers. `ANCF_KERNEL_SIMD=avx2|scalar` caps the level
//! (benchmarks). The rest of the tangent (F, the law, the scalars and lanes) is compiled for
//! AVX-512 and AVX2+FMA and picked at run time (multiversion): the build stays portable.
//! `.cargo/config.toml` sets `multiversion_allow_slow_avx512`, so that Skylake/Cascade Lake
//! Xeons (AVX-512 without the Ice Lake extensions) take the AVX-512 clone too: without it they
//! ran the AVX2 one, 1.7x slower on the assembled tangent (`examples/assembly_time.rs`).
//! `scripts/check_simd.sh` fails when the AVX-512 or AVX2 body is not packed zmm / ymm FMAs.
//! Measured (2-core AVX-512 Xeon at 2 GHz, shared, 1 thread, `examples/assembly_time`, medians of
//! 5 interleaved rounds of per-call minima): one brick's tangent 106.7 us against 139.7 with the
//! plain form and the q-major layout, the 512-brick assembled tangent 149.8 against 204.0 us per
//! element; with `ANCF_KERNEL_SIMD=avx2`, 172.6 and 229.6.
//!
//! Assembled (model.rs, 512 bricks, AVX2 machine, `perf record` of 1 thread): the kernel is
//! about 3/4 of the tangent's time, the scatter into the CSC matrix the rest, most of it waiting
//! for the matrix's cache lines (each element adds 73 kB spread over its 96 columns).
//!
//! A material without a symmetric structured tangent (the Newtonian fluid) goes through the
//! general kernels [`element_tangent_general`] / [`element_damping_general`]: the full 9x9
//! `dP/dF` (or `dP/dF_dot`) per point, contracted with `g_a` first, then every block (a, b),
//! 27 vector multiply-adds per (a, block of b's, q); measured at 1.1x (brick) to 1.5x (ANCF
//! tet) the time of the structured kernel on the same element.
//!
//! The fluid's mixed (element pressure) volumetric form has its own kernels in
//! [`crate::kernel_mixed`]; they reuse `general_tangent_body` with per-point coefficients, and
//! at rest (`F' = 0`) the structured `tangent_body` with per-point terms.
//!
//! The kernels are generic over the material type: the model calls them with the concrete law
//! (SVK, Neo-Hookean) so the stress evaluation is inlined into the vectorized function, and with
//! `dyn Material` for any other law.
//!
//! Every sum runs in a fixed order, so results are bitwise reproducible whatever the thread count.

use crate::geometry::ElementGeometry;
use crate::material::{Material, TangentTerms};
use multiversion::multiversion;
use nalgebra::Matrix3;

pub(crate) mod fluid;
pub(crate) mod simd;

/// Scratch buffers of the kernels, sized for one element geometry (reused across elements).
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    pub(crate) f: Vec<f64>,
    pub(crate) fd: Vec<f64>,
    pub(crate) p: Vec<f64>,
    /// The structured tangent's lanes `g_b`, `u_b` in blocks (see [`simd::PlaneInputs`]).
    u: Vec<f64>,
    /// Its per-(q, a) scalars and per-point `B` values and coefficients.
    sc: Vec<f64>,
    bm: Vec<f64>,
    tc: Vec<f64>,
    /// The general kernel's `U[a][q][(i, k, l)] = sum_j g_a[j] A[(i,j),(k,l)]` (27 nq NF).
    ug: Vec<f64>,
    /// The mixed kernels' per-point projected pressures and the rows `G` (kernel_mixed.rs).
    pub(crate) pt: Vec<f64>,
    pub(crate) gr: Vec<f64>,
    /// The model's per-element tangent planes (filled by the caller, not by the kernels).
    pub(crate) planes: Vec<f64>,
}

thread_local! {
    static WORKSPACE: std::cell::RefCell<Workspace> = std::cell::RefCell::new(Workspace::default());
}

impl Workspace {
    /// Run `f` with this thread's workspace: the buffers are allocated once per thread, not once
    /// per rayon task (rayon's `map_init` calls its init for every split, and zeroing fresh
    /// buffers cost as much as the element forces themselves).
    pub fn with<R>(f: impl FnOnce(&mut Workspace) -> R) -> R {
        WORKSPACE.with(|w| match w.try_borrow_mut() {
            Ok(mut ws) => f(&mut ws),
            // re-entered on this thread (a nested parallel call): use a private one
            Err(_) => f(&mut Workspace::default()),
        })
    }

    pub(crate) fn fit(&mut self, nf: usize, nq: usize, nq_pad: usize) {
        let grow = |v: &mut Vec<f64>, n: usize| {
            if v.len() < n {
                v.resize(n, 0.0);
            }
        };
        grow(&mut self.f, 9 * nq_pad);
        grow(&mut self.fd, 9 * nq_pad);
        grow(&mut self.p, 9 * nq_pad);
        grow(&mut self.u, 6 * nq * nf);
        grow(&mut self.sc, simd::ROWS * nq_pad * nf);
        grow(&mut self.bm, 6 * nq);
        grow(&mut self.tc, 29 * nq_pad);
    }
}

/// `F` at every point, `out[(3 i + j) * nq_pad + q]`, vectorized over blocks of 8 points.
#[inline(always)]
pub(crate) fn all_gradients<const NF: usize>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    out: &mut [f64],
) {
    let nqp = geo.nq_pad;
    for qc in (0..nqp).step_by(8) {
        let mut acc = [[0.0f64; 8]; 9];
        for a in 0..NF {
            let g0: &[f64; 8] = geo.gt[a * nqp + qc..][..8].try_into().unwrap();
            let g1: &[f64; 8] = geo.gt[(NF + a) * nqp + qc..][..8].try_into().unwrap();
            let g2: &[f64; 8] = geo.gt[(2 * NF + a) * nqp + qc..][..8].try_into().unwrap();
            for i in 0..3 {
                let xa = x[i][a];
                for l in 0..8 {
                    acc[3 * i][l] = xa.mul_add(g0[l], acc[3 * i][l]);
                    acc[3 * i + 1][l] = xa.mul_add(g1[l], acc[3 * i + 1][l]);
                    acc[3 * i + 2][l] = xa.mul_add(g2[l], acc[3 * i + 2][l]);
                }
            }
        }
        for m in 0..9 {
            out[m * nqp + qc..][..8].copy_from_slice(&acc[m]);
        }
    }
}

#[inline(always)]
pub(crate) fn point_matrix(buf: &[f64], nqp: usize, q: usize) -> Matrix3<f64> {
    Matrix3::new(
        buf[q],
        buf[nqp + q],
        buf[2 * nqp + q],
        buf[3 * nqp + q],
        buf[4 * nqp + q],
        buf[5 * nqp + q],
        buf[6 * nqp + q],
        buf[7 * nqp + q],
        buf[8 * nqp + q],
    )
}

/// `F` at point q (for callers outside the vectorized kernels).
pub fn deformation_gradient<const NF: usize>(
    geo: &ElementGeometry,
    q: usize,
    x: &[[f64; NF]; 3],
) -> Matrix3<f64> {
    let (g0, g1, g2) = geo.g_rows(q);
    let mut f = Matrix3::zeros();
    for i in 0..3 {
        for a in 0..NF {
            f[(i, 0)] += x[i][a] * g0[a];
            f[(i, 1)] += x[i][a] * g1[a];
            f[(i, 2)] += x[i][a] * g2[a];
        }
    }
    f
}

#[inline(always)]
fn forces_body<const NF: usize, M: Material + ?Sized>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    v: Option<&[[f64; NF]; 3]>,
    mat: &M,
    ws: &mut Workspace,
    out: &mut [[f64; NF]; 3],
) {
    let (nq, nqp) = (geo.nq, geo.nq_pad);
    ws.fit(NF, nq, nqp);
    all_gradients(geo, x, &mut ws.f);
    if let Some(v) = v {
        all_gradients(geo, v, &mut ws.fd);
    }
    if let Some(m) = mat.newtonian_moduli() {
        // the fluid's stress at all points at once (kernel/fluid.rs), weighted in the sum
        fluid::first_pk(&ws.f, v.map(|_| &ws.fd[..]), nqp, m, None, &mut ws.p);
        accumulate_stresses(geo, &Stresses::Points(&ws.p, nqp), out);
        return;
    }
    if v.is_some() {
        for q in 0..nq {
            let f = point_matrix(&ws.f, nqp, q);
            let fd = point_matrix(&ws.fd, nqp, q);
            let p = (f * mat.second_pk(&f, &fd)) * geo.wdet[q];
            ws.p[9 * q..9 * q + 9].copy_from_slice(p.as_slice());
        }
    } else {
        for q in 0..nq {
            let f = point_matrix(&ws.f, nqp, q);
            let p = (f * mat.elastic_pk(&f)) * geo.wdet[q];
            ws.p[9 * q..9 * q + 9].copy_from_slice(p.as_slice());
        }
    }
    accumulate_forces(geo, &ws.p, out);
}

/// `out[i][a] = sum_q P_q[i][j] g_a[j]` from the weighted stresses `p[9 q..]` (column-major).
#[inline(always)]
pub(crate) fn accumulate_forces<const NF: usize>(
    geo: &ElementGeometry,
    pbuf: &[f64],
    out: &mut [[f64; NF]; 3],
) {
    accumulate_stresses(geo, &Stresses::Weighted(pbuf), out);
}

/// Where [`accumulate_stresses`] reads the stresses (column-major, `[3 j + i] = P_ij`).
pub(crate) enum Stresses<'a> {
    /// Weighted, point by point: `P_q` at `[9 q..9 q + 9]`.
    Weighted(&'a [f64]),
    /// Unweighted, component by component (`P_ij` of point q at `[(3 j + i) nqp + q]`, the
    /// batched stresses of kernel/fluid.rs), weighted by `w_q det J_o` as read.
    Points(&'a [f64], usize),
}

impl Stresses<'_> {
    /// The weighted `P_q`.
    #[inline(always)]
    fn at(&self, geo: &ElementGeometry, q: usize) -> [f64; 9] {
        match *self {
            Stresses::Weighted(p) => p[9 * q..9 * q + 9].try_into().unwrap(),
            Stresses::Points(p, nqp) => {
                // (a loop, not `array::from_fn`: that one was left out of line)
                let (mut out, w) = ([0.0; 9], geo.wdet[q]);
                for (c, o) in out.iter_mut().enumerate() {
                    *o = p[c * nqp + q] * w;
                }
                out
            }
        }
    }
}

/// `out[i][a] = sum_q P_q[i][j] g_a[j]` with the weighted `P_q` of `stress`.
#[inline(always)]
pub(crate) fn accumulate_stresses<const NF: usize>(
    geo: &ElementGeometry,
    stress: &Stresses,
    out: &mut [[f64; NF]; 3],
) {
    let nq = geo.nq;
    // A local accumulator (3 x NF values) stays in registers across the point loop.
    let mut acc = [[0.0f64; NF]; 3];
    for q in 0..nq {
        let p = stress.at(geo, q);
        let gq: &[f64] = &geo.g[q * 3 * NF..(q + 1) * 3 * NF];
        let g: [&[f64; NF]; 3] = [0, 1, 2].map(|j| gq[j * NF..(j + 1) * NF].try_into().unwrap());
        for i in 0..3 {
            let (p0, p1, p2) = (p[i], p[3 + i], p[6 + i]);
            for a in 0..NF {
                acc[i][a] =
                    p0.mul_add(g[0][a], p1.mul_add(g[1][a], p2.mul_add(g[2][a], acc[i][a])));
            }
        }
    }
    *out = acc;
}

/// The structured kernel with the point terms `terms(q, F, F')` (unweighted).
#[inline(always)]
pub(crate) fn tangent_body<const NF: usize>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    v: Option<&[[f64; NF]; 3]>,
    terms: impl Fn(usize, &Matrix3<f64>, &Matrix3<f64>) -> TangentTerms,
    level: simd::Level,
    ws: &mut Workspace,
    planes: &mut [f64],
) {
    let (nq, nqp) = (geo.nq, geo.nq_pad);
    ws.fit(NF, nq, nqp);
    all_gradients(geo, x, &mut ws.f);
    if let Some(v) = v {
        all_gradients(geo, v, &mut ws.fd);
    }
    let w = simd::block_width::<NF>(level);
    let mut has_b = false;
    for q in 0..nq {
        let f = point_matrix(&ws.f, nqp, q);
        let fd = if v.is_some() {
            point_matrix(&ws.fd, nqp, q)
        } else {
            Matrix3::zeros()
        };
        let t = terms(q, &f, &fd).scaled(geo.wdet[q]);
        let (am, bmat) = match t.ab {
            Some((a, b)) => {
                has_b = true;
                (a, b)
            }
            None => (Matrix3::zeros(), Matrix3::zeros()),
        };
        let bm = &mut ws.bm[6 * q..6 * q + 6];
        bm.copy_from_slice(&[
            bmat[(0, 0)],
            bmat[(1, 1)],
            bmat[(2, 2)],
            2.0 * bmat[(0, 1)],
            2.0 * bmat[(0, 2)],
            2.0 * bmat[(1, 2)],
        ]);
        // the point's coefficients for the a side (vectorized over q below): L, A^T, Sg^T,
        // c1 + c2, c1 - c2
        for i in 0..3 {
            for j in 0..3 {
                ws.tc[(3 * i + j) * nqp + q] = t.l[(i, j)];
                ws.tc[(9 + 3 * i + j) * nqp + q] = am[(j, i)];
                ws.tc[(18 + 3 * i + j) * nqp + q] = t.sg[(j, i)];
            }
        }
        ws.tc[27 * nqp + q] = t.c1 + t.c2;
        ws.tc[28 * nqp + q] = t.c1 - t.c2;
        // the b side, vectorized over b: the lanes g_b and u_b = L g_b in blocks of w
        // (an array literal, not `[0, 1, 2].map`: that one stayed a call per point)
        let row = |j: usize| -> &[f64; NF] { geo.g[(q * 3 + j) * NF..][..NF].try_into().unwrap() };
        let g = [row(0), row(1), row(2)];
        let mut u = [[0.0f64; NF]; 3];
        for (i, ui) in u.iter_mut().enumerate() {
            let (l0, l1, l2) = (t.l[(i, 0)], t.l[(i, 1)], t.l[(i, 2)]);
            for b in 0..NF {
                ui[b] = l0 * g[0][b] + l1 * g[1][b] + l2 * g[2][b];
            }
        }
        let rows = [g[0], g[1], g[2], &u[0], &u[1], &u[2]];
        match w {
            8 => fill_lanes::<NF, 8>(&mut ws.u, nq, q, &rows),
            4 => fill_lanes::<NF, 4>(&mut ws.u, nq, q, &rows),
            _ => fill_lanes::<NF, 1>(&mut ws.u, nq, q, &rows),
        }
    }
    a_side_scalars::<NF>(geo, ws);
    let inputs = simd::PlaneInputs {
        nq,
        qs: nqp,
        sc: &ws.sc,
        bm: &ws.bm,
        lanes: &ws.u,
        has_b,
    };
    simd::planes::<NF>(level, &inputs, planes);
}

/// Point q's rows `g_b`, `u_b` into the lanes, `lanes[((c nq + q) 6 + j) W + l]`.
#[inline(always)]
fn fill_lanes<const NF: usize, const W: usize>(
    lanes: &mut [f64],
    nq: usize,
    q: usize,
    rows: &[&[f64; NF]; 6],
) {
    for c in 0..NF / W {
        let block: &mut [f64] = &mut lanes[(c * nq + q) * 6 * W..][..6 * W];
        for (j, row) in rows.iter().enumerate() {
            let dst: &mut [f64; W] = (&mut block[j * W..][..W]).try_into().unwrap();
            *dst = row[c * W..][..W].try_into().unwrap();
        }
    }
}

/// The per-(q, a) scalars of the planes loop, `sc[(a ROWS + r) nq_pad + q]` (see
/// [`simd`]): `p = (c1 + c2) u_a`, `m = (c1 - c2) u_a`, `A^T g_a`, `Sg^T g_a`, vectorized over
/// the points from the coefficients `ws.tc` and the transposed gradients `geo.gt`.
#[inline(always)]
fn a_side_scalars<const NF: usize>(geo: &ElementGeometry, ws: &mut Workspace) {
    let nqp = geo.nq_pad;
    let rows = simd::ROWS;
    for qc in (0..nqp).step_by(8) {
        let ld =
            |buf: &[f64], m: usize| -> [f64; 8] { buf[m * nqp + qc..][..8].try_into().unwrap() };
        let tc: [[f64; 8]; 29] = std::array::from_fn(|m| ld(&ws.tc, m));
        for a in 0..NF {
            let g = [ld(&geo.gt, a), ld(&geo.gt, NF + a), ld(&geo.gt, 2 * NF + a)];
            let mut out = [[0.0f64; 8]; 12];
            for i in 0..3 {
                let (l, at, st) = (3 * i, 9 + 3 * i, 18 + 3 * i);
                for k in 0..8 {
                    let (g0, g1, g2) = (g[0][k], g[1][k], g[2][k]);
                    let u = tc[l][k] * g0 + tc[l + 1][k] * g1 + tc[l + 2][k] * g2;
                    out[i][k] = tc[27][k] * u;
                    out[3 + i][k] = tc[28][k] * u;
                    out[6 + i][k] = tc[at][k] * g0 + tc[at + 1][k] * g1 + tc[at + 2][k] * g2;
                    out[9 + i][k] = tc[st][k] * g0 + tc[st + 1][k] * g1 + tc[st + 2][k] * g2;
                }
            }
            for (r, o) in out.iter().enumerate() {
                ws.sc[(a * rows + r) * nqp + qc..][..8].copy_from_slice(o);
            }
        }
    }
}

/// The general tangent (materials whose tangent is not the structured symmetric one, see
/// [`crate::material`] "Full tangent"): every block
/// `K_ab[i][k] = sum_q w_q det J_o sum_{j,l} g_a[j] A_q[(i,j),(k,l)] g_b[l]`.
/// A is contracted with `g_a` first (`U[a][q][(i,k,l)]`, 81 multiply-adds per (q, a)); the main
/// loop then runs, as the structured one, over (a, block of W b's) with the sum over q
/// innermost and the 9 x W accumulators in registers: 27 vector multiply-adds per (a, block,
/// q), over all blocks (no a <= b symmetry): about 2.5x the structured kernel's work.
#[inline(always)]
pub(crate) fn general_tangent_body<const NF: usize, const W: usize>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    v: Option<&[[f64; NF]; 3]>,
    tangent_at: impl Fn(usize, &Matrix3<f64>, &Matrix3<f64>) -> crate::material::Tangent9,
    ws: &mut Workspace,
    planes: &mut [f64],
) {
    let (nq, nqp) = (geo.nq, geo.nq_pad);
    ws.fit(NF, nq, nqp);
    if ws.ug.len() < 27 * nq * NF {
        ws.ug.resize(27 * nq * NF, 0.0);
    }
    all_gradients(geo, x, &mut ws.f);
    if let Some(v) = v {
        all_gradients(geo, v, &mut ws.fd);
    }
    for q in 0..nq {
        let f = point_matrix(&ws.f, nqp, q);
        let fd = if v.is_some() {
            point_matrix(&ws.fd, nqp, q)
        } else {
            Matrix3::zeros()
        };
        let t = tangent_at(q, &f, &fd) * geo.wdet[q];
        let g: [&[f64; NF]; 3] =
            [0, 1, 2].map(|j| geo.g[(q * 3 + j) * NF..][..NF].try_into().unwrap());
        for a in 0..NF {
            let ga = [g[0][a], g[1][a], g[2][a]];
            let u: &mut [f64; 27] = (&mut ws.ug[(a * nq + q) * 27..][..27]).try_into().unwrap();
            for i in 0..3 {
                for c in 0..9 {
                    u[9 * i + c] = ga[0] * t[(3 * i, c)]
                        + ga[1] * t[(3 * i + 1, c)]
                        + ga[2] * t[(3 * i + 2, c)];
                }
            }
        }
    }
    for a in 0..NF {
        for b0 in (0..NF).step_by(W) {
            let mut acc = [[0.0f64; W]; 9];
            for q in 0..nq {
                let u: &[f64; 27] = ws.ug[(a * nq + q) * 27..][..27].try_into().unwrap();
                let gq = &geo.g[q * 3 * NF..][..3 * NF];
                let g0: &[f64; W] = gq[b0..][..W].try_into().unwrap();
                let g1: &[f64; W] = gq[NF + b0..][..W].try_into().unwrap();
                let g2: &[f64; W] = gq[2 * NF + b0..][..W].try_into().unwrap();
                for m in 0..9 {
                    let (u0, u1, u2) = (u[3 * m], u[3 * m + 1], u[3 * m + 2]);
                    for l in 0..W {
                        acc[m][l] =
                            u0.mul_add(g0[l], u1.mul_add(g1[l], u2.mul_add(g2[l], acc[m][l])));
                    }
                }
            }
            for m in 0..9 {
                planes[(m * NF + a) * NF + b0..][..W].copy_from_slice(&acc[m]);
            }
        }
    }
}

/// The general tangent stiffness `dQ_int/de` of one element (all blocks, plane layout
/// `planes[((3 i + k) * NF + a) * NF + b]`), from [`Material::stiffness_tangent`].
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_tangent_general<const NF: usize, M: Material + ?Sized>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    v: Option<&[[f64; NF]; 3]>,
    mat: &M,
    ws: &mut Workspace,
    planes: &mut [f64],
) {
    general_blocks(geo, x, v, mat, false, ws, planes)
}

/// The general damping matrix `dQ_int/de'` of one element (all blocks), from
/// [`Material::damping_tangent`].
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_damping_general<const NF: usize, M: Material + ?Sized>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    v: Option<&[[f64; NF]; 3]>,
    mat: &M,
    ws: &mut Workspace,
    planes: &mut [f64],
) {
    general_blocks(geo, x, v, mat, true, ws, planes)
}

#[inline(always)]
fn general_blocks<const NF: usize, M: Material + ?Sized>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    v: Option<&[[f64; NF]; 3]>,
    mat: &M,
    damping: bool,
    ws: &mut Workspace,
    planes: &mut [f64],
) {
    let tangent_at = |_: usize, f: &Matrix3<f64>, fd: &Matrix3<f64>| {
        if damping {
            mat.damping_tangent(f, fd)
        } else {
            mat.stiffness_tangent(f, fd)
        }
    };
    if NF.is_multiple_of(8) {
        general_tangent_body::<NF, 8>(geo, x, v, tangent_at, ws, planes)
    } else {
        general_tangent_body::<NF, 4>(geo, x, v, tangent_at, ws, planes)
    }
}

/// Internal force of one element (`out[i][a]`), the gradient of its strain energy.
/// `v` are the nodal velocities, for rate-dependent materials (`F_dot`); `None` means zero.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_forces<const NF: usize, M: Material + ?Sized>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    v: Option<&[[f64; NF]; 3]>,
    mat: &M,
    ws: &mut Workspace,
    out: &mut [[f64; NF]; 3],
) {
    forces_body(geo, x, v, mat, ws, out)
}

/// Tangent stiffness of one element in plane layout: `planes[((3 i + k) * NF + a) * NF + b]` for
/// `a <= b` (entries with b < a in the same block of 8 are filled too but not used).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_tangent<const NF: usize, M: Material + ?Sized>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    v: Option<&[[f64; NF]; 3]>,
    mat: &M,
    ws: &mut Workspace,
    planes: &mut [f64],
) {
    let terms = |_: usize, f: &Matrix3<f64>, fd: &Matrix3<f64>| mat.tangent_terms(f, fd);
    tangent_body(geo, x, v, terms, simd::level(), ws, planes)
}

/// Damping matrix `dQ_int/de_dot` of one element, same layout as [`element_tangent`]; zero for
/// rate-independent materials.
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_damping<const NF: usize, M: Material + ?Sized>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    v: Option<&[[f64; NF]; 3]>,
    mat: &M,
    ws: &mut Workspace,
    planes: &mut [f64],
) {
    let terms = |_: usize, f: &Matrix3<f64>, fd: &Matrix3<f64>| {
        mat.damping_terms(f, fd).unwrap_or_else(TangentTerms::zero)
    };
    tangent_body(geo, x, v, terms, simd::level(), ws, planes)
}

/// Strain energy of one element (F at every point at once, vectorized as in the forces; generic
/// over the law like the forces, so that its energy density is inlined into the vectorized
/// function: through `dyn Material` it ran as baseline SSE2 code, a call per point).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_energy<const NF: usize, M: Material + ?Sized>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    mat: &M,
) -> f64 {
    Workspace::with(|ws| {
        ws.fit(NF, geo.nq, geo.nq_pad);
        all_gradients(geo, x, &mut ws.f);
        let mut w = 0.0;
        for q in 0..geo.nq {
            w += geo.wdet[q] * mat.energy_density(&point_matrix(&ws.f, geo.nq_pad, q));
        }
        w
    })
}

/// Power of the viscous stresses of one element, `sum_q w_q det J_o` times
/// [`Material::dissipation_density`]`(F, F')` (F and F' vectorized as in the forces; generic
/// over the law, as [`element_energy`]).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub fn element_viscous_power<const NF: usize, M: Material + ?Sized>(
    geo: &ElementGeometry,
    x: &[[f64; NF]; 3],
    v: &[[f64; NF]; 3],
    mat: &M,
) -> f64 {
    Workspace::with(|ws| {
        let nqp = geo.nq_pad;
        ws.fit(NF, geo.nq, nqp);
        all_gradients(geo, x, &mut ws.f);
        all_gradients(geo, v, &mut ws.fd);
        let mut w = 0.0;
        if let Some(m) = mat.newtonian_moduli() {
            fluid::viscous_power(&ws.f, &ws.fd, nqp, m, &mut ws.p);
            for (wq, d) in geo.wdet.iter().zip(&ws.p) {
                w += wq * d;
            }
            return w;
        }
        for q in 0..geo.nq {
            let (f, fd) = (point_matrix(&ws.f, nqp, q), point_matrix(&ws.fd, nqp, q));
            w += geo.wdet[q] * mat.dissipation_density(&f, &fd);
        }
        w
    })
}

/// The largest generalized eigenvalue of `(G, N)`, `G_ab = int grad N_a . grad N_b dV` and
/// `N_ab = int N_a N_b dV` (1/m^2; about `c / h^2` for an element of size h): for a rate law
/// whose damping tangent is at most `eta` at `F = I`
/// ([`crate::material::Material::damping_modulus`]), the element's damping matrix is at
/// most `eta / rho` times this times its mass matrix at `F = I` (both are scalar matrices
/// times `I_3`). None when `N` is not positive definite.
pub fn gradient_mass_ratio(geo: &ElementGeometry) -> Option<f64> {
    let nf = geo.nf;
    let mut n = vec![0.0; nf * nf];
    element_mass(geo, 1.0, &mut n);
    let n = nalgebra::DMatrix::from_row_slice(nf, nf, &n);
    let mut g = nalgebra::DMatrix::<f64>::zeros(nf, nf);
    for q in 0..geo.nq {
        let rows = geo.g_rows(q);
        for r in [rows.0, rows.1, rows.2] {
            g += nalgebra::DVector::from_column_slice(r)
                * nalgebra::RowDVector::from_row_slice(r)
                * geo.wdet[q];
        }
    }
    let l_inv = n.cholesky()?.l().try_inverse()?;
    let a = &l_inv * g * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    a.symmetric_eigenvalues().max().into()
}

/// Consistent mass matrix of one element (scalar, `M_ab I_3`), full `nf x nf` row-major.
pub fn element_mass(geo: &ElementGeometry, rho: f64, out: &mut [f64]) {
    let nf = geo.nf;
    out[..nf * nf].fill(0.0);
    for q in 0..geo.nq {
        let n = &geo.n[q * nf..(q + 1) * nf];
        let w = rho * geo.wdet[q];
        for a in 0..nf {
            let wa = w * n[a];
            for b in 0..nf {
                out[a * nf + b] += wa * n[b];
            }
        }
    }
}

#[cfg(test)]
mod tests;
