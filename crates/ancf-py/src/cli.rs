//! `_cli_main(argv) -> int`: the `ancf` command line (`crates/ancf-cli`, the same code as the
//! Rust binary) run inside Python, so a wheel ships the CLI: the console script `ancf` and
//! `python -m ancf` call it from `python/ancf/__main__.py`.

use pyo3::prelude::*;

/// Run the `ancf` command line with `argv` (the program name first, as ``sys.argv``) and return
/// its exit code: 0 ok, 1 a failed run, 2 a usage error, 130 / 143 a run stopped by SIGINT /
/// SIGTERM. It prints to the process's stdout and stderr. The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (argv))]
pub fn _cli_main(py: Python<'_>, argv: Vec<String>) -> i32 {
    crate::run::inline_rayon();
    py.detach(|| ancf_cli::run_cli(argv))
}

/// The scene format's JSON Schema as JSON text (`ancf schema`'s output; `ancf.scene_schema()`
/// parses it into a dict).
#[pyfunction]
pub fn _scene_schema() -> String {
    ancf_core::scene::schema::scene_schema_json()
}
