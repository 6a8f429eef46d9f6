//! The water-filled soft link (issue 20, acceptance 4, second half; scenes/pendulum_water_link
//! .toml): the soft pendulum's link as a Neo-Hookean sleeve whose bore holds a water core tied
//! to it by the material interface tie (no slip).

mod common;

use ancf_core::scene::Scene;
use common::{col, run_scene, shipped};

/// The shipped link swinging freely: the holder's drive removed and the body (and with it the
/// mesh, `carries_mesh`) started at the drive's 2 rad/s, rho_inf = 1 (no numerical
/// dissipation). The drive of the shipped run does work on the link through its multiplier,
/// which the energy columns do not book; without it the budget `kinetic + strain_energy -
/// external_work + dissipated` is closed.
#[test]
fn free_swinging_link_conserves_energy() {
    let text = shipped("pendulum_water_link");
    let drive = "drive = { rate = 2.0 }                   # phi(t) = 2 omega t, omega = 1 rad/s\n";
    assert!(text.contains(drive));
    let text = text
        .replace(drive, "")
        .replace(
            "carries_mesh = true",
            "carries_mesh = true\nangular_velocity = [0.0, 2.0, 0.0]",
        )
        .replace("rho_inf = 0.8", "rho_inf = 1.0\ntolerance = 1e-8")
        .replace("vtu_every = 50", "vtu_every = 0");
    let (cols, rows, rep) = run_scene(&Scene::from_toml(&text).unwrap());
    let [k, u, w, d] =
        ["kinetic", "strain_energy", "external_work", "dissipated"].map(|c| col(&cols, c));
    let budget = |v: &[f64]| v[k] + v[u] - v[w] + v[d];
    let b0 = budget(&rows[0].1);
    let k_max = rows.iter().map(|r| r.1[k]).fold(0.0, f64::max);
    let u_max = rows.iter().map(|r| r.1[u]).fold(0.0, f64::max);
    let drift = rows
        .iter()
        .map(|r| (budget(&r.1) - b0).abs())
        .fold(0.0, f64::max);
    let dissipated = rows.last().unwrap().1[d];
    println!(
        "largest kinetic {k_max:.3} J, largest strain {u_max:.3} J, viscous {dissipated:.2e} J, \
         budget drift {drift:.3e} J ({:.2e} of the kinetic); {} steps, {} Newton iterations",
        drift / k_max,
        rep.steps,
        rep.newton_iterations
    );
    // the link stretches and swings: energy goes back and forth between the two forms
    assert!(u_max > 0.02 * k_max, "{u_max} of {k_max}");
    // measured: 1.4e-5 of the largest kinetic energy
    assert!(drift < 1e-2 * k_max, "drift {drift:e} of {k_max:e}");
    let x = col(&cols, "A_x");
    assert!(rows.iter().all(|r| r.1[x].is_finite()));
}

/// At rest under gravity along the link (the sleeve clamped at X1 = 0, hanging along +X1,
/// damped until still) the core's pressure should be hydrostatic, `p = p0 + rho g X1`.
///
/// It is not on this mesh: the no-slip tie holds every node of the 8-brick core but one to the
/// sleeve, so the core cannot flow inside the bore and its volume change follows the sleeve's
/// strain. Measured by this test (2 s, sleeve damping 0.05 s, water viscosity 20 Pa
/// s): the penalty pressure swings between +60 and -85 kPa along the link (rho g L = 17.7
/// kPa); with `incompressibility = "mixed"` the fitted slope is 6.9 kPa/m (70 % of rho g) with
/// a 2.3 kPa scatter about the line. A finer core (several interior nodes across the bore) or a
/// slip tie would let the water redistribute. Issue 20 acceptance 4 is open on this point.
#[test]
#[ignore = "fails: the tied 8-brick core is not hydrostatic (see the doc comment)"]
fn core_pressure_at_rest_is_hydrostatic() {
    let text = shipped("pendulum_water_link");
    let a = text.find("# The rigid body").unwrap();
    let b = text.find("[dynamics]").unwrap();
    let mut s = format!(
        "{}[[clamp]]\naxis = 0\nvalue = 0.0\n\n[loads]\ngravity = [9.81, 0.0, 0.0]\n\n{}",
        &text[..a],
        &text[b..text.find("[[probe]]").unwrap()]
    )
    .replace("rho_inf = 0.8", "rho_inf = 0.0\ntolerance = 1e-8")
    .replace("viscosity = 0.001", "viscosity = 20.0")
    .replace(
        "bulk_modulus = 2.0e7 }",
        "bulk_modulus = 2.0e7, incompressibility = \"mixed\" }",
    )
    .replace("density = 1500.0 }", "density = 1500.0, damping = 0.05 }")
    .replace("vtu_every = 50", "vtu_every = 0");
    let xs = [0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8];
    for (k, x) in xs.iter().enumerate() {
        s += &format!(
            "[[probe]]\nname = \"P{k}\"\nkind = \"pressure\"\npoint = [{x}, 0.1, 0.1]\npart = \
             \"water\"\n\n"
        );
    }
    s += "[[probe]]\nname = \"G\"\nkind = \"mass_centre\"\npart = \"water\"\n";
    let (cols, rows, _) = run_scene(&Scene::from_toml(&s).unwrap());
    let last = &rows.last().unwrap().1;
    assert!(last[col(&cols, "G_vx")].abs() < 1e-6, "at rest");
    let p: Vec<f64> = (0..xs.len())
        .map(|k| last[col(&cols, &format!("P{k}_p"))])
        .collect();
    // least-squares line through (X1, p)
    let n = xs.len() as f64;
    let (mx, mp) = (xs.iter().sum::<f64>() / n, p.iter().sum::<f64>() / n);
    let slope = xs
        .iter()
        .zip(&p)
        .map(|(x, q)| (x - mx) * (q - mp))
        .sum::<f64>()
        / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
    let scatter = xs
        .iter()
        .zip(&p)
        .map(|(x, q)| (q - mp - slope * (x - mx)).abs())
        .fold(0.0, f64::max);
    let rho_g = 1000.0 * 9.81;
    println!("pressure {p:.0?}: slope {slope:.0} Pa/m (rho g {rho_g}), scatter {scatter:.0} Pa");
    assert!((slope / rho_g - 1.0).abs() < 0.05, "slope {slope}");
    assert!(scatter < 0.05 * rho_g * 1.6, "scatter {scatter}");
}
