//! The damping matrix's bound `C <= share M` (`Model::damping_share`), by which the dynamic
//! runs leave a negligible damping matrix out of the iteration matrix (`DAMPING_SHARE_MIN`):
//! the bound holds against the largest generalized eigenvalue of the assembled (C, M) at rest,
//! and is not loose by orders; water on the paper's sloshing mesh falls below the limit, a
//! viscous fluid and a damped solid do not; the iteration matrix holds `c_C C` exactly when the
//! share is above the limit; the run with and without the damping matrix agree. The viscous
//! part of the stiffness, bounded by `3 |L|` times the damping's (`Model::max_rate`), is left
//! out below the same limit (the tangent at rest, symmetric and structured): `max_rate` against
//! a uniform velocity gradient, the iteration matrix with and without it.

mod common;

use ancf_core::dynamics::{DynamicOptions, FlexibleSystem, DAMPING_SHARE_MIN};
use ancf_core::integrator::{IterationCoefficients, SecondOrderSystem};
use ancf_core::material::{Tangent9, TangentTerms};
use ancf_core::{
    Constraints, CscMatrix, ElementKind, Material, Mesh, Model, NewtonianFluid,
    SaintVenantKirchhoff,
};
use nalgebra::{DMatrix, Matrix3};
use std::sync::Arc;

fn dense(a: &CscMatrix) -> DMatrix<f64> {
    let d = a.to_dense();
    DMatrix::from_fn(a.nrows, a.ncols, |i, j| d[i][j])
}

/// The largest generalized eigenvalue of (C, M) at the reference state, at rest.
fn largest_ratio(m: &Model) -> f64 {
    let e0 = m.reference_state().to_vec();
    let v0 = vec![0.0; e0.len()];
    let mut c = m.pattern();
    c.values.fill(0.0);
    m.add_damping(&e0, &v0, 1.0, &mut c).unwrap();
    let (c, mass) = (dense(&c), dense(m.mass_matrix()));
    let l_inv = mass.cholesky().unwrap().l().try_inverse().unwrap();
    let a = &l_inv * c * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    a.symmetric_eigenvalues().max()
}

fn laws() -> Vec<(&'static str, Arc<dyn Material>)> {
    vec![
        (
            "fluid",
            Arc::new(NewtonianFluid::new(1000.0, 0.7, 2e6, 0.3).unwrap()),
        ),
        (
            "fluid without bulk viscosity",
            Arc::new(NewtonianFluid::new(1000.0, 20.0, 2e6, 0.0).unwrap()),
        ),
        (
            "damped solid",
            Arc::new(
                SaintVenantKirchhoff::new(1e6, 0.3, 1100.0)
                    .unwrap()
                    .with_damping(0.01)
                    .unwrap(),
            ),
        ),
    ]
}

#[test]
fn the_bound_holds_and_is_not_loose() {
    for kind in [
        ElementKind::Brick3843,
        ElementKind::TetAncf,
        ElementKind::Tet4,
    ] {
        let mesh = Arc::new(Mesh::box_mesh([1.0, 0.5, 0.4], [2, 1, 1], kind, [0.0; 3]).unwrap());
        for (name, law) in laws() {
            let m = Model::new(mesh.clone(), law).unwrap();
            let share = m.damping_share().expect("the laws here give a bound");
            let exact = largest_ratio(&m);
            assert!(
                exact <= share * (1.0 + 1e-9),
                "{kind:?} {name}: lambda_max(C, M) = {exact:.4e} above the bound {share:.4e}"
            );
            assert!(
                exact >= share / 10.0,
                "{kind:?} {name}: the bound {share:.4e} is loose, lambda_max = {exact:.4e}"
            );
        }
    }
}

