//! The hex8 fluid's stiffening hourglass control and corner barrier (issue 21 point 3,
//! src/hourglass.rs "The stiffening control", "The corner barrier"):
//!
//! - forces = gradient of the energy and tangent = derivative of the forces (central
//!   differences) at a state where the quartic term dominates, the tangent symmetric;
//! - objectivity of both laws: a rigid motion of a deformed (hourglassed) state leaves the
//!   energy unchanged and rotates forces and tangent with the body; a rigidly rotated rest state
//!   has no hourglass force (the reference Flanagan-Belytschko control has that property too:
//!   `r_q = sum_a g_qa x_a` rotates with the body);
//! - the violent slosh (scenes/sloshing_hex8.toml on 6^3 cells shaken at three times the
//!   paper's amplitude) that folds an element with the linear control at the default modulus
//!   runs untangled with the stiffening one and with the corner barrier (the default);
//! - the corner barrier (`hourglass = "barrier"`): the same derivative and objectivity checks,
//!   and bitwise the linear law while every corner is above its onset.

mod common;
#[path = "common/spectrum.rs"]
mod spectrum;

use ancf_core::material::{HourglassControl, Incompressibility, PressureSpace};
use ancf_core::scene::Scene;
use ancf_core::{Mesh, Model, NewtonianFluid};
use nalgebra::{DMatrix, Matrix3, Vector3};
use rand::Rng;
use spectrum::dense;
use std::sync::Arc;

fn fluid(hg: f64, control: HourglassControl) -> NewtonianFluid {
    NewtonianFluid::new(1000.0, 1e-3, 1e6, 0.0)
        .unwrap()
        .with_incompressibility(Incompressibility::Mixed(PressureSpace::Constant))
        .with_pressure_stabilization(0.0)
        .unwrap()
        .with_hourglass_modulus(hg)
        .unwrap()
        .with_hourglass_control(control)
        .unwrap()
}

const STIFF: HourglassControl = HourglassControl::Stiffening { amplitude: 0.1 };
/// The corner barrier at an onset J_t = 0.9 that some corners of the noisy test states pass
/// and some do not.
const BARRIER: HourglassControl = HourglassControl::Barrier { amplitude: 0.1 };

fn distorted_box() -> Mesh {
    common::distorted_hex8_box()
}

fn model(mesh: &Mesh, f: NewtonianFluid) -> Model {
    Model::new(Arc::new(mesh.clone()), Arc::new(f)).unwrap()
}

/// The reference state plus uniform noise of `amp` per coordinate (seeded).
fn noisy(mesh: &Mesh, amp: f64, seed: u64) -> Vec<f64> {
    let mut rng = common::rng(seed);
    mesh.reference_state()
        .iter()
        .map(|x| x + amp * rng.random_range(-1.0..1.0))
        .collect()
}

fn diff(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

fn amax(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |s, x| s.max(x.abs()))
}

/// Central differences (step 1e-6 of the unit element: truncation ~1e-12 relative, round-off
/// ~1e-10 of |Q|) at a state with mode amplitudes eps ~ 0.1-0.3 (noise 0.12 on elements of side
/// 1), where the quartic term is as large as the quadratic one or larger (checked: the
/// stiffening hourglass force is > 1.5 times the linear one's): |Q - dU/de| < 1e-6 |Q|,
/// |K - dQ/de| < 1e-6 |K|, K symmetric to 1e-12 |K|.
///
/// The same for the corner barrier (`beta(J) = (J_t - J)^3 / (J J_t^2)`, C2 at the onset), at
/// an onset J_t = 0.9 that some corners of the state pass and some do not.
#[test]
fn stiffening_forces_and_tangent_are_the_energy_derivatives() {
    for control in [STIFF, BARRIER] {
        println!("{control:?}");
        check_derivatives(control);
    }
}

