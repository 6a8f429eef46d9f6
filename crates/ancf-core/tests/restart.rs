//! The front ends' one run path, [`Scene::run_dynamic_files`], stopped by its **observer**
//! (an [`AncfError::Interrupted`] from the row observer: how the Python `Scene.run` callback
//! stops a run, at an output row) twice and resumed twice: probes.csv byte for byte, the
//! report's counters and energies and the final checkpoint (scheme, observer and output
//! state) bitwise the uninterrupted run's, for a damped solid and for a fluid in a moving tank
//! with walls. The CLI's stop (`stop(step)`, `--stop-after-steps`) is tested in
//! crates/ancf-cli/tests/restart.rs.

use ancf_core::checkpoint::Checkpoint;
use ancf_core::output::run_files::{RunFiles, RunStatus};
use ancf_core::scene::{DynamicReport, Scene};
use ancf_core::AncfError;
use std::path::{Path, PathBuf};

/// A damped cantilever (4 SVK bricks) falling under gravity, 30 steps (VTU frames every 10).
const SOLID: &str = include_str!("../../../tests/data/restart_solid.toml");

/// A 2^3-brick fluid cube in a tank shaken along x (wall forces and wall work), 30 steps.
const FLUID: &str = include_str!("../../../tests/data/restart_fluid.toml");

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ancf-core-restart-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// One invocation in `dir` (fresh, or resumed from its checkpoint) whose observer stops the
/// run at the first row at or after step `stop_at` (the Python callback's stop).
fn invocation(
    scene: &Scene,
    dir: &Path,
    resume: bool,
    stop_at: Option<usize>,
) -> Result<DynamicReport, AncfError> {
    let (mut files, ck) = if resume {
        let ck = RunFiles::read_checkpoint(dir)?;
        (RunFiles::resume_checkpoint(dir, scene, "s", &ck)?, Some(ck))
    } else {
        (RunFiles::create(dir, scene, "s")?, None)
    };
    let res = scene.run_dynamic_files(
        Some(&mut files),
        ck.as_ref(),
        &mut |row| match stop_at {
            Some(k) if row.step >= k => {
                Err(AncfError::Interrupted("stopped by the observer".into()))
            }
            _ => Ok(()),
        },
        &mut |_| false,
    );
    match res {
        Ok(rep) => {
            files.finish_dynamic(&rep)?;
            Ok(rep)
        }
        Err(f) => {
            files.finish_failed(RunStatus::Stopped, &f.error.to_string(), f.report.as_ref())?;
            Err(f.error)
        }
    }
}

/// The uninterrupted run in `a`; in `b` stopped by the observer at the rows of steps `k1` and
/// `k2` (output steps, not checkpoint steps), resumed twice to the end: the same run.
fn stopped_twice(name: &str, text: &str, k1: usize, k2: usize) {
    let scene = Scene::from_toml(text).unwrap();
    let d = temp(name);
    let (a, b) = (d.join("a"), d.join("b"));
    let whole = invocation(&scene, &a, false, None).unwrap();
    for (resume, k) in [(false, k1), (true, k2)] {
        match invocation(&scene, &b, resume, Some(k)) {
            Err(AncfError::Interrupted(_)) => {}
            other => panic!("the stop at step {k}: {other:?}"),
        }
        let ck = Checkpoint::read(&b.join("checkpoint.bin")).unwrap();
        // the checkpoint of the stop: after step k, counted by the observer too
        assert_eq!(ck.state.counters.steps, k);
        assert_eq!(ck.observer.step, k + 1, "the observer's next step");
    }
    let rest = invocation(&scene, &b, true, None).unwrap();
    let (pa, pb) = (
        std::fs::read_to_string(a.join("probes.csv")).unwrap(),
        std::fs::read_to_string(b.join("probes.csv")).unwrap(),
    );
    assert!(pa == pb, "probes.csv differ:\n{pa}\n---\n{pb}");
    let counters = |r: &DynamicReport| {
        (
            r.steps,
            r.rejected_steps,
            r.newton_iterations,
            r.factorizations,
            r.linear_iterations,
            r.t_final.to_bits(),
            r.smallest_step.to_bits(),
            r.max_constraint_violation.to_bits(),
            r.final_kinetic.to_bits(),
            r.final_strain.to_bits(),
        )
    };
    assert_eq!(counters(&whole), counters(&rest));
    // checkpoint_every divides the steps: the last checkpoint is the final state in both
    let ca = Checkpoint::read(&a.join("checkpoint.bin")).unwrap();
    let cb = Checkpoint::read(&b.join("checkpoint.bin")).unwrap();
    assert_eq!(ca.state.counters.steps, whole.steps);
    assert!(ca.state == cb.state, "the final states differ");
    assert!(ca.observer == cb.observer, "the observers' states differ");
    assert_eq!(ca.output, cb.output);
    // a finished run is not resumed
    let err = invocation(&scene, &b, true, None).unwrap_err().to_string();
    assert!(err.contains("finished (summary.json)"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_solid_stopped_twice_by_its_observer_resumes_bitwise() {
    stopped_twice("solid", SOLID, 8, 16);
}

#[test]
fn a_fluid_with_walls_stopped_twice_by_its_observer_resumes_bitwise() {
    stopped_twice("fluid", FLUID, 8, 16);
}
