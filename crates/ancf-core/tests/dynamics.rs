//! Generalized-alpha dynamics on the reduced system (issue 5, first part): free vibration against
//! Euler-Bernoulli, energy conservation at rho_inf = 1, the time-convergence order, a free fall
//! (the gradient coordinates must not be touched by nodal loads), and the soft pendulum driven
//! through prescribed joint points.

mod common;
#[path = "common/pendulum.rs"]
mod pendulum;

use ancf_core::constraint::Rotation;
use ancf_core::dynamics::{DynamicOptions, RunStart};
use ancf_core::interface::max_interface_jump;
use ancf_core::loads::{nodes_on_plane, traction_forces};
use ancf_core::{
    Constraints, Mesh, Model, SaintVenantKirchhoff, StaticOptions, StaticProblem, TimeFunction,
};
use std::sync::Arc;

const L: f64 = 1.0;
const H: f64 = 0.02;
const E: f64 = 1.0e7;
const RHO: f64 = 1000.0;

/// A slender cantilever (L/h = 50, nu = 0) on `n` bricks clamped with positions, r_X2, r_X3
/// fixed: (mesh, model, reduction).
fn slender(n: usize) -> (Arc<Mesh>, Model, ancf_core::Reduction) {
    let (mesh, m) = common::bar(
        [L, H, H],
        [n, 1, 1],
        Arc::new(SaintVenantKirchhoff::new(E, 0.0, RHO).unwrap()),
    );
    let mut c = Constraints::new(mesh.clone());
    for nd in nodes_on_plane(&mesh, 0, 0.0).unwrap() {
        c.fix_node(nd, &[0, 2, 3]).unwrap();
    }
    (mesh, m, c.reduce().unwrap())
}

/// [`slender`] released from the static deflection of a small tip load. Returns (model,
/// reduction, e0).
fn released_cantilever(n: usize) -> (Arc<Mesh>, Model, ancf_core::Reduction, Vec<f64>) {
    let (mesh, m, red) = slender(n);
    let tip = traction_forces(&mesh, 0, L, &|_| [0.0, 0.0, -1e-3 / (H * H)]).unwrap();
    let st = m
        .solve_static_reduced(
            &StaticProblem {
                forces: Some(tip),
                ..Default::default()
            },
            &red,
            &StaticOptions::default(),
        )
        .unwrap();
    (mesh, m, red, st.e)
}

fn tip_z(mesh: &Mesh, e: &[f64]) -> f64 {
    let (el, xi) = mesh.locate([L, H / 2.0, H / 2.0]).unwrap();
    mesh.evaluate(el, xi, e).unwrap().0[2] - H / 2.0
}

/// First bending frequency f1 = 1.8751^2 / (2 pi) sqrt(EI / (rho A L^4)) within 1% (8 bricks;
/// shear and rotary inertia shift it by ~(h/L)^2), measured from the upward zero crossings of the
/// tip over three periods; the total energy (kinetic + strain) at rho_inf = 1 stays within 1e-3
/// of its initial value (no external work: the supports are fixed).
#[test]
fn free_vibration_frequency_and_energy() {
    let (mesh, m, red, e0) = released_cantilever(8);
    let i = H.powi(4) / 12.0;
    let f1 = 1.875104f64.powi(2) / (2.0 * std::f64::consts::PI)
        * (E * i / (RHO * H * H * L.powi(4))).sqrt();
    let period = 1.0 / f1;
    let opts = DynamicOptions {
        dt: period / 200.0,
        t_end: 3.2 * period,
        rho_inf: 1.0,
        ..Default::default()
    };
    let mut samples = Vec::new();
    let mut energy = Vec::new();
    let v0 = vec![0.0; m.n_dofs()];
    let sum = m
        .simulate(&red, &e0, &v0, &opts, &mut |info, e, _| {
            samples.push((info.t, tip_z(&mesh, e)));
            energy.push(info.kinetic + info.strain);
            Ok(())
        })
        .unwrap();
    let mut crossings = Vec::new();
    for w in samples.windows(2) {
        if w[0].1 < 0.0 && w[1].1 >= 0.0 {
            let t = w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1);
            crossings.push(t);
        }
    }
    assert!(crossings.len() >= 3, "crossings {crossings:?}");
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let err = (measured - period).abs() / period;
    let drift = energy
        .iter()
        .map(|w| (w - energy[0]).abs())
        .fold(0.0, f64::max)
        / energy[0];
    eprintln!(
        "free vibration: period {measured:.5} s vs Euler-Bernoulli {period:.5} s (rel. {err:.2e}); energy drift {drift:.2e}; {} steps, {} Newton iterations",
        sum.steps, sum.newton_iterations
    );
    assert!(err < 0.01, "period error {err}");
    assert!(drift < 1e-3, "energy drift {drift}");
}

