//! The shared element battery (STYLE habit 2): every kind in `ALL_KINDS` gets nodal
//! interpolation, field reproduction and finite-difference checks of its derivatives.

// Index loops here mirror the formulas (i, j, a are tensor and function indices).
#![allow(clippy::needless_range_loop)]

mod common;

use ancf_core::element::{d2_index, D2_PAIRS, MAX_FUNCS};
use ancf_core::{ElementKind, Mesh};
use common::*;
use nalgebra::{Matrix3, Vector3};
use rand::Rng;

fn eval(kind: ElementKind, xi: [f64; 3]) -> (Vec<f64>, Vec<[f64; 3]>, Vec<[f64; 6]>) {
    let el = kind.element();
    let nf = el.n_funcs();
    let mut n = vec![0.0; nf];
    let mut d1 = vec![[0.0; 3]; nf];
    let mut d2 = vec![[0.0; 6]; nf];
    el.eval(xi, &mut n, &mut d1, Some(&mut d2));
    (n, d1, d2)
}

/// Kronecker properties: at node k, the position function of k is 1 and every other position
/// function 0; every gradient function vanishes at every node; the first derivative of the
/// gradient function (k, j) along j is 1 at node k, and every other function's first derivatives
/// vanish at nodes except the position functions', whose derivatives vanish too (the nodal
/// gradients are exactly the gradient coordinates).
#[test]
fn brick_nodal_interpolation_kronecker_raw() {
    for kind in [ElementKind::Brick3843] {
        let el = kind.element();
        let s = el.slots();
        for node in 0..el.n_nodes() {
            let (n, d1, _) = eval(kind, el.node_param(node));
            for a in 0..el.n_funcs() {
                let (k, slot) = (a / s, a % s);
                let expect_n = if slot == 0 && k == node { 1.0 } else { 0.0 };
                assert!(
                    (n[a] - expect_n).abs() < 1e-14,
                    "{kind:?} N_{a} at node {node}: {}",
                    n[a]
                );
                if s > 1 {
                    for j in 0..3 {
                        let expect = if k == node && slot == j + 1 { 1.0 } else { 0.0 };
                        assert!(
                            (d1[a][j] - expect).abs() < 1e-13,
                            "{kind:?} dN_{a}/dxi_{j} at node {node}: {} (expected {expect})",
                            d1[a][j]
                        );
                    }
                }
            }
        }
    }
}

/// Partition of unity: the position functions sum to 1 everywhere (translations are exact).
#[test]
fn partition_of_unity() {
    let mut r = rng(1);
    for &kind in ALL_KINDS {
        let el = kind.element();
        for _ in 0..20 {
            let xi = [r.random(), r.random(), r.random()];
            let (n, _, _) = eval(kind, xi);
            let s: f64 = (0..el.n_nodes()).map(|k| n[el.slots() * k]).sum();
            assert!((s - 1.0).abs() < 1e-14, "{kind:?}: sum = {s}");
        }
    }
}

fn one_element(kind: ElementKind) -> Mesh {
    Mesh::box_mesh([0.7, 0.3, 0.45], [1, 1, 1], kind, [0.2, -0.1, 0.3]).unwrap()
}

/// A single element of irregular shape (a skewed tetrahedron, or a sheared parallelepiped brick),
/// so the per-node maps are not trivial.
fn skewed_element(kind: ElementKind) -> Mesh {
    if kind.is_tet() {
        let nodes = vec![
            [0.1, 0.0, 0.2],
            [1.2, 0.1, 0.0],
            [0.3, 0.9, 0.1],
            [0.2, 0.3, 1.1],
        ];
        Mesh::new(kind, nodes, vec![vec![0, 1, 2, 3]], None).unwrap()
    } else {
        let (o, a, b, c) = (
            [0.1, 0.0, 0.2],
            [0.8, 0.1, 0.0],
            [0.2, 0.5, 0.1],
            [0.1, 0.1, 0.4],
        );
        // the unit cube's corners (the element's node parameters) mapped by `o + A d`
        let nodes: Vec<[f64; 3]> = (0..8)
            .map(|k| kind.element().node_param(k))
            .map(|d| std::array::from_fn(|i| o[i] + d[0] * a[i] + d[1] * b[i] + d[2] * c[i]))
            .collect();
        Mesh::new(kind, nodes, vec![(0..8).collect()], None).unwrap()
    }
}

