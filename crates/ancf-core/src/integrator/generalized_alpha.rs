//! The implicit generalized-alpha scheme (Chung & Hulbert 1993, in the Arnold & Bruels form) on
//! a [`SecondOrderSystem`], with Newton on the accelerations.
//!
//! With the spectral radius at infinity rho: `alpha_m = (2 rho - 1)/(rho + 1)`,
//! `alpha_f = rho/(rho + 1)`, `gamma = 1/2 + alpha_f - alpha_m`, `beta = (gamma + 1/2)^2 / 4`;
//! ```text
//! (1 - alpha_m) a1 + alpha_m a0 = (1 - alpha_f) q''1 + alpha_f q''0
//! q1 = q0 + h v0 + h^2 (1/2 - beta) a0 + h^2 beta a1,    v1 = v0 + h (1 - gamma) a0 + h gamma a1
//! ```
//! and equilibrium at t1. Newton on q''1 (and lambda) has the iteration matrix
//! `[[M + c_C C + c_K (K + H_lambda), G^T], [G, 0]]`, `c_K = h^2 beta (1 - alpha_f)/(1 - alpha_m)`,
//! `c_C = h gamma (1 - alpha_f)/(1 - alpha_m)`; the constraint residual `Phi / c_K` is scaled by
//! the step for conditioning (index 3). Second order for any rho in [0, 1]; rho = 1 is the
//! trapezoidal rule (no numerical damping).
//!
//! - **Consistent start**: the accelerations (and multipliers) are solved at t = 0 (`[[M, G^T],
//!   [G, 0]] [q''; lambda] = [-f; -gamma]`): starting from zero leaves a first-order error.
//! - **Modified Newton with a cost policy** ([`NewtonPolicy`]): the factorized iteration matrix
//!   is kept across iterations and steps while finishing with it is predicted to cost less than a
//!   fresh one (from the observed contraction rate `theta = |d_k| / |d_k-1|` and a deterministic
//!   cost model of a residual, a solve, an assembly and a factorization, as SUNDIALS' CVODE and
//!   IDA decide); it is rebuilt when it is not, when it stops contracting, or the step changes,
//!   and renewed for the next step when the last step cost more than the matrix's average step
//!   with its assembly (the replacement rule: a fresh matrix serves the steps after it too).
//!   Newton stops when the estimated error of the iterate, `c_K |d_k| max(1, theta / (1 -
//!   theta))`, is below the tolerance.
//! - **Step rejection**: a step whose Newton fails is retried with half the step (down to
//!   `min_dt`, then an error naming the time and the cause); the step grows back after success.
//! - **Time**: full steps land on the grid `t = k dt` (snapped, not an accumulated sum), the
//!   last step is shortened to land on `t_end` exactly (`next_time`).
//! - **Velocity projection** (with constraints): index 3 alone leaves the velocities off the
//!   constraint manifold by O(h), so after each step they are projected in the mass metric,
//!   `[[M, G^T], [G, 0]] [dv; mu] = [0; -Phi']` (the smallest change in kinetic energy).

pub use super::newton_policy::{CostModel, MatrixCycle, NewtonPolicy};
use super::{
    check_finite, norm_inf, save_at_stop, CheckpointHook, Coeffs, DynamicOptions, DynamicSummary,
    IterationCoefficients, MatrixStructure, Observer, RunResult, SecondOrderSystem, Start, Timings,
    Unfinished,
};
use crate::checkpoint::{AlphaState, Counters, JacobianArgs, Scheme, SchemeState};
use crate::error::{AncfError, Result};
use crate::linsolve::{LinearSolver, LinearSolverKind};
use crate::sparse::{CscMatrix, SparseLu};
use std::time::Instant;

/// The state of the scheme.
#[derive(Debug, Clone)]
struct State {
    t: f64,
    q: Vec<f64>,
    v: Vec<f64>,
    /// true accelerations q''
    acc: Vec<f64>,
    /// the scheme's acceleration-like variable
    a: Vec<f64>,
    lambda: Vec<f64>,
}

