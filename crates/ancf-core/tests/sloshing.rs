//! Free sloshing in the open 1 m tank filled 1 m (issue 10, acceptance "Free sloshing"): the
//! first mode's frequency from the time signal against potential flow,
//! `omega_1 = sqrt(g k1 tanh(k1 h))`, `k1 = pi / L` (5.5411 rad/s), for the penalty (the paper's
//! model, k = 1e6) and the mixed form (k = 1e8), on 4^3 bricks, and the mesh-convergence order
//! on 3, 4, 6 cells (of the discretization's own frequency: see
//! `first_mode_mesh_convergence_order`; examples/slosh_order.rs runs the longer ladder).
//!
//! Set-up (tests/common/slosh.rs): slip walls x-, x+, y-, y+, bottom; rho 1000, mu 1e-3, gravity.
//! The start is the hydrostatic state of the penalty continuum (the discrete equilibrium to
//! round-off for the cubic bricks: tests/mixed.rs) plus the potential-flow first mode's velocity
//! `u = grad phi`, `phi = A cos(pi X1) cosh(pi X3)`, A = 1e-4 m^2/s (surface amplitude
//! ~ A pi sinh(pi) / omega = 6.6e-4 m, so the nonlinear correction (k1 eta)^2 ~ 4e-6 is
//! negligible). The signal is the first surface mode's amplitude `sum_n w_n cos(pi X1_n) x3_n`
//! over the surface nodes (`slosh::slosh_signal`); omega is the least-squares fit of
//! `a sin(w t) + b cos(w t) + c`. The continuum mode is not the discrete one (mass overlap 0.995
//! on 4x1x4), so the signal carries the neighbouring discrete modes: its error against the
//! discretization's own frequency is measured in `time_signal_agrees_with_the_eigenvalue`.
//!
//! Time stepping: dt = 0.01 (omega_1 dt = 0.055: generalized-alpha's period error is
//! ~(omega dt)^2 / 12 = 2.6e-4 of omega, a fortieth of the 1% tolerance), rho_inf = 0.5
//! so that the compression modes (sqrt(k / rho) pi = 99 rad/s at k = 1e6, 990 rad/s at 1e8,
//! omega dt >> 1) are damped within a few steps while the sloshing mode's algorithmic damping
//! (~(omega dt)^3) stays below 1e-4 per period.

mod common;
#[path = "common/slosh.rs"]
mod slosh;

use ancf_core::{ElementKind, Incompressibility, Material, Mesh, NewtonianFluid, PressureSpace};
use slosh::{
    eigen_omega, fit_sine, fit_slosh, hydrostatic_state, omega_compressible, omega_theory,
    slosh_signal, tank, tank_on,
};
use std::sync::Arc;

const A: f64 = 1.0e-4;
const DT: f64 = 0.01;
const RHO_INF: f64 = 0.5;

fn fluid(k: f64, inc: Incompressibility) -> Arc<dyn Material> {
    Arc::new(
        NewtonianFluid::new(1000.0, 1.0e-3, k, 0.0)
            .unwrap()
            .with_incompressibility(inc),
    )
}

/// omega_1 on cells^3 bricks; prints the run's numbers.
fn omega(cells: usize, k: f64, inc: Incompressibility) -> f64 {
    let (m, red) = tank(ElementKind::Brick3843, cells, fluid(k, inc));
    let t_end = 2.0 * 2.0 * std::f64::consts::PI / omega_theory(1.0);
    let e0 = hydrostatic_state(&m, k, 1.0);
    let (w, rel, s) = fit_slosh(slosh_signal(&m, &red, &e0, A, DT, t_end, RHO_INF).unwrap());
    let th = omega_theory(1.0);
    eprintln!(
        "{cells}^3 bricks, {} k = {k:.0e}: omega_1 = {w:.5} rad/s ({:+.3}% vs {th:.5}), fit rms {rel:.1e}; {} steps, {} Newton iterations, {:.1} s",
        inc.name(),
        100.0 * (w / th - 1.0),
        s.steps,
        s.newton_iterations,
        s.wall_time
    );
    w
}

/// The acceptance: within 1% on 4^3 bricks, penalty k = 1e6 and mixed k = 1e8, from the time
/// signal (measured +0.50% and +0.48%).
#[test]
fn free_sloshing_first_mode_frequency() {
    let th = omega_theory(1.0);
    let pen4 = omega(4, 1.0e6, Incompressibility::Penalty);
    let mix4 = omega(4, 1.0e8, Incompressibility::Mixed(PressureSpace::Linear));
    assert!((pen4 / th - 1.0).abs() < 0.01, "penalty 4^3: {pen4}");
    assert!((mix4 / th - 1.0).abs() < 0.01, "mixed 4^3: {mix4}");
}

/// The y-uniform tank mesh `n x 1 x n` (the first mode is uniform in y, which one brick across
/// represents exactly) and its model.
fn tank_2d(n: usize, mat: Arc<dyn Material>) -> (ancf_core::Model, ancf_core::Reduction) {
    let mesh = Mesh::box_mesh([1.0; 3], [n, 1, n], ElementKind::Brick3843, [0.0; 3]).unwrap();
    tank_on(Arc::new(mesh), mat)
}

