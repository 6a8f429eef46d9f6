//! `ancf schema` prints the scene format's JSON Schema, byte for byte the shipped
//! `python/ancf/scenes/scene.schema.json`; `ancf report` (a command of the Python package) says
//! where it lives and exits with 2.

mod common;

use common::bin;

fn ancf(args: &[&str]) -> std::process::Output {
    bin().args(args).output().unwrap()
}

#[test]
fn schema_prints_the_shipped_schema() {
    let o = ancf(&["schema"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let shipped = std::fs::read_to_string(format!(
        "{}/../../python/ancf/scenes/scene.schema.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let printed = String::from_utf8(o.stdout).unwrap();
    assert!(
        printed == shipped,
        "python/ancf/scenes/scene.schema.json is stale: run `cargo run --release -p ancf-cli -- \
         schema > python/ancf/scenes/scene.schema.json`"
    );
    let v: serde_json::Value = serde_json::from_str(&printed).unwrap();
    assert_eq!(v["$schema"], "http://json-schema.org/draft-07/schema#");
    // one [mesh] and [material], or [[part]] entries
    assert_eq!(
        v["oneOf"][0]["required"],
        serde_json::json!(["mesh", "material"])
    );
    assert_eq!(v["oneOf"][1]["required"], serde_json::json!(["part"]));
}

#[test]
fn every_shipped_scene_starts_with_the_schema_directive() {
    let dir = format!("{}/../../python/ancf/scenes", env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let text = std::fs::read_to_string(&p).unwrap();
            assert_eq!(
                text.lines().next(),
                Some("#:schema ./scene.schema.json"),
                "{}",
                p.display()
            );
            n += 1;
        }
    }
    assert!(n >= 10, "{n} scenes");
}

#[test]
fn report_says_it_is_the_python_packages_and_exits_2() {
    for args in [&["report"][..], &["report", "--fast", "--out", "r"][..]] {
        let o = ancf(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(
                "ancf report is a command of the Python package: pip install . then ancf report"
            ),
            "{err}"
        );
        assert!(o.stdout.is_empty());
    }
    // the help lists both commands
    let help = String::from_utf8_lossy(&ancf(&["--help"]).stdout).into_owned();
    assert!(help.contains("schema") && help.contains("report"), "{help}");
}
