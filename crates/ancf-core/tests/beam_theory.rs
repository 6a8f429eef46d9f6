//! Static verification against beam theory (SVK, small loads so geometric nonlinearity is below
//! 1e-4 relative). Loads are consistent nodal forces of uniform end tractions (a point load on a
//! 3D solid has a singular local displacement).
//!
//! Clamp: all 12 coordinates of the root nodes (position and all three gradients). This also pins
//! the axial strain r_X1 at the root nodes, which stiffens the first element, so the error of the
//! cantilever falls about linearly with the element length (it halves per refinement); the
//! alternative clamp (position, r_X2, r_X3 fixed, r_X1 free) is tested too and converges faster.

mod common;

use ancf_core::loads::{nodes_on_plane, traction_forces};
use ancf_core::{Model, SaintVenantKirchhoff};
use std::sync::Arc;

const E: f64 = 1.0e7;
const L: f64 = 1.0;
const B: f64 = 0.1;
const H: f64 = 0.1;

struct Run {
    deflection: f64,
    dofs: usize,
}

fn cantilever(n: usize, nu: f64, clamp_rx1: bool, load: [f64; 3]) -> (Model, Vec<f64>, Run) {
    let (mesh, m) = common::bar(
        [L, B, H],
        [n, 1, 1],
        Arc::new(SaintVenantKirchhoff::new(E, nu, 1000.0).unwrap()),
    );
    let root = nodes_on_plane(&mesh, 0, 0.0).unwrap();
    let mut fixed = Vec::new();
    for &r in &root {
        for c in 0..12 {
            if clamp_rx1 || !(3..6).contains(&c) {
                fixed.push(12 * r + c);
            }
        }
    }
    let area = B * H;
    let t = [load[0] / area, load[1] / area, load[2] / area];
    let forces = traction_forces(&mesh, 0, L, &|_| t).unwrap();
    let sol = common::solve_fixed(&m, fixed, forces);
    let (el, xi) = mesh.locate([L, B / 2.0, H / 2.0]).unwrap();
    let (r, _) = mesh.evaluate(el, xi, &sol.e).unwrap();
    let d = if load[2] != 0.0 {
        r[2] - H / 2.0
    } else {
        r[0] - L
    };
    let dofs = m.n_dofs();
    (
        m,
        sol.e,
        Run {
            deflection: d,
            dofs,
        },
    )
}

/// Timoshenko tip deflection: P L^3 / (3 E I) + P L / (kappa G A), kappa = 5/6 for a rectangle
/// with nu = 0 (Cowper: 10 (1 + nu) / (12 + 11 nu)).
fn timoshenko(p: f64, nu: f64) -> f64 {
    let i = B * H.powi(3) / 12.0;
    let g = E / (2.0 * (1.0 + nu));
    let kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
    p * L.powi(3) / (3.0 * E * i) + p * L / (kappa * g * B * H)
}

/// Tip load on a cantilever (L/h = 10, nu = 0 so the clamp adds no Poisson constraint): the
/// error against Timoshenko falls monotonically over 2, 4, 8, 16 elements with the full clamp,
/// with an observed order of at least 0.8 (the r_X1 clamp effect is O(h)) and a least-squares
/// order over 4, 8, 16 elements in [0.9, 1.3], ending below 3%. With r_X1 left free at the root
/// the finest mesh is within 1% (there the error against Timoshenko levels off at ~4e-5, the
/// difference between 3D elasticity near the clamp and beam theory, so no order is fitted).
#[test]
fn cantilever_tip_load_against_timoshenko() {
    let p = -1.0; // N: deflection ~ 4e-5 L, linear regime
    let exact = timoshenko(p, 0.0);
    // (elements, the run, its relative tip error) on 2, 4, 8, 16 elements, r_X1 clamped or free
    let refine = |full_clamp: bool| {
        [2, 4, 8, 16].map(|n| {
            let (_, _, run) = cantilever(n, 0.0, full_clamp, [0.0, 0.0, p]);
            let err = ((run.deflection - exact) / exact).abs();
            (n, run, err)
        })
    };
    let mut errs = Vec::new();
    let mut dofs = Vec::new();
    for (n, run, err) in refine(true) {
        eprintln!(
            "full clamp n={n:2} dofs={:5} deflection={:.6e} exact={exact:.6e} rel.err={err:.3e}",
            run.dofs, run.deflection
        );
        errs.push(err);
        dofs.push(run.dofs);
    }
    for w in errs.windows(2) {
        assert!(w[1] < w[0], "error must fall under refinement: {errs:?}");
    }
    let order = (errs[2] / errs[3]).log2();
    assert!(order > 0.8, "observed order {order:.2} (errors {errs:?})");
    // Fitted order over the three finest meshes. Theory: the clamp pins r_X1 = e_1 at the root
    // nodes, so the bending strain vanishes there and the curvature is lost over a fixed fraction
    // of the first element: the root rotation, and with it the tip deflection, is short by
    // O(h_el), order 1, approached from above (terms of relative size h_el on coarse meshes;
    // measured 1.20 then 1.08 per halving). Band [0.9, 1.3].
    let hs: Vec<f64> = [4.0, 8.0, 16.0].iter().map(|n| L / n).collect();
    let fitted = common::fitted_order(&hs, &errs[1..]);
    eprintln!("full clamp: fitted order {fitted:.3}");
    assert!(
        (0.9..1.3).contains(&fitted),
        "full clamp: fitted order {fitted:.2}, theory 1 (errors {errs:?})"
    );
    assert!(errs[3] < 0.03, "finest error {:.3e}", errs[3]);
    let mut free = Vec::new();
    for (n, run, err) in refine(false) {
        eprintln!(
            "r_X1 free n={n:2} deflection={:.6e} rel.err={err:.3e}",
            run.deflection
        );
        free.push(err);
    }
    assert!(
        free[3] < 0.01,
        "r_X1-free clamp, finest error {:.3e}",
        free[3]
    );
}

