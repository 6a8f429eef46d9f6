//! Model-level battery over every element kind and material: mass, rigid-motion invariance,
//! zero-energy modes, analytic tangent and forces against finite differences, patch test,
//! determinism across thread counts.

// Index loops here mirror the formulas (i, j, a are tensor and function indices).
#![allow(clippy::needless_range_loop)]

mod common;

use ancf_core::{ElementKind, Mesh, Model, StaticOptions, StaticProblem};
use common::*;
use nalgebra::{Matrix3, Vector3};
use std::sync::Arc;

fn meshes(kind: ElementKind) -> Vec<Mesh> {
    vec![
        Mesh::box_mesh([0.7, 0.3, 0.45], [1, 1, 1], kind, [0.0; 3]).unwrap(),
        Mesh::box_mesh([2.0, 0.2, 0.2], [2, 1, 1], kind, [0.1, 0.2, -0.3]).unwrap(),
    ]
}

/// The model of every kind and material of the battery on the kind's mesh `meshes(kind)[i]`
/// (`mesh = Some(i)`) or on each of its meshes (`None`), with the kind and the material's name,
/// in the loops' order (built one at a time).
fn every_model(mesh: Option<usize>) -> impl Iterator<Item = (ElementKind, &'static str, Model)> {
    ALL_KINDS.iter().flat_map(move |&kind| {
        materials().into_iter().flat_map(move |(name, mat)| {
            let mut all = meshes(kind);
            let chosen = match mesh {
                Some(i) => vec![all.remove(i)],
                None => all,
            };
            chosen
                .into_iter()
                .map(move |m| (kind, name, model(m, mat.clone())))
        })
    })
}

/// M symmetric positive definite; the kinetic energy of a rigid translation v is 1/2 rho V |v|^2
/// (exact: the position functions sum to one and the mass integrand is integrated exactly).
#[test]
fn mass_matrix_spd_and_rigid_kinetic_energy() {
    for &kind in ALL_KINDS {
        for mesh in meshes(kind) {
            let m = model(mesh, materials()[0].1.clone());
            let mm = m.mass_matrix();
            let d = mm.to_dense();
            let n = d.len();
            for i in 0..n {
                for j in 0..n {
                    assert!(
                        (d[i][j] - d[j][i]).abs() <= 1e-14 * d[i][i].abs().max(1.0),
                        "M not symmetric at ({i},{j})"
                    );
                }
            }
            let dm = nalgebra::DMatrix::from_fn(n, n, |i, j| d[i][j]);
            assert!(
                dm.cholesky().is_some(),
                "{kind:?}: M is not positive definite"
            );
            let v = [0.3, -1.2, 0.7];
            let dpn = m.mesh().dofs_per_node();
            let mut vel = vec![0.0; n];
            for node in 0..m.mesh().n_nodes() {
                vel[node * dpn..node * dpn + 3].copy_from_slice(&v);
            }
            let mv = mm.mul_vec(&vel);
            let ke: f64 = 0.5 * vel.iter().zip(&mv).map(|(a, b)| a * b).sum::<f64>();
            let rho = m.material().density();
            let expect = 0.5 * rho * m.volume() * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            assert!(
                (ke - expect).abs() < 1e-12 * expect,
                "{kind:?}: KE {ke} vs {expect}"
            );
            let size = m.mesh().nodes().iter().fold([0.0f64; 3], |acc, x| {
                [acc[0].max(x[0]), acc[1].max(x[1]), acc[2].max(x[2])]
            });
            let _ = size;
        }
    }
}

/// Zero internal force and zero energy in the reference configuration and after a large rigid
/// motion: 90 degrees about the oblique axis (1, 2, 3) plus a translation. F = R is exact, so
/// E = 0 to round-off; the tolerance is relative to E * V / L, the force scale of unit strain.
#[test]
fn zero_force_under_rigid_motion() {
    for (kind, name, m) in every_model(None) {
        let scale = 1.0e6 * m.volume();
        let e0 = m.mesh().reference_state().to_vec();
        // no force (relative `f_tol`) and no energy (`w_tol`) in the state `e`
        let unloaded = |e: &[f64], f_tol: f64, w_tol: f64, what: &str| {
            let f = m.internal_forces(e).unwrap();
            assert!(
                norm(&f) < f_tol * scale,
                "{kind:?}/{name}: {what} force {}",
                norm(&f)
            );
            assert!(m.strain_energy(e).unwrap().abs() < w_tol * scale);
        };
        unloaded(&e0, 1e-10, 1e-12, "reference");
        let r = rotation([1.0, 2.0, 3.0], std::f64::consts::FRAC_PI_2);
        let e = affine_state(m.mesh(), &e0, &r, [1.5, -0.3, 2.0]);
        unloaded(&e, 1e-9, 1e-10, "rotated");
    }
}

