//! Containers carried by a rigid body (issue 20 point 2, docs/design.md §9): `[container] body
//! = "tank"` makes the slip walls bilinear rows of the augmented system, `(r - x_b) . (R n_b) =
//! d` at the wall nodes and `(r_X t) . (R n_b) = 0` for the in-plane gradients, whose
//! multipliers are the wall forces and act on the body.
//!
//! Rigid-tank limit: a tank welded to the ground carries the same walls as the plain container
//! (linear slip planes, eliminated), so the fluid's motion is the same to the Newton tolerance.
//! The water cube starts stress-free under gravity, so it is not at rest: it compresses and
//! oscillates.

mod common;
use common::col;

use ancf_core::scene::Scene;

const FLUID: &str = r#"
[mesh]
element = "brick"
size = [1.0, 1.0, 1.0]
cells = [2, 2, 2]

[material]
model = "newtonian_fluid"
density = 1000.0
viscosity = 0.01
bulk_modulus = 1.0e6

[loads]
gravity = [0.0, 0.0, -9.81]

[dynamics]
t_end = 0.2
dt = 0.01
tolerance = 1e-12
max_iterations = 30

[[probe]]
name = "G"
kind = "mass_centre"
"#;

fn plain() -> Scene {
    Scene::from_toml(&format!("{FLUID}\n[container]\nsize = [1.0, 1.0, 1.0]\n")).unwrap()
}

fn carried(joint: &str) -> Scene {
    Scene::from_toml(&format!(
        "{FLUID}\n[container]\nsize = [1.0, 1.0, 1.0]\nbody = \"tank\"\n\n[[body]]\nname = \
         \"tank\"\nmass = 50.0\nsize = [1.0, 1.0, 1.0]\nposition = [0.5, 0.5, 0.5]\n{joint}"
    ))
    .unwrap()
}

/// Acceptance 2, first half: the tank welded to the ground reproduces the plain container.
#[test]
fn tank_held_still_reproduces_the_plain_container() {
    let (cols, rows, _) = common::run_scene(&plain());
    let (cols_c, rows_c, rep) =
        common::run_scene(&carried("\n[[joint]]\nkind = \"fixed\"\nbody = \"tank\"\n"));
    assert_eq!(rows.len(), rows_c.len());
    let mut worst: f64 = 0.0;
    for name in ["G_x", "G_y", "G_z", "G_vx", "G_vy", "G_vz"] {
        let (i, j) = (col(&cols, name), col(&cols_c, name));
        let range = rows.iter().map(|r| r.1[i]).fold(f64::MIN, f64::max)
            - rows.iter().map(|r| r.1[i]).fold(f64::MAX, f64::min);
        let diff = rows
            .iter()
            .zip(&rows_c)
            .map(|(a, b)| (a.1[i] - b.1[j]).abs())
            .fold(0.0, f64::max);
        println!("{name}: range {range:.3e}, max difference {diff:.3e}");
        worst = worst.max(diff);
    }
    let dz = rows.last().unwrap().1[col(&cols, "G_z")] - 0.5;
    println!("G_z moved {dz:.3e} m; carried run: {} steps", rep.steps);
    assert!(dz.abs() > 1e-4, "the cube should settle visibly: {dz:e}");
    assert!(worst < 1e-10, "carried vs plain: {worst:e}");
    for w in ["bottom", "x-", "x+"] {
        let name = format!("wall_{w}_f{}", if w == "bottom" { "z" } else { "x" });
        let (i, j) = (col(&cols, &name), col(&cols_c, &name));
        let diff = rows
            .iter()
            .zip(&rows_c)
            .skip(2)
            .map(|(a, b)| (a.1[i] - b.1[j]).abs())
            .fold(0.0, f64::max);
        let scale = rows.iter().map(|r| r.1[i].abs()).fold(0.0, f64::max);
        println!("{name}: max {scale:.4e} N, carried differs by {diff:.3e}");
        // the walls' force columns of a run with bodies take the accelerations from the
        // velocities' differences (first order in dt; the mesh alone solves for them): measured
        // 2.7 % (bottom) and 0.06 % (sides) of the largest force at dt = 0.01
        assert!(diff < 0.05 * scale, "{name}: {diff:e} of {scale:e}");
    }
}

/// The shaken tank: `x_c(t) = 0.05 sin(3 t)` along x for both the prescribed container and the
/// driven body (the fluid starts with the tank's velocity in both).
const SHAKE: &str = "{ x = { harmonic = { amplitude = 0.05, omega = 3.0 } } }";