fn check_derivatives(control: HourglassControl) {
    let mesh = distorted_box();
    let hg = 5.0e4;
    let with = model(&mesh, fluid(hg, control));
    let linear = model(&mesh, fluid(hg, HourglassControl::Linear));
    let without = model(&mesh, fluid(0.0, control));
    let e = noisy(&mesh, 0.12, 11);
    let q = with.internal_forces(&e).unwrap();
    let q0 = without.internal_forces(&e).unwrap();
    let ratio = amax(&diff(&q, &q0)) / amax(&diff(&linear.internal_forces(&e).unwrap(), &q0));
    println!("stiffening / linear hourglass force: {ratio:.2}");
    assert!(ratio > 1.2, "the stiffening term is not active: {ratio}");
    let kd = dense(&with.tangent_stiffness(&e).unwrap());
    let asym = (&kd - kd.transpose()).amax();
    let h = 1e-6;
    let (mut err_q, mut err_k) = (0.0f64, 0.0f64);
    for j in 0..e.len() {
        let (ep, em) = common::plus_minus(&e, j, h);
        let du = (with.strain_energy(&ep).unwrap() - with.strain_energy(&em).unwrap()) / (2.0 * h);
        err_q = err_q.max((du - q[j]).abs());
        let dq = diff(
            &with.internal_forces(&ep).unwrap(),
            &with.internal_forces(&em).unwrap(),
        );
        for (i, d) in dq.iter().enumerate() {
            err_k = err_k.max((d / (2.0 * h) - kd[(i, j)]).abs());
        }
    }
    println!(
        "stiffening FD: |Q - dU/de| {err_q:.2e} of |Q| {:.2e}; |K - dQ/de| {err_k:.2e} of |K| \
         {:.2e}; |K - K^T| {asym:.2e}",
        amax(&q),
        kd.amax()
    );
    assert!(err_q < 1e-6 * amax(&q), "force vs energy: {err_q}");
    assert!(err_k < 1e-6 * kd.amax(), "tangent vs forces: {err_k}");
    assert!(asym < 1e-12 * kd.amax(), "tangent not symmetric: {asym}");
}

/// Above its onset the barrier is the linear law exactly (the accuracy argument of the
/// default: a slosh whose corners stay above J_t runs as with the linear control): at noise
/// 0.002 (every corner ratio above 0.98) forces, tangent and energy are bitwise the linear
/// law's, and at the test state above (noise 0.12) they are not.
#[test]
fn barrier_is_the_linear_law_above_its_onset() {
    let mesh = distorted_box();
    let hg = 5.0e4;
    let bar = model(&mesh, fluid(hg, BARRIER));
    let lin = model(&mesh, fluid(hg, HourglassControl::Linear));
    let small = noisy(&mesh, 0.002, 3);
    assert_eq!(
        bar.internal_forces(&small).unwrap(),
        lin.internal_forces(&small).unwrap()
    );
    assert_eq!(
        bar.strain_energy(&small).unwrap(),
        lin.strain_energy(&small).unwrap()
    );
    assert_eq!(
        dense(&bar.tangent_stiffness(&small).unwrap()),
        dense(&lin.tangent_stiffness(&small).unwrap())
    );
    let large = noisy(&mesh, 0.12, 11);
    assert_ne!(
        bar.internal_forces(&large).unwrap(),
        lin.internal_forces(&large).unwrap()
    );
}

/// Per node, `R v` of a global vector of node 3-vectors.
fn rotate(r: &Matrix3<f64>, v: &[f64]) -> Vec<f64> {
    v.chunks(3)
        .flat_map(|c| {
            let w = r * Vector3::new(c[0], c[1], c[2]);
            [w[0], w[1], w[2]]
        })
        .collect()
}

