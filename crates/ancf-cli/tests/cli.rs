//! The CLI end to end: the embedded default scene, scene errors naming the field, and a failing
//! run that still writes its summary.

mod common;

use std::path::{Path, PathBuf};

use common::{
    bin, csv_rows, failure, run, run_error, scene, scene_path, summary, sweep, tmp, write,
};

fn scene_text() -> String {
    scene("cantilever")
}

/// The cantilever job: tip deflection of the 16-brick cantilever against Timoshenko,
/// P L^3/(3EI) + P L/(kappa G A) = 4.03e-2 m. The full clamp stiffens the root element and the
/// 4% deflection adds geometric stiffening: within 5%.
#[test]
fn cantilever_scene_runs_and_matches_beam_theory() {
    let out = tmp("cantilever");
    let st = bin()
        .args(["run", &scene_path("cantilever"), "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let s = summary(&out);
    assert_eq!(s["status"], "finished");
    assert_eq!(s["n_dofs"], 816);
    let (e, nu, l, b, h, p) = (1.0e7, 0.3, 1.0, 0.1, 0.1, 10.0);
    let i = b * h * h * h / 12.0;
    let g = e / (2.0 * (1.0 + nu));
    let kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
    let exact = p * l * l * l / (3.0 * e * i) + p * l / (kappa * g * b * h);
    let w = -s["tip_displacement"][2].as_f64().unwrap();
    assert!((w - exact).abs() < 0.05 * exact, "tip {w} vs {exact}");
    let csv = std::fs::read_to_string(out.join("state.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 68);
    assert!(s["newton_iterations"].as_u64().unwrap() >= 4);
}

/// `ancf run` of the scene `text` (in the fresh folder `tag`), which must fail; its
/// summary.json, which must say "failed", and its output folder.
fn failed_run(tag: &str, text: &str) -> (serde_json::Value, PathBuf) {
    let dir = tmp(tag);
    let path = write(&dir, "fail.toml", text);
    let out = dir.join("out");
    let o = run(&path, &out);
    assert!(!o.status.success());
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    (s, out)
}

/// The error of `ancf run` on the scene `text` (in the fresh folder `tag`) holds every one of
/// `want`.
fn assert_run_error(tag: &str, text: &str, want: &[&str]) {
    let err = run_error(tag, text);
    assert!(want.iter().all(|w| err.contains(w)), "{err}");
}

#[test]
fn misspelled_field_is_named() {
    let text = scene_text().replace("young_modulus", "youngs_modulus");
    // the field, and where it is: `bad.toml:<line>)` and the caret line
    assert_run_error("bad", &text, &["youngs_modulus", "bad.toml:", "^"]);
}

#[test]
fn bad_value_is_named() {
    let dir = tmp("badvalue");
    let text = scene_text().replace("cells = [16, 1, 1]", "cells = [16, 0, 1]");
    let path = write(&dir, "bad.toml", &text);
    let o = bin().arg("check").arg(&path).output().unwrap();
    let err = failure(&o);
    assert!(err.contains("mesh") && err.contains("cells[1]"), "{err}");
}

#[test]
fn failed_run_writes_its_summary() {
    let text = scene_text().replace("load_steps = 4", "load_steps = 1\nmax_iterations = 1");
    let (s, _) = failed_run("fail", &text);
    assert!(
        s["error"]
            .as_str()
            .unwrap()
            .contains("Newton did not converge"),
        "{s}"
    );
}

/// `ancf sweep SCENE ARGS --out OUT` (ARGS split at the spaces), which must succeed; the rows
/// of its work_precision.csv.
fn work_precision(scene: &Path, args: &str, out: &Path) -> Vec<Vec<String>> {
    let args: Vec<&str> = args.split(' ').collect();
    let o = sweep(scene, &args, out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    csv_rows(&out.join("work_precision.csv"))
}

fn pendulum_text() -> String {
    scene("pendulum_bricks_curvature")
}

/// The pendulum scene with `t_end` (seconds) written into the fresh folder `tag`; its path and
/// the output folder beside it.
fn short_pendulum(tag: &str, t_end: &str) -> (PathBuf, PathBuf) {
    let dir = tmp(tag);
    let text = pendulum_text().replace("t_end = 2.0", &format!("t_end = {t_end}"));
    (write(&dir, "p.toml", &text), dir.join("out"))
}

/// The pendulum scene (shortened to 0.2 s): probes.csv with the documented columns, the r_X1 jump
/// at B at round-off with the curvature conditions, the joints held.
#[test]
fn dynamic_pendulum_scene_writes_probes() {
    let (path, out) = short_pendulum("pendulum", "0.2");
    let st = run(&path, &out).status;
    assert!(st.success());
    let s = summary(&out);
    assert_eq!(s["status"], "finished");
    // 144 bar coordinates - 36 independent joint/curvature rows (as with the prescribed joint
    // points), plus the body's 12 natural coordinates less the revolute joint's 5 linear rows
    // (rigidity and drive stay in the augmented system)
    assert_eq!(s["n_reduced"], 108 + 7);
    assert!(s["max_constraint_violation"].as_f64().unwrap() < 1e-10);
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header[0], "t");
    assert!(
        header.contains(&"B_dF11") && header.contains(&"A_z") && header.contains(&"B_strain_E11")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 21); // t = 0 and every 5th of 100 steps
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for r in &rows {
        assert!(r[1].abs() < 1e-10, "jump of r_X1 at B: {}", r[1]);
        assert!(r[col("violation")] < 1e-10);
    }
    // the tip moves on a circle-like path at about rate x radius: |v| ~ 2 rad/s x 2 m at t = 0
    let v0 = (rows[0][col("A_v_vx")].powi(2) + rows[0][col("A_v_vz")].powi(2)).sqrt();
    assert!((v0 - 2.0 * 2.0).abs() < 1e-9, "initial tip speed {v0}");
    assert!(rows.last().unwrap()[col("kinetic")] > 0.0);
}

#[test]
fn dynamic_scene_errors_name_the_field() {
    let text = pendulum_text().replace("kind = \"position\"", "kind = \"acceleration\"");
    let want = [
        "kind = \"acceleration\"",
        ".kind must be one of \"position\"",
        "got \"acceleration\"",
    ];
    assert_run_error("dynbad", &text, &want);
}

/// A dynamic run that fails keeps the probe rows written so far and says so in summary.json.
#[test]
fn failed_dynamic_run_keeps_its_rows() {
    let text = pendulum_text()
        .replace("young_modulus = 1.2e6", "young_modulus = 1.2e2")
        .replace("rate = 2.0", "rate = 400.0")
        .replace("t_end = 2.0", "t_end = 1.0")
        .replace("output_every = 5", "output_every = 1");
    let (s, out) = failed_run("dynfail", &text);
    let rows = s["probe_rows"].as_u64().unwrap();
    assert!(rows >= 1);
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    assert_eq!(csv.lines().count() as u64, rows + 1);
    assert!(csv.lines().skip(1).all(|l| l
        .split(',')
        .all(|x| x.parse::<f64>().map(|v| v.is_finite()).unwrap_or(false))));
}

/// Error against run time on the (shortened) pendulum: the table has a row per (rho_inf, dt),
/// the errors are positive and fall with the step, and the plot is written.
#[test]
fn sweep_writes_work_precision() {
    let (path, out) = short_pendulum("sweep", "0.1");
    let args = "--dt 4e-3,2e-3 --reference-dt 2.5e-4 --rho-inf 0.8,1.0";
    let rows = work_precision(&path, args, &out);
    assert_eq!(rows.len(), 4);
    for pair in rows.chunks(2) {
        let e0: f64 = pair[0][6].parse().unwrap();
        let e1: f64 = pair[1][6].parse().unwrap();
        assert!(e0 > 0.0 && e1 > 0.0 && e1 < e0, "errors {e0} -> {e1}");
    }
    let svg = std::fs::read_to_string(out.join("work_precision.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.matches("<polyline").count() == 2);
}

/// A mesh ladder in the sweep: a soft cantilever falling under gravity, tip position at t_end,
/// meshes 1, 2 and 4 bricks long against the 4-brick reference; at the same step the coarser
/// meshes are further from it (the spatial error dominates), and bad `--cells` are named.
#[test]
fn sweep_over_meshes() {
    let dir = tmp("sweep_meshes");
    let path = write(&dir, "c.toml", include_str!("data/falling_cantilever.toml"));
    let out = dir.join("out");
    let args = "--dt 2e-3 --reference-dt 1e-3 --cells 1x1x1,2x1x1,4x1x1";
    let rows = work_precision(&path, args, &out);
    assert_eq!(rows.len(), 3);
    assert_eq!(rows[0][0], "1x1x1");
    let err: Vec<f64> = rows.iter().map(|r| r[6].parse().unwrap()).collect();
    assert!(err[0] > err[1] && err[1] > err[2], "errors {err:?}");
    let o = sweep(&path, &["--cells", "2x1"], &out);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--cells: \"2x1\" is not of the form"));
}

/// The embedded default main job is the soft pendulum: it runs to t = 2 s, the joints hold and
/// the r_X1 jump at B stays at round-off.
#[test]
fn default_main_job_is_the_soft_pendulum() {
    let out = tmp("default");
    let st = bin().args(["run", "--out"]).arg(&out).status().unwrap();
    assert!(st.success());
    let s = summary(&out);
    assert_eq!(s["status"], "finished");
    assert!((s["t_final"].as_f64().unwrap() - 2.0).abs() < 1e-12);
    assert!(s["max_constraint_violation"].as_f64().unwrap() < 1e-10);
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let max_jump = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap().abs())
        .fold(0.0, f64::max);
    assert!(max_jump < 1e-10, "r_X1 jump at B {max_jump}");
    assert!(out.join("series.pvd").exists());
    // the holder is drawn as a box (bodies.pvd): at t = 2 s it keeps its edges (0.05, 0.2, 0.2)
    // and has turned by phi = 2 t = 4 rad about +X2: its first axis is (cos 4, 0, -sin 4)
    assert!(std::fs::read_to_string(out.join("bodies.pvd"))
        .unwrap()
        .contains("vtu/bodies_001000.vtu"));
    let p = ancf_core::vtk::read_points(&out.join("vtu/bodies_001000.vtu")).unwrap();
    assert_eq!(p.len(), 8);
    let d = |a: usize, b: usize| -> [f64; 3] { std::array::from_fn(|i| p[b][i] - p[a][i]) };
    let len = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    for (a, b, l) in [(0, 1, 0.05), (0, 3, 0.2), (0, 4, 0.2)] {
        assert!(
            (len(d(a, b)) - l).abs() < 1e-9,
            "edge {a}-{b}: {}",
            len(d(a, b))
        );
    }
    let x = d(0, 1).map(|c| c / 0.05);
    let want = [4f64.cos(), 0.0, -4f64.sin()];
    for i in 0..3 {
        assert!((x[i] - want[i]).abs() < 1e-8, "axis {x:?} vs {want:?}");
    }
}