/// Observed order of accuracy on a smooth problem: the cantilever from rest under a tip load
/// ramped as (1 - cos(w t))/2 (zero initial rate, so no mode is kicked), tip displacement at
/// t = T1/2 with rho_inf = 0.8, steps T1/32, /64, /128 against T1/1024: close to 2.
#[test]
fn time_convergence_order() {
    let (mesh, m, red) = slender(4);
    let i = H.powi(4) / 12.0;
    let period = 2.0 * std::f64::consts::PI
        / 1.875104f64.powi(2)
        / (E * i / (RHO * H * H * L.powi(4))).sqrt();
    let w = 2.0 * std::f64::consts::PI / period;
    let tip = traction_forces(&mesh, 0, L, &|_| [0.0, 0.0, -1e-3 / (H * H)]).unwrap();
    let e0 = mesh.reference_state().to_vec();
    let v0 = vec![0.0; m.n_dofs()];
    let run = |dt: f64| {
        let mut last = 0.0;
        let opts = DynamicOptions {
            dt,
            t_end: 0.5 * period,
            rho_inf: 0.8,
            tolerance: 1e-13,
            forces: Some(tip.clone()),
            // (1 - cos(w t)) / 2 = 1/2 - 1/2 sin(w t + pi/2)
            force_scale: Some(TimeFunction::Harmonic {
                offset: 0.5,
                amplitude: -0.5,
                omega: w,
                phase: std::f64::consts::FRAC_PI_2,
            }),
            ..Default::default()
        };
        m.simulate(&red, &e0, &v0, &opts, &mut |_, e, _| {
            last = tip_z(&mesh, e);
            Ok(())
        })
        .unwrap();
        last
    };
    let reference = run(period / 1024.0);
    let errs: Vec<f64> = [32.0, 64.0, 128.0]
        .iter()
        .map(|&k| (run(period / k) - reference).abs())
        .collect();
    let p1 = (errs[0] / errs[1]).log2();
    let p2 = (errs[1] / errs[2]).log2();
    eprintln!("time convergence: errors {errs:?} (tip ~{reference:.3e}), observed orders {p1:.2}, {p2:.2}");
    assert!(
        p1 > 1.7 && p1 < 2.4 && p2 > 1.7 && p2 < 2.4,
        "orders {p1}, {p2}"
    );
}