#[test]
fn rate_independent_laws_share_nothing() {
    let mesh = Arc::new(
        Mesh::box_mesh([1.0, 0.5, 0.4], [2, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap(),
    );
    let m = Model::new(
        mesh,
        Arc::new(SaintVenantKirchhoff::new(1e6, 0.3, 1100.0).unwrap()),
    )
    .unwrap();
    assert_eq!(m.damping_share(), Some(0.0));
}

/// Water (mu = 1e-3 Pa s) on the 6^3 mesh of the sloshing cube at dt = 5e-3 (c_C < dt): below
/// the limit (7e-5 with c_C = dt), so its damping matrix is left out; the water-filled link's 20 Pa s core and
/// a solid with a retardation time of 0.05 s (the tuned damper's tower) are above it.
#[test]
fn water_on_the_sloshing_mesh_is_below_the_limit() {
    let share = |mesh: &Arc<Mesh>, law: Arc<dyn Material>| {
        Model::new(mesh.clone(), law)
            .unwrap()
            .damping_share()
            .unwrap()
    };
    let cube =
        Arc::new(Mesh::box_mesh([1.0; 3], [6, 6, 6], ElementKind::Brick3843, [0.0; 3]).unwrap());
    let water = share(
        &cube,
        Arc::new(NewtonianFluid::new(1000.0, 1e-3, 1e6, 0.0).unwrap()),
    );
    let dt = 5e-3;
    assert!(
        dt * water < DAMPING_SHARE_MIN,
        "water: c_C share <= {:.3e}",
        dt * water
    );
    let core = share(
        &cube,
        Arc::new(NewtonianFluid::new(1000.0, 20.0, 1e6, 0.0).unwrap()),
    );
    assert!(dt * core > DAMPING_SHARE_MIN, "20 Pa s: {:.3e}", dt * core);
    let tower = share(
        &cube,
        Arc::new(
            SaintVenantKirchhoff::new(4.44e8, 0.3, 1000.0)
                .unwrap()
                .with_damping(0.05)
                .unwrap(),
        ),
    );
    assert!(
        dt * tower > DAMPING_SHARE_MIN,
        "damped solid: {:.3e}",
        dt * tower
    );
}

/// A 0.4 x 0.4 x 0.2 block of 2 x 2 x 1 bricks clamped on its floor (z = 0), its top layer's
/// positions moving at 0.5 m/s along x: the reduction, the reference state and that velocity.
fn thrown_block() -> (Arc<Mesh>, ancf_core::Reduction, Vec<f64>, Vec<f64>) {
    let mesh = Arc::new(
        Mesh::box_mesh([0.4, 0.4, 0.2], [2, 2, 1], ElementKind::Brick3843, [0.0; 3]).unwrap(),
    );
    let mut c = Constraints::new(mesh.clone());
    c.clamp_plane(2, 0.0).unwrap();
    let red = c.reduce().unwrap();
    let e0 = mesh.reference_state().to_vec();
    let mut v0 = vec![0.0; e0.len()];
    for (node, x) in mesh.nodes().iter().enumerate() {
        if x[2] > 0.0 {
            v0[node * mesh.dofs_per_node()] = 0.5;
        }
    }
    (mesh, red, e0, v0)
}

/// The values of the thrown block's iteration matrix for a fluid of viscosity `mu` (k = 1e5),
/// at the block's state with its velocity times `scale`, for the coefficients `c`.
fn block_iteration_matrix(mu: f64, scale: f64, c: IterationCoefficients) -> Vec<f64> {
    let (mesh, red, e0, v0) = thrown_block();
    let (q, v) = (red.project(&e0), red.project(&v0));
    let m = Model::new(
        mesh,
        Arc::new(NewtonianFluid::new(1000.0, mu, 1e5, 0.0).unwrap()),
    )
    .unwrap();
    let opts = DynamicOptions::default();
    let mut sys = FlexibleSystem::new(&m, &red, &e0, &opts).unwrap();
    let vs: Vec<f64> = v.iter().map(|x| x * scale).collect();
    sys.iteration_matrix(&q, &vs, &[], 0.0, c)
        .unwrap()
        .values
        .clone()
}

/// Water that gives no bound: its damping matrix is always assembled (the law forwarded whole).
#[derive(Debug)]
struct Unbounded(NewtonianFluid);

impl Material for Unbounded {
    fn kind(&self) -> ancf_core::material::MaterialKind {
        self.0.kind()
    }
    fn density(&self) -> f64 {
        self.0.density()
    }
    fn energy_density(&self, f: &Matrix3<f64>) -> f64 {
        self.0.energy_density(f)
    }
    fn elastic_pk(&self, f: &Matrix3<f64>) -> Matrix3<f64> {
        self.0.elastic_pk(f)
    }
    fn second_pk(&self, f: &Matrix3<f64>, fd: &Matrix3<f64>) -> Matrix3<f64> {
        self.0.second_pk(f, fd)
    }
    fn tangent_terms(&self, f: &Matrix3<f64>, fd: &Matrix3<f64>) -> TangentTerms {
        self.0.tangent_terms(f, fd)
    }
    fn damping_terms(&self, f: &Matrix3<f64>, fd: &Matrix3<f64>) -> Option<TangentTerms> {
        self.0.damping_terms(f, fd)
    }
    fn stiffness_tangent(&self, f: &Matrix3<f64>, fd: &Matrix3<f64>) -> Tangent9 {
        self.0.stiffness_tangent(f, fd)
    }
    fn has_symmetric_tangent(&self) -> bool {
        self.0.has_symmetric_tangent()
    }
    fn dissipation_density(&self, f: &Matrix3<f64>, fd: &Matrix3<f64>) -> f64 {
        self.0.dissipation_density(f, fd)
    }
    fn is_rate_dependent(&self) -> bool {
        self.0.is_rate_dependent()
    }
    fn newtonian_moduli(&self) -> Option<[f64; 3]> {
        self.0.newtonian_moduli()
    }
    fn damping_modulus(&self) -> Option<f64> {
        None
    }
    fn elastic_constants(&self) -> Option<(f64, f64)> {
        self.0.elastic_constants()
    }
    fn bulk_modulus(&self) -> Option<f64> {
        Material::bulk_modulus(&self.0)
    }
    fn pressure(&self, f: &Matrix3<f64>) -> f64 {
        Material::pressure(&self.0, f)
    }
}

/// A water block on a no-slip floor, thrown sideways under gravity (0.3 s, dt = 5e-3, Newton
/// to 1e-10): the run that leaves the damping matrix and the viscous stiffness out (the
/// water's bound: the tangent at rest) and the one that assembles both every time (the same
/// law giving no bound) reach the same states to 1e-9 of the motion, with their Newton counts
/// within 5 %.
#[test]
fn leaving_the_damping_matrix_out_changes_nothing_but_the_time() {
    let (mesh, red, e0, v0) = thrown_block();
    let water = NewtonianFluid::new(1000.0, 1e-3, 1e5, 0.0).unwrap();
    let opts = DynamicOptions {
        dt: 5e-3,
        t_end: 0.3,
        tolerance: 1e-10,
        gravity: Some([0.0, 0.0, -9.81]),
        ..Default::default()
    };
    let run = |law: Arc<dyn Material>| {
        let m = Model::new(mesh.clone(), law).unwrap();
        let mut last = Vec::new();
        let sum = m
            .simulate(&red, &e0, &v0, &opts, &mut |_, e, _| {
                last = e.to_vec();
                Ok(())
            })
            .unwrap();
        (m.damping_share(), sum, last)
    };
    let (share, left_out, a) = run(Arc::new(water));
    assert!(opts.dt * share.unwrap() < DAMPING_SHARE_MIN);
    let (none, assembled, b) = run(Arc::new(Unbounded(water)));
    assert!(none.is_none());
    let (motion, diff) = (common::max_diff(&a, &e0), common::max_diff(&a, &b));
    assert!(motion > 0.05, "the block moves: {motion}");
    assert!(
        diff <= 1e-9 * motion,
        "states differ by {diff:.3e} (motion {motion:.3e})"
    );
    let (na, nb) = (left_out.newton_iterations, assembled.newton_iterations);
    assert!(
        (na as f64 - nb as f64).abs() <= 0.05 * nb as f64,
        "Newton iterations {na} (left out) vs {nb} (assembled)"
    );
}

/// The iteration matrix of a moving water block does not depend on c_C (C is left out: the
/// stiffness alone, at a state with velocities), and the same block of a 20 Pa s fluid does, by
/// `c_C C` (C assembled): the skip happens where the share is small and only there.
#[test]
fn the_iteration_matrix_holds_the_damping_only_above_the_limit() {
    let matrix = |mu: f64, c_c: f64| {
        block_iteration_matrix(mu, 1.0, IterationCoefficients { c_k: 1e-6, c_c })
    };
    let diff = common::max_diff;
    // water: c_C share = 1e-3 * share is below the limit for both c_C
    let (w1, w2) = (matrix(1e-3, 1e-3), matrix(1e-3, 2e-3));
    assert_eq!(
        diff(&w1, &w2),
        0.0,
        "water's iteration matrix depends on c_C"
    );
    // 20 Pa s: above the limit, the difference is c_C C, non-zero
    let (v1, v2) = (matrix(20.0, 1e-3), matrix(20.0, 2e-3));
    let scale = v1.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(
        diff(&v1, &v2) > 1e-6 * scale,
        "the viscous fluid's C is missing"
    );
}

/// `Model::max_rate` is `|L|_F` for a uniform velocity gradient `v = L X` at the reference
/// state (F = I, F' = L) and `v = L A X` at the homogeneous state `x = A X` (F = A, J = 1.43,
/// F' = L A: `F' F^-1 = L`, so a rate without the inverse, or without the division by J, fails)
/// on every element kind, 0 for a rate-independent law, and infinite on an inverted state.
#[test]
fn max_rate_is_the_velocity_gradient() {
    let l = Matrix3::new(0.3, -1.2, 0.5, 0.7, -0.4, 2.0, -0.9, 0.1, 0.6);
    let water: Arc<dyn Material> = Arc::new(NewtonianFluid::new(1000.0, 1e-3, 1e5, 0.0).unwrap());
    let solid: Arc<dyn Material> = Arc::new(SaintVenantKirchhoff::new(1e6, 0.3, 1000.0).unwrap());
    for &kind in common::ALL_KINDS {
        let mesh =
            Arc::new(Mesh::box_mesh([0.4, 0.3, 0.2], [2, 1, 1], kind, [0.1, 0.0, 0.0]).unwrap());
        let e0 = mesh.reference_state().to_vec();
        // every nodal triplet (positions and gradients) moves with L
        let ev: Vec<f64> = e0
            .chunks_exact(3)
            .flat_map(|x| {
                (l * nalgebra::Vector3::new(x[0], x[1], x[2]))
                    .iter()
                    .copied()
                    .collect::<Vec<_>>()
            })
            .collect();
        let m = Model::new(mesh.clone(), water.clone()).unwrap();
        let got = m.max_rate(&e0, &ev).unwrap();
        assert!(
            (got - l.norm()).abs() <= 1e-12 * l.norm(),
            "{kind:?}: {got} vs {}",
            l.norm()
        );
        // x = A X: every nodal triplet mapped by A, the velocities by L A
        let a: Matrix3<f64> = Matrix3::new(1.3, 0.2, -0.1, 0.1, 0.9, 0.3, -0.2, 0.1, 1.2);
        let map = |m: Matrix3<f64>| -> Vec<f64> {
            e0.chunks_exact(3)
                .flat_map(|x| {
                    (m * nalgebra::Vector3::new(x[0], x[1], x[2]))
                        .iter()
                        .copied()
                        .collect::<Vec<_>>()
                })
                .collect()
        };
        assert!((a.determinant() - 1.0).abs() > 0.3);
        let got = m.max_rate(&map(a), &map(l * a)).unwrap();
        assert!(
            (got - l.norm()).abs() <= 1e-12 * l.norm(),
            "{kind:?} at F = A: {got} vs {}",
            l.norm()
        );
        let s = Model::new(mesh.clone(), solid.clone()).unwrap();
        assert_eq!(s.max_rate(&e0, &ev).unwrap(), 0.0);
        let inverted: Vec<f64> = e0
            .iter()
            .enumerate()
            .map(|(i, x)| if i % 3 == 0 { -x } else { *x })
            .collect();
        assert_eq!(
            m.max_rate(&inverted, &ev).unwrap(),
            f64::INFINITY,
            "{kind:?}"
        );
    }
}

/// Below the limit the iteration matrix is built from the tangent at rest: water's does not
/// depend on the velocities (the matrix at v equals the one at v = 0, where the viscous
/// stiffness vanishes), until the rates grow so large that `c_K 3 |L| share` passes the limit
/// (v x 1e4); the 20 Pa s fluid's depends on them at any rate.
#[test]
fn the_viscous_stiffness_is_left_out_only_below_the_limit() {
    let (mesh, _, e0, v0) = thrown_block();
    let c = IterationCoefficients {
        c_k: 1e-6,
        c_c: 1e-3,
    };
    let water = Model::new(
        mesh.clone(),
        Arc::new(NewtonianFluid::new(1000.0, 1e-3, 1e5, 0.0).unwrap()),
    )
    .unwrap();
    let share = water.damping_share().unwrap();
    let bound = |scale: f64| {
        let ev: Vec<f64> = v0.iter().map(|x| x * scale).collect();
        c.c_k * 3.0 * water.max_rate(&e0, &ev).unwrap() * share
    };
    assert!(
        c.c_c * share < DAMPING_SHARE_MIN
            && bound(1.0) < DAMPING_SHARE_MIN
            && bound(1e4) > DAMPING_SHARE_MIN
    );
    let matrix = |mu: f64, scale: f64| block_iteration_matrix(mu, scale, c);
    let diff = common::max_diff;
    let water_rest = matrix(1e-3, 0.0);
    assert_eq!(
        diff(&matrix(1e-3, 1.0), &water_rest),
        0.0,
        "water's matrix sees the rates"
    );
    let scale = water_rest.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(
        diff(&matrix(1e-3, 1e4), &water_rest) > 1e-12 * scale,
        "violent rates are left out"
    );
    assert!(
        diff(&matrix(20.0, 1.0), &matrix(20.0, 0.0)) > 1e-9 * scale,
        "the 20 Pa s fluid's viscous terms are missing"
    );
}
