//! Refinement ladders of every element kind against beam theory, and the curved cantilever.
//!
//! Cantilever (L = 1, b = h = 0.1, E = 1e7, nu = 0, SVK, tip shear P = 1 N as a uniform end
//! traction): Timoshenko `P L^3/(3EI) + P L/(kappa G A)`, kappa = 5/6. Root support: positions
//! and the transverse gradients r_X2, r_X3 fixed (r_X1 free, so the root's axial strain is not
//! pinned; see beam_theory.rs); Tet4 has positions only. Run with `--nocapture` for the table.

mod common;

use ancf_core::loads::{nodes_on_plane, traction_forces};
use ancf_core::{ElementKind, Mesh, Model, SaintVenantKirchhoff, StaticOptions, StaticProblem};
use nalgebra::Matrix3;
use std::sync::Arc;

const E: f64 = 1.0e7;

fn support(mesh: &Mesh, axis: usize, value: f64) -> Vec<usize> {
    let dpn = mesh.dofs_per_node();
    let mut fixed = Vec::new();
    for n in nodes_on_plane(mesh, axis, value).unwrap() {
        for c in 0..dpn {
            if dpn == 3 || !(3..6).contains(&c) {
                fixed.push(dpn * n + c);
            }
        }
    }
    fixed
}

/// Tip deflection and DOF of a cantilever of the given kind and cells.
fn cantilever(kind: ElementKind, cells: [usize; 3]) -> (f64, usize) {
    let (l, b, h) = (1.0, 0.1, 0.1);
    let mesh = Arc::new(Mesh::box_mesh([l, b, h], cells, kind, [0.0; 3]).unwrap());
    let m = Model::new(
        mesh.clone(),
        Arc::new(SaintVenantKirchhoff::new(E, 0.0, 1000.0).unwrap()),
    )
    .unwrap();
    let forces = traction_forces(&mesh, 0, l, &|_| [0.0, 0.0, -1.0 / (b * h)]).unwrap();
    let p = StaticProblem {
        fixed_dofs: support(&mesh, 0, 0.0),
        forces: Some(forces),
        ..Default::default()
    };
    let sol = m.solve_static(&p, &StaticOptions::default()).unwrap();
    let (el, xi) = mesh.locate([l, b / 2.0, h / 2.0]).unwrap();
    let (r, _) = mesh.evaluate(el, xi, &sol.e).unwrap();
    (r[2] - h / 2.0, m.n_dofs())
}

