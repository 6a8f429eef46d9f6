//! The results of `Model.simulate` and `Model.solve_static` as Python dicts: the series a
//! dynamic run records, its summary, and the static solve on a worker thread that Ctrl-C
//! cancels.

use ancf_core::dynamics::DynamicOptions;
use ancf_core::scene::{Row, TRAILING_COLUMNS};
use ancf_core::{CancelToken, StaticOptions, StaticSolution};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::*;
use crate::error::{self, input_error, IntoPy};
use crate::run::{set_status, unfinished, Watch};

/// The series a dynamic run records per step (columns of `Model.simulate`'s dict), the kept
/// states and the last state.
#[derive(Default)]
pub(crate) struct Series {
    columns: Vec<[f64; 1 + TRAILING_COLUMNS.len()]>,
    probes: Vec<f64>,
    /// Keep the full state every `states_every` steps (0: none).
    states_every: usize,
    states: Vec<f64>,
    states_t: Vec<f64>,
    last_e: Vec<f64>,
    last_v: Vec<f64>,
}

impl Series {
    /// A series keeping the full state every `states_every` steps (0: none).
    pub(crate) fn keeping(states_every: usize) -> Self {
        Self {
            states_every,
            ..Self::default()
        }
    }

    /// An output row: `values` holds the probes' `n_probe_values`, then the recorded values.
    pub(crate) fn push(&mut self, row: &Row<'_>, n_probe_values: usize) {
        let step = self.columns.len();
        let (probes, recorded) = row.values.split_at(n_probe_values);
        let mut r = [row.t; 1 + TRAILING_COLUMNS.len()];
        r[1..].copy_from_slice(recorded);
        self.columns.push(r);
        self.probes.extend_from_slice(probes);
        if self.states_every > 0 && step.is_multiple_of(self.states_every) {
            self.states.extend_from_slice(row.e);
            self.states_t.push(row.t);
        }
        self.last_e.clear();
        self.last_e.extend_from_slice(row.e);
        self.last_v.clear();
        self.last_v.extend_from_slice(row.v);
    }

    /// The series as a dict of numpy arrays; `probes` is (steps, n_probes, 3); `state` and
    /// `velocity` the last (n,), `states` (k, n) at `states_t` (k,) when asked for.
    pub(crate) fn to_dict<'py>(
        &self,
        py: Python<'py>,
        n_probes: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        // `t`, then the columns after the probes of a scene's probes.csv
        for (k, name) in std::iter::once("t").chain(TRAILING_COLUMNS).enumerate() {
            let col: Vec<f64> = self.columns.iter().map(|r| r[k]).collect();
            out.set_item(name, to_array1(py, col))?;
        }
        // the older name of the strain energy series
        out.set_item("strain", out.get_item("strain_energy")?)?;
        let shape = (self.columns.len(), n_probes, 3);
        out.set_item("probes", to_array3(py, self.probes.clone(), shape))?;
        out.set_item("state", to_array1(py, self.last_e.clone()))?;
        out.set_item("velocity", to_array1(py, self.last_v.clone()))?;
        if self.states_every > 0 {
            let n = self.last_e.len().max(1);
            let k = self.states_t.len();
            out.set_item("states", to_array2(py, self.states.clone(), k, n))?;
            out.set_item("states_t", to_array1(py, self.states_t.clone()))?;
        }
        Ok(out)
    }
}

/// The per-step information handed to `simulate`'s callback: t, step, newton, the energies,
/// violation and copies of the state and velocity (n,).
pub(crate) fn step_info<'py>(
    py: Python<'py>,
    row: &Row<'_>,
    n_probe_values: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", row.t)?;
    d.set_item("step", row.step)?;
    for (name, v) in TRAILING_COLUMNS.iter().zip(&row.values[n_probe_values..]) {
        if *name == "newton" {
            // a count: an int, as the summary's
            d.set_item(name, *v as usize)?;
        } else {
            d.set_item(name, v)?;
        }
    }
    d.set_item("state", to_array1(py, row.e.to_vec()))?;
    d.set_item("velocity", to_array1(py, row.v.to_vec()))?;
    Ok(d)
}

