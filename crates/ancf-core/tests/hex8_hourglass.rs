//! The hex8 fluid with selective volumetric integration and hourglass control, through `Model`
//! (src/hourglass.rs, `incompressibility = "mixed_constant"`, `hourglass_modulus`):
//!
//! - consistency: forces = gradient of the energy, tangent = derivative of the forces (central
//!   differences), zero hourglass force and energy for any affine motion (rigid motion, the
//!   patch test's homogeneous deformation) on a distorted mesh, refused on a non-hex8 mesh;
//! - the linearized spectrum of the water cube in the open tank (1 m, k = 1e6 Pa, walls x-, x+,
//!   y-, y+, bottom) at the hydrostatic state: the number of modes with omega^2 < 0 and the
//!   first sloshing frequency against potential flow `omega_1 = sqrt(g k1 tanh(k1 h))`,
//!   `k1 = pi`, = 5.541 rad/s ("sloshing": the stable mode closest, mass-weighted, to the
//!   potential-flow mode `grad(cos(pi X1) cosh(pi X3))`), with the fitted order;
//! - a short run of scenes/sloshing_hex8.toml with every output finite.

mod common;
#[path = "common/spectrum.rs"]
mod spectrum;

use ancf_core::material::{Incompressibility, PressureSpace};
use ancf_core::scene::build::parts;
use ancf_core::scene::Scene;
use ancf_core::{ElementKind, Mesh, Model, NewtonianFluid};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use spectrum::{dense, potential_mode, Closest, Spectrum};
use std::sync::Arc;

const G: f64 = 9.81;
const K: f64 = 1.0e6;

fn fluid(ks: f64, hg: f64) -> NewtonianFluid {
    NewtonianFluid::new(1000.0, 1e-3, K, 0.0)
        .unwrap()
        .with_incompressibility(Incompressibility::Mixed(PressureSpace::Constant))
        .with_pressure_stabilization(ks)
        .unwrap()
        .with_hourglass_modulus(hg)
        .unwrap()
}

fn distorted_box() -> Mesh {
    common::distorted_hex8_box()
}

fn model(mesh: &Mesh, f: NewtonianFluid) -> Model {
    Model::new(Arc::new(mesh.clone()), Arc::new(f)).unwrap()
}

/// Forces = dU/de and K = dQ/de by central differences (step 1e-6 of the size: truncation
/// ~1e-12 relative, round-off ~1e-10 of |Q|; tolerances 1e-6 / 1e-6), for the hourglass term
/// alone (the difference of two models) and for the whole mixed + hourglass fluid.
#[test]
fn hourglass_forces_tangent_and_energy_are_consistent() {
    let mesh = distorted_box();
    let with = model(&mesh, fluid(0.0, 5.0e4));
    let without = model(&mesh, fluid(0.0, 0.0));
    let mut rng = StdRng::seed_from_u64(7);
    let e: Vec<f64> = mesh
        .reference_state()
        .iter()
        .map(|x| x + 0.03 * rng.random_range(-1.0..1.0))
        .collect();
    let n = e.len();
    let q = with.internal_forces(&e).unwrap();
    let q0 = without.internal_forces(&e).unwrap();
    let dq: Vec<f64> = q.iter().zip(&q0).map(|(a, b)| a - b).collect();
    let dq_max = dq.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    assert!(dq_max > 1e2, "the hourglass force is there: {dq_max}");
    let h = 1e-6;
    let mut err_q = 0.0f64;
    let kd = dense(&with.tangent_stiffness(&e).unwrap());
    let mut err_k = 0.0f64;
    for j in 0..n {
        let (ep, em) = common::plus_minus(&e, j, h);
        let du = (with.strain_energy(&ep).unwrap() - with.strain_energy(&em).unwrap()) / (2.0 * h);
        err_q = err_q.max((du - q[j]).abs());
        let qp = with.internal_forces(&ep).unwrap();
        let qm = with.internal_forces(&em).unwrap();
        for i in 0..n {
            err_k = err_k.max(((qp[i] - qm[i]) / (2.0 * h) - kd[(i, j)]).abs());
        }
    }
    let q_max = q.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    println!(
        "hourglass FD: |Q - dU/de| {err_q:.2e} of |Q| {q_max:.2e} (hourglass part {dq_max:.2e}); \
         |K - dQ/de| {err_k:.2e} of |K| {:.2e}",
        kd.amax()
    );
    assert!(err_q < 1e-6 * q_max, "force vs energy: {err_q}");
    assert!(err_k < 1e-6 * kd.amax(), "tangent vs forces: {err_k}");
}