/// The factorized iteration matrix and the step it was built for.
struct Jacobian {
    lu: Option<LinearSolver>,
    /// Krylov iterations so far (0 with the direct solver).
    linear_iterations: usize,
    /// A Krylov solve failed under `LinearSolverKind::Auto`: direct from then on.
    force_direct: bool,
    /// `c_K` it was assembled with (None: stale).
    ck: Option<f64>,
    /// Where it was assembled (what a checkpoint keeps instead of the matrix).
    args: Option<JacobianArgs>,
    /// Factorize by LU even for a symmetric structure (a resumed run whose solver had switched
    /// from Cholesky to LU).
    general_lu: bool,
    factorizations: usize,
    timings: Timings,
    /// The contraction rate a freshly factorized matrix showed last (None: not yet observed;
    /// kept in the checkpoint, so a resumed run decides as the uninterrupted one).
    fresh_rate: Option<f64>,
    /// The cost model, from the first matrix's pattern and factor.
    costs: Option<CostModel>,
    /// The steps and iterations on the current matrix (kept in the checkpoint).
    cycle: MatrixCycle,
}

impl Jacobian {
    /// The structure the solver is built for.
    fn structure(&self, structure: MatrixStructure) -> MatrixStructure {
        if self.general_lu {
            MatrixStructure::General
        } else {
            structure
        }
    }
}

/// A solver for a matrix of fixed pattern: analysed on first use (Cholesky or LU), numeric
/// factorization per call.
fn factorize<'s>(
    slot: &'s mut Option<SparseLu>,
    a: &CscMatrix,
    structure: MatrixStructure,
) -> Result<&'s SparseLu> {
    if slot.is_none() {
        *slot = Some(match structure {
            MatrixStructure::SymmetricPositiveDefinite => SparseLu::new_symmetric(a)?,
            MatrixStructure::General => SparseLu::new(a)?,
        });
    }
    let lu = slot.as_mut().expect("set above");
    lu.factorize(a)?;
    Ok(lu)
}

/// The structure of the matrices that carry constraint blocks (saddle points: LU).
fn structure_with_constraints<S: SecondOrderSystem + ?Sized>(sys: &S) -> MatrixStructure {
    if sys.n_constraints() > 0 {
        MatrixStructure::General
    } else {
        sys.structure()
    }
}

/// Whether the iteration matrix gets the Krylov solver, and the groups of its block Jacobi
/// preconditioner: without multipliers by [`LinearSolverKind::uses_krylov_reused`] (or
/// [`LinearSolverKind::uses_krylov`] when the matrix is rebuilt every iteration); with them (a
/// saddle point, whose zero diagonal defeats point Jacobi) only when asked for
/// ([`LinearSolverKind::Iterative`]) and when the system's groups cover the multipliers
/// (length n + m: [`SecondOrderSystem::unknown_groups`]), else direct.
fn krylov_choice<S: SecondOrderSystem + ?Sized>(
    sys: &S,
    o: &DynamicOptions,
    force_direct: bool,
) -> (bool, Option<Vec<u32>>) {
    let (n, m) = (sys.n(), sys.n_constraints());
    if force_direct {
        return (false, None);
    }
    if m == 0 {
        let krylov = if o.reuse_jacobian {
            o.linear_solver.uses_krylov_reused(n, false)
        } else {
            o.linear_solver.uses_krylov(n, false)
        };
        return (krylov, if krylov { sys.unknown_groups() } else { None });
    }
    if o.linear_solver != LinearSolverKind::Iterative {
        return (false, None);
    }
    match sys.unknown_groups() {
        Some(g) if g.len() == n + m => (true, Some(g)),
        _ => (false, None),
    }
}

/// Integrate `sys` from (q0, v0) at t = 0 to `o.t_end`, calling `observe` after the initial
/// state and after every accepted step with the full position and velocity.
pub fn integrate<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    q0: Vec<f64>,
    v0: Vec<f64>,
    o: &DynamicOptions,
    observe: &mut Observer<'_>,
) -> Result<DynamicSummary> {
    integrate_counted(sys, q0, v0, o, observe).map_err(|u| u.error)
}

