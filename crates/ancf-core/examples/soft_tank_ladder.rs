//! The soft tank's modulus ladder (issue 20, acceptance 4): scenes/soft_tank.toml with the
//! walls' Young's modulus from 1e5 to 1e9 Pa against the rigid container
//! (scenes/sloshing_bricks_plain.toml), the base moved by the smooth 5 cm step of
//! tests/common/tank.rs: the free swing's frequency, the largest force on the water, the run's
//! steps and time. A run that fails is reported with its error.
//!
//! Run: `cargo run --release -p ancf-core --example soft_tank_ladder -- [--t-end 4.0]
//! [--moduli 1e5,1e6,1e7,1e8,1e9]`

#[path = "../tests/common/mod.rs"]
#[allow(dead_code)]
mod common;
#[path = "../tests/common/tank.rs"]
mod tank;

#[path = "common/cli.rs"]
mod cli;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let t_end: f64 = cli::arg(&args, "--t-end").map_or(4.0, |v| v.parse().expect("--t-end"));
    let moduli = cli::parse_list(&args, "--moduli", "1e5,1e6,1e7,1e8,1e9", |v| {
        v.parse::<f64>().expect("--moduli")
    });
    let mass = 1000.0;
    let t0 = std::time::Instant::now();
    let (cols, rows, _) = common::run_scene(&tank::scene("sloshing_bricks_plain", t_end, |t| t));
    let (f0, force0) = tank::swing(&cols, &rows, mass);
    println!(
        "rigid container: {f0:.5} Hz, force {force0:.2} N ({:.1} s)",
        t0.elapsed().as_secs_f64()
    );
    println!("| E (Pa) | frequency (Hz) | rel. | force (N) | rel. | steps | time (s) |");
    println!("|---|---|---|---|---|---|---|");
    for e in moduli {
        let s = tank::scene("soft_tank", t_end, |t| {
            t.replace("young_modulus = 1.0e7", &format!("young_modulus = {e:e}"))
        });
        let t0 = std::time::Instant::now();
        let mut rows = Vec::new();
        let run = s.run_dynamic(&mut |_, t, v, _| {
            rows.push((t, v.to_vec()));
            Ok(())
        });
        let secs = t0.elapsed().as_secs_f64();
        match run {
            Ok(rep) => {
                let (f, force) = tank::swing(&s.probe_columns(), &rows, mass);
                println!(
                    "| {e:.0e} | {f:.5} | {:.2e} | {force:.2} | {:.2e} | {} | {secs:.1} |",
                    (f - f0) / f0,
                    (force - force0) / force0,
                    rep.steps
                );
            }
            Err(err) => println!("| {e:.0e} | failed: {err} | | | | | {secs:.1} |"),
        }
    }
}
