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
