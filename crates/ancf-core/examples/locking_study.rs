//! The locking study of the fluid's incompressibility options (issue 10 item 2): for the penalty
//! and the mixed forms, on brick and ANCF-tet meshes of the slip-wall tank (tests/common/slosh.rs):
//! - `modes`: the number of divergence-free modes, free DOF minus the rank of the linearized
//!   volumetric constraint rows at the reference restricted to B (= the null space of the
//!   reduced volumetric stiffness at the reference, whose rows they are);
//! - `lambda_min`: the smallest omega^2 of the hydrostatic state's spectrum (reduced K, M; dense);
//! - `omega_1` for k = 1e5 ... 1e9 from free sloshing, Newton iterations per step and CPU time
//!   per simulated second.
//!
//! Run: `cargo run --release -p ancf-core --example locking_study -- [spectrum|slosh|cost|all]
//! [--cells 2,3,4] [--kinds brick,tet] [--forms penalty,mixed,mixed_constant] [--k 1e6,1e8]`

#[path = "../tests/common/slosh.rs"]
mod slosh;

#[path = "common/cli.rs"]
mod cli;
use ancf_core::{ElementKind, Incompressibility, Material, Model, NewtonianFluid, Reduction};
use nalgebra::DMatrix;
use std::sync::Arc;

fn fluid(k: f64, inc: Incompressibility, mu: f64) -> Arc<dyn Material> {
    let ks = std::env::var("KS").ok().and_then(|v| v.parse::<f64>().ok());
    let mut f = NewtonianFluid::new(slosh::RHO, mu, k, 0.0)
        .unwrap()
        .with_incompressibility(inc);
    if let Some(ks) = ks {
        f = f.with_pressure_stabilization(ks).unwrap();
    }
    Arc::new(f)
}

fn reduced_dense(red: &Reduction, k: &ancf_core::CscMatrix) -> DMatrix<f64> {
    let r = red.reduce_matrix(k);
    let d = r.to_dense();
    let n = d.len();
    DMatrix::from_fn(n, n, |i, j| 0.5 * (d[i][j] + d[j][i]))
}

/// (free DOF, divergence-free modes, smallest omega^2 at the hydrostatic state, the number of
/// omega^2 < -1e-6 g/L (unstable modes)).
fn spectrum(
    kind: ElementKind,
    cells: usize,
    inc: Incompressibility,
    k: f64,
) -> (usize, usize, f64, usize) {
    let (m, red) = slosh::tank(kind, cells, fluid(k, inc, 0.0));
    let eo = m.mesh().reference_state().to_vec();
    // the constraint rows of the k-part alone (the mixed form's stabilization k_s off)
    let bare: Arc<dyn Material> = Arc::new(
        NewtonianFluid::new(slosh::RHO, 0.0, k, 0.0)
            .unwrap()
            .with_incompressibility(inc)
            .with_pressure_stabilization(0.0)
            .unwrap(),
    );
    let m0 = Model::new(m.mesh().clone(), bare).unwrap();
    let kref = reduced_dense(&red, &m0.tangent_stiffness(&eo).unwrap());
    let ev = kref.symmetric_eigenvalues();
    let emax = ev.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let n = ev.len();
    let rank = ev.iter().filter(|&&v| v > 1e-9 * emax).count();
    let e = hydro(&m, &red, k);
    let kh = reduced_dense(&red, &m.tangent_stiffness(&e).unwrap());
    let mm = reduced_dense(&red, m.mass_matrix());
    let l = mm.cholesky().expect("mass SPD").l();
    let li = l.clone().try_inverse().unwrap();
    let a = &li * kh * li.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let w = a.symmetric_eigenvalues();
    let lmin = w.iter().copied().fold(f64::INFINITY, f64::min);
    let unstable = w.iter().filter(|&&v| v < -1e-6 * slosh::G).count();
    (n, n - rank, lmin, unstable)
}

