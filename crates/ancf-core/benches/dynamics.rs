//! `cargo bench -p ancf-core --bench dynamics [-- cases...]`
//!
//! The Chrono comparison: a soft cantilever 1 x 0.2 x 0.2 m (rho 1500, E 1.2e6, nu 0.3, SVK,
//! root nodes clamped) falling under gravity from rest, dt = 1e-3, 0.5 s, generalized-alpha
//! rho_inf = 0.8; meshes 32x1x1, 128x1x1, 6x6x6 (cases "32", "128", "6x6x6"). Then the two-brick
//! soft pendulum over 2 s with and without curvature conditions ("pendulum"), and the cost of one
//! implicit step on n^3 brick blocks with 1 and 2 threads ("scaling2" ... "scaling12"; 12 only on
//! request). Prints wall time, ms/step, Newton iterations/step and the tip history.

use ancf_core::constraint::Rotation;
use ancf_core::dynamics::DynamicOptions;
use ancf_core::loads::nodes_on_plane;
use ancf_core::{Constraints, ElementKind, Mesh, Model, NeoHookean, SaintVenantKirchhoff};
use std::sync::Arc;

fn falling(cells: [usize; 3]) {
    let mesh =
        Arc::new(Mesh::box_mesh([1.0, 0.2, 0.2], cells, ElementKind::Brick3843, [0.0; 3]).unwrap());
    let m = Model::new(
        mesh.clone(),
        Arc::new(SaintVenantKirchhoff::new(1.2e6, 0.3, 1500.0).unwrap()),
    )
    .unwrap();
    let mut c = Constraints::new(mesh.clone());
    for nd in nodes_on_plane(&mesh, 0, 0.0).unwrap() {
        c.fix_node(nd, &[0, 1, 2, 3]).unwrap();
    }
    let red = c.reduce().unwrap();
    let opts = DynamicOptions {
        dt: 1e-3,
        t_end: 0.5,
        rho_inf: 0.8,
        gravity: Some([0.0, 0.0, -9.81]),
        ..Default::default()
    };
    let e0 = mesh.reference_state().to_vec();
    let v0 = vec![0.0; m.n_dofs()];
    let (el, xi) = mesh.locate([1.0, 0.1, 0.1]).unwrap();
    let mut hist = Vec::new();
    let sum = m
        .simulate(&red, &e0, &v0, &opts, &mut |info, e, _| {
            let k = (info.t * 1000.0).round() as usize;
            if k.is_multiple_of(50) {
                hist.push((info.t, mesh.evaluate(el, xi, e)?.0[2] - 0.1));
            }
            Ok(())
        })
        .unwrap();
    println!(
        "falling cantilever {:?}: {} DOF ({} free), {} steps ({} rejected), wall {:.2} s, {:.2} ms/step, {:.2} Newton/step, {} factorizations",
        cells,
        m.n_dofs(),
        red.n_reduced,
        sum.steps,
        sum.rejected_steps,
        sum.wall_time,
        1e3 * sum.wall_time / sum.steps as f64,
        sum.newton_iterations as f64 / sum.steps as f64,
        sum.factorizations
    );
    println!(
        "  tip z (centre of the free end): {}",
        hist.iter()
            .map(|(t, z)| format!("t={t:.2}: {z:.5}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
}

fn pendulum() {
    let mesh = Arc::new(
        Mesh::box_mesh([2.0, 0.2, 0.2], [2, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap(),
    );
    let m = Model::new(
        mesh.clone(),
        Arc::new(NeoHookean::new(1.2e6, 0.3, 1500.0).unwrap()),
    )
    .unwrap();
    for with_curvature in [false, true] {
        let rot = Rotation {
            axis: [0.0, 1.0, 0.0],
            point: [0.0, 0.0, 0.1],
            rate: 2.0,
        };
        let mut c = Constraints::new(mesh.clone());
        for nd in nodes_on_plane(&mesh, 0, 0.0).unwrap() {
            c.rotate_point(mesh.nodes()[nd], &rot).unwrap();
        }
        if with_curvature {
            c.curvature_continuity_on_interfaces().unwrap();
        }
        let red = c.reduce().unwrap();
        let e0 = mesh.reference_state().to_vec();
        let v0 = rot.rigid_velocity(&mesh).unwrap();
        for dt in [4e-3, 2e-3, 1e-3] {
            let opts = DynamicOptions {
                dt,
                t_end: 2.0,
                rho_inf: 0.8,
                ..Default::default()
            };
            let mut tip = [0.0; 3];
            let (el, xi) = mesh.locate([2.0, 0.1, 0.1]).unwrap();
            let sum = m
                .simulate(&red, &e0, &v0, &opts, &mut |_, e, _| {
                    let r = mesh.evaluate(el, xi, e)?.0;
                    tip = [r[0], r[1], r[2]];
                    Ok(())
                })
                .unwrap();
            println!(
                "pendulum 2 bricks, curvature {with_curvature}, dt {dt:.0e}: n_reduced {}, {:.0} steps/s, {:.2} Newton/step, wall {:.2} s, tip A(2 s) = ({:.6}, {:.6})",
                red.n_reduced,
                sum.steps as f64 / sum.wall_time,
                sum.newton_iterations as f64 / sum.steps as f64,
                sum.wall_time,
                tip[0],
                tip[2]
            );
        }
    }
}

/// Wall time of one implicit step (full Newton, refactorizing every iteration) of a clamped
/// 1 x 1 x 1 block of n^3 bricks falling under gravity, with 1 and 2 threads.
fn scaling(n: usize) {
    let mesh = Arc::new(
        Mesh::box_mesh([1.0, 1.0, 1.0], [n; 3], ElementKind::Brick3843, [0.0; 3]).unwrap(),
    );
    let m = Model::new(
        mesh.clone(),
        Arc::new(SaintVenantKirchhoff::new(1.2e6, 0.3, 1500.0).unwrap()),
    )
    .unwrap();
    let mut c = Constraints::new(mesh.clone());
    for nd in nodes_on_plane(&mesh, 0, 0.0).unwrap() {
        c.fix_node(nd, &[0, 1, 2, 3]).unwrap();
    }
    let red = c.reduce().unwrap();
    let e0 = mesh.reference_state().to_vec();
    let v0 = vec![0.0; m.n_dofs()];
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let opts = DynamicOptions {
            dt: 1e-3,
            t_end: 2e-3,
            rho_inf: 0.8,
            gravity: Some([0.0, 0.0, -9.81]),
            reuse_jacobian: false,
            ..Default::default()
        };
        let sum = pool.install(|| {
            m.simulate(&red, &e0, &v0, &opts, &mut |_, _, _| Ok(()))
                .unwrap()
        });
        println!(
            "step scaling {n:2}^3 bricks, {:6} DOF, {threads} thread(s): {:.1} ms/step, {:.1} ms/Newton iteration ({:.1} iterations/step)",
            red.n_reduced,
            1e3 * sum.wall_time / sum.steps as f64,
            1e3 * sum.wall_time / sum.newton_iterations as f64,
            sum.newton_iterations as f64 / sum.steps as f64
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let all = args.is_empty();
    let want = |k: &str| all || args.iter().any(|a| a == k);
    if want("pendulum") {
        pendulum();
    }
    if want("32") {
        falling([32, 1, 1]);
    }
    if want("128") {
        falling([128, 1, 1]);
    }
    if want("6x6x6") {
        falling([6, 6, 6]);
    }
    for n in [2usize, 4, 6, 8, 12] {
        if want(&format!("scaling{n}")) || (all && n <= 8) {
            scaling(n);
        }
    }
}
