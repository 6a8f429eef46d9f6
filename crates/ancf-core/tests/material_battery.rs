//! The material battery (STYLE habit 2, after fenris' `materials.rs`): every constitutive law
//! joins it the day it is written, by one line in the `battery!` invocation at the bottom, and
//! gets every check below as its own test, `<law>::<check>`, so a failure names the law and not
//! the element kernel that happens to call it.
//!
//! Checks, on seeded random states (`F = Q (I + a X)`, `X` uniform in [-1, 1]^9, a from 1e-3 to
//! 0.35, `Q` a random rotation, `F_dot` uniform in [-1, 1]^9 * `rate`):
//! 1. `P = F S = dW/dF` against central differences of the energy density;
//! 2. the structured stiffness tangent (material/mod.rs: `K_ab = c1 (L g_a)(L g_b)^T + c2 (L
//!    g_b)(L g_a)^T + (g_a.A g_b) B + (g_a.Sg g_b) I`, the block `dF_a/dx_b` of `f_a = P g_a`,
//!    `F = sum_b x_b (x) g_b`) against central differences of `P` in `F`, every one of the 81
//!    entries `dP_iJ/dF_kL` (taking `g_a = e_J`, `g_b = e_L`: the contraction is bilinear in the
//!    g's, so the basis vectors test it completely). The blocks (a, b) and (b, a) are checked
//!    separately: no symmetry of the tangent is assumed. The full 9x9 `stiffness_tangent` (what
//!    the general kernel uses; the Newtonian fluid's is not symmetric) is checked the same way,
//!    and `has_symmetric_tangent()` against it: a law claiming symmetry must have a symmetric
//!    full tangent, a law denying it must show an asymmetry somewhere (else the flag costs an LU
//!    for nothing). For a law without a symmetric tangent the structured terms are only claimed
//!    at `F_dot = 0` (the static path) and checked there (the Kelvin-Voigt solids' viscous
//!    stiffness `F dS_v/dF` included, at strain rates that make the viscous stress as large as
//!    the elastic one);
//! 3. the damping tangent (`damping_terms`, the same structure for `dP/dF_dot`, and the full
//!    `damping_tangent`) against central differences of `P` in `F_dot`; a rate-independent law
//!    must ignore `F_dot` and have none;
//! 4. objectivity: `W(QF) = W(F)`, `S(QF, QF_dot) = S(F, F_dot)` for random rotations `Q`, and
//!    spin invariance `S(F, F_dot + W F) = S(F, F_dot)` for `W` skew (so the viscous stress of a
//!    rigid rotation rate `F_dot = W F` is zero);
//! 5. zero energy and stress in the reference state (`F = I`, `F_dot = 0`), and a symmetric `S`;
//! 6. for laws that are Hookean at small strain: the tangent at `F = I` is the linear elastic
//!    tensor of the law's `(E, nu)`.
//!
//! ## Tolerances
//! Every error is measured relative to the law's stress scales: `stiffness` (Pa, the size of
//! `dP/dF`, `lambda + 2 mu` for a solid) and `viscosity` (Pa s, the size of `dP/dF_dot`), and `F`
//! is dimensionless and O(1). A central difference with step h has truncation error
//! `h^2/6 |f'''|` and round-off `eps |f| / h` (eps = 2.2e-16, |f| the size of the terms summed,
//! not of the result: `W` of Neo-Hookean sums `mu/2 I1 ~ 1.5 mu`). With `h = 1e-5`, and third
//! derivatives of size up to ~100 x stiffness (Neo-Hookean's `lambda (ln J)''' ~ lambda / J^3`
//! at J ~ 0.5 with nu = 0.45, lambda ~ 10 mu), truncation is ~2e-9 and round-off ~1e-10 x
//! stiffness: the tolerance `FD_TOL = 1e-7` keeps a margin of 50 over both, while any wrong term
//! in a law (a wrong factor on one coefficient) shows as an error of the order of the strain,
//! 1e-3 or more, four decades above it. Identities that hold without differencing (objectivity, zero
//! stress, symmetry) are checked at `EXACT_TOL = 1e-12` x stiffness: a few ulps of the sums
//! involved (|S| <= ~ stiffness).

