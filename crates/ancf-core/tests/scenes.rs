//! Scene files with rigid bodies and joints (issue 5): the soft pendulum written with a body, a
//! driven revolute joint and four spherical joints (Eq. 17) moves exactly as the same pendulum
//! with the body's motion prescribed on the joint points; a free-swinging body carrying a soft
//! bar conserves energy at rho_inf = 1; bad joints get errors that name the field.

use ancf_core::scene::Scene;
use common::{col, run_scene, shipped as scene, Rows};

mod common;

/// Runs a scene text: (columns, rows of (t, values), report).
fn run(text: &str) -> (Vec<String>, Rows, ancf_core::scene::DynamicReport) {
    run_scene(&Scene::from_toml(text).unwrap())
}

fn short(text: &str, t_end: f64) -> String {
    text.replace("t_end = 2.0", &format!("t_end = {t_end}"))
        .replace("vtu_every = 50", "vtu_every = 0")
}

#[test]
fn body_and_joints_pendulum_matches_prescribed_joint_points() {
    let (cols, a, rep_a) = run(&short(&scene("pendulum_bricks_curvature"), 0.4));
    let (cols_b, b, rep_b) = run(&short(&scene("pendulum_bricks_prescribed"), 0.4));
    assert_eq!(cols, cols_b);
    assert_eq!(a.len(), b.len());
    assert_eq!(rep_a.n_bodies, 1);
    // 24 body-coordinate DOF: 12 body coordinates, 5 revolute rows, 12 spherical rows whose
    // dependent bar coordinates the curvature conditions had partly taken already
    assert!(
        rep_a.n_reduced > rep_b.n_reduced,
        "{} vs {}",
        rep_a.n_reduced,
        rep_b.n_reduced
    );
    let ax = col(&cols, "A_x");
    let jump = col(&cols, "B_dF11");
    let mut diff: f64 = 0.0;
    for ((ta, va), (tb, vb)) in a.iter().zip(&b) {
        assert!((ta - tb).abs() < 1e-12);
        for k in ax..ax + 3 {
            diff = diff.max((va[k] - vb[k]).abs());
        }
        // curvature conditions hold the r_X1 jump at B at round-off in both
        assert!(va[jump].abs() < 1e-12 && vb[jump].abs() < 1e-12);
    }
    eprintln!(
        "body+joints vs prescribed points: tip difference {diff:.2e} over {} rows",
        a.len()
    );
    assert!(diff < 1e-6, "tip histories differ by {diff}");
    assert!(rep_a.max_constraint_violation < 1e-9);
}

/// A rigid holder hanging from a revolute joint to the ground, swinging freely under gravity
/// with a soft bar attached by four spherical joints; rho_inf = 1 (no numerical damping):
/// kinetic + strain energy equals the work of gravity, and the holder's centre stays on its
/// circle about the joint axis.
#[test]
fn free_swinging_body_with_a_bar_conserves_energy() {
    let text = include_str!("data/free_swinging_body.toml");
    let (cols, rows, rep) = run(text);
    let k = col(&cols, "kinetic");
    assert_eq!(cols[k + 3], "dissipated");
    let cx = col(&cols, "C_x");
    let (mut dev, mut wmax, mut radius): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for (_, v) in &rows {
        let (kin, strain, work) = (v[k], v[k + 1], v[k + 2]);
        wmax = wmax.max(work.abs());
        dev = dev.max((kin + strain - work).abs());
        let r = ((v[cx] + 0.05).powi(2) + (v[cx + 2] - 0.3).powi(2)).sqrt();
        radius = radius.max((r - 0.25).abs());
        assert!((v[cx + 1] - 0.05).abs() < 1e-9, "the holder left its plane");
    }
    eprintln!(
        "free-swinging holder + bar: energy error {:.2e} of the work {wmax:.3} J; radius error {radius:.1e}; {} steps, {} Newton",
        dev / wmax, rep.steps, rep.newton_iterations
    );
    assert!(wmax > 0.5, "it should swing: work {wmax}");
    assert!(dev / wmax < 2e-3, "energy error {}", dev / wmax);
    assert!(radius < 1e-9);
    // the same with a damped (Kelvin-Voigt) bar: the balance includes the dissipated energy
    let damped = text.replace("density = 1000.0", "density = 1000.0\ndamping = 0.01");
    let (_, rows, _) = run(&damped);
    let (mut dev, mut dmax): (f64, f64) = (0.0, 0.0);
    for (_, v) in &rows {
        dev = dev.max((v[k] + v[k + 1] - v[k + 2] + v[k + 3]).abs());
        dmax = dmax.max(v[k + 3]);
    }
    eprintln!(
        "damped bar: dissipated {dmax:.3e} J, balance {:.2e} of the work",
        dev / wmax
    );
    assert!(
        dmax > 1e-3 * wmax,
        "the bar's vibration should dissipate: {dmax}"
    );
    assert!(dev / wmax < 2e-3, "damped energy balance {}", dev / wmax);
}

