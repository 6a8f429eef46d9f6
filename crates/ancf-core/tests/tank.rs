//! Acceptance tests of the ANCF fluid in its tank (issue 10 items 3 and 5): the viscous decay
//! of a standing shear wave, the energy balance of a sloshing run with the walls' work, the
//! mass-centre probe against the wall forces (Newton's second law for the fluid), the pressure
//! probe against hydrostatics, and the paper's four sloshing scenes (Section 5.3).

use ancf_core::dynamics::DynamicOptions;
use ancf_core::scene::Scene;
use ancf_core::{Constraints, Material, Model, NewtonianFluid};
use std::f64::consts::PI;
use std::sync::Arc;

mod common;
#[path = "common/slosh.rs"]
mod slosh;
use common::{col, run_scene as run, shipped as scene_text};
use slosh::slip_faces;

// ---------------------------------------------------------------------------------------------
// Viscous decay of a standing shear wave

/// The fluid on `cells` bricks of the unit box with slip walls on all six faces (closed).
fn closed_box(cells: [usize; 3], mat: Arc<dyn Material>) -> (Model, ancf_core::Reduction) {
    let (mesh, m) = common::bar([1.0; 3], cells, mat);
    let mut c = Constraints::new(mesh);
    slip_faces(
        &mut c,
        &[(0, 0.0), (0, 1.0), (1, 0.0), (1, 1.0), (2, 0.0), (2, 1.0)],
    );
    (m, c.reduce().unwrap())
}

/// Least-squares slope of `y` against `x`.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// The decay rate of the swirl's amplitude `a(t) = v0^T M v(t) / v0^T M v0` (fitted to
/// `log a` over the run) and the largest relative deviation of `a` from the fitted exponential.
fn swirl_decay(cells: [usize; 3], mu: f64, k: f64, dt: f64, t_end: f64) -> (f64, f64) {
    let (m, red) = closed_box(
        cells,
        Arc::new(NewtonianFluid::new(1000.0, mu, k, 0.0).unwrap()),
    );
    let v0 = common::swirl(&m, 1e-3);
    let mv0 = m.mass_matrix().mul_vec(&v0);
    let norm: f64 = v0.iter().zip(&mv0).map(|(a, b)| a * b).sum();
    let opts = DynamicOptions {
        dt,
        t_end,
        rho_inf: 0.8,
        ..Default::default()
    };
    let (mut ts, mut ls) = (Vec::new(), Vec::new());
    let e0 = m.mesh().reference_state().to_vec();
    m.simulate(&red, &e0, &v0, &opts, &mut |info, _, v| {
        let a: f64 = v.iter().zip(&mv0).map(|(a, b)| a * b).sum::<f64>() / norm;
        ts.push(info.t);
        ls.push(a.ln());
        Ok(())
    })
    .unwrap();
    let rate = -slope(&ts, &ls);
    let (mt, ml) = (
        ts.iter().sum::<f64>() / ts.len() as f64,
        ls.iter().sum::<f64>() / ls.len() as f64,
    );
    let dev = ts
        .iter()
        .zip(&ls)
        .map(|(t, l)| (l - (ml - rate * (t - mt))).abs())
        .fold(0.0, f64::max);
    (rate, dev)
}