/// The largest difference of column `name` between two runs of the same rows, and the
/// column's largest magnitude.
fn column_difference(
    (cols, rows): (&[String], &common::Rows),
    (cols_c, rows_c): (&[String], &common::Rows),
    name: &str,
) -> (f64, f64) {
    let (i, j) = (col(cols, name), col(cols_c, name));
    assert_eq!(rows.len(), rows_c.len());
    let diff = rows
        .iter()
        .zip(rows_c)
        .map(|(a, b)| (a.1[i] - b.1[j]).abs())
        .fold(0.0, f64::max);
    let scale = rows.iter().map(|r| r.1[i].abs()).fold(0.0, f64::max);
    (diff, scale)
}

/// Issue 20 item 1: a body with a prescribed translation (`[[body]] motion`) moves as told,
/// with its orientation held (linear rheonomic rows, eliminated: no multiplier holds it).
#[test]
fn driven_body_follows_its_motion() {
    let s = Scene::from_toml(&format!(
        "{FLUID}\n[[body]]\nname = \"tank\"\nmass = 50.0\nsize = [1.0, 1.0, 1.0]\nposition = \
         [0.5, 0.5, -1.0]\nmotion = {SHAKE}\n\n[[probe]]\nname = \"T\"\nkind = \
         \"body\"\nbody = \"tank\"\n"
    ))
    .unwrap();
    let (cols, rows, rep) = common::run_scene(&s);
    println!("columns {cols:?}");
    let (x, z) = (col(&cols, "T_x"), col(&cols, "T_z"));
    let mut worst: f64 = 0.0;
    for (t, v) in &rows {
        let want = 0.5 + 0.05 * (3.0 * t).sin();
        worst = worst.max((v[x] - want).abs()).max((v[z] + 1.0).abs());
    }
    println!(
        "driven body: worst position error {worst:.3e} over {} steps",
        rep.steps
    );
    assert!(worst < 1e-12, "{worst:e}");
    // the rows are eliminated: no rigidity multipliers are left for the driven body
    assert_eq!(rep.n_bodies, 1);
}

/// The largest differences between the prescribed container and the container carried by
/// the driven body at step `dt`: the mass centre's position (m) and velocity (m/s), and the
/// wall forces over the largest wall force, printed per column.
fn driven_differences(dt: f64) -> (f64, f64, f64) {
    let fluid = FLUID.replace("dt = 0.01", &format!("dt = {dt}"));
    let plain = Scene::from_toml(&format!(
        "{fluid}\n[container]\nsize = [1.0, 1.0, 1.0]\nmotion = {SHAKE}\n"
    ))
    .unwrap();
    let carried = Scene::from_toml(&format!(
        "{fluid}\n[container]\nsize = [1.0, 1.0, 1.0]\nbody = \"tank\"\n\n[[body]]\nname = \
         \"tank\"\nmass = 50.0\nsize = [1.0, 1.0, 1.0]\nposition = [0.5, 0.5, 0.5]\nmotion = \
         {SHAKE}\n"
    ))
    .unwrap();
    let (cols, rows, _) = common::run_scene(&plain);
    let (cols_c, rows_c, _) = common::run_scene(&carried);
    let a = (cols.as_slice(), &rows);
    let b = (cols_c.as_slice(), &rows_c);
    let range = rows
        .iter()
        .map(|r| r.1[col(&cols, "G_x")])
        .fold(f64::MIN, f64::max)
        - rows
            .iter()
            .map(|r| r.1[col(&cols, "G_x")])
            .fold(f64::MAX, f64::min);
    assert!(range > 1e-2, "the tank should move the fluid: {range:e}");
    let (mut pos, mut vel) = (0.0_f64, 0.0_f64);
    for name in ["G_x", "G_y", "G_z", "G_vx", "G_vy", "G_vz"] {
        let (d, scale) = column_difference(a, b, name);
        println!("dt {dt}: {name}: max {scale:.4e}, max difference {d:.3e}");
        if name.contains('v') {
            vel = vel.max(d);
        } else {
            pos = pos.max(d);
        }
    }
    let fmax = ["x-", "x+", "bottom"]
        .iter()
        .map(|w| {
            let name = format!("wall_{w}_f{}", if *w == "bottom" { "z" } else { "x" });
            column_difference(a, b, &name).1
        })
        .fold(0.0, f64::max);
    let mut force: f64 = 0.0;
    for w in ["x-", "x+", "y-", "y+", "bottom"] {
        for k in ["fx", "fy", "fz"] {
            let name = format!("wall_{w}_{k}");
            let (d, scale) = column_difference(a, b, &name);
            println!("dt {dt}: {name}: max {scale:.4e} N, carried differs by {d:.3e}");
            force = force.max(d / fmax);
        }
    }
    let (d, scale) = column_difference(a, b, "wall_work");
    println!("dt {dt}: wall_work: max {scale:.4e} J, carried differs by {d:.3e}");
    (pos, vel, force)
}

