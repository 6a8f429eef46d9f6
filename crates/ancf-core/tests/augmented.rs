//! The multibody system composed of the flexible one (issue 19 point 3): with rigid bodies and
//! joints, the Krylov solver (its block preconditioner covering the multipliers), the option
//! `symmetric_iteration_matrix` and the explicit scheme serve the augmented system, or are
//! refused with the reason.

mod common;

use ancf_core::dynamics::{DynamicOptions, LinearSolverKind, RunStart, Scheme::CentralDifference};
use ancf_core::integrator::{IterationCoefficients, MatrixStructure, SecondOrderSystem};
use ancf_core::multibody::{AugmentedSystem, MultibodySystem, RigidBody};
use ancf_core::reduce::Reduction;
use ancf_core::{ElementKind, Material, Mesh, Model, NeoHookean, NewtonianFluid};
use common::max_diff;
use nalgebra::Matrix3;
use std::sync::Arc;

const G: f64 = 9.81;

fn body(position: [f64; 3]) -> RigidBody {
    RigidBody {
        mass: 1.0,
        com: [0.05, 0.0, 0.0],
        inertia: Matrix3::identity() * 0.01,
        position,
        orientation: Matrix3::identity(),
    }
}

/// A two-brick bar (0.1 <= X1 <= 0.1 + length) of `material`.
fn bar(length: f64, material: Arc<dyn Material>) -> Model {
    let mesh = Mesh::box_mesh(
        [length, 0.2, 0.2],
        [2, 1, 1],
        ElementKind::Brick3843,
        [0.1, -0.1, -0.1],
    )
    .unwrap();
    Model::new(Arc::new(mesh), material).unwrap()
}

/// The bar hanging from a free body on a revolute joint to the ground about X2 through four
/// spherical joints at its end face X1 = 0.1 (the body's six rigidity rows are multipliers).
fn swinging(model: &Model) -> (MultibodySystem<'_>, Reduction) {
    let sys = MultibodySystem::new(model, vec![body([0.0; 3])]).unwrap();
    let mut rows = sys
        .revolute_ground(0, [0.0; 3], [0.0, 1.0, 0.0], [0.0; 3], [0.0, 1.0, 0.0])
        .unwrap();
    for y in [-0.1, 0.1] {
        for z in [-0.1, 0.1] {
            rows.extend(sys.spherical(0, [0.1, y, z], 0, [0.1, y, z]).unwrap());
        }
    }
    let red = Reduction::new(sys.n_full(), &rows, 1e-10).unwrap();
    (sys, red)
}

/// The final full state of a run of `sys` from rest, and its summary.
fn run_to_end(
    sys: &MultibodySystem<'_>,
    red: &Reduction,
    o: &DynamicOptions,
) -> (ancf_core::dynamics::DynamicSummary, Vec<f64>) {
    let mut last = Vec::new();
    let e0 = sys.initial_state();
    let s = sys
        .simulate(red, &e0, &vec![0.0; sys.n_full()], o, &mut |_, e, _| {
            last = e.to_vec();
            Ok(())
        })
        .unwrap();
    (s, last)
}

/// A soft bar on a swinging body with `Iterative`: the multibody system's preconditioner
/// groups cover the multipliers (each body's block with its rigidity rows), so BiCGStab runs on
/// the saddle-point matrix and reaches the direct solver's states to the Newton tolerance
/// (10 tol (1 + |q|) per step, as tests/iterative.rs allows).
#[test]
fn bicgstab_serves_a_pendulum_with_bodies() {
    let model = bar(1.0, Arc::new(NeoHookean::new(1.2e6, 0.3, 1500.0).unwrap()));
    let (sys, red) = swinging(&model);
    let options = |kind| DynamicOptions {
        dt: 2e-3,
        t_end: 0.1,
        gravity: Some([0.0, 0.0, -G]),
        linear_solver: kind,
        ..Default::default()
    };
    let o = options(LinearSolverKind::Iterative);
    let (si, ei) = run_to_end(&sys, &red, &o);
    let (sd, ed) = run_to_end(&sys, &red, &options(LinearSolverKind::Direct));
    assert_eq!(si.linear_solver, "iterative");
    assert_eq!(sd.linear_solver, "direct");
    assert!(si.linear_iterations > 0);
    let d = max_diff(&ei, &ed);
    let scale = ed.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    eprintln!(
        "pendulum with a body: {} BiCGStab iterations over {} Newton iterations ({} direct); max |e_iterative - e_direct| = {d:.2e}",
        si.linear_iterations, si.newton_iterations, sd.newton_iterations
    );
    assert!(
        d <= 10.0 * o.tolerance * (1.0 + scale) * sd.steps as f64,
        "{d:e}"
    );
}