/// The swirl in the closed slip box decays as `exp(-nu k^2 t)`, `k^2 = 2 pi^2` (a Stokes mode: the
/// field is an eigenfunction of the vector Laplacian with zero pressure, and at amplitude 1e-3
/// m/s the Reynolds number `U L / nu` is 0.05, so advection and the geometric nonlinearity are
/// below 1e-4). mu = 20 Pa s (nu = 0.02 m^2/s: rate 0.3948 /s, an e-fold in 2.5 s), no gravity,
/// dt = 0.01 (the decay is resolved 250 times per e-fold; generalized-alpha's error on a
/// first-order decay at that resolution is ~1e-5), 2 s.
///
/// The bulk modulus is k = 1e4 Pa: the plain penalty with the full rule locks (issue 10 item 2),
/// and the locked discrete mode decays too fast, measured on 4 x 1 x 4 bricks: +0.35% at
/// k = 1e3, +1.5% at 1e4, +9.2% at 1e5, +13% at 1e6. At k = 1e4 the error converges with the
/// mesh: 2 x 1 x 2 +13.8%, 4 x 1 x 4 +1.47%, 6 x 1 x 6 +0.165%, 8 x 1 x 8 +0.037%. Asserted:
/// 6 x 1 x 6 within 0.5% and 8 x 1 x 8 within 0.1% (3x the measured errors: the test fails if the
/// viscous stress or dissipation were off by a factor, e.g. mu D instead of 2 mu D gives -50%),
/// the 8 x 1 x 8 error at least 3x smaller than the 6 x 1 x 6 one (convergence), and the
/// amplitude within 1e-3 of the fitted exponential at every step (one exponential: no
/// acoustic ripple on top).
#[test]
fn standing_shear_wave_decays_at_nu_k_squared() {
    let mu = 20.0;
    let exact = mu / 1000.0 * 2.0 * PI * PI;
    let mut errors = Vec::new();
    for (cells, tol) in [([6, 1, 6], 5e-3), ([8, 1, 8], 1e-3)] {
        let (rate, dev) = swirl_decay(cells, mu, 1e4, 0.01, 2.0);
        let err = rate / exact - 1.0;
        eprintln!("cells {cells:?}: rate {rate:.6} /s, exact {exact:.6}, error {err:.3e}, deviation {dev:.2e}");
        assert!(err.abs() < tol, "cells {cells:?}: rate {rate} vs {exact}");
        assert!(dev < 1e-3, "cells {cells:?}: not one exponential ({dev})");
        errors.push(err.abs());
    }
    assert!(
        errors[1] < errors[0] / 3.0,
        "no mesh convergence: {errors:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// Scenes in the tank

/// The 1 m water cube on `cells` bricks in a `[container]` (open tank unless `extra` says
/// otherwise), with gravity, a mass-centre probe and what `extra` adds.
fn tank(cells: [usize; 3], material: &str, extra: &str) -> Scene {
    let text = format!(
        r#"
[mesh]
element = "brick"
size = [1.0, 1.0, 1.0]
cells = {cells:?}

[material]
model = "newtonian_fluid"
density = 1000.0
{material}

[loads]
gravity = [0.0, 0.0, -9.81]

[[probe]]
name = "G"
kind = "mass_centre"

{extra}
"#
    );
    Scene::from_toml(&text).unwrap()
}

fn energy_scene(amplitude: f64, dt: f64, rho_inf: f64) -> Scene {
    tank(
        [2, 2, 2],
        "viscosity = 1.0\nbulk_modulus = 1.0e6",
        &format!(
            r#"
[container]
size = [1.0, 1.0, 1.0]
motion = {{ x = {{ harmonic = {{ amplitude = {amplitude}, omega = 3.0 }} }} }}

[dynamics]
t_end = 2.1
dt = {dt}
rho_inf = {rho_inf}
"#
        ),
    )
}

/// (largest |imbalance| / largest energy scale, final dissipated, final wall work, RMS |J - 1|)
fn energy_balance(s: &Scene) -> (f64, f64, f64, f64) {
    let (cols, rows, _) = run(s);
    let [ke, u, w, d, ww] = common::energy_columns(&cols);
    let e0 = rows[0].1[ke] + rows[0].1[u];
    let (mut worst, mut scale, mut rms): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for (_, v) in &rows {
        assert!(v.iter().all(|x| x.is_finite()));
        let imbalance = v[ke] + v[u] - v[w] + v[d] - v[ww] - e0;
        worst = worst.max(imbalance.abs());
        scale = scale.max(v[ke]).max(v[ww].abs()).max(v[w].abs());
        // strain energy k/2 int (J - 1)^2 dV over the 1 m^3: the RMS volume change
        rms = rms.max((2.0 * v[u] / 1.0e6).sqrt());
    }
    let last = &rows.last().unwrap().1;
    (worst / scale, last[d], last[ww], rms)
}

/// Energy balance over a sloshing run: `kinetic + strain (compression) energy - gravity's work +
/// dissipated = kinetic(0) + wall work` (`external_work` is gravity's exact work, `wall_work` the
/// moving walls', see `ancf_core::scene::walls`). 2^3 bricks, open tank, `x_c = A sin(3 t)`,
/// mu = 1 Pa s, k = 1e6, one forcing period (2.1 s). At rho_inf = 1 (no numerical dissipation;
/// the trapezoidal rule, whose energy error for a nonlinear system is of second order) the
/// largest imbalance relative to the largest energy in play (kinetic, gravity's work or wall
/// work: 45 to 64 J at A = 0.1 m), measured: A = 0.1 m: 1.29e-4 at dt = 5e-3, 3.88e-5 at
/// dt = 2.5e-3 (order 1.7); A = 0.3 m (wall work 145 J), dt = 2.5e-3: 2.34e-5. Asserted: below
/// 1.5e-4 at dt = 2.5e-3 for both amplitudes (about 4x the measurement) and at least halved
/// when dt halves (the balance converges; a missing term such as the wall work, 10 J = 0.16 of
/// the scale here, or the inertia part of it, would show as a constant offset). At rho_inf = 0.5
/// the scheme dissipates: 2.7e-3 measured, asserted below 1e-2 and above the rho_inf = 1 one.
/// Volume: the RMS of J - 1, from the compression energy `k/2 int (J - 1)^2 dV`, is at most
/// 2.2 times the hydrostatic `rho g h / (sqrt(3) k)` = 5.66e-3: the column starts
/// uncompressed and overshoots to twice the static compression (measured 1.132e-2 at
/// A = 0.1, 1.167e-2 at A = 0.3 with the dynamic pressure of the slosh).
#[test]
fn sloshing_energy_balance_includes_the_wall_work() {
    let hydro = 1000.0 * 9.81 / (3f64.sqrt() * 1e6);
    let mut rel = Vec::new();
    for (a, dt, rho) in [
        (0.1, 5e-3, 1.0),
        (0.1, 2.5e-3, 1.0),
        (0.3, 2.5e-3, 1.0),
        (0.1, 2.5e-3, 0.5),
    ] {
        let (r, d, ww, rms) = energy_balance(&energy_scene(a, dt, rho));
        eprintln!("A {a} dt {dt} rho_inf {rho}: imbalance {r:.3e}, dissipated {d:.4} J, wall work {ww:.3} J, rms |J-1| {rms:.4e}");
        assert!(
            d > 0.1 && ww.abs() > 5.0,
            "nothing dissipated or no wall work: {d}, {ww}"
        );
        assert!(
            rms < 2.2 * hydro && rms > 0.5 * hydro,
            "rms |J - 1| {rms} vs {hydro}"
        );
        rel.push(r);
    }
    assert!(rel[1] < 1.5e-4 && rel[2] < 1.5e-4, "imbalance {rel:?}");
    assert!(
        rel[1] < 0.5 * rel[0],
        "the balance does not converge with dt: {rel:?}"
    );
    assert!(rel[3] < 1e-2 && rel[3] > rel[1], "rho_inf = 0.5: {rel:?}");
}

/// Newton's second law for the fluid, which ties the mass-centre probe to the wall forces: the
/// net force on the fluid is the walls' reaction plus its weight, `m a_c = -sum F_walls + m g`
/// (F on the wall by the fluid), integrated: the momentum change `m (v_c(t) - v_c(t_1))` from
/// the probe's velocity columns against the impulse of the wall columns and the weight
/// (trapezoidal, output every step, from the first step: the t = 0 row has no acceleration).
/// Sloshing run of the energy test (A = 0.3 m, rho_inf = 1), dt = 2.5e-3, 1 s. The two differ
/// by the reduced residual `B^T R` at the output times (generalized-alpha balances the forces at
/// t_{n+1-alpha_f}, not at t_n; the undamped compression ripple at rho_inf = 1 makes that
/// visible) and the first-order acceleration of the wall columns. Measured: x 2.7 N s of
/// 1936 N s (1.4e-3), z 5.0 N s against the weight's impulse 9810 N s (5e-4), y 5e-12 (no
/// force, nothing moves). Asserted: 5e-3, 1e-3 and 1e-9 N s (a missing wall, a wrong sign or
/// a wrong mass weight would be off by the whole force).
/// Also: the probe's position at t = 0 is the box centre to round-off, and its velocity the
/// tank's x_c'(0) = 0.9 m/s.
#[test]
fn mass_centre_accelerates_with_the_wall_forces() {
    let mut s = energy_scene(0.3, 2.5e-3, 1.0);
    s.dynamics.as_mut().unwrap().t_end = 1.0;
    let (cols, rows, _) = run(&s);
    let g: [usize; 6] = ["G_x", "G_y", "G_z", "G_vx", "G_vy", "G_vz"].map(|c| col(&cols, c));
    let first = &rows[0].1;
    for d in 0..3 {
        assert!((first[g[d]] - 0.5).abs() < 1e-14, "{first:?}");
    }
    assert!((first[g[3]] - 0.9).abs() < 1e-14 && first[g[4]].abs() < 1e-14);
    let m = 1000.0;
    let walls = [("x-", 0), ("x+", 0), ("y-", 1), ("y+", 1), ("bottom", 2)];
    let net = |v: &[f64]| {
        let mut f = [0.0, 0.0, -m * 9.81];
        for (name, axis) in walls {
            f[axis] -= v[col(&cols, &format!("wall_{name}_f{}", ["x", "y", "z"][axis]))];
        }
        f
    };
    let (mut worst, mut scale, mut impulse) = ([0.0f64; 3], [0.0f64; 3], [0.0f64; 3]);
    for w in rows.windows(2).skip(1) {
        let (f0, f1) = (net(&w[0].1), net(&w[1].1));
        let v = &w[1].1;
        for d in 0..3 {
            impulse[d] += 0.5 * (w[1].0 - w[0].0) * (f0[d] + f1[d]);
            let p = m * (v[g[3 + d]] - rows[1].1[g[3 + d]]);
            worst[d] = worst[d].max((p - impulse[d]).abs());
            scale[d] = scale[d].max(p.abs());
        }
    }
    eprintln!("momentum vs impulse: worst {worst:?} N s, scale {scale:?} N s");
    let weight_impulse = m * 9.81 * rows.last().unwrap().0;
    assert!(worst[0] < 5e-3 * scale[0], "x: {worst:?} vs {scale:?}");
    assert!(worst[1] < 1e-9, "y: {worst:?}");
    assert!(
        worst[2] < 1e-3 * weight_impulse,
        "z: {worst:?} vs {weight_impulse}"
    );
}

/// Hydrostatics through the probes: the column at rest in the open tank (2^3 bricks, k = 1e6,
/// mu = 100 and lambda_v = 2e4 so that it settles in 2 s, as tests/container.rs) has the
/// pressure `p = rho g (h - X3)` at the pressure probes (reference X3 = 0, 0.25, 0.5, 0.75, 1;
/// the exact state lies in the cubic brick's space: tolerance 1e-4 rho g h, what is left of the
/// settling after 2 s), the compression `J - 1 = -p / k` and the mass centre lowered by the
/// compression, `G_z = h/2 - rho g h^2 / (3 k)` = 0.5 - 3.27e-3 m (from `x3 = X3 - (rho g / k)
/// (h X3 - X3^2 / 2)`, tolerance 1e-7 m), at rest (|v_c| < 1e-6 m/s).
#[test]
fn pressure_probe_reads_the_hydrostatic_column() {
    let depths = [0.0, 0.25, 0.5, 0.75, 1.0];
    let probes: String = depths
        .iter()
        .enumerate()
        .map(|(i, z)| {
            format!("[[probe]]\nname = \"P{i}\"\nkind = \"pressure\"\npoint = [0.3, 0.7, {z}]\n")
        })
        .collect();
    let s = tank(
        [2, 2, 2],
        "viscosity = 100.0\nbulk_modulus = 1.0e6\nbulk_viscosity = 2.0e4",
        &format!(
            "[container]\nsize = [1.0, 1.0, 1.0]\n\n[dynamics]\nt_end = 2.0\ndt = 0.01\nrho_inf = 0.5\noutput_every = 50\n\n{probes}"
        ),
    );
    let (cols, rows, _) = run(&s);
    let last = &rows.last().unwrap().1;
    let rgh = 1000.0 * 9.81;
    for (i, z) in depths.iter().enumerate() {
        let p = last[col(&cols, &format!("P{i}_p"))];
        let j = last[col(&cols, &format!("P{i}_J"))];
        let exact = rgh * (1.0 - z);
        eprintln!(
            "X3 = {z}: p = {p:.4} Pa (exact {exact:.4}), J - 1 = {:.4e}",
            j - 1.0
        );
        assert!((p - exact).abs() < 1e-4 * rgh, "X3 = {z}: p {p} vs {exact}");
        assert!((j - 1.0 + exact / 1e6).abs() < 1e-4 * rgh / 1e6, "J {j}");
    }
    let gz = last[col(&cols, "G_z")];
    let exact = 0.5 - rgh / (3.0 * 1e6);
    eprintln!("G_z = {gz:.9} (exact {exact:.9})");
    assert!((gz - exact).abs() < 1e-7, "G_z {gz} vs {exact}");
    for c in ["G_vx", "G_vy", "G_vz"] {
        assert!(last[col(&cols, c)].abs() < 1e-6, "{c}");
    }
    // a pressure probe on a solid is an error naming the probe
    let mut solid = s.clone();
    solid.material = toml::from_str(
        "model = \"neo_hookean\"\ndensity = 1000.0\nyoung_modulus = 1e6\npoisson_ratio = 0.3",
    )
    .unwrap();
    let err = solid.check().unwrap_err().to_string();
    assert!(
        err.contains("probe[1] (P0).kind") && err.contains("fluid"),
        "{err}"
    );
}

/// The paper's four sloshing scenes (Section 5.3), 5 s each as shipped (dt = 5e-3, rho_inf
/// 0.8, k = 1e6; VTU frames off): every value of every row finite; with the curvature
/// conditions the gradient jump at the interface centre B stays at round-off for the bricks
/// (Fig. 14: measured max over the run and the 9 entries 6.7e-16, tolerance 1e-12) and is far
/// smaller than without them for the tetrahedra (Figs. 15-16; here it is at round-off too,
/// 6.7e-16 against 1.16e-2 plain; asserted below 1e-3 of the plain one); without them the jump
/// is clearly nonzero (bricks 1.12, tets 1.16e-2 measured; asserted > 1e-3). The mass centre
/// rises with the slosh (bricks: G_z up to 0.524 m) and sinks with the compression (at least
/// 3.2e-3 below 0.5 at some time; the static compression lowers it by rho g h^2 / (3 k) =
/// 3.3e-3, and the start from the uncompressed state overshoots). Run time: 0.3 to 0.7 s per
/// scene (1000 steps; 9200 Newton iterations on the bricks, 3400 to 5200 on the tets).
#[test]
fn the_four_sloshing_scenes_run_five_seconds() {
    let mut jumps = std::collections::HashMap::new();
    for name in [
        "sloshing_bricks_plain",
        "sloshing_bricks_curvature",
        "sloshing_tets_plain",
        "sloshing_tets_curvature",
    ] {
        let mut s = Scene::from_toml(&scene_text(name)).unwrap();
        s.output.vtu_every = 0;
        let t0 = std::time::Instant::now();
        let (cols, rows, rep) = run(&s);
        assert!(
            (rep.t_final - 5.0).abs() < 1e-9,
            "{name}: t_final {}",
            rep.t_final
        );
        for (t, v) in &rows {
            assert!(
                v.iter().all(|x| x.is_finite()),
                "{name}: non-finite row at t = {t}"
            );
        }
        let jump_cols: Vec<usize> = (0..cols.len())
            .filter(|&i| cols[i].starts_with("B_dF"))
            .collect();
        assert_eq!(jump_cols.len(), 9);
        let jump = rows
            .iter()
            .flat_map(|(_, v)| jump_cols.iter().map(move |&i| v[i].abs()))
            .fold(0.0, f64::max);
        let gz = col(&cols, "G_z");
        let (lo, hi) = rows
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, v)| {
                (a.min(v[gz]), b.max(v[gz]))
            });
        eprintln!(
            "{name}: max |F_a - F_b| at B {jump:.3e}, G_z in [{lo:.5}, {hi:.5}], {} steps, {} Newton, {:.2} s",
            rep.steps,
            rep.newton_iterations,
            t0.elapsed().as_secs_f64()
        );
        assert!(lo < 0.5 - 3.2e-3, "{name}: no compression ({lo})");
        jumps.insert(name, jump);
    }
    assert!(jumps["sloshing_bricks_curvature"] < 1e-12, "{jumps:?}");
    assert!(
        jumps["sloshing_bricks_plain"] > 1e-3 && jumps["sloshing_tets_plain"] > 1e-3,
        "{jumps:?}"
    );
    assert!(
        jumps["sloshing_tets_curvature"] < 1e-3 * jumps["sloshing_tets_plain"],
        "{jumps:?}"
    );
}

