//! The pieces of one Newton iteration of the falling cantilever (the dynamics bench's meshes),
//! timed call by call: the reduced iteration matrix's Cholesky (its fill and the time of one
//! solve) and the residual's parts (the element forces, the expansion `B q`, the reduction
//! `B^T f`, the product `M_q a`). Prints the minimum and the median over the calls.
//!
//! `cargo run --release -p ancf-core --example solve_time -- [--cells 6x6x6] [--calls N]`

#[path = "common/cli.rs"]
mod cli;

use ancf_core::sparse::SparseLu;
use ancf_core::{Constraints, ElementKind, Mesh, Model, SaintVenantKirchhoff};
use std::sync::Arc;
use std::time::Instant;

fn stats(mut t: Vec<f64>) -> String {
    t.sort_by(f64::total_cmp);
    format!(
        "min {:.3} ms, median {:.3} ms",
        1e3 * t[0],
        1e3 * t[t.len() / 2]
    )
}

fn time(calls: usize, mut f: impl FnMut()) -> String {
    let t = (0..calls)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64()
        })
        .collect();
    stats(t)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let cells: Vec<usize> = cli::arg(&args, "--cells")
        .unwrap_or_else(|| "6x6x6".into())
        .split('x')
        .map(|s| s.parse().expect("--cells takes AxBxC"))
        .collect();
    let calls: usize = cli::arg(&args, "--calls").map_or(50, |s| s.parse().expect("a count"));
    let mesh = Arc::new(
        Mesh::box_mesh(
            [1.0, 0.2, 0.2],
            [cells[0], cells[1], cells[2]],
            ElementKind::Brick3843,
            [0.0; 3],
        )
        .unwrap(),
    );
    let m = Model::new(
        mesh.clone(),
        Arc::new(SaintVenantKirchhoff::new(1.2e6, 0.3, 1500.0).unwrap()),
    )
    .unwrap();
    let mut c = Constraints::new(mesh.clone());
    c.clamp_plane(0, 0.0).unwrap();
    let red = c.reduce().unwrap();
    let e0 = mesh.reference_state().to_vec();
    // a slightly deformed state (the tangent at rest has a stress-free pattern of values)
    let e: Vec<f64> = e0
        .iter()
        .enumerate()
        .map(|(i, x)| x + 1e-3 * ((i * 7919 % 13) as f64 / 13.0 - 0.5))
        .collect();
    let q = red.project(&e);
    let mq = red.reduce_matrix(m.mass_matrix());
    let kq = red.reduce_matrix(&m.tangent_stiffness(&e).unwrap());
    let ck = 1e-6 * 0.3;
    let mut h = kq.clone();
    assert_eq!(h.col_ptr, mq.col_ptr, "M_q in the tangent's pattern");
    for (x, mv) in h.values.iter_mut().zip(&mq.values) {
        *x = mv + ck * *x;
    }
    println!(
        "{cells:?}: {} reduced DOF, nnz(A) {}, threads {}",
        h.nrows,
        h.nnz(),
        rayon::current_num_threads()
    );
    let mut lu = SparseLu::new_symmetric(&h).unwrap();
    let s = Instant::now();
    lu.factorize(&h).unwrap();
    println!(
        "  factorization {:.1} ms ({lu:?})",
        1e3 * s.elapsed().as_secs_f64()
    );
    let b: Vec<f64> = (0..h.nrows).map(|i| (i as f64).sin()).collect();
    let mut x = b.clone();
    println!(
        "  solve: {}",
        time(calls, || {
            x.copy_from_slice(&b);
            lu.solve_in_place(&mut x).unwrap();
        })
    );
    // faer's own supernodal solve of the same factor (the reference of the split solve)
    {
        use faer::dyn_stack::{MemBuffer, MemStack};
        use faer::sparse::linalg::cholesky::{
            factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymmetricOrdering,
        };
        use faer::sparse::linalg::SupernodalThreshold;
        use faer::sparse::SymbolicSparseColMatRef;
        use faer::{MatMut, Par};
        let n = h.nrows;
        let sym = SymbolicSparseColMatRef::new_checked(n, n, &h.col_ptr, None, &h.row_idx);
        let symbolic = factorize_symbolic_cholesky(
            sym,
            faer::Side::Upper,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            },
        )
        .unwrap();
        let mut values = vec![0.0; symbolic.len_val()];
        let mut mem = MemBuffer::new(
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
        );
        symbolic
            .factorize_numeric_llt(
                &mut values,
                h.as_faer(),
                faer::Side::Upper,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .unwrap();
        println!(
            "  factor values (supernodal, with the blocks' upper parts) {}",
            values.len()
        );
        let mut smem = MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let llt = LltRef::<'_, usize, f64>::new(&symbolic, &values);
        let mut y = b.clone();
        println!(
            "  faer's solve: {}",
            time(calls, || {
                y.copy_from_slice(&b);
                llt.solve_in_place_with_conj(
                    faer::Conj::No,
                    MatMut::from_column_major_slice_mut(&mut y, n, 1),
                    Par::Seq,
                    MemStack::new(&mut smem),
                );
            })
        );
        lu.solve_in_place(&mut x).ok();
        x.copy_from_slice(&b);
        lu.solve_in_place(&mut x).unwrap();
        let d = x
            .iter()
            .zip(&y)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        println!(
            "  split vs faer's solve: max difference {d:.1e}, split tasks {}",
            lu.split_tasks()
        );
        lu.set_mixed_precision(true);
        lu.factorize(&h).unwrap();
        let mut z = b.clone();
        println!(
            "  mixed-precision solve: {}",
            time(calls, || {
                z.copy_from_slice(&b);
                lu.solve_in_place(&mut z).unwrap();
            })
        );
        let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let d = z
            .iter()
            .zip(&y)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        println!("  mixed vs f64: max difference {:.1e} relative", d / scale);
    }
    println!(
        "  element forces: {}",
        time(calls, || {
            std::hint::black_box(m.internal_forces(&e).unwrap());
        })
    );
    println!(
        "  expand B q + e_p: {}",
        time(calls, || {
            std::hint::black_box(red.expand(&q, 0.0).unwrap());
        })
    );
    let f = m.internal_forces(&e).unwrap();
    println!(
        "  reduce B^T f: {}",
        time(calls, || {
            std::hint::black_box(red.reduce_vector(&f));
        })
    );
    let mqc = mq.compact();
    println!(
        "  M_q a: {}",
        time(calls, || {
            std::hint::black_box(mqc.mul_vec_symmetric(&q));
        })
    );
}
