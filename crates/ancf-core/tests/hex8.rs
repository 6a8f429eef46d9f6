//! The conventional trilinear 8-node brick (`element = "hex8"`, 24 DOF; issue 10 item 4): the
//! interpolation, the patch test, tangents against finite differences (solid and fluid), rigid
//! motion, the mass, the cantilever against beam theory (with the shear locking of the fully
//! integrated element, measured), the hydrostatic column in the container, probes, VTU output
//! and the refusal of the gradient constraints. The element battery (`element_battery.rs`,
//! `model_battery.rs`, `fluid.rs`) covers hex8 too, through `ElementKind::ALL`.

// Index loops here mirror the formulas (i, j, a are tensor and function indices).
#![allow(clippy::needless_range_loop)]

mod common;

use ancf_core::loads::{nodes_on_plane, traction_forces};
use ancf_core::quadrature::gauss_cube;
use ancf_core::scene::Scene;
use ancf_core::{
    At, Constraints, ElementKind, Material, Mesh, Model, NeoHookean, NewtonianFluid, Quantity,
    SaintVenantKirchhoff, TimeFunction,
};
use common::*;
use nalgebra::{Matrix3, Vector3};
use rand::Rng;
use std::sync::Arc;

const HEX8: ElementKind = ElementKind::Hex8;

/// The error `Scene::check` gives the scene `text` (which must be readable).
fn check_error(text: &str) -> String {
    Scene::from_toml(text)
        .unwrap()
        .check()
        .unwrap_err()
        .to_string()
}

/// The 2 x 2 x 2 box [0, 2]^3 with its interior node (the centre, node 13) moved off the grid:
/// eight distorted, non-parallelepiped elements; the total volume stays 8.
fn distorted_box() -> Mesh {
    let m = Mesh::box_mesh([2.0; 3], [2, 2, 2], HEX8, [0.0; 3]).unwrap();
    let mut nodes = m.nodes().to_vec();
    assert_eq!(nodes[13], [1.0, 1.0, 1.0]);
    nodes[13] = [1.13, 0.91, 1.07];
    let conn: Vec<Vec<usize>> = (0..m.n_elements())
        .map(|e| m.element_nodes(e).to_vec())
        .collect();
    Mesh::new(HEX8, nodes, conn, None).unwrap()
}

fn eval(xi: [f64; 3]) -> (Vec<f64>, Vec<[f64; 3]>) {
    let el = HEX8.element();
    let mut n = vec![0.0; 8];
    let mut d1 = vec![[0.0; 3]; 8];
    el.eval(xi, &mut n, &mut d1, None);
    (n, d1)
}

/// `N_k(xi_j) = delta_kj` at the nodes, `sum N_k = 1` and `sum dN_k = 0` everywhere, and the
/// trilinear span: `sum_k N_k f(xi_k) = f(xi)` for every f in {1, xi, eta, zeta, xi eta,
/// eta zeta, zeta xi, xi eta zeta} (exact to round-off, 1e-15).
#[test]
fn shape_functions_partition_of_unity_and_trilinear_span() {
    let el = HEX8.element();
    assert_eq!((el.n_nodes(), el.slots(), HEX8.dofs_per_node()), (8, 1, 3));
    assert_eq!(ElementKind::from_name("hex8"), Some(HEX8));
    assert_eq!(HEX8.name(), "hex8");
    assert!(HEX8.is_hex() && !HEX8.is_tet());
    for k in 0..8 {
        let (n, _) = eval(el.node_param(k));
        for (j, v) in n.iter().enumerate() {
            assert_eq!(*v, if j == k { 1.0 } else { 0.0 }, "N_{j} at node {k}");
        }
    }
    let monomials: [fn([f64; 3]) -> f64; 8] = [
        |_| 1.0,
        |x| x[0],
        |x| x[1],
        |x| x[2],
        |x| x[0] * x[1],
        |x| x[1] * x[2],
        |x| x[2] * x[0],
        |x| x[0] * x[1] * x[2],
    ];
    let mut r = rng(81);
    for _ in 0..50 {
        let xi = [r.random(), r.random(), r.random()];
        let (n, d1) = eval(xi);
        assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        for j in 0..3 {
            assert!(d1.iter().map(|d| d[j]).sum::<f64>().abs() < 1e-15);
        }
        for f in monomials {
            let interp: f64 = (0..8).map(|k| n[k] * f(el.node_param(k))).sum();
            assert!((interp - f(xi)).abs() < 1e-15, "{interp} vs {}", f(xi));
        }
        // and not a quadratic: xi^2 is not reproduced (the interpolant is xi)
        let q: f64 = (0..8).map(|k| n[k] * el.node_param(k)[0].powi(2)).sum();
        assert!((q - xi[0] * xi[0]).abs() > 1e-6 || xi[0] < 1e-3 || xi[0] > 0.999);
    }
}

