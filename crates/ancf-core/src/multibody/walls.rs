//! Slip walls carried by a body (a container on a rigid body, docs/design.md §9): bilinear rows
//! of the augmented system between mesh nodes and the body's axes.

use super::{Bilinear, MultibodySystem};
use crate::error::{AncfError, Result};
use nalgebra::Vector3;

/// A carried wall's position row (`(r - x_b) . (A n_b) = d` at one node).
#[derive(Debug, Clone)]
pub(super) struct CarriedRow {
    /// The wall (the order of the [`MultibodySystem::carry_wall`] calls).
    wall: usize,
    /// The row's index in `joint_rows`.
    row: usize,
    /// The carrying body.
    body: usize,
    /// The wall's normal in the body's axes (zero for a gradient row: no net force).
    normal_b: [f64; 3],
}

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
        let wall = self.n_carried_walls;
        self.n_carried_walls += 1;
        for &at in nodes {
            self.carried.push(CarriedRow {
                wall,
                row: self.joint_rows.len(),
                body: b,
                normal_b,
            });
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
            let first_gradient_row = self.joint_rows.len();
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
            for row in first_gradient_row..self.joint_rows.len() {
                self.carried.push(CarriedRow {
                    wall,
                    row,
                    body: b,
                    normal_b: [0.0; 3],
                });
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

    /// Number of carried walls ([`MultibodySystem::carry_wall`] calls).
    pub fn n_carried_walls(&self) -> usize {
        self.n_carried_walls
    }

    /// The force on each carried wall by the mesh (N, world frame, in the order of the
    /// [`MultibodySystem::carry_wall`] calls) from the multipliers `lambda` of the augmented
    /// system at the full state `e`: the multiplier of a node's position row is the normal
    /// force there, along the wall's current normal `A n_b` (the equations hold `M e'' +
    /// Q_int - Q_ext + Phi_e^T lambda = 0` and `Phi_r = A n_b`, so the wall pushes the node
    /// with `-A n_b lambda` and the node the wall with `A n_b lambda`). A tank that rotates gets
    /// rotated normals. `lambda`: the rigidity rows of the free bodies, then the joint rows
    /// (the order of the bilinear rows).
    pub fn carried_wall_forces(&self, lambda: &[f64], e: &[f64]) -> Vec<[f64; 3]> {
        let n_rigid = 6 * self.fixed.iter().filter(|f| !**f).count();
        let mut out = vec![[0.0; 3]; self.n_carried_walls];
        for c in &self.carried {
            let o = self.body_offset(c.body) + 3;
            let mut n = Vector3::zeros();
            for (k, &nk) in c.normal_b.iter().enumerate() {
                n += nk * Vector3::new(e[o + 3 * k], e[o + 3 * k + 1], e[o + 3 * k + 2]);
            }
            let l = lambda[n_rigid + c.row];
            for i in 0..3 {
                out[c.wall][i] += l * n[i];
            }
        }
        out
    }

    /// The power the carried walls' constraint forces deliver to the mesh (W): `-sum lambda_r
    /// (Phi_r)_e' e'` over the carried rows' mesh entries (their work is the `wall_work`
    /// column of a body-carried container).
    pub fn carried_wall_power(&self, lambda: &[f64], e: &[f64], ev: &[f64]) -> f64 {
        let n_rigid = 6 * self.fixed.iter().filter(|f| !**f).count();
        let nm = self.n_mesh();
        self.carried
            .iter()
            .map(|c| {
                let row = self.joint_rows[c.row].row(e);
                let rate: f64 = row
                    .iter()
                    .filter(|p| p.0 < nm)
                    .map(|&(i, v)| v * ev[i])
                    .sum();
                -lambda[n_rigid + c.row] * rate
            })
            .sum()
    }
}