/// The wall work in closed form: a full closed tank (lid) without gravity, moved as
/// `x_c = 0.3 sin 3t`, carries the water almost rigidly, so the walls' work is nearly the change
/// of its kinetic energy as a rigid body, `m/2 (x_c'(t)^2 - x_c'(0)^2)` (`x_c' = 0.9 cos 3t`,
/// m = 1000 kg: a swing of 405 J, all of it through the inertia part of the wall work). Not
/// exactly: accelerating the water takes the pressure gradient `rho a` (up to 2700 Pa/m), which
/// compresses it (strain energy up to 0.28 J) and sets the free coordinates oscillating.
/// Measured: |W - m/2 (v^2 - v0^2)| <= 1.21 J (3e-3 of 405 J, the same at dt = 1.25e-3: it is
/// physics, not time error), asserted 1%; and the balance `W = kinetic - kinetic(0) + strain +
/// dissipated` to 1e-3 of 405 J (measured 2.1e-3 J = 5e-6). A sign error or a missing inertia part is off by
/// hundreds of J.
#[test]
fn wall_work_of_a_rigidly_carried_fluid_is_its_kinetic_energy() {
    let mut s = tank(
        [2, 1, 1],
        "viscosity = 1.0\nbulk_modulus = 1.0e6",
        r#"
[container]
size = [1.0, 1.0, 1.0]
walls = ["x-", "x+", "y-", "y+", "bottom", "lid"]
motion = { x = { harmonic = { amplitude = 0.3, omega = 3.0 } } }

[dynamics]
t_end = 2.1
dt = 5e-3
rho_inf = 0.8
"#,
    );
    s.loads.gravity = None;
    let (cols, rows, _) = run(&s);
    let [ww, ke, u, d] =
        ["wall_work", "kinetic", "strain_energy", "dissipated"].map(|c| col(&cols, c));
    let (mut rigid, mut balance): (f64, f64) = (0.0, 0.0);
    for (t, v) in &rows {
        let vc = 0.9 * (3.0 * t).cos();
        rigid = rigid.max((v[ww] - 500.0 * (vc * vc - 0.81)).abs());
        balance = balance.max((v[ww] - (v[ke] - 405.0 + v[u] + v[d])).abs());
    }
    eprintln!("wall work: vs rigid {rigid:.3e} J, vs the balance {balance:.3e} J (of 405 J)");
    assert!(rigid < 1e-2 * 405.0, "{rigid}");
    assert!(balance < 1e-3 * 405.0, "{balance}");
}