/// Patch test on the distorted box: the homogeneous deformation `r = A X + c` (A = I + 0.1 *
/// random) gives `F = A` at every point (1e-13), the interior node carries no out-of-balance
/// force, and every nodal force equals the consistent traction `P n` of the exact constant stress
/// `P = F S(F)` on the box faces (div P = 0: `int P grad N_a dV = int N_a P n dA`; the face rule
/// of 5 x 5 points is exact for the bilinear face functions). Tolerance 1e-10 of the largest
/// nodal force (round-off of sums of ~1e5-size terms).
#[test]
fn patch_test_homogeneous_deformation_exact_stress() {
    let mesh = Arc::new(distorted_box());
    let mut r = rng(82);
    let a = Matrix3::identity() + Matrix3::from_fn(|_, _| 0.1 * (r.random::<f64>() - 0.5));
    let e = affine_state(&mesh, mesh.reference_state(), &a, [0.3, -0.2, 0.1]);
    let mats: Vec<(&str, Arc<dyn Material>)> = vec![
        (
            "svk",
            Arc::new(SaintVenantKirchhoff::new(1e6, 0.3, 1000.0).unwrap()),
        ),
        (
            "neo_hookean",
            Arc::new(NeoHookean::new(1e6, 0.3, 1000.0).unwrap()),
        ),
        (
            "fluid",
            Arc::new(NewtonianFluid::new(1000.0, 1e-3, 1e6, 0.0).unwrap()),
        ),
    ];
    for (name, mat) in mats {
        let m = Model::new(mesh.clone(), mat.clone()).unwrap();
        for el in 0..mesh.n_elements() {
            let xi = [r.random(), r.random(), r.random()];
            let (_, f) = mesh.evaluate(el, xi, &e).unwrap();
            assert!((f - a).norm() < 1e-13, "{name}: F = {f} vs {a}");
        }
        let p = a * mat.second_pk(&a, &Matrix3::zeros());
        let q = m.internal_forces(&e).unwrap();
        let mut ext = vec![0.0; mesh.n_dofs()];
        for axis in 0..3 {
            for (value, sign) in [(0.0, -1.0), (2.0, 1.0)] {
                let nrm = Vector3::ith(axis, sign);
                let t = p * nrm;
                let f = traction_forces(&mesh, axis, value, &|_| [t[0], t[1], t[2]]).unwrap();
                for (x, y) in ext.iter_mut().zip(f) {
                    *x += y;
                }
            }
        }
        let scale = q.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        let interior: f64 = (0..3).map(|i| q[3 * 13 + i].abs()).fold(0.0, f64::max);
        let worst = q
            .iter()
            .zip(&ext)
            .fold(0.0f64, |s, (a, b)| s.max((a - b).abs()));
        println!("{name}: max nodal force {scale:.3e}, interior {interior:.2e}, |Q - Q_traction| {worst:.2e}");
        assert!(scale > 1e3, "{name}: the deformation must load the patch");
        assert!(
            interior < 1e-10 * scale,
            "{name}: interior force {interior:e}"
        );
        assert!(
            worst < 1e-10 * scale,
            "{name}: nodal forces off the traction by {worst:e}"
        );
    }
}

