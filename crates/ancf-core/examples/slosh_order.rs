//! Mesh convergence of the free-sloshing first frequency (issue 10, acceptance "Free sloshing"):
//! for each mesh `nx x ny x nz` of the 1 m tank (tests/common/slosh.rs), omega_1 from the time
//! signal (least-squares sine fit) and, as the check of the extraction, from the linearized
//! eigenproblem at the hydrostatic state (dense reduced K, M; the mode with the largest mass
//! overlap with the potential-flow first mode).
//!
//! Run: `cargo run --release -p ancf-core --example slosh_order -- [--meshes 2x1x2,4x1x4]
//! [--forms penalty,mixed] [--k 1e6,1e8] [--periods 2] [--dt 0.01] [--eig 1] [--dump DIR]`

#[path = "../tests/common/slosh.rs"]
mod slosh;

#[path = "common/cli.rs"]
mod cli;
use ancf_core::{ElementKind, Incompressibility, Material, NewtonianFluid};
use std::sync::Arc;

fn fluid(k: f64, inc: Incompressibility, mu: f64) -> Arc<dyn Material> {
    Arc::new(
        NewtonianFluid::new(slosh::RHO, mu, k, 0.0)
            .unwrap()
            .with_incompressibility(inc),
    )
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let meshes = cli::parse_list(&args, "--meshes", "2x1x2,4x1x4", |s| {
        let v: Vec<usize> = s.split('x').map(|c| c.parse().unwrap()).collect();
        [v[0], v[1], v[2]]
    });
    let forms = cli::parse_list(&args, "--forms", "penalty,mixed", |s| {
        Incompressibility::parse(s).unwrap()
    });
    let ks = cli::parse_list(&args, "--k", "1e6,1e8", |s| s.parse::<f64>().unwrap());
    let periods = cli::parse_list(&args, "--periods", "2", |s| s.parse::<f64>().unwrap())[0];
    let dt = cli::parse_list(&args, "--dt", "0.01", |s| s.parse::<f64>().unwrap())[0];
    let eig = cli::parse_list(&args, "--eig", "1", |s| s == "1")[0];
    let skip = cli::parse_list(&args, "--skip", "0", |s| s.parse::<f64>().unwrap())[0];
    let sig = cli::parse_list(&args, "--sig", "1", |s| s == "1")[0];
    let dump = args
        .iter()
        .position(|a| a == "--dump")
        .and_then(|i| args.get(i + 1))
        .cloned();
    let th = slosh::omega_theory(1.0);
    for k in [1e5, 1e6, 1e7, 1e8, 1e9] {
        let w = slosh::omega_compressible(1.0, k);
        println!(
            "compressible continuum k = {k:.0e}: omega_1 = {w:.6} ({:+.5}%)",
            100.0 * (w / th - 1.0)
        );
    }
    println!("mesh form k omega_signal err_signal% fit_rms omega_eig err_eig% steps newton wall_s");
    for &form in &forms {
        for &k in &ks {
            for &c in &meshes {
                let mesh = Arc::new(
                    ancf_core::Mesh::box_mesh([1.0; 3], c, ElementKind::Brick3843, [0.0; 3])
                        .unwrap(),
                );
                let (m, red) = slosh::tank_on(mesh, fluid(k, form, 1.0e-3));
                let we = if eig {
                    let (m0, red0) = slosh::tank_on(m.mesh().clone(), fluid(k, form, 0.0));
                    let (w, ov) = slosh::eigen_omega(&m0, &red0, k);
                    eprintln!("  eigen: overlap {ov:.6}");
                    w
                } else {
                    f64::NAN
                };
                if !sig {
                    println!(
                        "{}x{}x{} {} {k:.0e} eigen {we:.6} {:+.4}",
                        c[0],
                        c[1],
                        c[2],
                        form.name(),
                        100.0 * (we / th - 1.0)
                    );
                    continue;
                }
                let e0 = slosh::hydrostatic_state(&m, k, 1.0);
                let t_end = periods * 2.0 * std::f64::consts::PI / th;
                let r = slosh::slosh_signal(&m, &red, &e0, 1.0e-4, dt, t_end, 0.5).unwrap();
                let i0 = r.0.iter().position(|&t| t >= skip).unwrap_or(0);
                let (w, _, rel) = slosh::fit_sine(&r.0[i0..], &r.1[i0..], 0.8 * th, 1.2 * th);
                if let Some(d) = &dump {
                    let name = format!(
                        "{d}/sig_{}x{}x{}_{}_{k:.0e}.csv",
                        c[0],
                        c[1],
                        c[2],
                        form.name()
                    );
                    let s: String =
                        r.0.iter()
                            .zip(&r.1)
                            .map(|(t, s)| format!("{t},{s}\n"))
                            .collect();
                    std::fs::write(name, s).unwrap();
                }
                let s = r.2;
                println!(
                    "{}x{}x{} {} {k:.0e} {w:.6} {:+.4} {rel:.2e} {we:.6} {:+.4} {} {} {:.1}",
                    c[0],
                    c[1],
                    c[2],
                    form.name(),
                    100.0 * (w / th - 1.0),
                    100.0 * (we / th - 1.0),
                    s.steps,
                    s.newton_iterations,
                    s.wall_time
                );
            }
        }
    }
}
