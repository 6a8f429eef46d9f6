//! `ancf run` and `ancf check`: one scene, its output folder written by
//! [`ancf_core::output::run_files::RunFiles`] (also on failure: every stage leaves a
//! `summary.json`).

use crate::signals::StopSignals;
use crate::{load, Failure, DEFAULT_SCENE_NAME};
use ancf_core::output::run_files::{write_failure_summary, RunFiles, RunStatus};
use ancf_core::scene::Scene;
use std::path::{Path, PathBuf};

/// The name `summary.json` gives the scene: its path, or the embedded default's.
fn scene_name(scene: Option<&Path>) -> String {
    scene.map_or(DEFAULT_SCENE_NAME.to_string(), |p| p.display().to_string())
}

/// Write the failure summary of a run that has no [`RunFiles`] yet and hand back the error
/// (with a note if even the summary cannot be written).
fn fail_early(out: &Path, name: &str, msg: String) -> Failure {
    match write_failure_summary(out, name, RunStatus::Failed, &msg) {
        Ok(_) => Failure::Error(msg),
        Err(e) => Failure::Error(format!("{msg} (and no summary.json: {e})")),
    }
}

pub(crate) fn run(scene: Option<PathBuf>, out: PathBuf) -> Result<(), Failure> {
    let name = scene_name(scene.as_deref());
    let scene = match load(scene.as_deref()) {
        Ok((s, _)) => s,
        Err(msg) => return Err(fail_early(&out, &name, msg)),
    };
    let mut files = match RunFiles::create(&out, &scene, &name) {
        Ok(f) => f,
        Err(e) => return Err(fail_early(&out, &name, e.to_string())),
    };
    eprintln!("ancf: running {name}");
    if scene.dynamics.is_some() {
        run_dynamic(&scene, &mut files)
    } else {
        run_static(&scene, &mut files)
    }
}

/// Finish the summary of a run that ended in `err` and turn it into the command's failure.
fn finish_error(files: &mut RunFiles, err: ancf_core::AncfError, exit_code: i32) -> Failure {
    let status = RunStatus::of_error(&err);
    let msg = err.to_string();
    let written = files.finish_failed(status, &msg);
    let msg = match written {
        Ok(path) if status == RunStatus::Interrupted => {
            return Failure::Interrupted(
                format!(
                    "{msg}; kept {} rows of {}, wrote {}",
                    files.rows(),
                    files.dir().join("probes.csv").display(),
                    path.display()
                ),
                exit_code,
            )
        }
        Ok(_) => msg,
        Err(e) => format!("{msg} (and no summary.json: {e})"),
    };
    Failure::Error(msg)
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

/// A dynamic scene: rows as the run hands them out, summary.json at the end (also on failure
/// and on SIGINT / SIGTERM, which stop the run after the current step).
fn run_dynamic(scene: &Scene, files: &mut RunFiles) -> Result<(), Failure> {
    let t_end = scene.dynamics.as_ref().map_or(1.0, |d| d.t_end);
    let bar = progress_bar(t_end)?;
    let signals = StopSignals::install();
    let res = scene.run_dynamic_rows(
        &mut |row| {
            files.row_with(row)?;
            let t = row.t;
            bar.set_message(format!("t = {t:.4} / {t_end} s"));
            bar.set_position((1000.0 * t / t_end) as u64);
            Ok(())
        },
        &mut || signals.requested(),
    );
    bar.finish_and_clear();
    let report = match res {
        Ok(r) => r,
        Err(e) => return Err(finish_error(files, e, signals.exit_code())),
    };
    let summary = files.finish_dynamic(&report).map_err(|e| e.to_string())?;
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
    println!(
        "wrote {} ({} rows) and {}",
        files.dir().join("probes.csv").display(),
        files.rows(),
        summary.display()
    );
    Ok(())
}

/// A static scene: summary.json, state.csv and deformed.vtu.
fn run_static(scene: &Scene, files: &mut RunFiles) -> Result<(), Failure> {
    // a static solve has no steps to stop between: a signal writes the summary and exits
    let signals = StopSignals::install();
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
        Err(e) => return Err(finish_error(files, e, 1)),
    };
    files
        .finish_static(&report, model.mesh(), &sol.e)
        .map_err(|e| e.to_string())?;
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
    println!(
        "wrote {}, {} and {}",
        dir.join("summary.json").display(),
        dir.join("state.csv").display(),
        dir.join("deformed.vtu").display()
    );
    Ok(())
}

/// `ancf check`: parse and build everything `run` builds (not integrating), print the sizes.
pub(crate) fn check(scene: &Path) -> Result<(), Failure> {
    let (s, name) = load(Some(scene))?;
    let r = s.check().map_err(|e| e.to_string())?;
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
    println!(
        "  constraints: {} rows, rank {} ({} redundant); reduced DOF {}",
        r.constraint_rows,
        r.constraint_rank,
        r.constraint_rows - r.constraint_rank,
        r.n_reduced
    );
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
