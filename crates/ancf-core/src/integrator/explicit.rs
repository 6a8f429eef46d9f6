//! Explicit central differences (velocity Verlet) on a [`SecondOrderSystem`] without nonlinear
//! constraints, for comparison with the implicit scheme:
//! ```text
//! v_1/2 = v0 + h/2 a0,   q1 = q0 + h v_1/2,   a1 = -M^-1 f(q1, v_1/2, t1),   v1 = v_1/2 + h/2 a1
//! ```
//! One factorization of the constant M, no Newton; velocity-dependent forces (damping) use the
//! half-step velocity, as usual for central differences. Conditionally stable: the caller checks
//! the step against the critical step; energy growing without bound stops the run with an error.

use super::{
    save_at_stop, CheckpointHook, DynamicOptions, DynamicSummary, Observer, RunResult,
    SecondOrderSystem, Start, Unfinished,
};
use crate::checkpoint::{Counters, ExplicitState, Scheme, SchemeState};
use crate::error::{AncfError, Result};
use crate::sparse::SparseLu;
use std::time::Instant;

/// Integrate `sys` from (q0, v0); `h_crit` (the estimated critical step) is named in the error
/// of an unstable run.
pub fn integrate<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    q: Vec<f64>,
    v: Vec<f64>,
    o: &DynamicOptions,
    h_crit: f64,
    observe: &mut Observer<'_>,
) -> Result<DynamicSummary> {
    integrate_from(sys, Start::Initial(&q, &v), o, h_crit, observe, None).map_err(|u| u.error)
}

/// [`integrate`] from a [`Start`] (t = 0, or a checkpoint's state), handing the state
/// to `hook` for checkpoints (see [`super::CheckpointHook`]).
pub fn integrate_from<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    start: Start<'_>,
    o: &DynamicOptions,
    h_crit: f64,
    observe: &mut Observer<'_>,
    hook: Option<&mut CheckpointHook<'_>>,
) -> RunResult {
    let wall = Instant::now();
    let mut sum = DynamicSummary::starting(o, sys.n());
    if let Start::Resume(s) = start {
        sum.steps = s.counters.steps;
        sum.t_final = s.counters.t_final;
    }
    let res = steps(sys, start, o, h_crit, observe, &mut sum, hook);
    sum.wall_time = wall.elapsed().as_secs_f64();
    sum.peak_memory = super::peak_memory();
    Unfinished::result(res, sum)
}

/// The state for a checkpoint.
fn snapshot<S: SecondOrderSystem + ?Sized>(
    sys: &S,
    st: ExplicitState,
    sum: &DynamicSummary,
) -> SchemeState {
    SchemeState {
        scheme: Scheme::CentralDifference(st),
        counters: Counters {
            steps: sum.steps,
            factorizations: sum.factorizations,
            smallest_step: sum.smallest_step,
            t_final: sum.t_final,
            ..Counters::default()
        },
        system: sys.save_state(),
    }
}

/// Central differences need an ODE: a system with nonlinear constraints (the rigidity of free
/// bodies, joints between bodies, drivers: an index-3 DAE, whose multipliers an explicit step
/// cannot produce without a projection onto the constraint manifold) is refused, naming the
/// reason. Welded bodies (linear rows only, no multipliers) are served.
pub(crate) fn refuse_constraints<S: SecondOrderSystem + ?Sized>(sys: &S) -> Result<()> {
    let m = sys.n_constraints();
    if m > 0 {
        return Err(AncfError::input(format!(
            "the explicit integrator central_difference does not handle the {m} nonlinear \
             constraints of this system (rigidity of free bodies, joints between bodies, \
             drivers: an index-3 DAE whose multipliers need an implicit solve or a projection \
             onto the constraints); use generalized_alpha"
        )));
    }
    Ok(())
}

