//! Every shipped scene (`scenes/*.toml`) finishes as shipped, through `ancf run` as a new user
//! runs it: exit code 0, `summary.json` says finished, the run reached `t_end` in `t_end / dt`
//! steps or more (rejected steps halve the step), every VTU frame `series.pvd` lists exists and
//! holds the documented point fields (`velocity`; a fluid's `pressure`, `J`, `D`).
//!
//! The short scenes (each a few seconds on a loaded 2-core machine) are tests here; the long
//! ones (the soft pendulum with its holder body, 12-15 s; `sloshing_hex8`, 12^3 hex8 cells for
//! 5 s, minutes) are `#[ignore]`d: `cargo test --release -p ancf-cli --test shipped --
//! --ignored`, or `python scripts/run_shipped_scenes.py` for the table of all of them.

mod common;

use ancf_core::scene::Scene;
use common::{run, scene_path, summary, tmp};
use std::path::{Path, PathBuf};

/// `ancf run scenes/NAME.toml`: the summary, after checking the run and its files.
fn runs_to_its_end(name: &str) -> serde_json::Value {
    let path = PathBuf::from(scene_path(name));
    let scene = Scene::from_file(&path).unwrap();
    let out = tmp(name);
    let o = run(&path, &out);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{name}: {stderr}");
    let summary = summary(&out);
    // "ok" is the word summary.json wrote before "finished"
    let status = summary["status"].as_str().unwrap();
    assert!(
        ["finished", "ok"].contains(&status),
        "{name}: {status}: {summary}"
    );
    let Some(d) = &scene.dynamics else {
        // a model of several parts: the multiblock of its parts' files
        let vtm = out.join("deformed.vtm");
        assert!(out.join("deformed.vtu").exists() || vtm.exists(), "{name}");
        let _ = std::fs::remove_dir_all(&out);
        return summary;
    };
    let t_final = summary["t_final"].as_f64().unwrap();
    assert!(
        (t_final - d.t_end).abs() <= 1e-9 * d.t_end,
        "{name}: t_final {t_final} of {}",
        d.t_end
    );
    let steps = summary["steps"].as_u64().unwrap() as f64;
    assert!(steps >= (d.t_end / d.dt).round(), "{name}: {steps} steps");
    let pvd = std::fs::read_to_string(out.join("series.pvd")).unwrap();
    let frames: Vec<&str> = pvd
        .split("file=\"")
        .skip(1)
        .filter_map(|s| s.split('"').next())
        .collect();
    let every = scene.output.vtu_every;
    assert_eq!(
        frames.len(),
        d_frames(steps as usize, every),
        "{name}: {pvd}"
    );
    let fluid = scene
        .part_views()
        .unwrap()
        .iter()
        .any(|v| v.material.kind() == ancf_core::material::MaterialKind::NewtonianFluid);
    let head = |path: &Path| {
        let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        String::from_utf8_lossy(&bytes[..bytes.len().min(4000)]).into_owned()
    };
    for f in &frames {
        // a model of several parts writes a multiblock of one VTU file per part
        let path = out.join(f);
        let blocks: Vec<PathBuf> = if f.ends_with(".vtm") {
            let dir = path.parent().unwrap();
            head(&path)
                .split("file=\"")
                .skip(1)
                .filter_map(|s| s.split('"').next())
                .map(|b| dir.join(b))
                .collect()
        } else {
            vec![path]
        };
        assert!(!blocks.is_empty(), "{name}: {f} lists no block");
        let heads: Vec<String> = blocks.iter().map(|b| head(b)).collect();
        for field in ["displacement", "velocity", "green_lagrange_strain"] {
            for (b, h) in blocks.iter().zip(&heads) {
                let tag = format!("Name=\"{field}\"");
                assert!(h.contains(&tag), "{name}: {} has no {field}", b.display());
            }
        }
        if fluid {
            // the fluid's fields, in the fluid part's block
            for field in ["pressure", "J", "D"] {
                let tag = format!("Name=\"{field}\"");
                assert!(
                    heads.iter().any(|h| h.contains(&tag)),
                    "{name}: {f} has no {field}"
                );
            }
        }
    }
    let _ = std::fs::remove_dir_all(&out);
    summary
}

/// Frames at steps 0, every, 2 every, ... up to `steps`.
fn d_frames(steps: usize, every: usize) -> usize {
    steps.checked_div(every).map_or(0, |n| n + 1)
}