/// Any affine motion `x = A X + c` (a homogeneous deformation or a rigid motion) gives no
/// hourglass force and no hourglass energy, on the distorted mesh (gamma is orthogonal to the
/// linear fields: exact to round-off, 1e-9 of the hourglass scale G_hg h_e |u|).
#[test]
fn hourglass_vanishes_for_affine_motion() {
    let mesh = distorted_box();
    let hg = 5.0e4;
    let with = model(&mesh, fluid(0.0, hg));
    let without = model(&mesh, fluid(0.0, 0.0));
    let (c, s) = (0.6f64.cos(), 0.6f64.sin());
    let maps: [([[f64; 3]; 3], [f64; 3]); 2] = [
        (
            [[1.02, 0.05, -0.01], [0.03, 0.97, 0.02], [-0.04, 0.01, 1.05]],
            [0.1, -0.2, 0.3],
        ),
        (
            [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
            [0.5, 0.0, -1.0],
        ),
    ];
    for (a, t) in maps {
        let e: Vec<f64> = mesh
            .nodes()
            .iter()
            .flat_map(|x| {
                let y: [f64; 3] =
                    std::array::from_fn(|i| (0..3).map(|j| a[i][j] * x[j]).sum::<f64>() + t[i]);
                y
            })
            .collect();
        let q = with.internal_forces(&e).unwrap();
        let q0 = without.internal_forces(&e).unwrap();
        let d = q
            .iter()
            .zip(&q0)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        let w = with.strain_energy(&e).unwrap() - without.strain_energy(&e).unwrap();
        println!("affine map: hourglass force {d:.2e} N, energy {w:.2e} J");
        assert!(d < 1e-9 * hg, "hourglass force of an affine motion: {d}");
        assert!(
            w.abs() < 1e-9 * hg,
            "hourglass energy of an affine motion: {w}"
        );
    }
}

/// `hourglass_modulus` on a brick mesh is refused by name (the ANCF brick has no hourglass
/// modes); in a scene the field builds the fluid and a solid refuses it.
#[test]
fn hourglass_field_and_errors() {
    let brick = Mesh::box_mesh([1.0; 3], [1, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap();
    let err = Model::new(Arc::new(brick), Arc::new(fluid(0.0, 1.0)))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("hourglass_modulus") && err.contains("hex8"),
        "{err}"
    );
    let e = NewtonianFluid::new(1000.0, 1e-3, K, 0.0)
        .unwrap()
        .with_hourglass_modulus(-1.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("hourglass_modulus"), "{e}");
    let scene = |mat: &str| {
        format!(
            "[mesh]\nelement = \"hex8\"\nsize = [1.0, 1.0, 1.0]\ncells = [1, 1, 1]\n[material]\n{mat}\n\
             [dynamics]\nt_end = 0.01\ndt = 0.01\n"
        )
    };
    let p = parts(
        &Scene::from_toml(&scene(
            "model = \"newtonian_fluid\"\ndensity = 1000.0\nviscosity = 0.001\nbulk_modulus = 1e6\n\
             incompressibility = \"mixed_constant\"\npressure_stabilization = 0.0\nhourglass_modulus = 1962.0",
        ))
        .unwrap(),
    )
    .unwrap();
    assert_eq!(p.model.terms().hourglass.unwrap().modulus, 1962.0);
    let solid = Scene::from_toml(&scene(
        "model = \"saint_venant_kirchhoff\"\ndensity = 1000.0\nyoung_modulus = 1e6\npoisson_ratio = 0.3\nhourglass_modulus = 1.0",
    ))
    .map_err(|e| e.to_string())
    .and_then(|s| parts(&s).map(|_| ()).map_err(|e| e.to_string()))
    .unwrap_err();
    assert!(solid.contains("material.hourglass_modulus"), "{solid}");
}

/// The water cube scene on `n^3` hex8 cells with the given volumetric `[material]` lines.
fn cube(n: usize, volumetric: &str) -> ancf_core::scene::build::Parts {
    let text = common::water_cube_hex8(n, K, G, volumetric);
    parts(&Scene::from_toml(&text).unwrap()).unwrap()
}

/// The spectrum of the water cube on `n^3` hex8 cells with `mixed_constant`, `k_s = ks`,
/// `G_hg = hg`. The hydrostatic state is solved with the (stable) full-rule penalty: it is
/// one-dimensional, linear in X3 in each element, so J is constant per element, Q1/P0 and the
/// penalty give the same forces there and the hourglass force is zero (checked on the residual).
fn spectrum(n: usize, ks: f64, hg: f64) -> Spectrum {
    let p = cube(
        n,
        &format!(
            "incompressibility = \"mixed_constant\"\npressure_stabilization = {ks:e}\nhourglass_modulus = {hg:e}"
        ),
    );
    let penalty = cube(n, "incompressibility = \"penalty\"");
    let red = p.constraints.reduce().unwrap();
    let m = &p.model;
    let (e, res) = spectrum::hydrostatic(&penalty.model, m, &red, G);
    assert!(res < 1e-8 * 1000.0 * G, "not in equilibrium ({res:e} N)");
    let b = dense(&red.b);
    let k = dense(&m.tangent_stiffness(&e).unwrap());
    let target = potential_mode(m.mesh());
    spectrum::spectrum(&b, &dense(m.mass_matrix()), &k, &target, Closest::Vector)
}

fn omega1() -> f64 {
    let pi = std::f64::consts::PI;
    (G * pi * pi.tanh()).sqrt()
}

/// Round-off level of omega^2 at the hydrostatic state: the reduced K is ~k / h_e^2 / rho, its
/// eigenvalues are computed to ~1e-12 of that.
const NEG: f64 = -1e-6;

/// The modulus sweep that chose the default (printed; `-- --ignored --nocapture`): G_hg in units
/// of rho g h = 9810 Pa, with k_s = 0 and with the mixed form's default k_s = 1e6 (= k here, so
/// the latter is the plain pointwise penalty, locked).
#[test]
#[ignore = "measurement sweep (about 1 min): run with --ignored --nocapture"]
fn hourglass_modulus_sweep() {
    let rgh = 1000.0 * G;
    for n in [4, 6] {
        for (ks, alpha) in [
            (0.0, 0.0),
            (0.0, 0.05),
            (0.0, 0.1),
            (0.0, 0.2),
            (0.0, 0.5),
            (0.0, 1.0),
            (1e6, 0.0),
        ] {
            let s = spectrum(n, ks, alpha * rgh);
            let neg = s.omega2.iter().filter(|w| **w < NEG).count();
            println!(
                "{n}^3 k_s {ks:.0e} G_hg {alpha:.2} rho g h: {neg} modes omega^2 < 0 (min {:.3e}), \
                 sloshing {:.4} ({:+.2}%, overlap {:.2})",
                s.omega2[0],
                s.sloshing,
                100.0 * (s.sloshing / omega1() - 1.0),
                s.overlap
            );
        }
    }
}

/// The default of scenes/sloshing_hex8.toml (mixed_constant, k_s = 0, G_hg = 0.2 rho g h =
/// 1962 Pa): no unstable mode below round-off on 4^3, 6^3, 8^3, and the sloshing frequency
/// converges to 5.541 rad/s with a fitted order in [1, 3] (the hourglass stiffness adds an
/// O(h_e) relative error on a smooth mode, Q1/P0 an O(h^2) one; measured order printed).
#[test]
fn hex8_default_is_stable_and_sloshing_converges() {
    let hg = 0.2 * 1000.0 * G;
    let mut errs = Vec::new();
    for n in [4, 6, 8] {
        let s = spectrum(n, 0.0, hg);
        let label = format!("hex8 {n}^3 mixed_constant k_s 0 G_hg 1962 Pa");
        let (neg, err) = s.report(&label, omega1());
        assert_eq!(neg, 0, "{n}^3: unstable modes, min omega^2 {}", s.omega2[0]);
        assert!(
            s.overlap > 0.5,
            "{n}^3: no sloshing mode found ({})",
            s.overlap
        );
        errs.push((n as f64, err.abs()));
    }
    let order = |a: (f64, f64), b: (f64, f64)| (a.1 / b.1).ln() / (b.0 / a.0).ln();
    let (p1, p2) = (order(errs[0], errs[1]), order(errs[1], errs[2]));
    println!("fitted order 4->6: {p1:.2}, 6->8: {p2:.2}");
    assert!(
        errs[2].1 < errs[1].1 && errs[1].1 < errs[0].1,
        "not converging: {errs:?}"
    );
    assert!((1.0..3.0).contains(&p2), "order {p2}");
}

/// scenes/sloshing_hex8.toml (the container forcing, mixed_constant + hourglass) on 6^3 cells
/// for 1 s (the shipped 12^3 x 5 s takes minutes): every output finite (an unstable hydrostatic
/// state, as without hourglass control, grows by e^17 per second and would overflow or invert an
/// element), and the mass centre's X3 excursion stays between 10 um and 10 cm (measured 7.5 mm:
/// the gravity settling rho g h / k plus the sloshing).
#[test]
fn sloshing_hex8_scene_runs_finite() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/sloshing_hex8.toml"
    ))
    .unwrap()
    .replace("cells = [12, 12, 12]", "cells = [6, 6, 6]")
    .replace("t_end = 5.0", "t_end = 1.0")
    .replace("vtu_every = 20", "vtu_every = 0");
    let s = Scene::from_toml(&text).unwrap();
    let cols = s.probe_columns();
    let gz = cols.iter().position(|c| c == "G_z").unwrap();
    let (mut rows, mut z0, mut dz) = (0, None, 0.0f64);
    s.run_dynamic(&mut |_, t, v, _| {
        assert!(
            v.iter().all(|x| x.is_finite()),
            "non-finite row at t = {t}: {v:?}"
        );
        rows += 1;
        let z = *z0.get_or_insert(v[gz]);
        dz = dz.max((v[gz] - z).abs());
        Ok(())
    })
    .unwrap();
    println!("sloshing_hex8 6^3, 1 s: {rows} rows, max |dX3_G| {dz:.3e} m");
    assert!(rows > 50, "{rows}");
    assert!(dz > 1e-5 && dz < 0.1, "mass centre excursion {dz}");
}