/// The ladders: error falls under refinement for every kind. At equal DOF (Tet4's error
/// interpolated log-log between its meshes) the brick and the quadratic-precision tetrahedron beat
/// Tet4 at least fivefold; the paper's tetrahedron (linear precision only) locks in bending and
/// beats Tet4 only on its finest mesh (a finding, recorded in the closing note).
#[test]
fn cantilever_ladders_all_kinds() {
    let (b, h, l) = (0.1f64, 0.1f64, 1.0f64);
    let i = b * h.powi(3) / 12.0;
    let exact = -(l.powi(3) / (3.0 * E * i) + l / ((5.0 / 6.0) * (E / 2.0) * b * h));
    let ladders: Vec<(ElementKind, Vec<[usize; 3]>)> = vec![
        (
            ElementKind::Brick3843,
            vec![[1, 1, 1], [2, 1, 1], [4, 1, 1], [8, 1, 1]],
        ),
        (
            ElementKind::TetAncf,
            vec![[2, 1, 1], [4, 1, 1], [8, 2, 2], [16, 2, 2]],
        ),
        (
            ElementKind::TetAncfQp,
            vec![[2, 1, 1], [4, 1, 1], [8, 2, 2], [16, 2, 2]],
        ),
        (
            ElementKind::Tet4,
            vec![[4, 1, 1], [8, 2, 2], [16, 4, 4], [32, 8, 8]],
        ),
    ];
    let mut results = Vec::new();
    eprintln!("kind          cells        DOF    tip deflection   rel. error");
    for (kind, cells) in &ladders {
        let mut errs = Vec::new();
        for &c in cells {
            let (w, dofs) = cantilever(*kind, c);
            let err = ((w - exact) / exact).abs();
            eprintln!("{:12} {:?} {dofs:6}   {w:.6e}   {err:.3e}", kind.name(), c);
            errs.push((dofs, err));
        }
        for w in errs.windows(2) {
            assert!(
                w[1].1 < w[0].1,
                "{kind:?}: error must fall under refinement: {errs:?}"
            );
        }
        assert_fitted_order(*kind, cells, &errs);
        results.push((*kind, errs));
    }
    // Equal-DOF comparison against Tet4, interpolating its error log-log between its meshes.
    let tet4 = results[3].1.clone();
    let tet4_at = |dofs: usize| -> Option<f64> {
        let w = tet4.windows(2).find(|w| w[0].0 <= dofs && dofs <= w[1].0)?;
        let t = ((dofs as f64).ln() - (w[0].0 as f64).ln())
            / ((w[1].0 as f64).ln() - (w[0].0 as f64).ln());
        Some((w[0].1.ln() + t * (w[1].1.ln() - w[0].1.ln())).exp())
    };
    for (kind, errs) in &results[..3] {
        for &(dofs, err) in errs {
            let Some(e4) = tet4_at(dofs) else { continue };
            eprintln!(
                "{:12} {dofs:6} DOF: error {err:.3e}, Tet4 at equal DOF {e4:.3e}",
                kind.name()
            );
            match kind {
                // The paper's tetrahedron reproduces only affine fields (element_battery), so it
                // locks in bending like Tet4: it loses at coarse meshes and wins only once fine.
                ElementKind::TetAncf => {
                    if dofs > 1500 {
                        assert!(
                            err < e4,
                            "TetAncf at {dofs} DOF ({err:.3e}) should beat Tet4 ({e4:.3e})"
                        );
                    }
                }
                _ => assert!(
                    err < 0.2 * e4,
                    "{kind:?} at {dofs} DOF ({err:.3e}) should beat Tet4 ({e4:.3e}) fivefold"
                ),
            }
        }
    }
}

/// The observed order of a ladder (least-squares slope of log error against log h, h = L / n1,
/// the element length along the bar, which resolves the bending), where theory gives one:
/// - TetAncfQp reproduces complete quadratics, so a point displacement converges at order
///   p + 1 = 3 (its ladder refines the section once, but bending is linear across it and
///   represented exactly); measured 2.9, 3.4, 2.4 per step (the last nearing the ~4e-5 floor
///   of 3D elasticity against beam theory), fitted 2.98. Band [2.5, 3.5].
/// - Tet4 locks in bending: its deflection is `w_h = w / (1 + x)` with the parasitic shear
///   stiffness ratio `x ~ c (h/t)^2`, so `x = err / (1 - err)` falls at order 2 exactly even
///   where the error itself does not yet (measured x ratios 3.97 and 4.01 per uniform halving).
///   Fitted over the three uniform refinements, band [1.85, 2.15].
/// - Brick3843 and TetAncf: none. The brick's error (3e-4 on one element) levels off at the
///   floor of ~4e-5 (3D elasticity near the clamp against beam theory), and TetAncf's ladder
///   mixes section and length refinement in its locking regime (ratios 1.1, 1.3, 2.8).
fn assert_fitted_order(kind: ElementKind, cells: &[[usize; 3]], errs: &[(usize, f64)]) {
    let h: Vec<f64> = cells.iter().map(|c| 1.0 / c[0] as f64).collect();
    let e: Vec<f64> = errs.iter().map(|&(_, e)| e).collect();
    let (order, band) = match kind {
        ElementKind::TetAncfQp => (common::fitted_order(&h, &e), 2.5..3.5),
        ElementKind::Tet4 => {
            let x: Vec<f64> = e[1..].iter().map(|e| e / (1.0 - e)).collect();
            (common::fitted_order(&h[1..], &x), 1.85..2.15)
        }
        _ => return,
    };
    eprintln!("{:12} fitted order {order:.3}", kind.name());
    assert!(
        band.contains(&order),
        "{kind:?}: fitted order {order:.3} outside {band:?} (errors {errs:?})"
    );
}

