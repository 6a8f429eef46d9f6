//! `ancf sweep`: error against run time over a ladder of step sizes, spectral radii and meshes,
//! against a reference run with a much smaller step on the finest mesh.

use crate::load;
use crate::plot::loglog_svg;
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

pub(crate) fn sweep(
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
