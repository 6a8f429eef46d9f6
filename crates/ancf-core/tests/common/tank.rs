//! The soft tank's numbers (tests/soft_tank.rs, examples/soft_tank_ladder.rs): the shipped
//! scenes with the base (or the container) moved by a smooth step, and the free swing's
//! frequency and the largest force on the water.

use super::common::{col, Rows};
use ancf_core::scene::Scene;

/// A cosine ramp of 5 cm over 0.4 s as a table (the same for the base and the container).
pub fn step() -> String {
    let t: Vec<f64> = (0..=8).map(|k| 0.05 * k as f64).collect();
    let v: Vec<f64> = t
        .iter()
        .map(|t| 0.025 * (1.0 - (std::f64::consts::PI * t / 0.4).cos()))
        .collect();
    format!("motion = {{ x = {{ table = {{ t = {t:?}, v = {v:?} }} }} }}")
}

const SHAKE: &str = "motion = { x = { harmonic = { amplitude = 0.3, omega = 3.0 } } }";

/// The shipped scene `name` moved by [`step`], run to `t_end` without VTU frames, `edit`ed.
pub fn scene(name: &str, t_end: f64, edit: impl Fn(String) -> String) -> Scene {
    let text = super::common::shipped(name);
    assert!(text.contains(SHAKE), "{name} shakes as the test expects");
    let text = edit(text.replace(SHAKE, &step()))
        .replace("t_end = 5.0", &format!("t_end = {t_end:?}"))
        .replace("vtu_every = 20", "vtu_every = 0");
    Scene::from_toml(&text).unwrap()
}

/// The residual of the least-squares fit `x = a + b cos(w t) + c sin(w t)` to `(t, x)`.
fn misfit(t: &[f64], x: &[f64], w: f64) -> f64 {
    let rows: Vec<[f64; 3]> = t.iter().map(|&t| [1.0, (w * t).cos(), (w * t).sin()]).collect();
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for (p, &y) in rows.iter().zip(x) {
        let p = nalgebra::Vector3::from(*p);
        m += p * p.transpose();
        r += p * y;
    }
    let c = m.lu().solve(&r).expect("the fit's normal equations");
    rows.iter()
        .zip(x)
        .map(|(p, &y)| (y - (c[0] + c[1] * p[1] + c[2] * p[2])).powi(2))
        .sum()
}

/// (frequency of the free swing (Hz), largest force on the water along X1 (N)) of a run: the
/// frequency of the sine fitted to the mass centre's X1 after the step (t > 0.6 s; the best of
/// a scan from 0.5 to 1.5 Hz, refined by golden sections), the force `m dv_G/dt` averaged over
/// 0.1 s windows during the step (the walls' own ringing averages out).
pub fn swing(cols: &[String], rows: &Rows, mass: f64) -> (f64, f64) {
    let (x, v) = (col(cols, "G_x"), col(cols, "G_vx"));
    let free: Vec<&(f64, Vec<f64>)> = rows.iter().filter(|r| r.0 > 0.6).collect();
    let (t, xs): (Vec<f64>, Vec<f64>) = free.iter().map(|r| (r.0, r.1[x])).unzip();
    let tau = std::f64::consts::TAU;
    let f = |hz: f64| misfit(&t, &xs, tau * hz);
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
    let freq = 0.5 * (lo + hi);
    let at = |time: f64| {
        let r = rows
            .iter()
            .min_by(|a, b| (a.0 - time).abs().total_cmp(&(b.0 - time).abs()))
            .expect("rows");
        r.1[v]
    };
    let force = (0..6)
        .map(|k| mass * (at(0.1 * (k + 1) as f64) - at(0.1 * k as f64)) / 0.1)
        .fold(0.0f64, |m, a| m.max(a.abs()));
    (freq, force)
}