/// Dense tangent `dQ/de` (at fixed velocity) and damping `dQ/de'` against central differences of
/// the internal forces, on the distorted box at a random state: SVK and Neo-Hookean (tangent),
/// the Newtonian fluid (its full non-symmetric tangent, and the damping). Steps 1e-6 (positions)
/// and 1e-3 (velocities, Q is linear in e'): truncation ~1e-10 relative, tolerance 1e-6 of |K|.
#[test]
fn tangent_and_damping_match_finite_differences() {
    let mesh = distorted_box();
    let fluid: Arc<dyn Material> = Arc::new(NewtonianFluid::new(1000.0, 5.0, 1e6, 2.0).unwrap());
    let mut mats = materials();
    mats.push(("fluid", fluid));
    for (name, mat) in mats {
        let m = model(mesh.clone(), mat);
        let e = random_state(m.mesh(), 0.05, 83);
        let v = common::random_velocity(m.mesh(), 0.3, 84);
        let vel = m.is_rate_dependent().then_some(&v[..]);
        let mut k = m.pattern();
        m.add_tangent(&e, vel, 1.0, &mut k).unwrap();
        let kd = k.to_dense();
        let kmax = kd.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
        let worst = common::fd_error(&kd, &e, 1e-6, |x| {
            m.internal_forces_with_velocity(x, vel).unwrap()
        });
        println!("{name}: |K - K_fd| = {worst:.2e} (|K| {kmax:.2e})");
        assert!(worst < 1e-6 * kmax, "{name}: tangent off by {worst:e}");
        if !m.is_rate_dependent() {
            continue;
        }
        let mut c = m.pattern();
        m.add_damping(&e, &v, 1.0, &mut c).unwrap();
        let cd = c.to_dense();
        let cmax = cd.iter().flatten().fold(0.0f64, |s, x| s.max(x.abs()));
        let worst = common::fd_error(&cd, &v, 1e-3, |x| {
            m.internal_forces_with_velocity(&e, Some(x)).unwrap()
        });
        println!("{name}: |C - C_fd| = {worst:.2e} (|C| {cmax:.2e})");
        assert!(
            cmax > 0.0 && worst < 1e-9 * cmax,
            "{name}: damping off by {worst:e}"
        );
    }
}

/// Rigid motion: the rotated and translated reference is stress-free (forces 1e-9 of the unit
/// strain force scale E V / L), a rotated deformed state gives the rotated forces
/// `Q(R e + c) = R Q(e)` (objectivity), and the fluid's viscous force vanishes for the rigid
/// velocity `v = w x r + v0` of a deformed state.
#[test]
fn rigid_motion_invariance() {
    let mesh = distorted_box();
    let rot = rotation([0.3, -0.5, 0.8], 1.1);
    let fluid: Arc<dyn Material> = Arc::new(NewtonianFluid::new(1000.0, 5.0, 1e6, 2.0).unwrap());
    let mut mats = materials();
    mats.push(("fluid", fluid));
    for (name, mat) in mats {
        let m = model(mesh.clone(), mat);
        let scale = 1e6 * 8.0 / 2.0;
        let e0 = affine_state(m.mesh(), m.mesh().reference_state(), &rot, [1.0, -2.0, 0.5]);
        let f0 = m.internal_forces(&e0).unwrap();
        assert!(
            norm(&f0) < 1e-9 * scale,
            "{name}: rigid force {}",
            norm(&f0)
        );
        let e = random_state(m.mesh(), 0.05, 85);
        let f = m.internal_forces(&e).unwrap();
        let er = affine_state(m.mesh(), &e, &rot, [0.4, 0.1, -0.7]);
        let fr = m.internal_forces(&er).unwrap();
        let mut worst: f64 = 0.0;
        for n in 0..m.mesh().n_nodes() {
            let rf = rot * Vector3::new(f[3 * n], f[3 * n + 1], f[3 * n + 2]);
            for i in 0..3 {
                worst = worst.max((fr[3 * n + i] - rf[i]).abs());
            }
        }
        assert!(
            worst < 1e-9 * norm(&f),
            "{name}: objectivity off by {worst:e}"
        );
        if m.is_rate_dependent() {
            let w = Vector3::new(0.3, -1.1, 0.7);
            let vr: Vec<f64> = (0..m.mesh().n_nodes())
                .flat_map(|n| {
                    let r = Vector3::new(e[3 * n], e[3 * n + 1], e[3 * n + 2]);
                    let u = w.cross(&r) + Vector3::new(0.5, 0.2, -0.4);
                    [u[0], u[1], u[2]]
                })
                .collect();
            let fv = m.internal_forces_with_velocity(&e, Some(&vr)).unwrap();
            let viscous: f64 = norm(&fv.iter().zip(&f).map(|(a, b)| a - b).collect::<Vec<_>>());
            println!(
                "{name}: viscous force of a rigid velocity {viscous:.2e} (|Q| {:.2e})",
                norm(&f)
            );
            assert!(
                viscous < 1e-9 * norm(&f),
                "{name}: viscous force {viscous:e}"
            );
        }
    }
}

