//! `ancf`: batch runs of scene files.
//!
//! ```text
//! ancf run [SCENE.toml] [--out DIR]   # no scene: the embedded default (scenes/cantilever.toml)
//! ancf check SCENE.toml               # parse and build only, report the sizes
//! ```
//! A static run writes `DIR/summary.json` (status, DOF, Newton iterations, wall time, tip and
//! probe displacements), `DIR/state.csv` (one row per node: its coordinates) and
//! `DIR/deformed.vtu` (ParaView). A dynamic scene (with `[dynamics]`) writes `DIR/probes.csv`
//! row by row, VTU frames with `DIR/series.pvd` when `output.vtu_every > 0`, and `summary.json`.
//! A failed run still writes `summary.json` with `"status": "failed"` and the error (and keeps
//! the rows and frames written so far), and exits non-zero.

use ancf_core::scene::Scene;
use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const DEFAULT_SCENE: &str = include_str!("../../../scenes/cantilever.toml");

#[derive(Parser)]
#[command(name = "ancf", version, about = "ANCF soft-body simulator: batch runs of scene files")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene (default: the embedded cantilever) and write its outputs.
    Run {
        /// Scene file (TOML); omitted: the embedded default scene.
        scene: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Parse and build a scene without solving it.
    Check {
        scene: PathBuf,
    },
}

fn load(scene: Option<&Path>) -> Result<(Scene, String), String> {
    match scene {
        Some(p) => Scene::from_file(p).map(|s| (s, p.display().to_string())).map_err(|e| e.to_string()),
        None => Scene::from_toml(DEFAULT_SCENE).map(|s| (s, "<embedded scenes/cantilever.toml>".into())).map_err(|e| e.to_string()),
    }
}

fn write_json(path: &Path, value: &serde_json::Value) -> Result<(), String> {
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    std::fs::write(path, text + "\n").map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// A dynamic scene: probes.csv written row by row (flushed, so a failed run keeps its rows),
/// summary.json at the end (also on failure), a progress bar on a terminal.
fn run_dynamic(scene: &Scene, name: &str, out: &Path) -> Result<(), String> {
    let summary_path = out.join("summary.json");
    let csv_path = out.join("probes.csv");
    let mut csv = std::io::BufWriter::new(std::fs::File::create(&csv_path).map_err(|e| format!("cannot write probes.csv: {e}"))?);
    let cols = scene.probe_columns();
    writeln!(csv, "t{}{}", if cols.is_empty() { "" } else { "," }, cols.join(",")).map_err(|e| e.to_string())?;
    let t_end = scene.dynamics.as_ref().map_or(1.0, |d| d.t_end);
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] t = {msg} s")
            .map_err(|e| e.to_string())?
            .progress_chars("=> "),
    );
    let mut rows = 0usize;
    let vtu_every = scene.output.vtu_every;
    let subdiv = scene.output.vtu_subdivisions;
    let mesh = scene.build().map_err(|e| e.to_string())?.0.mesh().clone();
    let mut pvd = ancf_core::vtk::PvdSeries::new(&out.join("series.pvd"));
    if vtu_every > 0 {
        std::fs::create_dir_all(out.join("vtu")).map_err(|e| format!("cannot create vtu/: {e}"))?;
    }
    let res = scene.run_dynamic(&mut |step, t, v, e| {
        if vtu_every > 0 && step % vtu_every == 0 {
            let name = format!("vtu/frame_{step:06}.vtu");
            ancf_core::vtk::write_vtu(&out.join(&name), &mesh, e, subdiv)?;
            pvd.push(t, &name)?;
        }
        let line: Vec<String> = std::iter::once(format!("{t:.9e}")).chain(v.iter().map(|x| format!("{x:.12e}"))).collect();
        writeln!(csv, "{}", line.join(",")).and_then(|_| csv.flush()).map_err(|e| ancf_core::AncfError::Input(format!("cannot write probes.csv: {e}")))?;
        rows += 1;
        bar.set_position((1000.0 * t / t_end) as u64);
        bar.set_message(format!("{t:.4}"));
        Ok(())
    });
    bar.finish_and_clear();
    match res {
        Ok(report) => {
            let mut v = serde_json::to_value(&report).map_err(|e| e.to_string())?;
            v["status"] = "ok".into();
            v["scene"] = name.into();
            v["probe_rows"] = rows.into();
            write_json(&summary_path, &v)?;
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
            println!("wrote {} ({rows} rows) and {}", csv_path.display(), summary_path.display());
            Ok(())
        }
        Err(e) => {
            let v = serde_json::json!({ "status": "failed", "scene": name, "error": e.to_string(), "probe_rows": rows });
            write_json(&summary_path, &v)?;
            Err(e.to_string())
        }
    }
}

fn run(scene: Option<PathBuf>, out: PathBuf) -> Result<(), String> {
    let (scene, name) = load(scene.as_deref())?;
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let summary_path = out.join("summary.json");
    eprintln!("ancf: running {name}");
    if scene.dynamics.is_some() {
        return run_dynamic(&scene, &name, &out);
    }
    match scene.run_static() {
        Ok((report, sol, model)) => {
            let mut v = serde_json::to_value(&report).map_err(|e| e.to_string())?;
            v["status"] = "ok".into();
            v["scene"] = name.clone().into();
            write_json(&summary_path, &v)?;
            ancf_core::vtk::write_vtu(&out.join("deformed.vtu"), model.mesh(), &sol.e, scene.output.vtu_subdivisions)
                .map_err(|e| e.to_string())?;
            let dpn = model.mesh().dofs_per_node();
            let mut f = std::io::BufWriter::new(
                std::fs::File::create(out.join("state.csv")).map_err(|e| format!("cannot write state.csv: {e}"))?,
            );
            let names = ["x", "y", "z", "x_X1", "y_X1", "z_X1", "x_X2", "y_X2", "z_X2", "x_X3", "y_X3", "z_X3"];
            writeln!(f, "node,{}", names[..dpn].join(",")).map_err(|e| e.to_string())?;
            for n in 0..model.mesh().n_nodes() {
                let row: Vec<String> = sol.e[n * dpn..(n + 1) * dpn].iter().map(|x| format!("{x:.17e}")).collect();
                writeln!(f, "{n},{}", row.join(",")).map_err(|e| e.to_string())?;
            }
            f.flush().map_err(|e| e.to_string())?;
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
            println!(
                "wrote {}, {} and {}",
                summary_path.display(),
                out.join("state.csv").display(),
                out.join("deformed.vtu").display()
            );
            Ok(())
        }
        Err(e) => {
            let v = serde_json::json!({ "status": "failed", "scene": name, "error": e.to_string() });
            write_json(&summary_path, &v)?;
            Err(e.to_string())
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let res = match cli.command {
        Command::Run { scene, out } => run(scene, out),
        Command::Check { scene } => load(Some(&scene)).and_then(|(s, name)| {
            let (model, problem, _) = s.build().map_err(|e| e.to_string())?;
            println!(
                "{name}: {} elements, {} nodes, {} DOF, {} fixed",
                model.mesh().n_elements(),
                model.mesh().n_nodes(),
                model.n_dofs(),
                problem.fixed_dofs.len()
            );
            Ok(())
        }),
    };
    match res {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("ancf: error: {msg}");
            ExitCode::FAILURE
        }
    }
}
