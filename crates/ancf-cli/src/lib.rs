//! `ancf`: batch runs of scene files.
//!
//! ```text
//! ancf run [SCENE.toml] [--out DIR] [--set PATH=VALUE ...] [--t-end T] [--dt DT] [--quiet]
//!                                     # no scene: the embedded default (the soft pendulum,
//!                                     # scenes/pendulum_bricks_curvature.toml)
//!          [--stop-after-steps K] [--max-wall-time S]   # stop early: status "stopped"
//! ancf run --resume DIR [SCENE.toml]  # continue DIR from its checkpoint.bin
//! ancf check SCENE.toml               # build all a run builds (no solve): DOF, reduced DOF,
//!                                     # constraint rank, bodies, joints, probes
//! ancf sweep SCENE.toml --dt 4e-3,2e-3,1e-3 --reference-dt 1.25e-4 [--rho-inf 0.8,1.0]
//!            [--cells 2x1x1,4x1x1] [--t-end T]   # work_precision.csv / .svg
//! ancf scan SCENE.toml [--set material.bulk_modulus=1e5,1e6] [--cells 2x1x1,6x6x6]
//!            [--t-end T] [--dt DT]              # scan.csv, scan_jump.svg, scan_time.svg
//! ancf schema > scene.schema.json     # the scene format's JSON Schema (for editors)
//! ```
//! A static run writes `DIR/summary.json` (status, DOF, Newton iterations, wall time, tip and
//! probe displacements), `DIR/state.csv` (one row per node: its coordinates) and
//! `DIR/deformed.vtu` (ParaView). `--set` overrides scene fields (the syntax of `ancf scan
//! --set`, one value each), recorded in summary.json under `"overrides"`. A dynamic scene (with `[dynamics]`) writes `DIR/probes.csv`
//! row by row, VTU frames with `DIR/series.pvd` when `output.vtu_every > 0`, and `summary.json`.
//! The status in summary.json is `finished`, `stopped`, `interrupted` or `failed`; warnings
//! (dt > t_end, more rejected than accepted steps, a step halved below dt / 8) go to stderr and
//! to summary.json's `"warnings"`. Progress: a bar on a terminal, else a line to stderr every
//! 10 s (`ANCF_PROGRESS_INTERVAL` seconds), none with `--quiet`.
//! Every run that fails, at whatever stage (the file does not parse, the mesh cannot be built,
//! Newton gives up midway), still writes `summary.json` with `"status": "failed"` and the error
//! (and keeps the rows and frames written so far), and exits with 1. SIGINT / SIGTERM during a
//! dynamic run finish the current step and its row, write `summary.json` with
//! `"status": "interrupted"` and exit with 130 / 143 (a second signal ends the process at once;
//! during a static solve, which has no steps, the first writes the summary and exits).
//! A dynamic run writes `DIR/checkpoint.bin` every `[output] checkpoint_every` steps and at
//! every early stop (a failure, a signal, `--stop-after-steps`, `--max-wall-time`); `--resume
//! DIR` continues it bitwise identical to the uninterrupted run ([`ancf_core::checkpoint`]).
//! The files are written by [`ancf_core::output::run_files`], as Python's `Scene.run` writes them.

use ancf_core::output::run_files::{write_failure_summary, RunStatus};
use ancf_core::scene::Scene;
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};

mod plot;
mod run;
mod scan;
mod signals;
mod sweep;

/// The embedded default main job: the paper's soft pendulum (two bricks, curvature conditions).
pub(crate) const DEFAULT_SCENE: &str =
    include_str!("../../../python/ancf/scenes/pendulum_bricks_curvature.toml");
/// What `summary.json` calls the embedded default scene.
pub(crate) const DEFAULT_SCENE_NAME: &str = "<embedded scenes/pendulum_bricks_curvature.toml>";

#[derive(Parser)]
#[command(
    name = "ancf",
    version,
    about = "ANCF soft-body simulator: batch runs of scene files"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene (default: the embedded soft pendulum) and write its outputs.
    Run(run::RunArgs),
    /// Parse and build a scene without solving it.
    Check { scene: PathBuf },
    /// Error against run time: run a dynamic scene over a ladder of step sizes (and spectral
    /// radii) against a reference run with a much smaller step; writes work_precision.csv and
    /// work_precision.svg (log-log error vs wall time per setting).
    Sweep(sweep::SweepArgs),
    /// Run a scene over values of one scene field (`--set material.bulk_modulus=1e5,1e6`)
    /// and/or meshes (`--cells 2x1x1,6x6x6`); writes scan.csv, scan_jump.svg (largest gradient
    /// jump per jump probe) and scan_time.svg (wall time) against the value or element count.
    Scan(scan::ScanArgs),
    /// Print the JSON Schema of the scene format (what python/ancf/scenes/scene.schema.json
    /// holds; TOML editors validate and complete scenes with it).
    Schema,
    /// A command of the Python package (the figure groups into one HTML page): pip install .
    /// then ancf report.
    #[command(disable_help_flag = true)]
    Report {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
        args: Vec<String>,
    },
}

