//! The `ancf` binary: a thin shell over [`ancf_cli::run_cli`] (the library holds the CLI so
//! the Python wheel can ship the same command).

fn main() {
    std::process::exit(ancf_cli::run_cli(std::env::args()));
}
