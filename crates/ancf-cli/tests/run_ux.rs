//! What `ancf run` tells its user: one status vocabulary, warnings, the same counters for
//! failed / interrupted runs as for finished ones, t_final == t_end, `--set` / `--t-end` /
//! `--dt` overrides, progress lines without a terminal, the main job's last lines and the CSV
//! columns' units, and signals caught before anything else.

mod common;

use common::{bin, interrupt, run_cmd, scene_path, summary, tmp, wait_for_rows, write};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};

/// `ancf run SCENE --out DIR ARGS...` with stderr piped (not a terminal).
fn run(scene: &str, out: &Path, args: &[&str]) -> Output {
    run_cmd(scene, out).args(args).output().unwrap()
}

/// [`run`] into the fresh folder `tag`, which must succeed: the output, the folder, its
/// summary.json.
fn finished(scene: &str, tag: &str, args: &[&str]) -> (Output, PathBuf, Value) {
    let out = tmp(tag);
    let o = run(scene, &out, args);
    assert!(o.status.success(), "{o:?}");
    let s = summary(&out);
    (o, out, s)
}

/// `ancf run --out OUT` (the embedded main job), as a command to add arguments to.
fn default_run(out: &Path) -> std::process::Command {
    let mut c = bin();
    c.args(["run", "--out"]).arg(out);
    c
}

fn keys(v: &Value) -> BTreeSet<String> {
    v.as_object().unwrap().keys().cloned().collect()
}

/// The short soft pendulum without frames (0.05 s, a row per 5 steps).
const SHORT: [&str; 4] = ["--t-end", "0.05", "--set", "output.vtu_every=0"];

/// t = n dt and a last step that lands on t_end: exactly 5 after 5000 steps of 1e-3 (the sum of
/// 5000 steps of 1e-3 is 4.999999999999916), and a t_end that is no multiple of dt (a shortened
/// last step) exactly too.
#[test]
fn t_final_is_t_end_exactly() {
    // the case: a 5 s sloshing run (2 fluid bricks in the moving tank) at dt = 1e-3
    let scene = scene_path("sloshing_bricks_plain");
    let (_, out, s) = finished(
        &scene,
        "tfinal",
        &[
            "--t-end",
            "5",
            "--dt",
            "1e-3",
            "--set",
            "output.vtu_every=0,dynamics.output_every=1000",
            "--quiet",
        ],
    );
    assert_eq!(s["status"], "finished");
    assert_eq!(s["t_final"].as_f64(), Some(5.0), "{s}");
    assert_eq!(s["steps"], 5000);
    assert_eq!(s["overrides"]["dynamics.t_end"], 5.0);
    assert_eq!(s["overrides"]["dynamics.dt"], 1e-3);
    assert_eq!(s["overrides"]["output.vtu_every"], 0.0);
    // the last row is at t_end
    let csv = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let t_last: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(t_last, 5.0);
    let (_, _, s) = finished(
        &scene,
        "tfinal_short",
        &["--t-end", "0.0105", "--dt", "1e-3", "--quiet"],
    );
    assert_eq!(s["t_final"].as_f64(), Some(0.0105), "{s}");
    assert_eq!(s["steps"], 11, "10 full steps and a half one");
}