/// The stepping of [`integrate_from`], counting into `sum`.
fn steps<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    start: Start<'_>,
    o: &DynamicOptions,
    h_crit: f64,
    observe: &mut Observer<'_>,
    sum: &mut DynamicSummary,
    mut hook: Option<&mut CheckpointHook<'_>>,
) -> Result<()> {
    o.validate()?;
    let n = sys.n();
    refuse_constraints(sys)?;
    // only the mass is factorized: symmetric positive definite whatever `structure()` says
    // of the iteration matrix (a fluid's is not symmetric)
    let mut lu = SparseLu::new_symmetric(sys.mass())?;
    lu.factorize(sys.mass())?;
    sum.factorizations = 1;
    let zeros = vec![0.0; n];
    let accel = |sys: &S, q: &[f64], v: &[f64], t: f64| -> Result<Vec<f64>> {
        let mut a: Vec<f64> = sys
            .residual(q, v, &zeros, &[], t)?
            .iter()
            .map(|x| -x)
            .collect();
        lu.solve_in_place(&mut a)?;
        Ok(a)
    };
    let (mut t, mut q, mut v, mut a, scale) = match start {
        Start::Initial(q, v) => {
            if q.len() != n || v.len() != n {
                return Err(AncfError::input(format!(
                    "the initial state and velocity must have the system's {n} coordinates"
                )));
            }
            let a = accel(sys, q, v, 0.0)?;
            let r0 = sys.report(q, v, 0.0, 0.0)?;
            let scale = (r0.info.kinetic + r0.info.strain).abs().max(1e-12);
            observe(&r0.info, &r0.e, &r0.ev)?;
            (0.0, q.to_vec(), v.to_vec(), a, scale)
        }
        Start::Resume(s) => {
            let Scheme::CentralDifference(x) = &s.scheme else {
                return Err(AncfError::input(
                    "the checkpoint holds a generalized-alpha state; this run is central differences",
                ));
            };
            if x.q.len() != n || x.v.len() != n || x.a.len() != n {
                return Err(AncfError::input(format!(
                    "the checkpoint's state does not have the system's {n} unknowns"
                )));
            }
            sys.restore_state(&s.system);
            (x.t, x.q.clone(), x.v.clone(), x.a.clone(), x.scale)
        }
    };
    // the state after the last accepted step, for a checkpoint at a failure (an unstable
    // step, a force that cannot be evaluated): none before the first step
    let mut last_good: Option<SchemeState> = None;
    while t < o.t_end {
        let (t1, h) = super::generalized_alpha::next_time(t, o.dt, o.dt, o.t_end);
        let stepped = (|| -> Result<super::StateReport> {
            for i in 0..n {
                v[i] += 0.5 * h * a[i];
                q[i] += h * v[i];
            }
            t = t1;
            a = accel(sys, &q, &v, t)?;
            for i in 0..n {
                v[i] += 0.5 * h * a[i];
            }
            sum.steps += 1;
            sum.t_final = t;
            let r = sys.report(&q, &v, t, h)?;
            let energy = r.info.kinetic + r.info.strain;
            if !energy.is_finite() || energy > 1e6 * (scale + r.info.external_work.abs()) {
                return Err(AncfError::Convergence(format!(
                    "explicit integration unstable at t = {t:.6} (energy {energy:.3e}); the critical step was estimated at {h_crit:.3e}"
                )));
            }
            Ok(r)
        })();
        let r = match stepped {
            Ok(r) => r,
            Err(e) => {
                return Err(match last_good.take() {
                    Some(snap) => save_at_stop(&mut hook, || snap, e),
                    None => e,
                })
            }
        };
        let seen = observe(&r.info, &r.e, &r.ev);
        let state = || ExplicitState {
            t,
            q: q.clone(),
            v: v.clone(),
            a: a.clone(),
            scale,
        };
        match seen {
            Ok(()) => {}
            Err(e @ AncfError::Interrupted(_)) => {
                return Err(save_at_stop(&mut hook, || snapshot(sys, state(), sum), e))
            }
            Err(e) => return Err(e),
        }
        if let Some(hk) = hook.as_mut() {
            let snap = snapshot(sys, state(), sum);
            if hk.due(sum.steps) {
                (hk.save)(&snap)?;
            }
            last_good = Some(snap);
        }
    }
    Ok(())
}
