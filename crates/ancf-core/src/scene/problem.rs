//! The dynamic problem every front end fills, and its one run (issue 19).
//!
//! A [`Problem`] is a model, its container walls and a [`DynamicRun`] (the reduction, the
//! initial state, the located probes, the options, the bodies). The scene path fills it from
//! a spec ([`super::build::dynamic_run`]); the Python `Model.simulate` fills it from its
//! arguments ([`Problem::flexible`]). Both then run it here, so they share the recorder: the
//! row of an output step is the probes' values, the walls' forces and work, then the step's
//! [`super::TRAILING_COLUMNS`], and the checkpoints, the stop requests and the row of a stop
//! are handled once.

use super::build::{DynamicRun, Wall};
use super::observer::{hand_out_stop_row, row_values, Carried, PendingRow};
use super::spec::IntegratorKind;
use super::walls::WallForces;
use super::{CheckpointPlan, Row, RowObserver};
use crate::dynamics::{DynamicOptions, RunStart, Scheme};
use crate::error::{AncfError, Result};
use crate::integrator::RunResult;
use crate::model::Model;
use crate::output::probe::Probe;
use crate::reduce::Reduction;

/// A dynamic problem ready to run.
pub struct Problem<'m> {
    /// The flexible model.
    pub model: &'m Model,
    /// The container's walls (empty without one).
    pub walls: &'m [Wall],
    /// The reduction, the initial state, the probes, the options and the bodies.
    pub run: DynamicRun<'m>,
}

/// What a run of a [`Problem`] leaves: the integrator's result and what the observer carried.
pub struct Outcome {
    /// The run's counters, or the error that ended it with the counters up to there.
    pub result: RunResult,
    /// The largest constraint violation over the accepted steps.
    pub max_violation: f64,
    /// The kinetic and strain energy of the last accepted step.
    pub last_energies: (f64, f64),
}

impl<'m> Problem<'m> {
    /// The mesh alone (no bodies, no walls), the implicit scheme, a row every accepted step:
    /// what Python's `Model.simulate` fills from its arguments. `probes`: each with the part it
    /// is located in ([`Probe::at_point_in_model`]).
    pub fn flexible(
        model: &'m Model,
        reduction: Reduction,
        e0: Vec<f64>,
        v0: Vec<f64>,
        probes: Vec<(usize, Probe)>,
        options: DynamicOptions,
    ) -> Self {
        let (probe_parts, probes) = probes.into_iter().unzip();
        Problem {
            model,
            walls: &[],
            run: DynamicRun {
                system: None,
                reduction,
                e0,
                v0,
                probe_parts,
                probes,
                options,
                integrator: IntegratorKind::GeneralizedAlpha,
                output_every: 1,
            },
        }
    }

    /// Run the problem, handing each output row to `observe`. `stop(step)` is asked after every
    /// accepted step; when it says true the step's row goes to `observe` (after the checkpoint,
    /// if any, was saved) and the run ends with [`AncfError::Interrupted`]. With a `plan`, a
    /// checkpoint (carrying the scene's `identity`: its canonical JSON and hash) goes to
    /// `plan.save` every `plan.every` steps and when the run stops early, and the run starts
    /// from `plan.resume` if given.
    pub fn run(
        &self,
        observe: &mut RowObserver<'_>,
        stop: &mut dyn FnMut(usize) -> bool,
        mut plan: Option<CheckpointPlan<'_>>,
        identity: (&str, &str),
    ) -> Result<Outcome> {
        let model = self.model;
        let DynamicRun {
            system,
            reduction: red,
            e0,
            v0,
            probes,
            probe_parts,
            options: opts,
            integrator,
            output_every,
        } = &self.run;
        let (t_end, output_every) = (opts.t_end, (*output_every).max(1));
        let resume = plan.as_ref().and_then(|p| p.resume);
        let mut walls = WallForces::new(model, self.walls, red, opts, system.is_none())?;
        if let Some(sys) = system.as_ref().filter(|s| s.n_carried_walls() > 0) {
            // a container carried by a body: the walls' forces are their rows' multipliers
            walls.carried_by(crate::multibody::AugmentedSystem::new(sys, red, e0, opts)?);
        }
        let carried = std::cell::RefCell::new(Carried::new(walls, resume)?);
        // the row of a stop at a step that is not an output step: handed out after the save
        let mut pending: Option<PendingRow> = None;
        let mut values = Vec::new();
        let mut record = |info: &crate::dynamics::StepInfo, e: &[f64], ev: &[f64]| -> Result<()> {
            let mut c = carried.borrow_mut();
            c.max_violation = c.max_violation.max(info.constraint_violation);
            c.last = (info.kinetic, info.strain);
            let step = c.step;
            let stopped = stop(step);
            c.walls.step(info.t, e, ev)?;
            let regular = step.is_multiple_of(output_every) || info.t >= t_end;
            let mut row = || -> Result<()> {
                if !(stopped || regular) {
                    return Ok(());
                }
                row_values(
                    (probes, probe_parts),
                    model,
                    &c.walls,
                    info,
                    e,
                    ev,
                    &mut values,
                )?;
                let row = Row {
                    step,
                    t: info.t,
                    values: &values,
                    e,
                    v: ev,
                    model,
                };
                if regular {
                    observe(&row)
                } else {
                    pending = Some(PendingRow::of(&row));
                    Ok(())
                }
            };
            let seen = row();
            // the step is done whatever the observer said: an observer that stops the run
            // (the Python callback's `Interrupted`) is followed by the checkpoint of this
            // step, whose observer state must count it (else the resumed run's rows and
            // output steps come one step late)
            c.step += 1;
            seen?;
            if stopped {
                return Err(AncfError::Interrupted(format!(
                    "stopped at t = {:.6} (step {step}) on request",
                    info.t
                )));
            }
            Ok(())
        };
        let every = plan.as_ref().map_or(0, |p| p.every);
        let has_plan = plan.is_some();
        let (scene_json, scene_hash) = identity;
        let mut save_state = |state: &crate::checkpoint::SchemeState| -> Result<()> {
            let Some(p) = plan.as_mut() else {
                return Ok(());
            };
            (p.save)(carried.borrow().checkpoint(scene_json, scene_hash, state))
        };
        let mut hook = crate::integrator::CheckpointHook {
            every,
            save: &mut save_state,
        };
        let hook = has_plan.then_some(&mut hook);
        let start = RunStart {
            resume: resume.map(|ck| &ck.state),
            ..RunStart::new(red, e0, v0, opts)
        };
        let scheme = match integrator {
            IntegratorKind::CentralDifference => Scheme::CentralDifference,
            IntegratorKind::GeneralizedAlpha => Scheme::GeneralizedAlpha,
        };
        let res = match system {
            None => model.simulate_from(scheme, start, &mut record, hook),
            Some(sys) => sys.simulate_from(scheme, start, &mut record, hook),
        };
        let result = hand_out_stop_row(res, pending.take(), observe, model);
        let c = carried.into_inner();
        Ok(Outcome {
            result,
            max_violation: c.max_violation,
            last_energies: c.last,
        })
    }
}