/// The hydrostatic state: the penalty continuum's (exact for bricks with the penalty and P1);
/// polished by a few Newton steps on `B^T R = 0` regularized with the mass (K + s M; the
/// divergence-free modes make K singular), to reach the discrete equilibrium of every form/mesh.
fn hydro(m: &Model, red: &Reduction, k: f64) -> Vec<f64> {
    let mut e = slosh::hydrostatic_state(m, k, 1.0);
    let grav = m.gravity_forces([0.0, 0.0, -slosh::G]);
    let mm = reduced_dense(red, m.mass_matrix());
    for _ in 0..30 {
        let Ok(f) = m.internal_forces(&e) else {
            break;
        };
        let r: Vec<f64> = f.iter().zip(&grav).map(|(a, b)| a - b).collect();
        let rr = red.reduce_vector(&r);
        let nr = rr.iter().map(|x| x * x).sum::<f64>().sqrt();
        eprintln!(
            "hydrostatic polish: |B^T R| / (rho g V) = {:.2e}",
            nr / (slosh::RHO * slosh::G)
        );
        if nr < 1e-9 * slosh::RHO * slosh::G {
            break;
        }
        let Ok(kt) = m.tangent_stiffness(&e) else {
            break;
        };
        let kd = reduced_dense(red, &kt);
        let s = 1e-3 * kd.diagonal().max() / mm.diagonal().max();
        let a = kd + &mm * s;
        let dq = a.lu().solve(&nalgebra::DVector::from_vec(rr)).unwrap();
        let de = red.b.mul_vec(dq.as_slice());
        let trial: Vec<f64> = e.iter().zip(de).map(|(x, d)| x - d).collect();
        if m.internal_forces(&trial).is_err() {
            break;
        }
        e = trial;
    }
    e
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let what = args.first().cloned().unwrap_or_else(|| "all".into());
    let cells = cli::parse_list(&args, "--cells", "2,3,4", |s| s.parse::<usize>().unwrap());
    let kinds = cli::parse_list(&args, "--kinds", "brick,tet", |s| match s {
        "brick" => ElementKind::Brick3843,
        "tet" => ElementKind::TetAncf,
        o => panic!("unknown kind {o}"),
    });
    let forms = cli::parse_list(
        &args,
        "--forms",
        "penalty,mixed_constant,mixed,mixed_quadratic,mixed_cubic",
        |s| Incompressibility::parse(s).unwrap(),
    );
    let ks = cli::parse_list(&args, "--k", "1e5,1e6,1e7,1e8,1e9", |s| {
        s.parse::<f64>().unwrap()
    });
    // every (element kind, cells, volumetric form, bulk modulus), in the tables' order
    let mut cases = Vec::new();
    for &kind in &kinds {
        for &c in &cells {
            for &inc in &forms {
                for &k in &ks {
                    cases.push((kind, c, inc, k));
                }
            }
        }
    }
    if what == "spectrum" || what == "all" {
        println!("| mesh | form | k | free DOF | div-free modes | min omega^2 (1/s^2) at hydrostatics | unstable modes |");
        println!("|---|---|---|---|---|---|---|");
        for &(kind, c, inc, k) in &cases {
            let (n, nd, lmin, nu) = spectrum(kind, c, inc, k);
            println!(
                "| {c}^3 {kind:?} | {} | {k:.0e} | {n} | {nd} | {lmin:.3e} | {nu} |",
                inc.name()
            );
        }
    }
    if what == "cost" {
        // kernel cost, interleaved so that the machine's load hits both forms alike
        println!("| mesh | form | k | forces (ms) | tangent (ms) | energy (ms) |");
        println!("|---|---|---|---|---|---|");
        for &kind in &kinds {
            for &c in &cells {
                let models: Vec<(Incompressibility, Model, Vec<f64>, Vec<f64>)> = forms
                    .iter()
                    .map(|&inc| {
                        let (m, red) = slosh::tank(kind, c, fluid(ks[0], inc, 1e-3));
                        let e = slosh::hydrostatic_state(&m, ks[0], 1.0);
                        let v =
                            red.expand_velocity(&red.project(&slosh::mode_velocity(&m, 1e-2)), 0.0);
                        (inc, m, e, v)
                    })
                    .collect();
                let mut tf = vec![0.0; models.len()];
                let mut tk = vec![0.0; models.len()];
                let mut tw = vec![0.0; models.len()];
                for _ in 0..10 {
                    for (i, (_, m, e, v)) in models.iter().enumerate() {
                        let t0 = std::time::Instant::now();
                        m.internal_forces_with_velocity(e, Some(v)).unwrap();
                        tf[i] += t0.elapsed().as_secs_f64() * 100.0;
                        let mut kk = m.pattern();
                        let t0 = std::time::Instant::now();
                        m.add_tangent(e, Some(v), 1.0, &mut kk).unwrap();
                        tk[i] += t0.elapsed().as_secs_f64() * 100.0;
                        let t0 = std::time::Instant::now();
                        m.strain_energy(e).unwrap();
                        tw[i] += t0.elapsed().as_secs_f64() * 100.0;
                    }
                }
                for (i, (inc, _, _, _)) in models.iter().enumerate() {
                    println!(
                        "| {c}^3 {kind:?} | {} | {:.0e} | {:.2} | {:.1} | {:.2} |",
                        inc.name(),
                        ks[0],
                        tf[i],
                        tk[i],
                        tw[i]
                    );
                }
            }
        }
    }
    if what == "slosh" || what == "all" {
        let th = slosh::omega_theory(1.0);
        println!("| mesh | form | k | omega_1 | error vs {th:.4} | fit rms | Newton it./step | CPU s per simulated s |");
        println!("|---|---|---|---|---|---|---|---|");
        for &(kind, c, inc, k) in &cases {
            let (m, red) = slosh::tank(kind, c, fluid(k, inc, 1e-3));
            let t_end = 4.0 * std::f64::consts::PI / th;
            // bricks: the continuum's state is the discrete equilibrium; tets: polish
            let e0 = if kind == ElementKind::Brick3843 {
                slosh::hydrostatic_state(&m, k, 1.0)
            } else {
                hydro(&m, &red, k)
            };
            match slosh::slosh_signal(&m, &red, &e0, 1e-4, 0.01, t_end, 0.5).map(slosh::fit_slosh) {
                Ok((w, rel, s)) => {
                    eprintln!(
                        "{c}^3 {kind:?} {} {k:.0e}: {:?}, factorizations {}",
                        inc.name(),
                        s.timings,
                        s.factorizations
                    );
                    println!(
                    "| {c}^3 {kind:?} | {} | {k:.0e} | {w:.4} | {:+.2}% | {rel:.1e} | {:.2} | {:.2} |",
                    inc.name(),
                    100.0 * (w / th - 1.0),
                    s.newton_iterations as f64 / s.steps as f64,
                    s.wall_time / s.t_final
                )
                }
                Err(e) => println!(
                    "| {c}^3 {kind:?} | {} | {k:.0e} | failed: {e} |",
                    inc.name()
                ),
            }
        }
    }
}
