//! The hex8 fluid in the open tank (issue 10 items 2 and 4): why the trilinear brick needs the
//! element-level pressure ("selective" / mean-dilatation volumetric integration) before it can
//! slosh, measured on the linearized spectrum of the water cube (1 m, k = 1e6 Pa, walls x-, x+,
//! y-, y+, bottom; the slip walls eliminated like every linear constraint).
//!
//! - Divergence-free modes: the null space of the reduced stiffness `B^T K B` at the stress-free
//!   reference (a fluid has no deviatoric stiffness, so K is the penalty's `k (grad . u)^2` alone
//!   and its null space is the motions with `J = 1` at every quadrature point).
//! - Sloshing: `omega^2` of `B^T K(e*) B v = omega^2 B^T M B v` at the hydrostatic equilibrium
//!   e* (the prestress `p = rho g (h - X3)` gives the gravity restoring force); potential flow:
//!   `omega_1 = sqrt(g k1 tanh(k1 h))`, `k1 = pi / L` = 5.541 rad/s (5.5407 for the penalty
//!   continuum at k = 1e6).
//!
//! Measured (full 2^3 rule / 1-point rule for the stiffness, mass always with the full rule):
//! ```text
//!  cells  free DOF  div-free 2^3  div-free 1pt  omega_1 2^3  omega^2 < 0 (1pt)
//!  1^3        4         0           3 (75%)       54.8          0
//!  2^3       36         0          28 (78%)       19.6          3
//!  4^3      250         0         186 (74%)        9.55        45
//!  6^3      784         0         568 (72%)        7.14       175
//! ```
//! So the fully integrated hex8 fluid is completely locked (not one divergence-free mode: 8
//! volumetric constraints per element against 3 DOF per node); its lowest mode is a compression
//! mode that comes down only slowly under refinement (+253%, +72%, +29% at 2^3, 4^3, 6^3). The
//! 1-point rule frees about three quarters of the DOF but leaves the hydrostatic state unstable
//! (hourglass modes destabilised by the pressure prestress, dozens of `omega^2 < 0`): the known
//! reason for hourglass control in LS-DYNA's fluid bricks. Neither is a usable sloshing element;
//! the hex8 fluid waits for the mixed (Q1/P0) option of `incompressibility = "mixed"`.

use ancf_core::scene::build::parts;
use ancf_core::scene::Scene;
use ancf_core::{CscMatrix, Model, Reduction, StaticOptions, StaticProblem};
use nalgebra::DMatrix;

const G: f64 = 9.81;

fn dense(m: &CscMatrix) -> DMatrix<f64> {
    let d = m.to_dense();
    DMatrix::from_fn(d.len(), d[0].len(), |i, j| d[i][j])
}

fn sym(m: DMatrix<f64>) -> DMatrix<f64> {
    0.5 * (&m + m.transpose())
}

struct Spectrum {
    free: usize,
    divergence_free: usize,
    /// omega^2 at the hydrostatic equilibrium, ascending.
    omega2: Vec<f64>,
}

