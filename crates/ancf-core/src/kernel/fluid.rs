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
    match (fd, pressure) {
        (Some(fd), None) => points::<true, false>(f, fd, nqp, m, &[], p),
        (None, None) => points::<false, false>(f, f, nqp, m, &[], p),
        (Some(fd), Some(pt)) => points::<true, true>(f, fd, nqp, m, pt, p),
        (None, Some(pt)) => points::<false, true>(f, f, nqp, m, pt, p),
    }
}

#[inline(always)]
fn points<const VISCOUS: bool, const GIVEN: bool>(
    f: &[f64],
    fd: &[f64],
    nqp: usize,
    m: Moduli,
    pressure: &[f64],
    p: &mut [f64],
) {
    // blocks of 8 points in local arrays (no aliasing between the 18 inputs and the 9
    // outputs), the points of a block as the lanes of one loop
    for qc in (0..nqp).step_by(8) {
        let xs: [[f64; 8]; 9] = std::array::from_fn(|c| f[c * nqp + qc..][..8].try_into().unwrap());
        let ds: [[f64; 8]; 9] =
            std::array::from_fn(|c| fd[c * nqp + qc..][..8].try_into().unwrap());
        let sp: [f64; 8] = std::array::from_fn(|l| pressure.get(qc + l).copied().unwrap_or(0.0));
        let mut out = [[0.0f64; 8]; 9];
        for l in 0..8 {
            let x: [f64; 9] = std::array::from_fn(|c| xs[c][l]);
            let d: [f64; 9] = std::array::from_fn(|c| ds[c][l]);
            let v = point::<VISCOUS, GIVEN>(&x, &d, m, sp[l]);
            for c in 0..9 {
                out[c][l] = v[c];
            }
        }
        for (c, o) in out.iter().enumerate() {
            p[c * nqp + qc..][..8].copy_from_slice(o);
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
        let xs: [[f64; 8]; 9] = std::array::from_fn(|c| f[c * nqp + qc..][..8].try_into().unwrap());
        let ds: [[f64; 8]; 9] =
            std::array::from_fn(|c| fd[c * nqp + qc..][..8].try_into().unwrap());
        let mut w = [0.0f64; 8];
        for l in 0..8 {
            let (c, j) = cofactor(&std::array::from_fn(|c| xs[c][l]));
            let jl = j_times_l(&std::array::from_fn(|c| ds[c][l]), &c);
            let (mut dd, tr) = (0.0, jl[0] + jl[4] + jl[8]);
            for i in 0..3 {
                for k in 0..3 {
                    let d = 0.5 * (jl[3 * i + k] + jl[3 * k + i]);
                    dd += d * d;
                }
            }
            let v = (2.0 * mu * dd + lv * tr * tr) / j;
            w[l] = if j > 0.0 { v } else { f64::NAN };
        }
        out[qc..qc + 8].copy_from_slice(&w);
    }
}

/// `(cof F, J)` from F (row-major), `cof F = d J / d F`.
#[inline(always)]
fn cofactor(x: &[f64; 9]) -> ([f64; 9], f64) {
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
fn j_times_l(d: &[f64; 9], c: &[f64; 9]) -> [f64; 9] {
    std::array::from_fn(|r| {
        let (i, l) = (r / 3, r % 3);
        d[3 * i] * c[3 * l] + d[3 * i + 1] * c[3 * l + 1] + d[3 * i + 2] * c[3 * l + 2]
    })
}

/// One point's `P` (column-major: `[3 j + i] = P_ij`) from F and F' (row-major).
#[inline(always)]
fn point<const VISCOUS: bool, const GIVEN: bool>(
    x: &[f64; 9],
    d: &[f64; 9],
    m: Moduli,
    given: f64,
) -> [f64; 9] {
    let [mu, lv, k] = m;
    let (c, j) = cofactor(x);
    let s = if GIVEN { given } else { k * (j - 1.0) };
    // a = s I + tau (symmetric, row-major)
    let mut a = [s, 0.0, 0.0, 0.0, s, 0.0, 0.0, 0.0, s];
    if VISCOUS {
        let jl = j_times_l(d, &c);
        let r = 1.0 / j;
        let (m2, lt) = (mu * r, lv * r * (jl[0] + jl[4] + jl[8]));
        for i in 0..3 {
            for l in 0..3 {
                a[3 * i + l] += m2 * (jl[3 * i + l] + jl[3 * l + i]);
            }
            a[4 * i] += lt;
        }
    }
    let ok = j > 0.0;
    std::array::from_fn(|r| {
        let (jj, i) = (r / 3, r % 3);
        let v = a[3 * i] * c[jj] + a[3 * i + 1] * c[3 + jj] + a[3 * i + 2] * c[6 + jj];
        if ok {
            v
        } else {
            f64::NAN
        }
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