/// A free bar falling under gravity from rest: every material point accelerates at exactly g
/// from the first step on (the position of the tip after each step is -g t^2 / 2), and the bar
/// stays undeformed (strain energy at round-off). Chrono 10's HHT gave -40 m/s^2 at the tip of
/// exactly this case (nodal gradients zeroed when loading nodal forces).
#[test]
fn free_fall_is_exact() {
    let (mesh, m) = common::bar([1.0, 0.2, 0.2], [4, 1, 1], common::paper_svk());
    let red = Constraints::new(mesh.clone()).reduce().unwrap();
    let g = 9.81;
    let opts = DynamicOptions {
        dt: 1e-2,
        t_end: 0.1,
        rho_inf: 0.5,
        gravity: Some([0.0, 0.0, -g]),
        ..Default::default()
    };
    let e0 = mesh.reference_state().to_vec();
    let v0 = vec![0.0; m.n_dofs()];
    m.simulate(&red, &e0, &v0, &opts, &mut |info, e, _| {
        let z = tip_z_of(&mesh, e);
        let exact = -0.5 * g * info.t * info.t;
        assert!(
            (z - exact).abs() < 1e-10,
            "t = {}: tip z {z} vs {exact}",
            info.t
        );
        assert!(info.strain.abs() < 1e-12, "strain energy {}", info.strain);
        Ok(())
    })
    .unwrap();
}

fn tip_z_of(mesh: &Mesh, e: &[f64]) -> f64 {
    let (el, xi) = mesh.locate([1.0, 0.1, 0.2]).unwrap();
    mesh.evaluate(el, xi, e).unwrap().0[2] - 0.2
}

/// The soft pendulum (paper Sections 2.1 and 5.2): a rigid body driven about X2 at
/// phi(t) = 2 omega t, omega = 1 rad/s, holds the bar (two bricks 1 x 0.2 x 0.2 m, rho = 1500,
/// E = 1.2 MPa, nu = 0.3 (our choice; the paper gives none), Neo-Hookean, no gravity) through four
/// spherical joints at the corners of its end face. With the driven revolute joint the body's
/// motion is prescribed, so each joint is a prescribed motion of a material point, linear in e:
/// r(O_i, t) = c + R(phi(t)) (O_i - c), eliminated with the other linear constraints. Runs to
/// t = 2 s with and without the curvature conditions; with them the r_X1 jump at the interface
/// centre B stays at round-off; the joints hold to round-off.
#[test]
fn soft_pendulum_two_bricks() {
    let (mesh, m) = pendulum::bar();
    let omega = 1.0;
    let rate = 2.0 * omega;
    let cz = 0.1; // the revolute axis passes through the end-face centre line (X1 = 0, X3 = 0.1)
    for with_curvature in [false, true] {
        let rot = Rotation {
            axis: [0.0, 1.0, 0.0],
            point: [0.0, 0.0, cz],
            rate,
        };
        let red = pendulum::driven(&mesh, &rot, with_curvature);
        // initial velocity: rigid rotation at rate about the axis (consistent with every constraint)
        let e0 = mesh.reference_state().to_vec();
        let v0 = rot.rigid_velocity(&mesh).unwrap();
        let opts = DynamicOptions {
            dt: 2e-3,
            t_end: 2.0,
            rho_inf: 0.8,
            ..Default::default()
        };
        let mut worst_jump: f64 = 0.0;
        let mut worst_violation: f64 = 0.0;
        let mut tip = [0.0; 3];
        let sum = m
            .simulate(&red, &e0, &v0, &opts, &mut |info, e, _| {
                worst_violation = worst_violation.max(info.constraint_violation);
                let b = ancf_core::interface::interface_jump(&mesh, 0, 1, [1.0, 0.1, 0.1], e)?;
                worst_jump = worst_jump.max(b.column(0).amax());
                let (el, xi) = mesh.locate([2.0, 0.1, 0.1])?;
                let r = mesh.evaluate(el, xi, e)?.0;
                tip = [r[0], r[1], r[2]];
                Ok(())
            })
            .unwrap();
        eprintln!(
            "soft pendulum (two bricks, curvature {with_curvature}): n_reduced {}, {} steps ({} rejected), {} Newton iterations, {:.2} s wall; max r_X1 jump at B {worst_jump:.3e}, max joint violation {worst_violation:.1e}, tip A at t = 2 s {tip:?}",
            red.n_reduced, sum.steps, sum.rejected_steps, sum.newton_iterations, sum.wall_time
        );
        assert!((sum.t_final - 2.0).abs() < 1e-12);
        assert!(worst_violation < 1e-10);
        if with_curvature {
            assert!(
                worst_jump < 1e-10,
                "r_X1 jump with curvature conditions {worst_jump}"
            );
            let full = max_interface_jump(&mesh, 0, 1, &e0, 5).unwrap();
            assert!(full.amax() < 1e-12);
        } else {
            assert!(
                worst_jump > 1e-4,
                "the free bar should show a jump: {worst_jump}"
            );
        }
    }
}

