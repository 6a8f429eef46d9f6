//! Water in a tank with soft walls (issue 20, acceptance 4, first half; scenes/soft_tank.toml):
//! as the walls' modulus grows the sloshing frequency and the base force converge to those of
//! the rigid container (scenes/sloshing_bricks_plain.toml, the same water with slip walls,
//! moved the same way). The frequency is the free swing's under a small shake `0.01 sin(3 t)`,
//! the force the amplitude of the water's `m a_G` at the drive's frequency under the shipped
//! shake `0.3 sin(3 t)` (common/tank.rs); the water starts at rest relative to the tank in both.

mod common;
#[path = "common/tank.rs"]
mod tank;
use tank::{base_force, free_frequency, scene, Forcing};

/// (free frequency (Hz), base force amplitude (N)) of the shipped scene `name`, `edit`ed.
fn measure(name: &str, edit: impl Fn(String) -> String + Copy) -> (f64, f64) {
    let (cols, rows, _) = common::run_scene(&scene(name, 5.0, Forcing::Small, edit));
    let f = free_frequency(&cols, &rows);
    let (cols, rows, _) = common::run_scene(&scene(name, 5.0, Forcing::Shake, edit));
    (f, base_force(&cols, &rows, 1000.0))
}

#[test]
fn soft_tank_converges_to_the_rigid_container() {
    let (f0, force0) = measure("sloshing_bricks_plain", |t| t);
    println!("rigid container: {f0:.5} Hz, base force {force0:.2} N");
    let mut errors = Vec::new();
    for e in [1e6, 1e8, 1e10] {
        let (f, force) = measure("soft_tank", |t| {
            t.replace("young_modulus = 1.0e7", &format!("young_modulus = {e:e}"))
        });
        let (ef, eforce) = ((f - f0).abs() / f0, (force - force0).abs() / force0);
        println!("E = {e:.0e}: {f:.5} Hz ({ef:.2e}), base force {force:.2} N ({eforce:.2e})");
        errors.push((ef, eforce));
    }
    // each hundredfold stiffer wall is closer to the rigid one, in both measures
    for w in errors.windows(2) {
        assert!(
            w[1].0 < w[0].0 && w[1].1 < w[0].1,
            "converges: {:?}",
            errors
        );
    }
    // the stiffest is the rigid container to the Newton tolerance (measured: 9.6e-7 and 3.5e-5;
    // at 1e8: 1.0e-3 and 2.9e-3; at 1e6: 0.27 and 0.14)
    let stiff = errors[2];
    assert!(stiff.0 < 1e-5 && stiff.1 < 1e-4, "E = 1e10: {stiff:?}");
}