/// Nodal interpolation in global coordinates, every kind: for a state with a single unit
/// coordinate, the position at node k equals node k's position coordinates and (ANCF kinds) the
/// gradient matrix F at node k equals node k's gradient coordinates [r_X1 r_X2 r_X3]. For the
/// tetrahedron this proves the nodal gradient order derived from Eq. A.13 and the edge-vector
/// conversion from volume to Cartesian gradients.
#[test]
fn nodal_interpolation_all_kinds() {
    for &kind in ALL_KINDS {
        let mesh = skewed_element(kind);
        let el = kind.element();
        let dpn = mesh.dofs_per_node();
        for d in 0..mesh.n_dofs() {
            let mut e = vec![0.0; mesh.n_dofs()];
            e[d] = 1.0;
            for k in 0..el.n_nodes() {
                let node = mesh.element_nodes(0)[k];
                let (r, f) = mesh.evaluate(0, el.node_param(k), &e).unwrap();
                for i in 0..3 {
                    assert!(
                        (r[i] - e[node * dpn + i]).abs() < 1e-13,
                        "{kind:?}: r at node {k}, dof {d}"
                    );
                    if dpn == 12 {
                        for m in 0..3 {
                            let expect = e[node * dpn + 3 + 3 * m + i];
                            assert!(
                                (f[(i, m)] - expect).abs() < 1e-12,
                                "{kind:?}: F[{i}][{m}] at node {k}, dof {d}: {}",
                                f[(i, m)]
                            );
                        }
                    }
                }
            }
        }
    }
}

/// A random quadratic field and its gradient.
fn quadratic_field(seed: u64) -> impl Fn([f64; 3]) -> (Vector3<f64>, Matrix3<f64>) {
    let mut r = rng(seed);
    let c0 = Vector3::new(r.random(), r.random(), r.random());
    let c1 = Matrix3::from_fn(|_, _| r.random::<f64>());
    let c2: Vec<Matrix3<f64>> = (0..3)
        .map(|_| Matrix3::from_fn(|_, _| r.random::<f64>() - 0.5))
        .collect();
    move |x: [f64; 3]| {
        let xv = Vector3::from(x);
        let mut p = c0 + c1 * xv;
        let mut g = c1;
        for i in 0..3 {
            let q = 0.5 * (c2[i] + c2[i].transpose());
            p[i] += xv.dot(&(q * xv));
            let gi = 2.0 * q * xv;
            for d in 0..3 {
                g[(i, d)] += gi[d];
            }
        }
        (p, g)
    }
}

/// The tetrahedra's promised precision: the quadratic-precision variant reproduces every
/// quadratic field; the paper's element (A.13) does not (it reproduces exactly the affine ones,
/// checked in `affine_reproduction`); its quadratic error is O(1), not round-off.
#[test]
fn tetrahedra_quadratic_precision() {
    let field = quadratic_field(7);
    let mut r = rng(8);
    for (kind, exact) in [
        (ElementKind::TetAncfQp, true),
        (ElementKind::TetAncf, false),
    ] {
        let mesh = skewed_element(kind);
        let e = nodal_state(&mesh, &field);
        let mut worst: f64 = 0.0;
        for _ in 0..20 {
            let mut xi = [r.random::<f64>(), r.random::<f64>(), r.random::<f64>()];
            let s: f64 = xi.iter().sum();
            if s > 1.0 {
                xi = xi.map(|v| v / (s + 0.1));
            }
            let (x, _) = mesh.evaluate(0, xi, mesh.reference_state()).unwrap();
            let (rp, f) = mesh.evaluate(0, xi, &e).unwrap();
            let (p, g) = field([x[0], x[1], x[2]]);
            worst = worst.max((rp - p).norm()).max((f - g).norm());
        }
        if exact {
            assert!(
                worst < 1e-12,
                "{kind:?} should reproduce quadratics: error {worst:.3e}"
            );
        } else {
            assert!(
                worst > 1e-4,
                "{kind:?} unexpectedly reproduces a quadratic (error {worst:.3e})"
            );
        }
    }
}

/// Affine fields `r = A X + c` are reproduced exactly (position and F = A) at random points.
#[test]
fn affine_reproduction() {
    let mut r = rng(2);
    for &kind in ALL_KINDS {
        let mesh = one_element(kind);
        let a = Matrix3::from_fn(|_, _| r.random::<f64>() - 0.5) + Matrix3::identity();
        let c = [0.3, -0.2, 0.9];
        let e = affine_state(&mesh, mesh.reference_state(), &a, c);
        for t in 0..10 * mesh.n_elements() {
            let el = t % mesh.n_elements();
            let xi = [
                0.3 * r.random::<f64>(),
                0.3 * r.random::<f64>(),
                0.3 * r.random::<f64>(),
            ];
            let (rp, f) = mesh.evaluate(el, xi, &e).unwrap();
            let (x0, _) = mesh.evaluate(el, xi, mesh.reference_state()).unwrap();
            let expect = a * x0 + Vector3::from(c);
            assert!((rp - expect).norm() < 1e-13, "{kind:?}: r {rp} vs {expect}");
            assert!((f - a).norm() < 1e-12, "{kind:?}: F {f} vs {a}");
        }
    }
}