/// Exactly six zero eigenvalues of K in the reference configuration (three translations, three
/// infinitesimal rotations); the seventh is well separated (> 1e-6 of the largest).
#[test]
fn six_rigid_modes_of_the_tangent() {
    for (kind, name, m) in every_model(None) {
        let k = m.tangent_stiffness(m.mesh().reference_state()).unwrap();
        let ev = eigenvalues(&k);
        let max = ev.last().unwrap().abs();
        for (i, v) in ev.iter().take(6).enumerate() {
            assert!(
                v.abs() < 1e-10 * max,
                "{kind:?}/{name}: eigenvalue {i} = {v} (max {max})"
            );
        }
        assert!(
            ev[6] > 1e-6 * max,
            "{kind:?}/{name}: seventh eigenvalue {} too small",
            ev[6]
        );
    }
}

/// Column `j` of the dense matrix `d` (`label`, e.g. "Brick3843/svk: K") against the central
/// differences `(fp - fm) / 2h` of the columns' function: every entry within `tol`.
fn assert_fd_column(
    label: &str,
    d: &[Vec<f64>],
    j: usize,
    (fp, fm): (&[f64], &[f64]),
    h: f64,
    tol: f64,
) {
    for i in 0..fp.len() {
        let fd = (fp[i] - fm[i]) / (2.0 * h);
        assert!(
            (fd - d[i][j]).abs() < tol,
            "{label}[{i}][{j}] = {} vs FD {fd} (tolerance {tol})",
            d[i][j]
        );
    }
}

/// Analytic tangent = central difference of the internal forces at a random deformed state
/// (step 1e-6 relative; error ~1e-8 relative to |K|).
#[test]
fn tangent_matches_finite_differences() {
    for (kind, name, m) in every_model(Some(1)) {
        let e = random_state(m.mesh(), 0.05, 11);
        let k = m.tangent_stiffness(&e).unwrap();
        let kd = k.to_dense();
        let kmax = kd.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
        let h = 1e-6;
        for j in 0..m.n_dofs() {
            let (ep, em) = common::plus_minus(&e, j, h);
            let fp = m.internal_forces(&ep).unwrap();
            let fm = m.internal_forces(&em).unwrap();
            let label = format!("{kind:?}/{name}: K");
            assert_fd_column(&label, &kd, j, (&fp, &fm), h, 1e-6 * kmax);
        }
    }
}

/// The internal forces are the gradient of the strain energy (central differences).
#[test]
fn forces_are_the_energy_gradient() {
    for (kind, name, m) in every_model(Some(0)) {
        let e = random_state(m.mesh(), 0.05, 12);
        let f = m.internal_forces(&e).unwrap();
        let fmax = f.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let h = 1e-6;
        for j in 0..m.n_dofs() {
            let (ep, em) = common::plus_minus(&e, j, h);
            let fd = (m.strain_energy(&ep).unwrap() - m.strain_energy(&em).unwrap()) / (2.0 * h);
            assert!(
                (fd - f[j]).abs() < 1e-6 * fmax,
                "{kind:?}/{name}: f[{j}] = {} vs dU/de {fd}",
                f[j]
            );
        }
    }
}

/// Bitwise identical forces, tangent and energy with 1 and 2 threads.
#[test]
fn deterministic_across_thread_counts() {
    let mesh =
        Mesh::box_mesh([1.0, 0.4, 0.3], [4, 2, 2], ElementKind::Brick3843, [0.0; 3]).unwrap();
    let m = model(mesh, materials()[1].1.clone());
    let e = random_state(m.mesh(), 0.02, 13);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            (
                m.internal_forces(&e).unwrap(),
                m.tangent_stiffness(&e).unwrap().values,
                m.strain_energy(&e).unwrap(),
            )
        })
    };
    let (f1, k1, w1) = run(1);
    let (f2, k2, w2) = run(2);
    assert!(
        f1.iter().zip(&f2).all(|(a, b)| a.to_bits() == b.to_bits()),
        "forces differ between 1 and 2 threads"
    );
    assert!(
        k1.iter().zip(&k2).all(|(a, b)| a.to_bits() == b.to_bits()),
        "tangent differs between 1 and 2 threads"
    );
    assert_eq!(w1.to_bits(), w2.to_bits());
}

