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
//! - **Modified Newton**: the factorized iteration matrix is kept across iterations and steps while
//!   each correction shrinks at least by half; it is rebuilt when it does not, or the step changes.
//! - **Step rejection**: a step whose Newton fails is retried with half the step (down to
//!   `min_dt`, then an error naming the time and the cause); the step grows back after success.
//! - **Time**: full steps land on the grid `t = k dt` (snapped, not an accumulated sum), the
//!   last step is shortened to land on `t_end` exactly (`next_time`).
//! - **Velocity projection** (with constraints): index 3 alone leaves the velocities off the
//!   constraint manifold by O(h), so after each step they are projected in the mass metric,
//!   `[[M, G^T], [G, 0]] [dv; mu] = [0; -Phi']` (the smallest change in kinetic energy).

use super::{
    check_finite, norm_inf, Coeffs, DynamicOptions, DynamicSummary, IterationCoefficients,
    MatrixStructure, Observer, RunResult, SecondOrderSystem, Timings, Unfinished,
};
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
    factorizations: usize,
    timings: Timings,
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
    let wall = Instant::now();
    let mut sum = DynamicSummary {
        smallest_step: o.dt,
        n_reduced: sys.n(),
        linear_solver: "direct",
        ..DynamicSummary::default()
    };
    let mut jac = Jacobian {
        lu: None,
        linear_iterations: 0,
        force_direct: false,
        ck: None,
        factorizations: 0,
        timings: Timings::default(),
    };
    let res = steps(sys, q0, v0, o, observe, &mut sum, &mut jac);
    sum.wall_time = wall.elapsed().as_secs_f64();
    sum.factorizations = jac.factorizations;
    sum.linear_iterations = jac.linear_iterations;
    sum.linear_solver = jac.lu.as_ref().map_or("direct", |l| l.name());
    sum.timings = jac.timings;
    sum.peak_memory = super::peak_memory();
    Unfinished::result(res, sum)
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

/// The stepping of [`integrate_counted`], counting into `sum` (and `jac`) as it goes.
fn steps<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    q0: Vec<f64>,
    v0: Vec<f64>,
    o: &DynamicOptions,
    observe: &mut Observer<'_>,
    sum: &mut DynamicSummary,
    jac: &mut Jacobian,
) -> Result<()> {
    o.validate()?;
    if q0.len() != sys.n() || v0.len() != sys.n() {
        return Err(AncfError::input(format!(
            "the initial state and velocity must have the system's {} coordinates",
            sys.n()
        )));
    }
    let c = Coeffs::new(o.rho_inf);
    let mut projection: Option<SparseLu> = None;
    let mut st = Timings::time(&mut jac.timings.constraints, || {
        consistent_start(sys, q0, v0, o, &mut projection)
    })?;
    Timings::time(&mut jac.timings.output, || -> Result<()> {
        let r0 = sys.report(&st.q, &st.v, 0.0, 0.0)?;
        observe(&r0.info, &r0.e, &r0.ev)
    })?;
    let mut h = o.dt;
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
                Timings::time(&mut jac.timings.output, || -> Result<()> {
                    let mut r = sys.report(&st.q, &st.v, st.t, hstep)?;
                    r.info.newton_iterations = its;
                    r.info.linear_iterations = jac.linear_iterations - linear_before;
                    check_finite(&r)?;
                    observe(&r.info, &r.e, &r.ev)
                })?;
                h = (2.0 * h).min(o.dt);
            }
            Err(err) => {
                sum.rejected_steps += 1;
                jac.ck = None;
                h *= 0.5;
                sum.smallest_step = sum.smallest_step.min(h);
                if h < o.min_dt {
                    return Err(AncfError::Convergence(format!(
                        "time step rejected down to {h:.3e} < min_dt {:.1e} at t = {:.6}: {err}",
                        o.min_dt, st.t
                    )));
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
    let structure = structure_with_constraints(sys);
    // predictor: q''1 = q''0 (a linear extrapolation from the last two steps was tried: it
    // costs iterations, since q'' carries the damped high-frequency content)
    let mut acc = st.acc.clone();
    let mut lambda = st.lambda.clone();
    let (mut last_d, mut prev_d) = (f64::INFINITY, f64::INFINITY);
    let max_it = if o.reuse_jacobian {
        3 * o.max_iterations
    } else {
        o.max_iterations
    };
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
        // (Re)build the iteration matrix when there is none for this step size, when reuse is
        // off, or when the last correction did not shrink by half (slow modified Newton).
        let stale = jac.ck != Some(ck) || !o.reuse_jacobian || (it > 1 && prev_d <= 2.0 * last_d);
        if stale {
            let start = Instant::now();
            // the solver (and the preconditioner's groups) are chosen once, with the first matrix
            let choice = jac.lu.is_none().then(|| {
                let krylov = !jac.force_direct && o.linear_solver.uses_krylov(n, m > 0);
                (krylov, if krylov { sys.unknown_groups() } else { None })
            });
            let hm = sys.iteration_matrix(&q1, &v1, &lambda, t1, coeffs)?;
            let assembled = Instant::now();
            if let Some((krylov, groups)) = choice {
                jac.lu = Some(LinearSolver::new(
                    hm,
                    structure,
                    krylov,
                    groups.as_deref(),
                    o.tolerance,
                )?);
            }
            jac.lu.as_mut().expect("set above").factorize(hm)?;
            jac.timings.assembly += (assembled - start).as_secs_f64();
            jac.timings.factorization += assembled.elapsed().as_secs_f64();
            jac.ck = Some(ck);
            jac.factorizations += 1;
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
        prev_d = if stale { f64::INFINITY } else { last_d };
        last_d = norm_inf(&d[..n]);
        // (A Hairer-Wanner stop on theta/(1 - theta) |d| was tried: one iteration fewer per
        // step, but the energy drift of a free vibration at rho_inf = 1 grew from 7e-8 to 9e-5;
        // the plain test on the last correction keeps the error below theta tol.)
        let scale = 1.0 + norm_inf(&q1);
        let phi_ok = r[n..].iter().all(|p| p.abs() <= 1e3 * o.tolerance * scale);
        if ck * last_d <= o.tolerance * scale && phi_ok {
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
    }
    jac.ck = None;
    Err(AncfError::Convergence(format!(
        "Newton did not converge in {max_it} iterations at t = {t1:.6} (step {h:.3e})"
    )))
}
