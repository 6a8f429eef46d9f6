//! External loads: consistent nodal forces of surface tractions, point loads.
//!
//! A uniform traction `t` on the faces lying in a plane `X_axis = value` (in the reference
//! configuration) gives `Q_a = int_face N_a t dA` for every shape function a, including the
//! gradient functions: point loads on a 3D solid give a singular local displacement, the
//! consistent traction does not.

use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use nalgebra::Vector3;

/// Generalized forces of a traction field `t(X)` (force per reference area) on all element
/// faces whose nodes lie on the plane `X_axis = value`.
pub fn traction_forces(
    mesh: &Mesh,
    axis: usize,
    value: f64,
    traction: &dyn Fn([f64; 3]) -> [f64; 3],
) -> Result<Vec<f64>> {
    if axis > 2 {
        return Err(AncfError::input(format!(
            "plane axis must be 0, 1 or 2, got {axis}"
        )));
    }
    let el = mesh.element();
    let dpn = mesh.dofs_per_node();
    let e_o = mesh.reference_state();
    let mut out = vec![0.0; mesh.n_dofs()];
    let mut scale: f64 = 0.0;
    for x in mesh.nodes() {
        scale = scale.max(x[axis].abs());
    }
    let tol = 1e-9 * scale.max(1.0);
    let mut found = 0;
    for e in 0..mesh.n_elements() {
        let nodes = mesh.element_nodes(e);
        for face in el.faces() {
            let on = face
                .nodes
                .iter()
                .all(|&k| (e_o[nodes[k] * dpn + axis] - value).abs() <= tol);
            if !on {
                continue;
            }
            found += 1;
            for fp in face.points(5) {
                let sh = mesh.effective_shape(e, fp.xi, false);
                let jo = mesh.parameter_gradient(e, &sh, e_o);
                let da = (jo * Vector3::from(fp.t1))
                    .cross(&(jo * Vector3::from(fp.t2)))
                    .norm();
                let w = &fp.w;
                let xp = mesh.interpolate(e, &sh, e_o);
                let t = traction([xp[0], xp[1], xp[2]]);
                for a in 0..sh.nf {
                    let d = mesh.dof(e, a, 0);
                    for i in 0..3 {
                        out[d + i] += w * da * sh.n[a] * t[i];
                    }
                }
            }
        }
    }
    if found == 0 {
        return Err(AncfError::input(format!(
            "no element face lies on the plane X{} = {value}",
            axis + 1
        )));
    }
    Ok(out)
}

/// Nodes whose reference position lies on the plane `X_axis = value`.
pub fn nodes_on_plane(mesh: &Mesh, axis: usize, value: f64) -> Result<Vec<usize>> {
    if axis > 2 {
        return Err(AncfError::input(format!(
            "plane axis must be 0, 1 or 2, got {axis}"
        )));
    }
    let dpn = mesh.dofs_per_node();
    let e_o = mesh.reference_state();
    let scale = mesh
        .nodes()
        .iter()
        .map(|x| x[axis].abs())
        .fold(1.0, f64::max);
    let out: Vec<usize> = (0..mesh.n_nodes())
        .filter(|&n| (e_o[n * dpn + axis] - value).abs() <= 1e-9 * scale)
        .collect();
    if out.is_empty() {
        return Err(AncfError::input(format!(
            "no node lies on the plane X{} = {value}",
            axis + 1
        )));
    }
    Ok(out)
}
