//! Models of several parts (issue 20): the parts' coordinates side by side, ties between them
//! eliminated in preprocessing, checked against bar and beam theory.
//!
//! Bimaterial bar (E1 | E2 in series, nu = 0, axial pull): the exact solution is a strain
//! `F / (E_i A)` on each side, which the bricks represent exactly, so with the interface tie
//! (positions and in-plane gradients equal, `r_X1` free on each side) the elongation is
//! `F L1 / (E1 A) + F L2 / (E2 A)` to round-off and the tiny geometric nonlinearity; the full
//! tie forces one `r_X1` at the shared nodes and is wrong by a visible amount.

mod common;

use ancf_core::constraint::{Constraints, TieKind};
use ancf_core::loads::{nodes_on_plane, traction_forces};
use ancf_core::statics::{StaticOptions, StaticProblem};
use ancf_core::{ElementKind, Mesh, Model, Part, SaintVenantKirchhoff};
use nalgebra::Vector3;
use std::sync::Arc;

const A_SIDE: f64 = 0.1;

fn svk(e: f64) -> Arc<SaintVenantKirchhoff> {
    Arc::new(SaintVenantKirchhoff::new(e, 0.0, 1000.0).unwrap())
}

fn brick_part(name: &str, size: [f64; 3], cells: [usize; 3], origin: [f64; 3], e: f64) -> Part {
    let mesh = Mesh::box_mesh(size, cells, ElementKind::Brick3843, origin).unwrap();
    Part::new(Arc::new(mesh), svk(e)).unwrap().named(name)
}

/// Hold the positions and the lateral gradients `r_X2`, `r_X3` of every node of every part on
/// the plane X1 = 0 (`r_X1` free: the root's axial strain is not pinned, beam_theory.rs).
fn clamp_root(model: &Model, c: &mut Constraints) {
    for p in 0..model.n_parts() {
        let mesh = model.part(p).mesh();
        let off = model.part_dofs(p).start;
        // a part with no node on the plane is not clamped
        for n in nodes_on_plane(mesh, 0, 0.0).unwrap_or_default() {
            let dofs: Vec<usize> = (0..12)
                .filter(|k| !(3..6).contains(k))
                .map(|k| off + 12 * n + k)
                .collect();
            let values: Vec<f64> = dofs.iter().map(|&d| model.reference_state()[d]).collect();
            c.fix_dofs(&dofs, &values).unwrap();
        }
    }
}

/// Uniform end traction `t` on the plane X1 = `x` of every part that has faces there.
fn end_traction(model: &Model, x: f64, t: [f64; 3]) -> Vec<f64> {
    let mut f = vec![0.0; model.n_dofs()];
    for p in 0..model.n_parts() {
        let mesh = model.part(p).mesh();
        if nodes_on_plane(mesh, 0, x).is_err() {
            continue;
        }
        let fp = traction_forces(mesh, 0, x, &|_| t).unwrap();
        for (a, b) in f[model.part_dofs(p)].iter_mut().zip(fp) {
            *a += b;
        }
    }
    f
}

fn solve(model: &Model, c: &Constraints, forces: Vec<f64>) -> Vec<f64> {
    let red = c.reduce().unwrap();
    let p = StaticProblem {
        forces: Some(forces),
        ..Default::default()
    };
    model
        .solve_static_reduced(&p, &red, &StaticOptions::default())
        .unwrap()
        .e
}

/// The position of the reference point `x` of part `p` at the state `e`.
fn point(model: &Model, p: usize, x: [f64; 3], e: &[f64]) -> Vector3<f64> {
    let mesh = model.part(p).mesh();
    let (el, xi) = mesh.locate(x).unwrap();
    mesh.evaluate(el, xi, &e[model.part_dofs(p)]).unwrap().0
}

/// The bimaterial bar's elongation under a pull `f` with the given tie.
fn bimaterial_bar(kind: TieKind, cells: usize) -> (f64, f64) {
    let (l1, l2, e1, e2) = (0.5, 0.5, 1e7, 4e7);
    let s = [A_SIDE, A_SIDE];
    let model = Model::from_parts(vec![
        brick_part("soft", [l1, s[0], s[1]], [cells, 1, 1], [0.0; 3], e1),
        brick_part("stiff", [l2, s[0], s[1]], [cells, 1, 1], [l1, 0.0, 0.0], e2),
    ])
    .unwrap();
    let mut c = Constraints::for_model(&model, 0);
    clamp_root(&model, &mut c);
    let tie = c.tie_parts(&model, 0, 1, kind).unwrap();
    assert_eq!(tie.nodes.len(), 4, "the shared face has four nodes");
    let area = A_SIDE * A_SIDE;
    let f = 1e-3; // N: strain 1e-8, geometric nonlinearity ~1e-8 relative
    let e = solve(
        &model,
        &c,
        end_traction(&model, l1 + l2, [f / area, 0.0, 0.0]),
    );
    let tip = point(&model, 1, [l1 + l2, A_SIDE / 2.0, A_SIDE / 2.0], &e);
    let exact = f * l1 / (e1 * area) + f * l2 / (e2 * area);
    (tip[0] - (l1 + l2), exact)
}