/// The water cube on `n^3` hex8 cells with a `quad^3` Gauss rule for the forces and tangent.
fn spectrum(n: usize, quad: usize) -> Spectrum {
    let text = format!(
        r#"
[mesh]
element = "hex8"
size = [1.0, 1.0, 1.0]
cells = [{n}, {n}, {n}]
quadrature = {quad}
[material]
model = "newtonian_fluid"
density = 1000.0
viscosity = 0.001
bulk_modulus = 1.0e6
[loads]
gravity = [0.0, 0.0, -{G}]
[container]
size = [1.0, 1.0, 1.0]
walls = ["x-", "x+", "y-", "y+", "bottom"]
[dynamics]
t_end = 0.01
dt = 0.01
"#
    );
    let p = parts(&Scene::from_toml(&text).unwrap()).unwrap();
    let red: Reduction = p.constraints.reduce().unwrap();
    let m = &p.model;
    let b = dense(&red.b);
    // the mass with the full rule (the 1-point rule leaves M singular)
    let full = Model::new(m.mesh().clone(), m.material().clone()).unwrap();
    let mr = sym(b.transpose() * dense(full.mass_matrix()) * &b);
    let e0 = m.mesh().reference_state().to_vec();
    let k0 = sym(b.transpose() * dense(&m.tangent_stiffness(&e0).unwrap()) * &b);
    let kmax = k0.amax();
    let divergence_free = k0
        .symmetric_eigenvalues()
        .iter()
        .filter(|v| v.abs() < 1e-9 * kmax)
        .count();
    // Hydrostatic equilibrium, solved with the full rule: it is one-dimensional (u3(X3), linear
    // in each element), so F is constant in every element and each rule gives the same forces.
    let sol = full
        .solve_static_reduced(
            &StaticProblem {
                gravity: Some([0.0, 0.0, -G]),
                ..Default::default()
            },
            &red,
            &StaticOptions::default(),
        )
        .unwrap();
    let r = red.reduce_vector(&m.internal_forces(&sol.e).unwrap());
    let g = red.reduce_vector(&m.gravity_forces([0.0, 0.0, -G]));
    let res = r
        .iter()
        .zip(&g)
        .fold(0.0f64, |s, (a, b)| s.max((a - b).abs()));
    assert!(
        res < 1e-8 * 1000.0 * G,
        "{quad}^3 rule: not in equilibrium ({res:e} N)"
    );
    let ks = sym(b.transpose() * dense(&m.tangent_stiffness(&sol.e).unwrap()) * &b);
    let linv = mr.cholesky().unwrap().l().try_inverse().unwrap();
    let a = sym(&linv * ks * linv.transpose());
    let mut omega2: Vec<f64> = a.symmetric_eigenvalues().iter().copied().collect();
    omega2.sort_by(f64::total_cmp);
    Spectrum {
        free: red.n_reduced,
        divergence_free,
        omega2,
    }
}

/// The table of the module doc, asserted: the full rule has no divergence-free mode, a stable
/// spectrum and a lowest frequency far above the sloshing one (locking: at 4^3 cells more than
/// 1.5 x omega_1) that falls monotonically under refinement; the 1-point rule has over 70% of the
/// free DOF divergence-free and, from 2^3 cells on, modes with omega^2 < 0 (of size ~ g / h_el,
/// far beyond round-off: below -10 s^-2).
#[test]
fn hex8_fluid_locks_with_the_full_rule_and_is_unstable_with_one_point() {
    let (k1, h) = (std::f64::consts::PI, 1.0);
    let omega1 = (G * k1 * (k1 * h).tanh()).sqrt();
    let mut previous = f64::INFINITY;
    for n in [1, 2, 4, 6] {
        let full = spectrum(n, 2);
        let one = spectrum(n, 1);
        let lowest = full.omega2[0].sqrt();
        let negative = one.omega2.iter().filter(|w| **w < -1e-6).count();
        println!(
            "hex8 {n}^3: {} free DOF; 2^3 rule: {} divergence-free, omega_min {lowest:.4} rad/s \
             ({:+.1}% vs omega_1 = {omega1:.4}); 1-point: {} divergence-free ({:.0}%), {negative} \
             modes with omega^2 < 0 (min {:.3e})",
            full.free,
            full.divergence_free,
            100.0 * (lowest / omega1 - 1.0),
            one.divergence_free,
            100.0 * one.divergence_free as f64 / one.free as f64,
            one.omega2[0]
        );
        assert_eq!(full.divergence_free, 0, "{n}^3: the full rule locks");
        assert!(full.omega2[0] > 0.0, "{n}^3: full rule unstable");
        assert!(
            lowest < previous,
            "{n}^3: omega_min must fall ({lowest} after {previous})"
        );
        previous = lowest;
        if n == 4 {
            assert!(lowest > 1.5 * omega1, "4^3: omega_min {lowest}");
        }
        assert!(one.divergence_free as f64 > 0.7 * one.free as f64);
        if n >= 2 {
            assert!(
                one.omega2[0] < -10.0,
                "{n}^3: 1-point min omega^2 {}",
                one.omega2[0]
            );
        }
    }
}