mod common;

use ancf_core::material::{Tangent9, TangentTerms};
use ancf_core::{Material, MooneyRivlin, NeoHookean, NewtonianFluid, SaintVenantKirchhoff};
use nalgebra::{Matrix3, Vector3};
use rand::rngs::StdRng;
use rand::Rng;

/// Central-difference step (F is dimensionless; F_dot is scaled by the law's `rate`).
const H: f64 = 1e-5;
/// Relative tolerance of a finite-difference comparison (see the module docs).
const FD_TOL: f64 = 1e-7;
/// Relative tolerance of an identity checked without differencing.
const EXACT_TOL: f64 = 1e-12;

/// One law of the battery and the scales its errors are measured against.
struct Law {
    mat: Box<dyn Material>,
    /// Size of `dP/dF` (Pa): `lambda + 2 mu` for a solid.
    stiffness: f64,
    /// Size of `dP/dF_dot` (Pa s), 0 for a rate-independent law.
    viscosity: f64,
    /// Size of the strain rates (1/s) the states carry.
    rate: f64,
    /// `(E, nu)` the law must linearize to at `F = I` (None: not a Hookean solid there, e.g. a
    /// fluid).
    hooke: Option<(f64, f64)>,
}

fn lame(e: f64, nu: f64) -> (f64, f64) {
    (
        e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)),
        e / (2.0 * (1.0 + nu)),
    )
}

/// A solid with Young's modulus `e`, Poisson ratio `nu` and Kelvin-Voigt time `alpha` (0: none).
fn solid(mat: Box<dyn Material>, e: f64, nu: f64, alpha: f64) -> Law {
    let (lambda, mu) = lame(e, nu);
    Law {
        mat,
        stiffness: lambda + 2.0 * mu,
        viscosity: alpha * (lambda + 2.0 * mu),
        // strain rates of 1/alpha make the viscous stress as large as the elastic one at unit
        // strain, the hardest mix for the tangents; without damping the rate only feeds the
        // check that F_dot is ignored
        rate: if alpha > 0.0 { 1.0 / alpha } else { 1.0 },
        hooke: Some((e, nu)),
    }
}

fn svk(e: f64, nu: f64, alpha: f64) -> Law {
    let m = SaintVenantKirchhoff::new(e, nu, 1000.0)
        .unwrap()
        .with_damping(alpha)
        .unwrap();
    solid(Box::new(m), e, nu, alpha)
}

fn neo_hookean(e: f64, nu: f64, alpha: f64) -> Law {
    let m = NeoHookean::new(e, nu, 1000.0)
        .unwrap()
        .with_damping(alpha)
        .unwrap();
    solid(Box::new(m), e, nu, alpha)
}

/// A Newtonian fluid (`S = J F^-1 (-p I + 2 mu D + lambda_v tr(D) I) F^-T`, `p = -k (J - 1)`).
/// Its `dP/dF` sums the penalty (~ k) and the viscous stress's dependence on F (~ (2 mu +
/// lambda_v) x rate), `dP/dF_dot` is ~ 2 mu + lambda_v: `rate` sets how much of the stiffness
/// check the viscous terms carry (rate = k / mu makes them as large as the penalty's, so a
/// wrong viscous term shows at the same relative size as a wrong pressure term).
fn fluid(mu: f64, k: f64, lambda_v: f64, rate: f64) -> Law {
    let m = NewtonianFluid::new(1000.0, mu, k, lambda_v).unwrap();
    Law {
        mat: Box::new(m),
        stiffness: k + (2.0 * mu + lambda_v) * rate,
        viscosity: 2.0 * mu + lambda_v,
        rate,
        hooke: None,
    }
}

