//! Assembled forces and tangent of 512 bricks (on `--threads` threads, default 1), timed call by
//! call: prints the minimum and the median time per element over many calls, and the minimum of
//! one element's kernels alone. On a shared (noisy) machine the
//! minimum is the stable figure for A/B comparisons between commits (criterion's mean moves
//! with the neighbours' load); the same state as `benches/kernels.rs` (`brick_*_1t/512`).
//!
//! `cargo run --release -p ancf-core --example assembly_time -- [--calls N] [--threads T]`

#[path = "common/brick_state.rs"]
mod brick_state;
#[path = "common/cli.rs"]
mod cli;

use std::time::Instant;

fn stats(mut t: Vec<f64>, per: f64) -> (f64, f64) {
    t.sort_by(f64::total_cmp);
    (t[0] / per, t[t.len() / 2] / per)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let count = |flag: &str, default: usize| -> usize {
        cli::arg(&args, flag).map_or(default, |v| {
            v.parse()
                .unwrap_or_else(|_| panic!("{flag} takes a count, got {v:?}"))
        })
    };
    let (calls, threads) = (count("--calls", 40), count("--threads", 1));
    let m = brick_state::model(8);
    let e = brick_state::deformed(&m);
    let n = m.mesh().n_elements() as f64;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut k = m.pattern();
    let (mut tf, mut tk) = (Vec::new(), Vec::new());
    pool.install(|| {
        for _ in 0..calls {
            for _ in 0..10 {
                let t = Instant::now();
                std::hint::black_box(m.internal_forces(&e).unwrap());
                tf.push(t.elapsed().as_secs_f64());
            }
            k.values.fill(0.0);
            let t = Instant::now();
            m.add_tangent(&e, None, 1.0, &mut k).unwrap();
            tk.push(t.elapsed().as_secs_f64());
        }
    });
    // one element's kernels alone, many short calls: their minimum is the kernel's speed
    let (mut ef, mut ek) = (Vec::new(), Vec::new());
    {
        use ancf_core::kernel::{element_forces, element_tangent, Workspace};
        // the model's law as the concrete type, as the model's assembly calls the kernels
        let ancf_core::material::Law::SaintVenantKirchhoff(svk) = m.material().law() else {
            unreachable!("the model was built with a St. Venant-Kirchhoff law")
        };
        let geo = m.geometry().of(0);
        let x = m.mesh().gather::<32>(0, &e);
        let mut ws = Workspace::default();
        let (mut f, mut planes) = ([[0.0; 32]; 3], vec![0.0; 9 * 32 * 32]);
        for _ in 0..20 * calls {
            let t = Instant::now();
            element_forces::<32, _>(geo, &x, None, svk, &mut ws, &mut f);
            ef.push(t.elapsed().as_secs_f64());
            let t = Instant::now();
            element_tangent::<32, _>(geo, &x, None, svk, &mut ws, &mut planes);
            ek.push(t.elapsed().as_secs_f64());
        }
        std::hint::black_box((f, planes));
    }
    let ((f1, _), (k1, _)) = (stats(ef, 1e-6), stats(ek, 1e-6));
    println!("one element alone (min): forces {f1:.3} us, tangent {k1:.1} us");
    let ((f0, fm), (k0, km)) = (stats(tf, n / 1e6), stats(tk, n / 1e6));
    println!(
        "{threads} thread(s), 512 bricks: forces {f0:.3} us/elem (median {fm:.3}), \
         tangent {k0:.1} us/elem (median {km:.1}); checksum {:.6e}",
        k.values.iter().map(|v| v.abs()).sum::<f64>()
    );
}
