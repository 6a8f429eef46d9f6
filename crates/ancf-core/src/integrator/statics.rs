//! The static Newton driver: Newton's method with load stepping on a residual and a correction
//! supplied by the caller (the full and the reduced statics of [`crate::statics`] share it).
//!
//! At load factor `lam = step / load_steps` Newton iterates until
//! `|R| <= tolerance * max(lam |Q_ext|, |Q_int|)` (Q_int over all DOF, so reactions set the scale
//! when there is no applied load), or the last correction is below 1e-13 |e| (the residual of a
//! stiff model stalls at round-off, ~eps x stress x area, before a relative test is met).
//! Failure to converge is an error naming the load step, the iteration count and the residual.
//! A [`CancelToken`] in the options is looked at before every iteration: once cancelled, the
//! solve ends with [`AncfError::Interrupted`] and leaves the last converged load step's state on
//! the token ([`CancelToken::take_partial`]).

use crate::error::{AncfError, Result};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// Cancels a static solve from another thread (the Python binding's Ctrl-C): [`cancel`] sets a
/// flag the Newton loop reads before each iteration; the solve then returns
/// [`AncfError::Interrupted`] and leaves its partial result here.
///
/// [`cancel`]: CancelToken::cancel
#[derive(Debug, Default)]
pub struct CancelToken {
    cancelled: AtomicBool,
    partial: Mutex<Option<StaticSolution>>,
}

impl CancelToken {
    /// A token not cancelled, shared with the solve through [`StaticOptions::cancel`].
    pub fn new() -> Arc<Self> {
        Arc::new(Self::default())
    }

    /// Ask the solve to stop at its next iteration.
    pub fn cancel(&self) {
        self.cancelled.store(true, Ordering::SeqCst);
    }

    /// Whether [`CancelToken::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancelled.load(Ordering::SeqCst)
    }

    /// What a cancelled solve had reached: the state of its last converged load step (the
    /// initial state if none), the iterations so far, `iterations_per_step` holding the
    /// completed load steps only.
    pub fn take_partial(&self) -> Option<StaticSolution> {
        self.partial
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .take()
    }

    pub(crate) fn set_partial(&self, sol: StaticSolution) {
        *self.partial.lock().unwrap_or_else(|p| p.into_inner()) = Some(sol);
    }
}

/// Solver settings.
#[derive(Debug, Clone)]
pub struct StaticOptions {
    /// Number of equal load increments: the load factor runs `1/n, 2/n, ..., 1` (at least 1).
    pub load_steps: usize,
    /// Newton iterations allowed per load step before the solve fails.
    pub max_iterations: usize,
    /// Relative residual tolerance: converged when `|R| <= tolerance * max(lam |Q_ext|, |Q_int|)`.
    pub tolerance: f64,
    /// Initial state (default: the reference state). Fixed coordinates keep these values.
    pub initial: Option<Vec<f64>>,
    /// Stops the solve from another thread (None: it runs to its end).
    pub cancel: Option<Arc<CancelToken>>,
}

impl Default for StaticOptions {
    fn default() -> Self {
        Self {
            load_steps: 1,
            max_iterations: 25,
            tolerance: 1e-10,
            initial: None,
            cancel: None,
        }
    }
}

/// Newton with load stepping, shared by the full and the reduced statics: at load factor
/// `lam = step / load_steps`, `residual(e, lam)` gives the residual and |Q_int|, `correct(e, r)`
/// solves the tangent system and updates `e`, returning the size of the correction. Converged
/// when the residual is below `tolerance` times max(lam |Q_ext|, |Q_int|), or the correction is at the
/// round-off level of the state (the residual of a stiff model cannot fall below ~eps x stress x
/// area).
#[allow(clippy::type_complexity)]
pub(crate) fn newton_load_steps(
    o: &StaticOptions,
    f_ext_norm: f64,
    e: &mut Vec<f64>,
    residual: &mut dyn FnMut(&[f64], f64) -> Result<(Vec<f64>, f64)>,
    correct: &mut dyn FnMut(&mut Vec<f64>, &[f64]) -> Result<f64>,
) -> Result<NewtonOutcome> {
    let mut total = 0;
    let mut per_step = Vec::with_capacity(o.load_steps);
    let mut last = (0.0, 0.0);
    // the last converged state, kept only when the solve can be cancelled
    let mut converged: Option<Vec<f64>> = None;
    for step in 1..=o.load_steps {
        let lam = step as f64 / o.load_steps as f64;
        let fe_norm = lam * f_ext_norm;
        let mut it = 0;
        let mut du_norm = f64::INFINITY;
        if o.cancel.is_some() {
            converged = Some(e.clone());
        }
        loop {
            if o.cancel.as_ref().is_some_and(|c| c.is_cancelled()) {
                if let Some(c) = converged.take() {
                    *e = c;
                }
                return Ok(NewtonOutcome {
                    iterations: total,
                    per_step,
                    last,
                    cancelled: Some(format!(
                        "static solve cancelled at load step {step}/{} iteration {it}; the \
                         state of the last converged load step ({}) is the partial result",
                        o.load_steps,
                        step - 1
                    )),
                });
            }
            let (r, fint_norm) = residual(e, lam)?;
            let rn = norm(&r);
            let scale = fe_norm.max(fint_norm).max(f64::MIN_POSITIVE);
            last = (rn, scale);
            if !rn.is_finite() {
                return Err(AncfError::Convergence(format!(
                    "Newton diverged at load step {step}/{} iteration {it}: non-finite residual",
                    o.load_steps
                )));
            }
            if rn <= o.tolerance * scale || rn == 0.0 || du_norm <= 1e-13 * norm(e) {
                break;
            }
            if it >= o.max_iterations {
                return Err(AncfError::Convergence(format!(
                    "Newton did not converge at load step {step}/{} after {it} iterations: \
                     residual {rn:.3e} > {:.1e} x {scale:.3e}; try more load_steps",
                    o.load_steps, o.tolerance
                )));
            }
            du_norm = correct(e, &r)?;
            it += 1;
            total += 1;
        }
        per_step.push(it);
    }
    Ok(NewtonOutcome {
        iterations: total,
        per_step,
        last,
        cancelled: None,
    })
}

/// How a Newton with load stepping ended.
pub(crate) struct NewtonOutcome {
    pub iterations: usize,
    /// Iterations per completed load step.
    pub per_step: Vec<usize>,
    /// The last residual and its scale.
    pub last: (f64, f64),
    /// Cancelled through the options' token (the message); the state is then the last
    /// converged load step's.
    pub cancelled: Option<String>,
}

/// The Euclidean norm.
pub(crate) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The equilibrium state and how it was reached.
#[derive(Debug, Clone)]
pub struct StaticSolution {
    /// The equilibrium state (full coordinates, length `n_dofs`).
    pub e: Vec<f64>,
    /// Newton iterations summed over the load steps.
    pub iterations: usize,
    /// Newton iterations per load step.
    pub iterations_per_step: Vec<usize>,
    /// Final residual norm and the scale it was compared with.
    pub residual: f64,
    /// The scale `max(lam |Q_ext|, |Q_int|)` the residual was compared with.
    pub residual_scale: f64,
    /// Wall-clock time of the solve (s).
    pub wall_time: f64,
    /// Number of unknowns solved for (reduced coordinates after the supports and constraints).
    pub n_free: usize,
}