/// A compressible Mooney-Rivlin solid: Hookean at small strain with `mu = 2 (c10 + c01)` and
/// the bulk modulus `kappa`, i.e. `E = 9 kappa mu / (3 kappa + mu)`,
/// `nu = (3 kappa - 2 mu) / (2 (3 kappa + mu))` (what check 6 compares its tangent at F = I
/// with, an independent statement of the reduction).
fn mooney_rivlin(c10: f64, c01: f64, kappa: f64) -> Law {
    let mu = 2.0 * (c10 + c01);
    let e = 9.0 * kappa * mu / (3.0 * kappa + mu);
    let nu = (3.0 * kappa - 2.0 * mu) / (2.0 * (3.0 * kappa + mu));
    let m = MooneyRivlin::new(c10, c01, kappa, 1000.0).unwrap();
    Law {
        mat: Box::new(m),
        stiffness: kappa + 4.0 / 3.0 * mu,
        viscosity: 0.0,
        rate: 1.0,
        hooke: Some((e, nu)),
    }
}

// ---------------------------------------------------------------------------------------------
// States

fn uniform(r: &mut StdRng) -> Matrix3<f64> {
    Matrix3::from_fn(|_, _| r.random_range(-1.0..1.0))
}

fn random_rotation(r: &mut StdRng) -> Matrix3<f64> {
    let axis = loop {
        let v = Vector3::from_fn(|_, _| r.random_range(-1.0..1.0));
        if v.norm() > 0.1 {
            break v;
        }
    };
    common::rotation(axis.into(), r.random_range(0.0..std::f64::consts::TAU))
}

fn random_skew(r: &mut StdRng) -> Matrix3<f64> {
    let x = uniform(r);
    x - x.transpose()
}

