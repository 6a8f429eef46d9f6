//! Non-finite numbers and bad sizes in a scene: each mutation of a valid scene (the soft
//! pendulum with a body, joints and probes) is rejected with an error that names the field, the
//! same way from the scene's own check, a TOML file (`nan`, `inf`) and a JSON text (what Python's
//! `json.dumps` writes: `NaN`, `Infinity`).

mod common;

use ancf_core::scene::{DriveSpec, Scene};
use common::{bin, scene, tmp, write};

fn pendulum() -> Scene {
    Scene::from_toml(&scene("pendulum_bricks_curvature")).unwrap()
}

/// A value no scene holds, written into the JSON text and then replaced by a non-finite token.
const MARK: f64 = 1.234_567_891_234_5e300;

type Mutation = (&'static str, fn(&mut Scene, f64));

/// The solid's parameters (the scene's material is an elastic solid).
fn elastic(s: &mut Scene) -> &mut ancf_core::material::ElasticParams {
    use ancf_core::material::MaterialSpec as M;
    match s.material.as_mut().unwrap() {
        M::SaintVenantKirchhoff(p) | M::NeoHookean(p) => p,
        other => panic!("not an elastic solid: {other:?}"),
    }
}

fn mutations() -> Vec<Mutation> {
    vec![
        ("material.density", |s, x| elastic(s).density = x),
        ("material.young_modulus", |s, x| {
            elastic(s).young_modulus = x
        }),
        ("material.poisson_ratio", |s, x| {
            elastic(s).poisson_ratio = x
        }),
        ("material.damping", |s, x| elastic(s).damping = x),
        ("mesh.origin[1]", |s, x| {
            s.mesh.as_mut().unwrap().origin[1] = x
        }),
        ("mesh.size[0]", |s, x| s.mesh.as_mut().unwrap().size[0] = x),
        ("loads.gravity[2]", |s, x| {
            s.loads.gravity = Some([0.0, 0.0, x])
        }),
        ("dynamics.dt", |s, x| s.dynamics.as_mut().unwrap().dt = x),
        ("dynamics.t_end", |s, x| {
            s.dynamics.as_mut().unwrap().t_end = x
        }),
        ("dynamics.rho_inf", |s, x| {
            s.dynamics.as_mut().unwrap().rho_inf = x
        }),
        ("dynamics.tolerance", |s, x| {
            s.dynamics.as_mut().unwrap().tolerance = x
        }),
        ("body[0] (holder).mass", |s, x| s.body[0].mass = x),
        ("body[0] (holder).size[2]", |s, x| {
            s.body[0].size = Some([0.05, 0.2, x])
        }),
        ("body[0] (holder).position[0]", |s, x| {
            s.body[0].position[0] = x
        }),
        ("body[0] (holder).velocity[1]", |s, x| {
            s.body[0].velocity = Some([0.0, x, 0.0])
        }),
        ("body[0] (holder).angular_velocity[0]", |s, x| {
            s.body[0].angular_velocity = Some([x, 0.0, 0.0])
        }),
        ("body[0] (holder).inertia[1]", |s, x| {
            s.body[0].inertia = Some(ancf_core::scene::InertiaSpec::Principal([1.0, x, 1.0]))
        }),
        ("body[0] (holder).orientation[2][2]", |s, x| {
            s.body[0].orientation = Some([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, x]])
        }),
        ("joint[0] (revolute holder).axis[1]", |s, x| {
            s.joint[0].axis = Some([0.0, x, 0.0])
        }),
        ("joint[0] (revolute holder).drive.rate", |s, x| {
            s.joint[0].drive = Some(DriveSpec::Rate(x))
        }),
        ("joint[1] (spherical holder).point[2]", |s, x| {
            s.joint[1].point = Some([0.0, 0.0, x])
        }),
        ("probe[1] (A).point[0]", |s, x| {
            s.probe[1].point = Some([x, 0.1, 0.1])
        }),
    ]
}

fn expect_named(err: Result<Scene, ancf_core::AncfError>, field: &str, how: &str) -> String {
    let msg = match err {
        Ok(_) => panic!("{how}: {field} accepted"),
        Err(e) => e.to_string(),
    };
    assert!(msg.contains(field), "{how}: {msg:?} does not name {field}");
    msg
}

