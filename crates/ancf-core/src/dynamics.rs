//! Implicit time integration of the (reduced) equations of motion by the generalized-alpha
//! method (Chung & Hulbert 1993, in the Arnold & Bruels form), Newton on the sparse system.
//!
//! Linear constraints are eliminated: `e = B q + e_p(t)`, so with the constant mass matrix M
//! ```text
//! M_q q'' + B^T ( Q_int(e, e') + M e_p''(t) - Q_ext ) = 0,    M_q = B^T M B
//! ```
//! The scheme, with the acceleration-like variable a and the spectral radius at infinity rho:
//! `alpha_m = (2 rho - 1)/(rho + 1)`, `alpha_f = rho/(rho + 1)`, `gamma = 1/2 + alpha_f - alpha_m`,
//! `beta = (gamma + 1/2)^2 / 4`;
//! `(1 - alpha_m) a1 + alpha_m a0 = (1 - alpha_f) q''1 + alpha_f q''0`,
//! `q1 = q0 + h v0 + h^2 (1/2 - beta) a0 + h^2 beta a1`, `v1 = v0 + h (1 - gamma) a0 + h gamma a1`,
//! and equilibrium at t1. Newton on q''1 has the iteration matrix `H = c_M M + c_C C + c_K K`
//! (reduced), `c_M = 1`, `c_K = h^2 beta (1 - alpha_f)/(1 - alpha_m)`,
//! `c_C = h gamma (1 - alpha_f)/(1 - alpha_m)`; its pattern is fixed, so the symbolic LU is done
//! once. Second order for any rho in [0, 1]; rho = 1 is the trapezoidal rule (no numerical
//! damping), smaller rho damps the high frequencies.
//!
//! The run starts from consistent accelerations (the equations solved at t = 0): starting from
//! zero accelerations leaves a first-order error no later step removes. A step whose Newton
//! fails is rejected and retried with half the step (down to `min_dt`), then the step grows back.

use crate::error::{AncfError, Result};
use crate::model::Model;
use crate::reduce::Reduction;
use crate::sparse::{CscMatrix, SparseLu};
use std::time::Instant;

/// Settings of a dynamic run.
#[derive(Debug, Clone)]
pub struct DynamicOptions {
    pub dt: f64,
    pub t_end: f64,
    /// Spectral radius at infinite frequency, in [0, 1].
    pub rho_inf: f64,
    pub max_iterations: usize,
    /// Newton converges when the correction of q is below `tol * (1 + max|q|)`.
    pub tolerance: f64,
    /// Smallest step the rejection may reach.
    pub min_dt: f64,
    pub gravity: Option<[f64; 3]>,
    /// Generalized external forces (n_full), multiplied by `force_scale(t)` if given.
    pub forces: Option<Vec<f64>>,
    pub force_scale: Option<crate::constraint::TimeFunction>,
    /// Keep the factorized iteration matrix across iterations and steps (modified Newton) while
    /// the corrections shrink fast enough; refactorize when they do not, or the step changes.
    pub reuse_jacobian: bool,
}

impl DynamicOptions {
    /// dt positive, t_end non-negative (both finite), rho_inf in [0, 1].
    pub fn validate(&self) -> Result<()> {
        if !(self.dt > 0.0 && self.dt.is_finite()) || !(self.t_end >= 0.0 && self.t_end.is_finite())
        {
            return Err(AncfError::input(format!(
                "dt must be positive and t_end non-negative, got dt = {}, t_end = {}",
                self.dt, self.t_end
            )));
        }
        if !(0.0..=1.0).contains(&self.rho_inf) {
            return Err(AncfError::input(format!(
                "rho_inf must lie in [0, 1], got {}",
                self.rho_inf
            )));
        }
        Ok(())
    }
}

impl Default for DynamicOptions {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            t_end: 1.0,
            rho_inf: 0.8,
            max_iterations: 12,
            tolerance: 1e-10,
            min_dt: 1e-9,
            gravity: None,
            forces: None,
            force_scale: None,
            reuse_jacobian: true,
        }
    }
}

