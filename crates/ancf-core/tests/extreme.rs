//! Stiff and extreme cases: each either runs with bounded energy or stops with a clear error,
//! never writes a NaN.

mod common;
use ancf_core::dynamics::DynamicOptions;
use ancf_core::{Constraints, Material, NeoHookean, SaintVenantKirchhoff};
use std::sync::Arc;

/// A soft cantilever 1 x 0.2 x 0.2 (root clamped) falling under gravity; returns the largest
/// excess of kinetic + strain energy over the work of gravity, and the largest work, over the
/// run (all states finite), or the error.
fn run(
    mat: Arc<dyn Material>,
    cells: [usize; 3],
    dt: f64,
    t_end: f64,
    g: f64,
) -> Result<(f64, f64), String> {
    let (mesh, m) = common::bar([1.0, 0.2, 0.2], cells, mat);
    let mut c = Constraints::new(mesh.clone());
    c.clamp_plane(0, 0.0).unwrap();
    let red = c.reduce().unwrap();
    let opts = DynamicOptions {
        dt,
        t_end,
        rho_inf: 0.8,
        gravity: Some([0.0, 0.0, -g]),
        ..Default::default()
    };
    let e0 = mesh.reference_state().to_vec();
    let v0 = vec![0.0; m.n_dofs()];
    let mut emax: f64 = 0.0;
    let mut work: f64 = 0.0;
    m.simulate(&red, &e0, &v0, &opts, &mut |info, e, v| {
        assert!(
            e.iter().chain(v).all(|x| x.is_finite()),
            "non-finite state handed out at t = {}",
            info.t
        );
        emax = emax.max(info.kinetic + info.strain - info.external_work);
        work = work.max(info.external_work);
        if std::env::var("ANCF_DEBUG").is_ok() && (info.t * 1000.0).round() as i64 % 20 == 0 {
            eprintln!(
                "t {:.4} K {:.5e} U {:.5e} W {:.5e}",
                info.t, info.kinetic, info.strain, info.external_work
            );
        }
        Ok(())
    })
    .map_err(|e| e.to_string())?;
    Ok((emax, work))
}

/// Energy bound: with numerical damping (rho_inf < 1) kinetic + strain energy never exceeds the
/// work of gravity by more than 1% of that work (the discrete balance is not exact for a
/// nonlinear implicit scheme, but must not grow).
fn bounded(excess: f64, work: f64) -> bool {
    bounded_by(excess, work, 1e-2)
}

fn bounded_by(excess: f64, work: f64, tol: f64) -> bool {
    work > 0.0 && excess <= tol * work
}

/// [`run`] under 1 g is [`bounded`].
fn assert_bounded(mat: Arc<dyn Material>, cells: [usize; 3], dt: f64, t_end: f64) {
    let (emax, work) = run(mat, cells, dt, t_end, 9.81).unwrap();
    assert!(bounded(emax, work), "energy {emax} vs work {work}");
}

/// [`assert_bounded`] on 8 bricks, 0.2 s at 1e-3 s.
fn assert_bounded_bar(mat: Arc<dyn Material>) {
    assert_bounded(mat, [8, 1, 1], 1e-3, 0.2);
}

#[test]
fn stiff_material_e_times_1000() {
    assert_bounded_bar(Arc::new(
        SaintVenantKirchhoff::new(1.2e9, 0.3, 1500.0).unwrap(),
    ));
}

#[test]
fn nearly_incompressible_neo_hookean() {
    assert_bounded_bar(Arc::new(NeoHookean::new(1.2e6, 0.49, 1500.0).unwrap()));
}

#[test]
fn very_large_and_very_small_steps() {
    let mat: Arc<dyn Material> = common::paper_neo_hookean();
    // h = T1/11: the discrete energy balance of a nonlinear implicit step is looser (5%),
    // and what matters is that it does not grow over the run
    let (emax, work) = run(mat.clone(), [4, 1, 1], 0.1, 1.0, 9.81).unwrap();
    assert!(
        bounded_by(emax, work, 5e-2),
        "large step: energy {emax} vs work {work}"
    );
    let (emax, work) = run(mat, [4, 1, 1], 1e-6, 1e-4, 9.81).unwrap();
    assert!(
        bounded(emax, work),
        "small step: energy {emax} vs work {work}"
    );
}