/// The brick spans a complete cubic (Eq. A.6), so nodal data of any cubic field reproduce it.
#[test]
fn brick_reproduces_complete_cubic() {
    let mesh = one_element(ElementKind::Brick3843);
    let mut r = rng(3);
    // p_i(X) = sum over the 20 monomials of degree <= 3 with random coefficients.
    let mut monos = Vec::new();
    for i in 0..=3 {
        for j in 0..=3 - i {
            for k in 0..=3 - i - j {
                monos.push([i, j, k]);
            }
        }
    }
    assert_eq!(monos.len(), 20);
    let coef: Vec<[f64; 3]> = monos
        .iter()
        .map(|_| [r.random(), r.random(), r.random()])
        .collect();
    let field = |x: [f64; 3]| -> (Vector3<f64>, Matrix3<f64>) {
        let mut p = Vector3::zeros();
        let mut g = Matrix3::zeros();
        for (m, c) in monos.iter().zip(&coef) {
            let v = x[0].powi(m[0]) * x[1].powi(m[1]) * x[2].powi(m[2]);
            let dv = |d: usize| {
                if m[d] == 0 {
                    0.0
                } else {
                    let mut e = *m;
                    e[d] -= 1;
                    m[d] as f64 * x[0].powi(e[0]) * x[1].powi(e[1]) * x[2].powi(e[2])
                }
            };
            for i in 0..3 {
                p[i] += c[i] * v;
                for d in 0..3 {
                    g[(i, d)] += c[i] * dv(d);
                }
            }
        }
        (p, g)
    };
    let mut e = mesh.reference_state().to_vec();
    for (n, x) in mesh.nodes().iter().enumerate() {
        let (p, g) = field(*x);
        for i in 0..3 {
            e[12 * n + i] = p[i];
            for d in 0..3 {
                e[12 * n + 3 + 3 * d + i] = g[(i, d)];
            }
        }
    }
    for _ in 0..20 {
        let xi = [r.random(), r.random(), r.random()];
        let (x, _) = mesh.evaluate(0, xi, mesh.reference_state()).unwrap();
        let (rp, f) = mesh.evaluate(0, xi, &e).unwrap();
        let (p, g) = field([x[0], x[1], x[2]]);
        assert!((rp - p).norm() < 1e-12, "cubic position: {rp} vs {p}");
        assert!((f - g).norm() < 1e-11, "cubic gradient: {f} vs {g}");
    }
}

/// First and second derivatives against central differences (step 1e-6: truncation ~1e-12,
/// round-off ~1e-10; tolerance 1e-7).
#[test]
fn derivatives_match_finite_differences() {
    let mut r = rng(4);
    let h = 1e-6;
    for &kind in ALL_KINDS {
        let el = kind.element();
        for _ in 0..10 {
            let xi = [
                0.1 + 0.8 * r.random::<f64>(),
                0.1 + 0.8 * r.random::<f64>(),
                0.1 + 0.8 * r.random::<f64>(),
            ];
            let (_, d1, d2) = eval(kind, xi);
            for j in 0..3 {
                let mut p = xi;
                let mut m = xi;
                p[j] += h;
                m[j] -= h;
                let (np, d1p, _) = eval(kind, p);
                let (nm, d1m, _) = eval(kind, m);
                for a in 0..el.n_funcs() {
                    let fd = (np[a] - nm[a]) / (2.0 * h);
                    assert!(
                        (fd - d1[a][j]).abs() < 1e-7,
                        "{kind:?} dN_{a}/dxi_{j}: {fd} vs {}",
                        d1[a][j]
                    );
                    for l in 0..3 {
                        let fd2 = (d1p[a][l] - d1m[a][l]) / (2.0 * h);
                        let v = d2[a][d2_index(j, l)];
                        assert!(
                            (fd2 - v).abs() < 1e-7,
                            "{kind:?} d2N_{a}/dxi_{j}dxi_{l}: {fd2} vs {v}"
                        );
                    }
                }
            }
        }
        assert_eq!(D2_PAIRS.len(), 6);
        assert!(el.n_funcs() <= MAX_FUNCS);
    }
}