/// Axial pull: u = P L / (E A). With nu = 0 the stress is uniaxial and uniform, which the element
/// represents exactly with the r_X1-free clamp (the full clamp pins the root's axial strain to 0,
/// incompatible with a uniform strain: 11% error on one element); the only error is SVK's geometric nonlinearity, ~1.5 x strain = 1.5e-6.
#[test]
fn axial_pull_against_pl_over_ea() {
    let p = 1.0; // strain P / (E A) = 1e-5
    let exact = p * L / (E * B * H);
    for n in [1, 3] {
        let (_, _, run) = cantilever(n, 0.0, false, [p, 0.0, 0.0]);
        let err = ((run.deflection - exact) / exact).abs();
        eprintln!(
            "axial n={n} u={:.6e} exact={exact:.6e} rel.err={err:.3e}",
            run.deflection
        );
        assert!(err < 2e-5, "axial error {err:.3e}");
    }
}

/// Twist of a square bar: the twist rate far from both ends is T / (G J) with the Saint-Venant
/// torsion constant J = 0.140577 a^4 of a square (Timoshenko & Goodier). The torque is applied as
/// the linear shear traction t = T/I_p (0, -z, y) (resultant T); by Saint-Venant's principle its
/// difference from the warping solution decays within about one width, so the rate is measured
/// from the rotation of the mid-lines between X1 = 0.4 L and 0.6 L (u3 at (y = a/2, z = 0) is
/// theta * a/2 exactly, independent of warping). Tolerance 3%: cubic interpolation on a 3 x 3
/// cross-section resolves the warping function to about 1%.
#[test]
fn twist_of_a_square_bar() {
    let a: f64 = 0.1;
    let nu = 0.3;
    let g = E / (2.0 * (1.0 + nu));
    let j = 0.140577 * a.powi(4);
    let torque = 1.0;
    let ip = a.powi(4) / 6.0;
    let (mesh, m) = common::bar_at(
        [L, a, a],
        [10, 3, 3],
        [0.0, -a / 2.0, -a / 2.0],
        Arc::new(SaintVenantKirchhoff::new(E, nu, 1000.0).unwrap()),
    );
    let root = nodes_on_plane(&mesh, 0, 0.0).unwrap();
    let fixed = m.node_dofs(&root).unwrap();
    let k = torque / ip;
    let forces = traction_forces(&mesh, 0, L, &|x| [0.0, -k * x[2], k * x[1]]).unwrap();
    let sol = common::solve_fixed(&m, fixed, forces);
    let theta = |x1: f64| {
        let (el, xi) = mesh.locate([x1, a / 2.0, 0.0]).unwrap();
        let (r, _) = mesh.evaluate(el, xi, &sol.e).unwrap();
        let (el2, xi2) = mesh.locate([x1, 0.0, a / 2.0]).unwrap();
        let (r2, _) = mesh.evaluate(el2, xi2, &sol.e).unwrap();
        // u3 at (a/2, 0) = theta a/2 ; u2 at (0, a/2) = -theta a/2
        0.5 * (r[2] / (a / 2.0) - r2[1] / (a / 2.0))
    };
    let rate = (theta(0.6 * L) - theta(0.4 * L)) / (0.2 * L);
    let exact = torque / (g * j);
    let err = ((rate - exact) / exact).abs();
    eprintln!("twist rate {rate:.6e} exact {exact:.6e} rel.err {err:.3e}");
    assert!(err < 0.03, "twist rate error {err:.3e}");
}
