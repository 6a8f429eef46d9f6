//! `ancf run` and `ancf check`: one scene, its output folder written by
//! [`ancf_core::output::run_files::RunFiles`] (also on failure: every stage leaves a
//! `summary.json`).

use crate::scan::{field_mut, parse_set, set_field};
use crate::signals::StopSignals;
use crate::{load, Failure, DEFAULT_SCENE, DEFAULT_SCENE_NAME};
use ancf_core::checkpoint::{self, Checkpoint};
use ancf_core::output::run_files::{
    write_failure_summary, write_failure_summary_with, RunFiles, RunStatus,
};
use ancf_core::scene::{DynamicReport, Scene};
use std::path::{Path, PathBuf};

/// The options of `ancf run`.
#[derive(clap::Args)]
pub(crate) struct RunArgs {
    /// Scene file (TOML); omitted: the embedded default scene.
    scene: Option<PathBuf>,
    /// Output folder (default `out`; with `--resume DIR`, DIR).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Override a scene field, `PATH=VALUE` (the dotted paths of `ancf scan --set`, one value
    /// each: `--set dynamics.t_end=1 --set material.density=900`, or `a=1,b=2`; a word for a
    /// field that takes one: `--set dynamics.linear_solver=direct`); applied before the scene
    /// is checked, recorded in summary.json under "overrides".
    #[arg(long)]
    set: Vec<String>,
    /// End time (the same as `--set dynamics.t_end=T`).
    #[arg(long, allow_negative_numbers = true)]
    t_end: Option<f64>,
    /// Time step (the same as `--set dynamics.dt=DT`).
    #[arg(long, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// No progress output (no bar, no progress lines).
    #[arg(long, short)]
    quiet: bool,
    /// Continue the run in DIR from its checkpoint.bin (written every `output.checkpoint_every`
    /// steps and whenever a run stops early): the scene saved in the checkpoint, or SCENE (with
    /// the overrides) if given, which must be the same scene (a changed field is refused, named).
    /// probes.csv is truncated to the checkpoint's rows and appended to; the result is bitwise
    /// the uninterrupted run's.
    #[arg(long, value_name = "DIR")]
    resume: Option<PathBuf>,
    /// Stop after K accepted steps of this invocation (status "stopped", a checkpoint written,
    /// exit code 0): for splitting a long job, continued with `--resume`.
    #[arg(long, value_name = "K")]
    stop_after_steps: Option<usize>,
    /// Stop after the first step that ends past this wall time in seconds (a cluster time
    /// limit; status "stopped", a checkpoint written, exit code 0).
    #[arg(long, value_name = "SECONDS")]
    max_wall_time: Option<f64>,
}

/// Why `ancf run` stopped a dynamic run early.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum StopCause {
    Signal,
    Steps,
    WallTime,
}

/// The stop flags of a dynamic run.
struct StopPlan {
    after_steps: Option<usize>,
    max_wall_time: Option<f64>,
    /// The accepted steps before this invocation (0, or the checkpoint's).
    first_step: usize,
}

/// The name `summary.json` gives the scene: its path, or the embedded default's.
fn scene_name(scene: Option<&Path>) -> String {
    scene.map_or(DEFAULT_SCENE_NAME.to_string(), |p| p.display().to_string())
}

/// An override's value: a number, or a word for a field that takes one (`true` / `false`, or a
/// name such as `dynamics.linear_solver=direct`; the scene's check names a wrong one).
#[derive(Debug, Clone, PartialEq)]
enum SetValue {
    Number(f64),
    Word(serde_json::Value),
}

impl SetValue {
    fn json(&self) -> serde_json::Value {
        match self {
            SetValue::Number(v) => (*v).into(),
            SetValue::Word(w) => w.clone(),
        }
    }
}

impl std::fmt::Display for SetValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SetValue::Number(v) => write!(f, "{v}"),
            SetValue::Word(serde_json::Value::String(w)) => write!(f, "{w}"),
            SetValue::Word(w) => write!(f, "{w}"),
        }
    }
}