/// Mass: `sum_ab M_ab = rho V` per direction (the functions sum to one and the 2^3 rule
/// integrates the degree-2-per-direction integrand exactly), V = 8 for the distorted box
/// (the interior node's move changes no outer face); M symmetric positive definite.
#[test]
fn mass_matrix_total_is_rho_v() {
    let rho = 1234.0;
    let m = model(
        distorted_box(),
        Arc::new(SaintVenantKirchhoff::new(1e6, 0.3, rho).unwrap()),
    );
    assert!((m.volume() - 8.0).abs() < 1e-13, "V = {}", m.volume());
    let d = m.mass_matrix().to_dense();
    for i in 0..3 {
        let total: f64 = (0..m.n_dofs())
            .filter(|a| a % 3 == i)
            .flat_map(|a| (0..m.n_dofs()).filter(|b| b % 3 == i).map(move |b| (a, b)))
            .map(|(a, b)| d[a][b])
            .sum();
        assert!(
            (total - rho * 8.0).abs() < 1e-11 * rho * 8.0,
            "direction {i}: {total}"
        );
    }
    let ev = eigenvalues(m.mass_matrix());
    assert!(ev[0] > 0.0, "smallest eigenvalue {}", ev[0]);
}

/// Zero-energy modes: the fully integrated (2^3) element has exactly the six rigid modes (no
/// hourglass mode); the 1-point rule leaves 12 more per element (the classic hourglass modes,
/// 18 zero eigenvalues on one element): why the default is the full rule, and why a reduced
/// rule would need hourglass control.
#[test]
fn full_rule_has_no_hourglass_modes_one_point_rule_has_twelve() {
    let mesh = Arc::new(Mesh::box_mesh([1.0, 0.7, 0.5], [1, 1, 1], HEX8, [0.0; 3]).unwrap());
    let mat = Arc::new(SaintVenantKirchhoff::new(1e6, 0.3, 1000.0).unwrap());
    for (n, zeros) in [(2, 6), (1, 18)] {
        let m = Model::with_rule(mesh.clone(), mat.clone(), gauss_cube([n; 3]).unwrap()).unwrap();
        let ev = eigenvalues(&m.tangent_stiffness(mesh.reference_state()).unwrap());
        let max = ev[ev.len() - 1];
        let count = ev.iter().filter(|v| v.abs() < 1e-9 * max).count();
        println!(
            "{n}^3 rule: {count} zero eigenvalues, next {:.3e} (max {max:.3e})",
            ev[count]
        );
        assert_eq!(count, zeros, "{n}^3 rule: eigenvalues {ev:?}");
    }
}

const E: f64 = 1.0e7;
const L: f64 = 1.0;
const B: f64 = 0.1;
const H: f64 = 0.1;

/// Timoshenko tip deflection of the L/h = 10 cantilever, nu = 0 (kappa = 5/6).
fn timoshenko(p: f64) -> f64 {
    let i = B * H.powi(3) / 12.0;
    p * L.powi(3) / (3.0 * E * i) + p * L / (5.0 / 6.0 * E / 2.0 * B * H)
}

