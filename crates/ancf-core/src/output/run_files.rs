//! The files a scene run writes into its output folder, one writer for the CLI (`ancf run`) and
//! for Python's `Scene.run(out_dir=...)`, so both leave the same folder:
//!
//! - `probes.csv` (dynamic runs): a header `t,<probe columns>,kinetic,...,newton`, then one row
//!   per output step, flushed as it is written so a failed or interrupted run keeps its rows;
//! - `vtu/frame_NNNNNN.vtu` + `series.pvd` every `output.vtu_every` steps, and
//!   `vtu/bodies_NNNNNN.vtu` + `bodies.pvd` when bodies have a `size`;
//! - `deformed.vtu` and `state.csv` (static runs: one row per node, its coordinates);
//! - `summary.json`: the run's report with `"status"` ([`RunStatus`]: `finished`, `stopped`,
//!   `interrupted` or `failed`), `"scene"`, `"columns"` (every CSV column with its unit) and
//!   `"warnings"` (dynamic runs add `"probe_rows"`, and the run's `"overrides"` when it has
//!   any). A dynamic run that failed midway or was stopped has the same counters (steps,
//!   rejected steps, Newton iterations, factorizations, wall time and its split, DOF, reduced
//!   DOF, t_final) plus `"error"` and `"t_last"` (the time of the last row); one that failed
//!   before its first step (the scene did not build) has `{"status", "scene", "error"}`.
//!
//! Every failure has a summary: [`write_failure_summary`] covers a run that never got a scene
//! (a file that does not parse), [`RunFiles::finish_failed`] everything after.

use crate::error::{AncfError, Result};
use crate::mesh::Mesh;
use crate::model::Model;
use crate::output::vtk;
use crate::scene::{
    Checkpoint, CheckpointPlan, DynamicReport, FailedRun, Row, RowObserver, Scene, StaticReport,
};
use std::io::Write;
use std::path::{Path, PathBuf};

/// How a run ended, as `summary.json` says it. The older words are aliases
/// ([`RunStatus::from_word`]): "ok" and "completed" mean `finished`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunStatus {
    /// Ran to `t_end` (a static run: converged).
    Finished,
    /// A callback asked the run to stop: the rows written so far are valid.
    Stopped,
    /// SIGINT / SIGTERM / Ctrl-C: the rows written so far are valid.
    Interrupted,
    /// The run stopped on an error; `summary.json` carries it.
    Failed,
}

impl RunStatus {
    /// The word in `summary.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Finished => "finished",
            RunStatus::Stopped => "stopped",
            RunStatus::Interrupted => "interrupted",
            RunStatus::Failed => "failed",
        }
    }

    /// The status a word names, the old aliases included ("ok", "completed": finished).
    pub fn from_word(word: &str) -> Option<Self> {
        Some(match word {
            "finished" | "ok" | "completed" => RunStatus::Finished,
            "stopped" => RunStatus::Stopped,
            "interrupted" => RunStatus::Interrupted,
            "failed" => RunStatus::Failed,
            _ => return None,
        })
    }

    /// The status of a run that ended with `err`.
    pub fn of_error(err: &AncfError) -> Self {
        match err {
            AncfError::Interrupted(_) => RunStatus::Interrupted,
            _ => RunStatus::Failed,
        }
    }
}

fn io_err(path: &Path, e: std::io::Error) -> AncfError {
    AncfError::Input(format!("cannot write {}: {e}", path.display()))
}

/// Write `value` as pretty JSON (with a final newline) to `path`.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(value).map_err(|e| AncfError::Input(e.to_string()))?;
    std::fs::write(path, text + "\n").map_err(|e| io_err(path, e))
}

/// `summary.json` of a run that ended before a [`RunFiles`] existed (the scene did not parse or
/// the folder could not be prepared): `{"status", "scene", "error"}`. Creates `dir`.
pub fn write_failure_summary(
    dir: &Path,
    scene_name: &str,
    status: RunStatus,
    error: &str,
) -> Result<PathBuf> {
    write_failure_summary_with(dir, scene_name, status, error, &serde_json::Map::new())
}

/// [`write_failure_summary`] with more fields (e.g. the run's `"overrides"`).
pub fn write_failure_summary_with(
    dir: &Path,
    scene_name: &str,
    status: RunStatus,
    error: &str,
    extra: &serde_json::Map<String, serde_json::Value>,
) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    let path = dir.join("summary.json");
    let mut v =
        serde_json::json!({ "status": status.as_str(), "scene": scene_name, "error": error });
    for (k, x) in extra {
        v[k] = x.clone();
    }
    write_json(&path, &v)?;
    Ok(path)
}