/// The linear control's failure mode and its remedy: scenes/sloshing_hex8.toml on 4^3 cells
/// shaken at five times the paper's amplitude (1.5 m at 3 rad/s) for 0.8 s with
/// `hourglass = "linear"` (the control before issue 21; the barrier default and the
/// stiffening law are tests/hex8_stiffening.rs). With a tenth of the default hourglass stiffness (200 Pa =
/// 0.02 rho g h) the hourglass modes grow until an element inverts (measured at t = 0.49 s): the
/// run stops with an error that names the element and points at `material.hourglass` and
/// `material.hourglass_modulus` (not at the time step, which does not help: see
/// examples/hex8_jmin.rs); with the default 0.2 rho g h the same run completes, every value
/// finite.
#[test]
fn hex8_fluid_inversion_names_the_hourglass_remedy() {
    let scene = |hg: f64| {
        // the shipped hourglass lines (if any) replaced by the linear law at modulus hg
        let law = format!("hourglass_modulus = {hg:.1}\nhourglass = \"linear\"");
        Scene::from_toml(&common::sloshing_hex8(4, 1.5, 0.8, &law)).unwrap()
    };
    let err = scene(200.0)
        .run_dynamic(&mut |_, _, _, _| Ok(()))
        .unwrap_err()
        .to_string();
    println!("{err}");
    assert!(
        err.contains("non-finite stress in element")
            && err.contains("material.hourglass = \"barrier\"")
            && err.contains("material.hourglass_modulus"),
        "{err}"
    );
    let mut rows = 0;
    scene(1962.0)
        .run_dynamic(&mut |_, t, v, _| {
            assert!(v.iter().all(|x| x.is_finite()), "t = {t}: {v:?}");
            rows += 1;
            Ok(())
        })
        .unwrap();
    assert!(rows > 70, "{rows}");
}
