//! Slip walls carried by a body (a container on a rigid body, docs/design.md §9): bilinear rows
//! of the augmented system between mesh nodes and the body's axes.

use super::{Bilinear, MultibodySystem};
use crate::error::{AncfError, Result};

impl MultibodySystem<'_> {
    /// A slip wall carried by body `b` (its container moves with the body): at each node, whose
    /// position is the full coordinates `at..at + 3` (and, with `gradients`, whose gradients
    /// `r_Xj` follow at `at + 3 + 3 j`), `(r - x_b) . (A n_b) = d` and, for the reference tangents
    /// `t` of the wall, `(r_X t) . (A n_b) = 0` (the fluid's surface stays tangent to the wall):
    /// bilinear rows like Eq. 17's joints (`A n_b = sum_k n_b[k] u_k`), kept in the augmented
    /// system; their multipliers are the wall's normal forces and act on the body.
    /// `normal_b` is the wall's normal in the body's axes, `d` its offset from the body's origin.
    pub fn carry_wall(
        &mut self,
        b: usize,
        nodes: &[usize],
        gradients: bool,
        normal_b: [f64; 3],
        d: f64,
        tangents: [[f64; 3]; 2],
    ) -> Result<()> {
        self.check_body(b)?;
        let nm = self.n_mesh();
        if let Some(&at) = nodes
            .iter()
            .find(|&&at| at + if gradients { 12 } else { 3 } > nm)
        {
            return Err(AncfError::input(format!(
                "carried wall: coordinate {at} is not a mesh node's (the mesh has {nm})"
            )));
        }
        let o = self.body_offset(b);
        let axis = |k: usize| o + 3 + 3 * k;
        for &at in nodes {
            let mut pairs = Vec::new();
            for (k, &n) in normal_b.iter().enumerate() {
                if n != 0.0 {
                    pairs.push((at, axis(k), n));
                    pairs.push((o, axis(k), -n));
                }
            }
            self.joint_rows.push(Bilinear { pairs, rhs: d });
            if !gradients {
                continue;
            }
            for t in tangents {
                let mut pairs = Vec::new();
                for (j, &tj) in t.iter().enumerate() {
                    for (k, &n) in normal_b.iter().enumerate() {
                        if tj * n != 0.0 {
                            pairs.push((at + 3 + 3 * j, axis(k), tj * n));
                        }
                    }
                }
                if !pairs.is_empty() {
                    self.joint_rows.push(Bilinear { pairs, rhs: 0.0 });
                }
            }
        }
        Ok(())
    }

    /// The entries the carried walls' Hessians add between mesh and body coordinates (both
    /// ways: the stiffness pattern must hold them).
    pub(crate) fn coupling_entries(&self) -> Vec<(usize, usize)> {
        let nm = self.n_mesh();
        let mut out = Vec::new();
        for row in &self.joint_rows {
            for &(i, j, _) in row.pairs.iter().filter(|p| p.0 < nm || p.1 < nm) {
                for d in 0..3 {
                    out.push((i + d, j + d));
                    out.push((j + d, i + d));
                }
            }
        }
        out
    }
}