/// Seeded states `(F, F_dot)`: four strain amplitudes from 1e-3 (near the linear regime) to
/// 0.35 (`J` down to 0.4), each rotated by a random `Q`, three draws each; `F_dot` zero for the
/// first draw (the rate-independent path of the kernels).
fn states(law: &Law, seed: u64) -> Vec<(Matrix3<f64>, Matrix3<f64>)> {
    let mut r = common::rng(seed);
    let mut out = Vec::new();
    for amp in [1e-3, 0.05, 0.2, 0.35] {
        for draw in 0..3 {
            let f = loop {
                let f = random_rotation(&mut r) * (Matrix3::identity() + uniform(&mut r) * amp);
                if f.determinant() > 0.4 {
                    break f;
                }
            };
            let fd = if draw == 0 {
                Matrix3::zeros()
            } else {
                uniform(&mut r) * law.rate
            };
            out.push((f, fd));
        }
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Helpers

fn unit(i: usize, j: usize) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    m[(i, j)] = 1.0;
    m
}

fn first_pk(law: &Law, f: &Matrix3<f64>, fd: &Matrix3<f64>) -> Matrix3<f64> {
    f * law.mat.second_pk(f, fd)
}

/// The 3x3 block `K_ab` of the structured contraction (material/mod.rs, evaluated as kernel.rs
/// `planes_loop` does), for the two arbitrary vectors `g_a`, `g_b`. Nothing here assumes
/// `K_ab = K_ba^T`.
fn block(t: &TangentTerms, ga: &Vector3<f64>, gb: &Vector3<f64>) -> Matrix3<f64> {
    let (ua, ub) = (t.l * ga, t.l * gb);
    let mut k = ua * ub.transpose() * t.c1
        + ub * ua.transpose() * t.c2
        + Matrix3::identity() * ga.dot(&(t.sg * gb));
    if let Some((a, b)) = t.ab {
        k += b * ga.dot(&(a * gb));
    }
    k
}

/// Compares the contraction `t` with the fourth-order tensor `dP_iJ/dX_kL` given by `dp(k, L)`
/// (the derivative of P along `e_k (x) e_L`), over all 81 entries; returns the largest error.
fn tangent_error(t: &TangentTerms, dp: &dyn Fn(usize, usize) -> Matrix3<f64>) -> f64 {
    let e = |i: usize| Vector3::ith(i, 1.0);
    let mut worst: f64 = 0.0;
    for big_l in 0..3 {
        for k in 0..3 {
            let d = dp(k, big_l);
            for big_j in 0..3 {
                let kb = block(t, &e(big_j), &e(big_l));
                for i in 0..3 {
                    worst = worst.max((kb[(i, k)] - d[(i, big_j)]).abs());
                }
            }
        }
    }
    worst
}

/// The same comparison for a full tangent `A[(i,J),(k,L)]` (material/mod.rs "Full tangent").
fn tangent9_error(a: &Tangent9, dp: &dyn Fn(usize, usize) -> Matrix3<f64>) -> f64 {
    let mut worst: f64 = 0.0;
    for k in 0..3 {
        for big_l in 0..3 {
            let d = dp(k, big_l);
            for i in 0..3 {
                for big_j in 0..3 {
                    worst = worst.max((a[(3 * i + big_j, 3 * k + big_l)] - d[(i, big_j)]).abs());
                }
            }
        }
    }
    worst
}

fn assert_finite(m: &Matrix3<f64>, what: &str, f: &Matrix3<f64>) {
    assert!(
        m.iter().all(|x| x.is_finite()),
        "{what} not finite at F = {f}"
    );
}

// ---------------------------------------------------------------------------------------------
// The checks (each takes the law and a seed; the battery! macro runs each on each law)

/// Check 1: `P = dW/dF`.
fn stress_is_energy_gradient(law: &Law, seed: u64) {
    let mut worst: f64 = 0.0;
    for (f, _) in states(law, seed) {
        let p = first_pk(law, &f, &Matrix3::zeros());
        assert_finite(&p, "P", &f);
        for i in 0..3 {
            for j in 0..3 {
                let d = unit(i, j) * H;
                let fd = (law.mat.energy_density(&(f + d)) - law.mat.energy_density(&(f - d)))
                    / (2.0 * H);
                worst = worst.max((fd - p[(i, j)]).abs() / law.stiffness);
            }
        }
    }
    eprintln!("|P - dW/dF| / stiffness <= {worst:.2e}");
    assert!(
        worst < FD_TOL,
        "P differs from dW/dF by {worst:.2e} x stiffness"
    );
}

/// Check 2: The stiffness tangent against differences of `P(F, F_dot)` in `F` (F_dot held):
/// the full `stiffness_tangent` everywhere, the structured `tangent_terms` wherever the law
/// claims them whole (a symmetric law everywhere, any law at `F_dot = 0`). A law with
/// `symmetric_tangent_at_rest()` must be symmetric at `F_dot = 0`. (Until issue 21 the
/// Kelvin-Voigt solids left `F dS_v/dF` out at `F_dot != 0`: what the structured terms alone
/// miss, printed as the gap, is 1.0 to 1.2 x stiffness on these states, seven decades above
/// the tolerance.)
fn stiffness_tangent_matches_stress(law: &Law, seed: u64) {
    let mut worst: f64 = 0.0;
    let mut asymmetry: f64 = 0.0;
    let mut gap: f64 = 0.0;
    let symmetric = law.mat.has_symmetric_tangent();
    let at_rest = law.mat.symmetric_tangent_at_rest();
    for (f, fd) in states(law, seed) {
        let t = law.mat.tangent_terms(&f, &fd);
        let a9 = law.mat.stiffness_tangent(&f, &fd);
        let asym = (a9 - a9.transpose()).amax() / law.stiffness;
        asymmetry = asymmetry.max(asym);
        if symmetric || (at_rest && fd.amax() == 0.0) {
            assert!(
                asym < EXACT_TOL,
                "has_symmetric_tangent() (or symmetric_tangent_at_rest() at F_dot = 0) but the \
                 full tangent is asymmetric by {asym:.2e}"
            );
        }
        let full = |k: usize, l: usize| {
            let d = unit(k, l) * H;
            (first_pk(law, &(f + d), &fd) - first_pk(law, &(f - d), &fd)) / (2.0 * H)
        };
        // the structured terms of a law without a symmetric tangent: at F_dot = 0 only (what
        // they leave out elsewhere is reported as the gap)
        let err_structured = tangent_error(&t, &full) / law.stiffness;
        // a law without the structured form (Mooney-Rivlin) is its full tangent alone
        let err = if !law.mat.has_structured_tangent() {
            0.0
        } else if symmetric || fd.amax() == 0.0 {
            err_structured
        } else {
            gap = gap.max(err_structured);
            0.0
        };
        let err9 = tangent9_error(&a9, &full) / law.stiffness;
        assert!(
            err < FD_TOL,
            "structured stiffness tangent differs from dP/dF by {err:.2e} x stiffness at F = {f}, F_dot = {fd}"
        );
        assert!(
            err9 < FD_TOL,
            "full stiffness tangent differs from dP/dF by {err9:.2e} x stiffness at F = {f}, F_dot = {fd}"
        );
        worst = worst.max(err).max(err9);
    }
    eprintln!(
        "|K - dP/dF| / stiffness <= {worst:.2e}; asymmetry {asymmetry:.2e}; the structured \
         terms alone would be off by {gap:.2e} at F_dot != 0"
    );
    if !symmetric {
        assert!(
            asymmetry > 1e3 * FD_TOL,
            "has_symmetric_tangent() is false but the tangent is symmetric ({asymmetry:.2e})"
        );
    }
}

/// Check 3: The damping tangent against differences of `P(F, F_dot)` in `F_dot` (F held); a law that
/// says it is rate-independent has no damping terms and a stress blind to `F_dot`.
fn damping_tangent_matches_stress(law: &Law, seed: u64) {
    let rate_dependent = law.mat.is_rate_dependent();
    assert_eq!(
        rate_dependent,
        law.viscosity > 0.0,
        "is_rate_dependent() disagrees with the battery's entry"
    );
    let mut worst: f64 = 0.0;
    for (f, fd) in states(law, seed) {
        let terms = law.mat.damping_terms(&f, &fd);
        if !rate_dependent {
            assert!(
                terms.is_none(),
                "a rate-independent law returned damping terms"
            );
            assert!(
                law.mat.damping_tangent(&f, &fd).amax() == 0.0,
                "a rate-independent law returned a damping tangent"
            );
            let s0 = law.mat.second_pk(&f, &Matrix3::zeros());
            let s1 = law.mat.second_pk(&f, &(fd + Matrix3::repeat(law.rate)));
            let err = (s1 - s0).amax() / law.stiffness;
            assert!(
                err < EXACT_TOL,
                "rate-independent law: S changes with F_dot by {err:.2e} x stiffness"
            );
            continue;
        }
        let t = terms.expect("a rate-dependent law must return damping terms");
        let h = H * law.rate;
        let dp = |k: usize, l: usize| {
            let d = unit(k, l) * h;
            (first_pk(law, &f, &(fd + d)) - first_pk(law, &f, &(fd - d))) / (2.0 * h)
        };
        let err = tangent_error(&t, &dp) / law.viscosity;
        assert!(
            err < FD_TOL,
            "damping tangent differs from dP/dF_dot by {err:.2e} x viscosity at F = {f}, F_dot = {fd}"
        );
        let err9 = tangent9_error(&law.mat.damping_tangent(&f, &fd), &dp) / law.viscosity;
        assert!(
            err9 < FD_TOL,
            "full damping tangent differs from dP/dF_dot by {err9:.2e} x viscosity at F = {f}, F_dot = {fd}"
        );
        worst = worst.max(err).max(err9);
    }
    eprintln!("|D - dP/dF_dot| / viscosity <= {worst:.2e}");
}

/// Check 4: Objectivity and spin invariance.
fn objective(law: &Law, seed: u64) {
    let mut r = common::rng(seed ^ 0x5eed);
    let scale = law.stiffness;
    for (f, fd) in states(law, seed) {
        let q = random_rotation(&mut r);
        let w0 = law.mat.energy_density(&f);
        let w1 = law.mat.energy_density(&(q * f));
        // W is a sum of terms of size ~ stiffness (e.g. mu/2 I1): compare to that, not to W
        assert!(
            (w1 - w0).abs() < EXACT_TOL * scale,
            "W(QF) = {w1:e} differs from W(F) = {w0:e}"
        );
        let s0 = law.mat.second_pk(&f, &fd);
        let s1 = law.mat.second_pk(&(q * f), &(q * fd));
        let err = (s1 - s0).amax() / (scale * (1.0 + fd.amax() / law.rate));
        assert!(
            err < EXACT_TOL * 10.0,
            "S(QF, QF_dot) differs from S(F, F_dot) by {err:.2e} x stiffness"
        );
        // superposed rigid spin: F_dot + W F with W skew changes no strain rate
        let spin = random_skew(&mut r) * law.rate;
        let s2 = law.mat.second_pk(&f, &(fd + spin * f));
        let err = (s2 - s0).amax() / (scale * (1.0 + (fd.amax() + spin.amax()) / law.rate));
        assert!(
            err < EXACT_TOL * 10.0,
            "a rigid spin rate W F changes S by {err:.2e} x stiffness"
        );
        // and a pure rigid rotation rate carries no viscous stress
        let s3 = law.mat.second_pk(&f, &(spin * f));
        let s4 = law.mat.second_pk(&f, &Matrix3::zeros());
        let err = (s3 - s4).amax() / (scale * (1.0 + spin.amax() / law.rate));
        assert!(
            err < EXACT_TOL * 10.0,
            "viscous stress {err:.2e} x stiffness for the rigid rotation rate F_dot = W F"
        );
    }
}

/// Check 5: Stress-free, energy-free reference state; symmetric second Piola-Kirchhoff stress.
fn reference_state_is_stress_free(law: &Law, seed: u64) {
    let i = Matrix3::identity();
    let w = law.mat.energy_density(&i);
    assert!(w.abs() < EXACT_TOL * law.stiffness, "W(I) = {w:e}");
    let s = law.mat.second_pk(&i, &Matrix3::zeros());
    assert!(s.amax() < EXACT_TOL * law.stiffness, "S(I, 0) = {s}");
    for (f, fd) in states(law, seed) {
        let s = law.mat.second_pk(&f, &fd);
        let asym = (s - s.transpose()).amax() / (law.stiffness * (1.0 + fd.amax() / law.rate));
        assert!(asym < EXACT_TOL, "S not symmetric ({asym:.2e}) at F = {f}");
        let se = law.mat.elastic_pk(&f);
        let s0 = law.mat.second_pk(&f, &Matrix3::zeros());
        assert!(
            (se - s0).amax() < EXACT_TOL * law.stiffness,
            "elastic_pk(F) differs from second_pk(F, 0)"
        );
    }
}

/// Check 6: At `F = I` the stiffness tangent is Hooke's `dP_iJ/dF_kL = lambda d_iJ d_kL + mu (d_ik
/// d_JL + d_iL d_Jk)` for the law's own `(E, nu)` (and `elastic_constants()` reports them).
fn linearizes_to_hooke(law: &Law, _seed: u64) {
    let Some((e, nu)) = law.hooke else {
        assert_eq!(law.mat.elastic_constants(), None);
        return;
    };
    assert_eq!(law.mat.elastic_constants(), Some((e, nu)));
    let (lambda, mu) = lame(e, nu);
    let d = |a: usize, b: usize| if a == b { 1.0 } else { 0.0 };
    let t = law
        .mat
        .tangent_terms(&Matrix3::identity(), &Matrix3::zeros());
    let hooke = |k: usize, l: usize| {
        Matrix3::from_fn(|i, j| {
            lambda * d(i, j) * d(k, l) + mu * (d(i, k) * d(j, l) + d(i, l) * d(j, k))
        })
    };
    let err = if law.mat.has_structured_tangent() {
        tangent_error(&t, &hooke)
    } else {
        let a9 = law
            .mat
            .stiffness_tangent(&Matrix3::identity(), &Matrix3::zeros());
        tangent9_error(&a9, &hooke)
    } / law.stiffness;
    assert!(
        err < EXACT_TOL,
        "tangent at F = I differs from Hooke's by {err:.2e}"
    );
}

/// One module per law, one test per check: `cargo test --test material_battery svk` runs one
/// law, `... damping_tangent` one check on every law. A new law is one more line.
macro_rules! battery {
    ($($name:ident => $law:expr),* $(,)?) => {$(
        mod $name {
            use super::*;
            fn law() -> Law {
                $law
            }
            fn seed() -> u64 {
                // a different, fixed draw for every law
                stringify!($name).bytes().fold(17u64, |h, b| h.wrapping_mul(31).wrapping_add(b as u64))
            }
            #[test]
            fn stress_is_energy_gradient() {
                super::stress_is_energy_gradient(&law(), seed());
            }
            #[test]
            fn stiffness_tangent_matches_stress() {
                super::stiffness_tangent_matches_stress(&law(), seed());
            }
            #[test]
            fn damping_tangent_matches_stress() {
                super::damping_tangent_matches_stress(&law(), seed());
            }
            #[test]
            fn objective() {
                super::objective(&law(), seed());
            }
            #[test]
            fn reference_state_is_stress_free() {
                super::reference_state_is_stress_free(&law(), seed());
            }
            #[test]
            fn linearizes_to_hooke() {
                super::linearizes_to_hooke(&law(), seed());
            }
        }
    )*};
}

// A new law is one line here, with a constructor giving its scales.
battery! {
    svk => svk(1.0e6, 0.3, 0.0),
    svk_poisson_zero => svk(2.0e11, 0.0, 0.0),
    svk_auxetic => svk(1.0e7, -0.3, 0.0),
    svk_kelvin_voigt => svk(1.0e6, 0.3, 0.01),
    svk_kelvin_voigt_stiff => svk(2.0e11, 0.25, 1e-4),
    neo_hookean => neo_hookean(1.0e6, 0.3, 0.0),
    neo_hookean_soft_pendulum => neo_hookean(1.2e6, 0.45, 0.0),
    neo_hookean_poisson_zero => neo_hookean(1.0e7, 0.0, 0.0),
    neo_hookean_kelvin_voigt => neo_hookean(1.0e6, 0.3, 0.01),
    neo_hookean_kelvin_voigt_soft => neo_hookean(1.2e6, 0.45, 0.05),
    // viscous and penalty terms of the same size (rate = k / mu)
    newtonian_fluid => fluid(1.0, 1.0e6, 0.0, 1.0e6),
    newtonian_fluid_bulk_viscosity => fluid(0.5, 2.0e5, 2.0, 1.0e5),
    // the paper's water at the sloshing test's penalty; the rate (1e6 /s) keeps the viscous
    // terms at 2e-3 of the stiffness, far above the FD tolerance, and the F_dot step of the
    // damping check (1e-5 rate) large enough that the round-off of P (~ eps k / step, P being
    // dominated by the pressure) stays below 1e-8 x viscosity
    newtonian_fluid_water => fluid(1.0e-3, 1.0e6, 0.0, 1.0e6),
    // inviscid: rate-independent, hyperelastic, symmetric tangent
    newtonian_fluid_inviscid => fluid(0.0, 1.0e6, 0.0, 1.0),
    mooney_rivlin => mooney_rivlin(3.0e5, 1.0e5, 2.0e6),
    // c01 = 0: the Neo-Hookean-like (deviatoric) one-parameter law
    mooney_rivlin_c01_zero => mooney_rivlin(4.0e5, 0.0, 1.0e7),
    mooney_rivlin_nearly_incompressible => mooney_rivlin(1.0e5, 5.0e4, 1.0e8),
}

/// Checks of the Newtonian fluid's stress against closed forms (not differences).
mod newtonian_fluid_stress {
    use super::*;

    const MU: f64 = 0.7;
    const K: f64 = 2.0e3;
    const LV: f64 = 0.3;

    fn law() -> NewtonianFluid {
        NewtonianFluid::new(1000.0, MU, K, LV).unwrap()
    }

    fn deformed(seed: u64) -> Matrix3<f64> {
        let mut r = common::rng(seed);
        random_rotation(&mut r) * (Matrix3::identity() + uniform(&mut r) * 0.2)
    }

    /// `F_dot = W F`, W skew: `D = sym(W) = 0`, so `S(F, W F) = S(F, 0)` (and the dissipation
    /// `S : E'` is zero). Exact up to the round-off of `F^-1` (~1e-15 relative to |S|).
    #[test]
    fn rigid_rotation_rate_has_no_viscous_stress() {
        let m = law();
        let mut r = common::rng(11);
        for s in 0..5 {
            let f = deformed(s);
            let w = random_skew(&mut r) * 10.0;
            let sv = m.second_pk(&f, &(w * f)) - m.elastic_pk(&f);
            let scale = MU * 10.0 + K;
            assert!(sv.amax() < 1e-12 * scale, "viscous S {sv} of a rigid spin");
        }
    }

    /// At `F_dot = 0`: `S = -p J C^-1` with `p = -k (J - 1)`, i.e. `sigma = -p I` (hydrostatic).
    #[test]
    fn hydrostatic_stress_at_rest() {
        let m = law();
        for s in 0..5 {
            let f = deformed(100 + s);
            let j = f.determinant();
            let p = -K * (j - 1.0);
            let expect = (f.transpose() * f).try_inverse().unwrap() * (-p * j);
            let got = m.second_pk(&f, &Matrix3::zeros());
            assert!(
                (got - expect).amax() < 1e-12 * K,
                "S = {got}, -p J C^-1 = {expect}"
            );
            assert!((m.pressure(&f) - p).abs() < 1e-12 * K);
        }
    }

    /// A pure shear rate `F_dot = G F` with `G = gamma (e1 (x) e2 + e2 (x) e1) / 2` (so
    /// `L = G`, `D = G`, tr D = 0): `sigma = -p I + 2 mu D`, off-diagonal `mu gamma`; checked
    /// through `sigma = J^-1 F S F^T`, and with a dilatation rate added (`D += d I`) the bulk
    /// viscosity's `3 lambda_v d` on the diagonal.
    #[test]
    fn cauchy_stress_of_a_shear_rate() {
        let m = law();
        let gamma = 3.0;
        for s in 0..5 {
            let f = deformed(200 + s);
            let j = f.determinant();
            let p = m.pressure(&f);
            let mut g = Matrix3::zeros();
            g[(0, 1)] = 0.5 * gamma;
            g[(1, 0)] = 0.5 * gamma;
            let sigma = f * m.second_pk(&f, &(g * f)) * f.transpose() / j;
            let expect = Matrix3::identity() * (-p) + g * (2.0 * MU);
            assert!(
                (sigma - expect).amax() < 1e-11 * K,
                "sigma {sigma} vs {expect}"
            );
            assert!((sigma[(0, 1)] - MU * gamma).abs() < 1e-11 * K);
            let dil = 0.4;
            let g2 = g + Matrix3::identity() * dil;
            let sigma2 = f * m.second_pk(&f, &(g2 * f)) * f.transpose() / j;
            let expect2 = expect + Matrix3::identity() * (2.0 * MU * dil + 3.0 * LV * dil);
            assert!(
                (sigma2 - expect2).amax() < 1e-11 * K,
                "sigma {sigma2} vs {expect2}"
            );
        }
    }
}