/// The three warnings, each on stderr and in summary.json, and none for a plain run.
#[test]
fn warnings_go_to_stderr_and_the_summary() {
    let scene = scene_path("pendulum_bricks_curvature");
    let out = tmp("warn_none");
    let o = run(&scene, &out, &SHORT);
    assert!(o.status.success(), "{o:?}");
    assert_eq!(summary(&out)["warnings"], serde_json::json!([]));
    assert!(!String::from_utf8_lossy(&o.stderr).contains("warning"));
    // dt > t_end: a single (shortened) step, which converges here
    let (o, _, s) = finished(
        &scene,
        "warn_dt",
        &[
            "--t-end",
            "1e-3",
            "--dt",
            "2e-3",
            "--set",
            "output.vtu_every=0",
        ],
    );
    let w: Vec<&str> = s["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("dt = 0.002 is larger than t_end = 0.001"),
        "{w:?}"
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("ancf: warning: dt = 0.002 is larger than t_end"),
        "{stderr}"
    );
    // a step far too large for the drive: rejected steps outnumber the accepted ones and the
    // step is halved below dt / 8 (the dt = 10 for t_end = 5, here on 0.5 s)
    let out = tmp("warn_reject");
    let o = run(
        &scene,
        &out,
        // dt = 2: Newton converges from steps of 0.125 = dt / 16 on (dt = 1 stops at dt / 8)
        &["--t-end", "0.5", "--dt", "2", "--set", "output.vtu_every=0"],
    );
    let s = summary(&out);
    let w = s["warnings"].as_array().unwrap();
    let text: Vec<&str> = w.iter().map(|x| x.as_str().unwrap()).collect();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(s["rejected_steps"].as_u64() > s["steps"].as_u64(), "{s}");
    for want in [
        "is larger than t_end",
        "rejected steps outnumber the",
        "below dt / 8",
    ] {
        assert!(
            text.iter().any(|t| t.contains(want)),
            "{want:?} not in {text:?}"
        );
        assert!(stderr.contains(want), "{want:?} not on stderr {stderr}");
    }
}