#[test]
fn long_run_stays_bounded() {
    assert_bounded(common::paper_neo_hookean(), [4, 1, 1], 1e-2, 20.0);
}

/// Gravity of 1e6 g on the softest bar inverts elements: the run stops with a clear message
/// (step rejected down to min_dt, the time and the cause), it does not hand out NaN.
#[test]
fn impossible_load_stops_with_a_clear_error() {
    let err = run(
        Arc::new(NeoHookean::new(1.2e3, 0.3, 1500.0).unwrap()),
        [4, 1, 1],
        1e-2,
        1.0,
        9.81e6,
    )
    .unwrap_err();
    assert!(
        err.contains("time step rejected") && err.contains("at t ="),
        "{err}"
    );
}

// ---------------------------------------------------------------------------------------------
// The sloshing fluid (issue 10): the paper's scene on two bricks at extreme settings

/// What a sloshing run gave: Ok((rows, largest energy excess over the supply)) or the error
/// (with the rows handed out before it). Every row handed out must be finite.
#[allow(clippy::type_complexity)]
fn slosh(k: f64, amplitude: f64, dt: f64, t_end: f64) -> (usize, Result<(f64, f64), String>) {
    slosh_at(k, amplitude, 3.0, dt, t_end)
}

/// [`slosh`] with the tank's angular frequency `omega`: (rows, Ok((largest excess, largest
/// deficit)) or the error).
#[allow(clippy::type_complexity)]
fn slosh_at(
    k: f64,
    amplitude: f64,
    omega: f64,
    dt: f64,
    t_end: f64,
) -> (usize, Result<(f64, f64), String>) {
    let text = common::shipped("sloshing_bricks_plain")
        .replace("bulk_modulus = 1.0e6", &format!("bulk_modulus = {k:e}"))
        .replace("amplitude = 0.3", &format!("amplitude = {amplitude}"))
        .replace("omega = 3.0", &format!("omega = {omega:?}"))
        .replace("dt = 5e-3", &format!("dt = {dt:e}"))
        .replace("t_end = 5.0", &format!("t_end = {t_end}"))
        .replace("vtu_every = 20", "vtu_every = 0");
    let s = ancf_core::scene::Scene::from_toml(&text).unwrap();
    let cols = s.probe_columns();
    let [ke, u, w, d, ww] = common::energy_columns(&cols);
    let mut rows = 0;
    let mut e0 = None;
    let (mut excess, mut deficit): (f64, f64) = (0.0, 0.0);
    let res = s.run_dynamic(&mut |_, t, v, _| {
        assert!(
            v.iter().all(|x| x.is_finite()),
            "non-finite row at t = {t}: {v:?}"
        );
        rows += 1;
        let e = v[ke] + v[u];
        let e0 = *e0.get_or_insert(e);
        // the energy in the fluid beyond what gravity and the walls supplied, relative to the
        // largest of the energies in play
        let supplied = e0 + v[w] + v[ww] - v[d];
        let scale = e0.max(v[w].abs()).max(v[ww].abs()).max(e);
        excess = excess.max((e - supplied) / scale);
        deficit = deficit.max((supplied - e) / scale);
        Ok(())
    });
    (
        rows,
        res.map(|_| (excess, deficit)).map_err(|e| e.to_string()),
    )
}

/// A run that finishes: the energy in the fluid never exceeds what gravity and the walls
/// supplied (minus the viscous dissipation) by more than 1e-3 of the largest energy in play
/// (the worst measured at dt <= 5e-3: 2.3e-4, shaking 10x faster), and the numerical
/// dissipation of rho_inf = 0.8 takes at most half of it (measured up to 0.13 at 20 s: a damped
/// scheme loses energy, it must not create any).
fn bounded_slosh(what: &str, run: (usize, Result<(f64, f64), String>)) {
    bounded_slosh_to(what, run, 1e-3)
}

