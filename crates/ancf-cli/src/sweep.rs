//! `ancf sweep`: error against run time over a ladder of step sizes, spectral radii and meshes,
//! against a reference run with a much smaller step on the finest mesh.

use crate::load;
use crate::plot::{loglog_svg, Point, Series};
use ancf_core::scene::Scene;
use std::path::PathBuf;

/// Final probe values and (wall time, steps, Newton iterations) of a scene run with (dt, rho)
/// on the mesh `cells`.
fn final_values(
    scene: &Scene,
    cells: [usize; 3],
    dt: f64,
    rho: f64,
) -> Result<(Vec<f64>, f64, usize, usize), String> {
    let mut sc = scene.on_cells(cells);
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

pub(crate) fn parse_cells(text: &str) -> Result<[usize; 3], String> {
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

/// The options of `ancf sweep` (flags unchanged; `--t-end` added).
#[derive(clap::Args)]
pub(crate) struct SweepArgs {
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
    /// reference runs on the last). Default: the scene's. Gradient-jump probes are located
    /// from their point on each mesh.
    #[arg(long, value_delimiter = ',')]
    cells: Vec<String>,
    /// End time of every run (default: the scene's `dynamics.t_end`).
    #[arg(long)]
    t_end: Option<f64>,
    #[arg(long, default_value = "out/sweep")]
    out: PathBuf,
}

/// The bar over the runs of a sweep (drawn only on a terminal).
fn runs_bar(n: usize) -> Result<indicatif::ProgressBar, String> {
    let bar = indicatif::ProgressBar::new(n as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} runs done, now {msg}, ETA {eta}",
        )
        .map_err(|e| e.to_string())?
        .progress_chars("=> "),
    );
    bar.set_message("reference");
    Ok(bar)
}

fn check_steps(a: &SweepArgs) -> Result<(), String> {
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if let Some(bad) = a.dt.iter().find(|x| !positive(**x)) {
        return Err(format!("--dt: {bad} is not a positive step"));
    }
    if !positive(a.reference_dt) {
        return Err(format!(
            "--reference-dt: {} is not a positive step",
            a.reference_dt
        ));
    }
    if let Some(t) = a.t_end.filter(|t| !positive(*t)) {
        return Err(format!("--t-end: {t} is not a positive time"));
    }
    if a.rho_inf.is_empty() || a.dt.is_empty() {
        return Err("--dt and --rho-inf need at least one value each".into());
    }
    Ok(())
}

/// Run the sweep; a failure at any stage leaves `summary.json` in the output folder with
/// `"status": "failed"` and the error, as `ancf run` does (the CSV and SVG are written only by a
/// sweep that finished).
pub(crate) fn sweep(a: SweepArgs) -> Result<(), String> {
    crate::with_failure_summary(&a.scene, &a.out, sweep_runs(&a))
}

fn sweep_runs(a: &SweepArgs) -> Result<(), String> {
    check_steps(a)?;
    let (mut sc, name) = load(Some(&a.scene))?;
    if let (Some(t), Some(d)) = (a.t_end, sc.dynamics.as_mut()) {
        d.t_end = t;
    }
    let meshes: Vec<[usize; 3]> = if a.cells.is_empty() {
        vec![
            sc.single_mesh("ancf sweep")
                .map_err(|e| e.to_string())?
                .cells,
        ]
    } else {
        a.cells
            .iter()
            .map(|c| parse_cells(c))
            .collect::<Result<_, _>>()?
    };
    let out = &a.out;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let finest = *meshes.last().ok_or("--cells: no mesh given")?;
    eprintln!(
        "ancf: sweep of {name}: reference dt {:e} on {}x{}x{} cells",
        a.reference_dt, finest[0], finest[1], finest[2]
    );
    let bar = runs_bar(1 + meshes.len() * a.rho_inf.len() * a.dt.len())?;
    let (reference, ref_wall, _, _) = final_values(&sc, finest, a.reference_dt, a.rho_inf[0])?;
    bar.inc(1);
    let mut csv = String::from("cells,rho_inf,dt,steps,newton_iterations,wall_time_s,error\n");
    let mut series = Vec::new();
    for m in &meshes {
        let tag = format!("{}x{}x{}", m[0], m[1], m[2]);
        for &rho in &a.rho_inf {
            let mut pts = Vec::new();
            for &dt in &a.dt {
                bar.set_message(format!("cells {tag}, rho_inf {rho}, dt {dt:e}"));
                let (v, wall, steps, newton) = final_values(&sc, *m, dt, rho)?;
                bar.inc(1);
                let err = v
                    .iter()
                    .zip(&reference)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                csv += &format!("{tag},{rho},{dt:e},{steps},{newton},{wall:.6},{err:e}\n");
                // on stdout (the bar is on stderr), also when the bar is hidden
                bar.suspend(|| println!("cells {tag}, rho_inf {rho}: dt {dt:.3e}: {steps} steps, {newton} Newton, {wall:.3} s, error {err:.3e}"));
                pts.push(Point {
                    x: wall,
                    y: err,
                    label: format!("dt = {dt:e}"),
                });
            }
            let label = if meshes.len() > 1 {
                format!("{tag}, rho_inf = {rho}")
            } else {
                format!("rho_inf = {rho}")
            };
            series.push(Series { label, points: pts });
        }
    }
    bar.finish_and_clear();
    std::fs::write(out.join("work_precision.csv"), csv).map_err(|e| e.to_string())?;
    let stem = a
        .scene
        .file_stem()
        .map_or(name.clone(), |s| s.to_string_lossy().into_owned());
    let t_end = sc.dynamics.as_ref().map_or(0.0, |d| d.t_end);
    let title = format!("{stem}: work precision at t_end = {t_end} s");
    let svg = loglog_svg(&series, &title, "wall time [s]", "max probe error at t_end");
    std::fs::write(out.join("work_precision.svg"), svg).map_err(|e| e.to_string())?;
    println!(
        "reference run {ref_wall:.2} s; wrote {0}/work_precision.csv and {0}/work_precision.svg",
        out.display()
    );
    Ok(())
}
