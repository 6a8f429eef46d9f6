//! The Krylov path of the implicit driver (issue 13): a run with `linear_solver = Iterative`
//! (CG with node-block Jacobi for the symmetric solids, BiCGStab for the fluid's non-symmetric
//! matrix) reaches the same states as the direct sparse Cholesky / LU to the Newton tolerance,
//! and reports its Krylov iterations. The whole dynamics suite can also be rerun with either
//! solver forced: `ANCF_LINEAR_SOLVER=iterative cargo test --release -p ancf-core --test dynamics`.

mod common;
use ancf_core::dynamics::{DynamicOptions, DynamicSummary, LinearSolverKind};
use ancf_core::loads::nodes_on_plane;
use ancf_core::{
    Constraints, ElementKind, Material, Mesh, Model, NewtonianFluid, Reduction, TimeFunction,
};
use common::max_diff;
use std::sync::Arc;

/// Run and return (summary, final full state, the largest |e| over the run).
fn run(m: &Model, red: &Reduction, v0: &[f64], o: &DynamicOptions) -> (DynamicSummary, Vec<f64>) {
    let e0 = m.mesh().reference_state().to_vec();
    let mut last = Vec::new();
    let s = m
        .simulate(red, &e0, v0, o, &mut |_, e, _| {
            last = e.to_vec();
            Ok(())
        })
        .unwrap();
    (s, last)
}

/// Newton stops when `c_K |d| <= tol (1 + |q|)`: two converged solutions of the same step agree
/// to a few times that (the error left by either stop), and over a run the differences add up
/// step by step, so the test allows 10 tol (1 + |q|) per step.
fn bound(o: &DynamicOptions, steps: usize, scale: f64) -> f64 {
    10.0 * o.tolerance * (1.0 + scale) * steps as f64
}

/// 0.05 s under gravity at the step `dt`, with the direct solver.
fn falling(dt: f64) -> DynamicOptions {
    DynamicOptions {
        dt,
        t_end: 0.05,
        gravity: Some([0.0, 0.0, -9.81]),
        linear_solver: LinearSolverKind::Direct,
        ..Default::default()
    }
}

/// A soft SVK cube 4 x 2 x 2 bricks clamped at X1 = 0 falling under gravity: the Krylov path
/// (CG) equals the direct one.
#[test]
fn cg_matches_the_direct_solver_on_a_falling_block() {
    let (mesh, m) = common::bar([1.0, 0.5, 0.5], [4, 2, 2], common::paper_svk());
    let mut c = Constraints::new(mesh.clone());
    c.clamp_plane(0, 0.0).unwrap();
    let red = c.reduce().unwrap();
    let mut o = falling(2e-3);
    let v0 = vec![0.0; m.n_dofs()];
    let (sd, ed) = run(&m, &red, &v0, &o);
    o.linear_solver = LinearSolverKind::Iterative;
    let (si, ei) = run(&m, &red, &v0, &o);
    assert_eq!(sd.linear_solver, "direct");
    assert_eq!(si.linear_solver, "iterative");
    assert_eq!(sd.linear_iterations, 0);
    let its = si.linear_iterations as f64 / si.newton_iterations as f64;
    println!(
        "CG: {} Newton iterations ({} direct), {its:.1} CG iterations per Newton iteration",
        si.newton_iterations, sd.newton_iterations
    );
    assert!(its > 1.0 && its < 200.0, "{its} CG iterations per solve");
    let scale = ed.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let d = max_diff(&ed, &ei);
    let tip_sag = 0.5 - ed[ed.len() - 12 + 2]; // the last node's X3 (top far corner)
    println!("max |e_iterative - e_direct| = {d:.2e} (tip sag {tip_sag:.3e} m)");
    assert!(tip_sag > 1e-4, "the block must have moved: {tip_sag:e}");
    assert!(d <= bound(&o, sd.steps, scale), "{d:e}");
}