/// Tip deflection of the hex8 cantilever on `cells`, every root position clamped, a uniform
/// end traction of total `p` (N) in -X3; returns (DOF, deflection of the tip centre).
fn hex8_cantilever(cells: [usize; 3], p: f64) -> (usize, f64) {
    let mesh = Arc::new(Mesh::box_mesh([L, B, H], cells, HEX8, [0.0; 3]).unwrap());
    let m = Model::new(
        mesh.clone(),
        Arc::new(SaintVenantKirchhoff::new(E, 0.0, 1000.0).unwrap()),
    )
    .unwrap();
    let fixed = m
        .node_dofs(&nodes_on_plane(&mesh, 0, 0.0).unwrap())
        .unwrap();
    let t = p / (B * H);
    let forces = traction_forces(&mesh, 0, L, &|_| [0.0, 0.0, t]).unwrap();
    let sol = common::solve_fixed(&m, fixed, forces);
    let (el, xi) = mesh.locate([L, B / 2.0, H / 2.0]).unwrap();
    let (r, _) = mesh.evaluate(el, xi, &sol.e).unwrap();
    (m.n_dofs(), r[2] - H / 2.0)
}

/// The cantilever (L/h = 10, nu = 0, tip load -1 N: deflection 4e-5 L, linear regime) on hex8
/// meshes of aspect ratio 2.5 (4k x k x k cells, k = 1, 2, 4, 8). The fully integrated trilinear
/// brick shear-locks in bending: its element cannot bend without parasitic shear strain, so the
/// coarse meshes are far too stiff (measured: one element through the thickness gives 24% of the
/// deflection, 8 elements 95%). The excess stiffness `d_exact / d_h - 1` falls exactly as h^2
/// (measured 3.13, 0.783, 0.196, 0.049: a factor 4.00 per halving), i.e. `d_h = d / (1 + c h^2)`
/// (the parasitic shear energy of a bending element is O(h_el^2) relative): the fitted order of
/// that stiffness error over the four meshes is in [1.9, 2.1]; the deflection error falls
/// monotonically and is below 5% on the finest mesh (8019 DOF). The ANCF brick is within 3%
/// with 16 x 1 x 1 elements (816 DOF, `beam_theory.rs`).
#[test]
fn cantilever_converges_to_timoshenko_with_shear_locking() {
    let p = -1.0;
    let exact = timoshenko(p);
    let mut hs = Vec::new();
    let mut errs = Vec::new();
    for k in [1, 2, 4, 8] {
        let (dofs, d) = hex8_cantilever([4 * k, k, k], p);
        let err = ((d - exact) / exact).abs();
        println!(
            "hex8 {:2} x {} x {}: {dofs:5} DOF, tip {d:.6e} (Timoshenko {exact:.6e}), ratio {:.4}, rel. error {err:.3e}",
            4 * k,
            k,
            k,
            d / exact
        );
        hs.push(H / k as f64);
        errs.push(err);
    }
    for w in errs.windows(2) {
        assert!(w[1] < w[0], "error must fall under refinement: {errs:?}");
    }
    // shear locking on the coarsest mesh: far too stiff
    assert!(
        errs[0] > 0.5,
        "one element through the thickness: error {}",
        errs[0]
    );
    let stiff: Vec<f64> = errs.iter().map(|e| e / (1.0 - e)).collect();
    let order = fitted_order(&hs, &stiff);
    println!("hex8 cantilever: excess stiffness {stiff:.4?}, fitted order {order:.3}");
    assert!(
        (1.9..2.1).contains(&order),
        "fitted order {order:.2} (stiffness errors {stiff:?})"
    );
    assert!(errs[3] < 0.05, "finest error {:.3e}", errs[3]);
}