/// [`integrate_counted`] from a [`Start`] (t = 0, or a checkpoint's state), handing the state
/// to `hook` for checkpoints. A resumed run re-assembles the iteration matrix at the saved
/// arguments and factorizes it (not counted: the counters continue the saved ones), so it takes
/// the iterates the uninterrupted run takes: its states are bitwise the same.
pub fn integrate_from<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    start: Start<'_>,
    o: &DynamicOptions,
    observe: &mut Observer<'_>,
    hook: Option<&mut CheckpointHook<'_>>,
) -> RunResult {
    let wall = Instant::now();
    let mut sum = DynamicSummary::starting(o, sys.n());
    let mut jac = Jacobian {
        lu: None,
        linear_iterations: 0,
        force_direct: false,
        ck: None,
        args: None,
        general_lu: false,
        factorizations: 0,
        timings: Timings::default(),
        fresh_rate: None,
        costs: None,
        cycle: MatrixCycle::default(),
    };
    if let Start::Resume(s) = start {
        let c = &s.counters;
        sum.steps = c.steps;
        sum.rejected_steps = c.rejected_steps;
        sum.newton_iterations = c.newton_iterations;
        sum.smallest_step = c.smallest_step;
        sum.t_final = c.t_final;
        jac.factorizations = c.factorizations;
        jac.linear_iterations = c.linear_iterations;
    }
    let res = steps(sys, start, o, observe, &mut sum, &mut jac, hook);
    sum.wall_time = wall.elapsed().as_secs_f64();
    sum.factorizations = jac.factorizations;
    sum.linear_iterations = jac.linear_iterations;
    sum.linear_solver = jac.lu.as_ref().map_or("direct", |l| l.name());
    sum.timings = jac.timings;
    sum.peak_memory = super::peak_memory();

    Unfinished::result(res, sum)
}

/// The scheme's state for a checkpoint: the accepted state `st`, the next step size `h`, the
/// counters and the iteration matrix's arguments.
fn snapshot<S: SecondOrderSystem + ?Sized>(
    sys: &S,
    st: &State,
    h: f64,
    sum: &DynamicSummary,
    jac: &Jacobian,
) -> SchemeState {
    let spd = structure_with_constraints(sys) == MatrixStructure::SymmetricPositiveDefinite;
    SchemeState {
        scheme: Scheme::GeneralizedAlpha(AlphaState {
            t: st.t,
            q: st.q.clone(),
            v: st.v.clone(),
            acc: st.acc.clone(),
            a: st.a.clone(),
            lambda: st.lambda.clone(),
            h,
            jacobian: jac.ck.and(jac.args.clone()),
            force_direct: jac.force_direct,
            general_lu: jac.general_lu
                || (spd && jac.lu.as_ref().is_some_and(|l| l.is_general_lu())),
            fresh_rate: jac.fresh_rate,
            matrix_cycle: [jac.cycle.steps, jac.cycle.iterations],
        }),
        counters: Counters {
            steps: sum.steps,
            rejected_steps: sum.rejected_steps,
            newton_iterations: sum.newton_iterations,
            factorizations: jac.factorizations,
            linear_iterations: jac.linear_iterations,
            smallest_step: sum.smallest_step,
            t_final: sum.t_final,
        },
        system: sys.save_state(),
    }
}

/// The saved state as the scheme's, the system's integrals restored and the iteration matrix
/// re-assembled at its saved arguments and factorized (not counted).
fn resume<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    s: &SchemeState,
    o: &DynamicOptions,
    jac: &mut Jacobian,
) -> Result<(State, f64)> {
    let Scheme::GeneralizedAlpha(a) = &s.scheme else {
        return Err(AncfError::input(
            "the checkpoint holds a central-difference state; this run is generalized-alpha",
        ));
    };
    let (n, m) = (sys.n(), sys.n_constraints());
    let sizes_ok = [a.q.len(), a.v.len(), a.acc.len(), a.a.len()]
        .iter()
        .all(|&l| l == n)
        && a.lambda.len() == m
        && a.jacobian
            .as_ref()
            .is_none_or(|j| j.q.len() == n && j.v.len() == n && j.lambda.len() == m);
    if !sizes_ok {
        return Err(AncfError::input(format!(
            "the checkpoint's state does not have the system's {n} unknowns and {m} multipliers"
        )));
    }
    sys.restore_state(&s.system);
    jac.force_direct = a.force_direct;
    jac.general_lu = a.general_lu;
    jac.fresh_rate = a.fresh_rate;
    let [steps, iterations] = a.matrix_cycle;
    jac.cycle = MatrixCycle { steps, iterations };
    if let Some(args) = &a.jacobian {
        let (krylov, groups) = krylov_choice(sys, o, jac.force_direct);
        let structure = jac.structure(structure_with_constraints(sys));
        let coeffs = IterationCoefficients {
            c_k: args.c_k,
            c_c: args.c_c,
        };
        let hm = sys.iteration_matrix(&args.q, &args.v, &args.lambda, args.t, coeffs)?;
        let mut lu = LinearSolver::new(hm, structure, krylov, groups.as_deref(), o.tolerance)?;
        lu.factorize(hm)?;
        jac.costs = Some(CostModel::new(hm.nrows, hm.nnz(), lu.factor_entries()));
        jac.lu = Some(lu);
        jac.ck = Some(args.c_k);
        jac.args = Some(args.clone());
    }
    Ok((
        State {
            t: a.t,
            q: a.q.clone(),
            v: a.v.clone(),
            acc: a.acc.clone(),
            a: a.a.clone(),
            lambda: a.lambda.clone(),
        },
        a.h,
    ))
}