/// Acceptance 1: the interface tie gives the series elongation to 1e-6; the full tie is wrong.
#[test]
fn bimaterial_bar_elongation_interface_against_full_tie() {
    let (u, exact) = bimaterial_bar(TieKind::Interface, 1);
    let rel = (u - exact).abs() / exact;
    println!("interface tie: u = {u:.12e}, exact {exact:.12e}, rel {rel:.2e}");
    assert!(rel < 1e-6, "interface tie: rel error {rel:.3e}");
    let (uf, _) = bimaterial_bar(TieKind::Full, 1);
    let relf = (uf - exact).abs() / exact;
    println!("full tie: u = {uf:.12e}, rel error {relf:.3e}");
    // one element per side: the full tie makes r_X1 equal at the interface, so each side's
    // cubic axial field bends towards the other's strain (measured 4.0e-2 with one element per side, 9.9e-3 with four)
    assert!(
        relf > 1e-2,
        "the full tie should be wrong, rel error {relf:.3e}"
    );
    // refining shrinks the full tie's error (it is local to the interface elements) but it
    // stays far above the interface tie's round-off
    let (uf4, _) = bimaterial_bar(TieKind::Full, 4);
    let relf4 = (uf4 - exact).abs() / exact;
    println!("full tie, 4 elements per side: rel error {relf4:.3e}");
    assert!(
        relf4 < relf && relf4 > 1e-4,
        "full tie, 4 per side: {relf4:.3e}"
    );
}

/// A two-layer cantilever (E1 below, E2 = 4 E1 above, tied at the mid-plane by the interface
/// tie) under a tip load: the tip deflection converges under refinement along the length with
/// a fitted order, to transformed-section beam theory (bending about the section's elastic
/// centroid, plus the Timoshenko shear term with the layers' shear stiffnesses summed).
#[test]
fn bimaterial_cantilever_converges_to_transformed_section() {
    let (l, b, h, e1, e2) = (1.0, 0.1, 0.05, 1e7, 4e7);
    let p = -1e-2; // N: deflection ~1e-4 h
    let deflection = |n: usize| -> f64 {
        let model = Model::from_parts(vec![
            brick_part("lower", [l, b, h / 2.0], [n, 1, 1], [0.0; 3], e1),
            brick_part("upper", [l, b, h / 2.0], [n, 1, 1], [0.0, 0.0, h / 2.0], e2),
        ])
        .unwrap();
        let mut c = Constraints::for_model(&model, 0);
        clamp_root(&model, &mut c);
        let tie = c.tie_parts(&model, 0, 1, TieKind::Interface).unwrap();
        assert_eq!(tie.nodes.len(), 2 * (n + 1));
        let e = solve(&model, &c, end_traction(&model, l, [0.0, 0.0, p / (b * h)]));
        point(&model, 0, [l, b / 2.0, h / 2.0], &e)[2] - h / 2.0
    };
    // transformed section: the elastic centroid and EI about it
    let (a, hl) = (b * h / 2.0, h / 2.0);
    let zc = (e1 * a * hl / 2.0 + e2 * a * 1.5 * hl) / ((e1 + e2) * a);
    let layer = |e: f64, z: f64| e * (b * hl.powi(3) / 12.0 + a * (z - zc).powi(2));
    let ei = layer(e1, hl / 2.0) + layer(e2, 1.5 * hl);
    let ga = 5.0 / 6.0 * (e1 / 2.0 + e2 / 2.0) * a; // nu = 0: G = E / 2
    let theory = p * l.powi(3) / (3.0 * ei) + p * l / ga;
    let ns = [2usize, 4, 8, 16];
    let d: Vec<f64> = ns.iter().map(|&n| deflection(n)).collect();
    for (n, v) in ns.iter().zip(&d) {
        println!(
            "n = {n:2}: tip {v:.9e}, against theory {:+.3e}",
            v / theory - 1.0
        );
    }
    // the order from successive differences (no reference needed), then the limit
    let diffs: Vec<f64> = d.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    let h_el: Vec<f64> = ns[..3].iter().map(|&n| l / n as f64).collect();
    let order = common::fitted_order(&h_el, &diffs);
    let r = 2f64.powf(order);
    let limit = d[3] + (d[3] - d[2]) / (r - 1.0);
    let rel = limit / theory - 1.0;
    println!("fitted order {order:.2}, extrapolated {limit:.9e}, against theory {rel:+.3e}");
    // measured: the differences fall 2.2x then 3.1x per halving (order 1.38 fitted, rising
    // towards 2); the cubic brick has the tip-load deflection's cubic shape already at n = 2
    assert!((1.0..3.0).contains(&order), "fitted order {order:.2}");
    // measured 2.6e-4: the shear term is 1.2e-3 of the deflection, and the layered section's
    // true shear coefficient differs from the 5/6 used here by tens of percent of that
    assert!(
        rel.abs() < 1e-3,
        "extrapolated tip {limit:.6e} vs theory {theory:.6e}"
    );
}