/// `mesh.quadrature = 1` on hex8 is refused by field (it would leave the mass singular and fail
/// later as a singular-matrix error); 2 and more are accepted.
#[test]
fn one_point_rule_is_refused_by_field() {
    let text = |q: usize| {
        format!(
            "[mesh]\nelement = \"hex8\"\nsize = [1.0, 1.0, 1.0]\ncells = [1, 1, 1]\nquadrature = {q}\n\
             [material]\nmodel = \"saint_venant_kirchhoff\"\nyoung_modulus = 1e6\n\
             poisson_ratio = 0.3\ndensity = 1000.0\n[static]\n"
        )
    };
    let err = check_error(&text(1));
    assert!(
        err.contains("mesh.quadrature") && err.contains("hex8"),
        "{err}"
    );
    assert!(Scene::from_toml(&text(3)).unwrap().check().is_ok());
    assert!(ancf_core::quadrature::rule_for(HEX8, 2).is_ok());
}

/// Gradient-coordinate constraints are refused by name on a positions-only mesh; a slip plane
/// on hex8 nodes holds the normal position only (one row per node).
#[test]
fn gradient_constraints_are_refused_slip_planes_hold_the_normal_position() {
    let mesh = Arc::new(Mesh::box_mesh([2.0, 1.0, 1.0], [2, 1, 1], HEX8, [0.0; 3]).unwrap());
    let mut c = Constraints::new(mesh.clone());
    let err = c
        .equate(
            Quantity::Gradient(Vector3::x()),
            0,
            At::Point([1.0, 0.5, 0.5]),
            1,
            At::Point([1.0, 0.5, 0.5]),
            &[0, 1, 2],
        )
        .unwrap_err()
        .to_string();
    assert!(err.contains("hex8") && err.contains("gradient"), "{err}");
    let err = c
        .curvature_continuity(0, 1, At::Node(1), &[(1, 2)], &[0, 1, 2])
        .unwrap_err()
        .to_string();
    assert!(err.contains("hex8"), "{err}");
    let err = c
        .curvature_continuity_on_interfaces()
        .unwrap_err()
        .to_string();
    assert!(err.contains("hex8") && err.contains("curvature"), "{err}");
    // position continuity is fine (and identically satisfied at a shared node: no row)
    let n = c
        .equate(
            Quantity::Position,
            0,
            At::Node(1),
            1,
            At::Node(1),
            &[0, 1, 2],
        )
        .unwrap();
    assert_eq!(n, 0);
    let bottom = nodes_on_plane(&mesh, 2, 0.0).unwrap();
    c.slip_plane(&bottom, [0.0, 0.0, 1.0], TimeFunction::Constant(0.0))
        .unwrap();
    assert_eq!(c.len(), bottom.len());
    assert!(c.rows().iter().all(|r| r.entries.len() == 1));
    // and the scene path names the field
    let text = include_str!("data/hex8_curvature_refused.toml");
    let err = check_error(text);
    assert!(
        err.contains("constraints.curvature_on_interfaces") && err.contains("hex8"),
        "{err}"
    );
}