/// Quarter-circle cantilever (centreline radius R = 1, square section h = 0.05, R/h = 20, nu = 0),
/// clamped at theta = 0, radial tip load P: Castigliano with bending, axial and shear energy,
/// `delta = P R^3 pi/(4EI) + P R pi/(4EA) + P R pi/(4 kappa G A)` (thin-curved-beam theory; the
/// neglected curvature terms are O((h/R)^2) = 2.5e-3). The bar is a straight box in structure
/// coordinates s = (arc length, inward radial offset, z) with the curved reference x(s); the reference
/// state has zero internal force and energy. Tolerance 1% at 16 bricks, error falling.
#[test]
fn curved_cantilever_against_castigliano() {
    let (r0, h) = (1.0f64, 0.05f64);
    let len = std::f64::consts::FRAC_PI_2 * r0;
    let p = 0.01;
    let a = h * h;
    let i = h.powi(4) / 12.0;
    let exact = p * r0.powi(3) * std::f64::consts::PI / (4.0 * E * i)
        + p * r0 * std::f64::consts::PI / (4.0 * E * a)
        + p * r0 * std::f64::consts::PI / (4.0 * (5.0 / 6.0) * (E / 2.0) * a);
    let map = |_: usize, s: [f64; 3]| {
        let th = s[0] / r0;
        // s2 points radially inwards so that (tangent, s2, z) is right-handed
        let rr = r0 - s[1];
        let x = [rr * th.cos(), rr * th.sin(), s[2]];
        #[rustfmt::skip]
        let j = Matrix3::new(
            -rr / r0 * th.sin(), -th.cos(), 0.0,
            rr / r0 * th.cos(), -th.sin(), 0.0,
            0.0, 0.0, 1.0,
        );
        (x, j)
    };
    let mut errs = Vec::new();
    for n in [4, 8, 16] {
        let mesh = Mesh::box_mesh(
            [len, h, h],
            [n, 1, 1],
            ElementKind::Brick3843,
            [0.0, -h / 2.0, -h / 2.0],
        )
        .unwrap()
        .with_mapped_reference(&map)
        .unwrap();
        let mesh = Arc::new(mesh);
        let m = Model::new(
            mesh.clone(),
            Arc::new(SaintVenantKirchhoff::new(E, 0.0, 1000.0).unwrap()),
        )
        .unwrap();
        let eo = mesh.reference_state().to_vec();
        let f0 = m.internal_forces(&eo).unwrap();
        assert!(
            common::norm(&f0) < 1e-9 * E * h * h,
            "curved reference force {}",
            common::norm(&f0)
        );
        assert!(m.strain_energy(&eo).unwrap().abs() < 1e-12 * E * h * h * len);
        // root: X2 = 0 (theta = 0); tip: X1 = 0 (theta = pi/2), where the radial direction is +X2
        let forces = traction_forces(&mesh, 0, 0.0, &|_| [0.0, p / a, 0.0]).unwrap();
        let total: f64 = forces.iter().skip(1).step_by(12).sum();
        assert!((total - p).abs() < 1e-12, "tip load resultant {total}");
        let prob = StaticProblem {
            fixed_dofs: support(&mesh, 1, 0.0),
            forces: Some(forces),
            ..Default::default()
        };
        let sol = m.solve_static(&prob, &StaticOptions::default()).unwrap();
        let (el, xi) = mesh.locate([0.0, r0, 0.0]).unwrap();
        let (r, _) = mesh.evaluate(el, xi, &sol.e).unwrap();
        let w = r[1] - r0;
        let err = ((w - exact) / exact).abs();
        eprintln!("curved n={n:2}: radial tip deflection {w:.6e}, Castigliano {exact:.6e}, rel. error {err:.3e}");
        errs.push(err);
    }
    assert!(errs[2] < 0.01, "curved cantilever error {:.3e}", errs[2]);
    assert!(errs[2] <= errs[0], "error must not grow: {errs:?}");
}