/// A distorted 2x2x2 mesh (its centre node moved and its gradients sheared in the reference
/// state, so J_o varies inside every element). Under a homogeneous deformation `r = A X + c`
/// applied to the reference state, F = A exactly at every point, so the stress is uniform and
/// equals the material law's at A; with the boundary nodes prescribed to that field, Newton from
/// a perturbed interior recovers it (the interior node carries no net force under uniform
/// stress). The latter holds to quadrature accuracy (J_o^-1 is not polynomial): 1e-6.
#[test]
fn patch_test_distorted_mesh() {
    for &kind in ALL_KINDS {
        for (name, mat) in materials() {
            let mesh = Mesh::box_mesh([2.0, 2.0, 2.0], [2, 2, 2], kind, [0.0; 3]).unwrap();
            let dpn = mesh.dofs_per_node();
            let centre = (0..mesh.n_nodes())
                .find(|&n| mesh.nodes()[n] == [1.0, 1.0, 1.0])
                .unwrap();
            let mut eo = mesh.reference_state().to_vec();
            let shift = [0.12, -0.08, 0.1];
            for i in 0..3 {
                eo[centre * dpn + i] += shift[i];
            }
            if dpn == 12 {
                eo[centre * dpn + 4] += 0.1; // r_X1 gains a X2 component
                eo[centre * dpn + 9] -= 0.05; // r_X3 gains a X1 component
            }
            let mesh = Arc::new(mesh.with_reference(eo.clone()).unwrap());
            let m = Model::new(mesh.clone(), mat.clone()).unwrap();
            let a = Matrix3::new(1.05, 0.02, -0.03, 0.01, 0.97, 0.04, 0.0, -0.02, 1.02);
            let e = affine_state(&mesh, &eo, &a, [0.1, 0.2, 0.3]);
            let s_law = mat.second_pk(&a, &Matrix3::zeros());
            for el in 0..mesh.n_elements() {
                for xi in [[0.1, 0.2, 0.3], [0.5, 0.5, 0.5], [0.9, 0.7, 0.2]] {
                    let (_, f) = mesh.evaluate(el, xi, &e).unwrap();
                    assert!(
                        (f - a).norm() < 1e-12,
                        "{kind:?}: F = {f} vs A at element {el}"
                    );
                    let s = mat.second_pk(&f, &Matrix3::zeros());
                    assert!((s - s_law).norm() < 1e-9 * s_law.norm());
                }
            }
            // Boundary prescribed, interior free and perturbed.
            let interior: Vec<usize> = (centre * dpn..(centre + 1) * dpn).collect();
            let fixed: Vec<usize> = (0..mesh.n_dofs())
                .filter(|d| !interior.contains(d))
                .collect();
            let mut start = e.clone();
            start[centre * dpn] += 0.05;
            if dpn == 12 {
                start[centre * dpn + 5] -= 0.03;
            }
            let sol = m
                .solve_static(
                    &StaticProblem {
                        fixed_dofs: fixed,
                        ..Default::default()
                    },
                    &StaticOptions {
                        initial: Some(start),
                        ..Default::default()
                    },
                )
                .unwrap();
            let err = interior
                .iter()
                .map(|&d| (sol.e[d] - e[d]).abs())
                .fold(0.0, f64::max);
            assert!(
                err < 1e-6,
                "{kind:?}/{name}: patch test interior error {err:.3e}"
            );
            let (_, f) = mesh.evaluate(0, [0.4, 0.6, 0.5], &sol.e).unwrap();
            assert!((f - a).norm() < 1e-5, "{kind:?}/{name}: solved F {f}");
            let _ = Vector3::<f64>::zeros();
        }
    }
}

