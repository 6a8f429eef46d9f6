//! `ancf`: batch runs of scene files.
//!
//! ```text
//! ancf run [SCENE.toml] [--out DIR]   # no scene: the embedded default (the soft pendulum,
//!                                     # scenes/pendulum_bricks_curvature.toml)
//! ancf check SCENE.toml               # parse and build only, report the sizes
//! ancf sweep SCENE.toml --dt 4e-3,2e-3,1e-3 --reference-dt 1.25e-4 [--rho-inf 0.8,1.0]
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

/// The embedded default main job: the paper's soft pendulum (two bricks, curvature conditions).
const DEFAULT_SCENE: &str = include_str!("../../../scenes/pendulum_bricks_curvature.toml");

#[derive(Parser)]
#[command(
    name = "ancf",
    version,
    about = "ANCF soft-body simulator: batch runs of scene files"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene (default: the embedded soft pendulum) and write its outputs.
    Run {
        /// Scene file (TOML); omitted: the embedded default scene.
        scene: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
    },
    /// Parse and build a scene without solving it.
    Check { scene: PathBuf },
    /// Error against run time: run a dynamic scene over a ladder of step sizes (and spectral
    /// radii) against a reference run with a much smaller step; writes work_precision.csv and
    /// work_precision.svg (log-log error vs wall time per setting).
    Sweep {
        scene: PathBuf,
        /// Step sizes, comma separated.
        #[arg(long, value_delimiter = ',', default_values_t = vec![4e-3, 2e-3, 1e-3])]
        dt: Vec<f64>,
        /// Step of the reference run.
        #[arg(long, default_value_t = 1.25e-4)]
        reference_dt: f64,
        /// Spectral radii, comma separated (one curve each).
        #[arg(long, value_delimiter = ',', default_values_t = vec![0.8])]
        rho_inf: Vec<f64>,
        /// Meshes (`mesh.cells`), comma separated, e.g. `2x1x1,4x1x1` (one curve each; the
        /// reference runs on the last). Default: the scene's.
        #[arg(long, value_delimiter = ',')]
        cells: Vec<String>,
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
    },
}

/// Final probe values and (wall time, steps, Newton iterations) of a scene run with (dt, rho)
/// on the mesh `cells`.
fn final_values(
    scene: &Scene,
    cells: [usize; 3],
    dt: f64,
    rho: f64,
) -> Result<(Vec<f64>, f64, usize, usize), String> {
    let mut sc = scene.clone();
    sc.mesh.cells = cells;
    let d = sc
        .dynamics
        .as_mut()
        .ok_or("the scene has no [dynamics] section")?;
    d.dt = dt;
    d.rho_inf = rho;
    d.output_every = usize::MAX;
    sc.output.vtu_every = 0;
    let mut last = Vec::new();
    // the probe columns, without the trailing energies / violation / Newton count
    let n_probe = sc.n_probe_values();
    let rep = sc
        .run_dynamic(&mut |_, _, v, _| {
            last = v[..n_probe].to_vec();
            Ok(())
        })
        .map_err(|e| e.to_string())?;
    Ok((last, rep.wall_time_s, rep.steps, rep.newton_iterations))
}

