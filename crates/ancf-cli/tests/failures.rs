//! Every failed `ancf run`, whatever the stage, leaves `summary.json` with `"status": "failed"`
//! and the error; SIGINT / SIGTERM stop a run after its current row with
//! `"status": "interrupted"` and the exit codes 130 / 143.

mod common;

use common::{
    interrupt, run, run_cmd, scene, spawn_quiet, summary, sweep, tmp, wait_for_rows, write,
};
use std::path::{Path, PathBuf};
use std::process::Child;

/// Run `text` as a scene file; the run must fail (exit code 1) and leave a failed summary whose
/// error contains every one of `want` (as does the message on stderr).
fn assert_failed_run(tag: &str, text: &str, want: &[&str]) {
    let dir = tmp(tag);
    let path = write(&dir, "scene.toml", text);
    let out = dir.join("out");
    let o = run(&path, &out);
    assert_eq!(o.status.code(), Some(1), "{tag}: {o:?}");
    let stderr = String::from_utf8_lossy(&o.stderr);
    let s = summary(&out);
    assert_eq!(s["status"], "failed", "{tag}: {s}");
    assert_eq!(s["scene"], path.display().to_string(), "{tag}");
    let err = s["error"].as_str().unwrap();
    for w in want {
        assert!(err.contains(w), "{tag}: summary error {err:?} lacks {w:?}");
        assert!(stderr.contains(w), "{tag}: stderr {stderr:?} lacks {w:?}");
    }
}

/// `ancf run` of the scene `text` (written to `dir/scene.toml`) started; the child and its
/// output folder.
fn spawn_run(dir: &Path, text: &str) -> (Child, PathBuf) {
    let path = write(dir, "scene.toml", text);
    let out = dir.join("out");
    (spawn_quiet(&mut run_cmd(&path, &out)), out)
}

#[test]
fn toml_syntax_error_leaves_a_failed_summary() {
    let text = scene("cantilever").replace("[material]", "[material");
    // the file with the line of the unclosed table, and the caret under it
    assert_failed_run("syntax", &text, &["scene.toml:", "^"]);
}

#[test]
fn unknown_field_leaves_a_failed_summary() {
    let text = scene("cantilever").replace("young_modulus", "youngs_modulus");
    assert_failed_run("unknown_field", &text, &["youngs_modulus"]);
    let text = scene("pendulum_bricks_curvature").replace("t_end = 2.0", "t_ende = 2.0");
    assert_failed_run("unknown_field_dyn", &text, &["t_ende"]);
}

#[test]
fn mesh_that_cannot_be_built_leaves_a_failed_summary() {
    for (tag, name) in [
        ("cells_s", "cantilever"),
        ("cells_d", "pendulum_bricks_curvature"),
    ] {
        let text = scene(name)
            .replace("cells = [16, 1, 1]", "cells = [0, 1, 1]")
            .replace("cells = [2, 1, 1]", "cells = [0, 1, 1]");
        assert_failed_run(tag, &text, &["mesh.cells[0]"]);
    }
}

/// Cell counts whose arrays could not be allocated are an error before anything is built, not
/// a panic ("capacity overflow") or an abort.
#[test]
fn huge_mesh_leaves_a_failed_summary() {
    for (tag, cells) in [
        ("huge1", "[1000000000000, 1000000000000, 1]"),
        ("huge2", "[100000, 100000, 1000]"),
        ("huge3", "[18446744073709551615, 2, 1]"),
    ] {
        let text = scene("cantilever").replace("cells = [16, 1, 1]", &format!("cells = {cells}"));
        assert_failed_run(tag, &text, &["mesh.cells", "at most 1e7"]);
    }
}

#[test]
fn negative_size_leaves_a_failed_summary() {
    let text = scene("cantilever").replace("size = [1.0, 0.1, 0.1]", "size = [-1.0, 0.1, 0.1]");
    assert_failed_run("size_s", &text, &["mesh.size"]);
    let text = scene("pendulum_bricks_curvature")
        .replace("size = [2.0, 0.2, 0.2]", "size = [2.0, -0.2, 0.2]");
    assert_failed_run("size_d", &text, &["mesh.size"]);
}