fn err(text: &str) -> String {
    let s = Scene::from_toml(text).map_err(|e| e.to_string());
    match s {
        Err(e) => e,
        Ok(s) => s
            .run_dynamic(&mut |_, _, _, _| Ok(()))
            .map(|_| String::new())
            .unwrap_or_else(|e| e.to_string()),
    }
}

#[test]
fn joint_errors_name_the_field() {
    let base = short(&scene("pendulum_bricks_plain"), 0.01);
    let cases = [
        (
            base.replacen("body = \"holder\"\npoint = [0.0, 0.2, 0.0]", "body = \"holdr\"\npoint = [0.0, 0.2, 0.0]", 1),
            "joint[2] (spherical holdr).body: no body called \"holdr\"",
        ),
        (
            base.replacen("kind = \"revolute\"", "kind = \"hinge\"", 1),
            // a kind is an enum: the parse error names the field, the accepted values and the
            // value, then shows the field's line
            "joint[0].kind must be one of \"revolute\", \"spherical\", \"fixed\", got \"hinge\"",
        ),
        (
            base.replacen("axis = [0.0, 1.0, 0.0]\ndrive", "drive", 1),
            "joint[0] (revolute holder).axis: required",
        ),
        (
            base.replacen("name = \"holder\"", "name = \"ground\"", 1),
            "\"ground\" and \"mesh\" are reserved",
        ),
        (
            base.replacen("kind = \"spherical\"", "kind = \"spherical\"\ndrive = { rate = 1.0 }", 1),
            "joint[1] (spherical holder).drive: drives are supported on revolute joints",
        ),
        (
            base.replacen("point = [0.0, 0.2, 0.2]", "point = [0.0, 0.2, 0.9]", 1),
            "joint[4] (spherical holder).point",
        ),
        (
            base.replacen("drive = { rate = 2.0 }", "drive = { harmonic = { amplitude = 1.0, omega = 1.0, phase = 1.0 } }", 1),
            "joint[0] (revolute holder).drive: driver: phi(0) must be 0",
        ),
        (
            base.replacen("mass = 15.6", "mass = -1.0", 1),
            "body[0] (holder): rigid body mass must be positive",
        ),
        (
            base.replacen("mass = 15.6", "mass = 15.6\ninertia = [0.104, 0.01, 0.2]", 1),
            "body[0] (holder): rigid body mass properties are not physical",
        ),
        (
            base.replacen("carries_mesh = true", "carries_mesh = true\norientation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0]]", 1),
            "body[0] (holder).orientation: not a rotation matrix",
        ),
        (
            base.replacen("size = [0.05, 0.2, 0.2]", "size = [0.05, 0.0, 0.2]", 1),
            "body[0] (holder).size: box edge lengths must be positive",
        ),
        (
            base.replacen("size = [0.05, 0.2, 0.2]", "", 1),
            "body[0] (holder).inertia: give the inertia or the box size",
        ),
        (
            base.replacen("drive = { rate = 2.0 }", "drive = { speed = 2.0 }", 1),
            "got \"speed\"",
        ),
    ];
    for (text, want) in cases {
        let e = err(&text);
        assert!(e.contains(want), "expected {want:?} in {e:?}");
    }
}