/// [`integrate`] that also hands back the counters of a run that ended early (a failed step, an
/// observer's error or stop request): the steps, rejections, Newton iterations, factorizations,
/// wall time and its split, and the time reached.
pub fn integrate_counted<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    q0: Vec<f64>,
    v0: Vec<f64>,
    o: &DynamicOptions,
    observe: &mut Observer<'_>,
) -> RunResult {
    integrate_from(sys, Start::Initial(&q0, &v0), o, observe, None)
}

/// The time `t1` of the step of (at most) `h` from `t` towards `t_end`, and the step `t1 - t`:
/// `t_end` itself when it is within reach (a rest below `1e-3 h` is taken into this step, so
/// no sliver step follows), else `t + h` snapped to the grid `k dt` when it lies within
/// rounding of it, so a run of full steps reaches `t = k dt` (not an accumulated sum) and the
/// last step lands on `t_end` exactly.
pub(crate) fn next_time(t: f64, h: f64, dt: f64, t_end: f64) -> (f64, f64) {
    if t + h * (1.0 + 1e-3) >= t_end {
        return (t_end, t_end - t);
    }
    let t1 = t + h;
    let k = (t1 / dt).round();
    let t1 = if (t1 - k * dt).abs() <= 1e-9 * dt && k * dt > t {
        k * dt
    } else {
        t1
    };
    (t1, t1 - t)
}

/// The stepping of [`integrate_from`], counting into `sum` (and `jac`) as it goes.
fn steps<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    start: Start<'_>,
    o: &DynamicOptions,
    observe: &mut Observer<'_>,
    sum: &mut DynamicSummary,
    jac: &mut Jacobian,
    mut hook: Option<&mut CheckpointHook<'_>>,
) -> Result<()> {
    o.validate()?;
    let c = Coeffs::new(o.rho_inf);
    let mut projection: Option<SparseLu> = None;
    let (mut st, mut h) = match start {
        Start::Initial(q0, v0) => {
            if q0.len() != sys.n() || v0.len() != sys.n() {
                return Err(AncfError::input(format!(
                    "the initial state and velocity must have the system's {} coordinates",
                    sys.n()
                )));
            }
            let st = Timings::time(&mut jac.timings.constraints, || {
                consistent_start(sys, q0.to_vec(), v0.to_vec(), o, &mut projection)
            })?;
            Timings::time(&mut jac.timings.output, || -> Result<()> {
                let r0 = sys.report(&st.q, &st.v, 0.0, 0.0)?;
                observe(&r0.info, &r0.e, &r0.ev)
            })?;
            (st, o.dt)
        }
        Start::Resume(s) => resume(sys, s, o, jac)?,
    };
    // the state after the last accepted step, for a checkpoint at a failure
    let mut last_good: Option<SchemeState> = None;
    while st.t < o.t_end {
        let (t1, hstep) = next_time(st.t, h, o.dt, o.t_end);
        let linear_before = jac.linear_iterations;
        match try_step(sys, &c, &st, t1, hstep, o, jac) {
            Ok((mut next, its)) => {
                if sys.n_constraints() > 0 {
                    // index 3 leaves the velocities off the constraint manifold by O(h)
                    Timings::time(&mut jac.timings.constraints, || {
                        project_velocity(sys, &next.q, &mut next.v, next.t, &mut projection)
                    })?;
                }
                sum.newton_iterations += its;
                sum.steps += 1;
                st = next;
                sum.t_final = st.t;
                let seen = Timings::time(&mut jac.timings.output, || -> Result<()> {
                    let mut r = sys.report(&st.q, &st.v, st.t, hstep)?;
                    r.info.newton_iterations = its;
                    r.info.linear_iterations = jac.linear_iterations - linear_before;
                    check_finite(&r)?;
                    observe(&r.info, &r.e, &r.ev)
                });
                h = (2.0 * h).min(o.dt);
                if hook.is_some() {
                    last_good = Some(snapshot(sys, &st, h, sum, jac));
                }
                match seen {
                    Ok(()) => {}
                    Err(e @ AncfError::Interrupted(_)) => {
                        let snap = last_good.take();
                        return Err(save_at_stop(&mut hook, || snap.expect("taken above"), e));
                    }
                    Err(e) => return Err(e),
                }
                if let (Some(hk), Some(snap)) = (hook.as_mut(), last_good.as_ref()) {
                    if hk.due(sum.steps) {
                        (hk.save)(snap)?;
                    }
                }
            }
            Err(err) => {
                sum.rejected_steps += 1;
                jac.ck = None;
                h *= 0.5;
                sum.smallest_step = sum.smallest_step.min(h);
                if h < o.min_dt {
                    let e = AncfError::Convergence(format!(
                        "time step rejected down to {h:.3e} < min_dt {:.1e} at t = {:.6}: {err}",
                        o.min_dt, st.t
                    ));
                    // the checkpoint of the last accepted state (none before the first step)
                    return Err(match last_good.take() {
                        Some(snap) => save_at_stop(&mut hook, || snap, e),
                        None => e,
                    });
                }
            }
        }
    }
    Ok(())
}

