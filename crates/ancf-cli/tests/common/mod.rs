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

/// `ancf sweep SCENE ARGS.. --out OUT`, run to its end.
pub fn sweep(scene: &Path, args: &[&str], out: &Path) -> Output {
    bin()
        .arg("sweep")
        .arg(scene)
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// The rows of the CSV file `path` below its header, each split at the commas.
pub fn csv_rows(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

/// `cmd` started with its standard output dropped and its standard error kept.
pub fn spawn_quiet(cmd: &mut Command) -> std::process::Child {
    cmd.stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// Send `kill -SIGNAL` to the process `pid` (the signal must be delivered).
pub fn kill(signal: &str, pid: u32) {
    let st = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(pid.to_string())
        .status()
        .unwrap();
    assert!(st.success());
}

/// Wait (at most 120 s, else panic naming `tag`) until the CSV file `csv` has `rows` rows below
/// its header.
pub fn wait_for_rows(csv: &Path, rows: usize, tag: &str) {
    let t0 = std::time::Instant::now();
    loop {
        let have = std::fs::read_to_string(csv).map_or(0, |t| t.lines().count().saturating_sub(1));
        if have >= rows {
            return;
        }
        assert!(t0.elapsed().as_secs() < 120, "{tag}: no rows after 120 s");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

/// Send `kill -SIGNAL` to the run `child` writing to `out`, wait for it: it must exit with
/// `code` and leave an "interrupted" summary.json, which is returned (`tag` names the case).
pub fn interrupt(
    child: std::process::Child,
    signal: &str,
    code: i32,
    out: &Path,
    tag: &str,
) -> serde_json::Value {
    kill(signal, child.id());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(code), "{tag}: {o:?}");
    let s = summary(out);
    assert_eq!(s["status"], "interrupted", "{tag}: {s}");
    s
}