/// `PATH=WORD` for a value that is not a number: the word as a string, `true` / `false` as
/// booleans (surrounding quotes dropped). None when the value is a number or a list.
fn word_override(item: &str) -> Option<(String, SetValue)> {
    let (path, value) = item.split_once('=')?;
    let (path, value) = (path.trim(), value.trim());
    if path.is_empty() || value.is_empty() || value.contains(',') || value.parse::<f64>().is_ok() {
        return None;
    }
    let word = match value {
        "true" => serde_json::Value::Bool(true),
        "false" => serde_json::Value::Bool(false),
        w => serde_json::Value::String(w.trim_matches(|c| c == '"' || c == '\'').to_string()),
    };
    Some((path.to_string(), SetValue::Word(word)))
}

/// The overrides of `--set` (each `PATH=VALUE`, or several `a=1,b=2`), `--t-end` and `--dt`, in
/// the order given: (path, value). A list of values for one field is an error naming the flag.
fn overrides(a: &RunArgs) -> Result<Vec<(String, SetValue)>, String> {
    let mut out = Vec::new();
    for text in &a.set {
        let pieces: Vec<&str> = text.split(',').collect();
        let items: Vec<&str> = if pieces.len() > 1 && pieces.iter().all(|p| p.contains('=')) {
            pieces
        } else {
            vec![text.as_str()]
        };
        for item in items {
            if let Some(word) = word_override(item) {
                out.push(word);
                continue;
            }
            let (path, values) = parse_set(item)?;
            if values.len() != 1 {
                return Err(format!(
                    "--set: {item:?} gives {} values; `ancf run` takes one value per field (a list of values is for `ancf scan --set`)",
                    values.len()
                ));
            }
            out.push((path, SetValue::Number(values[0])));
        }
    }
    for (flag, path, v) in [
        ("--t-end", "dynamics.t_end", a.t_end),
        ("--dt", "dynamics.dt", a.dt),
    ] {
        if let Some(v) = v {
            if !v.is_finite() {
                return Err(format!("{flag} must be a finite number, got {v}"));
            }
            out.push((path.to_string(), SetValue::Number(v)));
        }
    }
    Ok(out)
}

/// The scene (its file, or the embedded default) with the overrides applied, and the scene's
/// text. The overrides go into the scene's JSON form before it is checked, so an override may
/// mend a field the file has out of range; without overrides the file's own errors (with their
/// line) are given.
fn load_with(scene: Option<&Path>, set: &[(String, SetValue)]) -> Result<(Scene, String), String> {
    let text = match scene {
        Some(p) => std::fs::read_to_string(p).ok(),
        None => Some(DEFAULT_SCENE.to_string()),
    };
    let loaded = load(scene);
    if set.is_empty() {
        return loaded.map(|(s, _)| (s, text.unwrap_or_default()));
    }
    let base: serde_json::Value = match (&loaded, &text) {
        (Ok((s, _)), _) => serde_json::from_str(&s.to_json().map_err(|e| e.to_string())?)
            .map_err(|e| e.to_string())?,
        // the file as written (its values unchecked), if it parses at all
        (Err(msg), Some(t)) => toml::from_str(t).map_err(|_| msg.clone())?,
        (Err(msg), None) => return Err(msg.clone()),
    };
    let mut json = base;
    for (path, v) in set {
        if (path == "dynamics.t_end" || path == "dynamics.dt")
            && json.get("dynamics").is_none_or(|d| d.is_null())
        {
            return Err(format!(
                "{path}: the scene has no [dynamics] section (a static scene has no time to set)"
            ));
        }
        match v {
            SetValue::Number(x) => set_field(&mut json, path, *x)?,
            SetValue::Word(w) => *field_mut(&mut json, path)? = w.clone(),
        }
    }
    let what: Vec<String> = set.iter().map(|(p, v)| format!("{p}={v}")).collect();
    match Scene::from_json(&json.to_string()) {
        Ok(s) => Ok((s, text.unwrap_or_default())),
        Err(e) => match loaded {
            // the file's own error, with its line, when the overrides are not what is wrong
            Err(msg) => Err(msg),
            Ok(_) => Err(format!("with --set {}: {e}", what.join(" "))),
        },
    }
}

