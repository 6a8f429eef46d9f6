//! Container wall reaction forces (issue 10 item 3), from the residual of the unconstrained
//! equations of motion at the constrained coordinates, and the work the moving walls do.
//!
//! The reduced equations hold `B^T R = 0` with `R = M e'' + Q_int(e, e') - Q_ext`; what is left
//! in `R` at a wall's normal position coordinates is the constraint force the wall exerts on the
//! fluid. The reported force is the one ON the wall BY the fluid, `-R` summed over the wall's
//! nodes' position coordinates along the wall's normal (so a fluid at rest on the bottom gives
//! `fz = -m g`, downward). A slip wall is frictionless: the two tangential columns are zero.
//! Summing position coordinates gives the net force because the position shape functions of
//! ANCF elements sum to one (a translation moves only the position coordinates).
//! The acceleration is the one the equations of motion give at the recorded state (issue 21):
//! `M_q q'' = -B^T (Q_int(e, e') - Q_ext + M e_p''(t))`, `e'' = B q'' + e_p''(t)` (M_q
//! factorized once per run), which is the implicit integrator's own `q''` (generalized-alpha
//! solves for the accelerations that satisfy equilibrium at t_n) up to its Newton tolerance, and
//! the same at t = 0. The force then has the accuracy of the state: second order in time (it
//! was the backward difference `(e'_n - e'_{n-1}) / h`, first order, until issue 21). With
//! bodies and joints the equations hold multipliers the walls do not see: there the acceleration
//! is the three-point backward difference of the velocities (second order on any step
//! sequence; the first step takes the two-point one, the row at t = 0 `e'' = 0`).
//!
//! **Wall work** (column `wall_work`, J): the power of the constraint forces is `R . e'`, and
//! with `e' = B q' + e_p'(t)` and `B^T R = 0` it is `R . e_p'(t)`: only the prescribed
//! (rheonomic) velocities of the walls work. To avoid the first-order acceleration, the inertia
//! part is integrated by parts,
//! ```text
//! W(t) = [e'^T M e_p']_0^t + int_0^t ( (Q_int - Q_ext) . e_p' - e'^T M e_p'' ) dt
//! ```
//! (trapezoidal rule over the accepted steps, second order). The energy balance of a run in a
//! moving tank is then `kinetic + strain_energy - external_work + dissipated - wall_work =
//! kinetic(0) + strain_energy(0)`, up to the scheme's numerical dissipation (`external_work`
//! keeps its meaning: gravity and loads only).

use super::build::Wall;
use crate::error::Result;
use crate::model::Model;
use crate::reduce::Reduction;
use crate::sparse::{CscMatrix, SparseLu};

/// The accelerations from the equations of motion: the reduction and the factorized `M_q`.
struct Equations<'a> {
    red: &'a Reduction,
    mq: SparseLu,
}

/// The state the forces and the wall work need between steps.
pub struct WallForces<'a> {
    walls: &'a [Wall],
    /// The reduction whose `e_p(t)` holds the walls' prescribed motion (None: no wall work).
    reduction: Option<&'a Reduction>,
    /// Gravity and the loads (n_dofs of the mesh).
    q_ext: Vec<f64>,
    /// The mass matrix without its stored zeros (empty without walls).
    mass: Option<CscMatrix>,
    /// Where `e''` comes from: the equations of motion (None: the difference of the velocities).
    equations: Option<Equations<'a>>,
    /// `(t, M e')` at the last two recorded states (the newest last; the work integral's step
    /// and, without `equations`, the difference), and `M e''`.
    previous: Vec<(f64, Vec<f64>)>,
    m_accel: Vec<f64>,
    /// `Q_int(e, e') - Q_ext` at the last recorded state.
    q_net: Vec<f64>,
    /// The boundary term at t = 0, the integrand at the last state, and the integral so far.
    work: Option<(f64, f64, f64)>,
    work_now: f64,
}

impl<'a> WallForces<'a> {
    /// The force and work bookkeeping for `walls` of `model`, with the external loads of the run
    /// that the residual subtracts (`gravity`, m/s^2, and the generalized `forces`, length
    /// `n_dofs` of the mesh). The wall work is only integrated after
    /// [`WallForces::with_reduction`].
    pub fn new(
        model: &Model,
        walls: &'a [Wall],
        gravity: Option<[f64; 3]>,
        forces: Option<&[f64]>,
    ) -> Self {
        let n = model.mesh().n_dofs();
        // the external forces enter only the walls' balance: none to assemble without walls
        let mut q_ext = match gravity {
            Some(g) if !walls.is_empty() => model.gravity_forces(g),
            _ => vec![0.0; n],
        };
        if let Some(f) = forces {
            for (q, f) in q_ext.iter_mut().zip(f) {
                *q += f;
            }
        }
        Self {
            walls,
            reduction: None,
            q_ext,
            mass: (!walls.is_empty()).then(|| model.mass_matrix().compact()),
            equations: None,
            previous: Vec::new(),
            m_accel: vec![0.0; n],
            q_net: vec![0.0; n],
            work: None,
            work_now: 0.0,
        }
    }

    /// Integrate the walls' work with the prescribed motion `e_p(t)` of `red`.
    pub fn with_reduction(mut self, red: &'a Reduction) -> Self {
        if red.is_rheonomic() {
            self.reduction = Some(red);
        }
        self
    }

