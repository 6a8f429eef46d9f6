//! The `[container]` scene section (issue 10 item 3): fluid scenes, moving slip walls and the
//! wall reaction forces (force ON the wall BY the fluid, N; see `ancf_core::scene::walls`).

mod common;
use common::col;

use ancf_core::scene::Scene;

/// The 1 m water cube (2 x 2 x 2 bricks, `tests/data/water_cube_bricks.toml`) with a `[container]`
/// section and dynamics appended.
fn scene(extra: &str) -> Scene {
    Scene::from_toml(&scene_text(extra)).unwrap()
}

/// The text of [`scene`].
fn scene_text(extra: &str) -> String {
    format!("{}{extra}\n", include_str!("data/water_cube_bricks.toml"))
}

/// Run and return (columns, rows of (t, values)).
fn run(s: &Scene) -> (Vec<String>, common::Rows) {
    let (cols, rows, _) = common::run_scene(s);
    (cols, rows)
}

/// The cube as a Newtonian fluid (rho 1000 kg/m^3, k 1e6 Pa, `viscosity` Pa s and the material
/// lines `extra`) in a tank with `walls` moved by `motion`, run to `t_end` at `dt` with a row
/// every `every` steps.
fn moving_tank(
    viscosity: f64,
    extra: &str,
    (t_end, dt, every): (f64, f64, usize),
    walls: &str,
    motion: &str,
) -> Scene {
    scene(&format!(
        r#"
[material]
model = "newtonian_fluid"
density = 1000.0
viscosity = {viscosity}
bulk_modulus = 1.0e6
{extra}

[dynamics]
t_end = {t_end}
dt = {dt}
output_every = {every}

[container]
size = [1.0, 1.0, 1.0]
walls = {walls}
motion = {motion}
"#
    ))
}

fn build_error(extra: &str) -> String {
    // a field's own rules are checked when the scene is read, the rest when it is built; a
    // fluid scene is a dynamic one (a static fluid problem is singular and refused)
    let text = scene_text(&format!("{extra}\n[dynamics]\nt_end = 0.01\ndt = 0.01\n"));
    match Scene::from_toml(&text).and_then(|s| s.check()) {
        Ok(_) => String::new(),
        Err(e) => e.to_string(),
    }
}

#[test]
fn material_fields_are_checked_per_model() {
    let fluid = "[material]\nmodel = \"newtonian_fluid\"\ndensity = 1000.0\n";
    let e = build_error(&format!("{fluid}viscosity = 1e-3\n"));
    assert!(e.contains("material.bulk_modulus"), "{e}");
    let e = build_error(&format!(
        "{fluid}viscosity = 1e-3\nbulk_modulus = 1e6\nyoung_modulus = 1e6\n"
    ));
    assert!(e.contains("material.young_modulus"), "{e}");
    let e = build_error(&format!("{fluid}viscosity = -1.0\nbulk_modulus = 1e6\n"));
    assert!(e.contains("viscosity"), "{e}");
    let solid = "[material]\nmodel = \"neo_hookean\"\ndensity = 1000.0\nyoung_modulus = 1e6\n";
    let e = build_error(&format!("{solid}poisson_ratio = 0.3\nviscosity = 1.0\n"));
    assert!(e.contains("material.viscosity"), "{e}");
    let e = build_error(solid);
    assert!(e.contains("material.poisson_ratio"), "{e}");
    let ok = format!("{fluid}viscosity = 1e-3\nbulk_modulus = 1e6\n");
    assert_eq!(build_error(&ok), "");
    let e = build_error(&format!(
        "{ok}[container]\nsize = [1.0, 1.0, 1.0]\nwalls = [\"top\"]\n"
    ));
    assert!(e.contains("container.walls[0]"), "{e}");
}