#[test]
fn non_finite_numbers_are_rejected_naming_the_field() {
    for (field, mutate) in mutations() {
        for (bad, toml_tok, json_tok) in [
            (f64::NAN, "nan", "NaN"),
            (f64::INFINITY, "inf", "Infinity"),
            (f64::NEG_INFINITY, "-inf", "-Infinity"),
        ] {
            let mut s = pendulum();
            mutate(&mut s, bad);
            let msg = expect_named(s.validate().map(|_| s.clone()), field, "validate");
            // the rule broken ("finite", or the field's own range) and the value given
            assert!(
                msg.contains("finite") || msg.contains(&format!("got {bad}")),
                "{msg}"
            );
            // the same scene through a TOML file and a JSON text
            let mut m = pendulum();
            mutate(&mut m, MARK);
            let toml_text = toml::to_string(&m).unwrap();
            let mark = format!("{MARK:e}");
            let plain = format!("{MARK}");
            assert!(
                toml_text.contains(&mark) || toml_text.contains(&plain),
                "{field}: mark not in {toml_text}"
            );
            let toml_text = toml_text
                .replace(&format!("{plain}.0"), toml_tok)
                .replace(&mark, toml_tok)
                .replace(&plain, toml_tok);
            expect_named(Scene::from_toml(&toml_text), field, "toml");
            let json = m.to_json().unwrap();
            let json_mark = serde_json::to_string(&MARK).unwrap();
            assert!(json.contains(&json_mark), "{field}: mark not in {json}");
            let json = json.replace(&json_mark, json_tok);
            let msg = expect_named(Scene::from_json(&json), field_path(field), "json");
            assert!(
                msg.contains("finite") || msg.contains(&format!("got {bad}")),
                "{msg}"
            );
            assert!(!msg.contains("line 1 column"), "{msg}");
            // and a scene changed after parsing is checked when it is built
            let mut s = pendulum();
            mutate(&mut s, bad);
            let err = s.run_dynamic(&mut |_, _, _, _| Ok(())).unwrap_err();
            assert!(err.to_string().contains(field), "run: {err}");
        }
    }
}

/// The JSON path of a field named as the build names it (`body[0] (holder).mass` ->
/// `body[0].mass`; serde's path knows no names).
fn field_path(field: &str) -> &'static str {
    let mut out = String::new();
    let mut skip = false;
    for c in field.chars() {
        match c {
            ' ' if !skip => skip = true,
            ')' if skip => skip = false,
            _ if skip => {}
            _ => out.push(c),
        }
    }
    // the JSON path stops at the array (the component is not a struct field)
    let out = match out.rfind('[') {
        Some(i) if out.ends_with(']') && !out[..i].ends_with(']') => out[..i].to_string(),
        _ => out,
    };
    Box::leak(out.into_boxed_str())
}

#[test]
fn bad_sizes_and_cells_name_the_field() {
    type Case = (&'static str, fn(&mut Scene));
    let cases: [Case; 5] = [
        ("mesh.size[1]", |s| s.mesh.as_mut().unwrap().size[1] = -0.2),
        ("mesh.size[0]", |s| s.mesh.as_mut().unwrap().size[0] = 0.0),
        ("mesh.cells[2]", |s| s.mesh.as_mut().unwrap().cells[2] = 0),
        ("mesh.cells[0]", |s| s.mesh.as_mut().unwrap().cells[0] = 0),
        ("body[0] (holder).size", |s| {
            s.body[0].size = Some([0.05, -0.2, 0.2])
        }),
    ];
    for (field, mutate) in cases {
        let mut s = pendulum();
        mutate(&mut s);
        let json = s.to_json().unwrap();
        let err = s
            .run_dynamic(&mut |_, _, _, _| Ok(()))
            .unwrap_err()
            .to_string();
        assert!(err.contains(field), "run: {err:?} does not name {field}");
        if field.starts_with("mesh") {
            expect_named(Scene::from_json(&json), field, "json");
        }
    }
}

/// JSON errors name the path, not a column of a text the user never wrote, nor internal types.
#[test]
fn json_errors_name_the_path() {
    let base = pendulum().to_json().unwrap();
    let v: serde_json::Value = serde_json::from_str(&base).unwrap();
    let case = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut w = v.clone();
        f(&mut w);
        Scene::from_json(&w.to_string()).unwrap_err().to_string()
    };
    let e = case(&|w| w["mesh"]["cells"] = serde_json::json!([-1, 1, 1]));
    assert!(e.contains("mesh.cells[0]") && !e.contains("line 1"), "{e}");
    let e = case(&|w| w["mesh"] = serde_json::json!(3));
    assert!(e.contains("mesh") && !e.contains("MeshSpec"), "{e}");
    let e = case(&|w| w["body"][0]["mass"] = serde_json::json!("heavy"));
    assert!(
        e.contains("body[0].mass must be a number, got \"heavy\""),
        "{e}"
    );
    let e = case(&|w| w["material"]["densty"] = serde_json::json!(1.0));
    assert!(e.contains("material") && e.contains("densty"), "{e}");
    let e = case(&|w| w["body"][0]["inertia"] = serde_json::json!([1.0, 2.0]));
    assert!(
        e.contains("body[0].inertia") && !e.contains("InertiaSpec"),
        "{e}"
    );
}

