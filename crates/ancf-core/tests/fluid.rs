//! The Newtonian fluid at model level (issue 10, item 1): the assembled consistent tangent and
//! damping matrices against finite differences of the assembled forces, the general (all
//! blocks) kernel against the structured one, zero viscous force and power under rigid motion,
//! Newton's quadratic rate on a dynamic step in a slip-wall box, and the hydrostatic column.

// Index loops here mirror the formulas (i, j, a are tensor and function indices).
#![allow(clippy::needless_range_loop)]

mod common;
#[path = "common/slosh.rs"]
mod slosh;

use ancf_core::integrator::{
    generalized_alpha, IterationCoefficients, MatrixStructure, SecondOrderSystem, StateReport,
};
use ancf_core::loads::nodes_on_plane;
use ancf_core::material::{Tangent9, TangentTerms};
use ancf_core::{
    CscMatrix, ElementKind, Material, MaterialKind, Mesh, Model, NewtonianFluid,
    SaintVenantKirchhoff,
};
use common::*;
use nalgebra::{Matrix3, Vector3};
use std::cell::RefCell;
use std::sync::Arc;

fn fluid(mu: f64, k: f64, lambda_v: f64) -> Arc<dyn Material> {
    Arc::new(NewtonianFluid::new(1000.0, mu, k, lambda_v).unwrap())
}

fn sci(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.3e}")).collect();
    format!("[{}]", parts.join(", "))
}

fn dense_max(d: &[Vec<f64>]) -> f64 {
    d.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()))
}

/// The rigid velocity `v0 + w x r` of a (deformed) state e: `w x r_X` for the gradients.
fn rigid_velocity_of(m: &Model, e: &[f64], v0: [f64; 3], w: [f64; 3]) -> Vec<f64> {
    let (w, v0) = (Vector3::from(w), Vector3::from(v0));
    let dpn = m.mesh().dofs_per_node();
    let mut v = vec![0.0; m.n_dofs()];
    for n in 0..m.mesh().n_nodes() {
        for s in 0..dpn / 3 {
            let b = n * dpn + 3 * s;
            let mut u = w.cross(&Vector3::new(e[b], e[b + 1], e[b + 2]));
            if s == 0 {
                u += v0;
            }
            v[b..b + 3].copy_from_slice(u.as_slice());
        }
    }
    v
}

/// K = dQ_int/de at fixed e' and C = dQ_int/de' of a deformed, moving fluid mesh against
/// central differences of the assembled forces, every entry. The viscous stress (mu |F'| ~ 10 x
/// 50 Pa) is of the size of the penalty's (k |J - 1| ~ 1e4 x 0.05): the viscous part of K,
/// which is what makes it non-symmetric, is a large part of it. Error bounds: K with h = 1e-6 has
/// truncation ~h^2 |Q'''| and round-off ~eps |Q| / h ~ 1e-10 |K|: 1e-7 x max|K| keeps a margin
/// while a missing term (the F-dependence of the viscous stress is 10-50% of K) fails by 1e5;
/// the forces are linear in e', so C's differences are exact up to round-off (1e-9).
#[test]
fn fluid_tangent_and_damping_match_finite_differences() {
    let mat = fluid(10.0, 1.0e4, 3.0);
    for kind in [
        ElementKind::Brick3843,
        ElementKind::TetAncf,
        ElementKind::Tet4,
    ] {
        let mesh = Mesh::box_mesh([1.0, 0.8, 0.6], [2, 1, 1], kind, [0.1, 0.0, -0.2]).unwrap();
        let m = model(mesh, mat.clone());
        assert!(!m.has_symmetric_tangent() && m.is_rate_dependent());
        let e = random_state(m.mesh(), 0.05, 21);
        let v = random_velocity(m.mesh(), 50.0, 22);
        let mut k = m.pattern();
        m.add_tangent(&e, Some(&v), 1.0, &mut k).unwrap();
        let kd = k.to_dense();
        let mut c = m.pattern();
        m.add_damping(&e, &v, 1.0, &mut c).unwrap();
        let cd = c.to_dense();
        let (kmax, cmax) = (dense_max(&kd), dense_max(&cd));
        let err_k = common::fd_error(&kd, &e, 1e-6, |x| {
            m.internal_forces_with_velocity(x, Some(&v)).unwrap()
        });
        let err_c = common::fd_error(&cd, &v, 1e-3, |x| {
            m.internal_forces_with_velocity(&e, Some(x)).unwrap()
        });
        let asym = common::asymmetry(&kd);
        let (err_k, err_c, asym) = (err_k / kmax, err_c / cmax, asym / kmax);
        eprintln!("{kind:?}: |K - FD| / max|K| = {err_k:.2e}, |C - FD| / max|C| = {err_c:.2e}, asymmetry of K {asym:.2e}");
        assert!(err_k < 1e-7, "{kind:?}: K differs from FD by {err_k:.2e}");
        assert!(err_c < 1e-9, "{kind:?}: C differs from FD by {err_c:.2e}");
        // the general path is needed: a mirrored upper triangle would be this far off
        assert!(asym > 1e-3, "{kind:?}: K is symmetric ({asym:.2e})?");
    }
}

