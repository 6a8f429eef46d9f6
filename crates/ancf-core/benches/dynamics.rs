//! `cargo bench -p ancf-core --bench dynamics [-- cases...]`
//!
//! The Chrono comparison: a soft cantilever 1 x 0.2 x 0.2 m (rho 1500, E 1.2e6, nu 0.3, SVK,
//! root nodes clamped) falling under gravity from rest, dt = 1e-3, 0.5 s, generalized-alpha
//! rho_inf = 0.8; meshes 32x1x1, 128x1x1, 6x6x6 (cases "32", "128", "6x6x6"). Then the two-brick
//! soft pendulum over 2 s with and without curvature conditions ("pendulum"), and the cost of one
//! implicit step on n^3 brick blocks with 1 and 2 threads ("scaling2" ... "scaling12"; 12 only on
//! request). Prints wall time, ms/step, Newton iterations/step and the tip history.

use ancf_core::constraint::Rotation;
use ancf_core::dynamics::{DynamicOptions, LinearSolverKind};
use ancf_core::{Constraints, ElementKind, Mesh, Model, NeoHookean, SaintVenantKirchhoff};
use std::sync::Arc;

#[path = "../tests/common/pendulum.rs"]
mod pendulum;

/// A box of `kind` elements (the paper's SVK: E 1.2e6, nu 0.3, rho 1500) clamped at X1 = 0:
/// (mesh, model, reduction).
fn clamped(
    kind: ElementKind,
    size: [f64; 3],
    cells: [usize; 3],
) -> (Arc<Mesh>, Model, ancf_core::Reduction) {
    let mesh = Arc::new(Mesh::box_mesh(size, cells, kind, [0.0; 3]).unwrap());
    let m = Model::new(
        mesh.clone(),
        Arc::new(SaintVenantKirchhoff::new(1.2e6, 0.3, 1500.0).unwrap()),
    )
    .unwrap();
    let mut c = Constraints::new(mesh.clone());
    c.clamp_plane(0, 0.0).unwrap();
    let red = c.reduce().unwrap();
    (mesh, m, red)
}

fn falling(cells: [usize; 3]) {
    let (mesh, m, red) = clamped(ElementKind::Brick3843, [1.0, 0.2, 0.2], cells);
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
    let tm = sum.timings;
    println!(
        "  time split: residual {:.2} s, assembly {:.2} s, factorization {:.2} s, solves {:.2} s, output {:.2} s; peak memory {:.0} MB",
        tm.residual,
        tm.assembly,
        tm.factorization,
        tm.solve,
        tm.output,
        sum.peak_memory.unwrap_or(0) as f64 / 1e6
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
    let (mesh, m) = pendulum::bar();
    for with_curvature in [false, true] {
        let rot = Rotation {
            axis: [0.0, 1.0, 0.0],
            point: [0.0, 0.0, 0.1],
            rate: 2.0,
        };
        let red = pendulum::driven(&mesh, &rot, with_curvature);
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
                "pendulum 2 bricks, curvature {with_curvature}, dt {dt:.0e}: n_reduced {}, {:.0} steps/s, {:.2} Newton/step, {} factorizations, wall {:.2} s, tip A(2 s) = ({:.6}, {:.6})",
                red.n_reduced,
                sum.steps as f64 / sum.wall_time,
                sum.newton_iterations as f64 / sum.steps as f64,
                sum.factorizations,
                sum.wall_time,
                tip[0],
                tip[2]
            );
            let tm = sum.timings;
            println!(
                "  time split: residual {:.3} s, assembly {:.3} s, factorization {:.3} s, solves {:.3} s, output {:.3} s",
                tm.residual, tm.assembly, tm.factorization, tm.solve, tm.output
            );
        }
    }
}

/// Wall time of one implicit step (full Newton, refactorizing every iteration) of a clamped
/// 1 x 1 x 1 block of n^3 ANCF bricks falling under gravity, with 1 and 2 threads.
fn scaling(n: usize, solver: LinearSolverKind) -> f64 {
    scaling_of(ElementKind::Brick3843, n, solver)
}

