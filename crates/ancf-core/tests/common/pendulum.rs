//! The paper's soft pendulum (Sections 2.1 and 5.2), shared by tests/dynamics.rs and
//! benches/dynamics.rs (`#[path = "..."] mod pendulum;`): two neo-Hookean bricks 2 x 0.2 x 0.2 m
//! (E 1.2 MPa, nu 0.3, rho 1500) whose root face X1 = 0 is carried by a prescribed rotation.
#![allow(dead_code)]

use ancf_core::constraint::Rotation;
use ancf_core::loads::nodes_on_plane;
use ancf_core::{Constraints, ElementKind, Mesh, Model, NeoHookean, Reduction};
use std::sync::Arc;

/// The two-brick bar and its model.
pub fn bar() -> (Arc<Mesh>, Model) {
    let mesh = Arc::new(
        Mesh::box_mesh([2.0, 0.2, 0.2], [2, 1, 1], ElementKind::Brick3843, [0.0; 3]).unwrap(),
    );
    let m = Model::new(
        mesh.clone(),
        Arc::new(NeoHookean::new(1.2e6, 0.3, 1500.0).unwrap()),
    )
    .unwrap();
    (mesh, m)
}

/// The nodes of the root face X1 = 0 moved by `rot` (each a prescribed point), with the
/// curvature conditions on every interface if `with_curvature`: the reduction.
pub fn driven(mesh: &Arc<Mesh>, rot: &Rotation, with_curvature: bool) -> Reduction {
    let mut c = Constraints::new(mesh.clone());
    for nd in nodes_on_plane(mesh, 0, 0.0).unwrap() {
        c.rotate_point(mesh.nodes()[nd], rot).unwrap();
    }
    if with_curvature {
        c.curvature_continuity_on_interfaces().unwrap();
    }
    c.reduce().unwrap()
}
