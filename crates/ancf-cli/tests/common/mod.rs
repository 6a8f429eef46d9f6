//! What the CLI's test binaries share: the `ancf` binary, a fresh temporary folder, the shipped
//! scenes (their path and text) and a run's `summary.json`.
#![allow(dead_code)] // each test binary uses a part

use std::path::{Path, PathBuf};
use std::process::Command;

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