/// The integrator is a scene setting: a soft cantilever under a tip traction (step load) run with
/// central differences (explicit, dt below the critical step) and generalized-alpha
/// (rho_inf = 1) gives the same tip history to the time discretization, and both balance the energy with
/// the traction's work; unknown integrators, and the explicit one with rigid bodies, are errors.
#[test]
fn explicit_and_implicit_integrators_agree_on_a_loaded_cantilever() {
    // rho_inf = 1 (no numerical damping) for the implicit run; the explicit scheme takes none
    let text = |integrator: &str, dt: f64| {
        let rho_inf = if integrator == "generalized_alpha" {
            "rho_inf = 1.0"
        } else {
            ""
        };
        // the cantilever and its tip probe, with the integrator's `[dynamics]`
        let base = include_str!("data/loaded_cantilever.toml");
        format!(
            r#"{base}
[dynamics]
t_end = 0.3
dt = {dt}
{rho_inf}
integrator = "{integrator}"
output_every = 10
"#
        )
    };
    let (cols, ex, _) = run(&text("central_difference", 1e-5));
    let (_, im, rep) = run(&text("generalized_alpha", 1e-4));
    let az = col(&cols, "A_z");
    let k = col(&cols, "kinetic");
    let mut diff: f64 = 0.0;
    let mut zmax: f64 = 0.0;
    // common output times: explicit every 1e-4, implicit every 1e-3
    for (t, v) in &im {
        let (_, w) = ex.iter().find(|(te, _)| (te - t).abs() < 1e-9).unwrap();
        diff = diff.max((v[az] - w[az]).abs());
        zmax = zmax.max((v[az] - 0.05).abs());
    }
    for rows in [&ex, &im] {
        let (_, last) = rows.last().unwrap();
        let (kin, strain, work) = (last[k], last[k + 1], last[k + 2]);
        assert!(
            work > 0.0 && ((kin + strain - work) / work).abs() < 1e-2,
            "balance {kin} + {strain} vs {work}"
        );
    }
    eprintln!("explicit vs implicit tip z: max difference {diff:.2e} of a deflection {zmax:.3e}; implicit {} steps", rep.steps);
    assert!(zmax > 1e-3, "the tip should move: {zmax}");
    assert!(diff < 1e-2 * zmax, "explicit and implicit differ by {diff}");
    let e = err(&text("rk4", 1e-4));
    assert!(
        e.contains("integrator = \"rk4\"")
            && e.contains(
                "dynamics.integrator must be one of \"generalized_alpha\", \"central_difference\", got \"rk4\""
            ),
        "{e}"
    );
    let e = err(&short(&scene("pendulum_bricks_plain"), 0.01).replace(
        "rho_inf = 0.8",
        "rho_inf = 0.8\nintegrator = \"central_difference\"",
    ));
    assert!(
        e.contains("dynamics.integrator = \"central_difference\" does not handle rigid bodies"),
        "{e}"
    );
}

/// A long run of the soft pendulum (three times the paper's 2 s, no curvature conditions):
/// the four spherical joints hold, measured directly as the distance between the holder's corner
/// (a body probe) and the bar's corner (a position probe), and the constraint violation stays at
/// the Newton tolerance on every row.
#[test]
fn long_pendulum_run_keeps_the_joints() {
    let mut text = scene("pendulum_bricks_plain")
        .replace("t_end = 2.0", "t_end = 6.0")
        .replace("vtu_every = 50", "vtu_every = 0");
    let corners = [
        [0.0, 0.0, 0.0],
        [0.0, 0.2, 0.0],
        [0.0, 0.0, 0.2],
        [0.0, 0.2, 0.2],
    ];
    for (k, c) in corners.iter().enumerate() {
        text.push_str(&format!(
            "\n[[probe]]\nname = \"hb{k}\"\nkind = \"body\"\nbody = \"holder\"\npoint = {c:?}\n\n[[probe]]\nname = \"hm{k}\"\nkind = \"position\"\npoint = {c:?}\n"
        ));
    }
    let (cols, rows, rep) = run(&text);
    let col = |n: &str| cols.iter().position(|c| c == n).unwrap();
    let (mut dist, mut viol): (f64, f64) = (0.0, 0.0);
    for (_, v) in &rows {
        for k in 0..4 {
            let (b, m) = (col(&format!("hb{k}_x")), col(&format!("hm{k}_x")));
            let d = (0..3)
                .map(|i| (v[b + i] - v[m + i]).powi(2))
                .sum::<f64>()
                .sqrt();
            dist = dist.max(d);
        }
        viol = viol.max(v[col("violation")]);
        assert!(v[col("kinetic")].is_finite());
    }
    eprintln!("long pendulum run (6 s, {} steps, {} rejected): joint distance {dist:.1e}, violation {viol:.1e}", rep.steps, rep.rejected_steps);
    assert!((rows.last().unwrap().0 - 6.0).abs() < 1e-9);
    assert!(dist < 1e-9, "joint distance {dist}");
    assert!(viol < 1e-9, "violation {viol}");
}

