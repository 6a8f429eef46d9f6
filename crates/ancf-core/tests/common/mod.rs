//! Shared helpers for the integration tests.
#![allow(dead_code)]

use ancf_core::{ElementKind, Material, Mesh, Model, NeoHookean, SaintVenantKirchhoff};
use nalgebra::{Matrix3, Unit, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::sync::Arc;

/// Every element kind: a new kind joins the battery by being listed here.
pub const ALL_KINDS: &[ElementKind] = &ElementKind::ALL;

pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

pub fn materials() -> Vec<(&'static str, Arc<dyn Material>)> {
    vec![
        (
            "svk",
            Arc::new(SaintVenantKirchhoff::new(1.0e6, 0.3, 1000.0).unwrap()),
        ),
        (
            "neo_hookean",
            Arc::new(NeoHookean::new(1.0e6, 0.3, 1000.0).unwrap()),
        ),
    ]
}

pub fn model(mesh: Mesh, mat: Arc<dyn Material>) -> Model {
    Model::new(Arc::new(mesh), mat).unwrap()
}

/// Rotation by `angle` about `axis`.
pub fn rotation(axis: [f64; 3], angle: f64) -> Matrix3<f64> {
    *nalgebra::Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::from(axis)), angle).matrix()
}

/// Apply `r -> A r + c` to a state (positions and gradients of every node).
pub fn affine_state(mesh: &Mesh, base: &[f64], a: &Matrix3<f64>, c: [f64; 3]) -> Vec<f64> {
    let dpn = mesh.dofs_per_node();
    let mut e = base.to_vec();
    for n in 0..mesh.n_nodes() {
        for slot in 0..dpn / 3 {
            let o = n * dpn + 3 * slot;
            let v = a * Vector3::new(base[o], base[o + 1], base[o + 2]);
            for i in 0..3 {
                e[o + i] = v[i] + if slot == 0 { c[i] } else { 0.0 };
            }
        }
    }
    e
}

/// The reference state plus a random perturbation of relative size `amp`.
pub fn random_state(mesh: &Mesh, amp: f64, seed: u64) -> Vec<f64> {
    let mut r = rng(seed);
    // positions perturbed relative to the smallest extent of the mesh (keeps elements uninverted)
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for x in mesh.nodes() {
        for d in 0..3 {
            lo[d] = lo[d].min(x[d]);
            hi[d] = hi[d].max(x[d]);
        }
    }
    let scale = (0..3).map(|d| hi[d] - lo[d]).fold(f64::INFINITY, f64::min);
    let dpn = mesh.dofs_per_node();
    mesh.reference_state()
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let s = if i % dpn < 3 { scale } else { 1.0 };
            v + amp * s * (r.random::<f64>() * 2.0 - 1.0)
        })
        .collect()
}

pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Dense symmetric eigenvalues (ascending) of a CSC matrix.
pub fn eigenvalues(k: &ancf_core::CscMatrix) -> Vec<f64> {
    let d = k.to_dense();
    let n = d.len();
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| 0.5 * (d[i][j] + d[j][i]));
    let mut ev: Vec<f64> = m.symmetric_eigenvalues().iter().copied().collect();
    ev.sort_by(f64::total_cmp);
    ev
}

/// Least-squares slope of `ln err` against `ln h`: the observed order of convergence of a
/// refinement ladder (scikit-fem's `polyfit` of the log-log points).
pub fn fitted_order(h: &[f64], err: &[f64]) -> f64 {
    assert!(
        h.len() == err.len() && h.len() >= 2,
        "need two or more (h, error) pairs"
    );
    let (x, y): (Vec<f64>, Vec<f64>) = h.iter().zip(err).map(|(h, e)| (h.ln(), e.ln())).unzip();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = x.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

/// The hex8 2^3 box of side 2 with its interior node moved to (1.13, 0.91, 1.07): a mesh whose
/// elements are not parallelepipeds (the hourglass tests).
pub fn distorted_hex8_box() -> Mesh {
    let m = Mesh::box_mesh([2.0; 3], [2, 2, 2], ElementKind::Hex8, [0.0; 3]).unwrap();
    let mut nodes = m.nodes().to_vec();
    nodes[13] = [1.13, 0.91, 1.07];
    let conn: Vec<Vec<usize>> = (0..m.n_elements())
        .map(|e| m.element_nodes(e).to_vec())
        .collect();
    Mesh::new(ElementKind::Hex8, nodes, conn, None).unwrap()
}

/// scenes/sloshing_hex8.toml with its `hourglass*` lines replaced by `hourglass` (TOML lines
/// after `pressure_stabilization`), on `n^3` cells, shaken at `amplitude` (m, 3 rad/s) until
/// `t_end`, without VTU frames.
pub fn sloshing_hex8(n: usize, amplitude: f64, t_end: f64, hourglass: &str) -> String {
    let shipped = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/sloshing_hex8.toml"
    ))
    .unwrap();
    let lines: Vec<String> = shipped
        .lines()
        .filter(|l| !l.trim_start().starts_with("hourglass"))
        .map(|l| {
            let t = l.trim_start();
            if t.starts_with("cells") {
                format!("cells = [{n}, {n}, {n}]")
            } else if t.starts_with("t_end") {
                format!("t_end = {t_end:?}")
            } else if t.starts_with("vtu_every") {
                "vtu_every = 0".into()
            } else if t.starts_with("motion") {
                format!(
                    "motion = {{ x = {{ harmonic = {{ amplitude = {amplitude:?}, omega = 3.0 }} }} }}"
                )
            } else if t.starts_with("pressure_stabilization") {
                format!("{l}\n{hourglass}")
            } else {
                l.to_string()
            }
        })
        .collect();
    lines.join("\n")
}