/// The law of a wrapper `struct W(M, ..)`: kind, density, energy, stress and both tangents are
/// those of the wrapped material `self.0` (a wrapper overrides only its claims).
macro_rules! delegate_law_to_0 {
    () => {
        fn kind(&self) -> MaterialKind {
            self.0.kind()
        }
        fn density(&self) -> f64 {
            self.0.density()
        }
        fn energy_density(&self, f: &Matrix3<f64>) -> f64 {
            self.0.energy_density(f)
        }
        fn second_pk(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Matrix3<f64> {
            self.0.second_pk(f, f_dot)
        }
        fn tangent_terms(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> TangentTerms {
            self.0.tangent_terms(f, f_dot)
        }
        fn damping_terms(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Option<TangentTerms> {
            self.0.damping_terms(f, f_dot)
        }
    };
}

/// A solid whose tangent is its structured terms (a damped solid's without the viscous
/// stiffness `F dS_v/dF`), claimed symmetric (`.1 = true`: the structured kernel and the
/// mirrored scatter) or not (`false`: the general kernel and the scatter without the mirror);
/// both must give the same matrices (the full tangent is the structured terms written out, so
/// only round-off differs: 1e-12 x max).
#[derive(Debug)]
struct GeneralPath(SaintVenantKirchhoff, bool);

impl Material for GeneralPath {
    delegate_law_to_0!();
    fn is_rate_dependent(&self) -> bool {
        self.0.is_rate_dependent()
    }
    fn has_symmetric_tangent(&self) -> bool {
        self.1
    }
    fn symmetric_tangent_at_rest(&self) -> bool {
        self.1
    }
    fn elastic_constants(&self) -> Option<(f64, f64)> {
        self.0.elastic_constants()
    }
}

#[test]
fn general_kernel_equals_the_structured_one_for_solids() {
    let svk = SaintVenantKirchhoff::new(1.0e6, 0.3, 1000.0)
        .unwrap()
        .with_damping(0.01)
        .unwrap();
    for &kind in ALL_KINDS {
        let mesh = Arc::new(Mesh::box_mesh([1.0, 0.5, 0.4], [2, 1, 1], kind, [0.0; 3]).unwrap());
        let a = Model::new(mesh.clone(), Arc::new(GeneralPath(svk, true))).unwrap();
        let b = Model::new(mesh, Arc::new(GeneralPath(svk, false))).unwrap();
        assert!(a.has_symmetric_tangent() && !b.has_symmetric_tangent());
        let e = random_state(a.mesh(), 0.05, 3);
        let v = random_velocity(a.mesh(), 20.0, 4);
        for damping in [false, true] {
            let (mut ka, mut kb) = (a.pattern(), b.pattern());
            if damping {
                a.add_damping(&e, &v, 1.0, &mut ka).unwrap();
                b.add_damping(&e, &v, 1.0, &mut kb).unwrap();
            } else {
                a.add_tangent(&e, Some(&v), 1.0, &mut ka).unwrap();
                b.add_tangent(&e, Some(&v), 1.0, &mut kb).unwrap();
            }
            let kmax = ka.values.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let err = ka
                .values
                .iter()
                .zip(&kb.values)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(
                err < 1e-12 * kmax,
                "{kind:?} (damping {damping}): general kernel off by {err:.2e} (max {kmax:.2e})"
            );
        }
    }
    let t: Tangent9 = svk.stiffness_tangent(&Matrix3::identity(), &Matrix3::zeros());
    assert!((t - t.transpose()).amax() < 1e-9);
}

/// A rigid motion with angular velocity carries no viscous force and dissipates nothing:
/// `F' = W F` gives `D = sym(W) = 0` at every point. At the reference state
/// (`rigid_motion_velocity`) and at a deformed one (`v = v0 + w x r`), for bricks and ANCF tets.
/// Scale: the elastic force |Q(e, 0)| of the deformed state; what is left is round-off of F^-1
/// (1e-12 of it), against a viscous force of mu |w| ~ 1e3 x |w| per area if D were not zero.
#[test]
fn rigid_motion_has_no_viscous_force_or_power() {
    let mat = fluid(1.0e3, 1.0e6, 50.0);
    for kind in [ElementKind::Brick3843, ElementKind::TetAncf] {
        let mesh = Mesh::box_mesh([1.0, 0.8, 0.6], [2, 1, 1], kind, [0.1, 0.0, -0.2]).unwrap();
        let m = model(mesh, mat.clone());
        let (w, v0) = ([0.3, -1.1, 0.7], [0.5, 0.2, -0.4]);
        let e0 = m.mesh().reference_state().to_vec();
        let vr = ancf_core::time_function::rigid_motion_velocity(m.mesh(), v0, [0.2, 0.1, 0.0], w);
        let q = m.internal_forces_with_velocity(&e0, Some(&vr)).unwrap();
        // a generic velocity of the same size does produce viscous forces of the order mu |w|
        let scale = 1.0e3 * 1.0 * m.volume();
        assert!(
            norm(&q) < 1e-10 * scale,
            "{kind:?}: |Q| = {:.2e} at rest",
            norm(&q)
        );
        assert!(m.viscous_power(&e0, &vr).unwrap().abs() < 1e-10 * scale);
        let generic = random_velocity(m.mesh(), 1.0, 9);
        assert!(m.viscous_power(&e0, &generic).unwrap() > 1e-3 * scale);

        let e = random_state(m.mesh(), 0.05, 8);
        let vr = rigid_velocity_of(&m, &e, v0, w);
        let f0 = m.internal_forces(&e).unwrap();
        let fr = m.internal_forces_with_velocity(&e, Some(&vr)).unwrap();
        let d: Vec<f64> = fr.iter().zip(&f0).map(|(a, b)| a - b).collect();
        let scale = norm(&f0);
        eprintln!(
            "{kind:?}: rigid motion of a deformed state: |Q_visc| / |Q| = {:.2e}, power {:.2e}",
            norm(&d) / scale,
            m.viscous_power(&e, &vr).unwrap()
        );
        assert!(
            norm(&d) < 1e-10 * scale,
            "{kind:?}: viscous force {:.2e}",
            norm(&d)
        );
        assert!(m.viscous_power(&e, &vr).unwrap().abs() < 1e-9 * scale);
    }
}

/// The fluid forwarded without its `newtonian_moduli`: the force kernel takes the per-point
/// `second_pk` calls instead of the batched stress (kernel/fluid.rs).
#[derive(Debug)]
struct PerPoint(NewtonianFluid);

impl Material for PerPoint {
    delegate_law_to_0!();
    fn is_rate_dependent(&self) -> bool {
        self.0.is_rate_dependent()
    }
    fn has_symmetric_tangent(&self) -> bool {
        self.0.has_symmetric_tangent()
    }
    fn stiffness_tangent(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> Tangent9 {
        self.0.stiffness_tangent(f, f_dot)
    }
    fn dissipation_density(&self, f: &Matrix3<f64>, f_dot: &Matrix3<f64>) -> f64 {
        self.0.dissipation_density(f, f_dot)
    }
    fn elastic_constants(&self) -> Option<(f64, f64)> {
        None
    }
}

/// The batched fluid stress and viscous power (vectorized over the points) against the
/// per-point law at a deformed, moving state of every element kind: forces with and without
/// velocities within 1e-13 of |Q|, the power within 1e-13 (round-off apart: the batched form
/// computes `J sigma F^-T` from the cofactor matrix, the per-point one `F S` from F^-1), and an
/// inverted element is refused by both.
#[test]
fn batched_fluid_stress_is_the_per_point_one() {
    let law = NewtonianFluid::new(1000.0, 3.0, 2.0e6, 40.0).unwrap();
    assert!(PerPoint(law).newtonian_moduli().is_none() && law.newtonian_moduli().is_some());
    for &kind in ALL_KINDS {
        let mesh = Mesh::box_mesh([1.0, 0.8, 0.6], [2, 1, 1], kind, [0.0; 3]).unwrap();
        let a = model(mesh.clone(), Arc::new(law));
        let b = model(mesh, Arc::new(PerPoint(law)));
        let e = random_state(a.mesh(), 0.05, 21);
        let v = random_velocity(a.mesh(), 2.0, 22);
        for vel in [None, Some(&v[..])] {
            let (qa, qb) = (
                a.internal_forces_with_velocity(&e, vel).unwrap(),
                b.internal_forces_with_velocity(&e, vel).unwrap(),
            );
            let err = max_diff(&qa, &qb) / norm(&qb);
            assert!(
                err < 1e-13 && norm(&qb) > 0.0,
                "{kind:?} {}: {err:.2e}",
                vel.is_some()
            );
        }
        let (pa, pb) = (
            a.viscous_power(&e, &v).unwrap(),
            b.viscous_power(&e, &v).unwrap(),
        );
        assert!(
            pb > 0.0 && (pa - pb).abs() < 1e-13 * pb,
            "{kind:?}: {pa} {pb}"
        );
        // mirrored in X1 (every x component of the positions and gradients): J < 0
        let mut inv = e.clone();
        for x in inv.iter_mut().step_by(3) {
            *x = -*x;
        }
        assert!(a.internal_forces(&inv).is_err() && b.internal_forces(&inv).is_err());
    }
}

// ---------------------------------------------------------------------------------------------
// The slip-wall box (open top)

const G: f64 = 9.81;

/// The unit cube of fluid on `cells` bricks with slip walls at X3 = 0 and on the four sides.
fn boxed(cells: usize, mat: Arc<dyn Material>) -> (Model, ancf_core::Reduction, Vec<usize>) {
    let (m, red) = slosh::tank(ElementKind::Brick3843, cells, mat);
    let bottom = nodes_on_plane(m.mesh(), 2, 0.0).unwrap();
    (m, red, bottom)
}

/// The integrator's system with the residual norm of every evaluation recorded (Newton
/// evaluates the residual once per iteration, at the current iterate).
struct Recording<'a> {
    inner: ancf_core::dynamics::FlexibleSystem<'a>,
    norms: RefCell<Vec<f64>>,
}

impl SecondOrderSystem for Recording<'_> {
    fn n(&self) -> usize {
        self.inner.n()
    }
    fn structure(&self) -> MatrixStructure {
        self.inner.structure()
    }
    fn mass(&self) -> &CscMatrix {
        self.inner.mass()
    }
    fn residual(
        &self,
        q: &[f64],
        v: &[f64],
        acc: &[f64],
        lambda: &[f64],
        t: f64,
    ) -> ancf_core::Result<Vec<f64>> {
        let r = self.inner.residual(q, v, acc, lambda, t)?;
        self.norms.borrow_mut().push(norm(&r));
        Ok(r)
    }
    fn iteration_matrix(
        &mut self,
        q: &[f64],
        v: &[f64],
        lambda: &[f64],
        t: f64,
        c: IterationCoefficients,
    ) -> ancf_core::Result<&CscMatrix> {
        self.inner.iteration_matrix(q, v, lambda, t, c)
    }
    fn report(&self, q: &[f64], v: &[f64], t: f64, h: f64) -> ancf_core::Result<StateReport> {
        self.inner.report(q, v, t, h)
    }
}

/// One generalized-alpha step of the fluid cube in its box, Newton with a fresh Jacobian
/// every iteration; returns the residual norms of the step's iterations.
fn newton_sequence(mat: Arc<dyn Material>, dt: f64) -> Vec<f64> {
    let (m, red, _) = boxed(2, mat);
    let e0 = m.mesh().reference_state().to_vec();
    let v0 = common::swirl(&m, 1.0);
    assert!(red.violation(&e0, 0.0) < 1e-12);
    let o = ancf_core::dynamics::DynamicOptions {
        dt,
        t_end: dt,
        gravity: Some([0.0, 0.0, -G]),
        reuse_jacobian: false,
        // the consistent (non-symmetric) matrix itself: its symmetric part converges linearly
        symmetric_iteration_matrix: false,
        tolerance: 1e-13,
        max_iterations: 20,
        min_dt: 0.9 * dt,
        ..Default::default()
    };
    let mut sys = Recording {
        inner: ancf_core::dynamics::FlexibleSystem::new(&m, &red, &e0, &o).unwrap(),
        norms: RefCell::new(Vec::new()),
    };
    let general = !m.has_symmetric_tangent();
    assert_eq!(sys.structure() == MatrixStructure::General, general);
    // (the consistent start evaluates the residual once: the step's sequence starts after it)
    generalized_alpha::integrate(
        &mut sys,
        red.project(&e0),
        red.project(&v0),
        &o,
        &mut |_, _, _| Ok(()),
    )
    .unwrap();
    let norms = sys.norms.into_inner();
    norms[1..].to_vec()
}

/// Newton on a dynamic fluid step converges quadratically with the consistent (non-symmetric)
/// tangent: the cube of 2^3 bricks (rho 1000, mu = 50 so that the viscous stiffness is not
/// negligible against the penalty's at this step, k = 1e6) in the open slip-wall box under
/// gravity, with a 1 m/s swirl, dt = 0.01, a fresh Jacobian per iteration. Quadratic:
/// `r_{k+1} / r_0 <= C (r_k / r_0)^2` while the residual is above round-off (1e-12 r_0; the
/// floor is ~1e-13 r_0, eps times the penalty forces); C = 10 allows for the constants of the
/// rate. A linearly convergent iteration (the same step with the structured, pressure-only
/// stiffness, what a symmetric assembly would use) is run too and must fail the same test, so
/// the check can tell the two apart (measured: consistent [8.7e2, 1.8e0, 1.8e-5, 8.6e-11];
/// without the viscous stiffness [8.7e2, 1.8e0, 7.1e-4, 9.3e-8, 1.1e-10], a rate of ~1e-4 per
/// iteration). (At dt = 0.05, mu = 50 the undamped Newton inverts an element in its first
/// correction from the predictor and the step is halved; mu = 1, dt = 0.05 converges
/// quadratically in 5 iterations.)
#[test]
fn newton_converges_quadratically_on_a_fluid_step() {
    let mat = NewtonianFluid::new(1000.0, 50.0, 1.0e6, 0.0).unwrap();
    let quadratic = |r: &[f64]| -> bool {
        let r0 = r[0];
        r.windows(2)
            .take_while(|w| w[1] > 1e-12 * r0)
            .all(|w| w[1] / r0 <= 10.0 * (w[0] / r0).powi(2))
    };
    let seq = newton_sequence(Arc::new(mat), 0.01);
    eprintln!("consistent tangent: residual norms {}", sci(&seq));
    let rel: Vec<f64> = seq.iter().map(|x| x / seq[0]).collect();
    eprintln!("relative: {}", sci(&rel));
    assert!(seq.len() >= 3, "too few iterations to see a rate: {seq:?}");
    assert!(quadratic(&seq), "not quadratic: {}", sci(&rel));
    let seq_mod = newton_sequence(Arc::new(SymmetricClaim(mat)), 0.01);
    let rel_mod: Vec<f64> = seq_mod.iter().map(|x| x / seq_mod[0]).collect();
    eprintln!("without the viscous stiffness terms: {}", sci(&rel_mod));
    assert!(
        !quadratic(&seq_mod),
        "the modified Newton looks quadratic too: {}",
        sci(&rel_mod)
    );
    assert!(seq.len() < seq_mod.len());
    // a longer sequence: the larger step with water-like mu = 1 takes 5 iterations
    let mat = NewtonianFluid::new(1000.0, 1.0, 1.0e6, 0.0).unwrap();
    let seq = newton_sequence(Arc::new(mat), 0.05);
    let rel: Vec<f64> = seq.iter().map(|x| x / seq[0]).collect();
    eprintln!(
        "mu = 1, dt = 0.05: residual norms {}, relative {}",
        sci(&seq),
        sci(&rel)
    );
    assert!(
        seq.len() >= 4 && quadratic(&seq),
        "not quadratic: {}",
        sci(&rel)
    );
}

/// The fluid with its structured tangent only (pressure stiffness, structured damping): what a
/// symmetric assembly would use.
#[derive(Debug)]
struct SymmetricClaim(NewtonianFluid);

impl Material for SymmetricClaim {
    delegate_law_to_0!();
    fn is_rate_dependent(&self) -> bool {
        true
    }
    fn elastic_constants(&self) -> Option<(f64, f64)> {
        None
    }
}

/// The fluid column at rest under gravity in the open slip-wall box (1 m cube, 2^3 bricks,
/// rho = 1000, k = 1e6), brought to rest by a damped dynamic run from the reference state (a
/// static Newton cannot start there: the penalty's tangent is singular on the divergence-free
/// modes, about 1/7 of the free coordinates, and at rest nothing else stiffens them). The
/// bulk viscosity lambda_v = 2e4 damps the first compression mode (omega ~ pi c / (2 h) = 50
/// rad/s, c = sqrt(k / rho)) at zeta = lambda_v omega / (2 k) ~ 0.5; gravity does not excite
/// the sloshing modes (it is orthogonal to the divergence-free fields in the box); 2 s is
/// ~50 decay times of the slowest mode.
///
/// The continuum solution is exact in the element's space: `Div P = rho g e3` with
/// `F = diag(1, 1, J(X3))` gives `P33 = -p`, so `p = rho g (h - X3)` (free top, p(h) = 0) in
/// reference coordinates, `J = 1 - p / k`, and `x3 = X3 - rho g (h X3 - X3^2 / 2) / k`, a
/// quadratic the cubic brick represents (the 4^3 rule integrates the weak form exactly): the
/// surface settles by `rho g h^2 / (2 k)` (4.9 mm), the bottom is compressed by `rho g h / k`
/// (1%). So the discrete rest state is this one up to what is left of the motion: p at every
/// quadrature point within 1e-6 rho g h, the settlement within 1e-5 of it. The bottom's
/// reaction, the residual `Q_int - Q_ext` of the unconstrained equations summed over the bottom
/// nodes' vertical positions, equals the weight `rho g V` (to 1e-6).
#[test]
fn hydrostatic_column_in_the_open_box() {
    use ancf_core::dynamics::DynamicOptions;
    use ancf_core::kernel::deformation_gradient;
    let (rho, k, h) = (1000.0, 1.0e6, 1.0);
    let mat = NewtonianFluid::new(rho, 100.0, k, 2.0e4).unwrap();
    let (m, red, bottom) = boxed(2, Arc::new(mat));
    let o = DynamicOptions {
        dt: 0.01,
        t_end: 2.0,
        rho_inf: 0.5,
        gravity: Some([0.0, 0.0, -G]),
        ..Default::default()
    };
    let e0 = m.mesh().reference_state().to_vec();
    let v0 = vec![0.0; m.n_dofs()];
    let mut last = (Vec::new(), Vec::new());
    let summary = m
        .simulate(&red, &e0, &v0, &o, &mut |_, e, v| {
            last = (e.to_vec(), v.to_vec());
            Ok(())
        })
        .unwrap();
    let (e, v) = (&last.0, &last.1);
    let mesh = m.mesh();
    let eo = mesh.reference_state();
    let dpn = mesh.dofs_per_node();
    let vmax = (0..mesh.n_nodes())
        .map(|n| v[n * dpn + 2].abs())
        .fold(0.0, f64::max);
    let pg = rho * G * h;
    let mut worst_p: f64 = 0.0;
    for el in 0..mesh.n_elements() {
        let geo = m.geometry().of(el);
        let x = mesh.gather::<32>(el, e);
        let xo = mesh.gather::<32>(el, eo);
        for q in 0..geo.nq {
            let f = deformation_gradient::<32>(geo, q, &x);
            let x3: f64 = (0..32).map(|a| geo.n[q * 32 + a] * xo[2][a]).sum();
            worst_p = worst_p.max((mat.pressure(&f) - rho * G * (h - x3)).abs() / pg);
        }
    }
    // settlement of the surface nodes (X3 = h)
    let settle = rho * G * h * h / (2.0 * k);
    let mut worst_s: f64 = 0.0;
    for n in nodes_on_plane(mesh, 2, h).unwrap() {
        let u3 = e[n * dpn + 2] - eo[n * dpn + 2];
        worst_s = worst_s.max((u3 + settle).abs() / settle);
    }
    // the bottom's reaction: the residual of the unconstrained equations (at rest: no inertia)
    let fint = m.internal_forces(e).unwrap();
    let grav = m.gravity_forces([0.0, 0.0, -G]);
    let reaction: f64 = bottom
        .iter()
        .map(|&n| fint[n * dpn + 2] - grav[n * dpn + 2])
        .sum();
    let weight = rho * G * m.volume();
    let err_r = (reaction - weight).abs() / weight;
    eprintln!(
        "hydrostatics after {} steps ({} Newton iterations, {:.2} s): max |v3| {vmax:.2e} m/s; \
         |p - rho g (h - X3)| / (rho g h) <= {worst_p:.2e}; settlement {settle:.4e} m, error \
         {worst_s:.2e}; bottom reaction {reaction:.6e} N vs weight {weight:.6e} N ({err_r:.2e})",
        summary.steps, summary.newton_iterations, summary.wall_time
    );
    assert!(worst_p < 1e-6, "pressure off by {worst_p:.2e} rho g h");
    assert!(worst_s < 1e-5, "settlement off by {worst_s:.2e}");
    assert!(err_r < 1e-6, "bottom reaction off by {err_r:.2e}");
}

/// The fluid's dissipation density `(P(F, F') - P(F, 0)) : F'` is `J (2 mu D:D + lambda_v
/// tr(D)^2)`: on a uniform stretch rate `F = diag(s)`, `F' = diag(s')`, `D = diag(s'/s)`;
/// zero under a rigid rotation rate `F' = W F`; and the override equals the stress form.
#[test]
fn dissipation_density_is_the_viscous_stress_power() {
    let (mu, lv) = (0.7, 0.3);
    let mat = NewtonianFluid::new(1000.0, mu, 1.0e6, lv).unwrap();
    let (s, sd) = ([1.1, 0.9, 1.2], [0.3, -0.2, 0.5]);
    let f = Matrix3::from_diagonal(&Vector3::from(s));
    let fd = Matrix3::from_diagonal(&Vector3::from(sd));
    let d: Vec<f64> = (0..3).map(|i| sd[i] / s[i]).collect();
    let j = s[0] * s[1] * s[2];
    let tr: f64 = d.iter().sum();
    let want = j * (2.0 * mu * d.iter().map(|x| x * x).sum::<f64>() + lv * tr * tr);
    let got = mat.dissipation_density(&f, &fd);
    assert!((got - want).abs() <= 1e-12 * want, "{got} vs {want}");
    // a general F and F': the stress form P_v : F'
    let f = Matrix3::new(1.1, 0.2, 0.0, -0.1, 0.9, 0.3, 0.05, 0.0, 1.2);
    let fd = Matrix3::new(0.3, -0.1, 0.2, 0.4, 0.1, -0.2, 0.0, 0.25, -0.15);
    let stress = (f * (mat.second_pk(&f, &fd) - mat.second_pk(&f, &Matrix3::zeros()))).dot(&fd);
    let got = mat.dissipation_density(&f, &fd);
    assert!(
        (got - stress).abs() <= 1e-10 * stress.abs(),
        "{got} vs {stress}"
    );
    assert!(got > 0.0);
    let w = Matrix3::new(0.0, -0.3, 0.2, 0.3, 0.0, -0.1, -0.2, 0.1, 0.0);
    assert!(mat.dissipation_density(&f, &(w * f)).abs() < 1e-12);
}