#[test]
fn unknown_element_leaves_a_failed_summary() {
    let text = scene("pendulum_bricks_curvature")
        .replace("element = \"brick\"", "element = \"hexahedron27\"");
    assert_failed_run("element", &text, &["hexahedron27"]);
}

#[test]
fn missing_scene_file_leaves_a_failed_summary() {
    let dir = tmp("missing");
    let out = dir.join("out");
    let o = run(dir.join("nope.toml"), &out);
    assert_eq!(o.status.code(), Some(1));
    let s = summary(&out);
    assert_eq!(s["status"], "failed");
    assert!(s["error"].as_str().unwrap().contains("cannot read"), "{s}");
}

/// A long run (the soft pendulum to 200 s, a row every step) stopped by `signal` once probes.csv
/// has rows: exit code `code`, summary.json "interrupted" with the rows kept, every kept row
/// complete.
fn interrupt_long_run(tag: &str, signal: &str, code: i32) {
    let dir = tmp(tag);
    let text = scene("pendulum_bricks_curvature")
        .replace("t_end = 2.0", "t_end = 200.0")
        .replace("output_every = 5", "output_every = 1");
    let (child, out) = spawn_run(&dir, &text);
    let csv = out.join("probes.csv");
    wait_for_rows(&csv, 3, tag);
    let s = interrupt(child, signal, code, &out, tag);
    assert!(
        s["error"].as_str().unwrap().contains("stopped at t ="),
        "{s}"
    );
    let rows = s["probe_rows"].as_u64().unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    let ncol = text.lines().next().unwrap().split(',').count();
    assert_eq!(text.lines().count() as u64, rows + 1, "{tag}: rows kept");
    assert!(rows >= 3);
    for l in text.lines().skip(1) {
        let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), ncol, "{tag}: a truncated row {l}");
    }
    // the last row is the step the run stopped after: far from t_end
    let t_last = s["t_last"].as_f64().unwrap();
    assert!(t_last > 0.0 && t_last < 200.0, "t_last {t_last}");
}

#[test]
fn sigint_stops_a_run_with_its_summary() {
    interrupt_long_run("sigint", "INT", 130);
}

#[test]
fn sigterm_stops_a_run_with_its_summary() {
    interrupt_long_run("sigterm", "TERM", 143);
}

/// A static solve cannot stop between steps: SIGINT during it writes summary.json with
/// "interrupted" and exits with 130 at once (a large cantilever in many load steps, which would
/// take far longer than the test waits).
#[test]
fn sigint_during_a_static_solve_writes_its_summary() {
    let dir = tmp("sigint_static");
    let text = scene("cantilever")
        .replace("cells = [16, 1, 1]", "cells = [48, 4, 4]")
        .replace("load_steps = 4", "load_steps = 200");
    let (child, out) = spawn_run(&dir, &text);
    let t0 = std::time::Instant::now();
    while !out.exists() {
        assert!(t0.elapsed().as_secs() < 60, "no output folder");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // past the folder's creation the handlers are installed within microseconds
    std::thread::sleep(std::time::Duration::from_millis(300));
    let s = interrupt(child, "INT", 130, &out, "static");
    assert!(s["error"].as_str().unwrap().contains("static solve"), "{s}");
    assert!(t0.elapsed().as_secs() < 30);
}

/// `ancf sweep` too: a sweep whose scene cannot be built (here a NaN density) fails with exit
/// code 1 and leaves a failed summary naming the field, and writes no work-precision table.
#[test]
fn failed_sweep_leaves_a_failed_summary() {
    let dir = tmp("sweep");
    let text = scene("pendulum_bricks_plain").replace("density = 1500.0", "density = nan");
    assert!(
        text.contains("density = nan"),
        "the scene has no density line to break"
    );
    let path = write(&dir, "scene.toml", &text);
    let out = dir.join("out");
    let o = sweep(
        &path,
        &["--dt", "4e-3", "--reference-dt", "2e-3", "--t-end", "0.01"],
        &out,
    );
    assert_eq!(o.status.code(), Some(1), "{o:?}");
    let s = summary(&out);
    assert_eq!(s["status"], "failed", "{s}");
    assert_eq!(s["scene"], path.display().to_string());
    let err = s["error"].as_str().unwrap();
    assert!(err.contains("material.density"), "{err}");
    assert!(!out.join("work_precision.csv").exists());
}