/// The explicit central-difference scheme for comparison: below its critical step it gives the
/// same first period as Euler-Bernoulli (and as the implicit run); above it the run is refused
/// with a message naming the critical step.
#[test]
fn explicit_central_differences() {
    let (mesh, m, red, e0) = released_cantilever(4);
    let h_crit = m.critical_step(&red, &e0).unwrap();
    let i = H.powi(4) / 12.0;
    let period = 2.0 * std::f64::consts::PI
        / 1.875104f64.powi(2)
        / (E * i / (RHO * H * H * L.powi(4))).sqrt();
    eprintln!("explicit: critical step {h_crit:.3e} s for a first period of {period:.3} s");
    let v0 = vec![0.0; m.n_dofs()];
    let mut samples = Vec::new();
    let opts = DynamicOptions {
        dt: 0.9 * h_crit,
        t_end: 0.27 * period,
        ..Default::default()
    };
    let sum = m
        .simulate_explicit(RunStart::new(&red, &e0, &v0, &opts), &mut |info, e, _| {
            samples.push((info.t, tip_z(&mesh, e)));
            Ok(())
        })
        .unwrap();
    let mut crossings = Vec::new();
    for w in samples.windows(2) {
        if w[0].1 < 0.0 && w[1].1 >= 0.0 {
            crossings.push(w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1));
        }
    }
    // the release starts at the lowest point: the first upward crossing is at T/4
    let quarter = crossings[0];
    let err = (4.0 * quarter - period).abs() / period;
    eprintln!(
        "explicit: {} steps, quarter period {quarter:.4} s -> period error {err:.2e}",
        sum.steps
    );
    // the first crossing of a release from the static shape carries the higher modes: 3%
    assert!(err < 0.03, "period error {err}");
    let too_big = DynamicOptions {
        dt: 2.0 * h_crit,
        t_end: 0.1,
        ..Default::default()
    };
    let msg = m
        .simulate_explicit(RunStart::new(&red, &e0, &v0, &too_big), &mut |_, _, _| {
            Ok(())
        })
        .unwrap_err()
        .to_string();
    assert!(msg.contains("critical step"), "{msg}");
}