/// A viscous fluid bar on a swinging body: `symmetric_iteration_matrix` is honoured by the
/// augmented system (the fluid's stiffness at fixed F' is not symmetric): with it the
/// mechanical block of the iteration matrix is exactly symmetric and the system asks for
/// Cholesky; without it the block keeps the fluid's asymmetry. Both runs reach the same state to
/// the Newton tolerance (the matrix only steers Newton).
#[test]
fn symmetric_iteration_matrix_is_honoured_with_bodies() {
    let model = bar(
        0.4,
        Arc::new(NewtonianFluid::new(1000.0, 5.0, 2e5, 0.0).unwrap()),
    );
    let (sys, red) = swinging(&model);
    let e0 = sys.initial_state();
    let asymmetry = |symmetric: bool| {
        let o = DynamicOptions {
            symmetric_iteration_matrix: symmetric,
            ..Default::default()
        };
        let mut aug = AugmentedSystem::new(&sys, &red, &e0, &o).unwrap();
        let n = aug.n();
        let q = red.project(&e0);
        // a shearing velocity field (the fluid's asymmetry is O(mu |grad v|))
        let v: Vec<f64> = (0..n)
            .map(|i| ((i * 37) % 11) as f64 / 11.0 - 0.5)
            .collect();
        let lambda = vec![0.0; aug.n_constraints()];
        let c = IterationCoefficients {
            c_k: 1e-3,
            c_c: 1e-2,
        };
        let structure = aug.structure();
        let h = aug.iteration_matrix(&q, &v, &lambda, 0.0, c).unwrap();
        let (mut worst, mut size) = (0.0f64, 0.0f64);
        for col in 0..n {
            for p in h.col_ptr[col]..h.col_ptr[col + 1] {
                let r = h.row_idx[p];
                if r < n {
                    let t = h.position(col, r).map_or(0.0, |p| h.values[p]);
                    worst = worst.max((h.values[p] - t).abs());
                    size = size.max(h.values[p].abs());
                }
            }
        }
        (worst / size, structure)
    };
    let (asym_on, s_on) = asymmetry(true);
    let (asym_off, s_off) = asymmetry(false);
    eprintln!("augmented fluid iteration matrix: relative asymmetry {asym_on:.1e} symmetrized, {asym_off:.1e} as is");
    assert_eq!(asym_on, 0.0);
    assert!(asym_off > 1e-12, "{asym_off}");
    assert_eq!(s_on, MatrixStructure::SymmetricPositiveDefinite);
    assert_eq!(s_off, MatrixStructure::General);
    let final_state = |symmetric| {
        let o = DynamicOptions {
            dt: 2e-3,
            t_end: 0.02,
            gravity: Some([0.0, 0.0, -G]),
            symmetric_iteration_matrix: symmetric,
            ..Default::default()
        };
        run_to_end(&sys, &red, &o).1
    };
    let d = max_diff(&final_state(true), &final_state(false));
    assert!(d < 1e-8, "{d}");
}

/// The explicit scheme with bodies: a body welded to the ground holding a soft bar by four
/// spherical joints (linear rows only, no multipliers) is served, with the tip history of the
/// same bar with those points fixed (an independent reduction of the same equations); a free
/// body (its rigidity rows are multipliers: an index-3 DAE) is refused, the error naming the
/// integrator and the reason.
#[test]
fn explicit_scheme_with_welded_bodies_and_refused_with_joints() {
    let model = bar(1.0, Arc::new(NeoHookean::new(1.2e6, 0.3, 1500.0).unwrap()));
    let mesh = model.mesh().clone();
    let (el, xi) = mesh.locate([1.1, 0.0, 0.0]).unwrap();
    let red = common::fix_points_on_plane(&mesh, 0.1);
    let e0 = mesh.reference_state().to_vec();
    let dt = 0.5 * model.critical_step(&red, &e0).unwrap();
    let opts = DynamicOptions {
        dt,
        t_end: 200.0 * dt,
        gravity: Some([0.0, 0.0, -G]),
        ..Default::default()
    };
    let zero = vec![0.0; mesh.n_dofs()];
    let mut tip_a = Vec::new();
    model
        .simulate_explicit(RunStart::new(&red, &e0, &zero, &opts), &mut |_, e, _| {
            tip_a.push(mesh.evaluate(el, xi, e)?.0);
            Ok(())
        })
        .unwrap();
    let mut sys = MultibodySystem::new(&model, vec![body([0.0; 3])]).unwrap();
    let red2 = common::welded_to_fixed_body(&mut sys, &mesh, 0.1);
    let e1 = sys.initial_state();
    let v1 = vec![0.0; sys.n_full()];
    let mut tip_b = Vec::new();
    let mut record = |_: &ancf_core::dynamics::StepInfo, e: &[f64], _: &[f64]| {
        tip_b.push(mesh.evaluate(el, xi, &e[..mesh.n_dofs()])?.0);
        Ok(())
    };
    let sum = sys
        .simulate_from(
            CentralDifference,
            RunStart::new(&red2, &e1, &v1, &opts),
            &mut record,
            None,
        )
        .unwrap();
    assert_eq!(sum.steps, 200);
    let sag = (tip_a.last().unwrap() - tip_a[0]).norm();
    let diff = tip_a
        .iter()
        .zip(&tip_b)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    eprintln!("explicit, welded body: tip sag {sag:.3e}, histories differ by {diff:.1e}");
    assert!(tip_a.len() == tip_b.len() && sag > 1e-7, "sag {sag}");
    assert!(diff < 1e-9 * sag, "{diff} (sag {sag})");
    // a free body: rigidity multipliers
    let (free, red3) = swinging(&model);
    let err = free
        .simulate_from(
            CentralDifference,
            RunStart::new(
                &red3,
                &free.initial_state(),
                &vec![0.0; free.n_full()],
                &opts,
            ),
            &mut |_, _, _| Ok(()),
            None,
        )
        .unwrap_err()
        .error
        .to_string();
    assert!(
        err.contains("central_difference") && err.contains("nonlinear constraints"),
        "{err}"
    );
}