/// The summary of a run into `out` (top level, as before, and as `out["summary"]`), or on
/// failure the error carrying `out` (the series computed so far) as `err.partial`.
pub(crate) fn finish_run<'py>(
    py: Python<'py>,
    out: Bound<'py, PyDict>,
    opts: &DynamicOptions,
    result: ancf_core::dynamics::RunResult,
    watch: Watch,
) -> PyResult<Bound<'py, PyDict>> {
    let summary = PyDict::new(py);
    out.set_item("summary", &summary)?;
    summary.set_item("n_reduced", out.get_item("n_reduced")?)?;
    // a run that ended early has the same counters, up to where it got
    let (sum, error) = match result {
        Ok(sum) => (sum, None),
        Err(u) => (u.summary, Some(u.error)),
    };
    summary.set_item("steps", sum.steps)?;
    summary.set_item("rejected_steps", sum.rejected_steps)?;
    summary.set_item("newton_iterations", sum.newton_iterations)?;
    summary.set_item("factorizations", sum.factorizations)?;
    summary.set_item("linear_solver", sum.linear_solver)?;
    summary.set_item("linear_iterations", sum.linear_iterations)?;
    summary.set_item("wall_time", sum.wall_time)?;
    summary.set_item("t_final", sum.t_final)?;
    summary.set_item("smallest_step", sum.smallest_step)?;
    let t = sum.timings;
    let split = PyDict::new(py);
    for (k, v) in [
        ("residual", t.residual),
        ("assembly", t.assembly),
        ("factorization", t.factorization),
        ("solve", t.solve),
        ("constraints", t.constraints),
        ("output", t.output),
    ] {
        split.set_item(k, v)?;
    }
    summary.set_item("time_split_s", split)?;
    summary.set_item("peak_memory_bytes", sum.peak_memory)?;
    summary.set_item("warnings", ancf_core::integrator::run_warnings(opts, &sum))?;
    copy_summary(&out, &summary)?;
    let status = match error {
        None => "finished",
        Some(e) => {
            let at = format!("at t = {} after {} steps", sum.t_final, sum.steps);
            unfinished(py, watch.into_stop(), e, &out, &at)?
        }
    };
    set_status(&out, status)?;
    Ok(out)
}

/// The summary's counters also at the top level of the result (where scripts read them).
pub(crate) fn copy_summary(out: &Bound<'_, PyDict>, summary: &Bound<'_, PyDict>) -> PyResult<()> {
    for (k, v) in summary.iter() {
        out.set_item(k, v)?;
    }
    Ok(())
}

/// Run a static solve (`solve(opts)`, `opts` carrying a fresh cancel token) on a worker thread
/// with the GIL released, checking the signals every 50 ms. On Ctrl-C the token is cancelled,
/// the solve stops at its next Newton iteration and is waited for (nothing goes on in the
/// background), and `ancf.RunInterrupted` is raised with `.partial`: the state of the last
/// converged load step as `"e"`, the solve info so far (`iterations`, `iterations_per_step` of
/// the completed load steps, ...), `load_steps_done`, `load_factor` and `status`
/// ("interrupted").
pub(crate) fn cancellable_static(
    py: Python<'_>,
    mut opts: StaticOptions,
    solve: impl FnOnce(StaticOptions) -> ancf_core::Result<StaticSolution> + Send + 'static,
) -> PyResult<StaticSolution> {
    use std::sync::mpsc;
    use std::time::Duration;
    let token = CancelToken::new();
    opts.cancel = Some(token.clone());
    let load_steps = opts.load_steps;
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("ancf solve_static".into())
        .spawn(move || {
            let _ = tx.send(solve(opts));
        })
        .map_err(|e| input_error(py, format!("cannot start the solve_static thread: {e}")))?;
    let watch = token.clone();
    let interrupted = py.detach(move || loop {
        match rx.recv_timeout(Duration::from_millis(50)) {
            Ok(v) => return Ok(v),
            Err(mpsc::RecvTimeoutError::Timeout) => {
                if let Err(e) = Python::attach(|py| py.check_signals()) {
                    watch.cancel();
                    // the solve ends at its next iteration: wait for it
                    return Err(Box::new((e, rx.recv().ok())));
                }
            }
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Ok(Err(ancf_core::AncfError::Convergence(
                    "the solve_static thread stopped without a result (an internal error)".into(),
                )))
            }
        }
    });
    let (signal_error, result) = match interrupted {
        Ok(result) => return result.py(py),
        Err(x) => *x,
    };
    let why = match result {
        // it finished before it saw the token: the result stands
        Some(Ok(sol)) => return Ok(sol),
        Some(Err(ancf_core::AncfError::Interrupted(why))) => why,
        Some(Err(other)) => return Err(error::to_py(py, other)),
        None => "the solve_static thread stopped without a result".into(),
    };
    if !signal_error.is_instance_of::<pyo3::exceptions::PyKeyboardInterrupt>(py) {
        // another exception from a signal handler: that one
        return Err(signal_error);
    }
    let err = error::to_py(
        py,
        ancf_core::AncfError::Interrupted(format!(
            "solve_static interrupted (Ctrl-C): {why}; the result up to there is on .partial"
        )),
    );
    if let Some(sol) = token.take_partial() {
        let partial = PyDict::new(py);
        static_info(&sol, &partial)?;
        let done = sol.iterations_per_step.len();
        partial.set_item("load_steps_done", done)?;
        partial.set_item("load_factor", done as f64 / load_steps as f64)?;
        partial.set_item("e", to_array1(py, sol.e))?;
        set_status(&partial, "interrupted")?;
        let _ = err.value(py).setattr("partial", partial);
    }
    Err(err)
}

/// How a static solution was reached, into `info`.
pub(crate) fn static_info(sol: &StaticSolution, info: &Bound<'_, PyDict>) -> PyResult<()> {
    info.set_item("iterations", sol.iterations)?;
    info.set_item("iterations_per_step", sol.iterations_per_step.clone())?;
    info.set_item("residual", sol.residual)?;
    info.set_item("residual_scale", sol.residual_scale)?;
    info.set_item("wall_time", sol.wall_time)?;
    info.set_item("n_free", sol.n_free)?;
    Ok(())
}