/// `[{"name", "unit"}, ...]` of the CSV columns `cols` (name, unit).
fn columns_json(cols: &[(String, &'static str)]) -> serde_json::Value {
    cols.iter()
        .map(|(name, unit)| serde_json::json!({ "name": name, "unit": unit }))
        .collect()
}

/// The column names of a node's coordinates in `state.csv`.
const STATE_COLUMNS: [&str; 12] = [
    "x", "y", "z", "x_X1", "y_X1", "z_X1", "x_X2", "y_X2", "z_X2", "x_X3", "y_X3", "z_X3",
];

/// The columns of `state.csv` with their units: the node's index, its position (m), its
/// position gradients (dimensionless).
fn state_columns(dofs_per_node: usize) -> Vec<(String, &'static str)> {
    std::iter::once(("node".to_string(), "1"))
        .chain(
            STATE_COLUMNS[..dofs_per_node]
                .iter()
                .enumerate()
                .map(|(i, c)| (c.to_string(), if i < 3 { "m" } else { "1" })),
        )
        .collect()
}

/// The writer of one run's output folder.
///
/// A dynamic run: [`RunFiles::create`], then [`RunFiles::row`] for every row the run hands out
/// ([`Scene::run_dynamic`]'s observer arguments), then [`RunFiles::finish_dynamic`] or
/// [`RunFiles::finish_failed`]. A static run: `create`, then [`RunFiles::finish_static`] or
/// `finish_failed`.
#[derive(Debug)]
pub struct RunFiles {
    dir: PathBuf,
    scene_name: String,
    dynamic: bool,
    csv: Option<std::io::BufWriter<std::fs::File>>,
    /// Bytes of `probes.csv` written (header included).
    csv_bytes: u64,
    rows: usize,
    t_last: Option<f64>,
    vtu_every: usize,
    subdivisions: usize,
    /// The parts' names and meshes (the frames'; empty before they are built).
    meshes: Vec<(String, Mesh)>,
    bodies: Scene,
    pvd: vtk::PvdSeries,
    bodies_pvd: vtk::PvdSeries,
    /// Fields added to every summary (the run's `"overrides"`).
    extra: serde_json::Map<String, serde_json::Value>,
    frames: usize,
    body_frames: usize,
}

impl RunFiles {
    /// Create `dir` (and `dir/vtu` when frames are written) and, for a dynamic scene, the header
    /// of `probes.csv`. `scene_name` goes into `summary.json` (the CLI gives the file's path).
    /// The scene's mesh is built here for the frames; if that fails the error is returned and
    /// nothing but the folder and `probes.csv`'s header exists: call [`write_failure_summary`].
    pub fn create(dir: &Path, scene: &Scene, scene_name: &str) -> Result<Self> {
        std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
        let dynamic = scene.dynamics.is_some();
        let mut files = RunFiles {
            dir: dir.to_path_buf(),
            scene_name: scene_name.to_string(),
            dynamic,
            csv: None,
            csv_bytes: 0,
            rows: 0,
            t_last: None,
            vtu_every: scene.output.vtu_every,
            subdivisions: scene.output.vtu_subdivisions,
            meshes: Vec::new(),
            bodies: scene.clone(),
            pvd: vtk::PvdSeries::new(&dir.join("series.pvd")),
            bodies_pvd: vtk::PvdSeries::new(&dir.join("bodies.pvd")),
            extra: serde_json::Map::new(),
            frames: 0,
            body_frames: 0,
        };
        if !dynamic {
            return Ok(files);
        }
        let csv_path = dir.join("probes.csv");
        let mut csv = std::io::BufWriter::new(
            std::fs::File::create(&csv_path).map_err(|e| io_err(&csv_path, e))?,
        );
        let cols = scene.probe_columns();
        let header = format!(
            "t{}{}\n",
            if cols.is_empty() { "" } else { "," },
            cols.join(",")
        );
        csv.write_all(header.as_bytes())
            .and_then(|_| csv.flush())
            .map_err(|e| io_err(&csv_path, e))?;
        files.csv_bytes = header.len() as u64;
        files.csv = Some(csv);
        // only the mesh is needed for the frames: the model is built once, by the run
        files.meshes = scene.build_meshes()?;
        if files.vtu_every > 0 {
            let vtu = dir.join("vtu");
            std::fs::create_dir_all(&vtu).map_err(|e| io_err(&vtu, e))?;
        }
        Ok(files)
    }

    /// What the folder holds now, for a checkpoint: the rows and bytes of `probes.csv`, the
    /// time of the last row, the frames of the two collections.
    pub fn output_state(&self) -> crate::checkpoint::OutputState {
        crate::checkpoint::OutputState {
            rows: self.rows,
            csv_bytes: self.csv_bytes,
            t_last: self.t_last,
            frames: self.pvd.frames().to_vec(),
            body_frames: self.bodies_pvd.frames().to_vec(),
        }
    }

    /// The writer of a resumed run in `dir`: `probes.csv` truncated to the checkpoint's rows
    /// (`state`, its header checked against the scene's columns) and appended to, the frame
    /// collections continued (frames written after the checkpoint are overwritten as the run
    /// reaches them again).
    pub fn resume(
        dir: &Path,
        scene: &Scene,
        scene_name: &str,
        state: &crate::checkpoint::OutputState,
    ) -> Result<Self> {
        if scene.dynamics.is_none() {
            return Err(AncfError::Input(
                "only a dynamic run can be resumed (the scene has no [dynamics])".into(),
            ));
        }
        let csv_path = dir.join("probes.csv");
        let text = std::fs::read(&csv_path)
            .map_err(|e| AncfError::Input(format!("cannot read {}: {e}", csv_path.display())))?;
        let cols = scene.probe_columns();
        let header = format!(
            "t{}{}\n",
            if cols.is_empty() { "" } else { "," },
            cols.join(",")
        );
        if (text.len() as u64) < state.csv_bytes || !text.starts_with(header.as_bytes()) {
            return Err(AncfError::Input(format!(
                "cannot resume: {} has {} bytes (the checkpoint needs its first {}) or another header",
                csv_path.display(),
                text.len(),
                state.csv_bytes
            )));
        }
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(&csv_path)
            .map_err(|e| io_err(&csv_path, e))?;
        f.set_len(state.csv_bytes)
            .map_err(|e| io_err(&csv_path, e))?;
        drop(f);
        let csv = std::fs::OpenOptions::new()
            .append(true)
            .open(&csv_path)
            .map_err(|e| io_err(&csv_path, e))?;
        let vtu_every = scene.output.vtu_every;
        if vtu_every > 0 {
            let vtu = dir.join("vtu");
            std::fs::create_dir_all(&vtu).map_err(|e| io_err(&vtu, e))?;
        }
        Ok(RunFiles {
            dir: dir.to_path_buf(),
            scene_name: scene_name.to_string(),
            dynamic: true,
            csv: Some(std::io::BufWriter::new(csv)),
            csv_bytes: state.csv_bytes,
            rows: state.rows,
            t_last: state.t_last,
            vtu_every,
            subdivisions: scene.output.vtu_subdivisions,
            meshes: scene.build_meshes()?,
            bodies: scene.clone(),
            pvd: vtk::PvdSeries::with_frames(&dir.join("series.pvd"), state.frames.clone()),
            bodies_pvd: vtk::PvdSeries::with_frames(
                &dir.join("bodies.pvd"),
                state.body_frames.clone(),
            ),
            extra: serde_json::Map::new(),
            frames: state.frames.len(),
            body_frames: state.body_frames.len(),
        })
    }

    /// The checkpoint of the run in `dir` to continue (`dir/checkpoint.bin`, see
    /// [`crate::checkpoint::FILE_NAME`]); refused when the run there finished (its
    /// summary.json says so): `cannot resume: the run in DIR finished (summary.json)`.
    pub fn read_checkpoint(dir: &Path) -> Result<crate::checkpoint::Checkpoint> {
        let ck = crate::checkpoint::Checkpoint::read(&dir.join(crate::checkpoint::FILE_NAME))?;
        let status = std::fs::read_to_string(dir.join("summary.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| {
                v.get("status")
                    .and_then(|s| s.as_str())
                    .and_then(RunStatus::from_word)
            });
        if status == Some(RunStatus::Finished) {
            return Err(AncfError::Input(format!(
                "cannot resume: the run in {} finished (summary.json)",
                dir.display()
            )));
        }
        Ok(ck)
    }

    /// The writer continuing the run in `dir` from its checkpoint `ck`
    /// ([`RunFiles::read_checkpoint`]) with `scene`, which must be the checkpoint's (a changed
    /// field is refused, named: [`crate::checkpoint::Checkpoint::check_scene`]); the files
    /// are truncated to the checkpoint ([`RunFiles::resume`]) and the summary gains
    /// `resumed_at_step`.
    pub fn resume_checkpoint(
        dir: &Path,
        scene: &Scene,
        scene_name: &str,
        ck: &crate::checkpoint::Checkpoint,
    ) -> Result<Self> {
        ck.check_scene(scene)?;
        let Some(output) = &ck.output else {
            return Err(AncfError::Input(format!(
                "cannot resume: {} holds no output state",
                dir.join(crate::checkpoint::FILE_NAME).display()
            )));
        };
        let mut files = Self::resume(dir, scene, scene_name, output)?;
        files.add_to_summary("resumed_at_step", ck.observer.step.into());
        Ok(files)
    }

    /// Add `key: value` to every summary this writer writes (e.g. the run's `"overrides"`).
    pub fn add_to_summary(&mut self, key: &str, value: serde_json::Value) {
        self.extra.insert(key.to_string(), value);
    }

    /// How many VTU frames (`series.pvd`) and body frames (`bodies.pvd`) were written.
    pub fn frames(&self) -> (usize, usize) {
        (self.frames, self.body_frames)
    }

    /// The output folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The scene's name in `summary.json`.
    pub fn scene_name(&self) -> &str {
        &self.scene_name
    }

    /// How many rows `probes.csv` holds so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The time of the last row written.
    pub fn t_last(&self) -> Option<f64> {
        self.t_last
    }

    /// One output row of a dynamic run: `(step, t, values, e)` as [`Scene::run_dynamic`] hands
    /// them out. Writes the VTU frames of this step (every `vtu_every` steps) and appends the row
    /// to `probes.csv` (flushed).
    pub fn row(&mut self, step: usize, t: f64, values: &[f64], e: &[f64]) -> Result<()> {
        self.write_row(step, t, values, e, None)
    }

    /// [`RunFiles::row`] of a [`Row`] ([`Scene::run_dynamic_rows`]): the frames carry the
    /// velocity, and for a fluid the pressure, `J` and the rate of deformation `D` as well
    /// ([`vtk::write_model_vtu`]).
    pub fn row_with(&mut self, row: &Row<'_>) -> Result<()> {
        self.write_row(row.step, row.t, row.values, row.e, Some((row.model, row.v)))
    }

    fn write_row(
        &mut self,
        step: usize,
        t: f64,
        values: &[f64],
        e: &[f64],
        model: Option<(&Model, &[f64])>,
    ) -> Result<()> {
        let (Some(csv), false) = (self.csv.as_mut(), self.meshes.is_empty()) else {
            return Err(AncfError::Input(
                "RunFiles::row: not a dynamic run (the scene has no [dynamics])".into(),
            ));
        };
        let nm: usize = self.meshes.iter().map(|(_, m)| m.n_dofs()).sum();
        if e.len() < nm {
            return Err(AncfError::Input(format!(
                "RunFiles::row: the state has {} coordinates, the mesh {nm}",
                e.len()
            )));
        }
        if self.vtu_every > 0 && step.is_multiple_of(self.vtu_every) {
            let name = format!("vtu/frame_{step:06}.vtu");
            let path = self.dir.join(&name);
            let meshes: Vec<(String, &Mesh)> =
                self.meshes.iter().map(|(n, m)| (n.clone(), m)).collect();
            let (model, v) = match model {
                Some((model, v)) if v.len() >= nm => (Some(model), Some(&v[..nm])),
                _ => (None, None),
            };
            let written = vtk::write_frame(&path, &meshes, model, &e[..nm], v, self.subdivisions)?;
            let name = match written.extension() {
                Some(x) if x == "vtm" => format!("vtu/frame_{step:06}.vtm"),
                _ => name,
            };
            self.pvd.push(t, &name)?;
            self.frames += 1;
            let boxes = self.bodies.body_boxes(nm, e);
            if !boxes.is_empty() {
                let name = format!("vtu/bodies_{step:06}.vtu");
                vtk::write_boxes_vtu(&self.dir.join(&name), &boxes)?;
                self.bodies_pvd.push(t, &name)?;
                self.body_frames += 1;
            }
        }
        let line: Vec<String> = std::iter::once(format!("{t:.9e}"))
            .chain(values.iter().map(|x| format!("{x:.12e}")))
            .collect();
        let csv_path = self.dir.join("probes.csv");
        let text = line.join(",") + "\n";
        csv.write_all(text.as_bytes())
            .and_then(|_| csv.flush())
            .map_err(|e| io_err(&csv_path, e))?;
        self.csv_bytes += text.len() as u64;
        self.rows += 1;
        self.t_last = Some(t);
        Ok(())
    }

    /// A dynamic run that finished: `summary.json` = the report + status "finished", scene,
    /// probe_rows, columns.
    pub fn finish_dynamic(&mut self, report: &DynamicReport) -> Result<PathBuf> {
        let v = self.dynamic_summary(RunStatus::Finished, Some(report))?;
        let path = self.dir.join("summary.json");
        write_json(&path, &v)?;
        Ok(path)
    }

    /// The summary of a dynamic run that ended with `status`: the report's counters (if any),
    /// status, scene, probe_rows, columns and the extra fields.
    fn dynamic_summary(
        &self,
        status: RunStatus,
        report: Option<&DynamicReport>,
    ) -> Result<serde_json::Value> {
        let mut v = match report {
            Some(r) => serde_json::to_value(r).map_err(|e| AncfError::Input(e.to_string()))?,
            None => serde_json::json!({}),
        };
        v["status"] = status.as_str().into();
        v["scene"] = self.scene_name.clone().into();
        v["probe_rows"] = self.rows.into();
        v["columns"] = columns_json(&self.bodies.csv_columns());
        for (k, x) in &self.extra {
            v[k] = x.clone();
        }
        Ok(v)
    }

    /// A static run that converged: `summary.json` (the report + status "finished", scene,
    /// the columns of state.csv), then `deformed.vtu` and `state.csv` of the solution `e` of
    /// `model`. A model of several parts: `deformed.vtm` with `deformed_<part>.vtu` per part,
    /// and `state.csv` with the part's name before each node (its number in the part).
    pub fn finish_static(&mut self, report: &StaticReport, model: &Model, e: &[f64]) -> Result<()> {
        if model.n_parts() > 1 {
            return self.finish_static_parts(report, model, e);
        }
        let mesh = model.mesh();
        let mut v = serde_json::to_value(report).map_err(|e| AncfError::Input(e.to_string()))?;
        v["status"] = RunStatus::Finished.as_str().into();
        v["scene"] = self.scene_name.clone().into();
        v["columns"] = columns_json(&state_columns(mesh.dofs_per_node()));
        v["warnings"] = serde_json::json!([]);
        for (k, x) in &self.extra {
            v[k] = x.clone();
        }
        write_json(&self.dir.join("summary.json"), &v)?;
        vtk::write_vtu(&self.dir.join("deformed.vtu"), mesh, e, self.subdivisions)?;
        mesh.check_state("e", e)?;
        let path = self.dir.join("state.csv");
        let mut f =
            std::io::BufWriter::new(std::fs::File::create(&path).map_err(|er| io_err(&path, er))?);
        let dpn = mesh.dofs_per_node();
        let mut text = format!("node,{}\n", STATE_COLUMNS[..dpn].join(","));
        for n in 0..mesh.n_nodes() {
            let row: Vec<String> = e[n * dpn..(n + 1) * dpn]
                .iter()
                .map(|x| format!("{x:.17e}"))
                .collect();
            text += &format!("{n},{}\n", row.join(","));
        }
        f.write_all(text.as_bytes())
            .and_then(|_| f.flush())
            .map_err(|er| io_err(&path, er))
    }

    fn finish_static_parts(
        &mut self,
        report: &StaticReport,
        model: &Model,
        e: &[f64],
    ) -> Result<()> {
        model.check_state("e", e)?;
        let dpn = model
            .parts()
            .iter()
            .map(|p| p.mesh().dofs_per_node())
            .max()
            .unwrap_or(3);
        let mut cols = vec![("part".to_string(), "")];
        cols.extend(state_columns(dpn));
        let mut v = serde_json::to_value(report).map_err(|e| AncfError::Input(e.to_string()))?;
        v["status"] = RunStatus::Finished.as_str().into();
        v["scene"] = self.scene_name.clone().into();
        v["columns"] = columns_json(&cols);
        v["warnings"] = serde_json::json!([]);
        for (k, x) in &self.extra {
            v[k] = x.clone();
        }
        write_json(&self.dir.join("summary.json"), &v)?;
        let meshes: Vec<(String, &Mesh)> = model
            .parts()
            .iter()
            .map(|p| (p.name().to_string(), p.mesh().as_ref()))
            .collect();
        vtk::write_frame(
            &self.dir.join("deformed.vtu"),
            &meshes,
            None,
            e,
            None,
            self.subdivisions,
        )?;
        let path = self.dir.join("state.csv");
        let mut text = format!("part,node,{}\n", STATE_COLUMNS[..dpn].join(","));
        for (p, part) in model.parts().iter().enumerate() {
            let (r, d) = (model.part_dofs(p), part.mesh().dofs_per_node());
            for (n, x) in e[r].chunks(d).enumerate() {
                let mut row: Vec<String> = x.iter().map(|x| format!("{x:.17e}")).collect();
                row.resize(dpn, String::new());
                text += &format!("{},{n},{}\n", part.name(), row.join(","));
            }
        }
        std::fs::write(&path, text).map_err(|er| io_err(&path, er))
    }

    /// A run that failed, was stopped or interrupted: `summary.json` = status, scene, the
    /// error's text and, for dynamic runs, the rows kept in `probes.csv`, the time of the last
    /// one (`t_last`) and the counters of `report` (the run up to where it got, None if it
    /// failed before its first step).
    pub fn finish_failed(
        &mut self,
        status: RunStatus,
        error: &str,
        report: Option<&DynamicReport>,
    ) -> Result<PathBuf> {
        let mut v = if self.dynamic {
            let mut v = self.dynamic_summary(status, report)?;
            if let Some(t) = self.t_last {
                v["t_last"] = t.into();
            }
            v
        } else {
            let mut v = serde_json::json!({ "status": status.as_str(), "scene": self.scene_name });
            for (k, x) in &self.extra {
                v[k] = x.clone();
            }
            v
        };
        v["error"] = error.into();
        let path = self.dir.join("summary.json");
        write_json(&path, &v)?;
        Ok(path)
    }
}

// The front ends' run with its folder lives beside the folder's writer (not in scene/, which
// then needs no output module: no import circle).
impl Scene {
    /// The one dynamic run of the front ends (`ancf run` and the Python `Scene.run`):
    /// [`Scene::run_dynamic_checkpointed`] writing the run folder `files` when given: every
    /// row goes to `files` ([`RunFiles::row_with`]: probes.csv, the VTU frames), then to
    /// `observe`; `checkpoint.bin` ([`crate::checkpoint::FILE_NAME`], with the folder's output
    /// state) is written every `output.checkpoint_every` accepted steps and when the run stops
    /// early (a stop request, an observer's [`AncfError::Interrupted`], a failed step). From
    /// `resume` when given (`files` then the writer [`RunFiles::resume_checkpoint`] opened on
    /// it); a fresh run removes an earlier run's checkpoint from the folder first. Without
    /// `files` nothing is written. Finishing the folder (summary.json) is the caller's: its
    /// status and message are the front end's.
    pub fn run_dynamic_files(
        &self,
        files: Option<&mut RunFiles>,
        resume: Option<&Checkpoint>,
        observe: &mut RowObserver<'_>,
        stop: &mut dyn FnMut(usize) -> bool,
    ) -> std::result::Result<DynamicReport, Box<FailedRun>> {
        if let (Some(f), None) = (&files, resume) {
            // a checkpoint of an earlier run in this folder is not this run's
            let _ = std::fs::remove_file(f.dir().join(crate::checkpoint::FILE_NAME));
        }
        let has_files = files.is_some();
        let files = std::cell::RefCell::new(files);
        let mut save = |mut ck: Checkpoint| -> Result<()> {
            let f = files.borrow();
            let Some(f) = f.as_deref() else {
                return Ok(());
            };
            ck.scene_name = f.scene_name().to_string();
            ck.output = Some(f.output_state());
            ck.write(&f.dir().join(crate::checkpoint::FILE_NAME))
        };
        let plan = (has_files || resume.is_some()).then_some(CheckpointPlan {
            every: self.output.checkpoint_every,
            resume,
            save: &mut save,
        });
        self.run_dynamic_checkpointed(
            &mut |row| {
                if let Some(f) = files.borrow_mut().as_deref_mut() {
                    f.row_with(row)?;
                }
                observe(row)
            },
            stop,
            plan,
        )
    }
}