/// A log-log plot of (x, y) series as SVG.
fn loglog_svg(series: &[(String, Vec<(f64, f64)>)], xlabel: &str, ylabel: &str) -> String {
    let pts: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.1.iter().copied())
        .filter(|p| p.0 > 0.0 && p.1 > 0.0)
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in &pts {
        x0 = x0.min(x.log10());
        x1 = x1.max(x.log10());
        y0 = y0.min(y.log10());
        y1 = y1.max(y.log10());
    }
    let (x0, x1, y0, y1) = (
        x0.floor(),
        x1.ceil().max(x0.floor() + 1.0),
        y0.floor(),
        y1.ceil().max(y0.floor() + 1.0),
    );
    let (w, h, m) = (640.0, 440.0, 70.0);
    let px = |x: f64| m + (x.log10() - x0) / (x1 - x0) * (w - 2.0 * m);
    let py = |y: f64| h - m - (y.log10() - y0) / (y1 - y0) * (h - 2.0 * m);
    let mut s = format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    s += &format!(
        "<rect x=\"{m}\" y=\"{m}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n",
        w - 2.0 * m,
        h - 2.0 * m
    );
    for k in (x0 as i32)..=(x1 as i32) {
        let x = px(10f64.powi(k));
        s += &format!("<line x1=\"{x}\" y1=\"{}\" x2=\"{x}\" y2=\"{}\" stroke=\"#ccc\"/><text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">1e{k}</text>\n", m, h - m, h - m + 18.0);
    }
    for k in (y0 as i32)..=(y1 as i32) {
        let y = py(10f64.powi(k));
        s += &format!("<line x1=\"{m}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#ccc\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\">1e{k}</text>\n", w - m, m - 6.0, y + 4.0);
    }
    s += &format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{xlabel}</text>\n",
        w / 2.0,
        h - 20.0
    );
    s += &format!("<text x=\"18\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 18 {})\">{ylabel}</text>\n", h / 2.0, h / 2.0);
    let colors = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"];
    for (i, (name, pts)) in series.iter().enumerate() {
        let c = colors[i % colors.len()];
        let path: Vec<String> = pts
            .iter()
            .filter(|p| p.0 > 0.0 && p.1 > 0.0)
            .map(|(x, y)| format!("{:.1},{:.1}", px(*x), py(*y)))
            .collect();
        s += &format!(
            "<polyline fill=\"none\" stroke=\"{c}\" stroke-width=\"2\" points=\"{}\"/>\n",
            path.join(" ")
        );
        for p in &path {
            let (a, b) = p.split_once(',').unwrap_or(("0", "0"));
            s += &format!("<circle cx=\"{a}\" cy=\"{b}\" r=\"4\" fill=\"{c}\"/>\n");
        }
        s += &format!(
            "<text x=\"{}\" y=\"{}\" fill=\"{c}\">{name}</text>\n",
            w - m - 110.0,
            m + 18.0 + 16.0 * i as f64
        );
    }
    s + "</svg>\n"
}

fn parse_cells(text: &str) -> Result<[usize; 3], String> {
    let v: Vec<usize> = text
        .split('x')
        .map(|x| x.trim().parse::<usize>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("--cells: {text:?} is not of the form NXxNYxNZ (e.g. 4x1x1)"))?;
    match v[..] {
        [a, b, c] if a > 0 && b > 0 && c > 0 => Ok([a, b, c]),
        _ => Err(format!(
            "--cells: {text:?} is not of the form NXxNYxNZ (e.g. 4x1x1)"
        )),
    }
}

fn sweep(
    scene: PathBuf,
    dts: Vec<f64>,
    reference_dt: f64,
    rhos: Vec<f64>,
    cells: Vec<String>,
    out: PathBuf,
) -> Result<(), String> {
    let (sc, name) = load(Some(&scene))?;
    let meshes: Vec<[usize; 3]> = if cells.is_empty() {
        vec![sc.mesh.cells]
    } else {
        cells
            .iter()
            .map(|c| parse_cells(c))
            .collect::<Result<_, _>>()?
    };
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let finest = *meshes.last().expect("at least one mesh");
    eprintln!(
        "ancf: sweep of {name}: reference dt {reference_dt:e} on {}x{}x{} cells",
        finest[0], finest[1], finest[2]
    );
    let (reference, ref_wall, _, _) = final_values(&sc, finest, reference_dt, rhos[0])?;
    let mut csv = String::from("cells,rho_inf,dt,steps,newton_iterations,wall_time_s,error\n");
    let mut series = Vec::new();
    for m in &meshes {
        let tag = format!("{}x{}x{}", m[0], m[1], m[2]);
        for &rho in &rhos {
            let mut pts = Vec::new();
            for &dt in &dts {
                let (v, wall, steps, newton) = final_values(&sc, *m, dt, rho)?;
                let err = v
                    .iter()
                    .zip(&reference)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                csv += &format!("{tag},{rho},{dt:e},{steps},{newton},{wall:.6},{err:e}\n");
                println!("cells {tag}, rho_inf {rho}: dt {dt:.3e}: {steps} steps, {newton} Newton, {wall:.3} s, error {err:.3e}");
                pts.push((wall, err));
            }
            let label = if meshes.len() > 1 {
                format!("{tag}, rho_inf = {rho}")
            } else {
                format!("rho_inf = {rho}")
            };
            series.push((label, pts));
        }
    }
    std::fs::write(out.join("work_precision.csv"), csv).map_err(|e| e.to_string())?;
    let svg = loglog_svg(&series, "wall time [s]", "max probe error at t_end");
    std::fs::write(out.join("work_precision.svg"), svg).map_err(|e| e.to_string())?;
    println!(
        "reference run {ref_wall:.2} s; wrote {0}/work_precision.csv and {0}/work_precision.svg",
        out.display()
    );
    Ok(())
}