/// Write the failure summary of a run that has no [`RunFiles`] yet and hand back the error
/// (with a note if even the summary cannot be written).
fn fail_early(out: &Path, name: &str, status: RunStatus, msg: String, extra: &Extra) -> Failure {
    match write_failure_summary_with(out, name, status, &msg, extra) {
        Ok(_) if status == RunStatus::Interrupted => Failure::Interrupted(msg, 130),
        Ok(_) => Failure::Error(msg),
        Err(e) => Failure::Error(format!("{msg} (and no summary.json: {e})")),
    }
}

type Extra = serde_json::Map<String, serde_json::Value>;

/// The stop of a run signalled before it began (exit code 130 / 143).
fn early_signal(
    signals: &StopSignals,
    out: &Path,
    name: &str,
    extra: &Extra,
) -> Result<(), Failure> {
    if !signals.requested() {
        return Ok(());
    }
    let code = signals.exit_code();
    let msg = format!("stopped by a signal before the run began (exit code {code})");
    match fail_early(out, name, RunStatus::Interrupted, msg, extra) {
        Failure::Interrupted(m, _) => Err(Failure::Interrupted(m, code)),
        f => Err(f),
    }
}

pub(crate) fn run(a: RunArgs, signals: StopSignals) -> Result<(), Failure> {
    if a.stop_after_steps == Some(0) {
        return Err(Failure::Error(
            "--stop-after-steps must be a positive number of steps, got 0".into(),
        ));
    }
    if let Some(w) = a.max_wall_time {
        if !(w > 0.0 && w.is_finite()) {
            return Err(Failure::Error(format!(
                "--max-wall-time must be a positive number of seconds, got {w}"
            )));
        }
    }
    if let Some(dir) = a.resume.clone() {
        return resume(a, &dir, signals);
    }
    let name = scene_name(a.scene.as_deref());
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from("out"));
    let mut extra = Extra::new();
    early_signal(&signals, &out, &name, &extra)?;
    let set = match overrides(&a) {
        Ok(s) => s,
        Err(msg) => return Err(fail_early(&out, &name, RunStatus::Failed, msg, &extra)),
    };
    if !set.is_empty() {
        let map: Extra = set.iter().map(|(p, v)| (p.clone(), v.json())).collect();
        extra.insert("overrides".into(), map.into());
    }
    let (scene, text) = match load_with(a.scene.as_deref(), &set) {
        Ok(s) => s,
        Err(msg) => return Err(fail_early(&out, &name, RunStatus::Failed, msg, &extra)),
    };
    early_signal(&signals, &out, &name, &extra)?;
    let mut files = match RunFiles::create(&out, &scene, &name) {
        Ok(f) => f,
        Err(e) => {
            return Err(fail_early(
                &out,
                &name,
                RunStatus::Failed,
                e.to_string(),
                &extra,
            ))
        }
    };
    for (k, v) in extra {
        files.add_to_summary(&k, v);
    }
    eprintln!("ancf: running {name}");
    if scene.dynamics.is_some() {
        let stops = StopPlan {
            after_steps: a.stop_after_steps,
            max_wall_time: a.max_wall_time,
            first_step: 0,
        };
        run_dynamic(&scene, &text, files, &signals, a.quiet, &stops, None)
    } else {
        if a.stop_after_steps.is_some() || a.max_wall_time.is_some() {
            return Err(finish_error(
                &mut files,
                ancf_core::AncfError::Input(
                    "--stop-after-steps and --max-wall-time are for dynamic runs: a static solve has no steps to stop between".into(),
                ),
                None,
                1,
                None,
            ));
        }
        run_static(&scene, &text, &mut files, &signals)
    }
}