/// The bimaterial bar (two parts tied by the interface tie): the tip moves by the series
/// elongation `F L1 / (E1 A) + F L2 / (E2 A)` = 6.25e-6 m, less the SVK bar's own geometric
/// stiffening at strain 1e-5 (`eps (1 - 1.5 eps)`: 1.3e-5 relative measured); the output is one
/// VTU file per part under `deformed.vtm`.
#[test]
fn bimaterial_bar() {
    let name = "bimaterial_bar";
    let out = tmp(name);
    let o = run(Path::new(&scene_path(name)), &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = summary(&out);
    let tip = summary["tip_displacement"][0].as_f64().unwrap();
    let exact = 1.0 * 0.5 / (1e7 * 0.01) + 1.0 * 0.5 / (4e7 * 0.01);
    let rel = tip / exact - 1.0;
    assert!(
        (-2e-5..-0.5e-5).contains(&rel),
        "tip {tip:e} vs {exact:e}: {rel:e}"
    );
    let vtm = std::fs::read_to_string(out.join("deformed.vtm")).unwrap();
    for part in ["soft", "stiff"] {
        assert!(
            vtm.contains(&format!("file=\"deformed_{part}.vtu\"")),
            "{vtm}"
        );
        assert!(out.join(format!("deformed_{part}.vtu")).exists());
    }
    let _ = std::fs::remove_dir_all(&out);
    runs_to_its_end(name);
}

/// Water in a soft-walled tank shaken at its base (two parts, a slip tie, a moving clamp): runs
/// to its end with one multiblock frame per output; the summary counts both parts' coordinates
/// (2 + 22 bricks, 72 nodes of 12).
#[test]
fn soft_tank() {
    let s = runs_to_its_end("soft_tank");
    assert_eq!(s["n_dofs"].as_u64(), Some(864), "{s}");
}

/// The tuned liquid damper (a brick tower clamped at its base, a tank body welded to its top
/// carrying water in its container, a traction pulse): 15 s at dt 0.02, 25-50 s; the summary
/// counts both parts' coordinates (6 + 8 bricks, 58 nodes of 12).
#[test]
fn tuned_liquid_damper() {
    let s = runs_to_its_end("tuned_liquid_damper");
    assert_eq!(s["n_dofs"].as_u64(), Some(696), "{s}");
}

/// The soft pendulum whose link is a water-filled sleeve (two parts tied, a body, five
/// joints): 2 s at dt 2e-3, about 2 minutes.
#[test]
#[ignore = "long: about 2 minutes (cargo test -- --ignored)"]
fn pendulum_water_link() {
    let s = runs_to_its_end("pendulum_water_link");
    assert_eq!(s["n_dofs"].as_u64(), Some(1812), "{s}");
    assert_eq!(s["element"].as_str(), Some("brick"), "{s}");
}

#[test]
fn cantilever() {
    let s = runs_to_its_end("cantilever");
    assert!(s["tip_displacement"][2].as_f64().unwrap() < 0.0, "{s}");
}

#[test]
fn pendulum_bricks_prescribed() {
    runs_to_its_end("pendulum_bricks_prescribed");
}

#[test]
fn pendulum_tets_plain() {
    runs_to_its_end("pendulum_tets_plain");
}

#[test]
fn pendulum_tets_curvature() {
    runs_to_its_end("pendulum_tets_curvature");
}

#[test]
fn sloshing_bricks_plain() {
    runs_to_its_end("sloshing_bricks_plain");
}

#[test]
fn sloshing_bricks_curvature() {
    runs_to_its_end("sloshing_bricks_curvature");
}

#[test]
fn sloshing_tets_plain() {
    runs_to_its_end("sloshing_tets_plain");
}

#[test]
fn sloshing_tets_curvature() {
    runs_to_its_end("sloshing_tets_curvature");
}

#[test]
#[ignore = "long: 12-15 s on a loaded machine (cargo test -- --ignored)"]
fn pendulum_bricks_plain() {
    runs_to_its_end("pendulum_bricks_plain");
}

#[test]
#[ignore = "long: 12-15 s on a loaded machine (cargo test -- --ignored)"]
fn pendulum_bricks_curvature() {
    runs_to_its_end("pendulum_bricks_curvature");
}

#[test]
#[ignore = "long: 12^3 hex8 cells for 5 s, minutes (cargo test -- --ignored)"]
fn sloshing_hex8() {
    runs_to_its_end("sloshing_hex8");
}

/// The list above is every shipped scene: a new scene needs a test here.
#[test]
fn every_shipped_scene_is_listed() {
    let this = std::fs::read_to_string(file!()).unwrap_or_else(|_| {
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/shipped.rs"))
            .unwrap()
    });
    let dir = PathBuf::from(scene_path("x"))
        .parent()
        .unwrap()
        .to_path_buf();
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
            assert!(
                this.contains(&format!("fn {stem}()")),
                "scenes/{stem}.toml has no test in tests/shipped.rs"
            );
        }
    }
}
