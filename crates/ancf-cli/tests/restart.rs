//! Restart of `ancf run` (issue 21 point 2): a run stopped twice (`--stop-after-steps`) and
//! resumed (`--resume DIR`) gives probes.csv byte for byte, the summary's counters and energies,
//! the frames and the final state (the last checkpoint's q, q', q'', a, lambda, the wall
//! history) bitwise equal to the uninterrupted run's, for a solid, a fluid in a moving tank
//! with walls, and bodies with joints; a run killed by SIGKILL resumes from its last checkpoint
//! to the same result; damaged checkpoints and changed scenes are refused with errors naming
//! the file or the field.

mod common;

use ancf_core::checkpoint::{Checkpoint, Scheme};
use common::{bin, scene, summary, tmp, write};
use std::path::Path;
use std::process::Output;

/// A damped cantilever (4 SVK bricks) falling under gravity: Kelvin-Voigt damping makes the
/// tangent rate dependent and the dissipated-energy integral non-zero.
const SOLID: &str = include_str!("../../../tests/data/restart_solid.toml");

/// A 2^3-brick fluid cube in a tank shaken along x (walls: forces and wall work).
const FLUID: &str = include_str!("../../../tests/data/restart_fluid.toml");

/// The summary's counters and energies a resumed run must reproduce, one a line (shared with
/// tests/test_restart.py).
const COUNTERS: &str = include_str!("../../../tests/data/resume_counters.txt");

/// The paper's soft pendulum, shortened: a driven revolute joint, a body, four spherical joints.
fn bodies() -> String {
    scene("pendulum_bricks_curvature")
        .replace("t_end = 2.0", "t_end = 0.06")
        .replace("vtu_every = 50", "vtu_every = 10\ncheckpoint_every = 5")
        .replace("output_every = 5", "output_every = 4")
}

fn ancf(args: &[&str]) -> Output {
    bin().args(args).arg("--quiet").output().unwrap()
}

fn ok(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(0), "{err}");
    err
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `ancf run SCENE --out OUT --stop-after-steps K`, which must succeed; its standard error.
fn stop_after(scene: &Path, out: &Path, k: usize) -> String {
    ok(&ancf(&[
        "run",
        s(scene),
        "--out",
        s(out),
        "--stop-after-steps",
        &k.to_string(),
    ]))
}

/// The uninterrupted run and the split one agree: probes.csv byte for byte, the frames, the
/// summary's counters and energies, the final checkpoint's state bitwise.
fn assert_same_run(a: &Path, b: &Path) {
    let (pa, pb) = (
        std::fs::read(a.join("probes.csv")).unwrap(),
        std::fs::read(b.join("probes.csv")).unwrap(),
    );
    assert!(
        pa == pb,
        "probes.csv differ:\n{}\n---\n{}",
        String::from_utf8_lossy(&pa),
        String::from_utf8_lossy(&pb)
    );
    for f in ["series.pvd", "bodies.pvd"] {
        assert_eq!(
            std::fs::read(a.join(f)).ok(),
            std::fs::read(b.join(f)).ok(),
            "{f}"
        );
    }
    let (sa, sb) = (summary(a), summary(b));
    assert_eq!(sa["status"], "finished");
    assert_eq!(sb["status"], "finished");
    for k in COUNTERS.lines().chain(["probe_rows"]) {
        assert_eq!(sa[k], sb[k], "summary.{k}");
    }
    // the last checkpoint is the final state in both (checkpoint_every divides the steps)
    let ca = Checkpoint::read(&a.join("checkpoint.bin")).unwrap();
    let cb = Checkpoint::read(&b.join("checkpoint.bin")).unwrap();
    assert_eq!(
        ca.state.counters.steps,
        sa["steps"].as_u64().unwrap() as usize
    );
    assert!(ca.state == cb.state, "the final states differ");
    assert!(ca.observer == cb.observer, "the observers' states differ");
    assert_eq!(ca.output, cb.output);
}

