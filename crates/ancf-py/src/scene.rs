//! `ancf.Scene`: a scene file (TOML, JSON or a dict with its sections) read, edited and run by
//! the core; a run's probe series and summary come back as numpy arrays and dicts.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyList, PyTuple};

use crate::convert::{args, opt_finite, opt_int_in, to_array1, to_array2};
use crate::error::named;
use crate::error::{self, IntoPy};
use crate::run::{interruptible, set_status, unfinished, Stop, Watch};
use ancf_core::checkpoint::Checkpoint;
use ancf_core::output::run_files::{write_failure_summary, RunFiles, RunStatus};
use ancf_core::scene::FailedRun;
use std::path::{Path, PathBuf};

/// Every float in a scene dict finite, else a `SceneError` naming its path
/// (`body[0].velocity[2]`): JSON has no NaN, so the parser would only cite a column of an
/// internal text.
fn check_numbers(py: Python<'_>, obj: &Bound<'_, PyAny>, path: &str) -> PyResult<()> {
    if let Ok(d) = obj.cast::<PyDict>() {
        for (k, v) in d.iter() {
            let key: String = k.str()?.extract()?;
            let sub = if path.is_empty() {
                key
            } else {
                format!("{path}.{key}")
            };
            check_numbers(py, &v, &sub)?;
        }
    } else if let Ok(l) = obj.cast::<PyList>() {
        for (i, v) in l.iter().enumerate() {
            check_numbers(py, &v, &format!("{path}[{i}]"))?;
        }
    } else if let Ok(t) = obj.cast::<PyTuple>() {
        for (i, v) in t.iter().enumerate() {
            check_numbers(py, &v, &format!("{path}[{i}]"))?;
        }
    } else if let Ok(f) = obj.cast::<PyFloat>() {
        let v = f.value();
        if !v.is_finite() {
            return Err(error::to_py(
                py,
                ancf_core::AncfError::Scene(format!("{path} must be a finite number, got {v}")),
            ));
        }
    }
    Ok(())
}

/// A JSON parser message `... at line 1 column N` about the internal text of a scene dict,
/// with the position replaced by the dict path there (`mesh.cells[0]: ...`): the user never
/// saw that text.
fn cite_path(msg: &str, text: &str) -> String {
    let Some(at) = msg.rfind(" at line 1 column ") else {
        return msg.to_string();
    };
    let Ok(col) = msg[at + " at line 1 column ".len()..]
        .trim()
        .parse::<usize>()
    else {
        return msg.to_string();
    };
    let path = json_path_at(text, col);
    let head = &msg[..at];
    if path.is_empty() {
        head.to_string()
    } else {
        format!("{path}: {head}")
    }
}

/// The key path (`body[0].velocity[2]`) of the value at the 1-based character `col` of a
/// one-line JSON text.
fn json_path_at(text: &str, col: usize) -> String {
    enum Frame {
        Object(Option<String>),
        Array(usize),
    }
    let mut stack: Vec<Frame> = Vec::new();
    let mut expecting_key = false;
    let mut chars = text.chars().take(col.saturating_sub(1)).peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' => {
                let mut s = String::new();
                while let Some(d) = chars.next() {
                    match d {
                        '\\' => {
                            if let Some(x) = chars.next() {
                                s.push(x);
                            }
                        }
                        '"' => break,
                        _ => s.push(d),
                    }
                }
                if expecting_key {
                    if let Some(Frame::Object(k)) = stack.last_mut() {
                        *k = Some(s);
                    }
                    expecting_key = false;
                }
            }
            '{' => {
                stack.push(Frame::Object(None));
                expecting_key = true;
            }
            '[' => stack.push(Frame::Array(0)),
            '}' | ']' => {
                stack.pop();
            }
            ',' => match stack.last_mut() {
                Some(Frame::Array(n)) => *n += 1,
                Some(Frame::Object(_)) => expecting_key = true,
                None => {}
            },
            _ => {}
        }
    }
    let mut out = String::new();
    for f in &stack {
        match f {
            Frame::Object(Some(k)) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Frame::Object(None) => {}
            Frame::Array(n) => out.push_str(&format!("[{n}]")),
        }
    }
    out
}

