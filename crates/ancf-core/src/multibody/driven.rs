//! Bodies held by linear rows: a body driven in translation ([`MultibodySystem::drive_body`])
//! and a body welded to a material point of a mesh ([`MultibodySystem::weld_to_mesh`]), both
//! eliminated in preprocessing.

use super::MultibodySystem;
use crate::constraint::{ConstraintRow, TimeFunction};
use crate::error::{AncfError, Result};

impl MultibodySystem<'_> {
    /// A body driven in translation with its orientation held: `x_b(t) = x_b0 + d(t)` (`d` the
    /// three axes' displacements, `d(0)` should be 0 for a start at the body's pose: the rows
    /// hold `x_b0 + d(t)` whatever `d(0)` is) and `u_k = u_k0` (the initial axes). Returns the 12
    /// linear rows (rheonomic on the position: eliminated in preprocessing, `e = B q +
    /// e_p(t)`); like [`Self::fix_body`] its rigidity rows leave the augmented system.
    pub fn drive_body(&mut self, b: usize, d: &[TimeFunction; 3]) -> Result<Vec<ConstraintRow>> {
        for (i, f) in d.iter().enumerate() {
            f.validate()
                .map_err(|e| AncfError::input(format!("body {b} motion, axis {}: {e}", i + 1)))?;
        }
        let mut rows = self.fix_body(b)?;
        for (i, row) in rows.iter_mut().take(3).enumerate() {
            row.name = format!("driven body {b}: position {}", i + 1);
            row.rhs_fn = Some(d[i].clone());
        }
        for row in rows.iter_mut().skip(3) {
            row.name = row.name.replace("fixed joint body", "driven body");
        }
        Ok(rows)
    }

    /// A fixed joint between body `b` and the material point X of `element` of part `part`
    /// (the body welded to the mesh): `x_b + A s = r(X)` (3 rows) and `u_k = sum_j A0_jk r_Xj(X)`
    /// (9 rows: the body's axes follow the mesh's gradients at X, which are the identity in
    /// the reference state, so `u_k = r_X e_k` for a body starting with `A0 = I`), all linear
    /// in the body's and the element's coordinates (eliminated in preprocessing). The mesh's
    /// gradient is orthonormal only up to the strain at X, so the body then rotates and
    /// stretches with it (exact rigidity would make the rows nonlinear); its rigidity rows
    /// leave the augmented system. Position-only kinds (hex8, tet4) have no gradient
    /// coordinates: refused.
    pub fn weld_to_mesh(
        &mut self,
        b: usize,
        s: [f64; 3],
        part: usize,
        element: usize,
        x: [f64; 3],
    ) -> Result<Vec<ConstraintRow>> {
        let mut rows = self.spherical_in_part(b, s, part, element, x)?;
        if self.fixed[b] {
            return Err(AncfError::input(format!(
                "body {b} is already fixed (to the ground, to another body or to the mesh)"
            )));
        }
        let mesh = self.model.part(part).mesh();
        if mesh.dofs_per_node() != 12 {
            return Err(AncfError::input(format!(
                "a fixed joint to the mesh needs gradient coordinates (the body's axes follow                  r_X at the point); {} elements have positions only: use a spherical joint",
                mesh.kind().name()
            )));
        }
        let off = self.model.part_dofs(part).start;
        let xi = mesh.locate_in(element, x)?;
        let sh = mesh.effective_shape(element, xi, false);
        let jo = mesh.parameter_gradient(element, &sh, mesh.reference_state());
        let joi = crate::kinematics::reference_inverse(&jo, || {
            format!("element {element} at X = {x:?}")
        })?;
        // dN_a/dX_j = sum_p dN_a/dxi_p (J_o^-1)_pj
        let dn: Vec<[f64; 3]> = (0..sh.nf)
            .map(|a| {
                let mut g = [0.0; 3];
                for (j, gj) in g.iter_mut().enumerate() {
                    *gj = (0..3).map(|p| sh.d1[a][p] * joi[(p, j)]).sum();
                }
                g
            })
            .collect();
        let a0 = self.bodies[b].orientation;
        let o = self.body_offset(b);
        for r in rows.iter_mut() {
            r.name = r.name.replace("spherical joint", "fixed joint");
        }
        for k in 0..3 {
            for i in 0..3 {
                let mut acc = std::collections::BTreeMap::new();
                for (a, g) in dn.iter().enumerate() {
                    let c: f64 = (0..3).map(|j| a0[(j, k)] * g[j]).sum();
                    if c.abs() > 1e-15 {
                        *acc.entry(off + mesh.dof(element, a, i)).or_insert(0.0) -= c;
                    }
                }
                let mut entries = vec![(o + 3 + 3 * k + i, 1.0)];
                entries.extend(acc);
                rows.push(ConstraintRow {
                    name: format!(
                        "fixed joint body {b} / element {element} at X = {x:?}: axis u{}                          component {}",
                        k + 1,
                        i + 1
                    ),
                    entries,
                    rhs: 0.0,
                    rhs_fn: None,
                });
            }
        }
        self.fixed[b] = true;
        Ok(rows)
    }
}
