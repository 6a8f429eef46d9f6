//! The hex8 sloshing run's element quality over time (issue 10 item 4, the 12^3 failure): runs a
//! scene (default scenes/sloshing_hex8.toml) with optional overrides and prints, every `--every`
//! outputs, the smallest corner Jacobian ratio `det(dx/dxi) / det(dX/dxi)` over the elements,
//! where it is, and the energies.
//!
//! Run: `cargo run --release -p ancf-core --example hex8_jmin -- [--scene FILE] [--cells 8]
//! [--t-end 5] [--amplitude 0.3] [--dt 5e-3] [--set 'key = value' (a TOML line replaced by key)]`

#[path = "common/cli.rs"]
mod cli;
use ancf_core::scene::Scene;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = cli::arg(&args, "--scene").unwrap_or_else(|| "scenes/sloshing_hex8.toml".into());
    let mut text = std::fs::read_to_string(&path).unwrap();
    let mut set = |key: &str, line: String| {
        let out: Vec<String> = text
            .lines()
            .map(|l| {
                if l.trim_start().starts_with(key) {
                    line.clone()
                } else {
                    l.to_string()
                }
            })
            .collect();
        let found = text.lines().any(|l| l.trim_start().starts_with(key));
        text = out.join("\n");
        if !found {
            // a new [material] field: after the hourglass modulus
            text = text.replacen(
                "hourglass_modulus",
                &format!("{line}\nhourglass_modulus"),
                1,
            );
        }
    };
    if let Some(c) = cli::arg(&args, "--cells") {
        set("cells", format!("cells = [{c}, {c}, {c}]"));
    }
    if let Some(t) = cli::arg(&args, "--t-end") {
        set("t_end", format!("t_end = {t}"));
    }
    if let Some(d) = cli::arg(&args, "--dt") {
        set("dt ", format!("dt = {d}"));
    }
    if let Some(a) = cli::arg(&args, "--amplitude") {
        set(
            "motion",
            format!("motion = {{ x = {{ harmonic = {{ amplitude = {a}, omega = 3.0 }} }} }}"),
        );
    }
    for (i, a) in args.iter().enumerate() {
        if a == "--set" {
            let l = args[i + 1].clone();
            let key = l.split('=').next().unwrap().trim().to_string();
            set(&key, l);
        }
    }
    set("vtu_every", "vtu_every = 0".into());
    let scene = Scene::from_toml(&text).unwrap();
    let mesh = scene.build_mesh().unwrap();
    let every: usize = cli::arg(&args, "--every").map_or(5, |s| s.parse().unwrap());
    // the element's corners (its node parameters) and its centre
    let element = mesh.kind().element();
    let mut corners: Vec<[f64; 3]> = (0..element.n_nodes())
        .map(|k| element.node_param(k))
        .collect();
    corners.push([0.5, 0.5, 0.5]);
    let x0 = mesh.reference_state().to_vec();
    let mut count = 0usize;
    let start = std::time::Instant::now();
    let rep = scene.run_dynamic(&mut |_step, t, values, e| {
        count += 1;
        if !(count - 1).is_multiple_of(every) {
            return Ok(());
        }
        let mut worst = (f64::INFINITY, 0, 0);
        for el in 0..mesh.n_elements() {
            for (c, xi) in corners.iter().enumerate() {
                let sh = mesh.effective_shape(el, *xi, false);
                let j = mesh.parameter_gradient(el, &sh, e).determinant()
                    / mesh.parameter_gradient(el, &sh, &x0).determinant();
                if j < worst.0 {
                    worst = (j, el, c);
                }
            }
        }
        let n = mesh.element_nodes(worst.1)[0];
        let xr = mesh.nodes()[n];
        let tail = &values[values.len().saturating_sub(6)..];
        println!(
            "t = {t:.3} J_min = {:.4} el {} corner {} (X0 = {:.3} {:.3} {:.3}) tail {:?} wall {:.0} s",
            worst.0,
            worst.1,
            worst.2,
            xr[0],
            xr[1],
            xr[2],
            tail.iter().map(|v| format!("{v:.3e}")).collect::<Vec<_>>(),
            start.elapsed().as_secs_f64()
        );
        Ok(())
    });
    match rep {
        Ok(_) => println!("done"),
        Err(e) => println!("ERROR: {e}"),
    }
}