/// Acceptance 2, second half: a container carried by a body driven harmonically reproduces
/// the prescribed container's run (same `d(t)`, the fluid starting with the tank's velocity):
/// the mass centre and the wall forces (the carried walls' from their rows' multipliers, the
/// plain container's from the reduced equations of motion).
///
/// What limits the agreement is the time scheme, not the walls: the prescribed walls are
/// eliminated (their normal motion is `e_p(t)`, exact at every step), the carried ones are
/// multiplier rows (index 3: the positions hold at every step, the velocities and
/// accelerations follow generalized-alpha's update), so the two runs differ by O(dt^2).
/// Measured (0.2 s): dt = 0.01: mass centre 1.8e-7 m, its velocity 6.0e-6 m/s, wall forces
/// 2.3e-5 of the largest; dt = 0.005: a quarter of each (the test asserts the second order and
/// the mass centre to 1e-6 m).
#[test]
fn tank_on_a_driven_body_reproduces_the_prescribed_container() {
    let coarse = driven_differences(0.01);
    let fine = driven_differences(0.005);
    println!("dt 0.01: {coarse:?}; dt 0.005: {fine:?}");
    assert!(
        fine.0 < 1e-6 && coarse.0 < 1e-6,
        "mass centre: {coarse:?} {fine:?}"
    );
    for (c, f, what) in [
        (coarse.0, fine.0, "mass centre"),
        (coarse.1, fine.1, "velocity"),
        (coarse.2, fine.2, "wall forces"),
    ] {
        let order = (c / f).log2();
        println!("{what}: observed order {order:.2}");
        assert!(order > 1.7, "{what}: {c:e} -> {f:e}, order {order}");
    }
    assert!(fine.2 < 1e-4, "wall forces: {fine:?}");
}

/// Rotating tanks: the carried walls' forces lie along the walls' current normals `R n_b`.
/// (This failed in its first step until the mass was given the stiffness's pattern: with the
/// body's coordinates free, the reduced mesh-body coupling entries were in the stiffness only,
/// and the iteration matrix added the two reduced matrices value by value, misaligned.)
/// The tank turns about the vertical through its centre (a driven revolute joint, `phi = 2.5
/// t^2`, from rest like the fluid); after 0.2 s the x+ wall's normal is `(cos 0.1, sin 0.1,
/// 0)`: its force has that direction (an axis-aligned column would have no y component).
#[test]
fn rotating_tank_forces_follow_the_walls() {
    let s = Scene::from_toml(&format!(
        "{FLUID}\n[container]\nsize = [1.0, 1.0, 1.0]\nbody = \"tank\"\n\n[[body]]\nname = \
         \"tank\"\nmass = 50.0\nsize = [1.0, 1.0, 1.0]\nposition = [0.5, 0.5, 0.5]\n\n[[joint]]\n\
         kind = \"revolute\"\nbody = \"tank\"\npoint = [0.5, 0.5, 0.5]\naxis = [0.0, 0.0, 1.0]\n\
         drive = {{ polynomial = [0.0, 0.0, 2.5] }}\n"
    ))
    .unwrap();
    let (cols, rows, _) = common::run_scene(&s);
    let last = &rows.last().unwrap().1;
    let t = rows.last().unwrap().0;
    let f = ["fx", "fy", "fz"].map(|k| last[col(&cols, &format!("wall_x+_{k}"))]);
    let phi = 2.5 * t * t;
    let n = [phi.cos(), phi.sin(), 0.0];
    let along = f[0] * n[0] + f[1] * n[1];
    let across = -f[0] * n[1] + f[1] * n[0];
    println!("t = {t}: wall x+ force {f:?}, along the normal {along:.4e}, across {across:.3e}");
    assert!(
        along.abs() > 1.0,
        "the fluid presses on the wall: {along:e}"
    );
    assert!(across.abs() < 1e-9 * along.abs(), "{across:e}");
    assert!(
        f[1].abs() > 0.05 * along.abs(),
        "the normal has turned: {f:?}"
    );
}