/// A scene file (TOML): `Scene.from_file(path)`, `Scene.from_toml(text)`,
/// `Scene.from_dict(d)`, `scene.run()`.
#[pyclass(name = "Scene", module = "ancf._ancf", frozen)]
pub struct PyScene {
    inner: ancf_core::scene::Scene,
    /// The name summary.json gives the scene: its file, or where it came from.
    name: String,
}

#[pymethods]
impl PyScene {
    /// A scene from a TOML (or JSON) file.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        Ok(Self {
            inner: ancf_core::scene::Scene::from_file(&path).py(py)?,
            name: path.display().to_string(),
        })
    }
    /// A scene from TOML text.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        Ok(Self {
            inner: ancf_core::scene::Scene::from_toml_named(text, "<Scene.from_toml>").py(py)?,
            name: "<Scene.from_toml>".into(),
        })
    }
    /// A scene from a dict with the scene file's sections (`{"mesh": {...}, "body": [...]}`),
    /// e.g. built in Python or read with `tomllib`.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Self> {
        check_numbers(py, d, "")?;
        let text: String = py
            .import("json")?
            .call_method1("dumps", (d,))
            .map_err(|e| {
                error::to_py(
                    py,
                    ancf_core::AncfError::Scene(format!(
                        "the scene dict must hold dicts, lists, strings, numbers and booleans only ({e})"
                    )),
                )
            })?
            .extract()?;
        let scene = ancf_core::scene::Scene::from_json(&text).map_err(|e| match e {
            ancf_core::AncfError::Scene(m) => ancf_core::AncfError::Scene(cite_path(&m, &text)),
            other => other,
        });
        Ok(Self {
            inner: scene.py(py)?,
            name: "<Scene.from_dict>".into(),
        })
    }
    /// The scene as a dict (all fields, defaults filled in): edit it and pass it back to
    /// `Scene.from_dict`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.inner.to_json().py(py)?;
        py.import("json")?.call_method1("loads", (text,))
    }
    /// Whether the scene has a [dynamics] section.
    #[getter]
    fn is_dynamic(&self) -> bool {
        self.inner.dynamics.is_some()
    }
    /// A copy with other dynamic settings (any left None keep their value).
    #[pyo3(signature = (dt = None, rho_inf = None, t_end = None, output_every = None))]
    fn with_dynamics(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = args::opt_float::dt)] dt: Option<f64>,
        #[pyo3(from_py_with = args::opt_float::rho_inf)] rho_inf: Option<f64>,
        #[pyo3(from_py_with = args::opt_float::t_end)] t_end: Option<f64>,
        #[pyo3(from_py_with = args::opt_int::output_every)] output_every: Option<i64>,
    ) -> PyResult<Self> {
        let dt = opt_finite(py, dt, "dt")?;
        let rho_inf = opt_finite(py, rho_inf, "rho_inf")?;
        let t_end = opt_finite(py, t_end, "t_end")?;
        let output_every = opt_int_in(py, output_every, "output_every", 1, usize::MAX)?;
        let mut s = self.inner.clone();
        let d = s.dynamics.as_mut().ok_or_else(|| {
            error::to_py(
                py,
                ancf_core::AncfError::Scene("the scene has no [dynamics] section".into()),
            )
        })?;
        if let Some(v) = dt {
            d.dt = v;
        }
        if let Some(v) = rho_inf {
            d.rho_inf = v;
        }
        if let Some(v) = t_end {
            d.t_end = v;
        }
        if let Some(v) = output_every {
            d.output_every = v;
        }
        s.output.vtu_every = 0;
        Ok(Self {
            inner: s,
            name: self.name.clone(),
        })
    }
    /// A copy on the mesh of `cells` (nx, ny, nz), as a study's mesh ladder takes it: on
    /// another mesh the probes' element indices are dropped, so each gradient jump is found
    /// from its point (and direction) on the new mesh.
    fn on_cells(&self, py: Python<'_>, cells: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self {
            inner: self.inner.on_cells(crate::mesh::cells_from(py, cells)?),
            name: self.name.clone(),
        })
    }
    /// Run the scene. Dynamic: a dict with `t` (n,), one (n,) array per probe column (names as
    /// in probes.csv, e.g. `A_x`, `B_dF11`, then kinetic, strain_energy, external_work,
    /// dissipated, violation, newton), `state` (n,) the last full state (mesh coordinates,
    /// then 12 per body), with `states=True` also `states` (n_rows, n) at every row, and
    /// `summary` (every field of summary.json plus `wall_time` and `status`). Rows come every
    /// `output_every` steps. `callback(step_info)` is called at every row (step_info: t, step,
    /// newton, the energies, violation, `values` (dict of the probe columns), state); a true
    /// return stops the run (status "stopped"). Static: `e` (alias `state`) and `summary`.
    /// `progress=True` shows a tqdm bar over the simulated time (if tqdm is installed).
    /// `out_dir`: write the files `ancf run --out DIR` writes (probes.csv, VTU frames,
    /// series.pvd, summary.json; static: summary.json, state.csv, deformed.vtu), also when
    /// the run fails or is interrupted (summary.json with the status and the error).
    /// Ctrl-C raises `ancf.RunInterrupted` with the result so far as `.partial`.
    /// A dynamic run with `out_dir` writes `checkpoint.bin` every `output.checkpoint_every`
    /// steps and when it stops early; `resume=True` continues the run in `out_dir` from it
    /// (as `ancf run --resume DIR`: the scene must be the checkpoint's; the files continue, and
    /// the dict holds the rows of this call), bitwise the uninterrupted run.
    #[pyo3(signature = (callback = None, states = false, progress = false, out_dir = None, resume = false))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        callback: Option<Py<PyAny>>,
        states: bool,
        progress: bool,
        out_dir: Option<PathBuf>,
        resume: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        crate::run::inline_rayon();
        if resume {
            return self.resume(py, callback, states, progress, out_dir);
        }
        if let Some(cb) = &callback {
            if !cb.bind(py).is_callable() {
                return Err(pyo3::exceptions::PyTypeError::new_err(
                    "callback must be callable",
                ));
            }
        }
        let files = match &out_dir {
            None => None,
            Some(dir) => Some(self.create_files(py, dir)?),
        };
        let Some(d) = &self.inner.dynamics else {
            return self.run_static(py, files);
        };
        self.run_dynamic_progress(py, callback, states, progress, files, d.t_end, None)
    }
}

