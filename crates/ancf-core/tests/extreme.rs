//! Stiff and extreme cases: each either runs with bounded energy or stops with a clear error,
//! never writes a NaN.

use ancf_core::dynamics::DynamicOptions;
use ancf_core::loads::nodes_on_plane;
use ancf_core::{
    Constraints, ElementKind, Material, Mesh, Model, NeoHookean, SaintVenantKirchhoff,
};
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
    let mesh =
        Arc::new(Mesh::box_mesh([1.0, 0.2, 0.2], cells, ElementKind::Brick3843, [0.0; 3]).unwrap());
    let m = Model::new(mesh.clone(), mat).unwrap();
    let mut c = Constraints::new(mesh.clone());
    for nd in nodes_on_plane(&mesh, 0, 0.0).unwrap() {
        c.fix_node(nd, &[0, 1, 2, 3]).unwrap();
    }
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

#[test]
fn stiff_material_e_times_1000() {
    let (emax, work) = run(
        Arc::new(SaintVenantKirchhoff::new(1.2e9, 0.3, 1500.0).unwrap()),
        [8, 1, 1],
        1e-3,
        0.2,
        9.81,
    )
    .unwrap();
    assert!(bounded(emax, work), "energy {emax} vs work {work}");
}

#[test]
fn nearly_incompressible_neo_hookean() {
    let (emax, work) = run(
        Arc::new(NeoHookean::new(1.2e6, 0.49, 1500.0).unwrap()),
        [8, 1, 1],
        1e-3,
        0.2,
        9.81,
    )
    .unwrap();
    assert!(bounded(emax, work), "energy {emax} vs work {work}");
}

#[test]
fn very_large_and_very_small_steps() {
    let mat: Arc<dyn Material> = Arc::new(NeoHookean::new(1.2e6, 0.3, 1500.0).unwrap());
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
    let (emax, work) = run(
        Arc::new(NeoHookean::new(1.2e6, 0.3, 1500.0).unwrap()),
        [4, 1, 1],
        1e-2,
        20.0,
        9.81,
    )
    .unwrap();
    assert!(bounded(emax, work), "energy {emax} vs work {work}");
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