/// [`scaling`] for any element kind (the hex8 meshes: positions only, 3 DOF per node).
fn scaling_of(kind: ElementKind, n: usize, solver: LinearSolverKind) -> f64 {
    let (mesh, m, red) = clamped(kind, [1.0, 1.0, 1.0], [n; 3]);
    let e0 = mesh.reference_state().to_vec();
    let v0 = vec![0.0; m.n_dofs()];
    let mut per_step = 0.0;
    let name = match kind {
        ElementKind::Hex8 => "hex8",
        _ => "bricks",
    };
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
            linear_solver: solver,
            ..Default::default()
        };
        let sum = pool.install(|| {
            m.simulate(&red, &e0, &v0, &opts, &mut |_, _, _| Ok(()))
                .unwrap()
        });
        let tm = sum.timings;
        per_step = sum.wall_time / sum.steps as f64;
        println!(
            "step scaling {n:2}^3 {name}, {:6} DOF, {} solver, {threads} thread(s): {:.1} ms/step, {:.1} ms/Newton iteration ({:.1} iterations/step, {:.0} linear iterations/Newton iteration); split: residual {:.0}%, assembly {:.0}%, factorization {:.0}%, solves {:.0}%; peak memory {:.0} MB",
            red.n_reduced,
            sum.linear_solver,
            1e3 * per_step,
            1e3 * sum.wall_time / sum.newton_iterations as f64,
            sum.newton_iterations as f64 / sum.steps as f64,
            sum.linear_iterations as f64 / sum.newton_iterations as f64,
            100.0 * tm.residual / sum.wall_time,
            100.0 * tm.assembly / sum.wall_time,
            100.0 * tm.factorization / sum.wall_time,
            100.0 * tm.solve / sum.wall_time,
            sum.peak_memory.unwrap_or(0) as f64 / 1e6,
        );
    }
    per_step
}

/// [`scaling_of`] with the Krylov solver on the n^3 meshes `ns`, and the fitted exponent of the
/// cost against the reduced DOF: `dpn (n + 1)^3` minus the clamped face's `dpn (n + 1)^2`.
fn scaling_ladder(kind: ElementKind, ns: &[usize]) {
    let t: Vec<f64> = ns
        .iter()
        .map(|&n| scaling_of(kind, n, LinearSolverKind::Iterative))
        .collect();
    let dpn = if kind == ElementKind::Hex8 { 3 } else { 12 };
    let dof: Vec<f64> = ns
        .iter()
        .map(|&n| (dpn * (n + 1) * (n + 1) * n) as f64)
        .collect();
    println!(
        "{kind:?} iterative step cost ~ DOF^{:.2} ({}^3 .. {}^3, 2 threads)",
        slope(&dof, &t),
        ns[0],
        ns[ns.len() - 1]
    );
}

/// Least-squares slope of log(y) against log(x).
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = x.iter().zip(y).map(|(a, b)| (a.ln(), b.ln())).unzip();
    let k = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / k, ly.iter().sum::<f64>() / k);
    lx.iter()
        .zip(&ly)
        .map(|(a, b)| (a - mx) * (b - my))
        .sum::<f64>()
        / lx.iter().map(|a| (a - mx) * (a - mx)).sum::<f64>()
}

