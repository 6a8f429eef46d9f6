//! Container wall reaction forces (issue 10 item 3), from the residual of the unconstrained
//! equations of motion at the constrained coordinates.
//!
//! The reduced equations hold `T^T R = 0` with `R = M e'' + Q_int(e, e') - Q_ext`; what is left
//! in `R` at a wall's normal position coordinates is the constraint force the wall exerts on the
//! fluid. The reported force is the one ON the wall BY the fluid, `-R` summed over the wall's
//! nodes' position coordinates along the wall's normal (so a fluid at rest on the bottom gives
//! `fz = -m g`, downward). A slip wall is frictionless: the two tangential columns are zero.
//! Summing position coordinates gives the net force because the position shape functions of
//! ANCF elements sum to one (a translation moves only the position coordinates).
//! The acceleration is the backward difference of the velocities of two accepted steps
//! (`(e'_n - e'_{n-1}) / (t_n - t_{n-1})`, first order in time); the row at t = 0 takes
//! `e'' = 0`.

use super::build::Wall;
use crate::error::Result;
use crate::model::Model;

/// The state the forces need between steps.
pub struct WallForces<'a> {
    walls: &'a [Wall],
    /// Gravity and the loads (n_dofs of the mesh).
    q_ext: Vec<f64>,
    previous: Option<(f64, Vec<f64>)>,
    accel: Vec<f64>,
}

impl<'a> WallForces<'a> {
    pub fn new(
        model: &Model,
        walls: &'a [Wall],
        gravity: Option<[f64; 3]>,
        forces: Option<&[f64]>,
    ) -> Self {
        let n = model.mesh().n_dofs();
        let mut q_ext = gravity.map_or(vec![0.0; n], |g| model.gravity_forces(g));
        if let Some(f) = forces {
            for (q, f) in q_ext.iter_mut().zip(f) {
                *q += f;
            }
        }
        Self {
            walls,
            q_ext,
            previous: None,
            accel: vec![0.0; n],
        }
    }

    /// Record an accepted step's velocity (every step, so the difference spans one step).
    pub fn step(&mut self, t: f64, ev: &[f64]) {
        let n = self.accel.len();
        if let Some((t0, v0)) = &self.previous {
            let h = t - t0;
            if h > 0.0 {
                for ((a, v), v0) in self.accel.iter_mut().zip(&ev[..n]).zip(v0) {
                    *a = (v - v0) / h;
                }
            }
        }
        match &mut self.previous {
            Some((t0, v0)) => {
                *t0 = t;
                v0.copy_from_slice(&ev[..n]);
            }
            None => self.previous = Some((t, ev[..n].to_vec())),
        }
    }

    /// Append `fx, fy, fz` per wall (N) at the state `e, e'`.
    pub fn evaluate(&self, model: &Model, e: &[f64], ev: &[f64], out: &mut Vec<f64>) -> Result<()> {
        if self.walls.is_empty() {
            return Ok(());
        }
        let n = self.accel.len();
        let mut r = model.mass_matrix().mul_vec(&self.accel);
        let q = model.internal_forces_with_velocity(&e[..n], Some(&ev[..n]))?;
        for ((r, q), f) in r.iter_mut().zip(q).zip(&self.q_ext) {
            *r += q - f;
        }
        let dpn = model.mesh().dofs_per_node();
        for w in self.walls {
            // a slip wall pushes only along its normal; the residual's tangential components at
            // a node on an edge of the tank are the other wall's normal force, not this one's
            let mut f = [0.0; 3];
            for &node in &w.nodes {
                f[w.axis] -= r[node * dpn + w.axis];
            }
            out.extend_from_slice(&f);
        }
        Ok(())
    }
}
