//! The water-filled soft link (issue 20, acceptance 4, second half; scenes/pendulum_water_link
//! .toml): the soft pendulum's link as a Neo-Hookean sleeve whose bore holds a water core tied
//! to it by the material interface tie (no slip).

mod common;

use ancf_core::scene::Scene;
use common::{col, line_fit, run_scene, shipped};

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

/// The shipped link hung at rest under gravity along +X1 (the sleeve clamped at X1 = 0,
/// damped until still: sleeve damping 0.05 s, water viscosity 20 Pa s, rho_inf = 0, 6 s at
/// dt = 0.05) with its water core refined to `nx` bricks along the bore and `ny` x `ny` across
/// (the sleeve's grid follows, so the tie stays conforming) and the element-constant pressure
/// (`incompressibility = "mixed_constant"`): the cross-section means of the elements' pressures
/// against their centroids. Returns (the fitted slope / (rho g), the largest deviation of a
/// section mean from the fitted line in Pa).
fn hanging_core_pressure(nx: usize, ny: usize) -> (f64, f64) {
    let text = shipped("pendulum_water_link");
    let line = |v: &[f64]| {
        let s: Vec<String> = v.iter().map(|x| format!("{x:.6}")).collect();
        format!("[{}]", s.join(", "))
    };
    let cx: Vec<f64> = (0..=nx).map(|i| 0.1 + 1.8 * i as f64 / nx as f64).collect();
    let cy: Vec<f64> = (0..=ny)
        .map(|i| 0.05 + 0.1 * i as f64 / ny as f64)
        .collect();
    let wrap = |c: &[f64], a: f64, b: f64| [&[a][..], c, &[b]].concat();
    let (sx, sy) = (wrap(&cx, 0.0, 2.0), wrap(&cy, 0.0, 0.2));
    let sleeve_grid = "grid = [[0.0, 0.1, 1.0, 1.9, 2.0], [0.0, 0.05, 0.1, 0.15, 0.2], [0.0, \
                       0.05, 0.1, 0.15, 0.2]]";
    let core_grid = "grid = [[0.1, 1.0, 1.9], [0.05, 0.1, 0.15], [0.05, 0.1, 0.15]]";
    assert!(text.contains(sleeve_grid) && text.contains(core_grid));
    let a = text.find("# The rigid body").unwrap();
    let b = text.find("[dynamics]").unwrap();
    let mut s = format!(
        "{}[[clamp]]\naxis = 0\nvalue = 0.0\n\n[loads]\ngravity = [9.81, 0.0, 0.0]\n\n{}",
        &text[..a],
        &text[b..text.find("[[probe]]").unwrap()]
    )
    .replace(
        sleeve_grid,
        &format!("grid = [{}, {}, {}]", line(&sx), line(&sy), line(&sy)),
    )
    .replace(
        core_grid,
        &format!("grid = [{}, {}, {}]", line(&cx), line(&cy), line(&cy)),
    )
    .replace("t_end = 2.0", "t_end = 6.0")
    .replace("dt = 2e-3", "dt = 0.05")
    .replace(
        "rho_inf = 0.8",
        "rho_inf = 0.0\ntolerance = 1e-8\nlinear_solver = \"direct\"",
    )
    .replace("output_every = 5", "output_every = 40")
    .replace("viscosity = 0.001", "viscosity = 20.0")
    .replace(
        "bulk_modulus = 2.0e7 }",
        "bulk_modulus = 2.0e7, incompressibility = \"mixed_constant\" }",
    )
    .replace("density = 1500.0 }", "density = 1500.0, damping = 0.05 }")
    .replace("vtu_every = 50", "vtu_every = 0");
    let mid = |c: &[f64]| -> Vec<f64> { c.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect() };
    let (mx, my) = (mid(&cx), mid(&cy));
    for (i, x) in mx.iter().enumerate() {
        for (j, y) in my.iter().enumerate() {
            for (k, z) in my.iter().enumerate() {
                s += &format!(
                    "[[probe]]\nname = \"P{i}_{j}_{k}\"\nkind = \"pressure\"\npoint = [{x}, {y}, \
                     {z}]\npart = \"water\"\n\n"
                );
            }
        }
    }
    s += "[[probe]]\nname = \"G\"\nkind = \"mass_centre\"\npart = \"water\"\n";
    let (cols, rows, _) = run_scene(&Scene::from_toml(&s).unwrap());
    let last = &rows.last().unwrap().1;
    assert!(last[col(&cols, "G_vx")].abs() < 1e-5, "at rest");
    let p: Vec<f64> = (0..nx)
        .map(|i| {
            let n = (ny * ny) as f64;
            (0..ny * ny)
                .map(|jk| last[col(&cols, &format!("P{i}_{}_{}_p", jk / ny, jk % ny))])
                .sum::<f64>()
                / n
        })
        .collect();
    // least-squares line through (X1, section mean)
    let (slope, p0) = line_fit(&mx, &p);
    let dev = mx
        .iter()
        .zip(&p)
        .map(|(x, q)| (q - p0 - slope * x).abs())
        .fold(0.0, f64::max);
    let rho_g = 1000.0 * 9.81;
    println!(
        "core {nx} x {ny} x {ny}: section means {p:.0?} Pa, slope {:.4} rho g, deviation {dev:.0} Pa",
        slope / rho_g
    );
    (slope / rho_g, dev)
}

/// At rest under gravity the core's pressure is hydrostatic along the link, `p = p0 + rho g
/// X1`, in the limit of the core's mesh: on the shipped core (2 bricks along, 2 x 2 across,
/// every node but one tied to the sleeve) the water cannot redistribute and the slope is half
/// of rho g (0.49 with the element pressure; the pointwise penalty pressure swings between +60
/// and -85 kPa, rho g L = 17.7 kPa). Refined, the fitted slope converges to rho g: measured
/// 0.864 (4 x 4 x 4), 0.961 (8 x 4 x 4), 0.997 (16 x 4 x 4, the ignored test below: 58 s);
/// across the bore 2 bricks are not enough (8 x 2 x 2: 0.829). A rigid sleeve (E = 1.2e9)
/// with the penalty pressure converges the same way (0.938, 0.956, 0.984 on 4, 8, 16 x 4 x 4).
#[test]
fn core_pressure_at_rest_converges_to_hydrostatic() {
    let (s4, _) = hanging_core_pressure(4, 4);
    let (s8, dev8) = hanging_core_pressure(8, 4);
    // the error of the slope falls at least 2x from 4 to 8 bricks along (measured 3.5x) ...
    assert!((s8 - 1.0).abs() < 0.5 * (s4 - 1.0).abs(), "{s4} -> {s8}");
    // ... and is within 5 % on 8 x 4 x 4 (measured 3.9 %), the section means within 5 % of
    // rho g L = 17.7 kPa of the line (measured 0.7 kPa)
    assert!((s8 - 1.0).abs() < 0.05, "slope {s8}");
    assert!(dev8 < 0.05 * 1000.0 * 9.81 * 1.8, "deviation {dev8}");
}

/// The next rung of the ladder (58 s): within 1 % of rho g (measured 0.997, section means
/// within 0.4 kPa of the line).
#[test]
#[ignore = "long (about a minute): cargo test --release --test water_link -- --ignored"]
fn core_pressure_at_rest_is_hydrostatic_on_16_bricks_along() {
    let (s16, dev16) = hanging_core_pressure(16, 4);
    assert!((s16 - 1.0).abs() < 0.01, "slope {s16}");
    assert!(dev16 < 0.03 * 1000.0 * 9.81 * 1.8, "deviation {dev16}");
}
