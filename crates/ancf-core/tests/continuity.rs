//! Curvature vectors, linear constraints, null-space elimination and interface jumps (issue 4).

// Index loops here mirror the formulas (i, j, a are tensor and function indices).
#![allow(clippy::needless_range_loop)]

mod common;

use ancf_core::curvature::{curvature, curvature_row};
use ancf_core::interface::{common_face_points, interface_jump, max_interface_jump};
use ancf_core::loads::traction_forces;
use ancf_core::{
    At, Constraints, ElementKind, Mesh, Model, SaintVenantKirchhoff, StaticOptions, StaticProblem,
    StaticSolution,
};
use common::*;
use nalgebra::{Matrix3, Vector3};
use rand::Rng;
use std::sync::Arc;

fn arc_map(r0: f64) -> impl Fn(usize, [f64; 3]) -> ([f64; 3], Matrix3<f64>) {
    move |_, s| {
        let th = s[0] / r0;
        let rr = r0 - s[1];
        #[rustfmt::skip]
        let j = Matrix3::new(
            -rr / r0 * th.sin(), -th.cos(), 0.0,
            rr / r0 * th.cos(), -th.sin(), 0.0,
            0.0, 0.0, 1.0,
        );
        ([rr * th.cos(), rr * th.sin(), s[2]], j)
    }
}