/// A chain of `n` soft links (2 bricks each, 0.4 x 0.05 x 0.05 m, Neo-Hookean E = 1e7 Pa, rho
/// 1000) hanging horizontally from a revolute joint to the ground and swinging under gravity.
/// Each link is held at both ends by a light rigid hub (4 spherical joints to the face corners);
/// the tip hub of link k-1 and the root hub of link k share a revolute joint about Y. 2n bodies,
/// 2n - 1 revolute joints between bodies (bilinear axis rows in the augmented system), 8n
/// spherical joints (linear, eliminated). Prints the cost per step for the exponent against n.
fn chain(n: usize) -> f64 {
    use ancf_core::multibody::{MultibodySystem, RigidBody};
    use ancf_core::Reduction;
    // links do not touch (a mesh has no duplicate nodes): a gap g, the revolute joint in its
    // middle
    let (l, w, g) = (0.2, 0.05, 0.02);
    let x0 = |k: usize| (2.0 * l + g) * k as f64;
    let mut nodes = Vec::new();
    let mut elements = Vec::new();
    for k in 0..n {
        let base = nodes.len();
        for i in 0..3 {
            for (y, z) in [(0.0, 0.0), (w, 0.0), (w, w), (0.0, w)] {
                nodes.push([x0(k) + l * i as f64, y, z]);
            }
        }
        for b in 0..2 {
            let (p, q) = (base + 4 * b, base + 4 * b + 4);
            // brick order (0,0,0) (1,0,0) (1,1,0) (0,1,0) (0,0,1) (1,0,1) (1,1,1) (0,1,1)
            elements.push(vec![p, q, q + 1, p + 1, p + 3, q + 3, q + 2, p + 2]);
        }
    }
    let mesh = Arc::new(Mesh::new(ElementKind::Brick3843, nodes, elements, None).unwrap());
    let model = Model::new(
        mesh.clone(),
        Arc::new(NeoHookean::new(1e7, 0.3, 1000.0).unwrap()),
    )
    .unwrap();
    let hub = |x: f64| RigidBody {
        mass: 0.05,
        com: [0.0; 3],
        inertia: nalgebra::Matrix3::identity() * 1e-4,
        position: [x, 0.5 * w, 0.5 * w],
        orientation: nalgebra::Matrix3::identity(),
    };
    let mut bodies = Vec::new();
    for k in 0..n {
        bodies.push(hub(x0(k)));
        bodies.push(hub(x0(k) + 2.0 * l));
    }
    let mut sys = MultibodySystem::new(&model, bodies).unwrap();
    let mut rows = Vec::new();
    let corners = [(0.0, 0.0), (w, 0.0), (w, w), (0.0, w)];
    for k in 0..n {
        for (end, el, x) in [(0, 2 * k, x0(k)), (1, 2 * k + 1, x0(k) + 2.0 * l)] {
            for (y, z) in corners {
                let s = [0.0, y - 0.5 * w, z - 0.5 * w];
                rows.extend(sys.spherical(2 * k + end, s, el, [x, y, z]).unwrap());
            }
        }
        let c = [x0(k), 0.5 * w, 0.5 * w];
        if k == 0 {
            rows.extend(
                sys.revolute_ground(0, [0.0; 3], [0.0, 1.0, 0.0], c, [0.0, 1.0, 0.0])
                    .unwrap(),
            );
        } else {
            let y = [0.0, 1.0, 0.0];
            rows.extend(
                sys.add_revolute(2 * k, [0.0; 3], y, 2 * k - 1, [0.0; 3], y)
                    .unwrap(),
            );
        }
    }
    let red = Reduction::new(sys.n_full(), &rows, 1e-10).unwrap();
    let e0 = sys.initial_state();
    let v0 = vec![0.0; sys.n_full()];
    let opts = DynamicOptions {
        dt: 1e-3,
        t_end: 0.03,
        rho_inf: 0.8,
        gravity: Some([0.0, 0.0, -9.81]),
        ..Default::default()
    };
    let mut violation: f64 = 0.0;
    let sum = sys
        .simulate(&red, &e0, &v0, &opts, &mut |info, _, _| {
            violation = violation.max(info.constraint_violation);
            Ok(())
        })
        .unwrap();
    let per_step = sum.wall_time / sum.steps as f64;
    println!(
        "chain of {n:2} soft links: {} bodies, {} free coordinates, {} steps, {:.2} ms/step, {:.2} Newton/step, {} factorizations, max violation {violation:.1e}",
        2 * n,
        red.n_reduced,
        sum.steps,
        1e3 * per_step,
        sum.newton_iterations as f64 / sum.steps as f64,
        sum.factorizations
    );
    per_step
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
    if want("chain") {
        let ns = [10usize, 25, 50];
        let t: Vec<f64> = ns.iter().map(|&n| chain(n)).collect();
        let n: Vec<f64> = ns.iter().map(|&n| n as f64).collect();
        let slope = slope(&n, &t);
        println!("chain: cost per step ~ n^{slope:.2}");
    }
    // "scaling8" (direct and iterative), "scaling12-iterative", "scaling16-iterative", and
    // "scaling-iterative" (8^3 ... 16^3 and the fitted exponent of cost against DOF)
    for n in [2usize, 4, 6, 8, 12, 16] {
        if want(&format!("scaling{n}")) || (all && n <= 8) {
            scaling(n, LinearSolverKind::Direct);
            scaling(n, LinearSolverKind::Iterative);
        } else if want(&format!("scaling{n}-iterative")) {
            scaling(n, LinearSolverKind::Iterative);
        }
    }
    // "scaling-hex8": one step on hex8 meshes 8^3 ... 32^3 (107k DOF) with the Krylov solver
    if want("scaling-hex8") {
        scaling_ladder(ElementKind::Hex8, &[8, 16, 24, 32]);
    }
    if want("scaling-iterative") {
        scaling_ladder(ElementKind::Brick3843, &[8, 12, 16]);
    }
}