/// `ancf run --resume DIR [SCENE]`: the checkpoint's scene (or SCENE, which must be the same),
/// the folder's files continued from the checkpoint. Errors before the run leave the folder as
/// it was.
fn resume(a: RunArgs, dir: &Path, signals: StopSignals) -> Result<(), Failure> {
    if let Some(out) = &a.out {
        if out != dir {
            return Err(Failure::Error(format!(
                "--out {} and --resume {}: a resumed run continues its own folder",
                out.display(),
                dir.display()
            )));
        }
    }
    let ck = RunFiles::read_checkpoint(dir).map_err(|e| e.to_string())?;
    let set = overrides(&a)?;
    let (scene, text, name) = if a.scene.is_some() || !set.is_empty() {
        let (s, text) = load_with(a.scene.as_deref(), &set)?;
        (s, text, scene_name(a.scene.as_deref()))
    } else {
        let s = Scene::from_json(&ck.scene).map_err(|e| format!("the checkpoint's scene: {e}"))?;
        let text = std::fs::read_to_string(&ck.scene_name).unwrap_or_default();
        (s, text, ck.scene_name.clone())
    };
    let files = RunFiles::resume_checkpoint(dir, &scene, &name, &ck).map_err(|e| e.to_string())?;
    eprintln!(
        "ancf: resuming {name} at t = {} (step {})",
        ck.output.as_ref().and_then(|o| o.t_last).unwrap_or(0.0),
        ck.observer.step
    );
    let stops = StopPlan {
        after_steps: a.stop_after_steps,
        max_wall_time: a.max_wall_time,
        first_step: ck.state.counters.steps,
    };
    run_dynamic(&scene, &text, files, &signals, a.quiet, &stops, Some(&ck))
}

/// Finish the summary of a run that ended in `err` (with the counters of `report`, the run up
/// to there) and turn it into the command's failure.
fn finish_error(
    files: &mut RunFiles,
    err: ancf_core::AncfError,
    report: Option<&DynamicReport>,
    exit_code: i32,
    status: Option<RunStatus>,
) -> Failure {
    let err = crate::located(err, files.scene_name());
    let status = status.unwrap_or_else(|| RunStatus::of_error(&err));
    let msg = err.to_string();
    if let Some(r) = report {
        warn(&r.warnings);
    }
    let written = files.finish_failed(status, &msg, report);
    let msg = match written {
        Ok(path) if matches!(status, RunStatus::Interrupted | RunStatus::Stopped) => {
            let ck = files.dir().join(checkpoint::FILE_NAME);
            let hint = if ck.exists() {
                format!(
                    "; continue it with: ancf run --resume {}",
                    files.dir().display()
                )
            } else {
                String::new()
            };
            return Failure::Interrupted(
                format!(
                    "{msg}; kept {} rows of {}, wrote {}{hint}",
                    files.rows(),
                    files.dir().join("probes.csv").display(),
                    path.display()
                ),
                exit_code,
            );
        }
        Ok(_) => msg,
        Err(e) => format!("{msg} (and no summary.json: {e})"),
    };
    Failure::Error(msg)
}

/// The run's warnings, to stderr.
fn warn(warnings: &[String]) {
    for w in warnings {
        eprintln!("ancf: warning: {w}");
    }
}

/// The progress bar of a dynamic run (drawn only on a terminal): t / t_end and the ETA.
fn progress_bar(t_end: f64) -> Result<indicatif::ProgressBar, String> {
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {msg}, ETA {eta}")
            .map_err(|e| e.to_string())?
            .progress_chars("=> "),
    );
    // the message is set before the first frame is drawn, so it never shows `t =  s`
    bar.set_message(format!("t = {:.4} / {t_end} s", 0.0));
    Ok(bar)
}

