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
//! `R` is the flexible system's reaction (`dynamics::Reactions`: the system's own loads, the
//! same `Q_ext(t)` its residual subtracts, force scale included, and its equations of motion);
//! this module only sums it over the walls and integrates the walls' work.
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
use crate::dynamics::{DynamicOptions, Reactions};
use crate::error::Result;
use crate::model::Model;
use crate::multibody::AugmentedSystem;
use crate::reduce::Reduction;

/// The state the forces and the wall work need between steps.
pub struct WallForces<'a> {
    walls: &'a [Wall],
    /// The reduction whose `e_p(t)` holds the walls' prescribed motion (None: no wall work).
    reduction: Option<&'a Reduction>,
    /// The system's reactions: its loads, its mass and, for the mesh alone, its equations of
    /// motion (None without walls).
    reactions: Option<Reactions<'a>>,
    /// `(t, M e')` at the last two recorded states (the newest last; the work integral's step
    /// and, without the equations of motion, the difference), and `M e''` of the difference
    /// (from the equations of motion it is solved for when a row asks, [`WallForces::evaluate`]:
    /// a solve with `M_q` and two mass products that steps between rows do not need).
    previous: Vec<(f64, Vec<f64>)>,
    m_accel: Vec<f64>,
    /// `Q_int(e, e') - Q_ext` at the last recorded state.
    q_net: Vec<f64>,
    /// The boundary term at t = 0, the integrand at the last state, and the integral so far.
    work: Option<(f64, f64, f64)>,
    work_now: f64,
    /// A container carried by a body: the augmented system whose multipliers are the walls'
    /// forces, and the forces at the last recorded state.
    carried: Option<(AugmentedSystem<'a, 'a>, Vec<[f64; 3]>)>,
}

impl<'a> WallForces<'a> {
    /// The force and work bookkeeping for `walls` of `model` reduced by `red`, reading the
    /// reactions of the flexible system with the loads of `o` (nothing is assembled without
    /// walls). `equations`: the accelerations from the reduced equations of motion (the mesh
    /// alone: they are then `B^T R = 0` alone, with `M_q` factorized here once); else (bodies
    /// and joints) from the difference of the velocities. The walls' work is integrated when
    /// `red` prescribes a motion.
    pub fn new(
        model: &'a Model,
        walls: &'a [Wall],
        red: &'a Reduction,
        o: &'a DynamicOptions,
        equations: bool,
    ) -> Result<Self> {
        let n = model.n_dofs();
        let reactions = match walls.is_empty() {
            true => None,
            false => Some(Reactions::new(model, red, o, equations)?),
        };
        Ok(Self {
            walls,
            reduction: red.is_rheonomic().then_some(red),
            reactions,
            previous: Vec::new(),
            m_accel: vec![0.0; n],
            q_net: vec![0.0; n],
            work: None,
            work_now: 0.0,
            carried: None,
        })
    }

    /// The walls are carried by a body of `aug`'s system (`[container] body`): their forces
    /// are the multipliers of their rows (the equations of motion solved for the accelerations
    /// and multipliers at each recorded state, [`AugmentedSystem::multipliers`]), along the
    /// walls' current normals, and their work the integral of the power of those forces on the
    /// mesh (trapezoidal over the accepted steps).
    pub fn carried_by(&mut self, aug: AugmentedSystem<'a, 'a>) {
        let n = aug.system().n_carried_walls();
        self.carried = Some((aug, vec![[0.0; 3]; n]));
    }

    /// Record an accepted step's state (every step, so the difference spans one step and the
    /// work integral sees every step).
    pub fn step(&mut self, t: f64, e: &[f64], ev: &[f64]) -> Result<()> {
        if let Some((aug, forces)) = &mut self.carried {
            let lambda = aug.multipliers(e, ev, t)?;
            let sys = aug.system();
            *forces = sys.carried_wall_forces(&lambda, e);
            let power = sys.carried_wall_power(&lambda, e, ev);
            let h = self.previous.last().map_or(0.0, |(t0, _)| t - t0);
            let (last, integral) = match self.work {
                None => (power, 0.0),
                Some((_, last, integral)) => (power, integral + 0.5 * h * (power + last)),
            };
            self.work = Some((0.0, last, integral));
            self.work_now = integral;
            // (the time in the history a checkpoint keeps; no inertia is differenced here)
            self.previous = vec![(t, vec![0.0; self.m_accel.len()])];
            return Ok(());
        }
        let Some(reactions) = &self.reactions else {
            return Ok(());
        };
        let n = self.m_accel.len();
        // M e' once per step: both work terms (and the difference's inertia)
        let mv = reactions.mass().mul(&ev[..n]);
        let h = self.previous.last().map_or(0.0, |(t0, _)| t - t0);
        self.q_net = reactions.net_forces(t, e, ev)?;
        if reactions.has_equations() {
            // M e'' from the equations of motion: at evaluate, for the rows only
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
        if let Some((_, forces)) = &self.carried {
            for f in forces {
                out.extend_from_slice(f);
            }
            out.push(self.work_now);
            return Ok(());
        }
        let solved;
        let m_accel = match &self.reactions {
            Some(re) if re.has_equations() => {
                let t = self.previous.last().map_or(0.0, |p| p.0);
                solved = re
                    .inertia(t, &self.q_net)?
                    .expect("the equations of motion");
                &solved
            }
            _ => &self.m_accel,
        };
        let r: Vec<f64> = m_accel
            .iter()
            .zip(&self.q_net)
            .map(|(a, q)| a + q)
            .collect();
        for w in self.walls {
            // a slip wall pushes only along its normal; the residual's tangential components at
            // a node on an edge of the tank are the other wall's normal force, not this one's
            let (dpn, off) = (
                model.part(w.part).mesh().dofs_per_node(),
                model.part_dofs(w.part).start,
            );
            let mut f = [0.0; 3];
            for &node in &w.nodes {
                f[w.axis] -= r[off + node * dpn + w.axis];
            }
            out.extend_from_slice(&f);
        }
        out.push(self.work_now);
        Ok(())
    }
}