/// Kelvin-Voigt damping: the damping matrix equals the central difference of the internal
/// forces in the velocities (they are linear in them: exact up to round-off), the stiffness at
/// fixed velocities the central difference in the positions (issue 21: it holds the viscous
/// stiffness `F dS_v/dF`, so Newton on a damped solid is Newton), and a rigid
/// velocity field (translation + rotation) produces no viscous force (`E' = sym(F^T W F) = 0`).
#[test]
fn damping_matrix_matches_finite_differences_and_rigid_motion_is_free() {
    use ancf_core::{NeoHookean, SaintVenantKirchhoff};
    let damped: Vec<(&str, Arc<dyn ancf_core::Material>)> = vec![
        (
            "svk",
            Arc::new(
                SaintVenantKirchhoff::new(1e6, 0.3, 1000.0)
                    .unwrap()
                    .with_damping(0.02)
                    .unwrap(),
            ),
        ),
        (
            "neo_hookean",
            Arc::new(
                NeoHookean::new(1e6, 0.3, 1000.0)
                    .unwrap()
                    .with_damping(0.02)
                    .unwrap(),
            ),
        ),
    ];
    for &kind in ALL_KINDS {
        for (name, mat) in &damped {
            let mesh = meshes(kind).remove(1);
            let m = model(mesh, mat.clone());
            assert!(m.is_rate_dependent());
            let e = random_state(m.mesh(), 0.05, 5);
            let v: Vec<f64> = random_state(m.mesh(), 0.3, 6)
                .iter()
                .zip(m.mesh().reference_state())
                .map(|(a, b)| (a - b) * 10.0)
                .collect();
            let mut c = m.pattern();
            m.add_damping(&e, &v, 1.0, &mut c).unwrap();
            let cd = c.to_dense();
            let cmax = cd.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
            assert!(cmax > 0.0);
            let h = 1e-3;
            for j in 0..m.n_dofs() {
                let (vp, vm) = common::plus_minus(&v, j, h);
                let fp = m.internal_forces_with_velocity(&e, Some(&vp)).unwrap();
                let fm = m.internal_forces_with_velocity(&e, Some(&vm)).unwrap();
                let label = format!("{kind:?}/{name}: C");
                assert_fd_column(&label, &cd, j, (&fp, &fm), h, 1e-9 * cmax);
            }
            // the stiffness at fixed velocities, dQ(e, v)/de, with the viscous term F dS_v/dF
            // (not symmetric: the general kernel): central differences in e, truncation
            // ~h^2 |Q'''| ~ 1e-12 x max|K|, against an error of that term's size (alpha |F'|
            // ~ 0.02 x 3 of the elastic stiffness) if it were left out
            let mut k = m.pattern();
            m.add_tangent(&e, Some(&v), 1.0, &mut k).unwrap();
            let kd = k.to_dense();
            let kmax = kd.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
            let err_k = common::fd_error(&kd, &e, 1e-6, |x| {
                m.internal_forces_with_velocity(x, Some(&v)).unwrap()
            });
            let (err_k, asym) = (err_k / kmax, common::asymmetry(&kd) / kmax);
            eprintln!(
                "{kind:?}/{name}: |K(e, v) - FD| / max|K| = {err_k:.2e}, asymmetry {asym:.2e}"
            );
            assert!(
                err_k < 1e-7,
                "{kind:?}/{name}: K(e, v) differs from FD by {err_k:.2e} x max|K|"
            );
            assert!(
                asym > 1e-4,
                "{kind:?}/{name}: K(e, v) symmetric ({asym:.2e})? the viscous stiffness is missing"
            );
            // rigid velocity of the deformed state e: v = w x r + v0 (positions), w x r_X
            let w = Vector3::new(0.3, -1.1, 0.7);
            let dpn = m.mesh().dofs_per_node();
            let mut vr = vec![0.0; m.n_dofs()];
            for n in 0..m.mesh().n_nodes() {
                for s in 0..dpn / 3 {
                    let b = n * dpn + 3 * s;
                    let r = Vector3::new(e[b], e[b + 1], e[b + 2]);
                    let mut u = w.cross(&r);
                    if s == 0 {
                        u += Vector3::new(0.5, 0.2, -0.4);
                    }
                    vr[b..b + 3].copy_from_slice(u.as_slice());
                }
            }
            let f0 = m.internal_forces(&e).unwrap();
            let fr = m.internal_forces_with_velocity(&e, Some(&vr)).unwrap();
            let scale = norm(&f0);
            let d: Vec<f64> = fr.iter().zip(&f0).map(|(a, b)| a - b).collect();
            assert!(
                norm(&d) < 1e-10 * scale,
                "{kind:?}/{name}: viscous force of a rigid motion {}",
                norm(&d)
            );
            assert!(m.viscous_power(&e, &vr).unwrap().abs() < 1e-9 * scale);
        }
    }
}