/// Velocities projected on the constraints (given ones that violate the joints, e.g. a body at
/// rest with a drive starting at a non-zero rate, are corrected), then
/// `[[M, G^T], [G, 0]] [q''; lambda] = [-f; -gamma]`.
fn consistent_start<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    q: Vec<f64>,
    mut v: Vec<f64>,
    o: &DynamicOptions,
    projection: &mut Option<SparseLu>,
) -> Result<State> {
    let (n, m) = (sys.n(), sys.n_constraints());
    if m > 0 {
        project_velocity(sys, &q, &mut v, 0.0, projection)?;
    }
    let zeros = (vec![0.0; n], vec![0.0; m]);
    let r = sys.residual(&q, &v, &zeros.0, &zeros.1, 0.0)?;
    let mut rhs: Vec<f64> = r[..n].iter().map(|x| -x).collect();
    if m > 0 {
        let gamma = sys.constraint_acceleration_terms(&q, &v, 0.0)?;
        rhs.extend(gamma.iter().map(|g| -g));
        let lu = factorize(
            projection,
            sys.constrained_mass(&q, 0.0)?,
            MatrixStructure::General,
        )?;
        lu.solve_in_place(&mut rhs)?;
    } else {
        // M q'' = -f with the run's solver choice: on a large mesh the mass matrix's sparse
        // Cholesky costs as much as a direct step (measured: most of a 16^3 brick run's first
        // step), while CG on M converges in a few dozen iterations
        let krylov = o.linear_solver.uses_krylov(n, false);
        let groups = if krylov { sys.unknown_groups() } else { None };
        let spd = MatrixStructure::SymmetricPositiveDefinite;
        // (one solve: at the tightest Krylov tolerance, 1e-10 relative, since an error in the
        // initial accelerations is carried by the scheme's acceleration variable)
        let mut solver = LinearSolver::new(sys.mass(), spd, krylov, groups.as_deref(), 0.0)?;
        solver.factorize(sys.mass())?;
        solver.solve_in_place(&mut rhs)?;
    }
    let lambda = rhs.split_off(n);
    Ok(State {
        t: 0.0,
        q,
        v,
        a: rhs.clone(),
        acc: rhs,
        lambda,
    })
}