/// [`bounded_slosh`] with the tolerance `tol` on the excess.
fn bounded_slosh_to(what: &str, (rows, r): (usize, Result<(f64, f64), String>), tol: f64) {
    let (excess, deficit) = r.unwrap_or_else(|e| panic!("{what}: {e}"));
    eprintln!("{what}: {rows} rows, excess {excess:.2e}, deficit {deficit:.3}");
    assert!(rows > 2, "{what}");
    assert!(excess <= tol, "{what}: energy grows: {excess}");
    assert!(deficit <= 0.5, "{what}: energy lost: {deficit}");
}

/// The paper's sloshing scene (2 bricks, x_c = 0.3 sin 3t) at penalty k = 1e5 ... 1e9 (c from
/// 10 to 1000 m/s: the compression modes go from resolved to far beyond 1 / dt), 2 s each.
#[test]
fn sloshing_penalty_from_1e5_to_1e9() {
    for k in [1e5, 1e6, 1e7, 1e8, 1e9] {
        bounded_slosh(&format!("k = {k:e}"), slosh(k, 0.3, 5e-3, 2.0));
    }
}

/// Steps from 1e-4 (0.05 s: 500 steps) to 2e-2 (5 s; and with k = 1e9 where the step is
/// rejected and halved a few times), and three times the paper's amplitude (0.9 m) at 5e-3
/// and 2e-2. At dt = 2e-2 and k = 1e9 the balance is looser (measured excess 2.7e-3; the
/// compression period, 1.3e-2 s, is below the step, and the wall work and the dissipation are
/// trapezoidal sums over the steps): tolerance 1e-2 there.
#[test]
fn sloshing_steps_and_amplitudes() {
    bounded_slosh("dt = 1e-4", slosh(1e6, 0.3, 1e-4, 0.05));
    bounded_slosh("dt = 2e-2", slosh(1e6, 0.3, 2e-2, 5.0));
    bounded_slosh_to("dt = 2e-2, k = 1e9", slosh(1e9, 0.3, 2e-2, 2.0), 1e-2);
    bounded_slosh("A = 0.9 m", slosh(1e6, 0.9, 5e-3, 5.0));
    bounded_slosh("A = 0.9 m, dt = 2e-2", slosh(1e6, 0.9, 2e-2, 5.0));
    // ten times the paper's frequency (270 m/s^2): at rho_inf = 0.5 it ran (excess 2.3e-4), at
    // 0.8 an element inverts near t = 0.98: either is an acceptable outcome
    match slosh_at(1e6, 0.3, 30.0, 5e-3, 1.0) {
        (rows, Err(e)) => {
            eprintln!("omega = 30: stopped after {rows} rows: {e}");
            assert!(
                e.contains("time step rejected") && e.contains("at t ="),
                "{e}"
            );
        }
        ok => bounded_slosh("omega = 30", ok),
    }
}

/// 20 s of the paper's scene on 2 bricks (4000 steps, 2.6 s).
#[test]
fn sloshing_twenty_seconds() {
    bounded_slosh("20 s", slosh(1e6, 0.3, 5e-3, 20.0));
}

/// Shaking the tank at omega = 100 and 300 rad/s (3000 and 27000 m/s^2) inverts an element
/// within a few steps: the run stops with the cause (the step rejected down to min_dt, the
/// time, the inverted element), and the rows handed out before are finite (checked in
/// `slosh_at`).
#[test]
fn impossible_shaking_stops_with_a_clear_error() {
    for om in [100.0, 300.0] {
        let (rows, r) = slosh_at(1e6, 0.3, om, 5e-3, 1.0);
        let err = r.unwrap_err();
        eprintln!("omega {om}: {rows} rows, {err}");
        assert!(rows >= 1, "{err}");
        for want in ["time step rejected", "at t =", "inverted element"] {
            assert!(err.contains(want), "{err}");
        }
    }
}