/// Run `scene` uninterrupted in `a`; in `b` stopped after `k1` steps, resumed and stopped
/// after `k2` more, resumed to the end.
fn split_run(name: &str, scene: &str, k1: usize, k2: usize) {
    let d = tmp(name);
    let f = write(&d, "scene.toml", scene);
    let (a, b) = (d.join("a"), d.join("b"));
    ok(&ancf(&["run", s(&f), "--out", s(&a)]));
    let err = stop_after(&f, &b, k1);
    assert!(err.contains("--resume"), "{err}");
    let sb = summary(&b);
    assert_eq!(sb["status"], "stopped", "{sb}");
    assert_eq!(sb["steps"], k1);
    ok(&ancf(&[
        "run",
        "--resume",
        s(&b),
        "--stop-after-steps",
        &k2.to_string(),
    ]));
    assert_eq!(summary(&b)["steps"], k1 + k2);
    // the second resume names the scene file: the same scene, accepted
    ok(&ancf(&["run", s(&f), "--resume", s(&b)]));
    assert_same_run(&a, &b);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_solid_stopped_twice_resumes_bitwise() {
    // stops at steps 7 and 7 + 11 = 18: neither an output step (4) nor a checkpoint step (5)
    split_run("solid", SOLID, 7, 11);
}

#[test]
fn a_fluid_with_walls_stopped_twice_resumes_bitwise() {
    split_run("fluid", FLUID, 6, 13);
}

#[test]
fn bodies_and_joints_stopped_twice_resume_bitwise() {
    split_run("bodies", &bodies(), 9, 10);
}

#[test]
fn an_explicit_run_stopped_twice_resumes_bitwise() {
    let scene = SOLID
        .replace("rho_inf = 0.8", "integrator = \"central_difference\"")
        .replace("dt = 2e-3", "dt = 2e-5")
        .replace("t_end = 0.06", "t_end = 6e-4")
        .replace("damping = 0.002", "");
    split_run("explicit", &scene, 7, 11);
}

#[test]
fn a_killed_run_resumes_from_its_last_checkpoint() {
    let d = tmp("kill");
    let text = SOLID.replace("checkpoint_every = 5", "checkpoint_every = 2");
    let f = write(&d, "scene.toml", &text);
    let (a, b) = (d.join("a"), d.join("b"));
    ok(&ancf(&["run", s(&f), "--out", s(&a)]));
    let mut child = bin()
        .args(["run", s(&f), "--out", s(&b), "--quiet"])
        .env("ANCF_TEST_STEP_DELAY_MS", "40")
        .spawn()
        .unwrap();
    let ck = b.join("checkpoint.bin");
    let t0 = std::time::Instant::now();
    // wait for a checkpoint past a few steps (it is renamed into place whole)
    loop {
        if let Ok(c) = Checkpoint::read(&ck) {
            if c.state.counters.steps >= 6 {
                break;
            }
        }
        assert!(t0.elapsed().as_secs() < 60, "no checkpoint appeared");
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    child.kill().unwrap(); // SIGKILL
    let status = child.wait().unwrap();
    assert!(!status.success());
    assert!(!b.join("summary.json").exists(), "killed before its end");
    let c = Checkpoint::read(&ck).unwrap();
    assert!(
        c.state.counters.steps < 30,
        "it ran to the end before the kill"
    );
    ok(&ancf(&["run", "--resume", s(&b)]));
    assert_same_run(&a, &b);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn damaged_checkpoints_and_changed_scenes_are_refused() {
    let d = tmp("errors");
    let f = write(&d, "scene.toml", SOLID);
    let b = d.join("b");
    stop_after(&f, &b, 3);
    let ck = b.join("checkpoint.bin");
    let good = std::fs::read(&ck).unwrap();
    let fails = |needle: &[&str]| {
        let o = ancf(&["run", "--resume", s(&b)]);
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(1), "{err}");
        for n in needle {
            assert!(err.contains(n), "{n:?} not in {err}");
        }
    };
    std::fs::write(&ck, &good[..good.len() / 2]).unwrap();
    fails(&["checkpoint.bin", "truncated"]);
    let mut m = good.clone();
    m[..8].copy_from_slice(b"NOTANCF!");
    std::fs::write(&ck, &m).unwrap();
    fails(&["checkpoint.bin", "magic"]);
    let mut c = good.clone();
    let i = c.len() / 2;
    c[i] ^= 0x40;
    std::fs::write(&ck, &c).unwrap();
    fails(&["checkpoint.bin", "checksum"]);
    std::fs::write(&ck, &good).unwrap();
    // a changed scene: the field and both values named
    let changed = write(&d, "changed.toml", &SOLID.replace("dt = 2e-3", "dt = 1e-3"));
    let o = ancf(&["run", s(&changed), "--resume", s(&b)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot resume: the scene changed (dynamics.dt: 0.002 -> 0.001)"),
        "{err}"
    );
    let o = ancf(&[
        "run",
        s(&f),
        "--resume",
        s(&b),
        "--set",
        "material.density=900",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("material.density: 1000.0 -> 900.0"), "{err}");
    // the folder is untouched by the refusals: the resume still goes through to the end
    ok(&ancf(&["run", "--resume", s(&b)]));
    assert_eq!(summary(&b)["status"], "finished");
    // a finished run has nothing to resume
    let o = ancf(&["run", "--resume", s(&b)]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("finished"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_failed_explicit_run_keeps_its_last_good_state() {
    // a bar pulled hard at its free end stiffens (SVK in tension): a step just below the
    // critical step estimated at the start becomes unstable as it stretches
    let d = tmp("explicit-failure");
    let f = d.join("scene.toml");
    let scene = |dt: &str| {
        SOLID
            .replace("rho_inf = 0.8", "integrator = \"central_difference\"")
            .replace("dt = 2e-3", &format!("dt = {dt}"))
            .replace("t_end = 0.06", "t_end = 0.2")
            .replace("damping = 0.002", "")
            .replace("output_every = 4", "output_every = 20")
            .replace("vtu_every = 10", "vtu_every = 0")
            // no checkpoint but at stops: the one found below is the failure's
            .replace("checkpoint_every = 5", "checkpoint_every = 0")
            .replace(
                "[dynamics]",
                "[[loads.traction]]\naxis = 0\nvalue = 1.0\ntraction = [4.0e5, 0.0, 0.0]\n\n[dynamics]",
            )
    };
    // the critical step as the run estimates it (named in the refusal of a too large step)
    std::fs::write(&f, scene("1e-2")).unwrap();
    let o = ancf(&["run", s(&f), "--out", s(&d.join("probe"))]);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    let h_crit: f64 = err
        .split("exceeds the critical step ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no critical step in {err}"));
    std::fs::write(&f, scene(&format!("{:e}", 0.9 * h_crit))).unwrap();
    let (a, b) = (d.join("a"), d.join("b"));
    let failed = |dir: &Path, args: &[&str]| {
        let o = ancf(args);
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(1), "{err}");
        let sm = summary(dir);
        assert_eq!(sm["status"], "failed", "{sm}");
        assert!(
            sm["error"].as_str().is_some_and(|e| e.contains("unstable")),
            "{sm}"
        );
        sm
    };
    let sa = failed(&a, &["run", s(&f), "--out", s(&a)]);
    let ck = Checkpoint::read(&a.join("checkpoint.bin")).expect("the failure's checkpoint");
    // the last good state: the step before the unstable one, with the rows written up to it
    let steps = sa["steps"].as_u64().unwrap() as usize;
    assert!(
        steps > 20,
        "unstable at once ({steps} steps): not a late failure"
    );
    assert_eq!(ck.state.counters.steps, steps - 1);
    assert_eq!(ck.observer.step, steps);
    let Scheme::CentralDifference(x) = &ck.state.scheme else {
        panic!("not a central-difference state");
    };
    assert!(x.t < sa["t_final"].as_f64().unwrap());
    assert!(x.q.iter().chain(&x.v).chain(&x.a).all(|v| v.is_finite()));
    let csv = std::fs::read_to_string(a.join("probes.csv")).unwrap();
    assert_eq!(ck.output.as_ref().unwrap().rows, csv.lines().count() - 1);
    // resumed, it fails at the same step, to the same files: the split run is the whole one
    std::fs::create_dir_all(&b).unwrap();
    stop_after(&f, &b, steps / 2);
    let sb = failed(&b, &["run", "--resume", s(&b)]);
    for k in [
        "steps",
        "t_final",
        "error",
        "final_kinetic",
        "max_constraint_violation",
    ] {
        assert_eq!(sa[k], sb[k], "summary.{k}");
    }
    assert!(
        std::fs::read(a.join("probes.csv")).unwrap()
            == std::fs::read(b.join("probes.csv")).unwrap()
    );
    let cb = Checkpoint::read(&b.join("checkpoint.bin")).unwrap();
    assert!(ck.state == cb.state && ck.observer == cb.observer);
    // and the failure's checkpoint resumes to the same failure
    failed(&a, &["run", "--resume", s(&a)]);
    assert_eq!(summary(&a)["steps"], sa["steps"]);
    let _ = std::fs::remove_dir_all(&d);
}