/// `ancf check FILE` on `text`: (exit code, stderr).
fn check_file(name: &str, text: &str) -> (i32, String, String) {
    let dir = tmp(name);
    let path = write(&dir, "scene.toml", text);
    let out = bin().args(["check"]).arg(&path).output().unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        path.display().to_string(),
    )
}

/// The cantilever with `[dynamics]`, then `replace` applied once; the line of `needle` in it.
fn bad_scene(from: &str, to: &str) -> (String, usize) {
    let base = scene("cantilever")
        .replace("[static]\nload_steps = 4\n", "")
    .replace("[output]\nprobes = [[0.5, 0.05, 0.05], [1.0, 0.05, 0.05]]\n", "")
        + "\n[dynamics]\nt_end = 0.01\ndt = 1e-3\n\n[[probe]]\nname = \"A\"\nkind = \"position\"\npoint = [1.0, 0.05, 0.05]\n";
    assert!(base.contains(from), "{from:?} not in the scene");
    let text = base.replacen(from, to, 1);
    let line = text[..text.find(to).unwrap()].matches('\n').count() + 1;
    (text, line)
}

/// One error style (issue 24 point 7, issue 23 point 5): `<field> must be <rule>, got <value>
/// (<file>:<line>)`, then the line and a caret under the value, for range errors found when the
/// scene is parsed, for serde's type errors (in words, no `usize` / `f64`), for unknown fields
/// (with the closest known one) and for errors only the build finds (a probe outside the mesh).
#[test]
fn scene_errors_name_the_field_the_value_and_the_line() {
    let cases: [(&str, &str, &str, &str); 7] = [
        (
            "dt = 1e-3",
            "dt = 0",
            "dynamics.dt must be positive and finite, got 0",
            "dt = 0",
        ),
        (
            "t_end = 0.01",
            "t_end = -1.0",
            "dynamics.t_end must be positive and finite, got -1",
            "t_end = -1.0",
        ),
        (
            "cells = [16, 1, 1]",
            "cells = [-1, 1, 1]",
            "mesh.cells[0] must be a positive integer, got -1",
            "cells = [-1, 1, 1]",
        ),
        (
            "density = 1000.0",
            "density = \"a\"",
            "material.density must be a number, got \"a\"",
            "density = \"a\"",
        ),
        (
            "density = 1000.0",
            "density = -5.0",
            "material.density must be positive and finite, got -5",
            "density = -5.0",
        ),
        (
            "dt = 1e-3",
            "dtt = 1e-3",
            "dynamics.dtt is not a field of [dynamics] (did you mean `dt`?)",
            "dtt = 1e-3",
        ),
        (
            "point = [1.0, 0.05, 0.05]",
            "point = [3.0, 0.05, 0.05]",
            "probe[0] (A)",
            "point = [3.0, 0.05, 0.05]",
        ),
    ];
    for (i, (from, to, want, line_text)) in cases.iter().enumerate() {
        let (text, line) = bad_scene(from, to);
        let (code, err, path) = check_file(&format!("case{i}"), &text);
        assert_eq!(code, 1, "{to}: {err}");
        assert!(err.contains(want), "{to}: {err:?} does not say {want:?}");
        let cite = format!("({path}:{line})");
        assert!(err.contains(&cite), "{to}: {err:?} does not cite {cite}");
        let src = format!("{line} | {line_text}");
        assert!(err.contains(&src), "{to}: {err:?} does not show {src:?}");
        assert!(err.contains('^'), "{to}: no caret in {err:?}");
        for serde_word in ["usize", "f64", "invalid type", "invalid value", "expected"] {
            assert!(
                !err.contains(serde_word),
                "{to}: {err:?} says {serde_word:?}"
            );
        }
    }
}