/// The fluid's non-symmetric iteration matrix (BiCGStab): the 2^3 cube of Newtonian fluid in
/// its open slip-wall box under gravity with a swirl, direct LU against Krylov.
#[test]
fn bicgstab_matches_the_direct_solver_on_a_fluid_step() {
    let mesh =
        Arc::new(Mesh::box_mesh([1.0; 3], [2; 3], ElementKind::Brick3843, [0.0; 3]).unwrap());
    let mat: Arc<dyn Material> = Arc::new(NewtonianFluid::new(1000.0, 5.0, 1e6, 0.0).unwrap());
    let m = Model::new(mesh.clone(), mat).unwrap();
    assert!(!m.has_symmetric_tangent());
    let mut c = Constraints::new(mesh.clone());
    c.slip_plane(
        &nodes_on_plane(&mesh, 2, 0.0).unwrap(),
        [0.0, 0.0, 1.0],
        TimeFunction::Constant(0.0),
    )
    .unwrap();
    for axis in 0..2 {
        for side in [0.0, 1.0] {
            let mut n = [0.0; 3];
            n[axis] = 1.0;
            c.slip_plane(
                &nodes_on_plane(&mesh, axis, side).unwrap(),
                n,
                TimeFunction::Constant(side),
            )
            .unwrap();
        }
    }
    let red = c.reduce().unwrap();
    // the swirl v1 = sin(pi X1) cos(pi X3), v3 = -cos(pi X1) sin(pi X3) at the nodes (positions
    // only: the gradients' rates start at zero, which the walls allow)
    let mut v0 = vec![0.0; m.n_dofs()];
    let pi = std::f64::consts::PI;
    for (k, x) in mesh.nodes().iter().enumerate() {
        v0[12 * k] = (pi * x[0]).sin() * (pi * x[2]).cos();
        v0[12 * k + 2] = -(pi * x[0]).cos() * (pi * x[2]).sin();
    }
    let v0 = red.expand_velocity(&red.project(&v0), 0.0);
    let mut o = falling(5e-3);
    let (sd, ed) = run(&m, &red, &v0, &o);
    o.linear_solver = LinearSolverKind::Iterative;
    let (si, ei) = run(&m, &red, &v0, &o);
    assert_eq!(si.linear_solver, "iterative");
    let its = si.linear_iterations as f64 / si.newton_iterations as f64;
    let d = max_diff(&ed, &ei);
    println!(
        "BiCGStab: {its:.1} iterations per Newton iteration; max |e_iterative - e_direct| = {d:.2e}"
    );
    assert!(its >= 1.0, "{its}");
    let scale = ed.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(d <= bound(&o, sd.steps, scale), "{d:e}");
}

/// Constrained (augmented) systems stay direct even when Krylov is asked for, and `Auto` picks
/// by size.
#[test]
fn the_choice_follows_size_and_structure() {
    use ancf_core::linsolve::ITERATIVE_THRESHOLD;
    if std::env::var("ANCF_LINEAR_SOLVER").is_ok() {
        return; // the override is what this test would otherwise check
    }
    assert!(!LinearSolverKind::Auto.uses_krylov(ITERATIVE_THRESHOLD - 1, false));
    assert!(LinearSolverKind::Auto.uses_krylov(ITERATIVE_THRESHOLD, false));
    // a reused Newton matrix stays direct far longer (its factorization serves many solves)
    use ancf_core::linsolve::ITERATIVE_THRESHOLD_REUSED;
    const { assert!(ITERATIVE_THRESHOLD_REUSED > ITERATIVE_THRESHOLD) };
    assert!(!LinearSolverKind::Auto.uses_krylov_reused(ITERATIVE_THRESHOLD_REUSED - 1, false));
    assert!(LinearSolverKind::Auto.uses_krylov_reused(ITERATIVE_THRESHOLD_REUSED, false));
    assert!(!LinearSolverKind::Auto.uses_krylov_reused(1 << 30, true));
    assert!(LinearSolverKind::Iterative.uses_krylov_reused(10, false));
    assert!(!LinearSolverKind::Iterative.uses_krylov(10, true));
    assert!(LinearSolverKind::Iterative.uses_krylov(10, false));
    assert!(!LinearSolverKind::Direct.uses_krylov(1 << 30, false));
}

/// `[dynamics] linear_solver` in a scene file: the report says which solver ran, and a wrong
/// name is an error naming the field.
#[test]
fn scene_field_selects_the_solver() {
    let scene = |solver: &str| {
        common::soft_cantilever(
            [1.0, 0.2, 0.2],
            [4, 1, 1],
            &format!(
                r#"
[dynamics]
t_end = 0.01
dt = 2e-3
linear_solver = "{solver}"
"#
            ),
        )
    };
    let report = |solver: &str| {
        ancf_core::scene::Scene::from_toml(&scene(solver))
            .unwrap()
            .run_dynamic(&mut |_, _, _, _| Ok(()))
            .unwrap()
    };
    if std::env::var("ANCF_LINEAR_SOLVER").is_err() {
        assert_eq!(report("auto").linear_solver, "direct");
    }
    let it = report("iterative");
    assert_eq!(it.linear_solver, "iterative");
    assert!(it.linear_iterations > 0);
    assert_eq!(report("direct").linear_solver, "direct");
    let err = ancf_core::scene::Scene::from_toml(&scene("cholesky"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("linear_solver"), "{err}");
}
