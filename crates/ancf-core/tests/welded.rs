//! A rigid body welded to a mesh point (issue 20, the tuned liquid damper's tank on its tower):
//! `[[joint]] kind = "fixed"`, `to = "mesh"` makes `x_b + A s = r(X)` and `u_k = r_X e_k`
//! linear rows in the body's and the element's coordinates (eliminated in preprocessing).
//!
//! The check is independent of the joint's code: the body's weight, its centre a = 0.2 m beyond
//! the tip, is statically the generalized force `Q_r = m g`, `Q_{r_X1} = a m g` at the tip
//! node (the virtual work of `m g` at `r + a r_X1`), applied on the mesh alone by the static
//! solver. A dynamic run with the body, damped to rest (rho_inf = 0 with steps near the first
//! period), must end in that static state.

mod common;

use ancf_core::scene::Scene;
use ancf_core::statics::{StaticOptions, StaticProblem};
use nalgebra::Vector3;

const G: f64 = -0.5;
const MASS: f64 = 10.0;
const ARM: f64 = 0.2;
const TIP: [f64; 3] = [1.0, 0.1, 0.1];

fn scene(joint: &str) -> String {
    format!(
        r#"
[mesh]
element = "brick"
size = [1.0, 0.2, 0.2]
cells = [4, 2, 2]

[material]
model = "saint_venant_kirchhoff"
young_modulus = 1.2e6
poisson_ratio = 0.3
density = 1500.0

[[clamp]]
axis = 0
value = 0.0

[loads]
gravity = [0.0, 0.0, {G}]

[[body]]
name = "tank"
mass = {MASS}
size = [0.1, 0.1, 0.1]
position = [{}, 0.1, 0.1]

{joint}

[dynamics]
t_end = 40.0
dt = 1.0
rho_inf = 0.0
tolerance = 1e-12
max_iterations = 40
"#,
        1.0 + ARM
    )
}

const WELD: &str =
    "[[joint]]\nkind = \"fixed\"\nbody = \"tank\"\nto = \"mesh\"\npoint = [1.0, 0.1, 0.1]\n";

/// The body welded to the cantilever's tip: its axes are the mesh's gradients there (the tip
/// rotation is the body's rotation) and the state it settles in is the static state under the
/// body's weight applied on the mesh through the rigid arm.
#[test]
fn body_welded_to_a_cantilever_tip() {
    let s = Scene::from_toml(&scene(WELD)).unwrap();
    let mut last = Vec::new();
    let rep = s
        .run_dynamic(&mut |_, _, _, e| {
            last = e.to_vec();
            Ok(())
        })
        .unwrap();
    let mesh = ancf_core::scene::build::mesh(&s).unwrap();
    let n = mesh.n_dofs();
    assert_eq!(last.len(), n + 12);
    let (el, xi) = mesh.locate(TIP).unwrap();
    let (r, f) = mesh.evaluate(el, xi, &last[..n]).unwrap();
    // the tip rotation is the body's: u_k = F e_k, and x_b = r + a u_1
    let u = |k: usize| {
        Vector3::new(
            last[n + 3 + 3 * k],
            last[n + 4 + 3 * k],
            last[n + 5 + 3 * k],
        )
    };
    let mut axes: f64 = 0.0;
    for k in 0..3 {
        axes = axes.max((u(k) - f.column(k)).norm());
    }
    let xb = Vector3::new(last[n], last[n + 1], last[n + 2]);
    let arm = (xb - r - ARM * u(0)).norm();
    let tilt = u(0)[2].atan2(u(0)[0]);
    println!(
        "{} steps; tip at {r:?}, body axes vs F at the tip {axes:.2e}, arm {arm:.2e}, tilt {tilt:.4e} rad",
        rep.steps
    );
    assert!(axes < 1e-12 && arm < 1e-12, "{axes:e} {arm:e}");
    assert!(
        tilt < -1e-3,
        "the tip should turn down under the load: {tilt:e}"
    );

    // the static state of the mesh alone under its weight and the body's through the arm
    let mat = common::paper_svk();
    let model = common::model(mesh.clone(), mat);
    let node = mesh
        .nodes()
        .iter()
        .position(|x| (Vector3::from(*x) - Vector3::from(TIP)).norm() < 1e-12)
        .expect("the tip centre is a node");
    let dpn = mesh.dofs_per_node();
    let mut forces = vec![0.0; n];
    forces[node * dpn + 2] = MASS * G;
    forces[node * dpn + 3 + 2] = ARM * MASS * G;
    let fixed_dofs: Vec<usize> = (0..mesh.n_nodes())
        .filter(|&k| mesh.nodes()[k][0].abs() < 1e-12)
        .flat_map(|k| k * dpn..(k + 1) * dpn)
        .collect();
    let sol = model
        .solve_static(
            &StaticProblem {
                fixed_dofs,
                forces: Some(forces),
                gravity: Some([0.0, 0.0, G]),
                ..Default::default()
            },
            &StaticOptions {
                tolerance: 1e-12,
                ..StaticOptions::default()
            },
        )
        .unwrap();
    let (rs, _) = mesh.evaluate(el, xi, &sol.e).unwrap();
    let tip_drop = rs[2] - TIP[2];
    let worst = (0..n)
        .map(|i| (sol.e[i] - last[i]).abs())
        .fold(0.0, f64::max);
    println!(
        "static tip drop {tip_drop:.6e} m, dynamic {:.6e} m; largest coordinate difference {worst:.3e}",
        r[2] - TIP[2]
    );
    assert!(tip_drop < -1e-3, "{tip_drop:e}");
    assert!(worst < 1e-8 * tip_drop.abs(), "{worst:e}");
}

/// Position-only elements have no gradient coordinates for the body's axes: an error naming
/// the joint.
#[test]
fn weld_to_a_position_only_mesh_is_refused() {
    let s = Scene::from_toml(&scene(WELD).replace("\"brick\"", "\"hex8\"")).unwrap();
    let err = s
        .run_dynamic(&mut |_, _, _, _| Ok(()))
        .unwrap_err()
        .to_string();
    println!("{err}");
    assert!(err.contains("joint[0] (fixed tank)"), "{err}");
    assert!(err.contains("gradient coordinates"), "{err}");
}