/// Objectivity, for the stiffening and the linear law, of the hourglass part alone (the
/// difference of two models): a rigid motion `x -> R x + c` (1.1 rad about a skew axis) of a
/// deformed state (noise 0.1) leaves the energy unchanged (1e-12 relative), maps the forces to
/// `R f` and the tangent to `R K R^T` (1e-10 of their size); a rigidly moved rest state has no
/// hourglass force and energy (1e-9 of the force scale G_hg h_e |x|).
#[test]
fn hourglass_control_is_objective() {
    let mesh = distorted_box();
    let hg = 5.0e4;
    let r = common::rotation([0.3, -0.5, 0.8], 1.1);
    let c = [0.4, -0.7, 0.2];
    let y = noisy(&mesh, 0.1, 5);
    let x = common::affine_state(&mesh, &y, &r, c);
    let rest = common::affine_state(&mesh, mesh.reference_state(), &r, c);
    let without = model(&mesh, fluid(0.0, STIFF));
    let n = mesh.n_nodes();
    // the block-diagonal rotation of all nodes
    let big = DMatrix::from_fn(3 * n, 3 * n, |i, j| {
        if i / 3 == j / 3 {
            r[(i % 3, j % 3)]
        } else {
            0.0
        }
    });
    for control in [STIFF, BARRIER, HourglassControl::Linear] {
        let with = model(&mesh, fluid(hg, control));
        let part_f = |e: &[f64]| {
            diff(
                &with.internal_forces(e).unwrap(),
                &without.internal_forces(e).unwrap(),
            )
        };
        let part_w = |e: &[f64]| with.strain_energy(e).unwrap() - without.strain_energy(e).unwrap();
        let part_k = |e: &[f64]| {
            dense(&with.tangent_stiffness(e).unwrap())
                - dense(&without.tangent_stiffness(e).unwrap())
        };
        let (wy, wx) = (part_w(&y), part_w(&x));
        let (fy, fx) = (part_f(&y), part_f(&x));
        let df = amax(&diff(&fx, &rotate(&r, &fy)));
        let ky = part_k(&y);
        let dk = (part_k(&x) - &big * &ky * big.transpose()).amax();
        let f_rest = amax(&part_f(&rest));
        let w_rest = part_w(&rest);
        println!(
            "{}: W {wy:.6e} -> {wx:.6e} J, |f(Rx) - R f(x)| {df:.2e} of {:.2e}, \
             |K(Rx) - R K R^T| {dk:.2e} of {:.2e}; rotated rest state: force {f_rest:.2e}, energy \
             {w_rest:.2e}",
            control.name(),
            amax(&fy),
            ky.amax()
        );
        assert!(wy > 1.0, "a deformed state has hourglass energy: {wy}");
        assert!((wx - wy).abs() < 1e-12 * wy, "energy not invariant");
        assert!(df < 1e-10 * amax(&fy), "forces do not rotate: {df}");
        assert!(dk < 1e-10 * ky.amax(), "tangent does not rotate: {dk}");
        assert!(
            f_rest < 1e-9 * hg,
            "force of a rotated rest state: {f_rest}"
        );
        assert!(
            w_rest.abs() < 1e-9 * hg,
            "energy of a rotated rest state: {w_rest}"
        );
    }
}

/// scenes/sloshing_hex8.toml at the default control (modulus 0.2 rho g h = 1962 Pa) on 6^3
/// cells, the container shaken at three times the paper's amplitude (0.9 m at 3 rad/s) for
/// 1.4 s. The linear law folds an element at the x- / y- wall / free-surface corner (measured:
/// J_min 0.60 at t = 1.0 s, 0.12 at 1.1 s, inverted at t = 1.18 s, the run stops naming
/// `material.hourglass_modulus`); the stiffening law, the same modulus, runs the 1.4 s with
/// every value finite and the smallest corner Jacobian ratio over the run above 0.2; the
/// corner barrier (the default) runs it with every corner ratio positive.
#[test]
fn stiffening_control_keeps_the_violent_slosh_untangled() {
    let scene = |control: &str| {
        let law = format!("hourglass_modulus = 1962.0\nhourglass = \"{control}\"");
        Scene::from_toml(&common::sloshing_hex8(6, 0.9, 1.4, &law)).unwrap()
    };
    let err = scene("linear")
        .run_dynamic(&mut |_, _, _, _| Ok(()))
        .unwrap_err()
        .to_string();
    println!("linear: {err}");
    assert!(
        err.contains("non-finite stress in element") && err.contains("material.hourglass"),
        "{err}"
    );
    for (control, floor) in [("stiffening", 0.2), ("barrier", 0.0)] {
        let s = scene(control);
        let mesh = s.build_mesh().unwrap();
        let x0 = mesh.reference_state().to_vec();
        let (mut rows, mut jmin, mut t_end) = (0, f64::INFINITY, 0.0);
        s.run_dynamic(&mut |_, t, v, e| {
            assert!(v.iter().all(|x| x.is_finite()), "t = {t}: {v:?}");
            rows += 1;
            t_end = t;
            for el in 0..mesh.n_elements() {
                for xi in 0..8 {
                    let p = [(xi & 1) as f64, ((xi >> 1) & 1) as f64, (xi >> 2) as f64];
                    let sh = mesh.effective_shape(el, p, false);
                    let j = mesh.parameter_gradient(el, &sh, e).determinant()
                        / mesh.parameter_gradient(el, &sh, &x0).determinant();
                    jmin = jmin.min(j);
                }
            }
            Ok(())
        })
        .unwrap();
        println!("{control}: {rows} rows to t = {t_end}, J_min {jmin:.3}");
        assert!(t_end > 1.39, "{control}: {t_end}");
        assert!(jmin > floor, "{control}: J_min {jmin}");
    }
}
