//! The soft tank's numbers (tests/soft_tank.rs, examples/soft_tank_ladder.rs): the shipped
//! scenes shaken as shipped or a thirtieth of it (the tank's base, or the container), the free
//! swing's frequency under the small shake and the base force's amplitude under the shipped
//! one.

use super::common::{col, Rows};
use ancf_core::scene::Scene;

const SHAKE: &str = "motion = { x = { harmonic = { amplitude = 0.3, omega = 3.0 } } }";

/// The shake's angular frequency (rad/s): the shipped `0.3 sin(3 t)`.
pub const DRIVE: f64 = 3.0;

/// How the tank (its base, or the container) moves.
#[derive(Clone, Copy, Debug)]
pub enum Forcing {
    /// As shipped: `0.3 sin(3 t)` along X1 (the water starting at rest relative to the tank).
    Shake,
    /// `0.01 sin(3 t)`: the water's free swing is then linear, at the sloshing frequency.
    ///
    /// (Not a step through a motion table: a table is piecewise linear, its acceleration zero
    /// between the knots, so a prescribed container's walls put no consistent-mass inertia on
    /// the water, while the soft tank's walls, free coordinates, do: the two differed by 5 %
    /// in the swing's amplitude for a 5 cm cosine ramp.)
    Small,
}

/// The shipped scene `name` moved by `forcing`, run to `t_end` without VTU frames, `edit`ed.
pub fn scene(name: &str, t_end: f64, forcing: Forcing, edit: impl Fn(String) -> String) -> Scene {
    let text = super::common::shipped(name);
    assert!(text.contains(SHAKE), "{name} shakes as the test expects");
    let text = match forcing {
        Forcing::Shake => text,
        Forcing::Small => text.replace(SHAKE, &SHAKE.replace("0.3", "0.01")),
    };
    let text = edit(text)
        .replace("t_end = 5.0", &format!("t_end = {t_end:?}"))
        .replace("vtu_every = 20", "vtu_every = 0");
    Scene::from_toml(&text).unwrap()
}

/// The least-squares fit `x = a + sum_k (b_k cos(w_k t) + c_k sin(w_k t))` to `(t, x)`: its
/// residual and the amplitudes `|(b_k, c_k)|`.
fn fit(t: &[f64], x: &[f64], ws: &[f64]) -> (f64, Vec<f64>) {
    let n = 1 + 2 * ws.len();
    let row = |t: f64| {
        let mut p = nalgebra::DVector::<f64>::zeros(n);
        p[0] = 1.0;
        for (k, w) in ws.iter().enumerate() {
            p[1 + 2 * k] = (w * t).cos();
            p[2 + 2 * k] = (w * t).sin();
        }
        p
    };
    let mut m = nalgebra::DMatrix::<f64>::zeros(n, n);
    let mut r = nalgebra::DVector::<f64>::zeros(n);
    for (&t, &y) in t.iter().zip(x) {
        let p = row(t);
        m += &p * p.transpose();
        r += &p * y;
    }
    let c = m.lu().solve(&r).expect("the fit's normal equations");
    let residual = t
        .iter()
        .zip(x)
        .map(|(&t, &y)| (y - row(t).dot(&c)).powi(2))
        .sum();
    let amps = (0..ws.len())
        .map(|k| c[1 + 2 * k].hypot(c[2 + 2 * k]))
        .collect();
    (residual, amps)
}

/// The free frequency w (Hz) that best fits `(t, x)` with the `fixed` ones (rad/s): the best
/// of a scan from 0.5 to 1.5 Hz, refined by golden sections.
fn best_frequency(t: &[f64], x: &[f64], fixed: &[f64]) -> f64 {
    let tau = std::f64::consts::TAU;
    let f = |hz: f64| {
        let mut ws = fixed.to_vec();
        ws.push(tau * hz);
        fit(t, x, &ws).0
    };
    let best = (0..=100)
        .map(|k| 0.5 + 0.01 * k as f64)
        .min_by(|a, b| f(*a).total_cmp(&f(*b)))
        .expect("a scan");
    let (mut lo, mut hi) = (best - 0.01, best + 0.01);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (c, d) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if f(c) < f(d) {
            hi = d;
        } else {
            lo = c;
        }
    }
    0.5 * (lo + hi)
}

/// The mass centre's X1 history of a run.
fn history(cols: &[String], rows: &Rows, after: f64) -> (Vec<f64>, Vec<f64>) {
    let x = col(cols, "G_x");
    rows.iter()
        .filter(|r| r.0 > after)
        .map(|r| (r.0, r.1[x]))
        .unzip()
}

/// The free swing's frequency (Hz) under the [`Forcing::Small`] shake: the mass centre's X1
/// fitted by the drive's sine and a free one.
pub fn free_frequency(cols: &[String], rows: &Rows) -> f64 {
    let (t, x) = history(cols, rows, 0.0);
    best_frequency(&t, &x, &[DRIVE])
}

/// The base force's amplitude (N) under the [`Forcing::Shake`]: the mass centre's X1 fitted by
/// the drive's sine and a free one, `m W^2 A` of the drive's amplitude A (the force the
/// tank's walls put on the water along X1 at the drive's frequency; the water's acoustic
/// ringing at about 16 Hz, which a finite difference of the mass centre's velocity picks up,
/// falls out of the fit).
pub fn base_force(cols: &[String], rows: &Rows, mass: f64) -> f64 {
    let (t, x) = history(cols, rows, 0.0);
    let w = std::f64::consts::TAU * best_frequency(&t, &x, &[DRIVE]);
    mass * DRIVE * DRIVE * fit(&t, &x, &[DRIVE, w]).1[0]
}
