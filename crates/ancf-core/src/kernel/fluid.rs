//! The Newtonian fluid's first Piola-Kirchhoff stress at all points of an element at once.
//!
//! `P = F S = J sigma F^-T = (s I + tau) cof F`, with `cof F = J F^-T` (the cofactor matrix),
//! `s = k (J - 1)` (the penalty pressure `p = -s`), `tau = 2 mu D + lambda_v tr(D) I` and
//! `D = sym(F' F^-1) = sym(F' cof^T) / J`. One division per point and no inverse of F: the
//! per-point form ([`crate::material::Material::second_pk`], then `F S`) spent a sixth of a
//! 6^3 sloshing run in a baseline-compiled call per point that inverted F. Here the points are
//! the lanes: every point's operations are the same scalar ones in the same order, so the
//! loop vectorizes over the points (zmm / ymm in the force kernel's AVX-512 / AVX2 clones)
//! and every dispatch target gives the same bits. It differs from the per-point form by
//! round-off only (`tests`: 1e-14 of |P|).

/// The fluid's moduli for the batched stress, `(mu, lambda_v, k)` (see
/// [`crate::material::Material::newtonian_moduli`]).
pub(crate) type Moduli = [f64; 3];

/// Eight points' values of one quantity: every operation is a loop over the 8 lanes, which the
/// compiler turns into one zmm (two ymm) instruction. (Written per point on `[f64; 9]` arrays,
/// the loop over a block's points was vectorized in one build and scalar in the next.)
#[derive(Clone, Copy)]
struct V8([f64; 8]);

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl std::ops::$tr for V8 {
            type Output = V8;
            #[inline(always)]
            fn $f(self, o: V8) -> V8 {
                let mut r = [0.0; 8];
                for l in 0..8 {
                    r[l] = self.0[l] $op o.0[l];
                }
                V8(r)
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl V8 {
    #[inline(always)]
    fn splat(x: f64) -> V8 {
        V8([x; 8])
    }
    /// `self` where `j > 0`, else `bad`.
    #[inline(always)]
    fn where_positive(self, j: V8, bad: f64) -> V8 {
        let mut r = [0.0; 8];
        for l in 0..8 {
            r[l] = if j.0[l] > 0.0 { self.0[l] } else { bad };
        }
        V8(r)
    }
    #[inline(always)]
    fn sqrt(self) -> V8 {
        let mut r = [0.0; 8];
        for l in 0..8 {
            r[l] = self.0[l].sqrt();
        }
        V8(r)
    }
}

/// The 9 components (row-major) of the 8 points from q = qc on.
#[inline(always)]
fn block(buf: &[f64], nqp: usize, qc: usize) -> [V8; 9] {
    let mut out = [V8::splat(0.0); 9];
    for (c, o) in out.iter_mut().enumerate() {
        o.0.copy_from_slice(&buf[c * nqp + qc..][..8]);
    }
    out
}

/// `p[(3 j + i) nqp + q] = P_ij` at every point q < nqp (padding included: zero F gives NaN
/// there, never read) from `f[(3 i + j) nqp + q] = F_ij` and, when present, F' in the same
/// layout (`None`: F' = 0, the stress is the pressure's alone). The pressure term `s = -p` is
/// the penalty's `k (J - 1)`, or `pressure[q]` when given (the mixed form's projected
/// `ptil`, whose stress is `ptil cof F` plus the viscous one). NaN where `J <= 0`, like
/// `second_pk`.
#[inline(always)]
pub(crate) fn first_pk(
    f: &[f64],
    fd: Option<&[f64]>,
    nqp: usize,
    m: Moduli,
    pressure: Option<&[f64]>,
    p: &mut [f64],
) {
    let [mu, lv, k] = m;
    for qc in (0..nqp).step_by(8) {
        let (c, j) = cofactor(&block(f, nqp, qc));
        let s = match pressure {
            Some(pt) => {
                let mut sp = [0.0f64; 8];
                for (l, v) in sp.iter_mut().enumerate() {
                    *v = pt.get(qc + l).copied().unwrap_or(0.0);
                }
                V8(sp)
            }
            None => V8::splat(k) * (j - V8::splat(1.0)),
        };
        // a = s I + tau (symmetric, row-major)
        let z = V8::splat(0.0);
        let mut a = [s, z, z, z, s, z, z, z, s];
        if let Some(fd) = fd {
            let jl = j_times_l(&block(fd, nqp, qc), &c);
            let r = V8::splat(1.0) / j;
            let m2 = V8::splat(mu) * r;
            let lt = V8::splat(lv) * r * (jl[0] + jl[4] + jl[8]);
            for i in 0..3 {
                for l in 0..3 {
                    a[3 * i + l] = a[3 * i + l] + m2 * (jl[3 * i + l] + jl[3 * l + i]);
                }
                a[4 * i] = a[4 * i] + lt;
            }
        }
        for r in 0..9 {
            let (jj, i) = (r / 3, r % 3);
            let v = a[3 * i] * c[jj] + a[3 * i + 1] * c[3 + jj] + a[3 * i + 2] * c[6 + jj];
            p[r * nqp + qc..][..8].copy_from_slice(&v.where_positive(j, f64::NAN).0);
        }
    }
}

/// The viscous power density `P_v : F' = J tau : D = (2 mu |sym(J L)|^2 + lambda_v tr(J L)^2)
/// / J` at every point q < nqp into `out[q]` (F, F' as in [`first_pk`]; NaN where `J <= 0`,
/// like [`crate::material::Material::dissipation_density`]).
#[inline(always)]
pub(crate) fn viscous_power(f: &[f64], fd: &[f64], nqp: usize, m: Moduli, out: &mut [f64]) {
    let [mu, lv, _] = m;
    for qc in (0..nqp).step_by(8) {
        let (c, j) = cofactor(&block(f, nqp, qc));
        let jl = j_times_l(&block(fd, nqp, qc), &c);
        let (mut dd, tr) = (V8::splat(0.0), jl[0] + jl[4] + jl[8]);
        for i in 0..3 {
            for k in 0..3 {
                let d = V8::splat(0.5) * (jl[3 * i + k] + jl[3 * k + i]);
                dd = dd + d * d;
            }
        }
        let v = (V8::splat(2.0 * mu) * dd + V8::splat(lv) * tr * tr) / j;
        out[qc..qc + 8].copy_from_slice(&v.where_positive(j, f64::NAN).0);
    }
}

/// The largest `|L|_F = |F' F^-1|_F` over the points q < nq (F, F' as in [`first_pk`]): what
/// bounds the viscous part of the stiffness at fixed F' against the damping tangent
/// ([`crate::model::Model::max_rate`]). Infinite where `J <= 0`.
#[inline(always)]
pub(crate) fn max_rate(f: &[f64], fd: &[f64], nqp: usize, nq: usize) -> f64 {
    let mut worst = 0.0f64;
    for qc in (0..nqp).step_by(8) {
        let (c, j) = cofactor(&block(f, nqp, qc));
        let jl = j_times_l(&block(fd, nqp, qc), &c);
        let mut n2 = V8::splat(0.0);
        for v in jl {
            n2 = n2 + v * v;
        }
        let r = (n2.sqrt() / j).where_positive(j, f64::INFINITY);
        for (l, v) in r.0.iter().enumerate() {
            if qc + l < nq {
                // NaN (a NaN state) counts as unbounded
                worst = if v.is_nan() {
                    f64::INFINITY
                } else {
                    worst.max(*v)
                };
            }
        }
    }
    worst
}

/// `(cof F, J)` from F (row-major), `cof F = d J / d F`.
#[inline(always)]
fn cofactor(x: &[V8; 9]) -> ([V8; 9], V8) {
    let [f00, f01, f02, f10, f11, f12, f20, f21, f22] = *x;
    let c = [
        f11 * f22 - f12 * f21,
        f12 * f20 - f10 * f22,
        f10 * f21 - f11 * f20,
        f02 * f21 - f01 * f22,
        f00 * f22 - f02 * f20,
        f01 * f20 - f00 * f21,
        f01 * f12 - f02 * f11,
        f02 * f10 - f00 * f12,
        f00 * f11 - f01 * f10,
    ];
    (c, f00 * c[0] + f01 * c[1] + f02 * c[2])
}

/// `J L = F' cof^T` (row-major): `(J L)_il = sum_k F'_ik cof_lk`.
#[inline(always)]
fn j_times_l(d: &[V8; 9], c: &[V8; 9]) -> [V8; 9] {
    let mut out = [V8::splat(0.0); 9];
    for (r, o) in out.iter_mut().enumerate() {
        let (i, l) = (r / 3, r % 3);
        *o = d[3 * i] * c[3 * l] + d[3 * i + 1] * c[3 * l + 1] + d[3 * i + 2] * c[3 * l + 2];
    }
    out
}

/// [`max_rate`] of one element at the nodal positions `x` and velocities `v`.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+fma", "x86_64+avx2+fma"))]
pub(crate) fn element_max_rate<const NF: usize>(
    geo: &crate::geometry::ElementGeometry,
    x: &[[f64; NF]; 3],
    v: &[[f64; NF]; 3],
) -> f64 {
    super::Workspace::with(|ws| {
        let nqp = geo.nq_pad;
        ws.fit(NF, geo.nq, nqp);
        super::all_gradients(geo, x, &mut ws.f);
        super::all_gradients(geo, v, &mut ws.fd);
        max_rate(&ws.f, &ws.fd, nqp, geo.nq)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Material, NewtonianFluid};
    use nalgebra::Matrix3;

    /// The batched stress against `F second_pk(F, F')` at random states (to 1e-14 of |P|), with
    /// and without F', the viscous power against `dissipation_density` (1e-13), NaN for an
    /// inverted F.
    #[test]
    fn batched_stress_is_the_per_point_one() {
        let fluid = NewtonianFluid::new(1000.0, 0.7, 2.0e6, 300.0).unwrap();
        let m = fluid.newtonian_moduli().unwrap();
        let (nq, nqp) = (13, 16);
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let (mut f, mut fd) = (vec![0.0; 9 * nqp], vec![0.0; 9 * nqp]);
        let mut mats = Vec::new();
        for q in 0..nq {
            let mut fm = Matrix3::identity() + Matrix3::from_fn(|_, _| 0.4 * rnd());
            if q == 5 {
                fm = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, -0.5));
            }
            let dm = Matrix3::from_fn(|_, _| 3.0 * rnd());
            for i in 0..3 {
                for j in 0..3 {
                    f[(3 * i + j) * nqp + q] = fm[(i, j)];
                    fd[(3 * i + j) * nqp + q] = dm[(i, j)];
                }
            }
            mats.push((fm, dm));
        }
        let mut w = vec![0.0; nqp];
        viscous_power(&f, &fd, nqp, m, &mut w);
        for (q, (fm, dm)) in mats.iter().enumerate() {
            let want = fluid.dissipation_density(fm, dm);
            if q == 5 {
                assert!(w[q].is_nan() && want.is_nan(), "inverted: {}", w[q]);
            } else {
                assert!(
                    (w[q] - want).abs() <= 1e-13 * want.abs(),
                    "q {q}: {} {want}",
                    w[q]
                );
            }
        }
        for viscous in [true, false] {
            let mut p = vec![0.0; 9 * nqp];
            first_pk(&f, viscous.then_some(&fd[..]), nqp, m, None, &mut p);
            for (q, (fm, dm)) in mats.iter().enumerate() {
                let dm = if viscous { *dm } else { Matrix3::zeros() };
                let want = fm * fluid.second_pk(fm, &dm);
                let scale = want.abs().max();
                for i in 0..3 {
                    for j in 0..3 {
                        let got = p[(3 * j + i) * nqp + q];
                        if q == 5 {
                            assert!(got.is_nan() && want[(i, j)].is_nan(), "inverted: {got}");
                        } else {
                            let err = (got - want[(i, j)]).abs();
                            assert!(
                                err <= 1e-14 * scale,
                                "q {q} ({i},{j}): {err:e} of {scale:e}"
                            );
                        }
                    }
                }
            }
        }
    }
}