fn load(scene: Option<&Path>) -> Result<(Scene, String), String> {
    match scene {
        Some(p) => Scene::from_file(p)
            .map(|s| (s, p.display().to_string()))
            .map_err(|e| e.to_string()),
        None => Scene::from_toml(DEFAULT_SCENE)
            .map(|s| (s, "<embedded scenes/pendulum_bricks_curvature.toml>".into()))
            .map_err(|e| e.to_string()),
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
    let mut csv = std::io::BufWriter::new(
        std::fs::File::create(&csv_path).map_err(|e| format!("cannot write probes.csv: {e}"))?,
    );
    let cols = scene.probe_columns();
    writeln!(
        csv,
        "t{}{}",
        if cols.is_empty() { "" } else { "," },
        cols.join(",")
    )
    .map_err(|e| e.to_string())?;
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
    // only the mesh is needed for the VTU frames: the model is built once, by run_dynamic
    let mesh = scene.build_mesh().map_err(|e| e.to_string())?;
    let mut pvd = ancf_core::vtk::PvdSeries::new(&out.join("series.pvd"));
    let mut bodies_pvd = ancf_core::vtk::PvdSeries::new(&out.join("bodies.pvd"));
    let nm = mesh.n_dofs();
    if vtu_every > 0 {
        std::fs::create_dir_all(out.join("vtu")).map_err(|e| format!("cannot create vtu/: {e}"))?;
    }
    let res = scene.run_dynamic(&mut |step, t, v, e| {
        if vtu_every > 0 && step % vtu_every == 0 {
            let name = format!("vtu/frame_{step:06}.vtu");
            ancf_core::vtk::write_vtu(&out.join(&name), &mesh, &e[..nm], subdiv)?;
            pvd.push(t, &name)?;
            let boxes = scene.body_boxes(nm, e);
            if !boxes.is_empty() {
                let name = format!("vtu/bodies_{step:06}.vtu");
                ancf_core::vtk::write_boxes_vtu(&out.join(&name), &boxes)?;
                bodies_pvd.push(t, &name)?;
            }
        }
        let line: Vec<String> = std::iter::once(format!("{t:.9e}"))
            .chain(v.iter().map(|x| format!("{x:.12e}")))
            .collect();
        writeln!(csv, "{}", line.join(","))
            .and_then(|_| csv.flush())
            .map_err(|e| ancf_core::AncfError::Input(format!("cannot write probes.csv: {e}")))?;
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
            println!(
                "wrote {} ({rows} rows) and {}",
                csv_path.display(),
                summary_path.display()
            );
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
            ancf_core::vtk::write_vtu(
                &out.join("deformed.vtu"),
                model.mesh(),
                &sol.e,
                scene.output.vtu_subdivisions,
            )
            .map_err(|e| e.to_string())?;
            let dpn = model.mesh().dofs_per_node();
            let mut f = std::io::BufWriter::new(
                std::fs::File::create(out.join("state.csv"))
                    .map_err(|e| format!("cannot write state.csv: {e}"))?,
            );
            let names = [
                "x", "y", "z", "x_X1", "y_X1", "z_X1", "x_X2", "y_X2", "z_X2", "x_X3", "y_X3",
                "z_X3",
            ];
            writeln!(f, "node,{}", names[..dpn].join(",")).map_err(|e| e.to_string())?;
            for n in 0..model.mesh().n_nodes() {
                let row: Vec<String> = sol.e[n * dpn..(n + 1) * dpn]
                    .iter()
                    .map(|x| format!("{x:.17e}"))
                    .collect();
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
            let v =
                serde_json::json!({ "status": "failed", "scene": name, "error": e.to_string() });
            write_json(&summary_path, &v)?;
            Err(e.to_string())
        }
    }
}

/// Runs the `ancf` command line on `args` (the program name first, as `std::env::args()` gives
/// it) and returns the process exit code: 0 on success, 1 for a failed run, 2 for a usage error
/// (clap's), 0 for `--help` / `--version`. The binary and the Python wheel's `ancf` entry point
/// both call this, so they behave the same.
pub fn run_cli<I: IntoIterator<Item = String>>(args: I) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // help and version go to stdout with code 0, usage errors to stderr with code 2
            let _ = e.print();
            return e.exit_code();
        }
    };
    let res = match cli.command {
        Command::Run { scene, out } => run(scene, out),
        Command::Sweep {
            scene,
            dt,
            reference_dt,
            rho_inf,
            cells,
            out,
        } => sweep(scene, dt, reference_dt, rho_inf, cells, out),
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
        Ok(()) => 0,
        Err(msg) => {
            eprintln!("ancf: error: {msg}");
            1
        }
    }
}