/// Kelvin-Voigt damping: with retardation time alpha, a linear mode of frequency omega decays
/// at the damping ratio zeta = alpha omega / 2. The slender cantilever released from a static
/// deflection, alpha set for zeta_1 = 0.02 on the Euler-Bernoulli first mode, rho_inf = 1 (no
/// numerical damping): the logarithmic decrement of the tip's peaks gives zeta within 3%, and
/// kinetic + strain + dissipated energy stays at the initial strain energy within 1%: the
/// dissipated energy integrates the viscous power by the trapezoidal rule, an O(h^2) error
/// dominated by the strongly damped higher modes of the first period (measured 2.1e-2, 5.9e-3,
/// 1.6e-3 at T/100, T/200, T/400).
#[test]
fn kelvin_voigt_damping_ratio_and_energy_balance() {
    let (mesh, _, red, e0) = released_cantilever(8);
    let i = H.powi(4) / 12.0;
    let omega1 = 1.875104f64.powi(2) * (E * i / (RHO * H * H * L.powi(4))).sqrt();
    let zeta = 0.02;
    let alpha = 2.0 * zeta / omega1;
    let m = Model::new(
        mesh.clone(),
        Arc::new(
            SaintVenantKirchhoff::new(E, 0.0, RHO)
                .unwrap()
                .with_damping(alpha)
                .unwrap(),
        ),
    )
    .unwrap();
    let period = 2.0 * std::f64::consts::PI / omega1;
    let opts = DynamicOptions {
        dt: period / 200.0,
        t_end: 5.2 * period,
        rho_inf: 1.0,
        ..Default::default()
    };
    let mut samples = Vec::new();
    let mut balance: f64 = 0.0;
    let mut u0 = None;
    let mut last_dissipated = 0.0;
    m.simulate(
        &red,
        &e0,
        &vec![0.0; m.n_dofs()],
        &opts,
        &mut |info, e, _| {
            samples.push((info.t, tip_z(&mesh, e)));
            let u0 = *u0.get_or_insert(info.strain);
            balance = balance.max((info.kinetic + info.strain + info.dissipated - u0).abs() / u0);
            last_dissipated = info.dissipated / u0;
            Ok(())
        },
    )
    .unwrap();
    // peaks of -tip_z (the release is downward): parabolic interpolation of local maxima
    let mut peaks = Vec::new();
    for w in samples.windows(3) {
        let (a, b, c) = (-w[0].1, -w[1].1, -w[2].1);
        if b > a && b >= c && b > 0.0 {
            let d = a - 2.0 * b + c;
            peaks.push(b - 0.125 * (a - c) * (a - c) / d);
        }
    }
    assert!(peaks.len() >= 4, "peaks {peaks:?}");
    // skip the first cycle (higher modes, damped faster, are still present)
    let n = peaks.len() - 1;
    let delta = (peaks[1] / peaks[n]).ln() / (n - 1) as f64;
    let measured =
        delta / (4.0 * std::f64::consts::PI * std::f64::consts::PI + delta * delta).sqrt();
    let err = (measured - zeta).abs() / zeta;
    eprintln!(
        "Kelvin-Voigt: zeta {measured:.5} vs alpha omega / 2 = {zeta} (rel. {err:.2e}) over {} peaks; energy balance {balance:.1e}, dissipated {last_dissipated:.3} of U0",
        peaks.len()
    );
    assert!(err < 0.03, "damping ratio {measured} vs {zeta}");
    assert!(balance < 1e-2, "energy balance {balance}");
    assert!(
        last_dissipated > 0.5,
        "most of the energy is dissipated after 5 periods"
    );
}

/// A Kelvin-Voigt solid whose stiffness is the structured terms alone (the tangent before
/// issue 21: the viscous stress in the geometric term only, `F dS_v/dF` left out), claimed
/// symmetric: Newton on it is a quasi-Newton iteration.
#[derive(Debug)]
struct WithoutViscousStiffness(SaintVenantKirchhoff);

impl ancf_core::Material for WithoutViscousStiffness {
    fn kind(&self) -> ancf_core::material::MaterialKind {
        self.0.kind()
    }
    fn density(&self) -> f64 {
        self.0.density()
    }
    fn energy_density(&self, f: &nalgebra::Matrix3<f64>) -> f64 {
        self.0.energy_density(f)
    }
    fn second_pk(
        &self,
        f: &nalgebra::Matrix3<f64>,
        fd: &nalgebra::Matrix3<f64>,
    ) -> nalgebra::Matrix3<f64> {
        self.0.second_pk(f, fd)
    }
    fn tangent_terms(
        &self,
        f: &nalgebra::Matrix3<f64>,
        fd: &nalgebra::Matrix3<f64>,
    ) -> ancf_core::material::TangentTerms {
        self.0.tangent_terms(f, fd)
    }
    fn damping_terms(
        &self,
        f: &nalgebra::Matrix3<f64>,
        fd: &nalgebra::Matrix3<f64>,
    ) -> Option<ancf_core::material::TangentTerms> {
        self.0.damping_terms(f, fd)
    }
    fn is_rate_dependent(&self) -> bool {
        self.0.is_rate_dependent()
    }
    fn elastic_constants(&self) -> Option<(f64, f64)> {
        self.0.elastic_constants()
    }
}