/// A duration for a person: `31 s`, `1 min 38 s`, `2 h 05 min`.
pub(crate) fn human_duration(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    match s {
        0..60 => format!("{s} s"),
        60..3600 => format!("{} min {} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, (s % 3600) / 60),
    }
}

/// The progress line of a run without a terminal:
/// `t = 1.20 / 5.00 s (24 %), 31 s elapsed, ETA 1 min 38 s`.
pub(crate) fn progress_line(t: f64, t_end: f64, elapsed: f64) -> String {
    let frac = if t_end > 0.0 {
        (t / t_end).clamp(0.0, 1.0)
    } else {
        1.0
    };
    let eta = if frac > 0.0 {
        human_duration(elapsed * (1.0 - frac) / frac)
    } else {
        "unknown".to_string()
    };
    format!(
        "t = {t:.2} / {t_end:.2} s ({:.0} %), {} elapsed, ETA {eta}",
        100.0 * frac,
        human_duration(elapsed)
    )
}

/// How a dynamic run shows its progress: a bar on a terminal, a line every `interval` seconds
/// otherwise (`ANCF_PROGRESS_INTERVAL`, default 10), nothing with `--quiet`.
enum Progress {
    Quiet,
    Bar(indicatif::ProgressBar),
    Lines {
        start: std::time::Instant,
        next: f64,
        interval: f64,
    },
}

impl Progress {
    fn new(t_end: f64, quiet: bool) -> Result<Self, String> {
        use std::io::IsTerminal;
        if quiet {
            return Ok(Progress::Quiet);
        }
        if std::io::stderr().is_terminal() {
            return Ok(Progress::Bar(progress_bar(t_end)?));
        }
        let interval = std::env::var("ANCF_PROGRESS_INTERVAL")
            .ok()
            .and_then(|v| v.parse::<f64>().ok())
            .filter(|v| v.is_finite() && *v > 0.0)
            .unwrap_or(10.0);
        Ok(Progress::Lines {
            start: std::time::Instant::now(),
            next: interval,
            interval,
        })
    }

    fn update(&mut self, t: f64, t_end: f64) {
        match self {
            Progress::Quiet => {}
            Progress::Bar(bar) => {
                bar.set_message(format!("t = {t:.4} / {t_end} s"));
                bar.set_position((1000.0 * t / t_end) as u64);
            }
            Progress::Lines {
                start,
                next,
                interval,
            } => {
                let el = start.elapsed().as_secs_f64();
                if el >= *next {
                    eprintln!("{}", progress_line(t, t_end, el));
                    *next = el + *interval;
                }
            }
        }
    }

    fn finish(&self) {
        if let Progress::Bar(bar) = self {
            bar.finish_and_clear();
        }
    }
}

/// What the scene is, for the run's last lines: the first sentence of the file's opening
/// comment (e.g. "The paper's soft pendulum (Sections 2.1, 5.2), two ANCF bricks of 1 x 0.2 x
/// 0.2 m"), then the sizes.
fn describe(scene: &Scene, text: &str, n_elements: usize) -> String {
    // the opening comment block, after any editor directives (`#:schema ...`) and blank lines
    let comment: Vec<&str> = text
        .lines()
        .map(str::trim)
        .skip_while(|l| l.is_empty() || l.starts_with("#:"))
        .take_while(|l| l.starts_with('#'))
        .map(|l| l.trim_start_matches('#').trim())
        .collect();
    let joined = comment.join(" ");
    let first = match joined.find(". ") {
        Some(i) => &joined[..i],
        None => joined.trim_end_matches('.'),
    };
    let plural =
        |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    let kinds = match scene.part_views() {
        Ok(v) if v.len() > 1 => {
            let mut names: Vec<&str> = Vec::new();
            for p in &v {
                if !names.contains(&p.mesh.element.name()) {
                    names.push(p.mesh.element.name());
                }
            }
            format!("{} ({} parts)", names.join("+"), v.len())
        }
        Ok(v) => v[0].mesh.element.name().to_string(),
        Err(_) => String::new(),
    };
    let mut sizes = vec![format!(
        "{} {}",
        n_elements,
        if n_elements == 1 {
            format!("{kinds} element")
        } else {
            format!("{kinds} elements")
        }
    )];
    if !scene.body.is_empty() {
        sizes.push(plural(scene.body.len(), "rigid body", "rigid bodies"));
    }
    if !scene.joint.is_empty() {
        sizes.push(plural(scene.joint.len(), "joint", "joints"));
    }
    if let Some(d) = &scene.dynamics {
        sizes.push(format!("t = 0 to {} s with dt = {}", d.t_end, d.dt));
    }
    if first.is_empty() {
        sizes.join(", ")
    } else {
        format!("{first}: {}", sizes.join(", "))
    }
}

/// A dynamic scene: rows as the run hands them out, summary.json at the end (also on failure
/// and on SIGINT / SIGTERM, which stop the run after the current step), `checkpoint.bin` every
/// `output.checkpoint_every` steps and whenever the run stops early (from `resume` when given).
fn run_dynamic(
    scene: &Scene,
    text: &str,
    mut files: RunFiles,
    signals: &StopSignals,
    quiet: bool,
    stops: &StopPlan,
    resume: Option<&Checkpoint>,
) -> Result<(), Failure> {
    let t_end = scene.dynamics.as_ref().map_or(1.0, |d| d.t_end);
    let mut progress = Progress::new(t_end, quiet)?;
    let cause = std::cell::Cell::new(None);
    let started = std::time::Instant::now();
    let mut stop = |step: usize| {
        test_step_delay();
        let ran = step - stops.first_step.min(step);
        let c = if signals.requested() {
            Some(StopCause::Signal)
        } else if stops.after_steps.is_some_and(|k| ran >= k) {
            Some(StopCause::Steps)
        } else if ran > 0
            && stops
                .max_wall_time
                .is_some_and(|w| started.elapsed().as_secs_f64() >= w)
        {
            Some(StopCause::WallTime)
        } else {
            None
        };
        cause.set(c);
        c.is_some()
    };
    let res = scene.run_dynamic_files(
        Some(&mut files),
        resume,
        &mut |row| {
            progress.update(row.t, t_end);
            Ok(())
        },
        &mut stop,
    );
    progress.finish();
    let files = &mut files;
    let report = match res {
        Ok(r) => r,
        Err(f) => {
            let (status, code) = match cause.get() {
                Some(StopCause::Steps | StopCause::WallTime) => (Some(RunStatus::Stopped), 0),
                _ => (None, signals.exit_code()),
            };
            return Err(finish_error(
                files,
                f.error,
                f.report.as_ref(),
                code,
                status,
            ));
        }
    };
    let summary = files.finish_dynamic(&report).map_err(|e| e.to_string())?;
    warn(&report.warnings);
    // every part's elements (the first part's alone said "4 elements" of a 4 + 8 brick scene)
    let n_elements = scene
        .build_meshes()
        .map_or(0, |ms| ms.iter().map(|(_, m)| m.n_elements()).sum());
    println!("ran {}", describe(scene, text, n_elements));
    println!(
        "{} DOF ({} reduced), {} steps ({} rejected), {} Newton iterations, {} factorizations, {:.2} s; max constraint violation {:.1e}",
        report.n_dofs,
        report.n_reduced,
        report.steps,
        report.rejected_steps,
        report.newton_iterations,
        report.factorizations,
        report.wall_time_s,
        report.max_constraint_violation
    );
    let dir = files.dir();
    println!("wrote:");
    println!(
        "  {} ({} rows; the columns and their units are listed in summary.json)",
        dir.join("probes.csv").display(),
        files.rows()
    );
    println!("  {} (status, counters, warnings)", summary.display());
    let (frames, body_frames) = files.frames();
    if frames > 0 {
        println!(
            "  {} ({frames} VTU frames in {})",
            dir.join("series.pvd").display(),
            dir.join("vtu").display()
        );
    }
    if body_frames > 0 {
        println!(
            "  {} ({body_frames} VTU frames of the rigid bodies)",
            dir.join("bodies.pvd").display()
        );
    }
    if frames > 0 {
        let bodies = if body_frames > 0 {
            format!(" {}", dir.join("bodies.pvd").display())
        } else {
            String::new()
        };
        println!(
            "open it in ParaView: paraview {}{bodies}   (then Apply and press Play)",
            dir.join("series.pvd").display()
        );
    }
    Ok(())
}

/// A static scene: summary.json, state.csv and deformed.vtu.
fn run_static(
    scene: &Scene,
    text: &str,
    files: &mut RunFiles,
    signals: &StopSignals,
) -> Result<(), Failure> {
    // a static solve has no steps to stop between: a signal writes the summary and exits
    let (dir, name) = (files.dir().to_path_buf(), files.scene_name().to_string());
    let watcher = signals.exit_on_signal(move |code| {
        let msg = format!("stopped by a signal during the static solve (exit code {code})");
        let _ = write_failure_summary(&dir, &name, RunStatus::Interrupted, &msg);
        eprintln!("ancf: interrupted: {msg}");
    });
    let res = scene.run_static();
    drop(watcher);
    let (report, sol, model) = match res {
        Ok(r) => r,
        Err(e) => return Err(finish_error(files, e, None, 1, None)),
    };
    files
        .finish_static(&report, &model, &sol.e)
        .map_err(|e| e.to_string())?;
    println!("ran {}", describe(scene, text, report.n_elements));
    println!(
        "{} DOF ({} free), {} Newton iterations in {} load steps, {:.3} s; tip displacement [{:.6e}, {:.6e}, {:.6e}] m",
        report.n_dofs,
        report.n_free,
        report.newton_iterations,
        report.load_steps,
        report.wall_time_s,
        report.tip_displacement[0],
        report.tip_displacement[1],
        report.tip_displacement[2]
    );
    let dir = files.dir();
    println!("wrote:");
    println!(
        "  {} (status, counters)",
        dir.join("summary.json").display()
    );
    println!(
        "  {} (one row per node: position in m, gradients; columns and units in summary.json)",
        dir.join("state.csv").display()
    );
    // a model of several parts: the multiblock of the parts' files
    let deformed = match dir.join("deformed.vtm") {
        vtm if vtm.exists() => vtm,
        _ => dir.join("deformed.vtu"),
    };
    println!("  {}", deformed.display());
    println!("open it in ParaView: paraview {}", deformed.display());
    Ok(())
}

/// `ancf check`: parse and build everything `run` builds (not integrating), print the sizes.
pub(crate) fn check(scene: &Path) -> Result<(), Failure> {
    let (s, name) = load(Some(scene))?;
    let r = s
        .check()
        .map_err(|e| crate::located(e, &name).to_string())?;
    println!(
        "{name}: {} scene, {} {} elements, {} nodes, {} DOF, {} clamped nodes",
        r.kind, r.n_elements, r.element, r.n_nodes, r.n_dofs, r.clamped_nodes
    );
    if r.n_coordinates > r.n_dofs {
        println!(
            "  {} coordinates with the bodies' ({} each)",
            r.n_coordinates, 12
        );
    }
    for p in &r.parts {
        println!("  part {p}");
    }
    println!(
        "  constraints: {} rows, rank {} ({} redundant); reduced DOF {}",
        r.constraint_rows,
        r.constraint_rank,
        r.constraint_rows - r.constraint_rank,
        r.n_reduced
    );
    if r.tie_rows > 0 {
        println!("  ties: {} rows", r.tie_rows);
    }
    let list = |what: &str, items: &[String]| {
        let text = if items.is_empty() {
            "none".to_string()
        } else {
            items.join("; ")
        };
        println!("  {what} ({}): {text}", items.len());
    };
    list("bodies", &r.bodies);
    list("joints", &r.joints);
    list("probes", &r.probes);
    Ok(())
}

/// A test hook: `ANCF_TEST_STEP_DELAY_MS` sleeps after every accepted step (time for a test to kill the
/// process between two checkpoints).
fn test_step_delay() {
    static DELAY: std::sync::OnceLock<Option<u64>> = std::sync::OnceLock::new();
    let ms = DELAY.get_or_init(|| {
        std::env::var("ANCF_TEST_STEP_DELAY_MS")
            .ok()
            .and_then(|v| v.parse::<u64>().ok())
    });
    if let Some(ms) = ms {
        std::thread::sleep(std::time::Duration::from_millis(*ms));
    }
}
