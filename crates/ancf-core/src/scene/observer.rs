//! What the observer of a scene's dynamic run ([`super::Scene::run_dynamic_checkpointed`]) does at
//! each accepted step, in named steps: what it carries between steps and into a checkpoint, the
//! walls' bookkeeping, a row's values, the row of a stop held back until the checkpoint is
//! saved, and the sizes the report gives.

use super::{walls, Checkpoint, Row, RowObserver};
use crate::error::Result;
use crate::model::Model;
use crate::output::probe::Probe;

/// What the scene's observer carries from step to step.
pub(super) struct Carried<'w> {
    pub(super) step: usize,
    pub(super) max_violation: f64,
    pub(super) last: (f64, f64),
    pub(super) walls: walls::WallForces<'w>,
}

impl<'w> Carried<'w> {
    /// At t = 0, or where the checkpoint `resume` left off.
    pub(super) fn new(walls: walls::WallForces<'w>, resume: Option<&Checkpoint>) -> Result<Self> {
        let mut c = Carried {
            step: 0,
            max_violation: 0.0,
            last: (0.0, 0.0),
            walls,
        };
        if let Some(ck) = resume {
            let o = &ck.observer;
            c.step = o.step;
            c.max_violation = o.max_violation;
            c.last = o.last_energies;
            c.walls.restore(&o.walls)?;
        }
        Ok(c)
    }

    /// The checkpoint of the integrator's `state` with this observer state and the scene's
    /// identity ([`super::canonical::checkpoint_identity`]); without its `scene_name` and output state.
    pub(super) fn checkpoint(
        &self,
        scene_json: &str,
        scene_hash: &str,
        state: &crate::checkpoint::SchemeState,
    ) -> Checkpoint {
        Checkpoint {
            scene_hash: scene_hash.to_string(),
            scene: scene_json.to_string(),
            scene_name: String::new(),
            state: state.clone(),
            observer: crate::checkpoint::ObserverState {
                step: self.step,
                max_violation: self.max_violation,
                last_energies: self.last,
                walls: self.walls.save(),
            },
            output: None,
        }
    }
}

/// The values of an output row, in the order of [`super::Scene::probe_columns`]: the probes, the walls'
/// forces and work, then the [`super::TRAILING_COLUMNS`] (into `values`, cleared first).
pub(super) fn row_values(
    (probes, parts): (&[Probe], &[usize]),
    model: &Model,
    walls: &walls::WallForces<'_>,
    info: &crate::dynamics::StepInfo,
    e: &[f64],
    ev: &[f64],
    values: &mut Vec<f64>,
) -> Result<()> {
    values.clear();
    for (p, &part) in probes.iter().zip(parts) {
        p.evaluate_in_model(model, part, e, ev, values)?;
    }
    walls.evaluate(model, values)?;
    values.extend_from_slice(&info.recorded());
    Ok(())
}

/// The row of a stop at a step that is not an output step, kept until the checkpoint is saved.
pub(super) struct PendingRow {
    step: usize,
    t: f64,
    values: Vec<f64>,
    e: Vec<f64>,
    v: Vec<f64>,
}

impl PendingRow {
    pub(super) fn of(row: &Row<'_>) -> Self {
        PendingRow {
            step: row.step,
            t: row.t,
            values: row.values.to_vec(),
            e: row.e.to_vec(),
            v: row.v.to_vec(),
        }
    }
}

/// A run stopped at a step that is not an output step: the stop's row goes to `observe` now,
/// after the checkpoint (an error of `observe` replaces the stop's).
pub(super) fn hand_out_stop_row(
    res: crate::integrator::RunResult,
    pending: Option<PendingRow>,
    observe: &mut RowObserver<'_>,
    model: &Model,
) -> crate::integrator::RunResult {
    match (res, pending) {
        (Err(mut u), Some(p)) => {
            if let Err(e) = observe(&Row {
                step: p.step,
                t: p.t,
                values: &p.values,
                e: &p.e,
                v: &p.v,
                model,
            }) {
                u.error = e;
            }
            Err(u)
        }
        (res, _) => res,
    }
}

/// The mesh's and the reduction's sizes in a [`DynamicReport`].
pub(super) struct MeshReport {
    pub(super) element: String,
    pub(super) n_dofs: usize,
    pub(super) n_reduced: usize,
    pub(super) constraint_rows: usize,
    pub(super) redundant_constraints: usize,
}

pub(super) fn mesh_report(model: &Model, red: &crate::reduce::Reduction) -> MeshReport {
    // the parts' element kinds, each once ("brick", "brick+tet4"), and all their coordinates
    let mut kinds: Vec<&str> = Vec::new();
    for p in 0..model.n_parts() {
        let name = model.part(p).mesh().kind().name();
        if !kinds.contains(&name) {
            kinds.push(name);
        }
    }
    MeshReport {
        element: kinds.join("+"),
        n_dofs: model.n_dofs(),
        n_reduced: red.n_reduced,
        constraint_rows: red.rank + red.redundant.len(),
        redundant_constraints: red.redundant.len(),
    }
}
