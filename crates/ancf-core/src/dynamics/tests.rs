//! The flexible system's reduced inertia: `B^T f + M_q q''` by either product.

use super::*;
use crate::loads::nodes_on_plane;
use crate::{Constraints, ElementKind, Mesh, SaintVenantKirchhoff, TimeFunction};
use std::sync::Arc;

/// `reduce_with_inertia` against `B^T f + (B^T M B) q''` formed from the reduced matrix, and
/// which product the system took (`expanded`: through the full mass).
fn check(kind: ElementKind, constrain: impl Fn(&Mesh, &mut Constraints), expanded: bool) {
    let mesh = Arc::new(Mesh::box_mesh([1.0, 0.5, 0.5], [2, 2, 2], kind, [0.0; 3]).unwrap());
    let law = Arc::new(SaintVenantKirchhoff::new(1.2e6, 0.3, 1500.0).unwrap());
    let model = Model::new(mesh.clone(), law).unwrap();
    let mut c = Constraints::new(mesh.clone());
    constrain(&mesh, &mut c);
    let red = c.reduce().unwrap();
    let o = DynamicOptions::default();
    let sys = FlexibleSystem::new(&model, &red, mesh.reference_state(), &o).unwrap();
    assert_eq!(
        sys.mq_mul.is_none(),
        expanded,
        "{kind:?}: the product taken"
    );
    let f: Vec<f64> = (0..red.n_full).map(|i| (i as f64 * 0.7).sin()).collect();
    let acc: Vec<f64> = (0..red.n_reduced)
        .map(|i| 1e3 * (i as f64 * 0.3).cos())
        .collect();
    let mq = red.reduce_matrix(model.mass_matrix());
    let want: Vec<f64> = red
        .reduce_vector(&f)
        .iter()
        .zip(mq.mul_vec(&acc))
        .map(|(a, b)| a + b)
        .collect();
    let got = sys.reduce_with_inertia(&f, &acc);
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let err = want
        .iter()
        .zip(&got)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(err <= 1e-13 * scale, "{kind:?}: {err:e} of {scale:e}");
}

/// A fixed slip plane with `normal` through the nodes at `X[axis] = 0`.
fn slip(axis: usize, normal: [f64; 3]) -> impl Fn(&Mesh, &mut Constraints) {
    move |m, c| {
        let nodes = nodes_on_plane(m, axis, 0.0).unwrap();
        c.slip_plane(&nodes, normal, TimeFunction::Constant(0.0))
            .unwrap();
    }
}

#[test]
fn the_reduced_inertia_is_b_t_m_b_by_either_product() {
    for kind in [
        ElementKind::Brick3843,
        ElementKind::TetAncf,
        ElementKind::Tet4,
        ElementKind::Hex8,
    ] {
        // a clamp drops whole nodes: M_q keeps S (x) I_3, its own product
        check(kind, |_, c| drop(c.clamp_plane(0, 0.0).unwrap()), false);
        // a slip wall drops the normal components, an oblique one mixes them: through M
        check(kind, slip(2, [0.0, 0.0, 1.0]), true);
        check(kind, slip(0, [1.0, 1.0, 0.0]), true);
    }
}