/// Newton's residual norms on one implicit step (trapezoidal Newmark, beta = 1/4, gamma = 1/2,
/// unknown e1, predictor e0 + h v0): `R = M a1 + Q(e1, v1)` with the iteration matrix
/// `M / (beta h^2) + gamma / (beta h) C + K`, assembled from the model and solved dense.
fn newton_residuals(m: &Model, e0: &[f64], v0: &[f64], h: f64, iterations: usize) -> Vec<f64> {
    let (beta, gamma) = (0.25, 0.5);
    let n = m.n_dofs();
    let mass = m.mass_matrix().to_dense();
    let mut e1: Vec<f64> = e0.iter().zip(v0).map(|(e, v)| e + h * v).collect();
    let mut out = Vec::new();
    for _ in 0..=iterations {
        // a0 = 0: a1 = (e1 - e0 - h v0) / (beta h^2), v1 = v0 + h gamma a1
        let a1: Vec<f64> = (0..n)
            .map(|i| (e1[i] - e0[i] - h * v0[i]) / (beta * h * h))
            .collect();
        let v1: Vec<f64> = (0..n).map(|i| v0[i] + h * gamma * a1[i]).collect();
        let q = m.internal_forces_with_velocity(&e1, Some(&v1)).unwrap();
        let r: Vec<f64> = (0..n)
            .map(|i| q[i] + (0..n).map(|j| mass[i][j] * a1[j]).sum::<f64>())
            .collect();
        out.push(common::norm(&r));
        if out.last() == Some(&0.0) {
            break;
        }
        let mut k = m.pattern();
        m.add_tangent(&e1, Some(&v1), 1.0, &mut k).unwrap();
        m.add_damping(&e1, &v1, gamma / (beta * h), &mut k).unwrap();
        let kd = k.to_dense();
        let jac = nalgebra::DMatrix::from_fn(n, n, |i, j| kd[i][j] + mass[i][j] / (beta * h * h));
        let d = jac
            .lu()
            .solve(&nalgebra::DVector::from_vec(r))
            .expect("the iteration matrix is regular");
        for (x, dx) in e1.iter_mut().zip(d.iter()) {
            *x -= dx;
        }
    }
    out
}