/// What a step hands to the observer.
#[derive(Debug, Clone)]
pub struct StepInfo {
    pub t: f64,
    pub kinetic: f64,
    pub strain: f64,
    /// Work of the external forces since t = 0: exact for gravity (`Q_g . (e - e_0)`),
    /// trapezoidal in time for the scaled loads.
    pub external_work: f64,
    /// Energy dissipated by the material's viscous stress since t = 0 (trapezoidal in time;
    /// zero for rate-independent materials): kinetic + strain - external work + dissipated
    /// stays constant up to the scheme's numerical dissipation.
    pub dissipated: f64,
    pub newton_iterations: usize,
    pub constraint_violation: f64,
}

/// Summary of a run.
#[derive(Debug, Clone)]
pub struct DynamicSummary {
    pub steps: usize,
    pub rejected_steps: usize,
    pub newton_iterations: usize,
    pub wall_time: f64,
    pub t_final: f64,
    pub n_reduced: usize,
    /// Numeric factorizations of the iteration matrix.
    pub factorizations: usize,
}

/// Generalized-alpha parameters from the spectral radius (shared with the multibody integrator).
pub(crate) struct Coeffs {
    pub(crate) am: f64,
    pub(crate) af: f64,
    pub(crate) gamma: f64,
    pub(crate) beta: f64,
}

impl Coeffs {
    pub(crate) fn new(rho: f64) -> Self {
        let am = (2.0 * rho - 1.0) / (rho + 1.0);
        let af = rho / (rho + 1.0);
        let gamma = 0.5 + af - am;
        Self {
            am,
            af,
            gamma,
            beta: 0.25 * (gamma + 0.5) * (gamma + 0.5),
        }
    }
}

/// External forces of a run (gravity, constant; the loads, scaled by `force_scale(t)`) and the
/// running energy bookkeeping: the work of the scaled loads and the dissipated energy are
/// integrated by the trapezoidal rule, gravity's work is exact (`Q_g . (e - e0)`).
pub(crate) struct Energetics<'a> {
    grav: Vec<f64>,
    load: Vec<f64>,
    scale: Option<&'a crate::constraint::TimeFunction>,
    // (Cells: the residual closure borrows the loads while the step loop records.)
    load_work: std::cell::Cell<f64>,
    dissipated: std::cell::Cell<f64>,
    /// (load power, viscous power) at the last recorded state
    last: std::cell::Cell<(f64, f64)>,
}

impl<'a> Energetics<'a> {
    pub(crate) fn new(model: &Model, o: &'a DynamicOptions) -> Result<Self> {
        let n = model.n_dofs();
        let load = match &o.forces {
            Some(f) => {
                model.mesh().check_state("forces", f)?;
                f.clone()
            }
            None => vec![0.0; n],
        };
        if let Some(f) = &o.force_scale {
            f.validate()?;
        }
        Ok(Self {
            grav: match o.gravity {
                Some(g) => model.gravity_forces(g),
                None => vec![0.0; n],
            },
            load,
            scale: o.force_scale.as_ref(),
            load_work: Default::default(),
            dissipated: Default::default(),
            last: Default::default(),
        })
    }
    fn scale_at(&self, t: f64) -> f64 {
        self.scale.map_or(1.0, |f| f.eval(t)[0])
    }
    /// The external forces at t.
    pub(crate) fn forces_at(&self, t: f64) -> Vec<f64> {
        let s = self.scale_at(t);
        self.grav
            .iter()
            .zip(&self.load)
            .map(|(g, l)| g + s * l)
            .collect()
    }
    /// Record the state (e, e') at t: the first call sets the start, later ones advance the
    /// integrals over the step h. Returns (external work, dissipated energy) since t = 0.
    pub(crate) fn record(
        &self,
        model: &Model,
        t: f64,
        h: f64,
        e: &[f64],
        ev: &[f64],
        e0: &[f64],
    ) -> Result<(f64, f64)> {
        let power = (
            self.scale_at(t) * dot(&self.load, ev),
            model.viscous_power(e, ev)?,
        );
        if h > 0.0 {
            let last = self.last.get();
            self.load_work
                .set(self.load_work.get() + 0.5 * h * (power.0 + last.0));
            self.dissipated
                .set(self.dissipated.get() + 0.5 * h * (power.1 + last.1));
        }
        self.last.set(power);
        let grav_work: f64 = self
            .grav
            .iter()
            .zip(e)
            .zip(e0)
            .map(|((g, a), b)| g * (a - b))
            .sum();
        Ok((self.load_work.get() + grav_work, self.dissipated.get()))
    }
}

fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The state of the reduced system.
#[derive(Debug, Clone)]
pub struct DynamicState {
    pub t: f64,
    pub q: Vec<f64>,
    pub v: Vec<f64>,
    /// true accelerations q''
    pub acc: Vec<f64>,
    /// the scheme's acceleration-like variable
    pub a: Vec<f64>,
}

/// The factorized iteration matrix and the step it was built for.
struct Jacobian {
    lu: Option<SparseLu>,
    /// `c_K` it was assembled with (None: stale).
    ck: Option<f64>,
    factorizations: usize,
}

impl Model {
    /// Integrate from the full state `e0` with full velocity `v0` (both must satisfy the
    /// constraints at t = 0; their independent coordinates are taken), calling `observe` after the
    /// initial state and after every accepted step with the full position and velocity.
    pub fn simulate(
        &self,
        red: &Reduction,
        e0: &[f64],
        v0: &[f64],
        o: &DynamicOptions,
        observe: &mut dyn FnMut(&StepInfo, &[f64], &[f64]) -> Result<()>,
    ) -> Result<DynamicSummary> {
        let wall = Instant::now();
        self.check_run(red, e0, v0)?;
        o.validate()?;
        let c = Coeffs::new(o.rho_inf);
        let energetics = Energetics::new(self, o)?;
        // mq keeps the tangent's pattern (the iteration matrix adds them value by value); the
        // products use copies without the stored zeros (M's off-diagonal spatial blocks)
        let m_full = self.mass_matrix().compact();
        let mq = red.reduce_matrix(self.mass_matrix());
        let mq_mul = mq.compact();
        let rheonomic = red.is_rheonomic();
        // rheonomic force -M e_p''(t) and the reduced residual (the velocities only matter for
        // rate-dependent materials: the others never expand them)
        let rate = self.is_rate_dependent();
        let residual = |e: &[f64], ev: &[f64], acc: &[f64], t: f64| -> Result<Vec<f64>> {
            let f_ext = energetics.forces_at(t);
            let fint = if rate {
                self.internal_forces_with_velocity(e, Some(ev))?
            } else {
                self.internal_forces(e)?
            };
            let mut full: Vec<f64> = fint.iter().zip(&f_ext).map(|(a, c)| a - c).collect();
            if rheonomic {
                let mapp = m_full.mul_vec_symmetric(&red.e_p(t, 2));
                for (x, y) in full.iter_mut().zip(mapp) {
                    *x += y;
                }
            }
            let mut r = red.reduce_vector(&full);
            let ma = mq_mul.mul_vec_symmetric(acc);
            for (x, y) in r.iter_mut().zip(ma) {
                *x += y;
            }
            Ok(r)
        };
        // consistent initial accelerations: M_q q''0 = -B^T(...)(e0)
        let mut st = DynamicState {
            t: 0.0,
            q: red.project(e0),
            v: red.project(v0),
            acc: vec![0.0; red.n_reduced],
            a: vec![0.0; red.n_reduced],
        };
        let mut lu_m = SparseLu::new_symmetric(&mq)?;
        lu_m.factorize(&mq)?;
        let e = red.expand(&st.q, 0.0)?;
        let ev0 = red.expand_velocity(&st.v, 0.0);
        let mut r0 = residual(&e, &ev0, &st.acc, 0.0)?;
        for x in r0.iter_mut() {
            *x = -*x;
        }
        lu_m.solve_in_place(&mut r0)?;
        st.acc = r0.clone();
        st.a = r0;
        let mut k_full = self.pattern();
        let mut jac = Jacobian {
            lu: None,
            ck: None,
            factorizations: 0,
        };
        let mut h = o.dt;
        let mut steps = 0;
        let mut rejected = 0;
        let mut total_it = 0;
        energetics.record(self, 0.0, 0.0, &e, &ev0, e0)?;
        let info0 = StepInfo {
            t: 0.0,
            kinetic: 0.5 * dot(&ev0, &m_full.mul_vec_symmetric(&ev0)),
            strain: self.strain_energy(&e)?,
            external_work: 0.0,
            dissipated: 0.0,
            newton_iterations: 0,
            constraint_violation: red.violation(&e, 0.0),
        };
        observe(&info0, &e, &ev0)?;
        while st.t < o.t_end * (1.0 - 1e-12) {
            let hstep = h.min(o.t_end - st.t);
            match self.try_step(
                red,
                &c,
                &st,
                hstep,
                o,
                &mq,
                &residual,
                &mut k_full,
                &mut jac,
            ) {
                Ok((next, its)) => {
                    total_it += its;
                    steps += 1;
                    st = next;
                    let e = red.expand(&st.q, st.t)?;
                    let ev = red.expand_velocity(&st.v, st.t);
                    let (work, dissipated) = energetics.record(self, st.t, hstep, &e, &ev, e0)?;
                    let info = StepInfo {
                        t: st.t,
                        kinetic: 0.5 * dot(&ev, &m_full.mul_vec_symmetric(&ev)),
                        strain: self.strain_energy(&e)?,
                        external_work: work,
                        dissipated,
                        newton_iterations: its,
                        constraint_violation: red.violation(&e, st.t),
                    };
                    if !(info.kinetic.is_finite() && info.strain.is_finite()) {
                        return Err(AncfError::Convergence(format!(
                            "non-finite energy at t = {}",
                            st.t
                        )));
                    }
                    observe(&info, &e, &ev)?;
                    h = (2.0 * h).min(o.dt);
                }
                Err(err) => {
                    rejected += 1;
                    jac.ck = None;
                    h *= 0.5;
                    if h < o.min_dt {
                        return Err(AncfError::Convergence(format!(
                            "time step rejected down to {h:.3e} < min_dt {:.1e} at t = {:.6}: {err}",
                            o.min_dt, st.t
                        )));
                    }
                }
            }
        }
        Ok(DynamicSummary {
            steps,
            rejected_steps: rejected,
            newton_iterations: total_it,
            wall_time: wall.elapsed().as_secs_f64(),
            t_final: st.t,
            n_reduced: red.n_reduced,
            factorizations: jac.factorizations,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn try_step(
        &self,
        red: &Reduction,
        c: &Coeffs,
        st: &DynamicState,
        h: f64,
        o: &DynamicOptions,
        mq: &CscMatrix,
        residual: &dyn Fn(&[f64], &[f64], &[f64], f64) -> Result<Vec<f64>>,
        k_full: &mut CscMatrix,
        jac: &mut Jacobian,
    ) -> Result<(DynamicState, usize)> {
        let t1 = st.t + h;
        let ratio = (1.0 - c.af) / (1.0 - c.am);
        let ck = h * h * c.beta * ratio;
        let nq = st.q.len();
        // predictor: q''1 = q''0 (a linear extrapolation from the last two steps was tried: it
        // costs iterations, since q'' carries the damped high-frequency content)
        let mut acc = st.acc.clone();
        let state_of = |acc: &[f64]| -> (Vec<f64>, Vec<f64>, Vec<f64>) {
            let mut a1 = vec![0.0; nq];
            let mut q1 = vec![0.0; nq];
            let mut v1 = vec![0.0; nq];
            for i in 0..nq {
                a1[i] = ((1.0 - c.af) * acc[i] + c.af * st.acc[i] - c.am * st.a[i]) / (1.0 - c.am);
                q1[i] = st.q[i] + h * st.v[i] + h * h * ((0.5 - c.beta) * st.a[i] + c.beta * a1[i]);
                v1[i] = st.v[i] + h * ((1.0 - c.gamma) * st.a[i] + c.gamma * a1[i]);
            }
            (a1, q1, v1)
        };
        let mut last_d = f64::INFINITY;
        let mut prev_d = f64::INFINITY;
        let max_it = if o.reuse_jacobian {
            3 * o.max_iterations
        } else {
            o.max_iterations
        };
        for it in 1..=max_it {
            let (_, q1, v1) = state_of(&acc);
            let e = red.expand(&q1, t1)?;
            let rate = self.is_rate_dependent();
            let ev = if rate {
                red.expand_velocity(&v1, t1)
            } else {
                Vec::new()
            };
            let r = residual(&e, &ev, &acc, t1)?;
            if r.iter().any(|v| !v.is_finite()) {
                return Err(AncfError::Convergence(format!(
                    "non-finite residual at t = {t1}"
                )));
            }
            // (Re)build the iteration matrix when there is none for this step size, when reuse is
            // off, or when the last correction did not shrink by half (slow modified Newton).
            let stale =
                jac.ck != Some(ck) || !o.reuse_jacobian || (it > 1 && prev_d <= 2.0 * last_d);
            if stale {
                k_full.values.fill(0.0);
                if rate {
                    // c_K K + c_C C = c_K (K + (c_C / c_K) C)
                    let cc = h * c.gamma * ratio;
                    self.add_tangent(&e, Some(&ev), 1.0, k_full)?;
                    self.add_damping(&e, &ev, cc / ck, k_full)?;
                } else {
                    self.add_tangent(&e, None, 1.0, k_full)?;
                }
                let mut hq = red.reduce_matrix(k_full);
                for (x, m) in hq.values.iter_mut().zip(&mq.values) {
                    *x = m + ck * *x;
                }
                if jac.lu.is_none() {
                    jac.lu = Some(SparseLu::new_symmetric(&hq)?);
                }
                jac.lu.as_mut().expect("set above").factorize(&hq)?;
                jac.ck = Some(ck);
                jac.factorizations += 1;
            }
            let solver = jac.lu.as_ref().expect("factorized above");
            let mut d: Vec<f64> = r.iter().map(|x| -x).collect();
            solver.solve_in_place(&mut d)?;
            for (a, b) in acc.iter_mut().zip(&d) {
                *a += b;
            }
            prev_d = last_d;
            last_d = norm_inf(&d);
            if stale {
                prev_d = f64::INFINITY;
            }
            let dq = ck * last_d;
            // (A Hairer-Wanner stop on theta/(1 - theta) |d| was tried: one iteration fewer
            // per step, but the energy drift of a free vibration at rho_inf = 1 grew from 7e-8
            // to 9e-5; the plain test on the last correction keeps the error below theta tol.)
            if dq <= o.tolerance * (1.0 + norm_inf(&q1)) {
                let (a1, q1, v1) = state_of(&acc);
                return Ok((
                    DynamicState {
                        t: t1,
                        q: q1,
                        v: v1,
                        acc,
                        a: a1,
                    },
                    it,
                ));
            }
        }
        jac.ck = None;
        Err(AncfError::Convergence(format!(
            "Newton did not converge in {max_it} iterations at t = {t1:.6} (step {h:.3e})"
        )))
    }
}

impl Model {
    /// The reduction and the initial state and velocity of a run belong to this model.
    fn check_run(&self, red: &Reduction, e0: &[f64], v0: &[f64]) -> Result<()> {
        if red.n_full != self.n_dofs() {
            return Err(AncfError::input(format!(
                "the reduction is for {} coordinates, the model has {}",
                red.n_full,
                self.n_dofs()
            )));
        }
        self.mesh().check_state("initial state", e0)?;
        self.mesh().check_state("initial velocity", v0)
    }

    /// Power of the viscous stresses `e'.(Q(e, e') - Q(e, 0))` (one more force evaluation, only
    /// for rate-dependent materials; 0 otherwise).
    pub fn viscous_power(&self, e: &[f64], ev: &[f64]) -> Result<f64> {
        if !self.is_rate_dependent() {
            return Ok(0.0);
        }
        let qv = self.internal_forces_with_velocity(e, Some(ev))?;
        let q0 = self.internal_forces(e)?;
        Ok(ev
            .iter()
            .zip(qv.iter().zip(&q0))
            .map(|(v, (a, b))| v * (a - b))
            .sum())
    }

    /// The critical step `2 / omega_max` of the explicit central-difference scheme at state e,
    /// from a power iteration on `M_q^-1 K_q` (30 iterations: an estimate, a little optimistic).
    pub fn critical_step(&self, red: &Reduction, e: &[f64]) -> Result<f64> {
        let mq = red.reduce_matrix(self.mass_matrix());
        let mut lu = SparseLu::new_symmetric(&mq)?;
        lu.factorize(&mq)?;
        let k = red.reduce_matrix(&self.tangent_stiffness(e)?);
        let n = red.n_reduced;
        let mut x: Vec<f64> = (0..n)
            .map(|i| 1.0 + ((i * 7919) % 13) as f64 / 13.0)
            .collect();
        let mut lam = 0.0;
        for _ in 0..30 {
            let mut y = k.mul_vec(&x);
            lu.solve_in_place(&mut y)?;
            let ny = norm_inf(&y);
            if !(ny > 0.0) {
                break;
            }
            lam = ny / norm_inf(&x).max(f64::MIN_POSITIVE);
            x = y.iter().map(|v| v / ny).collect();
        }
        Ok(if lam > 0.0 {
            2.0 / lam.sqrt()
        } else {
            f64::INFINITY
        })
    }

    /// Explicit central differences (velocity Verlet) on the reduced system, for comparison with
    /// the implicit scheme: `M_q q'' = -B^T (Q_int + M e_p'' - Q_ext)`, one factorization of the
    /// constant `M_q`, no Newton. Conditionally stable: the step must stay below
    /// `critical_step`; a step above it, or energy growing without bound, stops the run with an
    /// error that names the critical step.
    pub fn simulate_explicit(
        &self,
        red: &Reduction,
        e0: &[f64],
        v0: &[f64],
        o: &DynamicOptions,
        observe: &mut dyn FnMut(&StepInfo, &[f64], &[f64]) -> Result<()>,
    ) -> Result<DynamicSummary> {
        let wall = Instant::now();
        let n = self.n_dofs();
        self.check_run(red, e0, v0)?;
        o.validate()?;
        let h_crit = self.critical_step(red, e0)?;
        if o.dt > h_crit {
            return Err(AncfError::input(format!(
                "explicit step {:.3e} exceeds the critical step {h_crit:.3e} (2 / omega_max): use the implicit integrator or a smaller dt",
                o.dt
            )));
        }
        let m_full = self.mass_matrix().compact();
        let mq = red.reduce_matrix(&m_full);
        let mut lu = SparseLu::new_symmetric(&mq)?;
        lu.factorize(&mq)?;
        let energetics = Energetics::new(self, o)?;
        // velocity-dependent forces (damping) use the half-step velocity, as usual for central
        // differences
        let rate = self.is_rate_dependent();
        let accel = |q: &[f64], v: &[f64], t: f64| -> Result<Vec<f64>> {
            let e = red.expand(q, t)?;
            let fint = if rate {
                self.internal_forces_with_velocity(&e, Some(&red.expand_velocity(v, t)))?
            } else {
                self.internal_forces(&e)?
            };
            let mapp = m_full.mul_vec_symmetric(&red.e_p(t, 2));
            let f_ext = energetics.forces_at(t);
            let full: Vec<f64> = (0..n).map(|i| f_ext[i] - fint[i] - mapp[i]).collect();
            let mut a = red.reduce_vector(&full);
            lu.solve_in_place(&mut a)?;
            Ok(a)
        };
        let mut q = red.project(e0);
        let mut v = red.project(v0);
        let mut a = accel(&q, &v, 0.0)?;
        let mut t = 0.0;
        let mut steps = 0;
        let info =
            |q: &[f64], v: &[f64], t: f64, h: f64| -> Result<(StepInfo, Vec<f64>, Vec<f64>)> {
                let e = red.expand(q, t)?;
                let ev = red.expand_velocity(v, t);
                let kin = 0.5 * dot(&ev, &m_full.mul_vec_symmetric(&ev));
                let (work, dissipated) = energetics.record(self, t, h, &e, &ev, e0)?;
                let s = StepInfo {
                    t,
                    kinetic: kin,
                    strain: self.strain_energy(&e)?,
                    external_work: work,
                    dissipated,
                    newton_iterations: 0,
                    constraint_violation: red.violation(&e, t),
                };
                Ok((s, e, ev))
            };
        let (i0, e, ev) = info(&q, &v, 0.0, 0.0)?;
        let scale = (i0.kinetic + i0.strain).abs().max(1e-12);
        observe(&i0, &e, &ev)?;
        while t < o.t_end * (1.0 - 1e-12) {
            let h = o.dt.min(o.t_end - t);
            for i in 0..q.len() {
                v[i] += 0.5 * h * a[i];
                q[i] += h * v[i];
            }
            t += h;
            a = accel(&q, &v, t)?;
            for i in 0..q.len() {
                v[i] += 0.5 * h * a[i];
            }
            steps += 1;
            let (s, e, ev) = info(&q, &v, t, h)?;
            let energy = s.kinetic + s.strain;
            if !energy.is_finite() || energy > 1e6 * (scale + s.external_work.abs()) {
                return Err(AncfError::Convergence(format!(
                    "explicit integration unstable at t = {t:.6} (energy {energy:.3e}); the critical step was estimated at {h_crit:.3e}"
                )));
            }
            observe(&s, &e, &ev)?;
        }
        Ok(DynamicSummary {
            steps,
            rejected_steps: 0,
            newton_iterations: 0,
            wall_time: wall.elapsed().as_secs_f64(),
            t_final: t,
            n_reduced: red.n_reduced,
            factorizations: 1,
        })
    }
}