/// A run failing midway and an interrupted one have every key of a finished run's summary
/// (the counters up to where they got), plus the error.
#[test]
fn failed_and_interrupted_runs_have_the_counters() {
    let scene = scene_path("pendulum_bricks_curvature");
    let out = tmp("counters_ok");
    assert!(run(&scene, &out, &SHORT).status.success());
    let finished = keys(&summary(&out));
    for k in [
        "steps",
        "rejected_steps",
        "newton_iterations",
        "factorizations",
        "wall_time_s",
        "time_split_s",
        "n_dofs",
        "n_reduced",
        "t_final",
        "columns",
        "warnings",
    ] {
        assert!(finished.contains(k), "{k} not in {finished:?}");
    }
    // fails midway: a very soft bar spun fast (Newton gives up after some steps)
    let out = tmp("counters_failed");
    let o = run(
        &scene,
        &out,
        &[
            "--set",
            "material.young_modulus=1.2e2,joint.0.drive.rate=400,dynamics.output_every=1",
            "--t-end",
            "1",
            "--set",
            "output.vtu_every=0",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    let have = keys(&s);
    let missing: Vec<_> = finished.difference(&have).collect();
    assert!(
        missing.is_empty(),
        "the failed summary lacks {missing:?}: {s}"
    );
    assert!(s["steps"].as_u64().unwrap() >= 1 && s["rejected_steps"].as_u64().unwrap() >= 1);
    assert!(s["t_final"].as_f64().unwrap() > 0.0 && s["t_final"].as_f64().unwrap() < 1.0);
    assert_eq!(s["t_final"], s["t_last"]);
    // interrupted (SIGINT) once rows are written
    let out = tmp("counters_int");
    let child = bin()
        .args(["run", &scene, "--out"])
        .arg(&out)
        .args([
            "--t-end",
            "200",
            "--set",
            "output.vtu_every=0,dynamics.output_every=1",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for_rows(&out.join("probes.csv"), 3, "counters_int");
    let s = interrupt(child, "INT", 130, &out, "counters");
    let have = keys(&s);
    let missing: Vec<_> = finished.difference(&have).collect();
    assert!(
        missing.is_empty(),
        "the interrupted summary lacks {missing:?}: {s}"
    );
    assert!(s["steps"].as_u64().unwrap() >= 3, "{s}");
}

/// `--set` on `run`: scan's syntax, one value per field (a list names the flag), unknown fields
/// named, applied before the scene is checked (an override mends a bad value of the file).
#[test]
fn run_takes_overrides() {
    let scene = scene_path("pendulum_bricks_curvature");
    let out = tmp("set_list");
    let o = run(&scene, &out, &["--set", "material.density=900,1000"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--set") && err.contains("one value per field"),
        "{err}"
    );
    assert_eq!(summary(&out)["status"], "failed");
    let o = run(&scene, &out, &["--set", "material.densty=900"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("material.densty"), "{err}");
    let o = run(&scene, &out, &["--set", "material.density"]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("is not of the form PATH=v1"));
    // an override out of range is the scene's own error naming the field
    let o = run(&scene, &out, &["--dt=-1"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("dynamics.dt"),
        "{o:?}"
    );
    // a static scene has no time to set
    let o = run(&scene_path("cantilever"), &out, &["--t-end", "1"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("no [dynamics]"),
        "{o:?}"
    );
    // applied before the check: a file with dt = 0 runs with --dt
    let dir = tmp("set_mend");
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("dt = 2e-3", "dt = 0.0");
    assert!(text.contains("dt = 0.0"), "the scene's dt line changed");
    let bad = write(&dir, "bad.toml", &text);
    let o = run(bad.to_str().unwrap(), &dir.join("out"), &SHORT);
    assert_eq!(o.status.code(), Some(1), "dt = 0 must fail without --dt");
    let mut args = SHORT.to_vec();
    args.extend(["--dt", "2e-3", "--set", "material.density=1400"]);
    let o = run(bad.to_str().unwrap(), &dir.join("out"), &args);
    assert!(o.status.success(), "{o:?}");
    let s = summary(&dir.join("out"));
    assert_eq!(s["overrides"]["dynamics.dt"], 2e-3);
    assert_eq!(s["overrides"]["material.density"], 1400.0);
    assert_eq!(s["t_final"].as_f64(), Some(0.05));
}

/// `--set` of a word: a field that takes a name (`dynamics.linear_solver=direct`) is set as
/// written and recorded; a wrong word is the scene's own error naming the field.
#[test]
fn run_takes_word_overrides() {
    let scene = scene_path("pendulum_bricks_curvature");
    let mut args = SHORT.to_vec();
    args.extend(["--set", "dynamics.linear_solver=iterative"]);
    let (_, _, s) = finished(&scene, "set_word", &args);
    assert_eq!(s["overrides"]["dynamics.linear_solver"], "iterative");
    assert_eq!(s["linear_solver"], "iterative", "{s}");
    let out = tmp("set_bad_word");
    let o = run(&scene, &out, &["--set", "dynamics.linear_solver=fastest"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("linear_solver") && err.contains("fastest"),
        "{err}"
    );
}

/// Without a terminal a progress line every ANCF_PROGRESS_INTERVAL seconds to stderr, none with
/// --quiet.
#[test]
fn progress_lines_without_a_terminal() {
    let scene = scene_path("pendulum_bricks_curvature");
    let out = tmp("progress");
    let args = ["--t-end", "0.6", "--set", "output.vtu_every=0"];
    let o = bin()
        .args(["run", &scene, "--out"])
        .arg(&out)
        .args(args)
        .env("ANCF_PROGRESS_INTERVAL", "0.05")
        .output()
        .unwrap();
    assert!(o.status.success(), "{o:?}");
    let stderr = String::from_utf8_lossy(&o.stderr);
    let lines: Vec<&str> = stderr.lines().filter(|l| l.starts_with("t = ")).collect();
    assert!(!lines.is_empty(), "no progress line in {stderr}");
    for l in &lines {
        // t = 0.12 / 0.60 s (20 %), 0 s elapsed, ETA 1 s
        let (t, rest) = l[4..].split_once(" / ").unwrap();
        let t: f64 = t.parse().unwrap();
        assert!(rest.starts_with("0.60 s ("), "{l}");
        let pct: f64 = rest[8..].split_once(" %)").unwrap().0.parse().unwrap();
        assert!((pct - 100.0 * t / 0.6).abs() <= 1.5, "{l}");
        // (at t = 0 the ETA is "unknown")
        let eta_ok = l.ends_with(" s") || (t == 0.0 && l.ends_with("ETA unknown"));
        assert!(l.contains(" elapsed, ETA ") && eta_ok, "{l}");
    }
    let o = bin()
        .args(["run", &scene, "--out"])
        .arg(&out)
        .args(args)
        .arg("--quiet")
        .env("ANCF_PROGRESS_INTERVAL", "0.05")
        .output()
        .unwrap();
    assert!(o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!stderr.lines().any(|l| l.starts_with("t = ")), "{stderr}");
}

/// The main job says what it ran, lists what it wrote (with the frame counts) and how to open
/// it; summary.json gives every CSV column with its unit.
#[test]
fn main_job_says_what_it_ran_and_wrote() {
    let out = tmp("mainjob");
    let o = default_run(&out).args(["--t-end", "0.1"]).output().unwrap();
    assert!(o.status.success(), "{o:?}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    for want in [
        "ran The paper's soft pendulum",
        "2 brick elements, 1 rigid body, 5 joints",
        "probes.csv (11 rows",
        "summary.json",
        "series.pvd (2 VTU frames",
        "bodies.pvd (2 VTU frames",
        "open it in ParaView: paraview ",
    ] {
        assert!(stdout.contains(want), "{want:?} not in {stdout}");
    }
    let s = summary(&out);
    let cols = s["columns"].as_array().unwrap();
    let header = std::fs::read_to_string(out.join("probes.csv")).unwrap();
    let header: Vec<&str> = header.lines().next().unwrap().split(',').collect();
    let names: Vec<&str> = cols.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(names, header);
    let unit = |n: &str| cols.iter().find(|c| c["name"] == n).unwrap()["unit"].clone();
    assert_eq!(unit("t"), "s");
    assert_eq!(unit("kinetic"), "J");
    assert_eq!(unit("newton"), "1");
    for c in cols {
        let (n, u) = (c["name"].as_str().unwrap(), c["unit"].as_str().unwrap());
        if n.contains("_dF") {
            assert_eq!(u, "1", "{n}");
        }
        if n.ends_with("_x") || n.ends_with("_y") || n.ends_with("_z") {
            assert_eq!(u, "m", "{n}");
        }
    }
}

/// A scene of parts: the "ran" line counts every part's elements (the soft tank: 2 water
/// bricks and the 22 bricks of its walls), not the first part's alone.
#[test]
fn ran_line_counts_every_part() {
    let scene = scene_path("soft_tank");
    let out = tmp("parts_ran");
    let o = run(
        &scene,
        &out,
        &["--t-end", "0.01", "--set", "output.vtu_every=0"],
    );
    assert!(o.status.success(), "{o:?}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("24 brick (2 parts) elements"), "{stdout}");
}

/// The units of a fluid's columns: pressure probe (J: 1, p: Pa), mass centre (m, m/s), wall
/// forces (N) and work (J), read from `ancf check`-free summary of a two-step run.
#[test]
fn fluid_columns_have_units() {
    let scene = scene_path("sloshing_bricks_plain");
    let args = ["--t-end", "2e-3", "--set", "output.vtu_every=0", "--quiet"];
    let (_, _, s) = finished(&scene, "fluid_units", &args);
    for c in s["columns"].as_array().unwrap() {
        let (n, u) = (c["name"].as_str().unwrap(), c["unit"].as_str().unwrap());
        let want = if n.starts_with("wall_") && n != "wall_work" {
            "N"
        } else if n == "wall_work" {
            "J"
        } else if n.ends_with("_p") {
            "Pa"
        } else if n.ends_with("_J") {
            "1"
        } else if n.ends_with("_vx") || n.ends_with("_vy") || n.ends_with("_vz") {
            "m/s"
        } else {
            continue;
        };
        assert_eq!(u, want, "{n}");
    }
}

/// A signal in the first moments (here: while the test hook holds the start, before the
/// arguments are parsed) still leaves summary.json "interrupted" and exit code 130.
#[test]
fn early_sigint_leaves_an_interrupted_summary() {
    let out = tmp("early");
    let child = default_run(&out)
        .env("ANCF_TEST_START_DELAY_MS", "1500")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(300));
    let s = interrupt(child, "INT", 130, &out, "early");
    assert!(
        s["error"]
            .as_str()
            .unwrap()
            .contains("before the run began"),
        "{s}"
    );
}
