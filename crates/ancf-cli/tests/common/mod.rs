//! What the CLI's test binaries share: the `ancf` binary, a fresh temporary folder, the shipped
//! scenes (their path and text) and a run's `summary.json`.
#![allow(dead_code)] // each test binary uses a part

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The path of the `ancf` binary under test.
pub const BIN: &str = env!("CARGO_BIN_EXE_ancf");

/// The `ancf` binary under test, as a command.
pub fn bin() -> Command {
    Command::new(BIN)
}

/// A fresh empty folder for the test `name`, unique to this test binary and process.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "ancf-{}-{}-{name}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The path of the shipped scene `scenes/NAME.toml`.
pub fn scene_path(name: &str) -> String {
    format!("{}/../../scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

/// The text of the shipped scene `scenes/NAME.toml`.
pub fn scene(name: &str) -> String {
    std::fs::read_to_string(scene_path(name)).unwrap()
}

/// The `summary.json` of the run whose output folder is `out`.
pub fn summary(out: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(out.join("summary.json"))
        .unwrap_or_else(|e| panic!("no summary.json in {}: {e}", out.display()));
    serde_json::from_str(&text).unwrap()
}

/// `ancf run SCENE --out OUT`, as a command to add arguments to.
pub fn run_cmd(scene: impl AsRef<OsStr>, out: impl AsRef<OsStr>) -> Command {
    let mut c = bin();
    c.arg("run").arg(scene).arg("--out").arg(out);
    c
}

/// `ancf run SCENE --out OUT`, run to its end.
pub fn run(scene: impl AsRef<OsStr>, out: impl AsRef<OsStr>) -> Output {
    run_cmd(scene, out).output().unwrap()
}

/// `text` written to `dir/name`; its path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The standard error of a command that must have failed (panics if it succeeded).
pub fn failure(o: &Output) -> String {
    assert!(!o.status.success(), "the command succeeded: {o:?}");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The error `ancf run` gives for the scene `text` (written to `bad.toml` in the fresh folder
/// `name`; panics if the run succeeded).
pub fn run_error(name: &str, text: &str) -> String {
    let dir = tmp(name);
    failure(&run(write(&dir, "bad.toml", text), dir.join("out")))
}
