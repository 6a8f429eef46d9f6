//! `ancf check` builds what `run` builds (probes, bodies, joints, constraints, reduction) without
//! integrating: it reports the sizes, and rejects at once the scenes `run` would reject before
//! its first step.

mod common;

use common::{bin, scene, tmp, write};

/// `ancf check` of the scene text: (success, stdout, stderr).
fn check(tag: &str, text: &str) -> (bool, String, String) {
    let dir = tmp(tag);
    let path = write(&dir, "scene.toml", text);
    let o = bin().arg("check").arg(&path).output().unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The soft pendulum: 144 bar coordinates + 12 of the holder; the reduced DOF are those the run
/// reports in summary.json (108 + 7, see cli.rs), one body, five joints, four probes with the
/// gradient jump between elements 0 and 1.
#[test]
fn check_reports_what_the_run_builds() {
    let (ok, out, err) = check("pendulum", &scene("pendulum_bricks_curvature"));
    assert!(ok, "{err}");
    for want in [
        "dynamic scene, 2 brick elements, 12 nodes, 144 DOF",
        "156 coordinates",
        "reduced DOF 115",
        "rank 41 (0 redundant)",
        "bodies (1): holder (15.6 kg)",
        "joints (5): revolute holder - ground, driven; spherical holder - mesh",
        "probes (4): B gradient_jump between elements 0 and 1; A position in element 1",
    ] {
        assert!(out.contains(want), "{want:?} not in {out}");
    }
    // the static cantilever: 4 clamped nodes x 12 coordinates eliminated
    let (ok, out, err) = check("cantilever", &scene("cantilever"));
    assert!(ok, "{err}");
    assert!(
        out.contains("816 DOF, 4 clamped nodes") && out.contains("reduced DOF 768"),
        "{out}"
    );
    assert!(out.contains("bodies (0): none"), "{out}");
}

/// Scenes `run` rejects before its first step: `check` rejects them too, naming the field.
#[test]
fn check_rejects_what_run_rejects() {
    let p = scene("pendulum_bricks_curvature");
    let cases = [
        (
            "probe_outside",
            p.replace("point = [2.0, 0.1, 0.1]", "point = [3.0, 0.1, 0.1]"),
            "probe[1] (A)",
        ),
        (
            "missing_body",
            p.replacen(
                "body = \"holder\"\npoint = [0.0, 0.0, 0.0]",
                "body = \"holdr\"\npoint = [0.0, 0.0, 0.0]",
                1,
            ),
            "joint[1] (spherical holdr).body: no body called \"holdr\"",
        ),
        (
            "jump_inside",
            p.replace(
                "point = [1.0, 0.1, 0.1]\nelements = [0, 1]",
                "point = [0.5, 0.1, 0.1]",
            ),
            "probe[0] (B): point: [0.5, 0.1, 0.1] is inside element 0",
        ),
        (
            "joint_off_mesh",
            p.replace("point = [0.0, 0.2, 0.2]", "point = [0.0, 0.2, 5.0]"),
            "joint[4]",
        ),
        (
            "bad_dt",
            p.replace("dt = 2e-3", "dt = -2e-3"),
            "dynamics.dt",
        ),
    ];
    for (tag, text, want) in cases {
        assert_ne!(text, p, "{tag}: the mutation did not apply");
        let (ok, _, err) = check(tag, &text);
        assert!(!ok, "{tag}: accepted");
        assert!(err.contains(want), "{tag}: {want:?} not in {err}");
    }
}
