//! `ancf.Scene`: a scene file (TOML, JSON or a dict with its sections) read, edited and run by
//! the core; a run's probe series and summary come back as numpy arrays and dicts.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::to_array1;
use crate::error::{self, IntoPy};

/// A scene file (TOML): `Scene.from_file(path)`, `Scene.from_toml(text)`,
/// `Scene.from_dict(d)`, `scene.run()`.
#[pyclass(name = "Scene", module = "ancf._ancf", frozen)]
pub struct PyScene {
    inner: ancf_core::scene::Scene,
}

#[pymethods]
impl PyScene {
    #[staticmethod]
    fn from_file(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Self> {
        Ok(Self {
            inner: ancf_core::scene::Scene::from_file(&path).py(py)?,
        })
    }
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        Ok(Self {
            inner: ancf_core::scene::Scene::from_toml(text).py(py)?,
        })
    }
    /// A scene from a dict with the scene file's sections (`{"mesh": {...}, "body": [...]}`),
    /// e.g. built in Python or read with `tomllib`.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text: String = py.import("json")?.call_method1("dumps", (d,))?.extract()?;
        Ok(Self {
            inner: ancf_core::scene::Scene::from_json(&text).py(py)?,
        })
    }
    /// The scene as a dict (all fields, defaults filled in): edit it and pass it back to
    /// `Scene.from_dict`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = self.inner.to_json().py(py)?;
        py.import("json")?.call_method1("loads", (text,))
    }
    #[getter]
    fn is_dynamic(&self) -> bool {
        self.inner.dynamics.is_some()
    }
    /// A copy with other dynamic settings (any left None keep their value).
    #[pyo3(signature = (dt = None, rho_inf = None, t_end = None, output_every = None))]
    fn with_dynamics(
        &self,
        py: Python<'_>,
        dt: Option<f64>,
        rho_inf: Option<f64>,
        t_end: Option<f64>,
        output_every: Option<usize>,
    ) -> PyResult<Self> {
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
        Ok(Self { inner: s })
    }
    /// Run the scene. Dynamic: a dict with `t` (n,), one (n,) array per probe column (names as in
    /// probes.csv, e.g. `A_x`, `B_dF11`) and `summary`. Static: `e` (n_dofs,) and `summary`.
    fn run<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        if self.inner.dynamics.is_some() {
            let cols = self.inner.probe_columns();
            let mut t: Vec<f64> = Vec::new();
            let mut data: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
            let rep = py
                .detach(|| {
                    self.inner.run_dynamic(&mut |_, ti, v, _| {
                        t.push(ti);
                        for (d, x) in data.iter_mut().zip(v) {
                            d.push(*x);
                        }
                        Ok(())
                    })
                })
                .py(py)?;
            out.set_item("t", to_array1(py, t))?;
            for (c, d) in cols.into_iter().zip(data) {
                out.set_item(c, to_array1(py, d))?;
            }
            // every field of the run summary (as in summary.json), plus `wall_time`
            let text = ancf_core::scene::report_json(&rep).py(py)?;
            let summary = py.import("json")?.call_method1("loads", (text,))?;
            summary.set_item("wall_time", rep.wall_time_s)?;
            out.set_item("summary", summary)?;
        } else {
            let (rep, sol, _) = py.detach(|| self.inner.run_static()).py(py)?;
            out.set_item("e", to_array1(py, sol.e))?;
            let summary = PyDict::new(py);
            summary.set_item("n_dofs", rep.n_dofs)?;
            summary.set_item("newton_iterations", rep.newton_iterations)?;
            summary.set_item("tip_displacement", rep.tip_displacement.to_vec())?;
            summary.set_item("wall_time", rep.wall_time_s)?;
            out.set_item("summary", summary)?;
        }
        Ok(out)
    }
}