/// Hydrostatics: the column at rest in the open tank carries its weight on the bottom,
/// `rho g V = 1000 * 9.81 * 1 = 9810 N` (downward on the wall). The viscosities (mu 100,
/// lambda_v 2e4, as in tests/fluid.rs) only damp the start-up so the column settles in 2 s;
/// at rest they carry nothing. The exact state lies in the cubic brick's space, so the force is
/// exact up to the settling left after 2 s: tolerance 0.1% (the brief's).
#[test]
fn hydrostatic_bottom_force_is_the_weight() {
    let s = scene(include_str!("data/hydrostatic_column.toml"));
    let (cols, rows) = run(&s);
    let (_, last) = rows.last().unwrap();
    let fz = last[col(&cols, "wall_bottom_fz")];
    let weight = 1000.0 * 9.81 * 1.0;
    println!("bottom fz = {fz} N (weight {weight} N)");
    assert!((fz + weight).abs() < 1e-3 * weight, "bottom fz = {fz}");
    // the side walls carry the horizontal pressure, symmetric: x- and x+ opposite
    let fxm = last[col(&cols, "wall_x-_fx")];
    let fxp = last[col(&cols, "wall_x+_fx")];
    // side wall: int_0^h p dz over the compressed height, with p = rho g (h - X3) and
    // dz = J dX3, J = 1 - p / k: rho g h^2 b / 2 - (rho g)^2 h^3 b / (3 k) = 4905 - 32.08 N
    let (rg, k) = (1000.0 * 9.81, 1.0e6);
    let side = rg / 2.0 - rg * rg / (3.0 * k);
    println!("side walls: x- {fxm} N, x+ {fxp} N (expected -/+ {side} N)");
    assert!((fxp - side).abs() < 1e-3 * side, "x+ fx = {fxp}");
    assert!((fxm + side).abs() < 1e-3 * side, "x- fx = {fxm}");
    // frictionless: no tangential force
    assert_eq!(last[col(&cols, "wall_bottom_fx")], 0.0);
}

/// The closed full tank (lid) moved at `x_c = 0.3 sin(3 t)`: the fluid moves rigidly with it,
/// so the x-walls together push `m a = 1000 kg * 0.3 m * 9 s^-2 = 2700 N` at the extremes.
/// Within 1%: the scheme's phase error (and that of the acceleration, taken from the equations of
/// motion at each step) is O((omega dt)^2) ~ 1e-5 at dt = 2e-3.
#[test]
fn closed_tank_moved_harmonically_pushes_m_a() {
    let s = moving_tank(
        0.01,
        "",
        (2.1, 0.002, 1),
        r#"["x-", "x+", "y-", "y+", "bottom", "lid"]"#,
        "{ x = { harmonic = { amplitude = 0.3, omega = 3.0 } } }",
    );
    let (cols, rows) = run(&s);
    let (im, ip) = (col(&cols, "wall_x-_fx"), col(&cols, "wall_x+_fx"));
    // least squares `F = a sin(3 t) + b cos(3 t) + c` over the run: the amplitude without the
    // high-frequency compression ripple of the start
    let mut ata = [[0.0f64; 3]; 3];
    let mut atf = [0.0f64; 3];
    let mut peak: f64 = 0.0;
    for (t, v) in rows.iter().skip(1) {
        let f = v[im] + v[ip];
        peak = peak.max(f.abs());
        let phi = [(3.0 * t).sin(), (3.0 * t).cos(), 1.0];
        for i in 0..3 {
            atf[i] += phi[i] * f;
            for j in 0..3 {
                ata[i][j] += phi[i] * phi[j];
            }
        }
    }
    let x = solve3(ata, atf);
    let amp = x[0].hypot(x[1]);
    println!(
        "x-walls: fitted amplitude {amp} N (sin {}, cos {}, mean {}), max {peak} N; m a = 2700 N",
        x[0], x[1], x[2]
    );
    assert!((amp - 2700.0).abs() < 0.01 * 2700.0, "amplitude {amp}");
    // the sign: the walls accelerate the fluid with `a_c = -2.7 sin(3 t)`, so the fluid pushes
    // the walls with `-m a_c = +2700 sin(3 t)` (in phase with the displacement)
    assert!(x[0] > 0.99 * 2700.0, "sin coefficient {}", x[0]);
}

/// Cramer's rule for the 3 x 3 normal equations.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = a;
        for i in 0..3 {
            m[i][k] = b[i];
        }
        *xk = det(m) / d;
    }
    x
}