impl PyScene {
    /// A dynamic run, with a tqdm bar over `t_end` if asked.
    #[allow(clippy::too_many_arguments)]
    fn run_dynamic_progress<'py>(
        &self,
        py: Python<'py>,
        callback: Option<Py<PyAny>>,
        states: bool,
        progress: bool,
        files: Option<RunFiles>,
        t_end: f64,
        resume: Option<&Checkpoint>,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !progress {
            return self.run_dynamic(py, callback, states, files, resume);
        }
        let cb = callback.map_or_else(|| py.None(), |c| c.clone_ref(py));
        let (on_step, close): (Py<PyAny>, Py<PyAny>) = py
            .import("ancf._progress")?
            .call_method1("wrap", (cb, t_end, "Scene.run"))?
            .extract()?;
        let out = self.run_dynamic(py, Some(on_step), states, files, resume);
        close.call0(py)?;
        out
    }

    /// `run(out_dir=..., resume=True)`: the folder's checkpoint, checked against this scene.
    fn resume<'py>(
        &self,
        py: Python<'py>,
        callback: Option<Py<PyAny>>,
        states: bool,
        progress: bool,
        out_dir: Option<PathBuf>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let Some(dir) = out_dir else {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "resume=True needs out_dir: the folder of the run to continue",
            ));
        };
        let Some(d) = &self.inner.dynamics else {
            return Err(error::to_py(
                py,
                named(
                    "resume",
                    ancf_core::AncfError::Input(
                        "only a dynamic run can be resumed (the scene has no [dynamics])".into(),
                    ),
                ),
            ));
        };
        let named_err = |e| error::to_py(py, named("resume", e));
        let ck = RunFiles::read_checkpoint(&dir).map_err(named_err)?;
        let files =
            RunFiles::resume_checkpoint(&dir, &self.inner, &self.name, &ck).map_err(named_err)?;
        self.run_dynamic_progress(
            py,
            callback,
            states,
            progress,
            Some(files),
            d.t_end,
            Some(&ck),
        )
    }
}

