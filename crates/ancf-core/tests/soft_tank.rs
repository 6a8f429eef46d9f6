//! Water in a tank with soft walls (issue 20, acceptance 4, first half; scenes/soft_tank.toml):
//! as the walls' modulus grows the sloshing frequency and the force on the water converge to
//! those of the rigid container (scenes/sloshing_bricks_plain.toml, the same water with slip
//! walls). The tank's base is moved by a smooth step of 5 cm over 0.4 s (a cosine ramp, then
//! held), so the water then sloshes freely; the frequency is that of the mass centre's X1
//! swing (zero crossings), the force the largest `m a_G` along X1 during the step.

mod common;
#[path = "common/tank.rs"]
mod tank;
use tank::{scene, swing};

#[test]
fn soft_tank_converges_to_the_rigid_container() {
    let mass = 1000.0;
    let (cols, rows, _) = common::run_scene(&scene("sloshing_bricks_plain", 3.0, |t| t));
    let (f0, force0) = swing(&cols, &rows, mass);
    println!("rigid container: {f0:.5} Hz, force {force0:.2} N");
    let mut errors = Vec::new();
    for e in [1e7, 1e9] {
        let s = scene("soft_tank", 3.0, |t| {
            t.replace("young_modulus = 1.0e7", &format!("young_modulus = {e:e}"))
        });
        let (cols, rows, rep) = common::run_scene(&s);
        let (f, force) = swing(&cols, &rows, mass);
        let (ef, eforce) = ((f - f0).abs() / f0, (force - force0).abs() / force0);
        println!(
            "E = {e:.0e}: {f:.5} Hz ({ef:.2e}), force {force:.2} N ({eforce:.2e}); {} steps",
            rep.steps
        );
        errors.push((ef, eforce));
    }
    let (soft, stiff) = (errors[0], errors[1]);
    assert!(
        stiff.0 < 5e-3 && stiff.1 < 2e-2,
        "E = 1e9 vs rigid: {stiff:?}"
    );
    assert!(
        stiff.0 < soft.0,
        "frequency converges: {soft:?} -> {stiff:?}"
    );
}