/// Issue 21: the wall forces are second order in time. The closed full tank pushed from rest
/// as `x_c = t^3 / 3` (so `a_c = 2 t`, zero jerk-free start: the fluid moves with the tank up to
/// a damped compression ripple); the x-walls' total force at t = 0.1, 0.2, 0.3 on a dt ladder
/// against a run at dt / 8 of the finest. The acceleration from the equations of motion at the
/// recorded state gives the order of the state (2, generalized-alpha); the backward difference
/// it replaced was first order (its error `h/2 m a_c' = 1000 h N` dominated). The force on the
/// walls is `-m a_c = -2000 t N` up to the compression ripple (1.3 % at t = 0.1; checked at 3 %).
#[test]
fn wall_forces_are_second_order_in_time() {
    let run_at = |dt: f64| {
        let s = moving_tank(
            10.0,
            "bulk_viscosity = 2.0e3",
            (0.3, dt, 1),
            r#"["x-", "x+", "y-", "y+", "bottom", "lid"]"#,
            "{ x = { polynomial = [0.0, 0.0, 0.0, 0.3333333333333333] } }",
        );
        let (cols, rows) = run(&s);
        let (im, ip) = (col(&cols, "wall_x-_fx"), col(&cols, "wall_x+_fx"));
        // the force at t = 0.1, 0.2, 0.3 (rows at multiples of dt)
        [0.1, 0.2, 0.3].map(|t| {
            let (_, v) = rows
                .iter()
                .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
                .unwrap();
            v[im] + v[ip]
        })
    };
    let reference = run_at(2.5e-4);
    for (k, t) in [0.1, 0.2, 0.3].iter().enumerate() {
        // the fluid pushes the walls back: -m a_c
        let ma = 2000.0 * t;
        assert!(
            (reference[k] + ma).abs() < 0.03 * ma,
            "x-walls at t = {t}: {} N vs -m a = {} N",
            reference[k],
            -ma
        );
    }
    let dts = [4e-3, 2e-3, 1e-3];
    let errors: Vec<f64> = dts
        .iter()
        .map(|&dt| {
            let f = run_at(dt);
            (0..3)
                .map(|k| (f[k] - reference[k]).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let order = common::fitted_order(&dts, &errors);
    let errors_s = sci(&errors);
    println!("wall force error against dt = 2.5e-4: {errors_s} N at dt {dts:?}: order {order:.2}");
    assert!(
        order > 1.7,
        "the wall force converges at order {order:.2} in dt"
    );
}

/// `[1.00e0, 2.50e-3, ...]` (the Debug list of a vector in scientific notation).
fn sci(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    format!("[{}]", items.join(", "))
}

/// The walls' forces need `M e''` only at a row (solved there from the state the last step
/// recorded), their work every step: a run writing every third step writes, at those steps,
/// the rows of the run writing every step, bit for bit (forces, work, energies). And the rows'
/// forces hold the inertia: the closed tank moved by `x_c = t^3 / 3` pushes its x-walls with
/// `-m a_c = -2000 t N` (the pressure of gravity cancels between them; up to the compression
/// ripple and the coarse step).
#[test]
fn wall_rows_do_not_depend_on_output_every() {
    let rows_every = |every: usize| {
        let s = moving_tank(
            0.01,
            "",
            (0.12, 0.005, every),
            r#"["x-", "x+", "y-", "y+", "bottom", "lid"]"#,
            "{ x = { polynomial = [0.0, 0.0, 0.0, 0.3333333333333333] } }",
        );
        run(&s)
    };
    let (cols, all) = rows_every(1);
    let (cols3, third) = rows_every(3);
    assert_eq!(cols, cols3);
    assert_eq!(third.len(), 9, "rows at steps 0, 3, ..., 24");
    let (im, ip) = (col(&cols, "wall_x-_fx"), col(&cols, "wall_x+_fx"));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    // the slope of the x-walls' force over the rows from t = 0.03 (the ripple is +-18 % of
    // a row; without M e'' the slope is half: the wall nodes' own inertia is missing)
    let (mut ft, mut tt) = (0.0, 0.0);
    for (k, (t, v)) in third.iter().enumerate() {
        let (t1, v1) = &all[3 * k];
        assert_eq!(t.to_bits(), t1.to_bits(), "row {k}");
        assert_eq!(bits(v), bits(v1), "row {k} at t = {t}: {v:?} vs {v1:?}");
        let f = v[im] + v[ip];
        println!(
            "t = {t:.3}: x-walls {f:.2} N, -m a_c = {:.2} N",
            -2000.0 * t
        );
        if *t >= 0.03 {
            (ft, tt) = (ft + f * t, tt + t * t);
        }
    }
    let slope = ft / tt;
    assert!(
        (slope + 2000.0).abs() < 0.05 * 2000.0,
        "the x-walls' force grows at {slope} N/s, -m a_c at -2000 N/s"
    );
}
