//! The kernels' benchmark state, shared by `benches/kernels.rs` and `examples/assembly_time.rs`
//! (`#[path = "..."] mod brick_state;`): a box of SVK bricks and a deformed state of it.

use ancf_core::{ElementKind, Mesh, Model, SaintVenantKirchhoff};
use std::sync::Arc;

pub fn deformed(m: &Model) -> Vec<f64> {
    // A smooth bending-plus-stretch field, so every element is strained.
    let mut e = m.mesh().reference_state().to_vec();
    for (i, v) in e.iter_mut().enumerate() {
        *v += 1e-3 * ((i as f64) * 0.37).sin();
    }
    e
}

pub fn model(cells: usize) -> Model {
    let mesh = Mesh::box_mesh(
        [1.0, 1.0, 1.0],
        [cells; 3],
        ElementKind::Brick3843,
        [0.0; 3],
    )
    .unwrap();
    Model::new(
        Arc::new(mesh),
        Arc::new(SaintVenantKirchhoff::new(1.2e6, 0.3, 1500.0).unwrap()),
    )
    .unwrap()
}