/// Issue 21: with the viscous stiffness `F dS_v/dF` in the tangent, Newton on a damped solid's
/// implicit step converges quadratically: `r_{k+1} / r_k^2` (residuals relative to the first)
/// stays bounded while the residual falls from 1 to round-off, in at most 5 iterations. Without
/// it (the tangent before, [`WithoutViscousStiffness`]) the same step contracts linearly, by a
/// fixed factor ~ alpha |F'| / (1 + gamma alpha / (beta h) + ...) per iteration. The state: a
/// free 2-brick block stretched and sheared 15 % (F = I + 0.15 X) and moving with a strain
/// rate of 20 /s (plus a random part), alpha = 0.05 s (the viscous stress as large as the
/// elastic one), h = 0.02 s. Then the real integrator (generalized-alpha, full Newton: no
/// Jacobian reuse, no symmetrized matrix) needs fewer iterations on 10 such steps.
#[test]
fn kelvin_voigt_newton_converges_quadratically() {
    let svk = SaintVenantKirchhoff::new(1.0e6, 0.3, 1000.0)
        .unwrap()
        .with_damping(0.05)
        .unwrap();
    let (mesh, full) = common::bar([1.0, 0.5, 0.5], [2, 1, 1], Arc::new(svk));
    let quasi = Model::new(mesh.clone(), Arc::new(WithoutViscousStiffness(svk))).unwrap();
    assert!(!full.has_symmetric_tangent() && quasi.has_symmetric_tangent());
    let x = nalgebra::Matrix3::new(0.3, -0.8, 0.5, 0.9, -0.2, -0.6, 0.1, 0.7, -0.4);
    let reference = mesh.reference_state().to_vec();
    let e0 = common::affine_state(
        &mesh,
        &reference,
        &(nalgebra::Matrix3::identity() + x * 0.15),
        [0.0; 3],
    );
    let g = nalgebra::Matrix3::new(0.5, 1.0, -0.3, -0.7, 0.2, 0.9, 0.4, -0.6, -0.5) * 20.0;
    let rand = common::random_state(&mesh, 0.02, 9);
    let v0: Vec<f64> = common::affine_state(&mesh, &reference, &g, [0.0; 3])
        .iter()
        .zip(rand.iter().zip(&reference))
        .map(|(v, (r, x))| v + 20.0 * (r - x))
        .collect();
    let h = 0.02;
    let rel = |r: Vec<f64>| r.iter().map(|x| x / r[0]).collect::<Vec<_>>();
    let new = rel(newton_residuals(&full, &e0, &v0, h, 8));
    let old = rel(newton_residuals(&quasi, &e0, &v0, h, 8));
    let new_s = sci(&new);
    eprintln!("full Newton:  {new_s}");
    let old_s = sci(&old);
    eprintln!("before (quasi-Newton): {old_s}");
    let quadratic: Vec<f64> = new.windows(2).map(|w| w[1] / (w[0] * w[0])).collect();
    let linear: Vec<f64> = old.windows(2).map(|w| w[1] / w[0]).collect();
    let linear_s = sci(&linear);
    let quadratic_s = sci(&quadratic);
    eprintln!("full: r_k+1 / r_k^2 = {quadratic_s}; before: r_k+1 / r_k = {linear_s}");
    // converged to round-off (1e-13 of the first residual) within 5 iterations ...
    let done = new
        .iter()
        .position(|&r| r < 1e-13)
        .expect("full Newton converges");
    assert!(done <= 5, "full Newton took {done} iterations: {new_s}");
    // ... quadratically: every step above round-off squares the residual (times a bound)
    for (k, w) in new.windows(2).enumerate().take(done) {
        if w[1] > 1e-12 {
            assert!(
                w[1] < 10.0 * w[0] * w[0],
                "iteration {k}: r {:.2e} -> {:.2e} is not quadratic",
                w[0],
                w[1]
            );
        }
    }
    // the quasi-Newton iteration: linear, the same contraction every iteration
    let mid = &linear[1..5];
    assert!(
        mid.iter().all(|&c| c > 1e-3 && c < 0.5),
        "the tangent without F dS_v/dF should contract linearly: {linear_s}"
    );
    assert!(
        old[done] > 1e3 * new[done].max(1e-16),
        "at iteration {done} the quasi-Newton residual {:.2e} should lag far behind",
        old[done]
    );

    // the integrator: 10 steps of generalized-alpha with full Newton
    let red = Constraints::new(mesh.clone()).reduce().unwrap();
    let opts = DynamicOptions {
        dt: h,
        t_end: 10.0 * h,
        reuse_jacobian: false,
        symmetric_iteration_matrix: false,
        tolerance: 1e-12,
        ..Default::default()
    };
    let iterations = |m: &Model| {
        m.simulate(&red, &e0, &v0, &opts, &mut |_, _, _| Ok(()))
            .unwrap()
            .newton_iterations
    };
    let (it_full, it_quasi) = (iterations(&full), iterations(&quasi));
    eprintln!(
        "generalized-alpha, 10 steps: {it_full} Newton iterations (full), {it_quasi} (before)"
    );
    assert!(
        it_full < it_quasi,
        "full Newton took {it_full} iterations, the quasi-Newton {it_quasi}"
    );
}

/// `[1.00e0, 2.50e-3, ...]` (the Debug list of a vector in scientific notation).
fn sci(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    format!("[{}]", items.join(", "))
}