    /// Take the accelerations from the equations of motion of the flexible system reduced by
    /// `red` (no bodies, no joints: the reduced equations are then `B^T R = 0` alone), with its
    /// mass matrix factorized here once (nothing without walls).
    pub fn with_equations_of_motion(mut self, model: &Model, red: &'a Reduction) -> Result<Self> {
        if self.mass.is_some() && red.n_reduced > 0 {
            let m = red.reduce_matrix(model.mass_matrix());
            let mut mq = SparseLu::new_symmetric(&m)?;
            mq.factorize(&m)?;
            self.equations = Some(Equations { red, mq });
        }
        Ok(self)
    }

    /// Record an accepted step's state (every step, so the difference spans one step and the
    /// work integral sees every step).
    pub fn step(&mut self, model: &Model, t: f64, e: &[f64], ev: &[f64]) -> Result<()> {
        let Some(mass) = &self.mass else {
            return Ok(());
        };
        let n = self.m_accel.len();
        // M e' once per step: both work terms (and the difference's inertia)
        let mv = mass.mul_vec_symmetric(&ev[..n]);
        let h = self.previous.last().map_or(0.0, |(t0, _)| t - t0);
        let q = model.internal_forces_with_velocity(&e[..n], Some(&ev[..n]))?;
        for ((r, q), f) in self.q_net.iter_mut().zip(q).zip(&self.q_ext) {
            *r = q - f;
        }
        if let Some(eq) = &self.equations {
            // M_q q'' = -B^T (Q_int - Q_ext + M e_p''), M e'' = M (B q'' + e_p'')
            let ep2 = eq.red.e_p(t, 2);
            let mut rhs = self.q_net.clone();
            if eq.red.is_rheonomic() {
                for (r, m) in rhs.iter_mut().zip(mass.mul_vec_symmetric(&ep2[..n])) {
                    *r += m;
                }
            }
            let mut qa: Vec<f64> = eq.red.reduce_vector(&rhs).iter().map(|x| -x).collect();
            eq.mq.solve_in_place(&mut qa)?;
            let mut acc = eq.red.b.mul_vec(&qa);
            for (a, p) in acc.iter_mut().zip(&ep2) {
                *a += p;
            }
            self.m_accel = mass.mul_vec_symmetric(&acc[..n]);
        } else if let Some((t1, mv1)) = self.previous.last().filter(|_| h > 0.0) {
            let h1 = t - t1;
            match self.previous.first().filter(|(t2, _)| t1 - t2 > 0.0) {
                // three points: the derivative at t of the parabola through them
                Some((t2, mv2)) if self.previous.len() == 2 => {
                    let h2 = t1 - t2;
                    let c0 = (2.0 * h1 + h2) / (h1 * (h1 + h2));
                    let c1 = -(h1 + h2) / (h1 * h2);
                    let c2 = h1 / (h2 * (h1 + h2));
                    for (((a, v), v1), v2) in self.m_accel.iter_mut().zip(&mv).zip(mv1).zip(mv2) {
                        *a = c0 * v + c1 * v1 + c2 * v2;
                    }
                }
                _ => {
                    for ((a, v), v1) in self.m_accel.iter_mut().zip(&mv).zip(mv1) {
                        *a = (v - v1) / h1;
                    }
                }
            }
        }
        if let Some(red) = self.reduction {
            let (ep1, ep2) = (red.e_p(t, 1), red.e_p(t, 2));
            let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
            // (M symmetric: e'^T M e_p' = (M e') . e_p')
            let boundary = dot(&mv, &ep1[..n]);
            let integrand = dot(&self.q_net, &ep1[..n]) - dot(&mv, &ep2[..n]);
            let (b0, integral) = match self.work {
                None => (boundary, 0.0),
                Some((b0, last, integral)) => (b0, integral + 0.5 * h * (integrand + last)),
            };
            self.work = Some((b0, integrand, integral));
            self.work_now = boundary - b0 + integral;
        }
        if self.previous.len() == 2 {
            self.previous.remove(0);
        }
        self.previous.push((t, mv));
        Ok(())
    }

    /// The history a checkpoint keeps ([`crate::checkpoint::WallState`]).
    pub fn save(&self) -> crate::checkpoint::WallState {
        crate::checkpoint::WallState {
            previous: self.previous.clone(),
            m_accel: self.m_accel.clone(),
            q_net: self.q_net.clone(),
            work: self.work,
            work_now: self.work_now,
        }
    }

    /// Continue from a saved history (its vectors must have the mesh's coordinates).
    pub fn restore(&mut self, s: &crate::checkpoint::WallState) -> Result<()> {
        let n = self.m_accel.len();
        if s.m_accel.len() != n || s.q_net.len() != n || s.previous.iter().any(|p| p.1.len() != n) {
            return Err(crate::error::AncfError::Input(format!(
                "the checkpoint's wall history does not have the mesh's {n} coordinates"
            )));
        }
        self.previous = s.previous.clone();
        self.m_accel = s.m_accel.clone();
        self.q_net = s.q_net.clone();
        self.work = s.work;
        self.work_now = s.work_now;
        Ok(())
    }

    /// Append `fx, fy, fz` per wall (N) and the wall work (J) at the state last given to
    /// [`WallForces::step`] (nothing without walls).
    pub fn evaluate(&self, model: &Model, out: &mut Vec<f64>) -> Result<()> {
        if self.walls.is_empty() {
            return Ok(());
        }
        let r: Vec<f64> = self
            .m_accel
            .iter()
            .zip(&self.q_net)
            .map(|(a, q)| a + q)
            .collect();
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
        out.push(self.work_now);
        Ok(())
    }
}