/// Issue 13 item 4: a run's report splits its wall time by activity and gives the peak memory.
/// The parts are measured inside the run, so they cannot add up to more than its wall time; the
/// pendulum (bodies and joints) spends time in every part, residuals most.
#[test]
fn report_splits_the_wall_time_and_gives_the_peak_memory() {
    let (_, _, rep) = run(&short(&scene("pendulum_bricks_curvature"), 0.05));
    let t = rep.time_split_s;
    let parts = [
        t.residual,
        t.assembly,
        t.factorization,
        t.solve,
        t.constraints,
        t.output,
    ];
    assert!(parts.iter().all(|&p| p > 0.0), "{t:?}");
    let sum: f64 = parts.iter().sum();
    assert!(
        sum <= rep.wall_time_s * (1.0 + 1e-9),
        "{sum} > {}",
        rep.wall_time_s
    );
    assert!(t.residual >= t.solve, "{t:?}");
    if cfg!(target_os = "linux") {
        // the process holds at least its model (a few MB)
        assert!(
            rep.peak_memory_bytes.unwrap() > 1_000_000,
            "{:?}",
            rep.peak_memory_bytes
        );
    }
}

/// A static scene honours `[constraints] curvature_on_interfaces` (issue 21 point 1; the rows
/// were added only for dynamic runs, so the static result was silently the unconstrained one):
/// the two-brick cantilever under a tip traction (tests/continuity.rs's, as a scene) has an
/// r_X1 jump of order 1e-2 at its interface without the conditions and one at round-off with
/// them, and a different (stiffer) tip deflection; `ancf check` counts the rows.
#[test]
fn static_scenes_honour_curvature_on_interfaces() {
    let text = |on: bool| {
        common::soft_cantilever(
            [2.0, 0.2, 0.2],
            [2, 1, 1],
            &format!(
                r#"
[[loads.traction]]
axis = 0
value = 2.0
traction = [0.0, 0.0, -500.0]
[static]
load_steps = 2
[constraints]
curvature_on_interfaces = {on}
"#
            ),
        )
    };
    let jump_and_tip = |on: bool| {
        let s = Scene::from_toml(&text(on)).unwrap();
        let (rep, sol, model) = s.run_static().unwrap();
        let j = ancf_core::interface::max_interface_jump(model.mesh(), 0, 1, &sol.e, 20).unwrap();
        let check = s.check().unwrap();
        (j, rep.tip_displacement[2], check.n_reduced)
    };
    let (j_free, tip_free, n_free) = jump_and_tip(false);
    let (j_con, tip_con, n_con) = jump_and_tip(true);
    eprintln!(
        "static scene: r_X1 jump {:.3e} free, {:.3e} constrained; tip z {tip_free:.5} / {tip_con:.5}; reduced DOF {n_free} / {n_con}",
        j_free.column(0).amax(),
        j_con.amax()
    );
    assert!(j_free.column(0).amax() > 1e-4, "{j_free}");
    assert!(j_con.amax() < 1e-9, "{j_con}");
    assert!(
        (tip_free - tip_con).abs() > 1e-3 * tip_free.abs(),
        "{tip_free} vs {tip_con}"
    );
    // 144 coordinates - 48 clamped - 24 curvature conditions
    assert_eq!((n_free, n_con), (96, 72));
}

/// Fields a run kind does not use are refused naming the field and why (issue 21 point 1; the
/// full walk over every field is tests/scene_fields.rs).
#[test]
fn unused_fields_are_refused_with_the_reason() {
    let cantilever = scene("cantilever");
    let dynamic = short(&scene("pendulum_bricks_plain"), 0.01);
    let cases = [
        (
            format!("{cantilever}\n[[probe]]\nname = \"A\"\nkind = \"position\"\npoint = [1.0, 0.05, 0.05]\n"),
            "probe is not used by a static run",
        ),
        (
            cantilever.replace("density = 1000.0", "density = 1000.0\ndamping = 0.01"),
            "material.damping is not used by a static run",
        ),
        (
            format!("{dynamic}\n[static]\nload_steps = 3\n"),
            "static.load_steps is not used by a dynamic run",
        ),
        (
            cantilever.replace("cells = [16, 1, 1]", "cells = [16, 1, 1]\ntets_per_cell = 6"),
            "mesh.tets_per_cell is for tetrahedral elements only",
        ),
        (
            dynamic.replace("rho_inf = 0.8", "rho_inf = 0.8\nsymmetric_iteration_matrix = false"),
            "dynamics.symmetric_iteration_matrix = false is not used",
        ),
    ];
    for (text, want) in cases {
        let s = Scene::from_toml(&text).map_err(|e| e.to_string());
        let e = match s {
            Err(e) => e,
            Ok(s) => s
                .check()
                .map(|_| String::new())
                .unwrap_or_else(|e| e.to_string()),
        };
        assert!(e.contains(want), "expected {want:?} in {e:?}");
    }
}