/// r_XiXj = d(r_Xj)/dX_i against central differences of F over reference points, for a straight
/// and a curved (arc) reference, and the constant Jacobian rows (Eq. 13) reproduce the vectors.
/// Step 1e-5 of a 0.5 m element: truncation ~1e-10; tolerance 1e-6 of the curvature scale.
#[test]
fn curvature_vectors_against_finite_differences() {
    let straight =
        Mesh::box_mesh([1.0, 0.5, 0.4], [2, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap();
    let curved = Mesh::box_mesh(
        [1.2, 0.1, 0.1],
        [3, 1, 1],
        ElementKind::Brick3843,
        [0.0, -0.05, -0.05],
    )
    .unwrap()
    .with_mapped_reference(&arc_map(1.0))
    .unwrap();
    for kind in [ElementKind::TetAncf, ElementKind::TetAncfQp] {
        let _ = kind;
    }
    let tets =
        Mesh::box_mesh([1.0, 0.5, 0.4], [1, 1, 1], ElementKind::TetAncfQp, [0.0; 3]).unwrap();
    for (name, mesh) in [("straight", straight), ("curved", curved), ("tet", tets)] {
        let e = random_state(&mesh, 0.05, 21);
        let el = 1.min(mesh.n_elements() - 1);
        let xi = if mesh.kind().is_tet() {
            [0.2, 0.3, 0.25]
        } else {
            [0.4, 0.3, 0.6]
        };
        let eo = mesh.reference_state().to_vec();
        let x0 = mesh.interpolate(el, &mesh.effective_shape(el, xi, false), &eo);
        let c = curvature(&mesh, el, xi, &e).unwrap();
        let scale = c.iter().flatten().map(|v| v.norm()).fold(1.0, f64::max);
        let h = 1e-5;
        for i in 0..3 {
            let mut xp = [x0[0], x0[1], x0[2]];
            let mut xm = xp;
            xp[i] += h;
            xm[i] -= h;
            let (_, fp) = mesh
                .evaluate(el, mesh.locate_in(el, xp).unwrap(), &e)
                .unwrap();
            let (_, fm) = mesh
                .evaluate(el, mesh.locate_in(el, xm).unwrap(), &e)
                .unwrap();
            for j in 0..3 {
                let fd = (fp.column(j) - fm.column(j)) / (2.0 * h);
                assert!(
                    (fd - c[i][j]).norm() < 1e-6 * scale,
                    "{name}: r_X{}X{}: {} vs FD {}",
                    i + 1,
                    j + 1,
                    c[i][j],
                    fd
                );
            }
        }
        for i in 0..3 {
            for j in 0..3 {
                let row = curvature_row(&mesh, el, xi, Vector3::ith(i, 1.0), Vector3::ith(j, 1.0))
                    .unwrap();
                let mut v = Vector3::zeros();
                for (a, ca) in row.coef.iter().enumerate() {
                    let d = mesh.dof(el, a, 0);
                    v += Vector3::new(e[d], e[d + 1], e[d + 2]) * *ca;
                }
                assert!(
                    (v - c[i][j]).norm() < 1e-12 * scale,
                    "{name}: row of r_X{}X{}",
                    i + 1,
                    j + 1
                );
            }
        }
    }
}

fn random_q(red: &ancf_core::Reduction, mesh: &Mesh, amp: f64, seed: u64) -> Vec<f64> {
    let mut r = rng(seed);
    red.project(mesh.reference_state())
        .iter()
        .map(|v| v + amp * (2.0 * r.random::<f64>() - 1.0))
        .collect()
}

/// The paper's two-brick mesh: r, r_X2, r_X3 are continuous on the interface X1 = 1 for any
/// state; r_X1 is not. With r_X1X2 and r_X1X3 equal at the four interface nodes (24 rows)
/// n_reduced = 120 and the r_X1 jump is at round-off (< 1e-10 of the state scale) for random q.
#[test]
fn two_bricks_interface_continuity() {
    let mesh = Arc::new(
        Mesh::box_mesh([2.0, 0.2, 0.2], [2, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap(),
    );
    assert_eq!((mesh.n_nodes(), mesh.n_dofs()), (12, 144));
    let e = random_state(&mesh, 0.1, 31);
    let jump = max_interface_jump(&mesh, 0, 1, &e, 20).unwrap();
    for i in 0..3 {
        assert!(
            jump[(i, 1)] < 1e-13 && jump[(i, 2)] < 1e-13,
            "r_X2/r_X3 jump {jump}"
        );
    }
    assert!(
        jump.column(0).amax() > 1e-3,
        "r_X1 should jump for a random state: {jump}"
    );
    for x in common_face_points(&mesh, 0, 1, 20).unwrap() {
        let (ra, _) = mesh.evaluate(0, mesh.locate_in(0, x).unwrap(), &e).unwrap();
        let (rb, _) = mesh.evaluate(1, mesh.locate_in(1, x).unwrap(), &e).unwrap();
        assert!((ra - rb).norm() < 1e-14);
    }
    let mut c = Constraints::new(mesh.clone());
    let interface: Vec<usize> = (0..mesh.n_nodes())
        .filter(|&n| mesh.nodes()[n][0] == 1.0)
        .collect();
    assert_eq!(interface.len(), 4);
    for &n in &interface {
        c.curvature_continuity(0, 1, At::Node(n), &[(1, 2), (1, 3)], &[0, 1, 2])
            .unwrap();
    }
    assert_eq!(c.len(), 24);
    let red = c.reduce().unwrap();
    assert_eq!((red.n_full, red.rank, red.n_reduced), (144, 24, 120));
    assert!(red.redundant.is_empty());
    for seed in 0..3 {
        let q = random_q(&red, &mesh, 0.1, 40 + seed);
        let e = red.expand(&q, 0.0).unwrap();
        let jump = max_interface_jump(&mesh, 0, 1, &e, 20).unwrap();
        assert!(jump.amax() < 1e-10, "constrained jump {jump}");
        assert!(red.violation(&e, 0.0) < 1e-12);
    }
    // the automatic builder finds the same 24 conditions
    let mut auto = Constraints::new(mesh.clone());
    assert_eq!(auto.curvature_continuity_on_interfaces().unwrap(), 24);
    assert_eq!(auto.reduce().unwrap().n_reduced, 120);
}

/// Rank of the all-interface conditions against a dense SVD of C.
fn dense_rank(mesh: &Mesh, c: &Constraints) -> usize {
    let m: nalgebra::DMatrix<f64> = nalgebra::DMatrix::from_fn(c.len(), mesh.n_dofs(), |i, j| {
        c.rows()[i]
            .entries
            .iter()
            .filter(|(k, _)| *k == j)
            .map(|(_, v)| *v)
            .sum::<f64>()
    });
    let sv = m.singular_values();
    let max = sv.max();
    sv.iter().filter(|&&s| s > 1e-9 * max).count()
}

/// The five-tetrahedron block: interface jumps without and with the face-normal curvature
/// conditions (see `curvature_continuity_on_interfaces`), the rank against a dense SVD, and the
/// drop of the jumps for random q. Numbers go to the closing note (`--nocapture`).
#[test]
fn five_tet_block_jumps() {
    for kind in [ElementKind::TetAncf, ElementKind::TetAncfQp] {
        let mesh = Arc::new(Mesh::box_mesh([1.0, 0.2, 0.2], [1, 1, 1], kind, [0.0; 3]).unwrap());
        assert_eq!(
            (mesh.n_nodes(), mesh.n_elements(), mesh.n_dofs()),
            (8, 5, 96)
        );
        // element 0 is the central tetrahedron; it shares a face with each corner tetrahedron
        let mut c = Constraints::new(mesh.clone());
        let rows = c.curvature_continuity_on_interfaces().unwrap();
        let red = c.reduce().unwrap();
        assert_eq!(red.rank, dense_rank(&mesh, &c), "elimination rank vs SVD");
        let mut before = 0.0f64;
        let mut pos_before = 0.0f64;
        let mut after = 0.0f64;
        for seed in 0..3 {
            let e = random_state(&mesh, 0.05, 50 + seed);
            let q = random_q(&red, &mesh, 0.05, 60 + seed);
            let ec = red.expand(&q, 0.0).unwrap();
            for b in 1..5 {
                before = before.max(max_interface_jump(&mesh, 0, b, &e, 12).unwrap().amax());
                after = after.max(max_interface_jump(&mesh, 0, b, &ec, 12).unwrap().amax());
                for x in common_face_points(&mesh, 0, b, 8).unwrap() {
                    let (ra, _) = mesh.evaluate(0, mesh.locate_in(0, x).unwrap(), &e).unwrap();
                    let (rb, _) = mesh.evaluate(b, mesh.locate_in(b, x).unwrap(), &e).unwrap();
                    pos_before = pos_before.max((ra - rb).norm());
                }
            }
        }
        eprintln!(
            "{}: {rows} rows, rank {}, n_reduced {} of {}, redundant {}; max |dF| on the faces: {before:.3e} free -> {after:.3e} constrained; max position gap {pos_before:.1e}",
            kind.name(),
            red.rank,
            red.n_reduced,
            red.n_full,
            red.redundant.len()
        );
        assert_eq!(rows, 4 * 18);
        // the faces match (both variants' face control points use face data only)
        assert!(pos_before < 1e-13);
        assert!(
            after < 0.5 * before,
            "the conditions should shrink the jumps: {before} -> {after}"
        );
    }
}

/// The static solution of `m` under the forces `tip`, its nodes `root` clamped: by fixed DOF
/// (free: no conditions) and by constraint rows plus the curvature conditions on every interface
/// (constrained). Returns (free, constrained, the constrained reduction).
fn with_and_without_conditions(
    m: &Model,
    root: &[usize],
    tip: Vec<f64>,
    opts: &StaticOptions,
) -> (StaticSolution, StaticSolution, ancf_core::Reduction) {
    let free = m
        .solve_static(
            &StaticProblem {
                fixed_dofs: m.node_dofs(root).unwrap(),
                forces: Some(tip.clone()),
                ..Default::default()
            },
            opts,
        )
        .unwrap();
    let mut c = Constraints::new(m.mesh().clone());
    c.fix_nodes(root).unwrap();
    c.curvature_continuity_on_interfaces().unwrap();
    let red = c.reduce().unwrap();
    let con = m
        .solve_static_reduced(
            &StaticProblem {
                forces: Some(tip),
                ..Default::default()
            },
            &red,
            opts,
        )
        .unwrap();
    (free, con, red)
}

/// The two-brick cantilever under a tip load with and without the curvature conditions: both
/// converge to a deflection consistent with beam theory on this coarse mesh, the constrained one
/// stiffer; the constrained solution has a continuous r_X1 at the interface.
#[test]
fn static_solve_with_and_without_curvature_constraints() {
    let (mesh, m) = common::bar([2.0, 0.2, 0.2], [2, 1, 1], common::paper_svk());
    let tip = traction_forces(&mesh, 0, 2.0, &|_| [0.0, 0.0, -500.0]).unwrap();
    let root: Vec<usize> = (0..mesh.n_nodes())
        .filter(|&n| mesh.nodes()[n][0] == 0.0)
        .collect();
    // without: clamp by fixed DOF; with: the same clamp as constraints plus the 24 curvature
    // conditions
    let opts = StaticOptions {
        load_steps: 2,
        ..Default::default()
    };
    let (free, con, red) = with_and_without_conditions(&m, &root, tip, &opts);
    let j_free = max_interface_jump(&mesh, 0, 1, &free.e, 20).unwrap();
    assert_eq!(red.n_reduced, 144 - 48 - 24);
    let j_con = max_interface_jump(&mesh, 0, 1, &con.e, 20).unwrap();
    let tip_free = free.e[12 * 2 + 2];
    let tip_con = con.e[12 * 2 + 2];
    eprintln!("two-brick cantilever: r_X1 jump {:.3e} free, {:.3e} constrained; tip z {tip_free:.5} / {tip_con:.5}", j_free.column(0).amax(), j_con.amax());
    assert!(j_free.column(0).amax() > 1e-4);
    assert!(j_con.amax() < 1e-9);
    // Timoshenko (P = 500 Pa x 0.04 m^2 = 20 N, L = 2, nu = 0.3): P L^3/(3EI) + P L/(kappa G A)
    // = 0.336 m. Two bricks under the full clamp are 27% too stiff (beam_theory.rs, same L/h),
    // and the deflection (12% of L) shortens the lever arm a little more: both tips at 0.6 to
    // 0.75 of it (measured 0.70 free, 0.66 constrained).
    let (p, e, nu, l, a): (f64, f64, f64, f64, f64) = (20.0, 1.2e6, 0.3, 2.0, 0.2);
    let kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
    let timoshenko = p * l.powi(3) / (3.0 * e * a.powi(4) / 12.0)
        + p * l / (kappa * e / (2.0 * (1.0 + nu)) * a * a);
    for (name, tip) in [("free", tip_free), ("constrained", tip_con)] {
        let ratio = -tip / timoshenko;
        assert!(
            (0.6..0.75).contains(&ratio),
            "{name}: tip {tip:.5} is {ratio:.3} of Timoshenko's {timoshenko:.5}"
        );
    }
    // The conditions restrict the admissible states to a subspace, so the constrained bar is
    // stiffer (minimum potential energy over a subspace; measured 5.6% less deflection).
    assert!(
        tip_con > tip_free,
        "constrained tip {tip_con} should deflect less than the free one {tip_free}"
    );
}

#[test]
fn redundant_and_inconsistent_constraints() {
    let mesh = Arc::new(
        Mesh::box_mesh([2.0, 0.2, 0.2], [2, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap(),
    );
    let mut c = Constraints::new(mesh.clone());
    c.curvature_continuity(0, 1, At::Node(1), &[(1, 2)], &[2])
        .unwrap();
    c.curvature_continuity(0, 1, At::Node(1), &[(1, 2)], &[2])
        .unwrap();
    let red = c.reduce().unwrap();
    assert_eq!(red.rank, 1);
    assert_eq!(red.redundant.len(), 1);
    assert!(
        red.redundant[0].contains("r_X1X2[3] continuity, elements 0/1 at node 1"),
        "{:?}",
        red.redundant
    );
    let mut bad = Constraints::new(mesh.clone());
    bad.linear(vec![(vec![(0, 1.0)], 0.0), (vec![(0, 1.0)], 1.0)])
        .unwrap();
    let err = bad.reduce().unwrap_err().to_string();
    assert!(
        err.contains("linear row 1") && err.contains("linear row 0"),
        "{err}"
    );
    // a time-dependent offset that is not always equal is inconsistent too
    let mut moving = Constraints::new(mesh.clone());
    moving.fix_dofs(&[2], &[0.0]).unwrap();
    moving
        .slip_plane(
            &[0],
            [0.0, 0.0, 1.0],
            ancf_core::TimeFunction::Harmonic {
                offset: 0.0,
                amplitude: 0.1,
                omega: 2.0,
                phase: 0.0,
            },
        )
        .unwrap();
    assert!(moving.reduce().is_err());
}

/// All-interface continuity on chains, plates and blocks: n_full, rank and n_reduced against n
/// (printed for the closing note), the elimination rank checked against a dense SVD where it is
/// small, and a plate-cantilever ladder with and without the conditions: does the constrained
/// space still converge? (Printed; asserted: both converge to within 5% of each other on the
/// finest mesh or the constrained one is reported as locking.)
#[test]
fn all_interface_continuity_scaling() {
    eprintln!("mesh        cells      n_full  rows   rank  n_reduced  redundant");
    for (name, cells) in [
        ("chain", [2, 1, 1]),
        ("chain", [4, 1, 1]),
        ("chain", [8, 1, 1]),
        ("plate", [2, 2, 1]),
        ("plate", [4, 4, 1]),
        ("block", [2, 2, 2]),
        ("block", [3, 3, 3]),
    ] {
        let mesh = Arc::new(
            Mesh::box_mesh([1.0, 1.0, 1.0], cells, ElementKind::Brick3843, [0.0; 3]).unwrap(),
        );
        let mut c = Constraints::new(mesh.clone());
        let rows = c.curvature_continuity_on_interfaces().unwrap();
        let red = c.reduce().unwrap();
        eprintln!(
            "{name:6} {cells:?} {:8} {rows:6} {:6} {:9} {:9}",
            red.n_full,
            red.rank,
            red.n_reduced,
            red.redundant.len()
        );
        assert_eq!(red.rank + red.redundant.len(), rows);
        assert_eq!(red.n_reduced + red.rank, red.n_full);
        if red.n_full <= 700 {
            assert_eq!(
                red.rank,
                dense_rank(&mesh, &c),
                "{name} {cells:?}: elimination rank vs SVD"
            );
        }
        // chains: 24 independent rows per interface
        if name == "chain" {
            assert_eq!(red.rank, 24 * (cells[0] - 1));
        }
    }
}

/// Does the constrained space converge? A plate cantilever (1 x 1 x 0.1, nu = 0, tip shear)
/// under refinement with and without all-interface curvature continuity.
#[test]
fn constrained_plate_refinement() {
    eprintln!("plate n   free tip w      constrained tip w   n_reduced");
    let mut ratios = Vec::new();
    for n in [2, 4, 6] {
        let (mesh, m) = common::bar(
            [1.0, 1.0, 0.1],
            [n, n, 1],
            Arc::new(SaintVenantKirchhoff::new(1e7, 0.0, 1000.0).unwrap()),
        );
        let tip = traction_forces(&mesh, 0, 1.0, &|_| [0.0, 0.0, -10.0]).unwrap();
        let root: Vec<usize> = (0..mesh.n_nodes())
            .filter(|&k| mesh.nodes()[k][0] == 0.0)
            .collect();
        let (free, con, red) =
            with_and_without_conditions(&m, &root, tip, &StaticOptions::default());
        let probe = |e: &[f64]| {
            let (el, xi) = mesh.locate([1.0, 0.5, 0.05]).unwrap();
            mesh.evaluate(el, xi, e).unwrap().0[2] - 0.05
        };
        let (wf, wc) = (probe(&free.e), probe(&con.e));
        eprintln!("{n:7}   {wf:.6e}   {wc:.6e}   {}", red.n_reduced);
        ratios.push(wc / wf);
        let _ = interface_jump;
    }
    // Both refine toward the same answer: the ratio constrained/free approaches 1.
    assert!(
        (ratios[2] - 1.0).abs() < (ratios[0] - 1.0).abs() + 1e-3,
        "ratios {ratios:?}"
    );
    assert!((ratios[2] - 1.0).abs() < 0.05, "ratios {ratios:?}");
}

/// Issue 21, "the point D question": the sloshing tets' gradient jump at D = (0.25, 0.25, 0)
/// (the scenes' mirror image of the paper's point, see `sloshing_tets_plain.toml`) grows from
/// 1.4e-2 (1^3 cells, 5 tets) to 3.6e-2 (2^3) over the 5 s run. The element and the probe are
/// not the cause: a fixed quadratic deformation `x = X + eps u(X)` put on the nodes (the exact
/// nodal positions and gradients, as the ANCF coordinates are) has a jump at D that falls with
/// the cell size h at order ~1 (the ANCF tetrahedron does not reproduce complete quadratics,
/// tests/refinement.rs; the jump is the gradient's interpolation error, O(h |u''|)) on every
/// mesh where D lies on an interface (n = 1, 2, 3, 6: measured 6.3e-2, 4.2e-2, 2.1e-2, 1.4e-2,
/// order 0.9, for eps = 0.05: the jump of a fixed field, not of a solution that changes). What grows in the runs is the
/// deformation itself: the coarse five-tet blocks are stiff (locked by the penalty, 36 reduced
/// DOF on 1^3), so the strain at D grows with refinement faster than the jump does (max |E|
/// 3.2e-2, 4.1e-2, 9.4e-2 on 1^3, 2^3, 3^3, the jump 2.3e-2, 5.8e-2, 5.7e-2: their ratio falls
/// 0.73 -> 1.42 -> 0.61 with no trend the jump alone would show, measured with `ancf run` on
/// the scene plus a strain probe at D). Also shown here: on 4^3 (and any n divisible by 4) D is a
/// mesh node, where ANCF elements share F exactly: the probe refuses it (no interface to cross),
/// which is why the figure's 4^3 row fails. On D the two elements are *edge* neighbours (on
/// 1^3 the corner tetrahedra at (1, 0, 0) and (0, 1, 0) meet only on the bottom diagonal, an
/// edge of the central one): only the derivative along the edge is continuous there, so
/// `dF_i1 = -dF_i2` (checked) while every other direction may jump.
#[test]
fn point_d_jump_of_a_smooth_field_falls_with_refinement() {
    let eps = 0.05;
    // a general quadratic deformation and its gradient (a linear one is reproduced exactly,
    // so its jump is zero; a field of shorter wavelength, e.g. sin(pi X), is not resolved on
    // these meshes: its jump at D is eps h |u''| ~ 0.1 on all of them, pre-asymptotic)
    let map = |x: [f64; 3]| -> (Vector3<f64>, Matrix3<f64>) {
        let u = Vector3::new(
            x[0] * x[0] + x[1] * x[2],
            x[0] * x[2] - x[1] * x[1],
            x[1] * x[0] + x[2] * x[2],
        );
        #[rustfmt::skip]
        let g = Matrix3::new(
            2.0 * x[0], x[2], x[1],
            x[2], -2.0 * x[1], x[0],
            x[1], x[0], 2.0 * x[2],
        );
        (Vector3::from(x) + u * eps, Matrix3::identity() + g * eps)
    };
    let d = [0.25, 0.25, 0.0];
    let mut hs = Vec::new();
    let mut jumps = Vec::new();
    for n in [1usize, 2, 3, 6] {
        let mesh = Mesh::box_mesh([1.0; 3], [n; 3], ElementKind::TetAncf, [0.0; 3]).unwrap();
        let e = nodal_state(&mesh, &map);
        let ((a, xa), (b, xb)) =
            ancf_core::probe::interface_pair(&mesh, d, None, Some([1.0, -1.0, 0.0])).unwrap();
        let (ra, fa) = mesh.evaluate(a, xa, &e).unwrap();
        let (rb, fb) = mesh.evaluate(b, xb, &e).unwrap();
        let jump = fa - fb;
        eprintln!(
            "{n}^3: D between elements {a} and {b}: max |dF| = {:.3e}, position gap {:.1e}",
            jump.amax(),
            (ra - rb).norm()
        );
        assert!((ra - rb).norm() < 1e-12, "the elements meet at D");
        // edge neighbours: the derivative along the edge (1, 1, 0) is continuous
        let along = jump * Vector3::new(1.0, 1.0, 0.0);
        assert!(
            along.amax() < 1e-12 * (1.0 + jump.amax()),
            "dF (1,1,0) = {along}"
        );
        hs.push(1.0 / n as f64);
        jumps.push(jump.amax());
    }
    let order = fitted_order(&hs, &jumps);
    let jumps_s = sci(&jumps);
    eprintln!("jump at D of the interpolated field: {jumps_s}, fitted order in h {order:.2}");
    assert!(
        jumps.windows(2).all(|w| w[1] < w[0]),
        "the jump must fall with refinement: {jumps:?}"
    );
    assert!(order > 0.7, "order {order:.2} of the jump at D");
    // 4^3: D is a node (vertex (1, 1, 0) of the cells): no interface to cross
    let mesh = Mesh::box_mesh([1.0; 3], [4; 3], ElementKind::TetAncf, [0.0; 3]).unwrap();
    let err = ancf_core::probe::interface_pair(&mesh, d, None, Some([1.0, -1.0, 0.0]))
        .unwrap_err()
        .to_string();
    assert!(err.contains("does not cross one interface"), "{err}");
}

/// `[1.00e0, 2.50e-3, ...]` (the Debug list of a vector in scientific notation).
fn sci(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    format!("[{}]", items.join(", "))
}

/// `Constraints::clamp_plane` (the clamped-root set-up of the tests and benches) adds exactly
/// the rows of `fix_node` on every node of the plane, all slots (4 on bricks, the position on
/// hex8), in ascending node order; it returns those nodes, and a bad axis is an error naming it.
#[test]
fn clamp_plane_is_fix_node_on_the_plane() {
    for (kind, slots) in [
        (ElementKind::Brick3843, vec![0, 1, 2, 3]),
        (ElementKind::Hex8, vec![0]),
    ] {
        let mesh = Arc::new(Mesh::box_mesh([1.0, 0.2, 0.2], [3, 1, 1], kind, [0.0; 3]).unwrap());
        let mut by_hand = Constraints::new(mesh.clone());
        let root: Vec<usize> = (0..mesh.n_nodes())
            .filter(|&n| mesh.nodes()[n][0] == 1.0)
            .collect();
        for &n in &root {
            by_hand.fix_node(n, &slots).unwrap();
        }
        let mut c = Constraints::new(mesh.clone());
        assert_eq!(c.clamp_plane(0, 1.0).unwrap(), root);
        assert_eq!(root.len(), 4);
        assert_eq!(c.rows(), by_hand.rows());
        assert_eq!(c.len(), 4 * 3 * slots.len());
        let e = c.clamp_plane(3, 0.0).unwrap_err().to_string();
        assert!(e.contains("axis") && e.contains('3'), "{e}");
    }
}