/// `[[M, G^T], [G, 0]] [dv; mu] = [0; -Phi']`, `v += dv`; the pattern is analysed once.
fn project_velocity<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    q: &[f64],
    v: &mut [f64],
    t: f64,
    projection: &mut Option<SparseLu>,
) -> Result<()> {
    let n = sys.n();
    let phi_dot = sys.constraint_velocity(q, v, t)?;
    let mut rhs = vec![0.0; n];
    rhs.extend(phi_dot.iter().map(|p| -p));
    let lu = factorize(
        projection,
        sys.constrained_mass(q, t)?,
        MatrixStructure::General,
    )?;
    lu.solve_in_place(&mut rhs)?;
    for (x, d) in v.iter_mut().zip(&rhs[..n]) {
        *x += d;
    }
    Ok(())
}

/// The step's (a1, q1, v1) from the new accelerations.
fn advance(c: &Coeffs, st: &State, h: f64, acc: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = st.q.len();
    let mut a1 = vec![0.0; n];
    let mut q1 = vec![0.0; n];
    let mut v1 = vec![0.0; n];
    for i in 0..n {
        a1[i] = ((1.0 - c.af) * acc[i] + c.af * st.acc[i] - c.am * st.a[i]) / (1.0 - c.am);
        q1[i] = st.q[i] + h * st.v[i] + h * h * ((0.5 - c.beta) * st.a[i] + c.beta * a1[i]);
        v1[i] = st.v[i] + h * ((1.0 - c.gamma) * st.a[i] + c.gamma * a1[i]);
    }
    (a1, q1, v1)
}

/// Assemble and factorize the iteration matrix at `args` (the solver, and the
/// preconditioner's groups, chosen with the first matrix), with its timings and the cost model.
fn refresh_matrix<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    o: &DynamicOptions,
    jac: &mut Jacobian,
    args: JacobianArgs,
    structure: MatrixStructure,
) -> Result<()> {
    let coeffs = IterationCoefficients {
        c_k: args.c_k,
        c_c: args.c_c,
    };
    let start = Instant::now();
    // the solver (and the preconditioner's groups) are chosen once, with the first matrix
    let choice = jac
        .lu
        .is_none()
        .then(|| krylov_choice(sys, o, jac.force_direct));
    let hm = sys.iteration_matrix(&args.q, &args.v, &args.lambda, args.t, coeffs)?;
    let assembled = Instant::now();
    if let Some((krylov, groups)) = choice {
        jac.lu = Some(LinearSolver::new(
            hm,
            jac.structure(structure),
            krylov,
            groups.as_deref(),
            o.tolerance,
        )?);
    }
    let lu = jac.lu.as_mut().expect("set above");
    lu.factorize(hm)?;
    if jac.costs.is_none() {
        jac.costs = Some(CostModel::new(hm.nrows, hm.nnz(), lu.factor_entries()));
    }
    jac.timings.assembly += (assembled - start).as_secs_f64();
    jac.timings.factorization += assembled.elapsed().as_secs_f64();
    jac.ck = Some(args.c_k);
    jac.args = Some(args);
    jac.factorizations += 1;
    jac.cycle = MatrixCycle::default();
    Ok(())
}