/// A run folder's error as a Python error (the folder could not be written).
fn files_error(py: Python<'_>, e: ancf_core::AncfError) -> PyErr {
    error::to_py(py, named("out_dir", e))
}

impl PyScene {
    /// The run folder `dir` (summary.json with the error if even that fails).
    fn create_files(&self, py: Python<'_>, dir: &Path) -> PyResult<RunFiles> {
        RunFiles::create(dir, &self.inner, &self.name).map_err(|e| {
            let msg = e.to_string();
            // best effort: the folder may be what cannot be written
            let _ = write_failure_summary(dir, &self.name, RunStatus::Failed, &msg);
            files_error(py, e)
        })
    }

    /// A static run (on a worker thread, so Ctrl-C returns at once), its files if asked.
    fn run_static<'py>(
        &self,
        py: Python<'py>,
        mut files: Option<RunFiles>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let scene = self.inner.clone();
        let solved = interruptible(py, "Scene.run", move || scene.run_static());
        let (rep, sol, model) = match solved {
            Ok(Ok(r)) => r,
            Ok(Err(e)) => {
                if let Some(f) = files.as_mut() {
                    let _ = f.finish_failed(RunStatus::of_error(&e), &e.to_string(), None);
                }
                return Err(error::to_py(py, e));
            }
            Err(err) => {
                if let Some(f) = files.as_mut() {
                    let _ = f.finish_failed(RunStatus::Interrupted, &err.to_string(), None);
                }
                return Err(err);
            }
        };
        if let Some(f) = files.as_mut() {
            f.finish_static(&rep, &model, &sol.e)
                .map_err(|e| files_error(py, e))?;
        }
        let out = PyDict::new(py);
        out.set_item("e", to_array1(py, sol.e.clone()))?;
        out.set_item("state", out.get_item("e")?)?;
        let text = serde_json::to_string(&rep)
            .map_err(|e| error::input_error(py, format!("the static report: {e}")))?;
        let summary = py.import("json")?.call_method1("loads", (text,))?;
        summary.set_item("wall_time", rep.wall_time_s)?;
        summary.set_item("warnings", PyList::empty(py))?;
        out.set_item("summary", summary)?;
        set_status(&out, "finished")?;
        Ok(out)
    }
}

/// The rows of a dynamic scene run as they arrive.
#[derive(Default)]
struct Rows {
    t: Vec<f64>,
    data: Vec<Vec<f64>>,
    keep_states: bool,
    states: Vec<f64>,
    last_e: Vec<f64>,
    last_step: usize,
}

impl Rows {
    fn push(&mut self, step: usize, t: f64, values: &[f64], e: &[f64]) {
        self.t.push(t);
        for (d, x) in self.data.iter_mut().zip(values) {
            d.push(*x);
        }
        if self.keep_states {
            self.states.extend_from_slice(e);
        }
        self.last_e.clear();
        self.last_e.extend_from_slice(e);
        self.last_step = step;
    }

    fn to_dict<'py>(&self, py: Python<'py>, cols: &[String]) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        out.set_item("t", to_array1(py, self.t.clone()))?;
        for (c, d) in cols.iter().zip(&self.data) {
            out.set_item(c, to_array1(py, d.clone()))?;
        }
        out.set_item("state", to_array1(py, self.last_e.clone()))?;
        if self.keep_states {
            let n = self.last_e.len().max(1);
            out.set_item(
                "states",
                to_array2(py, self.states.clone(), self.t.len(), n),
            )?;
        }
        Ok(out)
    }
}