/// The mesh-convergence order of omega_1, penalty k = 1e6 and mixed (P1) k = 1e8.
///
/// Measured on the discretization's own frequency, the linearized eigenproblem at the
/// hydrostatic state (`slosh::eigen_omega`), on `n x 1 x n` bricks, against the compressible
/// penalty continuum (`slosh::omega_compressible`: 5.54070 rad/s at k = 1e6, whose -0.0077%
/// from potential flow is already a sixth of the 6x1x6 error). Why not the time signal: the
/// initial velocity is the continuum mode, which excites the discrete neighbours (mass overlap
/// 0.98 on 3x1x3, 0.995 on 4x1x4) and the fitted frequency carries them: over two periods it was
/// +2.05% on 3x1x3 against the eigenvalue's +1.08% (the old 3^3 "outlier" of the 2^3, 3^3, 4^3
/// ladder was this, not the odd cell count), over six periods still +0.04..0.08% on 4x1x4, as
/// large as the 6x1x6 discretization error. The time signal is checked against the eigenvalue
/// on 4x1x4 below (that is the extraction's error).
///
/// Measured errors (relative, vs the compressible continuum; examples/slosh_order.rs):
/// penalty 1e6: 3x1x3 +0.99%, 4x1x4 +0.290%, 6x1x6 +0.049% (8x1x8 +0.0077%, 10x1x10 +0.0014%,
/// 12x1x12 +0.0008%); mixed 1e8: +1.084%, +0.338%, +0.069% (8x1x8 +0.0095%): fitted orders over
/// 3, 4, 6 of 4.4 and 4.0. (2x1x2 is -2.0% for both: pre-asymptotic, the sign flips.) The
/// expectation is 4: the brick interpolates complete cubics (energy-norm error O(h^3) for a
/// displacement method, eigenvalue error its square, h^6), but the volumetric constraint is
/// enforced through a pressure that is only linear per element (P1 for the mixed form; the
/// penalty at k = 1e6 behaves alike), whose O(h^2) error bounds the velocity's energy-norm error
/// to O(h^2), so the frequency error goes as h^4 (frequency and omega^2 share the order). Beyond
/// 6 cells the local order rises (6 -> 8: 6.4 penalty, 6.9 mixed) as the P1 part's error falls
/// below the cubic's. Band asserted: 3.5 ... 5.
#[test]
fn first_mode_mesh_convergence_order() {
    let ladder = [3usize, 4, 6];
    let h: Vec<f64> = ladder.iter().map(|&n| 1.0 / n as f64).collect();
    for (k, inc) in [
        (1.0e6, Incompressibility::Penalty),
        (1.0e8, Incompressibility::Mixed(PressureSpace::Linear)),
    ] {
        let reference = omega_compressible(1.0, k);
        let inviscid = || {
            Arc::new(
                NewtonianFluid::new(1000.0, 0.0, k, 0.0)
                    .unwrap()
                    .with_incompressibility(inc),
            ) as Arc<dyn Material>
        };
        let err: Vec<f64> = ladder
            .iter()
            .map(|&n| {
                let (m, red) = tank_2d(n, inviscid());
                let (w, overlap) = eigen_omega(&m, &red, k);
                eprintln!(
                    "{n}x1x{n} {} k = {k:.0e}: omega_1 = {w:.6} ({:+.4}% vs {reference:.6}), mode overlap {overlap:.4}",
                    inc.name(),
                    100.0 * (w / reference - 1.0)
                );
                w / reference - 1.0
            })
            .collect();
        let order = common::fitted_order(&h, &err);
        eprintln!("{} k = {k:.0e}: fitted order {order:.2}", inc.name());
        assert!(
            err.iter().all(|&e| e > 0.0) && err.windows(2).all(|w| w[1] < w[0]),
            "{}: not monotone from above: {err:?}",
            inc.name()
        );
        assert!(
            (3.5..=5.0).contains(&order),
            "{}: order {order} outside 3.5 ... 5 (expected 4)",
            inc.name()
        );
    }
}

/// The frequency extraction: the time signal's omega on 4x1x4 (six periods, the first 0.3 s
/// skipped: the compression transient) against the same mesh's eigenvalue. Measured: the
/// mixed form's signal is 0.04% above (the contamination by the neighbouring discrete modes,
/// less generalized-alpha's period elongation, ~(omega dt)^2 / 12 = 0.026% at dt = 0.01) for a
/// discretization error of 0.34%: asserted below a quarter of it.
#[test]
fn time_signal_agrees_with_the_eigenvalue() {
    let k = 1.0e8;
    let inc = Incompressibility::Mixed(PressureSpace::Linear);
    let reference = omega_compressible(1.0, k);
    let (m0, red0) = tank_2d(4, fluid(k, inc));
    let inviscid: Arc<dyn Material> = Arc::new(
        NewtonianFluid::new(1000.0, 0.0, k, 0.0)
            .unwrap()
            .with_incompressibility(inc),
    );
    let (me, rede) = tank_2d(4, inviscid);
    let (we, _) = eigen_omega(&me, &rede, k);
    let e0 = hydrostatic_state(&m0, k, 1.0);
    let t_end = 6.0 * 2.0 * std::f64::consts::PI / omega_theory(1.0);
    let (ts, ss, _) = slosh_signal(&m0, &red0, &e0, A, DT, t_end, RHO_INF).unwrap();
    let i0 = ts.iter().position(|&t| t >= 0.3).unwrap();
    let th = omega_theory(1.0);
    let (ws, _, rel) = fit_sine(&ts[i0..], &ss[i0..], 0.8 * th, 1.2 * th);
    let (extraction, discretization) = (ws / we - 1.0, we / reference - 1.0);
    eprintln!(
        "4x1x4 mixed: signal {ws:.6}, eigenvalue {we:.6}: extraction {:+.4}%, discretization {:+.4}% (fit rms {rel:.1e})",
        100.0 * extraction,
        100.0 * discretization
    );
    assert!(
        extraction.abs() < 0.25 * discretization.abs(),
        "extraction error {extraction} not far below the discretization error {discretization}"
    );
}
