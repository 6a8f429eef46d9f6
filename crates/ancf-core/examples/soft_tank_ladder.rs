//! The soft tank's modulus ladder (issue 20, acceptance 4): scenes/soft_tank.toml with the
//! walls' Young's modulus from 1e5 to 1e9 Pa against the rigid container
//! (scenes/sloshing_bricks_plain.toml), both shaken the same way: the free swing's frequency
//! and the base force's amplitude (tests/common/tank.rs), the run's steps and time. A run that
//! fails is reported with its error.
//!
//! Run: `cargo run --release -p ancf-core --example soft_tank_ladder -- [--moduli
//! 1e5,1e6,1e7,1e8,1e9]` (each run 5 s; the time is that of the small and the shipped shake).

#[path = "../tests/common/mod.rs"]
mod common;
#[path = "../tests/common/tank.rs"]
mod tank;
use tank::Forcing;

#[path = "common/cli.rs"]
mod cli;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let moduli = cli::parse_list(&args, "--moduli", "1e5,1e6,1e7,1e8,1e9", |v| {
        v.parse::<f64>().expect("--moduli")
    });
    let mass = 1000.0;
    let t0 = std::time::Instant::now();
    let run = |s: &ancf_core::scene::Scene| {
        let mut rows = Vec::new();
        let rep = s.run_dynamic(&mut |_, t, v, _| {
            rows.push((t, v.to_vec()));
            Ok(())
        })?;
        Ok::<_, ancf_core::AncfError>((rows, rep.steps))
    };
    let rigid = |f| tank::scene("sloshing_bricks_plain", 5.0, f, |t| t);
    let (small, shake) = (rigid(Forcing::Small), rigid(Forcing::Shake));
    let f0 = tank::free_frequency(
        &small.probe_columns(),
        &run(&small).expect("rigid small shake").0,
    );
    let force0 = tank::base_force(&shake.probe_columns(), &run(&shake).expect("rigid").0, mass);
    println!(
        "rigid container: {f0:.5} Hz, base force {force0:.2} N ({:.1} s)",
        t0.elapsed().as_secs_f64()
    );
    println!("| E (Pa) | frequency (Hz) | rel. | base force (N) | rel. | steps | time (s) |");
    println!("|---|---|---|---|---|---|---|");
    for e in moduli {
        let soft = |f| {
            tank::scene("soft_tank", 5.0, f, |t| {
                t.replace("young_modulus = 1.0e7", &format!("young_modulus = {e:e}"))
            })
        };
        let t0 = std::time::Instant::now();
        let (small, shake) = (soft(Forcing::Small), soft(Forcing::Shake));
        let both = run(&small).and_then(|a| Ok((a, run(&shake)?)));
        let secs = t0.elapsed().as_secs_f64();
        match both {
            Ok(((rows_a, _), (rows_b, steps))) => {
                let f = tank::free_frequency(&small.probe_columns(), &rows_a);
                let force = tank::base_force(&shake.probe_columns(), &rows_b, mass);
                println!(
                    "| {e:.0e} | {f:.5} | {:.2e} | {force:.2} | {:.2e} | {steps} | {secs:.1} |",
                    (f - f0) / f0,
                    (force - force0) / force0,
                );
            }
            Err(err) => println!("| {e:.0e} | failed: {err} | | | | | {secs:.1} |"),
        }
    }
}