/// The information handed to `Scene.run`'s callback at a row.
fn row_info<'py>(
    py: Python<'py>,
    cols: &[String],
    step: usize,
    t: f64,
    values: &[f64],
    e: &[f64],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", t)?;
    d.set_item("step", step)?;
    let row = PyDict::new(py);
    for (c, v) in cols.iter().zip(values) {
        row.set_item(c, v)?;
    }
    // the trailing columns (energies, violation, Newton iterations) at the top level too
    for name in ancf_core::scene::TRAILING_COLUMNS {
        d.set_item(name, row.get_item(name)?)?;
    }
    d.set_item("values", row)?;
    d.set_item("state", to_array1(py, e.to_vec()))?;
    Ok(d)
}

impl PyScene {
    fn run_dynamic<'py>(
        &self,
        py: Python<'py>,
        callback: Option<Py<PyAny>>,
        states: bool,
        mut files: Option<RunFiles>,
        resume: Option<&Checkpoint>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let cols = self.inner.probe_columns();
        let mut rows = Rows {
            data: vec![Vec::new(); cols.len()],
            keep_states: states,
            ..Rows::default()
        };
        let watch = Watch::new(callback);
        // the core's run path (the CLI's): rows to the files, checkpoints, then to `rows` and
        // the callback
        let result = py.detach(|| {
            self.inner.run_dynamic_files(
                files.as_mut(),
                resume,
                &mut |row| {
                    let (step, t, values, e) = (row.step, row.t, row.values, row.e);
                    rows.push(step, t, values, e);
                    if watch.has_callback() {
                        watch.step(|py| row_info(py, &cols, step, t, values, e))
                    } else {
                        Ok(())
                    }
                },
                // Ctrl-C is seen after every step, not only at the rows
                &mut |_| watch.signalled(),
            )
        });
        let out = rows.to_dict(py, &cols)?;
        // every field of the run summary (as in summary.json), plus `wall_time`; a run that
        // ended early has the same counters, up to where it got
        let summary_of = |rep: &ancf_core::scene::DynamicReport| -> PyResult<Bound<'py, PyAny>> {
            let text = ancf_core::scene::report_json(rep).py(py)?;
            let summary = py.import("json")?.call_method1("loads", (text,))?;
            summary.set_item("wall_time", rep.wall_time_s)?;
            Ok(summary)
        };
        let status = match result {
            Ok(rep) => {
                if let Some(f) = files.as_mut() {
                    f.finish_dynamic(&rep).map_err(|e| files_error(py, e))?;
                }
                out.set_item("summary", summary_of(&rep)?)?;
                "finished"
            }
            Err(failed) => {
                let FailedRun { error: e, report } = *failed;
                let stop = watch.into_stop();
                if let Some(f) = files.as_mut() {
                    let status = match stop {
                        Some(Stop::Interrupt) => RunStatus::Interrupted,
                        Some(Stop::Callback) => RunStatus::Stopped,
                        Some(Stop::Raised(_)) => RunStatus::Failed,
                        None => RunStatus::of_error(&e),
                    };
                    let msg = match &stop {
                        Some(Stop::Raised(err)) => format!("the callback raised: {err}"),
                        Some(Stop::Callback) => "stopped by the callback".to_string(),
                        _ => e.to_string(),
                    };
                    let _ = f.finish_failed(status, &msg, report.as_ref());
                }
                let t_last = rows.t.last().copied().unwrap_or(0.0);
                let summary = match &report {
                    Some(rep) => summary_of(rep)?,
                    None => {
                        // it failed before its first step: no counters yet
                        let summary = PyDict::new(py);
                        summary.set_item("steps", 0)?;
                        summary.set_item("t_final", t_last)?;
                        summary.into_any()
                    }
                };
                summary.set_item("t_last", t_last)?;
                out.set_item("summary", summary)?;
                let at = format!("at t = {t_last} (step {})", rows.last_step);
                unfinished(py, stop, e, &out, &at)?
            }
        };
        set_status(&out, status)?;
        Ok(out)
    }
}