/// The hydrostatic water column (1 m cube, 4^3 hex8 cells, open tank) at rest under gravity,
/// settled in 2 s with the start-up damped by the viscosities of `tests/container.rs`. The exact
/// state is one-dimensional, `u3` quadratic in X3 (`J = 1 - rho g (h - X3) / k`); linear
/// elements are nodally exact on it (1D, consistent loads), so an element's J (the secant slope
/// of a quadratic) is the exact J at its mid-height. Tolerances 0.1%: what settling is left.
/// - bottom wall force = weight `rho g V = 9810 N` (exact at rest on any mesh: the internal
///   forces of a translation-invariant element sum to zero, so the wall rows carry the weight);
/// - side walls: `rho g h^2 b / 2 - (rho g)^2 h^3 b / (3 k) = 4872.9 N` (measured +0.01%);
/// - strain probe at mid-height of the second element row X3 = 0.375: `E33 = (J^2 - 1) / 2`
///   = -6.112e-3;
/// - the gradient jump across the row interface X3 = 0.5 is the jump of J between the rows,
///   `dF33 = -rho g (row height) / k = -2.4525e-3`: a C0 element has one (the ANCF brick has it
///   only without curvature conditions);
/// - the top centre sinks by the compression `rho g h^2 / (2 k) = 4.905 mm`.
#[test]
fn hydrostatic_hex8_column_bottom_force_is_the_weight() {
    // the column of tests/container.rs (tests/data/hydrostatic_column.toml) on hex8 cells, probed
    let text = [
        include_str!("data/hex8_column_probes.toml"),
        include_str!("data/hydrostatic_column.toml"),
    ]
    .concat();
    let (cols, rows, _) = common::run_scene(&Scene::from_toml(&text).unwrap());
    let rows: Vec<Vec<f64>> = rows.into_iter().map(|(_, v)| v).collect();
    let col = |n: &str| common::col(&cols, n);
    let last = rows.last().unwrap();
    assert!(rows.iter().flatten().all(|v| v.is_finite()));
    let (rg, k) = (1000.0 * 9.81, 1.0e6);
    let fz = last[col("wall_bottom_fz")];
    println!("hex8 column: bottom fz = {fz:.3} N (weight {rg} N)");
    assert!((fz + rg).abs() < 1e-3 * rg, "bottom fz = {fz}");
    let side = rg / 2.0 - rg * rg / (3.0 * k);
    let (fxm, fxp) = (last[col("wall_x-_fx")], last[col("wall_x+_fx")]);
    println!("side walls: x- {fxm:.3} N, x+ {fxp:.3} N (expected -/+ {side:.3} N)");
    assert!((fxp - side).abs() < 1e-3 * side && (fxm + side).abs() < 1e-3 * side);
    let j = 1.0 - rg * 0.625 / k;
    let e33 = 0.5 * (j * j - 1.0);
    let got = last[col("s_E33")];
    println!("E33 at X3 = 0.375: {got:.5e} (column {e33:.5e})");
    assert!((got - e33).abs() < 1e-3 * e33.abs(), "E33 = {got}");
    let jump = last[col("j_dF33")];
    let expect = -rg * 0.25 / k;
    println!("dF33 across X3 = 0.5: {jump:.5e} (expected {expect:.5e})");
    assert!((jump - expect).abs() < 1e-3 * expect.abs(), "dF33 = {jump}");
    let sink = last[col("top_z")] - 1.0;
    let expect = -rg / (2.0 * k);
    println!("top sinks {sink:.5e} m (expected {expect:.5e})");
    assert!((sink - expect).abs() < 1e-3 * expect.abs(), "sink {sink}");
    assert!(
        last[col("topv_vz")].abs() < 1e-4,
        "still moving: {}",
        last[col("topv_vz")]
    );
}

/// VTU output of a hex8 mesh: with 1 subdivision one hexahedron (VTK type 12) per element and
/// one point per node, written at the deformed positions (read back exactly); a subdivided frame
/// samples the trilinear field on the refined lattice.
#[test]
fn vtu_round_trip() {
    let mesh = Mesh::box_mesh([3.0, 2.0, 1.0], [3, 2, 1], HEX8, [0.0; 3]).unwrap();
    let mut e = mesh.reference_state().to_vec();
    for (n, x) in mesh.nodes().iter().enumerate() {
        e[3 * n] += 0.1 * x[2];
        e[3 * n + 2] += 0.5;
    }
    let path = std::env::temp_dir().join(format!("ancf_hex8_{}.vtu", std::process::id()));
    ancf_core::vtk::write_vtu(&path, &mesh, &e, 1).unwrap();
    let text = std::fs::read(&path).unwrap();
    let head = String::from_utf8_lossy(&text[..text.len().min(4000)]).to_string();
    assert!(
        head.contains("NumberOfPoints=\"24\"") && head.contains("NumberOfCells=\"6\""),
        "{head}"
    );
    let p = ancf_core::vtk::read_points(&path).unwrap();
    assert_eq!(p.len(), mesh.n_nodes());
    for x in &p {
        // each written point is the deformed position of a node
        let found =
            (0..mesh.n_nodes()).any(|n| (0..3).all(|i| (x[i] - e[3 * n + i]).abs() < 1e-12));
        assert!(found, "point {x:?} is no node's position");
    }
    ancf_core::vtk::write_vtu(&path, &mesh, &e, 2).unwrap();
    assert_eq!(ancf_core::vtk::read_points(&path).unwrap().len(), 7 * 5 * 3);
    std::fs::remove_file(&path).unwrap();
}