/// `res`, after writing the failure summary into `out` if it is an error (a note on stderr if
/// even that cannot be written): the end of `ancf scan` and `ancf sweep`.
pub(crate) fn with_failure_summary(
    scene: &Path,
    out: &Path,
    res: Result<(), String>,
) -> Result<(), String> {
    if let Err(msg) = &res {
        let name = scene.display().to_string();
        if let Err(e) = write_failure_summary(out, &name, RunStatus::Failed, msg) {
            eprintln!("ancf: could not write the failure summary: {e}");
        }
    }
    res
}

/// What the Rust binary says to `ancf report` (exit code 2): the command is the Python
/// package's (`python/ancf/__main__.py` runs it before the CLI sees it).
pub const REPORT_ELSEWHERE: &str =
    "ancf report is a command of the Python package: pip install . then ancf report";
pub(crate) fn load(scene: Option<&Path>) -> Result<(Scene, String), String> {
    match scene {
        Some(p) => Scene::from_file(p)
            .map(|s| (s, p.display().to_string()))
            .map_err(|e| e.to_string()),
        None => Scene::from_toml_named(DEFAULT_SCENE, DEFAULT_SCENE_NAME)
            .map(|s| (s, DEFAULT_SCENE_NAME.into()))
            .map_err(|e| e.to_string()),
    }
}

/// A scene error from building or running the scene called `name` (a file, or the embedded
/// default) with the field's file, line and caret, as parse errors have them.
pub(crate) fn located(e: ancf_core::AncfError, name: &str) -> ancf_core::AncfError {
    let text = if name == DEFAULT_SCENE_NAME {
        Some(DEFAULT_SCENE.to_string())
    } else {
        std::fs::read_to_string(name).ok()
    };
    match text {
        Some(t) => ancf_core::scene::locate::locate(e, &t, name),
        None => e,
    }
}

/// How a command failed: an error (exit code 1), or a run stopped by a signal (its exit code,
/// 128 + the signal number).
pub(crate) enum Failure {
    Error(String),
    Interrupted(String, i32),
}

impl From<String> for Failure {
    fn from(msg: String) -> Self {
        Failure::Error(msg)
    }
}

/// Runs the `ancf` command line on `args` (the program name first, as `std::env::args()` gives
/// it) and returns the process exit code: 0 on success, 1 for a failed run, 2 for a usage error
/// (clap's), 0 for `--help` / `--version`. The binary and the Python wheel's `ancf` entry point
/// both call this, so they behave the same.
pub fn run_cli<I: IntoIterator<Item = String>>(args: I) -> i32 {
    let args: Vec<String> = args.into_iter().collect();
    // `ancf run` takes SIGINT / SIGTERM before anything else (a signal while the arguments are
    // parsed or the scene is read still leaves a summary, status "interrupted")
    let stop_signals =
        (args.get(1).map(String::as_str) == Some("run")).then(signals::StopSignals::install);
    if let Some(ms) = std::env::var("ANCF_TEST_START_DELAY_MS")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        // a test hook: time to send a signal before the arguments are parsed
        std::thread::sleep(std::time::Duration::from_millis(ms));
    }
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // help and version go to stdout with code 0, usage errors to stderr with code 2
            let _ = e.print();
            return e.exit_code();
        }
    };
    let res = match cli.command {
        Command::Run(a) => run::run(
            a,
            stop_signals.unwrap_or_else(signals::StopSignals::install),
        ),
        Command::Sweep(args) => sweep::sweep(args).map_err(Failure::Error),
        Command::Scan(args) => scan::scan(args).map_err(Failure::Error),
        Command::Check { scene } => run::check(&scene),
        Command::Schema => {
            print!("{}", ancf_core::scene::schema::scene_schema_json());
            Ok(())
        }
        Command::Report { .. } => {
            eprintln!("ancf: {REPORT_ELSEWHERE}");
            return 2;
        }
    };
    match res {
        Ok(()) => 0,
        Err(Failure::Error(msg)) => {
            eprintln!("ancf: error: {msg}");
            1
        }
        Err(Failure::Interrupted(msg, code)) => {
            eprintln!("ancf: {msg}");
            code
        }
    }
}
