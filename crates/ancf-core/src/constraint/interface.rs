//! Interface jumps of the gradient matrix between two elements (the paper's `delta r_xj`).

use crate::element::FaceShape;
use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use nalgebra::Matrix3;

/// `F_a(X) - F_b(X)` at the reference point X (located in each element).
pub fn interface_jump(
    mesh: &Mesh,
    ea: usize,
    eb: usize,
    x: [f64; 3],
    state: &[f64],
) -> Result<Matrix3<f64>> {
    let xa = mesh.locate_in(ea, x)?;
    let xb = mesh.locate_in(eb, x)?;
    let (_, fa) = mesh.evaluate(ea, xa, state)?;
    let (_, fb) = mesh.evaluate(eb, xb, state)?;
    Ok(fa - fb)
}

/// Reference points of an `n x n` grid (quadrilateral faces) or a triangular grid with n points
/// per edge on the face shared by elements a and b.
pub fn common_face_points(mesh: &Mesh, ea: usize, eb: usize, n: usize) -> Result<Vec<[f64; 3]>> {
    mesh.check_element(ea)?;
    mesh.check_element(eb)?;
    if n < 2 {
        return Err(AncfError::input(
            "the face grid needs n >= 2 points per direction",
        ));
    }
    let na = mesh.element_nodes(ea);
    let nb = mesh.element_nodes(eb);
    let el = mesh.element();
    let face = el
        .faces()
        .iter()
        .find(|f| f.nodes.iter().all(|&k| nb.contains(&na[k])))
        .ok_or_else(|| AncfError::input(format!("elements {ea} and {eb} share no face")))?;
    let mut params = Vec::new();
    let s = |i: usize| i as f64 / (n - 1) as f64;
    match face.shape {
        FaceShape::Quad { axis, value } => {
            let free: Vec<usize> = (0..3).filter(|&d| d != axis).collect();
            for j in 0..n {
                for i in 0..n {
                    let mut xi = [0.0; 3];
                    xi[axis] = value;
                    xi[free[0]] = s(i);
                    xi[free[1]] = s(j);
                    params.push(xi);
                }
            }
        }
        FaceShape::Triangle(c) => {
            for j in 0..n {
                for i in 0..n - j {
                    let (u, v) = (s(i), s(j));
                    params.push(std::array::from_fn(|d| {
                        c[0][d] + u * (c[1][d] - c[0][d]) + v * (c[2][d] - c[0][d])
                    }));
                }
            }
        }
    }
    let eo = mesh.reference_state();
    Ok(params
        .into_iter()
        .map(|xi| {
            let sh = mesh.effective_shape(ea, xi, false);
            let r = mesh.interpolate(ea, &sh, eo);
            [r[0], r[1], r[2]]
        })
        .collect())
}

/// Entrywise maximum of `|F_a - F_b|` over a grid of the common face: column j is the jump of
/// `r_Xj`.
pub fn max_interface_jump(
    mesh: &Mesh,
    ea: usize,
    eb: usize,
    state: &[f64],
    n: usize,
) -> Result<Matrix3<f64>> {
    let mut out: Matrix3<f64> = Matrix3::zeros();
    for x in common_face_points(mesh, ea, eb, n)? {
        let d = interface_jump(mesh, ea, eb, x, state)?;
        out = out.zip_map(&d, |m: f64, v: f64| m.max(v.abs()));
    }
    Ok(out)
}