/// One Newton solve for the step h from `st`; an error rejects the step.
fn try_step<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    c: &Coeffs,
    st: &State,
    t1: f64,
    h: f64,
    o: &DynamicOptions,
    jac: &mut Jacobian,
) -> Result<(State, usize)> {
    let (n, m) = (sys.n(), sys.n_constraints());
    let ratio = (1.0 - c.af) / (1.0 - c.am);
    let coeffs = IterationCoefficients {
        c_k: h * h * c.beta * ratio,
        c_c: h * c.gamma * ratio,
    };
    let ck = coeffs.c_k;
    let legacy = NewtonPolicy::legacy();
    let structure = structure_with_constraints(sys);
    // predictor: q''1 = q''0 (a linear extrapolation from the last two steps was tried: it
    // costs iterations, since q'' carries the damped high-frequency content)
    let mut acc = st.acc.clone();
    let mut lambda = st.lambda.clone();
    let max_it = if o.reuse_jacobian { 3 } else { 1 } * o.max_iterations;
    // the last correction's size and the iterations on the current matrix
    let mut last_d = f64::INFINITY;
    let mut on_matrix = 0usize;
    // the matrix was assembled in this step (its first rate is a fresh matrix's)
    let mut fresh = false;
    let mut rebuild = false;
    for it in 1..=max_it {
        let (_, q1, v1) = advance(c, st, h, &acc);
        let r = Timings::time(&mut jac.timings.residual, || {
            sys.residual(&q1, &v1, &acc, &lambda, t1)
        })?;
        if r.iter().any(|v| !v.is_finite()) {
            return Err(AncfError::Convergence(format!(
                "non-finite residual at t = {t1}"
            )));
        }
        // (Re)build the iteration matrix when there is none for this step size (c_K within
        // NewtonPolicy::CK_CHANGE_MAX of the matrix's), when reuse is off, or when the policy
        // said so after the last correction.
        let same = |k: f64| {
            if legacy {
                k == ck
            } else {
                NewtonPolicy::same_matrix(k, ck)
            }
        };
        let stale = !jac.ck.is_some_and(same) || !o.reuse_jacobian || rebuild;
        if stale {
            let args = JacobianArgs {
                q: q1.clone(),
                v: v1.clone(),
                lambda: lambda.clone(),
                t: t1,
                c_k: coeffs.c_k,
                c_c: coeffs.c_c,
            };
            refresh_matrix(sys, o, jac, args, structure)?;
            on_matrix = 0;
            fresh = true;
        }
        let solver = jac.lu.as_ref().expect("factorized above");
        let mut d: Vec<f64> = r[..n]
            .iter()
            .map(|x| -x)
            .chain(r[n..].iter().map(|p| -p / ck))
            .collect();
        match Timings::time(&mut jac.timings.solve, || solver.solve_in_place(&mut d)) {
            Ok(its) => jac.linear_iterations += its,
            Err(e) if o.linear_solver == LinearSolverKind::Auto && solver.name() == "iterative" => {
                // the automatic choice falls back to the direct solver (the step is retried)
                jac.force_direct = true;
                jac.lu = None;
                jac.ck = None;
                return Err(e);
            }
            Err(e) => return Err(e),
        }
        for (a, b) in acc.iter_mut().zip(&d[..n]) {
            *a += b;
        }
        for (l, b) in lambda.iter_mut().zip(&d[n..]) {
            *l += b;
        }
        let dn = norm_inf(&d[..n]);
        on_matrix += 1;
        // the contraction rate of the corrections on this matrix
        let theta = (on_matrix >= 2).then(|| dn / last_d);
        if let (true, 2, Some(th)) = (fresh, on_matrix, theta) {
            jac.fresh_rate = Some(th);
        }
        last_d = dn;
        // The stop on the estimated error of the iterate, c_K |d| max(1, theta / (1 - theta)):
        // never looser than the plain test on the last correction (a Hairer-Wanner stop on
        // theta/(1 - theta) |d| alone saved an iteration per step, but the energy drift of a
        // free vibration at rho_inf = 1 grew from 7e-8 to 9e-5), and tighter when the policy
        // keeps a slowly contracting matrix (theta > 1/2).
        let scale = 1.0 + norm_inf(&q1);
        let target = o.tolerance * scale;
        let phi_ok = r[n..].iter().all(|p| p.abs() <= 1e3 * o.tolerance * scale);
        let error = if legacy {
            ck * dn
        } else {
            NewtonPolicy::error_estimate(ck * dn, theta)
        };
        let policy = NewtonPolicy {
            costs: jac.costs.expect("set with the first matrix"),
            fresh_rate: jac.fresh_rate.unwrap_or(NewtonPolicy::FRESH_RATE_PRIOR),
        };
        if error <= target && phi_ok {
            if !legacy && policy.renew(on_matrix, jac.cycle) {
                // the next step starts on a fresh matrix (a stale one: what the checkpoint
                // keeps, so a resumed run renews it too)
                jac.ck = None;
            }
            jac.cycle.steps += 1;
            jac.cycle.iterations += on_matrix;
            let (a1, q1, v1) = advance(c, st, h, &acc);
            debug_assert_eq!(lambda.len(), m);
            return Ok((
                State {
                    t: t1,
                    q: q1,
                    v: v1,
                    acc,
                    a: a1,
                    lambda,
                },
                it,
            ));
        }
        rebuild = if legacy {
            theta.is_some_and(|th| th >= 0.5)
        } else {
            policy.refresh(ck * dn, theta, max_it - it, target)
        };
    }
    jac.ck = None;
    Err(AncfError::Convergence(format!(
        "Newton did not converge in {max_it} iterations at t = {t1:.6} (step {h:.3e})"
    )))
}
